"""Cross-check of the rotary pendulum paper (shared/seeds/003_ca2ebd83a38c0c12.txt, eqs. 5-16).

Two kinds of tests: (1) every term's classification together with the comparisons that justify it,
so that a term classified otherwise fails; (2) the key facts behind the errata, checked here by
hand formulas against Pinocchio without the cross-check machinery (sympy is not involved).
"""
import dataclasses
import json

import numpy as np
import pytest

from lagrangian_zoo import crosscheck as cc
from lagrangian_zoo import dynamics, load, mechanisms
from lagrangian_zoo.cli import main
from lagrangian_zoo.errors import ModelError, ZooError
from lagrangian_zoo.model_card import card_path, read_section

TOL = 1e-9   # the "agrees" tolerance, stated here, not read from the code under test
AGREES_MEASURED = 1e-12   # what "agrees" terms actually reach (round-off, ~1e-15 measured)


def test_tolerance_is_the_stated_one():
    assert cc.TOLERANCE <= TOL
CLEARLY_OFF = 1e-3   # a discrepancy counts as real only if it is 6 orders above the tolerance
PAPER = "paper_assumptions"

EXPECTED = {
    "M11": "paper typo", "M12": "modelling assumption", "M13": "agrees", "M21": "modelling assumption",
    "M22": "modelling assumption", "M23": "agrees", "M31": "agrees", "M32": "agrees", "M33": "agrees",
    "C11": "paper typo", "C12": "paper typo", "C13": "modelling assumption", "C21": "paper typo",
    "C22": "modelling assumption", "C23": "modelling assumption", "C31": "paper typo", "C32": "paper typo",
    "C33": "modelling assumption", "Cqdot1": "paper typo", "Cqdot2": "paper typo", "Cqdot3": "paper typo",
    "G1": "agrees", "G2": "agrees", "G3": "agrees", "Fv1": "agrees", "Fv2": "agrees", "Fv3": "agrees",
    "Q1": "agrees", "Q2": "agrees", "Q3": "agrees", "Ek1": "agrees", "Ek2": "paper typo", "Ek3": "paper typo",
    "Ep": "agrees", "L": "paper typo",
}
# typos whose corrected form also needs the paper's assumption to match the URDF (the rest match the
# consistent model once corrected)
TYPO_WITH_ASSUMPTION = {"M11", "C11", "C12", "C21", "C31", "C32", "Ek3", "L", "Cqdot1", "Cqdot2", "Cqdot3"}


@pytest.fixture(scope="module")
def report():
    return cc.run_check("rotary_pendulum")   # the defaults: 200 random states, seed 0


@pytest.fixture(scope="module")
def mechs():
    return load("rotary_pendulum"), load("rotary_pendulum", variant=PAPER)


def rel(report, term, key):
    """Max relative error of one comparison, "a~b" with a in printed/corrected/energy and b in
    energy, urdf (consistent) or urdf:<variant> (read from the typed Comparisons)."""
    c = report.result(term).comparisons
    a, b = key.split("~")
    if b.startswith("urdf:"):
        return getattr(c.variant(b[5:]), a).max_rel
    return getattr(c, f"{a}_{b}").max_rel


def test_every_term_is_reported_and_none_is_unexplained(report):
    assert [t.term for t in report.terms] == list(EXPECTED)
    assert report.totals["unexplained"] == 0
    assert report.n_states == 200 and report.n_special == 14


@pytest.mark.parametrize("term", [t for t, s in EXPECTED.items() if s == "agrees"])
def test_agrees(report, term):
    r = report.result(term)
    assert r.status == "agrees"
    assert rel(report, term, "printed~energy") <= AGREES_MEASURED
    assert rel(report, term, "printed~urdf") <= AGREES_MEASURED
    assert rel(report, term, "energy~urdf") <= AGREES_MEASURED


@pytest.mark.parametrize("term", [t for t, s in EXPECTED.items() if s == "paper typo"])
def test_paper_typo(report, term):
    r = report.result(term)
    assert r.status == "paper typo"
    urdf = f"urdf:{PAPER}" if term in TYPO_WITH_ASSUMPTION else "urdf"
    assert r.variant == (PAPER if term in TYPO_WITH_ASSUMPTION else None)
    # as printed it is clearly wrong against Pinocchio (in the variant matching the paper's energy)
    assert rel(report, term, f"printed~{urdf}") > CLEARLY_OFF
    # corrected it agrees with both references
    assert rel(report, term, "corrected~energy") <= TOL
    assert rel(report, term, f"corrected~{urdf}") <= TOL
    assert r.corrected is not None


