"""Lemma 3 (Polycarpou): the tanh bound ``0 ≤ |ϑ| − ϑ tanh(ϑ/ς) ≤ κς``.

Source: Polycarpou & Ioannou (the paper's ref. [41]), as used in
Sai, Xu & Zhang 2023, Sect. 2.1, Lemma 3, with ``κ = 0.2785``. The exact
constant is ``κ* = W(e^{−1}) ≈ 0.278464`` (Lambert W), the solution of
``κ = e^{−(κ+1)}``; 0.2785 is its rounding up.

Derivation (each step an obligation). With ``ϑ = ςx`` the left side is
``ς·h(x)``, ``h(x) = |x| − x tanh x``, and h is even, so take ``x > 0``:
``h(x) = x(1 − tanh x) = 2x/(e^{2x} + 1) > 0`` (the lower bound). With
``t = e^{−2x}``, ``h'(x) = 2t(1 + t − 2x)/(1 + t)²``, whose sign is that of
the strictly decreasing ``e^{−2x} + 1 − 2x``: a unique stationary point x*,
the global maximum, where ``t = 2x* − 1``. There
``h(x*) = x*·2t/(1 + t) = t = 2x* − 1 =: κ*`` and ``κ* = e^{−2x*} =
e^{−(κ*+1)}``, i.e. ``κ* e^{κ*} = e^{−1}``, ``κ* = W(e^{−1})``.
"""

import math
from fractions import Fraction

import numpy as np

from lemmas.base import Lemma, arb_precision, no_counterexample, run_obligation, teeth_detail

__all__ = [
    "KAPPA",
    "KAPPA_RATIONAL",
    "KAPPA_EXACT",
    "tanh_gap",
    "kappa_exact_arb",
    "x_star_arb",
    "Lemma3",
    "LEMMA3",
]

#: The paper's constant κ = 0.2785 as an exact rational (Sai, Xu & Zhang 2023, Lemma 3).
KAPPA_RATIONAL = Fraction(2785, 10000)

#: The paper's constant κ = 0.2785 (Sai, Xu & Zhang 2023, Lemma 3), the float of :data:`KAPPA_RATIONAL`.
KAPPA = float(KAPPA_RATIONAL)

#: Working precision (bits) of the certified obligations.
ARB_PREC = 128


def KAPPA_EXACT():
    """The sharp constant of Lemma 3, ``κ* = W(e^{−1})``.

    Sai, Xu & Zhang 2023, Lemma 3 (Polycarpou, ref. [41]); κ* solves
    ``κ = e^{−(κ+1)}``.

    Returns
    -------
    float
        ``W(1/e) ≈ 0.2784645427610738``.
    """
    from scipy.special import lambertw

    return float(lambertw(math.exp(-1.0)).real)


def tanh_gap(theta, varsigma):
    """``|ϑ| − ϑ tanh(ϑ/ς)``, the quantity bounded by Lemma 3.

    Sai, Xu & Zhang 2023, Lemma 3: ``0 ≤ |ϑ| − ϑ tanh(ϑ/ς) ≤ κς``.

    Parameters
    ----------
    theta : float or ndarray
        ϑ (any real).
    varsigma : float or ndarray
        ς > 0.

    Returns
    -------
    float or ndarray
        The gap, computed stably as ``2|ϑ|/(e^{2|ϑ|/ς} + 1)``.
    """
    a = np.abs(theta)
    z = 2.0 * a / varsigma
    return 2.0 * a * np.exp(-z) / (1.0 + np.exp(-z))


def kappa_exact_arb(prec=ARB_PREC):
    """Ball enclosure of ``W(e^{−1})``, the sharp constant of Lemma 3.

    Sai, Xu & Zhang 2023, Lemma 3.

    Parameters
    ----------
    prec : int, optional
        Working precision in bits.

    Returns
    -------
    flint.arb
        A ball containing ``W(1/e)`` (principal branch).
    """
    from flint import arb

    with arb_precision(prec):
        return (1 / arb(1).exp()).lambertw()


def _h_prime_arb(x):
    """``h'(x) = 1 − tanh x − x sech² x`` as an arb ball (x > 0)."""
    return 1 - x.tanh() - x * x.sech() ** 2


