"""Figures of a simulated run in the style of the paper's Sects. 4–5 (matplotlib objects, no files).

Every function returns a :class:`matplotlib.figure.Figure` built without
pyplot (no global state) by :func:`new_figure`, whose figures display
themselves in Jupyter (``_repr_png_``: a bare Figure is otherwise shown
as text); the CLI saves them as PDF and PNG. Each figure
shows trajectory ``b`` (default 0) of the record.

- joint tracking ``q`` vs ``q_d``; tracking errors ``e1`` with a dashed line
  at ``T_c``; applied torques ``sat(τ)`` with the limits ``±τ_max`` (20);
  the adaptive estimate ``σ̂`` (30); ``‖Ψ(Z)‖``;
- the network term against the function it stands for: the law never
  estimates ``F`` itself — it compensates it through the bound
  ``σ̂ s2 ‖Ψ‖²/(2a²)`` of (37) — so the figure shows that term next to the
  true ``F(Z) = f(x) − ÿ_d − ξ̇1 + e1`` (29) [recon], computed from the
  arm model and the recorded ``q̈`` (see :func:`true_F`);
- nine-joint arms: end-effector position and attitude errors.
"""

import numpy as np

__all__ = [
    "new_figure",
    "print_ready",
    "ripple_amplitude",
    "robust_limits",
    "true_F",
    "tracking_figure",
    "error_figure",
    "torque_figure",
    "sigma_hat_figure",
    "psi_figure",
    "network_figure",
    "end_effector_figure",
    "simulation_figures",
    "PRINT_ROW_IN",
]

#: Least printed height (inches) of one row of panels (:func:`print_ready`): the panel, its tick labels and its
#: title at 7.5 pt; below it the constrained layout of a nine-joint grid in a 3.2 in column gives up.
PRINT_ROW_IN = 0.8

_FIGURE_CLASS = []


def new_figure(**kwargs):
    """A :class:`matplotlib.figure.Figure` (no pyplot) that displays itself as a PNG in Jupyter.

    Parameters
    ----------
    **kwargs
        Passed to :class:`matplotlib.figure.Figure` (``figsize``, ``layout``, ...).

    Returns
    -------
    matplotlib.figure.Figure
        Of a subclass with ``_repr_png_`` (IPython's ``display`` and a cell's
        last value render it, whatever the backend).
    """
    if not _FIGURE_CLASS:
        from matplotlib.figure import Figure

        class DisplayedFigure(Figure):
            """A Figure rendered as a PNG by IPython's display system."""

            def _repr_png_(self):
                """The figure as PNG bytes (100 dpi, tight bounding box)."""
                import io

                buffer = io.BytesIO()
                self.savefig(buffer, format="png", dpi=100, bbox_inches="tight")
                return buffer.getvalue()

        DisplayedFigure.__module__ = __name__
        DisplayedFigure.__qualname__ = "DisplayedFigure"
        globals()["DisplayedFigure"] = DisplayedFigure  # found by pickle under its module's name
        _FIGURE_CLASS.append(DisplayedFigure)
    return _FIGURE_CLASS[0](**kwargs)


def print_ready(figure, width_in, min_points=7.5):
    """Resize a figure to its printed width and raise every text to at least ``min_points``.

    A figure drawn at 7 in and printed in a 3.2 in column shrinks its text by
    half; here the figure is drawn at the printed width itself (height
    scaled alike, never below 0.6 of the width nor below :data:`PRINT_ROW_IN`
    per row of panels, so the panels of a nine-joint grid keep room for their
    labels), so its text sizes are the printed sizes, and none is below
    ``min_points``.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
    width_in : float
        Printed width in inches.
    min_points : float, optional

    Returns
    -------
    matplotlib.figure.Figure
        The same figure, modified in place.
    """
    from matplotlib.text import Text

    width, height = figure.get_size_inches()
    rows = max((ax.get_subplotspec().get_gridspec().nrows for ax in figure.get_axes()
                if ax.get_subplotspec() is not None), default=1)
    figure.set_size_inches(width_in, max(height * width_in / width, 0.6 * width_in, PRINT_ROW_IN * rows + 0.6))
    for ax in figure.get_axes():
        for axis in (ax.xaxis, ax.yaxis):
            for label in axis.get_ticklabels(which="both"):
                label.set_fontsize(max(label.get_fontsize(), min_points))
        ax.tick_params(labelsize=max(min_points, 7.5))
    for text in figure.findobj(Text):
        if text.get_fontsize() < min_points:
            text.set_fontsize(min_points)
    return figure


