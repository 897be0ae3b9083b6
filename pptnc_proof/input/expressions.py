"""Safe parsing of user expressions in ``t`` (references, disturbances).

Expressions from parameter files are parsed with Python's :mod:`ast` and
translated node by node into sympy; nothing is ever passed to ``eval`` (sympy's
own ``parse_expr`` evaluates Python code, so it is not used). Only numbers,
the variable ``t``, the constants ``pi`` and ``E``, arithmetic operators and a
fixed list of elementary functions are accepted.
"""

import ast
import math

from pptnc_proof.errors import InputError

__all__ = ["ALLOWED_FUNCTIONS", "parse_time_expression", "time_symbol"]

#: Function names accepted in expressions, mapped to sympy attribute names.
ALLOWED_FUNCTIONS = {
    "sin": "sin", "cos": "cos", "tan": "tan", "exp": "exp", "log": "log",
    "sqrt": "sqrt", "tanh": "tanh", "sinh": "sinh", "cosh": "cosh",
    "atan": "atan", "asin": "asin", "acos": "acos", "abs": "Abs",
    "Abs": "Abs", "sign": "sign", "Heaviside": "Heaviside",
}

_CONSTANTS = {"pi": "pi", "E": "E", "e": "E"}
_MAX_LENGTH = 2000


def time_symbol():
    """Return the sympy symbol ``t`` (real) used by every time expression.

    Returns
    -------
    sympy.Symbol
    """
    import sympy

    return sympy.Symbol("t", real=True)


def parse_time_expression(text, where="expression"):
    """Parse a string such as ``"1.25 - 7/5*exp(-t)"`` into a sympy expression.

    Parameters
    ----------
    text : str or int or float
        The expression; numbers are accepted as constants.
    where : str
        Where the expression comes from (for error messages), e.g.
        ``"[reference] q_d[0]"``.

    Returns
    -------
    sympy.Expr
        An expression in the symbol :func:`time_symbol` only.

    Raises
    ------
    InputError
        If the text is not a valid expression of the accepted grammar.
    """
    import sympy

    if isinstance(text, bool):
        raise InputError(f"{where}: expected an expression in t, got a boolean", code="bad-expression")
    if isinstance(text, (int, float)):
        if not math.isfinite(text):
            raise InputError(f"{where}: {text} is not finite", code="not-finite")
        return sympy.nsimplify(text) if isinstance(text, int) else sympy.Float(text)
    if not isinstance(text, str):
        raise InputError(f"{where}: expected a string expression in t, got {type(text).__name__}",
                         code="bad-expression")
    if len(text) > _MAX_LENGTH:
        raise InputError(f"{where}: expression longer than {_MAX_LENGTH} characters", code="bad-expression")
    try:
        tree = ast.parse(text.replace("^", "**"), mode="eval")
    except SyntaxError as error:
        raise InputError(f"{where}: cannot parse {text!r}: {error.msg}", code="bad-expression") from None
    expr = _to_sympy(tree.body, where, text)
    if not expr.free_symbols <= {time_symbol()}:
        raise InputError(f"{where}: {text!r} may only depend on t", code="bad-expression")
    return expr


_BINARY = {
    ast.Add: lambda a, b: a + b,
    ast.Sub: lambda a, b: a - b,
    ast.Mult: lambda a, b: a * b,
    ast.Div: lambda a, b: a / b,
    ast.Pow: lambda a, b: a ** b,
}


def _to_sympy(node, where, text):
    """Translate one whitelisted AST node into sympy (recursive)."""
    import sympy

    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
        if isinstance(node.value, float) and not math.isfinite(node.value):
            raise InputError(f"{where}: {text!r} contains a non-finite number", code="not-finite")
        return sympy.Integer(node.value) if isinstance(node.value, int) else sympy.Float(node.value)
    if isinstance(node, ast.Name):
        if node.id == "t":
            return time_symbol()
        if node.id in _CONSTANTS:
            return getattr(sympy, _CONSTANTS[node.id])
        raise InputError(f"{where}: unknown name {node.id!r} in {text!r} (only t, pi, E)", code="bad-expression")
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        return _BINARY[type(node.op)](_to_sympy(node.left, where, text), _to_sympy(node.right, where, text))
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        operand = _to_sympy(node.operand, where, text)
        return -operand if isinstance(node.op, ast.USub) else operand
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and not node.keywords:
        name = node.func.id
        if name not in ALLOWED_FUNCTIONS:
            raise InputError(f"{where}: function {name!r} is not allowed in {text!r}", code="bad-expression")
        args = [_to_sympy(arg, where, text) for arg in node.args]
        return getattr(sympy, ALLOWED_FUNCTIONS[name])(*args)
    raise InputError(f"{where}: unsupported syntax in {text!r}", code="bad-expression")
