"""Safe expressions in ``t`` (references, disturbances): parsed, bounded, differentiated, checked over a run.

Expressions from parameter files are parsed with Python's :mod:`ast` and
translated node by node into a small expression tree (:class:`TimeExpression`);
nothing is ever passed to ``eval``. Only numbers, the variable ``t``, the
constants ``pi`` and ``E``, the operators ``+ - * / **`` (``^`` is ``**``) and
the one-argument functions of :data:`ALLOWED_FUNCTIONS` are accepted.

Hostile input is bounded **before** anything is evaluated: the text length
(:data:`MAX_LENGTH`), the number of nodes (:data:`MAX_NODES`) and the nesting
depth (:data:`MAX_DEPTH`; flat chains such as ``t+1+1+…`` and runs of unary
signs do not nest), the size of exact constants (``10**10**10`` is folded in
floating point and overflows at once instead of computing a ten-billion-digit
integer), and the size of the derivatives (:data:`MAX_DERIVATIVE_NODES`).
Constants are folded exactly where they are rational (``7/20`` stays 7/20),
so ``1/0`` is caught when the file is read.

Differentiation is symbolic, on the tree (the simulator needs ``ẏ_d`` and
``ÿ_d``), with the usual rules. ``abs``, ``sign`` and ``Heaviside`` are
piecewise: their derivatives are taken away from the points where they jump
or kink — ``d|u|/dt = sign(u) u̇``, ``d sign(u)/dt = dH(u)/dt = 0`` — and a
Dirac impulse at a jump is *not* represented; :attr:`TimeExpression.notes`
says so, and the commands print it.

:func:`check_over_run` evaluates an expression and its derivatives on the
run's time grid before a simulation: a domain error (``asin(2 + t)``,
``log(t - 1)``), an overflow (``exp(exp(t))``) or a pole (``tan(t)`` when the
run crosses π/2: a denominator that changes sign between two instants) is an
:class:`~pptnc_proof.errors.InputError` naming the key, the expression and the
first time it fails.

:func:`parse_time_expression` returns the same expression as sympy (imported
only then), for display and symbolic work; the numerics never need sympy.
"""

import ast
import math
from fractions import Fraction

from pptnc_proof.errors import InputError

__all__ = [
    "ALLOWED_FUNCTIONS",
    "MAX_LENGTH",
    "MAX_NODES",
    "MAX_DEPTH",
    "MAX_DERIVATIVE_NODES",
    "PIECEWISE_NOTE",
    "TimeExpression",
    "parse_expression",
    "parse_time_expression",
    "time_symbol",
    "check_over_run",
]

#: Function names accepted in expressions, mapped to sympy attribute names (all take one argument).
ALLOWED_FUNCTIONS = {
    "sin": "sin", "cos": "cos", "tan": "tan", "exp": "exp", "log": "log",
    "sqrt": "sqrt", "tanh": "tanh", "sinh": "sinh", "cosh": "cosh",
    "atan": "atan", "asin": "asin", "acos": "acos", "abs": "Abs",
    "Abs": "Abs", "sign": "sign", "Heaviside": "Heaviside",
}
#: Longest expression text (characters).
MAX_LENGTH = 2000
#: Most nodes of a parsed expression.
MAX_NODES = 600
#: Deepest nesting of a parsed expression (parentheses, calls, powers).
MAX_DEPTH = 60
#: Most nodes of a derivative (first or second).
MAX_DERIVATIVE_NODES = 30_000
#: What is said when a derivative passes through abs, sign or Heaviside.
PIECEWISE_NOTE = ("its derivatives through abs/sign/Heaviside are taken away from their kinks and jumps "
                  "(d|u|/dt = sign(u) du/dt, d sign(u)/dt = d Heaviside(u)/dt = 0); an impulse at a jump "
                  "is not represented")

_CONSTANTS = {"pi": math.pi, "E": math.e, "e": math.e}
_SYMBOLS = {"pi": "pi", "E": "E", "e": "E"}  # kept symbolic (exact in sympy), evaluated as floats
_PIECEWISE = ("Abs", "sign", "Heaviside")
_MAX_EXACT_BITS = 4096
_WORK = 20_000_000  # most (node x time) evaluations of check_over_run
_ZERO, _ONE = Fraction(0), Fraction(1)


