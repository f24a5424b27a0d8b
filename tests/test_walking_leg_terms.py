"""walking_leg: the paper's kinematics (eqs. 9, 11-17) and dynamics terms (eqs. 21, 23, 24) against
Pinocchio, in the cross-check's "quantity" shape (term, printed, reference function), classified
here directly: agrees / paper typo / unreadable / unexplained (the generic cross-check of branch i7
classifies the same data once it is merged).

Tolerance 1e-9 relative to each term's scale (max |reference| over the states, floor 1e-3 of the
group's): both sides are double-precision evaluations of the same geometry (~1e-15); the
smallest real discrepancy here (a printed 0 for L4 S234 ~ 0.01 m) is ~1e-2."""
import math

import numpy as np
import pinocchio as pin
import pytest
import sympy as sp

import lagrangian_zoo as lz
from lagrangian_zoo.mechanisms.walking_leg import model as WM, newton_euler as WNE, paper as WP

TOL = 1e-9
N_STATES = 12


def _classify():
    mech = lz.load("walking_leg")
    rows, refs = WP.printed_term_data()
    rng = np.random.default_rng(17)
    names = WM.COORDINATES.names
    states = []
    for _ in range(N_STATES):
        values = {}
        for n in names:
            lo, hi = WP.TERM_RANGES.get(n, (-1.0, 1.0) if n.startswith("R0") else (-math.pi, math.pi))
            values[n] = rng.uniform(lo, hi)
            values["d" + n] = rng.uniform(-5, 5)
        states.append(values)
    params = {k: float(v) for k, v in mech.params.items()}
    out = {}
    for name, printed, eq, ref, unreadable, corrected, _reason in rows:
        printed = "0" if printed is None and not unreadable else printed   # not printed: counts as 0
        reference = np.array([refs[ref](mech, v) for v in states])
        scale = max(np.abs(reference).max(), 1e-3)

        def err(text):
            if text is None:
                return math.inf
            expr = sp.sympify(text)
            syms = sorted(expr.free_symbols, key=str)
            f = sp.lambdify(syms, expr, "numpy")
            vals = np.array([float(f(*[{**params, **v}[str(s)] for s in syms])) for v in states])
            return np.abs(vals - reference).max() / scale

        e_printed, e_corrected = err(printed), err(corrected)
        if printed is not None and e_printed < TOL:
            status = "agrees"
        elif printed is not None and e_corrected < TOL:
            status = "paper typo"
        elif printed is None and unreadable and e_corrected < TOL:
            status = "unreadable"
        else:
            status = "unexplained"
        out[name] = (status, e_printed, e_corrected, eq)
    return out


@pytest.fixture(scope="module")
def table():
    return _classify()


EXPECTED = {   # the chosen readings: eq. 22 in joint rates, eq. 23 in the foot frame (model card, "Readings")
    "paper typo": {"A_13", "G_11", "G_22", "b12", "b13", "b14", "b31", "b41", "b26", "b27", "b35",
                   "b28", "b29", "b2_10", "b38", "b39", "b3_10", "eq6_FG1", "eq6_FG2"},
    "unreadable": {"A10_31", "A10_32", "A10_33", "h11", "h22", "h23", "h24", "h33", "h34",
                   "G_23", "G_32", "G_42", "G_43", "b45", "b46", "b47"},
}


def test_every_term_is_explained(table):
    statuses = {k: v[0] for k, v in table.items()}
    assert "unexplained" not in statuses.values(), {k: v for k, v in table.items() if v[0] == "unexplained"}
    for status, names in EXPECTED.items():
        assert {k for k, s in statuses.items() if s == status} == names, status
    assert len(table) == 9 + 3 + 9 + 27 + 12 + 12 + 10 + 12 + 12 + 2 + 28 + 6   # eq. 6: 2; B's omitted: 6
    print("\n".join(f"{k:10s} {v[0]:12s} printed {v[1]:.1e} corrected {v[2]:.1e}  {v[3]}" for k, v in table.items()))


