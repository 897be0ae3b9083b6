"""SFSMC: singularity-free fixed-time sliding mode control with the nominal model.

Source: L. Zhang, Y. Wang, Y. Hou, H. Li, "Fixed-time sliding mode control
for uncertain robot manipulators", IEEE Access 7 (2019) (the paper's
ref. [51]); fixed-time bounds after Polyakov (IEEE TAC 2012) and Zuo.

**What is reconstructed.** We could not retrieve the paper's text; the law
below is the standard singularity-free fixed-time design that title
describes, and it is marked [recon] wherever a user sees it. Per joint, with
``e = q − q_d`` and ``0 < a < 1 < b``, ``0 < c < 1 < d``::

    φ_a(e) = sig^a(e)                        if |e| ≥ ε_s
           = l1 e + l2 sig²(e)               if |e| < ε_s,
             l1 = (2 − a) ε_s^{a−1}, l2 = (a − 1) ε_s^{a−2}   (C¹ at ε_s: no singular φ_a')
    s  = ė + k1 φ_a(e) + k2 sig^b(e)                                            [recon]
    v  = q̈_d − (k1 φ_a'(e) + k2 b |e|^{b−1}) ė − k3 sig^c(s) − k4 sig^d(s) − K tanh(s/ε)   [recon]
    τ  = M⁰(q) v + C⁰(q, q̇) q̇ + G⁰(q)

Guarantee (ideal ``sign`` law, mismatch ≤ K in acceleration units, no
saturation): ``d|s|/dt ≤ −k3|s|^c − k4|s|^d`` reaches ``s = 0`` before
``T_r = 1/(k3(1−c)) + 1/(k4(d−1))``; on ``s = 0``,
``ė = −k1 sig^a(e) − k2 sig^b(e)`` reaches ``|e| ≤ ε_s`` before
``T_s = 1/(k1(1−a)) + 1/(k2(b−1))`` (Polyakov 2012, Lemma 1), so the settling
bound is ``T_r + T_s`` (:func:`sfsmc_settling_bound`). The supremum of the
settling time of ``ẏ = −α y^p − β y^q`` is exactly
``Γ(m_p)Γ(m_q)/(α(q−p)) (α/β)^{m_p}``, ``m_p = (1−p)/(q−p)``, ``m_q = (q−1)/(q−p)``
(:func:`fixed_time_supremum`, the k = 1 case of the paper's Lemma 1), which
shows how conservative Polyakov's bound is.

Gains (our choice): ``a = c = 0.5``, ``b = d = 1.5``, ``k1 = k2 = 2``
(T_s = 2 s), ``k3 = k4 = 5`` (T_r = 0.8 s): bound 2.8 s, inside the PPTNC's
``T_c = 4 s``; ``K = 2 rad/s²`` (as SOPSMC), ``ε = 0.05``, ``ε_s = 0.01 rad``.
Static law: no internal state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lemmas.lemma1 import gamma_lemma1_unchecked
from pptnc_proof.dynamics.comparators.base import ComputedTorqueComparator
from pptnc_proof.dynamics.protocol import sig

__all__ = [
    "SFSMCGains",
    "SFSMCController",
    "singularity_free_power",
    "singularity_free_power_slope",
    "sfsmc_sliding_variable",
    "sfsmc_acceleration",
    "fixed_time_bound",
    "fixed_time_supremum",
    "sfsmc_settling_bound",
    "make_sfsmc",
]


@dataclass(frozen=True)
class SFSMCGains:
    """Gains of the SFSMC law (see the module docstring for why these values).

    Attributes
    ----------
    k1, k2, a, b : float
        Sliding surface ``s = ė + k1 φ_a(e) + k2 sig^b(e)``.
    k3, k4, c, d : float
        Reaching law ``−k3 sig^c(s) − k4 sig^d(s)``.
    K : float
        Robust gain, rad/s².
    boundary : float
        Boundary layer ``ε`` of ``tanh(s/ε)``.
    eps_s : float
        Radius ``ε_s`` of the singularity-free quadratic patch of ``φ_a``.
    """

    k1: float = 2.0
    k2: float = 2.0
    a: float = 0.5
    b: float = 1.5
    k3: float = 5.0
    k4: float = 5.0
    c: float = 0.5
    d: float = 1.5
    K: float = 2.0
    boundary: float = 0.05
    eps_s: float = 0.01


def _patch_coefficients(a, eps_s):
    """``l1 = (2 − a) ε_s^{a−1}``, ``l2 = (a − 1) ε_s^{a−2}``: φ_a is C¹ at ``ε_s`` (ref. [51] [recon])."""
    return (2.0 - a) * eps_s ** (a - 1.0), (a - 1.0) * eps_s ** (a - 2.0)


def singularity_free_power(e, a, eps_s):
    """``φ_a(e)``: ``sig^a(e)`` outside ``ε_s``, ``l1 e + l2 sig²(e)`` inside (ref. [51] [recon]).

    Parameters
    ----------
    e : numpy.ndarray
        Argument.
    a : float
        Power, ``0 < a < 1``.
    eps_s : float
        Patch radius.

    Returns
    -------
    numpy.ndarray
    """
    l1, l2 = _patch_coefficients(a, eps_s)
    inner = l1 * e + l2 * sig(e, 2.0)
    return np.where(np.abs(e) >= eps_s, sig(e, a), inner)


def singularity_free_power_slope(e, a, eps_s):
    """``φ_a'(e)``: ``a|e|^{a−1}`` outside ``ε_s``, ``l1 + 2 l2 |e|`` inside (ref. [51] [recon]).

    Parameters
    ----------
    e : numpy.ndarray
        Argument.
    a : float
        Power.
    eps_s : float
        Patch radius.

    Returns
    -------
    numpy.ndarray
        Bounded by ``l1 = (2 − a) ε_s^{a−1}``.
    """
    l1, l2 = _patch_coefficients(a, eps_s)
    ae = np.abs(e)
    return np.where(ae >= eps_s, a * np.maximum(ae, eps_s) ** (a - 1.0), l1 + 2.0 * l2 * ae)


def sfsmc_sliding_variable(e, de, gains):
    """``s = ė + k1 φ_a(e) + k2 sig^b(e)`` (ref. [51] [recon]).

    Parameters
    ----------
    e, de : numpy.ndarray
        Tracking error and rate.
    gains : SFSMCGains

    Returns
    -------
    numpy.ndarray
    """
    return de + gains.k1 * singularity_free_power(e, gains.a, gains.eps_s) + gains.k2 * sig(e, gains.b)


def sfsmc_acceleration(e, de, ddq_d, gains):
    """``v = q̈_d − (k1 φ_a' + k2 b|e|^{b−1}) ė − k3 sig^c(s) − k4 sig^d(s) − K tanh(s/ε)`` (ref. [51] [recon]).

    Parameters
    ----------
    e, de : numpy.ndarray
        Tracking error and rate.
    ddq_d : numpy.ndarray
        Reference acceleration.
    gains : SFSMCGains

    Returns
    -------
    tuple of numpy.ndarray
        ``(v, s)``.
    """
    g = gains
    s = sfsmc_sliding_variable(e, de, g)
    slope = g.k1 * singularity_free_power_slope(e, g.a, g.eps_s) + g.k2 * g.b * np.abs(e) ** (g.b - 1.0)
    v = (ddq_d - slope * de - g.k3 * sig(s, g.c) - g.k4 * sig(s, g.d)
         - g.K * np.tanh(s / g.boundary))
    return v, s


def fixed_time_bound(alpha, beta, p, q):
    """Polyakov's bound ``1/(α(1−p)) + 1/(β(q−1))`` for ``ẏ ≤ −α y^p − β y^q`` (IEEE TAC 2012, Lemma 1).

    Parameters
    ----------
    alpha, beta : float
        Positive gains.
    p, q : float
        ``0 < p < 1 < q``.

    Returns
    -------
    float
        Seconds, independent of ``y(0)``.
    """
    return 1.0 / (alpha * (1.0 - p)) + 1.0 / (beta * (q - 1.0))


def fixed_time_supremum(alpha, beta, p, q):
    """Exact ``sup_{y0} T(y0) = ∫_0^∞ dy/(αy^p + βy^q) = Γ(m_p)Γ(m_q)/(α(q−p)) (α/β)^{m_p}``.

    The ``k = 1`` case of Lemma 1 of Sai, Xu & Zhang 2023 (Aldana-López et al. 2019), taken from
    :func:`lemmas.lemma1.gamma_lemma1_unchecked` (not retyped).

    Parameters
    ----------
    alpha, beta : float
        Positive gains.
    p, q : float
        ``0 < p < 1 < q``.

    Returns
    -------
    float
        Seconds.
    """
    return float(gamma_lemma1_unchecked(alpha, beta, p, q, 1.0))  # Lemma 1, k = 1


def sfsmc_settling_bound(gains, exact=False):
    """SFSMC settling bound: reaching ``T_r`` plus sliding ``T_s`` (ref. [51]; module docstring).

    Parameters
    ----------
    gains : SFSMCGains
    exact : bool
        Use the exact suprema (:func:`fixed_time_supremum`) instead of
        Polyakov's bounds (:func:`fixed_time_bound`).

    Returns
    -------
    float
        Seconds (to ``|e| ≤ ε_s``).
    """
    bound = fixed_time_supremum if exact else fixed_time_bound
    g = gains
    return float(bound(g.k3, g.k4, g.c, g.d) + bound(g.k1, g.k2, g.a, g.b))


class SFSMCController(ComputedTorqueComparator):
    """SFSMC with the nominal model (static law, ``n_states = 0``; torque
    :func:`sfsmc_acceleration` through the nominal computed torque, diagnostics ``s``).

    Parameters
    ----------
    nominal : pptnc_proof.dynamics.arms.Arm
        Nominal model.
    tau_max : array_like
        ``(n,)`` torque limits.
    gains : SFSMCGains
    """

    surface = "s"
    acceleration = staticmethod(sfsmc_acceleration)

    def __init__(self, nominal, tau_max, gains=SFSMCGains()):
        super().__init__(nominal, tau_max, gains, "sfsmc")


def make_sfsmc(scenario, arm_nominal=None):
    """Build SFSMC for a scenario (nominal model of :mod:`~pptnc_proof.dynamics.comparators.nominal`).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm_nominal : pptnc_proof.dynamics.arms.Arm, optional
        Override the nominal model.

    Returns
    -------
    SFSMCController
    """
    return SFSMCController.for_scenario(scenario, arm_nominal)
