"""Trajectories as plain arrays in a .npz file with named fields.

Fields: t (N,) [s]; q (N, nq) Pinocchio configuration; v (N, nv); u (N, nu) actuator inputs;
tau (N, nv) applied generalised input forces B u; energy (N,) [J]; work_input, work_friction,
work_external (N,) [J] (integrated with the state: inputs, joint friction, non-conservative force
elements such as dampers and pushes; E(t) - E(0) equals their sum); p, pd (N, n_p) the paper's
coordinates and velocities; joint_names, coordinate_names, input_names; mechanism, variant,
scenario, integrator; dt; params (JSON of the SI parameter values); diverged (empty, or why a run
kept with ``keep_partial`` stopped early); format_version.

A file may lack the optional fields (everything but ``REQUIRED``). Those are loaded as absent, never
as zeros: ``Trajectory.absent`` names them, the arrays are NaN (u, work_*) or empty (p, pd), and what
needs them (``work``, ``energy_balance_error``) refuses with a TrajectoryFileError saying so.
"""
from __future__ import annotations

import json
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .atomic import atomic_output
from .errors import TrajectoryFileError

FORMAT_VERSION = 1
ARRAY_FIELDS = ("t", "q", "v", "u", "tau", "energy", "work_input", "work_friction", "work_external", "p", "pd")
TEXT_FIELDS = ("mechanism", "variant", "scenario", "integrator", "diverged")
LIST_FIELDS = ("joint_names", "coordinate_names", "input_names")
REQUIRED = ("t", "q", "v", "tau", "energy", "joint_names", "mechanism", "params")
WORK_FIELDS = ("work_input", "work_friction", "work_external")


@dataclass
class Trajectory:
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    u: np.ndarray
    tau: np.ndarray
    energy: np.ndarray
    work_input: np.ndarray
    work_friction: np.ndarray
    work_external: np.ndarray
    p: np.ndarray
    pd: np.ndarray
    joint_names: list
    coordinate_names: list
    input_names: list
    mechanism: str
    variant: str
    scenario: str
    integrator: str
    dt: float
    params: dict = field(default_factory=dict)
    absent: tuple = ()      # optional fields the file did not have (their arrays are NaN or empty)
    diverged: str = ""  # empty for a complete run; else why it stopped early (simulate's keep_partial)

    def __len__(self):
        return len(self.t)

    def work(self) -> np.ndarray:
        """Total work of inputs, friction and non-conservative elements since t = 0 [J]."""
        missing = [k for k in WORK_FIELDS if k in self.absent]
        if missing:
            raise TrajectoryFileError(f"this trajectory has no {', '.join(missing)} (absent from its file), so its "
                                      "work and energy balance are unknown; files written by `simulate` or "
                                      "Trajectory.save have them")
        return self.work_input + self.work_friction + self.work_external

    def energy_balance_error(self) -> float:
        """max |E(t) - E(0) - W(t)| [J]: a check of the integration (zero up to its error). A
        TrajectoryFileError if the work fields are absent (the balance is then unknown, not zero)."""
        return float(np.abs((self.energy - self.energy[0]) - self.work()).max())

    def final(self) -> dict:
        """The last sample in paper coordinates: {name: value}."""
        return {n: float(x) for n, x in zip(self.coordinate_names, self.p[-1])}

    def save(self, path) -> Path:
        path = Path(path)
        if path.suffix != ".npz":
            raise TrajectoryFileError(f"trajectory file {path} must end in .npz")
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            fields = {k: np.asarray(getattr(self, k), dtype=float) for k in ARRAY_FIELDS if k not in self.absent}
            fields.update({k: np.array(getattr(self, k), dtype=str) for k in TEXT_FIELDS + LIST_FIELDS
                           if k not in self.absent})
            with atomic_output(path) as f:  # whole or not at all (see lagrangian_zoo.atomic)
                np.savez_compressed(f, dt=np.float64(self.dt), params=np.array(json.dumps(self.params)),
                                    format_version=np.int64(FORMAT_VERSION), **fields)
        except OSError as exc:
            raise TrajectoryFileError(f"cannot write trajectory {path}: {exc.strerror or exc}") from None
        return path

    @classmethod
    def load(cls, path) -> "Trajectory":
        """Read a file written by ``save``; pickled objects are never loaded (allow_pickle=False)."""
        path = Path(path)
        if path.is_dir():
            raise TrajectoryFileError(f"trajectory path {path} is a folder; give a .npz file written by "
                                      "`simulate` or Trajectory.save")
        if not path.exists():
            raise TrajectoryFileError(f"trajectory file not found: {path}")
        if not path.is_file():   # /dev/zero would be read forever, a FIFO would block
            raise TrajectoryFileError(f"trajectory path {path} is not a regular file (a device, FIFO or socket); "
                                      "give a .npz file written by `simulate` or Trajectory.save")
        not_ours = (f"{path} is not a readable .npz trajectory: not a lagrangian-zoo trajectory, which is a "
                    ".npz archive of plain arrays written by `simulate` or Trajectory.save (pickled objects "
                    "are never loaded)")
        # numpy's own messages for these cases invite loading the file with allow_pickle: not here
        try:
            archive = np.load(path, allow_pickle=False)
        except (zipfile.BadZipFile, ValueError, EOFError):
            raise TrajectoryFileError(not_ours) from None
        except OSError as exc:
            raise TrajectoryFileError(f"cannot read trajectory {path}: {exc.strerror or exc}") from None
        if not isinstance(archive, np.lib.npyio.NpzFile):  # a bare .npy array renamed .npz
            raise TrajectoryFileError(not_ours)
        try:
            with archive as z:
                data = {k: z[k] for k in z.files}
        except (zipfile.BadZipFile, zlib.error, ValueError, OSError, EOFError):  # ValueError: object array
            raise TrajectoryFileError(not_ours) from None
        missing = [k for k in REQUIRED if k not in data]
        if missing:
            raise TrajectoryFileError(f"{path} lacks required fields {missing}; a lagrangian-zoo "
                                      f"trajectory has {list(REQUIRED)}")
        try:
            params = json.loads(str(data["params"]))
        except json.JSONDecodeError:
            params = None
        if not isinstance(params, dict):
            raise TrajectoryFileError(f"{path}: field 'params' is not a JSON object of parameter values")
        n = _check_arrays(path, data)
        _check_text(path, data)
        get = lambda k, default: data[k] if k in data else default  # noqa: E731
        # (diverged is new: files without it are complete runs, not ones that lack a field)
        absent = tuple(k for k in ARRAY_FIELDS + TEXT_FIELDS + LIST_FIELDS + ("dt",)
                       if k not in data and k != "diverged")
        nu = data["u"].shape[1] if "u" in data else len(data.get("input_names", ()))
        nan = np.full(n, np.nan)
        return cls(
            t=data["t"], q=data["q"], v=data["v"], u=get("u", np.full((n, nu), np.nan)), tau=data["tau"],
            energy=data["energy"], work_input=get("work_input", nan),
            work_friction=get("work_friction", nan.copy()), work_external=get("work_external", nan.copy()),
            p=get("p", np.zeros((n, 0))),
            pd=get("pd", np.zeros((n, 0))),
            joint_names=[str(x) for x in data["joint_names"]],
            coordinate_names=[str(x) for x in get("coordinate_names", [])],
            input_names=[str(x) for x in get("input_names", [])],
            mechanism=str(data["mechanism"]), variant=str(get("variant", "consistent")),
            scenario=str(get("scenario", "")), integrator=str(get("integrator", "")),
            dt=float(get("dt", np.nan)), params=params, absent=absent, diverged=str(get("diverged", "")))


