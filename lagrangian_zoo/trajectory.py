"""Trajectories as plain arrays in a .npz file with named fields.

Fields: t (N,) [s]; q (N, nq) Pinocchio configuration; v (N, nv); u (N, nu) actuator inputs;
tau (N, nv) applied generalised input forces B u; energy (N,) [J]; work_input, work_friction (N,)
[J] (integrated with the state); p, pd (N, n_p) the paper's coordinates and velocities;
joint_names, coordinate_names, input_names; mechanism, variant, scenario, integrator; dt; params
(JSON of the SI parameter values); format_version.
"""
from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import TrajectoryFileError

FORMAT_VERSION = 1
ARRAY_FIELDS = ("t", "q", "v", "u", "tau", "energy", "work_input", "work_friction", "p", "pd")
TEXT_FIELDS = ("mechanism", "variant", "scenario", "integrator")
LIST_FIELDS = ("joint_names", "coordinate_names", "input_names")
REQUIRED = ("t", "q", "v", "tau", "energy", "joint_names", "mechanism", "params")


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

    def __len__(self):
        return len(self.t)

    def final(self) -> dict:
        """The last sample in paper coordinates: {name: value}."""
        return {n: float(x) for n, x in zip(self.coordinate_names, self.p[-1])}

    def save(self, path) -> Path:
        path = Path(path)
        if path.suffix != ".npz":
            raise TrajectoryFileError(f"trajectory file {path} must end in .npz")
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            fields = {k: np.asarray(getattr(self, k), dtype=float) for k in ARRAY_FIELDS}
            fields.update({k: np.array(getattr(self, k), dtype=str) for k in TEXT_FIELDS + LIST_FIELDS})
            np.savez_compressed(path, dt=np.float64(self.dt), params=np.array(json.dumps(self.params)),
                                format_version=np.int64(FORMAT_VERSION), **fields)
        except OSError as exc:
            raise TrajectoryFileError(f"cannot write trajectory {path}: {exc.strerror or exc}") from None
        return path

    @classmethod
    def load(cls, path) -> "Trajectory":
        path = Path(path)
        if not path.is_file():
            raise TrajectoryFileError(f"trajectory file not found: {path}")
        try:
            with np.load(path, allow_pickle=False) as z:
                data = {k: z[k] for k in z.files}
        except (zipfile.BadZipFile, ValueError, OSError, EOFError) as exc:
            raise TrajectoryFileError(f"{path} is not a readable .npz trajectory ({exc})") from None
        missing = [k for k in REQUIRED if k not in data]
        if missing:
            raise TrajectoryFileError(f"{path} lacks required fields {missing}; a lagrangian-zoo "
                                      f"trajectory has {list(REQUIRED)}")
        try:
            params = json.loads(str(data["params"]))
        except json.JSONDecodeError:
            raise TrajectoryFileError(f"{path}: field 'params' is not valid JSON") from None
        n = len(data["t"])
        for k in ("q", "v", "tau", "energy"):
            if len(data[k]) != n:
                raise TrajectoryFileError(f"{path}: field {k!r} has {len(data[k])} samples, t has {n}")
        if n == 0 or not all(np.all(np.isfinite(data[k])) for k in ("t", "q", "v")):
            raise TrajectoryFileError(f"{path}: empty or non-finite t, q or v")
        get = lambda k, default: data[k] if k in data else default  # noqa: E731
        nu = data["u"].shape[1] if "u" in data else 0
        return cls(
            t=data["t"], q=data["q"], v=data["v"], u=get("u", np.zeros((n, nu))), tau=data["tau"],
            energy=data["energy"], work_input=get("work_input", np.zeros(n)),
            work_friction=get("work_friction", np.zeros(n)), p=get("p", np.zeros((n, 0))),
            pd=get("pd", np.zeros((n, 0))),
            joint_names=[str(x) for x in data["joint_names"]],
            coordinate_names=[str(x) for x in get("coordinate_names", [])],
            input_names=[str(x) for x in get("input_names", [])],
            mechanism=str(data["mechanism"]), variant=str(get("variant", "consistent")),
            scenario=str(get("scenario", "")), integrator=str(get("integrator", "")),
            dt=float(get("dt", np.nan)), params=params)
