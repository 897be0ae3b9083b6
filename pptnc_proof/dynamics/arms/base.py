"""The common interface of every simulated arm, and input checks they share.

Every arm models the rigid plant of the paper (docs/reconstruction.md, "Plant" [text])::

    M(q) q̈ + C(q, q̇) q̇ + G(q) + τ_d = sat(τ)

The simulator passes ``tau = sat(τ) − τ_d`` to :meth:`Arm.forward_dynamics`.

Shapes
------
All state arguments are batched: ``q``, ``dq``, ``tau`` have shape ``(B, n)``.
For convenience a single state of shape ``(n,)`` is accepted as well, and the
result is then returned unbatched (``(n,)``, ``(n, n)``, ``(3,)``, ``(3, 3)``).
Anything else (wrong width, 3-D arrays, NaN/inf, non-numeric) raises
:class:`pptnc_proof.errors.InputError`.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from pptnc_proof.errors import InputError

__all__ = ["Arm", "as_batch", "as_batches", "unbatch", "check_tau_max", "unchecked_forward_dynamics"]


@runtime_checkable
class Arm(Protocol):
    """A rigid n-joint arm, vectorised over a batch of states.

    Attributes
    ----------
    name : str
        Short identifier (``"two_link"``, ``"nine_link"``, a URDF robot name).
    n : int
        Number of joints.
    tau_max : numpy.ndarray
        ``(n,)`` torque limits in N·m (eq. (20)).
    """

    name: str
    n: int
    tau_max: np.ndarray

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Inertia matrix ``M(q)``: ``(B, n) -> (B, n, n)``."""
        ...

    def bias(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """``C(q, q̇) q̇ + G(q)``: ``(B, n)``."""
        ...

    def coriolis_times_dq(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """``C(q, q̇) q̇``: ``(B, n)``."""
        ...

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """``G(q)``: ``(B, n)``."""
        ...

    def forward_dynamics(self, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """``q̈`` solving ``M q̈ + C q̇ + G = tau``: ``(B, n)``."""
        ...

    def end_effector(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Tool positions ``(B, 3)`` and rotation matrices ``(B, 3, 3)``."""
        ...

    def with_parameters(self, **changes) -> "Arm":
        """A new arm with changed physical parameters (InputError for unknown names)."""
        ...


def unchecked_forward_dynamics(arm: Arm):
    """The arm's forward dynamics for callers that have validated their inputs once.

    Arms may offer ``forward_dynamics_unchecked(q, dq, tau)`` on ``(B, n)``
    float64 arrays (same numbers as :meth:`Arm.forward_dynamics`, no shape or
    finiteness checks: those cost more than a nine-link ``pin.aba``); the
    simulator calls it in every RK4 stage. Arms without it fall back to the
    checked method.

    Parameters
    ----------
    arm : Arm

    Returns
    -------
    callable
        ``(q, dq, tau) -> q̈``, all ``(B, n)``.
    """
    return getattr(arm, "forward_dynamics_unchecked", arm.forward_dynamics)


def as_batch(x, n: int, name: str) -> tuple[np.ndarray, bool]:
    """Check a state argument and bring it to shape ``(B, n)``.

    Parameters
    ----------
    x : array_like
        ``(n,)`` or ``(B, n)`` real numbers.
    n : int
        Number of joints of the arm.
    name : str
        Argument name for the error message.

    Returns
    -------
    batch : numpy.ndarray
        ``(B, n)`` float64 array.
    single : bool
        True when ``x`` was one state ``(n,)``; pass it to :func:`unbatch`.

    Raises
    ------
    InputError
        Non-numeric input, a shape other than ``(n,)`` / ``(B, n)``, or NaN/inf.
    """
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a numeric array: {exc}", code="bad-shape") from None
    single = arr.ndim == 1
    if single:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != n:
        raise InputError(
            f"{name} must have shape ({n},) or (batch, {n}); got {np.shape(x)}",
            code="bad-shape",
        )
    if not np.isfinite(arr).all():
        raise InputError(f"{name} contains NaN or inf", code="not-finite")
    return arr, single


def as_batches(n: int, **named) -> tuple[list[np.ndarray], bool]:
    """Check several state arguments at once (same rank and batch size).

    Parameters
    ----------
    n : int
        Number of joints.
    **named : array_like
        The arguments, e.g. ``q=q, dq=dq``; each ``(n,)`` or ``(B, n)``.

    Returns
    -------
    batches : list of numpy.ndarray
        ``(B, n)`` arrays in argument order.
    single : bool
        True when every argument was one state ``(n,)``.

    Raises
    ------
    InputError
        As :func:`as_batch`, or when the arguments mix single and batched
        states or differ in batch size.
    """
    out, flags = [], []
    for key, value in named.items():
        arr, single = as_batch(value, n, key)
        out.append(arr)
        flags.append(single)
    if len(set(flags)) > 1 or len({a.shape[0] for a in out}) > 1:
        shapes = {k: np.shape(v) for k, v in named.items()}
        raise InputError(f"arguments must share one shape, got {shapes}", code="bad-shape")
    return out, flags[0]


def unbatch(x: np.ndarray, single: bool) -> np.ndarray:
    """Drop the batch axis of a result when the input was a single state.

    Parameters
    ----------
    x : numpy.ndarray
        Batched result ``(B, ...)``.
    single : bool
        Flag returned by :func:`as_batch`.

    Returns
    -------
    numpy.ndarray
        ``x[0]`` if ``single`` else ``x``.
    """
    return x[0] if single else x


def check_tau_max(tau_max, n: int | None = None) -> np.ndarray:
    """Validate torque limits (eq. (20): ``τ_max,i > 0``).

    Parameters
    ----------
    tau_max : array_like or float
        Limits in N·m; a scalar is broadcast to ``n`` joints when ``n`` is given.
    n : int, optional
        Required number of joints.

    Returns
    -------
    numpy.ndarray
        ``(n,)`` float64 copy, read-only.

    Raises
    ------
    InputError
        Wrong length, non-positive or non-finite limits.
    """
    try:
        arr = np.array(tau_max, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"tau_max must be numbers, got {tau_max!r}", code="bad-tau-max") from None
    if arr.ndim == 0 and n is not None:
        arr = np.full(n, float(arr))
    if arr.ndim != 1 or arr.size == 0:
        raise InputError(f"tau_max must be a list of numbers, got {tau_max!r}", code="bad-tau-max")
    if n is not None and arr.size != n:
        raise InputError(
            f"tau_max has {arr.size} entries but the arm has {n} joints", code="joint-count"
        )
    if not np.isfinite(arr).all() or (arr <= 0).any():
        raise InputError(
            f"tau_max must be positive and finite, got {arr.tolist()}", code="bad-tau-max"
        )
    arr.setflags(write=False)
    return arr
