"""The comparators' bases: Gaussian RBF grid and normalised fuzzy basis."""

import math

import numpy as np
import pytest

from pptnc_proof.dynamics.comparators.basis import DEFAULT_GRID, fuzzy_basis, gaussian_grid

RNG = np.random.default_rng(19)


def test_bases_shapes_and_normalisation():
    """RBF activations lie in (0, 1]; the fuzzy basis sums to 1 for every joint."""
    q, dq = RNG.normal(0, 2, (2, 4, 3))
    phi, S = gaussian_grid(q, dq), fuzzy_basis(q, dq)
    assert phi.shape == S.shape == (4, 3, DEFAULT_GRID.size)
    assert np.all((phi > 0) & (phi <= 1))
    assert np.allclose(S.sum(axis=-1), 1.0)
    c = DEFAULT_GRID
    expected = math.exp(-((q[0, 0] - c.q_centres[0]) / c.q_width) ** 2 - ((dq[0, 0] - c.dq_centres[0]) / c.dq_width) ** 2)
    assert phi[0, 0, 0] == pytest.approx(expected)


def test_gaussian_grid_peaks_at_its_centre():
    """An activation is 1 exactly at its centre and decays with distance (each joint from its own q, q̇)."""
    c = DEFAULT_GRID
    q = np.array([[c.q_centres[0], c.q_centres[0] + 1.0]])
    dq = np.array([[c.dq_centres[0], c.dq_centres[0]]])
    phi = gaussian_grid(q, dq)
    assert phi[0, 0, 0] == pytest.approx(1.0) and phi[0, 1, 0] < phi[0, 0, 0]
