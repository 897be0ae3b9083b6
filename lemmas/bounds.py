"""Elementary bounds used in the proof of Theorem 1 (eqs. (52)-(57)).

Source: Sai, Xu & Zhang 2023, proof of Theorem 1, as reconstructed in the
project's ``docs/reconstruction.md``, section "Lemmas" (elementary bounds).
With ``σ̃ = σ − σ̂`` (so ``σ̂ = σ − σ̃``):

* B1 ``x^p ≤ x + (1−p)p^{p/(1−p)}`` for ``x ≥ 0``, ``0 < p < 1``; the proof's
  instance ``x^{3/4} ≤ x + ¼(¾)³`` (max of ``x^{3/4} − x`` at ``x = (¾)⁴``);
* B2 ``σ̃σ̂ ≤ −σ̃²/2 + σ²/2``;
* B3 ``σ̃σ³ − 3σ̃²σ² ≤ σ⁴/12``;
* B4 ``σ̃σ̂³ ≤ σ⁴/12 + (3/4)ρ^{−4}σ⁴ − (1 − (9/4)ρ^{4/3})σ̃⁴``.

Audit note (checked, not assumed). Every stated bound is TRUE, with the
constants as written:

* B2: the slack is ``(σ̃ − σ)²/2 = σ̂²/2 ≥ 0`` (equality iff σ̂ = 0).
* B3: the slack is ``3σ²(σ̃ − σ/6)² ≥ 0``; the constant 1/12 is sharp, attained
  at ``σ̃ = σ/6`` (maximising ``σ̃σ³ − 3σ̃²σ²`` over σ̃ gives exactly σ⁴/12). It
  is completing the square rather than AM–GM.
* B4: ``σ̃σ̂³ = σ̃(σ − σ̃)³ = (σ̃σ³ − 3σ̃²σ²) + 3σ̃³σ − σ̃⁴``; B3 bounds the
  first bracket and Lemma 5 (ι1 = 3, ι2 = 1, ι3 = ρ^{4/3}) gives
  ``3σ̃³σ ≤ 3|σ̃|³|σ| ≤ (9/4)ρ^{4/3}σ̃⁴ + (3/4)ρ^{−4}σ⁴``. The coefficient
  ``1 − (9/4)ρ^{4/3}`` of −σ̃⁴ is positive exactly when ``ρ < (2/3)^{3/2}``,
  the paper's condition on ρ.

B3 looks suspicious at first sight and B2's slack is easily mis-signed as
``−(σ̃ − σ)²/2``; both bounds are right as stated, and the slack of B2 is
``+(σ̃ − σ)²/2``.
"""

import math
from fractions import Fraction

import numpy as np

from lemmas.base import Lemma, no_counterexample, run_obligation, teeth_detail
from lemmas.lemma5 import PROOF_INSTANCE

__all__ = [
    "POWER_BOUND_EXPONENT",
    "POWER_BOUND_CONSTANT",
    "SIGMA_HAT_WEIGHT",
    "CUBIC_SPLIT_CONSTANT",
    "sigma_hat_cubed_coefficients",
    "power_bound_constant",
    "sigma_hat_bound_rhs",
    "cubic_split_bound_rhs",
    "sigma_hat_cubed_bound_rhs",
    "rho_max",
    "PowerBound",
    "SigmaHatBound",
    "CubicSplitBound",
    "SigmaHatCubedBound",
    "POWER_BOUND",
    "SIGMA_HAT_BOUND",
    "CUBIC_SPLIT_BOUND",
    "SIGMA_HAT_CUBED_BOUND",
    "BOUNDS",
]


def power_bound_constant(p):
    """Constant ``(1−p)p^{p/(1−p)} = max_{x≥0}(x^p − x)``.

    Sai, Xu & Zhang 2023, proof of Theorem 1 (the ``(3/4)³/4`` term of Λ2 is
    the instance p = 3/4).

    Parameters
    ----------
    p : float or fractions.Fraction
        Exponent, ``0 < p < 1``.

    Returns
    -------
    float or fractions.Fraction
        The constant c(p) with ``x^p ≤ x + c(p)`` for every ``x ≥ 0``; exact
        for a fraction ``p`` with ``p/(1−p)`` an integer (the proof's 3/4).
    """
    if not 0 < p < 1:
        raise ValueError("the power bound needs 0 < p < 1")
    return (1 - p) * p ** (p / (1 - p))


