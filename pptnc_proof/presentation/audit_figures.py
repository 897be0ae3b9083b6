"""Figures of an audit (matplotlib ``Figure`` objects; the CLI saves them).

- ``lyapunov``: V(t) against the right-hand side of (62), log scale;
- ``margins``: each proof step's margin over time (symlog scale);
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
    from matplotlib.figure import Figure

    figure = Figure(figsize=size, layout="constrained")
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
    for i in range(series["V"].shape[1]):
        ax.semilogy(series["t"], series["V"][:, i], label=f"V, joint {i + 1}")
        ax.semilogy(series["t"], np.abs(series["rhs_62"][:, i]), "--", label=f"|RHS (62)|, joint {i + 1}")
    ax.set_xlabel("t (s)")
    ax.set_title("V(t) against the right-hand side of (62) [recon], best trade-off point")
    ax.legend(fontsize=7)
    return figure


def margins_figure(result):
    """Every step's margin (bound − left side) over time, symlog scale.

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult

    Returns
    -------
    matplotlib.figure.Figure
    """
    proof_steps = [step for step in result.step_results if step.margins.shape[0] == result.series["t"].size]
    figure, axes = _figure(len(proof_steps), 1, size=(7.0, 1.4 * len(proof_steps)))
    for ax, step in zip(axes[:, 0], proof_steps):
        for i in range(step.margins.shape[1]):
            ax.plot(result.series["t"], step.margins[:, i], lw=0.8, label=f"joint {i + 1}")
        ax.set_yscale("symlog", linthresh=1e-6)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_title(f"{step.equation} [{step.method}, {step.status}]", fontsize=8)
        ax.tick_params(labelsize=7)
    axes[-1, 0].set_xlabel("t (s)")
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
        axes[0, 1].plot(joint["sigma_max"][joint["best"]], bound[joint["best"]], "k*", ms=10)
    axes[0, 0].set_xlabel("sigma = ||W||^2")
    axes[0, 0].set_ylabel("delta")
    axes[0, 0].set_title("sigma-delta trade-off (SOCP)")
    axes[0, 1].set_xlabel("sigma_max")
    axes[0, 1].set_ylabel("residual bound on |e1| (rad)")
    axes[0, 1].set_title("residual set (7) along the trade-off; * = best")
    axes[0, 0].legend(fontsize=7)
    return figure


def residual_figure(result):
    """Observed |e1| against the residual bounds (best point, W = 0, empirical Λ).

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
    for i in range(series["abs_e1"].shape[1]):
        line, = ax.semilogy(series["t"], np.maximum(series["abs_e1"][:, i], 1e-12), label=f"|e1|, joint {i + 1}")
        for key, style in (("bound_e1", "--"), ("zero_W_bound_e1", ":"), ("empirical_bound_e1", "-.")):
            value = series[key][i]
            if np.isfinite(value) and value > 0:
                ax.axhline(value, ls=style, color=line.get_color(), lw=0.8)
    ax.axvline(result.settling["Tc"], color="k", lw=0.6)
    ax.set_xlabel("t (s)")
    ax.set_title("|e1| vs residual bounds (-- best, : W=0, -. empirical Lambda); | = T_c", fontsize=9)
    ax.legend(fontsize=7)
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
    marks = (("T_c", result.settling["Tc"], "k"), ("Theorem 1's bound", result.settling["guaranteed"], "r"),
             ("physical lower bound", result.settling["physical_lower_bound"], "g"))
    for label, value, colour in marks:
        if value is not None:
            ax.axvline(value, color=colour, label=f"{label} = {value:.3g} s")
    ax.set_xlabel(f"settling time into |e1| <= {mc.tol:g} rad (s)")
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
