"""rail_vehicle: the paper's printed quantities (sections 3-7) against Pinocchio, term by term.

Until the generic "quantity" kind of the cross-check is on main, every printed quantity of
``rail_vehicle.paper.PRINTED_QUANTITIES`` (and the energies E12, D12, E24, D24) is checked here directly:
as printed it agrees with the reference, or it is one of the named corrections, whose corrected
expression agrees. References: Pinocchio on this model (rotation matrices, sweeping matrix, the
force elements' energies) or on the paper's own relative tree (``rail_vehicle.paper_tree.paper_tree``).

Tolerances: 1e-12 for the rotation identities (round-off of products of sines); the energies and
the generalised forces are compared by their order of agreement (error ratios as the
displacement halves), not by a fixed tolerance.
"""
import re

import numpy as np
import pinocchio as pin
import pytest
import sympy

import lagrangian_zoo as lz
from lagrangian_zoo.mechanisms.rail_vehicle.model import index, suspension_elements
from lagrangian_zoo.mechanisms.rail_vehicle.paper import (CORRECTIONS, E12_PRINTED, E24_PRINTED, EQ26,
                                                         PRINTED_QUANTITIES, REFERENCES, SUSPENSION_TERMS,
                                                         suspension_text)
from lagrangian_zoo.mechanisms.rail_vehicle.paper_tree import paper_symbols, paper_tree, paper_tree_state

PRINTED = {d["name"]: d for d in PRINTED_QUANTITIES}


def _expr(text):
    names = set(re.findall(r"[A-Za-z_][A-Za-z_0-9]*", text)) - {"sin", "cos", "tan", "sqrt"}
    return sympy.parse_expr(text, local_dict={n: sympy.Symbol(n) for n in names})


def _eval(text, values):
    e = _expr(text)
    return float(e.subs({s: values[s.name] for s in e.free_symbols}))


@pytest.fixture(scope="module")
def mech():
    return lz.load("rail_vehicle")


def _classify(names, reference, samples, tol):
    """{name: status}: 'agrees' as printed, 'corrected' (printed differs, the correction agrees),
    'unexplained'."""
    out = {}
    for name in names:
        printed = max(abs(_eval(PRINTED[name]["printed"], v) - reference(name, v)) for v in samples)
        if printed < tol:
            out[name] = "agrees"
            continue
        fix = CORRECTIONS.get(name)
        ok = fix is not None and max(abs(_eval(fix[0], v) - reference(name, v)) for v in samples) < tol
        out[name] = "corrected" if ok else "unexplained"
    return out


def _angles(rng, n=12):
    return [dict(zip(("psi1", "phi1", "theta1"), rng.uniform(-np.pi, np.pi, 3))) for _ in range(n)]


def _car_body_rotations(mech, v):
    model, data = mech.model, mech.model.createData()
    p = np.zeros(mech.coordinates.size)
    for k in ("psi1", "phi1", "theta1"):
        p[index(k)] = v[k]
    q, _ = mech.to_model(p)
    pin.framesForwardKinematics(model, data, q)
    R = {n: data.oMf[model.getFrameId(n)].rotation for n in ("car_body_yaw_link", "car_body_pitch_link", "car_body")}
    return {"T1": R["car_body"].T, "psi": R["car_body_yaw_link"].T,
            "phi": (R["car_body_yaw_link"].T @ R["car_body_pitch_link"]).T,
            "theta": (R["car_body_pitch_link"].T @ R["car_body"]).T}


def test_euler_matrices_and_T1_against_pinocchio(mech):
    """Eqs. 4-8: [psi1], [phi1], [theta1] and T1 = [theta][phi][psi] against Pinocchio's car body
    rotation (T = R^T, R = Rz Ry Rx of the chain yaw-pitch-roll). The corrected entries, by name:
    T1_22 (drops sin psi sin phi sin theta), T1_32 and T1_33 (sin psi sin phi cos theta moved)."""
    rng = np.random.default_rng(0)
    samples = _angles(rng)
    cache = {}

    def ref(name, v):
        key = tuple(v.values())
        if key not in cache:
            cache[key] = _car_body_rotations(mech, v)
        matrix, ij = name.split("_")
        return cache[key][matrix][int(ij[0]) - 1, int(ij[1]) - 1]

    names = [n for n, d in PRINTED.items() if d["reference"] in ("T1", "psi", "phi", "theta")]
    status = _classify(names, ref, samples, 1e-12)
    assert len(names) == 36
    assert {n for n, s in status.items() if s != "agrees"} == {"T1_22", "T1_32", "T1_33"}
    assert {status[n] for n in ("T1_22", "T1_32", "T1_33")} == {"corrected"}


