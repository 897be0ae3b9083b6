"""The closed loop of one joint as the prover sees it: symbols, V̇, the proof's model of it, its gaps.

Variables per joint (Sai, Xu & Zhang 2023, eqs. (24) [text] and (25)–(38), see docs/reconstruction.md):

* states — ``e1, s2, η`` (real), ``σ̃ = σ − σ̂`` (real);
* unknowns — ``σ = ‖W*‖² ≥ 0``, ``P = ‖Ψ(Z)‖² ∈ [0, nodes]``, the network
  term ``w = W*ᵀΨ`` with ``w² ≤ σP`` (Cauchy–Schwarz), the approximation
  error ``Δ = F − w`` with ``|Δ| ≤ δ`` (assumed on Ω_Z), the disturbance
  ``d`` with ``|d| ≤ d̄`` (assumed), ``ς = sat(τ) − g(τ)`` with ``|ς| ≤ Δ̄``
  ((31)–(33); listed as assumed: this checker does not prove it), the input gain ``b = M_ii⁻¹ > 0``;
* parameters — the gains of the law, ``s = γ/T_c``, ``ρ``, ``τ_max``,
  ``k_min ≤ min{k1, k2}``, ``c_min ≤ min{c1, c2}`` (minima over every joint).

:class:`ClosedLoopModel` derives V̇ from the law (:func:`pptnc_proof.theory.lyapunov.vdot_closed_loop`),
writes down the form the proof assumes — ``ė1 = s2 + ξ1`` and
``ṡ2 = F − e1 + ς + d + κ_η + τ`` (input gain 1) — and lets sympy compute
the difference: the proof's gaps. The constants α, β, Λ1, Λ2 are taken from
:func:`pptnc_proof.theory.theorem.constants_expr` (with ``γ/T_c = s``) and
can be replaced (mutants) through :meth:`ProofConstants.replace`.
"""

from dataclasses import dataclass, field, fields, replace
from fractions import Fraction
from functools import cached_property

import sympy as sp

from pptnc_proof.theory.constants import expression as _constant_expression
from pptnc_proof.theory.law import LawSymbols, PPTNCLaw
from pptnc_proof.theory.lyapunov import Lyapunov, vdot_closed_loop
from pptnc_proof.theory.proof.symbolic import plain

__all__ = ["ProofSymbols", "ProofConstants", "theorem_constants_expr", "ProofSetting", "ClosedLoopModel",
           "GapTerm", "RHO_MAX_SQUARED"]

#: ``ρ < (2/3)^{3/2}`` of Theorem 1, as ``ρ² < (2/3)³ = 8/27``: the square of the constant ``rho_max``
#: (:func:`pptnc_proof.theory.theorem.rho_max`, solved from β's leakage branch).
RHO_MAX_SQUARED = sp.expand(_constant_expression("rho_max") ** 2)


