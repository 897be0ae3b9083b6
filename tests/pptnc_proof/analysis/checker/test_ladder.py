"""check(): which levels run, in which order, and what a level that cannot run says."""

import pytest

from pptnc_proof.analysis.checker import LEVELS, check, scenario_document
from pptnc_proof.errors import InputError
from pptnc_proof.input.params import parse_scenario
from pptnc_proof.input.scenarios import resolve_scenario


@pytest.fixture(scope="module")
def tuned():
    return resolve_scenario("paper-2dof-tuned")


def test_levels_in_order_and_settings(tuned):
    """The ladder has the four levels in order; settings record tol, samples, seed, dt, mode and the budget."""
    report = check(tuned, simulate=False, tol=0.02, samples=200, seed=3)
    assert tuple(level.name for level in report.levels) == LEVELS
    assert report.settings["tol"] == 0.02 and report.settings["samples"] == 200 and report.settings["seed"] == 3
    assert report.settings["simulate"] is False and report.settings["budget"] is None
    assert all(f.level in LEVELS for f in report.findings())


def test_a_failing_hypothesis_stops_the_levels_that_need_s(tuned):
    """rho out of range: hypotheses violated; coverage, practical and empirical do not run, and say why."""
    report = check(tuned.with_controller(rho=0.7))
    assert report.level("hypotheses").fails
    for name in ("coverage", "practical", "empirical"):
        level = report.level(name)
        assert not level.ran and not level.fails and "hypothesis" in level.reasons[0]
    assert report.failing_levels == ("hypotheses",) and report.levels_run == ("hypotheses",)


def test_without_an_arm_coverage_and_empirical_do_not_run(tuned):
    """A file without [arm]: the practical loops run (b = 1), coverage and the empirical level cannot."""
    doc = scenario_document(tuned)
    doc.pop("arm")
    bare = parse_scenario(doc, name="bare")
    report = check(bare)
    assert report.level("practical").ran
    assert not report.level("coverage").ran and "no [arm]" in report.level("coverage").reasons[0]
    assert report.level("empirical").status == "not run" and "no [arm]" in report.level("empirical").words


def test_bad_tolerance_is_input_error(tuned):
    """tol must be a finite number > 0 (exit 2)."""
    for tol in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(InputError):
            check(tuned, tol=tol, simulate=False)


def test_strict_and_replay_settings(tuned):
    """--strict makes "not covered" fail; the replay setting (on by default) is recorded."""
    report = check(tuned, simulate=False, strict=True)
    assert report.failing_levels == ("coverage",) and report.settings["strict"] is True
    assert report.settings["replay"] is True  # the default: counterexamples are replayed on the law
    assert check(tuned, simulate=False, replay=False).settings["replay"] is False


def test_declared_eta_bar_is_compared_with_the_simulated_eta(tuned):
    """Coverage by Theorem 1′ that rests on [bounds] eta_bar: withdrawn when a simulated |η| exceeds it, kept
    (with the simulated evidence named) when none does; other statuses and a missing record are left alone."""
    from types import SimpleNamespace

    from pptnc_proof.analysis.checker.ladder import _declared_eta_bar
    from pptnc_proof.analysis.checker.report import Level

    doc = scenario_document(tuned)
    doc["bounds"] = {"eta_bar": 2.0}
    declared = parse_scenario(doc, name="declared")
    covered = Level("coverage", "covered by Theorem 1′", True, False, "covered by Theorem 1′, which guarantees x", "ev")
    run = SimpleNamespace(max_abs_eta=2.5, count=7, system="the 5 ms implementation, scheme implicit")
    out = _declared_eta_bar(declared, covered, run)
    assert out.status == "not covered" and "eta_bar = 2 is exceeded: max |eta| = 2.5 on 7" in out.words
    kept = _declared_eta_bar(declared, covered, SimpleNamespace(**{**run.__dict__, "max_abs_eta": 1.5}))
    assert kept.status == "covered by Theorem 1′" and "not exceeded on 7 simulated" in kept.evidence
    assert _declared_eta_bar(tuned, covered, run) is covered  # nothing declared: nothing to compare
    assert _declared_eta_bar(declared, covered, SimpleNamespace(**{**run.__dict__, "max_abs_eta": float("nan")})) \
        is covered
    other = Level("coverage", "not covered", True, False, "not covered", "")
    assert _declared_eta_bar(declared, other, run) is other
