"""Theorem 1's constants, each defined once as a sympy expression; float and arb evaluators generated from them.

Sai, Xu & Zhang 2023, Theorem 1 and its proof, eqs. (28), (33), (38)-(62),
and Lemma 2, eqs. (6)-(7) (docs/reconstruction.md, "Theorem 1"). Every
constant here is a :class:`Constant`: a name, a sympy definition in the
symbols of the parameters and of the constants defined before it, the
equation it comes from, a tag ([text], [derived], [recon]) and a sentence
of explanation. :func:`expression` returns the definition,
``expression(name, expand=True)`` the definition in the parameters alone.

The numbers the proof's lemmas produce are taken from the lemma objects
that prove them, not typed in here, so ``pptnc lemmas`` passing says
something about them:

- ``¼(¾)³`` of Λ2 and the power 3/4 of (62): bound B1 at p = 3/4
  (:data:`lemmas.bounds.POWER_BOUND_CONSTANT`, :data:`lemmas.bounds.POWER_BOUND_EXPONENT`);
- the ``½`` of the ``(r1/λ)σ²`` term: bound B2 (:data:`lemmas.bounds.SIGMA_HAT_WEIGHT`);
- the ``1/12`` of the first σ⁴ term: bound B3 (:data:`lemmas.bounds.CUBIC_SPLIT_CONSTANT`);
- the ``9/4`` (hence ``9/2``) of β and the ``(3/4)ρ^{−4}`` of Λ2: Lemma 5's
  proof instance, through bound B4 (:func:`lemmas.bounds.sigma_hat_cubed_coefficients`);
- the ``1/3`` of ``β/3`` in (62) and its power 2: Lemma 4 with n = 3 terms
  of V, p = 2 (:func:`lemmas.lemma4.zuo_factor`);
- γ, γ_required and the residual set: Lemma 2's (6) and (7)
  (:func:`lemmas.lemma2.gamma_bar_expr`, :func:`lemmas.lemma2.residual_set_expr`),
  whose ``m_p``, ``m_q`` are Lemma 1's (:func:`lemmas.lemma1.m_p_lemma1`).

Evaluators. Sympy is slow to import, and these numbers are needed by every
command, so the evaluators are generated once, as Python source, into
:mod:`pptnc_proof.theory.constants_numeric` (``python -m
pptnc_proof.theory.constants`` rewrites it; a test fails when it is stale):
one float function per constant (IEEE double precision — an evaluation, not
a certificate) and one ``*_arb`` function (arb ball arithmetic — a certified
enclosure of the exact value of the formula at the given inputs).
:func:`evaluate` and :func:`evaluate_arb` call them by name.
"""

from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

from lemmas.bounds import (CUBIC_SPLIT_CONSTANT, POWER_BOUND_CONSTANT, POWER_BOUND_EXPONENT, SIGMA_HAT_WEIGHT,
                           sigma_hat_cubed_coefficients)
from lemmas.lemma4 import zuo_factor

__all__ = [
    "P62",
    "Q62",
    "V_TERMS",
    "BETA_SHARE_62",
    "PARAMETERS",
    "Constant",
    "CONSTANTS",
    "constant",
    "symbols",
    "expression",
    "arguments",
    "evaluate",
    "evaluate_arb",
    "explain",
    "latex",
    "generate_source",
    "write_source",
    "young_1_3",
]

#: The powers of (62): 3/4 (bound B1's instance, the ``V3^{3/4}`` of (58)) and 2 (Lemma 4 with p = 2, (61)).
P62, Q62 = POWER_BOUND_EXPONENT, Fraction(2)

#: The number of terms of V (38): ``V1 + V2 + V3``.
V_TERMS = 3

#: The share ``1/3`` of β in (62): Lemma 4's ``n^{1−p}`` with n = :data:`V_TERMS`, p = :data:`Q62`.
BETA_SHARE_62 = zuo_factor(V_TERMS, Q62)

