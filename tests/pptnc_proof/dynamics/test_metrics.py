"""Metrics: settling time, saturation, errors after Tc, end-effector pose errors."""

import numpy as np
import pytest

from pptnc_proof.dynamics.metrics import end_effector_errors, metrics, rotation_to_rpy, settling_time
from pptnc_proof.dynamics.simulate import SimulationRecord


def _record(e, tau, t, Tc=1.0, tau_max=(1.0,)):
    shape = (t.size, 1, 1)
    return SimulationRecord(t=t, e1=e.reshape(shape), tau=tau.reshape(shape),
                            tau_sat=np.clip(tau, -1, 1).reshape(shape), Tc=Tc, dt=t[1] - t[0],
                            tau_max=np.asarray(tau_max))


def test_settling_time():
    """The first sample after which |e| stays below tol; None if the last sample is not below."""
    t = np.arange(6) * 0.5
    assert settling_time(t, np.array([1, 0.5, 0.001, 0.2, 0.001, 0.0]), 0.01) == 2.0
    assert settling_time(t, np.zeros(6), 0.01) == 0.0
    assert settling_time(t, np.array([0, 0, 0, 0, 0, 0.5]), 0.01) is None


def test_metrics_of_a_synthetic_record():
    """Errors after Tc, RMS, IAE (trapezoid), commanded and applied torques, saturated fraction."""
    t = np.linspace(0, 2, 5)  # 0, .5, 1, 1.5, 2
    e = np.array([1.0, -0.5, 0.1, -0.2, 0.0])
    tau = np.array([3.0, 1.0, 0.5, -0.2, 0.0])
    (m,) = metrics(_record(e, tau, t), tol=0.05)
    assert m["max_abs_error_after_Tc"] == pytest.approx(0.2)
    assert m["rms_error_after_Tc"] == pytest.approx(np.sqrt((0.01 + 0.04) / 3))
    assert m["iae"] == pytest.approx(0.5 * (0.75 + 0.3 + 0.15 + 0.1))
    assert m["saturated_fraction"] == pytest.approx(0.4)
    assert m["max_abs_torque"] == 3.0 and m["max_abs_applied_torque"] == 1.0
    assert m["settling_time"] == 2.0


def test_metrics_before_Tc_are_none():
    """A run shorter than Tc has no after-Tc metrics (None, not 0)."""
    t = np.linspace(0, 0.5, 3)
    (m,) = metrics(_record(np.zeros(3), np.zeros(3), t, Tc=4.0))
    assert m["max_abs_error_after_Tc"] is None and m["rms_error_after_Tc"] is None


def test_rpy_of_known_rotations():
    """Z-Y-X roll-pitch-yaw recovers the angles of Rz(y) Ry(p) Rx(r)."""
    r, p, y = 0.3, -0.4, 1.1
    Rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    Ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    Rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    np.testing.assert_allclose(rotation_to_rpy(Rz @ Ry @ Rx), [r, p, y], rtol=1e-12)


def test_end_effector_errors_vanish_on_the_reference():
    """q = q_d gives zero position and attitude errors; a joint offset gives a non-zero one."""
    from pptnc_proof.dynamics.arms import build_arm

    arm = build_arm("nine_link")
    t = np.linspace(0, 2, 4)
    q_d = np.tile(np.linspace(-0.5, 0.5, 9), (4, 1))[:, None, :]
    record = SimulationRecord(t=t, q=q_d.copy(), q_d=q_d, Tc=1.0, tau_max=arm.tau_max)
    errors = end_effector_errors(record, arm)
    assert np.max(errors["max_position_error"]) < 1e-12 and np.max(errors["max_attitude_error_deg"]) < 1e-9
    moved = SimulationRecord(t=t, q=q_d + 0.01, q_d=q_d, Tc=1.0, tau_max=arm.tau_max)
    assert np.max(end_effector_errors(moved, arm)["max_position_error"]) > 1e-3
