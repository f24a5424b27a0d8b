"""Generic pieces moved out of a mechanism into the core (issue 23), each against an independent value:
min_jerk (control.references) against the closed form at a hand-computed point, PIDCascade
(control.pid_cascade) against hand steps and a hand-built closed loop, the study machinery
(parameter_study) on a toy grid, and symbolic.state_namespace against hand-built sympy."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from lagrangian_zoo.control import PID
from lagrangian_zoo.control.pid_cascade import PIDCascade
from lagrangian_zoo.control.references import min_jerk, min_jerk_step
from lagrangian_zoo.errors import ModelError, ZooError
from lagrangian_zoo.parameter_study import Axis, Panel, markdown_table, plot_panels, run_axes
from lagrangian_zoo.symbolic import parse, state_namespace


# ---------------------------------------------------------------------------------------------
# min_jerk
# ---------------------------------------------------------------------------------------------

def test_min_jerk_at_a_hand_computed_point_and_at_rest_outside_the_move():
    """From x0 = 2 at t0 = 1 to x1 = 6 at t1 = 3 (T = 2), at t = 1.5 (s = 1/4):
    10/64 - 15/256 + 6/1024 = 0.103515625, so x = 2 + 4 * 0.103515625 = 2.4140625; the rate
    (30/16 - 60/64 + 30/256) * 4 / 2 = 2.109375. Binary fractions: exact up to round-off (1e-15)."""
    x, xd = min_jerk(1.5, 1.0, 3.0, 2.0, 6.0)
    assert x == pytest.approx(2.4140625, abs=1e-15)
    assert xd == pytest.approx(2.109375, abs=1e-15)
    assert min_jerk(2.0, 1.0, 3.0, 2.0, 6.0) == pytest.approx((4.0, 3.75), abs=1e-15)   # midway: 15/8 * 4/2
    assert min_jerk(0.5, 1.0, 3.0, 2.0, 6.0) == (2.0, 0.0)
    assert min_jerk(3.5, 1.0, 3.0, 2.0, 6.0) == (6.0, 0.0)


def test_min_jerk_step_acceleration_at_a_hand_computed_point():
    """The unit step over [1, 3] (T = 2) at t = 1.5 (s = 1/4): s = 0.103515625, s' = 1.0546875 / 2,
    s'' = (60/4 - 180/16 + 120/64) / 4 = 5.625 / 4 = 1.40625 (binary fractions: round-off, 1e-15);
    before and after the move it rests at 0 and 1 with no rate or acceleration."""
    s, sd, sdd = min_jerk_step(1.5, 1.0, 3.0)
    assert (s, sd, sdd) == pytest.approx((0.103515625, 0.52734375, 1.40625), abs=1e-15)
    assert min_jerk_step(0.5, 1.0, 3.0) == (0.0, 0.0, 0.0)
    assert min_jerk_step(3.5, 1.0, 3.0) == (1.0, 0.0, 0.0)


def test_min_jerk_rate_is_the_derivative_and_ends_are_smooth():
    """x' against central differences of x (h = 1e-5: error ~ h^2 x''' ~ 1e-9, tolerance 1e-8), and
    the move starts and ends at rest with zero acceleration: x' = O(dt^2) at dt = 1e-3 after t0 and
    before t1 (30 s^2 dx / T: 3e-5 here; tolerance 1e-4)."""
    h = 1e-5
    for t in (1.2, 1.9, 2.7):
        num = (min_jerk(t + h, 1.0, 3.0, 2.0, 6.0)[0] - min_jerk(t - h, 1.0, 3.0, 2.0, 6.0)[0]) / (2 * h)
        assert min_jerk(t, 1.0, 3.0, 2.0, 6.0)[1] == pytest.approx(num, abs=1e-8)
    for t in (1.001, 2.999):
        assert abs(min_jerk(t, 1.0, 3.0, 2.0, 6.0)[1]) < 1e-4
    assert min_jerk(1.0 + 1e-9, 1.0, 3.0, 2.0, 6.0)[0] == pytest.approx(2.0, abs=1e-12)
    assert min_jerk(3.0 - 1e-9, 1.0, 3.0, 2.0, 6.0)[0] == pytest.approx(6.0, abs=1e-12)


# ---------------------------------------------------------------------------------------------
# PIDCascade
# ---------------------------------------------------------------------------------------------

def test_one_loop_cascade_by_hand():
    """One loop kp = 2, ki = 0.5, kd = 0.1, y = d, output 3 y + 1. Step 1 (t = 0, d = 0.3,
    d' = -0.2): e = -0.3, e' = 0.2, PID = -0.6 + 0.02 = -0.58, u = -0.74. Step 2 (t = 0.01, d = 0.25,
    d' = -0.1): the integral over the interval with the previous error (no saturation: no
    tracking), I = 0.01 * 0.5 * (-0.3) = -0.0015, PID = -0.5 - 0.0015 + 0.01 = -0.4915,
    u = -0.4745. Round-off only: 1e-14."""
    c = PIDCascade(PID(kp=2.0, ki=0.5, kd=0.1, limits=[10.0]), outputs=[[1.0]], output_map=[[3.0]], offset=[1.0])
    assert c.step(0.0, [0.3], [-0.2]) == pytest.approx([-0.74], abs=1e-14)
    assert c.step(0.01, [0.25], [-0.1]) == pytest.approx([-0.4745], abs=1e-14)
    c.reset()
    assert c.step(0.0, [0.3], [-0.2]) == pytest.approx([-0.74], abs=1e-14)


def test_two_level_cascade_errors_by_hand():
    """State (x, theta); the inner loop on theta reversed (s = -1), its setpoint from an outer PD loop
    on x: r = -(kc x + kcv x'), e = theta - r = theta + kc x + kcv x', e' = theta' + kc x' (the
    setpoint's rate keeps its proportional part). kc = 0.5, kcv = 0.25 at x = 0.2, x' = -0.4,
    theta = 0.1, theta' = 0.3: e = 0.1 + 0.1 - 0.1 = 0.1, e' = 0.3 - 0.2 = 0.1; a second loop on x
    (s = +1): e = -0.2, e' = 0.4. Output with kp = (4, 1), kd = (2, 0): u = (0.6, -0.2)."""
    c = PIDCascade(PID(kp=[4.0, 1.0], kd=[2.0, 0.0]), outputs=[[0, 1], [1, 0]], signs=[-1, 1],
                   outer=[[1.0, 0.0]], outer_kp=[[0.5], [0.0]], outer_kd=[[0.25], [0.0]])
    e, rate = c.errors([0.2, 0.1], [-0.4, 0.3])
    assert e == pytest.approx([0.1, -0.2], abs=1e-15)
    assert rate == pytest.approx([0.1, 0.4], abs=1e-15)
    assert c.step(0.0, [0.2, 0.1], [-0.4, 0.3]) == pytest.approx([0.6, -0.2], abs=1e-14)


def test_cascade_feedback_matrix_is_the_jacobian_of_its_output():
    """F against central differences of the (linear, unsaturated, fresh) output: u = -F x. A linear
    map: the differences are exact up to round-off of |u| ~ 10 over h = 1e-3 (tolerance 1e-10)."""
    rng = np.random.default_rng(3)

    def cascade():
        return PIDCascade(PID(kp=rng_kp, kd=rng_kd), outputs=C, signs=[1, -1, 1], outer=Co, outer_kp=P,
                          outer_kd=D, output_map=M, offset=[0.5, -1.0])

    rng_kp, rng_kd = rng.uniform(0.5, 3, 3), rng.uniform(0.1, 1, 3)
    C, Co = rng.normal(size=(3, 4)), rng.normal(size=(2, 4))
    P, D, M = rng.normal(size=(3, 2)), rng.normal(size=(3, 2)), rng.normal(size=(2, 3))
    F = cascade().feedback_matrix()
    h = 1e-3
    for k in range(8):
        e = np.zeros(8)
        e[k] = h
        up, um = (cascade().step(0.0, x[:4], x[4:]) for x in (e, -e))
        assert -(up - um) / (2 * h) == pytest.approx(F[:, k], abs=1e-10)


def test_cascade_closed_loop_of_a_double_integrator_by_hand():
    """x'' = u under a PID on x (kp, ki, kd): u = -kp x - kd x' + ki z, z' = -x, so
    A_cl = [[0, 1, 0], [-kp, -kd, ki], [-1, 0, 0]]; without ki no integrator state. Exact."""
    A, B = np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]])
    c = PIDCascade(PID(kp=3.0, ki=2.0, kd=0.7), outputs=[[1.0]])
    assert np.array_equal(c.closed_loop(A, B), [[0, 1, 0], [-3.0, -0.7, 2.0], [-1.0, 0, 0]])
    c = PIDCascade(PID(kp=3.0, kd=0.7), outputs=[[1.0]])
    assert np.array_equal(c.closed_loop(A, B), [[0, 1], [-3.0, -0.7]])


