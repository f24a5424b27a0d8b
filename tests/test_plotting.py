"""The demo's trajectory plots (lagrangian_zoo.plotting): every axis carries one unit, and it is the
unit of what is drawn on it; a coordinate moving 10x less than another of its unit is not flattened
beside it; no empty panel; a coordinate left out as constant to round-off is named and really
does not move; legends outside the axes; matplotlib lays the figure out without warning.

The units compared against are the coordinate maps' (spec) and the joint types of the model
(prismatic: N, otherwise N m), not the plot's own grouping.
"""
import re
import warnings

import numpy as np
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.plotting import plot_trajectory
from lagrangian_zoo.trajectory import Trajectory

SHORT = {"t_final": 0.05}  # the plot's layout depends on which coordinates move, not on how long


def _units_of(label: str) -> list[str]:
    m = re.search(r"\[([^\]]*)\]", label)
    return [u.strip() for u in m.group(1).split(",")] if m else []


def _check(fig, traj, mech):
    import matplotlib.pyplot as plt
    coord_unit = dict(zip(mech.coordinates.names, mech.coordinates.units))
    model = mech.model
    input_unit = {}
    for j in mech.spec.actuated:
        short = model.joints[model.getJointId(j)].shortname()
        input_unit[f"u ({j})"] = "N" if short in ("JointModelPX", "JointModelPY", "JointModelPZ",
                                                   "JointModelPrismaticUnaligned") else "N m"
    shown = []
    for ax in fig.axes:
        units = _units_of(ax.get_ylabel())
        assert len(units) == 1, f"{traj.mechanism}: axis {ax.get_ylabel()!r} has {len(units)} units"
        lines = [ln.get_label() for ln in ax.get_lines()]
        assert lines, f"{traj.mechanism}: empty panel {ax.get_ylabel()!r}"
        for label in lines:
            label = label.split(" - ")[0]  # "z1 - z1(0)": drawn relative to its start
            expected = coord_unit.get(label) or input_unit.get(label) or ("J" if "E(" in label or "work" in label
                                                                          else None)
            assert expected == units[0], (traj.mechanism, label, ax.get_ylabel())
        leg = ax.get_legend()
        assert leg is not None and leg.get_bbox_to_anchor().x0 >= ax.get_window_extent().x1 - 1e-6, \
            f"{traj.mechanism}: legend of {ax.get_ylabel()!r} not outside the axes"
        shown += [ln.split(" - ")[0] for ln in lines]
    note = fig.get_supxlabel().replace("\n", " ")
    still = set(re.findall(r"[\w\[\]]+", note.split("not drawn:", 1)[1])) if "not drawn:" in note else set()
    assert set(traj.coordinate_names) <= set(shown) | still
    for name in still:  # named as not moving: it really does not (relative to its unit's largest motion)
        k = traj.coordinate_names.index(name)
        same = [j for j, u in enumerate(mech.coordinates.units) if u == mech.coordinates.units[k]]
        top = max(np.ptp(traj.p[:, j]) for j in same)
        assert np.ptp(traj.p[:, k]) <= max(1e-12, 1e-9 * top), (name, np.ptp(traj.p[:, k]), top)
    plt.close(fig)


@pytest.mark.parametrize("name", lz.list_mechanisms())
def test_demo_plot_has_one_unit_per_axis(name, tmp_path):
    mech = lz.load(name)
    sc = (mech.spec.demo_scenarios or (mech.spec.default_scenario,))[0]
    traj = lz.run_scenario(mech, sc, options=SHORT) if "t_final" in _options(mech, sc) else lz.run_scenario(mech, sc)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # e.g. "Tight layout not applied"
        fig = plot_trajectory(traj, mech=mech)
        fig.canvas.draw()
        fig.savefig(tmp_path / "p.png")
    _check(fig, traj, mech)


def _options(mech, scenario):
    import inspect
    return inspect.signature(mech.spec.scenarios[scenario]).parameters


def test_a_small_motion_is_not_flattened_by_a_large_one():
    """Two angles, one turning 30 rad and one tilting 0.1 rad: separate panels, the small one's axis
    spans its own motion (not 30 rad)."""
    mech = lz.load("twip_extender")
    t = np.linspace(0, 1, 50)
    n = len(mech.coordinates.names)
    p = np.zeros((len(t), n))
    big, small = 0, 2  # deltaL [rad], theta1 [rad]
    assert mech.coordinates.units[big] == mech.coordinates.units[small] == "rad"
    p[:, big] = 30 * t
    p[:, small] = 0.1 * np.sin(6 * t)
    traj = Trajectory(t=t, q=np.zeros((len(t), mech.model.nq)), v=np.zeros((len(t), mech.model.nv)),
                      u=np.zeros((len(t), len(mech.spec.actuated))), tau=np.zeros((len(t), mech.model.nv)),
                      energy=np.zeros(len(t)), work_input=np.zeros(len(t)), work_friction=np.zeros(len(t)),
                      work_external=np.zeros(len(t)), p=p, pd=np.zeros_like(p),
                      joint_names=list(mech.model.names[1:]), coordinate_names=list(mech.coordinates.names),
                      input_names=list(mech.spec.actuated), mechanism=mech.name, variant="consistent",
                      scenario="synthetic", integrator="rk4", dt=float(t[1]), params=dict(mech.params))
    fig = plot_trajectory(traj, mech=mech)
    axis_of = {ln.get_label(): ax for ax in fig.axes for ln in ax.get_lines()}
    names = mech.coordinates.names
    assert axis_of[names[big]] is not axis_of[names[small]]
    lo, hi = axis_of[names[small]].get_ylim()
    assert hi - lo < 1.0, (lo, hi)
    _check(fig, traj, mech)


def test_sweep_plot_axes_carry_units(tmp_path, monkeypatch):
    """A sweep's plot labels its axes with units: a parameter's from the spec, a coordinate's for
    the final values, s for the settling time (issue 22: the axes said only 'cv' and the metric)."""
    import matplotlib.pyplot as plt

    from lagrangian_zoo.mechanisms import get
    from lagrangian_zoo.sweep import SweepResult
    spec = get("twip_extender")
    cv_unit = next(p.unit for p in spec.parameters if p.name == "cv")
    theta_unit = dict(zip(spec.coordinates.names, spec.coordinates.units))["theta1"]
    rows = [{"run": k, "cv": 0.1 * k, "final_theta1": 0.01 * k, "settle_time": 1.0 + k} for k in range(3)]
    figures = []
    monkeypatch.setattr(plt, "close", lambda fig=None: figures.append(fig))  # keep the figure to read it
    for metric, unit in (("final_theta1", theta_unit), ("settle_time", "s")):
        SweepResult("twip_extender", "balance_recovery", ["cv"], rows, grid=True).plot(tmp_path / "s.png", metric)
        ax = figures[-1].axes[0]
        assert ax.get_xlabel() == f"cv [{cv_unit}]" and ax.get_ylabel() == f"{metric} [{unit}]"
    monkeypatch.undo()
    for fig in figures:
        plt.close(fig)