def test_typos_are_real_discrepancies(table):
    """Each paper typo's printed form is far from the reference (not round-off): > 1e-3 relative."""
    for name, (status, e_printed, _, _) in table.items():
        if status == "paper typo":
            assert e_printed > 1e-3, name


# ---- eqs. 25-39 term by term (issue 19) ---------------------------------------------------------

def _pinocchio_base_terms(mech, p, pd, pdd):
    """The base-motion parts of eqs. 25-39 from Pinocchio alone, E components: the body's angular
    acceleration (a0), the shoulder's acceleration (a1), and per link the COM acceleration (p_i) and
    the rate of angular momentum about the COM (Q_i) with the base moving minus the same with the
    base held still (same q and leg rates, leg accelerations zero: what is left is what the base
    motion adds); d_i along the joint axes = -(rnea moving - rnea still). Base state from Pinocchio's
    rpy functions: R_wb = P rpy(phi, theta, psi) P, r_w = P R0."""
    model, data = mech.model, mech.model.createData()
    P = WM.P
    rpy, drpy, ddrpy = p[3:6], pd[3:6], pdd[3:6]
    R = P @ pin.rpy.rpyToMatrix(*rpy) @ P
    q = pin.neutral(model)
    q[:3], q[3:7], q[7:11] = P @ p[:3], pin.Quaternion(R).coeffs(), p[6:]
    w_b = P @ (pin.rpy.computeRpyJacobian(rpy, pin.ReferenceFrame.LOCAL) @ drpy)
    dw_b = P @ (pin.rpy.computeRpyJacobian(rpy, pin.ReferenceFrame.LOCAL) @ ddrpy
                + pin.rpy.computeRpyJacobianTimeDerivative(rpy, drpy, pin.ReferenceFrame.LOCAL) @ drpy)
    v_lin = R.T @ (P @ pd[:3])
    moving_v = np.concatenate([v_lin, w_b, pd[6:]])
    moving_a = np.concatenate([R.T @ (P @ pdd[:3]) - np.cross(w_b, v_lin), dw_b, np.zeros(4)])
    still_v = np.concatenate([np.zeros(6), pd[6:]])

    def link_terms(v, a):
        pin.forwardKinematics(model, data, q, v, a)
        out = {}
        for k, name in enumerate(WM.LEG_JOINTS, start=1):
            j = model.getJointId(name)
            Rj, vj, aj, Y = data.oMi[j].rotation, data.v[j], data.a[j], model.inertias[j]
            c, w, al = Y.lever, vj.angular, aj.angular
            v_c = vj.linear + np.cross(w, c)
            out[f"p{k}"] = P @ Rj @ (aj.linear + np.cross(al, c) + np.cross(w, v_c))
            out[f"Q{k}"] = P @ Rj @ (Y.inertia @ al + np.cross(w, Y.inertia @ w))
        s = model.getJointId("shoulder")
        out["a1"] = P @ data.oMi[s].rotation @ (data.a[s].linear + np.cross(data.v[s].angular, data.v[s].linear))
        out["a0"] = P @ R @ data.a[1].angular
        out["tau"] = pin.rnea(model, data, q, v, a)[6:]
        return out
    mov, sti = link_terms(moving_v, moving_a), link_terms(still_v, np.zeros(model.nv))
    ref = {k: mov[k] - sti[k] for k in mov if k != "tau"}
    ref["a0"], ref["a1"] = mov["a0"], mov["a1"]
    for i in range(4):
        ref[f"d{i + 1}_axis"] = -(mov["tau"][i] - sti["tau"][i])
    return ref


BASE_TERMS = ["a0", "a1", "p1", "p2", "p3", "p4", "Q1", "Q2", "Q3", "Q4", "d1_axis", "d2_axis", "d3_axis", "d4_axis"]