#: The parameters the constants are defined in: name -> (LaTeX, meaning).
PARAMETERS = {
    "p": ("p", "slow power of (28), 0 < p < 1"),
    "q": ("q", "fast power of (28), q > 1"),
    "phi": (r"\varphi", "share φ of Lemma 2, 0 < φ < 1"),
    "rho": (r"\rho", "weight ρ of Lemma 5's instance, 0 < ρ < (2/3)^{3/2}"),
    "k_min": ("k_{min}", "min{k1, k2} over every joint"),
    "c_min": ("c_{min}", "min{c1, c2} over every joint"),
    "a": ("a", "network scaling a of (30), (37)"),
    "l1": ("l_1", "smoothing constant of (26)"),
    "l2": ("l_2", "smoothing constant of (36)"),
    "r1": ("r_1", "linear leakage of (30)"),
    "r2": ("r_2", "cubic leakage of (30)"),
    "lam": (r"\lambda", "adaptation gain λ of (30)"),
    "Tc": ("T_c", "the predefined time"),
    "tau_max": (r"\tau_{max}", "a joint's torque limit (20) (Λ1 takes the largest Δ̄ over the joints)"),
    "d_bar": (r"\bar{d}", "the disturbance bound (largest over the joints)"),
    "delta": (r"\delta", "the network approximation error bound"),
    "sigma": (r"\sigma", "σ = ‖W*‖²"),
    "b_lo": ("b_{lo}", "Theorem 1′: the smallest input gain b = M_ii⁻¹ of a joint over the reachable poses"),
    "eta_bar": (r"\bar{\eta}", "Theorem 1′: a bound of |η| along the trajectory (0 when η ≡ 0)"),
}


@dataclass(frozen=True)
class Constant:
    """One constant of Theorem 1: its definition and where it comes from.

    Parameters
    ----------
    name : str
        Python name (``"gamma_required"``), also the evaluator's name.
    latex_name : str
        LaTeX of its symbol.
    equation : str
        Where it is defined (``"Theorem 1"``, ``"(28)"``, ``"(62) with Lemma 2"``).
    entry : str
        Its entry in the reconstruction registry (``pptnc_proof/data/reconstruction.toml``,
        shown as ``docs/reconstruction.md``), which gives its tag.
    summary : str
        One sentence: what it is and why it has this form.
    build : callable
        ``build(S, E) -> sympy.Expr`` from the symbols ``S`` (parameters and
        earlier constants, by name) and ``E`` (the earlier constants'
        definitions, by name, for constants defined inline).
    """

    name: str
    latex_name: str
    equation: str
    entry: str
    summary: str
    build: object

    @property
    def tag(self):
        """The registry's tag: ``"text"``, ``"derived"``, ``"recon"`` or ``"project"``."""
        return _registry().entry(self.entry).tag

    def definition(self):
        """The sympy definition (in parameters and earlier constants' symbols).

        Returns
        -------
        sympy.Expr
        """
        return expression(self.name)

    def explain(self):
        """``name = definition  [tag] (equation; registry entry): summary``.

        Returns
        -------
        str
        """
        return explain(self.name)


@lru_cache(maxsize=1)
def _registry():
    """The reconstruction registry (loaded once)."""
    from pptnc_proof.input.reconstruction import load_registry

    return load_registry()


def _sympy():
    """The sympy module (imported on first use: importing this module does not import sympy)."""
    import sympy

    return sympy


def _r(value):
    """A fraction (or int) as a sympy Rational."""
    import sympy as sp

    value = Fraction(value)
    return sp.Rational(value.numerator, value.denominator)


def _b4():
    """Bound B4's constants (B3's 1/12 and Lemma 5's instance) as sympy Rationals."""
    return {key: _r(value) for key, value in sigma_hat_cubed_coefficients().items()}


def _alpha_k(S, E):
    """2^{3/4} k_min: V1 = e1²/2 turns the k1 sig^{1/2} term into 2^{3/4} k_min V1^{3/4} (with (60))."""
    return _r(2) ** _r(P62) * S["k_min"]  # the power is (62)'s 3/4


def _beta_r(S, E):
    """2 r2 (1 − (9/4) ρ^{4/3}), the σ̂-leakage branch; the bracket is B4's σ̃⁴ coefficient."""
    import sympy as sp

    k = _b4()
    return sp.expand(2 * S["r2"] * (1 - k["sigma_tilde4_rho_coefficient"] * S["rho"] ** k["sigma_tilde4_rho_power"]))


