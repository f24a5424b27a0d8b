"""Generated sections of the model cards (robots/<name>/README.md).

A generated section sits between ``<!-- KEY:begin -->`` and ``<!-- KEY:end -->``; tests compare the
committed text with what the code generates now, so a card cannot drift from the code.
"""
from __future__ import annotations

import re
from pathlib import Path


from .paths import readme_path, robots_dir


def card_path(name: str) -> Path:
    return robots_dir() / name / "README.md"


def read_section(text: str, key: str) -> str:
    m = re.search(rf"<!-- {key}:begin -->\n(.*?)<!-- {key}:end -->", text, re.S)
    if m is None:
        raise KeyError(f"model card has no section {key!r}")
    return m.group(1)


def replace_section(text: str, key: str, content: str) -> str:
    begin, end = f"<!-- {key}:begin -->\n", f"<!-- {key}:end -->"
    if begin not in text or end not in text:
        raise KeyError(f"model card has no section {key!r}")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return head + begin + content.rstrip("\n") + "\n" + end + tail


def ensure_section(text: str, key: str) -> str:
    """``text`` with an empty section ``key`` inserted after its first line (the title) if absent, so
    that regenerating adds a section a card does not have yet."""
    if f"<!-- {key}:begin -->" in text:
        return text
    title, _, rest = text.partition("\n")
    return f"{title}\n<!-- {key}:begin -->\n<!-- {key}:end -->\n{rest}"


def citation_markdown(name: str) -> str:
    """The card's source-paper line, from the spec's citation (or its ``paper`` text)."""
    from .mechanisms import get
    return f"**Source paper:** {get(name).reference_markdown()}\n"


def generated_card(name: str, report=None, results: bool = True) -> str:
    """The model card of ``name`` with every generated section rewritten from the code: citation,
    scenario results (unless ``results`` is False: the demo scenarios run in full, the costly part),
    and errata when the mechanism has printed terms (``report``: a cross-check report to reuse, else
    a fresh ``run_check(name)``), with the verdict counts of the paper's other readings if it has any."""
    from .mechanisms import get
    card = ensure_section(card_path(name).read_text(), "citation")
    card = replace_section(card, "citation", citation_markdown(name))
    if results:
        card = replace_section(card, "results", scenario_results_markdown(name))
    if get(name).printed_terms is not None:
        from . import crosscheck
        readings = crosscheck.reading_counts(name) if get(name).printed_terms.readings else None
        card = replace_section(card, "errata", crosscheck.errata_markdown(report or crosscheck.run_check(name),
                                                                          readings))
    return card


def mechanism_row(name: str) -> str:
    """One row of the README's mechanism table: name, title, paper, DOF, nq/nv, status."""
    import numpy as np

    from .mechanism import load
    from .mechanisms import get
    spec = get(name)
    mech = load(name)
    nq, nv = mech.model.nq, mech.model.nv
    dof = nv
    plant = mech.plant()
    if plant.constraints:          # velocity constraints (rolling) remove directions of motion
        q0, _ = mech.to_model(np.zeros(mech.coordinates.size))
        dof = nv - int(np.linalg.matrix_rank(plant.constraint_matrix(q0)))
    paper = spec.citation.short() if spec.citation is not None else spec.paper
    return f"| `{name}` | {spec.title} | {paper} | {dof} | {nq} / {nv} | {spec.status_text()} |"


def mechanism_table_markdown() -> str:
    """The README's mechanism table, generated from the registry (``scripts/regenerate.py``)."""
    from .mechanism import list_mechanisms
    lines = ["| name | mechanism | paper | DOF | nq / nv | status |", "|---|---|---|---|---|---|"]
    lines += [mechanism_row(n) for n in list_mechanisms()]
    lines += ["", "Each paper's full reference is in its model card, `robots/<name>/README.md`, and in "
              "`lagrangian-zoo list NAME`."]
    return "\n".join(lines) + "\n"


def generated_readme() -> str:
    return replace_section(readme_path().read_text(), "mechanisms", mechanism_table_markdown())


def update_section(name: str, key: str, content: str) -> bool:
    """Rewrite one section of a mechanism's card; True if it changed."""
    path = card_path(name)
    old = path.read_text()
    new = replace_section(old, key, content)
    if new != old:
        from .atomic import write_text
        write_text(path, new)
    return new != old


def _fixed(x: float, digits: int) -> str:
    """x to ``digits`` decimals without a sign on a zero: a coordinate at round-off level (1e-13,
    either sign from run to run) would otherwise flip the committed card between -0.0000 and 0.0000."""
    return f"{round(float(x), digits) + 0.0:.{digits}f}"


def scenario_results_markdown(name: str) -> str:
    """Final state, extremes and energy balance of each demo scenario, default parameters."""
    from .mechanism import load
    from .mechanisms import get
    from .run import run_scenario

    spec = get(name)
    mech = load(name)
    lines = ["Generated by `scripts/regenerate.py` (default parameters, RK4, the scenario's step).", "",
             "| scenario | t [s] | final state (paper coordinates) | min / max of each coordinate "
             "| max abs(E(t) - E(0) - W(t)) [J] |",
             "|---|---|---|---|---|"]
    for sc in spec.demo_scenarios or (spec.default_scenario,):
        tr = run_scenario(mech, sc)
        final = ", ".join(f"{k} = {_fixed(v, 4)}" for k, v in tr.final().items())
        ext = ", ".join(f"{k}: {_fixed(tr.p[:, i].min(), 3)} / {_fixed(tr.p[:, i].max(), 3)}"
                        for i, k in enumerate(tr.coordinate_names))
        bal = tr.energy_balance_error()
        lines.append(f"| {sc} | {tr.t[-1]:g} | {final} | {ext} | {bal:.1e} |")
    return "\n".join(lines) + "\n"