def x_star_arb(prec=ARB_PREC, width=1e-30):
    """Certified bracket of the maximiser x* of ``h(x) = x(1 − tanh x)`` on x > 0.

    Sai, Xu & Zhang 2023, Lemma 3: the sharp constant is ``h(x*)``. The bracket
    is found by bisection on the sign of ``h'`` evaluated in ball arithmetic,
    so ``h'(lo) > 0 > h'(hi)`` is proven.

    Parameters
    ----------
    prec : int, optional
        Working precision in bits.
    width : float, optional
        Target bracket width.

    Returns
    -------
    tuple of flint.arb
        ``(lo, hi)`` with ``h'(lo) > 0`` and ``h'(hi) < 0`` certified.
    """
    from flint import arb

    with arb_precision(prec):
        lo, hi = arb(0.5), arb(1)
        if not (_h_prime_arb(lo) > 0 and _h_prime_arb(hi) < 0):
            raise ArithmeticError("initial bracket of x* not certified")
        while float((hi - lo).mid()) > width:
            mid = (lo + hi) / 2
            d = _h_prime_arb(mid)
            if d > 0:
                lo = mid
            elif d < 0:
                hi = mid
            else:  # sign not decided at this precision: stop here
                break
        return lo, hi


def _symbolic_lower_bound(closed=None):
    """Symbolic: scaling, evenness, and h(x) = 2x/(e^{2x}+1) > 0 for x > 0.

    ``closed(x)`` is the claimed closed form of h (default ``2x/(e^{2x}+1)``; tests pass a wrong one).
    """
    import sympy as sp

    x_real = sp.Symbol("x", real=True)
    vs = sp.Symbol("varsigma", positive=True)
    x = sp.Symbol("x", positive=True)
    h = lambda z: sp.Abs(z) - z * sp.tanh(z)  # noqa: E731
    scaling = sp.simplify(sp.Abs(vs * x_real) - vs * x_real * sp.tanh(vs * x_real / vs)
                          - vs * h(x_real)) == 0
    even = sp.simplify(h(-x_real) - h(x_real)) == 0
    form = 2 * x / (sp.exp(2 * x) + 1) if closed is None else closed(x)
    closed = sp.simplify((h(x) - form).rewrite(sp.exp)) == 0
    positive = bool(form.is_positive)
    at_zero = h(sp.Integer(0)) == 0
    ok = all((scaling, even, closed, positive, at_zero))
    return ok, ("|ϑ| − ϑtanh(ϑ/ς) = ς·h(ϑ/ς) [%s], h even [%s], h(x) = 2x/(e^{2x}+1) for x>0 [%s] "
                "which sympy finds positive [%s], h(0) = 0 [%s]: the lower bound 0 holds "
                "(equivalently x·tanh x ≤ |x| since |tanh| < 1)" % tuple(
                    "ok" if v else "FAIL" for v in (scaling, even, closed, positive, at_zero)))


def _symbolic_stationary_point(derivative=None):
    """Symbolic: h' sign, unique maximiser with t = 2x*−1, h(x*) = 2x*−1 = W(1/e).

    ``derivative(x)`` is the claimed form of h' (default ``2t(1+t−2x)/(1+t)²``, t = e^{−2x}).
    """
    import sympy as sp

    x, t, kappa = sp.symbols("x t kappa", positive=True)
    h = x * (1 - sp.tanh(x))
    hp = sp.diff(h, x)
    # h'(x) with t = e^{−2x}: 2t(1 + t − 2x)/(1 + t)^2
    hp_t = hp.rewrite(sp.exp)
    form = (2 * sp.exp(-2 * x) * (1 + sp.exp(-2 * x) - 2 * x) / (1 + sp.exp(-2 * x)) ** 2
            if derivative is None else derivative(x))
    derivative_ok = sp.simplify(hp_t - form) == 0
    # the sign factor g(x) = e^{−2x} + 1 − 2x is strictly decreasing, g(0) = 2 > 0, g → −∞
    g = sp.exp(-2 * x) + 1 - 2 * x
    decreasing = bool((-sp.diff(g, x)).is_positive)
    ends = g.subs(x, 0) == 2 and sp.limit(g, x, sp.oo) == -sp.oo
    # at the root, e^{−2x*} = 2x* − 1: h(x*) = x*·2t/(1+t) with t = 2x*−1 equals 2x*−1
    h_t = x * 2 * t / (1 + t)  # h = x(1 − tanh x) = x·2e^{−2x}/(1 + e^{−2x})
    h_form = sp.simplify((h - x * 2 * sp.exp(-2 * x) / (1 + sp.exp(-2 * x))).rewrite(sp.exp)) == 0
    value_ok = sp.simplify(h_t.subs(t, 2 * x - 1) - (2 * x - 1)) == 0
    # κ = 2x* − 1 and κ = e^{−2x*} give κ = e^{−(κ+1)}, whose positive solution is W(1/e)
    fixed = sp.simplify(sp.exp(-2 * x).subs(x, (kappa + 1) / 2) - sp.exp(-(kappa + 1))) == 0
    sol = sp.solve(sp.Eq(kappa, sp.exp(-(kappa + 1))), kappa)
    lambert = sol == [sp.LambertW(sp.exp(-1))]
    # κe^κ = e^{−1} ⇔ κ = e^{−(κ+1)} (take logs; W is by definition the inverse of we^w)
    kw = sp.expand_log(sp.log(kappa * sp.exp(kappa)), force=True) - sp.log(sp.exp(-1))
    check_w = sp.simplify(kw - (sp.log(kappa) + kappa + 1)) == 0
    ok = all((derivative_ok, decreasing, ends, h_form, value_ok, fixed, lambert, check_w))
    return ok, ("h(x) = x(1−tanh x): h'(x) = 2t(1+t−2x)/(1+t)², t = e^{−2x} [%s]; the sign factor "
                "e^{−2x}+1−2x is strictly decreasing from 2 to −∞ [%s]: a unique stationary point x*, "
                "the global max on x>0, with e^{−2x*} = 2x*−1; h = 2xt/(1+t) [%s] gives h(x*) = 2x*−1 "
                "[%s]; κ* = 2x*−1 = e^{−2x*} ⇔ κ* = e^{−(κ*+1)} [%s], solved by sympy as W(e^{−1}) "
                "[%s], equivalently κ*e^{κ*} = e^{−1} (log form) [%s]; the certified obligation checks the "
                "fixed point on the arb ball of W" % tuple(
                    "ok" if v else "FAIL" for v in (derivative_ok, decreasing and ends, h_form,
                                                    value_ok, fixed, lambert, check_w)))


