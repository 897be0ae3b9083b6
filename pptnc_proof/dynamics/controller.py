"""The PPTNC law, per joint, vectorised over joints and a batch of trajectories.

Sai, Xu & Zhang 2023, eqs. (25)–(37) and the non-singular variant (64).
The displayed equations of the paper are lost; (26), (27), (30), (32), (34),
(35), (36), (37) and (64) below are the project's **reconstructions** [recon]
(spec "Controller, per joint (25)–(37)"), checked by the audit rather than
trusted. With ``s = γ/T_c``::

    e1  = x1 − y_d                                                  (25) [text]
    ξ̄1 = s (k1 sig^{1/2}(e1) + (c1/2) e1³)                         (27) [recon]
    ξ1  = −ξ̄1 tanh(e1 ξ̄1 / l1)                                     (26) [recon]
    s2  = x2 − ẏ_d − ξ1 − η                                         (35) [recon]
    σ̂̇ = λ/(2a²) s2² ‖Ψ‖² − s (r1 σ̂ + (r2/λ) σ̂³)                  (30) [recon]
    g(τ) = τ_max tanh(τ/τ_max)                                      (32) [recon]
    κ_η = s (k2 sig^{1/2}(η) + (c2/2) η³)
    η̇  = −κ_η + (g(τ) − τ)     [or sat(τ) − τ: eta_drive = "sat"]  (34) [recon]
    ξ̄2 = s (k2 sig^{1/2}(s2) + (c2/2) s2³) + σ̂ s2 ‖Ψ‖²/(2a²) + (3/2) s2 + κ_η  (37) [recon]
    τ   = −ξ̄2 tanh(s2 ξ̄2 / l2)                                     (36) [recon]

(64) [recon]: with ``s0 > 0``, ``sig^{1/2}(s2)`` in (37) becomes
``s2 (s2² + s0²)^{−1/4}``.

Digital form: σ̂ and η are updated by backward Euler, solved exactly — the
cubic of (30) in closed form (hyperbolic Cardano) with a Newton polish, the
equation of (34) by Newton from a tight upper bound with a per-entry
convergence certificate (:func:`solve_sigma_hat_backward_euler`,
:func:`solve_eta_backward_euler`).

Arrays are ``(B, n)`` (batch, joint); the controller state is
``[σ̂_1..σ̂_n, η_1..η_n]`` of shape ``(B, 2n)``. The controller never reads the
arm model (only ``τ_max`` for g and sat).
"""

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from pptnc_proof.dynamics.network import RBFNetwork, diagonal_coefficients, diagonal_norm2_from
from pptnc_proof.input.params import per_joint

__all__ = [
    "ControlOutput",
    "PPTNCController",
    "sig",
    "xi1_bar",
    "xi1",
    "xi1_derivative",
    "s2_error",
    "sigma_hat_dot",
    "g_smooth",
    "saturate",
    "kappa_eta",
    "eta_dot",
    "xi2_bar",
    "tau_law",
    "solve_sigma_hat_backward_euler",
    "solve_eta_backward_euler",
    "DIAGNOSTICS",
]

#: Names of the ``(B, n)`` diagnostics every PPTNC output carries.
DIAGNOSTICS = ("e1", "xi1_bar", "xi1", "xi1_dot", "s2", "xi2_bar", "psi_norm2", "g_tau",
               "kappa_eta", "eta", "sigma_hat", "network_term")

_NEWTON_ITERATIONS = 100
_ETA_EXTRA_ITERATIONS = 6


@dataclass(frozen=True)
class ControlOutput:
    """What a controller returns at one instant.

    Attributes
    ----------
    tau : numpy.ndarray
        ``(B, n)`` commanded torque (before the actuator saturation (20)).
    state_dot : numpy.ndarray
        ``(B, n_states)`` controller-state derivative (continuous mode).
    diagnostics : dict of str to numpy.ndarray
        ``(B, n)`` internal signals (see :data:`DIAGNOSTICS` for PPTNC).
    """

    tau: np.ndarray
    state_dot: np.ndarray
    diagnostics: dict = field(default_factory=dict)


# ---------------------------------------------------------------- formulas


def sig(x, power):
    """``sig^a(x) = |x|^a sign(x)`` (Sai, Xu & Zhang 2023, notation of Sect. 2).

    Parameters
    ----------
    x : numpy.ndarray
    power : float

    Returns
    -------
    numpy.ndarray
    """
    return np.sign(x) * np.abs(x) ** power


def xi1_bar(e1, s, k1, c1):
    """``ξ̄1 = s (k1 sig^{1/2}(e1) + (c1/2) e1³)`` (Sai, Xu & Zhang 2023, eq. (27) [recon]).

    Parameters
    ----------
    e1 : numpy.ndarray
        ``(B, n)`` tracking error (25).
    s : float
        ``γ/T_c``.
    k1, c1 : numpy.ndarray
        ``(n,)`` gains.

    Returns
    -------
    numpy.ndarray
    """
    return s * (k1 * sig(e1, 0.5) + 0.5 * c1 * e1 ** 3)  # (27)