def _lambda2(S, E):
    """Λ2: the four constants left by B2, B1, B3 and Lemma 5 (through B4), times s = γ/T_c, plus Λ1."""
    k = _b4()
    s = S["gamma"] / S["Tc"]
    return (s * _r(SIGMA_HAT_WEIGHT) * (S["r1"] / S["lam"]) * S["sigma"] ** 2            # B2's ½σ²
            + s * _r(POWER_BOUND_CONSTANT) * S["r1"]                                      # B1's ¼(¾)³
            + s * k["sigma4_constant"] * (S["r2"] / S["lam"] ** 2) * S["sigma"] ** 4      # B3's 1/12
            + s * k["sigma4_rho_coefficient"] * S["r2"] / S["lam"] ** 2
            * S["rho"] ** k["sigma4_rho_power"] * S["sigma"] ** 4                         # Lemma 5's (3/4)ρ^{−4}
            + S["Lambda1"])


def _residual_V(S, E):
    """Lemma 2's (7) applied to (62): ᾱ = α, β̄ = β/3, p = 3/4, q = 2, η = Λ2, T_c' = guaranteed time."""
    from lemmas.lemma2 import residual_set_expr

    return residual_set_expr(S["alpha"], S["beta"] * _r(BETA_SHARE_62), _r(P62), _r(Q62), S["phi"], S["Lambda2"],
                             S["guaranteed_settling_time"], gamma_bar=S["gamma_required"])


def _gamma(S, E):
    """γ of (28) = γ̄ of Lemma 2 (6) at (α, β, p, q, φ)."""
    from lemmas.lemma2 import gamma_bar_expr

    return gamma_bar_expr(S["alpha"], S["beta"], S["p"], S["q"], S["phi"])


def _gamma_required(S, E):
    """γ̄ of (6) with (62)'s constants: (α, β/3, 3/4, 2, φ)."""
    from lemmas.lemma2 import gamma_bar_expr

    return gamma_bar_expr(S["alpha"], S["beta"] * _r(BETA_SHARE_62), _r(P62), _r(Q62), S["phi"])


@lru_cache(maxsize=1)
def young_1_3():
    """Lemma 5's weights at ι1 = 1, ι2 = 3: ``|x||y|³ ≤ w_x ι3 x⁴ + w_y ι3^{e} y⁴`` (Theorem 1′'s split).

    Sai, Xu & Zhang 2023, Lemma 5 [text] (Qian & Lin), read from the lemma
    object :data:`lemmas.LEMMA5` (its conclusion at ι1 = 1, ι2 = 3), not typed in.

    Returns
    -------
    tuple of sympy.Rational
        ``(w_x, w_y, e) = (1/4, 3/4, −1/3)``.
    """
    import sympy as sp

    import lemmas

    st = lemmas.LEMMA5.statement
    P = st.parameters
    concl = st.conclusion.xreplace({P["iota1"]: 1, P["iota2"]: 3})
    rhs = concl.rhs if isinstance(concl, (sp.LessThan, sp.StrictLessThan)) else concl.lhs
    i3 = P["iota3"]
    w_x, _ = rhs.xreplace({P["x"]: 1, P["y"]: 0}).as_coeff_exponent(i3)
    w_y, power = rhs.xreplace({P["x"]: 0, P["y"]: 1}).as_coeff_exponent(i3)
    return sp.Rational(w_x), sp.Rational(w_y), sp.Rational(power)


def _beta_c_1p(S, E):
    """Theorem 1′'s gain branch of β': what is left of ``s c_min/2 · x⁴`` after Lemma 5 takes ``w_x s c_min x⁴``.

    ``s (c_min/2 − w_x c_min) x⁴ = s β' x⁴/4`` for ``x = e1`` (V1 = e1²/2) and ``x = s2``.
    """
    w_x, _, _ = young_1_3()
    return 2 * S["c_min"] - 4 * w_x * S["c_min"]


