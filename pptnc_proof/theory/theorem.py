"""Theorem 1 of Sai, Xu & Zhang (2023) and its constants, numeric and symbolic.

Source: Sai, Xu & Zhang 2023, Theorem 1 and its proof, eqs. (28), (38)-(62);
docs/reconstruction.md, sections "Theorem 1" and "Findings of the
implementation". Every γ-type constant is built from :mod:`lemmas.lemma2`
(eq. (6)) and never retyped here.

Constants [text]::

    k_min = min{k1, k2},  c_min = min{c1, c2}        (over every joint)
    α = min{2^{3/4} k_min, r1}
    β = min{2 c_min, 2 r2 − (9/2) ρ^{4/3} r2}
    γ = γ̄(α, β, p, q, φ)                              (28) [recon: = (6)]
    s = γ / T_c                                        (loop-gain factor of (27), (30), (37))
    Δ̄_i = τ_max,i (1 − tanh 1)                         (31)-(33) [recon]
    Λ1 = l1 + l2 + ½(a² + Δ̄² + d̄² + δ²)
    Λ2 = s/2·(r1/λ)σ² + s/4·r1(¾)³ + s/12·(r2/λ²)σ⁴ + 3s/4·r2/(λ²ρ⁴)σ⁴ + Λ1

The end of the proof is (62) [recon]: ``V̇ ≤ −(γ/T_c)(αV^{3/4} + (β/3)V²) + Λ2``.
Its powers are 3/4 and 2, whereas γ of (28) uses the user's p and q. Lemma 2
applied to (62) needs ``γ_required = γ̄(α, β/3, 3/4, 2, φ)``; the settling time
actually guaranteed is ``T_c · γ_required / γ``. This is the project's finding
under (62), and :func:`guaranteed_settling_time` computes it.

Residual set. (62) has the form of Lemma 2 with ``ᾱ = α, β̄ = β/3, p = 3/4,
q = 2`` and the coefficient ``γ/T_c``. Writing ``γ/T_c = γ_required/T_c'``
puts it in Lemma 2's form with ``T_c' = T_c·γ_required/γ`` (the guaranteed
settling time), so the residual set (7) is evaluated with ``T_c'``; this is
the same as (7) with the controller's own γ in place of γ̄:
``V ≤ min{(Λ2 T_c/((1−φ)αγ))^{4/3}, (3Λ2 T_c/((1−φ)βγ))^{1/2}}``, and
``|e1| ≤ sqrt(2V)`` because ``V ≥ e1²/2`` (38).

Variant ``eta_drive = "sat"`` (docs/reconstruction.md, "Controller" [project],
not the paper's): driving η by ``sat(τ) − τ`` removes ``ς = sat − g`` from ``ṡ2``, so the
``Δ̄²`` term is absent from Λ1.

Multi-joint convention: gains may differ per joint; α and β use the minimum
over joints (docs/reconstruction.md, "Sampled loops"), and Λ1 uses the largest Δ̄_i and
d̄_i, so the residual bound holds for every joint's subsystem.
"""

import math
from dataclasses import dataclass, replace

from pptnc_proof.errors import ConditionViolation, InputError

__all__ = [
    "TANH_GAP",
    "RECON_NOTE",
    "TheoremConstants",
    "k_min",
    "c_min",
    "alpha",
    "alpha_branch",
    "beta",
    "beta_leakage_term",
    "beta_branch",
    "alpha_keeping_k_min",
    "beta_keeping_c_min",
    "exponents",
    "gamma",
    "gamma_required",
    "guaranteed_settling_time",
    "Delta_bar",
    "Lambda1",
    "Lambda2",
    "residual_bounds",
    "theorem_constants",
    "certified_constants",
    "theorem_symbols",
    "constants_expr",
]

#: ``1 − tanh 1``: the largest gap ``|sat(τ) − g(τ)|/τ_max`` (31)-(33) [recon].
TANH_GAP = 1.0 - math.tanh(1.0)

#: Powers of (62) [recon]: forced by the 2^{3/4} of α and the (3/4)^3 of Λ2.
P62, Q62 = 0.75, 2.0

#: One line to print next to any number from this module.
RECON_NOTE = ("(28), (62) and Δ̄ are reconstructions [recon] of formulas lost from the paper's text "
              "(docs/reconstruction.md); `pptnc audit` checks them on simulations.")


