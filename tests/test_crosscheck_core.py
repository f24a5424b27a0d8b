"""The generic cross-check machinery on a toy: a planar double pendulum (continuous joints about y,
links along +z, upright at 0) whose "paper" uses absolute angles a1 = theta1, a2 = theta1 + theta2
(so the coordinate map is not the identity: theta = S a, S = [[1, 0], [-1, 1]]).

Hand derivation (absolute angles, h = m2 l1 lc2):
  T = 1/2 (m1 lc1^2 + I1) a1'^2 + 1/2 m2 (l1^2 a1'^2 + lc2^2 a2'^2 + 2 l1 lc2 cos(a1 - a2) a1' a2') + 1/2 I2 a2'^2
  V = g (m1 lc1 cos a1 + m2 (l1 cos a1 + lc2 cos a2))
  Christoffel: C11 = 0, C12 = h sin(a1 - a2) a2', C21 = -h sin(a1 - a2) a1', C22 = 0
  a torque tau on joint 2 (relative) does virtual work tau (a2' - a1'): Q = (-tau, tau)
The toy paper neglects I2 (its variant "no_I2" has no inertia about link 2's COM), prints M12 with
cos(a1 + a2) (a typo, corrected), and G2 with the wrong sign (no correction: unexplained).
"""
import dataclasses

import numpy as np
import pinocchio as pin
import pytest
import sympy as sp

from lagrangian_zoo import crosscheck as cc
from lagrangian_zoo import symbolic
from lagrangian_zoo.coordinates import JointCoordinateMap
from lagrangian_zoo.crosscheck import Assumption, Correction, PrintedTerms, Term
from lagrangian_zoo.crosscheck.classify import scale
from lagrangian_zoo.errors import ModelError

PARAMS = dict(m1=1.3, m2=0.7, l1=0.9, lc1=0.4, lc2=0.35, I1=0.05, I2=0.03, g=9.81, b1=0.02, b2=0.01)


def toy_urdf(I2):
    p = PARAMS
    return f"""<robot name="toy">
  <link name="base"/>
  <joint name="j1" type="continuous"><parent link="base"/><child link="link1"/>
    <axis xyz="0 1 0"/><dynamics damping="{p['b1']}"/></joint>
  <link name="link1"><inertial><origin xyz="0 0 {p['lc1']}"/><mass value="{p['m1']}"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="{p['I1']}" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j2" type="continuous"><parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 {p['l1']}"/><axis xyz="0 1 0"/><dynamics damping="{p['b2']}"/></joint>
  <link name="link2"><inertial><origin xyz="0 0 {p['lc2']}"/><mass value="{p['m2']}"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="{I2}" iyz="0" izz="0.01"/></inertial></link>
</robot>"""


@dataclasses.dataclass
class Toy:
    """What the cross-check reads from a mechanism: name, spec.printed_terms, model, params,
    coordinates, input_matrix(), with_variant()."""
    printed: PrintedTerms
    variant: str = "consistent"
    name: str = "toy"

    def __post_init__(self):
        self.model = pin.buildModelFromXML(toy_urdf(0.0 if self.variant == "no_I2" else PARAMS["I2"]))
        self.model.gravity.linear = np.array([0, 0, -PARAMS["g"]])
        self.params = dict(PARAMS)
        self.coordinates = JointCoordinateMap(("a1", "a2"), ("j1", "j2"), S=[[1, 0], [-1, 1]])
        self.spec = dataclasses.make_dataclass("S", [("printed_terms", object)])(self.printed)

    def input_matrix(self):
        return np.array([[0.0], [1.0]])      # tau drives joint 2

    def with_variant(self, variant):
        return Toy(self.printed, variant)


H = "m2*l1*lc2*sin(a1 - a2)"
CHRISTOFFEL = {"11": "0", "12": f"{H}*da2", "21": f"-{H}*da1", "22": "0"}
# another factorization with the same rows: C11 a1' + C12 a2' = h sin(a1 - a2) a2'^2
OTHER = {"11": f"{H}*da2", "12": f"{H}*(da2 - da1)", "21": f"-{H}*da1", "22": "0"}