def _check_text(path, data) -> None:
    """Text fields are single strings, name lists are 1-D arrays of strings (no numbers or nested
    arrays that str() would turn into something else)."""
    for k in TEXT_FIELDS + ("params",):
        if k in data and not (data[k].ndim == 0 and data[k].dtype.kind in "US"):
            raise TrajectoryFileError(f"{path}: field {k!r} must be one string, got shape {data[k].shape} "
                                      f"of {data[k].dtype}")
    for k in LIST_FIELDS:
        if k in data and not (data[k].ndim == 1 and data[k].dtype.kind in "US"):
            raise TrajectoryFileError(f"{path}: field {k!r} must be a 1-D array of strings, got shape "
                                      f"{data[k].shape} of {data[k].dtype}")
    if "dt" in data and not (data["dt"].ndim == 0 and data["dt"].dtype.kind in "fiu"):
        raise TrajectoryFileError(f"{path}: field 'dt' must be one number of seconds, got shape {data['dt'].shape} "
                                  f"of {data['dt'].dtype}")
    if "q" in data and len(data["joint_names"]) > data["q"].shape[1]:
        raise TrajectoryFileError(f"{path}: {len(data['joint_names'])} joint names for {data['q'].shape[1]} "
                                  "configuration columns")


# (number of dimensions, fields whose width it must equal) of each array field; one row per sample
_SHAPES = {"t": (1, None), "q": (2, None), "v": (2, None), "u": (2, None), "tau": (2, "v"), "energy": (1, None),
           "work_input": (1, None), "work_friction": (1, None), "work_external": (1, None), "p": (2, None),
           "pd": (2, "p")}


def _check_arrays(path, data) -> int:
    """Number of samples, after checking what the rest of the library relies on: numeric arrays with
    one row per sample of t, t strictly increasing, widths that fit each other, finite t, q and v."""
    for k, (ndim, same_width) in _SHAPES.items():
        if k not in data:
            continue
        a = data[k]
        if a.dtype.kind not in "fiu" or a.ndim != ndim:  # real numbers (complex would pass np.number)
            raise TrajectoryFileError(f"{path}: field {k!r} must be a {ndim}-D numeric array, "
                                      f"got shape {a.shape} of {a.dtype}")
        if len(a) != len(data["t"]):
            raise TrajectoryFileError(f"{path}: field {k!r} has {len(a)} samples, t has {len(data['t'])}")
        if same_width and same_width in data and a.shape[1] != data[same_width].shape[1]:
            raise TrajectoryFileError(f"{path}: field {k!r} has {a.shape[1]} columns, {same_width!r} has "
                                      f"{data[same_width].shape[1]}; they must match")
    t, q, v = data["t"], data["q"], data["v"]
    if len(t) == 0:
        raise TrajectoryFileError(f"{path}: the trajectory has no samples")
    if not all(np.all(np.isfinite(a)) for a in (t, q, v)):
        raise TrajectoryFileError(f"{path}: t, q or v has NaN or infinite entries")
    if np.any(np.diff(t) <= 0):
        k = int(np.argmax(np.diff(t) <= 0))
        raise TrajectoryFileError(f"{path}: time must be strictly increasing; t[{k}] = {t[k]:g} s is "
                                  f"followed by t[{k + 1}] = {t[k + 1]:g} s")
    if q.shape[1] < v.shape[1]:  # a configuration has at least as many coordinates as velocities
        raise TrajectoryFileError(f"{path}: q has {q.shape[1]} columns, fewer than v's {v.shape[1]}; "
                                  "a configuration (nq) has at least as many entries as a velocity (nv)")
    return len(t)