def _kappa_arb(bound=None):
    """κ as an arb ball: :data:`KAPPA_RATIONAL` exactly, or a claimed ``bound`` (a decimal string)."""
    from flint import arb

    if bound is None:
        return arb(KAPPA_RATIONAL.numerator) / KAPPA_RATIONAL.denominator
    return arb(bound)


def _certified_kappa(bound=None):
    """Certified: x* bracket by sign change, h(x*) ∈ ball overlapping W(1/e) ≤ ``bound`` (default the paper's κ)."""
    from flint import arb

    with arb_precision(ARB_PREC):
        lo, hi = x_star_arb()
        ball = lo.union(hi)
        h_star = ball * (1 - ball.tanh())  # contains h(x*) since x* ∈ [lo, hi]
        w = kappa_exact_arb()
        fixed = (w - (-(w + 1)).exp()).contains(0)
        kappa = _kappa_arb(bound)
        ok = bool(h_star.overlaps(w)) and bool(h_star < kappa) and bool(w < kappa) \
            and bool(w > arb("0.27846")) and fixed
        return ok, (f"128-bit arb: h' > 0 at lo and h' < 0 at hi = lo + {float((hi - lo).mid()):.1e}, "
                    f"lo = {lo.str(25, radius=False)} (certified sign change) so x* ∈ [lo, hi]; "
                    f"h(x*) ∈ {h_star.str(25)}, W(1/e) ∈ {w.str(25)} (overlap "
                    f"{bool(h_star.overlaps(w))}); both < {bound or KAPPA} by {float((kappa - w).mid()):.2e}; "
                    f"κ = e^{{−(κ+1)}} holds on the W ball [{fixed}]")


def _certified_global_sup(limit=20.0, bound=None):
    """Certified: sup_{x≥0} 2x/(e^{2x}+1) < ``bound`` (default the paper's κ) by interval branch and bound."""
    from flint import arb

    with arb_precision(64):
        bound = _kappa_arb(bound)
        stack = [(arb(0), arb(limit))]
        boxes = 0
        while stack:
            lo, hi = stack.pop()
            # 2x increasing, e^{2x}+1 increasing: 2·hi/(e^{2·lo}+1) bounds h on [lo, hi]
            upper = 2 * hi / ((2 * lo).exp() + 1)
            if upper < bound:
                boxes += 1
                continue
            if float((hi - lo).mid()) < 1e-9:
                return False, f"box [{lo}, {hi}] not decided (bound {upper})"
            mid = (lo + hi) / 2
            stack.extend(((lo, mid), (mid, hi)))
        # tail x ≥ limit: h(x) ≤ 2x e^{−2x}, decreasing for x > 1/2
        tail = 2 * arb(limit) * (-2 * arb(limit)).exp()
        ok = bool(tail < bound)
        return ok, (f"interval branch and bound (64-bit arb, {boxes} boxes) shows "
                    f"h(x) = 2x/(e^{{2x}}+1) < 0.2785 on [0, {limit:g}], and h(x) ≤ 2xe^{{−2x}} ≤ "
                    f"{float(tail.mid()):.1e} beyond: sup h < 0.2785 = κ")


