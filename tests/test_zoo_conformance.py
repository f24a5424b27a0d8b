"""What every registered mechanism must pass (issue 7), one test ID per mechanism and check.

Parametrised over ``list_mechanisms()`` plus ``zoo_toy`` (tests/_zoo_toy.py), a cart-pole that only
this file registers, in a copy of the source tree (``LAGRANGIAN_ZOO_REPO``): a new mechanism gets
every check by being registered. Broken copies of the toy must fail exactly the check that is about
their defect (``test_broken_toys_fail_the_right_check``).

Checks (the functions ``check_*``):
  committed_urdf   robots/<name>/<name>.urdf equals the xacro built by ``load`` (defaults);
  xacro_defaults   every xacro argument's default equals the parameter table;
  model_card       the card's generated sections citation and errata are current;
  model_card_results  and its results section (the demo scenarios run in full: marked slow);
  readme_table     the README's mechanism table has the generated row;
  citation         the paper's reference (spec.citation, else spec.paper) is what the card and
                   `lagrangian-zoo list NAME` show, and neither they nor the notebook point to
                   shared/seeds/ (a folder users do not have);
  inertias         every link of the URDF (yourdfpy) and every Pinocchio body is physical;
  loaders          yourdfpy, MuJoCo (same joints, types, damping; same M(q) on fixed bases) and
                   Pinocchio with the spec's root joint;
  scenarios        every scenario runs 0.2 s with rk4 and adaptive without NaN, and its energy
                   balance |E(t) - E(0) - W(t)| holds with W from independent sources: the URDF's
                   damping, the actuated joints, each force element's declared law with frame
                   velocities computed here (tests/_element_power.py), a prescribed drive's power
                   from Pinocchio's CRBA/RNEA here; never the plant's own work integrals;
  passive          a "passive" scenario exists: no input, no friction, energy drift < 1e-8 (adaptive);
  printed_terms    with printed terms: 0 unexplained in ``check``, every term classified;
  root_wrench      a planar or free-flyer root supplies only what the declared supports can
                   (lagrangian_zoo.supports: the wrench by RNEA on the free-flyer model with the
                   plant's own accelerations, least squares on forces at the supports; fixed bases
                   exempt), at rest on each equilibrium and at random admissible states;
  notebook         notebooks/<name>.ipynb exists, equals its cells module if it has one, executes.
Costs are kept per mechanism small (0.2 s horizons; one cross-check, shared by model_card and
printed_terms), so that the suite stays fast as mechanisms are added.
"""
from __future__ import annotations

import functools
import io
import re
import xml.dom.minidom
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import _element_power as EP
from _zoo_toy import TOY, make_repo, spec

import lagrangian_zoo as lz
from lagrangian_zoo import crosscheck, mechanisms
from lagrangian_zoo.crosscheck import STATUSES
from lagrangian_zoo.errors import ZooError
from lagrangian_zoo.mechanism import Mechanism
from lagrangian_zoo.card_build import generated_card
from lagrangian_zoo.model_card import (card_path, generated_readme, mechanism_row, mechanism_table_markdown,
                                       read_section)
from lagrangian_zoo.paths import notebooks_dir, readme_path, robots_dir
from lagrangian_zoo.run import scenario_setup
from lagrangian_zoo.simulate import as_inputs
from lagrangian_zoo.validation import check_inertia

HORIZON = 0.2            # [s] per scenario and integrator: enough to move, cheap per mechanism
# |E - E0 - W| / energy scale. W's quadratures on the recorded 1 ms samples: the input work is exact
# for inputs held over each sample interval (u . B^T (q_{k+1} - q_k), Lie-group difference); the
# friction work is Simpson's rule, error ~dt^4; measured on rotary_pendulum 2e-11 .. 4e-9 (the
# integrators' own balance: 5e-16 .. 4e-9). A 1 % error in a damping coefficient or a wrong
# sign in B gives >= 1e-4.
BALANCE_TOL = 1e-6
PASSIVE_DRIFT = 1e-8     # the issue's bound, relative to the run's largest kinetic energy, adaptive
SAME = 1e-10             # MuJoCo vs Pinocchio mass matrices, relative: both are exact rigid-body algorithms

