"""AFBTC: adaptive fuzzy backstepping tracking control.

Source: Y. Chang, Y. Li, S. Tong (the paper writes Chang, Li & Tong),
"Adaptive fuzzy backstepping tracking control for flexible robotic
manipulator", IEEE/CAA J. Autom. Sinica 2018 (the paper's ref. [49]): a
backstepping design in which, at the step where the unknown dynamics enter,
a fuzzy logic system ``Ŵᵀ S(Z)`` with a full weight vector compensates them,
adapted by ``Ŵ̇ = Γ (S z − σ Ŵ)`` (σ-modification).

**What is reconstructed.** We could not retrieve the paper's text. The
reference designs for a flexible-joint arm (four steps); the Sai, Xu & Zhang
comparison runs it on the rigid two-joint arm, where backstepping has two
steps per joint. With ``e = q − q_d`` and the fuzzy basis ``S(Z_i)`` of
:mod:`~pptnc_proof.dynamics.comparators.basis` (25 rules over ``(q_i, q̇_i)``, our rule
base)::

    z1 = e,   α1 = −c1 z1 + q̇_d,   z2 = q̇ − α1 = ė + c1 e                [recon]
    τ  = −z1 − c2 z2 − Ŵᵀ S(Z)                                            [recon, after ref. [49]]
    Ŵ̇ = Γ (S(Z) z2 − σ Ŵ),   Ŵ(0) = 0                                      [recon, after ref. [49]]

Gains (our choice, same closed-loop scale as DAFC): ``c1 = 5 s⁻¹``,
``c2 = 40 N·m·s``, ``Γ = 1000``, ``σ = 0.01`` (a leakage rate Γσ = 10 s⁻¹;
with σ = 0.5 the leakage turned the fuzzy term into mere extra damping). States: ``Ŵ`` (25 per joint).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pptnc_proof.dynamics.comparators.base import Comparator, broadcast_reference, build_model_free
from pptnc_proof.dynamics.comparators.basis import DEFAULT_GRID, fuzzy_basis

__all__ = ["AFBTCGains", "AFBTCController", "afbtc_torque", "afbtc_weight_dot", "make_afbtc"]


@dataclass(frozen=True)
class AFBTCGains:
    """Gains of the AFBTC law (module docstring).

    Attributes
    ----------
    c1 : float
        Virtual-control gain, 1/s.
    c2 : float
        Gain on ``z2``, N·m·s/rad.
    Gamma : float
        Adaptation gain.
    sigma : float
        σ-modification leakage.
    """

    c1: float = 5.0
    c2: float = 40.0
    Gamma: float = 1000.0
    sigma: float = 0.01


def afbtc_torque(z1, z2, weights, basis, gains):
    """``τ = −z1 − c2 z2 − Ŵᵀ S(Z)`` (after Chang, Li & Tong 2018, ref. [49] [recon]).

    Parameters
    ----------
    z1, z2 : numpy.ndarray
        ``(B, n)`` backstepping errors.
    weights : numpy.ndarray
        ``(B, n, L)`` estimates ``Ŵ``.
    basis : numpy.ndarray
        ``(B, n, L)`` fuzzy basis ``S(Z)``.
    gains : AFBTCGains

    Returns
    -------
    numpy.ndarray
        ``(B, n)``.
    """
    return -z1 - gains.c2 * z2 - np.sum(weights * basis, axis=-1)


def afbtc_weight_dot(z2, weights, basis, gains):
    """``Ŵ̇ = Γ (S(Z) z2 − σ Ŵ)`` (after Chang, Li & Tong 2018, ref. [49] [recon]).

    Parameters
    ----------
    z2 : numpy.ndarray
        ``(B, n)``.
    weights, basis : numpy.ndarray
        ``(B, n, L)``.
    gains : AFBTCGains

    Returns
    -------
    numpy.ndarray
        ``(B, n, L)``.
    """
    return gains.Gamma * (basis * z2[..., None] - gains.sigma * weights)


class AFBTCController(Comparator):
    """AFBTC (model-free; states ``Ŵ``, L per joint, joint-major).

    Parameters
    ----------
    n : int
        Joints.
    tau_max : array_like
        ``(n,)`` limits.
    gains : AFBTCGains
    grid : GaussianGrid
        Fuzzy rule base.
    """

    def __init__(self, n, tau_max, gains=AFBTCGains(), grid=DEFAULT_GRID):
        super().__init__(n, n * grid.size, "afbtc", tau_max)
        self.gains = gains
        self.grid = grid

    def law(self, t, q, dq, ref, state):
        """AFBTC torque and ``Ŵ̇``.

        Parameters
        ----------
        t : float
        q, dq : numpy.ndarray
        ref : ReferenceSample
        state : numpy.ndarray
            ``(B, n·L)``.

        Returns
        -------
        tuple
            ``tau``, ``Ŵ̇`` flattened, diagnostics ``z2``, ``fuzzy_output``.
        """
        q_d, dq_d, _ = broadcast_reference(ref, q.shape)
        z1 = q - q_d
        z2 = (dq - dq_d) + self.gains.c1 * z1
        basis = fuzzy_basis(q, dq, self.grid)
        weights = state.reshape(basis.shape)
        tau = afbtc_torque(z1, z2, weights, basis, self.gains)
        weight_dot = afbtc_weight_dot(z2, weights, basis, self.gains)
        fuzzy_output = np.sum(weights * basis, axis=-1)
        return tau, weight_dot.reshape(state.shape), {"z2": z2, "fuzzy_output": fuzzy_output}


def make_afbtc(scenario, arm_nominal=None):
    """Build AFBTC for a scenario (model-free: ``arm_nominal`` is ignored).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm_nominal : object, optional
        Unused.

    Returns
    -------
    AFBTCController
    """
    return build_model_free(AFBTCController, scenario)
