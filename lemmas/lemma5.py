"""Lemma 5 (Qian & Lin): a weighted Young inequality.

Source: Qian & Lin (the paper's ref. [42]), as used in Sai, Xu & Zhang 2023,
Sect. 2.1, Lemma 5. For real x, y and ``ι1, ι2, ι3 > 0``:

    |x|^{ι1}|y|^{ι2} ≤ ι1/(ι1+ι2)·ι3|x|^{ι1+ι2} + ι2/(ι1+ι2)·ι3^{−ι1/ι2}|y|^{ι1+ι2}

The proof of Theorem 1 (eq. (57)) uses ``ι1 = 3, ι2 = 1, ι3 = ρ^{4/3}``,
``x = σ̃, y = σ``:  ``|σ̃|³|σ| ≤ (3/4)ρ^{4/3}σ̃⁴ + (1/4)ρ^{−4}σ⁴``, i.e. the
proof's ``3σ̃³σ ≤ (9/4)ρ^{4/3}σ̃⁴ + (3/4)ρ^{−4}σ⁴`` (checked: the constants
are right).

Symbolic obligations: the general case is weighted AM–GM
``A^w B^{1−w} ≤ wA + (1−w)B`` with ``A = ι3|x|^s``, ``B = ι3^{−ι1/ι2}|y|^s``,
``s = ι1 + ι2``, ``w = ι1/s`` (the product identity and the convexity of
``wt + 1 − w − t^w`` are checked by sympy); the instance is proved by the
explicit factorisation ``3u⁴ + v⁴ − 4u³v = (u − v)²(2u² + (u + v)²)``.
"""

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from lemmas.base import Lemma, no_counterexample, run_obligation, teeth_detail

__all__ = [
    "young_qian_lin_rhs",
    "YoungInstance",
    "PROOF_INSTANCE",
    "Lemma5",
    "LEMMA5",
]


@dataclass(frozen=True)
class YoungInstance:
    """Lemma 5 at ``ι1, ι2`` and ``ι3 = ρ^{rho_power}``, both sides multiplied by ``scale``.

    ``scale·|x|^{ι1}|y|^{ι2} ≤ x_coefficient·ρ^{x_rho_power}|x|^{ι1+ι2}
    + y_coefficient·ρ^{y_rho_power}|y|^{ι1+ι2}`` with the weights of Lemma 5
    (Sai, Xu & Zhang 2023, Lemma 5; Qian & Lin, ref. [42]), all exact.

    Parameters
    ----------
    iota1, iota2 : fractions.Fraction
        ι1, ι2 > 0.
    rho_power : fractions.Fraction
        ι3 = ρ^{rho_power}.
    scale : fractions.Fraction
        The factor of the left side in the proof.
    """

    iota1: Fraction
    iota2: Fraction
    rho_power: Fraction
    scale: Fraction

    @property
    def x_coefficient(self):
        """``scale · ι1/(ι1+ι2)``, the weight of ``|x|^{ι1+ι2}`` (exact)."""
        return self.scale * self.iota1 / (self.iota1 + self.iota2)

    @property
    def x_rho_power(self):
        """The power of ρ in the x term: ``ι3 = ρ^{rho_power}``."""
        return self.rho_power

    @property
    def y_coefficient(self):
        """``scale · ι2/(ι1+ι2)``, the weight of ``|y|^{ι1+ι2}`` (exact)."""
        return self.scale * self.iota2 / (self.iota1 + self.iota2)

    @property
    def y_rho_power(self):
        """The power of ρ in the y term: ``ι3^{−ι1/ι2} = ρ^{−rho_power·ι1/ι2}``."""
        return -self.rho_power * self.iota1 / self.iota2


#: The proof's instance (eq. (57)): ι1 = 3, ι2 = 1, ι3 = ρ^{4/3}, times 3, i.e.
#: ``3σ̃³σ ≤ (9/4)ρ^{4/3}σ̃⁴ + (3/4)ρ^{−4}σ⁴`` — the 9/4 (hence the 9/2 of β) and
#: the (3/4)ρ^{−4} of Λ2.
PROOF_INSTANCE = YoungInstance(iota1=Fraction(3), iota2=Fraction(1), rho_power=Fraction(4, 3), scale=Fraction(3))


