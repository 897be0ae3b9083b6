"""The ladder's bookkeeping: exit code from the levels that ran, words, JSON, no inf/nan in any message."""

import json

import pytest

from pptnc_proof.analysis.checker import CheckReport, Level, check, clean_text, json_safe, number_text
from pptnc_proof.analysis.checker.report import ladder_summary
from pptnc_proof.input.scenarios import resolve_scenario


def level(name, status, ran=True, fails=False, words=None):
    """A synthetic level."""
    return Level(name, status, ran, fails, words or f"{name} {status}")


def report(*levels, strict=False):
    """A synthetic report."""
    return CheckReport(levels=tuple(levels), constants={}, violations=(), warnings=(), strict=strict)


GOOD = (level("hypotheses", "hold"), level("coverage", "not covered"), level("practical", "hold"),
        level("empirical", "no counterexample"))


def test_every_level_that_ran_holds_exit_0():
    """Hypotheses hold, practical holds, no counterexample: exit 0 although the proof does not cover the plant."""
    r = report(*GOOD)
    assert r.passed and r.exit_code == 0 and r.failing_levels == ()


@pytest.mark.parametrize("index", [0, 2, 3])
def test_one_failing_level_exit_1(index):
    """Any one failing level (hypotheses, practical, empirical) makes exit 1 and is named."""
    levels = list(GOOD)
    levels[index] = level(GOOD[index].name, "violated", fails=True)
    r = report(*levels)
    assert r.exit_code == 1 and r.failing_levels == (GOOD[index].name,)


def test_strict_counts_coverage():
    """With strict, "not covered" fails too; "covered" does not."""
    assert report(*GOOD, strict=True).failing_levels == ("coverage",)
    covered = (GOOD[0], level("coverage", "covered"), GOOD[2], GOOD[3])
    assert report(*covered, strict=True).passed


def test_levels_not_run_do_not_pass_for_run_ones():
    """A level that did not run is listed as not run, never as holding; the summary says which levels ran."""
    r = report(GOOD[0], GOOD[1], GOOD[2], level("empirical", "not simulated", ran=False, words="not simulated"))
    assert r.levels_run == ("hypotheses", "coverage", "practical")
    assert r.summary.endswith("[levels run: hypotheses, coverage, practical]") and "not simulated" in r.summary


def test_json_contract():
    """as_dict has the ladder per level and no "valid" key; non-finite numbers become null."""
    r = CheckReport(levels=GOOD, constants={"x": float("inf")}, violations=(), warnings=())
    data = r.as_dict()
    assert "valid" not in data and set(data["ladder"]) == {"hypotheses", "coverage", "practical", "empirical"}
    assert data["constants"]["x"] is None and data["passed"] is True
    json.dumps(data, allow_nan=False)


def test_number_and_text_never_show_inf_or_nan():
    """number_text and clean_text replace non-finite values by words; 'info', 'infeasible' are untouched."""
    assert number_text(float("inf")) == "unbounded" and number_text(float("-inf")) == "-unbounded"
    assert number_text(float("nan")) == "undefined" and number_text(1.5) == "1.5"
    assert clean_text("gain inf, floor nan, -inf; info infeasible") == \
        "gain unbounded, floor undefined, -unbounded; info infeasible"


def test_json_safe_numpy():
    """numpy scalars and arrays become plain JSON values."""
    import numpy as np

    assert json_safe({"a": np.float64(np.nan), "b": np.arange(2), "c": np.bool_(True)}) == \
        {"a": None, "b": [0, 1], "c": True}


def test_ladder_summary_order():
    """The summary lists the levels' words in ladder order."""
    assert ladder_summary(GOOD).startswith("hypotheses hold; coverage not covered; practical hold")


@pytest.mark.parametrize("name", ["paper-2dof", "paper-9dof", "paper-2dof-tuned"])
def test_no_inf_in_any_message_of_the_bundled_scenarios(name):
    """No message, suggestion or level text of a bundled scenario contains an inf or nan token."""
    r = check(resolve_scenario(name), simulate=False)
    texts = [f.message + " " + f.suggestion for f in r.findings()] + [lv.words for lv in r.levels]
    assert all(clean_text(t) == t for t in texts)
