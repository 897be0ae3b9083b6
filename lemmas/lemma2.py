"""Lemma 2: the practical predefined-time criterion and its residual set.

Source: Sai, Xu & Zhang 2023, Sect. 2.1, Lemma 2, eqs. (5)-(7) and its proof
(eqs. (8)-(13)). If ``V̇ ≤ −(γ̄/T_c)(ᾱV^p + β̄V^q) + η`` with ``ᾱ, β̄ > 0``,
``0 < φ < 1``, ``0 < p < 1``, ``q > 1``, ``0 ≤ η < ∞``, and

    γ̄ = Γ(m_p)Γ(m_q)/(φᾱ(q − p)) · (ᾱ/β̄)^{m_p}                        (6)
    m_p = (1 − p)/(q − p),   m_q = (q − 1)/(q − p)

then V reaches, within T_c, the residual set

    V ≤ min{ (ηT_c/((1−φ)ᾱγ̄))^{1/p}, (ηT_c/((1−φ)β̄γ̄))^{1/q} }          (7)

The proof: splitting off the ``(1 − φ)`` share, in case 1
(``V^p ≥ ηT_c/(ᾱγ̄(1−φ))``) or case 2 (``V^q ≥ ηT_c/(β̄γ̄(1−φ))``),
``V̇ ≤ −(γ̄/T_c)(φᾱV^p + φβ̄V^q)``, which is Lemma 1 with ``α = φᾱ``,
``β = φβ̄``, ``k = 1``, and γ̄ is exactly Lemma 1's γ for those constants.

Obligations: symbolic (γ̄ = γ_Lemma1(φᾱ, φβ̄, p, q, 1); each case's
inequality reduces to its threshold), certified (arb enclosure of γ̄ inside a
rigorous arb quadrature of the φ-share settling integral), sampled (the case
inequalities above their thresholds; the time to reach the residual set along
the worst-case ODE is ≤ T_c), teeth (below the thresholds the case
inequality fails).
"""

import math
from dataclasses import dataclass

import numpy as np

from lemmas.base import Lemma, arb_precision, no_counterexample, run_obligation, teeth_detail
from lemmas.errors import DomainError, HypothesisViolation
from lemmas.lemma1 import (ARB_PREC, gamma_lemma1_arb, gamma_lemma1_expr, m_p_lemma1, m_q_lemma1,
                           settling_integral_arb)

__all__ = [
    "m_p_lemma2",
    "m_q_lemma2",
    "gamma_bar",
    "gamma_bar_arb",
    "gamma_bar_expr",
    "Thresholds",
    "thresholds",
    "residual_bound_V",
    "residual_set_expr",
    "time_to_residual_set",
    "check_lemma2_hypotheses",
    "Lemma2",
    "LEMMA2",
]


def check_lemma2_hypotheses(alpha_bar, beta_bar, p, q, phi, eta=0.0, Tc=1.0):
    """Raise if the constants violate the hypotheses of Lemma 2.

    Sai, Xu & Zhang 2023, Lemma 2: ``ᾱ, β̄ > 0``, ``0 < φ < 1``, ``0 < p < 1``,
    ``q > 1``, ``0 ≤ η < ∞``, ``T_c > 0``.

    Parameters
    ----------
    alpha_bar, beta_bar, p, q, phi, eta, Tc : float
        The constants of Lemma 2.

    Raises
    ------
    lemmas.errors.DomainError
        If a constant is non-finite or out of its domain (``ᾱ, β̄, T_c ≤ 0``,
        ``η < 0``).
    lemmas.errors.HypothesisViolation
        If ``p ∉ (0, 1)``, ``q ≤ 1`` or ``φ ∉ (0, 1)``.
    """
    for label, value in (("alpha_bar", alpha_bar), ("beta_bar", beta_bar), ("p", p),
                         ("q", q), ("phi", phi), ("eta", eta), ("Tc", Tc)):
        if not math.isfinite(value):
            raise DomainError(f"Lemma 2 needs a finite {label}, got {value!r}", code="lemma2-domain")
    for label, value in (("alpha_bar", alpha_bar), ("beta_bar", beta_bar), ("Tc", Tc)):
        if not value > 0:
            raise DomainError(f"Lemma 2 needs {label} > 0, got {value!r}", code="lemma2-domain")
    if not eta >= 0:
        raise DomainError(f"Lemma 2 needs eta >= 0, got {eta!r}", code="lemma2-domain")
    if not 0 < p < 1:
        raise HypothesisViolation(f"Lemma 2 needs 0 < p < 1, got p = {p!r}", code="lemma2-p")
    if not q > 1:
        raise HypothesisViolation(f"Lemma 2 needs q > 1, got q = {q!r}", code="lemma2-q")
    if not 0 < phi < 1:
        raise HypothesisViolation(f"Lemma 2 needs 0 < phi < 1, got phi = {phi!r}", code="lemma2-phi")


