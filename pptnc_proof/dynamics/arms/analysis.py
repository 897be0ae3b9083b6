"""Pose-sampled properties of an arm used by the checkers and the gain formulas.

* :func:`static_gravity_ratio` — how much of the torque limit holding a pose
  against gravity takes (docs/reconstruction.md, "Arms": the model is sized so that
  holding it against gravity needs well under those limits).
* :func:`inverse_inertia_diagonal_bounds` — ``min``/``max`` over poses of
  ``(M⁻¹)_ii``; ``b̄_i = max_q (M⁻¹)_ii`` enters the per-joint gain formulas of
  docs/reconstruction.md, "Sampled loops" (``b = M_ii⁻¹`` of the per-joint model (24)).
* :func:`mass_matrix_condition` — ``cond(M)`` over poses (the armature
  finding, docs/reconstruction.md, "Arms").
* :func:`input_gain_range` — ``min``/``max`` over poses of the input gain
  ``b_i = M_ii⁻¹`` of (24), the one range ``pptnc check`` (its coverage
  level and Theorem 1′'s ``b_lo``) and ``pptnc prove`` use, with its
  sampling stated (:meth:`InputGainRange.sampling`).

Poses are drawn uniformly from ``[−π, π]^n`` with ``numpy.random.default_rng(seed)``;
the zero pose is always included.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pptnc_proof.errors import InputError

__all__ = [
    "GravityRatio",
    "InputGainRange",
    "input_gain_range",
    "gain_poses",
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
    q = _uniform_poses(n, samples, seed)
    q[0] = 0.0
    return q


def _uniform_poses(n, samples, seed):
    """``samples`` poses drawn uniformly from the joint box :data:`GAIN_BOX` with ``default_rng(seed)``."""
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 1:
        raise InputError(f"samples must be a positive integer, got {samples!r}", code="bad-parameter")
    return np.random.default_rng(seed).uniform(GAIN_BOX[0], GAIN_BOX[1], (int(samples), n))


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


#: The joint box of :func:`gain_poses`: ``[−π, π]`` per joint holds every configuration of a revolute joint.
GAIN_BOX = (-np.pi, np.pi)
#: Up to this many joints the ``2^n`` poses with every joint at 0 or π are evaluated besides the sample.
GRID_JOINTS = 10


@dataclass(frozen=True)
class InputGainRange:
    """Result of :func:`input_gain_range`: ``b_i = M_ii⁻¹`` of (24) over one stated set of poses.

    Parameters
    ----------
    lower, upper : numpy.ndarray
        ``(n,)`` each: per joint the smallest and largest ``b_i`` seen, over every arm.
    poses : int
        Poses evaluated per arm (``samples`` plus the grid).
    arms : int
        Arms evaluated: the scenario's arm and the arm after each load event.
    samples : int
        Poses drawn uniformly in the joint box ``[−π, π]^n``.
    seed : int
        Seed of ``numpy.random.default_rng`` for them.
    grid : int
        Poses of the grid ``{0, π}^n`` (0 above :data:`GRID_JOINTS` joints: only the zero pose).
    exact : str
        Why the range is the exact range over every configuration (a closed form), or ``""`` when it is
        sampled only.
    """

    lower: np.ndarray
    upper: np.ndarray
    poses: int
    arms: int
    samples: int
    seed: int
    grid: int
    exact: str = ""

    @property
    def evidence(self) -> str:
        """``"exact"`` (closed form, every configuration) or ``"sampled"``."""
        return "exact" if self.exact else "sampled"

    def ranges(self, digits: int = 3) -> str:
        """``"joint 1: [lo, hi], joint 2: ..."`` to ``digits`` significant digits.

        Parameters
        ----------
        digits : int, optional

        Returns
        -------
        str
        """
        return ", ".join(f"joint {i + 1}: [{lo:.{digits}g}, {hi:.{digits}g}]"
                         for i, (lo, hi) in enumerate(zip(self.lower, self.upper)))

    def sampling(self) -> str:
        """How the range was obtained, as one clause (``"over N poses ..."``), for every command's output.

        Returns
        -------
        str
        """
        n = len(self.lower)
        grid = f" and the {self.grid} with every joint at 0 or pi" if self.grid > 1 else " and the zero pose"
        arms = f", for each of the {self.arms} arms of the run (load events)" if self.arms > 1 else ""
        text = (f"over {self.poses} poses of the joint box [-pi, pi]^{n} (every configuration of revolute joints): "
                f"{self.samples} uniform (seed {self.seed}){grid}{arms}")
        return text + (f"; exact ({self.exact})" if self.exact else "; sampled")

    def as_dict(self) -> dict:
        """JSON form: ``{"lower", "upper", "poses", "arms", "samples", "seed", "grid", "evidence", "sampling"}``.

        Returns
        -------
        dict
        """
        return {"lower": [float(v) for v in self.lower], "upper": [float(v) for v in self.upper],
                "poses": self.poses, "arms": self.arms, "samples": self.samples, "seed": self.seed,
                "grid": self.grid, "evidence": self.evidence, "sampling": self.sampling()}


def gain_poses(n: int, samples: int = 1000, seed: int = 0) -> tuple[np.ndarray, int]:
    """The poses of :func:`input_gain_range`: the grid ``{0, π}^n`` (or the zero pose), then a uniform sample.

    The joint box is ``[−π, π]^n`` (:data:`GAIN_BOX`): ``M(q)`` of a revolute arm is 2π-periodic in every
    joint, so the box holds every configuration, whatever the reference or the tracking error; ``−π`` and
    ``π`` are the same configuration, so the grid's ends are 0 and π.

    Parameters
    ----------
    n : int
        Number of joints.
    samples : int, optional
        Uniform poses (≥ 1).
    seed : int, optional

    Returns
    -------
    tuple
        ``(q (G + samples, n), G)`` with ``G`` the number of grid poses first.

    Raises
    ------
    InputError
        ``samples`` not a positive integer.
    """
    sample = _uniform_poses(n, samples, seed)
    if n <= GRID_JOINTS:
        grid = np.pi * ((np.arange(2 ** n)[:, None] >> np.arange(n)[None, :]) & 1).astype(float)
    else:
        grid = np.zeros((1, n))
    return np.concatenate([grid, sample]), grid.shape[0]


def _exact_reason(arm) -> str:
    """Why the grid's range is exact for this arm (a closed form of ``M_ii`` in ``q``), or ``""``."""
    from pptnc_proof.dynamics.arms.two_link import TwoLinkArm

    if isinstance(arm, TwoLinkArm):
        return "closed form: M_11 = A + B cos q2 with B > 0, M_22 constant, so b is extreme at q2 = 0, pi"
    return ""


