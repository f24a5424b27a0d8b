"""Bad input gets a clear ZooError naming the bad value and what is allowed."""
import numpy as np
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.errors import (ModelError, ParameterError, StateError, TrajectoryFileError,
                                   UnknownNameError, ZooError)
from lagrangian_zoo.simulate import simulate
from lagrangian_zoo.trajectory import Trajectory
from lagrangian_zoo.urdf_build import build_urdf
from lagrangian_zoo.validation import check_inertia


def test_unknown_mechanism():
    with pytest.raises(UnknownNameError, match=r"unknown mechanism 'furuta'.*allowed: .*rotary_pendulum"):
        lz.load("furuta")


def test_unknown_parameter():
    with pytest.raises(UnknownNameError, match=r"'mass3'.*allowed: .*m3"):
        lz.load("rotary_pendulum", mass3=1.0)


@pytest.mark.parametrize("key,value,pattern", [
    ("m3", "abc", r"'m3': 'abc' is not a number"),
    ("m3", 0.0, r"'m3' = 0.0 kg is not physical; allowed: > 0"),
    ("m1", -1, r"'m1' = -1 kg is not physical"),
    ("L2", 0, r"'L2' = 0 m is not physical"),
    ("J3", float("nan"), r"'J3' = nan"),
    ("b1", -0.1, r"'b1' = -0.1 .* allowed: >= 0"),
    ("g", float("inf"), r"'g' = inf"),
])
def test_non_physical_parameters(key, value, pattern):
    with pytest.raises(ParameterError, match=pattern):
        lz.load("rotary_pendulum", **{key: value})


def test_inertia_violating_triangle_inequality_is_refused():
    # a pendulum of radius 0.5 m has axial inertia m r^2/2 = 5.1e-3 > 2 J3: no rigid body has it
    with pytest.raises(ModelError, match=r"link 'pendulum'.*triangle inequality"):
        lz.load("rotary_pendulum", r3=0.5)