def printed_terms(C=CHRISTOFFEL, corrections=None, assumptions=None):
    terms = [Term("M11", "M", (1, 1), "m1*lc1**2 + I1 + m2*l1**2"),
             Term("M12", "M", (1, 2), "m2*l1*lc2*cos(a1 + a2)"),
             Term("M21", "M", (2, 1), same_as="M12"),
             Term("M22", "M", (2, 2), "m2*lc2**2")]
    terms += [Term(f"C{ij}", "C", (int(ij[0]), int(ij[1])), e) for ij, e in C.items()]
    terms += [Term("G1", "G", (1,), "-(m1*lc1 + m2*l1)*g*sin(a1)"),
              Term("G2", "G", (2,), "m2*g*lc2*sin(a2)"),
              Term("Fv1", "Fv", (1,), "b1*da1 - b2*(da2 - da1)"), Term("Fv2", "Fv", (2,), "b2*(da2 - da1)"),
              Term("Q1", "Q", (1,), "-tau"), Term("Q2", "Q", (2,), "tau"),
              Term("T", "energy", (), "1/2*(m1*lc1**2 + I1)*da1**2 + 1/2*m2*(l1**2*da1**2 + lc2**2*da2**2"
                   " + 2*l1*lc2*cos(a1 - a2)*da1*da2)", energy="kinetic"),
              Term("V", "energy", (), "g*(m1*lc1*cos(a1) + m2*(l1*cos(a1) + lc2*cos(a2)))", energy="potential")]
    return PrintedTerms(
        source="toy", terms=tuple(terms), kinetic=("T",), potential=("V",),
        dissipation="1/2*(b1*da1**2 + b2*(da2 - da1)**2)", input_power="tau*(da2 - da1)", inputs=("tau",),
        corrections=(Correction("M12", "a1 - a2 is the angle between the links",
                                replace=(("a1 + a2", "a1 - a2"),)),) if corrections is None else corrections,
        assumptions=(Assumption("link 2's inertia about its COM", "no_I2", "1/2*I2*da2**2"),)
        if assumptions is None else assumptions,
        special_states={"folded": [0.3, 0.3 + np.pi]})


@pytest.fixture(scope="module")
def report():
    return cc.run_check(Toy(printed_terms()), n_states=60, seed=1)


EXPECTED = {"M11": "agrees", "M12": "paper typo", "M21": "paper typo", "M22": "modelling assumption",
            "C11": "agrees", "C12": "agrees", "C21": "agrees", "C22": "agrees", "Cqdot1": "agrees",
            "Cqdot2": "agrees", "G1": "agrees", "G2": "unexplained", "Fv1": "agrees", "Fv2": "agrees",
            "Q1": "agrees", "Q2": "agrees", "T": "modelling assumption", "V": "agrees"}


def test_toy_classification(report):
    assert {t.term: t.status for t in report.terms} == EXPECTED
    assert report.result("M12").corrected == "m2*l1*lc2*cos(a1 - a2)"
    assert report.result("M22").assumption == "link 2's inertia about its COM"
    assert report.totals["unexplained"] == 1
    (a,) = report.assumptions
    assert a.explained_max_rel_err <= 1e-9


def test_christoffel_form_is_detected(report):
    assert report.coriolis.form == "christoffel"
    assert report.coriolis.energy_vs_urdf_christoffel["consistent"] <= 1e-9


def test_other_factorization_is_judged_by_rows():
    r = cc.run_check(Toy(printed_terms(C=OTHER)), n_states=30, seed=2)
    assert r.coriolis.form == "other factorization"
    assert r.coriolis.entries["C11"].christoffel is False
    assert all(r.result(k).status == "agrees" for k in ("C11", "C12", "C21", "C22", "Cqdot1", "Cqdot2"))
    # a wrong entry without a correction spoils its row (and only its row)
    bad = dict(OTHER, **{"22": f"{H}*da1"})
    r = cc.run_check(Toy(printed_terms(C=bad)), n_states=30, seed=2)
    assert {k: r.result(k).status for k in ("C11", "C12", "Cqdot1", "C21", "C22", "Cqdot2")} == {
        "C11": "agrees", "C12": "agrees", "Cqdot1": "agrees",
        "C21": "unexplained", "C22": "unexplained", "Cqdot2": "unexplained"}


