"""The same URDF in both engines (``Pair``: Pinocchio's Plant and MuJoCo's model of one URDF, with
the maps between their states), and what the URDF sections run on it: the states about the most
stable equilibrium, a tenth of the default open-loop schedule, the timers."""
from __future__ import annotations

import statistics

import numpy as np

from ..errors import ZooError
from ..inputs import Constant, PiecewiseConstant
from ..joints import ANGLE_JOINTS, ONE_DOF_JOINTS
from ..plant import Plant
from .scenarios import clock


def _mujoco():
    try:
        import mujoco
        from mujoco import rollout
    except ImportError:
        raise ZooError("bench needs MuJoCo: pip install 'lagrangian-zoo[bench]'") from None
    return mujoco, rollout


class _Rollout:
    """mujoco.rollout.Rollout (a persistent thread pool), or the rollout function on older MuJoCo."""

    def __init__(self, nthread):
        _, self._mod = _mujoco()
        self._ro = self._mod.Rollout(nthread=nthread) if hasattr(self._mod, "Rollout") else None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self._ro is not None:
            self._ro.close()

    def rollout(self, *args, **kwargs):
        return (self._ro or self._mod).rollout(*args, **kwargs)


def _median_time(fn, repeats, threads=1):
    """Median of ``repeats`` timed calls (the clock of ``scenarios.clock(threads)``)."""
    now = clock(threads)
    times = []
    for _ in range(repeats):
        start = now()
        fn()
        times.append(now() - start)
    return statistics.median(times)


def comparable(mech) -> bool:
    """A fixed base and 1-dof joints only (what MuJoCo's URDF importer builds the same way)."""
    return mech.spec.root_joint is None and all(j.shortname() in ONE_DOF_JOINTS for j in mech.model.joints[1:])


class Pair:
    """The same URDF in both engines, with the maps between their states."""

    def __init__(self, mech):
        mujoco, _ = _mujoco()
        self.mujoco = mujoco
        self.mech = mech
        model = mech.model.copy()
        model.friction[:] = 0.0
        self.plant = Plant(model, B=mech.input_matrix())
        self.m = mujoco.MjModel.from_xml_string(mech.urdf)
        self.m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
        self.m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
        self.m.opt.gravity[:] = np.asarray(model.gravity.linear)
        self.m.dof_frictionloss[:] = 0.0
        self.d = mujoco.MjData(self.m)
        # joint by joint: (pinocchio idx_q, idx_v, continuous?, mujoco qposadr, dofadr)
        self.slots = []
        self.prismatic = [j.shortname().startswith("JointModelP") for j in model.joints[1:]]
        for j, name in zip(model.joints[1:], model.names[1:]):
            mj = self.m.joint(name)
            self.slots.append((j.idx_q, j.idx_v, j.shortname() in ANGLE_JOINTS, int(mj.qposadr[0]), int(mj.dofadr[0])))
        if self.m.nv != model.nv:
            raise ZooError(f"{mech.name}: MuJoCo builds {self.m.nv} velocities from the URDF, Pinocchio {model.nv}")
        damping = np.zeros(model.nv)
        for _, iv, _, _, da in self.slots:
            damping[iv] = self.m.dof_damping[da]
        if not np.allclose(damping, model.damping, rtol=1e-12, atol=0):
            raise ZooError(f"{mech.name}: MuJoCo read damping {damping.tolist()} from the URDF, Pinocchio "
                           f"{np.asarray(model.damping).tolist()}")
        self.spec_full = mujoco.mjtState.mjSTATE_FULLPHYSICS
        self.nstate = mujoco.mj_stateSize(self.m, self.spec_full)

    # state maps ----------------------------------------------------------------------------
    def to_mj(self, q, v):
        qpos, qvel = np.zeros(self.m.nq), np.zeros(self.m.nv)
        for iq, iv, angle, qa, da in self.slots:
            qpos[qa] = np.arctan2(q[..., iq + 1], q[..., iq]) if angle else q[iq]
            qvel[da] = v[iv]
        return qpos, qvel

    def angles(self, Q, V):
        """(..., nv) joint angles/displacements and rates from Pinocchio states."""
        th = np.empty(Q.shape[:-1] + (len(self.slots),))
        om = np.empty_like(th)
        for k, (iq, iv, angle, _, _) in enumerate(self.slots):
            th[..., k] = np.arctan2(Q[..., iq + 1], Q[..., iq]) if angle else Q[..., iq]
            om[..., k] = V[..., iv]
        return th, om

    def mj_angles(self, states):
        """(..., nv) angles and rates from MuJoCo full-physics states (time, qpos, qvel, ...)."""
        qpos = states[..., 1:1 + self.m.nq]
        qvel = states[..., 1 + self.m.nq:1 + self.m.nq + self.m.nv]
        th = np.stack([qpos[..., qa] for _, _, _, qa, _ in self.slots], axis=-1)
        om = np.stack([qvel[..., da] for _, _, _, _, da in self.slots], axis=-1)
        return th, om

    def initial_states(self, Q, V):
        out = np.empty((len(Q), self.nstate))
        d = self.d
        for i, (q, v) in enumerate(zip(Q, V)):
            d.time = 0.0
            d.qpos[:], d.qvel[:] = self.to_mj(q, v)
            self.mujoco.mj_getState(self.m, d, out[i], self.spec_full)
        return out

    def qfrc(self, U):
        """Generalised input forces in MuJoCo's dof order for inputs U (..., nu)."""
        tau = U @ self.plant.B.T
        out = np.zeros(tau.shape[:-1] + (self.m.nv,))
        for _, iv, _, _, da in self.slots:
            out[..., da] = tau[..., iv]
        return out


