"""One control step of the simulator, in both modes: the checked and the fast flavour.

Sai, Xu & Zhang 2023, the plant (20) [text] closed with a controller of the
protocol of :mod:`pptnc_proof.dynamics.protocol`:

- ``continuous`` — classical RK4 over one step ``h``, the controller
  evaluated in every stage (its states part of the ODE state);
- ``digital`` — the controller once per control period (τ held, states
  updated by the controller's ``digital_update``/``digital_step``), the arm
  integrated by ``m`` RK4 sub-steps.

Each mode is a pair ``(sample, advance)`` in :data:`STEPPERS`: ``sample``
evaluates the controller and the plant's ``q̈`` at ``t_k``; ``advance``
integrates to ``t_{k+1}``. A :class:`Stepper` bundles what they need, in a
checked flavour (every stage validated, the first bad value named through
:class:`Blowup`) and a fast one (the arm's unchecked forward dynamics, one
check per step in :func:`fast_step`); both do the same arithmetic, so a step
redone checked gives the same numbers.
"""

import math
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np

from pptnc_proof.dynamics.arms.base import unchecked_forward_dynamics
from pptnc_proof.input.reference import ReferenceSample

__all__ = [
    "Blowup",
    "Stepper",
    "Sampled",
    "STEPPERS",
    "first_bad",
    "no_check",
    "is_lean",
    "stepper_pair",
    "reference_samples",
    "all_finite",
    "fast_step",
]


class Blowup(Exception):
    """A non-finite or out-of-bound state inside a step (caught by the simulator, never escapes it).

    Parameters
    ----------
    member, joint : int
        Batch member and joint (0-based) of the first bad value.
    reason : str
        What was bad, e.g. ``"dq is nan"``.
    """

    def __init__(self, member, joint, reason):
        super().__init__(reason)
        self.member, self.joint, self.reason = member, joint, reason


def first_bad(arrays, names, dq_max=None):
    """Raise :class:`Blowup` for the first non-finite entry (or ``|q̇| > dq_max``).

    Parameters
    ----------
    arrays : sequence of numpy.ndarray
        ``(B, ·)`` arrays; the second is q̇ when ``dq_max`` is given.
    names : sequence of str
        Their names, for the message.
    dq_max : float, optional
        Divergence bound on ``|q̇|``.

    Raises
    ------
    Blowup
    """
    n = arrays[0].shape[1]
    for array, name in zip(arrays, names):
        bad = ~np.isfinite(array)
        if bad.any():
            b, j = np.argwhere(bad)[0]
            raise Blowup(int(b), int(j) % n, f"{name} is {array[b, j]}")
    if dq_max is not None:
        over = np.abs(arrays[1]) > dq_max
        if over.any():
            b, j = np.argwhere(over)[0]
            raise Blowup(int(b), int(j), f"|dq| = {abs(arrays[1][b, j]):.4g} rad/s exceeds dq_max = {dq_max:g}")


def _accelerations(arm, q, dq, torque):
    """``q̈`` of the plant (20) for the applied torque ``sat(τ) − τ_d``, finite inputs only."""
    first_bad((q, dq, torque), ("q", "dq", "applied torque"))
    return arm.forward_dynamics(q, dq, torque)


def no_check(arrays, names, dq_max=None):
    """The fast path's stand-in for :func:`first_bad` (the step's result is checked instead).

    Parameters
    ----------
    arrays, names, dq_max
        As :func:`first_bad`; ignored.
    """


# ---------------------------------------------------------------- stepping


@dataclass(frozen=True)
class Stepper:
    """Everything one control step needs, in a checked or a fast (unchecked) flavour.

    The checked flavour validates every RK4 stage (controller outputs and the
    arm's inputs) and names the first bad value; the fast one calls the arm's
    unchecked forward dynamics and leaves the check to the end of the step.
    Both do the same arithmetic, so a step redone checked gives the same
    numbers (and the precise divergence message).
    """

    controller: object
    stage: object  # (t, q, dq, ref, c) -> (tau, state_dot)
    accel: object  # (q, dq, torque) -> q̈
    check: object  # first_bad or no_check
    tau_max: np.ndarray
    tau_min: np.ndarray
    refs: tuple  # ReferenceSample per half-step grid index
    tau_d: np.ndarray
    h: float
    m: int
    lean: bool  # the controller offers digital_update/stage_derivative/diagnostics: no per-step diagnostics


class Sampled(NamedTuple):
    """A lean step's controller output (the attributes of ``ControlOutput`` the loop reads).

    ``law_state`` is the controller state the law was evaluated with at the
    sample, when it is not the incoming state (the implicit digital scheme;
    :meth:`pptnc_proof.dynamics.controller.PPTNCController.digital_sample`).
    """

    tau: np.ndarray
    state_dot: np.ndarray
    diagnostics: dict
    law_state: np.ndarray = None