# ---------------------------------------------------------------- the tree
#
# A node is a tuple: ("const", value) with value a Fraction or a float;
# ("sym", "pi" | "E") for the named constants (not folded, so that sympy
# keeps them exact); ("t",); ("add", terms); ("mul", factors) with the
# constant factor first; ("pow", base, exponent); ("call", name, argument)
# with name a sympy name.


def _const(value):
    """A constant node (a finite Fraction or float)."""
    if isinstance(value, float) and not math.isfinite(value):
        raise OverflowError("a constant is not finite")
    return ("const", value)


_T = ("t",)


def _is_const(node, value=None):
    """Whether ``node`` is a constant (equal to ``value`` when given)."""
    return node[0] == "const" and (value is None or node[1] == value)


def _fold(op, a, b):
    """``a op b`` for two constants: exact for Fractions, floats otherwise; raises on overflow/zero division."""
    if op == "add":
        result = a + b
    elif op == "mul":
        result = a * b
    else:  # pow
        result = _power(a, b)
    if isinstance(result, float) and not math.isfinite(result):
        raise OverflowError("a constant overflows")
    return result


def _power(a, b):
    """``a ** b`` of two constants without computing huge exact numbers."""
    if isinstance(b, Fraction) and b.denominator == 1 and isinstance(a, Fraction):
        e = b.numerator
        if a == 0 and e < 0:
            raise ZeroDivisionError("0 to a negative power")
        bits = max(a.numerator.bit_length(), a.denominator.bit_length(), 1)
        if abs(e) * bits <= _MAX_EXACT_BITS:
            return a ** e
    x, y = float(a), float(b)
    if x == 0 and y < 0:
        raise ZeroDivisionError("0 to a negative power")
    if x < 0 and not float(y).is_integer():
        raise ValueError("a negative number to a fractional power")
    try:
        return math.pow(x, y)
    except OverflowError:
        raise OverflowError("a constant overflows") from None


def _add(terms):
    """A sum, flattened, with its constants folded and zeros dropped."""
    flat, constant = [], _ZERO
    for term in terms:
        for item in (term[1] if term[0] == "add" else (term,)):
            if item[0] == "const":
                constant = _fold("add", constant, item[1])
            else:
                flat.append(item)
    if constant != 0 or not flat:
        flat.insert(0, _const(constant))
    return flat[0] if len(flat) == 1 else ("add", tuple(flat))


def _mul(factors):
    """A product, flattened, with its constant first, ones dropped, zero absorbing."""
    flat, constant = [], _ONE
    for factor in factors:
        for item in (factor[1] if factor[0] == "mul" else (factor,)):
            if item[0] == "const":
                constant = _fold("mul", constant, item[1])
            else:
                flat.append(item)
    if constant == 0:
        return _const(_ZERO)
    if constant != 1 or not flat:
        flat.insert(0, _const(constant))
    return flat[0] if len(flat) == 1 else ("mul", tuple(flat))


def _pow(base, exponent):
    """``base ** exponent``, folded when both are constants."""
    if _is_const(exponent, 0):
        return _const(_ONE)
    if _is_const(exponent, 1):
        return base
    if base[0] == "const" and exponent[0] == "const":
        return _const(_fold("pow", base[1], exponent[1]))
    return ("pow", base, exponent)


def _neg(node):
    """``-node``."""
    return _mul([_const(Fraction(-1)), node])


def _call(name, argument):
    """A function of one argument (folded for constant arguments of the smooth functions)."""
    return ("call", name, argument)


def _has_t(node):
    """Whether the tree depends on t (iterative)."""
    stack = [node]
    while stack:
        item = stack.pop()
        if item[0] == "t":
            return True
        if item[0] in ("add", "mul"):
            stack.extend(item[1])
        elif item[0] == "pow":
            stack.extend((item[1], item[2]))
        elif item[0] == "call":
            stack.append(item[2])
    return False


def _size(node):
    """Number of nodes of a tree (iterative)."""
    count, stack = 0, [node]
    while stack:
        item = stack.pop()
        count += 1
        if item[0] in ("add", "mul"):
            stack.extend(item[1])
        elif item[0] == "pow":
            stack.extend((item[1], item[2]))
        elif item[0] == "call":
            stack.append(item[2])
    return count


# ---------------------------------------------------------------- derivatives