def test_a_wrong_correction_is_unexplained():
    wrong = (Correction("M12", "not a fix", replace=(("a1 + a2", "a2"),)),)
    r = cc.run_check(Toy(printed_terms(corrections=wrong)), n_states=20)
    assert r.result("M12").status == "unexplained"


def test_without_the_variant_the_assumption_is_unexplained():
    r = cc.run_check(Toy(printed_terms(assumptions=())), n_states=20)
    assert r.result("M22").status == "unexplained" and r.result("T").status == "unexplained"


def test_urdf_terms_in_paper_coordinates_by_hand():
    """M, C q' (Christoffel from RNEA derivatives), G, Fv, Q of Pinocchio mapped through J = S
    against the hand derivation in absolute angles."""
    toy = Toy(printed_terms())
    p = PARAMS
    rng = np.random.default_rng(5)
    P, PD, U = rng.uniform(-3, 3, (8, 2)), rng.uniform(-4, 4, (8, 2)), rng.uniform(-1, 1, (8, 1))
    out = cc.urdf_terms(toy, (P, PD, U))
    h = p["m2"] * p["l1"] * p["lc2"]
    for k, ((a1, a2), (d1, d2), (tau,)) in enumerate(zip(P, PD, U)):
        M = [[p["m1"] * p["lc1"] ** 2 + p["I1"] + p["m2"] * p["l1"] ** 2, h * np.cos(a1 - a2)],
             [h * np.cos(a1 - a2), p["m2"] * p["lc2"] ** 2 + p["I2"]]]
        C = [[0, h * np.sin(a1 - a2) * d2], [-h * np.sin(a1 - a2) * d1, 0]]
        G = [-(p["m1"] * p["lc1"] + p["m2"] * p["l1"]) * p["g"] * np.sin(a1), -p["m2"] * p["g"] * p["lc2"] * np.sin(a2)]
        Fv = [p["b1"] * d1 - p["b2"] * (d2 - d1), p["b2"] * (d2 - d1)]
        assert out.M[k] == pytest.approx(np.array(M), abs=1e-12)
        assert out.Chr[k] == pytest.approx(np.array(C), abs=1e-12)
        assert out.Cqd[k] == pytest.approx(np.array(C) @ [d1, d2], abs=1e-12)
        assert out.G[k] == pytest.approx(G, abs=1e-12)
        assert out.Fv[k] == pytest.approx(Fv, abs=1e-14)
        assert out.Q[k] == pytest.approx([-tau, tau], abs=1e-15)


def test_symbolic_euler_lagrange_properties():
    """On the toy's T: Christoffel C by hand, dM/dt - 2C skew-symmetric."""
    ns = symbolic.symbols(["a1", "a2", "da1", "da2", *PARAMS])
    T = symbolic.parse(printed_terms().terms[-2].printed, ns)
    V = symbolic.parse(printed_terms().terms[-1].printed, ns)
    q, qd = [ns["a1"], ns["a2"]], [ns["da1"], ns["da2"]]
    el = symbolic.euler_lagrange(T, V, q, qd)
    h = ns["m2"] * ns["l1"] * ns["lc2"] * sp.sin(ns["a1"] - ns["a2"])
    assert sp.simplify(el.C - sp.Matrix([[0, h * qd[1]], [-h * qd[0], 0]])) == sp.zeros(2, 2)
    N = el.Mdot - 2 * el.C
    assert sp.simplify(N + N.T) == sp.zeros(2, 2)
    with pytest.raises(ModelError, match="not quadratic"):
        symbolic.euler_lagrange(T * qd[0], V, q, qd)


def test_parse_keeps_parameter_names_and_rejects_unknown_ones():
    ns = symbolic.symbols(["I", "E", "S", "beta", "q"])
    expr = symbolic.parse("I*E + S*beta*q", ns)
    assert expr.free_symbols == {ns["I"], ns["E"], ns["S"], ns["beta"], ns["q"]}   # not sympy's I, E, S, beta
    with pytest.raises(ModelError, match="unknown name.*zz"):
        symbolic.parse("zz*q", ns)
    with pytest.raises(ModelError, match="cannot parse"):
        symbolic.parse("q*(", ns)
    f = symbolic.numeric(sp.Integer(3), [ns["q"]])
    assert f(np.zeros(4)).shape == (4,)