@pytest.mark.parametrize("term", [t for t, s in EXPECTED.items() if s == "modelling assumption"])
def test_modelling_assumption(report, term):
    r = report.result(term)
    assert r.status == "modelling assumption"
    assert r.assumption == "the pendulum's rotational energy about the vertical" and r.variant == PAPER
    assert rel(report, term, "printed~energy") <= TOL           # faithful to the paper's energy
    assert rel(report, term, "energy~urdf") > CLEARLY_OFF       # which the rigid rod contradicts
    assert rel(report, term, f"energy~urdf:{PAPER}") <= TOL     # and the paper's variant reproduces


def test_neglected_energy_is_exactly_the_difference_between_the_variants(report):
    (a,) = report.assumptions
    assert a.explained_max_rel_err <= TOL
    assert 1e-3 < a.median_fraction_of_T < a.max_fraction_of_T < 1


def test_paper_c_is_not_the_christoffel_form(report):
    c = report.coriolis
    assert c.form == "other factorization"
    assert c.entries["C11"] == cc.EntryForm(christoffel=False, dM_dt=True, printed_christoffel=False)
    assert c.entries["C22"].dM_dt and c.entries["C23"].dM_dt
    # Christoffel symbols from the URDF (RNEA derivatives) = those of the paper's energy, paper variant
    assert c.energy_vs_urdf_christoffel[PAPER] <= TOL
    assert c.energy_vs_urdf_christoffel["consistent"] > CLEARLY_OFF


def test_without_a_correction_the_term_is_unexplained(mechs):
    mech = mechs[0]
    pt = mech.spec.printed_terms
    def without(term):
        stripped = dataclasses.replace(pt, corrections=tuple(c for c in pt.corrections if c.term != term))
        return dataclasses.replace(mech, spec=dataclasses.replace(mech.spec, printed_terms=stripped))
    for dropped in ("M11", "C12", "Ek3"):
        r = cc.run_check(without(dropped), n_states=20)
        assert r.result(dropped).status == "unexplained", dropped
        if dropped == "C12":
            assert r.result("Cqdot1").status == "unexplained"
        if dropped == "Ek3":   # the uncorrected energy then contradicts the URDF in M13 as well
            assert r.result("M13").status == "unexplained"
    # eq. 12 as printed (cos of a rate) is not even a quadratic form in the rates
    with pytest.raises(ModelError, match="not quadratic"):
        cc.run_check(without("Ek2"), n_states=5)


def test_without_the_assumption_its_terms_are_unexplained(mechs):
    mech = mechs[0]
    pt = dataclasses.replace(mech.spec.printed_terms, assumptions=())
    m = dataclasses.replace(mech, spec=dataclasses.replace(mech.spec, printed_terms=pt))
    r = cc.run_check(m, n_states=20)
    assert r.result("M12").status == "unexplained"
    assert r.result("M11").status == "unexplained"
    assert r.result("M13").status == "agrees"


def test_special_states_come_first():
    mech = load("rotary_pendulum")
    P, PD, U, lab = cc.sample_states(mech.spec.printed_terms, mech.coordinates, 2, 5, 0)
    assert len(lab) == 14 + 5
    assert lab[:4] == ["zero (at rest)", "zero (moving)", "upright (at rest)", "upright (moving)"]
    k = lab.index("hanging (at rest)")
    assert np.allclose(P[k], [0, 0, np.pi]) and not PD[k].any() and PD[k + 1].any()
    assert np.all(np.abs(U) <= 0.2)          # the mechanism's input range (section 4's torques)


# ---- the facts behind the errata, by hand against Pinocchio -------------------------------------

def states(n=25, seed=3):
    rng = np.random.default_rng(seed)
    return rng.uniform(-np.pi, np.pi, (n, 3)), rng.uniform(-5, 5, (n, 3))