#: The exponent of the proof's instance of B1 (``V3^{3/4} ≤ V3 + ¼(¾)³``, eq. (58)): the power 3/4 of (62).
POWER_BOUND_EXPONENT = Fraction(3, 4)

#: ``¼(¾)³ = 27/256``, B1's constant at :data:`POWER_BOUND_EXPONENT` (the ``r1(¾)³/4`` term of Λ2).
POWER_BOUND_CONSTANT = power_bound_constant(POWER_BOUND_EXPONENT)

#: The weight ½ of B2 ``σ̃σ̂ ≤ −½σ̃² + ½σ²`` (the ``(r1/2λ)σ²`` term of Λ2).
SIGMA_HAT_WEIGHT = Fraction(1, 2)

#: The sharp constant 1/12 of B3 ``σ̃σ³ − 3σ̃²σ² ≤ σ⁴/12`` (the ``(r2/12λ²)σ⁴`` term of Λ2).
CUBIC_SPLIT_CONSTANT = Fraction(1, 12)


def sigma_hat_cubed_coefficients():
    """The constants of B4 ``σ̃σ̂³ ≤ (c + y ρ^{m})σ⁴ − (1 − x ρ^{k})σ̃⁴``, from B3 and Lemma 5.

    Sai, Xu & Zhang 2023, proof of Theorem 1, eqs. (53)-(57): ``c`` is B3's
    1/12, ``(x, k) = (9/4, 4/3)`` and ``(y, m) = (3/4, −4)`` are Lemma 5's
    proof instance (:data:`lemmas.lemma5.PROOF_INSTANCE`).

    Returns
    -------
    dict of str to fractions.Fraction
        ``sigma4_constant`` (c), ``sigma4_rho_coefficient`` (y),
        ``sigma4_rho_power`` (m), ``sigma_tilde4_rho_coefficient`` (x),
        ``sigma_tilde4_rho_power`` (k).
    """
    inst = PROOF_INSTANCE
    return {"sigma4_constant": CUBIC_SPLIT_CONSTANT, "sigma4_rho_coefficient": inst.y_coefficient,
            "sigma4_rho_power": inst.y_rho_power, "sigma_tilde4_rho_coefficient": inst.x_coefficient,
            "sigma_tilde4_rho_power": inst.x_rho_power}


def sigma_hat_bound_rhs(sigma_tilde, sigma):
    """Right side ``−σ̃²/2 + σ²/2`` of the bound on ``σ̃σ̂``.

    Sai, Xu & Zhang 2023, proof of Theorem 1, eq. (52), with ``σ̂ = σ − σ̃``.

    Parameters
    ----------
    sigma_tilde, sigma : float or ndarray
        σ̃ and σ.

    Returns
    -------
    float or ndarray
        ``−σ̃²/2 + σ²/2``.
    """
    w = float(SIGMA_HAT_WEIGHT)
    return -w * np.square(sigma_tilde) + w * np.square(sigma)


def cubic_split_bound_rhs(sigma):
    """Right side ``σ⁴/12`` of the bound on ``σ̃σ³ − 3σ̃²σ²``.

    Sai, Xu & Zhang 2023, proof of Theorem 1, eq. (53)-(56) (the
    ``γ/(12T_c)·(r2/λ²)σ⁴`` term of Λ2).

    Parameters
    ----------
    sigma : float or ndarray
        σ.

    Returns
    -------
    float or ndarray
        ``σ⁴/12``.
    """
    c = CUBIC_SPLIT_CONSTANT
    return np.asarray(sigma, dtype=float) ** 4 * c.numerator / c.denominator