BROKEN = {"zoo_toy_stale_urdf": "committed URDF edited by hand",
          "zoo_toy_wrong_b": "the plant's input matrix has the wrong sign",
          "zoo_toy_no_damping": "the plant drops the URDF damping"}
NAMES = mechanisms.names() + [TOY]


# ---- the toy's registration (only inside this file's tests) ------------------------------------------

@pytest.fixture(scope="session")
def toy_repo(tmp_path_factory):
    """A copy of the source tree with the toys added and their generated files written."""
    root = tmp_path_factory.mktemp("zoo_repo")
    names = [TOY, *BROKEN]
    make_repo(root, names)
    with pytest.MonkeyPatch.context() as mp:
        _register(mp, root, names)
        for name in names:
            (root / "robots" / name / f"{name}.urdf").write_text(lz.load(name).urdf)
            card_path(name).write_text(generated_card(name, _report(name)))
        (root / "README.md").write_text(generated_readme())
    stale = root / "robots" / "zoo_toy_stale_urdf" / "zoo_toy_stale_urdf.urdf"
    stale.write_text(stale.read_text().replace('damping="0.2"', 'damping="0.25"'))
    return root


_real_input_matrix, _real_plant = Mechanism.input_matrix, Mechanism.plant


def _input_matrix(self):
    B = _real_input_matrix(self)
    return -B if self.name == "zoo_toy_wrong_b" else B


def _plant(self, friction=True, **kwargs):
    return _real_plant(self, friction=friction and self.name != "zoo_toy_no_damping", **kwargs)


def _register(mp, root: Path, names):
    mp.setenv("LAGRANGIAN_ZOO_REPO", str(root))
    for name in names:
        mp.setitem(mechanisms._specs(), name, spec(name, root))
    mp.setattr(Mechanism, "input_matrix", _input_matrix)
    mp.setattr(Mechanism, "plant", _plant)


@pytest.fixture
def name(request, monkeypatch):
    """The mechanism under test; the toys are registered for the duration of one test."""
    if request.param == TOY or request.param in BROKEN:
        _register(monkeypatch, request.getfixturevalue("toy_repo"), [TOY, *BROKEN])
    return request.param


def by_name(fn):
    return pytest.mark.parametrize("name", NAMES, indirect=True)(fn)


@functools.lru_cache(maxsize=None)
def _report(name):
    """One cross-check per mechanism (the CLI's defaults), shared by model_card and printed_terms."""
    return crosscheck.run_check(name)


def _urdf_robot(urdf: str):
    import yourdfpy
    return yourdfpy.URDF.load(io.StringIO(urdf), build_scene_graph=False, load_meshes=False)


def _movable(robot) -> dict:
    return {n: j for n, j in robot.joint_map.items() if j.type != "fixed"}


def _dynamics(joint, key) -> float:
    """<dynamics damping=... friction=...> of a yourdfpy joint (yourdfpy keeps the text), 0 if absent."""
    value = getattr(joint.dynamics, key, None) if joint.dynamics is not None else None
    return float(value) if value else 0.0


# ---- the checks -------------------------------------------------------------------------------------

def check_committed_urdf(name):
    committed = robots_dir() / name / f"{name}.urdf"
    assert committed.is_file(), f"{committed} is missing: run scripts/regenerate.py"
    assert committed.read_text() == lz.load(name).urdf, f"{committed} differs from its xacro: run scripts/regenerate.py"


