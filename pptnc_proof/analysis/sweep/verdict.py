"""The checker's verdict ladder on one grid point, flattened into one table row.

:func:`pptnc_proof.analysis.checker.check` runs the ladder (without its
empirical level: the sweep's own simulations of each point are the empirical
evidence, reported beside it as the fraction of states settling by T_c). The
row carries each level's status:

- ``hypotheses`` (``hold`` | ``violated``) and ``hypotheses_hold``: no
  violation of Theorem 1's *hypotheses proper* (:data:`HYPOTHESIS_CODES`: the
  ranges of p, q, φ, ρ, positive gains, β > 0, finite γ (28)). A point breaking
  them has no theorem to test: it is recorded with the checker's codes and
  messages and not simulated (unless ``--include-invalid``). The theorem's own
  bound ``T_c·γ_required/γ`` above T_c (the finding under (62) [recon]) makes
  ``hypotheses`` ``violated`` but leaves ``hypotheses_hold`` true: such points
  are simulated.
- ``coverage`` (``covered`` | ``not covered``): whether the proof applies to
  the plant at all (``not covered`` for every arm with ``b = M_ii⁻¹ ≠ 1``).
- ``practical`` (``hold`` | ``violated`` | ``not run``): the sampled loops at
  the control period and the torque limits.
"""

import math

__all__ = ["HYPOTHESIS_CODES", "checker_verdict", "scenario_tau_max"]

from pptnc_proof.analysis.checker.hypotheses import HYPOTHESIS_CODES


def checker_verdict(scenario, tol):
    """The checker's verdict and constants at one grid point, as a flat dict.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The scenario with the grid point applied.
    tol : float
        Tolerance (rad) of the checker's sampling floor and settling band.

    Returns
    -------
    dict
        ``hypotheses``, ``coverage``, ``practical`` (level statuses),
        ``hypotheses_hold``, ``codes`` and ``messages`` of the
        violations (``"; "``-joined, empty when none), ``arm_warnings`` (the arm's own
        findings, e.g. missing armature), ``Tc``, ``alpha``,
        ``beta``, ``gamma`` (28), ``s = γ/T_c``, ``gamma_required``,
        ``theorem1_settling_bound`` (``T_c·γ_required/γ``, (62) [recon]),
        ``sampling_floor_e1``, ``sampling_floor_s2`` (largest over joints, rad,
        at the control period ``dt``), ``physical_lower_bound`` (s, largest
        over joints), ``residual_bound_e1`` (with ``[bounds]`` σ, δ); NaN where
        the checker gives no number.
    """
    from pptnc_proof.analysis.checker import check

    report = check(scenario, tol=tol, simulate=False)
    codes = [finding.code for finding in report.violations]
    constants = report.constants
    row = {
        "hypotheses": report.level("hypotheses").status,
        "coverage": report.level("coverage").status,
        "practical": report.level("practical").status,
        "hypotheses_hold": not any(code in HYPOTHESIS_CODES for code in codes),
        "codes": "; ".join(codes),
        "messages": "; ".join(f"[{f.code}] {f.message}" for f in report.violations),
        "arm_warnings": "; ".join(report.constants.get("arm_warnings") or []),
    }
    for key in ("Tc", "alpha", "beta", "gamma", "s", "gamma_required",
                "residual_bound_e1"):
        row[key] = _number(constants.get(key))
    row["theorem1_settling_bound"] = _number(constants.get("guaranteed_settling_time"))  # unproved if not covered
    row["Tc"] = float(scenario.controller.Tc)
    row["sampling_floor_e1"] = _largest(constants.get("chattering_floor_e1"))
    row["sampling_floor_s2"] = _largest(constants.get("chattering_floor_s2"))
    row["physical_lower_bound"] = _largest(constants.get("physical_settling_lower_bound"))
    return row


def scenario_tau_max(scenario):
    """The torque limits a scenario's simulation uses (file or arm-model default).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    tuple of float or None
    """
    from pptnc_proof.dynamics.plant import scenario_tau_max as resolved_tau_max

    return resolved_tau_max(scenario)


def _number(value):
    """A float, NaN for None or a non-number."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return math.nan
    return float(value)


def _largest(values):
    """The largest finite entry of a per-joint list, NaN when none."""
    if values is None:
        return math.nan
    finite = [float(v) for v in values if isinstance(v, (int, float)) and math.isfinite(v)]
    return max(finite) if finite else math.nan