@dataclass(frozen=True)
class TheoremConstants:
    """The constants of Theorem 1 for one controller (see the module docstring).

    Parameters
    ----------
    k_min, c_min : float
        Smallest k and c gains over both loops and every joint.
    alpha, beta : float
        α and β of Theorem 1 [text].
    alpha_branch, beta_branch : str
        Which term of the ``min`` sets α (``"k_min"`` or ``"r1"``) and β
        (``"c_min"`` or ``"r2"``).
    m_p, m_q : float
        Exponents of (28) with the user's p, q.
    gamma : float
        γ of (28).
    s : float
        ``γ / T_c``, the loop-gain factor of the controller.
    Tc : float
        The predefined time the user asked for.
    phi : float
        φ of (6)/(28), needed by the residual set (7).
    gamma_required : float
        ``γ̄(α, β/3, 3/4, 2, φ)``, what Lemma 2 needs for (62).
    guaranteed_settling_time : float
        ``T_c · γ_required / γ``.
    Delta_bar : tuple of float or None
        ``τ_max,i (1 − tanh 1)`` per joint (None without torque limits).
    Lambda1, Lambda2 : float or None
        Λ1 and Λ2 (None when a constant they need is unknown).
    residual_bound_V, residual_bound_e1 : float or None
        The residual set (7) applied to (62), as a bound on V and on ``|e1|``.
    eta_drive : str
        ``"g"`` (the paper's (34)) or ``"sat"`` (the variant without Δ̄² in Λ1).
    d_bar, delta, sigma : float or None
        The bounds used (largest d̄_i; δ and σ of the network fit).
    """

    k_min: float
    c_min: float
    alpha: float
    beta: float
    alpha_branch: str
    beta_branch: str
    m_p: float
    m_q: float
    gamma: float
    s: float
    Tc: float
    phi: float
    gamma_required: float
    guaranteed_settling_time: float
    Delta_bar: tuple | None = None
    Lambda1: float | None = None
    Lambda2: float | None = None
    residual_bound_V: float | None = None
    residual_bound_e1: float | None = None
    eta_drive: str = "g"
    d_bar: float | None = None
    delta: float | None = None
    sigma: float | None = None

    def as_dict(self):
        """The constants as a plain dict (tuples become lists), for JSON.

        Returns
        -------
        dict
        """
        out = dict(self.__dict__)
        if out["Delta_bar"] is not None:
            out["Delta_bar"] = list(out["Delta_bar"])
        return out


# ---------------------------------------------------------------- α, β


def k_min(controller):
    """``k_min = min{k1, k2}`` over every joint.

    Sai, Xu & Zhang 2023, Theorem 1 (definition after (37)) [text].

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float
    """
    return float(controller.k_min)


def c_min(controller):
    """``c_min = min{c1, c2}`` over every joint.

    Sai, Xu & Zhang 2023, Theorem 1 (definition after (37)) [text].

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float
    """
    return float(controller.c_min)


def alpha(controller):
    """``α = min{2^{3/4} k_min, r1}``.

    Sai, Xu & Zhang 2023, Theorem 1 [text] (used in (28) and (62)).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float
    """
    return min(2.0 ** 0.75 * k_min(controller), controller.r1)  # α, Theorem 1


def alpha_branch(controller):
    """Which term of ``min{2^{3/4} k_min, r1}`` sets α (Theorem 1 [text]).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    str
        ``"r1"`` when ``r1 ≤ 2^{3/4} k_min`` (k can be lowered without changing
        α), else ``"k_min"``.
    """
    return "r1" if controller.r1 <= 2.0 ** 0.75 * k_min(controller) else "k_min"


def beta_leakage_term(r2, rho):
    """``2 r2 − (9/2) ρ^{4/3} r2``, the σ̂-leakage branch of β.

    Sai, Xu & Zhang 2023, Theorem 1 [text]; from Lemma 5 with ι1 = 3, ι2 = 1,
    ι3 = ρ^{4/3} (docs/reconstruction.md, "Lemmas"). Positive iff ``ρ < (2/3)^{3/2}``.

    Parameters
    ----------
    r2 : float
        Cubic leakage gain of (30).
    rho : float
        ``ρ > 0``.

    Returns
    -------
    float

    Raises
    ------
    ConditionViolation
        If ``ρ ≤ 0`` (ρ^{4/3} is then not defined for the proof).
    """
    if not rho > 0:
        raise ConditionViolation(f"rho must be > 0 for beta, got {rho!r}", code="rho-range")
    return 2.0 * r2 - 4.5 * rho ** (4.0 / 3.0) * r2  # β's second branch, Theorem 1


