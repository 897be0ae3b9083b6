"""The numeric formula functions of the PPTNC law (25)–(37), (64), each against a hand evaluation.

Every gain is different from every other (k1 ≠ k2, c1 ≠ c2, l1 ≠ l2, r1 ≠ r2 ≠ λ) and differs between
the two joints, so a formula that uses one gain for another, or joint 0's gain for joint 1, gives a
different number. The symbolic source is compared in tests/pptnc_proof/theory/test_law.py; these tests
check the formulas themselves against values computed here by hand.
"""

import math

import numpy as np
import pytest

from pptnc_proof.dynamics import law

S = 7.3
K1, K2 = np.array([0.3, 0.47]), np.array([5.0, 3.1])
C1, C2 = np.array([0.2, 0.37]), np.array([0.23, 0.11])
L1, L2 = 0.013, 0.021
R1, R2, LAM, A = 0.1, 0.17, 0.07, 2.3
TAU_MAX = np.array([300.0, 210.0])
#: The maximiser of ``x tanh x`` gap: ``|x| − x tanh(x)`` is largest, 0.2785 (Lemma 3), at ``x ≈ 0.6392``.
LEMMA3_KAPPA = 0.2785


def _sig(x):
    return math.copysign(math.sqrt(abs(x)), x)


def test_xi1_bar_is_equation_27_per_joint():
    """ξ̄1 = s (k1 sig^{1/2}(e1) + (c1/2) e1³), joint i with its own k1_i, c1_i (hand values, both signs)."""
    e1 = np.array([[0.4, -0.9], [-0.25, 1.7]])
    got = law.xi1_bar(e1, S, K1, C1)
    for b in range(2):
        for i in range(2):
            x = e1[b, i]
            assert got[b, i] == pytest.approx(S * (K1[i] * _sig(x) + 0.5 * C1[i] * x ** 3), rel=1e-14)


def test_xi1_is_equation_26_and_opposes_e1():
    """ξ1 = −ξ̄1 tanh(e1 ξ̄1/l1) (hand value with l1); it never has the sign of e1 and |ξ1| ≤ |ξ̄1|."""
    e1 = np.linspace(-2, 2, 41)[:, None] * np.ones(2)
    bar = law.xi1_bar(e1, S, K1, C1)
    xi1 = law.xi1(e1, bar, L1)
    assert xi1[3, 1] == pytest.approx(-bar[3, 1] * math.tanh(e1[3, 1] * bar[3, 1] / L1), rel=1e-14)
    assert np.all(e1 * xi1 <= 0) and np.all(np.abs(xi1) <= np.abs(bar))
    # with l1 and l2 swapped the smoothing width differs: the value does too
    small = np.array([[0.001, -0.0007]])
    b = law.xi1_bar(small, S, K1, C1)
    assert not np.allclose(law.xi1(small, b, L1), law.xi1(small, b, L2), rtol=1e-3)


def test_xi1_meets_lemma3_bound_with_l1():
    """Lemma 3 applied to (26): 0 ≤ |e1 ξ̄1| + e1 ξ1 ≤ 0.2785 l1, sharp near e1 ξ̄1/l1 = 0.6392."""
    e1 = np.geomspace(1e-6, 1.0, 4001)[:, None] * np.ones(2)
    bar = law.xi1_bar(e1, S, K1, C1)
    gap = np.abs(e1 * bar) + e1 * law.xi1(e1, bar, L1)
    assert np.all(gap >= -1e-15) and np.all(gap <= LEMMA3_KAPPA * L1)
    assert gap.max() > 0.2784 * L1  # the sampled grid comes within 1e-4 of the sharp constant


def test_xi1_derivative_matches_finite_differences():
    """ξ̇1 = (∂ξ1/∂e1) ė1 agrees with a central difference of (26)-(27) in e1, per joint, both signs."""
    e1 = np.array([[0.3, -0.02], [-1.1, 0.6], [1e-4, -2e-3]])
    de1 = np.array([[0.7, -1.3], [2.0, 0.4], [-0.5, 0.9]])
    got = law.xi1_derivative(e1, de1, S, K1, C1, L1)
    h = 1e-7 * np.maximum(np.abs(e1), 1e-3)
    f = lambda x: law.xi1(x, law.xi1_bar(x, S, K1, C1), L1)  # noqa: E731
    numeric = (f(e1 + h) - f(e1 - h)) / (2 * h) * de1
    np.testing.assert_allclose(got, numeric, rtol=1e-5)


