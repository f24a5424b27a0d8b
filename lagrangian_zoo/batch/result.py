"""The batch engine's output: ``BatchResult`` (samples of B trajectories) and the recorder that fills it
at the kept samples (every ``record_every``-th grid sample and the last)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..integrators.timegrid import TIME_EPS


@dataclass
class BatchResult:
    """Recorded samples of B trajectories. Arrays are (samples, B, ...): t (n,), q (n, B, nq),
    v (n, B, nv), u (n, B, nu), work (n, B, 3: input, friction, external) [J], energy (n, B) [J]
    or None. ``q_final``, ``v_final`` (B, ...) always hold the state at t_final."""
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    u: np.ndarray
    work: np.ndarray
    energy: np.ndarray | None
    q_final: np.ndarray
    v_final: np.ndarray
    tau: np.ndarray | None = None
    info: dict = field(default_factory=dict)

    def __len__(self):
        return self.q_final.shape[0]

    def trajectory(self, i: int) -> dict:
        """Row i in the layout ``simulate`` returns (t, q, v, u, tau, energy, work_*)."""
        out = {"t": self.t, "q": self.q[:, i], "v": self.v[:, i], "u": self.u[:, i],
               "work_input": self.work[:, i, 0], "work_friction": self.work[:, i, 1],
               "work_external": self.work[:, i, 2]}
        if self.tau is not None:
            out["tau"] = self.tau[:, i]
        if self.energy is not None:
            out["energy"] = self.energy[:, i]
        return out


class Recorder:
    def __init__(self, grid, record_every, B, nq, nv, nu):
        n = len(grid)
        if record_every is None:
            keep = np.array([n - 1])
        else:
            keep = np.unique(np.append(np.arange(0, n, record_every), n - 1))
        self.times = grid[keep]
        m = len(keep)
        self.q = np.empty((m, B, nq))
        self.v = np.empty((m, B, nv))
        self.u = np.empty((m, B, nu))
        self.work = np.empty((m, B, 3))
        self.energy = np.full((m, B), np.nan)   # [J], filled by the compiled kernel, else at the end
        self.j = 0

    def wants(self, t):
        return self.j < len(self.times) and abs(self.times[self.j] - t) <= TIME_EPS

    def push(self, Q, V, U, W):
        j = self.j
        self.q[j], self.v[j], self.u[j], self.work[j] = Q, V, U, W
        self.j += 1