def xi1(e1, xi1_bar_value, l1):
    """Virtual control ``ξ1 = −ξ̄1 tanh(e1 ξ̄1 / l1)`` (Sai, Xu & Zhang 2023, eq. (26) [recon]).

    Parameters
    ----------
    e1, xi1_bar_value : numpy.ndarray
        ``(B, n)``.
    l1 : float

    Returns
    -------
    numpy.ndarray
    """
    return -xi1_bar_value * np.tanh(e1 * xi1_bar_value / l1)  # (26)


def xi1_derivative(e1, de1, s, k1, c1, l1):
    """``ξ̇1 = (∂ξ1/∂e1) ė1`` of (26)–(27) [recon], finite at ``e1 = 0``.

    ``∂ξ1/∂e1 = −[ξ̄1' tanh(u) + ξ̄1 sech²(u) (ξ̄1 + e1 ξ̄1')/l1]`` with
    ``u = e1 ξ̄1/l1``; ``ξ̄1' tanh(u)`` is evaluated as ``(e1 ξ̄1')·tanh(u)/e1``
    (``→ 0`` as ``e1 → 0``). Needed for ``F(Z) = f − ÿ_d − ξ̇1 + e1`` (29).

    Parameters
    ----------
    e1, de1 : numpy.ndarray
        ``(B, n)`` error and its derivative ``ė1 = x2 − ẏ_d``.
    s : float
    k1, c1 : numpy.ndarray
        ``(n,)``.
    l1 : float

    Returns
    -------
    numpy.ndarray
    """
    bar = xi1_bar(e1, s, k1, c1)
    e1_dbar = s * (0.5 * k1 * sig(e1, 0.5) + 1.5 * c1 * e1 ** 3)  # e1 · dξ̄1/de1 of (27)
    u = e1 * bar / l1
    nonzero = e1 != 0
    ratio = np.where(nonzero, np.tanh(u) / np.where(nonzero, e1, 1.0), bar / l1)
    decay = np.exp(-2 * np.abs(u))
    sech2 = 4 * decay / (1 + decay) ** 2  # sech²(u) without overflow
    slope = -(e1_dbar * ratio + bar * (bar + e1_dbar) * sech2 / l1)  # d(26)/de1
    return slope * de1


def s2_error(dq, dq_d, xi1_value, eta):
    """``s2 = x2 − ẏ_d − ξ1 − η`` (Sai, Xu & Zhang 2023, eq. (35) [recon]).

    Parameters
    ----------
    dq, dq_d, xi1_value, eta : numpy.ndarray
        ``(B, n)`` (``dq_d`` may be ``(n,)``).

    Returns
    -------
    numpy.ndarray
    """
    return dq - dq_d - xi1_value - eta  # (35)


def sigma_hat_dot(sigma_hat, s2, psi_norm2, s, a, lam, r1, r2):
    """Adaptive law ``σ̂̇ = λ/(2a²) s2² ‖Ψ‖² − s (r1 σ̂ + (r2/λ) σ̂³)`` (Sai, Xu & Zhang 2023, eq. (30) [recon]).

    Parameters
    ----------
    sigma_hat, s2 : numpy.ndarray
        ``(B, n)``.
    psi_norm2 : numpy.ndarray
        ``(B, 1)`` ``‖Ψ(Z)‖²``.
    s, a, lam, r1, r2 : float

    Returns
    -------
    numpy.ndarray
    """
    return lam / (2 * a * a) * s2 * s2 * psi_norm2 - s * (r1 * sigma_hat + r2 / lam * sigma_hat ** 3)  # (30)


def g_smooth(tau, tau_max):
    """Smooth saturation model ``g(τ) = τ_max tanh(τ/τ_max)`` (Sai, Xu & Zhang 2023, eq. (32) [recon]).

    Parameters
    ----------
    tau : numpy.ndarray
        ``(B, n)``.
    tau_max : numpy.ndarray
        ``(n,)``.

    Returns
    -------
    numpy.ndarray
    """
    return tau_max * np.tanh(tau / tau_max)  # (32)


def saturate(tau, tau_max):
    """Actuator saturation ``sat(τ_i) = clip(τ_i, −τ_max,i, τ_max,i)`` (Sai, Xu & Zhang 2023, eq. (20) [text]).

    Parameters
    ----------
    tau : numpy.ndarray
        ``(B, n)``.
    tau_max : numpy.ndarray
        ``(n,)``.

    Returns
    -------
    numpy.ndarray
    """
    return np.clip(tau, -tau_max, tau_max)  # (20)


