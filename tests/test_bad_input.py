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
