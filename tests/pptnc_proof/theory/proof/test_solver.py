"""Solver runs: proofs, replayed refutations, spurious models and timeouts reported as unknown, cvc5 agreeing."""

import sympy as sp

from pptnc_proof.theory.proof.solver import arb_value, check_implication, replay

x, y = sp.symbols("x y", real=True)
u = sp.Symbol("u", nonnegative=True)


def test_young_is_proved_and_its_weakening_refuted():
    """xy ≤ x²/2 + y²/2 is proved; xy ≤ x²/4 + y²/4 is refuted at a point that replays exactly (margin > 0)."""
    assert check_implication(sp.Le(x * y, x ** 2 / 2 + y ** 2 / 2), timeout=5).verdict == "proved"
    res = check_implication(sp.Le(x * y, x ** 2 / 4 + y ** 2 / 4), timeout=5)
    assert res.verdict == "refuted"
    cex = res.counterexample
    assert cex["replayed"] and cex["float_agrees"] and sp.Rational(cex["exact_margin"]) > 0


def test_hypotheses_restrict_the_state():
    """x² ≤ 1 ⇒ x ≤ 1 is proved; without the hypothesis it is refuted."""
    assert check_implication(sp.Le(x, 1), [sp.Le(x ** 2, 1)], timeout=5).verdict == "proved"
    assert check_implication(sp.Le(x, 1), [], timeout=5).verdict == "refuted"


def test_a_spurious_model_of_the_tanh_relaxation_is_not_a_refutation():
    """tanh u ≥ u/2 on [0, 1] is true but beyond the relaxation: the model does not replay, so unknown."""
    res = check_implication(sp.Ge(sp.tanh(u), u / 2), [sp.Le(u, 1)], timeout=5)
    assert res.verdict == "unknown" and "not confirmed" in res.detail


def test_replay_is_exact():
    """At x = 1, y = 1: x·y ≤ 1/2 fails by exactly 1/2."""
    out = replay(sp.Le(x * y, sp.Rational(1, 2)), [], {x: sp.Integer(1), y: sp.Integer(1)})
    assert out["replayed"] and out["exact_margin"] == "1/2"


def test_arb_encloses_transcendentals():
    """The arb ball of tanh(1/2) + sqrt(2) contains its float value."""
    import math

    ball = arb_value(sp.tanh(sp.Rational(1, 2)) + sp.sqrt(2))
    assert abs(float(ball.mid()) - (math.tanh(0.5) + math.sqrt(2))) < 1e-15 and float(ball.rad()) < 1e-60


def test_cvc5_agrees_and_slices_find_counterexamples():
    """cvc5 proves the same Young inequality; a slice pinning y = 0 finds x > 1 for x·(1 + y) ≤ 1."""
    assert check_implication(sp.Le(x * y, x ** 2 / 2 + y ** 2 / 2), solver="cvc5", timeout=5).verdict == "proved"
    res = check_implication(sp.Le(x * (1 + y), 1), slices=[{y: 0}], slices_only=True, timeout=5)
    assert res.verdict == "refuted" and res.counterexample["values"]["y"] == "0"