def sigma_hat_cubed_bound_rhs(sigma_tilde, sigma, rho):
    """Right side of the bound on ``σ̃σ̂³``.

    Sai, Xu & Zhang 2023, proof of Theorem 1, eqs. (53)-(57):
    ``σ⁴/12 + (3/4)ρ^{−4}σ⁴ − (1 − (9/4)ρ^{4/3})σ̃⁴``.

    Parameters
    ----------
    sigma_tilde, sigma : float or ndarray
        σ̃ and σ.
    rho : float
        ρ > 0 (the paper requires ``ρ < (2/3)^{3/2}``).

    Returns
    -------
    float or ndarray
        The bound.
    """
    st = np.asarray(sigma_tilde, dtype=float)
    s = np.asarray(sigma, dtype=float)
    k = {key: float(value) for key, value in sigma_hat_cubed_coefficients().items()}
    return (cubic_split_bound_rhs(s) + k["sigma4_rho_coefficient"] * rho ** k["sigma4_rho_power"] * s ** 4
            - (1.0 - k["sigma_tilde4_rho_coefficient"] * rho ** k["sigma_tilde4_rho_power"]) * st ** 4)


def rho_max():
    """Upper limit ``(2/3)^{3/2}`` of ρ.

    Sai, Xu & Zhang 2023, after eq. (57): ``0 < ρ < (2/3)^{3/2}``, the range
    where ``1 − (9/4)ρ^{4/3} > 0``.

    Returns
    -------
    float
        ``(2/3)^{3/2} ≈ 0.5443``.
    """
    return (2.0 / 3.0) ** 1.5


# -- B1 ------------------------------------------------------------------------------

def _b1_symbolic_general(constant_of=None):
    """B1 for general p: the stationary point, concavity and the value (``constant_of(p)``: the claimed max)."""
    import sympy as sp

    x, c = sp.symbols("x c", positive=True)
    p = 1 / (1 + c)  # 0 < p < 1
    g = x ** p - x
    xs = p ** (1 / (1 - p))
    stationary = sp.simplify(sp.diff(g, x).subs(x, xs)) == 0
    concave = bool(sp.simplify(-sp.diff(g, x, 2)).is_positive)
    claimed = (1 - p) * p ** (p / (1 - p)) if constant_of is None else constant_of(p)
    value = sp.simplify(sp.powsimp(sp.expand_power_base(g.subs(x, xs) - claimed, force=True), force=True)) == 0
    ok = stationary and concave and value
    return ok, ("g(x) = x^p − x, 0<p<1: g'(p^{1/(1−p)}) = 0 [%s], g'' < 0 on x > 0 [%s] (concave, so "
                "the stationary point is the global max on x ≥ 0), g(p^{1/(1−p)}) = (1−p)p^{p/(1−p)} "
                "[%s] (sympy, p = 1/(1+c), c > 0)" % tuple(
                    "ok" if v else "FAIL" for v in (stationary, concave, value)))


def _rational(value):
    """A fraction as a sympy Rational."""
    import sympy as sp

    return sp.Rational(value.numerator, value.denominator)


def _b1_symbolic_instance(const=None):
    """B1 at p = 3/4 as a square times a polynomial with nonnegative coefficients (``const``: the claimed ¼(¾)³)."""
    import sympy as sp

    p = _rational(POWER_BOUND_EXPONENT)  # 3/4
    # the constant the theory and the audit use, unless a claim is passed in
    const = _rational(POWER_BOUND_CONSTANT) if const is None else sp.nsimplify(const)
    s = sp.Symbol("s", nonnegative=True)  # x = s^b for p = a/b
    a, b = p.p, p.q
    s_star = p ** (1 / ((1 - p) * b))  # the maximiser x* = p^{1/(1−p)} in the variable s
    slack = s ** b + const - s ** a  # x + c − x^p
    fact = sp.factor(slack)
    quad, rem = sp.div(sp.Poly(slack, s), sp.Poly((s - s_star) ** 2, s))
    poly = quad
    quad = quad.as_expr()
    nonneg_coeffs = all(cf >= 0 for cf in poly.all_coeffs())
    exact = rem.is_zero and sp.expand((s - s_star) ** 2 * quad - slack) == 0
    general = sp.simplify(const - (1 - p) * p ** (p / (1 - p))) == 0 and p == sp.Rational(3, 4)
    ok = nonneg_coeffs and exact and general
    return ok, (f"x = s⁴: x + ¼(¾)³ − x^{{3/4}} = {sp.sstr(fact)} = (s − 3/4)²·({sp.sstr(quad)}), "
                f"a square times a polynomial with nonnegative coefficients [{'ok' if exact and nonneg_coeffs else 'FAIL'}]; "
                f"¼(¾)³ = (1−p)p^{{p/(1−p)}} at p = 3/4 [{'ok' if general else 'FAIL'}]; equality at x = (3/4)⁴")


