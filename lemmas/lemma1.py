"""Lemma 1: the predefined-time settling constant γ(ρ).

Source: Aldana-López et al. 2019 (the paper's ref. [29]), as restated in
Sai, Xu & Zhang 2023, Sect. 2.1, Lemma 1, eqs. (3)-(4). If a radially
unbounded V satisfies ``V̇ ≤ −(γ/T_c)(αV^p + βV^q)^k`` with
``α, β, p, q, k > 0``, ``kp < 1 < kq``, the origin is predefined-time stable
with settling time ``≤ T_c``, where

    γ(ρ) = Γ(m_p)Γ(m_q) / (α^k Γ(k)(q − p)) · (α/β)^{m_p}
    m_p = (1 − kp)/(q − p),   m_q = (kq − 1)/(q − p)

γ is the settling integral ``∫_0^∞ dV/(αV^p + βV^q)^k``: the time the
comparison system ``V̇ = −(αV^p+βV^q)^k`` needs from ``V = ∞`` to 0.

Obligations (see :meth:`Lemma1._obligations`):

* symbolic: the substitutions ``V = (α/β)^{1/(q−p)}u``, ``w = u^{q−p}``,
  ``w = t/(1−t)`` turn the settling integral into
  ``(α/β)^{m_p}/α^k · B(m_p, m_q)/(q−p)`` with ``m_p + m_q = k`` (each step an
  integrand identity, Jacobian included, checked by ``simplify``), and
  ``B = ΓΓ/Γ(k)`` gives the closed form (general k, not only k = 1);
* symbolic: the hypotheses ``kp < 1`` and ``kq > 1`` are necessary — the
  integrand behaves like ``α^{−k}V^{−kp}`` at 0 and ``β^{−k}V^{−kq}`` at ∞
  (limit comparison), and the comparison integrals diverge exactly when
  ``kp ≥ 1``, respectively ``kq ≤ 1``;
* certified: for seeded random ρ, the arb enclosure of the closed form lies in
  a rigorous arb quadrature enclosure of the integral (``acb.integral`` after
  ``V = e^x``, with explicit tail bounds), at 128 bits;
* sampled: closed form vs scipy ``quad``; teeth: with ``kp ≥ 1`` the closed
  form is finite but the partial integrals grow without bound.
"""

import math

import numpy as np

from lemmas.base import Lemma, arb_precision, no_counterexample, run_obligation, teeth_detail
from lemmas.errors import DomainError, HypothesisViolation

__all__ = [
    "m_p_lemma1",
    "m_q_lemma1",
    "gamma_lemma1",
    "gamma_lemma1_unchecked",
    "gamma_lemma1_arb",
    "gamma_lemma1_expr",
    "settling_integral",
    "settling_integral_arb",
    "partial_settling_integral",
    "check_lemma1_hypotheses",
    "Lemma1",
    "LEMMA1",
]

#: Working precision (bits) of the certified obligations.
ARB_PREC = 128


def check_lemma1_hypotheses(alpha, beta, p, q, k):
    """Raise if ρ = (α, β, p, q, k) violates the hypotheses of Lemma 1.

    Sai, Xu & Zhang 2023, Lemma 1 (after Aldana-López et al. 2019, ref. [29]):
    ``α, β, p, q, k > 0``, ``kp < 1``, ``kq > 1``.

    Parameters
    ----------
    alpha, beta, p, q, k : float
        The parameter vector ρ.

    Raises
    ------
    lemmas.errors.DomainError
        If a parameter is not a finite positive number.
    lemmas.errors.HypothesisViolation
        If ``kp ≥ 1`` or ``kq ≤ 1`` (the settling integral diverges).
    """
    for label, value in (("alpha", alpha), ("beta", beta), ("p", p), ("q", q), ("k", k)):
        if not (math.isfinite(value) and value > 0):
            raise DomainError(f"Lemma 1 needs {label} > 0 (finite), got {value!r}",
                              code="lemma1-domain")
    if not k * p < 1:
        raise HypothesisViolation(f"Lemma 1 needs k*p < 1, got k*p = {k * p!r}: the "
                                  "settling integral diverges at V = 0", code="lemma1-kp")
    if not k * q > 1:
        raise HypothesisViolation(f"Lemma 1 needs k*q > 1, got k*q = {k * q!r}: the "
                                  "settling integral diverges at V = ∞", code="lemma1-kq")


