"""Steps as lemma instances: constants read from the lemma objects, the match residual, the verified status."""

import sympy as sp

from pptnc_proof.theory.proof.lemma_use import LemmaUse, kappa, lemma_relation, lemma_status
from pptnc_proof.theory.proof.symbolic import identically_zero


def test_constants_come_from_the_lemma_objects():
    """κ = 0.2785 from Lemma 3's hypothesis; B1 at p = 3/4 gives ¼(¾)³ = 27/256; Lemma 4 at p = 2, n = 3 has 1/3."""
    assert kappa() == sp.Rational(557, 2000)
    lhs, rhs = lemma_relation("POWER_BOUND", p=sp.Rational(3, 4))
    assert sp.simplify(rhs - lhs - (sp.Symbol("x", real=True) + sp.Rational(27, 256)
                                    - sp.Symbol("x", real=True) ** sp.Rational(3, 4))) == 0
    lhs, rhs = lemma_relation("LEMMA4", n=3, p=2)
    xi = sp.symbols("xi1:4", nonnegative=True)
    assert sp.expand(lhs - sum(xi) ** 2 / 3) == 0 and sp.expand(rhs - sum(v ** 2 for v in xi)) == 0


def test_an_instance_matches_and_a_wrong_one_does_not():
    """B2 scaled by m: the residual of m·σ̃σ̂ ≤ m(−σ̃²/2 + σ²/2) is 0; with the sign of the lhs flipped it is not."""
    st, s, m = sp.Symbol("st", real=True), sp.Symbol("s", nonnegative=True), sp.Symbol("m", positive=True)
    use = LemmaUse("SIGMA_HAT_BOUND", {}, {"sigmatilde": st, "sigma": s}, m)
    L, R = m * st * (s - st), m * (-st ** 2 / 2 + s ** 2 / 2)
    assert identically_zero(use.residual(L, R))
    assert not identically_zero(use.residual(-L, R))


def test_the_cited_lemmas_are_verified():
    """Every lemma the steps cite has its non-sampled obligations discharged."""
    for key in ("LEMMA3", "LEMMA4", "LEMMA5", "POWER_BOUND", "SIGMA_HAT_BOUND", "CUBIC_SPLIT_BOUND"):
        ok, name, ids = lemma_status(key)
        assert ok and ids, name