def _young_constant(S, bound):
    """``w_y (s c_min)^{e} · bound^{4/3}``: the constant Lemma 5 at ι = (1, 3, s c_min) leaves for ``bound·|x|``."""
    _, w_y, power = young_1_3()
    s = S["gamma"] / S["Tc"]
    return w_y * (s * S["c_min"]) ** power * bound ** _r(Fraction(4, 3))


def _gamma_required_1p(S, E):
    """γ̄ of (6) with (62′)'s constants: (α, β′/3, 3/4, 2, φ)."""
    from lemmas.lemma2 import gamma_bar_expr

    return gamma_bar_expr(S["alpha"], S["beta_1p"] * _r(BETA_SHARE_62), _r(P62), _r(Q62), S["phi"])


def _residual_V_1p(S, E):
    """Lemma 2's (7) applied to (62′): ᾱ = α, β̄ = β'/3, p = 3/4, q = 2, η = Λ2', T_c' = Theorem 1′'s time."""
    from lemmas.lemma2 import residual_set_expr

    return residual_set_expr(S["alpha"], S["beta_1p"] * _r(BETA_SHARE_62), _r(P62), _r(Q62), S["phi"],
                             S["Lambda2_1p"], S["guaranteed_settling_time_1p"], gamma_bar=S["gamma_required_1p"])


def _solve_for(lhs, rhs, unknown):
    """The value of ``unknown`` that makes ``lhs = rhs`` (where the two branches of a ``min`` meet)."""
    import sympy as sp

    (value,) = sp.solve(sp.Eq(lhs, rhs), unknown)
    return value


def _m(S, which):
    """m_p or m_q of (6)/(28): Lemma 1's exponents at k = 1."""
    from lemmas.lemma1 import m_p_lemma1, m_q_lemma1

    return (m_p_lemma1 if which == "p" else m_q_lemma1)(S["p"], S["q"])


