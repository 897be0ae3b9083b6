"""Print the numeric forms of the PPTNC law from its sympy expressions (the one source of the law).

Sai, Xu & Zhang 2023, eqs. (20) [text], (25)–(37), (64) [recon]: the expressions of
:mod:`pptnc_proof.theory.law` are printed, with common subexpressions
eliminated (``sympy.cse``), as plain Python functions of scalars into
:mod:`pptnc_proof.dynamics.law_generated`. That file is the only numeric form
of the law in the toolkit: the compiled closed loop
(:mod:`pptnc_proof.dynamics.kernel`) compiles its functions with numba, the
controller's diagnostics and the checker's sampled-loop map call them, and a
test regenerates it and fails when it is stale. Regenerate with::

    python -m pptnc_proof.dynamics.lawgen

What is printed, per variant (``eta_drive`` g or sat, ``sig^{1/2}`` of (37) or
the non-singular (64)):

- ``virtual(e1, ...) -> (ξ̄1, ξ1)`` (27), (26);
- ``xi1_slope(e1, ...)``, ``dξ1/de1`` of (26) (``sympy.diff``; its limit at
  ``e1 = 0`` taken by ``sympy.limit``);
- ``eta_part_<variant>(A, σ̂, ‖Ψ‖², η, ...) -> (s2, κ_η, network term, ξ̄2, τ, drive, g(τ))``
  with ``s2 = A − η`` (35), (34), (37) or (64), (36), (32) and the drive of (34);
- ``sigma_drive`` (the first term of (30)) and the coefficients of the
  polynomial leakage of (30) and of κ_η (34), read off the expressions, which
  the exact backward-Euler solves of the digital schemes use;
- ``loop_u_e1``, ``loop_u_s2``: the sampled scalar loops of the checker, the law
  (26) and (36) at σ̂ = η = 0 (the network term and κ_η dropped).

The file records the SHA-256 of the law's source file; the kernel regenerates
the functions in memory when they differ (an edited law is never simulated
with a stale copy).
"""

import hashlib
from pathlib import Path

import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from pptnc_proof.theory import law as law_module

__all__ = ["LAW_SOURCE", "law_source_hash", "generate_source", "write", "VARIANTS"]

#: The sympy law's source file (its hash is recorded in the generated file).
LAW_SOURCE = Path(law_module.__file__)
#: ``suffix -> (eta_drive, nonsingular)`` of the printed variants of (34)–(37).
VARIANTS = {"g": ("g", False), "sat": ("sat", False), "g_ns": ("g", True), "sat_ns": ("sat", True)}
#: Plain Python names of the law's symbols (the sympy symbols carry LaTeX names).
_PLAIN = ("e1", "x2", "dy_d", "eta", "sigma_hat", "tau", "psi2", "s", "k1", "k2", "c1", "c2", "l1", "l2", "a",
          "lam", "r1", "r2", "tau_max", "s0")
TARGET = Path(__file__).with_name("law_generated.py")


def law_source_hash():
    """SHA-256 of :data:`LAW_SOURCE` (the sympy law as written).

    Returns
    -------
    str
    """
    return hashlib.sha256(LAW_SOURCE.read_bytes()).hexdigest()


class _Printer(PythonCodePrinter):
    """Python printer with ``math`` functions and float literals for rationals."""

    def __init__(self):
        super().__init__({"fully_qualified_modules": True, "standard": "python3"})

    def _print_Rational(self, expr):
        return repr(float(expr.p) / float(expr.q))

    def _print_Half(self, expr):
        return "0.5"


class _ArrayPrinter(NumPyPrinter):
    """numpy printer (``numpy.*`` functions, elementwise) with float literals for rationals."""

    def __init__(self):
        super().__init__({"fully_qualified_modules": True})

    def _print_Rational(self, expr):
        return repr(float(expr.p) / float(expr.q))

    def _print_Half(self, expr):
        return "0.5"


def _plain(law):
    """``(substitution to plain symbols, plain symbols by name)``."""
    symbols = law.symbols.as_dict()
    plain = {name: sp.Symbol(name, real=True) for name in _PLAIN}
    return {symbols[name]: plain[name] for name in _PLAIN}, plain


