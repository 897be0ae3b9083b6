"""Tests of pptnc_proof.dynamics.plant: a scenario resolved once, the event rule, F(Z) along a run."""

import dataclasses

import numpy as np
import pytest

from pptnc_proof.dynamics.plant import (ResolvedScenario, arm_at_steps, build_plant, constants_for_scenario,
                                        event_steps, loop_gain, plant_terms, resolve, scenario_bounds,
                                        scenario_d_bar, scenario_reference, scenario_tau_max, unknown_function,
                                        unknown_function_along)
from pptnc_proof.dynamics.simulate import simulate
from pptnc_proof.errors import ConditionViolation, InputError
from pptnc_proof.input.params import BoundsSpec, DisturbanceSpec
from pptnc_proof.input.scenarios import list_scenarios, resolve_scenario, unavailable_reason
from pptnc_proof.theory.theorem import theorem_constants

BUNDLED = [pytest.param(name, marks=pytest.mark.skipif(bool(unavailable_reason(name)), reason="optional extra [robots] "
                                                       "not installed")) for name, _ in list_scenarios()]


@pytest.mark.parametrize("name", BUNDLED)
def test_torque_limits_without_an_arm_equal_the_built_arm(name):
    """``scenario_tau_max`` (no arm built) equals the limits of the arm the simulator builds."""
    scenario = resolve_scenario(name)
    arm, _ = build_plant(scenario)
    np.testing.assert_array_equal(np.asarray(scenario_tau_max(scenario)), np.asarray(arm.tau_max, dtype=float))


def test_resolved_scenario_carries_everything_once():
    """Arm, events, n, τ_max, s, reference and the start come from one resolution."""
    scenario = resolve_scenario("paper-2dof-load")
    plant = resolve(scenario)
    assert isinstance(plant, ResolvedScenario) and resolve(plant) is plant
    assert plant.n == 2 and plant.name == scenario.name and len(plant.events) == len(scenario.arm.events) >= 1
    assert [a.n for a in plant.arms()] == [2] * (1 + len(plant.events))
    np.testing.assert_array_equal(plant.tau_max, np.asarray(plant.arm.tau_max, dtype=float))
    assert plant.s == theorem_constants(scenario.controller).s == loop_gain(scenario.controller)
    assert plant.reference is scenario_reference(scenario, 2)  # memoised
    q0, dq0 = plant.initial()
    np.testing.assert_array_equal(q0, np.atleast_2d(scenario.initial.q))
    q0[0, 0] = 99.0  # a copy
    assert plant.q0[0, 0] != 99.0
    assert plant.box_q == scenario.initial.box_q and plant.box_dq == scenario.initial.box_dq
    assert plant.pptnc_controller().s == plant.s


def test_s_is_resolved_only_when_read():
    """A scenario whose γ is undefined (ρ out of range) still resolves; reading ``s`` says why it fails."""
    scenario = resolve_scenario("paper-2dof-tuned")
    bad = dataclasses.replace(scenario, controller=dataclasses.replace(scenario.controller, rho=0.9))
    plant = resolve(bad)
    assert plant.n == 2
    with pytest.raises(ConditionViolation):
        plant.s


def test_resolve_without_arm_is_an_input_error():
    """No ``[arm]``: nothing to resolve, exit-2 kind of error."""
    scenario = dataclasses.replace(resolve_scenario("paper-2dof-tuned"), arm=None)
    with pytest.raises(InputError):
        resolve(scenario)
    assert scenario_tau_max(scenario) is None


def test_stated_disturbance_bound_precedence():
    """``[bounds] d_bar`` wins over ``[disturbance] d_bar``; neither means None (d̄ = 0)."""
    base = resolve_scenario("paper-2dof-tuned")
    none = dataclasses.replace(base, bounds=BoundsSpec(), disturbance=DisturbanceSpec())
    assert scenario_d_bar(none) is None
    dist = dataclasses.replace(none, disturbance=DisturbanceSpec(tau_d=("0", "0"), d_bar=(1.5, 2.5)))
    assert scenario_d_bar(dist) == (1.5, 2.5)
    both = dataclasses.replace(dist, bounds=BoundsSpec(d_bar=0.7))
    assert scenario_d_bar(both) == 0.7
    assert scenario_bounds(both)["d_bar"] == 0.7 and scenario_bounds(both)["tau_max"] == (300.0, 300.0)
    k = constants_for_scenario(dataclasses.replace(both, bounds=BoundsSpec(d_bar=0.7, sigma=0.5, delta=0.1)))
    assert k.d_bar == 0.7 and k.Lambda2 is not None