def m_p_lemma1(p, q, k=1):
    """Exponent ``m_p = (1 − kp)/(q − p)``; Lemma 2's ``m_p`` is the case ``k = 1``.

    Sai, Xu & Zhang 2023, Lemma 1, definition after eq. (4), and Lemma 2,
    definition after eq. (6). The one definition of both: any numbers (float,
    arb) or sympy expressions.

    Parameters
    ----------
    p, q, k : float, flint.arb or sympy.Expr
        Powers of Lemma 1.

    Returns
    -------
    same type as the arguments
        ``m_p``.
    """
    return (1 - k * p) / (q - p)


def m_q_lemma1(p, q, k=1):
    """Exponent ``m_q = (kq − 1)/(q − p)``; Lemma 2's ``m_q`` is the case ``k = 1``.

    Sai, Xu & Zhang 2023, Lemma 1, definition after eq. (4), and Lemma 2,
    definition after eq. (6); any numbers or sympy expressions.

    Parameters
    ----------
    p, q, k : float, flint.arb or sympy.Expr
        Powers of Lemma 1.

    Returns
    -------
    same type as the arguments
        ``m_q``.
    """
    return (k * q - 1) / (q - p)


def gamma_lemma1_unchecked(alpha, beta, p, q, k=1.0):
    """The closed form of γ(ρ) evaluated without checking the hypotheses.

    Sai, Xu & Zhang 2023, Lemma 1, eq. (4). Outside ``kp < 1 < kq`` the value
    can be finite (Γ of a negative non-integer) although the settling integral
    diverges; use :func:`gamma_lemma1` unless you want exactly that.

    Parameters
    ----------
    alpha, beta, p, q, k : float
        The parameter vector ρ.

    Returns
    -------
    float
        ``Γ(m_p)Γ(m_q)/(α^k Γ(k)(q−p)) · (α/β)^{m_p}``.
    """
    mp, mq = m_p_lemma1(p, q, k), m_q_lemma1(p, q, k)
    return (math.gamma(mp) * math.gamma(mq) / (alpha ** k * math.gamma(k) * (q - p))
            * (alpha / beta) ** mp)


def gamma_lemma1(alpha, beta, p, q, k=1.0):
    """Settling constant γ(ρ) of Lemma 1.

    Sai, Xu & Zhang 2023, Lemma 1, eq. (4) (Aldana-López et al. 2019, ref. [29]):
    ``γ = Γ(m_p)Γ(m_q)/(α^k Γ(k)(q − p)) · (α/β)^{m_p}``.

    Parameters
    ----------
    alpha, beta, p, q, k : float
        The parameter vector ρ, with ``α, β, p, q, k > 0``, ``kp < 1 < kq``.

    Returns
    -------
    float
        γ(ρ) = ``∫_0^∞ dV/(αV^p + βV^q)^k``.

    Raises
    ------
    lemmas.errors.DomainError, lemmas.errors.HypothesisViolation
        If the hypotheses fail (see :func:`check_lemma1_hypotheses`).
    """
    check_lemma1_hypotheses(alpha, beta, p, q, k)
    return gamma_lemma1_unchecked(alpha, beta, p, q, k)


def gamma_lemma1_arb(alpha, beta, p, q, k=1, prec=ARB_PREC):
    """Ball (arb) enclosure of γ(ρ) of Lemma 1.

    Sai, Xu & Zhang 2023, Lemma 1, eq. (4). Arguments are converted exactly
    when given as ints, floats (their binary value) or decimal strings
    (``"0.7"``, enclosed by a ball).

    Parameters
    ----------
    alpha, beta, p, q, k : float, str or flint.arb
        The parameter vector ρ (hypotheses of Lemma 1).
    prec : int, optional
        Working precision in bits (default 128).

    Returns
    -------
    flint.arb
        A ball containing γ(ρ).
    """
    from flint import arb

    check_lemma1_hypotheses(float(arb(alpha).mid()), float(arb(beta).mid()),
                            float(arb(p).mid()), float(arb(q).mid()), float(arb(k).mid()))
    with arb_precision(prec):
        a, b, pp, qq, kk = (arb(v) for v in (alpha, beta, p, q, k))
        mp, mq = m_p_lemma1(pp, qq, kk), m_q_lemma1(pp, qq, kk)
        return (mp.gamma() * mq.gamma() / (a ** kk * kk.gamma() * (qq - pp))
                * (a / b) ** mp)