def m_p_lemma2(p, q):
    """Exponent ``m_p = (1 − p)/(q − p)``: Lemma 1's with ``k = 1`` (:func:`lemmas.lemma1.m_p_lemma1`).

    Sai, Xu & Zhang 2023, Lemma 2, definition after eq. (6).

    Parameters
    ----------
    p, q : float, flint.arb or sympy.Expr
        Powers of Lemma 2.

    Returns
    -------
    same type as the arguments
        ``m_p``.
    """
    return m_p_lemma1(p, q)


def m_q_lemma2(p, q):
    """Exponent ``m_q = (q − 1)/(q − p)``: Lemma 1's with ``k = 1`` (:func:`lemmas.lemma1.m_q_lemma1`).

    Sai, Xu & Zhang 2023, Lemma 2, definition after eq. (6).

    Parameters
    ----------
    p, q : float, flint.arb or sympy.Expr
        Powers of Lemma 2.

    Returns
    -------
    same type as the arguments
        ``m_q``.
    """
    return m_q_lemma1(p, q)


def gamma_bar(alpha_bar, beta_bar, p, q, phi):
    """Settling constant γ̄ of Lemma 2.

    Sai, Xu & Zhang 2023, Lemma 2, eq. (6):
    ``γ̄ = Γ(m_p)Γ(m_q)/(φᾱ(q − p)) · (ᾱ/β̄)^{m_p}``.

    Parameters
    ----------
    alpha_bar, beta_bar : float
        ``ᾱ, β̄ > 0``.
    p, q : float
        ``0 < p < 1 < q``.
    phi : float
        ``0 < φ < 1``.

    Returns
    -------
    float
        γ̄ (= Lemma 1's γ for ``α = φᾱ``, ``β = φβ̄``, ``k = 1``).
    """
    check_lemma2_hypotheses(alpha_bar, beta_bar, p, q, phi)
    mp, mq = m_p_lemma2(p, q), m_q_lemma2(p, q)
    return (math.gamma(mp) * math.gamma(mq) / (phi * alpha_bar * (q - p))
            * (alpha_bar / beta_bar) ** mp)


def gamma_bar_arb(alpha_bar, beta_bar, p, q, phi, prec=ARB_PREC):
    """Ball (arb) enclosure of γ̄ of Lemma 2.

    Sai, Xu & Zhang 2023, Lemma 2, eq. (6). Decimal strings (``"0.95"``) are
    enclosed exactly by a ball.

    Parameters
    ----------
    alpha_bar, beta_bar, p, q, phi : float, str or flint.arb
        Constants of Lemma 2.
    prec : int, optional
        Working precision in bits (default 128).

    Returns
    -------
    flint.arb
        A ball containing γ̄.
    """
    from flint import arb

    check_lemma2_hypotheses(*(float(arb(v).mid()) for v in (alpha_bar, beta_bar, p, q, phi)))
    with arb_precision(prec):
        a, b, pp, qq, ph = (arb(v) for v in (alpha_bar, beta_bar, p, q, phi))
        mp, mq = m_p_lemma2(pp, qq), m_q_lemma2(pp, qq)
        return mp.gamma() * mq.gamma() / (ph * a * (qq - pp)) * (a / b) ** mp