_DERIVATIVE_RULES = {
    # name: outer derivative f'(u) as a function of the argument node u
    "sin": lambda u: _call("cos", u),
    "cos": lambda u: _neg(_call("sin", u)),
    "tan": lambda u: _add([_const(_ONE), _pow(_call("tan", u), _const(Fraction(2)))]),
    "exp": lambda u: _call("exp", u),
    "log": lambda u: _pow(u, _const(Fraction(-1))),
    "sqrt": lambda u: _mul([_const(Fraction(1, 2)), _pow(_call("sqrt", u), _const(Fraction(-1)))]),
    "tanh": lambda u: _add([_const(_ONE), _neg(_pow(_call("tanh", u), _const(Fraction(2))))]),
    "sinh": lambda u: _call("cosh", u),
    "cosh": lambda u: _call("sinh", u),
    "atan": lambda u: _pow(_add([_const(_ONE), _pow(u, _const(Fraction(2)))]), _const(Fraction(-1))),
    "asin": lambda u: _pow(_add([_const(_ONE), _neg(_pow(u, _const(Fraction(2))))]), _const(Fraction(-1, 2))),
    "acos": lambda u: _neg(_pow(_add([_const(_ONE), _neg(_pow(u, _const(Fraction(2))))]),
                                _const(Fraction(-1, 2)))),
    "Abs": lambda u: _call("sign", u),
    "sign": lambda u: _const(_ZERO),
    "Heaviside": lambda u: _const(_ZERO),
}


class _TooLarge(Exception):
    """A derivative outgrew its node budget."""


def _diff(node, notes, budget):
    """d node / dt (recursive over a depth-bounded tree); piecewise functions add a note.

    ``budget`` is a one-element list: the nodes the derivative may still
    create; the product rule charges ``len(factors)²`` and overrunning it
    raises ``_TooLarge`` before the tree grows further.
    """
    budget[0] -= 1
    if budget[0] < 0:
        raise _TooLarge
    kind = node[0]
    if kind in ("const", "sym"):
        return _const(_ZERO)
    if kind == "t":
        return _const(_ONE)
    if kind == "add":
        return _add([_diff(term, notes, budget) for term in node[1]])
    if kind == "mul":
        factors = node[1]
        budget[0] -= len(factors) ** 2
        if budget[0] < 0:
            raise _TooLarge
        terms = []
        for i, factor in enumerate(factors):
            d = _diff(factor, notes, budget)
            if not _is_const(d, 0):
                terms.append(_mul(list(factors[:i]) + [d] + list(factors[i + 1:])))
        return _add(terms) if terms else _const(_ZERO)
    if kind == "pow":
        base, exponent = node[1], node[2]
        if exponent[0] == "const":  # c u^(c-1) u'
            return _mul([exponent, _pow(base, _const(_fold("add", exponent[1], Fraction(-1)))),
                         _diff(base, notes, budget)])
        # u^v (v' log u + v u'/u)
        return _mul([node, _add([_mul([_diff(exponent, notes, budget), _call("log", base)]),
                                 _mul([exponent, _diff(base, notes, budget), _pow(base, _const(Fraction(-1)))])])])
    name, argument = node[1], node[2]
    if name in _PIECEWISE:
        notes.add(PIECEWISE_NOTE)
    inner = _diff(argument, notes, budget)
    if _is_const(inner, 0):
        return _const(_ZERO)
    return _mul([_DERIVATIVE_RULES[name](argument), inner])


# ---------------------------------------------------------------- evaluation


def _numpy_function(name):
    """The numpy implementation of an allowed function."""
    import numpy as np

    return {"sin": np.sin, "cos": np.cos, "tan": np.tan, "exp": np.exp, "log": np.log, "sqrt": np.sqrt,
            "tanh": np.tanh, "sinh": np.sinh, "cosh": np.cosh, "atan": np.arctan, "asin": np.arcsin,
            "acos": np.arccos, "Abs": np.abs, "sign": np.sign,
            "Heaviside": lambda x: np.heaviside(x, 0.5)}[name]