def _doc(summary, args, returns):
    """A numpydoc docstring (indented for a function body) of a generated function."""
    lines = [f'    """{summary}', "", "    Parameters", "    ----------", f"    {', '.join(str(a) for a in args)} : float",
             "        Scalars (or equal-shape arrays for the ``_array`` functions), in SI units.", "",
             "    Returns", "    -------", f"    {returns}", '    """']
    return lines


def _function(name, args, outputs, doc, subs, printer=None):
    """The source of ``def name(args): ... return outputs`` with common subexpressions eliminated."""
    printer = printer or _Printer()
    exprs = [sp.sympify(e).xreplace(subs) for e in outputs]
    replacements, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x_"), optimizations="basic")
    returns = "float" if len(exprs) == 1 else f"tuple of {len(exprs)} float"
    lines = [f"def {name}({', '.join(str(a) for a in args)}):", *_doc(doc, args, returns)]
    for symbol, expr in replacements:
        lines.append(f"    {symbol} = {printer.doprint(expr)}")
    body = ", ".join(printer.doprint(e) for e in reduced)
    lines.append(f"    return {body}" if len(reduced) > 1 else f"    return {body}")
    return "\n".join(lines)


def _coefficients(expr, atom, power_atom, subs):
    """Coefficients ``(c_a, c_p)`` of ``expr = c_a·atom + c_p·power_atom`` (checked exactly)."""
    R, P = sp.Dummy("R"), sp.Dummy("P")
    replaced = sp.expand(sp.expand(expr).subs(power_atom, P).subs(atom, R))
    c_a, c_p = replaced.coeff(R), replaced.coeff(P)
    if sp.simplify(replaced - c_a * R - c_p * P) != 0:
        raise ValueError(f"{expr} is not linear in {atom} and {power_atom}")
    return c_a.xreplace(subs), c_p.xreplace(subs)