def young_qian_lin_rhs(x, y, iota1, iota2, iota3):
    """Right side of Lemma 5.

    Sai, Xu & Zhang 2023, Lemma 5 (Qian & Lin, ref. [42]):
    ``ι1/(ι1+ι2)·ι3|x|^{ι1+ι2} + ι2/(ι1+ι2)·ι3^{−ι1/ι2}|y|^{ι1+ι2}``.

    Parameters
    ----------
    x, y : float or ndarray
        Real variables.
    iota1, iota2, iota3 : float
        Positive constants ι1, ι2, ι3.

    Returns
    -------
    float or ndarray
        The bound on ``|x|^{ι1}|y|^{ι2}``.
    """
    s = iota1 + iota2
    return (iota1 / s * iota3 * np.abs(x) ** s
            + iota2 / s * iota3 ** (-iota1 / iota2) * np.abs(y) ** s)


def _symbolic_general(weight=None):
    """Symbolic: weighted AM–GM and the product identity, general ι (``weight(ι1, ι2)``: the claimed w)."""
    import sympy as sp

    i1, i2, i3, a, b, t, c = sp.symbols("iota1 iota2 iota3 a b t c", positive=True)  # a=|x|, b=|y|
    s = i1 + i2
    w = i1 / s if weight is None else weight(i1, i2)
    A = i3 * a ** s
    B = i3 ** (-i1 / i2) * b ** s
    prod = sp.simplify(sp.powsimp(sp.expand_power_base(A ** w * B ** (1 - w), force=True), force=True)
                       - a ** i1 * b ** i2) == 0
    rhs_ok = sp.simplify(w * A + (1 - w) * B
                         - (i1 / s * i3 * a ** s + i2 / s * i3 ** (-i1 / i2) * b ** s)) == 0
    # weighted AM–GM: f(t) = w t + 1 − w − t^w ≥ 0 for t > 0, 0 < w < 1 (w = 1/(1 + c))
    ww = 1 / (1 + c)
    f = ww * t + 1 - ww - t ** ww
    f1 = sp.simplify(f.subs(t, 1)) == 0
    d1 = sp.simplify(sp.diff(f, t).subs(t, 1)) == 0
    convex = bool(sp.simplify(sp.diff(f, t, 2)).is_positive)
    # homogeneity: wA + (1−w)B − A^wB^{1−w} = B·f(A/B)
    # (generic positive A, B and weight w = 1/(1+c) ∈ (0, 1); here w = ι1/s, c = ι2/ι1)
    Ag, Bg = sp.symbols("A B", positive=True)
    hom = sp.simplify(sp.powsimp(sp.expand_power_base(
        (ww * Ag + (1 - ww) * Bg - Ag ** ww * Bg ** (1 - ww)) - Bg * f.subs(t, Ag / Bg), force=True),
        force=True)) == 0 and sp.simplify(ww.subs(c, i2 / i1) - w) == 0
    ok = all((prod, rhs_ok, f1, d1, convex, hom))
    return ok, ("with s = ι1+ι2, w = ι1/s, A = ι3|x|^s, B = ι3^{−ι1/ι2}|y|^s: A^wB^{1−w} = "
                "|x|^{ι1}|y|^{ι2} [%s] and wA+(1−w)B is the stated right side [%s]; "
                "wA+(1−w)B − A^wB^{1−w} = B·f(A/B) [%s] with f(t) = wt+1−w−t^w, f(1) = 0 [%s], "
                "f'(1) = 0 [%s], f'' > 0 [%s] (convex, so f ≥ 0) (sympy, positive symbols; "
                "x = 0 or y = 0 trivial)" % tuple(
                    "ok" if v else "FAIL" for v in (prod, rhs_ok, hom, f1, d1, convex)))


