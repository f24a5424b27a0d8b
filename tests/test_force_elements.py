"""Force elements (lagrangian_zoo.forces) on the free-flyer toy model and the rail block.

Generalised forces are checked against virtual work computed independently by central finite
differences on the configuration manifold (q (+) h e_i = pin.integrate), energies against
conservation, dissipation against the power balance E(t) - E(0) = W_input + W_friction (W_friction
holds joint friction, element damping and external-force work: Plant.powers).

Finite-difference tolerance: step h = 1e-5 gives truncation ~h^2 |V'''| ~ 1e-9 and round-off
~eps |V| / h ~ 1e-11 for the O(1) potentials here; 1e-7 bounds both with margin.
"""
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pytest

import _generic_models as G
from lagrangian_zoo import dynamics
from lagrangian_zoo.errors import ModelError
from lagrangian_zoo.forces import ExternalForce, JointSpring, SpringDamper, _frame_id
from lagrangian_zoo.inputs import PiecewiseConstant
from lagrangian_zoo.plant import Plant
from lagrangian_zoo.simulate import simulate

H = 1e-5
FD_TOL = 1e-7


def _fd_gradient(model, q, fn):
    """d fn(q (+) delta) / d delta at delta = 0, central differences, fn: configuration -> float."""
    g = np.zeros(model.nv)
    for i in range(model.nv):
        e = np.zeros(model.nv)
        e[i] = H
        g[i] = (fn(pin.integrate(model, q, e)) - fn(pin.integrate(model, q, -e))) / (2 * H)
    return g


def _potential(model, data, element):
    def V(q):
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        return element.potential_energy(model, data, q)
    return V


def _frame_position(model, data, frame):
    fid = model.getFrameId(frame)

    def p(q):
        pin.forwardKinematics(model, data, q)
        return pin.updateFramePlacement(model, data, fid).translation.copy()
    return p


def _springs():
    return [SpringDamper("base_anchor", "arm_tip", k=40.0, l0=0.3),
            SpringDamper("universe", "slider", k=15.0, l0=0.5),  # anchored in the world
            JointSpring("slider_joint", k=20.0, theta0=0.05),
            JointSpring("arm_joint", k=3.0, theta0=0.4)]


@pytest.mark.parametrize("index", range(4))
def test_spring_force_is_minus_gradient_of_potential(index):
    model = G.free_flyer()
    rng = np.random.default_rng(index)
    element = _springs()[index]
    plant = Plant(model, friction=False, elements=[element])
    V = _potential(model, model.createData(), element)
    for _ in range(10):
        q = G.random_configuration(model, rng)
        v = rng.normal(size=model.nv)  # no damper: the force must not depend on v
        f = plant.element_force(q, v)
        np.testing.assert_allclose(f, -_fd_gradient(model, q, V), rtol=0, atol=FD_TOL * max(1.0, np.abs(f).max()))


def test_spring_damper_hand_derivation_on_rail():
    """Block at x on the rail (frame 'block' at (x, 0, 0.05)), spring to the world origin:
    l = sqrt(x^2 + 0.05^2), f_x = -(k (l - l0) + c l_dot) x / l, l_dot = x x_dot / l."""
    model = G.rail_block()
    k, c, l0 = 30.0, 0.8, 0.02
    plant = Plant(model, friction=False, elements=[SpringDamper("universe", "block", k=k, c=c, l0=l0)])
    for x, xd in ((0.3, 0.0), (-0.2, 1.5), (0.01, -0.7)):
        length = np.hypot(x, 0.05)
        expected = -(k * (length - l0) + c * x * xd / length) * x / length
        assert plant.element_force(np.array([x]), np.array([xd]))[0] == pytest.approx(expected, rel=1e-13)
        assert plant.energy(np.array([x]), np.zeros(1)) - plant.energy(np.zeros(1), np.zeros(1)) == pytest.approx(
            0.5 * k * ((length - l0) ** 2 - (0.05 - l0) ** 2), rel=1e-12)


