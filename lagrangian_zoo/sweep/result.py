"""A sweep's result table (``SweepResult``: one row per run; CSV, Parquet, a plot) and the units
of its columns (``column_unit``)."""
from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import UnknownNameError, ZooError


@dataclass
class SweepResult:
    """One row per run: the run index, every varied value and every metric."""
    name: str
    scenario: str
    keys: list
    rows: list
    grid: bool
    info: dict = field(default_factory=dict)

    @property
    def columns(self) -> list[str]:
        cols = ["run", *self.keys]
        for r in self.rows:
            cols += [k for k in r if k not in cols]
        return cols

    def column(self, name) -> np.ndarray:
        return np.array([r.get(name, np.nan) for r in self.rows], dtype=float)

    def to_csv(self, path) -> Path:
        from ..cli.common import writable_output
        path = writable_output(path, "results table")
        cols = self.columns
        from ..atomic import atomic_output
        with atomic_output(path, "w", encoding="utf-8") as fh:  # whole or not at all
            w = csv.writer(fh)
            w.writerow(cols)
            for r in self.rows:
                w.writerow([repr(float(r[c])) if isinstance(r.get(c), float) else r.get(c, "") for c in cols])
        return path

    def to_parquet(self, path) -> Path:
        try:
            import pyarrow
            import pyarrow.parquet as pq
        except ImportError:
            raise ZooError("writing Parquet needs pyarrow (pip install pyarrow); write .csv instead") from None
        cols = self.columns
        table = pyarrow.table({c: [r.get(c) for r in self.rows] for c in cols})
        pq.write_table(table, str(path))
        return Path(path)

    def label(self, column: str) -> str:
        """An axis label: the column with its unit, ``cv [N m s/rad]``, ``final_q3 [rad]``; the
        bare name when the unit is not known (a scenario option, a custom metric)."""
        unit = column_unit(self.name, column)
        return f"{column} [{unit}]" if unit else column

    def plot(self, path, metric: str | None = None):
        """A heat map of ``metric`` over two varied keys (a scatter for random samples), a line over
        one; None for more keys. metric: a column name (default: the first metric)."""
        from ..cli.common import plot_output
        cols = [c for c in self.columns if c not in ("run", *self.keys)]
        metric = metric or (cols[0] if cols else None)
        if metric is None or len(self.keys) > 2:
            return None
        if metric not in cols:
            raise UnknownNameError(f"unknown plot metric {metric!r}; allowed: {', '.join(cols)}")
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        path = plot_output(path, "plot")
        z = self.column(metric)
        fig, ax = plt.subplots(figsize=(6, 4.5), constrained_layout=True)
        if len(self.keys) == 1:
            x = self.column(self.keys[0])
            order = np.argsort(x)
            ax.plot(x[order], z[order], "o-" if len(x) < 50 else "-")
            ax.set_xlabel(self.label(self.keys[0]))
            ax.set_ylabel(self.label(metric))
        else:
            x, y = self.column(self.keys[0]), self.column(self.keys[1])
            if self.grid:
                xs, ys = np.unique(x), np.unique(y)
                Z = np.full((len(ys), len(xs)), np.nan)
                Z[np.searchsorted(ys, y), np.searchsorted(xs, x)] = z
                mesh = ax.pcolormesh(xs, ys, Z, shading="nearest")
            else:
                mesh = ax.scatter(x, y, c=z, s=25)
            fig.colorbar(mesh, ax=ax, label=self.label(metric))
            ax.set_xlabel(self.label(self.keys[0]))
            ax.set_ylabel(self.label(self.keys[1]))
        ax.set_title(f"{self.name} / {self.scenario}")
        from ..atomic import atomic_output
        try:
            with atomic_output(path) as f:  # whole or not at all
                fig.savefig(f, format=Path(path).suffix[1:] or "png", dpi=110)
        finally:
            plt.close(fig)
        return path


def column_unit(name: str, column: str) -> str:
    """The SI unit of a sweep column of mechanism ``name`` ("" if not known): a parameter's own, a
    paper coordinate's for p0.X, final_X, max_abs_X, per second for pd0.X and final_dX; s for
    settle_time, J for energy_balance_error."""
    from ..mechanisms import get
    fixed = {"settle_time": "s", "energy_balance_error": "J", "run": ""}
    if column in fixed:
        return fixed[column]
    try:
        spec = get(name)
    except ZooError:
        return ""
    params = {p.name: p.unit for p in spec.parameters}
    if column in params:
        return params[column]
    coords = dict(zip(spec.coordinates.names, getattr(spec.coordinates, "units", ())))
    for prefix, rate in (("p0.", False), ("pd0.", True), ("final_d", True), ("final_", False), ("max_abs_", False)):
        if column.startswith(prefix) and column[len(prefix):] in coords:
            unit = coords[column[len(prefix):]]
            return f"{unit}/s" if rate else unit
    return ""