def beta(controller):
    """``β = min{2 c_min, 2 r2 − (9/2) ρ^{4/3} r2}``.

    Sai, Xu & Zhang 2023, Theorem 1 [text] (used in (28) and (62)).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float
    """
    return min(2.0 * c_min(controller), beta_leakage_term(controller.r2, controller.rho))  # β


def beta_branch(controller):
    """Which term of β's ``min`` sets it (Theorem 1 [text]).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    str
        ``"r2"`` when the leakage term is the smaller (c can be lowered without
        changing β), else ``"c_min"``.
    """
    return "r2" if beta_leakage_term(controller.r2, controller.rho) <= 2.0 * c_min(controller) else "c_min"


def alpha_keeping_k_min(controller):
    """Smallest ``k_min`` that keeps ``α = r1``: ``r1 / 2^{3/4}``.

    Sai, Xu & Zhang 2023, Theorem 1 [text] (α's definition).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float
    """
    return controller.r1 / 2.0 ** 0.75


def beta_keeping_c_min(controller):
    """Smallest ``c_min`` that keeps β at its leakage branch: ``(2r2 − 4.5ρ^{4/3}r2)/2``.

    Sai, Xu & Zhang 2023, Theorem 1 [text] (β's definition).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float
    """
    return beta_leakage_term(controller.r2, controller.rho) / 2.0


# ---------------------------------------------------------------- γ


def exponents(p, q):
    """``m_p = (1 − p)/(q − p)``, ``m_q = (q − 1)/(q − p)`` of (28).

    Sai, Xu & Zhang 2023, eq. (6)/(28); from :mod:`lemmas.lemma2`.

    Parameters
    ----------
    p, q : float

    Returns
    -------
    tuple of float
        ``(m_p, m_q)``.
    """
    from lemmas.lemma2 import m_p_lemma2, m_q_lemma2

    return m_p_lemma2(p, q), m_q_lemma2(p, q)


def gamma(controller):
    """γ of Theorem 1: ``γ̄(α, β, p, q, φ)`` of Lemma 2.

    Sai, Xu & Zhang 2023, eq. (28) [recon: = (6) with ᾱ = α, β̄ = β].

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float

    Raises
    ------
    ConditionViolation, InputError
        From :func:`lemmas.lemma2.check_lemma2_hypotheses` when a hypothesis fails.
    """
    from lemmas.lemma2 import gamma_bar

    c = controller
    return gamma_bar(alpha(c), beta(c), c.p, c.q, c.phi)  # (28)


def gamma_required(controller):
    """γ̄ that Lemma 2 needs for (62): ``γ̄(α, β/3, 3/4, 2, φ)``.

    Sai, Xu & Zhang 2023, eq. (62) [recon] with Lemma 2 eq. (6); the project's
    finding under (62).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float
    """
    from lemmas.lemma2 import gamma_bar

    c = controller
    return gamma_bar(alpha(c), beta(c) / 3.0, P62, Q62, c.phi)  # (62) -> (6)


def guaranteed_settling_time(Tc, gamma_value, gamma_required_value):
    """Settling time Theorem 1 really guarantees: ``T_c · γ_required / γ``.

    Sai, Xu & Zhang 2023, eq. (62) [recon] and Lemma 2 (the project's finding
    under (62)): (62) is Lemma 2 with coefficient ``γ/T_c = γ_required/T_c'``.

    Parameters
    ----------
    Tc : float
        The predefined time of the controller.
    gamma_value : float
        γ of (28).
    gamma_required_value : float
        ``γ̄(α, β/3, 3/4, 2, φ)``.

    Returns
    -------
    float
    """
    return Tc * gamma_required_value / gamma_value  # T_c' = T_c γ_required / γ


# ---------------------------------------------------------------- Λ1, Λ2


def Delta_bar(tau_max):
    """Saturation-approximation gap ``Δ̄_i = τ_max,i (1 − tanh 1)`` per joint.

    Sai, Xu & Zhang 2023, eqs. (31)-(33) [recon, after Wen et al. 2011]:
    ``|sat(τ) − τ_max tanh(τ/τ_max)| ≤ Δ̄``.

    Parameters
    ----------
    tau_max : sequence of float
        Torque limits, N·m.

    Returns
    -------
    tuple of float
    """
    return tuple(float(t) * TANH_GAP for t in tau_max)  # (33)


