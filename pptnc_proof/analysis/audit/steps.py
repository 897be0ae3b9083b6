"""Every inequality of the proof of Theorem 1, checked pointwise on recorded samples.

Each step is an inequality ``lhs ≤ variable + constant`` evaluated per joint
at every recorded sample (arrays of shape ``(T, n)``); the margin is
``variable + constant − lhs``. A sample passes when the margin is ≥ −tol with
``tol = RTOL · max(|lhs|, |variable|, |constant|) + ATOL`` (round-off of the
evaluation, not a modelling allowance).

Beyond "does it hold", every step with an additive constant reports the
smallest constant the data needs, ``needed = max(lhs − variable)``, and the
ratio ``tightness = constant / needed``. A step whose constant exceeds what
the data needs by more than :data:`LOOSE_FACTOR` holds with ``loose`` set
(status ``"holds-loose"``) — it holds only because the constant is enormous.
Verdicts are :class:`pptnc_proof.evidence.Verdict` values (``holds`` or
``fails``, at the samples).

Methods: ``identity`` (an algebraic identity: holds up to round-off),
``lemma`` (a proven inequality — Lemma 3, 4, 5 or an elementary bound — so a
failure is an implementation error), ``sampled`` (true only if an estimated
or stated bound — δ, d̄, Λ2 — covers the data).

Equation numbers are the paper's; the individual σ̃ bounds (49), (52)–(57) are
the project's reconstruction [recon] of lost displays (docs/reconstruction.md, "Proof of Theorem 1").

The constants of the ``lemma`` steps are the lemma objects' own numbers, so
``pptnc lemmas`` passing says something about them: Lemma 5's proof instance
(the 9/4 ρ^{4/3} and 3/4 ρ^{−4}, :data:`lemmas.lemma5.PROOF_INSTANCE`), bounds
B1–B4 (¼(¾)³, ½, 1/12, :mod:`lemmas.bounds`) and Lemma 4's factor 1/3
(:func:`lemmas.lemma4.zuo_factor`); Lemma 3's κ is passed in by the caller.
"""

from dataclasses import dataclass, field

import numpy as np

from lemmas.bounds import (POWER_BOUND_CONSTANT, POWER_BOUND_EXPONENT, SIGMA_HAT_WEIGHT, cubic_split_bound_rhs,
                           sigma_hat_cubed_coefficients)
from lemmas.lemma4 import zuo_factor
from lemmas.lemma5 import PROOF_INSTANCE
from pptnc_proof.analysis.audit.residual import decay_62
from pptnc_proof.evidence import Verdict, step_verdict

__all__ = [
    "RTOL",
    "ATOL",
    "LOOSE_FACTOR",
    "StepResult",
    "check_inequality",
    "check_identity",
    "step_43",
    "step_44",
    "step_45",
    "step_47_disturbance",
    "step_47_saturation_gap",
    "step_49",
    "step_am_gm",
    "step_lemma5",
    "step_sigma_cubic",
    "step_power_bound",
    "step_60",
    "step_61",
    "step_62",
]

#: Relative round-off tolerance of a pointwise check.
RTOL = 1e-9
#: Absolute round-off tolerance of a pointwise check.
ATOL = 1e-12
#: A constant larger than this factor times what the data needs is "loose".
LOOSE_FACTOR = 1e3


