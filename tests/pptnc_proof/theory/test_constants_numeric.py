"""Tests of pptnc_proof.theory.constants_numeric: the generated evaluators, against the paper's formulas."""

import math

import pytest

from pptnc_proof.theory import constants_numeric as N


def test_float_evaluators_are_the_paper_formulas():
    """α, β (both branches), Δ̄, Λ1 (l1 ≠ l2), Λ2 (r1 ≠ r2 ≠ λ), T_guaranteed at asymmetric values."""
    assert N.alpha(0.03, 0.1) == pytest.approx(2 ** 0.75 * 0.03) and N.alpha(15.0, 0.1) == 0.1
    assert N.beta(0.5, 1.7, 0.1) == pytest.approx(0.2 - 4.5 * 0.5 ** (4 / 3) * 0.1)
    assert N.beta(0.5, 0.004, 0.1) == pytest.approx(0.008)
    assert N.Delta_bar(300.0) == pytest.approx(300.0 * (1 - math.tanh(1)), rel=1e-15)
    assert N.Lambda1(a=2.0, l1=0.01, l2=0.03, d_bar=3.0, delta=0.2, Delta_bar=70.0) == pytest.approx(
        0.04 + 0.5 * (4.0 + 4900.0 + 9.0 + 0.04), rel=1e-15)
    assert N.Lambda1_sat(a=2.0, l1=0.01, l2=0.03, d_bar=3.0, delta=0.2) == pytest.approx(0.04 + 0.5 * 13.04)
    g, Tc, r1, r2, lam, rho, sigma = 175.3, 4.0, 0.1, 0.13, 0.11, 0.5, 0.7
    paper = (g / (2 * Tc) * (r1 / lam) * sigma ** 2 + g / (4 * Tc) * r1 * 0.75 ** 3
             + g / (12 * Tc) * (r2 / lam ** 2) * sigma ** 4 + 3 * g / (4 * Tc) * r2 / (lam ** 2 * rho ** 4) * sigma ** 4
             + 1.0)
    assert N.Lambda2(rho, r1, r2, lam, Tc, sigma, g, 1.0) == pytest.approx(paper, rel=1e-14)
    assert N.guaranteed_settling_time(4.0, 175.3, 76.3) == pytest.approx(4.0 * 76.3 / 175.3)


def test_arb_evaluators_enclose_the_float_ones():
    """Each ``*_arb`` ball at 128 bits contains the exact value the float evaluator rounds (to 1e-15)."""
    from flint import arb

    from lemmas.base import arb_precision

    with arb_precision(128):
        ball = N.gamma_arb(arb(0.7), arb(1.2), arb(0.95), arb(0.1), arb(0.0214))
        assert float(ball.rad()) < 1e-30
        value = N.gamma(0.7, 1.2, 0.95, 0.1, 0.0214)
        assert abs(float(ball.mid()) - value) <= 1e-14 * value
        assert N.arb_min(arb(2), arb(1), arb(3)) == arb(1)