@dataclass(frozen=True)
class ProofSymbols:
    """The law's symbols and the proof's extra ones (see the module docstring).

    Attributes
    ----------
    law : LawSymbols
        ``e1, x2, dy_d, eta, sigma_hat, tau, psi2`` and the gains.
    sigma, sigma_tilde, s2, f, d, F, ddy_d, varsigma, w, Delta, b : sympy.Symbol
        ``σ ≥ 0``, ``σ̃``, ``s2``, the plant's ``f``, ``d``, F (29), ``ÿ_d``,
        ``ς``, ``w = W*ᵀΨ``, ``Δ``, ``b > 0``.
    delta, d_bar, Delta_bar, rho, k_min, c_min, nodes : sympy.Symbol
        ``δ, d̄, Δ̄ ≥ 0``; ``ρ, k_min, c_min, nodes > 0``.
    """

    law: LawSymbols
    sigma: sp.Symbol
    sigma_tilde: sp.Symbol
    s2: sp.Symbol
    f: sp.Symbol
    d: sp.Symbol
    F: sp.Symbol
    ddy_d: sp.Symbol
    varsigma: sp.Symbol
    w: sp.Symbol
    Delta: sp.Symbol
    b: sp.Symbol
    delta: sp.Symbol
    d_bar: sp.Symbol
    Delta_bar: sp.Symbol
    rho: sp.Symbol
    k_min: sp.Symbol
    c_min: sp.Symbol
    nodes: sp.Symbol

    @classmethod
    def make(cls, law_symbols=None):
        """The standard symbols (law symbols from :meth:`LawSymbols.make`).

        Parameters
        ----------
        law_symbols : LawSymbols, optional

        Returns
        -------
        ProofSymbols
        """
        real = dict(real=True)
        return cls(
            law=law_symbols or LawSymbols.make(),
            sigma=sp.Symbol(r"\sigma", nonnegative=True),
            sigma_tilde=sp.Symbol(r"\tilde{\sigma}", real=True),
            s2=sp.Symbol("s_2", **real), f=sp.Symbol("f", **real), d=sp.Symbol("d", **real),
            F=sp.Symbol("F", **real), ddy_d=sp.Symbol(r"\ddot{y}_d", **real),
            varsigma=sp.Symbol(r"\varsigma", **real), w=sp.Symbol("w", **real),
            Delta=sp.Symbol(r"\Delta", **real), b=sp.Symbol("b", positive=True),
            delta=sp.Symbol(r"\delta", nonnegative=True), d_bar=sp.Symbol(r"\bar{d}", nonnegative=True),
            Delta_bar=sp.Symbol(r"\bar{\Delta}", nonnegative=True), rho=sp.Symbol(r"\rho", positive=True),
            k_min=sp.Symbol("k_{min}", positive=True), c_min=sp.Symbol("c_{min}", positive=True),
            nodes=sp.Symbol("N", positive=True))

    def __getattr__(self, name):
        law = object.__getattribute__(self, "law")
        return getattr(law, name)

    def by_name(self):
        """Every symbol by field name (the law's included).

        Returns
        -------
        dict of str to sympy.Symbol
        """
        out = self.law.as_dict()
        out.update({f.name: getattr(self, f.name) for f in fields(self) if f.name != "law"})
        return out

    @property
    def parameters(self):
        """Names of the controller parameters a scenario fixes (the rest stay variables)."""
        return ("s", "k1", "k2", "c1", "c2", "l1", "l2", "a", "lam", "r1", "r2", "rho", "tau_max",
                "k_min", "c_min", "nodes", "s0", "d_bar")


@dataclass(frozen=True)
class ProofConstants:
    """α, β, Λ1, Λ2 of Theorem 1 as sympy expressions in :class:`ProofSymbols` (``γ/T_c = s``).

    Attributes
    ----------
    alpha, beta, Lambda1, Lambda2 : sympy.Expr
    source : str
        Where they come from (``"theory.theorem.constants_expr"`` or ``"mutant: …"``).
    """

    alpha: sp.Expr
    beta: sp.Expr
    Lambda1: sp.Expr
    Lambda2: sp.Expr
    source: str = "pptnc_proof.theory.theorem.constants_expr"

    def replace(self, source="mutant", **changes):
        """A copy with some constants replaced (to build mutants without editing source).

        Parameters
        ----------
        source : str, optional
            A label for the changed set.
        **changes : sympy.Expr
            New ``alpha``, ``beta``, ``Lambda1`` or ``Lambda2``.

        Returns
        -------
        ProofConstants
        """
        return replace(self, source=source, **changes)


def theorem_constants_expr(sym, eta_drive="g"):
    """α, β, Λ1, Λ2 from the theory module, rewritten in the prover's symbols with ``γ/T_c = s``.

    Sai, Xu & Zhang 2023, Theorem 1 [text], eqs. (28), (62) [recon]; the
    expressions are :func:`pptnc_proof.theory.theorem.constants_expr`'s (no
    formula is retyped here), with ``T_c = γ/s``.

    Parameters
    ----------
    sym : ProofSymbols
    eta_drive : {"g", "sat"}, optional

    Returns
    -------
    ProofConstants
    """
    from pptnc_proof.theory.theorem import constants_expr

    C = constants_expr(eta_drive)
    T = C["symbols"]
    names = {"rho": sym.rho, "k_min": sym.k_min, "c_min": sym.c_min, "a": sym.a, "l1": sym.l1, "l2": sym.l2,
             "r1": sym.r1, "r2": sym.r2, "lam": sym.lam, "Delta_bar": sym.Delta_bar, "d_bar": sym.d_bar,
             "delta": sym.delta, "sigma": sym.sigma}
    mapping = {T[key]: value for key, value in names.items()}
    mapping[T["Tc"]] = C["gamma"] / sym.s  # γ/T_c = s

    def conv(expr):
        return sp.sympify(expr).xreplace(mapping)

    return ProofConstants(alpha=conv(C["alpha"]), beta=conv(C["beta"]), Lambda1=conv(C["Lambda1"]),
                          Lambda2=conv(C["Lambda2"]))