def test_correction_fragments_must_be_unique():
    with pytest.raises(ModelError, match="occurs 2 times"):
        Correction("X", "r", replace=(("a", "b"),)).apply("a + a")
    with pytest.raises(ModelError, match="occurs 0 times"):
        Correction("X", "r", replace=(("c", "b"),)).apply("a + a")
    assert Correction("X", "r", replace=(("a +", "b +"),)).apply("a + a") == "b + a"


def test_nonlinear_map_needs_jacobian_derivatives():
    class Polar(JointCoordinateMap):
        pass

    class Opaque:
        names, size = ("a1", "a2"), 2
    toy = Toy(printed_terms())
    assert not cc.jacobian_derivatives(Polar(("a1",), ("j1",)), toy.model, [0.0]).any()
    with pytest.raises(ModelError, match="jacobian_derivatives"):
        cc.jacobian_derivatives(Opaque(), toy.model, [0.0, 0.0])


def test_undeclared_c_entries_are_refused():
    pt = printed_terms()
    pt = dataclasses.replace(pt, terms=tuple(t for t in pt.terms if t.name != "C22"))
    with pytest.raises(ModelError, match=r"C entries \(2,2\)"):
        cc.run_check(Toy(pt), n_states=3)


def test_scale_floor_is_the_median():
    s = scale([np.array([0.0, 1.0, 2.0, 3.0, 100.0])])
    assert s.tolist() == [2.0, 2.0, 2.0, 3.0, 100.0]
    assert scale([np.zeros(3)]).tolist() == [1.0, 1.0, 1.0]


def test_errata_markdown_lists_typos_and_assumptions(report):
    md = cc.errata_markdown(report)
    assert "| M12 | `a1 + a2` | `a1 - a2` |" in md
    assert "| link 2's inertia about its COM | `1/2*I2*da2**2` |" in md
    assert "G2" not in md.split("Modelling")[0]          # unexplained terms are not errata


# ---- a coordinate map that is not affine: the dJ/dp branch ------------------------------------------

class SineMap(JointCoordinateMap):
    """Paper coordinates x_i = sin(a_i) of the absolute angles (|a_i| < pi/2): joint angles
    theta1 = asin(x1), theta2 = asin(x2) - asin(x1). J = dtheta/dx = [[1/c1, 0], [-1/c1, 1/c2]] with
    c_i = sqrt(1 - x_i^2) = cos a_i; dJ/dx1 = [[x1/c1^3, 0], [-x1/c1^3, 0]], dJ/dx2 = [[0, 0], [0, x2/c2^3]]."""

    def __init__(self):
        super().__init__(("x1", "x2"), ("j1", "j2"), units=("m", "m"))

    def to_model(self, model, p, pd=None, q_rest=None):
        a = np.arcsin(np.asarray(p, dtype=float))
        th = np.array([a[0], a[1] - a[0]])
        q = np.array([np.cos(th[0]), np.sin(th[0]), np.cos(th[1]), np.sin(th[1])])
        v = np.zeros(2) if pd is None else self.jacobian(model, p) @ np.asarray(pd, dtype=float)
        return q, v

    def jacobian(self, model, p=None):
        c1, c2 = np.sqrt(1 - np.asarray(p, dtype=float) ** 2)
        return np.array([[1 / c1, 0.0], [-1 / c1, 1 / c2]])

    def jacobian_derivatives(self, model, p):
        x1, x2 = p
        c1, c2 = np.sqrt(1 - np.asarray(p, dtype=float) ** 2)
        out = np.zeros((2, 2, 2))
        out[:, 0, 0] = [x1 / c1 ** 3, -x1 / c1 ** 3]
        out[1, 1, 1] = x2 / c2 ** 3
        return out