def test_cascade_rejects_bad_wiring():
    with pytest.raises(ZooError, match=r"signs \[1.0, 0.5\] not allowed; each must be \+1 or -1"):
        PIDCascade(PID(kp=[1.0, 1.0]), outputs=np.eye(2), signs=[1, 0.5])
    with pytest.raises(ZooError, match="outputs has 1 rows; the PID has 2 loops"):
        PIDCascade(PID(kp=[1.0, 1.0]), outputs=[[1.0, 0.0]])
    with pytest.raises(ZooError, match=r"outer_kp has shape \(1, 1\); it must be \(2, 1\)"):
        PIDCascade(PID(kp=[1.0, 1.0]), outputs=np.eye(2), outer=[[1.0, 0.0]], outer_kp=[[1.0]])


# ---------------------------------------------------------------------------------------------
# parameter_study
# ---------------------------------------------------------------------------------------------

def _toy_point(item):
    """A study point at module level (run_many may send it to a process)."""
    return {"a": item["a"], "b": item["b"], "f": item["a"] ** 2 + item["b"]}


def test_study_axes_and_table_on_a_toy_grid():
    """Two axes: a over (1, 2) with b = 10, then b over (0.5,) with a = 3: f = a^2 + b by hand."""
    study = run_axes(_toy_point, [Axis("a", (1, 2), {"b": 10.0}), Axis("b", (0.5,), {"a": 3.0}),
                                  Axis("c", ())])
    assert study == {"a": [{"a": 1.0, "b": 10.0, "f": 11.0}, {"a": 2.0, "b": 10.0, "f": 14.0}],
                     "b": [{"a": 3.0, "b": 0.5, "f": 9.5}], "c": []}
    table = markdown_table(study["a"], [("a", lambda r: f"{r['a']:g}"), ("f [-]", lambda r: f"{r['f']:.1f}")])
    assert table == "| a | f [-] |\n|---|---|\n| 1 | 11.0 |\n| 2 | 14.0 |"
    with pytest.raises(ZooError, match=r"study axes \['a', 'a'\] name a key twice"):
        run_axes(_toy_point, [Axis("a", (1,)), Axis("a", (2,))])


