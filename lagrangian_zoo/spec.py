"""What a mechanism module declares: its parameters, variants, coordinate map and scenarios.

A mechanism package (``lagrangian_zoo/mechanisms/<name>/``: ``model``, ``paper``, ``scenarios``, and
``control`` or ``studies`` where it has them) builds one ``MechanismSpec`` in its ``__init__``; the
generic core (loading, simulation, cross-check, control, replay, CLI) needs nothing else.
"""
from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from .errors import ParameterError, ZooError, unknown

# What each kind of parameter may be. "positive": > 0 (masses, lengths, inertias, gravity);
# "nonnegative": >= 0 (damping, friction); "any": any finite number.
KINDS = {"positive": (lambda x: x > 0, "> 0"),
         "nonnegative": (lambda x: x >= 0, ">= 0"),
         "any": (lambda x: True, "any finite number")}


@dataclass(frozen=True)
class Parameter:
    """One physical parameter.

    default: a number, or a function of the other (resolved) parameters, e.g. ``l1 = L1/2``.
    source: where the default comes from (paper table, reference set, or "chosen: <why>").
    target: "xacro" (passed as a xacro argument) or "model" (applied to the Pinocchio model by the
    loader; the only one it knows is "g", gravity [m/s^2] along -z) or "plant" (used only by the
    mechanism module: force-element stiffness, damping, speeds of plant_extras; not in the URDF).
    """
    name: str
    default: float | Callable[[dict], float]
    unit: str
    kind: str
    source: str
    doc: str = ""
    target: str = "xacro"
    # (low, high, why): the closed range a value must lie in on top of ``kind`` (e.g. Poisson's ratio
    # (-1, 0.5]); () for none
    bounds: tuple = ()

    def check(self, value) -> float:
        if isinstance(value, bool):
            raise ParameterError(f"parameter {self.name!r}: {value!r} is not a number (unit {self.unit})")
        try:
            x = float(value)
        except (TypeError, ValueError):
            raise ParameterError(
                f"parameter {self.name!r}: {value!r} is not a number (unit {self.unit})") from None
        ok, allowed = KINDS[self.kind]
        if not math.isfinite(x) or not ok(x):
            raise ParameterError(
                f"parameter {self.name!r} = {_shown(value)} {self.unit} is not physical; allowed: {allowed}")
        if self.bounds and not self.bounds[0] <= x <= self.bounds[1]:
            low, high, why = self.bounds
            unit = "" if self.unit == "1" else f" {self.unit}"
            raise ParameterError(f"parameter {self.name!r} = {x:g}{unit} is not allowed; allowed: {low:g} "
                                 f"to {high:g}{unit} ({why})")
        return x


def _shown(value) -> str:
    """A value as the user wrote it: -1 stays -1, a numpy scalar shows as 1.5, not np.float64(1.5)."""
    if type(value).__module__ == "numpy" and hasattr(value, "item"):
        return repr(value.item())
    return repr(value)


@dataclass
class Scenario:
    """Initial state in the paper's coordinates, horizon and inputs of one simulation.

    inputs: None, an input schedule or a controller (see ``lagrangian_zoo.inputs``); it returns
    the actuator inputs u (one per actuated coordinate), mapped to generalised forces by B.
    """
    name: str
    description: str
    p0: Any                       # paper coordinates
    pd0: Any                      # paper velocities
    t_final: float
    inputs: Any = None
    dt: float = 1e-3
    friction: bool = True         # False: the URDF's damping/friction is switched off
    variant: str | None = None    # None: the variant the mechanism was loaded with
    elements: tuple = ()          # extra force elements for this scenario only (e.g. a disturbance push)
    # keyword arguments of the Plant for this scenario, e.g. {"coulomb": "exact"} or {"v_eps": 0.05}
    plant_options: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)  # parameter overrides for this scenario (e.g. a speed,
    #                               damping switched off); run_scenario reloads the mechanism with them
    prescribed: Any = None        # a plant.PrescribedMotion: coordinates driven as given functions of time
    extras: dict = field(default_factory=dict)  # data for analysing the run (e.g. a foothold, a reference)