def kappa_eta(eta, s, k2, c2):
    """``κ_η = s (k2 sig^{1/2}(η) + (c2/2) η³)``, the decay of η in (34) (Sai, Xu & Zhang 2023 [recon]).

    Parameters
    ----------
    eta : numpy.ndarray
        ``(B, n)``.
    s : float
    k2, c2 : numpy.ndarray
        ``(n,)``.

    Returns
    -------
    numpy.ndarray
    """
    return s * (k2 * sig(eta, 0.5) + 0.5 * c2 * eta ** 3)  # (34)


def eta_dot(kappa, tau, drive):
    """``η̇ = −κ_η + drive(τ)`` with ``drive = g(τ) − τ`` or ``sat(τ) − τ`` (Sai, Xu & Zhang 2023, eq. (34) [recon]).

    Parameters
    ----------
    kappa : numpy.ndarray
        ``(B, n)`` :func:`kappa_eta`.
    tau : numpy.ndarray
        ``(B, n)`` commanded torque.
    drive : numpy.ndarray
        ``(B, n)`` ``g(τ)`` (the paper's form) or ``sat(τ)`` (the spec's variant).

    Returns
    -------
    numpy.ndarray
    """
    return -kappa + (drive - tau)  # (34)


def xi2_bar(s2, sigma_hat, psi_norm2, kappa, s, k2, c2, a, s0=0.0):
    """``ξ̄2`` of (37), or of the non-singular variant (64) when ``s0 > 0`` (Sai, Xu & Zhang 2023 [recon]).

    ``ξ̄2 = s (k2 sig^{1/2}(s2) + (c2/2) s2³) + σ̂ s2 ‖Ψ‖²/(2a²) + (3/2) s2 + κ_η``;
    with ``s0 > 0``, ``sig^{1/2}(s2) → s2 (s2² + s0²)^{−1/4}``.

    Parameters
    ----------
    s2, sigma_hat, kappa : numpy.ndarray
        ``(B, n)``.
    psi_norm2 : numpy.ndarray
        ``(B, 1)``.
    s : float
    k2, c2 : numpy.ndarray
        ``(n,)``.
    a, s0 : float

    Returns
    -------
    numpy.ndarray
    """
    root = sig(s2, 0.5) if s0 == 0 else s2 * (s2 * s2 + s0 * s0) ** -0.25  # (37) / (64)
    return (s * (k2 * root + 0.5 * c2 * s2 ** 3) + sigma_hat * s2 * psi_norm2 / (2 * a * a)
            + 1.5 * s2 + kappa)  # (37)


def tau_law(s2, xi2_bar_value, l2):
    """Control torque ``τ = −ξ̄2 tanh(s2 ξ̄2 / l2)`` (Sai, Xu & Zhang 2023, eq. (36) [recon]).

    Parameters
    ----------
    s2, xi2_bar_value : numpy.ndarray
        ``(B, n)``.
    l2 : float

    Returns
    -------
    numpy.ndarray
    """
    return -xi2_bar_value * np.tanh(s2 * xi2_bar_value / l2)  # (36)


# ---------------------------------------------------------------- backward Euler


def _monotone_newton(phi, dphi, start):
    """Newton iterations from an upper bound of the root of a convex increasing function.

    From ``start ≥ root`` Newton's iterates decrease monotonically to the root
    (convexity), so no step overshoots. An entry stops (is frozen) once its
    step is below 4 ulp, so each entry's result does not depend on the other
    entries of the batch; at most 100 iterations. The fallback of the fast
    solves below for the rare entries they do not certify.
    """
    x = start
    tol = 4 * np.finfo(float).eps
    active = np.ones(np.shape(x), dtype=bool)
    for _ in range(_NEWTON_ITERATIONS):
        step = phi(x) / dphi(x)
        step = np.where(np.isfinite(step) & active, step, 0.0)
        new = np.maximum(x - step, 0.0)
        active &= np.abs(new - x) > tol * np.abs(x)
        x = new
        if not active.any():
            break
    return x


def solve_sigma_hat_backward_euler(sigma_hat, drive, h, s, r1, r2, lam):
    """Backward-Euler update of the adaptive law (30) [recon], solved exactly.

    Solves ``x = σ̂_k + h (drive − s (r1 x + (r2/λ) x³))`` with
    ``drive = λ/(2a²) s2² ‖Ψ‖²``, i.e. the monotone cubic
    ``A x³ + B x = C`` with ``A = h s r2/λ ≥ 0``, ``B = 1 + h s r1 > 0``,
    ``C = σ̂_k + h·drive``. Its one real root in closed form (hyperbolic form
    of Cardano's formula for a depressed cubic with positive linear
    coefficient)::

        x = 2 √(B/(3A)) · sinh( asinh( (3C/(2B)) √(3A/B) ) / 3 )

    followed by one Newton polish; the result is certified by its Newton
    step (``|Δ| ≤ 1e-8 |x|`` ⇒ relative error ``≲ 1e-16`` after the polish,
    quadratic convergence) and any entry that fails (or is not finite) is
    re-solved by monotone Newton from the upper bound
    ``min(|C|/B, (|C|/A)^{1/3})``. Vectorised, no Python loop per joint
    (Sai, Xu & Zhang 2023, eq. (30) [recon], digital form of the spec).

    Parameters
    ----------
    sigma_hat, drive : numpy.ndarray
        ``(B, n)`` ``σ̂_k`` and ``λ/(2a²) s2² ‖Ψ‖²`` at the period start.
    h : float
        Control period.
    s, r1, r2, lam : float

    Returns
    -------
    numpy.ndarray
        ``(B, n)`` ``σ̂_{k+1}``.
    """
    C = sigma_hat + h * drive  # (30), backward Euler
    return _solve_sigma_hat(C, *_sigma_hat_constants(h, s, r1, r2, lam))


