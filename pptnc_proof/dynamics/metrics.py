"""Tracking metrics of a simulated run, per joint, and end-effector pose errors.

Every metric is computed on the recorded samples ``t_k = k·dt`` (so times are
resolved to ``dt``), for one trajectory ``b`` of the batch:

- ``max_abs_error_after_Tc``: ``max |e1(t_k)|`` over ``t_k ≥ T_c`` (rad);
- ``rms_error_after_Tc``: root mean square of ``e1`` over ``t_k ≥ T_c``;
- ``settling_time``: the first sample time after which ``|e1| < tol`` at every
  later sample (None when the last sample is not below ``tol``);
- ``saturated_fraction``: fraction of samples with ``|τ| ≥ τ_max`` (commanded τ);
- ``max_abs_torque``: ``max |τ|`` of the *commanded* torque, and
  ``max_abs_applied_torque`` of ``sat(τ)`` (20);
- ``iae``: ``∫ |e1| dt`` over the whole run (trapezoidal rule).

Metrics after ``T_c`` are None when the run ends before ``T_c``.
"""

import numpy as np

__all__ = ["DEFAULT_TOL", "metrics", "settling_time", "settling_times", "rotation_to_rpy", "end_effector_errors"]

#: Default settling tolerance on |e1| (rad).
DEFAULT_TOL = 0.01


def settling_time(t, error, tol):
    """First time after which ``|error| < tol`` at every later sample.

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` sample times.
    error : numpy.ndarray
        ``(T,)`` signal.
    tol : float

    Returns
    -------
    float or None
        None when the last sample is not below ``tol`` (never settles in the run).
    """
    outside = ~(np.abs(error) < tol)
    if outside[-1]:
        return None
    if not outside.any():
        return float(t[0])
    return float(t[np.flatnonzero(outside)[-1] + 1])


def settling_times(t, abs_e1, bound):
    """First recorded time after which ``|e1| ≤ bound`` until the end of the run.

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    abs_e1 : numpy.ndarray
        ``(T, ...)`` absolute tracking errors.
    bound : float or numpy.ndarray
        Bound (broadcast against ``abs_e1[0]``).

    Returns
    -------
    numpy.ndarray
        ``abs_e1.shape[1:]``: the settling time; ``inf`` when the last sample
        is outside the bound; ``t[0]`` when it never leaves it.
    """
    outside = np.asarray(abs_e1) > bound
    T = outside.shape[0]
    last_out = T - 1 - np.argmax(np.flip(outside, 0), axis=0)  # last sample outside the bound
    index = np.where(outside.any(axis=0), last_out + 1, 0)
    times = np.where(index < T, np.asarray(t)[np.minimum(index, T - 1)], np.inf)
    return times


def _after(values, mask, reduce):
    """``reduce(values[mask])`` or None when no sample is selected."""
    return float(reduce(values[mask])) if mask.any() else None


def metrics(record, tol=DEFAULT_TOL, b=0):
    """Per-joint tracking metrics of one trajectory of a record (see the module docstring).

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
        Needs ``e1``, ``tau`` and ``tau_sat``.
    tol : float, optional
        Settling tolerance on ``|e1|`` (rad), default 0.01.
    b : int, optional
        Batch member.

    Returns
    -------
    list of dict
        One dict per joint with ``max_abs_error_after_Tc``, ``settling_time``,
        ``saturated_fraction``, ``max_abs_torque``, ``max_abs_applied_torque``,
        ``iae``, ``rms_error_after_Tc``.
    """
    t = record.t
    after = t >= record.Tc
    out = []
    for i in range(record.n):
        e = record.e1[:, b, i]
        tau = record.tau[:, b, i]
        out.append({
            "max_abs_error_after_Tc": _after(np.abs(e), after, np.max),
            "settling_time": settling_time(t, e, tol),
            "saturated_fraction": float(np.mean(np.abs(tau) >= record.tau_max[i])),
            "max_abs_torque": float(np.max(np.abs(tau))),
            "max_abs_applied_torque": float(np.max(np.abs(record.tau_sat[:, b, i]))),
            "iae": float(np.trapezoid(np.abs(e), t)) if t.size > 1 else 0.0,
            "rms_error_after_Tc": _after(e * e, after, lambda x: np.sqrt(np.mean(x))),
        })
    return out


def rotation_to_rpy(R):
    """Roll-pitch-yaw angles (Z-Y-X convention, ``R = Rz(yaw) Ry(pitch) Rx(roll)``) of rotation matrices.

    Parameters
    ----------
    R : numpy.ndarray
        ``(..., 3, 3)``.

    Returns
    -------
    numpy.ndarray
        ``(..., 3)`` (roll, pitch, yaw) in radians.
    """
    roll = np.arctan2(R[..., 2, 1], R[..., 2, 2])
    pitch = np.arcsin(np.clip(-R[..., 2, 0], -1.0, 1.0))
    yaw = np.arctan2(R[..., 1, 0], R[..., 0, 0])
    return np.stack((roll, pitch, yaw), axis=-1)


def end_effector_errors(record, arm, after=None, b=0):
    """End-effector position and attitude errors against the pose of the reference.

    The desired pose is the forward kinematics of ``q_d``; the attitude error
    is the roll-pitch-yaw of ``R_dᵀ R`` in degrees.

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
        Needs ``q`` and ``q_d``.
    arm : pptnc_proof.dynamics.arms.Arm
        Provides ``end_effector``.
    after : float, optional
        Report maxima over ``t ≥ after`` (default ``record.Tc``).
    b : int, optional
        Batch member.

    Returns
    -------
    dict
        ``position_error`` ``(T, 3)`` m, ``attitude_error_deg`` ``(T, 3)``,
        ``after``, ``max_position_error`` and ``max_attitude_error_deg`` (lists
        of 3 absolute maxima over ``t ≥ after``; None when the run ends first).
    """
    after = record.Tc if after is None else float(after)
    position, rotation = arm.end_effector(record.q[:, b])
    position_d, rotation_d = arm.end_effector(record.q_d[:, b])
    position_error = position - position_d
    attitude = np.degrees(rotation_to_rpy(np.swapaxes(rotation_d, -1, -2) @ rotation))
    mask = record.t >= after
    has = bool(mask.any())
    return {
        "position_error": position_error,
        "attitude_error_deg": attitude,
        "after": after,
        "max_position_error": np.abs(position_error[mask]).max(axis=0).tolist() if has else None,
        "max_attitude_error_deg": np.abs(attitude[mask]).max(axis=0).tolist() if has else None,
    }