def _b1_sampled(samples, seed, scale=1.0):
    """B1 sampled (``scale`` multiplies the constant: < 1 in tests, where it must fail)."""
    rng = np.random.default_rng(seed + 60)
    p = rng.uniform(0.02, 0.98, samples)
    x = 10 ** rng.uniform(-6, 3, samples)
    half = samples // 2
    x[:half] = p[:half] ** (1 / (1 - p[:half])) * (1 + rng.uniform(-1e-2, 1e-2, half))
    c = scale * (1 - p) * p ** (p / (1 - p))
    bad = x ** p > (x + c) * (1 + 1e-13)
    if bad.any():
        k = int(np.argmax(bad))
        return False, f"violation at x = {x[k]!r}, p = {p[k]!r}"
    return True, no_counterexample(samples, "x^p ≤ x + (1−p)p^{p/(1−p)} (half near the maximiser)")


def _b1_teeth(seed, factor=0.9):
    """Teeth of B1: with 0.9 times the constant the maximiser violates it (``factor`` ≥ 1: it must not)."""
    rng = np.random.default_rng(seed + 61)
    p = float(rng.uniform(0.1, 0.9))
    x = p ** (1 / (1 - p))
    c = factor * power_bound_constant(p)
    found = x ** p > x + c
    return found, teeth_detail(found, 1, "x^p ≤ x + 0.9·(1−p)p^{p/(1−p)}", f"p = {p:.3f}, x = {x:.4g}")


class PowerBound(Lemma):
    """B1: ``x^p ≤ x + (1−p)p^{p/(1−p)}`` (instance p = 3/4 in Λ2)."""

    name = "Bound B1: x^p ≤ x + (1−p)p^{p/(1−p)}"
    source = "Sai, Xu & Zhang 2023, proof of Theorem 1 (Λ2's r1(3/4)³/4 term) [derived]"
    summary = ("for x ≥ 0 and 0 < p < 1, x^p − x is concave with maximum (1−p)p^{p/(1−p)} at "
               "x = p^{1/(1−p)}; at p = 3/4 this is x^{3/4} ≤ x + ¼(¾)³, used to trade −r1V3 for "
               "−r1V3^{3/4}.")

    def _statement(self):
        from lemmas.base import Statement
        import sympy as sp

        x, p = sp.symbols("x p", real=True)
        const = (1 - p) * p ** (p / (1 - p))
        return Statement((sp.Ge(x, 0), sp.Gt(p, 0), sp.Lt(p, 1)), sp.Le(x ** p, x + const),
                         {"constant": const, "argmax": p ** (1 / (1 - p))}, {"x": x, "p": p})

    def _obligations(self, samples, seed):
        yield run_obligation("bounds.B1.symbolic.general_max", "symbolic", _b1_symbolic_general)
        yield run_obligation("bounds.B1.symbolic.instance_p3/4", "symbolic", _b1_symbolic_instance)
        yield run_obligation("bounds.B1.sampled.general", "sampled", lambda: _b1_sampled(samples, seed))
        yield run_obligation("bounds.B1.sampled.teeth_constant_0.9", "sampled", lambda: _b1_teeth(seed))


# -- B2 ------------------------------------------------------------------------------

def _b2_symbolic(rhs_of=None):
    """B2 as a square (``rhs_of(σ̃, σ)``: the claimed right side)."""
    import sympy as sp

    st, s = sp.symbols("sigma_tilde sigma", real=True)
    sh = s - st
    w = _rational(SIGMA_HAT_WEIGHT)
    slack = ((-w * st ** 2 + w * s ** 2) if rhs_of is None else rhs_of(st, s)) - st * sh
    ok = sp.expand(slack - (st - s) ** 2 / 2) == 0
    return ok, ("with σ̂ = σ − σ̃: (−σ̃²/2 + σ²/2) − σ̃σ̂ = (σ̃ − σ)²/2 = σ̂²/2 ≥ 0 [%s] (sympy expand; "
                "note the slack is +(σ̃−σ)²/2)" % ("ok" if ok else "FAIL"))


