"""Theorem 1 of Sai, Xu & Zhang (2023): its constants for one controller, assembled from plain numbers.

Source: Sai, Xu & Zhang 2023, Theorem 1 and its proof, eqs. (28), (38)-(62);
docs/reconstruction.md, sections "Theorem 1" and "Findings of the
implementation". Each formula is defined once, symbolically, in
:mod:`pptnc_proof.theory.constants` (built on the lemma objects that prove
its constants); this module evaluates them with the generated evaluators
(:mod:`pptnc_proof.theory.constants_numeric`), checks the hypotheses the
lemmas need (their errors become pptnc_proof errors here,
:mod:`pptnc_proof.theory.lemma_errors`) and assembles
:class:`TheoremConstants`. It takes numbers — a controller's parameters,
torque limits, bounds — and builds no arm (a scenario's numbers come from
:mod:`pptnc_proof.dynamics.plant`).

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
from pptnc_proof.theory import constants_numeric as numeric
from pptnc_proof.theory.constants import BETA_SHARE_62, P62, Q62
from pptnc_proof.theory.lemma_errors import translated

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
    "rho_max",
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
    "Theorem1pConstants",
    "beta_1p",
    "input_gain_deficit",
    "theorem1p_constants",
    "constants_expr_1p",
]

#: ``1 − tanh 1``: the largest gap ``|sat(τ) − g(τ)|/τ_max`` (31)-(33) [recon] (Δ̄ at τ_max = 1).
TANH_GAP = numeric.Delta_bar(1.0)

#: One line to print next to any number from this module.
RECON_NOTE = ("(28), (62) and Δ̄ are reconstructions [recon] of formulas lost from the paper's text "
              "(docs/reconstruction.md); `pptnc audit` checks them on simulations.")

_P62, _Q62 = float(P62), float(Q62)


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

    @property
    def settling_bound(self):
        """Theorem 1's bound on the settling time, ``T_c·γ_required/γ`` (62) [recon], by its plain name.

        The same number as ``guaranteed_settling_time`` (the historical field
        name): a bound only where the proof covers the plant.

        Returns
        -------
        float
        """
        return self.guaranteed_settling_time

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
    return float(controller.k_min)  # the one definition: ControllerParams.k_min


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
    return float(controller.c_min)  # the one definition: ControllerParams.c_min


def alpha(controller):
    """``α = min{2^{3/4} k_min, r1}`` (constant ``alpha`` of :mod:`pptnc_proof.theory.constants`).

    Sai, Xu & Zhang 2023, Theorem 1 [text] (used in (28) and (62)).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float
    """
    return numeric.alpha(k_min(controller), controller.r1)  # α, Theorem 1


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
    return "r1" if controller.r1 <= numeric.alpha_k(k_min(controller)) else "k_min"


def _check_rho(rho):
    """ConditionViolation ``rho-range`` unless ρ > 0 (ρ^{4/3} of β is not defined for the proof otherwise)."""
    if not rho > 0:
        raise ConditionViolation(f"rho must be > 0 for beta, got {rho!r}", code="rho-range")


def beta_leakage_term(r2, rho):
    """``2 r2 − (9/2) ρ^{4/3} r2``, the σ̂-leakage branch of β (constant ``beta_r``).

    Sai, Xu & Zhang 2023, Theorem 1 [text]; from Lemma 5 with ι1 = 3, ι2 = 1,
    ι3 = ρ^{4/3} (through bound B4). Positive iff ``ρ < (2/3)^{3/2}``.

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
    _check_rho(rho)
    return numeric.beta_r(rho, r2)  # β's second branch, Theorem 1


def beta(controller):
    """``β = min{2 c_min, 2 r2 − (9/2) ρ^{4/3} r2}`` (constant ``beta``).

    Sai, Xu & Zhang 2023, Theorem 1 [text] (used in (28) and (62)).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float

    Raises
    ------
    ConditionViolation
        If ``ρ ≤ 0``.
    """
    _check_rho(controller.rho)
    return numeric.beta(controller.rho, c_min(controller), controller.r2)  # β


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
    leakage = beta_leakage_term(controller.r2, controller.rho)
    return "r2" if leakage <= numeric.beta_c(c_min(controller)) else "c_min"


