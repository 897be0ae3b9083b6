"""Tests of the pointwise step checks: they pass true inequalities and catch broken ones (teeth)."""

import numpy as np

from lemmas.lemma3 import KAPPA
from pptnc_proof.analysis.audit import steps


def _grid(T=500, n=2, seed=0):
    """Random samples of signals, (T, n)."""
    rng = np.random.default_rng(seed)
    return np.linspace(0, 1, T), rng


def test_lemma3_step_holds_and_broken_constant_fails():
    """(43) holds on random e1 with κ = 0.2785 and fails when κ is replaced by half of it."""
    t, rng = _grid()
    e1 = rng.normal(scale=0.05, size=(t.size, 2))
    bar = 40 * (0.3 * np.sign(e1) * np.sqrt(np.abs(e1)) + 0.1 * e1**3)
    xi1 = -bar * np.tanh(e1 * bar / 0.01)
    good = steps.step_43(t, e1, xi1, bar, KAPPA, 0.01)
    assert good.verdict == "holds" and good.holds_fraction == 1.0
    assert good.tightness is not None and 1.0 <= good.tightness < 1.5
    bad = steps.step_43(t, e1, xi1, bar, KAPPA / 2, 0.01)
    assert bad.verdict == "fails" and bad.holds_fraction < 1.0 and bad.worst_margin < 0


def test_broken_young_inequality_detected():
    """A (47) check with the s2²/2 term dropped (lhs s2·d, variable 0) fails where |s2 d| > d̄²/2."""
    t, rng = _grid()
    s2, d = rng.normal(size=(t.size, 2)), rng.uniform(-2, 2, size=(t.size, 2))
    assert steps.step_47_disturbance(t, s2, d, 2.0).holds
    broken = steps.check_inequality("(47) broken", "s2 d <= d_bar^2/2", "sampled", t, s2 * d, 0.0, 0.5)
    assert not broken.holds
    assert broken.worst_time in t and broken.worst_joint in (0, 1)


def test_sigma_bounds_hold_for_any_estimate():
    """(49), AM-GM, Lemma 5 and the combined σ̃σ̂³ bound hold for random σ̂ and σ (they are algebraic)."""
    t, rng = _grid()
    sigma = np.array([0.5, 3.0])
    sigma_hat = rng.normal(scale=4.0, size=(t.size, 2))
    tilde = sigma - sigma_hat
    for result in (steps.step_49(t, tilde, sigma_hat, sigma), steps.step_am_gm(t, tilde, sigma),
                   steps.step_lemma5(t, tilde, sigma, 0.5), steps.step_sigma_cubic(t, tilde, sigma_hat, sigma, 0.5)):
        assert result.holds, result.equation


def test_lemma5_with_rho_too_large_breaks():
    """The combined σ̃σ̂³ bound with the Lemma-5 term dropped from its constant fails (teeth)."""
    t, rng = _grid()
    sigma = np.array([1.0, 1.0])
    sigma_hat = rng.normal(scale=1.0, size=(t.size, 2))
    tilde = sigma - sigma_hat
    variable = -(1 - 2.25 * 0.5 ** (4 / 3)) * tilde**4
    broken = steps.check_inequality("x", "without (3/4)rho^-4 sigma^4", "lemma", t, tilde * sigma_hat**3,
                                    variable, sigma**4 / 12)
    assert not broken.holds


def test_lemma4_steps_and_loose_verdict():
    """(60), (61) hold for non-negative terms; a constant 1e6× what the data needs is 'holds-loose'."""
    t, rng = _grid()
    V1, V2, V3 = (rng.exponential(size=(t.size, 2)) for _ in range(3))
    assert steps.step_60(t, V1, V2, V3).verdict == "holds"
    assert steps.step_61(t, V1, V2, V3).verdict == "holds"
    V = V1 + V2 + V3
    Vdot = -V + 1.0
    loose = steps.step_62(t, Vdot, V, 1.0, 0.1, 0.1, 1e6)
    assert loose.status == "holds-loose" and loose.verdict == "holds" and loose.loose and loose.tightness > 1e3


def test_identity_check_catches_a_missing_term():
    """The decomposition check passes an exact sum and fails when one gap term is left out."""
    t, rng = _grid()
    a, b = rng.normal(size=(t.size, 2)), rng.normal(size=(t.size, 2))
    scale = np.abs(a) + np.abs(b)
    assert steps.check_identity("id", "a+b", t, a + b, a + b, scale).holds
    assert not steps.check_identity("id", "a+b vs a", t, a + b, a, scale).holds
