"""MuJoCo comparison harness: a scenario run in MuJoCo on the exported MJCF, next to lagrangian-zoo's.

``lagrangian_zoo.mjcf`` only writes (and compiles) the MJCF; this module maps states between the two
engines (``StateMap``), runs a scenario in MuJoCo (``run_mujoco``) and compares the floor contact
with the library's no-slip run (``contact_slip``). It needs MuJoCo installed.
"""
from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from ..errors import ModelError, ZooError
from . import MjcfExport, compile_mjcf, export_mjcf   # the writer (mjcf/__init__), which never imports this module
from .bodies import PLANAR_JOINTS
from .notes import PLANAR_Z


class StateMap:
    """Pinocchio (q, v) <-> MuJoCo (qpos, qvel) for one exported mechanism.

    Continuous joints: Pinocchio (cos, sin) <-> MuJoCo angle. Free-flyer: Pinocchio (x, y, z, qx, qy,
    qz, qw) and (v, w) in the body frame <-> MuJoCo (x, y, z, qw, qx, qy, qz) and (world linear
    velocity, body angular velocity). Planar: Pinocchio (x, y, cos, sin) and (vx, vy) in the body
    frame <-> MuJoCo slides (x, y, [z]) and hinge yaw with world rates; z is held at ``z0``.
    """

    def __init__(self, mech, mj_model, exp: MjcfExport):
        import mujoco
        self.mech, self.m, self.exp = mech, mj_model, exp
        self.slots = []
        for jid in range(1, mech.model.njoints):
            jm = mech.model.joints[jid]
            name = mech.model.names[jid]
            ids = [mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_JOINT, n) for n in exp.joint_map[name]]
            if min(ids) < 0:
                raise ModelError(f"MuJoCo model has no joint for {name}")
            kind = {(7, 6): "free", (4, 3): "planar", (2, 1): "continuous"}.get((jm.nq, jm.nv), "scalar")
            self.slots.append((kind, jm.idx_q, jm.idx_v, [(int(mj_model.jnt_qposadr[i]),
                                                                     int(mj_model.jnt_dofadr[i])) for i in ids],
                               exp.joint_map[name]))
        self.z0 = 0.0

    def to_mujoco(self, q, v):
        qpos, qvel = np.array(self.m.qpos0, dtype=float), np.zeros(self.m.nv)
        for kind, iq, iv, adr, names in self.slots:
            if kind == "free":
                (a, d), = adr
                qpos[a:a + 3] = q[iq:iq + 3]
                x, y, z, w = q[iq + 3:iq + 7]
                qpos[a + 3:a + 7] = [w, x, y, z]
                R = pin.Quaternion(w, x, y, z).toRotationMatrix()
                qvel[d:d + 3] = R @ v[iv:iv + 3]
                qvel[d + 3:d + 6] = v[iv + 3:iv + 6]
            elif kind == "planar":
                th = math.atan2(q[iq + 3], q[iq + 2])
                R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
                world = R @ v[iv:iv + 2]
                values = {PLANAR_JOINTS[0]: (q[iq], world[0]), PLANAR_JOINTS[1]: (q[iq + 1], world[1]),
                          PLANAR_Z: (self.z0, 0.0), PLANAR_JOINTS[2]: (th, v[iv + 2])}
                for (a, d), n in zip(adr, names):
                    qpos[a], qvel[d] = values[n]
            elif kind == "continuous":
                (a, d), = adr
                qpos[a], qvel[d] = math.atan2(q[iq + 1], q[iq]), v[iv]
            else:                      # revolute, prismatic (1 coordinate each)
                (a, d), = adr
                qpos[a], qvel[d] = q[iq], v[iv]
        return qpos, qvel

    def from_mujoco(self, qpos, qvel):
        q, v = pin.neutral(self.mech.model), np.zeros(self.mech.model.nv)
        for kind, iq, iv, adr, names in self.slots:
            if kind == "free":
                (a, d), = adr
                w, x, y, z = qpos[a + 3:a + 7]
                n = math.sqrt(w * w + x * x + y * y + z * z)
                q[iq:iq + 3] = qpos[a:a + 3]
                q[iq + 3:iq + 7] = np.array([x, y, z, w]) / n
                R = pin.Quaternion(w / n, x / n, y / n, z / n).toRotationMatrix()
                v[iv:iv + 3] = R.T @ qvel[d:d + 3]
                v[iv + 3:iv + 6] = qvel[d + 3:d + 6]
            elif kind == "planar":
                vals = {n: (qpos[a], qvel[d]) for (a, d), n in zip(adr, names)}
                th, w = vals[PLANAR_JOINTS[2]]
                R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
                q[iq:iq + 4] = [vals[PLANAR_JOINTS[0]][0], vals[PLANAR_JOINTS[1]][0], math.cos(th), math.sin(th)]
                v[iv:iv + 2] = R.T @ np.array([vals[PLANAR_JOINTS[0]][1], vals[PLANAR_JOINTS[1]][1]])
                v[iv + 2] = w
            elif kind == "continuous":
                (a, d), = adr
                q[iq:iq + 2] = [math.cos(qpos[a]), math.sin(qpos[a])]
                v[iv] = qvel[d]
            else:
                (a, d), = adr
                q[iq], v[iv] = qpos[a], qvel[d]
        return q, v


