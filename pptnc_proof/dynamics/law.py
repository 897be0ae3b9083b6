"""The PPTNC law's formulas, vectorised over a batch of trajectories and the joints.

Sai, Xu & Zhang 2023, eqs. (20), (25)–(37) and the non-singular variant (64).
The paper's displayed equations are lost; (26), (27), (30), (32), (34), (35),
(36), (37) and (64) are the project's **reconstructions** [recon]
(``docs/reconstruction.md``), checked by the audit rather than trusted. The
symbolic source of the same formulas is :mod:`pptnc_proof.theory.law`; each
function here is tested against it. With ``s = γ/T_c``::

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

Arrays are ``(B, n)`` (batch, joint); gains are ``(n,)``.
"""

import numpy as np

from pptnc_proof.dynamics.protocol import saturate, sig  # noqa: F401  (used by the formulas)

__all__ = [
    "xi1_bar",
    "xi1",
    "xi1_derivative",
    "s2_error",
    "sigma_hat_dot",
    "g_smooth",
    "kappa_eta",
    "eta_dot",
    "xi2_bar",
    "tau_law",
]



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
        ``(B, n)`` ``g(τ)`` (the paper's form) or ``sat(τ)`` (the project's variant).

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