def test_damper_force_and_power_by_finite_differences():
    """Damper part f = -c l_dot grad(l): l_dot from l along q(s) = q (+) s v, grad(l) by finite
    differences; its power is -c l_dot^2 <= 0. A joint damper gives -c v_i on its dof only."""
    model = G.free_flyer()
    data = model.createData()
    c = 0.7
    damper = SpringDamper("base_anchor", "slider", k=0.0, c=c)
    plant = Plant(model, friction=False, elements=[damper, JointSpring("arm_joint", k=0.0, c=0.2)])
    pa, pb = _frame_position(model, data, "base_anchor"), _frame_position(model, data, "slider")
    length = lambda q: float(np.linalg.norm(pb(q) - pa(q)))  # noqa: E731
    rng = np.random.default_rng(3)
    for _ in range(10):
        q = G.random_configuration(model, rng)
        v = rng.normal(size=model.nv)
        l_dot = (length(pin.integrate(model, q, H * v)) - length(pin.integrate(model, q, -H * v))) / (2 * H)
        expected = -c * l_dot * _fd_gradient(model, q, length)
        expected[6] += -0.2 * v[6]
        f = plant.element_force(q, v)
        np.testing.assert_allclose(f, expected, rtol=0, atol=FD_TOL * max(1.0, np.abs(f).max()))
        _, _, p_el = plant.powers(q, v, np.zeros(plant.nu))
        assert p_el == pytest.approx(-c * l_dot**2 - 0.2 * v[6] ** 2, rel=1e-6)


@pytest.mark.parametrize("frame,size", [("arm_tip", 3), ("slider", 6)])
def test_external_force_is_jacobian_transpose_virtual_work(frame, size):
    """J^T w equals the virtual work of w = (force, torque) in world axes at the frame: force . dp
    plus torque . dphi, dp and dphi (= log3(R(+) R(-)^T) / 2, world axes) by finite differences."""
    model = G.free_flyer()
    data = model.createData()
    w = np.array([1.5, -2.0, 0.7, 0.3, -0.4, 0.9])[:size]
    plant = Plant(model, friction=False, elements=[ExternalForce(frame, lambda t, q, v: w)])
    fid = _frame_id(model, frame)

    def pose(q):
        pin.forwardKinematics(model, data, q)
        return pin.updateFramePlacement(model, data, fid).copy()

    rng = np.random.default_rng(5)
    for _ in range(10):
        q = G.random_configuration(model, rng)
        expected = np.zeros(model.nv)
        for i in range(model.nv):
            e = np.zeros(model.nv)
            e[i] = H
            Mp, Mm = pose(pin.integrate(model, q, e)), pose(pin.integrate(model, q, -e))
            work = w[:3] @ (Mp.translation - Mm.translation)
            if size == 6:
                work += w[3:] @ pin.log3(Mp.rotation @ Mm.rotation.T)
            expected[i] = work / (2 * H)
        f = plant.element_force(q, np.zeros(model.nv))
        np.testing.assert_allclose(f, expected, rtol=0, atol=FD_TOL * max(1.0, np.abs(f).max()))


def test_joint_spring_needs_one_dof_and_wraps_continuous_angles():
    with pytest.raises(ModelError, match="root_joint"):
        Plant(G.free_flyer(), elements=[JointSpring("root_joint", k=1.0)])
    # a continuous joint stores (cos, sin): the deflection is theta - theta0 taken in (-pi, pi]
    import lagrangian_zoo as lz
    mech = lz.load("rotary_pendulum")
    spring = JointSpring("joint1", k=2.0, theta0=3.0).bind(mech.model)
    for theta, deflection in ((3.1, 0.1), (-3.1, 2 * np.pi - 6.1), (1.0, -2.0)):
        q, _ = mech.to_model([theta, 0.0, 0.0])
        assert spring.potential_energy(mech.model, mech.data, q) == pytest.approx(deflection**2, rel=1e-12)