def _sources():
    """The generated functions' sources, in order."""
    from pptnc_proof.theory.law import law as make_law, sig

    base = make_law("g", False)
    subs, P = _plain(base)
    S = base.symbols
    out = []
    xi1_bar, xi1 = base.xi1_bar(S.e1), base.xi1(S.e1)
    out.append(_function("virtual", (P["e1"], P["s"], P["k1"], P["c1"], P["l1"]), (xi1_bar, xi1),
                         "(ξ̄1, ξ1) of (27), (26) [recon], printed from the sympy law.", subs))
    slope = sp.diff(xi1, S.e1).replace(sp.DiracDelta, lambda *a: 0).subs(sp.sign(S.e1) ** 2, 1)
    slope_at_zero = sp.limit(slope, S.e1, 0, "+")
    if sp.limit(slope, S.e1, 0, "-") != slope_at_zero:
        raise ValueError("dξ1/de1 has different one-sided limits at e1 = 0")
    printer = _Printer()
    zero = printer.doprint(slope_at_zero.xreplace(subs))
    body = _function("_xi1_slope", (P["e1"], P["s"], P["k1"], P["c1"], P["l1"]), (slope,),
                     "dξ1/de1 of (26) for e1 != 0.", subs)
    out.append(body)
    out.append("\n".join([
        "def xi1_slope(e1, s, k1, c1, l1):",
        *_doc("dξ1/de1 of (26) [recon] (sympy.diff of the law; its limit at e1 = 0 by sympy.limit).",
              ("e1", "s", "k1", "c1", "l1"), "float"),
        "    if e1 == 0.0:",
        f"        return {zero}",
        "    return _xi1_slope(e1, s, k1, c1, l1)"]))
    A = sp.Symbol("A", real=True)
    for suffix, (drive_name, nonsingular) in VARIANTS.items():
        variant = make_law(drive_name, nonsingular)
        s2 = A - S.eta  # (35) with A = x2 − ẏ_d − ξ1
        kappa = variant.kappa_eta(S.eta)
        bar2 = variant.xi2_bar(s2, S.sigma_hat, S.psi2, S.eta)
        network_term = sp.simplify(bar2 - variant.xi2_bar(s2, 0, S.psi2, S.eta))
        tau = variant.tau(s2, S.sigma_hat, S.psi2, S.eta)
        Tau = sp.Symbol("tau", real=True)
        drive = (variant.g(S.tau) if drive_name == "g" else variant.sat(S.tau))
        g_tau = variant.g(S.tau)
        # τ is printed once; drive and g take it as a variable (no re-evaluation of (36))
        body = _function(f"_torque_{suffix}", (A, P["sigma_hat"], P["psi2"], P["eta"], P["s"], P["k2"],
                                              P["c2"], P["l2"], P["a"], P["s0"]),
                         (s2, kappa, network_term, bar2, tau),
                         f"(s2, κ_η, network term, ξ̄2, τ) of (35), (34), (37){', (64)' if nonsingular else ''}, "
                         "(36) [recon].", subs)
        out.append(body)
        out.append(_function(f"_drive_{suffix}", (Tau, P["tau_max"]),
                             (drive.xreplace({S.tau: Tau}), g_tau.xreplace({S.tau: Tau})),
                             f"(drive, g(τ)) of (34) ({drive_name}) and (32) [recon].", subs))
        out.append("\n".join([
            f"def eta_part_{suffix}(A, sigma_hat, psi2, eta, s, k2, c2, l2, a, tau_max, s0):",
            *_doc(f"(s2, κ_η, network term, ξ̄2, τ, drive, g(τ)) with s2 = A − η: (34)–(37) [recon], "
                  f"eta_drive {drive_name!r}{', non-singular (64)' if nonsingular else ''}.",
                  ("A", "sigma_hat", "psi2", "eta", "s", "k2", "c2", "l2", "a", "tau_max", "s0"), "tuple of 7 float"),
            f"    s2, kappa, network, bar2, tau = _torque_{suffix}(A, sigma_hat, psi2, eta, s, k2, c2, l2, a, s0)",
            f"    drive, g_tau = _drive_{suffix}(tau, tau_max)",
            "    return s2, kappa, network, bar2, tau, drive, g_tau"]))
    drive30 = base.sigma_hat_dot(0, S.eta, S.psi2).xreplace({S.eta: sp.Symbol("s2", real=True)})
    out.append(_function("sigma_drive", (sp.Symbol("s2", real=True), P["psi2"], P["a"], P["lam"]), (drive30,),
                         "λ/(2a²) s2² ‖Ψ‖², the forcing of (30) [recon].", subs))
    leak = sp.expand(base.sigma_hat_dot(S.sigma_hat, 0, 0))
    lin, cub = _coefficients(-leak, S.sigma_hat, S.sigma_hat ** 3, subs)
    out.append(_function("sigma_leak", (P["s"], P["r1"], P["r2"], P["lam"]), (lin, cub),
                         "(c1, c3) of the leakage of (30) [recon]: σ̂̇ = drive − (c1 σ̂ + c3 σ̂³).", subs))
    root, cube = _coefficients(base.kappa_eta(S.eta), sig(S.eta, sp.Rational(1, 2)), S.eta ** 3, subs)
    out.append(_function("kappa_coefficients", (P["s"], P["k2"], P["c2"]), (root, cube),
                         "(c_½, c3) of κ_η = c_½ sig^{1/2}(η) + c3 η³ (34) [recon].", subs))
    x = sp.Symbol("x", positive=True)
    u_e1 = (-base.xi1(S.e1)).subs(S.e1, x)
    out.append(_function("loop_u_e1", (x, P["s"], P["k1"], P["c1"], P["l1"]), (u_e1,),
                         "u(x) = −ξ1(x), x > 0: the sampled e1 loop of (26)–(27) [recon].",
                         {**subs, x: sp.Symbol("x")}))
    u_s2 = (-base.tau(S.x2, 0, S.psi2, 0)).subs(S.x2, x)
    out.append(_function("loop_u_s2", (x, P["s"], P["k2"], P["c2"], P["l2"]), (u_s2,),
                         "u(x) = −τ(s2 = x) at σ̂ = η = 0, x > 0: the sampled s2 loop of (36)–(37) [recon].",
                         {**subs, x: sp.Symbol("x")}))
    # array flavour (numpy, elementwise): what the analysis evaluates along recorded runs
    array = _ArrayPrinter()
    out.append(_function("loop_u_e1_array", (x, P["s"], P["k1"], P["c1"], P["l1"]), (u_e1,),
                         "loop_u_e1 elementwise on arrays (numpy).", {**subs, x: sp.Symbol("x")}, array))
    out.append(_function("loop_u_s2_array", (x, P["s"], P["k2"], P["c2"], P["l2"]), (u_s2,),
                         "loop_u_s2 elementwise on arrays (numpy).", {**subs, x: sp.Symbol("x")}, array))
    out.append(_function("_xi1_slope_array", (P["e1"], P["s"], P["k1"], P["c1"], P["l1"]), (slope,),
                         "dξ1/de1 of (26) elementwise, for e1 != 0.", subs, array))
    out.append("\n".join([
        "def xi1_slope_array(e1, s, k1, c1, l1):",
        *_doc("dξ1/de1 of (26) [recon] elementwise (numpy); its limit at e1 = 0 where e1 == 0.",
              ("e1", "s", "k1", "c1", "l1"), "numpy.ndarray"),
        "    e1 = numpy.asarray(e1, dtype=float)",
        "    with numpy.errstate(divide='ignore', invalid='ignore', over='ignore'):",
        "        value = _xi1_slope_array(numpy.where(e1 == 0, 1.0, e1), s, k1, c1, l1)",
        f"    return numpy.where(e1 == 0, {zero}, value)"]))
    out.append(_function("kappa_eta_array", (P["eta"], P["s"], P["k2"], P["c2"]), (base.kappa_eta(S.eta),),
                         "κ_η of (34) [recon] elementwise (numpy).", subs, array))
    for drive_name in ("g", "sat"):
        variant = make_law(drive_name, False)
        out.append(_function(f"eta_dot_{drive_name}_array", (P["eta"], P["tau"], P["s"], P["k2"], P["c2"],
                                                              P["tau_max"]),
                             (variant.eta_dot(S.eta, S.tau),),
                             f"η̇ of (34) [recon], drive {drive_name}, elementwise (numpy).", subs, array))
    out.append(_function("sigma_hat_dot_array", (P["sigma_hat"], sp.Symbol("s2", real=True), P["psi2"], P["s"],
                                                 P["a"], P["lam"], P["r1"], P["r2"]),
                         (base.sigma_hat_dot(S.sigma_hat, S.x2, S.psi2).xreplace({S.x2: sp.Symbol("s2", real=True)}),),
                         "σ̂̇ of (30) [recon] elementwise (numpy).", subs, array))
    return out