def is_lean(controller):
    """True when the controller can skip per-step diagnostics (they are rebuilt for the whole record).

    ``diagnostics(q, dq, ref, state, keys=...)`` must return the per-step values for flattened rows.

    Parameters
    ----------
    controller : object
        Anything with the controller protocol.

    Returns
    -------
    bool
        It offers ``digital_update``, ``stage_derivative`` and ``diagnostics``.
    """
    return all(callable(getattr(controller, name, None))
               for name in ("digital_update", "stage_derivative", "diagnostics"))


def stepper_pair(controller, arm, refs, tau_d, h, m):
    """The (checked, fast) :class:`Stepper` pair for one arm.

    Parameters
    ----------
    controller : object
        Anything with the controller protocol.
    arm : pptnc_proof.dynamics.arms.Arm
    refs : tuple of ReferenceSample
        The reference at every half-step grid index (:func:`reference_samples`).
    tau_d : numpy.ndarray
        ``(2mN + 1, n)`` disturbance on the same grid.
    h : float
        Step (continuous) or control period (digital).
    m : int
        RK4 sub-steps per control period (1 in continuous mode).

    Returns
    -------
    tuple of Stepper
        ``(checked, fast)``.
    """
    stage = getattr(controller, "stage_derivative", None)
    if stage is None:
        def stage(t, q, dq, ref, c):
            """Inner RK4 stage through the protocol's ``derivative``."""
            out = controller.derivative(t, q, dq, ref, c)
            return out.tau, out.state_dot
    tau_max = np.asarray(arm.tau_max, dtype=float)
    common = dict(controller=controller, stage=stage, tau_max=tau_max, tau_min=-tau_max, refs=refs,
                  tau_d=tau_d, h=h, m=m, lean=is_lean(controller))
    checked = Stepper(accel=lambda q, dq, torque: _accelerations(arm, q, dq, torque), check=first_bad, **common)
    return checked, replace(checked, accel=unchecked_forward_dynamics(arm), check=no_check)


def _saturate(step, tau):
    """``sat(τ)`` of (20) with the stepper's limits (bitwise ``np.clip``)."""
    return np.minimum(np.maximum(tau, step.tau_min), step.tau_max)  # (20)


def reference_samples(grid):
    """One ``ReferenceSample`` per half-step grid index (built once, not per RK4 stage).

    Parameters
    ----------
    grid : ReferenceSample
        ``(T, n)`` arrays on the half-step grid.

    Returns
    -------
    tuple of ReferenceSample
        ``(n,)`` arrays, one per grid index.
    """
    return tuple(ReferenceSample(a, b, c) for a, b, c in zip(grid.q_d, grid.dq_d, grid.ddq_d))


def _continuous_stage(step, t, q, dq, c, j):
    """One inner RK4 stage of the continuous form: controller and arm together; returns (q̈, ċ)."""
    tau, state_dot = step.stage(t, q, dq, step.refs[j], c)
    step.check((tau, state_dot), ("commanded tau", "controller state derivative"))
    return step.accel(q, dq, _saturate(step, tau) - step.tau_d[j]), state_dot


def _continuous_sample(step, k, q, dq, c):
    """The controller and the plant at ``t_k`` (the first RK4 stage); returns (out, sat τ, q̈, None)."""
    j = 2 * k
    if step.lean:
        out = Sampled(*step.stage(k * step.h, q, dq, step.refs[j], c), None)
    else:
        out = step.controller.derivative(k * step.h, q, dq, step.refs[j], c)
    step.check((out.tau, out.state_dot), ("commanded tau", "controller state derivative"))
    tau_sat = _saturate(step, out.tau)  # (20)
    return out, tau_sat, step.accel(q, dq, tau_sat - step.tau_d[j]), None


def _continuous_advance(step, k, q, dq, c, sample):
    """Classical RK4 over ``[t_k, t_k + h]`` from the stage-1 ``sample``; returns (q, q̇, state)."""
    h = step.h
    t, j = k * h, 2 * k
    out, _, ddq1, _ = sample
    q2, dq2, c2 = q + 0.5 * h * dq, dq + 0.5 * h * ddq1, c + 0.5 * h * out.state_dot
    a2, d2 = _continuous_stage(step, t + 0.5 * h, q2, dq2, c2, j + 1)
    q3, dq3, c3 = q + 0.5 * h * dq2, dq + 0.5 * h * a2, c + 0.5 * h * d2
    a3, d3 = _continuous_stage(step, t + 0.5 * h, q3, dq3, c3, j + 1)
    q4, dq4, c4 = q + h * dq3, dq + h * a3, c + h * d3
    a4, d4 = _continuous_stage(step, t + h, q4, dq4, c4, j + 2)
    new_q = q + h / 6 * (dq + 2 * dq2 + 2 * dq3 + dq4)
    new_dq = dq + h / 6 * (ddq1 + 2 * a2 + 2 * a3 + a4)
    new_c = c + h / 6 * (out.state_dot + 2 * d2 + 2 * d3 + d4)
    return new_q, new_dq, new_c