def test_nonlinear_map_terms_by_hand():
    """Pinocchio's M, C (Christoffel and C x'), G, Fv, Q in x_i = sin(a_i), against the hand
    derivation. With A = m1 lc1^2 + I1 + m2 l1^2, B = m2 lc2^2 + I2, h = m2 l1 lc2:
      M = [[A/c1^2, h(c1 c2 + x1 x2)/(c1 c2)], [., B/c2^2]] (cos(a1 - a2) = c1 c2 + x1 x2);
      dM11/dx1 = 2 A x1/c1^4, dM22/dx2 = 2 B x2/c2^4, dM12/dx1 = h x2/(c2 c1^3), dM12/dx2 = h x1/(c1 c2^3)
      (d(x/c)/dx = 1/c^3), C_ij = sum_k 1/2 (dM_ij/dx_k + dM_ik/dx_j - dM_jk/dx_i) x'_k;
      V = g((m1 lc1 + m2 l1) c1 + m2 lc2 c2): G = -g ((m1 lc1 + m2 l1) x1/c1, m2 lc2 x2/c2);
      theta2' = x2'/c2 - x1'/c1: Q = tau (-1/c1, 1/c2), Fv = (b1 x1'/c1^2 - b2 theta2'/c1, b2 theta2'/c2).
    Deleting the dJ/dp terms of pinocchio_terms breaks C (the c^-3 terms come only from them)."""
    toy = Toy(printed_terms())
    toy.coordinates = SineMap()
    p = PARAMS
    A = p["m1"] * p["lc1"] ** 2 + p["I1"] + p["m2"] * p["l1"] ** 2
    B = p["m2"] * p["lc2"] ** 2 + p["I2"]
    h = p["m2"] * p["l1"] * p["lc2"]
    rng = np.random.default_rng(11)
    X, XD, U = rng.uniform(-0.9, 0.9, (8, 2)), rng.uniform(-3, 3, (8, 2)), rng.uniform(-1, 1, (8, 1))
    out = cc.urdf_terms(toy, (X, XD, U))
    for k, ((x1, x2), xd, (tau,)) in enumerate(zip(X, XD, U)):
        c1, c2 = np.sqrt(1 - x1 ** 2), np.sqrt(1 - x2 ** 2)
        M = np.array([[A / c1 ** 2, h * (c1 * c2 + x1 * x2) / (c1 * c2)],
                      [h * (c1 * c2 + x1 * x2) / (c1 * c2), B / c2 ** 2]])
        dM = np.zeros((2, 2, 2))            # [i, j, k] = dM_ij/dx_k
        dM[0, 0, 0] = 2 * A * x1 / c1 ** 4
        dM[1, 1, 1] = 2 * B * x2 / c2 ** 4
        dM[0, 1, 0] = dM[1, 0, 0] = h * x2 / (c2 * c1 ** 3)
        dM[0, 1, 1] = dM[1, 0, 1] = h * x1 / (c1 * c2 ** 3)
        C = np.array([[sum(0.5 * (dM[i, j, m] + dM[i, m, j] - dM[j, m, i]) * xd[m] for m in range(2))
                       for j in range(2)] for i in range(2)])
        G = -p["g"] * np.array([(p["m1"] * p["lc1"] + p["m2"] * p["l1"]) * x1 / c1, p["m2"] * p["lc2"] * x2 / c2])
        th2d = xd[1] / c2 - xd[0] / c1
        Fv = [p["b1"] * xd[0] / c1 ** 2 - p["b2"] * th2d / c1, p["b2"] * th2d / c2]
        # entries reach ~10 (1/c^4 at |x| = 0.9); 1e-10 absolute is round-off with room
        assert out.M[k] == pytest.approx(M, abs=1e-12)
        assert out.Chr[k] == pytest.approx(C, abs=1e-10)
        assert out.Cqd[k] == pytest.approx(C @ xd, abs=1e-10)
        assert out.G[k] == pytest.approx(G, abs=1e-10)
        assert out.Fv[k] == pytest.approx(Fv, abs=1e-12)
        assert out.Q[k] == pytest.approx([-tau / c1, tau / c2], abs=1e-14)


