"""The PPTNC law of one joint as sympy expressions: the single symbolic source of (20), (25)–(37), (64).

Sai, Xu & Zhang 2023, eqs. (20), (25)–(37) and the non-singular variant (64);
(26), (27), (30), (32)–(37) and (64) are the project's reconstructions
[recon] of displays lost from the paper (``docs/reconstruction.md``). With
``s = γ/T_c`` and ``sig^a(x) = |x|^a sign(x)``::

    e1  = x1 − y_d                                                  (25) [text]
    ξ̄1 = s (k1 sig^{1/2}(e1) + (c1/2) e1³)                         (27) [recon]
    ξ1  = −ξ̄1 tanh(e1 ξ̄1 / l1)                                     (26) [recon]
    s2  = x2 − ẏ_d − ξ1 − η                                         (35) [recon]
    σ̂̇ = λ/(2a²) s2² ‖Ψ‖² − s (r1 σ̂ + (r2/λ) σ̂³)                  (30) [recon]
    g(τ) = τ_max tanh(τ/τ_max),  Δ̄ = τ_max (1 − tanh 1)            (31)–(33) [recon]
    sat(τ) = min(max(τ, −τ_max), τ_max)                             (20) [text]
    κ_η = s (k2 sig^{1/2}(η) + (c2/2) η³)                           (34) [recon]
    η̇  = −κ_η + (g(τ) − τ)     [or sat(τ) − τ: eta_drive = "sat"]  (34) [recon]
    ξ̄2 = s (k2 sig^{1/2}(s2) + (c2/2) s2³) + σ̂ s2 ‖Ψ‖²/(2a²) + (3/2) s2 + κ_η  (37) [recon]
    τ   = −ξ̄2 tanh(s2 ξ̄2 / l2)                                     (36) [recon]

(64) [recon]: with ``s0 > 0``, ``sig^{1/2}(s2)`` in (37) becomes
``s2 (s2² + s0²)^{−1/4}``.

The expressions are written in the per-joint symbols of :class:`LawSymbols`;
``‖Ψ‖²`` enters as one nonnegative symbol ``psi2`` (the network's input Z is
not needed by the law, only this norm). The numeric evaluators of
:mod:`pptnc_proof.dynamics.law` and the controller's hot path are tested
against :meth:`PPTNCLaw.numeric`, and the proof checker reasons about these
very expressions.
"""

from dataclasses import dataclass, fields
from functools import cached_property

import sympy as sp

__all__ = ["LawSymbols", "LawTerm", "PPTNCLaw", "sig", "TERMS", "law"]


def sig(x, power):
    """``sig^a(x) = |x|^a sign(x)`` as a sympy expression (Sai, Xu & Zhang 2023, notation of Sect. 2).

    Parameters
    ----------
    x : sympy.Expr
    power : sympy.Expr or number

    Returns
    -------
    sympy.Expr
    """
    return sp.sign(x) * sp.Abs(x) ** power


