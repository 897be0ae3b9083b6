"""Level 4 (empirical): falsification finds what fails, says what it simulated, and never calls itself a proof."""

import math
import tomllib
from dataclasses import fields, replace

import numpy as np
import pytest

from pptnc_proof.analysis.checker import (Budget, check, empirical, falsify, scenario_document, system_description,
                                          to_toml)
from pptnc_proof.dynamics.simulate import simulate
from pptnc_proof.errors import InputError
from pptnc_proof.input.params import parse_scenario
from pptnc_proof.input.scenarios import list_scenarios, resolve_scenario, unavailable_reason

SMALL = Budget(samples=4, population=5, generations=1, seconds=None)


@pytest.fixture(scope="module")
def tuned():
    return resolve_scenario("paper-2dof-tuned")


def small_box(scenario, half=0.01):
    """The scenario with a tiny [initial] box around the reference start, run for 6 s (T_c = 4 s), held η update
    (the cheapest scheme; it settles from this box)."""
    return replace(scenario, initial=replace(scenario.initial, box_q=half, box_dq=half)).with_simulation(
        duration=6.0, eta_update="held")


def published():
    """paper-2dof (published gains), run for 5 s."""
    return resolve_scenario("paper-2dof").with_simulation(duration=5.0)


def test_published_gains_fail_at_the_nominal_start():
    """paper-2dof (k1 = 20 at 5 ms): the nominal start is a counterexample; no refinement is needed."""
    result = falsify(published(), 0.01, SMALL)
    bad = result.counterexamples()
    assert result.trials[0].stage == "nominal" and result.trials[0].fails(0.01)
    assert len(bad) == result.count == 5 and not result.refined
    level = empirical.empirical_level(result)
    assert level.status == "counterexample" and level.fails
    assert "proof" not in level.words.replace("not a proof", "")
    assert "5 ms implementation, scheme implicit" in level.words and "replay" in level.words


def test_counterexample_toml_replays():
    """The written TOML parses, starts at the counterexample's state, and its own simulation fails again."""
    result = falsify(published(), 0.01, SMALL, replay=False)
    text = result.counterexample_tomls[0]
    replayed = parse_scenario(tomllib.loads(text), name="replay")
    worst = result.counterexamples()[0]
    assert np.allclose(replayed.initial.q, worst.q0) and np.allclose(replayed.initial.dq, worst.dq0)
    record = simulate(replayed, keep=("e1",))
    late = record.t >= replayed.controller.Tc
    assert np.max(np.abs(record.e1[late])) == pytest.approx(worst.error_after_Tc, rel=1e-9)


@pytest.mark.slow
def test_a_settling_design_has_no_counterexample_and_is_not_called_a_proof(tuned):
    """The tuned gains from a tiny box: no counterexample in N trajectories (not a proof), refinement ran."""
    result = falsify(small_box(tuned), 0.01, Budget(samples=8, population=5, generations=1, seconds=None))
    assert result.counterexamples() == [] and result.refined
    assert result.count == 1 + 8 + 1 + 5  # nominal (outside the tiny box), Sobol, one Latin-hypercube pad, 1 generation
    level = empirical.empirical_level(result)
    assert level.status == "no counterexample" and not level.fails
    assert level.words.startswith(f"no counterexample in {result.count} trajectories (not a proof)")
    assert "simulated, not proved" in level.evidence and "differential-evolution" in level.evidence


@pytest.mark.slow
def test_the_tolerance_decides(tuned):
    """The same runs fail tol = 1e-4 (errors ~6e-4 rad after T_c) and pass tol = 0.01: both sides of tol."""
    loose = falsify(small_box(tuned), 0.01, replace(SMALL, generations=0))
    tight = falsify(small_box(tuned), 1e-4, replace(SMALL, generations=0))
    assert not loose.counterexamples() and len(tight.counterexamples()) == tight.count


