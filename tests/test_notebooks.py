"""Notebooks in notebooks/ that are not a mechanism's execute without error. A mechanism's own
notebook (notebooks/<name>.ipynb) is executed by the conformance suite, test_zoo_conformance.py."""
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

from lagrangian_zoo import list_mechanisms

NOTEBOOKS = sorted(p for p in (Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb")
                   if p.stem not in list_mechanisms())


def test_only_notebooks_of_no_mechanism_are_left_here():
    assert not {p.stem for p in NOTEBOOKS} & set(list_mechanisms())


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_executes(path, tmp_path, monkeypatch):
    monkeypatch.setenv("ZOO_NOTEBOOK_OUT", str(tmp_path))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
