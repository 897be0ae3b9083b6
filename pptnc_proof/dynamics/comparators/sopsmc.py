"""SOPSMC: second-order predefined-time sliding mode control with the nominal model.

Source: J. D. Sánchez-Torres, M. Defoort, A. J. Muñoz-Vázquez, "A second
order sliding mode controller with predefined-time convergence", Proc. 15th
CCE, 2018 (the paper's ref. [30]); building block: the predefined-time
stabilising function of Sánchez-Torres, Sánchez & Loukianov (ACC 2015)::

    Φ_p(x; T) = 1/(p T) · exp(|x|^p) · sig^{1−p}(x),   0 < p ≤ 1        (PT)

for which ``ẋ = −Φ_p(x; T)`` reaches 0 from ``x0`` at exactly
``T (1 − exp(−|x0|^p)) < T`` (substitute ``w = |x|^p``: ``ẇ = −e^w / T``).

**What is reconstructed.** We could not retrieve the paper's text, so the
design below is ours, built from that function the way the predefined-time
sliding-mode papers of these authors build it, and marked [recon] wherever a
user sees it. Per joint, with ``e = q − q_d``::

    σ  = ė + Φ_{p1}(e; T1)                                   sliding variable   [recon]
    v  = q̈_d − Φ'_{p1}(e; T1) ė − Φ_{p2}(σ; T2) − k tanh(σ/ε)                  [recon]
    τ  = M⁰(q) v + C⁰(q, q̇) q̇ + G⁰(q)                     nominal model (Sect. 4.1)

Guarantee (for the ideal law with ``sign(σ)`` instead of ``tanh(σ/ε)``, no
saturation, and a matched model/disturbance mismatch bounded by ``k`` in
acceleration units): σ reaches 0 before ``T2``, then e before ``T1`` more;
settling time ≤ ``T1 + T2`` (:func:`sopsmc_settling_bound`). With the
boundary layer ``ε`` and the sampled implementation the result is practical.
``Φ'_{p1}`` is singular at ``e = 0`` for ``p1 < 1``; we evaluate it with
``|e|`` floored at ``e_floor`` (our choice, documented in :class:`SOPSMCGains`).

Gains (our choice; the paper says only "chosen according to the
references"): ``p1 = p2 = 0.5``, ``T1 = 2 s``, ``T2 = 1 s`` (a guaranteed
bound of 3 s, inside the PPTNC's ``T_c = 4 s``, so that guarantees compare
with guarantees), ``k = 2 rad/s²`` (covers the two-joint nominal-model mismatch
of Sect. 4.1 before the load change, ≈0.6 rad/s², but not after it, ≈3 rad/s²),
``ε = 0.05``, ``e_floor = 1e-4 rad``. The law is static: no internal state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pptnc_proof.dynamics.comparators.base import ComputedTorqueComparator
from pptnc_proof.dynamics.protocol import sig

__all__ = [
    "SOPSMCGains",
    "SOPSMCController",
    "predefined_time_function",
    "predefined_time_function_slope",
    "predefined_time_settling",
    "sopsmc_sliding_variable",
    "sopsmc_acceleration",
    "sopsmc_settling_bound",
    "make_sopsmc",
]


@dataclass(frozen=True)
class SOPSMCGains:
    """Gains of the SOPSMC law (see the module docstring for why these values).

    Attributes
    ----------
    p1, T1 : float
        Power and predefined time of the sliding surface.
    p2, T2 : float
        Power and predefined time of the reaching law.
    k : float
        Robust gain, rad/s² (bound on the matched mismatch it can reject).
    boundary : float
        Boundary-layer width ``ε`` of ``tanh(σ/ε)``.
    e_floor : float
        Floor on ``|e|`` inside the singular slope ``Φ'_{p1}``.
    """

    p1: float = 0.5
    T1: float = 2.0
    p2: float = 0.5
    T2: float = 1.0
    k: float = 2.0
    boundary: float = 0.05
    e_floor: float = 1.0e-4


def predefined_time_function(x, p, T):
    """``Φ_p(x; T) = exp(|x|^p) sig^{1−p}(x) / (p T)`` (Sánchez-Torres et al., ACC 2015; ref. [30]).

    Parameters
    ----------
    x : numpy.ndarray
        Argument.
    p : float
        Power, ``0 < p ≤ 1``.
    T : float
        Predefined time in s.

    Returns
    -------
    numpy.ndarray
    """
    return np.exp(np.abs(x) ** p) * sig(x, 1.0 - p) / (p * T)  # (PT)


def predefined_time_function_slope(x, p, T, x_floor):
    """``dΦ_p/dx = exp(|x|^p) (p + (1 − p)|x|^{−p}) / (p T)`` with ``|x| ≥ x_floor``.

    Derivative of :func:`predefined_time_function` (ref. [30] building block);
    the floor is our regularisation of the singularity at 0 [recon].

    Parameters
    ----------
    x : numpy.ndarray
        Argument.
    p, T : float
        As :func:`predefined_time_function`.
    x_floor : float
        Floor on ``|x|``.

    Returns
    -------
    numpy.ndarray
    """
    ax = np.maximum(np.abs(x), x_floor)
    return np.exp(ax ** p) * (p + (1.0 - p) * ax ** (-p)) / (p * T)


def predefined_time_settling(x0, p, T):
    """Exact settling time ``T (1 − exp(−|x0|^p))`` of ``ẋ = −Φ_p(x; T)`` (ref. [30]).

    Parameters
    ----------
    x0 : float or numpy.ndarray
        Initial value.
    p, T : float
        As :func:`predefined_time_function`.

    Returns
    -------
    float or numpy.ndarray
        Always below ``T`` (the predefined time).
    """
    return T * (1.0 - np.exp(-np.abs(x0) ** p))


def sopsmc_sliding_variable(e, de, gains):
    """``σ = ė + Φ_{p1}(e; T1)`` (ref. [30] [recon]).

    Parameters
    ----------
    e, de : numpy.ndarray
        Tracking error ``q − q_d`` and its rate.
    gains : SOPSMCGains

    Returns
    -------
    numpy.ndarray
    """
    return de + predefined_time_function(e, gains.p1, gains.T1)


def sopsmc_acceleration(e, de, ddq_d, gains):
    """``v = q̈_d − Φ'_{p1}(e) ė − Φ_{p2}(σ; T2) − k tanh(σ/ε)`` (ref. [30] [recon]).

    Parameters
    ----------
    e, de : numpy.ndarray
        Tracking error and rate.
    ddq_d : numpy.ndarray
        Reference acceleration.
    gains : SOPSMCGains

    Returns
    -------
    tuple of numpy.ndarray
        ``(v, σ)``: commanded acceleration and the sliding variable.
    """
    sigma = sopsmc_sliding_variable(e, de, gains)
    slope = predefined_time_function_slope(e, gains.p1, gains.T1, gains.e_floor)
    v = (ddq_d - slope * de - predefined_time_function(sigma, gains.p2, gains.T2)
         - gains.k * np.tanh(sigma / gains.boundary))
    return v, sigma


def sopsmc_settling_bound(gains):
    """Guaranteed settling time ``T1 + T2`` of SOPSMC (ref. [30]: reaching ≤ T2, sliding ≤ T1).

    Holds for the ideal discontinuous law when the mismatch is bounded by ``k``
    and the actuator does not saturate.

    Parameters
    ----------
    gains : SOPSMCGains

    Returns
    -------
    float
        Seconds.
    """
    return float(gains.T1 + gains.T2)


class SOPSMCController(ComputedTorqueComparator):
    """SOPSMC with the nominal model (static law, ``n_states = 0``; torque
    :func:`sopsmc_acceleration` through the nominal computed torque, diagnostics ``sigma``).

    Parameters
    ----------
    nominal : pptnc_proof.dynamics.arms.Arm
        Nominal model ``M⁰, C⁰, G⁰``.
    tau_max : array_like
        ``(n,)`` torque limits.
    gains : SOPSMCGains
    """

    surface = "sigma"
    acceleration = staticmethod(sopsmc_acceleration)

    def __init__(self, nominal, tau_max, gains=SOPSMCGains()):
        super().__init__(nominal, tau_max, gains, "sopsmc")


def make_sopsmc(scenario, arm_nominal=None):
    """Build SOPSMC for a scenario (nominal model of :mod:`~pptnc_proof.dynamics.comparators.nominal`).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm_nominal : pptnc_proof.dynamics.arms.Arm, optional
        Override the nominal model.

    Returns
    -------
    SOPSMCController
    """
    return SOPSMCController.for_scenario(scenario, arm_nominal)
