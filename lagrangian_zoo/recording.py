"""The recorded samples of one trajectory (``simulate``): arrays allocated once for the recording grid,
and the result dict they become (energy filled in where the compiled kernel did not give it)."""
from __future__ import annotations

import numpy as np


class Record:
    """The recorded samples, in arrays allocated once for the recording grid (doubled should a run
    record more): a long run holds its trajectory and nothing per step beyond it (a list of small
    arrays per sample would cost ~5x the samples' bytes in object headers)."""

    FIELDS = ("t", "q", "v", "u", "work", "energy", "kinetic")

    def __init__(self, n, nq, nv, nu):
        self.n = 0
        self.data = {"t": np.empty(n), "q": np.empty((n, nq)), "v": np.empty((n, nv)), "u": np.empty((n, nu)),
                     "work": np.empty((n, 3)), "energy": np.empty(n), "kinetic": np.empty(n)}

    def _room(self, m):
        while self.n + m > len(self.data["t"]):
            self.data = {k: np.concatenate([a, np.empty_like(a)]) for k, a in self.data.items()}

    def push(self, t, q, v, u, W):
        self._room(1)
        i = self.n
        self.data["t"][i], self.data["q"][i], self.data["v"][i], self.data["u"][i], self.data["work"][i] = t, q, v, u, W
        self.data["energy"][i] = self.data["kinetic"][i] = np.nan   # computed by _finish
        self.n += 1

    def extend(self, t, q, v, u, W, energy=None, kinetic=None):
        """m samples at once (the compiled kernel's output); energy, kinetic [J] when known."""
        m = len(t)
        self._room(m)
        i, j = self.n, self.n + m
        d = self.data
        d["t"][i:j], d["q"][i:j], d["v"][i:j], d["u"][i:j], d["work"][i:j] = t, q, v, u, W
        d["energy"][i:j] = np.nan if energy is None else energy
        d["kinetic"][i:j] = np.nan if kinetic is None else kinetic
        self.n = j

    def __getitem__(self, key):
        return self.data[key][:self.n]

    def arrays(self) -> dict:
        """The filled rows: the buffers themselves when full, else copies (a view would keep them)."""
        full = self.n == len(self.data["t"])
        return {k: (a if full else a[:self.n].copy()) for k, a in self.data.items()}


def finish(plant, record) -> dict:
    """The result dict of the recorded samples."""
    out = record.arrays()
    out["tau"] = out["u"] @ plant.B.T
    todo = np.flatnonzero(np.isnan(out["energy"]))
    for i in todo:
        out["energy"][i] = plant.energy(out["q"][i], out["v"][i])
    out["work_input"] = out["work"][:, 0]
    out["work_friction"] = out["work"][:, 1]
    out["work_external"] = out["work"][:, 2]
    del out["work"]
    return out
