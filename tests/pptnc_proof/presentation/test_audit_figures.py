"""Audit figures draw the audit's own series: V against (62), each step's margins, the trade-off with its
best point, the bounds against |e1|, and the Monte Carlo histogram only when there is one."""

import numpy as np
import pytest

from pptnc_proof.analysis.audit import AuditResult
from pptnc_proof.analysis.audit.steps import StepResult
from pptnc_proof.presentation import audit_figures

T = 9


def _step(equation, margins):
    return StepResult(equation=equation, description="d", method="sampled", holds_fraction=1.0,
                      worst_margin=float(margins.min()), worst_relative_margin=0.0, worst_time=0.0, worst_joint=0,
                      constant=None, needed_constant=None, tightness=None, verdict="holds", margins=margins)


def _result(monte_carlo=None):
    t = np.linspace(0, 8, T)
    V = np.stack([1 + t, 2 + t], axis=1)
    series = {"t": t, "V": V, "rhs_62": -V * 0.5, "abs_e1": np.stack([0.1 / (1 + t), 0.2 / (1 + t)], axis=1),
              "bound_e1": np.array([12.0, 17.0]), "zero_W_bound_e1": np.array([40.0, np.inf]),
              "empirical_bound_e1": np.array([5.0, 0.0])}
    steps = (_step("(43)", np.stack([t, 2 * t], axis=1)), _step("(62)", np.stack([-t, t], axis=1)),
             _step("Theorem 1 (settling)", np.array([[1.0, 2.0]])))
    joints = [{"sigma_max": np.array([1.0, 10.0, 100.0]), "sigma": np.array([0.5, 5.0, 50.0]),
               "delta": np.array([3.0, 2.0, 1.0]), "residual_bound_e1": np.array([9.0, 4.0, np.inf]), "best": 1},
              {"sigma_max": np.array([1.0, 10.0, 100.0]), "sigma": np.array([0.7, 7.0, 70.0]),
               "delta": np.array([6.0, 5.0, 4.0]), "residual_bound_e1": np.array([8.0, 9.0, 3.0]), "best": 2}]
    return AuditResult(scenario="hand", holds=True, vacuous=True, first_failure=None, constants={},
                       step_results=steps, gaps={}, settling={"Tc": 4.0, "guaranteed": 1.7,
                                                              "physical_lower_bound": None},
                       observed_max_abs_error_after_Tc=0.1, tradeoff={"joints": joints}, monte_carlo=monte_carlo,
                       series=series)


def test_lyapunov_figure_pairs_v_with_the_rhs_of_62_per_joint():
    """Per joint: V and |RHS of (62)|."""
    r = _result()
    ys = [np.asarray(line.get_ydata()) for line in audit_figures.lyapunov_figure(r).axes[0].get_lines()]
    np.testing.assert_array_equal(ys[0], r.series["V"][:, 0])
    np.testing.assert_array_equal(ys[1], np.abs(r.series["rhs_62"][:, 0]))
    np.testing.assert_array_equal(ys[2], r.series["V"][:, 1])


def test_margins_figure_is_one_heat_map_of_step_by_time():
    """One panel (and its colour bar): a row per time-resolved step (the settling claim has none), each the
    worst joint's margin scaled by the step's largest |margin|; the failing samples are marked; labels say the
    step and its verdict."""
    r = _result()
    fig = audit_figures.margins_figure(r)
    ax = fig.axes[0]
    image = ax.get_images()[0].get_array()
    assert image.shape == (2, T)
    t = r.series["t"]
    np.testing.assert_allclose(image[0], t / t.max())  # (43): min(t, 2t) = t, scaled by max |t|
    np.testing.assert_allclose(image[1], -t / t.max())  # (62): min(-t, t) = -t
    labels = [label.get_text() for label in ax.get_yticklabels()]
    assert labels == ["(43) (holds)", "(62) (holds)"]
    marks = [line for line in ax.get_lines() if line.get_marker() == "|"]
    assert marks and set(np.asarray(marks[0].get_ydata(), dtype=float)) == {1.0}  # only (62) fails, where t > 0
    assert ax.get_xlabel() == "t (s)" and ax.get_legend() is not None


