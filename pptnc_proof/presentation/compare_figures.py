"""Figures of a comparison, after the paper's Figs. 2–5 and 9 (matplotlib, Agg).

Each function builds and returns a :class:`matplotlib.figure.Figure`; saving
them (PDF and PNG) is left to the CLI. Every controller is overlaid in each
panel, one panel per joint:

- :func:`tracking_figure` — q_i(t) against q_d,i(t) (Fig. 2);
- :func:`error_figure` — e_i(t) = q_i − q_d,i (Fig. 3), log-scale |e| inset omitted;
- :func:`end_effector_figure` — the tool path in the x–y plane and the
  position-error norm over time (Fig. 4);
- :func:`torque_figure` — the applied torque sat(τ_i) (Fig. 5);
- :func:`load_change_figure` — e_i(t) around the load change (Fig. 9).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["tracking_figure", "error_figure", "end_effector_figure", "torque_figure",
           "load_change_figure", "comparison_figures"]


def _pyplot():
    """``matplotlib.pyplot`` on the non-interactive Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _grid(n, title):
    """A figure with one axis per joint (up to 3 columns)."""
    plt = _pyplot()
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 2.8 * rows), squeeze=False,
                             constrained_layout=True)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    fig.suptitle(title)
    return fig, list(axes.flat[:n])


def _per_joint(comparison, signal, title, ylabel, reference=None, window=None):
    """Overlay ``signal`` of every run, one panel per joint."""
    first = comparison.runs[0].record
    fig, axes = _grid(first.n, title)
    for i, ax in enumerate(axes):
        if reference is not None:
            ax.plot(first.t, getattr(first, reference)[:, 0, i], "k--", lw=1.2, label="q_d")
        for run in comparison.runs:
            r = run.record
            mask = np.ones_like(r.t, dtype=bool) if window is None else (r.t >= window[0]) & (r.t <= window[1])
            ax.plot(r.t[mask], getattr(r, signal)[mask, 0, i], lw=1.0, label=run.name)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"{ylabel} {i + 1}")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2)
    return fig


def tracking_figure(comparison):
    """Joint tracking of every controller (paper Fig. 2).

    Parameters
    ----------
    comparison : pptnc_proof.analysis.compare.Comparison

    Returns
    -------
    matplotlib.figure.Figure
    """
    return _per_joint(comparison, "q", f"{comparison.scenario}: joint tracking", "q (rad), joint",
                      reference="q_d")


def error_figure(comparison):
    """Tracking errors of every controller (paper Fig. 3).

    Parameters
    ----------
    comparison : pptnc_proof.analysis.compare.Comparison

    Returns
    -------
    matplotlib.figure.Figure
    """
    return _per_joint(comparison, "e1", f"{comparison.scenario}: tracking errors "
                      f"({comparison.mode}, dt = {comparison.dt:g} s)", "e (rad), joint")


def torque_figure(comparison):
    """Applied torques sat(τ) of every controller (paper Fig. 5).

    Parameters
    ----------
    comparison : pptnc_proof.analysis.compare.Comparison

    Returns
    -------
    matplotlib.figure.Figure
    """
    return _per_joint(comparison, "tau_sat", f"{comparison.scenario}: applied torques",
                      "sat(τ) (N·m), joint")


def load_change_figure(comparison, before=1.0):
    """Tracking errors from ``before`` s ahead of the load change (paper Fig. 9).

    Parameters
    ----------
    comparison : pptnc_proof.analysis.compare.Comparison
        Must have an ``event_time``.
    before : float
        Seconds shown before the event.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t0 = comparison.event_time - before
    fig = _per_joint(comparison, "e1", f"{comparison.scenario}: errors around the change at "
                     f"t = {comparison.event_time:g} s", "e (rad), joint", window=(t0, np.inf))
    for ax in fig.axes:
        if ax.get_visible():
            ax.axvline(comparison.event_time, color="grey", lw=0.8, ls=":")
    return fig


def end_effector_figure(comparison, arm):
    """Tool path in the x–y plane and position-error norm (paper Fig. 4).

    Parameters
    ----------
    comparison : pptnc_proof.analysis.compare.Comparison
    arm : pptnc_proof.dynamics.arms.Arm
        The scenario's arm (forward kinematics).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (path_ax, err_ax) = _pyplot().subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    first = comparison.runs[0].record
    desired, _ = arm.end_effector(first.q_d[:, 0])
    path_ax.plot(desired[:, 0], desired[:, 1], "k--", lw=1.2, label="desired")
    for run in comparison.runs:
        r = run.record
        pos, _ = arm.end_effector(r.q[:, 0])
        want, _ = arm.end_effector(r.q_d[:, 0])
        path_ax.plot(pos[:, 0], pos[:, 1], lw=1.0, label=run.name)
        err_ax.semilogy(r.t, np.maximum(np.linalg.norm(pos - want, axis=1), 1e-12), lw=1.0, label=run.name)
    path_ax.set_xlabel("x (m)")
    path_ax.set_ylabel("y (m)")
    path_ax.set_aspect("equal", adjustable="datalim")
    path_ax.grid(alpha=0.3)
    path_ax.legend(fontsize=7)
    err_ax.set_xlabel("t (s)")
    err_ax.set_ylabel("‖p − p_d‖ (m)")
    err_ax.grid(alpha=0.3)
    fig.suptitle(f"{comparison.scenario}: end-effector path (base frame, x–y)")
    return fig


def comparison_figures(comparison, arm):
    """Every figure of a comparison, by file stem.

    Parameters
    ----------
    comparison : pptnc_proof.analysis.compare.Comparison
    arm : pptnc_proof.dynamics.arms.Arm
        The scenario's arm.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        ``tracking``, ``errors``, ``end_effector``, ``torques`` and, with a
        load change, ``load_change``.
    """
    figures = {"tracking": tracking_figure(comparison), "errors": error_figure(comparison),
               "end_effector": end_effector_figure(comparison, arm), "torques": torque_figure(comparison)}
    if comparison.event_time is not None:
        figures["load_change"] = load_change_figure(comparison)
    return figures