def Lambda1(controller, Delta_bar_max, d_bar, delta, a=None):
    """``Λ1 = l1 + l2 + ½(a² + Δ̄² + d̄² + δ²)``; without Δ̄² for ``eta_drive = "sat"``.

    Sai, Xu & Zhang 2023, Theorem 1 [text] (Λ1), and the variant [project] for
    ``eta_drive = "sat"`` (docs/reconstruction.md, "Controller").

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams
    Delta_bar_max : float or None
        Largest Δ̄_i (ignored, may be None, for the ``"sat"`` variant).
    d_bar : float
        Largest disturbance bound d̄_i (0 without disturbance).
    delta : float
        Network approximation error bound δ.
    a : float, optional
        Overrides ``controller.a``.

    Returns
    -------
    float
    """
    a = controller.a if a is None else a
    gap2 = 0.0 if controller.eta_drive == "sat" else Delta_bar_max ** 2
    return controller.l1 + controller.l2 + 0.5 * (a ** 2 + gap2 + d_bar ** 2 + delta ** 2)  # Λ1


def Lambda2(controller, gamma_value, sigma, Lambda1_value):
    """Λ2 of Theorem 1, the constant η of (62).

    Sai, Xu & Zhang 2023, Theorem 1 [text]:
    ``Λ2 = γ/(2T_c)(r1/λ)σ² + γ/(4T_c) r1(¾)³ + γ/(12T_c)(r2/λ²)σ⁴
    + 3γ/(4T_c) r2/(λ²ρ⁴) σ⁴ + Λ1``.

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams
    gamma_value : float
        γ of (28).
    sigma : float
        ``σ = ‖W*‖²``.
    Lambda1_value : float
        Λ1.

    Returns
    -------
    float
    """
    c = controller
    s = gamma_value / c.Tc
    return (s / 2.0 * (c.r1 / c.lam) * sigma ** 2                            # Λ2, σ² term
            + s / 4.0 * c.r1 * 0.75 ** 3                                     # (3/4)^3 term
            + s / 12.0 * (c.r2 / c.lam ** 2) * sigma ** 4                    # σ⁴ (AM-GM)
            + 3.0 * s / 4.0 * c.r2 / (c.lam ** 2 * c.rho ** 4) * sigma ** 4  # σ⁴ (Lemma 5)
            + Lambda1_value)


def residual_bounds(constants, Lambda2_value):
    """Residual set (7) applied to (62): bounds on V and on ``|e1|``.

    Sai, Xu & Zhang 2023, Lemma 2 eq. (7) with ``ᾱ = α, β̄ = β/3, p = 3/4,
    q = 2, φ, η = Λ2`` and the effective time ``T_c' = T_c γ_required/γ``
    (see the module docstring), and ``|e1| ≤ sqrt(2V)`` from (38).

    Parameters
    ----------
    constants : TheoremConstants
        Uses ``alpha``, ``beta``, ``phi`` and ``guaranteed_settling_time``.
    Lambda2_value : float
        Λ2 (η of (62)).

    Returns
    -------
    tuple of float
        ``(V_bound, e1_bound)``.
    """
    from lemmas.lemma2 import residual_bound_V

    c = constants
    V = residual_bound_V(c.alpha, c.beta / 3.0, P62, Q62, c.phi,
                         Lambda2_value, c.guaranteed_settling_time)  # (7) with T_c'
    return V, math.sqrt(2.0 * V)  # |e1| ≤ sqrt(2V), (38)


# ---------------------------------------------------------------- assembly