def test_divergence_is_a_counterexample():
    """The continuous form of the published gains diverges at once: each start is a diverged counterexample."""
    scenario = resolve_scenario("paper-2dof").with_simulation(mode="continuous", dt=0.001)
    result = falsify(scenario, 0.01, replace(SMALL, samples=2), replay=False)
    assert all(t.diverged and t.fails(0.01) for t in result.trials)
    assert "diverges at t =" in empirical.empirical_level(result).words
    assert "the law integrated by RK4 at h = 0.001 s" in result.system


def test_duration_not_beyond_tc_is_input_error(tuned):
    """A run no longer than T_c cannot test settling by T_c: an input error naming [simulation] duration."""
    with pytest.raises(InputError, match=r"\[simulation\] duration = 4 s does not exceed Tc = 4 s"):
        falsify(tuned.with_simulation(duration=4.0), 0.01, SMALL)


def test_refinement_finds_what_the_sample_misses(tuned, monkeypatch):
    """Teeth of the search: with a synthetic simulator failing only near one corner of the box, the Sobol
    sample (4 points) misses it and differential evolution finds it."""
    corner = None

    def fake(scenario, q0, dq0, tol, stage, controller=None):
        x = np.hstack([q0, dq0])
        error = 0.02 * np.exp(-np.sum(((x - corner) / 0.5) ** 2, axis=1))  # > tol only near the corner
        return [empirical.Trial(q0=q0[b], dq0=dq0[b], stage=stage, error_after_Tc=float(error[b]),
                                settling_time=0.0, saturated_fraction=0.0) for b in range(x.shape[0])]

    lo, hi = empirical.box_bounds(tuned, 2)
    corner = hi.copy()
    monkeypatch.setattr(empirical, "simulate_starts", fake)
    result = falsify(tuned, 0.01, Budget(samples=4, population=8, generations=30, seconds=None))
    sampled = [t for t in result.trials if t.stage in ("nominal", "sobol")]
    assert not any(t.fails(0.01) for t in sampled)
    found = result.counterexamples()
    assert found and found[0].stage == "evolution"
    none = falsify(tuned, 0.01, Budget(samples=4, population=8, generations=0, seconds=None))
    assert not none.counterexamples()  # without refinement the miss stands


def test_system_description_names_the_scheme(tuned):
    """The simulated system is named: control period, hold, update, sub-steps (and a scheme when the file has one)."""
    text = system_description(tuned.with_simulation(eta_update="held"))
    assert text == "the 5 ms implementation, scheme held"
    assert system_description(tuned.with_simulation(eta_update="implicit")) == "the 5 ms implementation, scheme implicit"
    assert "not checked for convergence" in system_description(tuned.with_simulation(mode="continuous"))


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.skipif(bool(unavailable_reason(n)), reason="optional "
                                                 "extra [robots] not installed")) for n, _ in list_scenarios()])
def test_scenario_document_round_trips(name):
    """Every bundled scenario written as TOML reads back to the same validated scenario."""
    scenario = resolve_scenario(name)
    back = parse_scenario(tomllib.loads(to_toml(scenario_document(scenario))), name=scenario.name)
    for f in fields(scenario):
        if f.name not in ("source", "sha256"):
            assert getattr(back, f.name) == getattr(scenario, f.name), f.name


def test_to_toml_escapes_and_rejects_non_finite():
    """Strings with quotes, backslashes and newlines survive; inf cannot be written."""
    doc = {"name": 'a "b" \\ c\nd', "t": {"x": [1.5, 2], "y": True}}
    assert tomllib.loads(to_toml(doc)) == doc
    with pytest.raises(ValueError):
        to_toml({"x": math.inf})


@pytest.mark.slow
def test_check_runs_the_empirical_level_by_default(tuned):
    """check() simulates unless told not to; --no-simulate says "not simulated"."""
    off = check(tuned, simulate=False).level("empirical")
    assert off.status == "not simulated" and not off.ran and off.words.startswith("not simulated")
    on = check(small_box(tuned), budget=replace(SMALL, generations=0)).level("empirical")
    assert on.ran and on.status == "no counterexample"