def gamma_lemma1_expr(alpha, beta, p, q, k=1):
    """Sympy expression of γ(ρ) of Lemma 1 for sympy or numeric arguments.

    Sai, Xu & Zhang 2023, Lemma 1, eq. (4).

    Parameters
    ----------
    alpha, beta, p, q, k : sympy expression or number
        The parameter vector ρ.

    Returns
    -------
    sympy.Expr
        ``Γ(m_p)Γ(m_q)/(α^k Γ(k)(q−p)) · (α/β)^{m_p}``.
    """
    import sympy as sp

    alpha, beta, p, q, k = (sp.sympify(v) for v in (alpha, beta, p, q, k))
    mp, mq = m_p_lemma1(p, q, k), m_q_lemma1(p, q, k)
    return sp.gamma(mp) * sp.gamma(mq) / (alpha ** k * sp.gamma(k) * (q - p)) * (alpha / beta) ** mp


def settling_integral(alpha, beta, p, q, k=1.0, method="scipy"):
    """Numerical quadrature of ``∫_0^∞ dV/(αV^p + βV^q)^k``.

    The integral whose value is γ(ρ) in Lemma 1, eq. (4), of Sai, Xu & Zhang
    2023 (Aldana-López et al. 2019, ref. [29]). Independent of the closed form.

    Parameters
    ----------
    alpha, beta, p, q, k : float
        The parameter vector ρ (hypotheses of Lemma 1).
    method : {"scipy", "mpmath"}, optional
        ``"scipy"``: ``scipy.integrate.quad`` on ``[0, 1]`` and ``[1, ∞)``;
        ``"mpmath"``: tanh-sinh quadrature at 40 digits.

    Returns
    -------
    float
        The integral.
    """
    check_lemma1_hypotheses(alpha, beta, p, q, k)
    if method == "mpmath":
        import mpmath

        with mpmath.workdps(40):
            f = lambda v: (alpha * v ** p + beta * v ** q) ** (-k)  # noqa: E731
            return float(mpmath.quad(f, [0, 1, mpmath.inf]))
    if method != "scipy":
        raise ValueError(f"unknown method {method!r}")
    from scipy.integrate import quad

    # V = e^x removes the endpoint singularity: ∫ e^{(1−kp)x}(α + βe^{(q−p)x})^{−k} dx
    def g(x):
        return math.exp((1 - k * p) * x - k * math.log(alpha + beta * math.exp((q - p) * x))) \
            if (q - p) * x < 700 else math.exp((1 - k * q) * x - k * math.log(beta + alpha * math.exp(-(q - p) * x)))

    left, _ = quad(g, -math.inf, 0.0, limit=400, epsabs=0, epsrel=1e-12)
    right, _ = quad(g, 0.0, math.inf, limit=400, epsabs=0, epsrel=1e-12)
    return left + right


def partial_settling_integral(alpha, beta, p, q, k, lower, upper):
    """``∫_lower^upper dV/(αV^p + βV^q)^k`` by scipy quadrature (no hypothesis check).

    Used to exhibit the divergence of the settling integral of Lemma 1
    (Sai, Xu & Zhang 2023, eq. (4)) when ``kp ≥ 1`` or ``kq ≤ 1``.

    Parameters
    ----------
    alpha, beta, p, q, k : float
        Positive constants.
    lower, upper : float
        Integration limits, ``0 < lower < upper < ∞``.

    Returns
    -------
    float
        The partial integral.
    """
    from scipy.integrate import quad

    # V = e^x on [log lower, log upper]
    def g(x):
        return math.exp((1 - k * p) * x - k * math.log(alpha + beta * math.exp((q - p) * x)))

    value, _ = quad(g, math.log(lower), math.log(upper), limit=400, epsrel=1e-10)
    return value