def gamma_bar_expr(alpha_bar, beta_bar, p, q, phi):
    """Sympy expression of γ̄ of Lemma 2 for sympy or numeric arguments.

    Sai, Xu & Zhang 2023, Lemma 2, eq. (6).

    Parameters
    ----------
    alpha_bar, beta_bar, p, q, phi : sympy expression or number
        Constants of Lemma 2.

    Returns
    -------
    sympy.Expr
        ``Γ(m_p)Γ(m_q)/(φᾱ(q − p)) · (ᾱ/β̄)^{m_p}``.
    """
    import sympy as sp

    alpha_bar, beta_bar, p, q, phi = (sp.sympify(v) for v in (alpha_bar, beta_bar, p, q, phi))
    mp, mq = m_p_lemma2(p, q), m_q_lemma2(p, q)
    return (sp.gamma(mp) * sp.gamma(mq) / (phi * alpha_bar * (q - p))
            * (alpha_bar / beta_bar) ** mp)


@dataclass(frozen=True)
class Thresholds:
    """The two case thresholds of the proof of Lemma 2, in units of V.

    Parameters
    ----------
    case1 : float
        ``(ηT_c/(ᾱγ̄(1−φ)))^{1/p}``: for V at or above it, case 1 holds.
    case2 : float
        ``(ηT_c/(β̄γ̄(1−φ)))^{1/q}``: for V at or above it, case 2 holds.
    """

    case1: float
    case2: float


def thresholds(alpha_bar, beta_bar, p, q, phi, eta, Tc):
    """Case thresholds of the proof of Lemma 2.

    Sai, Xu & Zhang 2023, proof of Lemma 2, cases 1 and 2 (before eqs. (10)
    and (13)): case 1 is ``V^p ≥ ηT_c/(ᾱγ̄(1−φ))``, case 2 is
    ``V^q ≥ ηT_c/(β̄γ̄(1−φ))``.

    Parameters
    ----------
    alpha_bar, beta_bar, p, q, phi : float
        Constants of Lemma 2.
    eta : float
        ``η ≥ 0``.
    Tc : float
        Predefined time ``T_c > 0``.

    Returns
    -------
    Thresholds
        Both thresholds as values of V.
    """
    check_lemma2_hypotheses(alpha_bar, beta_bar, p, q, phi, eta, Tc)
    g = gamma_bar(alpha_bar, beta_bar, p, q, phi)
    return Thresholds(
        case1=(eta * Tc / (alpha_bar * g * (1 - phi))) ** (1 / p),
        case2=(eta * Tc / (beta_bar * g * (1 - phi))) ** (1 / q),
    )


def residual_bound_V(alpha_bar, beta_bar, p, q, phi, eta, Tc):
    """Bound on V defining the residual set of Lemma 2.

    Sai, Xu & Zhang 2023, Lemma 2, eq. (7):
    ``min{(ηT_c/((1−φ)ᾱγ̄))^{1/p}, (ηT_c/((1−φ)β̄γ̄))^{1/q}}``.

    Parameters
    ----------
    alpha_bar, beta_bar, p, q, phi : float
        Constants of Lemma 2.
    eta : float
        ``η ≥ 0``.
    Tc : float
        Predefined time ``T_c > 0``.

    Returns
    -------
    float
        The smaller of the two case thresholds.
    """
    th = thresholds(alpha_bar, beta_bar, p, q, phi, eta, Tc)
    return min(th.case1, th.case2)