def test_paper_variant_is_the_only_exception_to_the_triangle_inequality():
    mech = lz.load("rotary_pendulum", variant="paper_assumptions")
    I = np.array(mech.model.inertias[3].inertia)
    assert I[1, 1] == 0 and I[2, 2] == 0  # deliberately unphysical, named variant
    with pytest.raises(ModelError, match="positive semi-definite|positive definite"):
        check_inertia("pendulum", 0.041, np.diag([1e-3, 0, 0]))
    with pytest.raises(ModelError, match="mass 0.0 kg is not allowed"):
        check_inertia("x", 0.0, np.eye(3))
    with pytest.raises(ModelError, match="not symmetric"):
        check_inertia("x", 1.0, np.array([[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]))


def test_unknown_variant_and_scenario(rotary):
    with pytest.raises(UnknownNameError, match=r"unknown variant .* 'paper'.*allowed: consistent, paper_assumptions"):
        lz.load("rotary_pendulum", variant="paper")
    with pytest.raises(UnknownNameError, match=r"unknown scenario .* 'swing'.*allowed: .*paper_torque_test"):
        lz.run_scenario(rotary, "swing")


def test_malformed_xacro(tmp_path):
    bad = tmp_path / "bad.urdf.xacro"
    bad.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(ModelError, match=r"malformed xacro .*bad.urdf.xacro"):
        build_urdf(bad)
    bad.write_text("<robot name='x' xmlns:xacro='http://www.ros.org/wiki/xacro'><link name='${1/}'/></robot>")
    with pytest.raises(ModelError, match="xacro could not process"):
        build_urdf(bad)
    with pytest.raises(ModelError, match="xacro file not found"):
        build_urdf(tmp_path / "missing.xacro")


def test_bad_states(rotary):
    plant = rotary.plant()
    q0, v0 = rotary.to_model([0, 0, 0.1])
    with pytest.raises(StateError, match="velocity v has 2 entries; expected 3"):
        simulate(plant, q0, v0[:2], 1.0)
    with pytest.raises(StateError, match=r"configuration q has non-finite entries"):
        simulate(plant, np.full(6, np.nan), v0, 1.0)
    with pytest.raises(StateError, match="paper coordinates q1,q2,q3 has 2 entries"):
        rotary.to_model([0, 0])
    with pytest.raises(ZooError, match="t_final = -1"):
        simulate(plant, q0, v0, -1)
    with pytest.raises(ZooError, match="unknown integrator 'euler'"):
        simulate(plant, q0, v0, 1.0, integrator="euler")


def test_bad_trajectory_files(tmp_path):
    with pytest.raises(TrajectoryFileError, match="not found"):
        Trajectory.load(tmp_path / "none.npz")
    corrupt = tmp_path / "corrupt.npz"
    corrupt.write_bytes(b"PK\x03\x04 this is not a zip")
    with pytest.raises(TrajectoryFileError, match="not a readable .npz"):
        Trajectory.load(corrupt)
    partial = tmp_path / "partial.npz"
    np.savez(partial, t=np.arange(3.0))
    with pytest.raises(TrajectoryFileError, match=r"lacks required fields \['q', 'v'"):
        Trajectory.load(partial)


def test_parameter_relations_and_booleans():
    with pytest.raises(ParameterError, match=r"l3 must lie on the rod: 0 < l3 <= L3 \(L3 = 0.49, l3 = 2\)"):
        lz.load("rotary_pendulum", l3=2.0)
    with pytest.raises(ParameterError, match="'m3': True is not a number"):
        lz.load("rotary_pendulum", m3=True)


def test_configuration_off_the_manifold(rotary):
    plant = rotary.plant()
    with pytest.raises(StateError, match="not on the model's configuration manifold"):
        simulate(plant, np.zeros(6), [1.0, 0, 0], 0.1)
    with pytest.raises(StateError, match="velocity v has 2 entries"):
        plant.acceleration(rotary.to_model([0, 0, 0])[0], [0, 0], [0, 0])
    with pytest.raises(StateError, match="input u has 3 entries; this plant has 2"):
        plant.acceleration(*rotary.to_model([0, 0, 0]), [0, 0, 0])


def test_plain_inputs_are_accepted_or_refused_clearly(rotary):
    plant = rotary.plant()
    q0, v0 = rotary.to_model([0, 0, 0.2])
    const = simulate(plant, q0, v0, 0.05, inputs=[0.01, 0.0], dt=1e-3)
    assert np.all(const["u"] == [0.01, 0.0])
    law = simulate(plant, q0, v0, 0.05, inputs=lambda t, q, v: np.array([0.0, -0.01 * v[1]]), dt=1e-3)
    np.testing.assert_allclose(law["u"][:, 1], -0.01 * law["v"][:, 1], atol=1e-15)
    with pytest.raises(ZooError, match="inputs must be None, a vector of 2 numbers, a function"):
        simulate(plant, q0, v0, 0.05, inputs="push")
    with pytest.raises(StateError, match="constant input has 3 entries"):
        simulate(plant, q0, v0, 0.05, inputs=[1, 2, 3])


def test_sizes_that_would_exhaust_memory_are_refused(rotary):
    from lagrangian_zoo.crosscheck import run_check
    from lagrangian_zoo.inputs import ZeroOrderHold

    plant = rotary.plant()
    q0, v0 = rotary.to_model([0, 0, 0.2])
    with pytest.raises(ZooError, match=r"t_final / dt = 1e\+09 samples is more than 10,000,000"):
        simulate(plant, q0, v0, 1e9, dt=1.0)
    with pytest.raises(ZooError, match="lower the control rate"):
        simulate(plant, q0, v0, 10.0, inputs=ZeroOrderHold(lambda t, q, v: np.zeros(2), 1e-9), dt=1e-3)
    with pytest.raises(ZooError, match="must be an integer from 1 to 100,000"):
        run_check("rotary_pendulum", n_states=10**9)
    with pytest.raises(ZooError, match="t_final = '1' is not allowed; it must be a number of seconds"):
        simulate(plant, q0, v0, "1")


def test_scenario_option_of_the_wrong_kind(rotary):
    with pytest.raises(ZooError, match=r"scenario swing_up_and_balance does not accept rate='fast'"):
        lz.run_scenario(rotary, "swing_up_and_balance", options={"rate": "fast"})


# ------------------------------------------------------------------------------ issue 21: the remaining tracebacks
ONE_LINE_ERRORS = [
    # (argv, what the line must say): each was a traceback (or a silent wrong answer) before
    (["simulate", "twip_extender", "--scenario", "balance_recovery", "--option", "rate=0"],
     "with rate=0.0 fails (ZeroDivisionError"),
    (["simulate", "walking_leg", "--scenario", "swing", "--option", "duration=0"],
     "with duration=0.0 fails (ZeroDivisionError"),
    (["simulate", "rail_vehicle", "--set", "nu=1"], "'nu' = 1 is not allowed; allowed: 0 to 0.5"),
    (["simulate", "rail_vehicle", "--set", "nu=0.9"], "'nu' = 0.9 is not allowed"),
    (["simulate", "rail_vehicle", "--set", "nu=1.5"], "'nu' = 1.5 is not allowed"),
    (["simulate", "rail_vehicle", "--scenario", "lateral_kick", "--option", "offset=10"],
     "offset 10.0 m is not allowed; |offset| <= 0.01 m"),
    (["simulate", "rail_vehicle", "--scenario", "lateral_kick", "--option", "speed=1e9"],
     "'V' = 1e+09 m/s is not allowed; allowed: 0 to 200 m/s"),
    (["simulate", "twip", "--set", "r=1e300"], "parameter 'Iw' (wheel inertia about its axle (the slides' I_w)) "
                                               "cannot be derived from r = 1e+300"),
    (["simulate", "twip", "--set", "d=1e300"], "cannot be derived from d = 1e+300"),
    (["simulate", "twip", "--set", "l=1e300"], "cannot be derived from l = 1e+300"),
    (["simulate", "twip", "--set", "H=1e300"], "cannot be derived from H = 1e+300"),
    (["simulate", "twip_extender", "--set", "L2l=1e300"], "cannot be derived from L2l = 1e+300"),
    (["simulate", "rail_vehicle", "--set", "r0=1e300"], "cannot be derived from r0 = 1e+300"),
    (["simulate", "rail_vehicle", "--set", "R_rail=1e300"], "cannot be derived from R_rail = 1e+300"),
    (["ik", "walking_leg", "--target", "1e308,1e308,0.2"], "--target 1e308,1e308,0.2: the IK of walking_leg cannot"),
    (["controllability", "rotary_pendulum", "--seed", "-1"], "--seed -1 is not allowed; it must be a whole number"),
    (["critical-speed", "rail_vehicle", "--speeds", "5:10:2", "--plot", "{tmp}/d.txt"],
     "'txt' is not an image format"),
    (["critical-speed", "rail_vehicle", "--speeds", "-5:10:3"], "--speeds -5:10:3: need 0 <= LO < HI"),
    (["critical-speed", "rail_vehicle", "--speeds", "1:2:1000000"], "2 <= N <= 1000"),
    (["modes", "rotary_pendulum", "--animate", "1", "--amplitude", "1e300", "-o", "{tmp}/m.html"],
     "--amplitude 1e+300 is not allowed; it must be > 0 and at most 10"),
    (["simulate", "rotary_pendulum", "--option", "p0=1,,2"], "--option p0=1,,2: item 2 '' is not a number"),
    (["export", "rotary_pendulum", "-f", "mjcf", "-o", "{tmp}/x.urdf"], "the suffix .urdf names the other format"),
    (["replay", "/dev/zero", "-o", "{tmp}/r.html"], "/dev/zero is not a regular file"),
    (["urdf", "rotary_pendulum", "-o", "/dev/full"], "cannot write /dev/full: No space left on device"),
]


@pytest.mark.parametrize("argv,message", ONE_LINE_ERRORS, ids=[" ".join(a[:4]) for a, _ in ONE_LINE_ERRORS])
def test_issue21_inputs_end_with_exit_2_and_one_line(argv, message, tmp_path, capsys):
    from lagrangian_zoo.cli import main
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    if argv[0] == "simulate":
        argv += ["--t-final", "0.01", "-o", str(tmp_path / "x.npz")]
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert message in err, err
    assert "np.float64" not in err and not list(tmp_path.glob("*.npz")) and not list(tmp_path.glob("*.txt"))


def test_a_fifo_is_not_reported_missing(tmp_path):
    import os
    fifo = tmp_path / "t.npz"
    os.mkfifo(fifo)
    with pytest.raises(TrajectoryFileError, match="is not a regular file"):
        Trajectory.load(fifo)


def _resaved(tmp_path, traj, **fields):
    """A copy of ``traj``'s file with some arrays replaced (what an edited or forged file holds)."""
    src = traj.save(tmp_path / "orig.npz")
    with np.load(src, allow_pickle=False) as z:
        data = {k: z[k] for k in z.files}
    data.update(fields)
    out = tmp_path / "edited.npz"
    np.savez(out, **data)
    return out


def test_replay_checks_every_sample_and_its_size(tmp_path, capsys):
    """Replay checked only q[0]: a later configuration off the manifold was drawn distorted. Now every
    sample is checked (to 1e-6); t scaled by 1e300 (frames beyond any page) and r = 1e300 are one line."""
    from lagrangian_zoo.cli import main
    traj = lz.run_scenario("rotary_pendulum", "passive", t_final=0.05)
    q = traj.q.copy()
    q[30, :2] *= 1.01                       # a (cos, sin) pair of norm 1.01 at sample 30
    cases = [(dict(q=q), "configuration 30 (t = 0.03 s) is not on rotary_pendulum's configuration manifold"),
             (dict(t=traj.t * 1e300), "frames at 30 fps, more than 200,000")]
    for fields, message in cases:
        npz = _resaved(tmp_path, traj, **fields)
        capsys.readouterr()
        code = main(["replay", str(npz), "-o", str(tmp_path / "r.html")])
        err = capsys.readouterr().err
        assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err
    twip = lz.run_scenario("twip", t_final=0.01)
    import json
    params = json.dumps({**twip.params, "r": 1e300})
    npz = _resaved(tmp_path, twip, params=np.array(params))
    code = main(["replay", str(npz), "-o", str(tmp_path / "r.html")])
    err = capsys.readouterr().err
    assert code == 2 and "r = 1e+300" in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "r.html").exists()