def theorem_constants(controller, tau_max=None, d_bar=None, sigma=None, delta=None, a=None):
    """Every constant of Theorem 1 for one controller.

    Sai, Xu & Zhang 2023, Theorem 1, eqs. (28) and (62) [recon], Lemma 2
    eqs. (6)-(7); see the module docstring.

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams
    tau_max : sequence of float, optional
        Torque limits; without them Δ̄ (and hence Λ1, Λ2 for ``eta_drive =
        "g"``) is unknown.
    d_bar : float or sequence of float, optional
        Disturbance bound(s); None means no disturbance (d̄ = 0).
    sigma, delta : float, optional
        ``σ = ‖W*‖²`` and δ of the network fit; without both, Λ2 and the
        residual bound are None (``pptnc audit`` estimates them).
    a : float, optional
        Overrides ``controller.a`` in Λ1.

    Returns
    -------
    TheoremConstants

    Raises
    ------
    ConditionViolation
        If a hypothesis needed for γ fails (p, q, φ, ρ out of range, α or β ≤ 0).
    """
    c = controller
    al, be = alpha(c), beta(c)
    if not al > 0:
        raise ConditionViolation(f"alpha = {al:g} must be > 0 (need k1, k2, r1 > 0)", code="alpha-nonpositive")
    if not be > 0:
        raise ConditionViolation(f"beta = {be:g} must be > 0 (need c1, c2, r2 > 0 and rho < (2/3)^(3/2))",
                                 code="beta-nonpositive")
    g, g_req = gamma(c), gamma_required(c)
    m_p, m_q = exponents(c.p, c.q)
    base = TheoremConstants(
        k_min=k_min(c), c_min=c_min(c), alpha=al, beta=be,
        alpha_branch=alpha_branch(c), beta_branch=beta_branch(c), m_p=m_p, m_q=m_q,
        gamma=g, s=g / c.Tc, Tc=c.Tc, phi=c.phi, gamma_required=g_req,
        guaranteed_settling_time=guaranteed_settling_time(c.Tc, g, g_req),
        eta_drive=c.eta_drive)
    return _with_lambdas(base, c, tau_max, d_bar, sigma, delta, a)


def _largest(value):
    """The largest of a number or a sequence of numbers (None stays None)."""
    if value is None:
        return None
    return float(max(value)) if isinstance(value, (tuple, list)) else float(value)


def _with_lambdas(base, controller, tau_max, d_bar, sigma, delta, a):
    """Fill Δ̄, Λ1, Λ2 and the residual bounds of ``base`` when their inputs are known."""
    gaps = Delta_bar(tau_max) if tau_max is not None else None
    d_max = _largest(d_bar) or 0.0
    known_gap = gaps is not None or controller.eta_drive == "sat"
    consts = replace(base, Delta_bar=gaps, d_bar=d_max, delta=delta, sigma=sigma)
    if not known_gap or delta is None:
        return consts
    lam1 = Lambda1(controller, max(gaps) if gaps else None, d_max, delta, a)
    consts = replace(consts, Lambda1=lam1)
    if sigma is None:
        return consts
    lam2 = Lambda2(controller, base.gamma, sigma, lam1)
    V, e1 = residual_bounds(consts, lam2)
    return replace(consts, Lambda2=lam2, residual_bound_V=V, residual_bound_e1=e1)


# ---------------------------------------------------------------- certified


def _arb_alpha_beta(controller):
    """α and β as arb balls (the float parameters taken as exact binary numbers)."""
    from flint import arb

    c = controller
    al = min(arb(2) ** arb(0.75) * arb(k_min(c)), arb(c.r1), key=lambda v: float(v.mid()))
    two_c = arb(2) * arb(c_min(c))
    leak = 2 * arb(c.r2) - arb(4.5) * arb(c.rho) ** (arb(4) / 3) * arb(c.r2)
    be = min(two_c, leak, key=lambda v: float(v.mid()))
    return al, be


def _ball(value):
    """An arb ball as a dict: its string, lower and upper bounds (floats, widened by one ulp outward)."""
    lo, hi = float(value.lower()), float(value.upper())
    return {"arb": value.str(radius=True), "lower": math.nextafter(lo, -math.inf),
            "upper": math.nextafter(hi, math.inf), "mid": float(value.mid())}


