"""Prescribed coordinates (plant.PrescribedMotion): a cart driven along a rail as a given function
of time carries a pendulum; the pendulum obeys the hand-derived equation of a pendulum on an
accelerating support, the drive's force is the hand-derived one, and the energy balance holds
with the drive's work counted as external work."""
import numpy as np
import pinocchio as pin
from scipy.integrate import solve_ivp

from lagrangian_zoo.plant import Plant, PrescribedMotion
from lagrangian_zoo.simulate import simulate

MC, M, L, IC, B, G = 1.3, 0.4, 0.35, 2e-3, 0.01, 9.81
URDF = f"""<?xml version="1.0"?>
<robot name="cart_pendulum">
  <link name="rail"/>
  <joint name="cart" type="prismatic"><parent link="rail"/><child link="cart_link"/>
    <axis xyz="1 0 0"/><limit lower="-10" upper="10" effort="100" velocity="100"/></joint>
  <link name="cart_link"><inertial><mass value="{MC}"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="pivot" type="revolute"><parent link="cart_link"/><child link="pendulum"/>
    <axis xyz="0 1 0"/><limit lower="-10" upper="10" effort="100" velocity="100"/>
    <dynamics damping="{B}" friction="0"/></joint>
  <link name="pendulum"><inertial><origin xyz="0 0 {-L}"/><mass value="{M}"/>
    <inertia ixx="{IC}" ixy="0" ixz="0" iyy="{IC}" iyz="0" izz="1e-5"/></inertial></link>
</robot>"""
A, OM = 0.2, 3.0


def cart(t):
    """x(t) = A sin(w t) [m] and its derivatives."""
    return [A * np.sin(OM * t)], [A * OM * np.cos(OM * t)], [-A * OM ** 2 * np.sin(OM * t)]


def hand_theta_dd(th, thd, xdd, tau=0.0):
    """Pendulum (COM at x - l sin th, -l cos th) on a cart with acceleration x'':
    (m l^2 + I) th'' = tau - b th' - m g l sin th + m l cos th x''."""
    return (tau - B * thd - M * G * L * np.sin(th) + M * L * np.cos(th) * xdd) / (M * L ** 2 + IC)


def hand_drive_force(th, thd, thdd, xdd):
    """Force on the cart: (M_c + m) x'' - m l (cos th th'' - sin th th'^2)."""
    return (MC + M) * xdd - M * L * (np.cos(th) * thdd - np.sin(th) * thd ** 2)


def _plant():
    model = pin.buildModelFromXML(URDF)
    return Plant(model, B=np.array([[0.0], [1.0]]), prescribed=PrescribedMotion("cart", cart))


def test_pendulum_on_prescribed_cart_matches_hand_equation():
    """At random states and times: the free coordinate's acceleration and the drive force equal the
    hand derivation to round-off (1e-12 relative), and a = x''(t) on the cart."""
    plant = _plant()
    rng = np.random.default_rng(0)
    for _ in range(30):
        t = rng.uniform(0, 3)
        th, thd, tau = rng.uniform(-3, 3), rng.uniform(-4, 4), rng.uniform(-1, 1)
        q = np.array([123.0, th])   # the cart's integrated value is replaced by x(t)
        v = np.array([-7.0, thd])
        a = plant.acceleration(q, v, [tau], t)
        xdd = cart(t)[2][0]
        assert a[0] == xdd
        thdd = hand_theta_dd(th, thd, xdd, tau)
        np.testing.assert_allclose(a[1], thdd, rtol=1e-12, atol=1e-12)
        f = plant.drive_force(q, v, [tau], t)
        np.testing.assert_allclose(f[0], hand_drive_force(th, thd, thdd, xdd), rtol=1e-12, atol=1e-12)


def test_prescribed_run_follows_the_drive_and_balances_energy():
    """3 s of forced swinging: the cart follows x(t) (integrated: 1e-9 m), theta(t) equals the hand
    ODE integrated by scipy (1e-7 rad: both at rtol 1e-10), and E(t) - E(0) = drive work + damping
    work (1e-8 of the energy exchanged)."""
    plant = _plant()
    q0, v0 = np.array([0.0, 0.3]), np.array([A * OM, 0.0])
    out = simulate(plant, q0, v0, 3.0, dt=1e-2, integrator="adaptive")
    x = np.array([cart(t)[0][0] for t in out["t"]])
    np.testing.assert_allclose(out["q"][:, 0], x, atol=1e-9)
    ref = solve_ivp(lambda t, y: [y[1], hand_theta_dd(y[0], y[1], cart(t)[2][0])], (0, 3.0), [0.3, 0.0],
                    t_eval=out["t"], rtol=1e-11, atol=1e-12, method="DOP853")
    np.testing.assert_allclose(out["q"][:, 1], ref.y[0], atol=1e-7)
    dE = out["energy"] - out["energy"][0]
    assert np.abs(dE).max() > 0.1
    W = out["work_input"] + out["work_friction"] + out["work_external"]
    np.testing.assert_allclose(dE, W, atol=1e-8 * np.abs(dE).max())