def alpha_keeping_k_min(controller):
    """Smallest ``k_min`` that keeps ``α = r1``: ``r1 / 2^{3/4}`` (constant ``alpha_keeping_k_min``).

    Sai, Xu & Zhang 2023, Theorem 1 [text] (α's definition), solved for k_min symbolically.

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float
    """
    return numeric.alpha_keeping_k_min(controller.r1)


def rho_max():
    """The upper limit of ρ, ``(2/3)^{3/2} ≈ 0.5443`` (constant ``rho_max``).

    Sai, Xu & Zhang 2023, Theorem 1 [text] (``0 < ρ < (2/3)^{3/2}``): β's leakage branch
    ``2 r2 − (9/2) ρ^{4/3} r2`` (:func:`beta_leakage_term`) is positive iff ``ρ < rho_max()``; solved for ρ
    symbolically from that branch.

    Returns
    -------
    float
    """
    return numeric.rho_max()


def beta_keeping_c_min(controller):
    """Smallest ``c_min`` that keeps β at its leakage branch (constant ``beta_keeping_c_min``).

    Sai, Xu & Zhang 2023, Theorem 1 [text] (β's definition), solved for c_min symbolically:
    ``(2r2 − (9/2)ρ^{4/3}r2)/2``.

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float

    Raises
    ------
    ConditionViolation
        If ``ρ ≤ 0``.
    """
    _check_rho(controller.rho)
    return numeric.beta_keeping_c_min(controller.rho, controller.r2)


# ---------------------------------------------------------------- γ


def exponents(p, q):
    """``m_p = (1 − p)/(q − p)``, ``m_q = (q − 1)/(q − p)`` of (28) (constants ``m_p``, ``m_q``).

    Sai, Xu & Zhang 2023, eq. (6)/(28); Lemma 1's exponents at k = 1.

    Parameters
    ----------
    p, q : float

    Returns
    -------
    tuple of float
        ``(m_p, m_q)``.
    """
    return numeric.m_p(p, q), numeric.m_q(p, q)


def _gamma_of(alpha_value, beta_value, p, q, phi):
    """γ̄ of Lemma 2 (6), through the lemma's own float evaluator (the fast path of constant ``gamma``).

    :func:`lemmas.lemma2.gamma_bar` checks Lemma 2's hypotheses and evaluates
    (6) in a fixed order of operations; the simulator's loop gain ``s = γ/T_c``
    depends on its last bit (chaotic runs amplify it), so this hand-written
    form stays, and the tests check it against the generated evaluator of the
    symbolic definition on random parameters covering both branches of α and β.
    """
    from lemmas.lemma2 import gamma_bar

    with translated():
        return gamma_bar(alpha_value, beta_value, p, q, phi)  # (28) = (6)


def _beta_share(beta_value):
    """``β/3`` of (62): β times Lemma 4's factor 1/3, as an exact division."""
    return beta_value * BETA_SHARE_62.numerator / BETA_SHARE_62.denominator


def _gamma_required_of(alpha_value, beta_value, phi):
    """γ̄ of Lemma 2 (6) for (62), ``(α, β/3, 3/4, 2, φ)`` (the fast path of constant ``gamma_required``)."""
    from lemmas.lemma2 import gamma_bar

    with translated():
        return gamma_bar(alpha_value, _beta_share(beta_value), _P62, _Q62, phi)  # (62) -> (6)


def gamma(controller):
    """γ of Theorem 1: ``γ̄(α, β, p, q, φ)`` of Lemma 2 (constant ``gamma``).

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
        When a hypothesis of Lemma 2 fails.
    """
    c = controller
    return _gamma_of(alpha(c), beta(c), c.p, c.q, c.phi)  # (28)


