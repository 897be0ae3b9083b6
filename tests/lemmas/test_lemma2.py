"""Tests of lemmas.lemma2 (Lemma 2 of Sai, Xu & Zhang 2023, eqs. (5)-(7))."""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from lemmas.lemma1 import gamma_lemma1
from lemmas.lemma2 import (LEMMA2, gamma_bar, gamma_bar_arb, gamma_bar_expr, residual_bound_V,
                           residual_set_expr, thresholds, time_to_residual_set)
from lemmas.errors import HypothesisViolation

consts = st.tuples(st.floats(0.01, 10), st.floats(0.01, 10), st.floats(0.05, 0.95),
                   st.floats(1.05, 4.0), st.floats(0.05, 0.99), st.floats(1e-3, 100),
                   st.floats(0.1, 20))


def test_paper_values_sect_4_1():
    """The reconstruction's values for Sect. 4.1 (docs/reconstruction.md): γ(0.1, 0.021417, 0.7, 1.2, 0.95) = 175.30, γ̄(0.1, β/3, 3/4, 2) = 76.31."""
    assert gamma_bar(0.1, 0.021417, 0.7, 1.2, 0.95) == pytest.approx(175.30, abs=0.01)
    assert gamma_bar(0.1, 0.021417 / 3, 0.75, 2.0, 0.95) == pytest.approx(76.31, abs=0.01)


@settings(max_examples=40, deadline=None)
@given(consts)
def test_gamma_bar_is_lemma1_with_phi_share(c):
    """γ̄(ᾱ, β̄, p, q, φ) = γ_Lemma1(φᾱ, φβ̄, p, q, 1) numerically."""
    ab, bb, p, q, phi = c[:5]
    assert gamma_bar(ab, bb, p, q, phi) == pytest.approx(gamma_lemma1(phi * ab, phi * bb, p, q, 1), rel=1e-12)


@settings(max_examples=60, deadline=None)
@given(consts, st.floats(0.0, 8.0))
def test_case_inequality_above_threshold(c, log_factor):
    """For V ≥ min threshold, −(γ̄/T_c)(ᾱV^p+β̄V^q)+η ≤ −(γ̄/T_c)φ(ᾱV^p+β̄V^q)."""
    ab, bb, p, q, phi, eta, Tc = c
    g = gamma_bar(ab, bb, p, q, phi)
    V = residual_bound_V(*c) * math.exp(log_factor)
    lhs = -(g / Tc) * (ab * V ** p + bb * V ** q) + eta
    rhs = -(g / Tc) * phi * (ab * V ** p + bb * V ** q)
    assert lhs <= rhs + 1e-9 * max(abs(lhs), abs(rhs), eta)


@settings(max_examples=40, deadline=None)
@given(consts, st.floats(0.01, 0.95))
def test_teeth_case_inequality_fails_inside_residual_set(c, frac):
    """Where (1−φ)(γ̄/T_c)(ᾱV^p+β̄V^q) < η the case inequality fails: the thresholds are needed.

    Such V lie below both thresholds scaled by 2^{−1/p}, 2^{−1/q} (each term < η/2). Note the
    residual set (7) is conservative: just below its bound the inequality may still hold.
    """
    ab, bb, p, q, phi, eta, Tc = c
    g = gamma_bar(ab, bb, p, q, phi)
    th = thresholds(*c)
    V = min(th.case1 * 2 ** (-1 / p), th.case2 * 2 ** (-1 / q)) * frac
    lhs = -(g / Tc) * (ab * V ** p + bb * V ** q) + eta
    rhs = -(g / Tc) * phi * (ab * V ** p + bb * V ** q)
    assert lhs > rhs


def test_thresholds_and_residual_min():
    """residual_bound_V is the min of the two thresholds, and V^p at case1 equals ηT_c/(ᾱγ̄(1−φ))."""
    c = (0.1, 0.021417 / 3, 0.75, 2.0, 0.95, 1.0, 4.0)
    th = thresholds(*c)
    assert residual_bound_V(*c) == min(th.case1, th.case2)
    g = gamma_bar(*c[:5])
    assert th.case1 ** 0.75 == pytest.approx(1.0 * 4.0 / (0.1 * g * 0.05))


@settings(max_examples=25, deadline=None)
@given(consts, st.floats(-2, 12))
def test_reaching_time_le_Tc(c, log_v0):
    """The worst-case ODE V̇ = −(γ̄/T_c)(ᾱV^p+β̄V^q)+η reaches the residual set (7) within T_c."""
    assert time_to_residual_set(*c, 10 ** log_v0) <= c[-1] * (1 + 1e-9)


def test_expr_builders_match_numeric():
    """gamma_bar_expr and residual_set_expr evaluate to gamma_bar and residual_bound_V."""
    c = (0.1, 0.021417 / 3, 0.75, 2.0, 0.95, 1.0, 4.0)
    assert float(gamma_bar_expr(*c[:5]).evalf(30)) == pytest.approx(gamma_bar(*c[:5]), rel=1e-13)
    assert float(residual_set_expr(*c).evalf(30)) == pytest.approx(residual_bound_V(*c), rel=1e-12)
    ab = sp.Symbol("alpha_bar", positive=True)
    assert ab in gamma_bar_expr(ab, 1, sp.Rational(3, 4), 2, sp.Rational(19, 20)).free_symbols


def test_arb_enclosure():
    """gamma_bar_arb is a tight ball around gamma_bar."""
    ball = gamma_bar_arb("0.1", "0.021417", "0.7", "1.2", "0.95")
    assert abs(float(ball.mid()) - gamma_bar(0.1, 0.021417, 0.7, 1.2, 0.95)) < 1e-10
    assert float(ball.rad()) < 1e-25


@pytest.mark.parametrize("bad", [dict(p=1.2), dict(q=0.9), dict(phi=1.0), dict(phi=0.0)])
def test_hypothesis_violation_raises(bad):
    """p ∉ (0,1), q ≤ 1 or φ ∉ (0,1) raise HypothesisViolation."""
    kw = dict(alpha_bar=1.0, beta_bar=1.0, p=0.5, q=2.0, phi=0.5)
    kw.update(bad)
    with pytest.raises(HypothesisViolation):
        gamma_bar(**kw)


def test_verify_all_obligations_hold():
    """Every Lemma 2 obligation holds and all three methods appear."""
    obs = LEMMA2.verify(samples=30, seed=5)
    assert all(o.ok for o in obs), [o for o in obs if not o.ok]
    assert {o.method for o in obs} == {"symbolic", "certified", "sampled"}
    assert LEMMA2.evaluate(alpha_bar=0.1, beta_bar=0.021417 / 3, p=0.75, q=2, phi=0.95, eta=1,
                           Tc=4)["gamma_bar"] == pytest.approx(76.308, abs=1e-3)
