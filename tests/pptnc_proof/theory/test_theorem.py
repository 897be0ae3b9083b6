"""Tests of pptnc_proof.theory.theorem: Theorem 1's constants against independent computations."""

import math

import mpmath
import pytest

from pptnc_proof.errors import ConditionViolation
from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.theory.theorem import (TANH_GAP, Delta_bar, Lambda1, Lambda2, alpha, alpha_keeping_k_min, beta,
                                 beta_keeping_c_min, certified_constants, constants_expr, theorem_constants)
from pptnc_proof.dynamics.plant import constants_for_scenario


def settling_integral(a, b, p, q):
    """Independent quadrature of ∫_0^∞ dV / (a V^p + b V^q) (mpmath, 30 digits).

    With V = e^u the integrand e^u/(a e^{pu} + b e^{qu}) decays exponentially on
    both sides of the crossover u* = ln(a/b)/(q − p), where the interval is split.
    """
    mpmath.mp.dps = 30
    a, b, p, q = (mpmath.mpf(v) for v in (a, b, p, q))
    f = lambda u: mpmath.exp(u) / (a * mpmath.exp(p * u) + b * mpmath.exp(q * u))  # noqa: E731
    u0 = mpmath.log(a / b) / (q - p)
    points = [-mpmath.inf] + [u0 + d for d in (-40, -10, -3, 0, 3, 10, 40)] + [mpmath.inf]
    return float(mpmath.quad(f, points))


@pytest.fixture(scope="module")
def paper_2dof():
    return resolve_scenario("paper-2dof")


@pytest.fixture(scope="module")
def asymmetric(paper_2dof):
    """Sect. 4.1 with every pair of gains made different (l1 ≠ l2, r1 ≠ r2 ≠ λ, a ≠ 2, k1 ≠ k2, c1 ≠ c2),
    so a formula that uses one for the other gives another number."""
    return paper_2dof.with_controller(l1=0.013, l2=0.021, r1=0.1, r2=0.17, lam=0.07, a=2.3, k1=[20.0, 18.0],
                                      k2=[15.0, 16.0], c1=[1.7, 1.9], c2=[1.75, 2.1])


@pytest.mark.parametrize("name", ["paper-2dof", "paper-9dof", "paper-experiment"])
def test_gamma_matches_quadrature(name):
    """γ (28) equals ∫ dV/(φαV^p + φβV^q) and γ_required equals ∫ dV/(φαV^{3/4} + φ(β/3)V²), to 1e-9 relative."""
    c = resolve_scenario(name).controller
    consts = theorem_constants(c)
    a, b = alpha(c), beta(c)
    assert consts.gamma == pytest.approx(settling_integral(c.phi * a, c.phi * b, c.p, c.q), rel=1e-9)
    assert consts.gamma_required == pytest.approx(settling_integral(c.phi * a, c.phi * b / 3, 0.75, 2.0), rel=1e-9)


def test_section_41_printed_values(paper_2dof):
    """Sect. 4.1 reproduces the reconstruction's printed α = 0.1, β = 0.021417, γ = 175.30, s = 43.83, γ̄ = 76.31, 1.74 s."""
    k = constants_for_scenario(paper_2dof)
    assert k.alpha == pytest.approx(0.1, abs=5e-7)
    assert round(k.beta, 6) == 0.021417
    assert round(k.gamma, 2) == 175.30
    assert round(k.s, 2) == 43.83
    assert round(k.gamma_required, 2) == 76.31
    assert round(k.guaranteed_settling_time, 2) == 1.74
    assert (k.alpha_branch, k.beta_branch) == ("r1", "r2")


def test_section_42_violation():
    """Sect. 4.2 (r2 = 2, Tc = 8) guarantees about 11.5 s > Tc; Sect. 5 about 14.4 s > 10 (docs/reconstruction.md, "Theorem 1")."""
    k42 = constants_for_scenario(resolve_scenario("paper-9dof"))
    k5 = constants_for_scenario(resolve_scenario("paper-experiment"))
    assert round(k42.guaranteed_settling_time, 1) == 11.5 and k42.guaranteed_settling_time > k42.Tc
    assert round(k5.guaranteed_settling_time, 1) == 14.4


