"""The checker's verdict on one grid point, flattened into one table row.

:func:`pptnc_proof.analysis.checker.check` evaluates every condition; a sweep needs
two distinctions from it:

- ``hypotheses_hold``: no violation of Theorem 1's *hypotheses*
  (:data:`HYPOTHESIS_CODES`: the ranges of p, q, φ, ρ, positive gains, β > 0,
  finite γ (28)). A point breaking them has no theorem to test: it is recorded
  with the checker's codes and messages and not simulated (unless
  ``--include-invalid``).
- ``valid``: no violation at all. The remaining violations are the claims
  and practical limits a sweep is there to measure (guaranteed bound
  ``T_c·γ_required/γ`` above T_c — the finding under (62) [recon] —, the
  sampling floor above the tolerance, the torque limits forbidding T_c);
  such points are simulated and keep their codes.
"""

import math

__all__ = ["HYPOTHESIS_CODES", "checker_verdict", "scenario_tau_max"]

#: Checker codes that mean a hypothesis of Theorem 1 fails (no theorem to test).
HYPOTHESIS_CODES = ("p-range", "q-range", "phi-range", "rho-range", "gain-nonpositive",
                    "beta-nonpositive", "gamma-not-finite")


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
        ``valid``, ``hypotheses_hold``, ``codes`` and ``messages`` of the
        violations (``"; "``-joined, empty when none), ``Tc``, ``alpha``,
        ``beta``, ``gamma`` (28), ``s = γ/T_c``, ``gamma_required``,
        ``guaranteed_settling_time`` (``T_c·γ_required/γ``, (62) [recon]),
        ``sampling_floor_e1``, ``sampling_floor_s2`` (largest over joints, rad,
        at the control period ``dt``), ``physical_lower_bound`` (s, largest
        over joints), ``residual_bound_e1`` (with ``[bounds]`` σ, δ); NaN where
        the checker gives no number.
    """
    from pptnc_proof.analysis.checker import check

    report = check(scenario, tol=tol)
    codes = [finding.code for finding in report.violations]
    constants = report.constants
    row = {
        "valid": bool(report.valid),
        "hypotheses_hold": not any(code in HYPOTHESIS_CODES for code in codes),
        "codes": "; ".join(codes),
        "messages": "; ".join(f"[{f.code}] {f.message}" for f in report.violations),
    }
    for key in ("Tc", "alpha", "beta", "gamma", "s", "gamma_required", "guaranteed_settling_time",
                "residual_bound_e1"):
        row[key] = _number(constants.get(key))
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