def settling_integral_arb(alpha, beta, p, q, k=1, prec=ARB_PREC, tail=1e-20):
    """Rigorous ball enclosure of the settling integral of Lemma 1.

    Sai, Xu & Zhang 2023, Lemma 1, eq. (4). With ``V = e^x`` the integral is
    ``∫_ℝ e^{(1−kp)x}(α + βe^{(q−p)x})^{−k} dx``; it is integrated by arb
    (``acb.integral``) on ``[−L_0, L_1]``, and the tails are bounded by
    ``α^{−k}e^{−(1−kp)L_0}/(1−kp)`` and ``β^{−k}e^{−(kq−1)L_1}/(kq−1)``
    (integrand ≤ ``α^{−k}e^{(1−kp)x}`` and ≤ ``β^{−k}e^{(1−kq)x}``).

    Parameters
    ----------
    alpha, beta, p, q, k : float or str
        The parameter vector ρ (hypotheses of Lemma 1).
    prec : int, optional
        Working precision in bits.
    tail : float, optional
        Target size of each tail bound.

    Returns
    -------
    flint.arb
        A ball containing the integral (truncated part plus ``[0, tails]``).
    """
    from flint import acb, arb

    check_lemma1_hypotheses(float(arb(alpha).mid()), float(arb(beta).mid()),
                            float(arb(p).mid()), float(arb(q).mid()), float(arb(k).mid()))
    with arb_precision(prec):
        a, b, pp, qq, kk = (arb(v) for v in (alpha, beta, p, q, k))
        s0, s1 = 1 - kk * pp, kk * qq - 1
        # choose L so that each tail bound is about `tail`
        l0 = math.ceil(max(1.0, (-math.log(tail) - float(kk.mid()) * math.log(float(a.mid()))
                                 - math.log(float(s0.mid()))) / float(s0.mid())))
        l1 = math.ceil(max(1.0, (-math.log(tail) - float(kk.mid()) * math.log(float(b.mid()))
                                 - math.log(float(s1.mid()))) / float(s1.mid())))

        def f(z, analytic):
            w = acb(a) + acb(b) * ((qq - pp) * z).exp()
            return (s0 * z).exp() * (-kk * w.log(analytic=analytic)).exp()

        core = acb.integral(f, -l0, l1).real
        t0 = a ** (-kk) * (-s0 * l0).exp() / s0
        t1 = b ** (-kk) * (-s1 * l1).exp() / s1
        tails = t0 + t1
        # the tails are positive and at most `tails`: add the ball [0, tails]
        return core + arb(tails / 2, tails.mid() / 2 + tails.rad())


def _sample_rho(rng, n, k_values=(1.0,)):
    """Draw ``n`` random parameter vectors ρ satisfying Lemma 1's hypotheses."""
    out = []
    for _ in range(n):
        k = float(rng.choice(k_values))
        alpha = float(10 ** rng.uniform(-1.5, 1.5))
        beta = float(10 ** rng.uniform(-1.5, 1.5))
        # kp in [0.05, 0.9], kq in [1.1, 4]
        p = float(rng.uniform(0.05, 0.9)) / k
        q = float(rng.uniform(1.1, 4.0)) / k
        out.append((alpha, beta, p, q, k))
    return out


class Lemma1(Lemma):
    """Lemma 1 of Sai, Xu & Zhang 2023 (Aldana-López et al. 2019, ref. [29])."""

    name = "Lemma 1"
    source = "Aldana-López et al. 2019, ref. [29]; Sai, Xu & Zhang 2023, eqs. (3)-(4)"
    summary = ("if V̇ ≤ −(γ/T_c)(αV^p+βV^q)^k with α,β,p,q,k>0, kp<1<kq, the origin is "
               "predefined-time stable with settling time ≤ T_c; γ(ρ) is the settling "
               "integral ∫_0^∞ dV/(αV^p+βV^q)^k = Γ(m_p)Γ(m_q)/(α^kΓ(k)(q−p))·(α/β)^{m_p}, "
               "so the comparison system started anywhere reaches 0 by T_c.")

    def _statement(self):
        from lemmas.base import Statement
        import sympy as sp

        alpha, beta, p, q, k, Tc, t, gamma, T = sp.symbols("alpha beta p q k T_c t gamma T",
                                                           real=True)
        V = sp.Function("V")
        hyps = (sp.Gt(alpha, 0), sp.Gt(beta, 0), sp.Gt(p, 0), sp.Gt(q, 0), sp.Gt(k, 0),
                sp.Lt(k * p, 1), sp.Gt(k * q, 1),
                sp.Le(sp.Derivative(V(t), t),
                      -(gamma / Tc) * (alpha * V(t) ** p + beta * V(t) ** q) ** k))
        concl = sp.Le(T, Tc)  # settling time T of V(t) to 0
        mp = (1 - k * p) / (q - p)
        mq = (k * q - 1) / (q - p)
        derived = {"m_p": mp, "m_q": mq, "gamma": gamma_lemma1_expr(alpha, beta, p, q, k)}
        params = {"alpha": alpha, "beta": beta, "p": p, "q": q, "k": k}
        return Statement(hyps, concl, derived, params)

    def _obligations(self, samples, seed):
        yield run_obligation("lemma1.symbolic.beta_substitution", "symbolic", _symbolic_derivation)
        yield run_obligation("lemma1.symbolic.kp_lt_1_necessary", "symbolic",
                             lambda: _symbolic_necessity("zero"))
        yield run_obligation("lemma1.symbolic.kq_gt_1_necessary", "symbolic",
                             lambda: _symbolic_necessity("infinity"))
        yield run_obligation("lemma1.certified.closed_form_vs_arb_quadrature", "certified",
                             lambda: _certified_closed_form(seed, n=4))
        yield run_obligation("lemma1.sampled.closed_form_vs_quad", "sampled",
                             lambda: _sampled_closed_form(samples, seed))
        yield run_obligation("lemma1.sampled.teeth_kp_ge_1_diverges", "sampled",
                             lambda: _teeth_divergence(seed))


