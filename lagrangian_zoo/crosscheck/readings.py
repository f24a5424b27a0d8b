"""Readings of an ambiguous transcription: count each one's verdicts and rank them.

The rule (issue 19): where a transcription admits several readings, try each; keep the one that
makes the most printed terms agree with the fewest errata (paper typos and unexplained terms; then
the fewest unreadable ones), and list the others with their counts.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from .check import run_check


@dataclass(frozen=True)
class ReadingCount:
    """The verdict counts of one reading (``chosen``: the mechanism's own PrintedTerms)."""
    name: str
    description: str
    chosen: bool
    counts: dict

    @property
    def errata(self) -> int:
        return self.counts.get("paper typo", 0) + self.counts.get("unexplained", 0)

    def rank(self) -> tuple:
        """Smaller is better: most agreeing terms, then fewest errata, then fewest unreadable."""
        return (-self.counts.get("agrees", 0), self.errata, self.counts.get("unreadable", 0))


def _counts(report) -> dict:
    out = {}
    for t in report.terms:
        if t.kind != "Cqdot":
            out[t.status] = out.get(t.status, 0) + 1
    return out


def reading_counts(mech_or_name, n_states: int = 200, seed: int = 0) -> list:
    """[ReadingCount] for the chosen reading (first) and each of ``printed_terms.readings``, each
    from a full check at the same states (by name: computed once per process, the checks being
    costly)."""
    if isinstance(mech_or_name, str):
        return list(_counts_by_name(mech_or_name, n_states, seed))
    return _reading_counts(mech_or_name, n_states, seed)


@lru_cache(maxsize=16)
def _counts_by_name(name, n_states, seed):
    from ..mechanism import load
    return tuple(_reading_counts(load(name), n_states, seed))


def _reading_counts(mech, n_states, seed):
    pt = mech.spec.printed_terms
    out = [ReadingCount(pt.reading or "as registered", "", True, _counts(run_check(mech, n_states, seed)))]
    for r in pt.readings:
        out.append(ReadingCount(r.name, r.description, False,
                                _counts(run_check(mech, n_states, seed, printed_terms=r.build()))))
    return out


def readings_markdown(counts: list) -> str:
    """The model card's table of readings (chosen first)."""
    lines = ["| reading | agrees | paper typo | unreadable | modelling assumption | unexplained | |",
             "|---|---|---|---|---|---|---|"]
    for r in counts:
        c = r.counts
        what = "**chosen**" if r.chosen else r.description
        lines.append(f"| {r.name} | {c.get('agrees', 0)} | {c.get('paper typo', 0)} | {c.get('unreadable', 0)} | "
                     f"{c.get('modelling assumption', 0)} | {c.get('unexplained', 0)} | {what} |")
    return "\n".join(lines) + "\n"