def certified_constants(controller, prec=128):
    """Certified ball (arb) enclosures of γ, γ_required and the guaranteed time.

    Sai, Xu & Zhang 2023, eqs. (28), (62) [recon] through
    :func:`lemmas.lemma2.gamma_bar_arb` (eq. (6)). The file's decimal
    parameters are taken as the binary doubles the program holds; the
    min-branches of α and β are chosen at their midpoints (their balls do not
    overlap unless the two branches agree to ~1e-30).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams
    prec : int, optional
        Working precision in bits.

    Returns
    -------
    dict
        ``{"alpha", "beta", "gamma", "gamma_required", "guaranteed_settling_time"}``,
        each ``{"arb", "lower", "upper", "mid"}``, plus ``"prec"``.
    """
    from flint import arb

    from lemmas.base import arb_precision
    from lemmas.lemma2 import gamma_bar_arb

    with arb_precision(prec):
        al, be = _arb_alpha_beta(controller)
        g = gamma_bar_arb(al, be, arb(controller.p), arb(controller.q), arb(controller.phi), prec=prec)
        g_req = gamma_bar_arb(al, be / 3, arb(3) / 4, arb(2), arb(controller.phi), prec=prec)
        t = arb(controller.Tc) * g_req / g
        return {"alpha": _ball(al), "beta": _ball(be), "gamma": _ball(g), "gamma_required": _ball(g_req),
                "guaranteed_settling_time": _ball(t), "prec": prec}


# ---------------------------------------------------------------- symbolic


def theorem_symbols():
    """Sympy symbols of the controller constants of Theorem 1.

    Returns
    -------
    dict of str to sympy.Symbol
        Positive symbols ``p q phi rho k_min c_min a l1 l2 r1 r2 lam Tc
        Delta_bar d_bar delta sigma``.
    """
    import sympy as sp

    latex = {"phi": r"\varphi", "rho": r"\rho", "k_min": "k_{min}", "c_min": "c_{min}", "lam": r"\lambda",
             "Tc": "T_c", "Delta_bar": r"\bar{\Delta}", "d_bar": r"\bar{d}", "delta": r"\delta",
             "sigma": r"\sigma", "l1": "l_1", "l2": "l_2", "r1": "r_1", "r2": "r_2"}
    names = ("p", "q", "phi", "rho", "k_min", "c_min", "a", "l1", "l2", "r1", "r2", "lam", "Tc",
             "Delta_bar", "d_bar", "delta", "sigma")
    return {name: sp.Symbol(latex.get(name, name), positive=True) for name in names}


def constants_expr(eta_drive="g"):
    """Sympy expressions of α, β, γ, γ_required, T_guaranteed, Λ1, Λ2.

    Sai, Xu & Zhang 2023, Theorem 1 [text], eqs. (28), (62) [recon]; γ's via
    :func:`lemmas.lemma2.gamma_bar_expr` (eq. (6)).

    Parameters
    ----------
    eta_drive : {"g", "sat"}, optional
        ``"sat"`` drops Δ̄² from Λ1 (docs/reconstruction.md, "Controller").

    Returns
    -------
    dict of str to sympy.Expr
        Keys ``alpha beta gamma gamma_required guaranteed_settling_time
        Lambda1 Lambda2``; ``"symbols"`` maps names to the symbols used.
    """
    import sympy as sp

    from lemmas.lemma2 import gamma_bar_expr

    if eta_drive not in ("g", "sat"):
        raise InputError(f"eta_drive must be 'g' or 'sat', got {eta_drive!r}", code="out-of-range")
    S = theorem_symbols()
    al = sp.Min(2 ** sp.Rational(3, 4) * S["k_min"], S["r1"])
    be = sp.Min(2 * S["c_min"], 2 * S["r2"] - sp.Rational(9, 2) * S["rho"] ** sp.Rational(4, 3) * S["r2"])
    g = gamma_bar_expr(al, be, S["p"], S["q"], S["phi"])                          # (28)
    g_req = gamma_bar_expr(al, be / 3, sp.Rational(3, 4), 2, S["phi"])            # (62)
    gap2 = 0 if eta_drive == "sat" else S["Delta_bar"] ** 2
    lam1 = S["l1"] + S["l2"] + sp.Rational(1, 2) * (S["a"] ** 2 + gap2 + S["d_bar"] ** 2 + S["delta"] ** 2)
    s = g / S["Tc"]
    lam2 = (s / 2 * (S["r1"] / S["lam"]) * S["sigma"] ** 2 + s / 4 * S["r1"] * sp.Rational(3, 4) ** 3
            + s / 12 * (S["r2"] / S["lam"] ** 2) * S["sigma"] ** 4
            + 3 * s / 4 * S["r2"] / (S["lam"] ** 2 * S["rho"] ** 4) * S["sigma"] ** 4 + lam1)
    return {"alpha": al, "beta": be, "gamma": g, "gamma_required": g_req,
            "guaranteed_settling_time": S["Tc"] * g_req / g, "Lambda1": lam1, "Lambda2": lam2, "symbols": S}
