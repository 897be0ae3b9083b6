"""The RBF network: Gaussians on diagonal centres, Z = [q, dq, q_d, dq_d, ddq_d]."""

import math

import numpy as np

from pptnc_proof.dynamics.network import RBFNetwork, network_input
from pptnc_proof.input.params import NetworkParams


def test_activations_match_scalar_transcription():
    """Psi_j(Z) = exp(-||Z - c_j 1||^2 / w^2) with c_j evenly spaced in [-4, 4], 11 nodes, w = 6."""
    net = RBFNetwork.from_params(NetworkParams())
    assert net.nodes == 11 and net.centers[0] == -4.0 and net.centers[-1] == 4.0
    rng = np.random.default_rng(1)
    Z = rng.normal(scale=2.0, size=(5, 10))
    psi = net.activations(Z)
    for b in range(5):
        for j, c in enumerate(net.centers):
            direct = math.exp(-sum((z - c) ** 2 for z in Z[b]) / 36.0)
            assert abs(psi[b, j] - direct) <= 1e-15 + 1e-13 * direct
    np.testing.assert_allclose(net.norm2(Z), (psi ** 2).sum(axis=1), rtol=1e-15)
    assert np.all(net.norm2(Z) <= 11)


def test_network_input_layout():
    """Z stacks q, dq, q_d, dq_d, ddq_d (reference broadcast over the batch): size 5n."""
    q, dq = np.ones((3, 2)), 2 * np.ones((3, 2))
    Z = network_input(q, dq, np.array([3.0, 3.0]), np.array([4.0, 4.0]), np.array([5.0, 5.0]))
    assert Z.shape == (3, 10)
    np.testing.assert_array_equal(Z[0], [1, 1, 2, 2, 3, 3, 4, 4, 5, 5])


def test_diagonal_norm2_equals_norm2():
    """||Psi||^2 from sum(Z) and ||Z||^2 (centres c_j 1: ||Z - c_j 1||^2 = ||Z||^2 - 2 c_j sum Z + m c_j^2)
    equals norm2 on the full Z to 1e-13 relative, over inputs from 1e-3 to 5 in size."""
    from pptnc_proof.dynamics.network import diagonal_norm2

    net = RBFNetwork.from_params(NetworkParams())
    rng = np.random.default_rng(4)
    for scale in (1e-3, 0.5, 2.0, 5.0):
        Z = rng.normal(scale=scale, size=(50, 45))
        fast = diagonal_norm2(Z.sum(axis=1), (Z * Z).sum(axis=1), 45, net.centers, net.width)
        np.testing.assert_allclose(fast, net.norm2(Z), rtol=1e-13, atol=1e-300)