@pytest.mark.parametrize("L2,L3", [(0.16, 0.16), (0.1, 0.111), (0.13, 0.16), (0.1, 0.19)])
def test_ik_reaches_the_exact_edge_of_its_workspace(L2, L3):
    """Targets at distance L2 + L3 (leg straight) and |L2 - L3| (folded) from the hip were refused
    with "distance 0.32 m is outside [0, 0.32] m" when cos q3 rounded past 1; now they solve, and
    Pinocchio's forward kinematics puts the foot on the target (1e-9 m: acos near +-1 amplifies the
    1e-16 round-off of cos q3 to ~1e-8 rad of q3, which moves the foot by ~L q3^2 ~ 1e-17 m)."""
    mech = lz.load("walking_leg", L2=L2, L3=L3)
    p = mech.params
    for d in (L2 + L3, abs(L2 - L3)):
        target = [0.0, 0.0, p["L1"] + p["L4"] + d]   # straight down the body's vertical, foot along it
        res = mech.spec.ik.solve(mech, target)
        assert res["fk_error_m"] < 1e-9, (d, res)
        assert abs(abs(res["coordinates"]["q3"]) - (0.0 if d == L2 + L3 else np.pi)) < 1e-6


def test_twip_yaw_inertia_follows_the_body_mass():
    """Jyaw was the fixed 0.00106 kg m^2, so m above ~0.65 kg broke the triangle inequality with the
    derived pitch and roll inertias. It is NXTway-GS's J_phi = M (W^2 + D^2) / 12 (Yamamoto 2008),
    0.00106 at M = 0.6, W = 0.14, D = 0.04."""
    assert lz.load("twip").params["Jyaw"] == pytest.approx(0.6 * (0.14 ** 2 + 0.04 ** 2) / 12, rel=1e-12)
    assert lz.load("twip").params["Jyaw"] == pytest.approx(0.00106, rel=1e-12)
    heavy = lz.load("twip", m=2.0)
    assert heavy.params["Jyaw"] == pytest.approx(2.0 * (0.14 ** 2 + 0.04 ** 2) / 12, rel=1e-12)


