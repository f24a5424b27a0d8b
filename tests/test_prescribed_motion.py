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


# ---- the drive's power on the Python path -------------------------------------------------------
# The run above goes through the compiled kernel (its own drive power), and the test before it checks
# the acceleration and drive_force, not the powers: neither sees Plant._evaluate_prescribed's power.

def test_prescribed_powers_are_the_hand_values():
    """At random states and times, Plant.powers (the integrators' power terms, Python path): input
    tau th', friction -b th'^2 (the URDF damping), external = the drive's power f x'(t) with f the
    hand drive force and x'(t) the prescribed speed (not the integrated state's -7 m/s). Round-off:
    1e-12 relative."""
    plant = _plant()
    rng = np.random.default_rng(3)
    for _ in range(30):
        t = rng.uniform(0, 3)
        th, thd, tau = rng.uniform(-3, 3), rng.uniform(-4, 4), rng.uniform(-1, 1)
        q, v = np.array([123.0, th]), np.array([-7.0, thd])
        _, xd, xdd = (c[0] for c in cart(t))
        f = hand_drive_force(th, thd, hand_theta_dd(th, thd, xdd, tau), xdd)
        p_in, p_fr, p_ext = plant.powers(q, v, [tau], t)
        np.testing.assert_allclose(p_in, tau * thd, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(p_fr, -B * thd ** 2, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(p_ext, f * xd, rtol=1e-12, atol=1e-12)


def test_prescribed_run_on_python_path_drive_work_from_trajectory(monkeypatch):
    """2 s of forced swinging on the Python right-hand side (LAGRANGIAN_ZOO_KERNEL=off; the path is
    asserted), recorded every 2 ms: work_external equals the drive's work computed here from the
    recorded trajectory alone, W(t) = int f x' dt with f = hand_drive_force(th, th', hand th'', x'')
    and x'(t) = A w cos(w t), by the cumulative Simpson rule (error ~h^4 |p''''| t / 180 ~ 1e-9 J for
    h = 2e-3 s, |p''''| <= 6.4e3 W/s^4 measured; bound 1e-7 of the work exchanged (0.3 J), measured
    1.3e-9), and
    E(t) - E(0) = work_input + work_friction + work_external (integration error, rtol 1e-10: 1e-8
    of the energy exchanged, as in the kernel run)."""
    from scipy.integrate import cumulative_simpson
    monkeypatch.setenv("LAGRANGIAN_ZOO_KERNEL", "off")
    plant = _plant()
    q0, v0 = np.array([0.0, 0.3]), np.array([A * OM, 0.0])
    out = simulate(plant, q0, v0, 2.0, dt=2e-3, integrator="adaptive")
    assert out["path"].startswith("Python DOP853 (") and "compiled" not in out["path"]
    t, th, thd = out["t"], out["q"][:, 1], out["v"][:, 1]
    xd = A * OM * np.cos(OM * t)
    xdd = -A * OM ** 2 * np.sin(OM * t)
    power = hand_drive_force(th, thd, hand_theta_dd(th, thd, xdd), xdd) * xd
    W_drive = cumulative_simpson(power, x=t, initial=0.0)
    assert np.abs(W_drive).max() > 0.1   # the drive does real work
    np.testing.assert_allclose(out["work_external"], W_drive, rtol=0, atol=1e-7 * np.abs(W_drive).max())
    dE = out["energy"] - out["energy"][0]
    W = out["work_input"] + out["work_friction"] + out["work_external"]
    np.testing.assert_allclose(dE, W, rtol=0, atol=1e-8 * np.abs(dE).max())