@pytest.mark.parametrize("integrator,tol", [("adaptive", 1e-8), ("rk4", 1e-6)])
def test_springs_conserve_energy_including_their_potential(integrator, tol):
    """Gravity, four springs, no dampers, no friction: T + V_gravity + V_springs is conserved.
    Measured relative drift: 2.0e-9 (adaptive), 1.8e-9 (RK4, 1 ms) of E0 = 4.5 J. Without the
    spring potential the 'energy' varies by order 1 (the springs matter)."""
    model = G.free_flyer()
    plant = Plant(model, friction=False, elements=_springs())
    q0 = pin.neutral(model)
    q0[3:7] = pin.Quaternion(pin.utils.rpyToMatrix(0.2, 0.4, -0.3)).coeffs()
    v0 = np.array([0.3, 0.1, 1.0, 1.0, -1.5, 2.0, 1.0, 0.3])
    out = simulate(plant, q0, v0, 2.0, dt=1e-3, integrator=integrator)
    E = out["energy"]
    assert np.abs(E - E[0]).max() / abs(E[0]) < tol
    data = model.createData()
    E_no_springs = np.array([dynamics.kinetic_energy(model, data, q, v) + dynamics.potential_energy(model, data, q)
                             for q, v in zip(out["q"], out["v"])])
    assert np.ptp(E_no_springs) > 0.1 * abs(E[0])
    assert out["work_friction"][-1] == 0.0 and out["work_input"][-1] == 0.0


def test_power_balance_with_dampers_friction_inputs_and_external_force():
    """Everything at once: E(t) - E(0) = W_input + W_friction (element damping, joint friction and
    the external force's work in W_friction). Adaptive, rtol 1e-10: measured 1.9e-10 relative to
    max|E - E0| = 72 J; 1e-8 is the bound."""
    model = G.free_flyer()
    B = np.zeros((model.nv, 1))
    B[6, 0] = 1.0
    elements = [SpringDamper("base_anchor", "arm_tip", k=40.0, c=0.5, l0=0.3),
                JointSpring("slider_joint", k=20.0, c=0.3),
                ExternalForce("slider", lambda t, q, v: np.array([0.0, 2.0 * np.sin(3 * t), 5.0]))]
    plant = Plant(model, B=B, friction=True, elements=elements)
    q0 = pin.neutral(model)
    v0 = np.array([0.0, 0.0, 1.0, 0.5, -1.0, 1.0, 1.0, 0.2])
    out = simulate(plant, q0, v0, 2.0, inputs=PiecewiseConstant([(0.0, 1.0, [0.3])]), dt=1e-3, integrator="adaptive")
    dE = out["energy"] - out["energy"][0]
    W = out["work_input"] + out["work_friction"] + out["work_external"]
    assert np.abs(dE).max() > 1.0
    np.testing.assert_allclose(dE, W, rtol=0, atol=1e-8 * np.abs(dE).max())


def test_external_force_work_is_force_times_displacement():
    """A constant world force f at a frame does work f . (p(t) - p(0)): an independent check of the
    external power Plant.powers integrates into work_external. Measured error 3e-11 J (bound 1e-9)."""
    model = G.free_flyer()
    f = np.array([1.0, -0.5, 3.0])
    plant = Plant(model, friction=False, elements=[ExternalForce("arm_tip", lambda t, q, v: f)])
    q0 = pin.neutral(model)
    v0 = np.array([0.2, 0.0, 0.5, 0.5, 1.0, -1.0, 2.0, 0.1])
    out = simulate(plant, q0, v0, 1.0, dt=1e-3, integrator="adaptive")
    p = _frame_position(model, model.createData(), "arm_tip")
    work = np.array([f @ (p(q) - p(q0)) for q in out["q"]])
    assert np.abs(work).max() > 0.5
    np.testing.assert_allclose(out["work_external"], work, rtol=0, atol=1e-9)
    assert np.all(out["work_friction"] == 0.0)  # friction is off: none of it is booked as friction
    # the state itself (E from q, v) agrees to the integrator accuracy: 1e-9 relative (measured 3e-10)
    np.testing.assert_allclose(out["energy"] - out["energy"][0], work, rtol=0, atol=1e-9 * np.abs(work).max())