def test_study_plot_writes_the_panels(tmp_path):
    """Two panels with the curves given (their data read back from the figure); a PNG file."""
    fig = plot_panels([Panel("x", "y", "one", [([0, 1], [2, 3], "o-", "c1")], zero_line=True),
                       Panel("x", "z", "two", [([0, 1, 2], [5, 4, 3], "s-", "c2")])], tmp_path / "s.png")
    a, b = fig.axes
    assert a.get_title() == "one" and b.get_ylabel() == "z"
    assert list(a.lines[0].get_ydata()) == [2, 3] and list(b.lines[0].get_ydata()) == [5, 4, 3]
    assert list(a.lines[1].get_ydata()) == [0.0, 0.0]   # the zero line
    assert (tmp_path / "s.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# ---------------------------------------------------------------------------------------------
# symbolic.state_namespace
# ---------------------------------------------------------------------------------------------

def test_state_namespace_names_and_parsing():
    """Parameters, q, "d" + q, "dd" + q and extra names, all real; a formula parses to the
    hand-built sympy expression; an unknown name is a ModelError."""
    ns = state_namespace(("m", "k"), ("x", "theta"), ("F",))
    assert list(ns) == ["m", "k", "x", "theta", "dx", "dtheta", "ddx", "ddtheta", "F"]
    assert all(s.is_real for s in ns.values())
    m, k, x, ddx, F, th = (sp.Symbol(n, real=True) for n in ("m", "k", "x", "ddx", "F", "theta"))
    assert sp.simplify(parse("m*ddx + k*x*cos(theta) - F", ns) - (m * ddx + k * x * sp.cos(th) - F)) == 0
    with pytest.raises(ModelError, match="unknown name"):
        parse("m*y", ns)
