"""The figure of a tuning run: the trade-off front among every simulated candidate.

Each simulated admissible candidate is a point (worst ``max |e1|`` after the
target's time over the start set, log scale; worst saturated fraction),
coloured by Theorem 1's settling bound ``T_c·γ_required/γ``
(eqs. (28), (62) [recon]; one colour when α, β, γ are kept). The front
(:mod:`pptnc_proof.analysis.tune.front`) is joined by a line, the target is
a vertical line, the file's own design and the chosen design are marked.
Diverged candidates are counted in the title, not drawn. The figure is a
:class:`matplotlib.figure.Figure` (no pyplot state).
"""

import numpy as np

__all__ = ["front_figure"]


def front_figure(history, front, target, chosen=None, title=""):
    """The trade-off figure (module docstring).

    Parameters
    ----------
    history : dict of list
        :attr:`pptnc_proof.analysis.tune.search.TuneRun.history`.
    front : sequence of int
        History rows on the front.
    target : pptnc_proof.analysis.tune.target.Target
    chosen : int, optional
        History row of the chosen design.
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    from pptnc_proof.presentation.figures import new_figure

    rows = [i for i in range(len(history.get("generation", ())))
            if history["admissible"][i] and history["simulated"][i]]
    error = np.array([history["error"][i] for i in rows], dtype=float)
    saturated = np.array([history["saturated"][i] for i in rows], dtype=float)
    settling = np.array([history["theorem1_settling_bound"][i] for i in rows], dtype=float)
    finite = np.isfinite(error)
    fig = new_figure(figsize=(6.4, 4.6), layout="constrained")
    ax = fig.subplots()
    if finite.any():
        points = ax.scatter(error[finite], saturated[finite], c=settling[finite], s=14, cmap="viridis",
                            alpha=0.75, label="simulated candidates")
        if np.nanmax(settling[finite]) > np.nanmin(settling[finite]):
            fig.colorbar(points, ax=ax, label="Theorem 1's bound T_c·γ_req/γ (s)  [recon]")
    if front:
        ax.plot([history["error"][i] for i in front], [history["saturated"][i] for i in front], "-o",
                color="tab:red", ms=4, lw=1.2, label="trade-off front")
    start = 0 if rows and rows[0] == 0 else None
    if start is not None and np.isfinite(history["error"][0]):
        ax.plot([history["error"][0]], [history["saturated"][0]], "s", color="black", ms=7, mfc="none",
                label="the file's design")
    if chosen is not None:
        ax.plot([history["error"][chosen]], [history["saturated"][chosen]], "*", color="tab:orange", ms=13,
                label="chosen design")
    ax.axvline(target.value, color="grey", ls="--", lw=1, label=f"target {target.value:.3g} rad")
    ax.set_xscale("log")
    ax.set_xlabel(f"worst {target.label} over the start set (rad)")
    ax.set_ylabel("worst saturated fraction")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    diverged = int((~finite).sum())
    ax.set_title((title + "\n" if title else "") + f"{len(rows)} simulated candidates"
                 + (f" ({diverged} diverged, not drawn)" if diverged else ""), fontsize=9)
    return fig