@pytest.mark.slow
def test_time_budget_stops_the_refinement(tuned):
    """With a time budget already spent by the sample, the refinement does not run, and the evidence says why."""
    result = falsify(small_box(tuned), 0.01, Budget(samples=4, population=5, generations=3, seconds=1e-9))
    assert not result.refined and "budget" in result.refinement
    assert "took more than" in empirical.empirical_level(result).evidence


def test_replay_names_the_system_that_failed(monkeypatch):
    """--replay: a counterexample the law's converged reference settles from is a discretization counterexample
    of the named implementation (with the period where it disappears), not one of Theorem 1; one it does not
    settle from is the law's; a reference that did not converge is 'cannot tell'."""
    import types

    import pptnc_proof.analysis.fidelity as fidelity

    def fake_attribute(scenario, starts, tol, max_seconds):
        reference = types.SimpleNamespace(system="the law (continuous, converged at h = 0.000156 s)")
        return types.SimpleNamespace(verdicts=["discretization", "law", "cannot tell"], reference=reference,
                                     fixed_at={0: 0.002})

    monkeypatch.setattr(fidelity, "attribute", fake_attribute)
    scenario = resolve_scenario("paper-2dof")
    trials = [empirical.Trial(q0=np.zeros(2), dq0=np.zeros(2), stage="sobol", error_after_Tc=1.0, settling_time=np.inf,
                              saturated_fraction=1.0) for _ in range(3)]
    status = empirical.replay_status(scenario, trials, 0.01, run=True)
    assert status["status"] == "replayed" and status["verdicts"] == ["discretization", "law", "cannot tell"]
    message = status["message"]
    assert "1 discretization counterexample(s): the 5 ms implementation, scheme implicit fails where the law" in message
    assert "disappears at 2 ms" in message and "not counterexamples to Theorem 1" in message
    assert "1 counterexample(s) of the law itself" in message and "1 cannot tell" in message
    assert empirical.replay_status(scenario, trials, 0.01, run=False)["status"] == "not run"
    assert empirical.replay_status.__defaults__[1] is True  # the replay runs by default
    assert empirical.replay_status(scenario, [], 0.01)["status"] == "not needed"


def test_all_discretization_counterexamples_say_so_in_the_level(monkeypatch):
    """When every replayed counterexample is the discretization's, the level's words say "not of the law"."""
    result = falsify(published(), 0.01, replace(SMALL, samples=2, generations=0), replay=False)
    replay = {"status": "replayed", "message": "replayed: 1 discretization counterexample(s)",
              "verdicts": ["discretization"]}
    level = empirical.empirical_level(replace(result, replay=replay))
    assert level.fails and "not of the law" in level.words


def test_score_judges_every_sample_from_tc_and_every_joint():
    """score(): an error spike just after T_c counts (just before it does not); the worst joint decides the
    settling time; the saturated fraction counts samples with any joint at its limit."""
    t = np.linspace(0.0, 6.0, 601)
    e1 = np.zeros((601, 3, 2))
    e1[:, :, 0] = 1e-3
    e1[np.searchsorted(t, 4.3), 0, 1] = 0.05    # member 0: a spike 0.3 s after Tc on joint 2
    e1[np.searchsorted(t, 3.7), 1, 1] = 0.05    # member 1: the same spike 0.3 s before Tc
    e1[:200, 2, 0] = 0.5                        # member 2: joint 1 settles at t = 2
    tau = np.zeros((601, 3, 2))
    tau[:60, 2, 1] = 10.0
    after, settle, saturated = empirical.score(t, e1, tau, [10.0, 10.0], 4.0, 0.01)
    assert after[0] == 0.05 and after[1] == pytest.approx(1e-3) and after[2] == pytest.approx(1e-3)
    assert settle[0] == pytest.approx(t[np.searchsorted(t, 4.3) + 1]) and settle[2] == pytest.approx(2.0)
    assert saturated[2] == pytest.approx(60 / 601) and saturated[0] == 0.0