def residual_set_expr(alpha_bar, beta_bar, p, q, phi, eta, Tc, gamma_bar=None):
    """Sympy expression of the residual bound on V of Lemma 2.

    Sai, Xu & Zhang 2023, Lemma 2, eq. (7), with γ̄ from eq. (6).

    Parameters
    ----------
    alpha_bar, beta_bar, p, q, phi, eta, Tc : sympy expression or number
        Constants of Lemma 2.
    gamma_bar : sympy expression, optional
        γ̄ to use (e.g. its own symbol); default (6) of the other constants.

    Returns
    -------
    sympy.Expr
        ``Min((ηT_c/((1−φ)ᾱγ̄))^{1/p}, (ηT_c/((1−φ)β̄γ̄))^{1/q})``.
    """
    import sympy as sp

    alpha_bar, beta_bar, p, q, phi, eta, Tc = (
        sp.sympify(v) for v in (alpha_bar, beta_bar, p, q, phi, eta, Tc))
    g = gamma_bar_expr(alpha_bar, beta_bar, p, q, phi) if gamma_bar is None else sp.sympify(gamma_bar)
    return sp.Min((eta * Tc / ((1 - phi) * alpha_bar * g)) ** (1 / p),
                  (eta * Tc / ((1 - phi) * beta_bar * g)) ** (1 / q))


def time_to_residual_set(alpha_bar, beta_bar, p, q, phi, eta, Tc, V0):
    """Time for ``V̇ = −(γ̄/T_c)(ᾱV^p+β̄V^q) + η`` to go from V0 to the residual bound.

    The worst case of the differential inequality of Sai, Xu & Zhang 2023,
    Lemma 2, eq. (5); the lemma asserts the result is ``≤ T_c``. Computed as
    ``∫_{V_r}^{V0} dV/((γ̄/T_c)(ᾱV^p+β̄V^q) − η)`` (scipy quad, ``V = e^x``).

    Parameters
    ----------
    alpha_bar, beta_bar, p, q, phi, eta, Tc : float
        Constants of Lemma 2.
    V0 : float
        Initial value of V.

    Returns
    -------
    float
        The time (0 if V0 is already inside the residual set).
    """
    from scipy.integrate import quad

    g = gamma_bar(alpha_bar, beta_bar, p, q, phi)
    vr = residual_bound_V(alpha_bar, beta_bar, p, q, phi, eta, Tc)
    if V0 <= vr:
        return 0.0
    s = g / Tc

    def integrand(x):
        v = math.exp(x)
        return v / (s * (alpha_bar * v ** p + beta_bar * v ** q) - eta)

    lo = math.log(vr) if vr > 0 else -800.0
    value, _ = quad(integrand, lo, math.log(V0), limit=400, epsrel=1e-10)
    return value


def _case_reduction(case, threshold_scale=1):
    """Symbolic: the case-k inequality is the threshold condition plus a nonnegative rest
    (``threshold_scale`` multiplies the claimed threshold: ≠ 1 in tests, where it must fail)."""
    import sympy as sp

    ab, bb, p, q, g, Tc, V, omega, eta = sp.symbols(
        "alpha_bar beta_bar p q gamma_bar T_c V omega eta", positive=True)
    phi = 1 - omega  # ω = 1 − φ > 0
    lhs = -(g / Tc) * (ab * V ** p + bb * V ** q) + eta
    rhs = -(g / Tc) * (phi * ab * V ** p + phi * bb * V ** q)
    if case == 1:
        main, rest, coef, power, thr = ab * V ** p, bb * V ** q, ab, V ** p, eta * Tc / (ab * g * omega)
    else:
        main, rest, coef, power, thr = bb * V ** q, ab * V ** p, bb, V ** q, eta * Tc / (bb * g * omega)
    thr = threshold_scale * thr
    # rhs − lhs = [ω(γ̄/T_c)·main − η] + ω(γ̄/T_c)·rest
    split = sp.expand((rhs - lhs) - ((omega * g / Tc * main - eta) + omega * g / Tc * rest)) == 0
    # ω(γ̄/T_c)·main − η = (ωγ̄·coef/T_c)·(power − threshold), with a positive factor
    factor = omega * g * coef / Tc
    scaled = sp.simplify((omega * g / Tc * main - eta) - factor * (power - thr)) == 0
    positive = bool(factor.is_positive) and bool((omega * g / Tc * rest).is_positive)
    ok = split and scaled and positive
    name = "V^p ≥ ηT_c/(ᾱγ̄(1−φ))" if case == 1 else "V^q ≥ ηT_c/(β̄γ̄(1−φ))"
    return ok, (f"case {case}: RHS − LHS of −(γ̄/T_c)(ᾱV^p+β̄V^q)+η ≤ −(γ̄/T_c)φ(ᾱV^p+β̄V^q) "
                f"equals (1−φ)γ̄{'ᾱ' if case == 1 else 'β̄'}/T_c·({name.split(' ≥ ')[0]} − threshold) "
                f"+ (1−φ)(γ̄/T_c){'β̄V^q' if case == 1 else 'ᾱV^p'} [{'ok' if split and scaled else 'FAIL'}], "
                f"both factors positive [{'ok' if positive else 'FAIL'}]; so {name} "
                "⇔ η − (1−φ)(γ̄/T_c)·(its term) ≤ 0, which implies the inequality (sympy, ω = 1 − φ > 0)")