def _exact(value):
    """The exact binary fraction of a float (or an int/Fraction) as a sympy Rational."""
    frac = Fraction(value) if not isinstance(value, float) else Fraction(*value.as_integer_ratio())
    return sp.Rational(frac.numerator, frac.denominator)


@dataclass(frozen=True)
class ProofSetting:
    """Which parameters the obligations are quantified over.

    ``general``: every parameter is a variable constrained by Theorem 1's
    hypotheses (positivity from the symbols' assumptions, ``ρ² < 8/27``,
    ``k_min ≤ k1, k2``, ``c_min ≤ c1, c2``, ``P ≤ nodes``). ``scenario``: the
    controller parameters are the exact binary fractions of the scenario's
    floats, d̄ is the file's bound and Δ̄ = τ_max(1 − tanh 1) (33); the unknown
    network constants σ and δ stay variables (every step is proved for all of
    their values).

    Attributes
    ----------
    mode : {"scenario", "general"}
    label : str
    values : dict of sympy.Symbol to sympy.Rational
    hypotheses : tuple of sympy relations
        The parameter hypotheses of the general mode (empty for a scenario,
        whose numbers are checked instead).
    eta_drive : str
    nonsingular : bool
    numbers : dict
        The scenario's numbers by name (floats), for the report.
    b_range : tuple of float or None
        ``(min, max)`` of the arm's input gain over sampled poses, passed in
        by the analysis layer.
    b_sampling : str
        How ``b_range`` was obtained (``"over N poses ..."``), printed with it.
    joints : tuple of int
        The (1-based) joints these gains belong to.
    witness : dict of sympy.Symbol to sympy.Rational
        General mode: one admissible parameter point (gains 1, ρ = 1/2) where
        counterexamples are searched first — a counterexample there refutes the
        claim "for all parameters" as well as any other.
    """

    mode: str
    label: str
    values: dict = field(default_factory=dict)
    hypotheses: tuple = ()
    eta_drive: str = "g"
    nonsingular: bool = False
    numbers: dict = field(default_factory=dict)
    b_range: tuple | None = None
    joints: tuple = ()
    b_sampling: str = ""
    witness: dict = field(default_factory=dict)

    @classmethod
    def general(cls, sym, eta_drive="g", nonsingular=False):
        """Every parameter a variable satisfying Theorem 1's hypotheses.

        Parameters
        ----------
        sym : ProofSymbols
        eta_drive : {"g", "sat"}, optional
        nonsingular : bool, optional

        Returns
        -------
        ProofSetting
        """
        hyps = (sp.Lt(sym.rho ** 2, RHO_MAX_SQUARED), sp.Le(sym.k_min, sym.k1), sp.Le(sym.k_min, sym.k2),
                sp.Le(sym.c_min, sym.c1), sp.Le(sym.c_min, sym.c2), sp.Le(sym.psi2, sym.nodes))
        one = sp.Integer(1)
        witness = {x: one for x in (sym.s, sym.k1, sym.k2, sym.c1, sym.c2, sym.l1, sym.l2, sym.a, sym.lam,
                                    sym.r1, sym.r2, sym.tau_max, sym.k_min, sym.c_min, sym.nodes, sym.s0)}
        witness[sym.rho] = sp.Rational(1, 2)
        return cls(mode="general", label="general: every parameter satisfying Theorem 1's hypotheses",
                   hypotheses=hyps, eta_drive=eta_drive, nonsingular=nonsingular, witness=witness)

    @classmethod
    def scenario(cls, sym, label, numbers, eta_drive="g", b_range=None, joints=(), b_sampling=""):
        """Parameters fixed to a scenario's numbers (exact binary fractions of its floats).

        Parameters
        ----------
        sym : ProofSymbols
        label : str
        numbers : dict of str to float
            Keys of :attr:`ProofSymbols.parameters` (``s0 > 0`` selects (64));
            Δ̄ follows from ``tau_max`` for the paper's drive — from
            ``Delta_bar_tau_max`` (the largest limit over the joints) when given.
        eta_drive : {"g", "sat"}, optional
        b_range : tuple of float, optional
        joints : tuple of int, optional
        b_sampling : str, optional
            How ``b_range`` was obtained (``"over N poses ..."``).

        Returns
        -------
        ProofSetting
        """
        names = sym.by_name()
        values = {names[key]: _exact(value) for key, value in numbers.items() if key in sym.parameters}
        if sym.tau_max in values and eta_drive == "g":
            largest = _exact(numbers.get("Delta_bar_tau_max", numbers["tau_max"]))  # Λ1 takes the largest Δ̄_i
            values[sym.Delta_bar] = largest * (1 - sp.tanh(1))  # (33) [recon]
        nonsingular = float(numbers.get("s0", 0.0)) > 0
        hyps = (sp.Le(sym.psi2, values[sym.nodes]),) if sym.nodes in values else ()
        return cls(mode="scenario", label=label, values=values, hypotheses=hyps, eta_drive=eta_drive,
                   nonsingular=nonsingular, numbers=dict(numbers), b_range=b_range, joints=tuple(joints),
                   b_sampling=b_sampling)

    def fix(self, expr):
        """Substitute the scenario's numbers into an expression or relation.

        Parameters
        ----------
        expr : sympy.Basic

        Returns
        -------
        sympy.Basic
        """
        return sp.sympify(expr).xreplace(self.values) if self.values else sp.sympify(expr)