@dataclass
class _HardeningSpring:
    """A user element of the protocol with no attribute 'k': V = k4 (l - l0)^4 / 4 between frames
    (e.g. a bump stop). Plant must take its stored energy from ``stores_energy``."""
    frame_a: str
    frame_b: str
    k4: float
    l0: float
    stores_energy = True

    def bind(self, model):
        self._a, self._b = model.getFrameId(self.frame_a), model.getFrameId(self.frame_b)
        return self

    def generalized_force(self, model, data, q, v, t):
        d = data.oMf[self._b].translation - data.oMf[self._a].translation
        length = np.linalg.norm(d)
        J = (pin.getFrameJacobian(model, data, self._b, pin.LOCAL_WORLD_ALIGNED)[:3]
             - pin.getFrameJacobian(model, data, self._a, pin.LOCAL_WORLD_ALIGNED)[:3])
        return -J.T @ (self.k4 * (length - self.l0) ** 3 * d / length)

    def potential_energy(self, model, data, q):
        d = data.oMf[self._b].translation - data.oMf[self._a].translation
        return 0.25 * self.k4 * (np.linalg.norm(d) - self.l0) ** 4


def test_user_element_protocol_stores_energy():
    """Fixed bug: Plant.powers decided 'conservative' by an attribute named k; an element storing
    energy under another name had its spring force counted both in E and as dissipated power."""
    model = G.free_flyer(gravity=False)
    plant = Plant(model, friction=False, elements=[_HardeningSpring("base_anchor", "arm_tip", k4=2e3, l0=0.3)])
    q0 = pin.neutral(model)
    v0 = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.0])
    out = simulate(plant, q0, v0, 1.0, dt=1e-3, integrator="adaptive")
    assert np.ptp([plant.energy(q, np.zeros(model.nv)) for q in out["q"]]) > 0.5  # the spring stores energy
    assert np.abs(out["energy"] - out["energy"][0]).max() < 1e-8 * abs(out["energy"][0])  # measured 1e-10
    assert np.abs(out["work_friction"]).max() < 1e-12 and np.abs(out["work_external"]).max() < 1e-12


class _TwoCallOnly:
    """An energy-storing element without ``generalized_forces``: the Plant must fall back to
    evaluating generalized_force a second time at v = 0 for the conservative part."""
    stores_energy = True

    def __init__(self, inner):
        self.inner = inner

    def bind(self, model):
        self.inner.bind(model)
        return self

    def generalized_force(self, model, data, q, v, t):
        return self.inner.generalized_force(model, data, q, v, t)

    def potential_energy(self, model, data, q):
        return self.inner.potential_energy(model, data, q)


def _sprung_dampers():
    return [SpringDamper("base_anchor", "arm_tip", k=40.0, c=0.3, l0=0.3),
            JointSpring("arm_joint", k=3.0, c=0.2, theta0=0.4)]


@pytest.mark.parametrize("index", range(2))
def test_one_pass_split_conservative_part_is_minus_gradient(index):
    """generalized_forces' conservative part is -dV/dq (finite differences, FD_TOL) although the
    element damps; the total is generalized_force; total - conservative is the damper alone
    (linear in v, so it flips sign with v: round-off 1e-12)."""
    model = G.free_flyer()
    data = model.createData()
    element = _sprung_dampers()[index]
    Plant(model, friction=False, elements=[element])  # binds it
    V = _potential(model, model.createData(), element)
    rng = np.random.default_rng(10 + index)
    for _ in range(5):
        q = G.random_configuration(model, rng)
        v = rng.normal(size=model.nv)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        total, cons = element.generalized_forces(model, data, q, v, 0.0)
        back, cons_back = element.generalized_forces(model, data, q, -v, 0.0)
        scale = max(1.0, np.abs(total).max())
        np.testing.assert_allclose(cons, -_fd_gradient(model, q, V), rtol=0, atol=FD_TOL * scale)
        np.testing.assert_array_equal(total, element.generalized_force(model, data, q, v, 0.0))
        np.testing.assert_allclose(total - cons, -(back - cons_back), rtol=0, atol=1e-12 * scale)
        np.testing.assert_array_equal(cons, cons_back)


