"""One module per mechanism, each defining CELLS (nbformat cells of notebooks/<name>.ipynb)."""
