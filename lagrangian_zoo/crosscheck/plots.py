"""Plot of the cross-check's discrepancies."""
from __future__ import annotations

import numpy as np

from .report import CrossCheckReport

STATUS_COLORS = {"agrees": "tab:green", "paper typo": "tab:orange", "modelling assumption": "tab:blue",
                 "unreadable": "tab:purple", "unexplained": "tab:red"}


def plot_discrepancies(report: CrossCheckReport, ax=None):
    """Bar chart (log scale) of each term's max relative error, printed vs the URDF (consistent),
    coloured by status; dots: the corrected term against the URDF variant that matches the paper.

    Without ``ax`` the figure is made with constrained layout, so that a plain ``savefig`` keeps the
    legend (placed right of the axes); with a caller's ``ax`` the layout is the caller's."""
    import matplotlib.patches
    if ax is None:
        import matplotlib.pyplot as plt
        _, ax = plt.subplots(figsize=(max(8, 0.32 * len(report.terms)), 4), layout="constrained")
    floor = 1e-17
    names = [t.term for t in report.terms]
    x = np.arange(len(names))
    ax.bar(x, [max(t.max_rel_err, floor) for t in report.terms],
           color=[STATUS_COLORS[t.status] for t in report.terms])
    best = [min([t.comparisons.corrected_urdf.max_rel]
                + [e.corrected.max_rel for e in t.comparisons.variants.values()])
            for t in report.terms]
    ax.plot(x, [max(b, floor) for b in best], "k.", label="corrected vs URDF (best variant)")
    ax.axhline(report.tolerance, color="k", lw=0.8, ls="--", label=f"tolerance {report.tolerance:g}")
    ax.set_yscale("log")
    ax.set_xticks(x, names, rotation=90)
    ax.set_ylabel("max relative error, printed vs URDF")
    shown = {t.status for t in report.terms} | {"agrees", "paper typo", "modelling assumption", "unexplained"}
    handles = [matplotlib.patches.Patch(color=c, label=s) for s, c in STATUS_COLORS.items() if s in shown]
    ax.legend(handles=handles + ax.get_legend_handles_labels()[0], fontsize=7, loc="upper left",
              bbox_to_anchor=(1.01, 1.0))
    ax.set_title(f"{report.mechanism}: printed terms against Pinocchio ({report.n_states + report.n_special} "
                 f"states: {report.n_states} random, {report.n_special} special)")
    return ax
