"""Figures of a sweep: heatmaps over two grid axes, line plots over one.

Quantities (:data:`QUANTITIES`), one per grid point, from the points table:

- ``settling_over_Tc`` — observed max settling time over the initial states / T_c;
- ``theorem1_bound_over_Tc`` — ``T_c·γ_required/γ`` / T_c, eqs. (28), (62) [recon];
- ``fraction_meeting_Tc`` — fraction of initial states settled by T_c;
- ``residual_over_observed`` — residual bound on |e1| (Lemma 2 (7) with (62)
  [recon]) / observed max |e1| after T_c: the certificate's tightness.

When the grid has more axes than the figure shows, each cell shows the worst
case over the others (largest ratio, smallest fraction); the title says so.
Cells with no number (invalid points, diverged everywhere) are blank; small
heatmaps print each cell's value and, where trajectories diverged (they are
left out of the settling statistics), the diverged fraction;
``inf`` (some state never settled) is drawn at the top of the colour scale
and labelled. The figures are :class:`matplotlib.figure.Figure` objects
(no pyplot state); saving them is the caller's business.
"""

import math

import numpy as np

__all__ = ["QUANTITIES", "WORST_IS_LOW", "axis_matrix", "axis_line", "heatmap_figure", "line_figure",
           "sweep_figures"]

#: Plotted quantities and their labels.
QUANTITIES = {
    "settling_over_Tc": "observed max settling time / T_c",
    "theorem1_bound_over_Tc": "Theorem 1's bound T_c·γ_req/γ / T_c  [recon]",
    "fraction_meeting_Tc": "fraction of initial states meeting T_c",
    "residual_over_observed": "residual bound / observed max |e1| after T_c  [recon]",
}
#: Quantities for which the worst case is the smallest value.
WORST_IS_LOW = ("fraction_meeting_Tc",)
_ANNOTATE_LIMIT = 144


def axis_matrix(points, x_name, y_name, quantity):
    """A quantity on the (x, y) grid of two axes, worst case over the other axes.

    Parameters
    ----------
    points : dict of numpy.ndarray
        The points table (``grid_<name>`` columns and the quantity).
    x_name, y_name : str
        Grid axis names.
    quantity : str
        A key of :data:`QUANTITIES`.

    Returns
    -------
    tuple
        ``(x_values, y_values, Z)`` with ``Z`` of shape ``(len(y), len(x))``;
        NaN where no point has a number.
    """
    xs, ys = _unique(points[f"grid_{x_name}"]), _unique(points[f"grid_{y_name}"])
    Z = np.full((len(ys), len(xs)), np.nan)
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            mask = (points[f"grid_{x_name}"] == x) & (points[f"grid_{y_name}"] == y)
            Z[i, j] = _worst(np.asarray(points[quantity], dtype=float)[mask], quantity)
    return xs, ys, Z


def axis_line(points, name, quantity):
    """A quantity along one axis, worst case over the other axes.

    Parameters
    ----------
    points : dict of numpy.ndarray
    name : str
        Grid axis name.
    quantity : str

    Returns
    -------
    tuple
        ``(values, y)``.
    """
    values = _unique(points[f"grid_{name}"])
    data = np.asarray(points[quantity], dtype=float)
    y = np.array([_worst(data[points[f"grid_{name}"] == v], quantity) for v in values])
    return values, y


def heatmap_figure(points, x_name, y_name, quantity, reduced=()):
    """A heatmap of one quantity over two grid axes.

    Parameters
    ----------
    points : dict of numpy.ndarray
    x_name, y_name : str
    quantity : str
    reduced : sequence of str
        The other axes (named in the title as reduced to their worst case).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from pptnc_proof.presentation.figures import new_figure

    xs, ys, Z = axis_matrix(points, x_name, y_name, quantity)
    finite = Z[np.isfinite(Z)]
    top = float(finite.max()) if finite.size else 1.0
    shown = np.where(np.isposinf(Z), top, Z)
    fig = new_figure(figsize=(6.4, 4.8), layout="constrained")
    ax = fig.add_subplot()
    image = ax.imshow(np.ma.masked_invalid(shown), origin="lower", aspect="auto", cmap="viridis")
    fig.colorbar(image, ax=ax, label=QUANTITIES[quantity])
    _ticks(ax, xs, ys)
    ax.set_xlabel(x_name)
    ax.set_ylabel(y_name)
    if Z.size <= _ANNOTATE_LIMIT:
        diverged = axis_matrix(points, x_name, y_name, "diverged_fraction")[2] if "diverged_fraction" in points \
            else np.zeros_like(Z)
        _annotate(ax, Z, diverged, image)
    note = f" (worst over {', '.join(reduced)})" if reduced else ""
    ax.set_title(f"{QUANTITIES[quantity]}{note}", fontsize=9)
    return fig


def line_figure(points, name, quantities=tuple(QUANTITIES), reduced=()):
    """The quantities along one grid axis, one panel each.

    Parameters
    ----------
    points : dict of numpy.ndarray
    name : str
        The grid axis.
    quantities : sequence of str
    reduced : sequence of str
        The other axes (reduced to their worst case).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from pptnc_proof.presentation.figures import new_figure

    fig = new_figure(figsize=(6.4, 2.2 * len(quantities)), layout="constrained")
    axes = fig.subplots(len(quantities), 1, sharex=True, squeeze=False)[:, 0]
    for ax, quantity in zip(axes, quantities):
        values, y = axis_line(points, name, quantity)
        positions = _positions(values)
        ax.plot(positions, np.where(np.isposinf(y), np.nan, y), marker="o")
        if quantity in ("settling_over_Tc", "theorem1_bound_over_Tc"):
            ax.axhline(1.0, color="k", linestyle="--", linewidth=0.8)
        for x, value in zip(positions, y):
            if np.isposinf(value):
                ax.annotate("inf", (x, 0), textcoords="offset points", xytext=(0, 2), ha="center", color="red")
        ax.set_ylabel(QUANTITIES[quantity], fontsize=7)
    if _numeric(values) and _log_spaced(values):
        axes[-1].set_xscale("log")
    if not _numeric(values):
        axes[-1].set_xticks(positions, [str(v) for v in values])
    axes[-1].set_xlabel(name)
    note = f" (worst over {', '.join(reduced)})" if reduced else ""
    axes[0].set_title(f"sweep over {name}{note}", fontsize=9)
    return fig


