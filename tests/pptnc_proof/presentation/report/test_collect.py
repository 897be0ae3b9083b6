"""A report variant's computations are the toolkit's own: the nominal run's metrics and figures, a divergence
turned into one sentence, the checker's suggestion only for a failing file, certificates only when defined."""

import numpy as np
import pytest

from pptnc_proof.dynamics.metrics import metrics
from pptnc_proof.dynamics.simulate import simulate
from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.presentation.report.collect import run_check, run_simulation, run_suggest


def test_run_simulation_reports_the_simulators_metrics_and_figures():
    """Metrics are metrics(simulate(scenario)) exactly; the figures are the run's, without the ‖Ψ‖ one; no failure."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.2)
    got, figures, failure = run_simulation(scenario)
    assert got == metrics(simulate(scenario)) and failure is None
    assert {"tracking", "errors", "torques", "sigma_hat", "network"} <= set(figures) and "psi_norm" not in figures
    assert "end_effector" not in figures  # two joints: no end-effector figure


def test_a_divergence_becomes_one_sentence_with_time_and_joint():
    """The published gains in continuous form diverge at once: the failure names the time and the joint,
    and what was recorded before it is still measured (or nothing when fewer than two samples exist)."""
    scenario = resolve_scenario("paper-2dof").with_simulation(mode="continuous", duration=0.5)
    got, figures, failure = run_simulation(scenario)
    assert failure.startswith("The nominal simulation diverged at t = ") and " on joint " in failure
    assert "\n" not in failure
    assert (got is None and figures == {}) or len(got) == 2


def test_suggestion_only_for_a_failing_file(monkeypatch):
    """A check whose every level holds gives no suggestion (None); a failing one gives the suggester's notes as
    comments and the changed [controller] keys as TOML (4 significant digits, the old value beside it); no change
    or a refusal say so. The suggester itself (seconds, through the checker) is tested in test_suggest and
    stubbed here."""
    import tomllib
    from types import SimpleNamespace

    import pptnc_proof.analysis.suggest as suggest
    from pptnc_proof.errors import InputError

    scenario = resolve_scenario("paper-2dof")
    proposal = SimpleNamespace(notes=["lower k1"], changes={"k1": (20.0, 0.463219), "k2": ([15.0, 15.0], [1.76, 1.75])})
    monkeypatch.setattr(suggest, "suggest_parameters", lambda sc: proposal)
    assert run_suggest(scenario, {"passed": True}) is None
    text = run_suggest(scenario, {"passed": False})
    assert text.startswith("# lower k1\n[controller]  # only the changed keys\n")
    assert "k1 = 0.4632  # was 20\n" in text and "k2 = [1.76, 1.75]  # was [15, 15]\n" in text
    body = text.split("[controller]", 1)[1].split("\n", 1)[1]
    assert tomllib.loads(body) == {"k1": 0.4632, "k2": [1.76, 1.75]}
    monkeypatch.setattr(suggest, "suggest_parameters", lambda sc: SimpleNamespace(notes=["nothing"], changes={}))
    assert run_suggest(scenario, {"passed": False}) is None

    def refuse(sc):
        raise InputError("no arm")

    monkeypatch.setattr(suggest, "suggest_parameters", refuse)
    assert run_suggest(scenario, {"passed": False}) == "# no suggestion: no arm"


def test_certificate_is_none_when_gamma_is_undefined(monkeypatch):
    """run_check returns the checker's JSON object as it is, and the arb certificate: None with ρ too large
    (β ≤ 0), not a made-up ball; for a valid file a narrow ball around γ (the float γ is within a few ulps of it:
    it is an evaluation, the ball encloses the exact value). The checker itself (seconds, with its falsification
    runs) is tested in tests/pptnc_proof/analysis/checker/ and stubbed here."""
    import pptnc_proof.analysis.checker as checker
    from pptnc_proof.theory.theorem import theorem_constants

    class Report:
        def __init__(self, scenario):
            self.scenario = scenario

        def as_dict(self):
            return {"scenario": self.scenario.name, "passed": None}

    monkeypatch.setattr(checker, "check", Report)
    report, cert = run_check(resolve_scenario("paper-2dof").with_controller(rho=0.6))
    assert cert is None and report == {"scenario": "paper-2dof", "passed": None}
    _, cert = run_check(resolve_scenario("paper-2dof"))
    gamma = theorem_constants(resolve_scenario("paper-2dof").controller).gamma
    assert cert["gamma"]["lower"] <= gamma * (1 + 1e-14) and gamma * (1 - 1e-14) <= cert["gamma"]["upper"]
    assert cert["gamma"]["upper"] - cert["gamma"]["lower"] < 1e-12 * gamma
    assert np.isfinite(cert["guaranteed_settling_time"]["mid"])


@pytest.mark.slow
def test_experiment_study_is_the_simulators_error_in_degrees():
    """At 5 ms over 6.5 s: both designs, each file's own scheme; the error is max |e1| over t >= 6 s and the joints of
    a direct pp.simulate of the same file at the same period, in degrees; the worst joint and its saturated fraction
    are the record's; the target flag is "below 0.2 degrees" (the published gains miss it, the tuned ones meet it);
    Theorem 1's bound is pp.theorem_constants' (above T_c with r2 = 2, below with r2 = 0.79); the dict is JSON."""
    import json
    import math

    import pptnc_proof as pp
    from pptnc_proof.presentation.report.collect import run_experiment_study

    study = run_experiment_study(periods=(0.005,), duration=6.5)
    assert json.loads(json.dumps(study, allow_nan=False)) == study
    assert [d["scenario"] for d in study["designs"]] == ["paper-experiment", "paper-experiment-tuned"]
    assert (study["target_deg"], study["after_s"], study["periods_s"]) == (0.2, 6.0, [0.005])
    flags = []
    for design in study["designs"]:
        (run,) = design["runs"]
        scenario = pp.load_scenario(design["scenario"])
        assert design["scheme"] == scenario.simulation.scheme
        record = pp.simulate(scenario, dt=0.005, duration=6.5)
        per_joint = np.max(np.abs(record.e1[record.t >= 6.0, 0, :]), axis=0)
        worst = int(np.argmax(per_joint))
        assert run["max_abs_error_after_rad"] == float(per_joint[worst])
        assert run["max_abs_error_after_deg"] == pytest.approx(float(per_joint[worst]) * 180.0 / math.pi, rel=1e-12)
        assert run["per_joint_deg"] == pytest.approx(np.degrees(per_joint).tolist(), rel=1e-12)
        assert run["worst_joint"] == worst + 1 and run["failure"] is None
        assert run["saturated_fraction"] == metrics(record)[worst]["saturated_fraction"]
        assert run["meets_target"] is (run["max_abs_error_after_deg"] < 0.2)
        assert run["system"] == record.system == f"the 5 ms implementation, scheme {scenario.simulation.scheme}"
        constants = pp.theorem_constants(scenario)
        assert design["guaranteed_settling_time"] == pytest.approx(constants.guaranteed_settling_time, rel=1e-12)
        assert design["bound_within_Tc"] is (constants.guaranteed_settling_time <= scenario.controller.Tc)
        assert run["s2_loop_gain"] > 0 and run["practical"] in ("hold", "violated", "not covered")
        flags.append((run["meets_target"], design["bound_within_Tc"]))
    assert flags == [(False, False), (True, True)]
