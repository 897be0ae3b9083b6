"""Tests of pptnc_proof.analysis.sweep.summary: per-state columns from the audit's Monte Carlo, per-point numbers."""

import math

import numpy as np

from pptnc_proof.analysis.audit.settling import MonteCarloResult
from pptnc_proof.analysis.sweep.summary import point_summary, sample_columns


def _result():
    """Three members, two joints: settles at 3 s, settles at 1 s, diverged at 0.2 s (T_c = 4)."""
    return MonteCarloResult(
        q0=np.zeros((3, 2)), dq0=np.zeros((3, 2)), diverged=np.array([False, False, True]),
        divergence_time=np.array([np.nan, np.nan, 0.2]),
        settling_tol=np.array([[3.0, 1.0], [0.5, 1.0], [np.nan, np.nan]]),
        settling_residual=np.array([[1.0, 0.5], [0.0, 0.2], [np.nan, np.nan]]),
        saturated_fraction=np.array([0.1, 0.0, np.nan]), max_abs_error_after_Tc=np.array([0.001, 0.002, np.nan]),
        tol=0.01, residual_e1=0.1, Tc=4.0)


def test_sample_columns_worst_joint_and_diverged():
    """Settling is the slowest joint's; a diverged member has NaN numbers and does not meet T_c."""
    cols = sample_columns(_result(), residual_known=True)
    assert list(cols["settling_time"][:2]) == [3.0, 1.0] and math.isnan(cols["settling_time"][2])
    assert list(cols["settling_joint"][:2]) == [0, 1]
    assert list(cols["meets_Tc"]) == [True, True, False]
    assert list(cols["settling_time_residual"][:2]) == [1.0, 0.2]
    assert cols["diverged_time"][2] == 0.2


def test_unknown_residual_bound_gives_nan_column():
    """Without a residual bound its settling column is NaN, not a fake 0."""
    assert np.isnan(sample_columns(_result(), residual_known=False)["settling_time_residual"]).all()


def test_point_summary_counts_and_ratios():
    """Max settling over finite members, fraction over all, ratios against T_c and the observed error."""
    summary = point_summary(sample_columns(_result(), True), Tc=4.0, theorem1_settling_bound=2.0,
                            residual_bound_e1=0.1)
    assert summary["samples"] == 3 and summary["diverged"] == 1 and summary["failed"] == 0
    assert summary["observed_max_settling_time"] == 3.0 and summary["settling_over_Tc"] == 0.75
    assert summary["fraction_meeting_Tc"] == 2 / 3 and summary["theorem1_bound_over_Tc"] == 0.5
    assert summary["residual_over_observed"] == 0.1 / 0.002
    assert summary["diverged_fraction"] == 1 / 3


def test_never_settled_is_counted():
    """A member outside the tolerance at the end has settling inf and is counted in never_settled."""
    result = _result()
    cols = sample_columns(result, True)
    cols["settling_time"][1] = np.inf
    cols["meets_Tc"][1] = False
    summary = point_summary(cols, Tc=4.0, theorem1_settling_bound=2.0)
    assert summary["never_settled"] == 1 and math.isinf(summary["observed_max_settling_time"])


def test_point_summary_of_an_unsimulated_point():
    """An invalid point (no samples) has NaN numbers and zero counts."""
    summary = point_summary({}, Tc=4.0, theorem1_settling_bound=None)
    assert summary["samples"] == 0 and math.isnan(summary["fraction_meeting_Tc"])
    assert math.isnan(summary["theorem1_bound_over_Tc"]) and math.isnan(summary["residual_over_observed"])