def test_plant_falls_back_to_two_calls_without_generalized_forces():
    """Same forces and powers (round-off, 1e-12) whether the elements split in one pass or not."""
    model = G.free_flyer()
    one_pass = Plant(model, friction=False, elements=_sprung_dampers())
    two_call = Plant(model, friction=False, elements=[_TwoCallOnly(e) for e in _sprung_dampers()])
    rng = np.random.default_rng(7)
    for _ in range(5):
        q, v = G.random_configuration(model, rng), rng.normal(size=model.nv)
        u = np.zeros(one_pass.nu)
        f1, p1 = one_pass.element_force(q, v), one_pass.powers(q, v, u)[2]
        f2, p2 = two_call.element_force(q, v), two_call.powers(q, v, u)[2]
        np.testing.assert_allclose(f1, f2, rtol=0, atol=1e-12 * max(1.0, np.abs(f1).max()))
        assert p1 == pytest.approx(p2, rel=1e-12, abs=1e-12)
        assert p1 <= 0.0  # dampers only dissipate


def test_bushing_spring_is_minus_gradient_and_damper_is_rayleigh():
    """Bushing between two moving bodies of the free-flyer toy (frame_a on the rotating base, so the
    moment arm of the force on a's material point matters), anisotropic translational and
    rotational springs and dampers: the conservative part is -dV/dq (finite differences, FD_TOL),
    and the damper's part is -dD/dv of Rayleigh's dissipation function D = 1/2 Delta'^T C Delta' +
    1/2 r'^T C_rot r', with Delta' and r' taken here by central differences of Delta(q(t)), r(q(t))
    along q' = v (so D is independent of the element's own velocity formulas): -dD/dv by the
    quadratic form's polarisation, f_damper . w = -(D(v + w) - D(v - w)) / 2 for w = e_i."""
    from lagrangian_zoo.forces import Bushing
    model = G.free_flyer()
    data = model.createData()
    el = Bushing("base_anchor", "arm_tip", k=(30.0, 50.0, 80.0), c=(0.4, 0.7, 1.1), k_rot=(2.0, 3.0, 5.0),
                 c_rot=(0.05, 0.08, 0.02))
    Plant(model, friction=False, elements=[el])  # binds it
    V = _potential(model, model.createData(), el)
    work = model.createData()

    def deflection(q):
        pin.forwardKinematics(model, work, q)
        pin.updateFramePlacements(model, work)
        return np.concatenate(el.deflection(model, work))

    def D(q, v):
        rate = (deflection(pin.integrate(model, q, H * v)) - deflection(pin.integrate(model, q, -H * v))) / (2 * H)
        return 0.5 * float(rate @ (np.concatenate([el.c, el.c_rot]) * rate))

    rng = np.random.default_rng(4)
    for _ in range(5):
        q = G.random_configuration(model, rng, box=0.5)
        v = rng.normal(size=model.nv)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        total, cons = el.generalized_forces(model, data, q, v, 0.0)
        scale = max(1.0, np.abs(total).max())
        np.testing.assert_allclose(cons, -_fd_gradient(model, q, V), rtol=0, atol=FD_TOL * scale)
        eye = np.eye(model.nv)
        polar = np.array([-(D(q, v + w) - D(q, v - w)) / 2 for w in eye])
        np.testing.assert_allclose(total - cons, polar, rtol=0, atol=FD_TOL * scale)