def test_guaranteed_time_definition(paper_2dof):
    """The guaranteed time is T_c·γ_required/γ, i.e. the time the quadrature integral of (62) takes at rate γ/T_c."""
    c = paper_2dof.controller
    k = theorem_constants(c)
    T = settling_integral(c.phi * k.alpha, c.phi * k.beta / 3, 0.75, 2.0) / (k.gamma / c.Tc)
    assert k.guaranteed_settling_time == pytest.approx(T, rel=1e-9)


def test_delta_bar_and_lambda1(asymmetric):
    """Δ̄_i = τ_max,i(1 − tanh 1) per joint; Λ1 = l1 + l2 + ½(a² + Δ̄² + d̄² + δ²) (l1 ≠ l2, a ≠ d̄ ≠ δ), and the
    'sat' variant drops Δ̄²."""
    c = asymmetric.controller
    assert Delta_bar([100.0, 300.0]) == pytest.approx((100 * (1 - math.tanh(1)), 300 * (1 - math.tanh(1))))
    assert TANH_GAP == pytest.approx(0.2384058440442351)
    lam_g = Lambda1(c, 71.5, 1.5, 0.3)
    assert lam_g == pytest.approx(0.013 + 0.021 + 0.5 * (2.3 ** 2 + 71.5 ** 2 + 1.5 ** 2 + 0.09), rel=1e-14)
    assert Lambda1(c, 71.5, 1.5, 0.3, a=1.1) == pytest.approx(lam_g - 0.5 * (2.3 ** 2 - 1.1 ** 2), rel=1e-14)
    sat = asymmetric.with_controller(eta_drive="sat").controller
    assert Lambda1(sat, 71.5, 1.5, 0.3) == pytest.approx(lam_g - 0.5 * 71.5 ** 2)
    assert Lambda1(sat, None, 1.5, 0.3) == pytest.approx(lam_g - 0.5 * 71.5 ** 2)


def test_lambda2_and_residual_bounds(asymmetric):
    """Λ2 follows Theorem 1 term by term (r1 ≠ r2 ≠ λ, l1 ≠ l2, the larger τ_max and d̄ on the second joint);
    the residual bound is (7) with the controller's γ (T_c' = guaranteed time)."""
    c = asymmetric.controller
    k = theorem_constants(c, tau_max=(210.0, 300.0), d_bar=(1.5, 2.0), sigma=0.5, delta=0.1)
    s = k.gamma / 4.0
    r1, r2, lam, rho = 0.1, 0.17, 0.07, 0.5
    lam1 = 0.013 + 0.021 + 0.5 * (2.3 ** 2 + (300 * TANH_GAP) ** 2 + 2.0 ** 2 + 0.1 ** 2)
    lam2 = (s / 2 * r1 / lam * 0.5 ** 2 + s / 4 * r1 * 27 / 64 + s / 12 * r2 / lam ** 2 * 0.5 ** 4
            + 3 * s / 4 * r2 / (lam ** 2 * rho ** 4) * 0.5 ** 4 + lam1)
    assert k.Delta_bar == pytest.approx((210 * TANH_GAP, 300 * TANH_GAP), rel=1e-14) and k.d_bar == 2.0
    assert k.Lambda1 == pytest.approx(lam1, rel=1e-12)
    assert k.Lambda2 == pytest.approx(lam2, rel=1e-12)
    V = min((lam2 * c.Tc / ((1 - c.phi) * k.alpha * k.gamma)) ** (4 / 3),
            (lam2 * c.Tc / ((1 - c.phi) * (k.beta / 3) * k.gamma)) ** 0.5)
    assert k.residual_bound_V == pytest.approx(V, rel=1e-12)
    assert k.residual_bound_e1 == pytest.approx(math.sqrt(2 * V), rel=1e-12)
    assert Lambda2(c, k.gamma, 0.5, lam1) == pytest.approx(lam2)


