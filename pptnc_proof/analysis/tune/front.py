"""The trade-off front of a tuning run: error after the target's time vs saturated fraction vs Theorem 1's settling bound.

Among the simulated admissible candidates of the history, the front is the
set that no other candidate dominates — as small or smaller in all three of
``error`` (worst ``max |e1|`` after the target's time over the start set),
``saturated`` (worst saturated fraction) and Theorem 1's
settling time ``T_c·γ_required/γ`` (eqs. (28), (62) [recon]), and smaller
in one. With ``--keep alpha,beta,gamma`` the third is the same for every
candidate and the front is two-dimensional. Diverged candidates (infinite
error) are never on it.
"""

import numpy as np

__all__ = ["FRONT_OBJECTIVES", "pareto_front", "front_rows"]

#: The objectives of the front (history columns), all minimised.
FRONT_OBJECTIVES = ("error", "saturated", "theorem1_settling_bound")


def pareto_front(points):
    """Indices of the non-dominated rows of ``points`` (all objectives minimised).

    Parameters
    ----------
    points : array_like
        ``(N, m)``; rows with a non-finite entry are never on the front.

    Returns
    -------
    numpy.ndarray
        Indices into ``points``, sorted by the first objective (ties: the next ones).
    """
    points = np.asarray(points, dtype=float)
    if points.size == 0:
        return np.zeros(0, dtype=int)
    finite = np.flatnonzero(np.isfinite(points).all(axis=1))
    keep = []
    for i in finite:
        p = points[i]
        others = points[finite]
        dominated = np.any(np.all(others <= p, axis=1) & np.any(others < p, axis=1))
        duplicate_before = np.any(np.all(points[keep] == p, axis=1)) if keep else False
        if not dominated and not duplicate_before:
            keep.append(int(i))
    keep = np.array(keep, dtype=int)
    if keep.size == 0:
        return keep
    order = np.lexsort(points[keep].T[::-1])
    return keep[order]


def front_rows(history):
    """The history rows on the trade-off front (module docstring).

    Parameters
    ----------
    history : dict of list
        :attr:`pptnc_proof.analysis.tune.search.TuneRun.history`.

    Returns
    -------
    list of int
        History row indices, lowest error first.
    """
    rows = [i for i in range(len(history.get("generation", ())))
            if history["admissible"][i] and history["simulated"][i]]
    if not rows:
        return []
    points = np.array([[history[name][i] for name in FRONT_OBJECTIVES] for i in rows], dtype=float)
    return [rows[j] for j in pareto_front(points)]