def ripple_amplitude(t, signal, start, window=0.1):
    """Half the 5–95 % range of a signal minus its moving average, over ``t >= start``.

    The amplitude of the chattering of a sampled loop's torque: a band that
    looks solid in a plot is given a number.

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times, uniformly spaced.
    signal : numpy.ndarray
        ``(T,)`` values.
    start : float
        Only samples at ``t >= start`` (e.g. T_c).
    window : float, optional
        Width of the centred moving average in s.

    Returns
    -------
    float or None
        None when fewer than 3 samples lie after ``start``.
    """
    t, signal = np.asarray(t, float), np.asarray(signal, float)
    late = t >= start
    if late.sum() < 3:
        return None
    step = float(np.median(np.diff(t))) if t.size > 1 else 1.0
    k = max(1, int(round(window / step)) | 1)
    smooth = np.convolve(signal, np.ones(k) / k, mode="same")
    residual = (signal - smooth)[late]
    residual = residual[np.isfinite(residual)]
    if residual.size < 3:
        return None
    low, high = np.percentile(residual, [5, 95])
    return float(0.5 * (high - low))


def robust_limits(*series, low=0.5, high=99.5, pad=0.1):
    """Axis limits that a single spike does not stretch: the ``low``–``high`` percentiles of every series, padded.

    Parameters
    ----------
    *series : numpy.ndarray
    low, high : float, optional
        Percentiles.
    pad : float, optional
        Fraction of the range added on both sides.

    Returns
    -------
    tuple (float, float, bool) or None
        ``(bottom, top, clipped)`` — ``clipped`` is True when some value lies
        outside — or None without finite values.
    """
    values = np.concatenate([np.ravel(np.asarray(s, float)) for s in series])
    values = values[np.isfinite(values)]
    if values.size == 0:
        return None
    lo, hi = np.percentile(values, [low, high])
    if hi <= lo:
        lo, hi = float(values.min()), float(values.max())
        if hi <= lo:
            lo, hi = lo - 1.0, hi + 1.0
    span = hi - lo
    bottom, top = lo - pad * span, hi + pad * span
    return float(bottom), float(top), bool(values.min() < bottom or values.max() > top)


def true_F(record, arm, events=(), b=0):
    """The function the network stands for, ``F(Z) = f(x) − ÿ_d − ξ̇1 + e1`` (Sai, Xu & Zhang 2023, eq. (29) [recon]).

    With ``f_i = −M_ii⁻¹ (Σ_{j≠i} M_ij q̈_j + (C q̇)_i + G_i)`` (24) [text],
    evaluated on the recorded ``q``, ``q̇`` and true ``q̈``.

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
        Needs ``q``, ``dq``, ``ddq``, ``ddq_d``, ``xi1_dot``, ``e1``.
    arm : pptnc_proof.dynamics.arms.Arm
        The arm at ``t = 0``.
    events : sequence of (float, Arm), optional
        Arms in force after each event time (:func:`pptnc_proof.dynamics.plant.build_plant`).
    b : int, optional
        Batch member.

    Returns
    -------
    numpy.ndarray
        ``(T, n)``.
    """
    from pptnc_proof.dynamics.plant import unknown_function_along

    return unknown_function_along(record, arm, events, member=b)[0]  # (24), (29), the simulator's event rule


