"""Nonlinear controllability (control/accessibility.py) and the `controllability` CLI.

Hand derivation (the slides' chained-form example): g1 = (1, 0, x2, x3, x4), g2 = e2. Then
[g1, g2] = Dg2 g1 - Dg1 g2 = -dg1/dx2 = -e3, [g1, [g1, g2]] = -Dg1 (-e3) = e4,
[g1, [g1, [g1, g2]]] = -Dg1 e4 = -e5: with g1 and g2 they span R^5 at every x (rank 5, reached
at depth 4), although only two inputs act.
"""
import json

import numpy as np
import pytest
import sympy as sp

import lagrangian_zoo as lz
from lagrangian_zoo.cli import main
from lagrangian_zoo.control.accessibility import accessibility, accessibility_symbolic, scaled_fields
from lagrangian_zoo.mechanisms.twip import controllability as twip_controllability
from lagrangian_zoo.mechanisms.twip import derivation as twip_derivation
from lagrangian_zoo.nullspace import reduced_terms

X0 = [0.3, -0.2, 0.5, 0.1, 0.7]


def test_chained_form_symbolic_and_numeric_rank_5():
    x = sp.symbols("x1:6")
    g1 = sp.Matrix([1, 0, x[1], x[2], x[3]])
    g2 = sp.Matrix([0, 1, 0, 0, 0])
    rank, brackets = accessibility_symbolic({"g1": g1, "g2": g2}, x, at=dict(zip(x, X0)))
    assert rank == 5
    assert brackets["[g1,g2]"] == sp.Matrix([0, 0, -1, 0, 0])
    assert brackets["[g1,[g1,g2]]"] == sp.Matrix([0, 0, 0, 1, 0])
    assert brackets["[g1,[g1,[g1,g2]]]"] == sp.Matrix([0, 0, 0, 0, -1])
    res = accessibility({"g1": lambda y: np.array([1.0, 0.0, y[1], y[2], y[3]]),
                         "g2": lambda y: np.array([0.0, 1.0, 0.0, 0.0, 0.0])}, X0)
    assert res["rank"] == 5 and res["depth"] == 4
    # fields linear in x: central differences are exact up to round-off
    np.testing.assert_allclose(res["brackets"]["[g1,[g1,[g1,g2]]]"], [0, 0, 0, 0, -1], atol=1e-9)
    # with only g1 and the first bracket the rank stops at 3
    assert accessibility({"g1": lambda y: np.array([1.0, 0.0, y[1], y[2], y[3]]),
                          "g2": lambda y: np.array([0.0, 1.0, 0.0, 0.0, 0.0])}, X0, max_depth=2)["rank"] == 3


@pytest.fixture(scope="module")
def slides():
    return lz.load("twip", variant="slides")


def test_hand_derived_reduced_model_equals_pinocchio(slides):
    """The sympy derivation (twip_derivation.symbolic_reduced_model: energies of the four bodies, projected
    by S) and Pinocchio's null-space terms (CRBA, RNEA on the URDF, S from the contact Jacobians)
    agree at 10 random states, both variants: two independent routes, round-off 1e-12."""
    rng = np.random.default_rng(3)
    for mech in (slides, slides.with_variant("body_motors")):
        Mr, br, Br, sy = twip_derivation.symbolic_reduced_model(mech.variant)
        vals = {sp.Symbol(k): v for k, v in twip_derivation.symbolic_parameters(mech).items()}
        args = [sy[k] for k in ("theta", "alpha", "v", "omega", "alpha_dot")]
        f = sp.lambdify(args, [Mr.subs(vals), br.subs(vals), Br.subs(vals)], "numpy")
        plant, basis = mech.plant(), mech.reduced_basis()
        for _ in range(10):
            th, al = rng.uniform(-3, 3), rng.uniform(-1.5, 1.5)
            nu = rng.normal(size=3)
            q, _ = mech.to_model([0.2, -0.1, th, 0.4, -0.3, al])
            r = reduced_terms(plant, basis, q, nu, np.zeros(2))
            M_h, b_h, B_h = (np.array(a, dtype=float) for a in f(th, al, *nu))
            np.testing.assert_allclose(r["M_r"], M_h, rtol=0, atol=1e-12)
            np.testing.assert_allclose(r["b_r"], b_h.ravel(), rtol=0, atol=1e-12)
            np.testing.assert_allclose(r["S"].T @ plant.B, B_h, rtol=0, atol=1e-12)


def test_twip_accessibility_full_at_generic_states_not_at_rest(slides):
    """State (x, y, theta, s, alpha, v, omega, alpha_dot): rank 8 of 8 at two generic states
    (smallest relative singular value ~3e-3, against round-off ~1e-8 of the depth-4 differences);
    at rest upright the brackets up to depth 4 span only 7 (the eighth singular value is ~1e-17)."""
    am = twip_controllability.accessibility_model(slides)
    sf = scaled_fields(am["fields"], am["scales"], am["time_scale"], am["input_scales"])
    for p, nu in (([0.1, -0.2, 0.7, 1.0, -0.5, 0.2], [0.3, 0.4, -0.2]), ([0.5, 0.3, -2.0, 3.0, 1.0, -0.3],
                                                                        [-0.2, 1.0, 0.5])):
        res = accessibility(sf, am["to_state"](p, nu) / am["scales"])
        assert res["rank"] == 8 and res["singular_values"][-1] > 1e-4
    rest = accessibility(sf, am["to_state"]([0] * 6, [0, 0, 0]) / am["scales"], stop_at_full=False)
    assert rest["rank"] == 7 and rest["singular_values"][-1] < 1e-12


def test_controllability_cli(capsys):
    assert main(["controllability", "twip", "--variant", "slides", "--states", "1", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["linear"]["reduced"]["rank"] == 6 and rep["linear"]["reduced"]["n"] == 9
    assert {"y": 1.0} in rep["linear"]["reduced"]["uncontrollable"]
    assert rep["linear"]["controller"]["rank"] == 6
    assert [s["rank"] for s in rep["nonlinear"]["samples"]] == [7, 8]
    assert main(["controllability", "twip", "--depth", "9"]) == 2
    assert "--depth 9 is not allowed" in capsys.readouterr().err
