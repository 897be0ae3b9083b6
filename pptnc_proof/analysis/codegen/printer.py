"""The PPTNC law's formulas printed as C99 functions from their sympy expressions.

Sai, Xu & Zhang 2023, eq. (20) [text] and eqs. (26)–(37), (64) [recon], as written once in
:mod:`pptnc_proof.theory.law`. Nothing here restates a formula: every C
expression is ``sympy.ccode`` (C99) of an expression built by
:class:`~pptnc_proof.theory.law.PPTNCLaw` (its terms, or its methods applied
to a fresh symbol), after common-subexpression elimination (``sympy.cse``)
and with integer powers up to 3 expanded into products (``x*x*x``, the
arithmetic the Python controller does). The digital form needs the law at a
trial value of η with the sample's part held, so the torque is printed as a
function of ``A = x2 − ẏ_d − ξ1`` and ``η`` (``s2 = A − η`` (35)).

The constants of the backward-Euler solves are coefficients read off the
same expressions: ``κ_η(u²) = lin' u + six' u⁶`` (34) for ``u ≥ 0`` and
``−(σ̂̇ − σ̂̇|_{σ̂=0}) = r' σ̂ + r3' σ̂³`` (30); :func:`solve_constants` checks that
the expressions have exactly that form (the C solvers assume it).
"""

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp
from sympy.codegen.rewriting import create_expand_pow_optimization, optimize

from pptnc_proof.theory.law import LawSymbols, law

__all__ = ["CFunction", "plain_symbols", "print_block", "law_functions", "solve_constants", "monitor_functions",
           "GAIN_NAMES", "SCALAR_NAMES"]

#: Per-joint parameters (C arrays indexed by the joint).
GAIN_NAMES = ("k1", "k2", "c1", "c2", "tau_max")
#: Scalar parameters (C constants).
SCALAR_NAMES = ("s", "l1", "l2", "a", "lam", "r1", "r2", "s0")

_EXPAND = create_expand_pow_optimization(3)


@dataclass(frozen=True)
class CFunction:
    """One printed C function: its text and the parameters it reads.

    Attributes
    ----------
    name : str
        The C function's name (without the prefix).
    text : str
        The complete ``static`` definition.
    """

    name: str
    text: str


def plain_symbols():
    """The law's symbols renamed to C identifiers (``e1``, ``sigma_hat``, …), same assumptions.

    Returns
    -------
    tuple
        ``(symbols, mapping)``: a :class:`LawSymbols` of plain names and
        the substitution ``{standard symbol: plain symbol}``.
    """
    standard = LawSymbols.make()
    plain = {}
    for name, symbol in standard.as_dict().items():
        plain[name] = sp.Symbol(name, **symbol.assumptions0)
    symbols = LawSymbols(**plain)
    return symbols, {standard.as_dict()[name]: plain[name] for name in plain}


def _c(expr):
    """``sympy.ccode`` (C99) of ``expr`` with small integer powers expanded."""
    return sp.ccode(optimize(expr, [_EXPAND]), standard="C99")


def print_block(outputs, indent="    "):
    """C statements computing named outputs from their expressions, with shared subexpressions once.

    Parameters
    ----------
    outputs : dict of str to sympy.Expr
        ``C variable (already declared, a double lvalue) -> expression``.
    indent : str, optional

    Returns
    -------
    text : str
        The statements.
    used : set of str
        The free symbols' names (the caller declares them).
    """
    names = list(outputs)
    replacements, reduced = sp.cse([outputs[n] for n in names], symbols=sp.numbered_symbols("t_"),
                                   optimizations="basic")
    lines, used = [], set()
    temporaries = {str(symbol) for symbol, _ in replacements}
    for symbol, expr in replacements:
        lines.append(f"{indent}const double {symbol} = {_c(expr)};")
        used |= {str(s) for s in expr.free_symbols}
    for name, expr in zip(names, reduced):
        lines.append(f"{indent}{name} = {_c(expr)};")
        used |= {str(s) for s in expr.free_symbols}
    return "\n".join(lines), used - temporaries