def _compile(node):
    """A numpy function of t for a tree (closures, no eval)."""
    import numpy as np

    kind = node[0]
    if kind in ("const", "sym"):
        value = float(node[1]) if kind == "const" else _CONSTANTS[node[1]]
        return lambda t: np.full(np.shape(t), value)
    if kind == "t":
        return lambda t: t
    if kind in ("add", "mul"):
        parts = [_compile(item) for item in node[1]]
        combine = np.add if kind == "add" else np.multiply

        def chain(t):
            """Sum or product of the parts, left to right."""
            value = parts[0](t)
            for part in parts[1:]:
                value = combine(value, part(t))
            return value

        return chain
    if kind == "pow":
        base, exponent = _compile(node[1]), node[2]
        if exponent[0] == "const":
            e = float(exponent[1])
            if e == -1.0:
                return lambda t: 1.0 / base(t)
            if e == 0.5:
                return lambda t: np.sqrt(base(t))
            if e.is_integer() and abs(e) <= 64:
                k = int(e)
                return lambda t: np.power(base(t), k) if k >= 0 else 1.0 / np.power(base(t), -k)
            return lambda t: np.power(base(t), e)
        power = _compile(exponent)
        return lambda t: np.power(base(t), power(t))
    function, argument = _numpy_function(node[1]), _compile(node[2])
    return lambda t: function(argument(t))


def _to_sympy(node):
    """The tree as a sympy expression (exact rationals, symbolic pi and E where they came from the text)."""
    import sympy

    kind = node[0]
    if kind == "const":
        value = node[1]
        if isinstance(value, Fraction):
            return sympy.Rational(value.numerator, value.denominator)
        return sympy.Float(value)
    if kind == "sym":
        return getattr(sympy, node[1])
    if kind == "t":
        return time_symbol()
    if kind == "add":
        return sympy.Add(*[_to_sympy(item) for item in node[1]])
    if kind == "mul":
        return sympy.Mul(*[_to_sympy(item) for item in node[1]])
    if kind == "pow":
        return sympy.Pow(_to_sympy(node[1]), _to_sympy(node[2]))
    return getattr(sympy, node[1])(_to_sympy(node[2]))


def _text_of(node):
    """A readable formula of a tree (for messages)."""
    kind = node[0]
    if kind == "const":
        value = node[1]
        return str(value) if isinstance(value, Fraction) else repr(float(value))
    if kind == "sym":
        return node[1]
    if kind == "t":
        return "t"
    if kind == "add":
        return "(" + " + ".join(_text_of(item) for item in node[1]) + ")"
    if kind == "mul":
        return "*".join(_text_of(item) for item in node[1])
    if kind == "pow":
        return f"{_text_of(node[1])}**({_text_of(node[2])})"
    return f"{node[1]}({_text_of(node[2])})"