@pytest.fixture(scope="module")
def base_errors():
    """Max relative error of each term of eqs. 25-39 (as printed, and with eq. 34 corrected) against
    Pinocchio over 20 random states with base motion; relative to the term's largest magnitude."""
    mech = lz.load("walking_leg")
    rng = np.random.default_rng(25)
    errs = {"printed": {k: 0.0 for k in BASE_TERMS}, "corrected": {k: 0.0 for k in BASE_TERMS}}
    scales = {k: 0.0 for k in BASE_TERMS}
    rows = []
    for _ in range(20):
        p = np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-3, 3, 1), rng.uniform(-1.3, 1.3, 1),
                            rng.uniform(-3, 3, 5)])
        pd, pdd = rng.uniform(-3, 3, 10), rng.uniform(-20, 20, 10)
        ref = _pinocchio_base_terms(mech, p, pd, pdd)
        rows.append((ref, WNE.base_motion_terms(mech.params, p, pd, pdd),
                     WNE.base_motion_terms(mech.params, p, pd, pdd, q4_as_printed=False)))
    for ref, _, _ in rows:
        for k in BASE_TERMS:
            scales[k] = max(scales[k], float(np.max(np.abs(ref[k]))))
    for ref, printed, corrected in rows:
        for k in BASE_TERMS:
            errs["printed"][k] = max(errs["printed"][k], float(np.max(np.abs(printed[k] - ref[k]))) / scales[k])
            errs["corrected"][k] = max(errs["corrected"][k], float(np.max(np.abs(corrected[k] - ref[k]))) / scales[k])
    return errs


def test_eqs_25_to_39_term_by_term(base_errors, capsys):
    """Each readable vector of eqs. 25-39 against Pinocchio (1e-10 relative: both are double-precision
    evaluations of the same kinematics, ~1e-15): a0, a1, p1-p4, Q1-Q3 agree as printed (p2 follows the
    pattern of eqs. 27, 29, 30: eq. 28 is missing); Q4 (eq. 34) does not: its last bracket has I3 for
    I4 (off by more than 1e-3); every d_i contains Q4 and so is off as printed, and agrees once Q4 is
    corrected."""
    with capsys.disabled():
        print("\n" + "\n".join(f"{k:8s} printed {base_errors['printed'][k]:.1e}  corrected "
                                f"{base_errors['corrected'][k]:.1e}" for k in BASE_TERMS))
    for k in BASE_TERMS:
        assert base_errors["corrected"][k] < 1e-10, k
    agree = {k for k in BASE_TERMS if base_errors["printed"][k] < 1e-10}
    assert agree == {"a0", "a1", "p1", "p2", "p3", "p4", "Q1", "Q2", "Q3"}
    for k in ("Q4", "d1_axis", "d2_axis", "d3_axis", "d4_axis"):
        assert base_errors["printed"][k] > 1e-3, k


# ---- the readings of eqs. 22 and 23, against sympy and Pinocchio written here (issue 19) ----------

