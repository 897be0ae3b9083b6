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


def test_suggestion_only_for_a_failing_file():
    """A check whose every level holds gives no suggestion (None); a failing one gives TOML with the changed
    [controller] keys."""
    scenario = resolve_scenario("paper-2dof")
    assert run_suggest(scenario, {"passed": True}) is None
    text = run_suggest(scenario, {"passed": False})
    assert "[controller]  # only the changed keys" in text and "# was " in text
    import tomllib

    body = text.split("[controller]", 1)[1].split("\n", 1)[1]
    changed = tomllib.loads("\n".join(line.split("#")[0] for line in body.splitlines()))
    assert changed and all(isinstance(v, (float, int, list)) for v in changed.values())


def test_certificate_is_none_when_gamma_is_undefined():
    """With ρ too large (β ≤ 0) the arb certificate is None, not a made-up ball; a valid file gets a narrow ball
    around γ (the float γ is within a few ulps of it: it is an evaluation, the ball encloses the exact value)."""
    from pptnc_proof.theory.theorem import theorem_constants

    _, cert = run_check(resolve_scenario("paper-2dof").with_controller(rho=0.6))
    assert cert is None
    _, cert = run_check(resolve_scenario("paper-2dof"))
    gamma = theorem_constants(resolve_scenario("paper-2dof").controller).gamma
    assert cert["gamma"]["lower"] <= gamma * (1 + 1e-14) and gamma * (1 - 1e-14) <= cert["gamma"]["upper"]
    assert cert["gamma"]["upper"] - cert["gamma"]["lower"] < 1e-12 * gamma
    assert np.isfinite(cert["guaranteed_settling_time"]["mid"])
