"""The nominal model of the model-based comparators and the computed torque."""

import numpy as np
import pytest

from pptnc_proof.dynamics.comparators.nominal import (NOMINAL_MASS_FACTOR, computed_torque, nominal_arm, scenario_arm,
                                                      scenario_tau_max)
from pptnc_proof.input.scenarios import resolve_scenario


def test_two_link_nominal_model_is_the_papers_not_the_simulated_arm():
    """Two-link scenarios: l⁰ = (0.9, 0.9), m⁰ = (0.6, 1.8), I⁰ = (5, 5) (Sect. 4.1), different from the true arm."""
    scenario = resolve_scenario("paper-2dof-tuned")
    nominal, true = nominal_arm(scenario), scenario_arm(scenario)
    assert nominal.parameters.lengths == (0.9, 0.9) and nominal.parameters.masses == (0.6, 1.8)
    assert true.parameters.masses == (0.5, 1.5)
    q = np.array([[0.3, -0.7]])
    assert not np.allclose(nominal.mass_matrix(q), true.mass_matrix(q))


def test_other_arms_scale_every_mass_by_the_factor():
    """Arms other than the two-link one: the same arm with each body mass × 1.2."""
    scenario = resolve_scenario("paper-9dof")
    nominal, true = nominal_arm(scenario), scenario_arm(scenario)
    np.testing.assert_allclose(nominal.masses, NOMINAL_MASS_FACTOR * np.asarray(true.masses))
    assert NOMINAL_MASS_FACTOR == 1.2


def test_scenario_tau_max_is_the_files_limits():
    """The torque limits are the file's [arm] tau_max, joint by joint."""
    limits = scenario_tau_max(resolve_scenario("paper-9dof"))
    assert limits.shape == (9,) and np.all(limits > 0)
    np.testing.assert_array_equal(scenario_tau_max(resolve_scenario("paper-2dof-tuned")), [300.0, 300.0])


def test_computed_torque_inverts_the_forward_dynamics():
    """τ = M⁰ v + C⁰q̇ + G⁰ makes the nominal arm accelerate by exactly v (M q̈ + bias = τ)."""
    arm = nominal_arm(resolve_scenario("paper-2dof-tuned"))
    rng = np.random.default_rng(3)
    q, dq, v = rng.normal(size=(3, 5, 2))
    tau = computed_torque(arm, q, dq, v)
    np.testing.assert_allclose(arm.forward_dynamics(q, dq, tau), v, rtol=1e-10, atol=1e-10)
    assert tau.shape == (5, 2)
    with pytest.raises(AssertionError):  # not the same as the true arm's inverse dynamics
        np.testing.assert_allclose(scenario_arm(resolve_scenario("paper-2dof-tuned")).forward_dynamics(q, dq, tau), v,
                                   rtol=1e-6)