def settle_vertical_slide(model, data, steps: int = 5000, tol: float = 1e-9) -> float:
    """Start a planar root's vertical slide (PLANAR_Z) at rest on the floor: soft contact holds the
    weight only at some penetration, so from the touching height the base would first drop into the
    floor (0.6 mm for twip_extender) and the jolt would disturb the run. The slide is stepped alone
    (every other coordinate held at its initial value, its rate damped) until it rests; returns the
    height [m] it settles at (0 without such a slide)."""
    import mujoco
    jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, PLANAR_Z)
    if jid < 0:
        return 0.0
    iz, vz = int(model.jnt_qposadr[jid]), int(model.jnt_dofadr[jid])
    qpos, qvel = data.qpos.copy(), data.qvel.copy()
    for _ in range(steps):
        z, w = data.qpos[iz], data.qvel[vz] * 0.9
        data.qpos[:], data.qvel[:] = qpos, qvel
        data.qpos[iz], data.qvel[vz] = z, w
        mujoco.mj_step(model, data)
        if abs(data.qvel[vz]) < tol and abs(w) < tol:
            break
    z = float(data.qpos[iz])
    data.qpos[:], data.qvel[:] = qpos, qvel
    data.qpos[iz], data.qvel[vz] = z, 0.0
    data.time = 0.0
    return z


def run_mujoco(mech, scenario=None, t_final=None, timestep=None, integrator=None, friction=None, floor=None):
    """Simulate a scenario of ``mech`` in MuJoCo on its exported MJCF.

    The scenario's inputs are evaluated at the start of every MuJoCo step from the state mapped back
    to Pinocchio's (q, v), and held over the step (exact for piecewise-constant schedules whose
    breakpoints fall on steps). ``friction=False`` (or a scenario's ``friction=False``) zeroes the
    joints' damping and frictionloss, as the Plant does. Scenario force elements (pushes) are not
    applied: a ZooError says so. A scenario's variant and parameters (e.g. zero gravity) are applied as
    ``run_scenario`` applies them. ``floor``: as ``export_mjcf`` (None: where the mechanism stands on
    one). Returns dict t, q, v (Pinocchio's layout), qpos, qvel, model, data, map, export, mech (the
    mechanism as simulated).
    """
    from ..backends import require
    from ..simulate import as_inputs
    mujoco = require("mujoco")
    sc = mech.spec.scenario(scenario or mech.spec.default_scenario, mech)
    if sc.elements:
        raise ZooError(f"scenario {sc.name} of {mech.name} has force elements (pushes); run_mujoco does not apply them")
    if getattr(sc, "prescribed", None) is not None:
        raise ZooError(f"scenario {sc.name} of {mech.name} prescribes a motion; run_mujoco cannot")
    if sc.variant and sc.variant != mech.variant:
        mech = mech.with_variant(sc.variant)
    if getattr(sc, "params", None):   # the scenario's own parameter values, as run_scenario applies them
        from ..mechanism import load
        mech = load(mech.spec, variant=mech.variant, **{**{k: mech.params[k] for k in mech._overrides}, **sc.params})
    exp = export_mjcf(mech, floor=floor)
    model, _ = compile_mjcf(exp.xml, mech.name)
    if timestep is not None:
        model.opt.timestep = timestep
    if integrator is not None:
        model.opt.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{integrator.upper()}")
    if friction is False or not sc.friction:
        model.dof_damping[:] = 0.0
        model.dof_frictionloss[:] = 0.0
    data = mujoco.MjData(model)
    smap = StateMap(mech, model, exp)
    q0, v0 = mech.to_model(sc.p0, sc.pd0)
    data.qpos[:], data.qvel[:] = smap.to_mujoco(q0, v0)
    settle_vertical_slide(model, data)
    mujoco.mj_forward(model, data)
    inputs = as_inputs(sc.inputs, len(mech.spec.actuated))
    if hasattr(inputs, "reset"):
        inputs.reset()
    t_final = sc.t_final if t_final is None else t_final
    n = int(round(t_final / model.opt.timestep))
    T, Qp, Qv = [0.0], [data.qpos.copy()], [data.qvel.copy()]
    for k in range(n):
        t = k * model.opt.timestep
        if model.nu:
            q, v = smap.from_mujoco(data.qpos, data.qvel)
            data.ctrl[:] = inputs(t, q, v)
        mujoco.mj_step(model, data)
        T.append((k + 1) * model.opt.timestep)
        Qp.append(data.qpos.copy())
        Qv.append(data.qvel.copy())
    pairs = [smap.from_mujoco(a, b) for a, b in zip(Qp, Qv)]
    return {"t": np.array(T), "q": np.array([p[0] for p in pairs]), "v": np.array([p[1] for p in pairs]),
            "qpos": np.array(Qp), "qvel": np.array(Qv), "model": model, "data": data, "map": smap, "export": exp,
            "mech": mech}