def test_xi1_derivative_is_finite_and_zero_at_zero_error():
    """At e1 = 0 (ξ1 ≈ −s²k1² e1|e1|/l1 there) the derivative is finite: 0, for any ė1."""
    got = law.xi1_derivative(np.zeros((1, 2)), np.array([[3.0, -2.0]]), S, K1, C1, L1)
    assert np.all(np.isfinite(got)) and np.allclose(got, 0.0)


def test_s2_error_is_equation_35():
    """s2 = x2 − ẏ_d − ξ1 − η (each term with its own sign)."""
    got = law.s2_error(np.array([[1.0, 2.0]]), np.array([0.5, -0.25]), np.array([[0.125, -1.0]]),
                       np.array([[0.0625, 4.0]]))
    np.testing.assert_array_equal(got, [[1.0 - 0.5 - 0.125 - 0.0625, 2.0 + 0.25 + 1.0 - 4.0]])


def test_sigma_hat_dot_is_equation_30():
    """σ̂̇ = λ/(2a²) s2²‖Ψ‖² − s (r1 σ̂ + (r2/λ) σ̂³) (hand value; r1, r2, λ all different)."""
    sigma_hat, s2, psi2 = np.array([[0.8, 1.9]]), np.array([[0.3, -0.6]]), np.array([[2.5]])
    got = law.sigma_hat_dot(sigma_hat, s2, psi2, S, A, LAM, R1, R2)
    for i in range(2):
        x = sigma_hat[0, i]
        want = LAM / (2 * A * A) * s2[0, i] ** 2 * 2.5 - S * (R1 * x + R2 / LAM * x ** 3)
        assert got[0, i] == pytest.approx(want, rel=1e-14)
    # the leakage alone: r1 sets the linear part, r2/λ the cubic one
    lin = law.sigma_hat_dot(np.array([[1e-4]]), np.zeros((1, 1)), np.zeros((1, 1)), S, A, LAM, R1, R2)
    cub = law.sigma_hat_dot(np.array([[10.0]]), np.zeros((1, 1)), np.zeros((1, 1)), S, A, LAM, R1, R2)
    assert lin[0, 0] == pytest.approx(-S * R1 * 1e-4, rel=1e-6)
    assert cub[0, 0] == pytest.approx(-S * (R1 * 10 + R2 / LAM * 1000), rel=1e-14)


def test_g_smooth_is_equation_32_per_joint():
    """g(τ) = τ_max,i tanh(τ/τ_max,i): odd, below τ_max,i of its own joint, ≈ τ for small τ."""
    tau = np.array([[150.0, 150.0], [-1e-3, 1e-3], [1e5, -1e5]])
    g = law.g_smooth(tau, TAU_MAX)
    assert g[0, 0] == pytest.approx(300 * math.tanh(0.5)) and g[0, 1] == pytest.approx(210 * math.tanh(150 / 210))
    np.testing.assert_allclose(g[1], tau[1], rtol=1e-9)
    np.testing.assert_allclose(np.abs(g[2]), TAU_MAX)
    assert np.all(np.abs(g) <= TAU_MAX)


def test_saturation_gap_is_at_most_delta_bar_of_each_joint():
    """|sat(τ) − g(τ)| ≤ τ_max,i (1 − tanh 1), attained at |τ| = τ_max,i: the Δ̄_i of (31)-(33), per joint."""
    tau = np.linspace(-1000, 1000, 20001)[:, None] * np.ones(2)
    gap = np.abs(law.saturate(tau, TAU_MAX) - law.g_smooth(tau, TAU_MAX))
    bound = TAU_MAX * (1 - math.tanh(1.0))
    assert np.all(gap <= bound * (1 + 1e-12))
    np.testing.assert_allclose(gap.max(axis=0), bound, rtol=1e-6)