def check_xacro_defaults(name):
    s = mechanisms.get(name)
    doc = xml.dom.minidom.parse(str(s.xacro))
    args = {a.getAttribute("name"): a.getAttribute("default") for a in doc.getElementsByTagName("xacro:arg")}
    defaults = s.resolve({})
    for p in s.parameters:
        if p.target != "xacro":
            continue
        assert p.name in args, f"{name}: parameter {p.name} has no <xacro:arg> in {s.xacro.name}"
        try:
            value = float(args[p.name])
        except ValueError:
            pytest.fail(f"{name}: xacro default of {p.name} is {args[p.name]!r}, not a number")
        # a derived default (l1 = L1/2) is written as its decimal value: equal to round-off
        assert value == pytest.approx(defaults[p.name], rel=1e-12, abs=0), \
            f"{name}: xacro default {p.name} = {value} but the parameter table says {defaults[p.name]}"
    # and so the xacro is usable on its own: plain xacro, no arguments, gives the default model
    from lagrangian_zoo.urdf_build import build_urdf
    assert build_urdf(s.xacro) == lz.load(name).urdf, f"{name}: `xacro {s.xacro.name}` without arguments differs"


def check_model_card(name):
    generated = generated_card(name, _report(name) if _has_terms(name) else None, results=False)
    assert card_path(name).read_text() == generated, f"{card_path(name)}: generated sections are stale: " \
                                                     "run scripts/regenerate.py"


def check_model_card_results(name):
    from lagrangian_zoo.model_card import scenario_results_markdown
    assert read_section(card_path(name).read_text(), "results") == scenario_results_markdown(name), \
        f"{card_path(name)}: the results section is stale: run scripts/regenerate.py"


def check_readme_table(name):
    table = read_section(readme_path().read_text(), "mechanisms")
    assert mechanism_row(name) in table.splitlines(), f"README table lacks the current row of {name}: regenerate"


def check_citation(name):
    import contextlib

    from lagrangian_zoo.cli import main
    s = mechanisms.get(name)
    reference = s.reference()
    card = card_path(name).read_text()
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["list", name]) == 0
    assert f"paper: {reference}" in out.getvalue().splitlines(), f"{name}: `list {name}` does not show the reference"
    assert s.reference_markdown() in read_section(card, "citation"), f"{name}: the card's citation is stale"
    row = mechanism_row(name)
    nb = notebooks_dir() / f"{name}.ipynb"
    notebook = nb.read_text() if nb.is_file() else ""
    for where, text in (("model card", card), (f"list {name}", out.getvalue()), ("README row", row),
                        ("notebook", notebook)):
        assert "shared/seeds" not in text, f"{name}: the {where} cites a seed file, which users do not have"


def check_inertias(name):
    mech = lz.load(name)
    allow = mechanisms.get(name).variant_allow.get("consistent", frozenset())
    robot = _urdf_robot(mech.urdf)
    for link in robot.link_map.values():
        if link.inertial is None:
            continue
        check_inertia(link.name, float(link.inertial.mass), np.asarray(link.inertial.inertia),
                      semidefinite_ok=link.name in allow)
    for jid in range(1, mech.model.njoints):    # the bodies Pinocchio moves (fixed links merged)
        inertia = mech.model.inertias[jid]
        check_inertia(mech.model.names[jid], inertia.mass, inertia.inertia)


def _without_geometry(urdf: str) -> str:
    """The URDF without <visual> and <collision>: MuJoCo cannot resolve package:// meshes, and the
    joints and inertias compared here do not depend on geometry (every link gives its <inertial>)."""
    doc = xml.dom.minidom.parseString(urdf)
    for tag in ("visual", "collision"):
        for node in list(doc.getElementsByTagName(tag)):
            node.parentNode.removeChild(node)
    return doc.toxml()


MJ_TYPES = {"revolute": 3, "continuous": 3, "prismatic": 2}    # mjJNT_HINGE, mjJNT_SLIDE