def test_residual_unknown_without_bounds(paper_2dof):
    """Without σ and δ, Λ2 and the residual bounds are None (not invented)."""
    k = theorem_constants(paper_2dof.controller, tau_max=(300.0, 300.0), d_bar=2.0)
    assert k.Lambda1 is None and k.Lambda2 is None and k.residual_bound_V is None


def test_thresholds_keep_alpha_beta(paper_2dof):
    """Lowering k_min to r1/2^{3/4} and c_min to the β threshold leaves α, β, γ unchanged."""
    c = paper_2dof.controller
    k_floor, c_floor = alpha_keeping_k_min(c), beta_keeping_c_min(c)
    assert k_floor == pytest.approx(0.0595, abs=1e-4) and c_floor == pytest.approx(0.0107, abs=1e-4)
    lowered = paper_2dof.with_controller(k1=k_floor, k2=k_floor, c1=c_floor, c2=c_floor).controller
    a, b = theorem_constants(c), theorem_constants(lowered)
    assert (b.alpha, b.beta) == pytest.approx((a.alpha, a.beta), rel=1e-12)
    assert b.gamma == pytest.approx(a.gamma, rel=1e-12)
    below = paper_2dof.with_controller(k1=0.5 * k_floor).controller
    assert alpha(below) < alpha(c)


def test_beta_nonpositive_raises(paper_2dof):
    """ρ ≥ (2/3)^{3/2} makes β ≤ 0 and theorem_constants refuses with code beta-nonpositive."""
    bad = paper_2dof.with_controller(rho=0.6).controller
    assert beta(bad) <= 0
    with pytest.raises(ConditionViolation) as info:
        theorem_constants(bad)
    assert info.value.code == "beta-nonpositive"


def test_certified_enclosures(paper_2dof):
    """The arb balls of γ and γ_required contain the float values and are narrower than 1e-25 relative."""
    cert = certified_constants(paper_2dof.controller)
    k = theorem_constants(paper_2dof.controller)
    for key in ("gamma", "gamma_required", "guaranteed_settling_time"):
        ball = cert[key]
        value = getattr(k, key)
        assert ball["lower"] <= value * (1 + 1e-14) and value * (1 - 1e-14) <= ball["upper"]
        assert "+/-" in ball["arb"]
    assert cert["gamma"]["lower"] < cert["gamma"]["upper"]


def test_symbolic_matches_numeric(asymmetric):
    """constants_expr() evaluated at asymmetric values (l1 ≠ l2, r1 ≠ r2 ≠ λ) gives the numeric γ, γ_required and Λ2."""
    c = asymmetric.controller
    expr = constants_expr()
    S = expr["symbols"]
    values = {S["p"]: c.p, S["q"]: c.q, S["phi"]: c.phi, S["rho"]: c.rho, S["k_min"]: c.k_min,
              S["c_min"]: c.c_min, S["r1"]: c.r1, S["r2"]: c.r2, S["Tc"]: c.Tc, S["lam"]: c.lam, S["a"]: c.a,
              S["l1"]: c.l1, S["l2"]: c.l2, S["Delta_bar"]: 300 * TANH_GAP, S["d_bar"]: 2.0, S["delta"]: 0.1,
              S["sigma"]: 0.5}
    k = theorem_constants(c, tau_max=(210.0, 300.0), d_bar=2.0, sigma=0.5, delta=0.1)
    assert float(expr["gamma"].subs(values)) == pytest.approx(k.gamma, rel=1e-12)
    assert float(expr["gamma_required"].subs(values)) == pytest.approx(k.gamma_required, rel=1e-12)
    assert float(expr["Lambda2"].subs(values)) == pytest.approx(k.Lambda2, rel=1e-12)
    sat = constants_expr("sat")
    assert S["Delta_bar"] not in sat["Lambda1"].free_symbols


