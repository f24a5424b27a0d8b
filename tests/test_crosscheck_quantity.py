"""The cross-check's kind "quantity" and status "unreadable", on the toy double pendulum of
test_crosscheck_core (absolute angles a1, a2; links along +z at 0, joints about +y, so a rotation
by a about y takes the link axis z to (sin a, 0, cos a)).

Hand geometry: link 2's COM is at x = l1 sin a1 + lc2 sin a2, z = l1 cos a1 + lc2 cos a2; a point
at distance s along link 2 is at x = l1 sin a1 + s sin a2; its horizontal acceleration is
x'' = l1 (cos a1 a1'' - sin a1 a1'^2) + s (cos a2 a2'' - sin a2 a2'^2). Link 2's angular momentum
about its COM is I2 a2' (zero in the toy paper's variant "no_I2", which neglects I2).
The references below compute these from Pinocchio (forward kinematics on the mechanism's model,
its inertias), never from the formulas.
"""
import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from test_crosscheck_core import Toy, printed_terms

from lagrangian_zoo import crosscheck as cc
from lagrangian_zoo.crosscheck import Assumption, Correction, PrintedTerms, Term
from lagrangian_zoo.errors import ModelError

SEEN = []   # the values dicts the references receive (keys checked below)


def _kinematics(mech, values, acc=False):
    m = mech.model
    d = m.createData()
    p, pd = [values["a1"], values["a2"]], [values["da1"], values["da2"]]
    q, v = mech.coordinates.to_model(m, p, pd)
    a = mech.coordinates.jacobian(m) @ np.array([values["dda1"], values["dda2"]])
    pin.forwardKinematics(m, d, q, v, a) if acc else pin.forwardKinematics(m, d, q)
    return m, d


def com2_x(mech, values):
    SEEN.append(dict(values))
    m, d = _kinematics(mech, values)
    return d.oMi[2].act(m.inertias[2].lever)[0]


def com2_z(mech, values):
    m, d = _kinematics(mech, values)
    return d.oMi[2].act(m.inertias[2].lever)[2]


def point_acc_x(mech, values):
    """Classical acceleration of the point at s along link 2 (joint frame), world x."""
    m, d = _kinematics(mech, values, acc=True)
    r = np.array([0.0, 0.0, values["s"]])
    w, vl = d.v[2].angular, d.v[2].linear
    acc = d.a[2].linear + np.cross(d.a[2].angular, r) + np.cross(w, vl + np.cross(w, r))
    return (d.oMi[2].rotation @ acc)[0]


def spin2(mech, values):
    """Angular momentum of link 2 about its COM (y component) [kg m^2/s]: its inertia times a2'."""
    return mech.model.inertias[2].inertia[1, 1] * values["da2"]


REFS = {"com2_x": com2_x, "com2_z": com2_z, "point_acc_x": point_acc_x, "spin2": spin2}
RANGES = {"s": (0.0, 0.9)}
Q_TERMS = (
    Term("xc2", "quantity", printed="l1*sin(a1) + lc2*sin(a2)", equation="eq. Q1", reference="com2_x"),
    Term("zc2", "quantity", printed="l1*cos(a1) + lc2*cos(a1)", equation="eq. Q2", reference="com2_z"),
    Term("zc2_bad", "quantity", printed="l1*cos(a1) + lc2*cos(a1)", reference="com2_z"),
    Term("ax_s", "quantity", printed="l1*(cos(a1)*dda1 - sin(a1)*da1**2) + s*(cos(a2)*dda2 - sin(a2)*da2**2)",
         reference="point_acc_x"),
    Term("h2", "quantity", printed="0", reference="spin2", note="the paper neglects I2"),
    Term("xc2_u", "quantity", unreadable="l1*sin(a1) + ...*sin(a2)", reference="com2_x"),
    Term("zc2_u", "quantity", unreadable="l1*cos(a1) + ...", reference="com2_z"),
    Term("xc2_none", "quantity", unreadable="smudged", reference="com2_x"),
)
Q_CORR = (
    Correction("zc2", "the second link's angle is a2", replace=(("lc2*cos(a1)", "lc2*cos(a2)"),)),
    Correction("xc2_u", "link 2's COM at lc2 along link 2 (the paper's figure)", expr="l1*sin(a1) + lc2*sin(a2)"),
    Correction("zc2_u", "a wrong reconstruction", expr="l1*cos(a1) + lc2*sin(a2)"),
)
EXPECTED = {"xc2": "agrees", "zc2": "paper typo", "zc2_bad": "unexplained", "ax_s": "agrees",
            "h2": "modelling assumption", "xc2_u": "unreadable", "zc2_u": "unexplained", "xc2_none": "unexplained"}
ASSUMPTION = Assumption("link 2's inertia about its COM", "no_I2", "1/2*I2*da2**2")