def _sigma_hat_constants(h, s, r1, r2, lam):
    """``(A, B, 2√(B/(3A)), (3/(2B))√(3A/B))`` of :func:`solve_sigma_hat_backward_euler` (0 factors when A ≤ 0)."""
    A = h * s * r2 / lam
    B = 1.0 + h * s * r1
    if A > 0 and B > 0:
        return A, B, 2.0 * math.sqrt(B / (3.0 * A)), 1.5 / B * math.sqrt(3.0 * A / B)
    return A, B, 0.0, 0.0


def _solve_sigma_hat(C, A, B, scale, inner):
    """The real root of ``A x³ + B x = C`` (see :func:`solve_sigma_hat_backward_euler`; eq. (30) [recon])."""
    if not (A >= 0 and B > 0):  # gains outside the theorem: the cubic may not be monotone
        return _sigma_hat_monotone(C, A, B)
    if A == 0:
        return C / B
    x = scale * np.sinh(np.arcsinh(C * inner) / 3.0)  # Cardano, hyperbolic form
    x2 = x * x
    step = ((A * x2 + B) * x - C) / (3.0 * A * x2 + B)  # Newton polish of A x³ + B x − C
    x = x - step
    certified = np.abs(step) <= 1e-8 * np.abs(x)  # relative error after the polish ≲ 1e-16
    if certified.all():
        return x
    return np.where(certified, x, _sigma_hat_monotone(C, A, B))


def _sigma_hat_monotone(C, A, B):
    """``A x³ + B x = C`` by monotone Newton on ``|x|`` from ``min(|C|/B, (|C|/A)^{1/3})`` (eq. (30) [recon])."""
    size = np.abs(C)
    start = size / B
    if A > 0:
        start = np.minimum(start, np.cbrt(size / A))
    root = _monotone_newton(lambda x: A * x ** 3 + B * x - size, lambda x: 3 * A * x * x + B, start)
    return np.sign(C) * root


def _eta_upper_bound(size, lin, six, lin2):
    """``u_q = 2|R|/(lin + √(lin² + 4|R|))`` (root of the quadratic part), capped by ``(|R|/six)^{1/6}``.

    ``u² + lin u + six u⁶ = |R|``: dropping ``six u⁶ ≥ 0`` (or the other terms)
    can only raise the root, so both are upper bounds.
    """
    bound = 2.0 * size / (lin + np.sqrt(lin2 + 4.0 * size))
    if (six > 0).all():
        return np.minimum(bound, (size / six) ** (1 / 6))
    positive = six > 0
    return np.where(positive, np.minimum(bound, (size / np.where(positive, six, 1.0)) ** (1 / 6)), bound)


def solve_eta_backward_euler(eta, forcing, h, s, k2, c2, iterations=2):
    """Backward-Euler update of the auxiliary system (34) [recon], solved exactly.

    Solves ``x + h s (k2 sig^{1/2}(x) + (c2/2) x³) = R`` with
    ``R = η_k + h·forcing`` (``forcing = g(τ) − τ`` or ``sat(τ) − τ``, τ held
    over the period). With ``x = sign(R) u²``, ``u ≥ 0`` solves
    ``φ(u) = u² + lin u + six u⁶ − |R| = 0`` (``lin = h s k2``,
    ``six = h s c2/2``) — convex and increasing in u, so Newton from an upper
    bound converges monotonically. The start is the root of the quadratic
    part, ``2|R|/(lin + √(lin² + 4|R|))``, capped by ``(|R|/six)^{1/6}`` —
    exact when the sextic term is negligible (|η| small, the usual case).
    Every entry gets ``iterations`` (default 2) Newton steps, then up to 6
    more until its last step is below ``1e-8 u`` (relative error then
    ``≲ 2.5e-16``, quadratic convergence with ``φ'' u/φ' ≤ 5``); certified
    entries are frozen, so each entry's result depends on that entry only
    (batch independence). On the bundled scenarios no entry needed more
    than 5 steps; one that is not certified after 8 is re-solved by monotone
    Newton to 4 ulp. Vectorised over batch and
    joints (Sai, Xu & Zhang 2023, eq. (34) [recon], digital form of the spec).

    Parameters
    ----------
    eta, forcing : numpy.ndarray
        ``(B, n)``.
    h, s : float
    k2, c2 : numpy.ndarray
        ``(n,)``.
    iterations : int, optional
        Fixed Newton steps before the certificate.

    Returns
    -------
    numpy.ndarray
        ``(B, n)`` ``η_{k+1}``.
    """
    R = eta + h * forcing  # (34), backward Euler
    return _solve_eta(R, *_eta_constants(h, s, k2, c2), iterations=iterations)


