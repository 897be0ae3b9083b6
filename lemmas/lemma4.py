"""Lemma 4 (Zuo): power-sum inequalities.

Source: Zuo (the paper's ref. [11]), as used in Sai, Xu & Zhang 2023,
Sect. 2.1, Lemma 4. For ``ξ_1, …, ξ_n ≥ 0``:

    Σ ξ_i^p ≥ (Σ ξ_i)^p                 for 0 < p ≤ 1,
    Σ ξ_i^p ≥ n^{1−p} (Σ ξ_i)^p          for p > 1.

The proof of Theorem 1 uses it with the exponents 3/4 and 2 over the three
terms of V (eqs. (60)-(61)), so those instances are proved symbolically for
n = 2 and n = 3; the general statement is only sampled.

Methods, honestly: for p = 2 the inequality is the sum-of-squares identity
``nΣξ_i² − (Σξ_i)² = Σ_{i<j}(ξ_i − ξ_j)²`` (sympy ``expand``). For p = 3/4,
sympy checks the homogeneity reduction to ``t_i = ξ_i/Σξ ∈ [0, 1]`` with
``Σt_i = 1`` and the factorisation ``s³ − s⁴ = s³(1 − s)`` (``t = s⁴``),
which gives ``t^{3/4} ≥ t`` on [0, 1]; the one-line sign argument that
chains them is stated in the detail.
"""

import itertools
from fractions import Fraction

import numpy as np

from lemmas.base import Lemma, no_counterexample, run_obligation, teeth_detail

__all__ = [
    "zuo_factor",
    "zuo_lower_bound",
    "power_sum",
    "Lemma4",
    "LEMMA4",
]


def zuo_factor(n, p):
    """The factor of Lemma 4: 1 for ``0 < p ≤ 1``, ``n^{1−p}`` for ``p > 1``.

    Sai, Xu & Zhang 2023, Lemma 4 (Zuo, ref. [11]). Exact (a
    :class:`fractions.Fraction`) for an integer ``p``: the proof's instance
    ``n = 3``, ``p = 2`` (the three terms of V (38), eq. (61)) gives 1/3, the
    ``β/3`` of (62).

    Parameters
    ----------
    n : int
        Number of terms, ``n ≥ 1``.
    p : int, float or fractions.Fraction
        Exponent, ``p > 0``.

    Returns
    -------
    fractions.Fraction or float
        ``Σξ_i^p ≥ factor · (Σξ_i)^p``.
    """
    if not p > 0:
        raise ValueError("Lemma 4 needs p > 0")
    if p <= 1:
        return Fraction(1)
    if Fraction(p).denominator == 1:
        return Fraction(int(n)) ** (1 - int(p))
    return float(n) ** (1.0 - float(p))


def power_sum(xi, p):
    """``Σ ξ_i^p``, the left side of Lemma 4.

    Sai, Xu & Zhang 2023, Lemma 4 (Zuo, ref. [11]).

    Parameters
    ----------
    xi : array_like
        Nonnegative numbers ξ_1..ξ_n (last axis).
    p : float
        Exponent, ``p > 0``.

    Returns
    -------
    float or ndarray
        The power sum over the last axis.
    """
    return np.sum(np.asarray(xi, dtype=float) ** p, axis=-1)


def zuo_lower_bound(xi, p):
    """Lower bound of ``Σ ξ_i^p`` given by Lemma 4.

    Sai, Xu & Zhang 2023, Lemma 4 (Zuo, ref. [11]): ``(Σξ_i)^p`` for
    ``0 < p ≤ 1`` and ``n^{1−p}(Σξ_i)^p`` for ``p > 1``.

    Parameters
    ----------
    xi : array_like
        Nonnegative numbers ξ_1..ξ_n (last axis).
    p : float
        Exponent, ``p > 0``.

    Returns
    -------
    float or ndarray
        The bound.
    """
    xi = np.asarray(xi, dtype=float)
    if np.any(xi < 0):
        raise ValueError("Lemma 4 needs xi_i >= 0")
    if not p > 0:
        raise ValueError("Lemma 4 needs p > 0")
    n = xi.shape[-1]
    total = np.sum(xi, axis=-1) ** p
    return total if p <= 1 else n ** (1.0 - p) * total  # n^{1−p}: zuo_factor in floating point