def test_tradeoff_figure_marks_each_joints_best_point():
    """δ against σ per joint; the residual bound against σ_max with a star at the joint's best index
    (infinite bounds are drawn as gaps)."""
    r = _result()
    left, right = audit_figures.tradeoff_figure(r).axes
    np.testing.assert_array_equal(left.get_lines()[1].get_ydata(), [6.0, 5.0, 4.0])
    lines = right.get_lines()
    assert np.isnan(lines[0].get_ydata()[2])
    stars = [line for line in lines if line.get_marker() == "*"]
    assert [float(s.get_ydata()[0]) for s in stars] == [4.0, 3.0]


def test_residual_figure_draws_only_finite_positive_bounds():
    """|e1| per joint; a horizontal line for each finite, positive bound (W = 0 of joint 2 is inf, the empirical
    bound of joint 2 is 0: neither is drawn) and T_c."""
    r = _result()
    ax = audit_figures.residual_figure(r).axes[0]
    levels = sorted(float(line.get_ydata()[0]) for line in ax.get_lines()
                    if len(line.get_ydata()) == 2 and line.get_ydata()[0] == line.get_ydata()[1])
    assert levels == [5.0, 12.0, 17.0, 40.0]
    assert any(len(line.get_xdata()) == 2 and np.allclose(line.get_xdata(), [4.0, 4.0])
               for line in ax.get_lines())
    legend = [text.get_text() for text in ax.get_legend().get_texts()]
    assert "residual bound, best trade-off point" in legend and "$T_c$" in legend
    assert "--" not in ax.get_title() and "Lambda" not in ax.get_title()  # the legend, not an ASCII title


def test_settling_figure_only_with_monte_carlo():
    """Without Monte Carlo no histogram (None) and all_figures has four figures; with it, five."""
    assert audit_figures.settling_figure(_result()) is None
    assert set(audit_figures.all_figures(_result())) == {"lyapunov", "margins", "tradeoff", "residual"}

    class MC:
        samples, tol = 3, 0.01
        diverged = np.array([False, False, True])

        def member_settling(self):
            return np.array([1.0, np.inf, np.nan])

    r = _result(MC())
    fig = audit_figures.settling_figure(r)
    assert "3 initial states, 1 diverged, 1 never settled" in fig.axes[0].get_title()
    assert set(audit_figures.all_figures(r)) == {"lyapunov", "margins", "tradeoff", "residual", "settling"}
    marks = sorted(float(line.get_xdata()[0]) for line in fig.axes[0].get_lines())
    assert marks == pytest.approx([1.7, 4.0])  # T_c and the guaranteed time; the unknown physical bound is not drawn


def test_lyapunov_figure_of_many_joints_has_one_legend_entry_per_joint_below_the_plot():
    """Up to three joints each curve is in the axes' legend; beyond (a nine-joint arm, 18 curves, which overflowed
    a printed column) the figure's legend below the plot names each joint once, a colour shared by its V and
    its |RHS (62)|."""
    from dataclasses import replace

    r = _result()
    assert len(audit_figures.lyapunov_figure(r).axes[0].get_legend().get_texts()) == 4
    t = r.series["t"]
    V = np.stack([1 + k + t for k in range(9)], axis=1)
    figure = audit_figures.lyapunov_figure(replace(r, series=dict(r.series, V=V, rhs_62=-0.5 * V)))
    assert figure.axes[0].get_legend() is None and len(figure.legends) == 1
    assert [text.get_text() for text in figure.legends[0].get_texts()] == [f"joint {i}" for i in range(1, 10)]
    lines = figure.axes[0].get_lines()
    assert all(lines[2 * i].get_color() == lines[2 * i + 1].get_color() for i in range(9))