def check_loaders(name):
    import mujoco
    mech = lz.load(name)
    s = mechanisms.get(name)
    robot = _urdf_robot(mech.urdf)
    assert robot.validate(), f"{name}: yourdfpy rejects the URDF"
    movable = _movable(robot)
    mj = mujoco.MjModel.from_xml_string(_without_geometry(mech.urdf))
    mj_joints = {mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_JOINT, i): i for i in range(mj.njnt)}
    assert set(mj_joints) == set(movable), f"{name}: MuJoCo joints {sorted(mj_joints)} vs URDF {sorted(movable)}"
    for jn, j in movable.items():
        i = mj_joints[jn]
        assert mj.jnt_type[i] == MJ_TYPES[j.type], f"{name}: joint {jn} is {j.type}, MuJoCo made {mj.jnt_type[i]}"
        assert mj.dof_damping[mj.jnt_dofadr[i]] == pytest.approx(_dynamics(j, "damping"), rel=1e-12, abs=0)
    # Pinocchio with the spec's root joint: one joint per URDF joint, plus the root
    root = {None: (0, 0), "free_flyer": (7, 6), "planar": (4, 3)}[s.root_joint]
    names = [n for n in mech.model.names[1:] if n in movable]
    assert sorted(names) == sorted(movable) and mech.model.njoints - 1 == len(movable) + (s.root_joint is not None)
    if s.root_joint is not None:
        assert mech.model.joints[1].shortname() == {"free_flyer": "JointModelFreeFlyer",
                                                    "planar": "JointModelPlanar"}[s.root_joint]
    assert mech.model.nv == root[1] + len(movable) and mech.model.nq >= mech.model.nv
    if s.root_joint is None:     # MuJoCo has no root joint either: the same M(q) at a random configuration
        rng = np.random.default_rng(0)
        angles = {jn: rng.uniform(-1, 1) for jn in movable}
        q = pin.neutral(mech.model)
        qpos = np.zeros(mj.nq)
        for jn, a in angles.items():
            jm = mech.model.joints[mech.model.getJointId(jn)]
            if jm.nq == 2:
                q[jm.idx_q:jm.idx_q + 2] = np.cos(a), np.sin(a)
            else:
                q[jm.idx_q] = a
            qpos[mj.jnt_qposadr[mj_joints[jn]]] = a
        data = mujoco.MjData(mj)
        data.qpos[:] = qpos
        mujoco.mj_forward(mj, data)
        Mmj = np.zeros((mj.nv, mj.nv))
        mujoco.mj_fullM(mj, data, Mmj)
        perm = [mj.jnt_dofadr[mj_joints[jn]] for jn in (mech.model.names[i] for i in range(1, mech.model.njoints))]
        Mpin = pin.crba(mech.model, mech.model.createData(), q)
        Mpin = np.triu(Mpin) + np.triu(Mpin, 1).T
        assert np.abs(Mmj[np.ix_(perm, perm)] - Mpin).max() <= SAME * np.abs(Mpin).max()


def _independent_work(mech, tr, inputs_hold: bool, friction: bool, scenario=None):
    """(W_in, W_friction) [J] at the samples, from the URDF (yourdfpy: damping, friction) and the
    actuated joint names, not from the plant. Only even samples are used (Simpson's rule)."""
    model = mech.model
    robot = _urdf_robot(mech.urdf)
    B = np.zeros((model.nv, len(mech.spec.actuated)))
    for k, jn in enumerate(mech.spec.actuated):
        B[model.joints[model.getJointId(jn)].idx_v, k] = 1.0
    if mech.spec.input_map is not None:
        # motors whose torque reacts on a moving body (twip's body, twip_extender's link 1): the spec's
        # own map, called directly (not through the plant); each is checked against a hand virtual
        # power in its mechanism's tests (test_twip hand_B, test_twip_extender virtual power)
        B = np.asarray(mech.spec.input_map(mech), dtype=float)
    dq = np.array([pin.difference(model, a, b) for a, b in zip(tr.q[:-1], tr.q[1:])])
    u = tr.u[:-1] if inputs_hold else 0.5 * (tr.u[:-1] + tr.u[1:])
    w_in = np.concatenate([[0.0], np.cumsum(np.einsum("ij,ij->i", u @ B.T, dq))])
    b, mu = np.zeros(model.nv), np.zeros(model.nv)
    if friction:
        for jn, j in _movable(robot).items():
            iv = model.joints[model.getJointId(jn)].idx_v
            b[iv], mu[iv] = _dynamics(j, "damping"), _dynamics(j, "friction")
    plant = mech.plant()
    # the library's Coulomb law: regularised -mu tanh(v / v_eps) (default), or exact stick-slip
    # (-mu sign(v) sliding, no work stuck) where a plant or scenario selects it
    if getattr(scenario, "coulomb", None) == "exact" or getattr(plant, "coulomb", "regularised") == "exact":
        coulomb = np.abs(tr.v)
    else:
        coulomb = np.tanh(tr.v / plant.v_eps) * tr.v
    power = -(tr.v ** 2) @ b - coulomb @ mu
    h = np.diff(tr.t)
    w_fr = np.zeros(len(tr.t))
    for k in range(2, len(tr.t), 2):
        w_fr[k] = w_fr[k - 2] + (h[k - 2] + h[k - 1]) / 6 * (power[k - 2] + 4 * power[k - 1] + power[k])
    return w_in, w_fr


