"""The two-joint planar arm of the paper's Sect. 4.1, in closed form.

Model [recon, docs/reconstruction.md, "Arms"; the standard model of the
paper's ref. [15]]: point masses ``m1``, ``m2`` at the link ends, ``I1``,
``I2`` acting as joint armatures, ``q1`` measured from the horizontal, gravity
along −y in the plane of motion::

    M11 = (m1+m2) l1² + m2 l2² + 2 m2 l1 l2 cos q2 + I1
    M12 = M21 = m2 l2² + m2 l1 l2 cos q2
    M22 = m2 l2² + I2
    C   = m2 l1 l2 sin q2 · [[−q̇2, −(q̇1+q̇2)], [q̇1, 0]]
    G   = [(m1+m2) g l1 cos q1 + m2 g l2 cos(q1+q2),  m2 g l2 cos(q1+q2)]

Everything is vectorised numpy over a batch ``(B, 2)``; the forward dynamics
uses the closed-form 2×2 inverse (the fast path for batches of trajectories).
Shapes follow :mod:`pptnc_proof.dynamics.arms.base` (``(2,)`` in, unbatched out).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from pptnc_proof.dynamics.arms.base import as_batch, as_batches, check_tau_max, unbatch
from pptnc_proof.errors import InputError

__all__ = [
    "TwoLinkParameters",
    "TwoLinkArm",
    "PAPER_PARAMETERS",
    "NOMINAL_PARAMETERS",
    "PAPER_TAU_MAX",
    "LOAD_CHANGE",
    "two_link_mass_matrix",
    "two_link_coriolis_matrix",
    "two_link_coriolis_times_dq",
    "two_link_gravity",
    "two_link_tip",
    "two_link_acceleration",
]


def _pair(value, field: str) -> tuple[float, float]:
    """Validate one (a, b) pair of positive finite numbers.

    Parameters
    ----------
    value : sequence of two numbers
    field : str
        Field name for the message.

    Returns
    -------
    tuple of float
    """
    try:
        a, b = (float(v) for v in value)
    except (TypeError, ValueError):
        raise InputError(f"{field} must be two numbers, got {value!r}", code="bad-parameter") from None
    for v in (a, b):
        if not math.isfinite(v) or v <= 0:
            raise InputError(
                f"{field} must be positive and finite, got {value!r}", code="bad-parameter"
            )
    return (a, b)


@dataclass(frozen=True)
class TwoLinkParameters:
    """Physical parameters of the two-link arm (paper Sect. 4.1 [text]).

    Parameters
    ----------
    lengths : tuple of float
        ``(l1, l2)`` in m.
    masses : tuple of float
        ``(m1, m2)`` in kg, point masses at the link ends.
    inertias : tuple of float
        ``(I1, I2)`` in kg·m², acting as joint armatures.
    gravity : float
        ``g`` in m/s² (may be 0 to switch gravity off).

    Raises
    ------
    InputError
        A value that is not positive and finite (``gravity`` may be 0).
    """

    lengths: tuple[float, float] = (1.0, 0.8)
    masses: tuple[float, float] = (0.5, 1.5)
    inertias: tuple[float, float] = (5.0, 5.0)
    gravity: float = 9.81

    def __post_init__(self):
        object.__setattr__(self, "lengths", _pair(self.lengths, "lengths"))
        object.__setattr__(self, "masses", _pair(self.masses, "masses"))
        object.__setattr__(self, "inertias", _pair(self.inertias, "inertias"))
        try:
            g = float(self.gravity)
        except (TypeError, ValueError):
            raise InputError(f"gravity must be a number, got {self.gravity!r}", code="bad-parameter") from None
        if not math.isfinite(g) or g < 0:
            raise InputError(f"gravity must be finite and ≥ 0, got {self.gravity!r}", code="bad-parameter")
        object.__setattr__(self, "gravity", g)


#: Paper Sect. 4.1 [text]: l = (1, 0.8) m, m = (0.5, 1.5) kg, I = (5, 5) kg·m², g = 9.81.
PAPER_PARAMETERS = TwoLinkParameters()
#: Paper Sect. 4.1 [text]: nominal model of the model-based comparators.
NOMINAL_PARAMETERS = TwoLinkParameters(lengths=(0.9, 0.9), masses=(0.6, 1.8), inertias=(5.0, 5.0))
#: Paper Sect. 4.1 [text]: τ_max = 300 N·m per joint.
PAPER_TAU_MAX = (300.0, 300.0)
#: Paper Sect. 4.1 [text]: m2 1.5 → 3 kg for t > 5 s.
LOAD_CHANGE = {"time": 5.0, "masses": (0.5, 3.0)}


def two_link_mass_matrix(p: TwoLinkParameters, q: np.ndarray) -> np.ndarray:
    """Closed-form inertia matrix (model of ref. [15]) [recon].

    Parameters
    ----------
    p : TwoLinkParameters
    q : numpy.ndarray
        ``(B, 2)`` joint angles in rad.

    Returns
    -------
    numpy.ndarray
        ``(B, 2, 2)`` symmetric positive definite ``M(q)``.
    """
    (l1, l2), (m1, m2), (i1, i2) = p.lengths, p.masses, p.inertias
    c2 = np.cos(q[:, 1])
    m12 = m2 * l2**2 + m2 * l1 * l2 * c2
    out = np.empty((q.shape[0], 2, 2))
    out[:, 0, 0] = (m1 + m2) * l1**2 + m2 * l2**2 + 2 * m2 * l1 * l2 * c2 + i1
    out[:, 0, 1] = m12
    out[:, 1, 0] = m12
    out[:, 1, 1] = m2 * l2**2 + i2
    return out


def two_link_coriolis_matrix(p: TwoLinkParameters, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """Closed-form ``C(q, q̇)`` (model of ref. [15]) [recon].

    ``C = m2 l1 l2 sin q2 · [[−q̇2, −(q̇1+q̇2)], [q̇1, 0]]``; with it ``Ṁ − 2C`` is
    skew-symmetric.

    Parameters
    ----------
    p : TwoLinkParameters
    q, dq : numpy.ndarray
        ``(B, 2)`` angles and velocities.

    Returns
    -------
    numpy.ndarray
        ``(B, 2, 2)``.
    """
    (l1, l2), (_, m2) = p.lengths, p.masses
    h = m2 * l1 * l2 * np.sin(q[:, 1])
    out = np.zeros((q.shape[0], 2, 2))
    out[:, 0, 0] = -h * dq[:, 1]
    out[:, 0, 1] = -h * (dq[:, 0] + dq[:, 1])
    out[:, 1, 0] = h * dq[:, 0]
    return out


def two_link_coriolis_times_dq(p: TwoLinkParameters, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """``C(q, q̇) q̇`` in closed form (model of ref. [15]) [recon].

    ``C q̇ = h · (−2 q̇1 q̇2 − q̇2², q̇1²)`` with ``h = m2 l1 l2 sin q2``.

    Parameters
    ----------
    p : TwoLinkParameters
    q, dq : numpy.ndarray
        ``(B, 2)``.

    Returns
    -------
    numpy.ndarray
        ``(B, 2)``.
    """
    (l1, l2), (_, m2) = p.lengths, p.masses
    h = m2 * l1 * l2 * np.sin(q[:, 1])
    d1, d2 = dq[:, 0], dq[:, 1]
    return np.stack((-h * (2 * d1 * d2 + d2 * d2), h * d1 * d1), axis=1)


def two_link_gravity(p: TwoLinkParameters, q: np.ndarray) -> np.ndarray:
    """Closed-form ``G(q)`` (model of ref. [15]) [recon].

    ``q1`` from the horizontal, gravity along −y:
    ``G = [(m1+m2) g l1 cos q1 + m2 g l2 cos(q1+q2), m2 g l2 cos(q1+q2)]``.

    Parameters
    ----------
    p : TwoLinkParameters
    q : numpy.ndarray
        ``(B, 2)``.

    Returns
    -------
    numpy.ndarray
        ``(B, 2)``.
    """
    (l1, l2), (m1, m2), g = p.lengths, p.masses, p.gravity
    c12 = np.cos(q[:, 0] + q[:, 1])
    g2 = m2 * g * l2 * c12
    return np.stack(((m1 + m2) * g * l1 * np.cos(q[:, 0]) + g2, g2), axis=1)


def two_link_acceleration(l1, l2, m1, m2, i1, i2, g, q1, q2, d1, d2, t1, t2):
    """``q̈ = M⁻¹ (τ − C q̇ − G)`` of the two-link arm, elementwise (eq. (20); model of ref. [15]).

    The closed-form ``C q̇``, ``G``, ``M`` of :func:`two_link_coriolis_times_dq`,
    :func:`two_link_gravity` and :func:`two_link_mass_matrix` and the 2×2 solve,
    written on scalars or equal-shape arrays alike (``np.sin``/``np.cos`` only):
    the simulator's compiled loop (:mod:`pptnc_proof.dynamics.kernel`) compiles
    this very function, and :meth:`TwoLinkArm.forward_dynamics` evaluates it on arrays.

    Parameters
    ----------
    l1, l2, m1, m2, i1, i2, g : float
        Lengths, point masses, joint inertias, gravity.
    q1, q2, d1, d2, t1, t2 : float or numpy.ndarray
        Angles, velocities and applied torques.

    Returns
    -------
    a1, a2 : float or numpy.ndarray
    """
    h = m2 * l1 * l2 * np.sin(q2)
    g2 = m2 * g * l2 * np.cos(q1 + q2)
    rhs1 = (t1 - -h * (2 * d1 * d2 + d2 * d2)) - ((m1 + m2) * g * l1 * np.cos(q1) + g2)  # τ − C q̇ − G
    rhs2 = (t2 - h * d1 * d1) - g2
    c2 = np.cos(q2)
    a = (m1 + m2) * l1 ** 2 + m2 * l2 ** 2 + 2 * m2 * l1 * l2 * c2 + i1  # M11
    b = m2 * l2 ** 2 + m2 * l1 * l2 * c2  # M12
    d = m2 * l2 ** 2 + i2  # M22
    det = a * d - b * b
    return (d * rhs1 - b * rhs2) / det, (a * rhs2 - b * rhs1) / det


def two_link_tip(p: TwoLinkParameters, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Planar forward kinematics of the tip (standard two-link geometry).

    ``x = l1 cos q1 + l2 cos(q1+q2)``, ``y = l1 sin q1 + l2 sin(q1+q2)``,
    ``z = 0``; orientation: rotation about z by ``q1 + q2``.

    Parameters
    ----------
    p : TwoLinkParameters
    q : numpy.ndarray
        ``(B, 2)``.

    Returns
    -------
    positions : numpy.ndarray
        ``(B, 3)``.
    rotations : numpy.ndarray
        ``(B, 3, 3)``.
    """
    l1, l2 = p.lengths
    q12 = q[:, 0] + q[:, 1]
    c12, s12 = np.cos(q12), np.sin(q12)
    pos = np.zeros((q.shape[0], 3))
    pos[:, 0] = l1 * np.cos(q[:, 0]) + l2 * c12
    pos[:, 1] = l1 * np.sin(q[:, 0]) + l2 * s12
    rot = np.zeros((q.shape[0], 3, 3))
    rot[:, 0, 0] = c12
    rot[:, 0, 1] = -s12
    rot[:, 1, 0] = s12
    rot[:, 1, 1] = c12
    rot[:, 2, 2] = 1.0
    return pos, rot


