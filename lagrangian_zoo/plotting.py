"""Plots of trajectories (matplotlib, Agg backend: no display needed)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot_trajectory(traj, path=None):
    """Paper coordinates, inputs and energy against time; saved as PNG when ``path`` is given."""
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for k, name in enumerate(traj.coordinate_names):
        axes[0].plot(traj.t, traj.p[:, k], label=name)
    axes[0].set_ylabel("paper coordinates [rad, m]")
    axes[0].legend(loc="best")
    absent = set(getattr(traj, "absent", ()))
    if "u" in absent:
        axes[1].set_title("inputs u: not in the trajectory file", fontsize=9)
    else:
        for k, name in enumerate(traj.input_names):
            axes[1].plot(traj.t, traj.u[:, k], label=f"u ({name})")
    axes[1].set_ylabel("inputs [N m, N]")
    if traj.input_names and "u" not in absent:
        axes[1].legend(loc="best")
    axes[2].plot(traj.t, traj.energy - traj.energy[0], label="E(t) - E(0)")
    if absent & {"work_input", "work_friction", "work_external"}:
        axes[2].set_title("work: not in the trajectory file, so the energy balance is unknown", fontsize=9)
    else:
        axes[2].plot(traj.t, traj.work(), "--", label="work of inputs, friction, external forces")
    axes[2].set_ylabel("energy [J]")
    axes[2].set_xlabel("t [s]")
    axes[2].legend(loc="best")
    fig.suptitle(f"{traj.mechanism} / {traj.scenario} ({traj.integrator}, dt = {traj.dt:g} s)")
    fig.tight_layout()
    if path is not None:
        fig.savefig(Path(path), dpi=90)
        plt.close(fig)
    return fig
