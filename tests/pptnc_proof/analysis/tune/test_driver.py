"""A small tuning run end to end: the returned design is at least as good as the start and passes the checker."""

import pytest

from pptnc_proof.analysis.checker import check
from pptnc_proof.analysis.tune.driver import prepare, tune
from pptnc_proof.analysis.tune.target import parse_target
from pptnc_proof.input.scenarios import resolve_scenario, scenario_path


def _setup(name, budget, **options):
    """A short, cheap version of a bundled file: 5 s simulated, the held scheme, 2 box starts."""
    scenario = resolve_scenario(name).with_simulation(duration=5.0, eta_update="held")
    return prepare(scenario, parse_target("max-error-after-Tc=0.002"), budget=budget, starts=2, popsize=8,
                   held_out=2, source_text=scenario_path(name).read_text(encoding="utf-8"), **options)


@pytest.mark.slow
def test_from_the_published_gains_the_result_is_admissible_and_checked_by_the_ladder():
    """paper-2dof's own gains fail the sampling floor; the tuned file passes the hypotheses and practical levels.

    With 24 candidates and 2 box starts the design need not settle from the whole box: the checker's
    empirical level then says so, and the tuner reports it as not passing (never as valid).
    """
    result = tune(_setup("paper-2dof", 24))
    start = result.start_scores()
    assert not start["admissible"] and "sampling-floor" in start["rejected_by"]
    chosen = result.result
    assert chosen is not None and chosen.screen.admissible
    assert result.run.history["objective"][chosen.row] < start["objective"]
    report = check(chosen.scenario, simulate=False)  # the written file, read back
    assert report.level("hypotheses").status == "hold" and report.level("practical").status == "hold"
    levels = {level["name"]: level for level in chosen.check["levels"]}
    assert levels["empirical"]["ran"] and chosen.passed == (not levels["empirical"]["fails"])
    assert chosen.ok == (chosen.passed and chosen.target_met)
    assert chosen.scenario.simulation.eta_update == "held" and chosen.scenario.name == "paper-2dof-tuned"
    assert result.front and all(result.run.history["admissible"][i] for i in result.front)


@pytest.mark.slow
def test_the_returned_design_is_at_least_as_good_as_the_start():
    """From paper-2dof-tuned (admissible) the chosen design's objective is not worse than the file's."""
    result = tune(_setup("paper-2dof-tuned", 16))
    h, chosen = result.run.history, result.result
    assert h["admissible"][0] and h["simulated"][0]
    assert h["objective"][chosen.row] <= h["objective"][0]
    assert chosen.scores["error"] == pytest.approx(h["error"][chosen.row], rel=0.2)  # rounded to 4 digits
    assert chosen.target_met == (chosen.scores["error"] <= 0.002)


@pytest.mark.slow
def test_a_second_round_learns_the_held_out_counterexamples():
    """When the chosen design fails from held-out starts, those starts join the set and round 2 runs from them."""
    setup = _setup("paper-2dof", 16)
    setup.held_out = setup.held_out.__class__(*_wide_held_out(setup))
    result = tune(setup, rounds=2, candidates=1)
    first = result.rounds[0]
    assert first["starts"] == setup.starts.size and first["added"] == 0
    if first["passed"]:
        assert len(result.rounds) == 1
        return
    assert len(result.rounds) == 2 and result.rounds[1]["added"] >= 1
    assert result.rounds[1]["starts"] == setup.starts.size + result.rounds[1]["added"]
    rounds = result.run.history["round"]
    assert rounds[0] == 0 and rounds[-1] == 1 and sum(result.run.history["simulated"]) == 32
    assert all(rounds[i] == 1 for i in result.front)   # the front is judged on the last round's starts


def _wide_held_out(setup):
    """The setup's held-out set with 6 box starts instead of 2 (more chances to find a failing start)."""
    from pptnc_proof.analysis.tune.evaluate import start_set

    held = start_set(setup.plant, 6, setup.spec.seed + 1)
    return held.q0, held.dq0, held.count, held.seed
