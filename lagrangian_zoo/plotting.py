"""Plots of trajectories (matplotlib, Agg backend: no display needed).

One panel per unit and scale: the paper coordinates are grouped by unit (rad, m), and within a unit
by the size of their motion (a wheel turning 28 rad and a body tilting 0.1 rad get panels of their
own, so neither flattens the other); the inputs by unit (N m, N); then the energy balance [J]. Every
axis carries one unit; legends sit outside the axes, beside their panel; panels with nothing to show
(a mechanism without inputs) are left out.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np

from .atomic import atomic_output

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SCALE_GAP = 10.0     # a coordinate moving 10x less than the largest of its unit gets a panel of its own
MAX_SCALE_PANELS = 3  # per unit (smaller motions share the last one)
LEGEND_ROWS = 12      # entries per legend column
STILL_REL = 1e-9      # a coordinate moving less than this fraction of its unit's largest motion ...
STILL_ABS = 1e-12     # ... or less than this [rad or m] is not drawn (its curve would be round-off), but named
QUANTITY = {"rad": "angle", "m": "position", "N m": "torque", "N": "force"}


def plot_trajectory(traj, path=None, mech=None):
    """Paper coordinates, inputs and energy against time; saved as PNG when ``path`` is given.

    ``mech``: the loaded mechanism, for the units of the coordinates and inputs (default: the
    registered mechanism of the trajectory's name, when there is one; otherwise units are unknown
    and said so on the axis)."""
    coord_units, input_units = _units(traj, mech)
    absent = set(getattr(traj, "absent", ()))
    groups, still = _coordinate_groups(traj.p, coord_units)
    panels = [("coordinate", unit, idx) for unit, idx in groups]
    if traj.input_names and "u" not in absent:
        panels += [("input", unit, idx) for unit, idx in _by_unit(input_units)]
    panels.append(("energy", "J", []))
    fig, axes = plt.subplots(len(panels), 1, figsize=(10, 1.2 + 2.1 * len(panels)), sharex=True,
                             layout="constrained", squeeze=False)
    axes = axes[:, 0]
    for ax, (role, unit, idx) in zip(axes, panels):
        if role == "coordinate":
            relative = _offsets_hide_motion(traj.p, idx)
            for k in idx:
                name = traj.coordinate_names[k]
                if relative:  # static offsets (a car body 0.23 m lower than its wheelsets) would flatten the motion
                    ax.plot(traj.t, traj.p[:, k] - traj.p[0, k], label=f"{name} - {name}(0)")
                else:
                    ax.plot(traj.t, traj.p[:, k], label=name)
            what = QUANTITY.get(unit, "coordinate") + (" change since t = 0" if relative else "")
            ax.set_ylabel(f"{what} [{unit}]" if unit else f"{what} (unit unknown)")
        elif role == "input":
            for k in idx:
                ax.plot(traj.t, traj.u[:, k], label=f"u ({traj.input_names[k]})")
            ax.set_ylabel(f"input {QUANTITY.get(unit, '')} [{unit}]" if unit else "input (unit unknown)")
        else:
            _energy_panel(ax, traj, absent)
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            n = len(ax.get_legend_handles_labels()[0])
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0.0,
                      ncol=int(np.ceil(n / LEGEND_ROWS)))
    axes[-1].set_xlabel("t [s]")
    notes = []
    if still:
        notes.append("constant to round-off, not drawn: " + ", ".join(traj.coordinate_names[k] for k in still))
    if traj.input_names and "u" in absent:
        notes.append("inputs u: not in the trajectory file")
    title = f"{traj.mechanism} / {traj.scenario} ({traj.integrator}, dt = {traj.dt:g} s)"
    fig.suptitle(title, fontsize=11)
    if notes:
        fig.supxlabel("\n".join(_wrap(n) for n in notes), fontsize=8, ha="left", x=0.01)
    if path is not None:
        _save(fig, path)
    return fig


def _energy_panel(ax, traj, absent):
    ax.plot(traj.t, traj.energy - traj.energy[0], label="E(t) - E(0)")
    if absent & {"work_input", "work_friction", "work_external"}:
        ax.set_title("work: not in the trajectory file, so the energy balance is unknown", fontsize=9)
    else:
        ax.plot(traj.t, traj.work(), "--", label="work of inputs,\nfriction, external forces")
    ax.set_ylabel("energy [J]")


def _units(traj, mech):
    """(units of the paper coordinates, units of the inputs); "" where unknown."""
    if mech is None:
        try:
            from .mechanism import load
            mech = load(traj.mechanism, variant=getattr(traj, "variant", "consistent"))
        except Exception:  # noqa: BLE001 - a trajectory of an unregistered mechanism: units unknown
            mech = None
    n, nu = len(traj.coordinate_names), len(traj.input_names)
    if mech is None or len(getattr(mech.coordinates, "units", ())) != n:
        return [""] * n, [""] * nu
    coord = list(mech.coordinates.units)
    inputs = [_input_unit(mech, j) for j in mech.spec.actuated] if len(mech.spec.actuated) == nu else [""] * nu
    return coord, inputs


def _input_unit(mech, joint: str) -> str:
    """N for a prismatic joint's force, N m for a torque on any rotation."""
    model = mech.model
    if not model.existJointName(joint):
        return ""
    short = model.joints[model.getJointId(joint)].shortname()
    return "N" if short.startswith("JointModelP") and not short.startswith("JointModelPlanar") else "N m"


def _offsets_hide_motion(p, idx) -> bool:
    """True when the coordinates of a panel start SCALE_GAP times further apart than any of them moves."""
    if len(idx) < 2 or not len(p):
        return False
    motion = max(float(np.nanmax(p[:, k]) - np.nanmin(p[:, k])) for k in idx)
    spread = float(np.ptp(p[0, idx]))
    return motion > 0 and spread > SCALE_GAP * motion


def _by_unit(units):
    """[(unit, [indices])] in order of first appearance."""
    groups: dict[str, list] = {}
    for k, u in enumerate(units):
        groups.setdefault(u, []).append(k)
    return list(groups.items())


def _wrap(text: str, width: int = 150) -> str:
    import textwrap
    return "\n".join(textwrap.wrap(text, width))


def _coordinate_groups(p, units):
    """(groups, still): coordinates grouped by unit, then split where the size of their motion drops
    by SCALE_GAP; ``still``: those that do not move beyond round-off (not drawn)."""
    out, still = [], []
    for unit, idx in _by_unit(units):
        ranges = {k: float(np.nanmax(p[:, k]) - np.nanmin(p[:, k])) if len(p) else 0.0 for k in idx}
        floor = max(STILL_ABS, STILL_REL * max(ranges.values()))
        still += [k for k in idx if ranges[k] < floor]
        ranked = sorted((k for k in idx if ranges[k] >= floor), key=lambda k: -ranges[k])
        groups = [[ranked[0]]] if ranked else []
        for k in ranked[1:]:
            top = ranges[groups[-1][0]]
            if len(groups) < MAX_SCALE_PANELS and top > 0 and ranges[k] * SCALE_GAP < top:
                groups.append([k])
            else:
                groups[-1].append(k)
        out += [(unit, sorted(g)) for g in groups]
    return out, sorted(still)


def _save(fig, path):
    path = Path(path)
    fmt = path.suffix[1:].lower() or "png"  # as savefig infers it from a file name
    if not path.suffix:
        path = path.with_suffix(".png")
    try:
        with atomic_output(path) as f:
            fig.savefig(f, format=fmt, dpi=90)
    finally:
        plt.close(fig)
