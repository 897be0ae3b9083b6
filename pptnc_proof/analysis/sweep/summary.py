"""Summary numbers of a sweep: per initial state, and per grid point.

Per initial state (one row of the *samples* table): the numbers of the
audit's Monte Carlo (:func:`pptnc_proof.analysis.audit.settling.monte_carlo`) — the
observed settling time (the first recorded time after which ``|e1|`` stays
within the tolerance ``tol``, maximised over joints), the settling time into
the residual bound when that bound is known, the largest ``|e1|`` after
``T_c``, whether the settling time meets ``T_c``, the saturated fraction,
whether (and when) the trajectory diverged.

Per grid point (one row of the *points* table): the theorem's constants next
to the distribution of those numbers — observed max settling time / T_c,
Theorem 1's bound / T_c (``T_c·γ_required/γ``, Sai, Xu & Zhang 2023, (28) and
(62) [recon]), the fraction of initial states meeting T_c, and the tightness
ratio residual bound / observed error when the residual bound is known.

Conventions (stated in every table's provenance): a trajectory that never
settles has settling time ``inf``; a diverged trajectory counts as *not*
meeting T_c and is left out of the error and settling statistics (which are
then over the finite trajectories only; the diverged count is its own
column); with no sample at or after T_c the error after T_c is NaN.
"""

import math

import numpy as np

__all__ = [
    "sample_columns",
    "point_summary",
]


def sample_columns(result, residual_known):
    """The per-initial-state numbers of one audit Monte Carlo batch, as columns.

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.settling.MonteCarloResult
        The batch's settling statistics.
    residual_known : bool
        Whether ``result.residual_e1`` is a real bound (else its settling
        column is NaN).

    Returns
    -------
    dict of numpy.ndarray
        ``settling_time`` (max over joints; NaN when diverged),
        ``settling_joint``, ``settling_time_residual``,
        ``max_abs_error_after_Tc``, ``meets_Tc``, ``saturated_fraction``,
        ``diverged``, ``diverged_time``, each of shape ``(B,)``.
    """
    diverged = np.asarray(result.diverged, dtype=bool)
    per_joint = np.where(diverged[:, None], 0.0, result.settling_tol)
    settling = np.where(diverged, np.nan, per_joint.max(axis=1))
    residual = np.where(diverged, np.nan, np.max(np.where(diverged[:, None], 0.0, result.settling_residual), axis=1))
    return {
        "settling_time": settling,
        "settling_joint": np.argmax(per_joint, axis=1).astype(np.int64),
        "settling_time_residual": residual if residual_known else np.full(diverged.size, np.nan),
        "max_abs_error_after_Tc": np.asarray(result.max_abs_error_after_Tc, dtype=float),
        "meets_Tc": (~diverged) & (settling <= result.Tc),
        "saturated_fraction": np.asarray(result.saturated_fraction, dtype=float),
        "diverged": diverged,
        "diverged_time": np.asarray(result.divergence_time, dtype=float),
    }


def point_summary(samples, Tc, theorem1_settling_bound, residual_bound_e1=None):
    """The per-grid-point numbers from its samples' rows.

    Parameters
    ----------
    samples : dict of array_like
        Columns of :func:`sample_columns` over every initial state of the point.
    Tc : float
        The predefined time.
    theorem1_settling_bound : float or None
        ``T_c·γ_required/γ`` from the theorem (None for an invalid point).
    residual_bound_e1 : float, optional
        The residual bound on ``|e1|`` (Lemma 2 (7) with (62) [recon]) when known.

    Returns
    -------
    dict
        ``samples``, ``diverged``, ``failed`` (simulation could not start),
        ``diverged_fraction``, ``never_settled`` (finite trajectories
        outside the tolerance at the end of the run), ``observed_max_settling_time``,
        ``observed_median_settling_time``, ``fraction_meeting_Tc``,
        ``observed_max_abs_error_after_Tc``, ``mean_saturated_fraction``,
        ``settling_over_Tc``, ``theorem1_bound_over_Tc``, ``residual_over_observed``.
    """
    settling = np.asarray(samples.get("settling_time", []), dtype=float)
    diverged = np.asarray(samples.get("diverged", []), dtype=bool)
    errors = np.asarray(samples.get("max_abs_error_after_Tc", []), dtype=float)
    saturated = np.asarray(samples.get("saturated_fraction", []), dtype=float)
    meets = np.asarray(samples.get("meets_Tc", []), dtype=bool)
    count = int(settling.size)
    failed = (np.asarray(samples["error"]) != "") if "error" in samples else np.zeros(count, dtype=bool)
    finite = settling[~diverged & ~failed] if count else settling
    observed_max = float(np.max(finite)) if finite.size else math.nan
    observed_error = _nanmax(errors)
    return {
        "samples": count,
        "diverged": int(diverged.sum()),
        "failed": int(failed.sum()),
        "diverged_fraction": float(diverged.mean()) if count else math.nan,
        "never_settled": int(np.isposinf(finite).sum()),
        "observed_max_settling_time": observed_max,
        "observed_median_settling_time": float(np.median(finite)) if finite.size else math.nan,
        "fraction_meeting_Tc": float(meets.mean()) if count else math.nan,
        "observed_max_abs_error_after_Tc": observed_error,
        "mean_saturated_fraction": _nanmean(saturated),
        "settling_over_Tc": observed_max / Tc,
        "theorem1_bound_over_Tc": (theorem1_settling_bound / Tc) if theorem1_settling_bound is not None
        else math.nan,
        "residual_over_observed": _ratio(residual_bound_e1, observed_error),
    }


def _nanmax(values):
    """Max over the finite entries, NaN when there are none."""
    finite = values[np.isfinite(values)]
    return float(finite.max()) if finite.size else math.nan


def _nanmean(values):
    """Mean over the finite entries, NaN when there are none."""
    finite = values[np.isfinite(values)]
    return float(finite.mean()) if finite.size else math.nan


def _ratio(bound, observed):
    """``bound / observed`` (the certificate's tightness), NaN when either is unknown."""
    if bound is None or not math.isfinite(observed) or observed <= 0:
        return math.nan
    return float(bound) / observed
