"""The comparators' shared scaffolding: reference broadcasting, both simulation modes from one law, the
model-free factory and the computed-torque base."""

import numpy as np
import pytest

from pptnc_proof.dynamics.comparators.base import (Comparator, ComputedTorqueComparator, broadcast_reference,
                                                   build_model_free)
from pptnc_proof.dynamics.comparators.nominal import nominal_arm
from pptnc_proof.input.reference import ReferenceSample
from pptnc_proof.input.scenarios import resolve_scenario


class _Linear(Comparator):
    """τ = −2 e, ẋ = e + 3 x (two states per trajectory: one per joint)."""

    def __init__(self, tau_max=(5.0, 7.0)):
        super().__init__(2, 2, "linear", tau_max)

    def law(self, t, q, dq, ref, state):
        q_d, _, _ = broadcast_reference(ref, q.shape)
        e = q - q_d
        return -2.0 * e, e + 3.0 * state, {"extra": e * 0 + t}


REF = ReferenceSample(np.array([0.5, -0.25]), np.array([0.1, 0.2]), np.array([0.0, 1.0]))


def test_broadcast_reference_to_the_batch():
    """(n,) reference arrays become (B, n), each row the same; (B, n) arrays are kept."""
    q_d, dq_d, ddq_d = broadcast_reference(REF, (3, 2))
    assert q_d.shape == dq_d.shape == ddq_d.shape == (3, 2)
    np.testing.assert_array_equal(ddq_d[2], [0.0, 1.0])
    per_member = ReferenceSample(np.arange(6.0).reshape(3, 2), np.zeros((3, 2)), np.zeros((3, 2)))
    np.testing.assert_array_equal(broadcast_reference(per_member, (3, 2))[0], np.arange(6.0).reshape(3, 2))


def test_derivative_adds_e1_and_keeps_the_laws_outputs():
    """derivative() returns the law's τ and ẋ, its diagnostics, and e1 = q − q_d when the law gives none."""
    ctrl = _Linear()
    q = np.array([[1.0, 0.0], [0.5, -0.25]])
    out = ctrl.derivative(0.7, q, np.zeros_like(q), REF, np.ones((2, 2)))
    e = q - REF.q_d
    np.testing.assert_array_equal(out.tau, -2 * e)
    np.testing.assert_array_equal(out.state_dot, e + 3.0)
    np.testing.assert_array_equal(out.diagnostics["e1"], e)
    assert np.all(out.diagnostics["extra"] == 0.7)


def test_digital_step_is_one_explicit_euler_step():
    """digital_step: τ of the sample held, x_{k+1} = x_k + h ẋ_k."""
    ctrl = _Linear()
    q, state, h = np.array([[1.0, 0.0]]), np.array([[0.2, -0.4]]), 0.01
    out, new = ctrl.digital_step(0.0, q, np.zeros_like(q), REF, state, h)
    np.testing.assert_allclose(new, state + h * ((q - REF.q_d) + 3.0 * state))
    np.testing.assert_array_equal(out.tau, ctrl.derivative(0.0, q, np.zeros_like(q), REF, state).tau)


def test_initial_state_is_zero_and_limits_are_per_joint():
    """Initial internal states are zeros (B, n_states); τ_max keeps each joint's value."""
    ctrl = _Linear()
    assert np.array_equal(ctrl.initial_state(4), np.zeros((4, 2)))
    assert np.array_equal(ctrl.tau_max, [5.0, 7.0])
    with pytest.raises(NotImplementedError):
        Comparator(1, 0, "x", (1.0,)).law(0.0, None, None, None, None)


def test_build_model_free_uses_the_scenarios_limits():
    """build_model_free(cls, scenario) = cls(n, tau_max) with the arm's limits (here 9 joints, all different)."""
    seen = {}

    class Probe:
        def __init__(self, n, tau_max):
            seen.update(n=n, tau_max=tuple(tau_max))

    build_model_free(Probe, resolve_scenario("paper-9dof"))
    assert seen["n"] == 9 and len(set(seen["tau_max"])) > 1


def test_computed_torque_base_feeds_the_acceleration_through_the_nominal_model():
    """ComputedTorqueComparator: τ = M⁰ v + C⁰q̇ + G⁰ with v from ``acceleration(e, ė, q̈_d)``; no state."""

    class Constant(ComputedTorqueComparator):
        surface = "sigma"

        @staticmethod
        def acceleration(e, de, ddq_d, gains):
            return gains * e + ddq_d, e + de

    scenario = resolve_scenario("paper-2dof-tuned")
    nominal = nominal_arm(scenario)
    ctrl = Constant(nominal, nominal.tau_max, gains=-4.0, name="constant")
    q, dq = np.array([[0.3, -0.1]]), np.array([[0.2, 0.5]])
    tau, state_dot, diag = ctrl.law(0.0, q, dq, REF, np.zeros((1, 0)))
    v = -4.0 * (q - REF.q_d) + REF.ddq_d
    np.testing.assert_allclose(tau, np.einsum("bij,bj->bi", nominal.mass_matrix(q), v) + nominal.bias(q, dq))
    np.testing.assert_allclose(diag["sigma"], (q - REF.q_d) + (dq - REF.dq_d))
    assert state_dot.shape == (1, 0) and ctrl.n_states == 0