@dataclass(frozen=True)
class StepResult:
    """The outcome of one pointwise check.

    Attributes
    ----------
    equation, description, method : str
        What was checked and how (``identity`` | ``lemma`` | ``sampled``).
    holds_fraction : float
        Fraction of (sample, joint) pairs where it holds within tolerance.
    worst_margin, worst_relative_margin : float
        The smallest margin, absolute and relative to ``max(|lhs|, |rhs|)``.
    worst_time : float
        Time (s) of the worst margin.
    worst_joint : int
        Joint (0-based) of the worst margin.
    constant : float or None
        The largest additive constant of the bound over joints (None if none).
    needed_constant : float or None
        ``max(lhs − variable)`` over samples and joints: the constant the data needs.
    tightness : float or None
        ``constant / needed_constant`` (None when no constant or none needed).
    verdict : pptnc_proof.evidence.Verdict
        ``holds`` or ``fails`` at the samples (:class:`~pptnc_proof.evidence.Verdict`); given as
        ``"holds-loose"`` it is ``holds`` with :attr:`loose` set.
    margins : numpy.ndarray
        ``(T, n)`` margins, for the figures (not serialised).
    proof : str
        The step's verdict for *all* states from the proof checker (``pptnc prove``), e.g.
        ``"proved (lemma)"``, shown beside the sampled margin (from
        :func:`pptnc_proof.analysis.proof_check.proof_verdicts`); ``"not checked"`` until that verdict is
        supplied, ``"no step of the proof"`` for a check with no counterpart in the proof.
    loose : bool
        The step holds only because its constant is more than :data:`LOOSE_FACTOR` times what the
        data needs.
    """

    equation: str
    description: str
    method: str
    holds_fraction: float
    worst_margin: float
    worst_relative_margin: float
    worst_time: float
    worst_joint: int
    constant: float | None
    needed_constant: float | None
    tightness: float | None
    verdict: str
    margins: np.ndarray = field(repr=False, compare=False)
    proof: str = "not checked"
    loose: bool = False

    def __post_init__(self):
        if self.verdict == "holds-loose":
            object.__setattr__(self, "loose", True)
        object.__setattr__(self, "verdict", step_verdict(self.verdict))

    @property
    def status(self):
        """The status in words: ``"holds"``, ``"holds-loose"`` (see :attr:`loose`) or ``"fails"``."""
        return "holds-loose" if self.loose and self.verdict == Verdict.HOLDS else str(self.verdict)

    @property
    def samples(self):
        """Number of (sample, joint) pairs the verdict rests on."""
        return int(np.size(self.margins))

    @property
    def holds(self):
        """True when the step holds at every sample (within round-off)."""
        return self.verdict != "fails"

    def as_dict(self):
        """The JSON fields of the step (no arrays).

        Returns
        -------
        dict
        """
        return {key: getattr(self, key) for key in (
            "equation", "description", "method", "holds_fraction", "worst_margin",
            "worst_relative_margin", "worst_time", "worst_joint", "constant",
            "needed_constant", "tightness", "verdict", "proof", "loose")} | {"samples": self.samples}


def _as2d(x, shape):
    """Broadcast a scalar, per-joint ``(n,)`` or ``(T, n)`` value to ``shape``."""
    return np.broadcast_to(np.asarray(x, dtype=float), shape)


def _verdict(holds_all, constant, needed):
    """``fails`` / ``holds-loose`` (constant > LOOSE_FACTOR × needed) / ``holds``."""
    if not holds_all:
        return "fails"
    if constant is not None and needed is not None and needed > 0 and constant > LOOSE_FACTOR * needed:
        return "holds-loose"
    return "holds"


def check_inequality(equation, description, method, t, lhs, variable, constant=0.0):
    """Check ``lhs ≤ variable + constant`` pointwise and summarise the margins.

    Parameters
    ----------
    equation, description, method : str
        Labels (method: ``identity``, ``lemma`` or ``sampled``).
    t : numpy.ndarray
        ``(T,)`` sample times.
    lhs, variable : array_like
        ``(T, n)`` left side and the state-dependent part of the right side.
    constant : float or array_like, optional
        The additive constant (scalar or per joint ``(n,)``); 0 for none.

    Returns
    -------
    StepResult
    """
    lhs = np.asarray(lhs, dtype=float)
    shape = lhs.shape
    variable = _as2d(variable, shape)
    const = _as2d(constant, shape)
    margin = variable + const - lhs
    scale = np.maximum(np.maximum(np.abs(lhs), np.abs(variable)), np.abs(const))
    ok = margin >= -(RTOL * scale + ATOL)
    rel = margin / np.maximum(np.maximum(np.abs(lhs), np.abs(variable + const)), 1e-300)
    worst = np.unravel_index(int(np.argmin(margin)), shape)
    has_constant = bool(np.any(np.asarray(constant) != 0))
    needed = float(np.max(lhs - variable)) if has_constant else None
    const_max = float(np.max(np.asarray(constant, dtype=float))) if has_constant else None
    tight = const_max / needed if has_constant and needed > 0 else None
    return StepResult(
        equation=equation, description=description, method=method,
        holds_fraction=float(np.mean(ok)), worst_margin=float(margin[worst]),
        worst_relative_margin=float(np.min(rel)), worst_time=float(np.asarray(t)[worst[0]]),
        worst_joint=int(worst[1]), constant=const_max, needed_constant=needed,
        tightness=tight, verdict=_verdict(bool(np.all(ok)), const_max, needed),
        margins=margin)