def sweep_figures(points, axis_names):
    """Every figure of a sweep: heatmaps over the first two axes, line plots per axis.

    Quantities with no number anywhere (e.g. the residual bound without
    ``[bounds]`` σ, δ) are left out.

    Parameters
    ----------
    points : dict of numpy.ndarray
        The points table.
    axis_names : sequence of str
        The grid axes in order.

    Returns
    -------
    tuple
        ``(figures, skipped)``: dict file stem to Figure, and the list of
        skipped quantities.
    """
    present = [q for q in QUANTITIES if q in points and _has_number(points[q])]
    skipped = [q for q in QUANTITIES if q not in present]
    figures = {}
    if len(axis_names) >= 2:
        x_name, y_name = axis_names[0], axis_names[1]
        for quantity in present:
            figures[f"heatmap_{quantity}"] = heatmap_figure(points, x_name, y_name, quantity, axis_names[2:])
    if present:
        for name in axis_names:
            others = [other for other in axis_names if other != name]
            figures[f"line_{name}"] = line_figure(points, name, present, others)
    return figures, skipped


def _has_number(values):
    """Whether a column has any non-NaN entry (``inf`` counts)."""
    return bool((~np.isnan(np.asarray(values, dtype=float))).any())


def _unique(values):
    """Distinct values in first-seen order (the grid order)."""
    seen = []
    for value in np.asarray(values).tolist():
        if value not in seen:
            seen.append(value)
    return seen


def _worst(values, quantity):
    """Worst case of a quantity over some points (NaN when none has a number)."""
    values = values[~np.isnan(values)]
    if not values.size:
        return math.nan
    return float(values.min() if quantity in WORST_IS_LOW else values.max())


def _numeric(values):
    """Whether axis values are numbers."""
    return all(isinstance(v, (int, float)) for v in values)


def _log_spaced(values):
    """Whether positive numeric values are closer to log than to linear spacing (>= 3 values)."""
    v = np.asarray(values, dtype=float)
    if v.size < 3 or (v <= 0).any():
        return False
    dlog, dlin = np.diff(np.log(v)), np.diff(v)
    return bool(np.allclose(dlog, dlog[0], rtol=1e-6) and not np.allclose(dlin, dlin[0], rtol=1e-6))


def _positions(values):
    """x positions: the numbers themselves, or 0..n-1 for strings."""
    return list(values) if _numeric(values) else list(range(len(values)))


def _ticks(ax, xs, ys):
    """Cell ticks labelled with the axis values."""
    ax.set_xticks(range(len(xs)), [f"{v:.4g}" if isinstance(v, float) else str(v) for v in xs])
    ax.set_yticks(range(len(ys)), [f"{v:.4g}" if isinstance(v, float) else str(v) for v in ys])


def _annotate(ax, Z, diverged, image):
    """Write each cell's value (``inf``, ``—`` for unknown) and its diverged fraction into a small heatmap."""
    shown = image.get_array()
    for i in range(Z.shape[0]):
        for j in range(Z.shape[1]):
            value = Z[i, j]
            text = "—" if np.isnan(value) else ("inf" if np.isposinf(value) else f"{value:.3g}")
            if diverged[i, j] > 0:
                text += f"\n{diverged[i, j]:.0%} diverged"
            ax.text(j, i, text, ha="center", va="center", fontsize=7, color=_text_colour(image, shown[i, j]))


def _text_colour(image, value):
    """Black on light cells, white on dark ones (and on blank cells)."""
    if np.ma.is_masked(value):
        return "k"
    red, green, blue, _ = image.cmap(image.norm(value))
    return "k" if 0.299 * red + 0.587 * green + 0.114 * blue > 0.5 else "w"