#: Every constant, in the order of definition (each uses only those before it).
CONSTANTS = (
    Constant("alpha_k", r"2^{3/4}k_{min}", "Theorem 1", "alpha",
             "α's gain branch: with V1 = e1²/2, s k1|e1|^{3/2} = 2^{3/4} s k1 V1^{3/4}", _alpha_k),
    Constant("alpha", r"\alpha", "Theorem 1", "alpha",
             "the decay rate of the V^{3/4} term: min{2^{3/4} k_min, r1}",
             lambda S, E: _sympy().Min(E["alpha_k"], S["r1"])),
    Constant("alpha_keeping_k_min", r"k_{min}^{\alpha}", "Theorem 1", "alpha",
             "the smallest k_min with α = r1 (where the two branches of α meet)",
             lambda S, E: _solve_for(E["alpha_k"], S["r1"], S["k_min"])),
    Constant("beta_c", r"2c_{min}", "Theorem 1", "beta",
             "β's gain branch: with V1 = e1²/2, (s c1/2) e1⁴ = 2 s c1 V1²", lambda S, E: 2 * S["c_min"]),
    Constant("beta_r", r"2r_2 - \frac{9}{2}\rho^{4/3}r_2", "Theorem 1", "beta",
             "β's leakage branch: 2 r2 times B4's σ̃⁴ coefficient 1 − (9/4)ρ^{4/3} (Lemma 5 at ι = (3, 1, ρ^{4/3}))",
             _beta_r),
    Constant("beta", r"\beta", "Theorem 1", "beta",
             "the decay rate of the V² term: min{2 c_min, 2 r2 − (9/2) ρ^{4/3} r2}",
             lambda S, E: _sympy().Min(E["beta_c"], E["beta_r"])),
    Constant("beta_keeping_c_min", r"c_{min}^{\beta}", "Theorem 1", "beta",
             "the smallest c_min with β on its leakage branch (where the two branches of β meet)",
             lambda S, E: _solve_for(E["beta_c"], E["beta_r"], S["c_min"])),
    Constant("rho_max", r"\rho_{max}", "Theorem 1", "beta",
             "the upper limit of ρ, (2/3)^{3/2}: β's leakage branch 2 r2 − (9/2) ρ^{4/3} r2 is positive iff ρ < ρ_max",
             lambda S, E: _solve_for(E["beta_r"], 0, S["rho"])),
    Constant("m_p", "m_p", "(6)/(28)", "lemma2_gamma_bar", "Lemma 2's exponent (1 − p)/(q − p) (Lemma 1's at k = 1)",
             lambda S, E: _m(S, "p")),
    Constant("m_q", "m_q", "(6)/(28)", "lemma2_gamma_bar", "Lemma 2's exponent (q − 1)/(q − p) (Lemma 1's at k = 1)",
             lambda S, E: _m(S, "q")),
    Constant("gamma", r"\gamma", "(28)", "gamma_28", "γ̄ of Lemma 2 (6) with ᾱ = α, β̄ = β and the user's p, q, φ",
             _gamma),
    Constant("gamma_required", r"\gamma_{req}", "(62) with Lemma 2 (6)", "gamma_required",
             "what Lemma 2 needs for (62): γ̄(α, β/3, 3/4, 2, φ) — (62)'s powers, not the user's p, q", _gamma_required),
    Constant("s", "s", "(27), (30), (37)", "gamma_28", "the loop-gain factor γ/T_c of the law",
             lambda S, E: S["gamma"] / S["Tc"]),
    Constant("guaranteed_settling_time", r"T_c'", "(62) with Lemma 2", "gamma_required",
             "the settling time Theorem 1 guarantees: (62) is Lemma 2 with γ/T_c = γ_required/T_c'",
             lambda S, E: S["Tc"] * S["gamma_required"] / S["gamma"]),
    Constant("Delta_bar", r"\bar{\Delta}", "(31)-(33)", "g_tau",
             "the largest gap |sat(τ) − τ_max tanh(τ/τ_max)| = τ_max (1 − tanh 1)",
             lambda S, E: S["tau_max"] * (1 - _sympy().tanh(1))),
    Constant("Lambda1", r"\Lambda_1", "Theorem 1", "Lambda1",
             "l1 + l2 (Lemma 3 in (43), (44), with κ ≤ 1) plus ½ of each squared bound (Young in (45)-(47))",
             lambda S, E: S["l1"] + S["l2"] + _r(Fraction(1, 2)) * (
                 S["a"] ** 2 + S["Delta_bar"] ** 2 + S["d_bar"] ** 2 + S["delta"] ** 2)),
    Constant("Lambda1_sat", r"\Lambda_1^{sat}", "Theorem 1, eta_drive = \"sat\"", "eta_dot_sat",
             "Λ1 without Δ̄²: driving η by sat(τ) − τ removes ς = sat − g from ṡ2",
             lambda S, E: S["l1"] + S["l2"] + _r(Fraction(1, 2)) * (S["a"] ** 2 + S["d_bar"] ** 2 + S["delta"] ** 2)),
    Constant("Lambda2", r"\Lambda_2", "Theorem 1", "Lambda2",
             "the constant η of (62): s(r1/2λ)σ² + s r1(¾)³/4 + s(r2/12λ²)σ⁴ + (3s/4) r2 σ⁴/(λ²ρ⁴) + Λ1", _lambda2),
    Constant("residual_bound_V", r"\bar{V}", "(7) with (62)", "residual_set_62",
             "the residual set of Lemma 2 (7) for (62), with T_c' = T_c γ_required/γ", _residual_V),
    Constant("residual_bound_e1", r"\bar{e}_1", "(7), (38)", "residual_set_62",
             "|e1| ≤ sqrt(2V) because V ≥ e1²/2 (38)",
             lambda S, E: _sympy().sqrt(2 * S["residual_bound_V"])),
    Constant("beta_c_1p", r"\beta'_c", "Theorem 1′", "theorem_1p_beta",
             "β′'s gain branch: Lemma 5 at ι = (1, 3, s c_min) takes a quarter of s c_min x⁴ from the cubic "
             "decay of e1 and of s2, leaving 2c_min − c_min = c_min", _beta_c_1p),
    Constant("beta_1p", r"\beta'", "Theorem 1′", "theorem_1p_beta",
             "Theorem 1′'s decay rate of the V² term: min{c_min, 2 r2 − (9/2) ρ^{4/3} r2}",
             lambda S, E: _sympy().Min(E["beta_c_1p"], E["beta_r"])),
    Constant("gamma_required_1p", r"\gamma'_{req}", "Theorem 1′ with Lemma 2 (6)", "theorem_1p_settling",
             "what Lemma 2 needs for (62′): γ̄(α, β′/3, 3/4, 2, φ)",
             _gamma_required_1p),
    Constant("guaranteed_settling_time_1p", r"T_c''", "Theorem 1′ with Lemma 2", "theorem_1p_settling",
             "Theorem 1′'s settling bound: (62′) is Lemma 2 with γ/T_c = γ′_req/T_c''",
             lambda S, E: S["Tc"] * S["gamma_required_1p"] / S["gamma"]),
    Constant("input_gain_deficit", r"\bar{D}", "Theorem 1′", "theorem_1p_lambda",
             "τ_max (1 − b_lo)⁺: the largest |(b − 1) sat(τ)| where it can be positive (b < 1, τ opposing s2)",
             lambda S, E: S["tau_max"] * _sympy().Max(0, 1 - S["b_lo"])),
    Constant("Lambda_b", r"\Lambda_b", "Theorem 1′", "theorem_1p_lambda",
             "Lemma 5 at ι = (1, 3, s c_min) on D̄|s2|: the constant (3/4)(s c_min)^{−1/3} D̄^{4/3}",
             lambda S, E: _young_constant(S, S["input_gain_deficit"])),
    Constant("Lambda_eta", r"\Lambda_\eta", "Theorem 1′", "theorem_1p_lambda",
             "Lemma 5 at ι = (1, 3, s c_min) on η̄|e1|: the constant (3/4)(s c_min)^{−1/3} η̄^{4/3}",
             lambda S, E: _young_constant(S, S["eta_bar"])),
    Constant("Lambda2_1p", r"\Lambda_2'", "Theorem 1′", "theorem_1p_lambda",
             "the constant of (62′): Λ2 + Λ_b + Λ_η", lambda S, E: S["Lambda2"] + S["Lambda_b"] + S["Lambda_eta"]),
    Constant("residual_bound_V_1p", r"\bar{V}'", "(7) with (62′)", "theorem_1p_residual",
             "Theorem 1′'s residual set: Lemma 2 (7) for (62′), with T_c'' = T_c γ′_req/γ", _residual_V_1p),
    Constant("residual_bound_e1_1p", r"\bar{e}_1'", "(7), (38)", "theorem_1p_residual",
             "|e1| ≤ sqrt(2V) because V ≥ e1²/2 (38)",
             lambda S, E: _sympy().sqrt(2 * S["residual_bound_V_1p"])),
)