class TimeExpression:
    """A parsed expression in ``t``: evaluable with numpy, differentiable, bounded in size.

    Build it with :func:`parse_expression`.

    Parameters
    ----------
    tree : tuple
        The expression tree (see the module source).
    text : str
        The text it was parsed from (for messages).
    where : str
        The key it comes from, e.g. ``"[reference] q_d[0]"``.
    notes : iterable of str, optional
        What was approximated (see :data:`PIECEWISE_NOTE`).
    """

    def __init__(self, tree, text, where, notes=()):
        self.tree = tree
        self.text = text
        self.where = where
        self.notes = tuple(sorted(set(notes)))
        self._function = None

    def __repr__(self):
        return f"TimeExpression({self.text!r})"

    @property
    def is_constant(self):
        """Whether the expression does not depend on t.

        Returns
        -------
        bool
        """
        return not _has_t(self.tree)

    @property
    def size(self):
        """Number of nodes of the tree.

        Returns
        -------
        int
        """
        return _size(self.tree)

    def derivative(self):
        """``d/dt`` of the expression.

        Returns
        -------
        TimeExpression
            Its ``notes`` add :data:`PIECEWISE_NOTE` when a piecewise function was differentiated.

        Raises
        ------
        InputError
            The derivative has more than :data:`MAX_DERIVATIVE_NODES` nodes, or a constant overflows.
        """
        notes = set(self.notes)
        try:
            tree = _diff(self.tree, notes, [MAX_DERIVATIVE_NODES])
        except (OverflowError, ZeroDivisionError, ValueError) as error:
            raise InputError(f"{self.where}: the derivative of {_shown(self.text)} cannot be formed ({error})",
                             code="bad-expression") from None
        except _TooLarge:
            tree = None
        if tree is None or _size(tree) > MAX_DERIVATIVE_NODES:
            raise InputError(f"{self.where}: the derivatives of {_shown(self.text)} are too large "
                             f"(> {MAX_DERIVATIVE_NODES} terms); simplify the expression", code="bad-expression")
        return TimeExpression(tree, f"d/dt[{self.text}]", self.where, notes)

    def __call__(self, t):
        """Evaluate at time(s) ``t`` (numpy; NaN or inf where the expression is undefined).

        Parameters
        ----------
        t : float or numpy.ndarray

        Returns
        -------
        numpy.ndarray
            The shape of ``t``.
        """
        import numpy as np

        if self._function is None:
            self._function = _compile(self.tree)
        times = np.asarray(t, dtype=float)
        with np.errstate(all="ignore"):
            return np.broadcast_to(np.asarray(self._function(times), dtype=float), times.shape)

    def to_sympy(self):
        """The same expression in sympy.

        Returns
        -------
        sympy.Expr
        """
        return _to_sympy(self.tree)

    def formula(self):
        """A readable formula of the tree (for messages).

        Returns
        -------
        str
        """
        return _text_of(self.tree)

    def denominators(self):
        """Sub-expressions whose zeros are poles or domain edges of this expression.

        The divisors (negative powers), the cosines under ``tan``, the
        arguments of ``log``, ``sqrt`` and fractional powers, and of
        ``asin``/``acos`` shifted to their domain edges ``1 ∓ u``.

        Returns
        -------
        list of TimeExpression
        """
        found, stack = [], [self.tree]
        while stack:
            node = stack.pop()
            kind = node[0]
            if kind in ("add", "mul"):
                stack.extend(node[1])
            elif kind == "pow":
                stack.extend((node[1], node[2]))
                exponent = node[2]
                if exponent[0] != "const" or float(exponent[1]) < 0 or not float(exponent[1]).is_integer():
                    found.append(node[1])
            elif kind == "call":
                stack.append(node[2])
                name, u = node[1], node[2]
                if name == "tan":
                    found.append(_call("cos", u))
                elif name in ("log", "sqrt"):
                    found.append(u)
                elif name in ("asin", "acos"):
                    found.extend((_add([_const(_ONE), _neg(u)]), _add([_const(_ONE), u])))
        return [TimeExpression(node, _text_of(node), self.where) for node in found if _has_t(node)]


def time_symbol():
    """Return the sympy symbol ``t`` (real) used by every time expression.

    Returns
    -------
    sympy.Symbol
    """
    import sympy

    return sympy.Symbol("t", real=True)


def _shown(text, limit=80):
    """An expression for a message: quoted, and cut (saying its length) when long."""
    text = str(text)
    if len(text) <= limit:
        return repr(text)
    return repr(text[:limit]) + f"... ({len(text)} characters)"


def _parse_error(where, text, what):
    """The InputError of a rejected expression."""
    return InputError(f"{where}: {what} in {_shown(text)}", code="bad-expression")


