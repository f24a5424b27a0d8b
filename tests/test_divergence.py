"""A diverging integration stops with an error naming the time, the step and the coordinates; the
trajectory up to there can be kept; a model with a singular mass matrix is refused at load."""
import numpy as np
import pinocchio as pin
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.cli import main
from lagrangian_zoo.constraints import LinearVelocityConstraint
from lagrangian_zoo.coordinates import JointCoordinateMap
from lagrangian_zoo.dynamics import mass_matrix
from lagrangian_zoo.errors import DivergenceError, ModelError
from lagrangian_zoo.forces import JointSpring
from lagrangian_zoo.simulate import MAX_SPEED, simulate
from lagrangian_zoo.spec import MechanismSpec
from lagrangian_zoo.trajectory import Trajectory

RK4_IMAGINARY_LIMIT = 2 * np.sqrt(2)  # classical RK4 is stable on the imaginary axis for |h w| <= 2 sqrt(2)


def _spring_plant(rotary, h_omega, dt):
    """A stiff spring on the pendulum joint whose fastest frequency w gives h w = h_omega."""
    q0, _ = rotary.to_model([0, 0, 0])
    Minv = np.linalg.inv(mass_matrix(rotary.model, rotary.model.createData(), q0))
    k = (h_omega / dt) ** 2 / Minv[2, 2]  # w^2 = k (M^-1)_33 for a spring on one joint (rank-one stiffness)
    return rotary.plant(friction=False, elements=[JointSpring("joint3", k)]), k


def test_stiff_spring_beyond_rk4_stability_diverges_with_time_step_and_joint(rotary):
    dt = 1e-3
    plant, k = _spring_plant(rotary, 2.0 * RK4_IMAGINARY_LIMIT / 2 * 1.4, dt)  # h w = 3.96 > 2.83
    q0, v0 = rotary.to_model([0, 0, 0.01])
    with pytest.raises(DivergenceError) as info:
        simulate(plant, q0, v0, 1.0, dt=dt)
    err = info.value
    msg = str(err)
    assert f"t = {err.t:.6g} s (step {err.step})" in msg and "joint3" in msg and "keep_partial" in msg
    assert "joint3" in err.coordinates
    # |R(3.96 i)| = 7.3 per step: from 0.01 rad to 1e6 rad/s takes some ten steps, not hundreds
    assert 3 <= err.step <= 30
    part = err.partial
    # kept: the samples before the failing step whose energy balance still held (here the start: RK4
    # gains energy from the first step on, 7.3x in amplitude per step)
    assert part["t"][-1] <= err.t and f"keeps the trajectory up to t = {part['t'][-1]:.6g} s" in msg
    assert np.all(np.isfinite(part["v"])) and np.abs(part["v"]).max() <= MAX_SPEED
    # well inside the stability limit (h w = 0.5) RK4 loses 1 - |R(0.5 i)|^400 = 4.3 % of the mode's
    # energy in 200 steps (|R|^2 = 0.99978 per step): within the 10 % balance limit, so integrated; at h w = 2
    # (|R| = 0.745: half the energy lost per step) it is stable but no solution: refused as well
    plant_ok, _ = _spring_plant(rotary, 0.5, dt)
    res = simulate(plant_ok, q0, v0, 0.2, dt=dt)
    assert np.all(np.isfinite(res["v"])) and abs(res["energy"][-1] / res["energy"][0] - 1) < 0.1
    plant_damped, _ = _spring_plant(rotary, 2.0, dt)
    with pytest.raises(DivergenceError, match="energy balance broke down"):
        simulate(plant_damped, q0, v0, 0.2, dt=dt)
    res = simulate(plant, q0, v0, 0.05, dt=dt, integrator="adaptive")
    assert abs(res["energy"] - res["energy"][0]).max() < 1e-6 * res["energy"][0]


def test_huge_torque_stops_and_keeps_the_good_part(rotary, tmp_path):
    plant = rotary.plant()
    q0, v0 = rotary.to_model([0, 0, 0])
    with pytest.raises(DivergenceError, match=r"diverged at t = .* s \(step \d+\).*joint\d \(v = -?[0-9.]+e\+0[6-9]\)"):
        simulate(plant, q0, v0, 1.0, inputs=[1e3, 0.0])
    part = simulate(plant, q0, v0, 1.0, inputs=[1e3, 0.0], keep_partial=True)
    assert "diverged at t" in part["diverged"] and "keep_partial=True" not in part["diverged"]
    assert 0 < part["t"][-1] < 1.0 and np.all(np.isfinite(part["q"]))
    assert np.abs(part["v"]).max() <= MAX_SPEED and len(part["t"]) == int(round(part["t"][-1] / 1e-3)) + 1
    # what is kept is a solution: its energy balance holds (work of the torque = energy change) to
    # within BALANCE_LIMIT of the energy scale; the samples where it did not were cut
    balance = np.abs(part["energy"] - part["energy"][0] - part["work_input"] - part["work_friction"]).max()
    T = [pin.computeKineticEnergy(rotary.model, rotary.model.createData(), q, v) for q, v in zip(part["q"], part["v"])]
    scale = max(T) + np.abs(part["energy"] - part["energy"][0]).max() + np.abs(part["work_input"]).max() \
        + np.abs(part["work_friction"]).max()
    assert balance <= 0.1 * scale
    # a smaller torque that never reaches the speed limit within 0.8 s but breaks the balance (RK4 at
    # 460 rad/s and dt = 1 ms): refused too, and not silently returned. (Past ~0.5 s the run is no
    # solution and round-off decides its path: one summation order reaches the speed limit by 0.88 s,
    # another not by 1 s; 0.8 s keeps the test on the balance check, whichever RK4 path runs.)
    with pytest.raises(DivergenceError, match=r"energy balance broke down"):
        simulate(plant, q0, v0, 0.8, inputs=[30.0, 0.0])
    ok = simulate(plant, q0, v0, 1.0, inputs=[30.0, 0.0], dt=1e-4)  # a 10x finer step resolves it:
    assert np.abs(ok["energy"] - ok["energy"][0] - ok["work_input"] - ok["work_friction"]).max() \
        < 1e-3 * np.abs(ok["work_input"]).max()  # 3e-4 of the 5e4 J of work (RK4 at ~0.05 rad per step)
    # immediately non-finite: 1e300 N m gives an infinite acceleration at the first step
    with pytest.raises(DivergenceError, match=r"step 0\).*joint1 \(v = (inf|nan)"):
        simulate(plant, q0, v0, 1.0, inputs=[1e300, 0.0])


