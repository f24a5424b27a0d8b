"""Paper-coordinate maps with signs, relative angles and offsets round-trip through Pinocchio."""
import numpy as np
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.coordinates import JointCoordinateMap

# absolute angles p = (a1, a2) of two links vs URDF relative joints: theta1 = a1 + pi/2 (zero
# offset), theta2 = a2 - a1 (relative angle); joints continuous (cos, sin) in the rotary model
S = np.array([[1.0, 0.0], [-1.0, 1.0]])
C = np.array([np.pi / 2, 0.0])


@pytest.fixture(scope="module")
def model():
    return lz.load("rotary_pendulum").model


def test_round_trip_with_signs_and_offsets(model):
    cmap = JointCoordinateMap(("a1", "a2"), ("joint1", "joint2"), S=S, offset=C)
    p, pd = np.array([0.4, -0.9]), np.array([1.5, -2.0])
    q, v = cmap.to_model(model, p, pd)
    # by hand: joint1 angle 0.4 + pi/2, joint2 angle -1.3
    np.testing.assert_allclose(q[:4], [np.cos(0.4 + np.pi / 2), np.sin(0.4 + np.pi / 2), np.cos(-1.3), np.sin(-1.3)],
                               atol=1e-15)
    np.testing.assert_allclose(v[:2], [1.5, -3.5], atol=1e-15)
    p2, pd2 = cmap.from_model(model, q, v)
    np.testing.assert_allclose(p2, p, atol=1e-15)
    np.testing.assert_allclose(pd2, pd, atol=1e-15)
    np.testing.assert_allclose(cmap.jacobian(model)[:2], S)


def test_trajectory_unwraps_continuous_angles(model):
    """A ramp of a1 through several turns comes back as the ramp, not wrapped to (-pi, pi]."""
    cmap = JointCoordinateMap(("a1", "a2"), ("joint1", "joint2"), S=S, offset=C)
    t = np.linspace(0, 1, 400)
    P = np.column_stack([12.0 * t, -3.0 * t])
    PD = np.column_stack([np.full_like(t, 12.0), np.full_like(t, -3.0)])
    QV = [cmap.to_model(model, p, pd) for p, pd in zip(P, PD)]
    P2, PD2 = cmap.from_trajectory(model, np.array([x[0] for x in QV]), np.array([x[1] for x in QV]))
    np.testing.assert_allclose(P2, P, atol=1e-12)
    np.testing.assert_allclose(PD2, PD, atol=1e-12)


def test_paper_test_angles_are_continuous(torque_test):
    """q1 spins through ~5 turns in the torque test: p must be continuous and integrate pd."""
    tr = torque_test
    assert np.abs(np.diff(tr.p, axis=0)).max() < 0.1          # no 2 pi jumps (max rate 45 rad/s * 1 ms)
    steps = 0.5 * (tr.pd[1:] + tr.pd[:-1]) * np.diff(tr.t)[:, None]
    integral = np.vstack([np.zeros((1, 3)), np.cumsum(steps, axis=0)])
    # trapezoid error <= T dt^2 max|p'''| / 12 (|q2'''| reaches 4e5 rad/s^3 at the torque switch):
    # 1.7e-4 rad measured; 1e-3 still tells any 2 pi wrap apart
    np.testing.assert_allclose(tr.p - tr.p[0], integral, atol=1e-3)
    assert tr.p[-1, 0] > 30.0


def test_unwrap_with_times_counts_fast_turns(model):
    """A joint turning 4 rad between samples (more than pi): numpy's unwrap would count it as
    4 - 2 pi; with the sample times the velocity-predicted turn is kept."""
    cmap = JointCoordinateMap(("q1", "q2"), ("joint1", "joint2"))
    t = np.arange(6) * 0.1
    P = np.column_stack([40.0 * t, 0.0 * t])       # 40 rad/s, 4 rad per sample
    PD = np.column_stack([np.full_like(t, 40.0), 0.0 * t])
    QV = [cmap.to_model(model, p, pd) for p, pd in zip(P, PD)]
    Q, V = np.array([x[0] for x in QV]), np.array([x[1] for x in QV])
    np.testing.assert_allclose(cmap.from_trajectory(model, Q, V, t)[0], P, atol=1e-12)
    assert not np.allclose(cmap.from_trajectory(model, Q, V)[0], P)  # the time-blind unwrap aliases