@pytest.mark.parametrize("dt", [0.005, 0.002, 1e-3, 0.0049])
def test_event_step_is_the_first_midpoint_after_the_event(dt):
    """Both sides of the threshold: step k uses the event's arm iff (k + ½)·dt > t_e (the simulator's rule)."""
    rng = np.random.default_rng(3)
    times = np.concatenate([rng.uniform(0, 10, 200), np.arange(0, 50) * dt, (np.arange(0, 50) + 0.5) * dt,
                            [-1.0, 0.0]])
    for t_e in times:
        (k,) = event_steps([(float(t_e), None)], dt)
        assert (k + 0.5) * dt > t_e
        assert k == 0 or (k - 0.5) * dt <= t_e


def test_arm_at_steps_partitions_and_switches_like_the_simulator():
    """The masks partition the steps; the load run's recorded q̈ is the forward dynamics of the arm in force."""
    scenario = resolve_scenario("paper-2dof-load").with_simulation(duration=6.0)
    plant = resolve(scenario)
    record = simulate(plant, keep=("q", "dq", "ddq", "tau_sat", "tau_d"))
    segments = arm_at_steps(plant.arm, plant.events, record.t, record.dt)
    masks = np.array([m for m, _ in segments])
    assert (masks.sum(axis=0) == 1).all() and masks[1].any() and masks[0].any()
    switch = int(np.argmax(masks[1]))
    assert switch == event_steps(plant.events, record.dt)[0]
    for mask, arm in segments:
        k = np.flatnonzero(mask)[[0, -1]]
        expected = arm.forward_dynamics(record.q[k, 0], record.dq[k, 0], record.tau_sat[k, 0] - record.tau_d[k, 0])
        np.testing.assert_allclose(record.ddq[k, 0], expected, rtol=1e-12)
    wrong = arm_at_steps(plant.arm, (), record.t, record.dt)[0][1]  # ignoring the event changes q̈ after it
    after = np.arange(switch, switch + 3)
    other = wrong.forward_dynamics(record.q[after, 0], record.dq[after, 0],
                                   record.tau_sat[after, 0] - record.tau_d[after, 0])
    assert not np.allclose(other, record.ddq[after, 0], rtol=1e-6)


def test_unknown_function_is_29_and_figures_use_it():
    """F = f − ÿ_d − ξ̇1 + e1 (29), f of (24) reproducing q̈; the figure's F is the same function."""
    from pptnc_proof.presentation.figures import true_F

    scenario = resolve_scenario("paper-2dof-load").with_simulation(duration=6.0)
    plant = resolve(scenario)
    record = simulate(plant)
    F, f, b = unknown_function_along(record, plant.arm, plant.events)
    rebuilt = f + b * record.tau_sat[:, 0] - b * record.tau_d[:, 0]
    np.testing.assert_allclose(rebuilt, record.ddq[:, 0], rtol=1e-9, atol=1e-9)
    np.testing.assert_array_equal(F, unknown_function(f, record.ddq_d[:, 0], record.xi1_dot[:, 0], record.e1[:, 0]))
    np.testing.assert_array_equal(true_F(record, plant.arm, plant.events), F)
    f0, b0 = plant_terms(plant.arm, record.q[:3, 0], record.dq[:3, 0], record.ddq[:3, 0])
    np.testing.assert_array_equal(f0, f[:3])
    assert unknown_function(np.array(1.0), np.array(2.0), np.array(3.0), np.array(5.0)) == 1.0  # 1 − 2 − 3 + 5


def test_simulating_a_resolved_scenario_is_simulating_the_file():
    """``simulate(resolve(s))`` and ``simulate(s)`` give bit-identical records."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.3)
    a, b = simulate(scenario), simulate(resolve(scenario))
    for key in ("q", "dq", "tau", "sigma_hat", "eta", "xi1_dot"):
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key), err_msg=key)


def test_scenario_arm_is_the_base_arm():
    """``scenario_arm`` builds the arm at t = 0 (no event applied); a missing URDF is an input error."""
    from pptnc_proof.dynamics.plant import scenario_arm
    from pptnc_proof.input.params import ArmSpec

    load = resolve_scenario("paper-2dof-load")
    base, events = build_plant(load)
    assert scenario_arm(load).parameters == base.parameters != events[0][1].parameters
    missing = dataclasses.replace(load, arm=ArmSpec(urdf="/nonexistent/none.urdf", tau_max=(1.0, 1.0)))
    with pytest.raises(InputError):
        scenario_arm(missing)