def check_identity(equation, description, t, lhs, rhs, scale):
    """Check ``lhs = rhs`` pointwise up to round-off relative to ``scale``.

    The margin is ``−|lhs − rhs|``; a sample passes when
    ``|lhs − rhs| ≤ RTOL_ID · scale + ATOL`` with ``RTOL_ID = 1e-7`` (the terms
    summed are up to 1e7 times larger than their sum in saturated runs).

    Parameters
    ----------
    equation, description : str
        Labels.
    t : numpy.ndarray
        ``(T,)`` sample times.
    lhs, rhs, scale : array_like
        ``(T, n)``; ``scale`` is the magnitude of the largest summed term.

    Returns
    -------
    StepResult
    """
    lhs = np.asarray(lhs, dtype=float)
    diff = np.abs(lhs - np.asarray(rhs, dtype=float))
    ok = diff <= 1e-7 * np.asarray(scale, dtype=float) + ATOL
    worst = np.unravel_index(int(np.argmax(diff)), lhs.shape)
    rel = diff / np.maximum(np.asarray(scale, dtype=float), 1e-300)
    return StepResult(
        equation=equation, description=description, method="identity",
        holds_fraction=float(np.mean(ok)), worst_margin=float(-diff[worst]),
        worst_relative_margin=float(-np.max(rel)), worst_time=float(np.asarray(t)[worst[0]]),
        worst_joint=int(worst[1]), constant=None, needed_constant=None, tightness=None,
        verdict="holds" if bool(np.all(ok)) else "fails", margins=-diff)


def step_43(t, e1, xi1, xi1_bar, kappa, l1):
    """(43) ``e1 ξ1 ≤ −e1 ξ̄1 + κ l1`` (Lemma 3 on (26); Sai, Xu & Zhang 2023, eq. (43) [recon]).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    e1, xi1, xi1_bar : numpy.ndarray
        ``(T, n)`` recorded values.
    kappa, l1 : float
        Lemma 3's κ and the smoothing constant of (26).

    Returns
    -------
    StepResult
    """
    return check_inequality("(43)", "e1*xi1 <= -e1*xi1_bar + kappa*l1 (Lemma 3)", "lemma",
                            t, e1 * xi1, -e1 * xi1_bar, kappa * l1)  # (43)


def step_44(t, s2, tau, xi2_bar, kappa, l2):
    """(44) ``s2 τ ≤ −s2 ξ̄2 + κ l2`` (Lemma 3 on (36); Sai, Xu & Zhang 2023, eq. (44) [recon]).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    s2, tau, xi2_bar : numpy.ndarray
        ``(T, n)``; ``tau`` is the commanded (unsaturated) torque.
    kappa, l2 : float
        Lemma 3's κ and the smoothing constant of (36).

    Returns
    -------
    StepResult
    """
    return check_inequality("(44)", "s2*tau <= -s2*xi2_bar + kappa*l2 (Lemma 3)", "lemma",
                            t, s2 * tau, -s2 * xi2_bar, kappa * l2)  # (44)


def step_45(t, s2, F, psi_norm2, sigma, delta, a):
    """(45) Young on ``s2 F``: ``s2F ≤ s2²σ‖Ψ‖²/(2a²) + a²/2 + s2²/2 + δ²/2``.

    Sai, Xu & Zhang 2023, eq. (45) [recon]: ``F = W*ᵀΨ + Δ`` (29),
    ``s2W*ᵀΨ ≤ s2²‖W*‖²‖Ψ‖²/(2a²) + a²/2`` and ``s2Δ ≤ s2²/2 + δ²/2``. True on
    the data only as far as the fitted σ, δ cover F (method ``sampled``).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    s2, F, psi_norm2 : numpy.ndarray
        ``(T, n)`` (``psi_norm2`` is ``‖Ψ(Z)‖²``, the same for every joint).
    sigma, delta : float or numpy.ndarray
        Per-joint ``‖W‖²`` and δ of the fit.
    a : float
        Controller constant a.

    Returns
    -------
    StepResult
    """
    variable = s2**2 * sigma * psi_norm2 / (2 * a**2) + s2**2 / 2  # (45)
    constant = a**2 / 2 + np.asarray(delta, dtype=float) ** 2 / 2
    return check_inequality("(45)", "s2*F <= s2^2*sigma*|Psi|^2/(2a^2) + a^2/2 + s2^2/2 + delta^2/2 (Young)",
                            "sampled", t, s2 * F, variable, constant)