def _eta_constants(h, s, k2, c2):
    """``(lin, six, lin², monotone)`` of :func:`solve_eta_backward_euler` for one period and gains."""
    lin = h * s * np.asarray(k2, dtype=float)
    six = h * s * 0.5 * np.asarray(c2, dtype=float)
    return lin, six, lin * lin, bool((lin > 0).all() and (six >= 0).all())


def _solve_eta(R, lin, six, lin2, monotone, iterations=2):
    """``x + h s (k2 sig^{1/2}(x) + (c2/2) x³) = R`` (see :func:`solve_eta_backward_euler`; eq. (34) [recon])."""
    size = np.abs(R)
    if not monotone:  # gains outside the theorem
        return _eta_monotone(R, size, lin, six)
    start = _eta_upper_bound(size, lin, six, lin2)
    u, step = start, None
    for _ in range(iterations):
        step = _eta_newton_step(u, size, lin, six)
        u = u - step
    done = np.abs(step) <= 1e-8 * u if step is not None else size == 0
    for _ in range(_ETA_EXTRA_ITERATIONS):
        if done.all():
            break
        step = _eta_newton_step(u, size, lin, six)
        np.subtract(u, step, out=u, where=~done)  # certified entries are left alone (batch independence)
        done |= np.abs(step) <= 1e-8 * u
    x = np.sign(R) * u * u
    if not done.all():
        x = np.where(done, x, _eta_monotone(R, size, lin, six))
    return x


def _eta_newton_step(u, size, lin, six):
    """Newton step ``φ(u)/φ'(u)`` for ``φ(u) = u² + lin u + six u⁶ − |R|`` (eq. (34) [recon], backward Euler).

    With ``t = six u⁵`` and ``w = u + lin + t``: ``φ = u w − |R|``, ``φ' = w + u + 5t``.
    """
    u2 = u * u
    t = six * (u2 * u2 * u)
    w = u + lin + t
    return (u * w - size) / (w + u + 5.0 * t)


def _eta_monotone(R, size, lin, six):
    """``u² + lin u + six u⁶ = |R|`` by monotone Newton from ``min(√|R|, |R|/lin, (|R|/six)^{1/6})`` (eq. (34) [recon])."""
    lin = np.broadcast_to(lin, size.shape)
    six = np.broadcast_to(six, size.shape)
    start = np.sqrt(size)
    start = np.where(lin > 0, np.minimum(start, size / np.where(lin > 0, lin, 1.0)), start)
    start = np.where(six > 0, np.minimum(start, (size / np.where(six > 0, six, 1.0)) ** (1 / 6)), start)
    u = _monotone_newton(lambda u: u * u + lin * u + six * u ** 6 - size,
                         lambda u: 2 * u + lin + 6 * six * u ** 5, start)
    return np.sign(R) * u * u


# ---------------------------------------------------------------- controller


@dataclass(frozen=True)
class _LawCoefficients:
    """Constant factors of (26)–(37) folded once per controller (``s k1``, ``s c1/2``, ``1/l1``, …)."""

    s: float
    s_k1: np.ndarray
    s_c1_half: np.ndarray
    s_k1_half: np.ndarray
    s_c1_3half: np.ndarray
    s_k2: np.ndarray
    s_c2_half: np.ndarray
    inv_l1: float
    inv_l2: float
    inv_2a2: float
    sigma_gain: float
    r1: float
    r2_lam: float
    s0: float
    tau_max: np.ndarray
    inv_tau_max: np.ndarray
    drive_g: bool
    ones: np.ndarray

    @classmethod
    def build(cls, p, s, k1, k2, c1, c2, tau_max, n):
        """The coefficients of controller parameters ``p`` with loop gain ``s`` and per-joint gains.

        Parameters
        ----------
        p : pptnc_proof.input.params.ControllerParams
        s : float
        k1, k2, c1, c2, tau_max : numpy.ndarray
            ``(n,)``.
        n : int

        Returns
        -------
        _LawCoefficients
        """
        return cls(s=s, s_k1=s * k1, s_c1_half=s * 0.5 * c1, s_k1_half=s * 0.5 * k1, s_c1_3half=s * 1.5 * c1,
                   s_k2=s * k2, s_c2_half=s * 0.5 * c2, inv_l1=1.0 / p.l1, inv_l2=1.0 / p.l2,
                   inv_2a2=1.0 / (2 * p.a * p.a), sigma_gain=p.lam / (2 * p.a * p.a), r1=p.r1,
                   r2_lam=p.r2 / p.lam, s0=float(p.s0), tau_max=np.asarray(tau_max, dtype=float),
                   inv_tau_max=1.0 / np.asarray(tau_max, dtype=float), drive_g=p.eta_drive == "g",
                   ones=np.ones(n))