_SLIDER_AND_SPINNER = """<robot name="slider_spinner">
  <link name="world_link"/>
  <joint name="slide" type="prismatic"><parent link="world_link"/><child link="block"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="block"><inertial><mass value="1"/>
    <inertia ixx="1e-2" iyy="1e-2" izz="1e-2" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="spin" type="revolute"><parent link="block"/><child link="rod"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="10"/></joint>
  <link name="rod"><inertial><mass value="0.1"/>
    <inertia ixx="1e-3" iyy="1e-3" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>
"""


def test_singular_constraint_system_names_the_coordinates():
    """M = diag(1, 0) (the rod has no inertia about its axis), the block held by A = [1, 0]: the
    KKT matrix [[M, A^T], [A, 0]] is singular, its null vector is the spin alone."""
    from lagrangian_zoo.plant import Plant
    model = pin.buildModelFromXML(_SLIDER_AND_SPINNER)
    plant = Plant(model, friction=False, constraints=[LinearVelocityConstraint([[1.0, 0.0]])])
    with pytest.raises(DivergenceError, match=r"t = 0 s \(step 0\).*singular: the motion of spin meets no") as info:
        simulate(plant, np.zeros(2), np.zeros(2), 0.1)
    assert info.value.coordinates == ("spin",) and len(info.value.partial["t"]) == 1  # the start only
    # dependent constraint rows are not singular motion: they are reduced (constraints.independent_rows)
    rotary = lz.load("rotary_pendulum")
    plant = rotary.plant(constraints=[LinearVelocityConstraint([[1.0, 0, 0], [2.0, 0, 0]])])
    q0, v0 = rotary.to_model([0, 0, 0.2])
    res = simulate(plant, q0, v0, 0.05)
    assert np.abs(res["v"][:, 0]).max() < 1e-12  # joint 1 held


def test_keep_partial_through_run_scenario_and_the_cli(capsys, tmp_path):
    opts = {"push_torque": 1e6, "push_time": 0.1, "t_final": 0.3}
    with pytest.raises(DivergenceError, match="joint3"):
        lz.run_scenario("rotary_pendulum", "swing_up_and_balance", options=opts)
    traj = lz.run_scenario("rotary_pendulum", "swing_up_and_balance", options=opts, keep_partial=True)
    assert 0.1 <= traj.t[-1] < 0.13 and "diverged" in traj.diverged
    back = Trajectory.load(traj.save(tmp_path / "p.npz"))
    assert back.diverged == traj.diverged
    argv = ["simulate", "rotary_pendulum", "--scenario", "swing_up_and_balance", "--option", "push_torque=1e6",
            "--option", "push_time=0.1", "--option", "t_final=0.3", "-o", str(tmp_path / "c.npz")]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "diverged at t = 0.1" in err and "joint3" in err
    assert not (tmp_path / "c.npz").exists()
    assert main(argv + ["--keep-partial"]) == 1
    err = capsys.readouterr().err
    assert "kept" in err and "joint3" in err
    kept = Trajectory.load(tmp_path / "c.npz")
    assert kept.t[-1] == pytest.approx(traj.t[-1]) and kept.diverged


_MASSLESS_AXIS = """<robot name="spinner">
  <link name="base"><inertial><mass value="1"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="spin" type="revolute"><parent link="base"/><child link="rod"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="10"/></joint>
  <link name="rod"><inertial><origin xyz="0 0 0.2"/><mass value="0.1"/>
    <inertia ixx="1e-3" iyy="1e-3" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>
"""


def test_singular_mass_matrix_is_refused_at_load(tmp_path):
    """A rod on the axis of its joint with no inertia about that axis: nothing resists spinning it
    (M = [0]); its inertia is allowed to be semi-definite by a variant, so only the new check stops it."""
    src = tmp_path / "spinner.urdf.xacro"
    src.write_text(_MASSLESS_AXIS)
    spec = MechanismSpec(name="spinner", title="t", paper="none", xacro=src, parameters=(),
                         coordinates=JointCoordinateMap(("th",), ("spin",)), actuated=("spin",), scenarios={},
                         default_scenario="", variant_allow={"consistent": frozenset({"rod"})})
    with pytest.raises(ModelError, match=r"mass matrix is singular at q = \[0.0\].*motion of spin meets no inertia"):
        lz.load(spec)
    # the same rod with an axial inertia loads, and its M is that inertia (parallel axes: COM on the axis)
    src.write_text(_MASSLESS_AXIS.replace('izz="0"', 'izz="2e-5"'))
    mech = lz.load(spec)
    assert mass_matrix(mech.model, mech.model.createData(), pin.neutral(mech.model))[0, 0] == pytest.approx(2e-5)
