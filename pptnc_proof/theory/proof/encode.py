"""Exact polynomial encoding of sympy inequalities for SMT solvers (z3, cvc5) over the reals.

A proof obligation ``hypotheses ⇒ lhs ≤ rhs`` is checked by asking a solver
for a model of ``hypotheses ∧ definitions ∧ ¬(lhs ≤ rhs)``: *unsat* means the
implication holds for every real assignment, *sat* gives a candidate
counterexample (replayed before it is believed, :mod:`.solver`), *unknown*
means the solver gave up (never reported as proved).

Every non-polynomial construct is replaced by auxiliary variables with
polynomial definitions, so that the solver's nonlinear real arithmetic
(NRA) decides the obligation exactly:

* ``B^{p/q}`` (rational exponent) — an auxiliary ``r ≥ 0`` with ``r^q = B``
  and the domain condition ``B ≥ 0``, then ``r^p`` (``1/r^{|p|}`` with
  ``r > 0`` for ``p < 0``). One auxiliary per (base, q), shared by every
  power of that base: ``|e1|^{1/2} = u`` and ``|e1|^{3/2} = u³``. Constants
  such as ``2^{3/4}`` become algebraic numbers (``t ≥ 0, t⁴ = 8``).
* ``|x|``, ``sign(x)``, ``min``, ``max`` — if-then-else terms (the solver
  splits the cases).
* ``tanh(y)`` — an auxiliary ``T`` with the *relaxation* ``−1 < T < 1``,
  ``sign T = sign y`` and ``|T| < |y|`` for ``y ≠ 0`` (true of tanh). A proof
  under the relaxation is a proof (the true tanh is one of the allowed
  values); a model under it is only a candidate until replayed with the true
  function. :attr:`Encoding.relaxed` records that a relaxation was used.
* negative integer powers — division, with the domain condition ``B ≠ 0``.

Anything else (``exp``, ``DiracDelta``, floats that are not exact, …)
raises :class:`EncodingError`, and the obligation is reported ``unknown``.

Numbers are exact: sympy rationals become solver rationals; the scenario's
floating-point parameters are passed in as the exact binary fractions the
program holds.
"""

from dataclasses import dataclass, field
from fractions import Fraction

import sympy as sp

__all__ = ["EncodingError", "Encoding", "Encoder", "backend"]


class EncodingError(ValueError):
    """An expression the exact polynomial encoding cannot represent."""


def backend(name):
    """The solver module for a solver name.

    Parameters
    ----------
    name : {"z3", "cvc5"}

    Returns
    -------
    module
        ``z3`` or ``cvc5.pythonic`` (both expose the same z3py-style API).
    """
    if name == "z3":
        import z3

        return z3
    if name == "cvc5":
        import cvc5.pythonic as cvc5_pythonic

        return cvc5_pythonic
    raise ValueError(f"unknown solver {name!r}")


@dataclass
class Encoding:
    """The solver-side form of one query.

    Attributes
    ----------
    variables : dict
        sympy symbol → solver variable, for the symbols of the statement.
    constraints : list
        Definitions of auxiliaries and domain conditions.
    relaxed : bool
        A ``tanh`` relaxation was used (models must be replayed).
    auxiliaries : list of str
        One line per auxiliary, for the explanation.
    """

    variables: dict = field(default_factory=dict)
    constraints: list = field(default_factory=list)
    relaxed: bool = False
    auxiliaries: list = field(default_factory=list)


def _exact_arb(value):
    """The exact rational value of an exact (radius-0) arb, e.g. a ball's lower end."""
    man, exp = value.man_exp()
    return Fraction(int(man)) * (Fraction(2) ** int(exp))