def _simpson(t, power):
    """Cumulative integral of power [W] over the samples by Simpson's rule, at the even samples."""
    h = np.diff(t)
    w = np.zeros(len(t))
    for k in range(2, len(t), 2):
        w[k] = w[k - 2] + (h[k - 2] + h[k - 1]) / 6 * (power[k - 2] + 4 * power[k - 1] + power[k])
    return w


def _independent_element_work(mech, sc, tr):
    """Work [J] at the samples of the force elements (and of the drive of prescribed coordinates),
    from each element's declared law and frame velocities computed here (tests/_element_power.py),
    not from the plant's work_external."""
    mech, plant, _, _ = scenario_setup(mech, sc)          # the elements the scenario declares
    model = mech.model
    data = model.createData()
    power = np.zeros(len(tr.t))
    for k, (t, q, v) in enumerate(zip(tr.t, tr.q, tr.v)):
        EP.kinematics(model, data, q, v)
        terms = [EP.element_terms(model, data, e, q, v, t) for e in plant.elements]
        power[k] = sum(P for _, P in terms)
    work = _simpson(tr.t, power)
    if plant.prescribed is not None:
        work = work + _drive_work(mech, plant, sc, tr)
    return work


def _drive_work(mech, plant, sc, tr, eps=1e-6):
    """Work [J] of the drive of the prescribed coordinates at the samples. Its force follows the held
    input, which may switch at every sample, so each interval [t_k, t_k+1] is integrated on its own
    with u_k held: the trapezoid with its end corrections (Euler-Maclaurin), h/2 (P_k + P_k+1) +
    h^2/12 (P'_k - P'_k+1), error ~h^5 per interval; P' by a forward difference along the state's
    own derivative (v, a), step eps (its error ~eps P'' is negligible after the factor h^2/12)."""
    model = mech.model
    data = model.createData()

    def power(q, v, u, t):
        EP.kinematics(model, data, q, v)
        Q = [Q for Q, _ in (EP.element_terms(model, data, e, q, v, t) for e in plant.elements)]
        return _drive_power(mech, plant, sc, model, data, q, v, u, t, Q)

    def value_and_slope(k, u):
        q, v, t = tr.q[k], tr.v[k], tr.t[k]
        P, a = power(q, v, u, t)
        P1, _ = power(pin.integrate(model, q, eps * v), v + eps * a, u, t + eps)
        return P, (P1 - P) / eps

    w = np.zeros(len(tr.t))
    ends = value_and_slope(0, tr.u[0])
    for k in range(len(tr.t) - 1):
        h = tr.t[k + 1] - tr.t[k]
        if k and np.any(tr.u[k] != tr.u[k - 1]):          # the input switched at t_k
            ends = value_and_slope(k, tr.u[k])
        (P0, D0), (P1, D1) = ends, value_and_slope(k + 1, tr.u[k])
        w[k + 1] = w[k] + h / 2 * (P0 + P1) + h ** 2 / 12 * (D0 - D1)
        ends = (P1, D1)
    return w