def test_stored_sobol_points_are_scipys_bit_for_bit():
    """The package's Sobol table holds exactly scipy's scrambled points for the default budget of 1 to 12
    joints (regenerate with ``write_sobol_table()`` if scipy's sequence ever changes)."""
    import json

    from pptnc_proof.paths import DATA_DIR

    stored = json.loads((DATA_DIR / empirical.SOBOL_TABLE).read_text())
    fresh = empirical.sobol_table()
    assert stored.keys() == fresh.keys() and len(stored) == len(empirical.SOBOL_TABLE_JOINTS)
    for key, points in fresh.items():
        assert np.array_equal(np.array(stored[key]), np.array(points)), key
    d2 = empirical.sobol_unit_points(4, 6, 0)
    assert d2.shape == (64, 4) and np.array_equal(d2, empirical._scipy_sobol(4, 6, 0))
    other = empirical.sobol_unit_points(4, 6, 7)  # not stored: computed by scipy, and not the seed-0 points
    assert np.array_equal(other, empirical._scipy_sobol(4, 6, 7)) and not np.array_equal(other, d2)


def test_the_default_sample_does_not_import_scipy_stats():
    """The empirical level's default sample reads the stored points: scipy.stats (about 0.4 s) stays unimported."""
    import subprocess
    import sys

    code = ("import sys, numpy as np; from pptnc_proof.analysis.checker.empirical import _sobol; "
            "p = _sobol(np.zeros(4), np.ones(4), 64, 0); print(p.shape, 'scipy.stats' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "(64, 4) False"


def test_a_chosen_chain_round_trips_as_toml(tmp_path):
    """[arm] joints and locked (an inline table) are written back, so a counterexample replays on the same chain."""
    from pathlib import Path

    from pptnc_proof.input.params import load_scenario

    urdf = Path(__file__).resolve().parents[3] / "corpus" / "quirk_gripper.urdf"
    text = (resolve_scenario("paper-2dof-tuned").source and
            Path(resolve_scenario("paper-2dof-tuned").source).read_text().split("[arm]")[0])
    path = tmp_path / "chain.toml"
    path.write_text(text + f'[arm]\nurdf = "{urdf}"\nlocked = {{finger_joint1 = 0.02, finger_joint2 = 0.0}}\n'
                    '\n[initial]\nq = [0.0, 0.1]\n')
    scenario = load_scenario(path)
    document = to_toml(scenario_document(scenario))
    assert 'locked = {"finger_joint1" = 0.02, "finger_joint2" = 0.0}' in document
    back = parse_scenario(tomllib.loads(document), name=scenario.name)
    assert back.arm == scenario.arm and back.n_joints == 2


def test_simulated_eta_is_recorded_per_start_and_maximised():
    """Each start records max |η| of its run (one short batch of the tuned two-link arm); the result's
    max_abs_eta is the largest over evaluated starts and ignores NaN (diverged or not recorded)."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.3)
    q0, dq0 = np.array([[0.0, 0.4], [0.3, 0.1]]), np.zeros((2, 2))
    trials = empirical.simulate_starts(scenario, q0, dq0, 0.01, "sobol")
    record = simulate(scenario, batch_initial=(q0, dq0), keep=("eta",))
    expected = np.max(np.abs(record.eta), axis=(0, 2))
    assert [t.max_abs_eta for t in trials] == pytest.approx(list(expected), rel=1e-12) and expected.min() > 0
    result = empirical.Falsification(trials=tuple(trials) + (replace(trials[0], max_abs_eta=math.nan),), tol=0.01,
                                     Tc=4.0, duration=0.3, system="x", budget=Budget(), refined=False)
    assert result.max_abs_eta == pytest.approx(expected.max(), rel=1e-12)