def _symbolic_phi_share(gamma_of=None):
    """Symbolic: γ̄(ᾱ, β̄, φ) = γ_Lemma1(φᾱ, φβ̄, p, q, k=1) (``gamma_of`` replaces :func:`gamma_bar_expr`)."""
    import sympy as sp

    ab, bb, p, d, phi = sp.symbols("alpha_bar beta_bar p d phi", positive=True)
    q = 1 + d  # q > 1
    diff = (gamma_bar_expr if gamma_of is None else gamma_of)(ab, bb, p, q, phi) \
        - gamma_lemma1_expr(phi * ab, phi * bb, p, q, 1)
    ok = sp.simplify(sp.powsimp(sp.expand_power_base(diff, force=True), force=True)) == 0
    mp_ok = sp.simplify((1 - 1 * p) / (q - p) - (1 - p) / (q - p)) == 0 and sp.gamma(1) == 1
    return ok and mp_ok, ("γ̄ = Γ(m_p)Γ(m_q)/(φᾱ(q−p))(ᾱ/β̄)^{m_p} equals Lemma 1's γ with "
                          "α = φᾱ, β = φβ̄, k = 1 (Γ(1) = 1, (φᾱ/φβ̄)^{m_p} = (ᾱ/β̄)^{m_p}): "
                          f"simplify(difference) == 0 [{'ok' if ok else 'FAIL'}]")


def _certified_phi_share(seed, n=3, gamma_of=None):
    """Certified: arb γ̄ overlaps a rigorous arb quadrature of ∫ dV/(φᾱV^p+φβ̄V^q) (``gamma_of`` replaces
    :func:`gamma_bar_arb` in tests)."""
    rng = np.random.default_rng(seed + 10)
    cases = [("0.1", str(0.021417 / 3), "0.75", "2", "0.95")]  # Sect. 4.1 of the paper, eq. (62)
    for _ in range(n - 1):
        cases.append(tuple(repr(float(x)) for x in (
            10 ** rng.uniform(-1, 1), 10 ** rng.uniform(-1, 1), rng.uniform(0.2, 0.9),
            rng.uniform(1.1, 3.0), rng.uniform(0.5, 0.99))))
    from flint import arb

    for ab, bb, p, q, phi in cases:
        g = (gamma_bar_arb if gamma_of is None else gamma_of)(ab, bb, p, q, phi)
        integral = settling_integral_arb(arb(phi) * arb(ab), arb(phi) * arb(bb), p, q, 1)
        lemma1 = gamma_lemma1_arb(arb(phi) * arb(ab), arb(phi) * arb(bb), p, q, 1)
        if not (g.overlaps(integral) and g.overlaps(lemma1)):
            return False, f"γ̄ {g} vs quadrature {integral} at {(ab, bb, p, q, phi)}"
    return True, (f"for {len(cases)} constant sets (incl. ᾱ=0.1, β̄=0.021417/3, p=3/4, q=2, φ=0.95, "
                  f"γ̄ ∈ {gamma_bar_arb(*cases[0]).str(8, radius=False)}) the 128-bit arb γ̄ overlaps "
                  "the rigorous arb quadrature of ∫_0^∞ dV/(φᾱV^p+φβ̄V^q)")