INPUT_SCALE = 0.1


def _open_loop_inputs(mech):
    """A tenth of the default scenario's schedule if it is open loop, else zero input: enough to
    drive every actuated joint, gentle enough that the motion stays regular (see _center)."""
    sc = mech.spec.scenario(mech.spec.default_scenario, mech)
    nu = len(mech.spec.actuated)
    if isinstance(sc.inputs, PiecewiseConstant):
        return PiecewiseConstant([(a, b, INPUT_SCALE * v) for a, b, v in sc.inputs.segments], nu=nu)
    if isinstance(sc.inputs, Constant):
        return Constant(INPUT_SCALE * sc.inputs.value)
    return Constant(np.zeros(nu))


def _center(pair):
    """The configuration the benchmark's states are sampled around: the mechanism's most stable
    named equilibrium (smallest largest real part of the linearisation's poles; the URDF plant),
    else Pinocchio's neutral configuration. In chaotic motion (a rotary pendulum tumbling about
    upright) round-off differences between two engines grow like e^(lambda t) and no tolerance
    could tell a modelling error from chaos; about a stable equilibrium they stay at round-off."""
    import pinocchio as pin
    from ..control.linearize import linearize
    mech = pair.mech
    best = None
    for p in mech.spec.equilibria.values():
        try:
            q, _ = mech.to_model(p)
            growth = float(np.linalg.eigvals(linearize(pair.plant, q).A).real.max())
        except (ZooError, np.linalg.LinAlgError, ValueError):
            continue
        if best is None or growth < best[0]:
            best = (growth, q)
    return best[1] if best else pin.neutral(pair.plant.model)


def _schedule(inputs, t):
    return np.array([np.asarray(inputs(tt), dtype=float) for tt in t])


def _random_states(pair, B, seed=0):
    """B states about _center: angles +-0.3 rad, displacements +-5 mm, rates +-0.5 rad/s or m/s."""
    rng = np.random.default_rng(seed)
    model = pair.plant.model
    center = _center(pair)
    Q = np.tile(center, (B, 1))
    V = np.zeros((B, model.nv))
    for (iq, iv, angle, _, _), prismatic in zip(pair.slots, pair.prismatic):
        if angle:
            th = np.arctan2(center[iq + 1], center[iq]) + rng.uniform(-0.3, 0.3, B)
            Q[:, iq], Q[:, iq + 1] = np.cos(th), np.sin(th)
        else:
            Q[:, iq] += rng.uniform(-1, 1, B) * (0.005 if prismatic else 0.3)
        V[:, iv] = rng.uniform(-0.5, 0.5, B)
    return Q, V


def _angle_diff(a, b):
    return float(np.abs((a - b + np.pi) % (2 * np.pi) - np.pi).max())
