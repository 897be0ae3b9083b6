"""Pose-sampled properties of an arm used by the checkers and the gain formulas.

* :func:`static_gravity_ratio` — how much of the torque limit holding a pose
  against gravity takes (docs/reconstruction.md, "Arms": the model is sized so that
  holding it against gravity needs well under those limits).
* :func:`inverse_inertia_diagonal_bounds` — ``min``/``max`` over poses of
  ``(M⁻¹)_ii``; ``b̄_i = max_q (M⁻¹)_ii`` enters the per-joint gain formulas of
  docs/reconstruction.md, "Sampled loops" (``b = M_ii⁻¹`` of the per-joint model (24)).
* :func:`mass_matrix_condition` — ``cond(M)`` over poses (the armature
  finding, docs/reconstruction.md, "Arms").

Poses are drawn uniformly from ``[−π, π]^n`` with ``numpy.random.default_rng(seed)``;
the zero pose is always included.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pptnc_proof.errors import InputError

__all__ = [
    "GravityRatio",
    "sample_poses",
    "static_gravity_ratio",
    "inverse_inertia_diagonal_bounds",
    "mass_matrix_condition",
]


@dataclass(frozen=True)
class GravityRatio:
    """Result of :func:`static_gravity_ratio`.

    Parameters
    ----------
    worst : float
        ``max_{q, i} |G_i(q)| / τ_max,i``.
    joint : int
        0-based joint attaining it.
    pose : numpy.ndarray
        ``(n,)`` the pose attaining it.
    per_joint : numpy.ndarray
        ``(n,)`` ``max_q |G_i(q)| / τ_max,i``.
    """

    worst: float
    joint: int
    pose: np.ndarray
    per_joint: np.ndarray


def sample_poses(n: int, samples: int, seed: int) -> np.ndarray:
    """Random poses uniform in ``[−π, π]^n``, the zero pose first.

    Parameters
    ----------
    n : int
        Number of joints.
    samples : int
        Number of poses (≥ 1).
    seed : int
        Seed of ``numpy.random.default_rng``.

    Returns
    -------
    numpy.ndarray
        ``(samples, n)``.

    Raises
    ------
    InputError
        ``samples`` not a positive integer.
    """
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 1:
        raise InputError(f"samples must be a positive integer, got {samples!r}", code="bad-parameter")
    rng = np.random.default_rng(seed)
    q = rng.uniform(-np.pi, np.pi, (int(samples), n))
    q[0] = 0.0
    return q


def static_gravity_ratio(arm, samples: int = 2000, seed: int = 0) -> GravityRatio:
    """Worst static gravity load relative to the limits, ``max |G_i(q)| / τ_max,i``.

    docs/reconstruction.md, "Arms" (Sect. 4.2 [recon]: ≤ 37 % for the
    workable model).

    Parameters
    ----------
    arm : Arm
    samples : int, optional
        Number of random poses.
    seed : int, optional

    Returns
    -------
    GravityRatio
    """
    q = sample_poses(arm.n, samples, seed)
    ratio = np.abs(arm.gravity(q)) / arm.tau_max
    k, i = np.unravel_index(np.argmax(ratio), ratio.shape)
    return GravityRatio(float(ratio[k, i]), int(i), q[k].copy(), ratio.max(axis=0))


def inverse_inertia_diagonal_bounds(arm, samples: int = 2000, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Bounds of ``(M⁻¹(q))_ii`` over random poses, per joint.

    ``b̄_i = max_q (M⁻¹)_ii`` is used by the per-joint gain formulas of
    docs/reconstruction.md, "Sampled loops".

    Parameters
    ----------
    arm : Arm
    samples : int, optional
    seed : int, optional

    Returns
    -------
    lower, upper : numpy.ndarray
        ``(n,)`` each: ``min_q`` and ``max_q`` of ``(M⁻¹)_ii``.
    """
    q = sample_poses(arm.n, samples, seed)
    diag = np.diagonal(np.linalg.inv(arm.mass_matrix(q)), axis1=1, axis2=2)
    return diag.min(axis=0), diag.max(axis=0)


def mass_matrix_condition(arm, samples: int = 2000, seed: int = 0) -> float:
    """Largest 2-norm condition number of ``M(q)`` over random poses.

    docs/reconstruction.md, "Arms": ``cond(M) ≤ ~250`` with armature, ~5e4 without.

    Parameters
    ----------
    arm : Arm
    samples : int, optional
    seed : int, optional

    Returns
    -------
    float
    """
    q = sample_poses(arm.n, samples, seed)
    return float(np.linalg.cond(arm.mass_matrix(q)).max())