def _symbolic_instance(coefficient=None):
    """Symbolic: ι1=3, ι2=1, ι3=ρ^{4/3}: 3|σ̃|³|σ| ≤ (9/4)ρ^{4/3}σ̃⁴ + (3/4)ρ^{−4}σ⁴ by SOS
    (``coefficient``: the claimed 9/4)."""
    import sympy as sp

    def exact(value):
        """A fraction as a sympy Rational."""
        return sp.Rational(value.numerator, value.denominator)

    inst = PROOF_INSTANCE
    rho, a, b, u, v = sp.symbols("rho a b u v", positive=True)  # a = |σ̃|, b = |σ|
    i1, i2 = exact(inst.iota1), exact(inst.iota2)
    iota3 = rho ** exact(inst.rho_power)
    # the general right side of Lemma 5 at (ι1, ι2, ι3), times the scale, equals the coefficients the code uses
    lemma = exact(inst.scale) * (i1 / (i1 + i2) * iota3 * a ** (i1 + i2)
                                 + i2 / (i1 + i2) * iota3 ** (-i1 / i2) * b ** (i1 + i2))
    nine_quarters = exact(inst.x_coefficient) if coefficient is None else sp.nsimplify(coefficient)
    proof_form = (nine_quarters * rho ** exact(inst.x_rho_power) * a ** 4
                  + exact(inst.y_coefficient) * rho ** exact(inst.y_rho_power) * b ** 4)
    const_ok = (sp.simplify(lemma - proof_form) == 0 and (inst.iota1, inst.iota2, inst.rho_power, inst.scale)
                == (3, 1, Fraction(4, 3), 3))
    # difference with a = r^{−1/4}u, b = r^{3/4}v (r = ρ^{4/3}): (3/4)(u−v)²(2u² + (u+v)²)
    r = iota3
    diff = proof_form - 3 * a ** 3 * b
    sub = sp.simplify(sp.powsimp(sp.expand_power_base(
        diff.subs({a: r ** sp.Rational(-1, 4) * u, b: r ** sp.Rational(3, 4) * v}), force=True),
        force=True))
    sos = sp.Rational(3, 4) * (u - v) ** 2 * (2 * u ** 2 + (u + v) ** 2)
    sos_ok = sp.expand(sub - sos) == 0
    ok = const_ok and sos_ok
    return ok, ("ι1=3, ι2=1, ι3=ρ^{4/3} (ι3^{−3} = ρ^{−4}): 3×Lemma 5 is exactly "
                "3|σ̃|³|σ| ≤ (9/4)ρ^{4/3}σ̃⁴ + (3/4)ρ^{−4}σ⁴ [%s]; with u = ρ^{1/3}|σ̃|, v = ρ^{−1}|σ| the "
                "difference is (3/4)(u−v)²(2u²+(u+v)²) ≥ 0 [%s] (sympy expand; equality iff u = v)"
                % ("ok" if const_ok else "FAIL", "ok" if sos_ok else "FAIL"))


def _draw(rng, n):
    """Random variables and constants for Lemma 5."""
    x = rng.normal(0, 1, n) * 10 ** rng.uniform(-2, 2, n)
    y = rng.normal(0, 1, n) * 10 ** rng.uniform(-2, 2, n)
    i1 = 10 ** rng.uniform(-1, 1, n)
    i2 = 10 ** rng.uniform(-1, 1, n)
    i3 = 10 ** rng.uniform(-1, 1, n)
    return x, y, i1, i2, i3


def _sampled_general(samples, seed, rhs_of=None):
    """Sampled: Lemma 5 for random x, y, ι (ratios near equality included; ``rhs_of`` replaces
    :func:`young_qian_lin_rhs` in tests)."""
    rng = np.random.default_rng(seed + 50)
    x, y, i1, i2, i3 = _draw(rng, samples)
    # half of the samples on the equality curve |y|^s = ι3^{1+ι1/ι2}|x|^s (scaled slightly)
    half = samples // 2
    s = i1 + i2
    y[:half] = np.abs(x[:half]) * i3[:half] ** ((1 + i1[:half] / i2[:half]) / s[:half]) \
        * (1 + rng.uniform(-1e-3, 1e-3, half))
    lhs = np.abs(x) ** i1 * np.abs(y) ** i2
    rhs = (young_qian_lin_rhs if rhs_of is None else rhs_of)(x, y, i1, i2, i3)
    bad = lhs > rhs * (1 + 1e-12)
    if bad.any():
        k = int(np.argmax(bad))
        return False, (f"violation at x={x[k]!r}, y={y[k]!r}, ι=({i1[k]!r}, {i2[k]!r}, {i3[k]!r})")
    return True, no_counterexample(samples, "|x|^{ι1}|y|^{ι2} ≤ Lemma 5's right side (half the "
                                            "samples within 1e-3 of the equality curve)")


