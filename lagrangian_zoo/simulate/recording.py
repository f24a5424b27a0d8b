"""The recorded samples of one trajectory (``simulate``): arrays allocated once for the recording grid,
and the result dict they become (energy filled in where the compiled kernel did not give it)."""
from __future__ import annotations

import numpy as np


class Record:
    """The recorded samples, in arrays allocated once for the recording grid (doubled should a run
    record more): a long run holds its trajectory and nothing per step beyond it (a list of small
    arrays per sample would cost ~5x the samples' bytes in object headers)."""

    FIELDS = ("t", "q", "v", "u", "work", "parts")

    def __init__(self, n, nq, nv, nu):
        self.n = 0
        # parts: (kinetic, potential + stored) energy [J] where the compiled kernel gave them, else NaN
        self.data = {"t": np.empty(n), "q": np.empty((n, nq)), "v": np.empty((n, nv)), "u": np.empty((n, nu)),
                     "work": np.empty((n, 3)), "parts": np.empty((n, 2))}

    def reserve(self, m) -> int:
        """Room for m more samples (the buffers doubled as needed): the index of the first. The
        compiled kernel writes them in place (C-contiguous rows); ``commit`` counts them in."""
        while self.n + m > len(self.data["t"]):
            self.data = {k: np.concatenate([a, np.empty_like(a)]) for k, a in self.data.items()}
        return self.n

    def commit(self, t, u):
        """Count in the len(t) samples written in place from ``reserve``'s index, at times t, input u held."""
        i, j = self.n, self.n + len(t)
        self.data["t"][i:j], self.data["u"][i:j] = t, u
        self.n = j

    def push(self, t, q, v, u, W):
        i = self.reserve(1)
        d = self.data
        d["t"][i], d["q"][i], d["v"][i], d["u"][i], d["work"][i] = t, q, v, u, W
        d["parts"][i] = np.nan   # computed by finish
        self.n += 1

    def __getitem__(self, key):
        return self.data[key][:self.n]

    def arrays(self) -> dict:
        """The filled rows: the buffers themselves when full, else copies (a view would keep them);
        energy and kinetic energy from the parts (NaN where not known yet)."""
        full = self.n == len(self.data["t"])
        out = {k: (a if full else a[:self.n].copy()) for k, a in self.data.items()}
        parts = out.pop("parts")
        out["energy"], out["kinetic"] = parts.sum(axis=1), parts[:, 0].copy()
        return out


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