class _Builder:
    """AST -> tree, with node and depth bounds (flat chains and unary runs do not nest)."""

    def __init__(self, where, text):
        self.where, self.text, self.nodes = where, text, 0

    def count(self):
        """Count one node, refusing too many."""
        self.nodes += 1
        if self.nodes > MAX_NODES:
            raise _parse_error(self.where, self.text, f"more than {MAX_NODES} terms (too large an expression)")

    def build(self, node, depth=0):
        """Translate one whitelisted AST node."""
        if depth > MAX_DEPTH:
            raise _parse_error(self.where, self.text, f"nesting deeper than {MAX_DEPTH} levels")
        self.count()
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
            if isinstance(node.value, float):
                if not math.isfinite(node.value):
                    raise InputError(f"{self.where}: {_shown(self.text)} contains a non-finite number",
                                     code="not-finite")
                return _const(node.value)
            if node.value.bit_length() > _MAX_EXACT_BITS:
                raise _parse_error(self.where, self.text, "an integer literal too large")
            return _const(Fraction(node.value))
        if isinstance(node, ast.Name):
            if node.id == "t":
                return _T
            if node.id in _SYMBOLS:
                return ("sym", _SYMBOLS[node.id])
            raise InputError(f"{self.where}: unknown name {node.id!r} in {_shown(self.text)} (only t, pi, E)",
                             code="bad-expression")
        if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Add, ast.Sub)):
            terms, item = [], node  # walk the left spine of a flat chain iteratively
            while isinstance(item, ast.BinOp) and isinstance(item.op, (ast.Add, ast.Sub)):
                right = self.build(item.right, depth + 1)
                terms.append(right if isinstance(item.op, ast.Add) else _neg(right))
                item = item.left
                self.count()
            terms.append(self.build(item, depth + 1))
            return _add(terms[::-1])
        if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Mult, ast.Div)):
            factors, item = [], node
            while isinstance(item, ast.BinOp) and isinstance(item.op, (ast.Mult, ast.Div)):
                right = self.build(item.right, depth + 1)
                if isinstance(item.op, ast.Div):
                    if _is_const(right, 0) or (right[0] == "const" and float(right[1]) == 0.0):
                        raise _parse_error(self.where, self.text, "a division by zero")
                    right = _pow(right, _const(Fraction(-1)))
                factors.append(right)
                item = item.left
                self.count()
            factors.append(self.build(item, depth + 1))
            return _mul(factors[::-1])
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
            return _pow(self.build(node.left, depth + 1), self.build(node.right, depth + 1))
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            sign, item = 1, node
            while isinstance(item, ast.UnaryOp) and isinstance(item.op, (ast.USub, ast.UAdd)):
                sign = -sign if isinstance(item.op, ast.USub) else sign
                item = item.operand
                self.count()
            operand = self.build(item, depth + 1)
            return _neg(operand) if sign < 0 else operand
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and not node.keywords:
            name = node.func.id
            if name not in ALLOWED_FUNCTIONS:
                raise InputError(f"{self.where}: function {name!r} is not allowed in {_shown(self.text)} "
                                 f"(allowed: {', '.join(sorted(set(ALLOWED_FUNCTIONS)))})", code="bad-expression")
            if len(node.args) != 1 or any(isinstance(arg, ast.Starred) for arg in node.args):
                raise _parse_error(self.where, self.text, f"{name}() takes exactly one argument, "
                                                          f"got {len(node.args)}")
            return self._call(ALLOWED_FUNCTIONS[name], self.build(node.args[0], depth + 1))
        raise _parse_error(self.where, self.text, "unsupported syntax")

    def _call(self, name, argument):
        """A call node, folded when its argument is constant (exact for the piecewise functions)."""
        if argument[0] != "const":
            return _call(name, argument)
        value = argument[1]
        if name == "Abs":
            return _const(abs(value))
        if name == "sign":
            return _const(Fraction((value > 0) - (value < 0)))
        if name == "Heaviside":
            return _const(Fraction(1) if value > 0 else (Fraction(0) if value < 0 else Fraction(1, 2)))
        import numpy as np

        with np.errstate(all="ignore"):
            result = float(_numpy_function(name)(float(value)))
        if not math.isfinite(result):
            raise _parse_error(self.where, self.text, f"{name}({float(value):g}) is undefined or overflows")
        return _const(result)


def parse_expression(text, where="expression"):
    """Parse ``"1.25 - 7/5*exp(-t) + 7/20*exp(-4*t)"`` (or a number) into a :class:`TimeExpression`.

    Parameters
    ----------
    text : str or int or float
        The expression; numbers are accepted as constants.
    where : str
        Where the expression comes from (for error messages), e.g.
        ``"[reference] q_d[0]"``.

    Returns
    -------
    TimeExpression

    Raises
    ------
    InputError
        Not a valid expression of the accepted grammar, larger or deeper than
        the bounds, a constant that overflows or divides by zero, a function
        with the wrong number of arguments.
    """
    if isinstance(text, bool):
        raise InputError(f"{where}: expected an expression in t, got a boolean", code="bad-expression")
    if isinstance(text, (int, float)):
        if isinstance(text, float) and not math.isfinite(text):
            raise InputError(f"{where}: {text} is not finite", code="not-finite")
        if isinstance(text, int) and text.bit_length() > _MAX_EXACT_BITS:
            raise InputError(f"{where}: the number is too large", code="out-of-range")
        return TimeExpression(_const(Fraction(text) if isinstance(text, int) else text), repr(text), where)
    if not isinstance(text, str):
        raise InputError(f"{where}: expected a string expression in t, got {type(text).__name__}",
                         code="bad-expression")
    if len(text) > MAX_LENGTH:
        raise InputError(f"{where}: expression longer than {MAX_LENGTH} characters", code="bad-expression")
    try:
        tree = ast.parse(text.replace("^", "**"), mode="eval")
    except SyntaxError as error:
        raise InputError(f"{where}: cannot parse {_shown(text)}: {error.msg}", code="bad-expression") from None
    except (RecursionError, MemoryError, ValueError):
        raise _parse_error(where, text, "nesting too deep to parse") from None
    builder = _Builder(where, text)
    try:
        node = builder.build(tree.body)
    except ZeroDivisionError:
        raise _parse_error(where, text, "a division by zero") from None
    except OverflowError:
        raise _parse_error(where, text, "a constant that overflows (too large a power?)") from None
    except ValueError as error:
        raise _parse_error(where, text, str(error)) from None
    except RecursionError:
        raise _parse_error(where, text, "nesting too deep") from None
    return TimeExpression(node, text, where)