def _planar_chain():
    """Sympy: the hip-knee-foot chain's mass matrix (q2, q3, q4) from its kinetic energy, links along
    their absolute angles t2 = q2, t3 = q2 + q3, t4 = q2 + q3 + q4 in the leg plane (COM on the link
    axis, eq. 9), and its Christoffel symbols: coef[(i, j, k)] = the coefficient of q_j' q_k' (j <= k)
    in row i's velocity torque."""
    q = sp.symbols("q2 q3 q4")
    qd = sp.symbols("dq2 dq3 dq4")
    L2, L3, xC2, xC3, xC4, m2, m3, m4, I2, I3, I4 = sp.symbols("L2 L3 xC2 xC3 xC4 m2 m3 m4 I2_33 I3_33 I4_33")
    t = [q[0], q[0] + q[1], q[0] + q[1] + q[2]]
    joint = [sp.Matrix([0, 0]), L2 * sp.Matrix([sp.sin(t[0]), sp.cos(t[0])])]
    joint.append(joint[1] + L3 * sp.Matrix([sp.sin(t[1]), sp.cos(t[1])]))
    T = 0
    for k, (m, xc, inertia) in enumerate(((m2, xC2, I2), (m3, xC3, I3), (m4, xC4, I4))):
        c = joint[k] + xc * sp.Matrix([sp.sin(t[k]), sp.cos(t[k])])
        v = c.jacobian(q) * sp.Matrix(qd)
        w = sum(sp.diff(t[k], qq) * d for qq, d in zip(q, qd))
        T += sp.Rational(1, 2) * (m * (v.T * v)[0] + inertia * w ** 2)
    H = sp.Matrix(3, 3, lambda i, j: sp.diff(T, qd[i], qd[j]))
    coef = {}
    for i in range(3):
        for j in range(3):
            for k in range(j, 3):
                gam = (sp.diff(H[i, j], q[k]) + sp.diff(H[i, k], q[j]) - sp.diff(H[j, k], q[i])) / 2
                coef[(i + 2, j + 2, k + 2)] = sp.simplify(gam if j == k else 2 * gam)
    return H, coef


@pytest.fixture(scope="module")
def chain():
    return _planar_chain()


def _rows(b_basis="joint rates", a_frame="foot frame"):
    rows, _ = WP.printed_term_data(b_basis, a_frame)
    return {r[0]: r for r in rows}


def _same(a, b) -> bool:
    return sp.simplify(sp.sympify(a) - sp.sympify(b)) == 0


def test_the_planar_mass_matrix_is_pinocchios(chain):
    """The sympy chain above is the URDF's: its H equals Pinocchio's crba (rows/cols hip, knee, foot)
    at random states to 1e-12 relative (round-off), so its Christoffel symbols are the references."""
    H, _ = chain
    mech = lz.load("walking_leg")
    f = sp.lambdify(sorted(H.free_symbols, key=str), H, "numpy")
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = pin.neutral(mech.model)
        q[7:11] = rng.uniform(-3, 3, 4)
        M = pin.crba(mech.model, mech.model.createData(), q)[7:10, 7:10]
        vals = {"q2": q[8], "q3": q[9], "q4": q[10], **{k: float(v) for k, v in mech.params.items()}}
        Hs = np.array(f(*[vals[str(s)] for s in sorted(H.free_symbols, key=str)]), dtype=float)
        np.testing.assert_allclose(Hs, M, rtol=1e-12, atol=1e-12 * np.abs(M).max())


JOINT_COLUMNS = {"25": (2, 2, 2), "26": (2, 2, 3), "27": (2, 3, 3), "35": (3, 2, 2), "36": (3, 2, 3), "37": (3, 3, 3),
                 "45": (4, 2, 2), "46": (4, 2, 3), "47": (4, 3, 3), "28": (2, 2, 4), "29": (2, 3, 4), "2_10": (2, 4, 4),
                 "38": (3, 2, 4), "39": (3, 3, 4), "3_10": (3, 4, 4)}


def test_eq22_in_joint_rates_against_sympy_christoffel(chain):
    """Eq. 22's columns 5-7 read as (q2'^2, q2'q3', q3'^2): b25, b36, b37 (printed 0) are the
    Christoffel coefficients exactly; b26, b27 (the printed 2:1 pattern) lack m4 L3 gamma13 and b35
    prints gamma11 for gamma13: each printed form differs, each correction is exact; b45-b47 (unreadable)
    are reconstructed exactly; the six omitted q4' entries of rows 2-3 are nonzero and reconstructed."""
    _, coef = chain
    rows = _rows()
    for ij, key in JOINT_COLUMNS.items():
        name, printed, _, _, unreadable, corrected, _ = rows[f"b{ij}"]
        ref = coef[key]
        if ij in ("25", "36", "37"):
            assert printed == "0" and ref == 0, ij
        elif ij in ("26", "27", "35"):
            assert not _same(printed, ref) and _same(corrected, ref), ij
        elif ij in ("45", "46", "47"):
            assert printed is None and unreadable and _same(corrected, ref), ij
        else:
            assert printed is None and ref != 0 and _same(corrected, ref), ij
    # b26 = 2 b27 (the printed pattern) holds for the references too
    assert _same(coef[(2, 2, 3)], 2 * coef[(2, 3, 3)])