@dataclass(frozen=True)
class GapTerm:
    """One term of ``V̇_derived − V̇_proof`` as sympy found it.

    Attributes
    ----------
    name : str
        Plain-text name, e.g. ``"e1*eta"``, ``"s2*(b-1)*g(tau)"``.
    expr : sympy.Expr
    latex : str
    assumption : sympy relation
        The extra assumption under which the term vanishes (``η = 0`` or ``b = 1``).
    assumption_text : str
    """

    name: str
    expr: sp.Expr
    latex: str
    assumption: object
    assumption_text: str


class ClosedLoopModel:
    """The closed loop of one joint, V̇ derived from the law, the proof's model, the gaps.

    Parameters
    ----------
    law : PPTNCLaw, optional
        The law (default: the paper's, drive and variant from ``setting``);
        pass a subclass to build a mutant.
    constants : ProofConstants, optional
        Default :func:`theorem_constants_expr`.
    symbols : ProofSymbols, optional
    eta_drive : {"g", "sat"}, optional
    nonsingular : bool, optional
    """

    def __init__(self, law=None, constants=None, symbols=None, eta_drive="g", nonsingular=False):
        self.sym = symbols or ProofSymbols.make(law.symbols if law is not None else None)
        self.law = law or PPTNCLaw(eta_drive, nonsingular, symbols=self.sym.law)
        self.eta_drive = self.law.eta_drive
        self.constants = constants or theorem_constants_expr(self.sym, self.eta_drive)

    # ---------------------------------------------------------------- the derivative

    @cached_property
    def derivation(self):
        """:class:`pptnc_proof.theory.lyapunov.VdotDerivation` of this law."""
        return vdot_closed_loop(self.law, self.sym)

    @cached_property
    def lyapunov(self):
        """V (38) in ``e1, s2, σ̃``."""
        return Lyapunov(self.sym.e1, self.sym.s2, self.sym.sigma_tilde, self.sym.lam)

    @property
    def sigma_hat(self):
        """``σ̂ = σ − σ̃``."""
        return self.sym.sigma - self.sym.sigma_tilde

    @cached_property
    def sigma_hat_dot(self):
        """σ̂̇ of the law (30), in the proof's variables."""
        return self.law.sigma_hat_dot(self.sigma_hat, self.sym.s2, self.sym.psi2)

    @cached_property
    def tau(self):
        """The commanded torque τ of the law (36) as a function of the proof's variables."""
        return self.law.tau(self.sym.s2, self.sigma_hat, self.sym.psi2, self.sym.eta)

    @cached_property
    def Vdot_proof(self):
        """The V̇ the proof works with, (38)–(42) [recon]: ``e1(s2 + ξ1) + s2(F − e1 + ς + d + κ_η + τ) − σ̃σ̂̇/λ``.

        ``ς`` is absent for the ``"sat"`` drive (its ṡ2 has no saturation gap).

        Returns
        -------
        sympy.Expr
        """
        S, L = self.sym, self.law
        gap = S.varsigma if self.eta_drive == "g" else 0
        return (S.e1 * (S.s2 + L.xi1(S.e1))
                + S.s2 * (S.F - S.e1 + gap + S.d + L.kappa_eta(S.eta) + S.tau)
                - S.sigma_tilde * self.sigma_hat_dot / S.lam)

    @cached_property
    def gap(self):
        """``V̇_derived − V̇_proof``, expanded by sympy (τ kept as the symbol of the commanded torque)."""
        return sp.expand(self.derivation.Vdot - self.Vdot_proof)

    @cached_property
    def gap_terms(self):
        """The gap split by sympy: the part that survives ``b = 1``, then each term carrying ``b − 1``.

        Returns
        -------
        tuple of GapTerm
        """
        S, L = self.sym, self.law
        at_unit_gain = sp.expand(self.gap.subs(S.b, 1))
        rest = sp.expand(self.gap - at_unit_gain)
        carried = sp.expand(sp.cancel(rest / (S.b - 1))) if rest != 0 else sp.Integer(0)
        g_fn, sat_fn = sp.Function("g")(S.tau), sp.Function("sat")(S.tau)

        def pretty(expr):
            return expr.subs(L.g(S.tau), g_fn).subs(L.sat(S.tau), sat_fn)

        terms = []
        for term in sp.Add.make_args(at_unit_gain):
            if term == 0:
                continue
            assumption = sp.Eq(S.eta, 0) if term.has(S.eta) else sp.Eq(term, 0)
            text = "eta = 0" if term.has(S.eta) else f"{plain(pretty(term))} = 0"
            terms.append(GapTerm(plain(pretty(term)), term, sp.latex(pretty(term)), assumption, text))
        for term in sp.Add.make_args(carried):
            if term == 0:
                continue
            shown = pretty(term)
            factors = sp.Mul.make_args(shown)
            if S.s2 in factors:
                name = "s2*(b-1)*" + plain(sp.Mul(*[f for f in factors if f != S.s2]))
            else:
                name = "(b-1)*" + plain(shown)
            terms.append(GapTerm(name, (S.b - 1) * term, sp.latex(sp.Mul(S.b - 1, shown, evaluate=False)),
                                 sp.Eq(S.b, 1), "b = 1"))
        return tuple(terms)

    def fix_tau(self, expr):
        """Substitute the law's τ (36) for the torque symbol (so τ is a function of the state).

        Parameters
        ----------
        expr : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        return sp.sympify(expr).xreplace({self.sym.tau: self.tau})

    # ---------------------------------------------------------------- the proof's right-hand side

    @cached_property
    def rhs_62(self):
        """``−(γ/T_c)(α V^{3/4} + (β/3) V²) + Λ2`` (eq. (62) [recon]), with ``γ/T_c = s``."""
        C, S = self.constants, self.sym
        V = self.lyapunov.V
        return -S.s * (C.alpha * V ** sp.Rational(3, 4) + C.beta / 3 * V ** 2) + C.Lambda2  # (62)

    def state_hypotheses(self):
        """The hypotheses on the unknowns, with their justification.

        Returns
        -------
        list of tuple (sympy relation, str, str)
            ``(relation, kind, justification)`` with kind ``"theorem"``
            (proved elsewhere), ``"lemma"`` or ``"assumed"``.
        """
        S = self.sym
        out = [
            (sp.Le(S.w ** 2, S.sigma * S.psi2), "theorem",
             "Cauchy–Schwarz: |W*ᵀΨ|² ≤ ‖W*‖²‖Ψ‖² = σP"),
            (sp.Le(S.Delta ** 2, S.delta ** 2), "assumed",
             "network approximation |F − W*ᵀΨ| ≤ δ on Ω_Z (assumed; the audit estimates δ)"),
            (sp.Le(S.d ** 2, S.d_bar ** 2), "assumed", "disturbance bound |d| ≤ d̄ (assumed; the audit measures d)"),
            (sp.Le(S.psi2, S.nodes), "theorem", "0 ≤ ‖Ψ‖² ≤ nodes (each Gaussian is in (0, 1])"),
        ]
        if self.eta_drive == "g":
            out.append((sp.Le(S.varsigma ** 2, S.Delta_bar ** 2), "assumed",
                        "|sat(τ) − g(τ)| ≤ Δ̄ = τ_max(1 − tanh 1), (31)–(33) (assumed here; the audit checks it)"))
        return out
