"""Figures of an audit (matplotlib ``Figure`` objects; the CLI saves them).

- ``lyapunov``: V(t) against the right-hand side of (62), log scale;
- ``margins``: each proof step's margin over time, one heat map of step × time;
- ``tradeoff``: the σ–δ trade-off and the residual bound along it;
- ``residual``: the residual bounds (best point, W = 0, empirical Λ) against |e1|;
- ``settling``: Monte Carlo settling-time histogram with T_c, Theorem 1's
  bound and the physical lower bound marked.
"""

import numpy as np

__all__ = ["lyapunov_figure", "margins_figure", "tradeoff_figure", "residual_figure",
           "settling_figure", "all_figures"]


def _figure(rows=1, cols=1, size=(7.0, 4.0)):
    """A non-interactive figure (Agg canvas, no pyplot state)."""
    from pptnc_proof.presentation.figures import new_figure

    figure = new_figure(figsize=size, layout="constrained")
    return figure, figure.subplots(rows, cols, squeeze=False)


def lyapunov_figure(result):
    """V(t) and |RHS of (62)| per joint, log scale (Sai, Xu & Zhang 2023, eq. (62) [recon]).

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult

    Returns
    -------
    matplotlib.figure.Figure
    """
    series = result.series
    figure, axes = _figure()
    ax = axes[0, 0]
    n = series["V"].shape[1]
    for i in range(n):
        line, = ax.semilogy(series["t"], series["V"][:, i], label=f"V, joint {i + 1}")
        ax.semilogy(series["t"], np.abs(series["rhs_62"][:, i]), "--", color=line.get_color(),
                    label=f"|RHS (62)|, joint {i + 1}")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("value (log scale)")
    ax.set_title("$V(t)$ (solid) against the right-hand side of (62) (dashed) [recon], best trade-off point",
                 fontsize=9)
    if n <= 3:
        ax.legend(fontsize=7)
    else:  # one entry per joint (a colour); the line style is in the title
        handles = ax.get_lines()[::2]
        figure.legend(handles, [f"joint {i + 1}" for i in range(n)], loc="outside lower center", ncol=5,
                      fontsize=7)
    return figure