def test_kappa_eta_uses_k2_c2():
    """κ_η = s (k2 sig^{1/2}(η) + (c2/2) η³) per joint (hand values, both signs)."""
    eta = np.array([[0.5, -1.5]])
    got = law.kappa_eta(eta, S, K2, C2)
    for i in range(2):
        x = eta[0, i]
        assert got[0, i] == pytest.approx(S * (K2[i] * _sig(x) + 0.5 * C2[i] * x ** 3), rel=1e-14)


def test_eta_dot_is_equation_34():
    """η̇ = −κ_η + (drive − τ), with drive = g(τ) or sat(τ)."""
    kappa, tau, drive = np.array([[0.5, -2.0]]), np.array([[400.0, -10.0]]), np.array([[300.0, -9.5]])
    np.testing.assert_array_equal(law.eta_dot(kappa, tau, drive), [[-0.5 - 100.0, 2.0 + 0.5]])


def test_xi2_bar_is_equation_37():
    """ξ̄2 = s (k2 sig^{1/2}(s2) + (c2/2) s2³) + σ̂ s2 ‖Ψ‖²/(2a²) + (3/2) s2 + κ_η (hand value)."""
    s2, sigma_hat, psi2, kappa = np.array([[0.36, -0.81]]), np.array([[1.2, 0.4]]), np.array([[3.0]]), \
        np.array([[0.05, -0.7]])
    got = law.xi2_bar(s2, sigma_hat, psi2, kappa, S, K2, C2, A)
    for i in range(2):
        x = s2[0, i]
        want = (S * (K2[i] * _sig(x) + 0.5 * C2[i] * x ** 3) + sigma_hat[0, i] * x * 3.0 / (2 * A * A)
                + 1.5 * x + kappa[0, i])
        assert got[0, i] == pytest.approx(want, rel=1e-14)


def test_xi2_bar_nonsingular_variant_64():
    """With s0 > 0, sig^{1/2}(s2) becomes s2 (s2² + s0²)^{−1/4} (64): equal to (37) far from 0, linear near 0."""
    zero = np.zeros((1, 2))
    far = np.array([[40.0, -55.0]])
    plain = law.xi2_bar(far, zero, np.zeros((1, 1)), zero, S, K2, C2, A)
    ns = law.xi2_bar(far, zero, np.zeros((1, 1)), zero, S, K2, C2, A, s0=0.05)
    np.testing.assert_allclose(ns, plain, rtol=1e-5)
    tiny = np.array([[1e-8, -1e-8]])
    ns_tiny = law.xi2_bar(tiny, zero, np.zeros((1, 1)), zero, S, K2, C2, A, s0=0.05)
    # slope at 0 is s k2 s0^{-1/2} + 3/2 (finite), whereas sig^{1/2} has an infinite slope
    np.testing.assert_allclose((ns_tiny / tiny)[0], S * K2 / math.sqrt(0.05) + 1.5, rtol=1e-6)


def test_tau_law_is_equation_36_with_l2():
    """τ = −ξ̄2 tanh(s2 ξ̄2/l2); Lemma 3 gives s2 τ ≤ −|s2 ξ̄2| + 0.2785 l2, sharp — so l2 (not l1) is the width."""
    s2 = np.geomspace(1e-6, 1.0, 4001)[:, None] * np.array([1.0, -1.0])
    zero = np.zeros_like(s2)
    bar = law.xi2_bar(s2, zero, np.zeros((s2.shape[0], 1)), zero, S, K2, C2, A)
    tau = law.tau_law(s2, bar, L2)
    assert tau[7, 1] == pytest.approx(-bar[7, 1] * math.tanh(s2[7, 1] * bar[7, 1] / L2), rel=1e-14)
    gap = np.abs(s2 * bar) + s2 * tau
    assert np.all(gap <= LEMMA3_KAPPA * L2) and gap.max() > 0.2784 * L2
    # the same arrays with the other width miss the sharp constant of l2
    gap_l1 = np.abs(s2 * bar) + s2 * law.tau_law(s2, bar, L1)
    assert gap_l1.max() < 0.2785 * L1 < 0.2784 * L2