@dataclass(frozen=True)
class Citation:
    """A bibliographic reference: every mention of a mechanism's paper (model card, README table,
    ``lagrangian-zoo list NAME``, notebook) is generated from it.

    authors: ("Family, G.", ...) in the paper's order, () if the source does not name them;
    kind: "journal article", "conference paper", "slides", "report", ...; venue: journal or
    conference with volume/pages if known; year: None if unknown; doi, url: only when known (never
    guessed); note: what is not known or where the text was taken from."""
    title: str
    authors: tuple = ()
    kind: str = "article"
    venue: str = ""
    year: int | None = None
    doi: str = ""
    url: str = ""
    note: str = ""

    def _authors(self) -> str:
        a = list(self.authors)
        if len(a) <= 2:
            return " and ".join(a)
        return ", ".join(a[:-1]) + " and " + a[-1]

    def text(self, link=None) -> str:
        """One line: Authors (year). "Title". Venue. Kind. DOI or URL (note)."""
        head = self._authors()
        if head and self.year is not None:
            head += f" ({self.year})"
        parts = [head] if head else []
        parts.append(f'"{self.title}"')
        parts += [self.venue] if self.venue else []
        kind = self.kind + (f", {self.year}" if self.year is not None and not self.authors else "")
        parts.append(kind[0].upper() + kind[1:])
        if self.doi:
            parts.append(link(f"https://doi.org/{self.doi}", f"doi:{self.doi}") if link else f"doi:{self.doi}")
        elif self.url:
            parts.append(link(self.url, self.url) if link else self.url)
        out = ". ".join(p.rstrip(".") for p in parts)
        return out + (f" ({self.note})" if self.note else "") + "."

    def markdown(self) -> str:
        return self.text(link=lambda url, shown: f"[{shown}]({url})")

    def short(self) -> str:
        """For tables: first author (et al.), year, title."""
        who = ""
        if self.authors:
            who = self.authors[0].split(",")[0] + (" et al." if len(self.authors) > 2 else
                                                   f" and {self.authors[1].split(',')[0]}" if len(self.authors) == 2
                                                   else "")
        if not who:  # no authors known: 'Title' (year)
            return f'"{self.title}"' + (f" ({self.year})" if self.year is not None else "")
        year = f" {self.year}" if self.year is not None else ""
        return f'{who}{year}: "{self.title}"'