def _symbolic_derivation(closed_form=None):
    """Closed form of the settling integral by three substitutions (general k; ``closed_form``: the claimed
    γ(ρ), default :func:`gamma_lemma1_expr`)."""
    import sympy as sp

    alpha, beta, p, k, d, V, u, w, s = sp.symbols("alpha beta p k d V u w s", positive=True)
    a, b = sp.symbols("a b", positive=True)
    q = p + d  # q > p
    c = (alpha / beta) ** (1 / (q - p))
    f = lambda v: (alpha * v ** p + beta * v ** q) ** (-k)  # noqa: E731
    mp = (1 - k * p) / (q - p)
    mq = (k * q - 1) / (q - p)

    def same(lhs, rhs):
        ratio = sp.powsimp(sp.expand_power_base(sp.simplify(lhs / rhs), force=True), force=True)
        return sp.simplify(ratio - 1) == 0

    # step 1: V = c u (c > 0, limits 0..∞ kept), dV = c du
    # (1a) the base: αV^p + βV^q at V = cu equals αc^p u^p (1 + u^{q−p}) since βc^{q−p} = α
    inner = alpha * (c * u) ** p + beta * (c * u) ** q
    base = alpha * c ** p * u ** p * (1 + u ** (q - p))
    step1a = sp.simplify(sp.expand_power_base(inner / base, force=True)) == 1
    # (1b) the power of a product of positive factors, times the Jacobian c
    step1b = same(base ** (-k) * c,
                  c ** (1 - k * p) / alpha ** k * u ** (-k * p) * (1 + u ** (q - p)) ** (-k))
    step1 = step1a and step1b and sp.simplify(f(c * u) - inner ** (-k)) == 0
    # step 2: u = w^{1/(q−p)}, du = w^{1/(q−p)−1}/(q−p) dw
    g1 = u ** (-k * p) * (1 + u ** (q - p)) ** (-k)
    step2 = same(g1.subs(u, w ** (1 / (q - p))) * sp.diff(w ** (1 / (q - p)), w),
                 w ** (mp - 1) * (1 + w) ** (-k) / (q - p))
    sum_ok = sp.simplify(mp + mq - k) == 0
    # step 3: w = t/(1−t), t ∈ (0,1), written with s = 1 − t ∈ (0,1) (all bases positive)
    t = sp.Symbol("t", positive=True)
    g2 = w ** (a - 1) * (1 + w) ** (-(a + b))
    wt = t / (1 - t)
    lhs3 = (g2.subs(w, wt) * sp.diff(wt, t)).subs(t, 1 - s)
    step3 = same(lhs3, (1 - s) ** (a - 1) * s ** (b - 1))
    # step 4: B(a, b) = Γ(a)Γ(b)/Γ(a+b), with a + b = m_p + m_q = k
    beta_gamma = sp.simplify(sp.beta(a, b).rewrite(sp.gamma)
                             - sp.gamma(a) * sp.gamma(b) / sp.gamma(a + b)) == 0
    # step 5: c^{1−kp}/α^k · B(m_p, m_q)/(q−p) equals the stated closed form
    assembled = c ** (1 - k * p) / alpha ** k * sp.gamma(mp) * sp.gamma(mq) / (sp.gamma(k) * (q - p))
    step5 = same(assembled, (gamma_lemma1_expr if closed_form is None else closed_form)(alpha, beta, p, q, k))
    ok = all((step1, step2, sum_ok, step3, beta_gamma, step5))
    detail = ("∫_0^∞ dV/(αV^p+βV^q)^k: V=(α/β)^{1/(q−p)}u [%s], w=u^{q−p} [%s] give "
              "(α/β)^{m_p}/α^k·∫_0^∞ w^{m_p−1}(1+w)^{−k}dw/(q−p) with m_p+m_q=k [%s]; "
              "w=t/(1−t) gives the Beta integrand t^{m_p−1}(1−t)^{m_q−1} [%s]; "
              "B=Γ(m_p)Γ(m_q)/Γ(k) [%s]; assembled = stated γ(ρ) [%s] (general k, "
              "sympy simplify of integrand ratios with positive symbols, q = p + d)" % tuple(
                  "ok" if x else "FAIL" for x in (step1, step2, sum_ok, step3, beta_gamma, step5)))
    return ok, detail


