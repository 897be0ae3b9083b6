"""Symbolic identity checks with ``|x|`` and ``sign x`` resolved by an exact case split.

sympy does not simplify ``e1·sign(e1)·|e1|^{1/2}`` to ``|e1|^{3/2}`` on its own. :func:`identically_zero`
therefore splits every real variable ``x`` that occurs inside ``Abs`` or
``sign`` into its three cases ``x = u``, ``x = −u`` (``u > 0``) and ``x = 0``,
after which every ``Abs``/``sign`` evaluates, and expands each case to 0.
An expression that is 0 in every case is 0 for every real assignment.
"""

from itertools import product

import sympy as sp

__all__ = ["sign_variables", "identically_zero", "plain", "plain_name"]


def sign_variables(expr):
    """The real variables occurring inside ``Abs`` or ``sign`` (and not known nonnegative).

    Parameters
    ----------
    expr : sympy.Expr

    Returns
    -------
    list of sympy.Symbol
        Sorted by name.
    """
    found = set()
    for atom in sp.sympify(expr).atoms(sp.Abs, sp.sign):
        found |= {x for x in atom.args[0].free_symbols if not x.is_nonnegative}
    return sorted(found, key=str)


def _canonical(expr):
    """Expand with powers of positive products split (safe: every base is positive after the split)."""
    return sp.expand(sp.powsimp(sp.expand_power_base(sp.expand(expr)), combine="exp"))


def identically_zero(expr, max_cases=729):
    """Whether ``expr`` is 0 for every real value of its variables (exact case split).

    Parameters
    ----------
    expr : sympy.Expr
    max_cases : int, optional
        Refuse (return False) beyond this many sign cases.

    Returns
    -------
    bool
        True only when every case expands to 0 (a False means "not shown").
    """
    expr = sp.sympify(expr)
    if _canonical(expr) == 0:
        return True
    variables = sign_variables(expr)
    if not variables or 3 ** len(variables) > max_cases:
        return bool(sp.simplify(expr) == 0)
    for cases in product((1, -1, 0), repeat=len(variables)):
        mapping = {x: (c * sp.Symbol(f"{x.name}_u", positive=True) if c else 0) for x, c in zip(variables, cases)}
        value = _canonical(expr.xreplace(mapping))
        if value != 0 and sp.simplify(value) != 0:
            return False
    return True


_PLAIN = {r"\eta": "eta", r"\tilde{\sigma}": "sigma_tilde", r"\sigma": "sigma", r"\varsigma": "varsigma",
          r"\tau": "tau", r"\tau_{max}": "tau_max", r"\hat{\sigma}": "sigma_hat", r"\lambda": "lam",
          r"\rho": "rho", r"\Delta": "Delta", r"\bar{\Delta}": "Delta_bar", r"\bar{d}": "d_bar",
          r"\delta": "delta", r"\|\Psi\|^2": "P", r"\ddot{y}_d": "ddy_d", r"\dot{y}_d": "dy_d",
          "k_{min}": "k_min", "c_{min}": "c_min", "b_{lo}": "b_lo", r"\bar{D}": "D_bar", r"\bar{\eta}": "eta_bar"}


def plain_name(symbol):
    """The plain-text name of one symbol (``\\tilde{\\sigma}`` → ``sigma_tilde``, ``e_1`` → ``e1``).

    Parameters
    ----------
    symbol : sympy.Symbol

    Returns
    -------
    str
    """
    name = str(symbol)
    return _PLAIN.get(name, name.replace("_", "").replace("{", "").replace("}", "").replace("\\", ""))


def plain(expr):
    """A plain-text rendering (``e1*eta``, ``sigma_tilde``) of an expression in the law's symbols.

    Parameters
    ----------
    expr : sympy.Basic

    Returns
    -------
    str
    """
    expr = sp.sympify(expr)
    mapping = {}
    for x in expr.free_symbols:
        mapping[x] = sp.Symbol(plain_name(x), **x.assumptions0)
    return sp.sstr(expr.xreplace(mapping))
