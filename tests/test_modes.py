"""Generic modal analysis (lagrangian_zoo.modes): a hand-checkable 2-mass chain, symmetry, step
independence, and the CLI.

Toy: two carts on x rails, world -k- cart1 -k- cart2 (fixed-free chain), masses m1 = m2 = m, a damper
c on the first spring. By hand: M = m I, K = k [[2, -1], [-1, 1]], C = c [[1, 0], [0, 0]]; undamped
w^2 = (3 -+ sqrt 5)/2 k/m. Finite differences of linear forces are exact up to round-off
(~eps |F| / h with |F| ~ k h: ~1e-10 relative), so 1e-8 relative is the tolerance.
"""
import json
import math

import numpy as np
import pinocchio as pin
import pytest

from lagrangian_zoo import modes as M
from lagrangian_zoo.cli import main
from lagrangian_zoo.forces import Bushing
from lagrangian_zoo.plant import Plant

URDF = """<robot name="chain">
  <link name="world"/>
  <link name="cart1"><inertial><mass value="{m}"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="cart2"><inertial><mass value="{m}"/>
    <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="anchor"/>
  <joint name="anchor_fixed" type="fixed"><parent link="world"/><child link="anchor"/><origin xyz="0 0 0"/></joint>
  <joint name="x1" type="prismatic"><parent link="world"/><child link="cart1"/><origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="x2" type="prismatic"><parent link="world"/><child link="cart2"/><origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""
m, k, c = 3.0, 200.0, 4.0


def _chain():
    model = pin.buildModelFromXML(URDF.format(m=m))
    # frames: cart1's origin and cart2's origin; the springs act along x (bushings with k along x)
    els = [Bushing("anchor", "cart1", k=(k, 0, 0), c=(c, 0, 0)), Bushing("cart1", "cart2", k=(k, 0, 0))]
    return model, Plant(model, B=np.zeros((2, 0)), elements=els)


def test_two_mass_chain_by_hand():
    model, plant = _chain()
    q = M.static_equilibrium(plant, pin.neutral(model))
    system = M.second_order(plant, q)
    np.testing.assert_allclose(system.M, m * np.eye(2), rtol=1e-12)
    np.testing.assert_allclose(system.K, k * np.array([[2, -1], [-1, 1]]), rtol=1e-8)
    np.testing.assert_allclose(system.C, c * np.array([[1, 0], [0, 0]]), rtol=1e-8, atol=1e-8 * c)
    f = np.sort(system.undamped_frequencies())
    hand = np.sqrt(np.array([(3 - math.sqrt(5)) / 2, (3 + math.sqrt(5)) / 2]) * k / m) / (2 * math.pi)
    np.testing.assert_allclose(f, hand, rtol=1e-8)
    # damped: eigenvalues of the hand-built first-order system
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-k / m * np.array([[2, -1], [-1, 1]]), -c / m * np.array([[1, 0], [0, 0]])]])
    s = np.linalg.eigvals(A)
    s = s[s.imag > 0]
    modes = M.modes(system, M.coordinate_labels(model))
    assert [md.body for md in modes] == ["cart2", "cart1"]  # the slow mode moves the free end most
    for md in modes:
        z = s[np.argmin(np.abs(s - md.eigenvalue))]
        assert md.frequency_hz == pytest.approx(abs(z) / (2 * math.pi), rel=1e-8)
        assert md.damping_ratio == pytest.approx(-z.real / abs(z), rel=1e-7)
        assert md.direction == "translation x"


def test_rail_vehicle_matrices_symmetric_and_step_independent():
    import lagrangian_zoo as lz
    mech = lz.load("rail_vehicle", V=0.0)  # standing: no creep, all forces conservative or dampers
    plant = mech.plant()
    q = M.static_equilibrium(plant, pin.neutral(mech.model))
    s1 = M.second_order(plant, q, h=1e-6)
    s2 = M.second_order(plant, q, h=1e-5)
    # K: Hessian of the potential at an equilibrium; FD round-off ~eps |F| / h ~ 1e-10 of |K|
    assert np.max(np.abs(s1.K - s1.K.T)) < 1e-8 * np.max(np.abs(s1.K))
    assert np.max(np.abs(s1.C - s1.C.T)) < 1e-8 * np.max(np.abs(s1.C))
    np.testing.assert_array_equal(s1.M, s1.M.T)
    w2 = np.linalg.eigvalsh(np.linalg.solve(np.linalg.cholesky(s1.M), np.linalg.solve(np.linalg.cholesky(s1.M),
                                                                                     0.5 * (s1.K + s1.K.T)).T))
    # standing on the rails nothing holds the vehicle sideways or in yaw: two zero modes; the rest > 0
    assert np.sum(w2 < -1e-6 * w2.max()) == 0
    f1, f2 = np.sort(s1.undamped_frequencies()), np.sort(s2.undamped_frequencies())
    assert np.all(np.isreal(f1))
    # step change 1e-6 -> 1e-5: truncation of linear-ish forces ~h^2, so frequencies above 0.1 Hz agree
    big = f1 > 0.1
    np.testing.assert_allclose(f1[big], f2[big], rtol=1e-6)


def test_cli_modes_json_and_animation(tmp_path, capsys):
    assert main(["modes", "rail_vehicle", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    modes = out["modes"]
    assert {"frequency_hz", "damping_ratio", "body", "direction", "shape"} <= set(modes[0])
    # the car body's vertical (bounce) mode: sqrt(k/m) of the secondary and primary springs in series
    # carrying the car body and bolsters: 4 kz_s in series with 8 kz_p (the bogies are light), by hand
    kz = 1 / (1 / (4 * 430e3) + 1 / (8 * 1.22e6))
    f_hand = math.sqrt(kz / (32000 + 2 * 600)) / (2 * math.pi)
    bounce = [md for md in modes if md["body"] == "car_body" and md["direction"] == "vertical"]
    assert len(bounce) == 1 and bounce[0]["frequency_hz"] == pytest.approx(f_hand, rel=0.05)
    page = tmp_path / "mode.html"
    k = modes.index(bounce[0]) + 1
    assert main(["modes", "rail_vehicle", "--animate", str(k), "-o", str(page)]) == 0
    assert page.stat().st_size > 100_000 and "scene_rail_L" not in capsys.readouterr().err
    assert main(["modes", "rail_vehicle", "--animate", "999", "-o", str(page)]) == 2


def test_modes_of_rotary_pendulum_hanging():
    """Another mechanism (generic command): the hanging pendulum swings at w^2 = m3 g l3 / S, S the
    pendulum's inertia with the arms free to recoil (Schur complement of the mass matrix, by hand);
    the arms' two free rotations are zero modes (a double zero eigenvalue each)."""
    import lagrangian_zoo as lz
    mech = lz.load("rotary_pendulum")
    system, modes = M.modal_analysis(mech, at="hanging", friction=False)
    Mm = system.M
    S = Mm[2, 2] - Mm[2, :2] @ np.linalg.solve(Mm[:2, :2], Mm[:2, 2])
    p = mech.params
    f_hand = math.sqrt(p["m3"] * p["g"] * p["l3"] / S) / (2 * math.pi)
    moving = [md for md in modes if md.frequency_hz > 0]
    assert len(modes) - len(moving) == 4 and len(moving) == 1
    assert moving[0].frequency_hz == pytest.approx(f_hand, rel=1e-7)
    assert moving[0].body == "pendulum" and moving[0].damping_ratio == pytest.approx(0.0, abs=1e-9)