def _symbolic_necessity(end, limit_scale=1):
    """Limit comparison: divergence at 0 iff kp ≥ 1, at ∞ iff kq ≤ 1 (``limit_scale`` multiplies the claimed
    limit α^{−k} or β^{−k}: ≠ 1 in tests, where it must fail)."""
    import sympy as sp

    V, alpha, beta, p, k, d, e, eps = sp.symbols("V alpha beta p k d e epsilon", positive=True)
    q = p + d
    integrand = (alpha * V ** p + beta * V ** q) ** (-k)
    if end == "zero":
        # αV^p + βV^q = V^p(α + βV^d), so integrand·V^{kp} = (α + βV^d)^{−k} → α^{−k}
        factor_ok = sp.expand(V ** p * (alpha + beta * V ** d) - (alpha * V ** p + beta * V ** q)) == 0
        rest = (alpha + beta * V ** d) ** (-k)
        power_ok = sp.simplify(sp.expand_power_base((V ** p * (alpha + beta * V ** d)) ** (-k))
                               - V ** (-k * p) * rest) == 0
        lim = sp.limit(rest, V, 0, "+")
        lim_ok = sp.simplify(lim - limit_scale * alpha ** (-k)) == 0
        # comparison integrals ∫_ε^1 V^{−s}: s = 1 (log) and s = 1 + e
        log_div = sp.integrate(1 / V, (V, 0, 1)) == sp.oo
        i_pow = sp.integrate(V ** (-1 - e), (V, eps, 1))
        pow_div = sp.limit(i_pow, eps, 0, "+") == sp.oo
        i_conv = sp.integrate(V ** (-1 + e), (V, 0, 1))  # s = 1 − e < 1 converges
        conv_ok = sp.simplify(i_conv - 1 / e) == 0
        ok = all((factor_ok, power_ok, lim_ok, log_div, pow_div, conv_ok))
        detail = ("at V→0+: (αV^p+βV^q)^{−k}·V^{kp} = (α+βV^{q−p})^{−k} → α^{−k} [%s]; "
                  "∫_0^1 V^{−kp}dV = ∞ for kp = 1 [%s] and kp > 1 [%s], = 1/(1−kp) for "
                  "kp < 1 [%s]; by limit comparison the settling integral is finite at 0 "
                  "iff kp < 1" % tuple("ok" if x else "FAIL"
                                       for x in (factor_ok and power_ok and lim_ok, log_div,
                                                 pow_div, conv_ok)))
        return ok, detail
    rest = (alpha * V ** (-d) + beta) ** (-k)
    factor_ok = sp.expand(V ** q * (alpha * V ** (-d) + beta) - (alpha * V ** p + beta * V ** q)) == 0
    power_ok = sp.simplify(sp.expand_power_base((V ** q * (alpha * V ** (-d) + beta)) ** (-k))
                           - V ** (-k * q) * rest) == 0
    lim_ok = sp.simplify(sp.limit(rest, V, sp.oo) - limit_scale * beta ** (-k)) == 0
    log_div = sp.integrate(1 / V, (V, 1, sp.oo)) == sp.oo
    i_pow = sp.integrate(V ** (-1 + e), (V, 1, eps))
    pow_div = sp.limit(i_pow, eps, sp.oo) == sp.oo
    i_conv = sp.integrate(V ** (-1 - e), (V, 1, sp.oo))
    conv_ok = sp.simplify(i_conv - 1 / e) == 0
    ok = all((factor_ok, power_ok, lim_ok, log_div, pow_div, conv_ok))
    detail = ("at V→∞: (αV^p+βV^q)^{−k}·V^{kq} = (αV^{p−q}+β)^{−k} → β^{−k} [%s]; "
              "∫_1^∞ V^{−kq}dV = ∞ for kq = 1 [%s] and kq < 1 [%s], = 1/(kq−1) for kq > 1 "
              "[%s]; by limit comparison the settling integral is finite at ∞ iff kq > 1"
              % tuple("ok" if x else "FAIL" for x in (factor_ok and power_ok and lim_ok,
                                                      log_div, pow_div, conv_ok)))
    return ok, detail