class _Core(NamedTuple):
    """The intermediate signals of one evaluation of (25)–(37) (``psi2`` is ``(B, 1)``); immutable."""

    e1: np.ndarray
    root1: np.ndarray
    cube1: np.ndarray
    bar1: np.ndarray
    u1: np.ndarray
    tanh1: np.ndarray
    virtual: np.ndarray
    s2: np.ndarray
    psi2: np.ndarray
    kappa: np.ndarray
    network_term: np.ndarray
    bar2: np.ndarray
    tau: np.ndarray
    drive: np.ndarray
    g_tau: np.ndarray


class PPTNCController:
    """The reconstructed PPTNC law of Sai, Xu & Zhang 2023, eqs. (25)–(37) [recon], (64) when ``s0 > 0``.

    Parameters
    ----------
    controller_params : pptnc_proof.input.params.ControllerParams
        Gains (k1, k2, c1, c2 may be per joint).
    network_params : pptnc_proof.input.params.NetworkParams
        The RBF network.
    tau_max : array_like
        ``(n,)`` torque limits (used only by g (32) and sat (20)).
    n : int
        Number of joints.
    s : float, optional
        The loop-gain factor ``γ/T_c``; default from
        :func:`pptnc_proof.theory.theorem.theorem_constants` (γ of (28)).
    """

    name = "pptnc"

    def __init__(self, controller_params, network_params, tau_max, n, s=None):
        self.params = controller_params
        self.n = int(n)
        self.n_states = 2 * self.n
        self.network = RBFNetwork.from_params(network_params)
        self.tau_max = np.asarray(per_joint(tuple(np.atleast_1d(tau_max)), self.n))
        self.k1, self.k2, self.c1, self.c2 = (np.asarray(per_joint(getattr(controller_params, key), self.n))
                                              for key in ("k1", "k2", "c1", "c2"))
        if s is None:
            from pptnc_proof.theory.theorem import theorem_constants

            s = theorem_constants(controller_params).s
        self.s = float(s)
        self._rbf = diagonal_coefficients(5 * self.n, self.network.centers, self.network.width)
        self._tau_min = -self.tau_max
        self._eta_constants = self._sigma_constants = None  # per control period h, see digital_step
        self._coefficients = _LawCoefficients.build(controller_params, self.s, self.k1, self.k2, self.c1,
                                                    self.c2, self.tau_max, self.n)

    def initial_state(self, batch):
        """``[σ̂(0), η(0)]`` for every joint and trajectory.

        Parameters
        ----------
        batch : int

        Returns
        -------
        numpy.ndarray
            ``(batch, 2n)``.
        """
        state = np.empty((int(batch), self.n_states))
        state[:, :self.n] = self.params.sigma_hat0
        state[:, self.n:] = self.params.eta0
        return state

    def _core(self, q, dq, ref, state):
        """(25)–(37) at one state, the quantities every caller needs (Sai, Xu & Zhang 2023 [recon]).

        The formulas of :func:`xi1_bar`, :func:`xi1`, :func:`s2_error`,
        :func:`kappa_eta`, :func:`xi2_bar`, :func:`tau_law`, :func:`g_smooth`
        with their constant factors folded (:class:`_LawCoefficients`) — equal
        to those functions up to rounding. Returns a :class:`_Core`. The same
        arithmetic serves :meth:`derivative`, :meth:`stage_derivative` and
        :meth:`digital_step`, so all three agree bitwise.
        """
        k, n = self._coefficients, self.n
        sigma_hat, eta = state[:, :n], state[:, n:]
        e1 = q - ref.q_d  # (25)
        root1 = np.copysign(np.sqrt(np.abs(e1)), e1)  # sig^{1/2}(e1)
        cube1 = e1 * e1 * e1
        bar1 = k.s_k1 * root1 + k.s_c1_half * cube1  # (27)
        u1 = e1 * bar1 * k.inv_l1
        tanh1 = np.tanh(u1)
        virtual = -bar1 * tanh1  # (26)
        s2 = dq - ref.dq_d - virtual - eta  # (35)
        psi2 = self._psi_norm2(q, dq, ref)
        kappa = k.s_k2 * np.copysign(np.sqrt(np.abs(eta)), eta) + k.s_c2_half * (eta * eta * eta)  # (34)
        if k.s0 == 0:
            root2 = np.copysign(np.sqrt(np.abs(s2)), s2)  # (37)
        else:
            root2 = s2 * (s2 * s2 + k.s0 * k.s0) ** -0.25  # (64)
        network_term = sigma_hat * s2 * psi2 * k.inv_2a2
        bar2 = k.s_k2 * root2 + k.s_c2_half * (s2 * s2 * s2) + network_term + 1.5 * s2 + kappa  # (37)
        tau = -bar2 * np.tanh(s2 * bar2 * k.inv_l2)  # (36)
        g_tau = k.tau_max * np.tanh(tau * k.inv_tau_max)  # (32)
        drive = g_tau if k.drive_g else np.minimum(np.maximum(tau, self._tau_min), k.tau_max)  # (34): g or sat (20)
        return _Core(e1, root1, cube1, bar1, u1, tanh1, virtual, s2, psi2, kappa, network_term, bar2, tau,
                     drive, g_tau)

    def _psi_norm2(self, q, dq, ref):
        """``‖Ψ(Z)‖²`` ``(B, 1)`` of ``Z = [q, q̇, y_d, ẏ_d, ÿ_d]`` from ``ΣZ_k`` and ``‖Z‖²`` (Sect. 2.3 [text]).

        Exact algebra for centres on the diagonal (:func:`pptnc_proof.dynamics.network.diagonal_norm2_from`).
        """
        state = np.concatenate((q, dq), axis=-1)
        desired = np.concatenate((ref.q_d, ref.dq_d, ref.ddq_d), axis=-1)
        z_sum = state.sum(axis=-1) + desired.sum(axis=-1)
        z_norm2 = (state * state).sum(axis=-1) + (desired * desired).sum(axis=-1)
        return diagonal_norm2_from(z_sum, z_norm2, self._rbf)[:, None]

    def _diagnostics(self, q, dq, ref, state, core):
        """The :data:`DIAGNOSTICS` dict of one :meth:`_core` evaluation.

        ``xi1_dot`` is :func:`xi1_derivative` reusing the core's ``sig^{1/2}(e1)``,
        ``e1³`` and ``tanh(e1 ξ̄1/l1)``.
        """
        k, n = self._coefficients, self.n
        e1, bar1, tanh1 = core.e1, core.bar1, core.tanh1
        e1_dbar = k.s_k1_half * core.root1 + k.s_c1_3half * core.cube1  # e1 · dξ̄1/de1 of (27)
        if (e1 != 0).all():
            ratio = tanh1 / e1
        else:
            nonzero = e1 != 0
            ratio = np.where(nonzero, tanh1 / np.where(nonzero, e1, 1.0), bar1 * k.inv_l1)
        decay = np.exp(-2 * np.abs(core.u1))
        sech2 = 4 * decay / ((1 + decay) * (1 + decay))  # sech²(u) without overflow
        slope = -(e1_dbar * ratio + bar1 * (bar1 + e1_dbar) * sech2 * k.inv_l1)  # d(26)/de1
        return {
            "e1": e1, "xi1_bar": bar1, "xi1": core.virtual, "xi1_dot": slope * (dq - ref.dq_d),
            "s2": core.s2, "xi2_bar": core.bar2, "psi_norm2": core.psi2 * k.ones,
            "g_tau": core.g_tau, "kappa_eta": core.kappa, "eta": state[:, n:], "sigma_hat": state[:, :n],
            "network_term": core.network_term,
        }

    def _state_dot(self, state, core, sigma_drive=None, forcing=None):
        """``[σ̂̇, η̇]`` of (30), (34) at one :meth:`_core` evaluation.

        ``sigma_drive = λ/(2a²) s2² ‖Ψ‖²`` and ``forcing = drive − τ`` are
        reused when the caller has them (the same expressions).
        """
        k, n = self._coefficients, self.n
        sigma_hat = state[:, :n]
        if sigma_drive is None:
            sigma_drive = k.sigma_gain * (core.s2 * core.s2 * core.psi2)
        if forcing is None:
            forcing = core.drive - core.tau
        out = np.empty((sigma_hat.shape[0], self.n_states))
        out[:, :n] = sigma_drive - k.s * (k.r1 * sigma_hat + k.r2_lam * (sigma_hat * sigma_hat * sigma_hat))  # (30)
        out[:, n:] = -core.kappa + forcing  # (34)
        return out

    def stage_derivative(self, t, q, dq, ref, state):
        """``(τ, [σ̂̇, η̇])`` without diagnostics: the inner RK4 stages of the continuous form.

        Bitwise the ``tau`` and ``state_dot`` of :meth:`derivative`.

        Parameters
        ----------
        t : float
            Time (unused).
        q, dq : numpy.ndarray
            ``(B, n)`` float arrays (not checked).
        ref : pptnc_proof.input.reference.ReferenceSample
        state : numpy.ndarray
            ``(B, 2n)``.

        Returns
        -------
        tau, state_dot : numpy.ndarray
        """
        core = self._core(q, dq, ref, state)
        return core.tau, self._state_dot(state, core)

    def derivative(self, t, q, dq, ref, state):
        """Torque and controller-state derivative for the continuous form.

        η̇ (34) uses the τ of the same state (no algebraic loop).

        Parameters
        ----------
        t : float
            Time (unused: the law is time-invariant given the reference).
        q, dq : numpy.ndarray
            ``(B, n)``.
        ref : pptnc_proof.input.reference.ReferenceSample
            ``(n,)`` or ``(B, n)`` arrays.
        state : numpy.ndarray
            ``(B, 2n)`` ``[σ̂, η]``.

        Returns
        -------
        ControlOutput
        """
        q, dq = np.atleast_2d(q), np.atleast_2d(dq)
        core = self._core(q, dq, ref, state)
        return ControlOutput(tau=core.tau, state_dot=self._state_dot(state, core),
                             diagnostics=self._diagnostics(q, dq, ref, state, core))

    def digital_step(self, t, q, dq, ref, state, h):
        """One control period: τ from the current state (held, ZOH), then σ̂, η by backward Euler.

        Parameters
        ----------
        t : float
            Period start.
        q, dq : numpy.ndarray
            ``(B, n)`` sampled state.
        ref : pptnc_proof.input.reference.ReferenceSample
        state : numpy.ndarray
            ``(B, 2n)`` ``[σ̂_k, η_k]``.
        h : float
            Control period ``T_s``.

        Returns
        -------
        output : ControlOutput
            ``tau`` is held over the period; ``state_dot`` is the explicit
            derivative at the period start (for diagnostics).
        new_state : numpy.ndarray
            ``(B, 2n)`` ``[σ̂_{k+1}, η_{k+1}]``.
        """
        if np.ndim(q) != 2 or np.ndim(dq) != 2:
            q, dq = np.atleast_2d(q), np.atleast_2d(dq)
        core, sigma_drive, forcing, new_state = self._period(q, dq, ref, state, h)
        return (ControlOutput(tau=core.tau, state_dot=self._state_dot(state, core, sigma_drive, forcing),
                              diagnostics=self._diagnostics(q, dq, ref, state, core)),
                new_state)

    def digital_update(self, t, q, dq, ref, state, h):
        """:meth:`digital_step` without diagnostics: ``(τ held, [σ̂_{k+1}, η_{k+1}])``, bitwise the same.

        The simulator's hot path; it rebuilds the diagnostics of the whole
        record afterwards with :meth:`diagnostics` (the law is a pure function
        of ``(q, q̇, reference, state)``).

        Parameters
        ----------
        t : float
            Period start (unused).
        q, dq : numpy.ndarray
            ``(B, n)`` float arrays (not checked).
        ref : pptnc_proof.input.reference.ReferenceSample
        state : numpy.ndarray
            ``(B, 2n)``.
        h : float
            Control period.

        Returns
        -------
        tau, new_state : numpy.ndarray
        """
        core, _, _, new_state = self._period(q, dq, ref, state, h)
        return core.tau, new_state

    def diagnostics(self, q, dq, ref, state, keys=None):
        """The :data:`DIAGNOSTICS` of (25)–(37) at any number of states, as :meth:`derivative` reports them.

        Parameters
        ----------
        q, dq : numpy.ndarray
            ``(M, n)`` (e.g. every step of a record, flattened over time and batch).
        ref : pptnc_proof.input.reference.ReferenceSample
            ``(M, n)`` or ``(n,)`` arrays.
        state : numpy.ndarray
            ``(M, 2n)`` ``[σ̂, η]``.
        keys : iterable of str, optional
            The diagnostics wanted; when they are only ``e1``, ``sigma_hat``,
            ``eta`` the law itself is not evaluated (they are ``q − y_d`` (25)
            and the state).

        Returns
        -------
        dict of str to numpy.ndarray
            ``(M, n)`` arrays (at least ``keys``).
        """
        if keys is not None and set(keys) <= {"e1", "sigma_hat", "eta"}:
            return {"e1": q - ref.q_d, "sigma_hat": state[:, :self.n], "eta": state[:, self.n:]}  # (25)
        return self._diagnostics(q, dq, ref, state, self._core(q, dq, ref, state))

    def _period(self, q, dq, ref, state, h):
        """One control period: the law at the sample, then σ̂, η by exact backward Euler (30), (34)."""
        p, n = self.params, self.n
        core = self._core(q, dq, ref, state)
        s2 = core.s2
        sigma_drive = self._coefficients.sigma_gain * (s2 * s2 * core.psi2)  # (30), first term
        forcing = core.drive - core.tau  # (34), held over the period
        new_state = np.empty_like(state)
        if self._eta_constants is None or self._eta_constants[0] != h:
            self._eta_constants = (h,) + _eta_constants(h, self.s, self.k2, self.c2)
            self._sigma_constants = _sigma_hat_constants(h, self.s, p.r1, p.r2, p.lam)
        new_state[:, :n] = _solve_sigma_hat(state[:, :n] + h * sigma_drive, *self._sigma_constants)  # (30)
        new_state[:, n:] = _solve_eta(state[:, n:] + h * forcing, *self._eta_constants[1:])  # (34)
        return core, sigma_drive, forcing, new_state