def _b2_sampled(samples, seed, rhs_of=None):
    """B2 sampled (``rhs_of`` replaces :func:`sigma_hat_bound_rhs` in tests)."""
    rng = np.random.default_rng(seed + 62)
    st = rng.normal(0, 1, samples) * 10 ** rng.uniform(-3, 3, samples)
    s = rng.normal(0, 1, samples) * 10 ** rng.uniform(-3, 3, samples)
    lhs = st * (s - st)
    rhs = (sigma_hat_bound_rhs if rhs_of is None else rhs_of)(st, s)
    bad = lhs > rhs + 1e-12 * (st ** 2 + s ** 2)
    if bad.any():
        k = int(np.argmax(bad))
        return False, f"violation at σ̃ = {st[k]!r}, σ = {s[k]!r}"
    return True, no_counterexample(samples, "σ̃σ̂ ≤ −σ̃²/2 + σ²/2, σ̂ = σ − σ̃")


def _b2_teeth(samples, seed, drop=True):
    """Teeth of B2: without the σ²/2 term it must fail (``drop=False``: the true bound, where it must not)."""
    rng = np.random.default_rng(seed + 63)
    st = rng.normal(0, 1, max(samples, 20))
    s = rng.normal(0, 1, max(samples, 20))
    bad = st * (s - st) > -0.5 * st ** 2 + (0.0 if drop else 0.5 * s ** 2) + (0.0 if drop else 1e-12)
    k = int(np.argmax(bad))
    found = bool(bad.any())
    return found, teeth_detail(found, len(st), "σ̃σ̂ ≤ −σ̃²/2 (σ²/2 dropped)",
                               f"σ̃ = {st[k]:.3g}, σ = {s[k]:.3g}" if found else "")


class SigmaHatBound(Lemma):
    """B2: ``σ̃σ̂ ≤ −σ̃²/2 + σ²/2`` with ``σ̂ = σ − σ̃``."""

    name = "Bound B2: σ̃σ̂ ≤ −σ̃²/2 + σ²/2"
    source = "Sai, Xu & Zhang 2023, proof of Theorem 1: the bound B2 [derived], used in eq. (52) [recon]"
    summary = ("with σ̂ = σ − σ̃, σ̃σ̂ = σ̃σ − σ̃² ≤ −σ̃²/2 + σ²/2, the slack being σ̂²/2; it turns the r1 "
               "leakage into −(r1/2λ)σ̃² plus the (r1/2λ)σ² term of Λ2.")

    def _statement(self):
        from lemmas.base import Statement
        import sympy as sp

        st, s = sp.symbols("sigmatilde sigma", real=True)
        w = _rational(SIGMA_HAT_WEIGHT)
        return Statement((sp.Eq(sp.Symbol("sigmahat", real=True), s - st),),
                         sp.Le(st * (s - st), -w * st ** 2 + w * s ** 2),
                         {"slack": (st - s) ** 2 / 2}, {"sigma_tilde": st, "sigma": s})

    def _obligations(self, samples, seed):
        yield run_obligation("bounds.B2.symbolic.square", "symbolic", _b2_symbolic)
        yield run_obligation("bounds.B2.sampled.general", "sampled", lambda: _b2_sampled(samples, seed))
        yield run_obligation("bounds.B2.sampled.teeth_drop_sigma2", "sampled",
                             lambda: _b2_teeth(samples, seed))


# -- B3 ------------------------------------------------------------------------------