def test_m11_typo_by_hand(mechs):
    """Printed M11 - Pinocchio's M11 (paper variant) = 2 m2 L1 (L2 - l2) cos q2 exactly."""
    m = mechs[1]
    P = m.params
    for p, _ in zip(*states()):
        q, _ = m.to_model(p, None)
        M = dynamics.mass_matrix(m.model, m.data, q)
        q2, q3 = p[1], p[2]
        printed = (P["J1"] + P["J2"] + P["m1"] * P["l1"] ** 2 + P["m2"] * P["L1"] ** 2 + P["m2"] * P["l2"] ** 2
                   + P["m3"] * P["L1"] ** 2 + P["m3"] * P["L2"] ** 2 + 2 * P["m2"] * P["L1"] * P["L2"] * np.cos(q2)
                   + P["m3"] * P["l3"] ** 2 * np.sin(q3) ** 2
                   + 2 * P["m3"] * P["l3"] * P["L1"] * np.sin(q2) * np.sin(q3)
                   + 2 * P["m3"] * P["L1"] * P["L2"] * np.cos(q2))
        assert printed - M[0, 0] == pytest.approx(2 * P["m2"] * P["L1"] * (P["L2"] - P["l2"]) * np.cos(q2),
                                                  rel=1e-10, abs=1e-15)


def ek3_corrected(P, p, pd):
    """The lead's corrected eq. 13, typed independently of the mechanism module."""
    q1, q2, q3 = p
    d1, d2, d3 = pd
    ph = d1 + d2
    L1, L2, l3, m3, J3 = P["L1"], P["L2"], P["l3"], P["m3"], P["J3"]
    return 0.5 * J3 * d3 ** 2 + 0.5 * m3 * (
        L1 ** 2 * d1 ** 2 + l3 ** 2 * d3 ** 2 + ph ** 2 * l3 ** 2 * np.sin(q3) ** 2 + ph ** 2 * L2 ** 2
        - 2 * d3 * ph * l3 * L2 * np.cos(q3) - 2 * d1 * d3 * l3 * L1 * np.cos(q2) * np.cos(q3)
        + 2 * d1 * ph * l3 * L1 * np.sin(q2) * np.sin(q3) + 2 * d1 * ph * L1 * L2 * np.cos(q2))


def test_energies_by_hand(mechs):
    """Ek2 with cos(q2) (not cos(q2')) and the corrected Ek3 are Pinocchio's body energies (paper
    variant); the consistent rod has in addition 1/2 (J3 sin^2 q3 + m3 r3^2/2 cos^2 q3)(q1'+q2')^2."""
    mc, mp = mechs
    P = mp.params
    for p, pd in zip(*states()):
        q, v = mp.to_model(p, pd)
        E = dynamics.body_kinetic_energies(mp.model, mp.data, q, v)
        Ec = dynamics.body_kinetic_energies(mc.model, mc.data, q, v)
        ph = pd[0] + pd[1]

        def ek2(c):
            return (0.5 * P["m2"] * (P["L1"] ** 2 * pd[0] ** 2 + P["l2"] ** 2 * ph ** 2
                                     + 2 * P["L1"] * P["l2"] * pd[0] * ph * c) + 0.5 * P["J2"] * ph ** 2)
        assert ek2(np.cos(p[1])) == pytest.approx(E["joint2"], rel=1e-12)
        assert (abs(ek2(np.cos(pd[1])) - E["joint2"]) > 1e-6 * abs(E["joint2"])
                or np.isclose(np.cos(pd[1]), np.cos(p[1])))
        assert ek3_corrected(P, p, pd) == pytest.approx(E["joint3"], rel=1e-12)
        neglected = 0.5 * (P["J3"] * np.sin(p[2]) ** 2 + P["m3"] * P["r3"] ** 2 / 2 * np.cos(p[2]) ** 2) * ph ** 2
        assert Ec["joint3"] - E["joint3"] == pytest.approx(neglected, rel=1e-10, abs=1e-16)
        assert Ec["joint1"] == pytest.approx(0.5 * (P["m1"] * P["l1"] ** 2 + P["J1"]) * pd[0] ** 2, rel=1e-12)


