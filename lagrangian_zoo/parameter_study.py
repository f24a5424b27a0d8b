"""One-parameter-at-a-time studies: grids of values run through ``sweep.run_many``, tables, a plot.

A study is a list of ``Axis``: each varies one key of a point's item dict over a grid while the
others stay at ``fixed``. ``run_axes`` sends every point of every axis to one ``run_many`` call (so
processes or a dask executor share the whole study) and returns {axis name: [row per value]}, a row
being what the caller's module-level function fn(item) -> dict returns. ``markdown_table`` and
``plot_panels`` render rows with the columns and curves the caller chooses; what to vary, which
scenario to run and which metric to keep stay with the caller (e.g. a mechanism's studies.py).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .errors import ZooError


@dataclass(frozen=True)
class Axis:
    """One axis of a study: item[name] over ``values`` (floats), the other keys from ``fixed``."""
    name: str
    values: tuple
    fixed: dict = field(default_factory=dict)

    def items(self) -> list[dict]:
        return [{**self.fixed, self.name: float(v)} for v in self.values]


def run_axes(fn, axes, workers: int = 1, executor=None) -> dict[str, list[dict]]:
    """{axis.name: [fn(item) for each value]} over every axis, in one ``sweep.run_many`` call
    (fn at module level when workers > 1: it is sent to processes)."""
    from .sweep import run_many
    names = [a.name for a in axes]
    if len(set(names)) != len(names):
        raise ZooError(f"study axes {names} name a key twice; each axis must vary its own key")
    items = [a.items() for a in axes]
    rows = run_many(fn, [i for group in items for i in group], workers=workers, executor=executor)
    out, start = {}, 0
    for a, group in zip(axes, items):
        out[a.name] = rows[start:start + len(group)]
        start += len(group)
    return out


def markdown_table(rows, columns) -> str:
    """A markdown table (no trailing newline): columns = [(header, cell)], cell(row) -> str."""
    lines = ["| " + " | ".join(h for h, _ in columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(cell(r) for _, cell in columns) + " |" for r in rows]
    return "\n".join(lines)


@dataclass
class Panel:
    """One plot panel: curves = [(x, y, matplotlib format, label)]; zero_line draws y = 0."""
    xlabel: str
    ylabel: str
    title: str
    curves: list = field(default_factory=list)
    zero_line: bool = False


def plot_panels(panels, path=None, figsize=(10, 4), dpi: int = 110):
    """Panels side by side (matplotlib, Agg); saved to ``path`` (format from its suffix, PNG by
    default; whole or not at all) if given. Returns the figure."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(panels), figsize=figsize, constrained_layout=True, squeeze=False)
    for ax, panel in zip(axes[0], panels):
        for x, y, fmt, label in panel.curves:
            ax.plot(x, y, fmt, label=label)
        if panel.zero_line:
            ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlabel(panel.xlabel)
        ax.set_ylabel(panel.ylabel)
        ax.set_title(panel.title)
        ax.legend()
    if path is not None:
        from .atomic import atomic_output
        with atomic_output(path) as f:
            fig.savefig(f, format=Path(path).suffix[1:] or "png", dpi=dpi)
    return fig
