"""Tests of lemmas.lemma1 (Lemma 1, Aldana-López et al. 2019 / Sai, Xu & Zhang 2023 eq. (4))."""

import math

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from lemmas.lemma1 import (LEMMA1, gamma_lemma1, gamma_lemma1_arb, gamma_lemma1_expr,
                           gamma_lemma1_unchecked, partial_settling_integral, settling_integral,
                           settling_integral_arb)
from lemmas.errors import DomainError, HypothesisViolation

rho_strategy = st.tuples(
    st.floats(0.05, 20.0), st.floats(0.05, 20.0),  # alpha, beta
    st.floats(0.05, 0.9), st.floats(1.1, 4.0),     # kp, kq
    st.sampled_from([0.5, 1.0, 1.5, 2.0]),          # k
).map(lambda t: (t[0], t[1], t[2] / t[4], t[3] / t[4], t[4]))


def test_known_value_pi():
    """For α=β=1, p=1/2, q=3/2, k=1 the settling integral is ∫dV/(√V(1+V)) = π."""
    assert gamma_lemma1(1, 1, 0.5, 1.5, 1) == pytest.approx(math.pi, rel=1e-14)


@settings(max_examples=25, deadline=None)
@given(rho_strategy)
def test_closed_form_matches_mpmath_quadrature(rho):
    """γ(ρ) equals an independent 30-digit mpmath tanh-sinh quadrature of the settling integral.

    The quadrature runs in x = log V, ∫_ℝ e^{(1−kp)x}(α + βe^{(q−p)x})^{−k} dx, split so that
    the slowly decaying tails (rate ≥ 0.1) are resolved.
    """
    alpha, beta, p, q, k = rho
    with mpmath.workdps(30):
        f = lambda x: (mpmath.exp((1 - k * p) * x)  # noqa: E731
                       * (alpha + beta * mpmath.exp((q - p) * x)) ** (-k))
        reference = float(mpmath.quad(f, [-mpmath.inf, -100, -20, 0, 20, 100, mpmath.inf]))
    assert gamma_lemma1(*rho) == pytest.approx(reference, rel=1e-9)


@settings(max_examples=30, deadline=None)
@given(rho_strategy)
def test_closed_form_matches_scipy_quad(rho):
    """γ(ρ) equals scipy quad (settling_integral) for random ρ inside the hypotheses."""
    assert gamma_lemma1(*rho) == pytest.approx(settling_integral(*rho), rel=1e-8)


def test_arb_enclosure_contains_float_and_quadrature():
    """The arb closed form contains the float value and overlaps the rigorous arb quadrature."""
    rho = (2.0, 3.0, 0.7, 1.2, 1.0)
    ball = gamma_lemma1_arb(*rho)
    assert ball.contains(gamma_lemma1(*rho)) or abs(float(ball.mid()) - gamma_lemma1(*rho)) < 1e-12
    assert ball.overlaps(settling_integral_arb(*rho))
    assert float(ball.rad()) < 1e-30


@pytest.mark.parametrize("rho", [(1, 1, 1.0, 2.0, 1.0), (1, 1, 0.6, 2.0, 2.0),
                                 (1, 1, 0.3, 0.9, 1.0), (1, 1, 0.2, 1.0, 1.0)])
def test_hypotheses_violations_raise(rho):
    """kp ≥ 1 or kq ≤ 1 raises HypothesisViolation (the settling integral diverges)."""
    with pytest.raises(HypothesisViolation):
        gamma_lemma1(*rho)


def test_nonpositive_parameter_is_input_error():
    """A nonpositive α is an input error, not a silently wrong γ."""
    with pytest.raises(DomainError):
        gamma_lemma1(-1.0, 1.0, 0.5, 1.5, 1.0)


@settings(max_examples=15, deadline=None)
@given(st.floats(1.0, 1.8), st.floats(0.2, 5.0), st.floats(0.2, 5.0))
def test_teeth_kp_ge_1_partial_integrals_diverge(kp, alpha, beta):
    """Dropping kp < 1: the partial integrals ∫_ε^1 grow without bound as ε → 0 (≥ log growth)."""
    p, q, k = kp, kp + 1.0, 1.0
    a = partial_settling_integral(alpha, beta, p, q, k, 1e-3, 1.0)
    b = partial_settling_integral(alpha, beta, p, q, k, 1e-6, 1.0)
    # at least the logarithmic growth of ∫ V^{-1} (with the integrand ≥ V^{-kp}/(α+β)^k on (0,1])
    assert b - a >= math.log(1e3) / (alpha + beta) ** k * 0.99


def test_teeth_formula_finite_where_integral_diverges():
    """The unchecked closed form is finite (even negative) at kp = 1.3 though the integral diverges."""
    value = gamma_lemma1_unchecked(1.0, 1.0, 1.3, 2.0, 1.0)
    assert math.isfinite(value) and value < 0


@settings(max_examples=10, deadline=None)
@given(st.floats(0.2, 0.9), st.floats(0.2, 5.0))
def test_teeth_kq_le_1_diverges_at_infinity(kq, beta):
    """Dropping kq > 1: ∫_1^X grows without bound as X → ∞."""
    p, q = 0.1, kq
    a = partial_settling_integral(1.0, beta, p, q, 1.0, 1.0, 1e3)
    b = partial_settling_integral(1.0, beta, p, q, 1.0, 1.0, 1e6)
    assert b > a * 1.5


def test_expr_matches_numeric():
    """gamma_lemma1_expr evaluated numerically equals gamma_lemma1."""
    val = float(gamma_lemma1_expr(2, 3, 0.7, 1.2, 1).evalf(30))
    assert val == pytest.approx(gamma_lemma1(2, 3, 0.7, 1.2, 1), rel=1e-14)


def test_evaluate_and_latex():
    """evaluate() gives m_p, m_q, γ of the derived dict; latex() renders the Gamma form."""
    out = LEMMA1.evaluate(alpha=1, beta=1, p=0.5, q=1.5, k=1)
    assert out["m_p"] == pytest.approx(0.5) and out["m_q"] == pytest.approx(0.5)
    assert out["gamma"] == pytest.approx(math.pi)
    assert r"\Gamma" in LEMMA1.latex()
    assert "Aldana" in LEMMA1.explain()


def test_verify_all_obligations_hold_with_all_methods():
    """Every Lemma 1 obligation holds; symbolic, certified and sampled are all present."""
    obs = LEMMA1.verify(samples=30, seed=3)
    assert all(o.ok for o in obs), [o for o in obs if not o.ok]
    assert {o.method for o in obs} == {"symbolic", "certified", "sampled"}
    for o in obs:
        if o.method == "sampled" and "teeth" not in o.id:
            assert "no counterexample in" in o.detail
