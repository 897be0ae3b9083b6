"""The exact polynomial encoding: roots, |x|, sign, min and the tanh relaxation, decided by z3."""

import pytest
import sympy as sp

from pptnc_proof.theory.proof.encode import Encoder, EncodingError
from pptnc_proof.theory.proof.solver import check_implication

x, y = sp.symbols("x y", real=True)
u = sp.Symbol("u", nonnegative=True)


@pytest.mark.parametrize("goal", [
    sp.Eq(sp.sqrt(x ** 2), sp.Abs(x)),
    sp.Eq(sp.Abs(x) ** sp.Rational(3, 2), (x ** 2) ** sp.Rational(3, 4)),
    sp.Eq(2 ** sp.Rational(3, 4) * (x ** 2 / 2) ** sp.Rational(3, 4), sp.Abs(x) ** sp.Rational(3, 2)),
    sp.Le(sp.Min(x, y), sp.Max(x, y)),
    sp.Eq(sp.sign(x) * x, sp.Abs(x)),
    sp.Le(sp.tanh(u), u),
])
def test_true_statements_are_proved(goal):
    """Identities with fractional powers (through shared roots and algebraic numbers) and the relaxed tanh."""
    assert check_implication(goal, timeout=5).verdict == "proved"


def test_a_false_power_identity_is_refuted_and_replayed():
    """Teeth: |x|^{3/2} = 2^{1/2}(x²/2)^{3/4} is false (the factor is 2^{3/4}); the model replays exactly."""
    res = check_implication(sp.Eq(sp.Abs(x) ** sp.Rational(3, 2), sp.sqrt(2) * (x ** 2 / 2) ** sp.Rational(3, 4)),
                            timeout=5)
    assert res.verdict == "refuted" and res.counterexample["replayed"]


def test_unsupported_constructs_raise():
    """exp has no exact encoding: EncodingError (the obligation then reads unknown)."""
    with pytest.raises(EncodingError):
        Encoder().expr(sp.exp(x))
    assert check_implication(sp.Le(sp.exp(x), 1 + x), timeout=2).verdict == "unknown"


def test_tanh_of_a_number_is_enclosed():
    """tanh(1) is enclosed by an arb ball: 0.7615 < tanh 1 < 0.7616 is proved, tanh 1 < 0.76 refuted."""
    t1 = sp.tanh(1)
    inside = sp.And(sp.Gt(t1, sp.Rational(7615, 10000), evaluate=False),
                    sp.Lt(t1, sp.Rational(7616, 10000), evaluate=False))
    res = check_implication(inside, timeout=5)
    assert res.verdict == "proved" and res.relaxed
    assert check_implication(sp.Lt(t1, sp.Rational(76, 100), evaluate=False), timeout=5).verdict == "refuted"