def _declarations(used, inputs, indent="    "):
    """``const double k1 = K1[i];`` lines for the parameters a block reads (the others would be unused)."""
    lines = []
    for name in GAIN_NAMES:
        if name in used and name not in inputs:
            lines.append(f"{indent}const double {name} = P_{name.upper()}[i];")
    for name in SCALAR_NAMES:
        if name in used and name not in inputs:
            lines.append(f"{indent}const double {name} = P_{name.upper()};")
    unknown = used - set(inputs) - set(GAIN_NAMES) - set(SCALAR_NAMES)
    if unknown:
        raise ValueError(f"unprinted symbols {sorted(unknown)}")
    return lines


def _function(name, signature, outputs, inputs, doc, pointer_outputs=True):
    """A ``static`` C function computing ``outputs`` (written through pointers) from ``inputs``."""
    body, used = print_block({(f"*{key}" if pointer_outputs else key): value for key, value in outputs.items()})
    declarations = _declarations(used, inputs)
    lines = [f"/* {doc} */", f"static void {name}({signature})", "{"]
    lines += declarations + [body, "}"]
    return CFunction(name, "\n".join(lines))


@lru_cache(maxsize=None)
def law_functions(eta_drive="g", nonsingular=False):
    """The C functions of the law (26)–(37), (64) of one joint ``i``, printed from :mod:`pptnc_proof.theory.law`.

    - ``law_sample(e1, x2, dy_d, i, &xi1, &A)``: ξ1 (26)–(27) and ``A = x2 − ẏ_d − ξ1`` (35 with η = 0);
    - ``law_eta_part(A, eta, sigma_hat, psi2, i, &s2, &kappa, &tau, &drive)``: (34)–(37) at η, with
      ``drive`` the η drive g(τ) (32) or sat(τ) (20);
    - ``law_rates(eta, tau, sigma_hat, s2, psi2, i, &eta_dot, &sigma_dot, &sigma_drive)``: (34), (30) and
      the forcing term of (30) (σ̂̇ at σ̂ = 0).

    Parameters
    ----------
    eta_drive : {"g", "sat"}, optional
    nonsingular : bool, optional

    Returns
    -------
    tuple of CFunction
        (Cached per variant.)
    """
    symbols, mapping = plain_symbols()
    L = law(eta_drive, nonsingular)
    S = L.symbols

    def plain(expr):
        return expr.xreplace(mapping)

    A = sp.Symbol("A", real=True)
    s2 = A - S.eta  # (35)
    tau = L.tau(s2, S.sigma_hat, S.psi2, S.eta)  # (36)-(37)
    drive = L["g_tau"].expr if eta_drive == "g" else L["sat_tau"].expr
    tau_c = sp.Symbol("tau_c", real=True)
    sample = _function(
        "law_sample", "double e1, double x2, double dy_d, int i, double *xi1, double *A",
        {"xi1": plain(L["xi1"].expr), "A": plain(L["s2"].expr.subs(S.eta, 0))},
        ("e1", "x2", "dy_d"), "(26)-(27), (35): the part of the law fixed by the sample (printed from sympy)")
    # the torque is an input of its drive: printed as two blocks so the drive is of the torque computed
    eta_part_outputs = {"s2": plain(s2), "kappa": plain(L["kappa_eta"].expr), "tau": plain(tau)}
    body1, used1 = print_block({f"*{k}": v for k, v in eta_part_outputs.items()})
    body2, used2 = print_block({"*drive": plain(drive).subs(symbols.tau, tau_c)})
    used = (used1 | used2) - {"tau_c"}
    lines = ["/* (34)-(37), (20)/(32): the law at a trial eta with the sample held (printed from sympy) */",
             "static void law_eta_part(double A, double eta, double sigma_hat, double psi2, int i, double *s2, "
             "double *kappa, double *tau, double *drive)", "{"]
    lines += _declarations(used, ("A", "eta", "sigma_hat", "psi2"))
    lines += [body1, "    {", "        const double tau_c = *tau;", body2.replace("\n", "\n    ").replace(
        "    *drive", "        *drive", 1), "    }", "}"]
    eta_part = CFunction("law_eta_part", "\n".join(lines))
    s2_symbol = sp.Symbol("s2", real=True)
    sigma_dot = L.sigma_hat_dot(S.sigma_hat, s2_symbol, S.psi2)  # (30)
    rates = _function(
        "law_rates", "double eta, double tau, double sigma_hat, double s2, double psi2, int i, double *eta_dot, "
        "double *sigma_dot, double *sigma_drive",
        {"eta_dot": plain(L["eta_dot"].expr), "sigma_dot": plain(sigma_dot),
         "sigma_drive": plain(sigma_dot.subs(S.sigma_hat, 0))},
        ("eta", "tau", "sigma_hat", "s2", "psi2"), "(34), (30) at one state (printed from sympy)")
    return (sample, eta_part, rates)