@dataclass(frozen=True)
class LawSymbols:
    """The sympy symbols of one joint's law: signals (real) and gains (positive).

    Attributes
    ----------
    e1, x2, dy_d, eta, sigma_hat, tau : sympy.Symbol
        Tracking error (25), joint velocity, reference velocity ẏ_d, the
        compensator state η, the weight estimate σ̂, a commanded torque (the
        argument of g and sat).
    psi2 : sympy.Symbol
        ``‖Ψ(Z)‖² ≥ 0``.
    s, k1, k2, c1, c2, l1, l2, a, lam, r1, r2, tau_max, s0 : sympy.Symbol
        ``γ/T_c``, the gains of (26)–(37), ``τ_max`` and ``s0`` of (64).
    """

    e1: sp.Symbol
    x2: sp.Symbol
    dy_d: sp.Symbol
    eta: sp.Symbol
    sigma_hat: sp.Symbol
    tau: sp.Symbol
    psi2: sp.Symbol
    s: sp.Symbol
    k1: sp.Symbol
    k2: sp.Symbol
    c1: sp.Symbol
    c2: sp.Symbol
    l1: sp.Symbol
    l2: sp.Symbol
    a: sp.Symbol
    lam: sp.Symbol
    r1: sp.Symbol
    r2: sp.Symbol
    tau_max: sp.Symbol
    s0: sp.Symbol

    @classmethod
    def make(cls):
        """The standard symbols (signals real, ``psi2`` nonnegative, gains positive).

        Returns
        -------
        LawSymbols
        """
        latex = {"e1": "e_1", "x2": "x_2", "dy_d": r"\dot{y}_d", "eta": r"\eta", "sigma_hat": r"\hat{\sigma}",
                 "tau": r"\tau", "psi2": r"\|\Psi\|^2", "k1": "k_1", "k2": "k_2", "c1": "c_1", "c2": "c_2",
                 "l1": "l_1", "l2": "l_2", "lam": r"\lambda", "r1": "r_1", "r2": "r_2",
                 "tau_max": r"\tau_{max}", "s0": "s_0"}
        signals = ("e1", "x2", "dy_d", "eta", "sigma_hat", "tau")
        values = {}
        for f in fields(cls):
            name = latex.get(f.name, f.name)
            if f.name in signals:
                values[f.name] = sp.Symbol(name, real=True)
            elif f.name == "psi2":
                values[f.name] = sp.Symbol(name, nonnegative=True)
            else:
                values[f.name] = sp.Symbol(name, positive=True)
        return cls(**values)

    def as_dict(self):
        """The symbols by field name.

        Returns
        -------
        dict of str to sympy.Symbol
        """
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class LawTerm:
    """One named quantity of the law: its expression, equation number, tag and meaning.

    Attributes
    ----------
    name : str
        Identifier (``"xi1_bar"``, ``"tau"``, ...).
    equation : str
        The paper's equation number, e.g. ``"(27)"``.
    tag : str
        ``"text"``, ``"derived"`` or ``"recon"`` (``docs/reconstruction.md``).
    meaning : str
        One line.
    expr : sympy.Expr
        The expression in :class:`LawSymbols` (earlier terms substituted).
    """

    name: str
    equation: str
    tag: str
    meaning: str
    expr: sp.Expr

    def latex(self):
        """``name = expr`` in LaTeX.

        Returns
        -------
        str
        """
        return sp.latex(self.expr)


#: ``name -> (equation, tag, meaning)`` of every term, in evaluation order.
TERMS = {
    "xi1_bar": ("(27)", "recon", "magnitude of the virtual control"),
    "xi1": ("(26)", "recon", "virtual control, smoothed by tanh (Lemma 3)"),
    "s2": ("(35)", "recon", "second error variable, shifted by the compensator state"),
    "kappa_eta": ("(34)", "recon", "decay of the compensator state"),
    "xi2_bar": ("(37)", "recon", "magnitude of the torque law"),
    "tau": ("(36)", "recon", "commanded torque, smoothed by tanh (Lemma 3)"),
    "g_tau": ("(32)", "recon", "smooth model of the actuator saturation"),
    "sat_tau": ("(20)", "text", "actuator saturation"),
    "eta_dot": ("(34)", "recon", "auxiliary (saturation-compensator) system"),
    "sigma_hat_dot": ("(30)", "recon", "adaptive law of the network weight norm"),
    "Delta_bar": ("(33)", "recon", "bound of |sat(tau) - g(tau)|"),
}