def input_gain_range(arms, samples: int = 1000, seed: int = 0) -> InputGainRange:
    """``min``/``max`` of the input gain ``b_i = M_ii(q)⁻¹`` per joint over :func:`gain_poses`, every arm.

    Sai, Xu & Zhang 2023, eq. (24) [text]: ``b = M_ii⁻¹``. The one range of the
    input gain every command prints (``pptnc check``'s ``input-gain`` and
    ``theorem-1p`` items, ``pptnc prove``'s verdict); Theorem 1′ takes
    ``b_lo = lower``. For the closed-form two-link arm it is exact (every
    configuration: ``M_11`` is affine in ``cos q2``, the grid holds
    ``q2 = 0, π``); otherwise it is sampled: the arm attains these values, a
    pose between the samples may go beyond them.

    Parameters
    ----------
    arms : Arm or sequence of Arm
        The arm, and the arm in force after each load event.
    samples : int, optional
        Uniform poses in the joint box.
    seed : int, optional

    Returns
    -------
    InputGainRange

    Raises
    ------
    InputError
        ``samples`` not a positive integer.
    """
    arms = list(arms) if isinstance(arms, (list, tuple)) else [arms]
    n = arms[0].n
    q, grid = gain_poses(n, samples, seed)
    lo, hi = np.full(n, np.inf), np.full(n, -np.inf)
    for arm in arms:
        b = 1.0 / np.diagonal(np.asarray(arm.mass_matrix(q)), axis1=1, axis2=2)  # (24): b = M_ii^-1
        lo, hi = np.minimum(lo, b.min(axis=0)), np.maximum(hi, b.max(axis=0))
    reasons = {_exact_reason(arm) for arm in arms}
    exact = reasons.pop() if len(reasons) == 1 and grid > 1 else ""
    return InputGainRange(lo, hi, q.shape[0], len(arms), int(samples), int(seed), grid, exact)