def test_eq22_in_link_rates_fails_b25_b36_b37(chain):
    """The other reading: columns 5-7 multiply w2^2, w3^2, w4^2 (w2 = q2', w3 = q2' + q3',
    w4 = q2' + q3' + q4'). The coefficient of w_k^2 of the quadratic form sum coef q_j' q_k' with
    q2' = w2, q3' = w3 - w2, q4' = w4 - w3: for rows 2 and 3 the printed zeros b25, b36, b37 are not
    zero (sympy), and the velocity torques have no w_j w_k cross terms (the reading is complete)."""
    _, coef = chain
    w2, w3, w4 = sp.symbols("w2 w3 w4")
    qd = {2: w2, 3: w3 - w2, 4: w4 - w3}
    forms = {i: sp.expand(sum(c * qd[j] * qd[k] for (r, j, k), c in coef.items() if r == i)) for i in (2, 3, 4)}
    link = {(i, n): sp.simplify(forms[i].coeff(w, 2)) for i in (2, 3, 4) for n, w in ((5, w2), (6, w3), (7, w4))}
    for i in (2, 3, 4):
        for a, b in ((w2, w3), (w2, w4), (w3, w4)):
            assert sp.simplify(forms[i].coeff(a, 1).coeff(b, 1)) == 0
    assert all(link[key] != 0 for key in ((2, 5), (3, 6), (3, 7)))
    rows = _rows("link rates")
    for ij in ("25", "36", "37"):
        assert rows[f"b{ij}"][1] == "0"
        assert _same(rows[f"b{ij}"][5], link[(int(ij[0]), int(ij[1]))])


