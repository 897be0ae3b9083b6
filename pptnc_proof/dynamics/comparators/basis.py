"""Gaussian bases of the learning comparators: RBF (ARBFNN) and fuzzy (AFBTC, DAFC).

Every joint ``i`` gets the same local basis over its own two inputs
``Z_i = (q_i, q̇_i)``: a grid of ``len(q_centres) × len(dq_centres)`` Gaussians

    φ_l(Z_i) = exp(−(q_i − c_l)²/w_q² − (q̇_i − d_l)²/w_dq²)

An RBF network uses ``φ`` as it is. A fuzzy logic system with Gaussian
membership functions, product inference, singleton fuzzifier and centre-average
defuzzifier uses the normalised fuzzy basis functions

    S_l(Z_i) = φ_l(Z_i) / Σ_k φ_k(Z_i)        (so Σ_l S_l = 1, ‖S‖² ≤ 1)

(Wang & Mendel's fuzzy basis functions, the form used by refs. [49] and [50]).
The grids are our reconstruction (the comparators' papers size their rule
bases for their own plants): five centres over ``[−2, 2]`` rad for the angle
and five over ``[−2, 2]`` rad/s for the velocity, widths equal to the spacing
(1 rad, 1 rad/s), i.e. 25 rules / nodes per joint.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["GaussianGrid", "DEFAULT_GRID", "gaussian_grid", "fuzzy_basis"]


@dataclass(frozen=True)
class GaussianGrid:
    """Centres and widths of a per-joint Gaussian grid over ``(q_i, q̇_i)``.

    Attributes
    ----------
    q_centres, dq_centres : tuple of float
        Centres along the angle (rad) and the velocity (rad/s).
    q_width, dq_width : float
        Gaussian widths ``w_q``, ``w_dq``.
    """

    q_centres: tuple = (-2.0, -1.0, 0.0, 1.0, 2.0)
    dq_centres: tuple = (-2.0, -1.0, 0.0, 1.0, 2.0)
    q_width: float = 1.0
    dq_width: float = 1.0

    @property
    def size(self):
        """Number of nodes / rules ``L`` per joint."""
        return len(self.q_centres) * len(self.dq_centres)


#: The grid every learning comparator uses (see the module docstring).
DEFAULT_GRID = GaussianGrid()


def gaussian_grid(q, dq, grid=DEFAULT_GRID):
    """RBF activations ``φ_l(Z_i)`` on the grid, per joint.

    Parameters
    ----------
    q, dq : numpy.ndarray
        ``(B, n)`` joint angles and velocities.
    grid : GaussianGrid
        Centres and widths.

    Returns
    -------
    numpy.ndarray
        ``(B, n, L)`` activations in ``(0, 1]``.
    """
    cq = np.asarray(grid.q_centres, dtype=float)
    cd = np.asarray(grid.dq_centres, dtype=float)
    gq = np.exp(-((q[..., None] - cq) / grid.q_width) ** 2)       # (B, n, Lq)
    gd = np.exp(-((dq[..., None] - cd) / grid.dq_width) ** 2)     # (B, n, Ld)
    return (gq[..., :, None] * gd[..., None, :]).reshape(q.shape + (grid.size,))


def fuzzy_basis(q, dq, grid=DEFAULT_GRID):
    """Normalised fuzzy basis functions ``S_l = φ_l / Σ_k φ_k`` (Wang & Mendel).

    Parameters
    ----------
    q, dq : numpy.ndarray
        ``(B, n)``.
    grid : GaussianGrid
        Membership-function centres and widths.

    Returns
    -------
    numpy.ndarray
        ``(B, n, L)``, each row summing to 1.
    """
    phi = gaussian_grid(q, dq, grid)
    total = phi.sum(axis=-1, keepdims=True)
    return phi / np.maximum(total, np.finfo(float).tiny)