def _digital_sample(step, k, q, dq, c):
    """The controller at ``t_k`` (τ to hold, backward-Euler states) and the plant's ``q̈(t_k)``."""
    j = 2 * step.m * k
    if step.lean:
        sample = getattr(step.controller, "digital_sample", None)
        if sample is None:
            tau, new_c = step.controller.digital_update(k * step.h, q, dq, step.refs[j], c, step.h)
            out = Sampled(tau, None, None)
        else:
            tau, new_c, law_c = sample(k * step.h, q, dq, step.refs[j], c, step.h)
            out = Sampled(tau, None, None, None if law_c is c else law_c)
    else:
        out, new_c = step.controller.digital_step(k * step.h, q, dq, step.refs[j], c, step.h)
    step.check((out.tau, new_c), ("commanded tau", "controller state"))
    tau_sat = _saturate(step, out.tau)  # (20), held over the period
    return out, tau_sat, step.accel(q, dq, tau_sat - step.tau_d[j]), new_c


def _digital_advance(step, k, q, dq, c, sample):
    """``m`` RK4 sub-steps of the arm over one control period with τ held (ZOH).

    The state ``x = [q, q̇]`` is advanced as one ``(B, 2n)`` array (the same
    operations, element by element, as separate q and q̇ updates).
    """
    _, tau_sat, a1, new_c = sample
    m, accel, tau_d, n = step.m, step.accel, step.tau_d, q.shape[1]
    hs = step.h / m
    half, sixth = 0.5 * hs, hs / 6
    x = np.concatenate((q, dq), axis=1)
    for i in range(m):
        j = 2 * m * k + 2 * i
        torque_mid = tau_sat - tau_d[j + 1]
        if i > 0:
            a1 = accel(x[:, :n], x[:, n:], tau_sat - tau_d[j])
        k1 = np.concatenate((x[:, n:], a1), axis=1)
        x2 = x + half * k1
        k2 = np.concatenate((x2[:, n:], accel(x2[:, :n], x2[:, n:], torque_mid)), axis=1)
        x3 = x + half * k2
        k3 = np.concatenate((x3[:, n:], accel(x3[:, :n], x3[:, n:], torque_mid)), axis=1)
        x4 = x + hs * k3
        k4 = np.concatenate((x4[:, n:], accel(x4[:, :n], x4[:, n:], tau_sat - tau_d[j + 2])), axis=1)
        x = x + sixth * (k1 + 2 * k2 + 2 * k3 + k4)
    return x[:, :n], x[:, n:], new_c


#: ``mode -> (sample, advance)``: the two halves of one step in each ``[simulation] mode``.
STEPPERS = {"continuous": (_continuous_sample, _continuous_advance),
             "digital": (_digital_sample, _digital_advance)}


def all_finite(*arrays):
    """True when no array holds NaN/inf (a sum is non-finite otherwise; an overflowing sum only costs a re-check).

    Parameters
    ----------
    *arrays : numpy.ndarray

    Returns
    -------
    bool
    """
    total = 0.0
    for array in arrays:
        total += float(array.sum())
    return math.isfinite(total)


def fast_step(pair, sample_at, advance, k, q, dq, c, dq_max, last):
    """Sample and advance one control step on the fast path; None when anything is not finite or too fast.

    The caller then redoes the step on the checked path (same numbers),
    which names the first bad value exactly as a fully checked run would.

    Parameters
    ----------
    pair : tuple of Stepper
        ``(checked, fast)`` from :func:`stepper_pair`.
    sample_at, advance : callable
        The mode's pair from :data:`STEPPERS`.
    k : int
        Step index.
    q, dq, c : numpy.ndarray
        State at ``t_k`` (``(B, n)``, ``(B, n)``, ``(B, n_states)``).
    dq_max : float or None
        Divergence bound on ``|q̇|``.
    last : bool
        The final step (sample only, no advance).

    Returns
    -------
    tuple or None
        ``(sample, new_state)`` (``new_state`` None on the last step), or None.
    """
    fast = pair[1]
    sample = sample_at(fast, k, q, dq, c)
    out, _, ddq, new_c = sample
    controller_part = out.state_dot if new_c is None else new_c
    if last:
        return (sample, None) if all_finite(out.tau, ddq, controller_part) else None
    new_q, new_dq, new_c = new_state = advance(fast, k, q, dq, c, sample)
    speed = float(np.abs(new_dq).max())
    if not all_finite(out.tau, ddq, controller_part, new_q, new_c) or not math.isfinite(speed):
        return None
    if dq_max is not None and speed > dq_max:
        return None
    return sample, new_state
