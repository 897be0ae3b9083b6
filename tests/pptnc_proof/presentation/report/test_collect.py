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
