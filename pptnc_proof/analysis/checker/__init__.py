"""The checker of a parameter file: a ladder of verdicts, each with its evidence.

Source: Sai, Xu & Zhang 2023, Theorem 1, Remark 4, eqs. (20), (24)-(37), (62);
the project's docs/reconstruction.md, sections "Theorem 1", "Sampled loops",
"Arms" and "Findings of the implementation". :func:`check` is pure apart from
simulating: it returns a :class:`CheckReport`; printing, files and exit codes
are in ``pptnc check``.

One word ("valid") used to do four jobs. The verdict is now four levels,
reported separately (:mod:`~pptnc_proof.analysis.checker.report`):

1. **hypotheses** (:mod:`~pptnc_proof.analysis.checker.hypotheses`) —
   Theorem 1's conditions as stated: ``hold`` | ``violated``.
2. **coverage** (:mod:`~pptnc_proof.analysis.checker.coverage`) — does the
   proof's argument apply to this plant (input gain ``b ≠ 1``, the ``e1·η``
   cross term, ``|τ_d| ≤ d̄``, the torque the reference takes):
   ``covered`` | ``not covered`` with the reasons. "Guaranteed" is printed
   only when covered.
3. **practical** (:mod:`~pptnc_proof.analysis.checker.practical`) — the
   sampled loops at the control period, torque sufficiency, armature:
   ``hold`` | ``violated``; numerical range and an unusable arm are input
   errors (exit 2).
4. **empirical** (:mod:`~pptnc_proof.analysis.checker.empirical`) —
   falsification by simulation of the file's implementation from its nominal
   start and the ``[initial]`` box: ``no counterexample`` (in N
   trajectories, not a proof) | ``counterexample`` | ``not simulated``.

Exit code 0 only when every level that ran holds (coverage counts only with
``strict``); the text says which levels ran. Each finding carries a stable
code, its level and a severity: ``violation`` (its level fails), ``gap``
(coverage), ``warning``, ``info``. The codes are tabulated in each level's
module.
"""

from pptnc_proof.analysis.checker.coverage import coverage_findings, coverage_level
from pptnc_proof.analysis.checker.empirical import (DEFAULT_BUDGET, Budget, Falsification, Trial, box_bounds,
                                                    counterexample_toml, falsify, scenario_document,
                                                    system_description, to_toml)
from pptnc_proof.analysis.checker.hypotheses import (HYPOTHESIS_CODES, POSITIVE_PARAMETERS, RHO_MAX,
                                                     constants_findings, hypothesis_findings, safe_constants)
from pptnc_proof.analysis.checker.ladder import DEFAULT_TOL, check
from pptnc_proof.analysis.checker.practical import (ARMATURE_COND_LIMIT, DEFAULT_SAMPLES, LOOP_GAIN_LIMIT,
                                                    LoopAnalysis, arm_findings, armature_findings, bang_bang_time, limit_findings,
                                                    build_scenario_arm, check_numerical_range, loop_analysis,
                                                    reference_samples, reference_torque, sampling_findings,
                                                    settling_lower_bound)
from pptnc_proof.analysis.checker import empirical
from pptnc_proof.analysis.checker.report import LEVELS, CheckReport, Finding, Level, clean_text, json_safe, number_text

__all__ = [
    "LEVELS",
    "RHO_MAX",
    "DEFAULT_TOL",
    "DEFAULT_SAMPLES",
    "DEFAULT_BUDGET",
    "LOOP_GAIN_LIMIT",
    "ARMATURE_COND_LIMIT",
    "POSITIVE_PARAMETERS",
    "HYPOTHESIS_CODES",
    "Finding",
    "Level",
    "CheckReport",
    "LoopAnalysis",
    "Budget",
    "Trial",
    "Falsification",
    "check",
    "hypothesis_findings",
    "constants_findings",
    "safe_constants",
    "coverage_findings",
    "coverage_level",
    "loop_analysis",
    "sampling_findings",
    "arm_findings",
    "armature_findings",
    "limit_findings",
    "bang_bang_time",
    "settling_lower_bound",
    "reference_samples",
    "reference_torque",
    "build_scenario_arm",
    "check_numerical_range",
    "falsify",
    "box_bounds",
    "system_description",
    "scenario_document",
    "to_toml",
    "counterexample_toml",
    "json_safe",
    "number_text",
    "clean_text",
    "empirical",
]
