"""ARBFNN: adaptive RBF neural-network control with local approximation.

Source cited by the paper: J. Sai et al., "Adaptive local approximation
neural network control based on extraordinariness particle swarm
optimization", J. Mech. Sci. Technol. (2022) (the paper's ref. [48]).

**What is reconstructed.** We could not retrieve that paper (nor its
particle-swarm tuning of the network). We implement the classic adaptive
RBF-network robot controller it builds on (Lewis, Jagannathan & Yeşildirek;
Ge, Lee & Harris), with a *local* network per joint, and mark it [recon]::

    e = q − q_d,   s = ė + Λ e                           filtered error
    τ = Ŵᵀ φ(Z) − K s                                    φ: 25 Gaussians over Z_i = (q_i, q̇_i)
    Ŵ̇ = −Γ (φ(Z) s + κ |s| Ŵ),   Ŵ(0) = 0                e-modification (Narendra & Annaswamy)

The network stands for ``f = M q̈_r + C q̇_r + G`` with ``q̇_r = q̇_d − Λ e``;
with ``V = ½ sᵀMs + ½ tr(W̃ᵀΓ⁻¹W̃)`` and skew-symmetric ``Ṁ − 2C`` this law
gives ``V̇ ≤ −sᵀKs`` up to the approximation error and the leakage.

Gains (our choice, same closed-loop scale as DAFC/AFBTC): ``Λ = 5 s⁻¹``,
``K = 40 N·m·s``, ``Γ = 500``, ``κ = 0.01``. States: ``Ŵ`` (25 per joint).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pptnc_proof.dynamics.comparators.base import Comparator, broadcast_reference, build_model_free
from pptnc_proof.dynamics.comparators.basis import DEFAULT_GRID, gaussian_grid

__all__ = ["ARBFNNGains", "ARBFNNController", "arbfnn_torque", "arbfnn_weight_dot", "make_arbfnn"]


@dataclass(frozen=True)
class ARBFNNGains:
    """Gains of the ARBFNN law (module docstring).

    Attributes
    ----------
    Lambda : float
        Filtered-error slope, 1/s.
    K : float
        Feedback gain on ``s``, N·m·s/rad.
    Gamma : float
        Adaptation gain.
    kappa : float
        e-modification leakage.
    """

    Lambda: float = 5.0
    K: float = 40.0
    Gamma: float = 500.0
    kappa: float = 0.01


def arbfnn_torque(s, weights, phi, gains):
    """``τ = Ŵᵀ φ(Z) − K s`` (Lewis/Ge adaptive RBF control; ref. [48] [recon]).

    Parameters
    ----------
    s : numpy.ndarray
        ``(B, n)`` filtered error.
    weights, phi : numpy.ndarray
        ``(B, n, L)`` estimates and activations.
    gains : ARBFNNGains

    Returns
    -------
    numpy.ndarray
        ``(B, n)``.
    """
    return np.sum(weights * phi, axis=-1) - gains.K * s


def arbfnn_weight_dot(s, weights, phi, gains):
    """``Ŵ̇ = −Γ (φ s + κ |s| Ŵ)`` (Lewis/Ge adaptive RBF control; ref. [48] [recon]).

    Parameters
    ----------
    s : numpy.ndarray
        ``(B, n)``.
    weights, phi : numpy.ndarray
        ``(B, n, L)``.
    gains : ARBFNNGains

    Returns
    -------
    numpy.ndarray
        ``(B, n, L)``.
    """
    return -gains.Gamma * (phi * s[..., None] + gains.kappa * np.abs(s)[..., None] * weights)


class ARBFNNController(Comparator):
    """ARBFNN (model-free; states ``Ŵ``, L per joint, joint-major).

    Parameters
    ----------
    n : int
        Joints.
    tau_max : array_like
        ``(n,)`` limits.
    gains : ARBFNNGains
    grid : GaussianGrid
        RBF centres and widths.
    """

    def __init__(self, n, tau_max, gains=ARBFNNGains(), grid=DEFAULT_GRID):
        super().__init__(n, n * grid.size, "arbfnn", tau_max)
        self.gains = gains
        self.grid = grid

    def law(self, t, q, dq, ref, state):
        """ARBFNN torque and ``Ŵ̇``.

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
            ``tau``, ``Ŵ̇`` flattened, diagnostics ``s``, ``network_output``.
        """
        q_d, dq_d, _ = broadcast_reference(ref, q.shape)
        s = (dq - dq_d) + self.gains.Lambda * (q - q_d)
        phi = gaussian_grid(q, dq, self.grid)
        weights = state.reshape(phi.shape)
        tau = arbfnn_torque(s, weights, phi, self.gains)
        weight_dot = arbfnn_weight_dot(s, weights, phi, self.gains)
        return tau, weight_dot.reshape(state.shape), {"s": s,
                                                        "network_output": np.sum(weights * phi, axis=-1)}


def make_arbfnn(scenario, arm_nominal=None):
    """Build ARBFNN for a scenario (model-free: ``arm_nominal`` is ignored).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm_nominal : object, optional
        Unused.

    Returns
    -------
    ARBFNNController
    """
    return build_model_free(ARBFNNController, scenario)