class PPTNCLaw:
    """The law of one joint as sympy expressions that evaluate, print and explain themselves.

    Sai, Xu & Zhang 2023, eq. (20) [text], eqs. (25)–(37), (64) [recon]; see the module
    docstring.

    Parameters
    ----------
    eta_drive : {"g", "sat"}, optional
        The drive of (34): ``g(τ) − τ`` (the paper's) or ``sat(τ) − τ`` (the
        variant without ς in ``ṡ2``).
    nonsingular : bool, optional
        Use (64) (``s2 (s2² + s0²)^{−1/4}`` for ``sig^{1/2}(s2)``) in (37).
    symbols : LawSymbols, optional
        The symbols to write the expressions in (default :meth:`LawSymbols.make`).

    Examples
    --------
    >>> law = PPTNCLaw()
    >>> law["xi1_bar"].expr
    s*(c_1*e_1**3/2 + k_1*sqrt(Abs(e_1))*sign(e_1))
    """

    def __init__(self, eta_drive="g", nonsingular=False, symbols=None):
        if eta_drive not in ("g", "sat"):
            raise ValueError(f"eta_drive must be 'g' or 'sat', got {eta_drive!r}")
        self.eta_drive = eta_drive
        self.nonsingular = bool(nonsingular)
        self.symbols = symbols or LawSymbols.make()

    # ------------------------------------------------------------ the formulas

    def xi1_bar(self, e1):
        """``ξ̄1 = s (k1 sig^{1/2}(e1) + (c1/2) e1³)`` (eq. (27) [recon]).

        Parameters
        ----------
        e1 : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        S = self.symbols
        return S.s * (S.k1 * sig(e1, sp.Rational(1, 2)) + S.c1 / 2 * e1 ** 3)  # (27)

    def xi1(self, e1):
        """``ξ1 = −ξ̄1 tanh(e1 ξ̄1 / l1)`` (eq. (26) [recon]).

        Parameters
        ----------
        e1 : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        bar = self.xi1_bar(e1)
        return -bar * sp.tanh(e1 * bar / self.symbols.l1)  # (26)

    def s2(self, e1, x2, dy_d, eta):
        """``s2 = x2 − ẏ_d − ξ1 − η`` (eq. (35) [recon]).

        Parameters
        ----------
        e1, x2, dy_d, eta : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        return x2 - dy_d - self.xi1(e1) - eta  # (35)

    def kappa_eta(self, eta):
        """``κ_η = s (k2 sig^{1/2}(η) + (c2/2) η³)`` (eq. (34) [recon]).

        Parameters
        ----------
        eta : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        S = self.symbols
        return S.s * (S.k2 * sig(eta, sp.Rational(1, 2)) + S.c2 / 2 * eta ** 3)  # (34)

    def root2(self, s2):
        """``sig^{1/2}(s2)`` of (37), or ``s2 (s2² + s0²)^{−1/4}`` of (64) when non-singular [recon].

        Parameters
        ----------
        s2 : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        if self.nonsingular:
            return s2 * (s2 ** 2 + self.symbols.s0 ** 2) ** sp.Rational(-1, 4)  # (64)
        return sig(s2, sp.Rational(1, 2))  # (37)

    def xi2_bar(self, s2, sigma_hat, psi2, eta):
        """``ξ̄2 = s (k2 sig^{1/2}(s2) + (c2/2) s2³) + σ̂ s2 ‖Ψ‖²/(2a²) + (3/2) s2 + κ_η`` (eq. (37) [recon]).

        Parameters
        ----------
        s2, sigma_hat, psi2, eta : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        S = self.symbols
        return (S.s * (S.k2 * self.root2(s2) + S.c2 / 2 * s2 ** 3) + sigma_hat * s2 * psi2 / (2 * S.a ** 2)
                + sp.Rational(3, 2) * s2 + self.kappa_eta(eta))  # (37)

    def tau(self, s2, sigma_hat, psi2, eta):
        """``τ = −ξ̄2 tanh(s2 ξ̄2 / l2)`` (eq. (36) [recon]).

        Parameters
        ----------
        s2, sigma_hat, psi2, eta : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        bar = self.xi2_bar(s2, sigma_hat, psi2, eta)
        return -bar * sp.tanh(s2 * bar / self.symbols.l2)  # (36)

    def g(self, tau):
        """``g(τ) = τ_max tanh(τ/τ_max)`` (eq. (32) [recon]).

        Parameters
        ----------
        tau : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        t = self.symbols.tau_max
        return t * sp.tanh(tau / t)  # (32)

    def sat(self, tau):
        """``sat(τ) = min(max(τ, −τ_max), τ_max)`` (eq. (20) [text]).

        Parameters
        ----------
        tau : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        t = self.symbols.tau_max
        return sp.Min(sp.Max(tau, -t), t)  # (20)

    def eta_dot(self, eta, tau):
        """``η̇ = −κ_η + (g(τ) − τ)``, or ``sat(τ) − τ`` for ``eta_drive = "sat"`` (eq. (34) [recon]).

        Parameters
        ----------
        eta, tau : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        drive = self.g(tau) if self.eta_drive == "g" else self.sat(tau)
        return -self.kappa_eta(eta) + (drive - tau)  # (34)

    def sigma_hat_dot(self, sigma_hat, s2, psi2):
        """``σ̂̇ = λ/(2a²) s2² ‖Ψ‖² − s (r1 σ̂ + (r2/λ) σ̂³)`` (eq. (30) [recon]).

        Parameters
        ----------
        sigma_hat, s2, psi2 : sympy.Expr

        Returns
        -------
        sympy.Expr
        """
        S = self.symbols
        return (S.lam / (2 * S.a ** 2) * s2 ** 2 * psi2
                - S.s * (S.r1 * sigma_hat + S.r2 / S.lam * sigma_hat ** 3))  # (30)

    def Delta_bar(self):
        """``Δ̄ = τ_max (1 − tanh 1)``, the bound of ``|sat(τ) − g(τ)|`` (eqs. (31)–(33) [recon]).

        Returns
        -------
        sympy.Expr
        """
        return self.symbols.tau_max * (1 - sp.tanh(1))  # (33)

    # ------------------------------------------------------------ the closed set of terms

    @cached_property
    def terms(self):
        """Every term of :data:`TERMS` in the state symbols, earlier terms substituted.

        ``s2`` is expressed through ``x2`` (35), the torque through ``s2``;
        ``g_tau``, ``sat_tau`` and ``eta_dot`` take the symbol ``tau`` (the
        commanded torque is an input of the actuator model, and the digital
        schemes evaluate them at a torque of their choice).

        Returns
        -------
        dict of str to LawTerm
        """
        S = self.symbols
        s2 = self.s2(S.e1, S.x2, S.dy_d, S.eta)
        exprs = {
            "xi1_bar": self.xi1_bar(S.e1),
            "xi1": self.xi1(S.e1),
            "s2": s2,
            "kappa_eta": self.kappa_eta(S.eta),
            "xi2_bar": self.xi2_bar(s2, S.sigma_hat, S.psi2, S.eta),
            "tau": self.tau(s2, S.sigma_hat, S.psi2, S.eta),
            "g_tau": self.g(S.tau),
            "sat_tau": self.sat(S.tau),
            "eta_dot": self.eta_dot(S.eta, S.tau),
            "sigma_hat_dot": self.sigma_hat_dot(S.sigma_hat, s2, S.psi2),
            "Delta_bar": self.Delta_bar(),
        }
        return {name: LawTerm(name, *TERMS[name], expr=exprs[name]) for name in TERMS}

    def __getitem__(self, name):
        return self.terms[name]

    #: Argument order of the numeric evaluators of :meth:`numeric`.
    ARGUMENTS = ("e1", "x2", "dy_d", "eta", "sigma_hat", "tau", "psi2", "s", "k1", "k2", "c1", "c2", "l1",
                 "l2", "a", "lam", "r1", "r2", "tau_max", "s0")

    def numeric(self, name):
        """A numpy function of the term ``name``, generated from its expression by ``sympy.lambdify``.

        The function takes keyword arguments named as :data:`ARGUMENTS`
        (broadcastable arrays) and ignores those the term does not use.

        Parameters
        ----------
        name : str
            A key of :data:`TERMS`.

        Returns
        -------
        callable
        """
        return self._numeric[name]

    @cached_property
    def _numeric(self):
        """The lambdified terms (generated once per law)."""
        symbols = self.symbols.as_dict()
        args = [symbols[a] for a in self.ARGUMENTS]
        out = {}
        for name, term in self.terms.items():
            raw = sp.lambdify(args, term.expr, modules="numpy", cse=True)

            def call(raw=raw, **values):
                """Evaluate with keyword arguments (missing ones default to 0)."""
                return raw(*(values.get(a, 0.0) for a in self.ARGUMENTS))

            out[name] = call
        return out

    def explain(self):
        """A plain-text account: one line per term with its equation number and tag.

        Returns
        -------
        str
        """
        variant = f"eta_drive = {self.eta_drive!r}" + (", non-singular (64)" if self.nonsingular else "")
        lines = [f"PPTNC law of one joint (Sai, Xu & Zhang 2023), {variant}:"]
        for term in self.terms.values():
            lines.append(f"  {term.equation:>6} [{term.tag}] {term.name} — {term.meaning}")
        return "\n".join(lines)

    def latex(self):
        """Every term as a LaTeX ``align`` body (``name &= expr``, one line each).

        Returns
        -------
        str
        """
        rows = []
        for term in self.terms.values():
            name = term.name.replace("_", r"\_")
            rows.append(f"{name} &= {term.latex()} && {term.equation}")
        return " \\\\\n".join(rows)

    def __repr__(self):
        return f"PPTNCLaw(eta_drive={self.eta_drive!r}, nonsingular={self.nonsingular})"


def law(eta_drive="g", nonsingular=False):
    """The :class:`PPTNCLaw` for a variant (cached: the expressions are built once per variant).

    Parameters
    ----------
    eta_drive : {"g", "sat"}, optional
    nonsingular : bool, optional

    Returns
    -------
    PPTNCLaw
    """
    key = (eta_drive, bool(nonsingular))
    if key not in _LAWS:
        _LAWS[key] = PPTNCLaw(eta_drive, nonsingular)
    return _LAWS[key]


_LAWS = {}