_BY_NAME = {c.name: c for c in CONSTANTS}


def constant(name):
    """The :class:`Constant` called ``name``.

    Parameters
    ----------
    name : str

    Returns
    -------
    Constant

    Raises
    ------
    KeyError
        For an unknown name (the message lists the valid ones).
    """
    try:
        return _BY_NAME[name]
    except KeyError:
        raise KeyError(f"unknown constant {name!r} (valid: {', '.join(_BY_NAME)})") from None


@lru_cache(maxsize=1)
def symbols():
    """The sympy symbols of the parameters and of the constants, by name (all positive).

    Returns
    -------
    dict of str to sympy.Symbol
    """
    import sympy as sp

    out = {name: sp.Symbol(latex_name, positive=True) for name, (latex_name, _) in PARAMETERS.items()}
    out.update({c.name: sp.Symbol(c.latex_name, positive=True) for c in CONSTANTS})
    return out


@lru_cache(maxsize=1)
def _definitions():
    """Every definition (in symbols) and every expansion (in parameters), built once."""
    S = dict(symbols())
    defined, expanded = {}, {}
    for c in CONSTANTS:
        expr = c.build(S, dict(defined))
        defined[c.name] = expr
        expanded[c.name] = expr.xreplace({S[name]: expanded[name] for name in expanded})
    return defined, expanded