HEADER = '''"""GENERATED by ``python -m pptnc_proof.dynamics.lawgen`` from :mod:`pptnc_proof.theory.law`; do not edit.

The numeric form of the PPTNC law (Sai, Xu & Zhang 2023, eqs. (25)–(37), (64)
[recon]): plain Python functions of scalars (``math``), compiled by numba in
:mod:`pptnc_proof.dynamics.kernel` and called directly elsewhere.
"""

import functools
import math

import numpy

#: SHA-256 of pptnc_proof/theory/law.py when this file was generated.
LAW_SOURCE_SHA256 = "{digest}"
'''


def generate_source():
    """The source of :mod:`pptnc_proof.dynamics.law_generated`.

    Returns
    -------
    str
    """
    functions = _sources()
    names = [f.split("(", 1)[0][4:] for f in functions if not f.startswith("def _")]
    header = HEADER.format(digest=law_source_hash()) + "\n__all__ = [" + ", ".join(f'"{n}"' for n in names) + "]\n"
    return "\n\n\n".join([header] + functions) + "\n"


def write(path=None):
    """Write :func:`generate_source` to :data:`TARGET` (or ``path``), atomically.

    Parameters
    ----------
    path : str or pathlib.Path, optional

    Returns
    -------
    pathlib.Path
    """
    from pptnc_proof.output import atomic_write_text

    return atomic_write_text(Path(path) if path else TARGET, generate_source())


if __name__ == "__main__":  # pragma: no cover
    print(write())
