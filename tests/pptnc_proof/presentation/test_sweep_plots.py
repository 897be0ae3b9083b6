"""Tests of pptnc_proof.presentation.sweep_plots: worst-case reduction over axes, which figures are made."""

import math

import numpy as np

from pptnc_proof.presentation.sweep_plots import axis_line, axis_matrix, sweep_figures


def _points():
    """A 2 × 2 × 2 points table (k1 × Tc × mode) with known numbers."""
    k1 = np.array([0.3, 0.3, 0.3, 0.3, 1.0, 1.0, 1.0, 1.0])
    Tc = np.array([4.0, 4.0, 6.0, 6.0, 4.0, 4.0, 6.0, 6.0])
    mode = np.array(["continuous", "digital"] * 4)
    return {
        "grid_k1": k1, "grid_Tc": Tc, "grid_mode": mode,
        "settling_over_Tc": np.array([0.1, 0.2, 0.3, np.inf, 0.5, 0.6, np.nan, np.nan]),
        "theorem1_bound_over_Tc": np.full(8, 0.435),
        "fraction_meeting_Tc": np.array([1.0, 0.5, 1.0, 0.0, 1.0, 1.0, np.nan, np.nan]),
        "residual_over_observed": np.full(8, np.nan),
        "diverged_fraction": np.array([0.0, 0.5, 0.0, 1.0, 0.0, 0.0, np.nan, np.nan]),
    }


def test_matrix_is_worst_case_over_other_axes():
    """Cells take the largest ratio (inf included) and the smallest fraction over the reduced axis."""
    xs, ys, Z = axis_matrix(_points(), "k1", "Tc", "settling_over_Tc")
    assert xs == [0.3, 1.0] and ys == [4.0, 6.0]
    assert Z[0, 0] == 0.2 and math.isinf(Z[1, 0]) and Z[0, 1] == 0.6 and math.isnan(Z[1, 1])
    _, _, F = axis_matrix(_points(), "k1", "Tc", "fraction_meeting_Tc")
    assert F[0, 0] == 0.5 and F[1, 0] == 0.0


def test_line_over_a_string_axis():
    """A line over mode reduces over k1 and Tc."""
    values, y = axis_line(_points(), "mode", "fraction_meeting_Tc")
    assert values == ["continuous", "digital"] and list(y) == [1.0, 0.0]


def test_figures_made_and_unknown_quantities_skipped():
    """Heatmaps over the first two axes and one line plot per axis; an all-NaN quantity is skipped."""
    figures, skipped = sweep_figures(_points(), ["k1", "Tc", "mode"])
    assert skipped == ["residual_over_observed"]
    assert {"heatmap_settling_over_Tc", "heatmap_theorem1_bound_over_Tc", "heatmap_fraction_meeting_Tc",
            "line_k1", "line_Tc", "line_mode"} == set(figures)
    assert "worst over mode" in figures["heatmap_settling_over_Tc"].axes[0].get_title()