def gamma_required(controller):
    """γ̄ that Lemma 2 needs for (62): ``γ̄(α, β/3, 3/4, 2, φ)`` (constant ``gamma_required``).

    Sai, Xu & Zhang 2023, eq. (62) [recon] with Lemma 2 eq. (6); the project's
    finding under (62).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float
    """
    c = controller
    return _gamma_required_of(alpha(c), beta(c), c.phi)  # (62) -> (6)


def guaranteed_settling_time(Tc, gamma_value, gamma_required_value):
    """Settling time Theorem 1 really guarantees: ``T_c · γ_required / γ`` (constant ``guaranteed_settling_time``).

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
    return numeric.guaranteed_settling_time(Tc, gamma_value, gamma_required_value)  # T_c' = T_c γ_required / γ


# ---------------------------------------------------------------- Λ1, Λ2


def Delta_bar(tau_max):
    """Saturation-approximation gap ``Δ̄_i = τ_max,i (1 − tanh 1)`` per joint (constant ``Delta_bar``).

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
    return tuple(numeric.Delta_bar(float(t)) for t in tau_max)  # (33)


def Lambda1(controller, Delta_bar_max, d_bar, delta, a=None):
    """``Λ1 = l1 + l2 + ½(a² + Δ̄² + d̄² + δ²)``; without Δ̄² for ``eta_drive = "sat"`` (constants ``Lambda1``, ``Lambda1_sat``).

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
    c = controller
    a = c.a if a is None else a
    if c.eta_drive == "sat":
        return numeric.Lambda1_sat(a, c.l1, c.l2, d_bar, delta)  # Λ1 without Δ̄²
    return numeric.Lambda1(a, c.l1, c.l2, d_bar, delta, Delta_bar_max)  # Λ1


def Lambda2(controller, gamma_value, sigma, Lambda1_value):
    """Λ2 of Theorem 1, the constant η of (62) (constant ``Lambda2``).

    Sai, Xu & Zhang 2023, Theorem 1 [text]:
    ``Λ2 = γ/(2T_c)(r1/λ)σ² + γ/(4T_c) r1(¾)³ + γ/(12T_c)(r2/λ²)σ⁴
    + 3γ/(4T_c) r2/(λ²ρ⁴) σ⁴ + Λ1`` — the ½, ¼(¾)³, 1/12 and (3/4)ρ^{−4} are the
    constants of bounds B2, B1, B3 and Lemma 5 (through B4).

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
    return numeric.Lambda2(c.rho, c.r1, c.r2, c.lam, c.Tc, sigma, gamma_value, Lambda1_value)  # Λ2


