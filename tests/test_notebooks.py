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
def test_other_notebooks_execute(tmp_path, monkeypatch):
    """One test for all of them (there may be none: a parametrised test would then be skipped)."""
    monkeypatch.setenv("MPLBACKEND", "Agg")
    for path in NOTEBOOKS:
        out = tmp_path / path.stem
        out.mkdir()
        monkeypatch.setenv("ZOO_NOTEBOOK_OUT", str(out))
        nb = nbformat.read(path, as_version=4)
        NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(out)}}).execute()