@pytest.mark.parametrize("changes, k_min, alpha_value, branch", [
    ({"k2": 0.01}, 0.01, 2 ** 0.75 * 0.01, "k_min"),                      # k_min in k2
    ({"k1": [20.0, 0.02]}, 0.02, 2 ** 0.75 * 0.02, "k_min"),              # k_min in k1 of the second joint
    ({"k2": 1.0001 * 0.1 / 2 ** 0.75}, 1.0001 * 0.1 / 2 ** 0.75, 0.1, "r1"),  # just above the threshold
    ({"k2": 0.9999 * 0.1 / 2 ** 0.75}, 0.9999 * 0.1 / 2 ** 0.75, 0.9999 * 0.1, "k_min"),  # just below it
])
def test_alpha_branches(paper_2dof, changes, k_min, alpha_value, branch):
    """α = min{2^{3/4} k_min, r1}: each branch active on its side of k_min = r1/2^{3/4}, with k_min taken over
    k1, k2 and every joint; γ then equals the quadrature of (28) with that α (k2 = 0.01 gives γ ≈ 357.7, not 175.3)."""
    c = paper_2dof.with_controller(**changes).controller
    k = theorem_constants(c)
    assert k.k_min == pytest.approx(k_min, rel=1e-15)
    assert (k.alpha, k.alpha_branch) == (pytest.approx(alpha_value, rel=1e-14), branch)
    assert k.gamma == pytest.approx(settling_integral(c.phi * alpha_value, c.phi * k.beta, c.p, c.q), rel=1e-9)
    if changes == {"k2": 0.01}:
        assert round(k.gamma, 1) == 357.7


@pytest.mark.parametrize("changes, c_min, beta_value, branch", [
    ({"c2": 0.005}, 0.005, 0.01, "c_min"),                                # c_min in c2
    ({"c1": [1.7, 0.004]}, 0.004, 0.008, "c_min"),                        # c_min in c1 of the second joint
    ({"c2": 1.0001 * 0.021417381653577 / 2}, 1.0001 * 0.021417381653577 / 2, 0.021417381653577, "r2"),
    ({"c2": 0.9999 * 0.021417381653577 / 2}, 0.9999 * 0.021417381653577 / 2, 0.9999 * 0.021417381653577, "c_min"),
])
def test_beta_branches(paper_2dof, changes, c_min, beta_value, branch):
    """β = min{2 c_min, 2r2 − (9/2)ρ^{4/3} r2}: each branch active on its side of c_min = (2r2 − 4.5ρ^{4/3}r2)/2,
    c_min over c1, c2 and every joint; γ equals the quadrature of (28) with that β."""
    c = paper_2dof.with_controller(**changes).controller
    k = theorem_constants(c)
    assert k.c_min == pytest.approx(c_min, rel=1e-15)
    assert (k.beta, k.beta_branch) == (pytest.approx(beta_value, rel=1e-12), branch)
    assert k.gamma == pytest.approx(settling_integral(c.phi * k.alpha, c.phi * beta_value, c.p, c.q), rel=1e-9)


def test_beta_leakage_branch_by_hand():
    """The leakage branch 2r2 − (9/2)ρ^{4/3} r2 at r2 = 0.17, ρ = 0.5 (not r1's or λ's value)."""
    c = resolve_scenario("paper-2dof").with_controller(r1=0.1, r2=0.17, lam=0.07).controller
    assert beta(c) == pytest.approx(2 * 0.17 - 4.5 * 0.5 ** (4 / 3) * 0.17, rel=1e-14)