def expression(name, expand=False, keep=()):
    """The sympy definition of a constant.

    Parameters
    ----------
    name : str
        One of :data:`CONSTANTS`.
    expand : bool, optional
        Substitute the earlier constants' definitions, down to the parameters.
    keep : iterable of str, optional
        With ``expand``, constants left as their symbols (e.g. ``("Delta_bar",)``).

    Returns
    -------
    sympy.Expr
    """
    constant(name)
    defined, expanded = _definitions()
    if not expand:
        return defined[name]
    keep = tuple(keep)
    if not keep:
        return expanded[name]
    S = symbols()
    out = defined[name]
    for c in reversed(CONSTANTS):  # later constants only use earlier ones: substitute from the top down
        if c.name not in keep and S[c.name] in out.free_symbols:
            out = out.xreplace({S[c.name]: defined[c.name]})
    return out


def arguments(name):
    """The names of the inputs of a constant's evaluator, in their order.

    Parameters
    ----------
    name : str

    Returns
    -------
    tuple of str
        Parameters first (in :data:`PARAMETERS` order), then earlier constants
        (in :data:`CONSTANTS` order).
    """
    free = expression(name).free_symbols
    S = symbols()
    order = list(PARAMETERS) + [c.name for c in CONSTANTS]
    return tuple(key for key in order if S[key] in free)


def evaluate(name, **values):
    """Evaluate a constant in floating point with its generated evaluator.

    Parameters
    ----------
    name : str
    **values : float
        The inputs named by :func:`arguments`.

    Returns
    -------
    float
    """
    from pptnc_proof.theory import constants_numeric

    constant(name)
    return getattr(constants_numeric, name)(**values)


def evaluate_arb(name, **values):
    """Evaluate a constant in arb ball arithmetic with its generated evaluator (a certified enclosure).

    Parameters
    ----------
    name : str
    **values : flint.arb or float
        The inputs named by :func:`arguments` (floats are taken as exact binary numbers).

    Returns
    -------
    flint.arb
    """
    from flint import arb

    from pptnc_proof.theory import constants_numeric

    constant(name)
    return getattr(constants_numeric, name + "_arb")(**{k: arb(v) for k, v in values.items()})


def explain(name):
    """One line: ``name = definition  [tag] (equation; registry entry): summary``.

    Parameters
    ----------
    name : str

    Returns
    -------
    str
    """
    c = constant(name)
    return f"{c.name} = {expression(name)}  [{c.tag}] ({c.equation}; registry entry {c.entry}): {c.summary}"


def latex(name, expand=False):
    """LaTeX of ``symbol = definition``.

    Parameters
    ----------
    name : str
    expand : bool, optional
        In the parameters alone.

    Returns
    -------
    str
    """
    import sympy as sp

    return f"{constant(name).latex_name} = {sp.latex(expression(name, expand))}"


# ---------------------------------------------------------------- code generation


def _float_printer():
    """A sympy printer of plain-Python float code (``math`` functions, ``min``)."""
    from sympy.printing.pycode import PythonCodePrinter

    class FloatPrinter(PythonCodePrinter):
        """Python code in IEEE doubles; symbols print by their constant/parameter name."""

        def __init__(self, names):
            super().__init__({"fully_qualified_modules": True, "standard": "python3"})
            self.names = names

        def _print_Symbol(self, expr):
            return self.names[expr]

    return FloatPrinter


def _arb_printer():
    """A sympy printer of flint ``arb`` code: exact rationals, ``.gamma()``, ``arb_min``."""
    from sympy.printing.pycode import PythonCodePrinter

    class ArbPrinter(PythonCodePrinter):
        """Python code in arb ball arithmetic; every number is an exact arb."""

        def __init__(self, names):
            super().__init__({"fully_qualified_modules": True, "standard": "python3"})
            self.names = names

        def _print_Symbol(self, expr):
            return self.names[expr]

        def _print_Integer(self, expr):
            return f"arb({int(expr)})"

        def _print_Rational(self, expr):
            return f"(arb({expr.p}) / {expr.q})"

        def _print_Half(self, expr):
            return "(arb(1) / 2)"

        def _print_One(self, expr):
            return "arb(1)"

        def _print_NegativeOne(self, expr):
            return "arb(-1)"

        def _print_Pow(self, expr, rational=False):
            import sympy as sp

            base, exp = expr.args
            if exp == sp.Rational(1, 2):
                return f"({self._print(base)}).sqrt()"
            return f"({self._print(base)}) ** ({self._print(exp)})"

        def _print_gamma(self, expr):
            return f"({self._print(expr.args[0])}).gamma()"

        def _print_tanh(self, expr):
            return f"({self._print(expr.args[0])}).tanh()"

        def _print_Min(self, expr):
            return "arb_min(" + ", ".join(self._print(a) for a in expr.args) + ")"

        def _print_Max(self, expr):
            return "arb_max(" + ", ".join(self._print(a) for a in expr.args) + ")"

    return ArbPrinter


