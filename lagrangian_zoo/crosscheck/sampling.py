"""The states at which the cross-check evaluates every source: seeded, special states first."""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .terms import DEFAULT_RANGES, PrintedTerms


@dataclass(frozen=True)
class States:
    """N states in the paper's coordinates: p, pd, pdd (N x n) [rad or m, per s, per s^2], inputs u
    (N x nu), the other sampled symbols ``extra`` (name -> N values) and one label per state.

    ``names`` are the coordinate names (rates are "d" + name, accelerations "dd" + name) and
    ``inputs`` the input names, so that ``values(k)`` maps every sampled symbol to its value."""
    names: tuple
    inputs: tuple
    p: np.ndarray
    pd: np.ndarray
    pdd: np.ndarray
    u: np.ndarray
    labels: list
    extra: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return self.p.shape[0]

    def __iter__(self):   # P, PD, U, labels = sample_states(...) keeps working
        return iter((self.p, self.pd, self.u, self.labels))

    def columns(self) -> dict:
        """symbol name -> N values, for every sampled symbol (computed once; do not modify)."""
        return self._columns

    @cached_property
    def _columns(self) -> dict:
        out = {c: self.p[:, i] for i, c in enumerate(self.names)}
        out.update({"d" + c: self.pd[:, i] for i, c in enumerate(self.names)})
        out.update({"dd" + c: self.pdd[:, i] for i, c in enumerate(self.names)})
        out.update({s: self.u[:, i] for i, s in enumerate(self.inputs)})
        out.update(self.extra)
        return out

    @cached_property
    def _rows(self) -> list:
        cols = self._columns
        keys, table = list(cols), np.column_stack([np.asarray(a, dtype=float) for a in cols.values()]).tolist()
        return [dict(zip(keys, row)) for row in table]

    def values(self, k: int) -> dict:
        """symbol name -> float at state k (what a reference function receives; a fresh dict)."""
        return dict(self._rows[k])

    def with_reference(self, p_ref) -> "States":
        """These states plus the reference state (at rest, no input, extra symbols at their first
        value) appended last, labelled "reference"."""
        n = self.p.shape[1]
        z = np.zeros((1, n))
        return States(self.names, self.inputs, np.vstack([self.p, np.asarray(p_ref, float)[None]]),
                      np.vstack([self.pd, z]), np.vstack([self.pdd, z]),
                      np.vstack([self.u, np.zeros((1, self.u.shape[1]))]), [*self.labels, "reference"],
                      {k: np.append(v, v[0]) for k, v in self.extra.items()})


def extra_symbols(pt: PrintedTerms, coord_names, params) -> tuple:
    """Symbols declared in ``pt.ranges`` that are not coordinates, rates, accelerations, inputs or
    parameters: sampled like the states and passed to the expressions and reference functions."""
    known = set(coord_names) | {"d" + c for c in coord_names} | {"dd" + c for c in coord_names}
    known |= set(pt.inputs) | set(params)
    return tuple(s for s in pt.ranges if s not in known)


def sample_states(pt: PrintedTerms, cmap, n_inputs: int, n_states: int, seed: int, params=()) -> States:
    """The special states (zero and each named configuration, at rest and moving), then
    ``n_states`` uniform random states, all from ``numpy.random.default_rng(seed)``.

    Draw order per state: rates, inputs (as before accelerations existed, so that reports of
    mechanisms without accelerations or extra symbols are unchanged), then configuration (random
    states only, drawn first), accelerations and the extra symbols from a second generator seeded
    from the same seed, so that adding them does not move the other states."""
    rng = np.random.default_rng(seed)
    rng2 = np.random.default_rng([seed, 1])
    n = cmap.size
    names = tuple(cmap.names)
    units = getattr(cmap, "units", ("rad",) * n)

    def bounds(symbol, default):
        return pt.ranges.get(symbol, default)
    lo_p, hi_p = np.array([bounds(c, DEFAULT_RANGES.get(u, DEFAULT_RANGES["m"])) for c, u in zip(names, units)]).T
    lo_v, hi_v = np.array([bounds("d" + c, DEFAULT_RANGES["velocity"]) for c in names]).T
    lo_a, hi_a = np.array([bounds("dd" + c, DEFAULT_RANGES["acceleration"]) for c in names]).T
    lo_u, hi_u = np.array([bounds(s, DEFAULT_RANGES["input"]) for s in pt.inputs]).reshape(-1, 2).T
    extra = extra_symbols(pt, names, params)
    specials = {"zero": np.zeros(n)}
    specials.update({k: np.asarray(v, dtype=float) for k, v in pt.special_states.items()})
    P, PD, PDD, U, labels = [], [], [], [], []
    for name, p in specials.items():
        for moving in (False, True):
            P.append(p)
            PD.append(rng.uniform(lo_v, hi_v) if moving else np.zeros(n))
            U.append(rng.uniform(lo_u, hi_u))
            PDD.append(rng2.uniform(lo_a, hi_a) if moving else np.zeros(n))
            labels.append(f"{name} ({'moving' if moving else 'at rest'})")
    for k in range(n_states):
        P.append(rng.uniform(lo_p, hi_p))
        PD.append(rng.uniform(lo_v, hi_v))
        U.append(rng.uniform(lo_u, hi_u))
        PDD.append(rng2.uniform(lo_a, hi_a))
        labels.append(f"random #{k}")
    N = len(P)
    ex = {s: rng2.uniform(*pt.ranges[s], size=N) for s in extra}
    return States(names, tuple(pt.inputs), np.array(P), np.array(PD), np.array(PDD),
                  np.array(U).reshape(N, n_inputs), labels, ex)