def _grid(n, title, sharex=True):
    """A figure with one axes per joint (1 column up to 3 joints, else 3 columns)."""
    cols = 1 if n <= 3 else 3
    rows = int(np.ceil(n / cols))
    fig = new_figure(figsize=(4.2 * cols, 2.2 * rows + 0.6), layout="constrained")
    axes = fig.subplots(rows, cols, sharex=sharex, squeeze=False).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    fig.suptitle(title, fontsize=10)
    return fig, axes[:n]


def _finish(axes, ylabel):
    """Joint labels, grids and the time axis label."""
    for i, ax in enumerate(axes):
        ax.set_ylabel(f"{ylabel} {i + 1}", fontsize=8)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=7)
    for ax in axes[-min(3, len(axes)):]:
        ax.set_xlabel("t (s)", fontsize=8)


def _subtitle(record):
    """One line saying scenario, mode and step size."""
    return f"{record.scenario}: {record.mode}, dt = {record.dt:g} s"


def tracking_figure(record, b=0):
    """Joint positions ``q`` against the references ``q_d`` (Sect. 4, tracking figures).

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    b : int, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _grid(record.n, f"Joint tracking\n{_subtitle(record)}")
    for i, ax in enumerate(axes):
        ax.plot(record.t, record.q_d[:, b, i], "k--", lw=1.0, label="$q_d$")
        ax.plot(record.t, record.q[:, b, i], "C0", lw=1.0, label="$q$")
    axes[0].legend(fontsize=7)
    _finish(axes, "q (rad), joint")
    return fig


def error_figure(record, b=0):
    """Tracking errors ``e1 = q − q_d`` (25) with a dashed line at ``T_c``.

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    b : int, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _grid(record.n, f"Tracking errors $e_1$ (dashed: $T_c$ = {record.Tc:g} s)\n{_subtitle(record)}")
    for i, ax in enumerate(axes):
        ax.plot(record.t, record.e1[:, b, i], "C3", lw=1.0)
        ax.axvline(record.Tc, color="k", ls="--", lw=0.8)
    _finish(axes, "$e_1$ (rad), joint")
    return fig


def torque_figure(record, b=0):
    """Applied torques ``sat(τ)`` with the limits ``±τ_max`` (20) dashed.

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    b : int, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _grid(record.n, f"Applied torques $\\mathrm{{sat}}(\\tau)$ and limits; ±: ripple after $T_c$ (N·m)\n"
                            f"{_subtitle(record)}")
    for i, ax in enumerate(axes):
        ripple = ripple_amplitude(record.t, record.tau_sat[:, b, i], record.Tc)
        ax.plot(record.t, record.tau_sat[:, b, i], "C2", lw=0.8, label=r"$\mathrm{sat}(\tau)$")
        for sign in (1, -1):
            ax.axhline(sign * record.tau_max[i], color="k", ls="--", lw=0.8,
                       label=r"$\pm\tau_{max}$" if sign == 1 else None)
        if ripple is not None:  # inside the panel, out of the layout: a narrow panel keeps its width
            ax.text(0.03, 0.04, f"±{ripple:.3g}", transform=ax.transAxes, fontsize=7, ha="left", va="bottom",
                    color="0.25", in_layout=False)
    axes[0].legend(fontsize=7, loc="upper right")
    _finish(axes, "τ (N·m), joint")
    return fig


def sigma_hat_figure(record, b=0):
    """The adaptive estimate ``σ̂`` of ``σ = ‖W*‖²`` per joint (30) [recon].

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    b : int, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _grid(record.n, f"Adaptive estimate σ̂ (30) [recon]\n{_subtitle(record)}")
    for i, ax in enumerate(axes):
        ax.plot(record.t, record.sigma_hat[:, b, i], "C4", lw=1.0)
    _finish(axes, "σ̂, joint")
    return fig


