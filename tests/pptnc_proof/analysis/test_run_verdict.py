"""A run's own verdict and its attribution: both sides of every threshold, every branch of the reference's word."""

from types import SimpleNamespace

import pytest

from pptnc_proof.analysis import run_verdict as rv
from pptnc_proof.evidence import AttributionVerdict


def _joint(settling_time=1.0, saturated=0.1, error=0.001):
    """One joint's metrics (the keys :func:`pptnc_proof.dynamics.metrics.metrics` gives)."""
    return {"settling_time": settling_time, "saturated_fraction": saturated, "max_abs_error_after_Tc": error}


def _record(mode="digital"):
    """The fields of a record the verdicts read."""
    return SimpleNamespace(Tc=4.0, mode=mode, dt=0.005, tau_max=[300.0, 250.0],
                           system="the 5 ms implementation, scheme implicit")


def test_settles_both_sides_of_tc():
    """Every joint settled by T_c: settles; one at T_c + 1e-9 or never (None): does not."""
    assert rv.settles([_joint(3.9), _joint(4.0)], 4.0)
    assert not rv.settles([_joint(3.9), _joint(4.0 + 1e-9)], 4.0)
    assert not rv.settles([_joint(None), _joint(1.0)], 4.0)


def test_attribution_names_the_system_and_what_would_decide():
    """A settling run says so; a failing digital run is a finding about the implementation until the reference
    replays it; a failing fixed-step run points at the certified step."""
    ok = rv.attribution(_record(), [_joint(1.0)], 0.01)
    assert ok.endswith("settles within 0.01 rad by T_c = 4 s") and ok.startswith("the 5 ms implementation")
    digital = rv.attribution(_record(), [_joint(None)], 0.01)
    assert "does not settle" in digital and "not yet about the law" in digital
    assert "a fixed step" in rv.attribution(_record("continuous"), [_joint(None)], 0.01)


def test_run_failures_both_sides_of_their_thresholds(monkeypatch):
    """Saturated exactly half the run FAILS, just under half does not; max |e1| after T_c above 10 tol FAILS,
    at 10 tol it does not; no error after T_c (a short run) is not a failure; the hint closes a failing list."""
    monkeypatch.setattr(rv, "loop_gain_hint", lambda *args: "hint")
    record, tol = _record(), 0.01
    assert rv.run_failures(None, record, [_joint(saturated=0.4999), _joint(error=0.1)], tol) == []
    assert rv.run_failures(None, record, [_joint(error=None)], tol) == []
    failed = rv.run_failures(None, record, [_joint(saturated=0.5), _joint(error=0.1 + 1e-12)], tol)
    assert failed[0] == "joint 1 is saturated 50% of the run (|tau| >= tau_max = 300 N m)"
    assert failed[1].startswith("joint 2 does not track") and "(> 10 x tol = 0.1 rad)" in failed[1]
    assert failed[-1] == "hint" and len(failed) == 3


def test_reference_outcome_every_branch():
    """The four words of --reference, with their sentences: not converged, agreement either way, the
    implementation's failure, the law's failure under a settling implementation."""
    law, run = "the law (h)", "the 5 ms implementation"
    word, text = rv.reference_outcome(None, False, law, run, "budget spent")
    assert word is AttributionVerdict.CANNOT_TELL and "budget spent" in text
    assert rv.reference_outcome(True, True, law, run)[0] is AttributionVerdict.AGREE
    word, text = rv.reference_outcome(False, False, law, run)
    assert word is AttributionVerdict.AGREE and "does not settle from this start too" in text
    word, text = rv.reference_outcome(True, False, law, run)
    assert word is AttributionVerdict.DISCRETIZATION and text.endswith("not to the law")
    word, text = rv.reference_outcome(False, True, law, run)
    assert word == "implementation settles, law does not" and "although" in text


def test_loop_gain_hint_names_the_loop_and_only_when_it_is_too_fast():
    """The closing hint gives the checker's sampled-loop violation (published 2-dof gains), and says nothing
    for the tuned gains, whose sampled loops the checker passes at 5 ms."""
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.input.scenarios import resolve_scenario

    published, tuned = resolve_scenario("paper-2dof"), resolve_scenario("paper-2dof-tuned")
    hint = rv.loop_gain_hint(published, 0.005, 0.01, resolve(published).arm)
    assert hint and "the e1 loop sampled at dt = 0.005 s" in hint and "13.15" not in hint
    assert rv.loop_gain_hint(tuned, 0.005, 0.01, resolve(tuned).arm) is None


@pytest.mark.parametrize("command", ["simulate_cmd", "audit_cmd", "tune_cmd", "compare_cmd", "codegen_cmd"])
def test_commands_do_not_import_each_other(command):
    """The commands import shared helpers from cli.common and verdicts from analysis, never another command."""
    import ast
    from pathlib import Path

    import pptnc_proof.cli as cli

    tree = ast.parse((Path(cli.__file__).parent / f"{command}.py").read_text())
    imported = {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom) and node.module}
    assert not {m for m in imported if m.startswith("pptnc_proof.cli.") and m.endswith("_cmd")}
