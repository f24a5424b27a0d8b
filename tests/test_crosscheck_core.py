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