def test_potential_and_friction_by_hand(mechs):
    m = mechs[0]
    P = m.params
    q0, _ = m.to_model([0, 0, 0])
    V0 = dynamics.potential_energy(m.model, m.data, q0)
    for p, pd in zip(*states()):
        q, v = m.to_model(p, pd)
        Ep = P["m3"] * P["g"] * P["l3"] * (np.cos(p[2]) - 1)        # eq. 6, zero upright
        assert dynamics.potential_energy(m.model, m.data, q) - V0 == pytest.approx(Ep, rel=1e-10, abs=1e-15)
        Fv = -dynamics.joint_friction(m.model, v)                     # eq. 16's Fv_i = b_i q_i'
        assert Fv == pytest.approx([P["b1"] * pd[0], P["b2"] * pd[1], P["b3"] * pd[2]], rel=1e-12)


def test_c11_is_dm11_dt_and_c32_is_needed_by_hand(mechs):
    """By finite differences of CRBA (paper variant): the corrected C11 equals dM11/dt, twice the
    Christoffel entry (Gamma_11k = 1/2 dM11/dq_k); and row 3 of C q' has a q2'^2 term at q1' = q3' = 0,
    which C31 q1' cannot carry, so C32 (not printed) must be nonzero."""
    m = mechs[1]
    P = m.params
    for p, pd in zip(*states(10)):
        h = 1e-6

        def M(pp):
            return dynamics.mass_matrix(m.model, m.data, m.to_model(pp, None)[0])
        dM11 = (M(p + h * pd)[0, 0] - M(p - h * pd)[0, 0]) / (2 * h)
        q2, q3 = p[1], p[2]
        c11 = (-2 * pd[1] * P["m2"] * P["L1"] * P["l2"] * np.sin(q2) + pd[2] * P["m3"] * P["l3"] ** 2 * np.sin(2 * q3)
               + 2 * pd[1] * P["m3"] * P["l3"] * P["L1"] * np.cos(q2) * np.sin(q3)
               + 2 * pd[2] * P["m3"] * P["l3"] * P["L1"] * np.sin(q2) * np.cos(q3)
               - 2 * pd[1] * P["m3"] * P["L1"] * P["L2"] * np.sin(q2))
        assert c11 == pytest.approx(dM11, rel=1e-6, abs=1e-9)   # central difference: ~h^2 = 1e-12 relative
        q, v = m.to_model(p, [0.0, pd[1], 0.0])
        row3 = (dynamics.nonlinear_effects(m.model, m.data, q, v) - dynamics.gravity(m.model, m.data, q))[2]
        assert row3 == pytest.approx(-0.5 * P["m3"] * P["l3"] ** 2 * np.sin(2 * q3) * pd[1] ** 2, rel=1e-10, abs=1e-15)


def test_input_forces_by_hand(mechs):
    m = mechs[0]
    assert np.array_equal(m.coordinates.jacobian(m.model).T @ m.input_matrix(), [[1, 0], [0, 1], [0, 0]])


# ---- report, CLI, model card -----------------------------------------------------------------------

def test_json_and_table(report):
    d = json.loads(report.to_json())
    assert d["totals"]["unexplained"] == 0 and d["tolerance"] == TOL
    for t in d["terms"]:
        assert {"term", "status", "max_abs_err", "max_rel_err", "note", "corrected"} <= set(t)
    table = report.to_table()
    assert "M11" in table and "paper typo" in table and "totals:" in table


def test_same_seed_same_report_other_seed_other_states():
    a = cc.run_check("rotary_pendulum", n_states=15, seed=7).to_dict()
    b = cc.run_check("rotary_pendulum", n_states=15, seed=7).to_dict()
    c = cc.run_check("rotary_pendulum", n_states=15, seed=8).to_dict()
    for d in (a, b, c):
        d.pop("elapsed_s")
    assert a == b and a != c