def test_euler_lagrange_linear_and_velocity_free_kinetic_terms():
    """T = 1/2 (q1'^2 + q2'^2) + a q1 q2' (the issue's example) has gyroscopic forces: the
    equations by hand are q1'' - a q2' = 0, q2'' + a q1' = 0, so C = [[0, -a], [a, 0]], G = 0.
    With T0 = 1/2 w^2 q1^2 (a centrifugal term) and V = k q2^2 the result is checked against
    d/dt dL/dq' - dL/dq computed by sympy on functions of time (an independent derivation)."""
    a, w, k = sp.symbols("a w k", real=True)
    ns = symbolic.symbols(["q1", "q2", "dq1", "dq2"])
    q, qd = [ns["q1"], ns["q2"]], [ns["dq1"], ns["dq2"]]
    T = sp.Rational(1, 2) * (qd[0] ** 2 + qd[1] ** 2) + a * q[0] * qd[1]
    el = symbolic.euler_lagrange(T, 0, q, qd)
    assert el.C == sp.Matrix([[0, -a], [a, 0]]) and el.G == sp.zeros(2, 1)
    assert el.gyroscopic == sp.Matrix([[0, -a], [a, 0]])
    T2 = T + q[0] ** 2 * qd[0] ** 2 / 2 + sp.cos(q[1]) * q[0] * qd[0] \
        + w ** 2 * q[0] ** 2 / 2
    V = k * q[1] ** 2
    el = symbolic.euler_lagrange(T2, V, q, qd)
    t = sp.Symbol("t")
    f = [sp.Function("f1")(t), sp.Function("f2")(t)]
    sub = {q[0]: f[0], q[1]: f[1], qd[0]: f[0].diff(t), qd[1]: f[1].diff(t)}
    L = (T2 - V).subs(sub, simultaneous=True)
    direct = [sp.diff(L, f[i].diff(t)).diff(t) - sp.diff(L, f[i]) for i in range(2)]
    qdd = [f[0].diff(t, 2), f[1].diff(t, 2)]
    ours = (el.M.subs(sub, simultaneous=True) * sp.Matrix(qdd)
            + (el.C * sp.Matrix(qd) + el.G).subs(sub, simultaneous=True))
    assert all(sp.simplify(ours[i] - direct[i]) == 0 for i in range(2))
    N = el.Mdot - 2 * el.C              # still skew-symmetric with the gyroscopic part
    assert sp.simplify(N + N.T) == sp.zeros(2, 2)


@pytest.mark.parametrize("rel", [1e-6, 1e-8])
def test_a_printed_term_off_by_a_small_relative_amount_stops_agreeing(rel):
    """The "agrees" tolerance is what it says (issue 20): M11 and G1, each the largest of its group
    (so the group's scale is the term's own magnitude), multiplied by (1 + rel) no longer agree, with
    rel = 1e-6 and 1e-8 (a tolerance widened 10x or more would pass the second); by (1 + 1e-13) (round-off)
    they still do."""
    def check(eps):
        pt = printed_terms()
        terms = tuple(dataclasses.replace(t, printed=f"(1 + {eps!r})*({t.printed})") if t.name in ("M11", "G1")
                      else t for t in pt.terms)
        r = cc.run_check(Toy(dataclasses.replace(pt, terms=terms)), n_states=20, seed=3)
        return r.result("M11").status, r.result("G1").status
    assert check(rel) == ("unexplained", "unexplained")
    assert check(1e-13) == ("agrees", "agrees")


def test_readings_are_counted_and_ranked_by_agreements_then_errata():
    """Issue 19's rule: each reading is checked in full; the one with the most agreeing terms (then the
    fewest errata) ranks first. Here the alternative reads M12 as cos(a1 - a2): two more terms agree
    (M12, M21) and two typos fewer, so it outranks the registered reading."""
    alt = printed_terms(corrections=())
    alt = dataclasses.replace(alt, terms=tuple(dataclasses.replace(t, printed="m2*l1*lc2*cos(a1 - a2)")
                                               if t.name == "M12" else t for t in alt.terms))
    pt = dataclasses.replace(printed_terms(), reading="M12 as printed",
                             readings=(cc.Reading("M12 with a1 - a2", "the other sign", build=lambda: alt),))
    counts = cc.reading_counts(Toy(pt), n_states=20, seed=1)
    chosen, other = counts
    assert chosen.chosen and not other.chosen and chosen.name == "M12 as printed"
    assert other.counts["agrees"] == chosen.counts["agrees"] + 2
    assert other.errata == chosen.errata - 2
    assert min(counts, key=lambda r: r.rank()) is other
    md = cc.readings_markdown(counts)
    assert "| M12 as printed |" in md and "**chosen**" in md and "the other sign" in md
