"""The model card's errata section, generated from a report."""
from __future__ import annotations

from .report import CrossCheckReport


def _code(text: str) -> str:
    return f"`{text}`" if text else "(deleted)"


def _rows_corrected(rows, tol: float) -> str:
    """What the corrections achieve on the rows, from the rows' own corrected errors."""
    bad = [t.term for t in rows if t.comparisons.corrected_energy.max_rel > tol]
    if not bad:
        return "with the corrections above every row agrees with the paper's energy."
    return f"even with the corrections, {', '.join(bad)} still differ from the paper's energy."


def _row_verdict(rel_err: float, tol: float) -> str:
    return "agrees" if rel_err <= tol else f"off by up to {rel_err:.2g}"


def _against(t) -> str:
    return f"the URDF variant `{t.variant}`" if t.variant else "the URDF"


def _printed_off(t) -> float:
    c = t.comparisons
    return (c.variant(t.variant).printed if t.variant else c.printed_urdf).max_rel


def errata_markdown(report: CrossCheckReport, readings=None) -> str:
    """The model card's errata section: typos (term, as printed, corrected, evidence), unreadable
    terms and their reconstructions, the modelling assumptions and the form of C. Only rounded,
    seed-determined numbers appear, so the text is reproducible. ``readings``: the verdict counts of
    the paper's readings (``reading_counts``), tabulated last."""
    lines = [f"Generated from `lagrangian-zoo check {report.mechanism}` ({report.n_states} random and "
             f"{report.n_special} special states, seed {report.seed}; \"agrees\" = within "
             f"{report.tolerance:g} relative to the magnitude of the term's group). Source: {report.source}.", ""]
    lines += _typo_table(report)
    lines += _unreadable_table(report)
    lines += _chosen_table(report)
    rows = [t for t in report.terms if t.kind == "Cqdot"]
    if rows:
        lines += ["", "Rows of C(q, q')q' with every entry as printed (not-printed entries as 0): "
                  + ", ".join(f"{t.term} {_row_verdict(t.comparisons.printed_energy.max_rel, report.tolerance)}"
                              for t in rows) + "; " + _rows_corrected(rows, report.tolerance) + " "
                  f"Form of the printed C: {report.coriolis.summary}."]
    lines += _assumption_table(report)
    if readings and len(readings) > 1:
        from .readings import readings_markdown
        lines += ["", "Readings of the ambiguous transcription, each checked in full at the same states (the "
                  "chosen one makes the most printed terms agree with the fewest errata):", "",
                  readings_markdown(readings).rstrip("\n")]
    return "\n".join(lines) + "\n"


def _where(t) -> str:
    return f" ({t.equation})" if t.equation else ""


def _typo_table(report: CrossCheckReport) -> list[str]:
    """The typos: term, as printed, corrected, evidence (always present, if empty)."""
    lines = ["| term | as printed | corrected | evidence |", "|---|---|---|---|"]
    for t in (t for t in report.terms if t.status == "paper typo" and t.kind != "Cqdot"):
        if t.fragments:
            printed = "; ".join(_code(old) for old, _ in t.fragments)
            corrected = "; ".join(_code(new) for _, new in t.fragments)
        else:
            printed = "(not printed)" if t.printed == "(not printed)" else _code(t.printed)
            corrected = _code(t.corrected)
        reference = "the paper's energy and " if t.comparisons.corrected_energy is not None else ""
        evidence = (f"{t.reason} As printed it differs from Pinocchio on {_against(t)} by up to "
                    f"{_printed_off(t):.2g} (relative); corrected it agrees with {reference}{_against(t)}.")
        lines.append(f"| {t.term}{_where(t)} | {printed} | {corrected} | {evidence} |")
    return lines


def _unreadable_table(report: CrossCheckReport) -> list[str]:
    """Terms printed illegibly and their reconstructions (nothing if none)."""
    unreadable = [t for t in report.terms if t.status == "unreadable" and t.kind != "Cqdot"]
    if not unreadable:
        return []
    lines = ["", "Terms the paper prints illegibly, reconstructed from its definitions:", "",
             "| term | what can be read | reconstruction | evidence |", "|---|---|---|---|"]
    for t in unreadable:
        lines.append(f"| {t.term}{_where(t)} | {t.unreadable} | {_code(t.corrected)} | {t.reason} "
                     f"The reconstruction agrees with {_against(t)}. |")
    return lines


def _chosen_table(report: CrossCheckReport) -> list[str]:
    """Modelling assumptions stated as a correction of kind "modelling assumption" (no URDF variant
    reproduces them): the printed form is the paper's model, the correction the zoo's."""
    chosen = [t for t in report.terms if t.status == "modelling assumption" and t.corrected is not None
              and not t.variant and t.kind != "Cqdot"]
    if not chosen:
        return []
    lines = ["", "Modelling assumptions of the paper that no URDF variant reproduces (the printed form is the "
             "paper's model; the zoo's model differs on purpose):", "",
             "| term | as printed | the zoo's model | why |", "|---|---|---|---|"]
    for t in chosen:
        lines.append(f"| {t.term}{_where(t)} | {_code(t.printed)} | {_code(t.corrected)} | {t.reason} As printed it "
                     f"differs from Pinocchio on {_against(t)} by up to {_printed_off(t):.2g} (relative); the "
                     f"zoo's form agrees with it. |")
    return lines


def _assumption_table(report: CrossCheckReport) -> list[str]:
    """The paper's modelling assumptions that a named variant reproduces (nothing if none)."""
    if not report.assumptions:
        return []
    lines = ["", "Modelling assumptions of the paper (not typos: the paper's energy omits them; the named "
             "variant reproduces them):", "",
             "| assumption | neglected kinetic energy | size at the random states | variant | terms affected |",
             "|---|---|---|---|---|"]
    for a in report.assumptions:
        affected = [t.term for t in report.terms if t.assumption == a.name]
        size = (f"median {a.median_fraction_of_T:.2g}, max {a.max_fraction_of_T:.2g} of the kinetic energy"
                if a.median_fraction_of_T is not None else "(not an energy)")
        neglected = f"`{a.neglected}`" if a.neglected else a.description
        lines.append(f"| {a.name} | {neglected} | {size} | `{a.variant}` | {', '.join(affected)} |")
    return lines


def update_model_card(name: str, **kwargs) -> bool:
    """Rewrite the errata section of ``robots/<name>/README.md`` from a fresh check; True if changed."""
    from ..model_card import update_section
    from .check import run_check
    from .readings import reading_counts
    from ..mechanisms import get
    report = run_check(name, **kwargs)
    readings = (reading_counts(name, kwargs.get("n_states", 200), kwargs.get("seed", 0))
                if get(name).printed_terms.readings else None)
    return update_section(name, "errata", errata_markdown(report, readings))
