"""Comparison figures overlay every controller's own run, one panel per joint; the load-change figure starts
``before`` seconds ahead of the event and marks it."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from pptnc_proof.analysis.compare import Comparison, ControllerRun  # noqa: E402
from pptnc_proof.dynamics.arms import build_arm  # noqa: E402
from pptnc_proof.dynamics.record import SimulationRecord  # noqa: E402
from pptnc_proof.presentation import compare_figures  # noqa: E402

T = 11


def _run(name, offset):
    """A run whose signals are offset + joint index + t/100 (so runs and joints differ)."""
    t = np.linspace(0.0, 10.0, T)
    base = offset + np.arange(2)[None, None, :] + t[:, None, None] / 100.0
    rec = SimulationRecord(t=t, q=base, q_d=base * 0 + 7.0, e1=base + 0.5, tau_sat=base + 0.25, tau=base,
                           tau_max=np.array([300.0, 210.0]), Tc=4.0)
    return ControllerRun(name=name, record=rec, metrics=[{}, {}], load_change=None, guarantee=None)


def _comparison(event_time=5.0):
    return Comparison(scenario="hand", tol=0.01, mode="digital", dt=0.005, Tc=4.0, event_time=event_time,
                      runs=(_run("pptnc", 0.0), _run("pid", 10.0)))


def _lines(ax):
    return {line.get_label(): np.asarray(line.get_ydata(), dtype=float) for line in ax.get_lines()}


def test_tracking_overlays_every_controller_and_the_reference_per_joint():
    """Panel i: q_d of the first run and each controller's q[:, 0, i], labelled by controller."""
    comparison = _comparison()
    fig = compare_figures.tracking_figure(comparison)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == 2
    for i, ax in enumerate(axes):
        lines = _lines(ax)
        np.testing.assert_array_equal(lines["q_d"], np.full(T, 7.0))
        for run in comparison.runs:
            np.testing.assert_array_equal(lines[run.name], run.record.q[:, 0, i])


def test_error_and_torque_figures_draw_e1_and_the_applied_torque():
    """errors: e1 of each controller; torques: sat(τ), not the commanded τ."""
    comparison = _comparison()
    for i, ax in enumerate(compare_figures.error_figure(comparison).axes):
        np.testing.assert_array_equal(_lines(ax)["pid"], comparison.runs[1].record.e1[:, 0, i])
    for i, ax in enumerate(compare_figures.torque_figure(comparison).axes):
        np.testing.assert_array_equal(_lines(ax)["pptnc"], comparison.runs[0].record.tau_sat[:, 0, i])


def test_load_change_window_starts_before_the_event_and_marks_it():
    """The window starts ``before`` s ahead of the event (t ≥ 5 − 2 = 3 here) and a dotted line marks t = 5."""
    comparison = _comparison(event_time=5.0)
    fig = compare_figures.load_change_figure(comparison, before=2.0)
    for ax in fig.axes:
        lines = ax.get_lines()
        x = np.asarray(lines[0].get_xdata(), dtype=float)
        assert x.min() == 3.0 and x.max() == 10.0
        assert any(len(line.get_xdata()) == 2 and np.allclose(line.get_xdata(), [5.0, 5.0]) for line in lines[1:])


def test_comparison_figures_has_the_load_change_only_with_an_event():
    """tracking, errors, end_effector, torques always; load_change only when the scenario has an event."""
    arm = build_arm(model="two_link")
    assert set(compare_figures.comparison_figures(_comparison(None), arm)) == {"tracking", "errors", "end_effector",
                                                                               "torques"}
    assert "load_change" in compare_figures.comparison_figures(_comparison(5.0), arm)


def test_end_effector_path_is_the_forward_kinematics_of_q():
    """The x–y path of each controller is the arm's forward kinematics of its q; the error is |p − p_d|."""
    arm = build_arm(model="two_link")
    comparison = _comparison(None)
    path_ax, err_ax = compare_figures.end_effector_figure(comparison, arm).axes
    pos, _ = arm.end_effector(comparison.runs[1].record.q[:, 0])
    want, _ = arm.end_effector(comparison.runs[1].record.q_d[:, 0])
    np.testing.assert_allclose(_lines(path_ax)["pid"], pos[:, 1])
    np.testing.assert_allclose(_lines(err_ax)["pid"], np.maximum(np.linalg.norm(pos - want, axis=1), 1e-12))