def _sampled_bounds(samples, seed, kappa=KAPPA, gap_of=None):
    """Sampled: 0 ≤ |ϑ| − ϑtanh(ϑ/ς) ≤ κς for random ϑ, ς (``gap_of`` replaces :func:`tanh_gap` in tests)."""
    rng = np.random.default_rng(seed + 30)
    vs = 10 ** rng.uniform(-3, 3, samples)
    theta = vs * rng.normal(0, 2, samples) * np.where(rng.random(samples) < 0.5, 1, 0.3)
    gap = (tanh_gap if gap_of is None else gap_of)(theta, vs)
    bad = (gap < 0) | (gap > kappa * vs)
    if bad.any():
        i = int(np.argmax(bad))
        return False, f"violation at ϑ = {theta[i]!r}, ς = {vs[i]!r}: gap {gap[i]!r}"
    return True, no_counterexample(samples, "0 ≤ |ϑ| − ϑtanh(ϑ/ς) ≤ 0.2785ς "
                                            f"(max gap/ς {float(np.max(gap / vs)):.6f})")


def _teeth_kappa(samples, seed, kappa=0.27):
    """Teeth: with κ = 0.27 < W(1/e) the search must find a violation."""
    rng = np.random.default_rng(seed + 31)
    vs = 10 ** rng.uniform(-3, 3, samples)
    theta = vs * rng.normal(0, 2, samples)
    gap = tanh_gap(theta, vs)
    bad = gap > kappa * vs
    if bad.any():
        i = int(np.argmax(bad))
        return True, teeth_detail(True, samples, f"Lemma 3 with κ = {kappa}",
                                  f"ϑ/ς = {theta[i] / vs[i]:.4f} (gap/ς = {gap[i] / vs[i]:.6f})")
    return False, teeth_detail(False, samples, f"Lemma 3 with κ = {kappa}", "")


class Lemma3(Lemma):
    """Lemma 3 of Sai, Xu & Zhang 2023 (Polycarpou's tanh bound)."""

    name = "Lemma 3"
    source = "Polycarpou, ref. [41]; Sai, Xu & Zhang 2023, Lemma 3"
    summary = ("for ϑ ∈ ℝ and ς > 0, 0 ≤ |ϑ| − ϑtanh(ϑ/ς) ≤ κς with κ = 0.2785; the sharp "
               "constant is W(1/e) ≈ 0.278465, the maximum of x(1 − tanh x), so 0.2785 is valid. "
               "The controller's tanh forms (26), (36) rely on it.")

    def _statement(self):
        from lemmas.base import Statement
        import sympy as sp

        theta, vs, kappa = sp.symbols("vartheta varsigma kappa", real=True)
        gapx = sp.Abs(theta) - theta * sp.tanh(theta / vs)
        hyps = (sp.Gt(vs, 0), sp.Eq(kappa, sp.Rational(KAPPA_RATIONAL.numerator, KAPPA_RATIONAL.denominator)))
        concl = sp.And(sp.Le(0, gapx), sp.Le(gapx, kappa * vs))
        derived = {"kappa_exact": sp.LambertW(sp.exp(-1)), "gap": gapx}
        params = {"theta": theta, "varsigma": vs, "kappa": kappa}
        return Statement(hyps, concl, derived, params)

    def _obligations(self, samples, seed):
        yield run_obligation("lemma3.symbolic.lower_bound_0", "symbolic", _symbolic_lower_bound)
        yield run_obligation("lemma3.symbolic.max_is_lambertw", "symbolic", _symbolic_stationary_point)
        yield run_obligation("lemma3.certified.kappa_star_le_0.2785", "certified", _certified_kappa)
        yield run_obligation("lemma3.certified.global_sup_le_0.2785", "certified", _certified_global_sup)
        yield run_obligation("lemma3.sampled.bounds", "sampled", lambda: _sampled_bounds(samples, seed))
        yield run_obligation("lemma3.sampled.teeth_kappa_0.27", "sampled",
                             lambda: _teeth_kappa(max(samples, 50), seed))


#: The Lemma 3 object.
LEMMA3 = Lemma3()
