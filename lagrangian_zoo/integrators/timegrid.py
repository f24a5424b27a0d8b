"""The time grid of a run: recording samples, step ends (every breakpoint included) and the held
input segment each step starts in. Shared by ``simulate`` and ``batch`` so both step at the same times."""
from __future__ import annotations

import numpy as np

TIME_EPS = 1e-12  # [s] times closer than this are the same instant (round-off of k * dt sums)


def time_grid(t_final, dt, breaks):
    """(recording grid, step ends including every breakpoint, mask of step ends on the grid)."""
    n = int(round(t_final / dt))
    grid = np.arange(n + 1) * dt
    if abs(grid[-1] - t_final) > TIME_EPS * max(1.0, t_final):
        grid = np.append(grid[grid < t_final - TIME_EPS], t_final)
    allt = np.union1d(grid, np.asarray(breaks, dtype=float))
    steps = allt[np.concatenate([[True], np.diff(allt) > TIME_EPS])]
    nearest = np.clip(np.searchsorted(grid, steps), 1, len(grid) - 1)
    on_grid = np.minimum(np.abs(grid[nearest] - steps), np.abs(grid[nearest - 1] - steps)) <= TIME_EPS
    return grid, steps, on_grid


def segment_index(times, input_breaks):
    """The index of the held input segment (0 before the first breakpoint) each time starts in."""
    return np.searchsorted(np.array([0.0] + list(input_breaks)), np.asarray(times) + TIME_EPS, side="right") - 1


def segment_end(segment, k) -> int:
    """The step index where the held input segment of step k ends (the next segment's first step,
    or the last index of the grid)."""
    n = len(segment)
    k_end = k + 1
    while k_end < n - 1 and segment[k_end] == segment[k]:
        k_end += 1
    return k_end


def segment_bounds(t_final, step_breaks, input_breaks):
    """(bounds, segment of each bound): the adaptive integrator solves [bounds[s], bounds[s + 1]]
    one at a time, so that no step jumps an input switch or a force element's breakpoint."""
    bounds = np.concatenate([[0.0], step_breaks, [t_final]])
    return bounds, segment_index(bounds, input_breaks)


def samples_in(grid, ta, tb, last):
    """The recording times of the segment [ta, tb) ([ta, tb] for the last segment)."""
    return grid[(grid >= ta - TIME_EPS) & (last | (grid < tb - TIME_EPS))]
