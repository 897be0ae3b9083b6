"""The z3 checks of the lemmas' polynomial statements prove them, and fail on weakened ones (teeth)."""

import sympy as sp

from lemmas import ALL, CUBIC_SPLIT_BOUND, LEMMA4, LEMMA5
from lemmas.smt import smt_obligations, z3_proves


def test_the_polynomial_lemmas_are_proved_by_z3():
    """Lemma 4 (p = 2, n = 2, 3), Lemma 5's instance and Bounds B1–B4: each an ``smt`` obligation that holds."""
    ids = {ob.id: ob for lemma in ALL for ob in smt_obligations(lemma)}
    assert set(ids) == {"lemma4.smt.p2_n2", "lemma4.smt.p2_n3", "lemma5.smt.instance_3_1_rho43",
                        "bounds.B1.smt.instance_p3/4", "bounds.B2.smt", "bounds.B3.smt", "bounds.B4.smt"}
    for ob in ids.values():
        assert ob.ok and ob.method == "smt" and "unsat" in ob.detail, ob.id
    assert {"lemma4.smt.p2_n2", "lemma4.smt.p2_n3"} <= {ob.id for ob in LEMMA4.verify(samples=2)}


def test_weakened_statements_fail():
    """Teeth: B3 with σ⁴/13, Lemma 4 without the 1/n, Lemma 5 with its weights swapped — z3 finds counterexamples."""
    st, s = sp.symbols("sigmatilde sigma", real=True)
    ok, detail = z3_proves(sp.Le(st * s ** 3 - 3 * st ** 2 * s ** 2, s ** 4 / 13))
    assert not ok and "counterexample" in detail
    x1, x2 = sp.symbols("x1 x2", nonnegative=True)
    assert not z3_proves(sp.Ge(x1 ** 2 + x2 ** 2, (x1 + x2) ** 2))[0]
    x, y = sp.symbols("x y", real=True)
    rho = sp.Symbol("rho", positive=True)
    r = rho ** sp.Rational(4, 3)
    swapped = sp.Le(sp.Abs(x) ** 3 * sp.Abs(y), sp.Rational(1, 4) * r * x ** 4 + sp.Rational(3, 4) * r ** -3 * y ** 4)
    assert not z3_proves(swapped)[0]
    assert CUBIC_SPLIT_BOUND.name and LEMMA5.name
