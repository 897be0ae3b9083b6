"""DAFC: direct adaptive fuzzy control with one adaptive parameter per joint.

Source: B. Chen, X. Liu, K. Liu, C. Lin, "Direct adaptive fuzzy control of
nonlinear strict-feedback systems", Automatica 45(6) (2009) 1530–1535 (the
paper's ref. [50]). Its idea: backstepping in which a fuzzy logic system
stands for the *ideal* control, and only the norm ``θ = ‖W‖²/b_m`` of its
weight vector is estimated — one adaptive parameter ``θ̂`` — with the terms
``z θ̂ SᵀS / (2a²)`` and the law ``θ̂̇ = r z² SᵀS/(2a²) − γ θ̂`` (the same
structure as the PPTNC's σ̂, which descends from it).

**What is reconstructed.** We could not retrieve the paper's text. Each
joint is treated as the second-order strict-feedback subsystem
``ẋ1 = x2, ẋ2 = f + b τ`` of the paper's eq. (24) (``b = M_ii⁻¹``). Step 1 has
no unknown function (``ẋ1 = x2`` exactly), so we keep it linear. With
``e = q − q_d`` and the fuzzy basis ``S(Z_i)`` of
:mod:`~pptnc_proof.dynamics.comparators.basis` (25 rules over ``(q_i, q̇_i)`` — our rule
base)::

    z1 = e,   z2 = ė + k1 z1                                               [recon]
    τ  = −(k2 + ½) z2 − z2 θ̂ ‖S‖² / (2a²)                                   [recon, after ref. [50]]
    θ̂̇ = r z2² ‖S‖² / (2a²) − γ θ̂,   θ̂(0) = 0                              [recon, after ref. [50]]

Gains (our choice, to give a closed-loop time constant comparable with the
PPTNC's design on the two-joint arm, M_ii ≈ 6–9 kg·m²): ``k1 = 5 s⁻¹``,
``k2 = 40 N·m·s``, ``a = 0.5``, ``r = 20000``, ``γ = 0.01`` (with r = 200,
γ = 0.1 the steady error under gravity stayed ≈ 0.05 rad). States: ``θ̂`` per joint.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pptnc_proof.dynamics.comparators.base import Comparator, broadcast_reference, build_model_free
from pptnc_proof.dynamics.comparators.basis import DEFAULT_GRID, fuzzy_basis

__all__ = ["DAFCGains", "DAFCController", "dafc_torque", "dafc_theta_dot", "make_dafc"]


@dataclass(frozen=True)
class DAFCGains:
    """Gains of the DAFC law (module docstring).

    Attributes
    ----------
    k1 : float
        Virtual-control gain, 1/s.
    k2 : float
        Feedback gain on ``z2``, N·m·s/rad.
    a : float
        Design constant of the fuzzy term.
    r : float
        Adaptation gain.
    gamma : float
        Leakage of ``θ̂``.
    """

    k1: float = 5.0
    k2: float = 40.0
    a: float = 0.5
    r: float = 20000.0
    gamma: float = 0.01


def dafc_torque(z2, theta_hat, s_norm2, gains):
    """``τ = −(k2 + ½) z2 − z2 θ̂ ‖S‖²/(2a²)`` (after Chen et al. 2009, ref. [50] [recon]).

    Parameters
    ----------
    z2 : numpy.ndarray
        Second backstepping error ``ė + k1 e``.
    theta_hat : numpy.ndarray
        Estimate ``θ̂``.
    s_norm2 : numpy.ndarray
        ``‖S(Z)‖²``.
    gains : DAFCGains

    Returns
    -------
    numpy.ndarray
    """
    return -(gains.k2 + 0.5) * z2 - z2 * theta_hat * s_norm2 / (2.0 * gains.a ** 2)


def dafc_theta_dot(z2, theta_hat, s_norm2, gains):
    """``θ̂̇ = r z2² ‖S‖²/(2a²) − γ θ̂`` (after Chen et al. 2009, ref. [50] [recon]).

    Parameters
    ----------
    z2, theta_hat, s_norm2 : numpy.ndarray
        As :func:`dafc_torque`.
    gains : DAFCGains

    Returns
    -------
    numpy.ndarray
    """
    return gains.r * z2 ** 2 * s_norm2 / (2.0 * gains.a ** 2) - gains.gamma * theta_hat


class DAFCController(Comparator):
    """DAFC (model-free; state ``θ̂`` per joint).

    Parameters
    ----------
    n : int
        Joints.
    tau_max : array_like
        ``(n,)`` limits.
    gains : DAFCGains
    grid : GaussianGrid
        Fuzzy rule base.
    """

    def __init__(self, n, tau_max, gains=DAFCGains(), grid=DEFAULT_GRID):
        super().__init__(n, n, "dafc", tau_max)
        self.gains = gains
        self.grid = grid

    def law(self, t, q, dq, ref, state):
        """DAFC torque and ``θ̂̇``.

        Parameters
        ----------
        t : float
        q, dq : numpy.ndarray
        ref : ReferenceSample
        state : numpy.ndarray
            ``(B, n)`` = ``θ̂``.

        Returns
        -------
        tuple
            ``tau``, ``θ̂̇``, diagnostics ``z2``, ``theta_hat``.
        """
        q_d, dq_d, _ = broadcast_reference(ref, q.shape)
        z2 = (dq - dq_d) + self.gains.k1 * (q - q_d)
        s_norm2 = np.sum(fuzzy_basis(q, dq, self.grid) ** 2, axis=-1)
        tau = dafc_torque(z2, state, s_norm2, self.gains)
        return tau, dafc_theta_dot(z2, state, s_norm2, self.gains), {"z2": z2, "theta_hat": state}


def make_dafc(scenario, arm_nominal=None):
    """Build DAFC for a scenario (model-free: ``arm_nominal`` is ignored).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm_nominal : object, optional
        Unused.

    Returns
    -------
    DAFCController
    """
    return build_model_free(DAFCController, scenario)