def test_cli_check(capsys):
    assert main(["check", "rotary_pendulum", "--states", "10", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["n_states"] == 10 and {t["term"] for t in d["terms"]} == set(EXPECTED)
    assert main(["check", "rotary_pendulum", "--states", "10"]) == 0
    assert "totals:" in capsys.readouterr().out


@pytest.mark.parametrize("args, message", [(["--states", "0"], "--states"), (["--states", "-3"], "--states"),
                                           (["--seed", "-1"], "--seed")])
def test_cli_refuses_bad_counts(capsys, args, message):
    assert main(["check", "rotary_pendulum", *args]) == 2
    err = capsys.readouterr().err
    assert message in err and "error" in err


def test_mechanism_without_printed_terms(capsys, monkeypatch):
    spec = mechanisms.get("rotary_pendulum")
    monkeypatch.setitem(mechanisms._specs(), "no_terms", dataclasses.replace(spec, name="no_terms", printed_terms=None))
    assert main(["check", "no_terms"]) == 2
    err = capsys.readouterr().err
    assert "no printed terms" in err and "rotary_pendulum" in err
    with pytest.raises(ZooError, match="no printed terms"):
        cc.run_check("no_terms")


def test_model_card_errata_are_generated(report):
    """The committed errata section is exactly what errata_markdown gives now (regenerate with
    scripts/regenerate.py or crosscheck.update_model_card)."""
    assert read_section(card_path("rotary_pendulum").read_text(), "errata") == cc.errata_markdown(report)


def test_update_model_card_rewrites_only_the_errata(tmp_path, monkeypatch, report):
    card = card_path("rotary_pendulum").read_text()
    stale = card.replace(read_section(card, "errata"), "stale\n")
    (tmp_path / "rotary_pendulum").mkdir()
    (tmp_path / "rotary_pendulum" / "README.md").write_text(stale)
    monkeypatch.setenv("LAGRANGIAN_ZOO_ROBOTS", str(tmp_path))
    assert cc.update_model_card("rotary_pendulum") is True
    assert (tmp_path / "rotary_pendulum" / "README.md").read_text() == card
    assert cc.update_model_card("rotary_pendulum") is False


def test_plot_discrepancies(report):
    ax = cc.plot_discrepancies(report)
    assert len(ax.patches) == len(report.terms)
    assert ax.get_yscale() == "log"
    import matplotlib.pyplot as plt
    plt.close(ax.figure)


# ---- run_check on a loaded mechanism (issue 7) -----------------------------------------------------

def _statuses(r):
    return {t.term: (t.status, t.variant) for t in r.terms}


def test_loaded_paper_variant_is_checked_against_the_consistent_model(report):
    """Loaded as the paper variant, the mechanism is still compared with the consistent model (the
    7 modelling assumptions stay 7, not 0), and the report equals the check by name."""
    r = cc.run_check(load("rotary_pendulum", variant=PAPER), n_states=20)
    by_name = cc.run_check("rotary_pendulum", n_states=20)
    assert r.totals["modelling assumption"] == 7 == report.totals["modelling assumption"]
    assert _statuses(r) == _statuses(by_name)


def test_loaded_mechanism_keeps_its_overrides_and_takes_more():
    """Overrides of the loaded mechanism are kept (and further ones applied), for the consistent
    model and the variant alike; the pendulum's mass enters M33 = J3 + m3 l3^2, so the Pinocchio
    values of M33 move by exactly (0.05 - 0.041) l3^2 at L3 = 0.4 (l3 = 0.2)."""
    from lagrangian_zoo.crosscheck.check import reference_mechanisms
    mech = load("rotary_pendulum", variant=PAPER, m3=0.05)
    refs = reference_mechanisms(mech, mech.spec.printed_terms, {"L3": 0.4})
    assert list(refs) == ["consistent", PAPER]
    for v, m in refs.items():
        assert m.variant == v and m.params["m3"] == 0.05 and m.params["L3"] == 0.4 and m.params["l3"] == 0.2
    r = cc.run_check(mech, n_states=10, L3=0.4)
    assert r.parameters["m3"] == 0.05 and r.parameters["l3"] == 0.2
    assert r.to_dict()["terms"] == cc.run_check("rotary_pendulum", n_states=10, m3=0.05, L3=0.4).to_dict()["terms"]
    assert r.totals["unexplained"] == 0
    X = cc.sample_states(mech.spec.printed_terms, mech.coordinates, 2, 3, 0)
    m_new = cc.urdf_terms(refs["consistent"], X).M[:, 2, 2]
    m_old = cc.urdf_terms(load("rotary_pendulum", L3=0.4), X).M[:, 2, 2]
    np.testing.assert_allclose(m_new - m_old, (0.05 - 0.041) * 0.2 ** 2, rtol=1e-12)
