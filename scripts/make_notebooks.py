"""Write the notebooks from the cell sources in scripts/notebook_cells/ (one module per mechanism,
each defining CELLS); run after editing. ``python scripts/make_notebooks.py [NAME ...]``.

Notebooks are kept as generated, unexecuted .ipynb files; tests/test_notebooks.py executes them.
"""
import importlib
import pkgutil
import re
import sys
from pathlib import Path

import nbformat
from nbformat.v4 import new_notebook

ROOT = Path(__file__).resolve().parent.parent
HERE = ROOT / "notebooks"
sys.path.insert(0, str(ROOT))


def cell_modules() -> dict:
    import scripts.notebook_cells as pkg
    return {m.name: importlib.import_module(f"scripts.notebook_cells.{m.name}")
            for m in pkgutil.iter_modules(pkg.__path__) if not m.name.startswith("_")}


def shows_figures(cells):
    """Code cells that draw with matplotlib end with ``plt.show()``: the figure is the cell's output
    (inline backend, set by the first cell's ``%matplotlib inline``), not the repr of the last call
    (``<matplotlib.legend.Legend at 0x...>``)."""
    for cell in cells:
        src = cell.source.rstrip()
        if cell.cell_type == "code" and re.search(r"\bplt\.|\bax\.|\bfig\b|plot_", src) \
                and not src.endswith("plt.show()") and "%matplotlib" not in src:
            cell.source = src + "\nplt.show()"
    return cells


def write(name, cells):
    nb = new_notebook(cells=shows_figures(cells),
                      metadata={"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}})
    nbformat.write(nb, HERE / f"{name}.ipynb")


if __name__ == "__main__":
    HERE.mkdir(exist_ok=True)
    wanted = set(sys.argv[1:])
    for name, module in cell_modules().items():
        if not wanted or name in wanted:
            write(name, module.CELLS)