def _symbolic_p2(sos_of=None):
    """Symbolic: n Σξ² − (Σξ)² = Σ_{i<j}(ξ_i − ξ_j)² for n = 2, 3 (``sos_of(xi)``: the claimed sum of squares)."""
    import sympy as sp

    results = []
    for n in (2, 3):
        xi = sp.symbols(f"xi1:{n + 1}", nonnegative=True)
        factor = zuo_factor(n, 2)  # the factor the proof's (61) uses for n = 3
        lhs = n * (sum(x ** 2 for x in xi) - sp.Rational(factor.numerator, factor.denominator) * sum(xi) ** 2)
        sos = (sum((a - b) ** 2 for a, b in itertools.combinations(xi, 2)) if sos_of is None
               else sos_of(xi))
        results.append(sp.expand(lhs - sos) == 0)
    ok = all(results)
    return ok, ("p = 2: Σξ_i² − zuo_factor(n, 2)(Σξ_i)² = n^{−1}Σ_{i<j}(ξ_i−ξ_j)² ≥ 0 with zuo_factor(n, 2) = "
                "n^{−1}, identity checked by sympy expand for n = 2 [%s] and n = 3 [%s]" % tuple(
                    "ok" if r else "FAIL" for r in results))


def _symbolic_p34(p=None):
    """Symbolic: p = 3/4 by homogeneity and t^{3/4} ≥ t on [0, 1], n = 2, 3 (``p``: the exponent claimed)."""
    import sympy as sp

    p = sp.Rational(3, 4) if p is None else sp.nsimplify(p)
    steps = []
    for n in (2, 3):
        xi = sp.symbols(f"xi1:{n + 1}", positive=True)
        S = sum(xi)
        t = [x / S for x in xi]
        homog = sp.simplify(sp.powsimp(sp.expand_power_base(
            sum(x ** p for x in xi) / S ** p - sum(ti ** p for ti in t), force=True), force=True)) == 0
        unit = sp.simplify(sum(t) - 1) == 0
        steps.append(homog and unit)
    s = sp.Symbol("s", nonnegative=True)
    fact = sp.factor(s ** 3 - s ** 4)
    fact_ok = sp.expand(fact - s ** 3 * (1 - s)) == 0 and sp.simplify((s ** 4) ** p - s ** 3) == 0
    ok = all(steps) and fact_ok
    return ok, ("p = 3/4: with S = Σξ_i > 0 and t_i = ξ_i/S, Σξ_i^{3/4}/S^{3/4} = Σt_i^{3/4} and "
                "Σt_i = 1 (sympy, n = 2 [%s], n = 3 [%s]); t = s⁴ with s ∈ [0,1]: t^{3/4} − t = "
                "s³ − s⁴ = %s ≥ 0 [%s]; hence Σt_i^{3/4} ≥ Σt_i = 1 (S = 0 is trivial). "
                "Method: sympy identities + the stated sign argument" % (
                    "ok" if steps[0] else "FAIL", "ok" if steps[1] else "FAIL",
                    sp.sstr(fact), "ok" if fact_ok else "FAIL"))


def _draw(rng):
    """A random nonnegative vector (some exact zeros) and an exponent."""
    n = int(rng.integers(1, 12))
    xi = 10 ** rng.uniform(-3, 3, n) * (rng.random(n) > 0.15)
    p = float(rng.uniform(0.05, 1.0)) if rng.random() < 0.5 else float(rng.uniform(1.0, 6.0))
    return xi, p


