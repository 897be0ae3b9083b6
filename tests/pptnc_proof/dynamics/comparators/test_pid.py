"""PID with back-calculation anti-windup: the law against a transcription, and the tuner's search."""

import math

import numpy as np

from pptnc_proof.dynamics.comparators.pid import pid_integral_dot, pid_output

RNG = np.random.default_rng(17)


def test_pid_back_calculation_matches_transcription():
    """u = Kp e + Ki I + Kd ė; İ = e + (sat(u) − u)/√(Ki Kd), zero correction inside the limits."""
    e, de, integral = RNG.normal(0, 1, (3, 40))
    kp, ki, kd = 300.0, 20.0, 40.0
    tau_max = np.array([100.0])
    u = pid_output(e, de, integral, kp, ki, kd)
    assert np.allclose(u, kp * e + ki * integral + kd * de)
    dot = pid_integral_dot(e[:, None], u[:, None], tau_max, ki, kd)[:, 0]
    expected = e + (np.clip(u, -100, 100) - u) / math.sqrt(ki * kd)
    assert np.allclose(dot, expected)
    inside = np.abs(u) < 100
    assert np.allclose(dot[inside], e[inside])


def test_anti_windup_weight_is_zero_without_derivative_gain():
    """With Ki·Kd = 0 there is no back-calculation term: İ = e even when saturated."""
    e, u = np.array([[0.5]]), np.array([[1e4]])
    assert pid_integral_dot(e, u, np.array([100.0]), 20.0, 0.0)[0, 0] == 0.5


def test_controller_law_uses_each_joints_gains_and_limit():
    """PIDController.law: e_r = q_d − q per joint with that joint's Kp, Ki, Kd and τ_max; İ from the same u."""
    from pptnc_proof.dynamics.comparators.pid import PIDController, PIDGains
    from pptnc_proof.input.reference import ReferenceSample

    ctrl = PIDController(PIDGains((50.0, 20.0), (5.0, 2.0), (4.0, 1.0)), (300.0, 10.0))
    q, dq = np.array([[0.1, -0.3]]), np.array([[0.2, 0.0]])
    ref = ReferenceSample(np.array([0.5, 0.6]), np.array([0.0, 0.1]), np.zeros(2))
    integral = np.array([[0.4, 0.7]])
    tau, idot, _ = ctrl.law(0.0, q, dq, ref, integral)
    e, de = ref.q_d - q, ref.dq_d - dq
    u = np.array([50.0, 20.0]) * e + np.array([5.0, 2.0]) * integral + np.array([4.0, 1.0]) * de
    np.testing.assert_allclose(tau, u)
    sat = np.clip(u, -np.array([300.0, 10.0]), np.array([300.0, 10.0]))
    np.testing.assert_allclose(idot, e + (sat - u) / np.sqrt(np.array([5.0, 2.0]) * np.array([4.0, 1.0])))
    assert idot[0, 0] == e[0, 0] and idot[0, 1] != e[0, 1]  # joint 2 saturates at 10 N·m, joint 1 does not