def residual_bounds(constants, Lambda2_value):
    """Residual set (7) applied to (62): bounds on V and on ``|e1|`` (constants ``residual_bound_V``, ``_e1``).

    Sai, Xu & Zhang 2023, Lemma 2 eq. (7) with ``ᾱ = α, β̄ = β/3, p = 3/4,
    q = 2, φ, η = Λ2`` and the effective time ``T_c' = T_c γ_required/γ``
    (see the module docstring), and ``|e1| ≤ sqrt(2V)`` from (38).

    Parameters
    ----------
    constants : TheoremConstants
        Uses ``alpha``, ``beta``, ``phi``, ``gamma_required`` and ``guaranteed_settling_time``.
    Lambda2_value : float
        Λ2 (η of (62)).

    Returns
    -------
    tuple of float
        ``(V_bound, e1_bound)``.

    Raises
    ------
    InputError, ConditionViolation
        When a hypothesis of Lemma 2 fails (e.g. Λ2 < 0).
    """
    from lemmas.lemma2 import check_lemma2_hypotheses

    c = constants
    with translated():
        check_lemma2_hypotheses(c.alpha, _beta_share(c.beta), _P62, _Q62, c.phi, Lambda2_value,
                                c.guaranteed_settling_time)
    V = numeric.residual_bound_V(c.phi, c.alpha, c.beta, c.gamma_required, c.guaranteed_settling_time,
                                 Lambda2_value)  # (7) with T_c'
    return V, numeric.residual_bound_e1(V)  # |e1| ≤ sqrt(2V), (38)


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
    g, g_req = _gamma_of(al, be, c.p, c.q, c.phi), _gamma_required_of(al, be, c.phi)
    m_p, m_q = exponents(c.p, c.q)
    base = TheoremConstants(
        k_min=k_min(c), c_min=c_min(c), alpha=al, beta=be,
        alpha_branch=alpha_branch(c), beta_branch=beta_branch(c), m_p=m_p, m_q=m_q,
        gamma=g, s=numeric.s(c.Tc, g), Tc=c.Tc, phi=c.phi, gamma_required=g_req,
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


def _ball(value):
    """An arb ball as a dict: its string, lower and upper bounds (floats, widened by one ulp outward)."""
    lo, hi = float(value.lower()), float(value.upper())
    return {"arb": value.str(radius=True), "lower": math.nextafter(lo, -math.inf),
            "upper": math.nextafter(hi, math.inf), "mid": float(value.mid())}


def certified_constants(controller, prec=128):
    """Certified ball (arb) enclosures of α, β, γ, γ_required and the guaranteed time.

    Sai, Xu & Zhang 2023, eqs. (28), (62) [recon], evaluated by the generated
    ``*_arb`` evaluators of :mod:`pptnc_proof.theory.constants`. The file's
    decimal parameters are taken as the binary doubles the program holds; the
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

    Raises
    ------
    ConditionViolation, InputError
        When a hypothesis of Lemma 2 fails at the midpoints.
    """
    from flint import arb

    from lemmas.base import arb_precision
    from lemmas.lemma2 import check_lemma2_hypotheses

    c = controller
    with arb_precision(prec):
        al = numeric.alpha_arb(arb(k_min(c)), arb(c.r1))
        be = numeric.beta_arb(arb(c.rho), arb(c_min(c)), arb(c.r2))
        mid_al, mid_be = float(al.mid()), float(be.mid())
        with translated():
            check_lemma2_hypotheses(mid_al, mid_be, c.p, c.q, c.phi)
            check_lemma2_hypotheses(mid_al, _beta_share(mid_be), _P62, _Q62, c.phi)
        g = numeric.gamma_arb(arb(c.p), arb(c.q), arb(c.phi), al, be)
        g_req = numeric.gamma_required_arb(arb(c.phi), al, be)
        t = numeric.guaranteed_settling_time_arb(arb(c.Tc), g, g_req)
        return {"alpha": _ball(al), "beta": _ball(be), "gamma": _ball(g), "gamma_required": _ball(g_req),
                "guaranteed_settling_time": _ball(t), "prec": prec}


# ---------------------------------------------------------------- symbolic

_SYMBOL_NAMES = ("p", "q", "phi", "rho", "k_min", "c_min", "a", "l1", "l2", "r1", "r2", "lam", "Tc",
                 "Delta_bar", "d_bar", "delta", "sigma")


def theorem_symbols():
    """Sympy symbols of the controller constants of Theorem 1 (those of :mod:`pptnc_proof.theory.constants`).

    Returns
    -------
    dict of str to sympy.Symbol
        Positive symbols ``p q phi rho k_min c_min a l1 l2 r1 r2 lam Tc
        Delta_bar d_bar delta sigma``.
    """
    from pptnc_proof.theory.constants import symbols

    S = symbols()
    return {name: S[name] for name in _SYMBOL_NAMES}


def constants_expr(eta_drive="g"):
    """Sympy expressions of α, β, γ, γ_required, T_guaranteed, Λ1, Λ2 in the parameters.

    Sai, Xu & Zhang 2023, Theorem 1 [text], eqs. (28), (62) [recon]: the
    definitions of :mod:`pptnc_proof.theory.constants`, expanded down to the
    symbols of :func:`theorem_symbols` (Δ̄ kept as a symbol).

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
    from pptnc_proof.theory.constants import expression, symbols

    if eta_drive not in ("g", "sat"):
        raise InputError(f"eta_drive must be 'g' or 'sat', got {eta_drive!r}", code="out-of-range")
    keep = ("Delta_bar",)
    out = {name: expression(name, expand=True, keep=keep)
           for name in ("alpha", "beta", "gamma", "gamma_required", "guaranteed_settling_time")}
    lam1_name = "Lambda1_sat" if eta_drive == "sat" else "Lambda1"
    out["Lambda1"] = expression(lam1_name, expand=True, keep=keep)
    S = symbols()
    lam2 = expression("Lambda2", expand=True, keep=keep + ("Lambda1",))
    out["Lambda2"] = lam2.xreplace({S["Lambda1"]: out["Lambda1"]})
    out["symbols"] = theorem_symbols()
    return out


# ---------------------------------------------------------------- Theorem 1′


@dataclass(frozen=True)
class Theorem1pConstants:
    """The constants of Theorem 1′ (docs/reconstruction.md, "Theorem 1") for one controller and arm.

    Parameters
    ----------
    beta : float
        ``β′ = min{c_min, 2r2 − (9/2)ρ^{4/3}r2}``.
    gamma_required : float
        ``γ̄(α, β′/3, 3/4, 2, φ)``.
    guaranteed_settling_time : float
        ``T_c″ = T_c γ′_req/γ``.
    b_lo : tuple of float
        Per joint, the smallest input gain ``b = M_ii⁻¹`` the bound covers.
    input_gain_deficit : float
        ``D̄ = max_i τ_max,i (1 − b_lo,i)⁺``.
    eta_bar : float
        The bound of ``|η|`` along the trajectory the constants are for.
    Lambda_b, Lambda_eta : float
        ``(3/4)(s c_min)^{−1/3} D̄^{4/3}`` and ``(3/4)(s c_min)^{−1/3} η̄^{4/3}``.
    Lambda2, residual_bound_V, residual_bound_e1 : float or None
        ``Λ2′ = Λ2 + Λ_b + Λ_η`` and Theorem 1′'s residual set (None when Λ2 is unknown).
    """

    beta: float
    gamma_required: float
    guaranteed_settling_time: float
    b_lo: tuple
    input_gain_deficit: float
    eta_bar: float
    Lambda_b: float
    Lambda_eta: float
    Lambda2: float | None = None
    residual_bound_V: float | None = None
    residual_bound_e1: float | None = None

    def as_dict(self):
        """The constants as a plain dict (tuples become lists), for JSON.

        Returns
        -------
        dict
        """
        out = dict(self.__dict__)
        out["b_lo"] = list(out["b_lo"])
        return out


def beta_1p(controller):
    """``β′ = min{c_min, 2 r2 − (9/2) ρ^{4/3} r2}`` of Theorem 1′ (constant ``beta_1p``).

    Theorem 1′ [project] (docs/reconstruction.md): Lemma 5 at ι = (1, 3, s c_min) takes a
    quarter of ``s c_min x⁴`` from each cubic decay.

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float
    """
    c = controller
    return numeric.beta_1p(c.rho, c_min(c), c.r2)  # β′


def input_gain_deficit(tau_max, b_lo):
    """``D̄ = max_i τ_max,i (1 − b_lo,i)⁺`` of Theorem 1′ (constant ``input_gain_deficit``, largest over joints).

    Theorem 1′ [project]: ``(b − 1) s2 sat(τ) ≤ τ_max (1 − b)⁺ |s2|`` because the
    law's τ opposes s2.

    Parameters
    ----------
    tau_max, b_lo : sequence of float
        Per joint.

    Returns
    -------
    float
    """
    return max(numeric.input_gain_deficit(float(t), float(b)) for t, b in zip(tau_max, b_lo))  # D̄


def theorem1p_constants(base, controller, tau_max, b_lo, eta_bar=0.0):
    """Every constant of Theorem 1′ from Theorem 1's (α, γ, s, φ, Λ2 unchanged: the law is the paper's).

    Theorem 1′ [project] (docs/reconstruction.md, "Theorem 1"), Lemma 2 eqs. (6), (7).

    Parameters
    ----------
    base : TheoremConstants
        Theorem 1's constants of the same controller (its Λ2 may be None).
    controller : pptnc_proof.input.params.ControllerParams
    tau_max : sequence of float
        Torque limits per joint.
    b_lo : sequence of float
        Smallest input gain per joint (> 0).
    eta_bar : float, optional
        Bound of ``|η|`` along the trajectory (0: η ≡ 0).

    Returns
    -------
    Theorem1pConstants

    Raises
    ------
    ConditionViolation
        ``b_lo ≤ 0``, ``η̄ < 0`` or ``β′ ≤ 0``.
    """
    from lemmas.lemma2 import check_lemma2_hypotheses

    c = controller
    b_lo = tuple(float(b) for b in b_lo)
    if not all(b > 0 for b in b_lo):
        raise ConditionViolation(f"b_lo = {b_lo} must be > 0 (an input gain M_ii^-1)", code="b-nonpositive")
    if not (math.isfinite(eta_bar) and eta_bar >= 0):
        raise ConditionViolation(f"eta_bar = {eta_bar!r} must be a finite number >= 0", code="eta-bar")
    be = beta_1p(c)
    if not be > 0:
        raise ConditionViolation(f"beta' = {be:g} must be > 0", code="beta-nonpositive")
    g_req = numeric.gamma_required_1p(c.phi, base.alpha, be)  # γ′_req
    t = numeric.guaranteed_settling_time_1p(base.Tc, base.gamma, g_req)  # T_c″
    D = input_gain_deficit(tau_max, b_lo)
    lam_b = numeric.Lambda_b(base.c_min, base.Tc, base.gamma, D)
    lam_eta = numeric.Lambda_eta(base.c_min, base.Tc, float(eta_bar), base.gamma)
    out = Theorem1pConstants(beta=be, gamma_required=g_req, guaranteed_settling_time=t, b_lo=b_lo,
                             input_gain_deficit=D, eta_bar=float(eta_bar), Lambda_b=lam_b, Lambda_eta=lam_eta)
    if base.Lambda2 is None:
        return out
    lam2 = numeric.Lambda2_1p(base.Lambda2, lam_b, lam_eta)  # Λ2′
    with translated():
        check_lemma2_hypotheses(base.alpha, _beta_share(be), _P62, _Q62, c.phi, lam2, t)
    V = numeric.residual_bound_V_1p(c.phi, base.alpha, be, g_req, t, lam2)  # (7) with T_c″
    return replace(out, Lambda2=lam2, residual_bound_V=V, residual_bound_e1=numeric.residual_bound_e1_1p(V))


def constants_expr_1p(eta_drive="g"):
    """Sympy expressions of Theorem 1′'s β′, γ′_req, T_c″ and Λ2′ in the parameters.

    Theorem 1′ [project]; the definitions of :mod:`pptnc_proof.theory.constants`
    expanded like :func:`constants_expr` (Δ̄ and ``D̄ = input_gain_deficit`` kept as symbols).

    Parameters
    ----------
    eta_drive : {"g", "sat"}, optional

    Returns
    -------
    dict of str to sympy.Expr
        Keys ``alpha gamma beta gamma_required guaranteed_settling_time Lambda1 Lambda2``
        (the primed ones under the unprimed names) and ``"symbols"`` (with ``b_lo``,
        ``eta_bar``, ``input_gain_deficit``).
    """
    from pptnc_proof.theory.constants import expression, symbols

    base = constants_expr(eta_drive)
    S = symbols()
    keep = ("Delta_bar", "input_gain_deficit")
    out = {"alpha": base["alpha"], "gamma": base["gamma"], "Lambda1": base["Lambda1"]}
    for name in ("beta", "gamma_required", "guaranteed_settling_time"):
        out[name] = expression(name + "_1p", expand=True, keep=keep)
    lam2 = expression("Lambda2_1p", expand=True, keep=keep + ("Lambda2",))
    out["Lambda2"] = lam2.xreplace({S["Lambda2"]: base["Lambda2"]})
    out["symbols"] = {**base["symbols"], **{k: S[k] for k in ("b_lo", "eta_bar", "input_gain_deficit")}}
    return out
