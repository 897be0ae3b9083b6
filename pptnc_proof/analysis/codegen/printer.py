"""The PPTNC law's formulas printed as C99 functions from their sympy expressions.

Sai, Xu & Zhang 2023, eq. (20) [text] and eqs. (26)–(37), (64) [recon], as written once in
:mod:`pptnc_proof.theory.law`. Nothing here restates a formula: every C
expression is ``sympy.ccode`` (C99) of an expression built by
:class:`~pptnc_proof.theory.law.PPTNCLaw` (its terms, or its methods applied
to a fresh symbol), after common-subexpression elimination (``sympy.cse``)
and with integer powers up to 3 expanded into products (``x*x*x``, the
arithmetic the compiled kernel does). The digital form needs the law at a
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
from sympy.printing.c import C99CodePrinter
from sympy.printing.precedence import precedence

from pptnc_proof.theory.law import LawSymbols, law

__all__ = ["CFunction", "plain_symbols", "print_block", "law_functions", "solve_constants", "monitor_functions",
           "GAIN_NAMES", "SCALAR_NAMES"]

#: Per-joint parameters (C arrays indexed by the joint).
GAIN_NAMES = ("k1", "k2", "c1", "c2", "tau_max")
#: Scalar parameters (C constants).
SCALAR_NAMES = ("s", "l1", "l2", "a", "lam", "r1", "r2", "s0")

_EXPAND = create_expand_pow_optimization(3)


class _Printer(C99CodePrinter):
    """C99 printer that divides by a negative fractional power, as the kernel's printed Python does.

    ``k/(x*x + y*y)**(1/4)``: after the power expansion the base holds
    unevaluated products, which sympy's printer would keep in the numerator as
    ``k*pow(..., -1.0/4.0)`` (another rounding than ``k/pow(..., 1.0/4.0)``).
    """

    def _print_Mul(self, expr):
        factors = expr.as_ordered_factors()
        below = [f for f in factors if f.is_Pow and f.exp.is_Rational and f.exp.is_negative and f.exp != -1]
        if not below:
            return super()._print_Mul(expr)
        above = [f for f in factors if f not in below]
        prec = precedence(expr)
        if len(above) > 1:
            numerator = self._print(sp.Mul(*above, evaluate=False))
        else:
            numerator = self.parenthesize(above[0], prec) if above else "1.0"
        denominator = [sp.Pow(f.base, -f.exp, evaluate=False) for f in below]
        text = "*".join(self.parenthesize(f, prec) for f in denominator)
        return f"{numerator}/{text}" if len(denominator) == 1 else f"{numerator}/({text})"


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
    return _Printer().doprint(optimize(expr, [_EXPAND]))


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

    The expressions and their grouping into functions are those
    :mod:`pptnc_proof.dynamics.lawgen` prints for the compiled kernel (the same
    sympy expressions, the same ``sympy.cse`` over the same outputs), so the C
    arithmetic is the kernel's operation for operation:

    - ``law_sample(e1, x2, dy_d, i, &xi1, &A)``: ``(ξ̄1, ξ1)`` (27), (26) and
      ``A = x2 − ẏ_d − ξ1`` (35 with η = 0);
    - ``law_eta_part(A, eta, sigma_hat, psi2, i, &s2, &kappa, &tau, &drive)``:
      ``(s2, κ_η, network term, ξ̄2, τ)`` of (35), (34), (37), (36) at η, then
      the η drive g(τ) (32) or sat(τ) (20) of the torque computed;
    - ``law_sigma_drive(s2, psi2, &sigma_drive)``: the forcing
      ``λ/(2a²) s2² ‖Ψ‖²`` of (30).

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
    base = law("g", False)
    variant = law(eta_drive, nonsingular)
    S = base.symbols

    def plain(expr):
        return sp.sympify(expr).xreplace(mapping)

    # (27), (26): the pair lawgen prints as ``virtual``
    body, used = print_block({"xi1_bar": plain(base.xi1_bar(S.e1)), "*xi1": plain(base.xi1(S.e1))})
    lines = ["/* (27), (26), (35): the part of the law fixed by the sample (printed from sympy) */",
             "static void law_sample(double e1, double x2, double dy_d, int i, double *xi1, double *A)", "{",
             "    double xi1_bar;"]
    lines += _declarations(used, ("e1",)) + [body, "    (void)xi1_bar;",
                                             "    *A = x2 - dy_d - *xi1;  /* (35): s2 = A - eta */", "}"]
    sample = CFunction("law_sample", "\n".join(lines))
    A = sp.Symbol("A", real=True)
    s2 = A - S.eta  # (35)
    bar2 = variant.xi2_bar(s2, S.sigma_hat, S.psi2, S.eta)
    network_term = sp.simplify(bar2 - variant.xi2_bar(s2, 0, S.psi2, S.eta))
    outputs = {"*s2": s2, "*kappa": variant.kappa_eta(S.eta), "network": network_term, "bar2": bar2,
               "*tau": variant.tau(s2, S.sigma_hat, S.psi2, S.eta)}  # (35), (34), (37)/(64), (36)
    body1, used1 = print_block({key: plain(value) for key, value in outputs.items()})
    tau_c = sp.Symbol("tau_c", real=True)
    drive = variant.g(S.tau) if eta_drive == "g" else variant.sat(S.tau)  # (32) / (20)
    body2, used2 = print_block({"*drive": plain(drive.xreplace({S.tau: tau_c}))}, indent="        ")
    used = (used1 | used2) - {"tau_c"}
    lines = ["/* (34)-(37), (20)/(32): the law at a trial eta with the sample held (printed from sympy) */",
             "static void law_eta_part(double A, double eta, double sigma_hat, double psi2, int i, double *s2, "
             "double *kappa, double *tau, double *drive)", "{", "    double network, bar2;"]
    lines += _declarations(used, ("A", "eta", "sigma_hat", "psi2"))
    lines += [body1, "    (void)network;", "    (void)bar2;", "    {", "        const double tau_c = *tau;", body2,
              "    }", "}"]
    eta_part = CFunction("law_eta_part", "\n".join(lines))
    s2_symbol = sp.Symbol("s2", real=True)
    forcing = base.sigma_hat_dot(0, S.eta, S.psi2).xreplace({S.eta: s2_symbol})  # (30) at sigma_hat = 0
    drive30 = _function("law_sigma_drive", "double s2, double psi2, double *sigma_drive",
                        {"sigma_drive": plain(forcing)}, ("s2", "psi2"),
                        "(30): the forcing lambda/(2 a^2) s2^2 ||Psi||^2 (printed from sympy)")
    return (sample, eta_part, drive30)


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
