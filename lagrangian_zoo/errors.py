"""Errors raised for bad input.

Every error names the offending value and what is allowed, so that a user sees one clear line
instead of a traceback from deep inside Pinocchio, xacro or numpy. All derive from ``ZooError``
(itself a ``ValueError``) so that callers and the CLI can catch them in one place.
"""


class ZooError(ValueError):
    """Bad input to lagrangian-zoo: the message says what was wrong and what is allowed."""


class UnknownNameError(ZooError):
    """An unknown mechanism, parameter, scenario, variant, equilibrium or term."""


class ParameterError(ZooError):
    """A parameter value that is not a number or not physical (mass <= 0, length <= 0, ...)."""


class ModelError(ZooError):
    """A model that fails validation: malformed xacro/URDF, bad inertia, ..."""


class StateError(ZooError):
    """A state of the wrong size or with NaN/inf entries."""


class TrajectoryFileError(ZooError):
    """A trajectory file that is missing, unreadable or lacks required fields."""


def unknown(kind: str, name: object, allowed) -> UnknownNameError:
    """Build the standard "unknown X 'name'; allowed: a, b, c" error."""
    allowed = sorted(allowed)
    return UnknownNameError(f"unknown {kind} {name!r}; allowed: {', '.join(map(str, allowed)) or '(none)'}")


class DivergenceError(ZooError):
    """An integration that diverged: the message names the time, the step and the offending
    coordinates. ``partial`` holds what ``simulate`` had recorded up to the last good sample (the
    result dict, with a ``diverged`` entry), ``t`` [s], ``step`` and ``coordinates`` the details."""

    def __init__(self, message: str, t: float = float("nan"), step: int = -1, coordinates=(), partial=None):
        super().__init__(message)
        self.t, self.step, self.coordinates, self.partial = t, step, tuple(coordinates), partial


class BackendError(ZooError):
    """An optional backend (MuJoCo, ...) that is not installed; the message names the install command."""