def _sample_constants(rng):
    """Random constants inside Lemma 2's hypotheses."""
    return (float(10 ** rng.uniform(-2, 1)), float(10 ** rng.uniform(-2, 1)),
            float(rng.uniform(0.05, 0.95)), float(rng.uniform(1.05, 4.0)),
            float(rng.uniform(0.05, 0.99)), float(10 ** rng.uniform(-3, 2)),
            float(10 ** rng.uniform(-1, 1.3)))


def _case_gap(consts, V):
    """RHS − LHS of the case inequality at V (≥ 0 means it holds)."""
    ab, bb, p, q, phi, eta, Tc = consts
    g = gamma_bar(ab, bb, p, q, phi)
    lhs = -(g / Tc) * (ab * V ** p + bb * V ** q) + eta
    rhs = -(g / Tc) * phi * (ab * V ** p + bb * V ** q)
    return rhs - lhs, max(abs(lhs), abs(rhs), eta)


def _sampled_cases(samples, seed, bound_of=None):
    """Sampled: above the smaller threshold the case inequality holds (``bound_of`` replaces
    :func:`residual_bound_V` in tests)."""
    rng = np.random.default_rng(seed + 11)
    for _ in range(samples):
        consts = _sample_constants(rng)
        vr = (residual_bound_V if bound_of is None else bound_of)(*consts)
        V = vr * float(1 + 10 ** rng.uniform(-6, 3))
        gap, scale = _case_gap(consts, V)
        if gap < -1e-12 * scale:
            return False, f"case inequality fails at constants {consts}, V = {V!r} (gap {gap!r})"
    return True, no_counterexample(samples, "V ≥ min threshold ⇒ −(γ̄/T_c)(ᾱV^p+β̄V^q)+η ≤ "
                                            "−(γ̄/T_c)φ(ᾱV^p+β̄V^q)")


def _sampled_settling(samples, seed, reach_of=None):
    """Sampled: the worst-case ODE reaches the residual set within T_c (``reach_of`` replaces
    :func:`time_to_residual_set` in tests)."""
    rng = np.random.default_rng(seed + 12)
    n = max(1, min(samples, 100))
    worst = 0.0
    for _ in range(n):
        consts = _sample_constants(rng)
        V0 = float(10 ** rng.uniform(-2, 12))
        t = (time_to_residual_set if reach_of is None else reach_of)(*consts, V0)
        worst = max(worst, t / consts[-1])
        if t > consts[-1] * (1 + 1e-9):
            return False, f"reaching time {t!r} > T_c at constants {consts}, V0 = {V0!r}"
    return True, no_counterexample(n, f"time of V̇ = −(γ̄/T_c)(ᾱV^p+β̄V^q)+η from V0 ≤ 1e12 to the "
                                      f"residual set (7) ≤ T_c (worst ratio {worst:.3f})")


