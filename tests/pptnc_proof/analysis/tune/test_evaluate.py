"""Population scoring: one vectorised run, each candidate's numbers those of its own simulations."""

import numpy as np
import pytest

from pptnc_proof.analysis.tune.evaluate import (DIVERGED, SCORE_COLUMNS, LocalEvaluator, objective,
                                                score_population, start_set)
from pptnc_proof.dynamics.plant import resolve
from pptnc_proof.dynamics.simulate import simulate
from pptnc_proof.errors import DivergenceError
from pptnc_proof.input.scenarios import resolve_scenario


def _scenario():
    """A short run: Tc = 1 s, 1.5 s simulated (the law with s = gamma/1 s), the held scheme (the cheapest)."""
    return resolve_scenario("paper-2dof-tuned").with_controller(Tc=1.0).with_simulation(duration=1.5,
                                                                                        eta_update="held")


def test_start_set_is_the_nominal_start_and_sobol_points_in_the_box():
    """Row 0 is [initial]; the others lie in q_d(0) ± box_q, dq_d(0) ± box_dq; the same seed, the same set."""
    plant = resolve(_scenario())
    starts = start_set(plant, 8, 3)
    assert starts.size == 9 and np.array_equal(starts.q0[0], plant.q0[0]) and np.array_equal(starts.dq0[0],
                                                                                             plant.dq0[0])
    ref = plant.reference.sample(np.zeros(1))
    assert (np.abs(starts.q0[1:] - ref.q_d[0]) <= plant.box_q).all()
    assert (np.abs(starts.dq0[1:] - ref.dq_d[0]) <= plant.box_dq).all()
    again, other = start_set(plant, 8, 3), start_set(plant, 8, 4)
    assert again.digest() == starts.digest() != other.digest()
    assert start_set(plant, 0).size == 1


@pytest.mark.slow
def test_population_scores_equal_each_design_simulated_alone():
    """Worst error after the target's time, after Tc and saturated fraction per candidate, from its own runs."""
    scenario = _scenario()
    plant = resolve(scenario)
    starts = start_set(plant, 2, 0)
    designs = [dict(k1=0.3, k2=5.0, l2=0.01), dict(k1=0.5, k2=2.0, l2=0.05)]
    values = {"k1": np.array([[d["k1"]] * 2 for d in designs]), "k2": np.array([[d["k2"]] * 2 for d in designs]),
              "l2": np.array([d["l2"] for d in designs])}
    scores = score_population(plant, values, starts, 0.5, 0.01)
    for p, design in enumerate(designs):
        from dataclasses import replace

        alone = replace(plant, scenario=scenario.with_controller(**design))  # the same arm and reference
        record = simulate(alone, batch_initial=(starts.q0, starts.dq0), keep=("e1", "tau"))
        e = np.abs(record.e1)
        assert scores["error"][p] == np.max(e[record.t >= 0.5])
        assert scores["error_Tc"][p] == np.max(e[record.t >= 1.0])
        assert scores["error_nominal"][p] == np.max(e[record.t >= 0.5][:, 0])
        saturated = (np.abs(record.tau) >= plant.tau_max).any(axis=2).mean(axis=0)
        assert scores["saturated"][p] == saturated.max() and scores["diverged"][p] == 0
    split = LocalEvaluator(plant, chunk_size=1)(values, starts, 0.5, 0.01)  # one candidate per simulation
    for key in SCORE_COLUMNS:
        np.testing.assert_array_equal(split[key], scores[key])
    for key, value in scores["per_start"].items():
        np.testing.assert_array_equal(split["per_start"][key], value)
    assert scores["per_start"]["error"].shape == (2, starts.size)
    assert np.array_equal(scores["per_start"]["error"].max(axis=1), scores["error"])


@pytest.mark.slow
def test_a_diverging_candidate_scores_as_diverged_and_the_others_are_untouched():
    """The explicit scheme with the published gains diverges; the tame candidate keeps its own numbers."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(eta_update="explicit", duration=4.2)
    plant = resolve(scenario)
    starts = start_set(plant, 0)
    values = {"k1": np.array([[0.2, 0.2], [20.0, 20.0]]), "k2": np.array([[1.0, 1.0], [15.0, 15.0]])}
    scores = score_population(plant, values, starts, 4.0, 0.01)
    assert scores["diverged"].tolist() == [0.0, 1.0] and np.isinf(scores["error"][1])
    alone = simulate(scenario.with_controller(k1=0.2, k2=1.0), keep=("e1",))
    assert scores["error"][0] == np.max(np.abs(alone.e1[alone.t >= 4.0]))
    with pytest.raises(DivergenceError):
        simulate(scenario.with_controller(k1=20.0, k2=15.0), keep=("e1",))
    value = objective(scores, starts=1)
    assert value[1] == DIVERGED + 1.0 and value[0] < 0


def test_objective_orders_error_saturation_and_divergence():
    """Smaller error is better; saturation costs; any diverged start is worse than every finite error."""
    scores = {"error": np.array([1e-3, 1e-3, 1e-4, np.inf, 1e3]), "saturated": np.array([0.0, 0.5, 0.0, 1.0, 0.0]),
              "diverged": np.array([0, 0, 0, 2, 0.0])}
    value = objective(scores, starts=4)
    assert value[2] < value[0] < value[1] < value[4] < value[3]
    assert value[0] == pytest.approx(-3.0) and value[3] == DIVERGED + 0.5