def test_sweeping_matrix_S1_against_pinocchio(mech):
    """Eq. 16: omega1 (body axes) = S1 (theta1', phi1', psi1'): S1 is the car body's angular
    Jacobian in its own (LOCAL) axes, columns of the roll, pitch and yaw joints."""
    model, data = mech.model, mech.model.createData()
    fid = model.getFrameId("car_body")
    cols = [model.joints[model.getJointId(f"car_body_{j}")].idx_v for j in ("roll", "pitch", "yaw")]
    rng = np.random.default_rng(1)
    for v in _angles(rng, 8):
        p = np.zeros(mech.coordinates.size)
        for k, x in v.items():
            p[index(k)] = x
        q, _ = mech.to_model(p)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL)[3:, cols]
        for i in range(9):
            assert _eval(PRINTED[f"S1_{i // 3 + 1}{i % 3 + 1}"]["printed"], v) == pytest.approx(J[i // 3, i % 3],
                                                                                              abs=1e-12)


def test_bolster_angular_velocity_eq20_against_the_paper_tree(mech):
    """Eqs. 17-20: the bolster rolls by theta2 relative to the car body (the paper's tree): its
    body-axis angular velocity from Pinocchio on that tree. As printed eq. 20 multiplies by
    (theta1' + theta2', phi1', phi1'); the third entry must be psi1' (eq. 17)."""
    tree = paper_tree(mech, "eq. 31")
    data = tree.createData()
    fid = tree.getFrameId("bolster2")
    rng = np.random.default_rng(2)
    samples = []
    for a in _angles(rng, 8):
        rates = {f"d{k}": rng.uniform(-2, 2) for k in ("psi1", "phi1", "theta1", "theta2")}
        v = {**a, "theta2": rng.uniform(-1, 1), **rates}
        samples.append(v)

    def ref(name, v):
        q, qd = paper_tree_state(tree, v)
        pin.forwardKinematics(tree, data, q, qd)
        return pin.getFrameVelocity(tree, data, fid, pin.ReferenceFrame.LOCAL).angular[int(name[-1]) - 1]

    status = _classify(["omega2_1", "omega2_2", "omega2_3"], ref, samples, 1e-12)
    assert set(status.values()) == {"corrected"}


def test_potentials_eqs_27_to_34(mech):
    """V1 (eq. 29) against Pinocchio's potential of the car body (up to its nominal height: the
    paper's origin is the car body's initial centre of mass); eq. 28's sign is corrected. V2 (eq. 34)
    against the bolster's centre-of-mass height on the paper's tree with eq. 31's convention (y2, z2
    along the car body's axes); with eq. 39's convention (along the bolster's own, rolled axes) eq. 34
    no longer holds: the paper is inconsistent there."""
    p = mech.params
    model, data = mech.model, mech.model.createData()
    rng = np.random.default_rng(3)
    sym = paper_symbols(p)
    trees = {k: paper_tree(mech, k) for k in ("eq. 31", "eq. 39")}
    errors = {"V1": 0.0, "V1_eq28": 0.0, "V1_eq28_fixed": 0.0, "V2_31": 0.0, "V2_39": 0.0}
    for _ in range(8):
        v = {**dict(zip(("psi1", "phi1", "theta1", "theta2"), rng.uniform(-0.5, 0.5, 4))),
             **dict(zip(("z1", "y2", "z2", "zST1", "zST2"), rng.uniform(-0.3, 0.3, 5))), **sym,
             "m_c": p["m_c"], "m_b": p["m_b"], "g": p["g"]}
        pp = np.zeros(mech.coordinates.size)
        for k in ("z1", "psi1", "phi1", "theta1"):
            pp[index(k)] = v[k]
        q, _ = mech.to_model(pp)
        pin.framesForwardKinematics(model, data, q)
        z_world = data.oMf[model.getFrameId("car_body")].translation[2]
        V1_ref = p["m_c"] * p["g"] * (z_world - p["z_c"] - v["zST1"])
        errors["V1"] = max(errors["V1"], abs(_eval(PRINTED["V1"]["printed"], v) - V1_ref))
        errors["V1_eq28"] = max(errors["V1_eq28"], abs(_eval(PRINTED["V1_eq28"]["printed"], v) - V1_ref))
        errors["V1_eq28_fixed"] = max(errors["V1_eq28_fixed"], abs(_eval(CORRECTIONS["V1_eq28"][0], v) - V1_ref))
        for key, tree in trees.items():
            td = tree.createData()
            pin.framesForwardKinematics(tree, td, paper_tree_state(tree, v)[0])
            z2 = td.oMf[tree.getFrameId("bolster2")].translation[2] - p["z_c"]
            V2_ref = p["m_b"] * p["g"] * (z2 - v["zST2"])
            e = "V2_31" if key == "eq. 31" else "V2_39"
            errors[e] = max(errors[e], abs(_eval(PRINTED["V2"]["printed"], v) - V2_ref))
    scale = p["m_c"] * p["g"]
    assert errors["V1"] < 1e-9 * scale and errors["V1_eq28_fixed"] < 1e-9 * scale
    assert errors["V1_eq28"] > 0.1 * scale * 0.01
    assert errors["V2_31"] < 1e-9 * p["m_b"] * p["g"]
    assert errors["V2_39"] > 1e-3 * p["m_b"] * p["g"]


def _element_energy(mech, names, p_state, pd_state, params):
    model, data = mech.model, mech.model.createData()
    els = [e.bind(model) for e in suspension_elements(params) if e.frame_a.rsplit("_", 1)[0] in names]
    q, v = mech.to_model(p_state, pd_state)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    return (sum(e.potential_energy(model, data, q) for e in els),
            sum(e.dissipation(model, data, q, v) for e in els))


@pytest.mark.parametrize("pair, names, dofs", [
    ("12", ("cb2_L", "cb2_R"), ("y1", "z1", "theta1", "phi1", "psi1", "y2", "z2", "theta2")),
    ("24", ("sec2_L", "sec2_R"), ("y2", "z2", "theta2", "y4", "z4", "theta4", "phi4", "psi4")),
])
def test_suspension_energies_eqs_35_36_to_second_order(mech, pair, names, dofs, capsys):
    """The nonlinear force elements' strain energy and Rayleigh function against the paper's
    quadratic forms at small displacements eps * u from the unloaded position. Corrected, they
    agree to second order: the difference is cubic, so it falls by ~8 when eps halves (relative
    error by ~2). As printed they do not (the missing side, the roll terms): the relative error
    stays of order one. The paper has no anti-roll bar: k_arb = 0 here; side-bearing dampers set."""
    params = {**mech.params, "k_arb": 0.0, "cz_cb": 3.0e4, "cy_cb": 2.0e4}
    sym = paper_symbols(params)
    rng = np.random.default_rng(4)
    u = {k: rng.uniform(-1, 1) for k in dofs}
    ud = {k: rng.uniform(-1, 1) for k in dofs}
    errs, printed_rel = [], []
    for eps in (0.02, 0.01, 0.005):
        ps, pds = np.zeros(mech.coordinates.size), np.zeros(mech.coordinates.size)
        values = dict(sym)
        for k in dofs:
            ps[index(k)] = eps * u[k]
            pds[index(k)] = ud[k]
            values[k], values["d" + k] = eps * u[k], ud[k]
        V, D = _element_energy(mech, names, ps, pds, params)
        Vc, Dc = _eval(CORRECTIONS["E" + pair][0], values), _eval(CORRECTIONS["D" + pair][0], values)
        errs.append((abs(V - Vc), abs(D - Dc)))
        Vp = _eval({"12": E12_PRINTED, "24": E24_PRINTED}[pair], values)
        printed_rel.append(abs(V - Vp) / V)
        # the Rayleigh function at a fixed rate and a small displacement: its error is first order
        assert abs(D - Dc) < 0.05 * D
    ratios = [errs[i][0] / errs[i + 1][0] for i in range(2)]
    d_ratios = [errs[i][1] / errs[i + 1][1] for i in range(2)]
    with capsys.disabled():
        print(f"\nE{pair}: |V - V_paper| = {[f'{e[0]:.3g}' for e in errs]} J, ratios {np.round(ratios, 2)}; "
              f"D{pair} ratios {np.round(d_ratios, 2)}; printed relative error {np.round(printed_rel, 3)}")
    assert all(7.0 < r < 9.0 for r in ratios)          # cubic: the quadratic forms agree
    assert all(1.6 < r < 2.4 for r in d_ratios)         # D: first order in the displacement (ratio -> 2)
    assert min(printed_rel) > 0.01                       # as printed: wrong at second order


def test_generalised_forces_eqs_47_48_against_jacobian_transpose(mech, capsys):
    """Q = sum_j J_j^T F_j over the front bogie's four contact points, Pinocchio frame Jacobians on
    the paper's tree (eq. 39: y2 along the bolster's rolled axes), F_j = (0, F_Yj, F_Zj) (Fig. 8).
    Q_y1 = sum F_Y exactly (y1 is a track-frame translation); Q_y2 of eq. 48 is first order in the
    angles: its error falls by ~4 when all angles halve; at 0.5 rad it is off by more than 5 %."""
    tree = paper_tree(mech, "eq. 39")
    data = tree.createData()
    rng = np.random.default_rng(5)
    F = {j: np.array([0.0, rng.uniform(-2e4, 2e4), rng.uniform(4e4, 7e4)]) for j in range(1, 5)}
    dirs = {n: rng.uniform(-1, 1) for n in tree.names[1:] if n[0] in "pt"}
    iy1 = tree.joints[tree.getJointId("y1")].idx_v
    iy2 = tree.joints[tree.getJointId("y2")].idx_v
    err = []
    for eps in (0.2, 0.1, 0.05, 0.5):
        v = {n: eps * x for n, x in dirs.items()}
        q, _ = paper_tree_state(tree, v)
        pin.computeJointJacobians(tree, data, q)
        pin.updateFramePlacements(tree, data)
        Q = sum(pin.getFrameJacobian(tree, data, tree.getFrameId(f"contact{j}"),
                                     pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3].T @ F[j] for j in F)
        values = {**v, **{f"F_Y{j}": F[j][1] for j in F}, **{f"F_Z{j}": F[j][2] for j in F}}
        assert Q[iy1] == pytest.approx(_eval(PRINTED["Qy1"]["printed"], values), rel=1e-12)
        err.append(abs(Q[iy2] - _eval(PRINTED["Qy2"]["printed"], values)) / abs(Q[iy2]))
    ratios = [err[0] / err[1], err[1] / err[2]]
    with capsys.disabled():
        print(f"\nQy2 relative error at 0.2, 0.1, 0.05, 0.5 rad: {np.round(err, 5)}; ratios {np.round(ratios, 2)}")
    assert all(3.5 < r < 4.5 for r in ratios)
    assert err[3] > 0.05


# ---- eq. 26 and eqs. 35-36 term by term, as the cross-check classifies them (issue 19) ------------

def _text_value(text, values):
    return _eval(suspension_text(text), values)


def test_eq26_kinetic_energy_of_translation_against_pinocchio(mech):
    """Eq. 26 prints K = 1/2 rho^T M rho'. The car body's kinetic energy from Pinocchio
    (1/2 v^T I v of its link's spatial velocity and inertia, Inertia.vtiv) with only y1', z1' nonzero is
    the kinetic energy of that translation: 1/2 m_c (y1'^2 + z1'^2) agrees to 1e-12 relative
    (round-off), the printed form does not (a position times a velocity)."""
    model, data = mech.model, mech.model.createData()
    rng = np.random.default_rng(26)
    iy, iz = index("y1"), index("z1")
    jid = model.frames[model.getFrameId("car_body")].parentJoint
    printed_err = 0.0
    for _ in range(6):
        p = rng.uniform(-0.01, 0.01, mech.coordinates.size)
        pd = np.zeros(mech.coordinates.size)
        pd[[iy, iz]] = rng.uniform(-1, 1, 2)
        q, v = mech.to_model(p, pd)
        pin.forwardKinematics(model, data, q, v)
        K = 0.5 * model.inertias[jid].vtiv(data.v[jid])
        values = {"m_c": mech.params["m_c"], "y1": p[iy], "z1": p[iz], "dy1": pd[iy], "dz1": pd[iz]}
        assert _eval(EQ26[3], values) == pytest.approx(K, rel=1e-12)
        full = {**{n: p[i] for i, n in enumerate(mech.coordinates.names)},
                **{"d" + n: pd[i] for i, n in enumerate(mech.coordinates.names)}}
        assert REFERENCES["K1_trans"](mech, full) == pytest.approx(K, rel=1e-12)   # the cross-check's reference
        printed_err = max(printed_err, abs(_eval(EQ26[1], values) - K) / K)
    assert printed_err > 0.5


def _linear_deflections(mech, com=False):
    """{element: D} with Delta = D p to first order about p = 0 (rows x, y, z of frame_a at rest, then
    the relative rotation about frame_a's x), by central differences of the frames' placements from
    Pinocchio (step 1e-6: truncation ~1e-12, round-off ~1e-10 relative); com: the attachment points
    moved to their bodies' centre-of-mass heights (the paper's form, variant com_attachments)."""
    model, data = mech.model, mech.model.createData()
    n = mech.coordinates.size
    names = ("cb2_L", "cb2_R", "sec2_L", "sec2_R")

    def points(p):
        q, _ = mech.to_model(p)
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        out = {}
        for e in names:
            pts = []
            for side in "ab":
                f = model.frames[model.getFrameId(f"{e}_{side}")]
                j = f.parentJoint
                local = f.placement.translation.copy()
                if com:
                    local[2] = model.inertias[j].lever[2]     # body axes are the world's at p = 0
                pts.append((data.oMi[j].act(local), data.oMi[j].rotation @ f.placement.rotation))
            out[e] = pts
        return out

    rest = points(np.zeros(n))

    def deflection(pts, e):
        # the displacement of b's point relative to a's, in a's axes at rest (with the points at the COM
        # heights they do not coincide at rest: their separation is constant, not a deflection)
        (pa, Ra), (pb, Rb) = pts
        Ra0 = rest[e][0][1]
        return np.append(Ra0.T @ (pb - pa), pin.log3(Ra.T @ Rb)[0])
    h = 1e-6
    D = {e: np.zeros((4, n)) for e in names}
    for k in range(n):
        dp = np.zeros(n)
        dp[k] = h
        plus, minus = points(dp), points(-dp)
        for e in names:
            D[e][:, k] = (deflection(plus[e], e) - deflection(minus[e], e)) / (2 * h)
    return D


def test_eqs_35_36_term_by_term_against_the_springs_linearised(mech):
    """Each spring and damper term of eqs. 35-36 against the model's suspension linearised about the
    unloaded position (written here from Pinocchio's frame placements and the Bushings' declared
    coefficients: V = 1/2 k Delta_c^2, D = 1/2 c Delta_c'^2 with Delta = D p, D by central differences):
    the statuses the cross-check gives. Agree as printed: E12_z1. Paper typos, their corrections
    agreeing: E12_z2 (the stray k of 'k k_CB^z', k any value but 1), D12_z1, D12_z2, D24_z1, D24_z2
    (displacements printed for rates), E24_z (the -t_B side missing). With the attachment points at
    the centres of mass (the paper's form): E12_y, E24_y, E24_psi, D24_y agree as printed, D12_y once its
    rates are dotted; E24_roll (the anti-roll bar, not in the paper) is the model's only. Tolerance
    1e-7 relative (the central differences' round-off, above)."""
    p = mech.params
    rng = np.random.default_rng(35)
    D = {False: _linear_deflections(mech), True: _linear_deflections(mech, com=True)}
    coef = {"cb": (0.0, p["ky_cb"], p["kz_cb"]), "sec": (p["kx_s"], p["ky_s"], p["kz_s"])}
    damp = {"cb": (0.0, 1.0, 1.0), "sec": (0.0, p["cy_s"], p["cz_s"])}   # eq. 35's dampers per unit c

    def ref(term, x, xd, com):
        names, comp, what = {t[0]: t[3] for t in SUSPENSION_TERMS}[term]
        total = 0.0
        for e in names:
            kind = e.split("2")[0]
            if comp == 3:
                total += 0.5 * p["k_arb"] / 2 * (D[com][e][3] @ x) ** 2
            elif what == "V":
                total += 0.5 * coef[kind][comp] * (D[com][e][comp] @ x) ** 2
            else:
                total += 0.5 * damp[kind][comp] * (D[com][e][comp] @ xd) ** 2
        return total
    sym = {**{k: float(v) for k, v in p.items()}, "k": 1.7}
    # the cross-check's references (rail_vehicle._REF, frame Jacobians at rest) equal this computation
    x, xd = rng.uniform(-0.01, 0.01, mech.coordinates.size), rng.uniform(-0.1, 0.1, mech.coordinates.size)
    values = {**{n: x[i] for i, n in enumerate(mech.coordinates.names)},
              **{"d" + n: xd[i] for i, n in enumerate(mech.coordinates.names)}}
    for variant, com in (("consistent", False), ("com_attachments", True)):
        m = mech.with_variant(variant)
        for term, *_ in SUSPENSION_TERMS:
            r = ref(term, x, xd, com)
            assert REFERENCES[term](m, values) == pytest.approx(r, rel=1e-7, abs=1e-9 * abs(r) + 1e-30), (variant, term)
    assert REFERENCES["E24_roll"](mech.with_variant("no_anti_roll_bar"), values) == 0.0
    status = {}
    for term, printed, _, _, corrected, _ in SUSPENSION_TERMS:
        errs = {"printed": 0.0, "corrected": 0.0, "printed_com": 0.0, "corrected_com": 0.0}
        for _ in range(4):
            x, xd = rng.uniform(-0.01, 0.01, mech.coordinates.size), rng.uniform(-0.1, 0.1, mech.coordinates.size)
            values = {**sym, **{n: x[i] for i, n in enumerate(mech.coordinates.names)},
                      **{"d" + n: xd[i] for i, n in enumerate(mech.coordinates.names)}}
            for com in (False, True):
                r = ref(term, x, xd, com)
                scale = max(abs(r), 1e-300)
                suffix = "_com" if com else ""
                errs["printed" + suffix] = max(errs["printed" + suffix],
                                               abs((_text_value(printed, values) if printed else 0.0) - r) / scale)
                if corrected:
                    errs["corrected" + suffix] = max(errs["corrected" + suffix],
                                                     abs(_text_value(corrected, values) - r) / scale)
        if errs["printed"] < 1e-7:
            status[term] = "agrees"
        elif errs["printed_com"] < 1e-7:
            status[term] = "attachments at the COM"
        elif corrected and errs["corrected"] < 1e-7:
            status[term] = "typo"
        elif corrected and errs["corrected_com"] < 1e-7:
            status[term] = "typo, attachments at the COM"
        else:
            status[term] = "unexplained"
        if term == "E24_roll":
            status[term] = "not in the paper" if errs["printed"] > 0.5 else "agrees"
    assert status == {"E12_z1": "agrees", "E12_z2": "typo", "E12_y": "attachments at the COM",
                      "D12_z1": "typo", "D12_z2": "typo", "D12_y": "typo, attachments at the COM",
                      "E24_z": "typo", "E24_y": "attachments at the COM", "E24_psi": "attachments at the COM",
                      "E24_roll": "not in the paper", "D24_z1": "typo", "D24_z2": "typo",
                      "D24_y": "attachments at the COM"}