@dataclass
class MechanismSpec:
    name: str
    title: str
    paper: str                     # bibliographic reference (text); see also ``citation``
    xacro: Path
    parameters: tuple[Parameter, ...]
    coordinates: Any               # a CoordinateMap
    actuated: tuple[str, ...]      # URDF joint names driven by the inputs u, in order
    scenarios: dict[str, Callable[[Any], Scenario]]
    default_scenario: str
    demo_scenarios: tuple[str, ...] = ()   # run by `lagrangian-zoo demo` (default: default_scenario)
    variants: dict[str, dict] = field(default_factory=lambda: {"consistent": {}})
    # variant -> link names allowed to violate the triangle inequality (paper simplifications)
    variant_allow: dict[str, frozenset] = field(default_factory=dict)
    printed_terms: Any = None      # for the cross-check (lagrangian_zoo.crosscheck)
    # root joint added by the loader: None (fixed base), "free_flyer" (nq 7, nv 6) or "planar"
    root_joint: str | None = None
    # forces and constraints the URDF cannot express (suspension springs, rolling contacts):
    # fn(mech) -> {"elements": [...], "constraints": [...]} passed to every Plant of the mechanism
    plant_extras: Callable | None = None
    extras: dict = field(default_factory=dict)
    # relations between parameters: (predicate of the resolved dict, message naming what is allowed)
    relations: tuple = ()
    # equilibrium name -> paper coordinates (at rest), e.g. {"upright": [0, 0, 0]}; lagrangian_zoo.control
    equilibria: dict = field(default_factory=dict)
    # the paper as a structured reference (generates every mention); None: only the text ``paper``
    citation: Citation | None = None
    # what the mechanism offers, for the README table; "" = derived from the spec (see ``status_text``)
    status: str = ""
    # input map other than unit columns on the actuated joints (e.g. a motor in a moving body whose
    # torque reacts on that body): fn(mech) -> B (nv x nu); None: ``Mechanism.input_matrix``'s default
    input_map: Callable | None = None
    # reduced velocities nu of a constrained mechanism, as (joint, velocity component, name) of the
    # entries of v that are independent under its constraints (lagrangian_zoo.nullspace.PartitionBasis)
    reduced_velocities: tuple = ()
    # Pinocchio frames whose path the replay draws as a line (e.g. a wheeled robot's footprint)
    replay_traces: tuple = ()
    # keyword arguments of every Plant of the mechanism (``Mechanism.plant``), e.g. {"v_eps": 0.05}, a
    # Coulomb width suited to its inertias; a scenario's ``plant_options`` and the caller's override them
    plant_options: dict = field(default_factory=dict)
    # static scene geometry for replay pages (rails, ground marks): fn(mech) -> list of dicts with
    # "name", "box" (sizes x y z [m]), "xyz" (centre, world [m]), "rgba"; optional "velocity" (m/s,
    # world: the item moves at constant velocity) and "wrap" (m: its x position wraps modulo this)
    scene: Callable | None = None
    # what holds a mechanism with a planar or free-flyer root in the world (lagrangian_zoo.supports):
    # fn(mech) -> [WheelContact(...), PointContact(...)]; the root joint may supply only what these can
    supports: Callable | None = None
    # inverse kinematics for `lagrangian-zoo ik`: an object with solve(mech, target, **options) -> dict
    # (see lagrangian_zoo.cli.ik), or None
    ik: Any = None
    # joint armature: the reflected inertia of a rotor that turns with a 1-dof joint at the joint's own
    # rate (Pinocchio's model.armature: CRBA, ABA, RNEA and the kinetic energy add it to that joint's
    # diagonal entry, so every plant, kernel, batch and linearisation sees it): fn(mech) -> {joint
    # name: value [kg m^2, or kg for a prismatic joint], >= 0}; None: none. Set by the loader
    armature: Callable | None = None

    def reference(self) -> str:
        """The paper's bibliographic reference as one line of text."""
        return self.citation.text() if self.citation is not None else self.paper

    def reference_markdown(self) -> str:
        return self.citation.markdown() if self.citation is not None else self.paper

    def status_text(self) -> str:
        """``status``, or what the spec declares: model, simulation and replay always; cross-check
        with printed terms; control with equilibria."""
        if self.status:
            return self.status
        out = ["model", "simulation", "replay"]
        if self.printed_terms is not None:
            out.append("cross-check")
        if self.equilibria:
            out.append("control")
        return ", ".join(out)

    def parameter(self, name: str) -> Parameter:
        for p in self.parameters:
            if p.name == name:
                return p
        raise unknown(f"parameter of {self.name}", name, [p.name for p in self.parameters])

    def resolve(self, overrides: dict) -> dict[str, float]:
        """Defaults with ``overrides`` applied; derived defaults computed from the result."""
        names = {p.name for p in self.parameters}
        for key in overrides:
            if key not in names:
                raise unknown(f"parameter of {self.name}", key, names)
        values: dict[str, float] = {}
        pending = []
        for p in self.parameters:
            if p.name in overrides:
                values[p.name] = p.check(overrides[p.name])
            elif callable(p.default):
                pending.append(p)
            else:
                values[p.name] = p.check(p.default)
        for p in pending:  # derived defaults are declared after what they derive from
            values[p.name] = p.check(self._derive(p, values, overrides))
        for holds, message in self.relations:
            if not holds(values):
                shown = ", ".join(f"{k} = {v:g}" for k, v in values.items() if k in message)
                raise ParameterError(f"{self.name}: {message} ({shown})")
        return values

    def _derive(self, p: Parameter, values: dict, overrides: dict) -> float:
        """A derived default; a formula that fails on the given values (an overflow of 1e300 squared, a
        division by zero, a root finder without a root) names them instead of a traceback."""
        import warnings
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)   # numpy overflow: caught as non-finite
                x = p.default(values)
        except (ArithmeticError, ValueError) as exc:
            given = ", ".join(f"{k} = {float(v):g}" for k, v in overrides.items()) or "the defaults"
            raise ParameterError(f"{self.name}: parameter {p.name!r} ({p.doc or p.unit}) cannot be derived from "
                                 f"{given} ({type(exc).__name__}: {exc}); give values of a physical size") from None
        try:
            if not math.isfinite(float(x)):
                raise ValueError
        except (TypeError, ValueError, OverflowError):
            given = ", ".join(f"{k} = {float(v):g}" for k, v in overrides.items()) or "the defaults"
            raise ParameterError(f"{self.name}: parameter {p.name!r} ({p.doc or p.unit}) derived from {given} is "
                                 f"{x!r}, not a finite number; give values of a physical size") from None
        return x

    def scenario(self, name: str, mech, **options) -> Scenario:
        """Build scenario ``name``; ``options`` are keyword arguments of its factory
        (e.g. ``torque_limits`` of a controlled scenario)."""
        if name not in self.scenarios:
            raise unknown(f"scenario of {self.name}", name, self.scenarios)
        factory = self.scenarios[name]
        allowed = [p for p in inspect.signature(factory).parameters if p != "mech"]
        for key in options:
            if key not in allowed:
                raise unknown(f"option of scenario {name}", key, allowed)
        try:
            return factory(mech, **options)
        except ZooError:
            raise
        except ArithmeticError as exc:  # a value out of its range: rate=0 divides by zero, 1e300 overflows
            shown = ", ".join(f"{k}={v!r}" for k, v in options.items())
            raise ZooError(f"scenario {name} with {shown} fails ({type(exc).__name__}: {exc}): a value is out of "
                           f"its range (rates and durations > 0, sizes finite); see the factory's docstring "
                           f"(lagrangian-zoo list {self.name})") from None
        except (TypeError, ValueError) as exc:  # a value of the wrong kind reached the factory
            shown = ", ".join(f"{k}={v!r}" for k, v in options.items())
            raise ZooError(f"scenario {name} does not accept {shown}: {exc}; see the factory's "
                           f"docstring (lagrangian-zoo list {self.name})") from None