_HEADER = '''"""Evaluators of Theorem 1's constants, GENERATED from :mod:`pptnc_proof.theory.constants` — do not edit.

Regenerate with ``python -m pptnc_proof.theory.constants``;
``tests/pptnc_proof/theory/test_constants.py`` fails when this file is stale.
Each constant has a float function (IEEE double precision: an evaluation,
not a certificate) and an ``*_arb`` function (flint arb ball arithmetic: an
enclosure of the exact value of the formula at the given inputs). The
sympy definitions, their sources and tags are in
:data:`pptnc_proof.theory.constants.CONSTANTS`.

Generated with sympy {version}.
"""

import math

__all__ = {names!r}


def arb_min(*values):
    """The ball of the smallest midpoint (a ``min`` whose branches are told apart by their midpoints).

    Parameters
    ----------
    *values : flint.arb

    Returns
    -------
    flint.arb
    """
    return min(values, key=lambda v: float(v.mid()))


def arb_max(*values):
    """The ball of the largest midpoint (a ``max`` whose branches are told apart by their midpoints).

    Parameters
    ----------
    *values : flint.arb

    Returns
    -------
    flint.arb
    """
    return max(values, key=lambda v: float(v.mid()))
'''


def _function(name, printer_class, suffix, kind):
    """The source of one generated evaluator."""
    c = constant(name)
    S = symbols()
    args = arguments(name)
    printer = printer_class({S[key]: key for key in args})
    body = printer.doprint(expression(name))
    kind_text = "float" if kind == "float" else "flint.arb"
    head = "    from flint import arb\n\n" if kind == "arb" else ""
    summary = c.summary.replace("\\", "\\\\").replace('"""', "'''")
    what = "floating-point evaluation" if kind == "float" else "certified arb enclosure"
    parameters = f"    Parameters\n    ----------\n    {', '.join(args)} : {kind_text}\n\n" if args else ""
    return (f"\n\ndef {name}{suffix}({', '.join(args)}):\n"
            f'    """{c.name} [{c.tag}] ({c.equation}), {what}: {summary}.\n\n'
            f"{parameters}"
            f"    Returns\n    -------\n    {kind_text}\n    \"\"\"\n"
            f"{head}    return {body}\n")


def generate_source():
    """The Python source of :mod:`pptnc_proof.theory.constants_numeric`, generated from the definitions.

    Returns
    -------
    str
    """
    import sympy

    names = ["arb_min", "arb_max"] + [c.name for c in CONSTANTS] + [c.name + "_arb" for c in CONSTANTS]
    listing = "[\n" + "".join(f'    "{name}",\n' for name in names) + "]"
    text = _HEADER.replace("{version}", sympy.__version__).replace("{names!r}", listing)
    for c in CONSTANTS:
        text += _function(c.name, _float_printer(), "", "float")
    for c in CONSTANTS:
        text += _function(c.name, _arb_printer(), "_arb", "arb")
    return text


def write_source(path=None):
    """Write :func:`generate_source` to :mod:`pptnc_proof.theory.constants_numeric` (or ``path``).

    Parameters
    ----------
    path : str or pathlib.Path, optional

    Returns
    -------
    pathlib.Path
        The file written.
    """
    from pathlib import Path

    from pptnc_proof.output import atomic_write_text

    target = Path(path) if path is not None else Path(__file__).with_name("constants_numeric.py")
    return atomic_write_text(target, generate_source())


if __name__ == "__main__":  # pragma: no cover - developer tool
    print(f"wrote {write_source()}")
