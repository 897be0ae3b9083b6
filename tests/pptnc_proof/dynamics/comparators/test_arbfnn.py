"""ARBFNN (ref. [48]): the torque and the weight law against a transcription of the formulas."""

import numpy as np
import pytest

from pptnc_proof.dynamics.comparators.arbfnn import ARBFNNGains, arbfnn_torque, arbfnn_weight_dot
from pptnc_proof.dynamics.comparators.basis import DEFAULT_GRID

RNG = np.random.default_rng(29)


def test_arbfnn_law_matches_transcription():
    """τ = Ŵᵀφ − Ks, Ŵ̇ = −Γ(φs + κ|s|Ŵ), joint by joint and member by member."""
    gr = ARBFNNGains()
    B, n, L = 3, 2, DEFAULT_GRID.size
    z2 = RNG.normal(size=(B, n))
    W, S = RNG.normal(size=(B, n, L)), RNG.uniform(0, 1, (B, n, L))
    tau_r, wdot_r = arbfnn_torque(z2, W, S, gr), arbfnn_weight_dot(z2, W, S, gr)
    for b in range(B):
        for i in range(n):
            assert tau_r[b, i] == pytest.approx(W[b, i] @ S[b, i] - gr.K * z2[b, i])
            assert np.allclose(wdot_r[b, i], -gr.Gamma * (S[b, i] * z2[b, i]
                                                          + gr.kappa * abs(z2[b, i]) * W[b, i]))


def test_controller_wires_the_surface_and_rbf_grid():
    """ARBFNNController.law: s = ė + Λ e, φ the Gaussian grid, Ŵ the state reshaped (B, n, L)."""
    from pptnc_proof.dynamics.comparators.arbfnn import ARBFNNController
    from pptnc_proof.dynamics.comparators.basis import gaussian_grid
    from pptnc_proof.input.reference import ReferenceSample

    gains = ARBFNNGains(Lambda=4.0, K=23.0, Gamma=130.0, kappa=0.05)
    ctrl = ARBFNNController(2, (300.0, 120.0), gains=gains)
    q, dq = np.array([[0.3, -0.2], [1.0, 0.5]]), np.array([[0.1, 0.4], [-0.3, 0.0]])
    ref = ReferenceSample(np.array([0.5, 0.1]), np.array([0.0, -0.2]), np.zeros(2))
    state = RNG.normal(size=(2, ctrl.n_states))
    tau, wdot, _ = ctrl.law(0.0, q, dq, ref, state)
    s = (dq - ref.dq_d) + 4.0 * (q - ref.q_d)
    phi = gaussian_grid(q, dq)
    W = state.reshape(phi.shape)
    np.testing.assert_allclose(tau, np.sum(W * phi, axis=-1) - 23.0 * s)
    np.testing.assert_allclose(wdot, (-130.0 * (phi * s[..., None] + 0.05 * np.abs(s)[..., None] * W)).reshape(state.shape))