def margins_figure(result):
    """Every proof step's margin (bound − left side) over time, as one heat map of step × time.

    Each row is a step checked pointwise along the nominal run, its margin
    taken at the worst joint and scaled by the step's largest ``|margin|``,
    so that every step reads on one scale: blue where the step holds, red
    where it fails (black ticks mark the failing samples); the step's
    verdict is in its label. The numbers are in the audit's table.

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = result.series["t"]
    steps = [step for step in result.step_results if step.margins.shape[0] == t.size]
    figure, axes = _figure(1, 1, size=(7.0, 0.9 + 0.28 * max(len(steps), 1)))
    ax = axes[0, 0]
    if not steps:
        ax.text(0.5, 0.5, "no pointwise step", ha="center", va="center", transform=ax.transAxes)
        return figure
    worst = np.array([np.nanmin(step.margins, axis=1) for step in steps])  # (steps, T): the worst joint
    scale = np.nanmax(np.abs(worst), axis=1, keepdims=True)
    scaled = np.divide(worst, scale, out=np.zeros_like(worst), where=scale > 0)
    extent = (float(t[0]), float(t[-1]), len(steps) - 0.5, -0.5)
    image = ax.imshow(scaled, aspect="auto", cmap="RdBu", vmin=-1.0, vmax=1.0, extent=extent,
                      interpolation="nearest")
    rows, cols = np.nonzero(worst < 0)
    if rows.size:
        every = max(1, rows.size // 2000)
        ax.plot(t[cols[::every]], rows[::every], "|", color="k", ms=4, mew=0.6, label="step fails (margin < 0)")
        ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    ax.set_yticks(range(len(steps)), [f"{step.equation} ({step.verdict})" for step in steps], fontsize=8)
    ax.set_xlabel("t (s)", fontsize=8)
    ax.tick_params(labelsize=8)
    bar = figure.colorbar(image, ax=ax, fraction=0.04, pad=0.01)
    bar.set_label("margin / largest |margin| of the step", fontsize=8)
    bar.ax.tick_params(labelsize=8)
    ax.set_title("Margin of each proof step along the nominal run (worst joint)", fontsize=9)
    return figure


def tradeoff_figure(result):
    """δ and the residual bound on |e1| along the σ–δ trade-off, per joint.

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult

    Returns
    -------
    matplotlib.figure.Figure
    """
    figure, axes = _figure(1, 2, size=(9.0, 3.8))
    for i, joint in enumerate(result.tradeoff["joints"]):
        axes[0, 0].semilogx(joint["sigma"], joint["delta"], "o-", ms=3, label=f"joint {i + 1}")
        bound = np.where(np.isfinite(joint["residual_bound_e1"]), joint["residual_bound_e1"], np.nan)
        axes[0, 1].loglog(joint["sigma_max"], bound, "o-", ms=3, label=f"joint {i + 1}")
        axes[0, 1].plot(joint["sigma_max"][joint["best"]], bound[joint["best"]], "k*", ms=10,
                        label="best trade-off point" if i == 0 else None)
    axes[0, 0].set_xlabel(r"$\sigma = \|W\|^2$")
    axes[0, 0].set_ylabel(r"$\delta$")
    axes[0, 0].set_title(r"$\sigma$–$\delta$ trade-off of the network fit (SOCP)", fontsize=9)
    axes[0, 1].set_xlabel(r"$\sigma_{max}$")
    axes[0, 1].set_ylabel(r"residual bound on $|e_1|$ (rad)")
    axes[0, 1].set_title("residual set (7) along the trade-off", fontsize=9)
    axes[0, 0].legend(fontsize=7)
    axes[0, 1].legend(fontsize=7)
    return figure


def residual_figure(result):
    """Observed |e1| against the residual bounds (best point, W = 0, empirical Λ), with a legend.

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.lines import Line2D

    series = result.series
    figure, axes = _figure()
    ax = axes[0, 0]
    styles = (("bound_e1", "--", "residual bound, best trade-off point"),
              ("zero_W_bound_e1", ":", "residual bound with W = 0"),
              ("empirical_bound_e1", "-.", "residual bound with the empirical Λ"))
    used = set()
    for i in range(series["abs_e1"].shape[1]):
        line, = ax.semilogy(series["t"], np.maximum(series["abs_e1"][:, i], 1e-12), label=f"$|e_1|$, joint {i + 1}")
        for key, style, _ in styles:
            value = series[key][i]
            if np.isfinite(value) and value > 0:
                ax.axhline(value, ls=style, color=line.get_color(), lw=0.8)
                used.add(key)
    ax.axvline(result.settling["Tc"], color="k", lw=0.6)
    handles, labels = ax.get_legend_handles_labels()
    handles += [Line2D([], [], color="0.3", ls=style, lw=0.8) for key, style, _ in styles if key in used]
    labels += [text for key, _, text in styles if key in used]
    handles.append(Line2D([], [], color="k", lw=0.6))
    labels.append("$T_c$")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("rad")
    ax.set_title("$|e_1|$ against Theorem 1's residual bounds", fontsize=9)
    ax.legend(handles, labels, fontsize=7, loc="best")
    return figure


def settling_figure(result):
    """Monte Carlo settling-time histogram with T_c, Theorem 1's settling bound and the physical lower bound.

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult

    Returns
    -------
    matplotlib.figure.Figure or None
        None without Monte Carlo samples.
    """
    mc = result.monte_carlo
    if mc is None:
        return None
    settle = mc.member_settling()
    finite = settle[np.isfinite(settle)]
    figure, axes = _figure()
    ax = axes[0, 0]
    if finite.size:
        ax.hist(finite, bins=30)
    marks = (("$T_c$", result.settling["Tc"], "k"), ("Theorem 1's bound", result.settling["guaranteed"], "r"),
             ("physical lower bound", result.settling["physical_lower_bound"], "g"))
    for label, value, colour in marks:
        if value is not None:
            ax.axvline(value, color=colour, label=f"{label} = {value:.3g} s")
    ax.set_xlabel(f"settling time into $|e_1| \\leq$ {mc.tol:g} rad (s)")
    ax.set_ylabel("initial states")
    ax.set_title(f"Monte Carlo: {mc.samples} initial states, {int(mc.diverged.sum())} diverged, "
                 f"{int(np.sum(~mc.diverged & ~np.isfinite(settle)))} never settled", fontsize=9)
    ax.legend(fontsize=7)
    return figure


def all_figures(result):
    """Every figure of an audit by file stem (``settling`` only with Monte Carlo samples).

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult

    Returns
    -------
    dict of str to matplotlib.figure.Figure
    """
    out = {"lyapunov": lyapunov_figure(result), "margins": margins_figure(result),
           "tradeoff": tradeoff_figure(result), "residual": residual_figure(result)}
    histogram = settling_figure(result)
    if histogram is not None:
        out["settling"] = histogram
    return out