def quantity_only():
    """A paper that prints only geometry: no energies at all."""
    return PrintedTerms(source="toy geometry", terms=Q_TERMS, inputs=("tau",), corrections=Q_CORR,
                        assumptions=(ASSUMPTION,), references=REFS, ranges=RANGES)


@pytest.fixture(scope="module")
def report():
    SEEN.clear()
    return cc.run_check(Toy(quantity_only()), n_states=40, seed=3)


def test_quantity_only_paper_is_classified(report):
    assert {t.term: t.status for t in report.terms} == EXPECTED
    assert report.result("zc2").corrected == "l1*cos(a1) + lc2*cos(a2)"
    assert report.result("h2").variant == "no_I2" and report.result("h2").assumption == ASSUMPTION.name
    assert report.result("xc2_u").corrected == "l1*sin(a1) + lc2*sin(a2)"
    assert report.totals["unreadable"] == 1 and report.totals["unexplained"] == 3


def test_quantity_comparisons_are_against_pinocchio_alone(report):
    # printed = the Pinocchio reference to round-off (~1e-16 m; 1e-12 leaves room, 1e-9 is the tolerance)
    for name in ("xc2", "ax_s"):
        c = report.result(name).comparisons
        assert c.printed_energy is None and c.energy_urdf is None
        assert c.printed_urdf.max_rel <= 1e-12
    # the typo is a real discrepancy: lc2 (cos a1 - cos a2) is of order lc2 = 0.35 m at random states
    zc2 = report.result("zc2").comparisons
    assert zc2.printed_urdf.max_abs > 0.1 and zc2.corrected_urdf.max_rel <= 1e-12
    h2 = report.result("h2").comparisons
    assert h2.printed_urdf.max_abs > 0.01 and h2.variant("no_I2").printed.max_abs == 0.0


def test_references_receive_every_sampled_symbol(report):
    assert SEEN and set(SEEN[0]) == {"a1", "a2", "da1", "da2", "dda1", "dda2", "tau", "s"}
    s = np.array([v["s"] for v in SEEN])
    assert s.min() >= 0.0 and s.max() <= 0.9 and s.std() > 0.1     # drawn from RANGES, not constant


def test_unreadable_energy_term_with_the_paper_assumption():
    """An unreadable M22 reconstructed as the paper's energy gives it (m2 lc2^2, I2 neglected):
    unreadable, with the assumption's variant; a reconstruction that is wrong is unexplained."""
    pt = printed_terms()
    terms = tuple(dataclasses.replace(t, printed=None, unreadable="m2*l...") if t.name == "M22" else t
                  for t in pt.terms)
    ok = dataclasses.replace(pt, terms=terms, corrections=pt.corrections + (
        Correction("M22", "from the kinetic energy T of the paper", expr="m2*lc2**2"),))
    r = cc.run_check(Toy(ok), n_states=20)
    assert r.result("M22").status == "unreadable" and r.result("M22").variant == "no_I2"
    assert r.result("M22").printed == "(unreadable: m2*l...)"
    wrong = dataclasses.replace(ok, corrections=pt.corrections + (Correction("M22", "guess", expr="m2*l1**2"),))
    assert cc.run_check(Toy(wrong), n_states=20).result("M22").status == "unexplained"
    md = cc.errata_markdown(r)
    assert "| M22 | m2*l... | `m2*lc2**2` |" in md


def test_errata_list_quantity_typos_and_unreadable_terms(report):
    md = cc.errata_markdown(report)
    assert "| zc2 (eq. Q2) | `lc2*cos(a1)` | `lc2*cos(a2)` |" in md
    assert "| xc2_u | l1*sin(a1) + ...*sin(a2) | `l1*sin(a1) + lc2*sin(a2)` |" in md
    assert "zc2_bad" not in md


def test_quantity_declaration_errors():
    bad_ref = dataclasses.replace(quantity_only(), terms=(Term("x", "quantity", printed="a1", reference="nope"),),
                                  corrections=())
    with pytest.raises(ModelError, match="reference 'nope' is not in"):
        cc.run_check(Toy(bad_ref), n_states=2)
    stray = dataclasses.replace(quantity_only(), terms=(Term("x", "quantity", printed="a1*zz", reference="com2_x"),),
                                corrections=())
    with pytest.raises(ModelError, match="unknown name.*zz"):
        cc.run_check(Toy(stray), n_states=2)
    both = dataclasses.replace(quantity_only(), terms=(Term("x", "quantity", printed="a1", unreadable="a",
                                                            reference="com2_x"),), corrections=())
    with pytest.raises(ModelError, match="unreadable term has printed=None"):
        cc.run_check(Toy(both), n_states=2)
    nan = dataclasses.replace(quantity_only(), references={"com2_x": lambda m, v: float("nan")},
                              terms=(Term("x", "quantity", printed="a1", reference="com2_x"),), corrections=())
    with pytest.raises(ModelError, match="must be finite"):
        cc.run_check(Toy(nan), n_states=2)

