"""Comparison of the sources and the classification of each term.

Errors are relative to a scale per group of terms (all entries of M; all G; all C q' rows; all
energies; the quantities of one ``Term.group`` (e.g. the entries of a printed matrix), or a
quantity without a group on its own): at each state, max(the largest magnitude of the group's
reference values (energy and urdf) at that state, the median of that over the states), so that
states where the whole group vanishes (zero velocity, upright, q = 0 for C q') compare with the
group's typical magnitude instead of dividing round-off by ~0.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..errors import ZooError

TOLERANCE = 1e-9
SCALE_FLOOR = 1.0   # times the median magnitude of the group: see the module docstring


class Error(NamedTuple):
    """One comparison over the states: max abs error, max relative error (to the group's scale)
    and the label of the state where the relative error is largest."""
    max_abs: float
    max_rel: float
    worst_state: str


@dataclass(frozen=True)
class VariantErrors:
    """Comparisons with the URDF variant of one named assumption. energy: the paper's energy
    against that variant (None for terms without an energy reference: quantities, and Fv or Q when
    the paper gives no dissipation or input power)."""
    printed: Error
    corrected: Error
    energy: Error | None = None


@dataclass(frozen=True)
class Comparisons:
    """Every comparison made for one term. ``*_energy`` compare with the Euler-Lagrange term of the
    paper's corrected energies, ``*_urdf`` with Pinocchio on the consistent model, ``variants`` with
    Pinocchio on each assumption's variant (by variant name). The energy comparisons are None when
    the term has no energy reference."""
    printed_urdf: Error
    corrected_urdf: Error
    printed_energy: Error | None = None
    corrected_energy: Error | None = None
    energy_urdf: Error | None = None
    variants: dict = field(default_factory=dict)

    def variant(self, name: str) -> VariantErrors:
        if name not in self.variants:
            raise ZooError(f"no comparison with variant {name!r}; variants: {', '.join(self.variants) or '(none)'}")
        return self.variants[name]

    def to_dict(self) -> dict:
        """JSON form: "a~b" -> {max_abs_err, max_rel_err, worst_state} (b: energy, urdf or urdf:<variant>)."""
        flat = {"printed~urdf": self.printed_urdf, "corrected~urdf": self.corrected_urdf,
                "printed~energy": self.printed_energy, "corrected~energy": self.corrected_energy,
                "energy~urdf": self.energy_urdf}
        for v, e in self.variants.items():
            flat.update({f"energy~urdf:{v}": e.energy, f"corrected~urdf:{v}": e.corrected,
                         f"printed~urdf:{v}": e.printed})
        return {k: {"max_abs_err": e.max_abs, "max_rel_err": e.max_rel, "worst_state": e.worst_state}
                for k, e in flat.items() if e is not None}


def scale(refs: list) -> np.ndarray:
    s = np.max(np.abs(np.array(refs)), axis=0)
    med = float(np.median(s))
    floor = SCALE_FLOOR * med if med > 0 else (float(s.max()) if s.max() > 0 else 1.0)
    return np.maximum(s, floor)


def error(a, b, scale, labels) -> Error:
    d = np.abs(np.asarray(a) - np.asarray(b))
    rel = d / scale
    k = int(np.argmax(rel))
    return Error(float(d.max()), float(rel.max()), labels[k])


def compare(printed, corrected, energy, urdf: dict, scale, labels) -> Comparisons:
    """All comparisons of one term's values (arrays over the states; urdf: variant -> array with
    "consistent" first)."""
    def e(a, b):
        return error(a, b, scale, labels)
    has_e = energy is not None
    ref = urdf["consistent"]
    variants = {v: VariantErrors(printed=e(printed, u), corrected=e(corrected, u),
                                 energy=e(energy, u) if has_e else None)
                for v, u in urdf.items() if v != "consistent"}
    return Comparisons(printed_urdf=e(printed, ref), corrected_urdf=e(corrected, ref),
                       printed_energy=e(printed, energy) if has_e else None,
                       corrected_energy=e(corrected, energy) if has_e else None,
                       energy_urdf=e(energy, ref) if has_e else None, variants=variants)


class Verdict(NamedTuple):
    status: str
    variant: str | None
    why: str


def classify_term(c: Comparisons, has_correction: bool, assumption_of: dict, tol: float,
             unreadable: bool = False) -> Verdict:
    """The status of a term from its comparisons: see the package docstring.

    assumption_of: variant -> assumption name. An unreadable term's printed values are its
    reconstruction: it is "unreadable" when that agrees as a printed term would, else unexplained."""
    if unreadable:
        if not has_correction:
            return Verdict("unexplained", None, "unreadable, and no Correction(expr=...) reconstructs it")
        status, variant, why = classify_term(c, False, assumption_of, tol)
        if status == "unexplained":
            return Verdict("unexplained", None, "unreadable; the reconstruction " + why.replace("printed ", "", 1))
        return Verdict("unreadable", variant,
                       "unreadable; reconstructed: " + why.replace("printed", "reconstruction", 1))

    def ok(err):
        return err is not None and err.max_rel <= tol
    if c.printed_energy is None:        # no energy reference: Pinocchio alone decides
        if ok(c.printed_urdf):
            return Verdict("agrees", None, "printed = URDF")
        for v, e in c.variants.items():
            if ok(e.printed):
                return Verdict("modelling assumption", v, f"printed = URDF variant {v} (paper assumes "
                                                          f"{assumption_of[v]}); the consistent URDF differs")
        if not has_correction:
            return Verdict("unexplained", None, "printed differs from the URDF; no correction given")
        if ok(c.corrected_urdf):
            return Verdict("paper typo", None, "corrected = URDF")
        for v, e in c.variants.items():
            if ok(e.corrected):
                return Verdict("paper typo", v, f"corrected = URDF variant {v} (paper also assumes {assumption_of[v]})")
        return Verdict("unexplained", None, "printed differs from the URDF and so does the correction")
    agree_a = [v for v, e in c.variants.items() if ok(e.energy)]
    if ok(c.printed_energy):
        if ok(c.energy_urdf):
            return Verdict("agrees", None, "printed = paper's energy = URDF")
        if agree_a:
            v = agree_a[0]
            return Verdict("modelling assumption", v, (f"printed = paper's energy; the consistent URDF differs "
                                                       f"(paper neglects {assumption_of[v]}); variant {v} agrees"))
        return Verdict("unexplained", None,
                       "printed = paper's energy, but the URDF differs (no named assumption explains it)")
    if not has_correction:
        return Verdict("unexplained", None, "printed differs from the paper's energy; no correction given")
    if not ok(c.corrected_energy):
        return Verdict("unexplained", None, "printed differs from the paper's energy and so does the correction")
    if ok(c.corrected_urdf):
        return Verdict("paper typo", None, "corrected = paper's energy = URDF")
    fixed = [v for v in agree_a if ok(c.variants[v].corrected)]
    if fixed:
        v = fixed[0]
        return Verdict("paper typo", v, (f"corrected = paper's energy = URDF variant {v} "
                                         f"(paper also neglects {assumption_of[v]})"))
    return Verdict("unexplained", None, "corrected agrees with the paper's energy, but the URDF differs")