def _changed_two_link_parameters(parameters: TwoLinkParameters, tau_max, changes: dict):
    """Apply ``with_parameters`` changes of a two-link arm (closed form or Pinocchio).

    Parameters
    ----------
    parameters : TwoLinkParameters
        The current parameters.
    tau_max : array_like
        The current torque limits.
    changes : dict
        Any of ``lengths``, ``masses``, ``inertias``, ``gravity``, ``tau_max``.

    Returns
    -------
    parameters : TwoLinkParameters
        ``parameters`` with the changes.
    tau_max : array_like
        ``changes["tau_max"]`` if given, else ``tau_max``.

    Raises
    ------
    InputError
        An unknown name or an invalid value.
    """
    allowed = {f.name for f in dataclasses.fields(TwoLinkParameters)} | {"tau_max"}
    unknown = sorted(set(changes) - allowed)
    if unknown:
        raise InputError(f"unknown two-link parameter(s) {unknown}; valid: {sorted(allowed)}",
                         code="unknown-key")
    changes = dict(changes)
    tau_max = changes.pop("tau_max", tau_max)
    return dataclasses.replace(parameters, **changes), tau_max


class TwoLinkArm:
    """The Sect. 4.1 two-link arm in closed form (implements :class:`~pptnc_proof.dynamics.arms.base.Arm`).

    Parameters
    ----------
    parameters : TwoLinkParameters, optional
        Defaults to :data:`PAPER_PARAMETERS`.
    tau_max : array_like, optional
        Torque limits (N·m); defaults to :data:`PAPER_TAU_MAX`.
    name : str, optional
        Defaults to ``"two_link"``.
    """

    n = 2

    def __init__(self, parameters: TwoLinkParameters = PAPER_PARAMETERS, tau_max=PAPER_TAU_MAX,
                 name: str = "two_link"):
        if not isinstance(parameters, TwoLinkParameters):
            raise InputError(f"parameters must be TwoLinkParameters, got {type(parameters).__name__}",
                             code="bad-parameter")
        self.parameters = parameters
        self.tau_max = check_tau_max(tau_max, 2)
        self.name = name

    def __repr__(self) -> str:
        return f"TwoLinkArm({self.parameters!r}, tau_max={self.tau_max.tolist()})"

    def mass_matrix(self, q):
        """``M(q)`` (model of ref. [15]).

        Parameters
        ----------
        q : array_like
            ``(B, 2)`` or ``(2,)``.

        Returns
        -------
        numpy.ndarray
            ``(B, 2, 2)`` or ``(2, 2)``.
        """
        qb, single = as_batch(q, 2, "q")
        return unbatch(two_link_mass_matrix(self.parameters, qb), single)

    def coriolis_matrix(self, q, dq):
        """``C(q, q̇)`` (model of ref. [15]).

        Parameters
        ----------
        q, dq : array_like
            ``(B, 2)`` or ``(2,)``.

        Returns
        -------
        numpy.ndarray
            ``(B, 2, 2)`` or ``(2, 2)``.
        """
        (qb, dqb), single = as_batches(2, q=q, dq=dq)
        return unbatch(two_link_coriolis_matrix(self.parameters, qb, dqb), single)

    def coriolis_times_dq(self, q, dq):
        """``C(q, q̇) q̇`` (model of ref. [15]).

        Parameters
        ----------
        q, dq : array_like
            ``(B, 2)`` or ``(2,)``.

        Returns
        -------
        numpy.ndarray
            ``(B, 2)`` or ``(2,)``.
        """
        (qb, dqb), single = as_batches(2, q=q, dq=dq)
        return unbatch(two_link_coriolis_times_dq(self.parameters, qb, dqb), single)

    def gravity(self, q):
        """``G(q)`` (model of ref. [15]).

        Parameters
        ----------
        q : array_like
            ``(B, 2)`` or ``(2,)``.

        Returns
        -------
        numpy.ndarray
            ``(B, 2)`` or ``(2,)``.
        """
        qb, single = as_batch(q, 2, "q")
        return unbatch(two_link_gravity(self.parameters, qb), single)

    def bias(self, q, dq):
        """``C(q, q̇) q̇ + G(q)`` (eq. (20)).

        Parameters
        ----------
        q, dq : array_like
            ``(B, 2)`` or ``(2,)``.

        Returns
        -------
        numpy.ndarray
            ``(B, 2)`` or ``(2,)``.
        """
        (qb, dqb), single = as_batches(2, q=q, dq=dq)
        p = self.parameters
        return unbatch(two_link_coriolis_times_dq(p, qb, dqb) + two_link_gravity(p, qb), single)

    def forward_dynamics(self, q, dq, tau):
        """``q̈ = M⁻¹ (tau − C q̇ − G)`` by the closed-form 2×2 inverse (eq. (20)).

        Parameters
        ----------
        q, dq, tau : array_like
            ``(B, 2)`` or ``(2,)``; the simulator passes ``tau = sat(τ) − τ_d``.

        Returns
        -------
        numpy.ndarray
            ``(B, 2)`` or ``(2,)`` accelerations.
        """
        (qb, dqb, taub), single = as_batches(2, q=q, dq=dq, tau=tau)
        return unbatch(self.forward_dynamics_unchecked(qb, dqb, taub), single)

    def forward_dynamics_unchecked(self, q, dq, tau):
        """:meth:`forward_dynamics` without input checks: the simulator's hot path.

        The caller guarantees ``(B, 2)`` float64 arrays. The closed-form
        ``C q̇``, ``G``, ``M`` of :func:`two_link_coriolis_times_dq`,
        :func:`two_link_gravity` and :func:`two_link_mass_matrix` and the 2×2
        solve, written on the two columns with the same operations in the same
        order; :meth:`forward_dynamics` is this after its input checks
        (eq. (20); model of ref. [15]).

        Parameters
        ----------
        q, dq, tau : numpy.ndarray
            ``(B, 2)`` float64.

        Returns
        -------
        numpy.ndarray
            ``(B, 2)`` accelerations.
        """
        p = self.parameters
        (l1, l2), (m1, m2), (i1, i2), g = p.lengths, p.masses, p.inertias, p.gravity
        a1, a2 = two_link_acceleration(l1, l2, m1, m2, i1, i2, g, q[:, 0], q[:, 1], dq[:, 0], dq[:, 1], tau[:, 0],
                                       tau[:, 1])
        out = np.empty_like(a1, shape=(a1.shape[0], 2))
        out[:, 0], out[:, 1] = a1, a2
        return out

    def end_effector(self, q):
        """Planar tip pose (see :func:`two_link_tip`).

        Parameters
        ----------
        q : array_like
            ``(B, 2)`` or ``(2,)``.

        Returns
        -------
        positions : numpy.ndarray
            ``(B, 3)`` or ``(3,)``.
        rotations : numpy.ndarray
            ``(B, 3, 3)`` or ``(3, 3)``.
        """
        qb, single = as_batch(q, 2, "q")
        pos, rot = two_link_tip(self.parameters, qb)
        return unbatch(pos, single), unbatch(rot, single)

    def with_parameters(self, **changes) -> "TwoLinkArm":
        """A copy with changed parameters (e.g. ``masses=LOAD_CHANGE["masses"]``).

        Parameters
        ----------
        **changes
            Any of ``lengths``, ``masses``, ``inertias``, ``gravity``, ``tau_max``.

        Returns
        -------
        TwoLinkArm

        Raises
        ------
        InputError
            An unknown name or an invalid value.
        """
        params, tau_max = _changed_two_link_parameters(self.parameters, self.tau_max, changes)
        return TwoLinkArm(params, tau_max, self.name)