def body_positions(mech, Q) -> np.ndarray:
    """World positions [m] of every Pinocchio joint frame along configurations Q: (len(Q), njoints-1, 3)."""
    data = mech.model.createData()
    out = np.empty((len(Q), mech.model.njoints - 1, 3))
    for k, q in enumerate(Q):
        pin.forwardKinematics(mech.model, data, q)
        out[k] = [data.oMi[j].translation for j in range(1, mech.model.njoints)]
    return out


def contact_slip(mech, scenario=None, t_final=0.3):
    """MuJoCo's floor contact against lagrangian-zoo's constrained (no-slip) run of a scenario.

    Both start from the scenario's initial state; MuJoCo integrates the exported MJCF (its
    integrator, at the scenario's step), lagrangian-zoo the Plant with its velocity constraints
    (RK4); a planar root's vertical slide starts at rest on the floor (settle_vertical_slide). The
    comparison ends at ``t_final`` [s] (at most the scenario's) or where MuJoCo first has a floor contact other
    than a rolling disc's (e.g. the body falling onto the floor, which lagrangian-zoo does not model),
    whichever comes first. Returns
      horizon: the time compared [s];
      distance: largest distance [m] between the same body frame in the two runs over the horizon;
      slip_speed: largest tangential speed [m/s] of a wheel's material point at its floor contact in
                  MuJoCo (0 for rolling without slipping);
      slip_distance: the integral over the horizon of the largest contact slip speed [m];
      contacts: the largest number of simultaneous floor contacts.
    """
    import mujoco

    from ..run import run_scenario
    sc_name = scenario or mech.spec.default_scenario
    sc_t = mech.spec.scenario(sc_name, mech).t_final
    t_final = sc_t if t_final is None else min(t_final, sc_t)   # beyond it the scenario promises nothing
    lib = run_scenario(mech, sc_name, t_final=t_final, integrator="rk4")
    r = run_mujoco(mech, sc_name, t_final=t_final, timestep=lib.dt)   # MuJoCo's integrator, the scenario's step
    m, exp = r["model"], r["export"]
    floor = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
    discs = {i for i in range(m.ngeom) if m.geom(i).name.endswith("_rolling_disc")}
    d = mujoco.MjData(m)
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    slip_max, slip_int, ncon_max = 0.0, 0.0, 0
    n = min(len(r["q"]), len(lib.q))
    for k in range(n):
        d.qpos[:], d.qvel[:] = r["qpos"][k], r["qvel"][k]
        mujoco.mj_forward(m, d)
        worst, count, other_contact = 0.0, 0, False
        for c in d.contact[:d.ncon]:
            if floor not in (c.geom1, c.geom2):
                continue
            other = c.geom2 if c.geom1 == floor else c.geom1
            if discs and other not in discs:
                other_contact = True
                break
            count += 1
            mujoco.mj_jac(m, d, jacp, jacr, c.pos, m.geom_bodyid[other])
            vel = jacp @ d.qvel
            normal = c.frame[:3]
            worst = max(worst, float(np.linalg.norm(vel - (vel @ normal) * normal)))
        if other_contact:
            n = k
            break
        slip_max, ncon_max = max(slip_max, worst), max(ncon_max, count)
        slip_int += worst * m.opt.timestep
    P_mj, P_lib = body_positions(mech, r["q"][:n]), body_positions(mech, lib.q[:n])
    distance = float(np.linalg.norm(P_mj - P_lib, axis=2).max()) if n else 0.0
    return {"horizon": float(r["t"][max(n - 1, 0)]), "distance": distance, "slip_speed": slip_max,
            "slip_distance": slip_int, "contacts": ncon_max, "scenario": sc_name,
            "timestep": float(m.opt.timestep), "integrator": exp.integrator}
