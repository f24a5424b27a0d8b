"""The cross-check's results as typed objects, with their JSON and table forms."""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field

from ..errors import ZooError
from .classify import Comparisons
from .terms import STATUSES


@dataclass
class TermResult:
    """One term's verdict. max_abs_err, max_rel_err: the printed term against the URDF's consistent
    model (the size of the discrepancy); comparisons: every comparison made (typed)."""
    term: str
    kind: str
    status: str
    max_abs_err: float
    max_rel_err: float
    note: str
    printed: str | None
    corrected: str | None
    comparisons: Comparisons
    equation: str = ""
    assumption: str | None = None
    variant: str | None = None    # the URDF variant the (corrected) term agrees with, if not consistent
    worst_state: str = ""
    fragments: tuple = ()
    reason: str = ""
    unreadable: str = ""

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in ("term", "status", "max_abs_err", "max_rel_err", "note",
                                           "corrected", "printed", "equation", "assumption", "variant",
                                           "worst_state")}
        if self.unreadable:
            d["unreadable"] = self.unreadable
        d["errors"] = self.comparisons.to_dict()
        return d


@dataclass(frozen=True)
class EntryForm:
    """How one corrected C entry relates to the paper's energy: equal to its Christoffel entry, to
    the dM/dt entry; and whether the entry as printed equals the Christoffel entry."""
    christoffel: bool
    dM_dt: bool
    printed_christoffel: bool


@dataclass(frozen=True)
class CoriolisForm:
    """The form of the paper's C: "christoffel", "other factorization" or None (no C printed);
    entries: C term name -> EntryForm; energy_vs_urdf_christoffel: variant -> max relative error of
    the Christoffel entries of the paper's energy against those of the URDF."""
    form: str | None
    summary: str
    entries: dict = field(default_factory=dict)
    energy_vs_urdf_christoffel: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {"form": self.form, "summary": self.summary,
                "entries": {k: {"christoffel": e.christoffel, "dM/dt": e.dM_dt,
                                "printed_christoffel": e.printed_christoffel} for k, e in self.entries.items()},
                "energy_vs_urdf_christoffel_max_rel_err": dict(self.energy_vs_urdf_christoffel)}


@dataclass(frozen=True)
class AssumptionSize:
    """Size of a named assumption's neglected kinetic energy at the sampled states [J and fractions
    of the consistent model's T], and how exactly it is the difference between the consistent model
    and the variant (explained_max_rel_err); None when the assumption names no neglected energy."""
    name: str
    variant: str
    neglected: str
    description: str
    median_J: float | None = None
    max_J: float | None = None
    median_fraction_of_T: float | None = None
    max_fraction_of_T: float | None = None
    explained_max_rel_err: float | None = None


@dataclass
class CrossCheckReport:
    mechanism: str
    source: str
    n_states: int
    n_special: int
    seed: int
    tolerance: float
    parameters: dict
    terms: list
    coriolis: CoriolisForm
    assumptions: list
    elapsed_s: float = 0.0

    @property
    def totals(self) -> dict:
        out = {s: 0 for s in STATUSES}
        for t in self.terms:
            out[t.status] += 1
        out["terms"] = len(self.terms)
        return out

    def result(self, name: str) -> TermResult:
        for t in self.terms:
            if t.term == name:
                return t
        raise ZooError(f"no term {name!r} in the report; terms: {', '.join(t.term for t in self.terms)}")

    def assumption(self, name: str) -> AssumptionSize:
        for a in self.assumptions:
            if a.name == name:
                return a
        raise ZooError(f"no assumption {name!r}; assumptions: {', '.join(a.name for a in self.assumptions)}")

    def to_dict(self) -> dict:
        return {"mechanism": self.mechanism, "source": self.source, "n_states": self.n_states,
                "n_special_states": self.n_special, "seed": self.seed, "tolerance": self.tolerance,
                "relative_error": "abs error / max(group magnitude at the state, its median over the states)",
                "totals": self.totals, "terms": [t.to_dict() for t in self.terms],
                "coriolis": self.coriolis.to_dict(), "assumptions": [asdict(a) for a in self.assumptions],
                "elapsed_s": self.elapsed_s}

    def to_json(self, indent: int = 2) -> str:
        return json.dumps(self.to_dict(), indent=indent)

    def to_table(self) -> str:
        rows = [(t.term, t.status, f"{t.max_abs_err:.3g}", f"{t.max_rel_err:.3g}", t.note) for t in self.terms]
        head = ("term", "status", "max abs err", "max rel err", "note")
        w = [max(len(r[i]) for r in rows + [head]) for i in range(4)]
        fmt = "  ".join(f"{{:<{x}}}" for x in w) + "  {}"
        lines = [f"{self.mechanism}: {self.source}",
                 f"{self.n_states} random + {self.n_special} special states, seed {self.seed}; "
                 f"agrees = within {self.tolerance:g} relative; errors: printed vs the URDF (consistent model)",
                 fmt.format(*head), fmt.format(*("-" * x for x in w), "-" * 4)]
        lines += [fmt.format(*r) for r in rows]
        tot = self.totals
        lines.append("totals: " + ", ".join(f"{tot[s]} {s}" for s in STATUSES) + f" ({tot['terms']} terms)")
        lines.append(f"Coriolis form: {self.coriolis.summary}")
        for a in self.assumptions:
            size = (f"; median {a.median_fraction_of_T:.2g} of T, max {a.max_fraction_of_T:.2g}"
                    if a.median_fraction_of_T is not None else "")
            lines.append(f"assumption {a.name!r} (variant {a.variant}): neglected {a.neglected or '(not an energy)'}"
                         + size)
        return "\n".join(lines)