def _drive_power(mech, plant, sc, model, data, q, v, u, t, element_forces):
    """(f_b . v_b, a): the power of the drive that imposes the prescribed coordinates b, and the
    acceleration. a_b is given, the free coordinates obey M_ff a_f = tau_f - h_f - M_fb a_b
    (Pinocchio's crba and rnea here), and f_b = (M a + h - tau)_b, with tau from the actuated joints'
    names, the URDF's damping and the elements' laws (tests/_element_power.py)."""
    assert all(Q is not None for Q in element_forces), "an element without a generalised force law here"
    pm = plant.prescribed
    _, _, ab = pm.motion(t)
    B = np.zeros((model.nv, len(mech.spec.actuated)))
    for i, jn in enumerate(mech.spec.actuated):
        B[model.joints[model.getJointId(jn)].idx_v, i] = 1.0
    tau = B @ u + sum(element_forces, np.zeros(model.nv))
    if sc.friction:      # the library's regularised Coulomb law (the exact one is not used with a drive)
        tau = tau - model.damping * v - model.friction * np.tanh(v / plant.v_eps)
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    h = pin.rnea(model, data, q, v, np.zeros(model.nv))
    b, f = pm.idx_v, pm.free
    a = np.zeros(model.nv)
    a[b] = ab
    a[f] = np.linalg.solve(M[np.ix_(f, f)], tau[f] - h[f] - M[np.ix_(f, b)] @ ab)
    return float((M[b] @ a + h[b] - tau[b]) @ v[b]), a


def check_scenarios(name):
    mech0 = lz.load(name)
    for sc_name in mech0.spec.scenarios:
        for integrator in ("rk4", "adaptive"):
            sc = mech0.spec.scenario(sc_name, mech0)
            horizon = min(HORIZON, sc.t_final)
            tr, w_el = _run_with_element_work(mech0, sc, horizon, integrator)
            # contacts and end stops that do not engage within the horizon (walking_leg's foot lands at
            # ~0.25 s; twip_extender's scenarios keep the payload inside its stroke) are checked by their
            # own tests (test_ground_contact.py, test_end_stop.py), not here
            what = f"{name}/{sc_name}/{integrator} over {horizon:g} s"
            assert tr.t[-1] == pytest.approx(horizon, abs=1e-12), what
            for field in ("q", "v", "u", "energy", "work_input", "work_friction", "work_external"):
                assert np.all(np.isfinite(getattr(tr, field))), f"{what}: {field} has NaN/inf"
            mech = mech0 if tr.variant == mech0.variant else mech0.with_variant(tr.variant)
            w_in, w_fr = _independent_work(mech, tr, as_inputs(sc.inputs, len(mech.spec.actuated)).hold, sc.friction,
                                           sc)
            data = mech.model.createData()
            T = max(pin.computeKineticEnergy(mech.model, data, q, v) for q, v in zip(tr.q, tr.v))
            dE = tr.energy - tr.energy[0]
            even = slice(0, None, 2)
            W = w_in + w_fr + w_el      # element work (dampers, contacts, pushes, a prescribed drive): from here
            scale = max(np.abs(dE).max(), np.abs(w_in).max(), np.abs(w_fr).max(), np.abs(w_el).max(), T)
            assert scale > 0, f"{what}: nothing moves"
            err = np.abs(dE - W)[even].max() / scale
            assert err <= BALANCE_TOL, (f"{what}: |E - E0 - W| = {err:.2e} of the energy scale {scale:.3g} J, with W "
                                        f"from the URDF's damping, the actuated joints and the elements' laws "
                                        f"(plant's own balance: "
                                        f"{np.abs(dE - tr.work()).max() / scale:.2e})")


def _run_with_element_work(mech0, sc, horizon, integrator):
    tr = lz.run_scenario(mech0, sc, t_final=horizon, integrator=integrator)
    mech = mech0 if tr.variant == mech0.variant else mech0.with_variant(tr.variant)
    return tr, _independent_element_work(mech, sc, tr)