def parse_time_expression(text, where="expression"):
    """Parse an expression (see :func:`parse_expression`) and return it as a sympy expression.

    Parameters
    ----------
    text : str or int or float
    where : str

    Returns
    -------
    sympy.Expr
        An expression in the symbol :func:`time_symbol` only.

    Raises
    ------
    InputError
        As :func:`parse_expression`.
    """
    return parse_expression(text, where).to_sympy()


def _first_failure(values, times):
    """Index of the first non-finite value, or None."""
    import numpy as np

    bad = np.nonzero(~np.isfinite(values))[0]
    return int(bad[0]) if bad.size else None


def _first_sign_change(values):
    """Index of the first sample after which ``values`` changes sign (or is exactly 0), or None."""
    import numpy as np

    zero = np.nonzero(values == 0)[0]
    change = np.nonzero(np.signbit(values[1:]) != np.signbit(values[:-1]))[0]
    candidates = [int(zero[0])] if zero.size else []
    if change.size:
        candidates.append(int(change[0]))
    return min(candidates) if candidates else None


def check_over_run(expression, duration, dt, derivatives=2, max_points=200_001):
    """Check an expression and its derivatives over ``[0, duration]``: finite, no pole, no domain error.

    Evaluated at the run's instants and half-steps (the simulator samples
    ``(k + ½)·dt`` too), at most ``max_points`` evenly spaced times. A pole
    is a denominator (:meth:`TimeExpression.denominators`) that changes sign
    between two consecutive times; a domain error or an overflow shows as a
    non-finite value.

    Parameters
    ----------
    expression : TimeExpression
    duration, dt : float
        The run (s).
    derivatives : int, optional
        How many derivatives must be finite too (2 for a reference, 0 for a disturbance).
    max_points : int, optional
        Most evaluation times.

    Returns
    -------
    list of TimeExpression
        The expression and its derivatives (for reuse).

    Raises
    ------
    InputError
        Naming the key, the expression and the first failing time.
    """
    import numpy as np

    chain = [expression]
    for _ in range(derivatives):
        chain.append(chain[-1].derivative())
    work = sum(item.size for item in chain) + sum(d.size for d in expression.denominators())
    points = int(min(max_points, _WORK // max(work, 1), max(2, math.ceil(2 * duration / dt) + 1)))
    points = max(points, 2)
    times = np.linspace(0.0, duration, points)
    where, text = expression.where, _shown(expression.text)
    failures = [(k, order) for order, item in enumerate(chain)
                if (k := _first_failure(item(times), times)) is not None]
    if failures:
        k, order = min(failures)
        what = ("is undefined or overflows" if order == 0 else
                f"has an undefined or infinite {'first' if order == 1 else 'second'} derivative")
        raise InputError(f"{where}: {text} {what} at t = {times[k]:.6g} s (first failing time of the run "
                         f"[0, {duration:g}] s)", code="bad-expression")
    for denominator in expression.denominators():
        k = _first_sign_change(denominator(times))
        if k is not None:
            lo, hi = times[k], times[min(k + 1, points - 1)]
            raise InputError(f"{where}: {text} has a pole or leaves its domain at t = {lo:.6g}..{hi:.6g} s "
                             f"(where {_shown(denominator.formula())} reaches 0), inside the run [0, {duration:g}] s",
                             code="bad-expression")
    return chain