def _certified_closed_form(seed, n, closed_of=None):
    """arb closed form ⊂ rigorous arb quadrature enclosure, for n seeded ρ (k = 1 and k ≠ 1; ``closed_of``
    replaces :func:`gamma_lemma1_arb` in tests)."""
    rng = np.random.default_rng(seed)
    rhos = _sample_rho(rng, n, k_values=(1.0, 0.5, 2.0))
    rhos[0] = (0.1, 0.021417, 0.75, 2.0, 1.0)  # Lemma 2 form in Sect. 4.1 of the paper
    worst = 0.0
    for rho in rhos:
        closed = (gamma_lemma1_arb if closed_of is None else closed_of)(*rho)
        integral = settling_integral_arb(*rho)
        if not integral.overlaps(closed):
            return False, (f"closed form {closed} and arb quadrature {integral} are "
                           f"disjoint at (α,β,p,q,k) = {rho}")
        worst = max(worst, float(integral.rad()) / float(integral.mid()))
    return True, (f"for {len(rhos)} parameter vectors (k ∈ {{1, 0.5, 2}}) the 128-bit arb "
                  f"enclosure of Γ(m_p)Γ(m_q)/(α^kΓ(k)(q−p))(α/β)^{{m_p}} overlaps a rigorous "
                  f"arb quadrature enclosure (acb.integral after V=e^x, tails bounded "
                  f"explicitly) of relative radius ≤ {worst:.1e}")


def _sampled_closed_form(samples, seed, closed_of=None):
    """Closed form vs scipy quad for seeded random ρ (``closed_of`` replaces :func:`gamma_lemma1` in tests)."""
    rng = np.random.default_rng(seed + 1)
    n = max(1, min(samples, 200))
    worst = 0.0
    for rho in _sample_rho(rng, n, k_values=(1.0, 0.5, 0.8, 1.5, 2.0)):
        closed = (gamma_lemma1 if closed_of is None else closed_of)(*rho)
        numeric = settling_integral(*rho)
        err = abs(closed - numeric) / closed
        worst = max(worst, err)
        if err > 1e-7:
            return False, f"closed form {closed!r} vs quad {numeric!r} at ρ = {rho}"
    return True, no_counterexample(n, f"|γ_closed − quad|/γ ≤ 1e-7 (worst {worst:.1e}) over "
                                      "random ρ with kp<1<kq")


def _teeth_divergence(seed, p=1.3):
    """Dropping kp < 1: the closed form stays finite but the partial integrals blow up (``p`` < 1 in tests:
    the integrals then converge and the teeth must report that they found nothing)."""
    rng = np.random.default_rng(seed + 2)
    alpha, beta = float(10 ** rng.uniform(-1, 1)), float(10 ** rng.uniform(-1, 1))
    q, k = 2.0, 1.0  # kp = 1.3 ≥ 1 by default: m_p < 0
    formula = gamma_lemma1_unchecked(alpha, beta, p, q, k)
    parts = [partial_settling_integral(alpha, beta, p, q, k, eps, 1.0) for eps in (1e-2, 1e-4, 1e-6)]
    grows = parts[0] < parts[1] < parts[2] and parts[2] > 10 * abs(formula)
    return grows, teeth_detail(
        grows, 3, f"Lemma 1's γ with kp = {p:g}",
        f"α={alpha:.3g}, β={beta:.3g}: the formula gives a finite {formula:.4g} while "
        f"∫_ε^1 = {parts[0]:.3g}, {parts[1]:.3g}, {parts[2]:.3g} for ε = 1e-2, 1e-4, 1e-6")


#: The Lemma 1 object.
LEMMA1 = Lemma1()