def _sampled_general(samples, seed, bound=None):
    """Sampled: Lemma 4 for random n, p, ξ (``bound`` replaces :func:`zuo_lower_bound` in tests)."""
    rng = np.random.default_rng(seed + 40)
    for _ in range(samples):
        xi, p = _draw(rng)
        lhs, rhs = power_sum(xi, p), (zuo_lower_bound if bound is None else bound)(xi, p)
        if lhs < rhs * (1 - 1e-12) - 1e-300:
            return False, f"violation at ξ = {xi.tolist()}, p = {p!r}: {lhs!r} < {rhs!r}"
    return True, no_counterexample(samples, "Σξ_i^p ≥ (Σξ_i)^p (p ≤ 1), ≥ n^{1−p}(Σξ_i)^p (p > 1), "
                                            "n ≤ 11, ξ_i ≥ 0")


def _teeth_drop_factor(samples, seed, keep_factor=False):
    """Teeth: for p > 1 without the n^{1−p} factor the search must find a violation (``keep_factor``:
    search the true statement instead, where it must not)."""
    rng = np.random.default_rng(seed + 41)
    for i in range(max(samples, 1)):
        n = int(rng.integers(2, 12))
        xi = 10 ** rng.uniform(-1, 1, n)
        p = float(rng.uniform(1.05, 4.0))
        factor = n ** (1.0 - p) if keep_factor else 1.0
        if power_sum(xi, p) < factor * np.sum(xi) ** p * (1 - 1e-9):
            return True, teeth_detail(True, i + 1, "Σξ_i^p ≥ (Σξ_i)^p for p > 1",
                                      f"n = {n}, p = {p:.3f}")
    return False, teeth_detail(False, samples, "Σξ_i^p ≥ (Σξ_i)^p for p > 1", "")


class Lemma4(Lemma):
    """Lemma 4 of Sai, Xu & Zhang 2023 (Zuo's power-sum inequalities)."""

    name = "Lemma 4"
    source = "Zuo, ref. [11]; Sai, Xu & Zhang 2023, Lemma 4"
    summary = ("for ξ_i ≥ 0, Σξ_i^p ≥ (Σξ_i)^p if 0 < p ≤ 1 (concavity/subadditivity) and "
               "Σξ_i^p ≥ n^{1−p}(Σξ_i)^p if p > 1 (Jensen); used with p = 3/4 and p = 2 over the "
               "three terms of V to reach (62).")

    def _statement(self):
        from lemmas.base import Statement
        import sympy as sp

        n = sp.Symbol("n", integer=True, positive=True)
        p = sp.Symbol("p", real=True)
        i = sp.Symbol("i", integer=True)
        xi = sp.IndexedBase("xi")
        lhs = sp.Sum(xi[i] ** p, (i, 1, n))
        total = sp.Sum(xi[i], (i, 1, n))
        hyps = (sp.Ge(xi[i], 0), sp.Gt(p, 0))
        concl = sp.Ge(lhs, sp.Piecewise((total ** p, p <= 1), (n ** (1 - p) * total ** p, True)))
        derived = {"factor_p_gt_1": n ** (1 - p)}
        params = {"n": n, "p": p}
        return Statement(hyps, concl, derived, params)

    def _obligations(self, samples, seed):
        yield run_obligation("lemma4.symbolic.p2_n2_n3_sum_of_squares", "symbolic", _symbolic_p2)
        yield run_obligation("lemma4.symbolic.p3/4_n2_n3_homogeneity", "symbolic", _symbolic_p34)
        yield run_obligation("lemma4.sampled.general_n_p", "sampled",
                             lambda: _sampled_general(samples, seed))
        yield run_obligation("lemma4.sampled.teeth_drop_n_factor", "sampled",
                             lambda: _teeth_drop_factor(samples, seed))


#: The Lemma 4 object.
LEMMA4 = Lemma4()
