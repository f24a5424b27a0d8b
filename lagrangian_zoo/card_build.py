"""A whole model card regenerated: ``model_card``'s sections (citation, scenario results) and the
errata section from the cross-check. It sits above both, so that ``model_card`` never imports
``crosscheck`` while ``crosscheck`` writes into the card (issue 23's import circle)."""
from __future__ import annotations

from .model_card import card_path, citation_markdown, ensure_section, replace_section, scenario_results_markdown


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
