"""A whole model card regenerated: ``model_card``'s sections (citation, scenario results, where things
live) and the errata section from the cross-check. It sits above both, so that ``model_card`` never
imports ``crosscheck`` while ``crosscheck`` writes into the card (issue 23's import circle)."""
from __future__ import annotations

import ast
import json
from pathlib import Path

from .model_card import (card_path, citation_markdown, ensure_section, ensure_section_before_headings,
                         replace_section, scenario_results_markdown)
from .paths import PACKAGE_DIR, notebooks_dir, repo_dir

LAYOUT_HEADING = "Where things live"


def generated_card(name: str, report=None, results: bool = True) -> str:
    """The model card of ``name`` with every generated section rewritten from the code: citation,
    where things live, scenario results (unless ``results`` is False: the demo scenarios run in full,
    the costly part), and errata when the mechanism has printed terms (``report``: a cross-check
    report to reuse, else a fresh ``run_check(name)``), with the verdict counts of the paper's other
    readings if it has any."""
    from .mechanisms import get
    card = ensure_section(card_path(name).read_text(), "citation")
    card = replace_section(card, "citation", citation_markdown(name))
    card = ensure_section_before_headings(card, "layout", LAYOUT_HEADING)
    card = replace_section(card, "layout", layout_markdown(name))
    if results:
        card = replace_section(card, "results", scenario_results_markdown(name))
    if get(name).printed_terms is not None:
        from . import crosscheck
        readings = crosscheck.reading_counts(name) if get(name).printed_terms.readings else None
        card = replace_section(card, "errata", crosscheck.errata_markdown(report or crosscheck.run_check(name),
                                                                          readings))
    return card


# ---- "Where things live": the mechanism's files, as the source tree has them --------------------------

def layout_markdown(name: str) -> str:
    """The card's table of the mechanism's files and their concerns: its robots/ folder, each file
    of its package lagrangian_zoo/mechanisms/<name>/ (or its single module <name>.py), its test files
    tests/test_<name>*.py, its notebook and the notebook's cells file. A concern is the first sentence
    of the file's docstring (the notebook's: its title); only files that exist are listed."""
    rows = [("model", f"robots/{name}/", "the xacro model, its generated URDF (defaults) and this card")]
    rows += [("mechanism", path, concern) for path, concern in _mechanism_files(name)]
    rows += [("tests", f"tests/{p.name}", _docstring_summary(p)) for p in _test_files(name)]
    notebook = notebooks_dir() / f"{name}.ipynb"
    if notebook.is_file():
        rows.append(("notebook", f"notebooks/{notebook.name}", _notebook_title(notebook)))
    cells = repo_dir() / "scripts" / "notebook_cells" / f"{name}.py"
    if cells.is_file():
        rows.append(("notebook cells", f"scripts/notebook_cells/{cells.name}", _docstring_summary(cells)))
    lines = ["Generated from the source tree by `scripts/regenerate.py`.", "",
             "| part | file | concern |", "|---|---|---|"]
    lines += [f"| {part} | `{path}` | {_cell(concern)} |" for part, path, concern in rows]
    return "\n".join(lines) + "\n"


def _mechanism_files(name: str) -> list[tuple[str, str]]:
    """(path from the source tree's root, concern) of the mechanism's package files (``__init__.py``
    first), or of its single module; [] for a mechanism registered from elsewhere (a test's toy)."""
    mechanisms = PACKAGE_DIR / "mechanisms"
    package, module = mechanisms / name, mechanisms / f"{name}.py"
    if (package / "__init__.py").is_file():
        files = sorted(package.glob("*.py"), key=lambda p: (p.name != "__init__.py", p.name))
    elif module.is_file():
        files = [module]
    else:
        return []
    return [(p.relative_to(PACKAGE_DIR.parent).as_posix(), _docstring_summary(p)) for p in files]


def _test_files(name: str) -> list[Path]:
    """tests/test_<name>.py and tests/test_<name>_*.py, less those of a mechanism whose name extends
    this one (tests/test_twip_extender.py is twip_extender's, not twip's)."""
    from .mechanisms import names
    longer = [m for m in names() if m != name and m.startswith(name + "_")]

    def owns(stem, mech):
        return stem == f"test_{mech}" or stem.startswith(f"test_{mech}_")
    return sorted(p for p in (repo_dir() / "tests").glob(f"test_{name}*.py")
                  if owns(p.stem, name) and not any(owns(p.stem, m) for m in longer))


def _docstring_summary(path: Path) -> str:
    """The first sentence of a module's docstring: its first line, continued while the line does not
    end the sentence (a summary wrapped over lines), within the first paragraph."""
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
    out = []
    for line in doc.split("\n\n")[0].splitlines():
        out.append(line.strip())
        if line.rstrip().endswith("."):
            break
    return " ".join(out)


def _notebook_title(path: Path) -> str:
    """The title of a notebook: the first line of its first Markdown cell, without the #."""
    for cell in json.loads(path.read_text(encoding="utf-8")).get("cells", []):
        if cell.get("cell_type") == "markdown":
            source = "".join(cell.get("source", ""))
            return source.strip().splitlines()[0].lstrip("#").strip() if source.strip() else ""
    return ""


def _cell(text: str) -> str:
    """Text safe in a Markdown table cell (no column separator, one line)."""
    return text.replace("|", "\\|").replace("\n", " ") or "—"