def _teeth_below_threshold(samples, seed, below=True):
    """Teeth: without its threshold the case inequality fails (η > 0, V small; ``below=False`` searches above
    the residual bound instead, where nothing may be found).

    V is drawn below both thresholds scaled by 2^{−1/p}, 2^{−1/q}, where the (1−φ) share
    ``(1−φ)(γ̄/T_c)(ᾱV^p + β̄V^q)`` is below η. (Just below the bound of (7) the inequality
    can still hold: the residual set (7) is conservative, not sharp.)
    """
    rng = np.random.default_rng(seed + 13)
    for i in range(max(samples, 1)):
        consts = _sample_constants(rng)
        th = thresholds(*consts)
        p, q = consts[2], consts[3]
        vr = min(th.case1 * 2 ** (-1 / p), th.case2 * 2 ** (-1 / q))
        if below:
            V = vr * float(rng.uniform(0.01, 0.99))
        else:  # the true statement: above the residual bound the inequality holds, so nothing may be found
            V = residual_bound_V(*consts) * float(1 + 10 ** rng.uniform(-6, 3))
        gap, scale = _case_gap(consts, V)
        if gap < -1e-9 * scale:
            return True, teeth_detail(True, i + 1, "the case inequality without its threshold",
                                      f"V = {V:.3g} (gap {gap:.3g})")
    return False, teeth_detail(False, samples, "the case inequality without its threshold", "")


class Lemma2(Lemma):
    """Lemma 2 of Sai, Xu & Zhang 2023 (practical predefined-time criterion)."""

    name = "Lemma 2"
    source = "Sai, Xu & Zhang 2023, Lemma 2, eqs. (5)-(7)"
    summary = ("if V̇ ≤ −(γ̄/T_c)(ᾱV^p+β̄V^q)+η with 0<φ<1, 0<p<1<q, η ≥ 0 and γ̄ from (6), "
               "V enters within T_c the residual set (7): outside it, the (1−φ) share of "
               "the decay dominates η and the rest is Lemma 1 with α=φᾱ, β=φβ̄, k=1.")

    def _statement(self):
        from lemmas.base import Statement
        import sympy as sp

        ab, bb, p, q, phi, eta, Tc, t, T = sp.symbols(
            "alphabar betabar p q phi eta T_c t T", real=True)
        gb = sp.Symbol("gammabar", real=True)
        V = sp.Function("V")
        hyps = (sp.Gt(ab, 0), sp.Gt(bb, 0), sp.Gt(phi, 0), sp.Lt(phi, 1), sp.Gt(p, 0),
                sp.Lt(p, 1), sp.Gt(q, 1), sp.Ge(eta, 0),
                sp.Le(sp.Derivative(V(t), t), -(gb / Tc) * (ab * V(t) ** p + bb * V(t) ** q) + eta))
        bound = residual_set_expr(ab, bb, p, q, phi, eta, Tc)
        concl = sp.Le(V(t), bound)  # for all t ≥ T, with T ≤ T_c
        derived = {"m_p": (1 - p) / (q - p), "m_q": (q - 1) / (q - p),
                   "gamma_bar": gamma_bar_expr(ab, bb, p, q, phi), "residual_bound_V": bound}
        params = {"alpha_bar": ab, "beta_bar": bb, "p": p, "q": q, "phi": phi, "eta": eta, "Tc": Tc}
        return Statement(hyps, concl, derived, params)

    def _obligations(self, samples, seed):
        yield run_obligation("lemma2.symbolic.gamma_bar_is_lemma1_phi_share", "symbolic",
                             _symbolic_phi_share)
        yield run_obligation("lemma2.symbolic.case1_threshold", "symbolic", lambda: _case_reduction(1))
        yield run_obligation("lemma2.symbolic.case2_threshold", "symbolic", lambda: _case_reduction(2))
        yield run_obligation("lemma2.certified.gamma_bar_vs_arb_quadrature", "certified",
                             lambda: _certified_phi_share(seed))
        yield run_obligation("lemma2.sampled.case_inequalities", "sampled",
                             lambda: _sampled_cases(samples, seed))
        yield run_obligation("lemma2.sampled.reaching_time_le_Tc", "sampled",
                             lambda: _sampled_settling(samples, seed))
        yield run_obligation("lemma2.sampled.teeth_below_threshold", "sampled",
                             lambda: _teeth_below_threshold(samples, seed))


#: The Lemma 2 object.
LEMMA2 = Lemma2()