def _b3_symbolic(constant=None):
    """B3 as a square, and its sharpness (``constant``: the claimed 1/12)."""
    import sympy as sp

    st, s = sp.symbols("sigma_tilde sigma", real=True)
    twelfth = _rational(CUBIC_SPLIT_CONSTANT) if constant is None else sp.nsimplify(constant)
    lhs = st * s ** 3 - 3 * st ** 2 * s ** 2
    slack = twelfth * s ** 4 - lhs
    sq = 3 * s ** 2 * (st - s / 6) ** 2
    identity = sp.expand(slack - sq) == 0
    # the maximiser over σ̃ at fixed σ ≠ 0 and the sharp value
    crit = sp.solve(sp.diff(lhs, st), st)
    sharp = crit == [s / 6] and sp.simplify(lhs.subs(st, s / 6) - twelfth * s ** 4) == 0
    ok = identity and sharp
    return ok, ("σ⁴/12 − (σ̃σ³ − 3σ̃²σ²) = 3σ²(σ̃ − σ/6)² ≥ 0 [%s]; max over σ̃ at σ̃ = σ/6 equals "
                "σ⁴/12 exactly [%s]: the bound holds and 1/12 is sharp (sympy)" % (
                    "ok" if identity else "FAIL", "ok" if sharp else "FAIL"))


def _b3_sampled(samples, seed, constant=1 / 12):
    """Brute-force maximisation over σ̃ at random σ: the max ratio to σ⁴ is ``constant`` (1/12)."""
    from scipy.optimize import minimize_scalar

    rng = np.random.default_rng(seed + 64)
    n = max(1, min(samples, 100))
    worst = -math.inf
    for _ in range(n):
        s = float(rng.normal(0, 1) * 10 ** rng.uniform(-2, 2))
        grid = np.linspace(-2 * abs(s), 2 * abs(s), 401)
        vals = grid * s ** 3 - 3 * grid ** 2 * s ** 2
        k = int(np.argmax(vals))
        res = minimize_scalar(lambda t: -(t * s ** 3 - 3 * t ** 2 * s ** 2),
                              bracket=(grid[max(k - 1, 0)], grid[k], grid[min(k + 1, 400)]))
        ratio = -res.fun / s ** 4
        worst = max(worst, ratio)
        if ratio > constant * (1 + 1e-9):
            return False, (f"σ̃σ³ − 3σ̃²σ² reaches {ratio:.6g}·σ⁴ > σ⁴/12 at σ = {s!r}, σ̃ = {res.x!r}")
    return True, no_counterexample(n, f"max over σ̃ of (σ̃σ³ − 3σ̃²σ²)/σ⁴ = {worst:.9f} ≤ 1/12 = "
                                      f"{1 / 12:.9f} (numerical maximisation; the bound is tight)")


def _b3_teeth(seed, constant=1 / 13):
    """Teeth of B3: with 1/13 the maximiser violates it (``constant`` > 1/12: it must not)."""
    rng = np.random.default_rng(seed + 65)
    s = float(rng.normal(0, 1) * 10 ** rng.uniform(-1, 1))
    st = s / 6
    found = st * s ** 3 - 3 * st ** 2 * s ** 2 > s ** 4 * constant
    return found, teeth_detail(found, 1, "σ̃σ³ − 3σ̃²σ² ≤ σ⁴/13", f"σ = {s:.3g}, σ̃ = σ/6")


class CubicSplitBound(Lemma):
    """B3: ``σ̃σ³ − 3σ̃²σ² ≤ σ⁴/12`` (sharp)."""

    name = "Bound B3: σ̃σ³ − 3σ̃²σ² ≤ σ⁴/12"
    source = "Sai, Xu & Zhang 2023, proof of Theorem 1: the bound B3 [derived], used in eqs. (53)-(56) [recon]"
    summary = ("a concave quadratic in σ̃ with maximum σ⁴/12 at σ̃ = σ/6 (slack 3σ²(σ̃ − σ/6)²); it gives "
               "the γ/(12T_c)·(r2/λ²)σ⁴ term of Λ2. True and sharp.")

    def _statement(self):
        from lemmas.base import Statement
        import sympy as sp

        st, s = sp.symbols("sigmatilde sigma")
        return Statement((sp.Contains(st, sp.Reals), sp.Contains(s, sp.Reals)),
                         sp.Le(st * s ** 3 - 3 * st ** 2 * s ** 2, _rational(CUBIC_SPLIT_CONSTANT) * s ** 4),
                         {"slack": 3 * s ** 2 * (st - s / 6) ** 2, "argmax": s / 6},
                         {"sigma_tilde": st, "sigma": s})

    def _obligations(self, samples, seed):
        yield run_obligation("bounds.B3.symbolic.square_and_sharpness", "symbolic", _b3_symbolic)
        yield run_obligation("bounds.B3.sampled.max_over_sigma_tilde", "sampled",
                             lambda: _b3_sampled(samples, seed))
        yield run_obligation("bounds.B3.sampled.teeth_constant_1/13", "sampled", lambda: _b3_teeth(seed))