def check_passive(name):
    s = mechanisms.get(name)
    assert "passive" in s.scenarios, f"{name} has no 'passive' scenario (allowed names: {', '.join(s.scenarios)})"
    mech = lz.load(name)
    sc = s.scenario("passive", mech)
    assert not sc.friction and not sc.elements, f"{name}: passive must switch friction off, add no elements"
    tr = lz.run_scenario(mech, sc, t_final=min(HORIZON, sc.t_final), integrator="adaptive")
    assert not np.abs(tr.u).any(), f"{name}: the passive scenario has inputs"
    data = mech.model.createData()
    T = max(pin.computeKineticEnergy(mech.model, data, q, v) for q, v in zip(tr.q, tr.v))
    assert T > 0, f"{name}: the passive scenario does not move"
    drift = np.abs(tr.energy - tr.energy[0]).max() / T
    assert drift < PASSIVE_DRIFT, f"{name}: passive energy drift {drift:.2e} of the largest kinetic energy"


def _has_terms(name):
    return mechanisms.get(name).printed_terms is not None


def check_printed_terms(name):
    if not _has_terms(name):
        with pytest.raises(ZooError, match="no printed terms"):
            crosscheck.run_check(name, n_states=1)
        return
    report = _report(name)
    pt = mechanisms.get(name).printed_terms
    reported = {t.term for t in report.terms}
    assert {t.name for t in pt.terms} <= reported, f"{name}: terms missing from the report"
    assert all(t.status in STATUSES for t in report.terms)
    bad = [f"{t.term}: {t.note}" for t in report.terms if t.status == "unexplained"]
    assert not bad, f"{name}: unexplained terms: " + "; ".join(bad)


def check_notebook(name, execute):
    """``execute(path)``: conftest's ``executed_notebook`` (nbclient, a fresh kernel; the docs build
    reuses the execution), which raises if a cell fails."""
    import nbformat
    path = notebooks_dir() / f"{name}.ipynb"
    assert path.is_file(), f"{path} is missing (scripts/notebook_cells/{name}.py + scripts/make_notebooks.py)"
    nb = nbformat.read(path, as_version=4)
    cells = Path(__file__).resolve().parent.parent / "scripts" / "notebook_cells" / f"{name}.py"
    if cells.is_file():
        import importlib
        import copy

        from scripts.make_notebooks import shows_figures    # the generator's one transformation of the cells
        module = importlib.import_module(f"scripts.notebook_cells.{name}")
        expected = shows_figures(copy.deepcopy(module.CELLS))
        assert [c.source for c in nb.cells] == [c.source for c in expected], \
            f"{path} differs from {cells.name}: run python scripts/make_notebooks.py {name}"
    execute(path)


ROOT_STATES = 4   # the declared equilibria at rest and random admissible states, random inputs (seeded)


def check_root_wrench(name, variant="consistent"):
    """No sky-hook, friction on (the URDF's joint friction and the friction elements: a bearing's
    friction must react on the body it is mounted on, as a motor's torque), inputs within +-1 N m or N."""
    from lagrangian_zoo import supports
    mech = lz.load(name, variant=variant)
    if mech.spec.root_joint is None:
        return   # fixed base: bolted to the world by design
    for q, v, u in supports.sample_states(mech, ROOT_STATES, seed=0):
        w = supports.root_wrench(mech, q, v, u, friction=True)
        assert w.representable(), f"{name} ({variant}): {w.describe()}"


CHECKS = {"committed_urdf": check_committed_urdf, "xacro_defaults": check_xacro_defaults,
          "model_card": check_model_card, "model_card_results": check_model_card_results,
          "readme_table": check_readme_table, "citation": check_citation,
          "inertias": check_inertias,
          "loaders": check_loaders, "scenarios": check_scenarios, "passive": check_passive,
          "printed_terms": check_printed_terms, "root_wrench": check_root_wrench}


# ---- one test per check and mechanism ---------------------------------------------------------------

@by_name
def test_committed_urdf(name):
    check_committed_urdf(name)