def _foot_jacobian(mech, qleg):
    model, data = mech.model, mech.model.createData()
    q = pin.neutral(model)
    q[7:11] = qleg
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    J = pin.getFrameJacobian(model, data, model.getFrameId("foot_tip"), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
    return J[:3, 6:10], {f: data.oMi[model.getJointId(f)].rotation for f in ("shoulder", "foot")}


def _value(text, mech, qleg):
    vals = {**{k: float(v) for k, v in mech.params.items()}, **dict(zip(("q1", "q2", "q3", "q4"), qleg))}
    e = sp.sympify(text)
    return float(e.subs({s: vals[str(s)] for s in e.free_symbols}))


def test_eq23_in_the_foot_frame_against_pinocchio_jacobian():
    """F_G on the foot's axes (e41, e42, e43): Pinocchio's J^T e4j at the foot tip equals every
    printed entry of rows 2-4 (with the gammas read from them), A_41's printed 0 included (a force
    along the foot has no lever about the ankle); row 1's a1 has the opposite sign (the convention of
    rows 2-4 is tau + A F_G = ...): printed A_13 = -(J^T e43)_1 exactly. On the shoulder frame
    (e11, e12, e13) A_41 = (J^T e11)_4 = -L4 sin(q2 + q3 + q4) is not 0. Tolerance 1e-12 (round-off)."""
    mech = lz.load("walking_leg")
    rows = _rows()
    rng = np.random.default_rng(8)
    for _ in range(6):
        qleg = rng.uniform(-3, 3, 4)
        J, R = _foot_jacobian(mech, qleg)
        for i in range(1, 5):
            for j in range(1, 4):
                ref = J[:, i - 1] @ R["foot"][:, j - 1]
                printed = _value(rows[f"A_{i}{j}"][1], mech, qleg)
                expected = -ref if (i, j) == (1, 3) else ref
                assert printed == pytest.approx(expected, abs=1e-12), (i, j)
        assert abs(J[:, 3] @ R["shoulder"][:, 0]) > 1e-4 or abs(math.sin(qleg[1:].sum())) < 1e-2
        assert -(J[:, 3] @ R["shoulder"][:, 0]) == pytest.approx(
            mech.params["L4"] * math.sin(qleg[1:].sum()), abs=1e-12)


def test_eq6_drops_the_ground_force_and_newton_euler_says_so():
    """Eq. 6 as printed (no -(x3 + x4) x F_G) differs from the full Newton-Euler in the knee torque by
    exactly the ground force's generalised force (J^T F)_3 (Pinocchio's foot Jacobian), the other
    joints unchanged; the eq6_FG terms' corrections are that moment per unit force along e11, e12
    and their printed 0 is not. Tolerance 1e-12 of the torque scale (round-off)."""
    mech = lz.load("walking_leg")
    rows = _rows()
    rng = np.random.default_rng(6)
    for _ in range(6):
        p = np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3), rng.uniform(-3, 3, 4)])
        pd, pdd, F = rng.uniform(-3, 3, 10), rng.uniform(-5, 5, 10), rng.uniform(-30, 30, 3)
        diff = (WNE.newton_euler(mech.params, p, pd, pdd, F, eq6_as_printed=True)
                - WNE.newton_euler(mech.params, p, pd, pdd, F))
        model, data = mech.model, mech.model.createData()
        q, _ = mech.to_model(p)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        J = pin.getFrameJacobian(model, data, model.getFrameId("foot_tip"), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        gen = J[:3, 6:10].T @ (WM.P @ F)
        np.testing.assert_allclose(diff, [0, 0, gen[2], 0], atol=1e-12 * max(1, np.abs(gen).max()))
        J1, R = _foot_jacobian(mech, p[6:])
        for k in (1, 2):
            ref = -(J1[:, 2] @ R["shoulder"][:, k - 1])
            assert _value(rows[f"eq6_FG{k}"][5], mech, p[6:]) == pytest.approx(ref, abs=1e-12)
            assert rows[f"eq6_FG{k}"][1] == "0"


def test_the_chosen_readings_rank_first():
    """The registered readings (eq. 22 in joint rates, eq. 23 in the foot frame, eq. 21's garbled entries
    unreadable) rank first of the four checked in full, at 12 states: most agreeing printed terms, then
    the fewest errata (reading h23-h34 with the gammas agrees as often and adds errata)."""
    from lagrangian_zoo import crosscheck
    counts = crosscheck.reading_counts("walking_leg", n_states=12, seed=0)
    assert counts[0].chosen and len(counts) == 4
    assert min(counts, key=lambda r: r.rank()) is counts[0]
    assert all(r.counts.get("unexplained", 0) == 0 for r in counts)
    assert counts[0].counts["agrees"] >= max(r.counts["agrees"] for r in counts[1:])
    gam = [r for r in counts if "gammas" in r.name][0]
    assert gam.counts["agrees"] == counts[0].counts["agrees"] and gam.errata == counts[0].errata + 4


def test_eq21_read_with_the_gammas_against_sympy(chain):
    """Eq. 21's garbled h23, h24, h33, h34 read as printed with the gammas: each differs from the sympy
    mass matrix of the planar chain (h34 through its undefined I1), each correction equals it."""
    H, _ = chain
    rows = {r[0]: r for r in WP.printed_term_data(h_form="gammas")[0]}
    for ij in ("23", "24", "33", "34"):
        _, printed, _, _, _, corrected, _ = rows[f"h{ij}"]
        ref = H[int(ij[0]) - 2, int(ij[1]) - 2]
        assert not _same(printed, ref) and _same(corrected, ref), ij