# -- B4 ------------------------------------------------------------------------------

def _b4_rhs(sigma_tilde, sigma, rho, coefficient=None):
    """B4's right side as a sympy expression, built from :func:`sigma_hat_cubed_coefficients`
    (``coefficient``: a claimed value of the 9/4 instead)."""
    import sympy as sp

    k = {key: _rational(value) for key, value in sigma_hat_cubed_coefficients().items()}
    nine_quarters = k["sigma_tilde4_rho_coefficient"] if coefficient is None else sp.nsimplify(coefficient)
    return ((k["sigma4_constant"] + k["sigma4_rho_coefficient"] * rho ** k["sigma4_rho_power"]) * sigma ** 4
            - (1 - nine_quarters * rho ** k["sigma_tilde4_rho_power"]) * sigma_tilde ** 4)


def _b4_symbolic(coefficient=None):
    """B4 by B3 and Lemma 5 (``coefficient``: the claimed 9/4 of the σ̃⁴ term)."""
    import sympy as sp

    from lemmas.lemma5 import _symbolic_instance

    st, s = sp.symbols("sigma_tilde sigma", real=True)
    rho = sp.Symbol("rho", positive=True)
    lhs = st * (s - st) ** 3
    rhs = _b4_rhs(st, s, rho, coefficient)  # the right side the code uses (constants from B3 and Lemma 5)
    expansion = sp.expand(lhs - (st * s ** 3 - 3 * st ** 2 * s ** 2 + 3 * st ** 3 * s - st ** 4)) == 0
    b3 = s ** 4 / 12 - (st * s ** 3 - 3 * st ** 2 * s ** 2)
    young = sp.Rational(9, 4) * rho ** sp.Rational(4, 3) * st ** 4 \
        + sp.Rational(3, 4) * rho ** -4 * s ** 4 - 3 * st ** 3 * s
    split = sp.expand(rhs - lhs - (b3 + young)) == 0
    b3_ok, _ = _b3_symbolic()
    l5_ok, _ = _symbolic_instance()
    # ρ condition: 1 − (9/4)ρ^{4/3} > 0 ⇔ ρ < (2/3)^{3/2}
    root = sp.solve(sp.Eq(1 - sp.Rational(9, 4) * rho ** sp.Rational(4, 3), 0), rho)
    rho_ok = len(root) == 1 and sp.simplify(root[0] - (sp.Rational(2, 3)) ** sp.Rational(3, 2)) == 0
    ok = all((expansion, split, b3_ok, l5_ok, rho_ok))
    return ok, ("σ̃σ̂³ = σ̃σ³ − 3σ̃²σ² + 3σ̃³σ − σ̃⁴ [%s]; RHS − LHS = [σ⁴/12 − (σ̃σ³ − 3σ̃²σ²)] + "
                "[(9/4)ρ^{4/3}σ̃⁴ + (3/4)ρ^{−4}σ⁴ − 3σ̃³σ] [%s]; first ≥ 0 by B3 [%s], second ≥ 0 by "
                "3σ̃³σ ≤ 3|σ̃|³|σ| and Lemma 5 (3, 1, ρ^{4/3}) [%s]; the −σ̃⁴ coefficient "
                "1 − (9/4)ρ^{4/3} vanishes only at ρ = (2/3)^{3/2} [%s] (positive below)" % tuple(
                    "ok" if v else "FAIL" for v in (expansion, split, b3_ok, l5_ok, rho_ok)))


