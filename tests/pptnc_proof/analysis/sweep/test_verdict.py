"""The sweep row of the checker's verdict: the ladder's statuses and the hypotheses-proper flag."""

import math

import pytest

from pptnc_proof.analysis.sweep.verdict import HYPOTHESIS_CODES, checker_verdict
from pptnc_proof.input.scenarios import resolve_scenario


@pytest.fixture(scope="module")
def tuned():
    return resolve_scenario("paper-2dof-tuned")


def test_row_carries_the_ladder(tuned):
    """A holding point: hypotheses hold, not covered, practical hold; no 'valid' column; numbers present."""
    row = checker_verdict(tuned, 0.01)
    assert (row["hypotheses"], row["coverage"], row["practical"]) == ("hold", "not covered", "hold")
    assert "valid" not in row and row["hypotheses_hold"] is True and row["codes"] == ""
    assert math.isfinite(row["gamma"]) and row["Tc"] == 4.0


def test_theorem_bound_above_tc_is_simulated_but_violated(tuned):
    """r2 = 2: the theorem's own bound exceeds T_c — 'hypotheses' is violated, yet the point is simulated
    (hypotheses_hold: no hypothesis proper fails)."""
    row = checker_verdict(tuned.with_controller(r2=2.0), 0.01)
    assert row["hypotheses"] == "violated" and row["hypotheses_hold"] is True
    assert "settling-bound-exceeds-Tc" in row["codes"]


def test_hypothesis_proper_failing_is_not_simulated(tuned):
    """rho = 0.7: a hypothesis proper fails (hypotheses_hold False) and the practical level does not run."""
    row = checker_verdict(tuned.with_controller(rho=0.7), 0.01)
    assert row["hypotheses_hold"] is False and row["practical"] == "not run"
    assert "rho-range" in HYPOTHESIS_CODES and "rho-range" in row["codes"]