def psi_figure(record, b=0):
    """``‖Ψ(Z)‖`` along the run (the same Z, hence the same value, for every joint).

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    b : int, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = new_figure(figsize=(5.0, 2.6), layout="constrained")
    ax = fig.subplots()
    ax.plot(record.t, np.sqrt(record.psi_norm2[:, b, 0]), "C1", lw=1.0)
    ax.set_xlabel("t (s)", fontsize=8)
    ax.set_ylabel("‖Ψ(Z)‖", fontsize=8)
    ax.grid(alpha=0.3)
    fig.suptitle(f"RBF activation norm\n{_subtitle(record)}", fontsize=10)
    return fig


def network_figure(record, F, b=0):
    """The network's compensation ``σ̂ s2 ‖Ψ‖²/(2a²)`` (37) against the true ``F`` (29) [recon].

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    F : numpy.ndarray
        ``(T, n)`` from :func:`true_F`.
    b : int, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _grid(record.n, "True $F(Z)$ (29) [recon] vs the network term $\\hat\\sigma s_2\\|\\Psi\\|^2/(2a^2)$ of (37)\n"
                      f"{_subtitle(record)}")
    for i, ax in enumerate(axes):
        ax.plot(record.t, F[:, i], "k", lw=0.8, label="$F$ (model)")
        ax.plot(record.t, record.network_term[:, b, i], "C0", lw=0.8, label=r"$\hat\sigma s_2\|\Psi\|^2/(2a^2)$")
        limits = robust_limits(F[:, i], record.network_term[:, b, i])
        if limits is not None:
            ax.set_ylim(limits[0], limits[1])
            if limits[2]:
                ax.text(0.99, 0.02, "y clipped to 0.5–99.5 %", transform=ax.transAxes,
                        ha="right", va="bottom", fontsize=7, color="0.35", clip_on=True, in_layout=False)
    axes[0].legend(fontsize=7)
    _finish(axes, "joint")
    return fig


def end_effector_figure(record, errors):
    """End-effector position (m) and attitude (deg, roll-pitch-yaw of ``R_dᵀR``) errors.

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    errors : dict
        From :func:`pptnc_proof.dynamics.metrics.end_effector_errors`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = new_figure(figsize=(6.0, 4.2), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    for k, axis in enumerate("xyz"):
        top.plot(record.t, errors["position_error"][:, k], lw=0.9, label=axis)
    for k, angle in enumerate(("roll", "pitch", "yaw")):
        bottom.plot(record.t, errors["attitude_error_deg"][:, k], lw=0.9, label=angle)
    top.set_ylabel("position error (m)", fontsize=8)
    bottom.set_ylabel("attitude error (deg)", fontsize=8)
    bottom.set_xlabel("t (s)", fontsize=8)
    for ax in (top, bottom):
        ax.axvline(record.Tc, color="k", ls="--", lw=0.8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=3)
    fig.suptitle(f"End-effector errors (desired pose = FK of $q_d$)\n{_subtitle(record)}", fontsize=10)
    return fig


def simulation_figures(record, arm=None, events=(), ee_errors=None, b=0):
    """Every figure of a run, by file stem.

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    arm : pptnc_proof.dynamics.arms.Arm, optional
        Needed for the F figure (skipped without it).
    events : sequence of (float, Arm), optional
    ee_errors : dict, optional
        End-effector errors (adds the end-effector figure).
    b : int, optional

    Returns
    -------
    dict of str to matplotlib.figure.Figure
    """
    figures = {
        "tracking": tracking_figure(record, b),
        "errors": error_figure(record, b),
        "torques": torque_figure(record, b),
        "sigma_hat": sigma_hat_figure(record, b),
        "psi_norm": psi_figure(record, b),
    }
    if arm is not None and record.t.size > 0:
        figures["network"] = network_figure(record, true_F(record, arm, events, b), b)
    if ee_errors is not None:
        figures["end_effector"] = end_effector_figure(record, ee_errors)
    return figures