def _teeth_swapped_weights(samples, seed, swapped=True):
    """Teeth: with the weights ι1/s and ι2/s swapped the search must find a violation (``swapped=False``:
    the true statement, where it must not)."""
    rng = np.random.default_rng(seed + 51)
    x, y, i1, i2, i3 = _draw(rng, max(samples, 50))
    s = i1 + i2
    # half of the samples near the equality curve, where a wrong weight shows first
    half = len(x) // 2
    y[:half] = np.abs(x[:half]) * i3[:half] ** ((1 + i1[:half] / i2[:half]) / s[:half]) \
        * np.exp(rng.uniform(-0.5, 0.5, half))
    w1, w2 = (i2 / s, i1 / s) if swapped else (i1 / s, i2 / s)
    wrong = w1 * i3 * np.abs(x) ** s + w2 * i3 ** (-i1 / i2) * np.abs(y) ** s
    lhs = np.abs(x) ** i1 * np.abs(y) ** i2
    bad = lhs > wrong * (1 + 1e-9)
    if bad.any():
        k = int(np.argmax(bad))
        return True, teeth_detail(True, len(x), "Lemma 5 with the weights swapped",
                                  f"x={x[k]:.3g}, y={y[k]:.3g}, ι=({i1[k]:.3g}, {i2[k]:.3g}, {i3[k]:.3g})")
    return False, teeth_detail(False, len(x), "Lemma 5 with the weights swapped", "")


class Lemma5(Lemma):
    """Lemma 5 of Sai, Xu & Zhang 2023 (Qian & Lin's weighted Young inequality)."""

    name = "Lemma 5"
    source = "Qian & Lin, ref. [42]; Sai, Xu & Zhang 2023, Lemma 5"
    summary = ("|x|^{ι1}|y|^{ι2} ≤ ι1/(ι1+ι2)·ι3|x|^{ι1+ι2} + ι2/(ι1+ι2)·ι3^{−ι1/ι2}|y|^{ι1+ι2} for "
               "ι1, ι2, ι3 > 0 (weighted AM–GM); with ι1=3, ι2=1, ι3=ρ^{4/3} it bounds the 3σ̃³σ "
               "cross term of eq. (57).")

    def _statement(self):
        from lemmas.base import Statement
        import sympy as sp

        x, y, i1, i2, i3 = sp.symbols("x y iota1 iota2 iota3", real=True)
        s = i1 + i2
        rhs = i1 / s * i3 * sp.Abs(x) ** s + i2 / s * i3 ** (-i1 / i2) * sp.Abs(y) ** s
        hyps = (sp.Gt(i1, 0), sp.Gt(i2, 0), sp.Gt(i3, 0))
        concl = sp.Le(sp.Abs(x) ** i1 * sp.Abs(y) ** i2, rhs)
        derived = {"rhs": rhs, "weight_x": i1 / s, "weight_y": i2 / s}
        params = {"x": x, "y": y, "iota1": i1, "iota2": i2, "iota3": i3}
        return Statement(hyps, concl, derived, params)

    def _obligations(self, samples, seed):
        yield run_obligation("lemma5.symbolic.weighted_am_gm", "symbolic", _symbolic_general)
        yield run_obligation("lemma5.symbolic.instance_3_1_rho43", "symbolic", _symbolic_instance)
        yield run_obligation("lemma5.sampled.general", "sampled", lambda: _sampled_general(samples, seed))
        yield run_obligation("lemma5.sampled.teeth_swapped_weights", "sampled",
                             lambda: _teeth_swapped_weights(samples, seed))


#: The Lemma 5 object.
LEMMA5 = Lemma5()