@by_name
def test_xacro_defaults(name):
    check_xacro_defaults(name)


@by_name
def test_model_card(name):
    check_model_card(name)


@pytest.mark.slow
@by_name
def test_model_card_results(name, shared_scenario_runs):
    # the demo scenarios' full runs, shared with the demo command's test (conftest.scenario_run)
    check_model_card_results(name)


@by_name
def test_readme_table(name):
    check_readme_table(name)


@by_name
def test_citation(name):
    check_citation(name)


@by_name
def test_inertias(name):
    check_inertias(name)


@by_name
def test_loaders(name):
    check_loaders(name)


@by_name
def test_scenarios(name):
    check_scenarios(name)


@by_name
def test_passive(name):
    check_passive(name)


@by_name
def test_printed_terms(name):
    check_printed_terms(name)


@by_name
def test_root_wrench(name):
    check_root_wrench(name)


# the papers' motor arrangements: every stator on a body the planar root keeps level
PAPER_SKY_HOOKS = (("twip", "slides"), ("twip", "slides_yaw"), ("twip", "slides_planar"), ("twip_extender", "paper"))


@pytest.mark.parametrize("name, variant", PAPER_SKY_HOOKS)
def test_root_wrench_fails_for_the_paper_arrangements(name, variant):
    """The check names what is missing: a moment the root joint must supply."""
    with pytest.raises(AssertionError, match=rf"{name} \({variant}\): the root joint must supply .* moment"):
        check_root_wrench(name, variant)


@pytest.mark.slow
@by_name
def test_notebook(name, executed_notebook):
    check_notebook(name, executed_notebook)


def test_readme_table_is_the_registry():
    """The whole generated table (no row for a mechanism that is gone): scripts/regenerate.py."""
    assert read_section(readme_path().read_text(), "mechanisms") == mechanism_table_markdown()


@pytest.mark.parametrize("name", list(BROKEN), indirect=True)
def test_broken_toys_fail_the_right_check(name):
    """Each broken toy fails the checks about its defect and passes the others (the notebook check
    is left out: it runs in a kernel process, which this file's patches do not reach)."""
    failed = set()
    for key, check in CHECKS.items():
        try:
            check(name)
        except AssertionError:
            failed.add(key)
    expected = {"zoo_toy_stale_urdf": {"committed_urdf"},
                # a wrong B: the energy balance with the independent B, and Q in the cross-check
                "zoo_toy_wrong_b": {"scenarios", "printed_terms"},
                # damping dropped by the plant (its own work balance still closes): the energy balance
                "zoo_toy_no_damping": {"scenarios"}}[name]
    assert failed == expected, BROKEN[name]


def test_checks_are_the_documented_ones():
    listed = re.findall(r"^  (\w+) {2,}", __doc__, re.M)
    assert listed == [*CHECKS, "notebook"]
    assert {f"test_{k}" for k in listed} <= set(globals())


def test_citation_formats():
    """The one-line reference, typed by hand for a full and for a title-only citation."""
    from lagrangian_zoo.spec import Citation
    full = Citation(title="A New Configuration", authors=("Goher, K.", "Tokhi, M. O.", "Third, A."),
                    kind="journal article", venue="J. Example 3(2), 1-9", year=2010, doi="10.1000/xyz")
    assert full.text() == ('Goher, K., Tokhi, M. O. and Third, A. (2010). "A New Configuration". '
                           'J. Example 3(2), 1-9. Journal article. doi:10.1000/xyz.')
    assert full.markdown().endswith("[doi:10.1000/xyz](https://doi.org/10.1000/xyz).")
    assert full.short() == 'Goher et al. 2010: "A New Configuration"'
    bare = Citation(title="Design of X", kind="article", note="no authors known")
    assert bare.text() == '"Design of X". Article (no authors known).' and bare.short() == '"Design of X"'
    dated = Citation(title="Design of Y", kind="journal article", year=1999)
    assert dated.short() == '"Design of Y" (1999)'