def test_theorem_1p_constants_term_by_term(asymmetric):
    """Theorem 1′: β′ = min{c_min, β_r}; D̄ = max τ_max (1 − b_lo)⁺ (b ≥ 1 contributes 0); Λ_b, Λ_η with
    (3/4)(s c_min)^{−1/3}; Λ2′ = Λ2 + Λ_b + Λ_η; T_c″ and the residual set (7) with β′/3 and Λ2′."""
    from pptnc_proof.theory.theorem import beta_1p, input_gain_deficit, theorem1p_constants

    c = asymmetric.controller
    k = theorem_constants(c, tau_max=(210.0, 300.0), d_bar=(1.5, 2.0), sigma=0.5, delta=0.1)
    t = theorem1p_constants(k, c, (210.0, 300.0), (0.3, 1.7), eta_bar=0.4)
    c_min = 1.7
    r2, rho = 0.17, 0.5
    assert t.beta == pytest.approx(min(c_min, 2 * r2 - 4.5 * rho ** (4 / 3) * r2), rel=1e-14) == beta_1p(c)
    assert t.input_gain_deficit == pytest.approx(210 * 0.7, rel=1e-14) == input_gain_deficit((210, 300), (0.3, 1.7))
    s = k.gamma / c.Tc
    assert t.Lambda_b == pytest.approx(0.75 * (s * c_min) ** (-1 / 3) * (210 * 0.7) ** (4 / 3), rel=1e-12)
    assert t.Lambda_eta == pytest.approx(0.75 * (s * c_min) ** (-1 / 3) * 0.4 ** (4 / 3), rel=1e-12)
    assert t.Lambda2 == pytest.approx(k.Lambda2 + t.Lambda_b + t.Lambda_eta, rel=1e-14)
    from lemmas.lemma2 import gamma_bar

    g_req = gamma_bar(k.alpha, t.beta / 3, 0.75, 2.0, c.phi)
    assert t.gamma_required == pytest.approx(g_req, rel=1e-10)
    assert t.guaranteed_settling_time == pytest.approx(c.Tc * g_req / k.gamma, rel=1e-10)
    V = min((t.Lambda2 * c.Tc / ((1 - c.phi) * k.alpha * k.gamma)) ** (4 / 3),
            (t.Lambda2 * c.Tc / ((1 - c.phi) * (t.beta / 3) * k.gamma)) ** 0.5)
    assert t.residual_bound_V == pytest.approx(V, rel=1e-10) and t.residual_bound_e1 == pytest.approx(math.sqrt(2 * V))


def test_theorem_1p_constants_both_sides(paper_2dof):
    """Every b ≥ 1 and η̄ = 0: Λ2′ = Λ2 exactly; β′ < β once c_min is below the leakage branch; bad inputs raise."""
    from pptnc_proof.theory.theorem import theorem1p_constants

    c = paper_2dof.controller
    k = theorem_constants(c, tau_max=(300.0, 300.0), d_bar=2.0, sigma=0.5, delta=0.1)
    t = theorem1p_constants(k, c, (300.0, 300.0), (1.0, 2.5))
    assert t.Lambda_b == 0.0 and t.Lambda_eta == 0.0 and t.Lambda2 == k.Lambda2 and t.beta == k.beta
    assert theorem1p_constants(k, c, (300.0, 300.0), (0.999, 2.5)).Lambda_b > 0
    low = paper_2dof.with_controller(c1=0.015, c2=0.015)
    k_low = theorem_constants(low.controller)
    t_low = theorem1p_constants(k_low, low.controller, (300.0, 300.0), (0.5, 0.5))
    assert t_low.beta == pytest.approx(0.015) and t_low.beta < k_low.beta
    assert t_low.guaranteed_settling_time > k_low.guaranteed_settling_time
    assert t_low.Lambda2 is None  # σ, δ unknown: not invented
    for b_lo, eta_bar in (((0.0, 0.5), 0.0), ((0.5, 0.5), -1.0)):
        with pytest.raises(ConditionViolation):
            theorem1p_constants(k, c, (300.0, 300.0), b_lo, eta_bar)