def _b4_sampled(samples, seed, rhs_of=None):
    """B4 sampled (``rhs_of`` replaces :func:`sigma_hat_cubed_bound_rhs` in tests)."""
    rng = np.random.default_rng(seed + 66)
    st = rng.normal(0, 1, samples) * 10 ** rng.uniform(-2, 2, samples)
    s = rng.normal(0, 1, samples) * 10 ** rng.uniform(-2, 2, samples)
    rho = rng.uniform(0.01, 1.5, samples)  # the inequality itself holds for every ρ > 0
    lhs = st * (s - st) ** 3
    rhs = (sigma_hat_cubed_bound_rhs if rhs_of is None else rhs_of)(st, s, rho)
    scale = st ** 4 + s ** 4 * (1 + rho ** -4)
    bad = lhs > rhs + 1e-12 * scale
    if bad.any():
        k = int(np.argmax(bad))
        return False, f"violation at σ̃ = {st[k]!r}, σ = {s[k]!r}, ρ = {rho[k]!r}"
    return True, no_counterexample(samples, "σ̃σ̂³ ≤ σ⁴/12 + (3/4)ρ^{−4}σ⁴ − (1 − (9/4)ρ^{4/3})σ̃⁴")


def _b4_teeth(samples, seed, drop=True):
    """Teeth of B4: without the Young term it must fail (``drop=False``: the true bound, where it must not)."""
    rng = np.random.default_rng(seed + 67)
    n = max(samples, 50)
    st = rng.normal(0, 1, n)
    s = rng.normal(0, 1, n)
    rho = rng.uniform(0.05, 0.54, n)
    lhs = st * (s - st) ** 3
    wrong = sigma_hat_cubed_bound_rhs(st, s, rho) - (0.75 * rho ** -4 * s ** 4 if drop else 0.0)  # the Young term
    bad = lhs > wrong + 1e-12
    found = bool(bad.any())
    k = int(np.argmax(bad))
    return found, teeth_detail(found, n, "B4 without the (3/4)ρ^{−4}σ⁴ term",
                               f"σ̃ = {st[k]:.3g}, σ = {s[k]:.3g}, ρ = {rho[k]:.3g}" if found else "")


class SigmaHatCubedBound(Lemma):
    """B4: ``σ̃σ̂³ ≤ σ⁴/12 + (3/4)ρ^{−4}σ⁴ − (1 − (9/4)ρ^{4/3})σ̃⁴``."""

    name = "Bound B4: σ̃σ̂³ ≤ σ⁴/12 + (3/4)ρ^{−4}σ⁴ − (1 − (9/4)ρ^{4/3})σ̃⁴"
    source = "Sai, Xu & Zhang 2023, proof of Theorem 1: the bound B4 [derived], used in eqs. (53)-(57) [recon]"
    summary = ("expanding σ̃(σ − σ̃)³ and bounding its pieces with B3 and Lemma 5 (ι1=3, ι2=1, ι3=ρ^{4/3}); "
               "gives the σ⁴/12 and (3/4)ρ^{−4}σ⁴ terms of Λ2 and, for ρ < (2/3)^{3/2}, a negative σ̃⁴ term.")

    def _statement(self):
        from lemmas.base import Statement
        import sympy as sp

        st, s, rho = sp.symbols("sigmatilde sigma rho", real=True)
        rhs = _b4_rhs(st, s, rho)
        return Statement((sp.Gt(rho, 0),), sp.Le(st * (s - st) ** 3, rhs),
                         {"rhs": rhs, "rho_max": sp.Rational(2, 3) ** sp.Rational(3, 2)},
                         {"sigma_tilde": st, "sigma": s, "rho": rho})

    def _obligations(self, samples, seed):
        yield run_obligation("bounds.B4.symbolic.split_B3_lemma5", "symbolic", _b4_symbolic)
        yield run_obligation("bounds.B4.sampled.general", "sampled", lambda: _b4_sampled(samples, seed))
        yield run_obligation("bounds.B4.sampled.teeth_drop_young_term", "sampled",
                             lambda: _b4_teeth(samples, seed))


#: The bound objects.
POWER_BOUND = PowerBound()
SIGMA_HAT_BOUND = SigmaHatBound()
CUBIC_SPLIT_BOUND = CubicSplitBound()
SIGMA_HAT_CUBED_BOUND = SigmaHatCubedBound()

#: All elementary bounds, in the order the proof uses them.
BOUNDS = (POWER_BOUND, SIGMA_HAT_BOUND, CUBIC_SPLIT_BOUND, SIGMA_HAT_CUBED_BOUND)