@lru_cache(maxsize=None)
def monitor_functions(nonsingular=False):
    """The sampled scalar loops' maps ``u1(x)``, ``u2(x)`` of the practical level, printed from the law.

    ``u1(x) = −ξ1(x)`` (26)–(27) and ``u2(x) = −τ(s2 = x)`` (36)–(37) with the
    network and κ_η terms dropped (σ̂ = ‖Ψ‖² = η = 0): the maps whose gain
    ``h·u(x)/x`` the practical level compares with its limit.

    Parameters
    ----------
    nonsingular : bool, optional

    Returns
    -------
    tuple of CFunction
        (Cached per variant.)
    """
    symbols, mapping = plain_symbols()
    L = law("g", nonsingular)
    S = L.symbols
    x = sp.Symbol("x", real=True)
    u1 = -L.xi1(x)  # (26)-(27)
    u2 = -L.tau(x, 0, 0, 0)  # (36)-(37) without the network and kappa_eta terms
    return (_function("loop_maps", "double x, int i, double *u1, double *u2",
                      {"u1": u1.xreplace(mapping), "u2": u2.xreplace(mapping)}, ("x",),
                      "the sampled loops' maps of the practical level (printed from sympy)"),)


def _number(expr, values):
    """``expr`` evaluated at ``values`` as a float (53-bit)."""
    return float(sp.N(expr.xreplace(values), 17))


def solve_constants(values, h, eta_drive="g", nonsingular=False):
    """The backward-Euler constants of (34) and (30) read off the law's expressions at the given parameters.

    ``lin = h·[u¹]κ_η(u²)``, ``six = h·[u⁶]κ_η(u²)`` (the η solve's
    ``u² + lin u + six u⁶ = |R|``) and ``A = h·[σ̂³]``, ``B = 1 + h·[σ̂¹]`` of
    ``−(σ̂̇ − σ̂̇|_{σ̂=0})`` (the σ̂ solve's ``A x³ + B x = C``).

    Parameters
    ----------
    values : dict of str to float
        The scalar parameters and one joint's gains (``k2``, ``c2``).
    h : float
        Control period.
    eta_drive : {"g", "sat"}, optional
    nonsingular : bool, optional

    Returns
    -------
    dict of str to float
        ``lin``, ``six``, ``sigma_A``, ``sigma_B``.

    Raises
    ------
    ValueError
        The expressions do not have the form the C solvers assume.
    """
    L = law(eta_drive, nonsingular)
    S = L.symbols
    subs = {getattr(S, key): sp.Float(value, 17) for key, value in values.items() if hasattr(S, key)}
    u = sp.Symbol("u", positive=True)
    kappa = sp.Poly(sp.expand(L["kappa_eta"].expr.subs(S.eta, u ** 2)), u)  # (34)
    if set(kappa.monoms()) - {(1,), (6,)}:
        raise ValueError(f"kappa_eta(u^2) is not lin*u + six*u^6: {kappa}")
    s2 = sp.Symbol("s2", real=True)
    sigma_dot = L.sigma_hat_dot(S.sigma_hat, s2, S.psi2)  # (30)
    leak = sp.Poly(sp.expand(-(sigma_dot - sigma_dot.subs(S.sigma_hat, 0))), S.sigma_hat)
    if set(leak.monoms()) - {(1,), (3,)}:
        raise ValueError(f"the leakage of (30) is not r*x + r3*x^3: {leak}")
    hh = sp.Float(h, 17)
    return {"lin": _number(hh * kappa.coeff_monomial(u), subs),
            "six": _number(hh * kappa.coeff_monomial(u ** 6), subs),
            "sigma_A": _number(hh * leak.coeff_monomial(S.sigma_hat ** 3), subs),
            "sigma_B": _number(1 + hh * leak.coeff_monomial(S.sigma_hat), subs)}