def step_47_disturbance(t, s2, d, d_bar):
    """(47) Young on ``s2 d``: ``s2 d ≤ s2²/2 + d̄²/2`` (Sai, Xu & Zhang 2023, eq. (47) [recon]).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    s2, d : numpy.ndarray
        ``(T, n)``; ``d = −M_ii⁻¹ τ_di`` (24).
    d_bar : float or numpy.ndarray
        The bound on |d| used in Λ1 (per joint).

    Returns
    -------
    StepResult
    """
    constant = np.asarray(d_bar, dtype=float) ** 2 / 2
    return check_inequality("(47)", "s2*d <= s2^2/2 + d_bar^2/2 (Young; needs |d| <= d_bar)",
                            "sampled", t, s2 * d, s2**2 / 2, constant)  # (47)


def step_47_saturation_gap(t, s2, varsigma, Delta_bar):
    """(47) Young on ``s2 ς``: ``s2 ς ≤ s2²/2 + Δ̄²/2`` with ``ς = sat(τ) − g(τ)``.

    Sai, Xu & Zhang 2023, eqs. (31)–(33), (47) [recon]: ``|ς| ≤ Δ̄ = τ_max(1 − tanh 1)``.

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    s2, varsigma : numpy.ndarray
        ``(T, n)``.
    Delta_bar : float or numpy.ndarray
        Per-joint Δ̄.

    Returns
    -------
    StepResult
    """
    constant = np.asarray(Delta_bar, dtype=float) ** 2 / 2
    return check_inequality("(47)", "s2*varsigma <= s2^2/2 + Delta_bar^2/2 (Young, |sat-g| <= Delta_bar)",
                            "lemma", t, s2 * varsigma, s2**2 / 2, constant)  # (47)


def step_49(t, sigma_tilde, sigma_hat, sigma):
    """(49) ``σ̃σ̂ ≤ −σ̃²/2 + σ²/2`` with ``σ = σ̃ + σ̂`` (Sai, Xu & Zhang 2023, eq. (49) [recon]).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    sigma_tilde, sigma_hat : numpy.ndarray
        ``(T, n)``.
    sigma : float or numpy.ndarray
        Per-joint σ.

    Returns
    -------
    StepResult
    """
    w = SIGMA_HAT_WEIGHT  # bound B2's ½
    constant = np.asarray(sigma, dtype=float) ** 2 * w.numerator / w.denominator
    return check_inequality("(49)", "sigma_tilde*sigma_hat <= -sigma_tilde^2/2 + sigma^2/2", "identity",
                            t, sigma_tilde * sigma_hat, -sigma_tilde**2 * w.numerator / w.denominator,
                            constant)  # (49)


def step_am_gm(t, sigma_tilde, sigma):
    """``σ̃σ³ − 3σ̃²σ² ≤ σ⁴/12`` (AM–GM; Sai, Xu & Zhang 2023, eqs. (52)–(57) [recon]).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    sigma_tilde : numpy.ndarray
        ``(T, n)``.
    sigma : float or numpy.ndarray
        Per-joint σ.

    Returns
    -------
    StepResult
    """
    sigma = np.asarray(sigma, dtype=float)
    lhs = sigma_tilde * sigma**3 - 3 * sigma_tilde**2 * sigma**2
    return check_inequality("(52)-(57)", "sigma_tilde*sigma^3 - 3*sigma_tilde^2*sigma^2 <= sigma^4/12 (AM-GM)",
                            "lemma", t, lhs, np.zeros_like(lhs), cubic_split_bound_rhs(sigma))  # (52)-(57), B3


def step_lemma5(t, sigma_tilde, sigma, rho):
    """``3σ̃³σ ≤ (9/4)ρ^{4/3}σ̃⁴ + (3/4)ρ^{−4}σ⁴`` (Lemma 5, ι=(3,1,ρ^{4/3}); eqs. (52)–(57) [recon]).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    sigma_tilde : numpy.ndarray
        ``(T, n)``.
    sigma : float or numpy.ndarray
        Per-joint σ.
    rho : float
        ρ of Theorem 1.

    Returns
    -------
    StepResult
    """
    sigma = np.asarray(sigma, dtype=float)
    inst = PROOF_INSTANCE  # ι = (3, 1, ρ^{4/3}), times 3
    lhs = float(inst.scale) * sigma_tilde**3 * sigma
    variable = float(inst.x_coefficient) * rho ** float(inst.x_rho_power) * sigma_tilde**4
    constant = float(inst.y_coefficient) * rho ** float(inst.y_rho_power) * sigma**4
    return check_inequality("(52)-(57)", "3*sigma_tilde^3*sigma <= (9/4)rho^(4/3)*sigma_tilde^4 + (3/4)rho^-4*sigma^4 (Lemma 5)",
                            "lemma", t, lhs, variable, constant)  # (52)-(57)