class Encoder:
    """Translate sympy expressions and relations into one solver's terms (see the module docstring).

    Parameters
    ----------
    solver : {"z3", "cvc5"}
        Which solver's term language to build.
    """

    def __init__(self, solver="z3"):
        self.solver = solver
        self.b = backend(solver)
        self.encoding = Encoding()
        self._roots = {}
        self._tanh = {}
        self._names = set()

    # ---------------------------------------------------------------- variables

    def _fresh(self, stem):
        """A fresh solver variable name."""
        name = stem
        index = 0
        while name in self._names:
            index += 1
            name = f"{stem}#{index}"
        self._names.add(name)
        return name

    def var(self, symbol):
        """The solver variable of a sympy symbol (created once, with its sign assumptions).

        Parameters
        ----------
        symbol : sympy.Symbol

        Returns
        -------
        solver term
        """
        if symbol not in self.encoding.variables:
            v = self.b.Real(self._fresh(str(symbol)))
            self.encoding.variables[symbol] = v
            if symbol.is_positive:
                self.encoding.constraints.append(v > 0)
            elif symbol.is_nonnegative:
                self.encoding.constraints.append(v >= 0)
            elif symbol.is_negative:
                self.encoding.constraints.append(v < 0)
        return self.encoding.variables[symbol]

    def _number(self, value):
        """An exact solver rational."""
        frac = Fraction(int(value.p), int(value.q)) if isinstance(value, sp.Rational) else Fraction(value)
        if frac.denominator == 1:
            return self.b.RealVal(frac.numerator)
        return self.b.Q(frac.numerator, frac.denominator)

    # ---------------------------------------------------------------- terms

    def expr(self, e):
        """Encode a real-valued sympy expression.

        Parameters
        ----------
        e : sympy.Expr

        Returns
        -------
        solver term

        Raises
        ------
        EncodingError
            For constructs outside the encoding.
        """
        e = sp.sympify(e)
        if isinstance(e, sp.Symbol):
            return self.var(e)
        if isinstance(e, sp.Rational):
            return self._number(e)
        if isinstance(e, sp.Float):
            return self._number(Fraction(float(e)))
        if isinstance(e, sp.Add):
            out = None
            for arg in e.args:
                term = self.expr(arg)
                out = term if out is None else out + term
            return out
        if isinstance(e, sp.Mul):
            num, den = None, None
            for arg in e.args:
                base, exponent = arg.as_base_exp()
                if exponent.is_Integer and exponent < 0:  # a denominator
                    term = self._power(base, -exponent)
                    self.encoding.constraints.append(term != 0)
                    den = term if den is None else den * term
                else:
                    term = self.expr(arg)
                    num = term if num is None else num * term
            num = self._number(sp.Integer(1)) if num is None else num
            return num if den is None else num / den
        if isinstance(e, sp.Pow):
            return self._pow(e.base, e.exp)
        if isinstance(e, sp.Abs):
            x = self.expr(e.args[0])
            return self.b.If(x >= 0, x, -x)
        if isinstance(e, sp.sign):
            x = self.expr(e.args[0])
            one, zero = self._number(sp.Integer(1)), self._number(sp.Integer(0))
            return self.b.If(x > 0, one, self.b.If(x < 0, -one, zero))
        if isinstance(e, (sp.Min, sp.Max)):
            terms = [self.expr(arg) for arg in e.args]
            out = terms[0]
            for term in terms[1:]:
                out = self.b.If(out <= term, out, term) if isinstance(e, sp.Min) else self.b.If(out >= term, out, term)
            return out
        if isinstance(e, sp.tanh):
            return self._tanh_of(e.args[0])
        raise EncodingError(f"cannot encode {type(e).__name__}: {sp.sstr(e)[:120]}")

    def _power(self, base, n):
        """``base**n`` for a positive integer n, as repeated products."""
        x = self.expr(base)
        out = x
        for _ in range(int(n) - 1):
            out = out * x
        return out

    def _pow(self, base, exponent):
        """Integer and rational powers (rational ones through a shared root auxiliary)."""
        if exponent.is_Integer:
            n = int(exponent)
            if n == 0:
                return self._number(sp.Integer(1))
            if n > 0:
                return self._power(base, n)
            den = self._power(base, -n)
            self.encoding.constraints.append(den != 0)
            return self._number(sp.Integer(1)) / den
        if isinstance(exponent, sp.Rational):
            p, q = int(exponent.p), int(exponent.q)
            root = self._root(base, q)
            if p > 0:
                out = root
                for _ in range(p - 1):
                    out = out * root
                return out
            self.encoding.constraints.append(root > 0)
            out = root
            for _ in range(-p - 1):
                out = out * root
            return self._number(sp.Integer(1)) / out
        raise EncodingError(f"cannot encode the power {sp.sstr(base)}**({sp.sstr(exponent)})")

    def _root(self, base, q):
        """The auxiliary ``r ≥ 0`` with ``r^q = base`` (domain ``base ≥ 0``), shared per (base, q)."""
        key = (sp.sympify(base), q)
        if key not in self._roots:
            B = self.expr(base)
            r = self.b.Real(self._fresh(f"root{q}({sp.sstr(base)[:40]})"))
            power = r
            for _ in range(q - 1):
                power = power * r
            self.encoding.constraints += [r >= 0, B >= 0, power == B]
            self.encoding.auxiliaries.append(f"r ≥ 0 with r^{q} = {sp.sstr(base)} (so r = ({sp.sstr(base)})^(1/{q}))")
            self._roots[key] = r
        return self._roots[key]

    def _tanh_of(self, argument):
        """The relaxed ``tanh``: ``−1 < T < 1``, ``sign T = sign y``, ``|T| < |y|`` for ``y ≠ 0``.

        For a rational argument (``tanh 1`` in Δ̄) the relaxation is the tight
        rational enclosure of an arb ball instead.
        """
        key = sp.sympify(argument)
        if key not in self._tanh and isinstance(key, sp.Rational):
            from flint import arb

            from lemmas.base import arb_precision

            with arb_precision(128):
                ball = (arb(int(key.p)) / arb(int(key.q))).tanh()
                lo, hi = (_exact_arb(ball.lower()), _exact_arb(ball.upper()))
            T = self.b.Real(self._fresh(f"tanh({key})"))
            self.encoding.constraints += [T >= self._number(lo), T <= self._number(hi)]
            self.encoding.relaxed = True
            self.encoding.auxiliaries.append(f"T = tanh({key}) enclosed in [{float(lo)!r}, {float(hi)!r}] (arb)")
            self._tanh[key] = T
        if key not in self._tanh:
            y = self.expr(argument)
            T = self.b.Real(self._fresh(f"tanh({sp.sstr(argument)[:40]})"))
            zero = self._number(sp.Integer(0))
            one = self._number(sp.Integer(1))
            self.encoding.constraints += [
                T > -one, T < one,
                self.b.Implies(y > zero, self.b.And(T > zero, T < y)),
                self.b.Implies(y < zero, self.b.And(T < zero, T > y)),
                self.b.Implies(y == zero, T == zero),
            ]
            self.encoding.relaxed = True
            self.encoding.auxiliaries.append(
                f"T = tanh({sp.sstr(argument)}) relaxed to -1 < T < 1, sign T = sign y, |T| < |y|")
            self._tanh[key] = T
        return self._tanh[key]

    # ---------------------------------------------------------------- relations

    def rel(self, r):
        """Encode a sympy relation or boolean combination.

        Parameters
        ----------
        r : sympy.Basic
            ``Le``, ``Lt``, ``Ge``, ``Gt``, ``Eq``, ``Ne``, ``And``, ``Or``,
            ``Not`` or a boolean constant.

        Returns
        -------
        solver boolean term
        """
        if r is sp.true or r is True:
            return self.b.BoolVal(True)
        if r is sp.false or r is False:
            return self.b.BoolVal(False)
        if isinstance(r, sp.And):
            return self.b.And(*[self.rel(a) for a in r.args])
        if isinstance(r, sp.Or):
            return self.b.Or(*[self.rel(a) for a in r.args])
        if isinstance(r, sp.Not):
            return self.b.Not(self.rel(r.args[0]))
        ops = {sp.LessThan: lambda a, b: a <= b, sp.StrictLessThan: lambda a, b: a < b,
               sp.GreaterThan: lambda a, b: a >= b, sp.StrictGreaterThan: lambda a, b: a > b,
               sp.Equality: lambda a, b: a == b, sp.Unequality: lambda a, b: a != b}
        for kind, op in ops.items():
            if isinstance(r, kind):
                return op(self.expr(r.lhs), self.expr(r.rhs))
        raise EncodingError(f"cannot encode the relation {sp.sstr(r)[:120]}")