def test_huge_but_positive_moments_are_not_called_indefinite():
    with pytest.raises(ModelError) as info:
        check_inertia("pendulum", 1.0, np.diag([1e-3, 1e-3, 1e8]))
    assert "positive but span more than" in str(info.value) and "not positive definite" not in str(info.value)
    with pytest.raises(ModelError, match="are not positive definite"):
        check_inertia("pendulum", 1.0, np.diag([-1e-3, 1.0, 1.0]))


def test_stale_temporaries_are_removed_by_the_next_write(tmp_path):
    """A SIGKILL during a write leaves .<name>.<random>.tmp; the next write of that name removes those
    older than a day (a younger one may be another process's write under way)."""
    import os
    import time
    from lagrangian_zoo.atomic import stray_temporaries, write_text
    old, young, other = (tmp_path / ".x.urdf.abc.tmp", tmp_path / ".x.urdf.def.tmp", tmp_path / ".y.urdf.ghi.tmp")
    for p in (old, young, other):
        p.write_text("partial")
    for p in (old, other):
        os.utime(p, (time.time() - 2 * 86400,) * 2)
    write_text(tmp_path / "x.urdf", "<robot/>")
    assert stray_temporaries(tmp_path) == sorted([young, other])
    assert (tmp_path / "x.urdf").read_text() == "<robot/>"