def step_sigma_cubic(t, sigma_tilde, sigma_hat, sigma, rho):
    """``σ̃σ̂³ ≤ σ⁴/12 + (3/4)ρ^{−4}σ⁴ − (1 − (9/4)ρ^{4/3})σ̃⁴`` (eqs. (52)–(57) [recon], combined).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    sigma_tilde, sigma_hat : numpy.ndarray
        ``(T, n)``.
    sigma : float or numpy.ndarray
        Per-joint σ.
    rho : float
        ρ of Theorem 1.

    Returns
    -------
    StepResult
    """
    sigma = np.asarray(sigma, dtype=float)
    k = {key: float(value) for key, value in sigma_hat_cubed_coefficients().items()}  # bound B4
    variable = -(1 - k["sigma_tilde4_rho_coefficient"] * rho ** k["sigma_tilde4_rho_power"]) * sigma_tilde**4
    constant = cubic_split_bound_rhs(sigma) + k["sigma4_rho_coefficient"] * rho ** k["sigma4_rho_power"] * sigma**4
    return check_inequality("(52)-(57)", "sigma_tilde*sigma_hat^3 <= sigma^4/12 + (3/4)rho^-4 sigma^4 - (1-(9/4)rho^(4/3))sigma_tilde^4",
                            "lemma", t, sigma_tilde * sigma_hat**3, variable, constant)  # (52)-(57)


def step_power_bound(t, V3):
    """``V3^{3/4} ≤ V3 + ¼(¾)³`` (the elementary bound behind the r1(¾)³ of Λ2; [derived]).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    V3 : numpy.ndarray
        ``(T, n)`` values of ``σ̃²/(2λ)``.

    Returns
    -------
    StepResult
    """
    return check_inequality("(58)", "V3^(3/4) <= V3 + (1/4)(3/4)^3 (x^p <= x + (1-p)p^(p/(1-p)))",
                            "lemma", t, V3 ** float(POWER_BOUND_EXPONENT), V3, float(POWER_BOUND_CONSTANT))  # B1


def step_60(t, V1, V2, V3):
    """(60) Lemma 4, ``p = 3/4``: ``(V1+V2+V3)^{3/4} ≤ V1^{3/4}+V2^{3/4}+V3^{3/4}`` (eq. (60) [recon]).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    V1, V2, V3 : numpy.ndarray
        ``(T, n)`` the three terms of V (38).

    Returns
    -------
    StepResult
    """
    p = float(POWER_BOUND_EXPONENT)  # (60) at (62)'s slow power; Lemma 4's factor is 1 for p ≤ 1
    return check_inequality("(60)", "V^(3/4) <= V1^(3/4) + V2^(3/4) + V3^(3/4) (Lemma 4)", "lemma",
                            t, (V1 + V2 + V3) ** p, V1**p + V2**p + V3**p)  # (60)


def step_61(t, V1, V2, V3):
    """(61) Lemma 4, ``p = 2``: ``V²/3 ≤ V1² + V2² + V3²`` (eq. (61) [recon]).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    V1, V2, V3 : numpy.ndarray
        ``(T, n)`` the three terms of V (38).

    Returns
    -------
    StepResult
    """
    factor = zuo_factor(3, 2)  # Lemma 4, n = 3 terms of V, p = 2: 1/3
    return check_inequality("(61)", "V^2/3 <= V1^2 + V2^2 + V3^2 (Lemma 4)", "lemma",
                            t, (V1 + V2 + V3) ** 2 * factor.numerator / factor.denominator,
                            V1**2 + V2**2 + V3**2)  # (61)


def step_62(t, Vdot, V, s, alpha, beta, Lambda2, label="(62)", description=None):
    """(62) ``V̇ ≤ −(γ/T_c)(α V^{3/4} + (β/3) V²) + Λ2`` (Sai, Xu & Zhang 2023, eq. (62) [recon]).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    Vdot, V : numpy.ndarray
        ``(T, n)``.
    s : float
        ``γ/T_c``.
    alpha, beta : float
        α, β of Theorem 1.
    Lambda2 : float or numpy.ndarray
        Λ2 per joint.
    label, description : str, optional
        Labels (the proof-model variant uses its own).

    Returns
    -------
    StepResult
    """
    variable = -decay_62(V, s, alpha, beta)  # (62)
    text = description or "Vdot <= -(gamma/Tc)(alpha V^(3/4) + (beta/3) V^2) + Lambda2, actual closed loop"
    return check_inequality(label, text, "sampled", t, Vdot, variable, Lambda2)
