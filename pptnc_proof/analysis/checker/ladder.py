"""The verdict ladder of one parameter file: :func:`check` runs every level that can run.

Order and dependencies: the hypotheses always run; the arm is built (an
unusable arm is an input error); the numerical range of ``s = γ/T_c`` is
checked (an input error when the law would overflow); coverage and practical
need finite constants and every hypothesis proper (:data:`HYPOTHESIS_CODES`);
the empirical level needs the same and an arm, and is skipped by
``simulate=False`` ("not simulated").
"""

import math
from dataclasses import replace

from pptnc_proof.analysis.checker.coverage import coverage_findings, coverage_level
from pptnc_proof.analysis.checker.empirical import DEFAULT_BUDGET, empirical_level, falsify
from pptnc_proof.analysis.checker.hypotheses import (HYPOTHESIS_CODES, constants_findings, hypothesis_findings,
                                                     theorem1p_settling_finding)
from pptnc_proof.analysis.checker.practical import (DEFAULT_SAMPLES, arm_findings, armature_findings, limit_findings,
                                                    build_scenario_arm, check_numerical_range, loop_analysis,
                                                    reference_torque, reference_torque_findings, sampling_findings)
from pptnc_proof.analysis.checker.report import CheckReport, Level, clean_text
from pptnc_proof.errors import InputError

__all__ = ["DEFAULT_TOL", "check", "hypotheses_level", "practical_level"]

#: Default tolerance on the chattering floor and the settling band, rad.
DEFAULT_TOL = 0.01

#: Keys every report's ``constants`` carries (None when not computable).
_CONSTANT_KEYS = ("k_min", "c_min", "alpha", "beta", "m_p", "m_q", "gamma", "s", "Tc", "gamma_required",
                  "guaranteed_settling_time")


def hypotheses_level(findings):
    """The hypotheses :class:`~pptnc_proof.analysis.checker.report.Level` from its findings.

    Parameters
    ----------
    findings : sequence of Finding

    Returns
    -------
    Level
    """
    bad = [f for f in findings if f.severity == "violation"]
    evidence = "Theorem 1's conditions and constants (28), (62) evaluated exactly on the file's numbers"
    if not bad:
        return Level("hypotheses", "hold", True, False, "hypotheses hold", evidence)
    return Level("hypotheses", "violated", True, True, "hypotheses violated (" + ", ".join(f.code for f in bad) + ")",
                 evidence, tuple(f.message for f in bad))


def practical_level(findings, ran=True, why_not="", h=None, samples=None):
    """The practical :class:`~pptnc_proof.analysis.checker.report.Level` from its findings.

    Parameters
    ----------
    findings : sequence of Finding
    ran : bool, optional
    why_not : str, optional
    h : float, optional
        Control period of the sampled loops, s.
    samples : int, optional
        Sampled poses.

    Returns
    -------
    Level
    """
    if not ran:
        return Level("practical", "not run", False, False, f"practical checks not run ({why_not})", "", (why_not,))
    evidence = (f"sampled: scalar e1 and s2 loops at the control period h = {h:g} s; torque limits over "
                f"{samples} sampled poses and along the reference on a time grid; armature; s = gamma/Tc in range")
    bad = [f for f in findings if f.severity == "violation"]
    if not bad:
        return Level("practical", "hold", True, False, "practical checks hold", evidence)
    return Level("practical", "violated", True, True,
                 "practical checks fail (" + ", ".join(dict.fromkeys(f.code for f in bad)) + ")",
                 evidence, tuple(f.message for f in bad))


def _partial_constants(controller):
    """α, β, k_min, c_min, m_p, m_q when γ cannot be computed (None where undefined)."""
    from pptnc_proof.theory.theorem import alpha, beta, exponents

    c = controller
    out = dict.fromkeys(_CONSTANT_KEYS)
    out.update(k_min=c.k_min, c_min=c.c_min, alpha=alpha(c), Tc=c.Tc)
    out["beta"] = beta(c) if c.rho > 0 else None
    if c.q != c.p:
        out["m_p"], out["m_q"] = exponents(c.p, c.q)  # (6)
    return out


def _declared_eta_bar(scenario, coverage, result):
    """Theorem 1′'s declared ``[bounds] eta_bar`` against the simulated ``max |η|`` of the empirical level.

    A coverage that rests on the declared bound (``covered by Theorem 1′``) is withdrawn when a simulated
    trajectory exceeds it (a counterexample to the assumption, simulated evidence); otherwise the
    evidence says on how many trajectories it held.
    """
    declared = scenario.bounds.eta_bar
    seen = result.max_abs_eta
    if declared is None or coverage.status != "covered by Theorem 1′" or math.isnan(seen):
        return coverage
    where = f"{result.count} simulated trajectories of {result.system}"
    if seen > declared:
        reason = (f"the declared [bounds] eta_bar = {declared:g} is exceeded: max |eta| = {seen:.4g} on {where} "
                  "(simulated), so Theorem 1′'s hypothesis |eta| <= eta_bar fails")
        return replace(coverage, status="not covered", words=f"not covered: {reason}",
                       reasons=(reason,) + tuple(coverage.reasons))
    return replace(coverage, evidence=coverage.evidence + f"; declared eta_bar not exceeded on {where} "
                                                           f"(max |eta| = {seen:.4g}; simulated, not a proof)")


def _controller(scenario, consts, arm):
    """The PPTNC law of the scenario with the checker's s (for the law's torque at t = 0)."""
    from pptnc_proof.dynamics.controller import PPTNCController

    return PPTNCController(scenario.controller, scenario.network, arm.tau_max, arm.n, s=consts.s)


def _practical(scenario, consts, arm, events, tol, samples, seed, extra):
    """Sampling, torque and arm findings; fills ``extra`` with their numbers; returns (findings, torque, limits).

    Order: the arm findings and the sampled loops first (the codes of earlier versions, in their order),
    then the reference torque and the armature; ``limits`` (a published arm's joint and effort limits,
    :func:`~pptnc_proof.analysis.checker.practical.limit_findings`) belong to this level too but are listed
    after every other finding, so the earlier findings keep their places.
    """
    out, later, b_bar, torque, limits = [], [], None, None, []
    if arm is not None:
        from pptnc_proof.dynamics.arms.analysis import inverse_inertia_diagonal_bounds

        b_bar = [float(b) for b in inverse_inertia_diagonal_bounds(arm, samples, seed)[1]]
        arm_out, bound = arm_findings(scenario, arm, tol, samples, seed)
        out += arm_out
        extra["physical_settling_lower_bound"] = None if bound is None else [float(v) for v in bound]
        torque = reference_torque(scenario, arm, events)
        later += reference_torque_findings(scenario, torque)
        extra["reference_torque_ratio"] = [float(v) for v in torque.ratio.max(axis=0)]
        later += armature_findings(arm, samples, seed)
        limits = limit_findings(scenario, arm)
        extra["arm_warnings"] = list(getattr(arm, "warnings", ()))
    loops = loop_analysis(scenario, consts.s, b_bar)
    extra.update({"control_period": loops.h, "loop_gain_e1": list(loops.gain_e1), "loop_gain_s2": list(loops.gain_s2),
                  "chattering_floor_e1": list(loops.floor_e1), "chattering_floor_s2": list(loops.floor_s2),
                  "chattering_floor_e1_crude": list(loops.crude_e1), "b_bar": list(loops.b_bar)})
    return out + sampling_findings(scenario, loops, consts.s, tol) + later, torque, limits


def check(scenario, arm=None, tol=DEFAULT_TOL, samples=DEFAULT_SAMPLES, seed=0, simulate=True,
          budget=DEFAULT_BUDGET, strict=False, replay=True, controller=None):
    """Run the verdict ladder on a scenario (see :mod:`pptnc_proof.analysis.checker`).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm : pptnc_proof.dynamics.arms.Arm, optional
        Prebuilt arm (then without load events); default built from ``[arm]``.
    tol : float, optional
        Tolerance on the chattering floor and the settling band, rad.
    samples : int, optional
        Sampled poses for the arm checks.
    seed : int, optional
        Seed of the sampled poses and of the falsification.
    simulate : bool, optional
        Run the empirical level (falsification by simulation).
    budget : pptnc_proof.analysis.checker.empirical.Budget, optional
        Trajectories the empirical level may simulate.
    strict : bool, optional
        ``not covered`` fails the exit code too.
    replay : bool, optional
        Replay the empirical level's worst counterexamples on the law's converged continuous reference
        (default), to tell a discretization counterexample from one of the law.
    controller : object, optional
        The controller the empirical level simulates (default the file's Python implementation), e.g. the
        generated C code (:class:`pptnc_proof.analysis.codegen.sil.CController`).

    Returns
    -------
    CheckReport

    Raises
    ------
    InputError
        Bad ``tol``; an arm that cannot be built; ``s = γ/T_c`` outside the
        range the law can be evaluated in; a reference or disturbance that is
        not finite over the run; a run not longer than T_c when simulating.
    """
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise InputError(f"tol must be a finite number > 0, got {tol!r}", code="out-of-range")
    c = scenario.controller
    findings = hypothesis_findings(c)
    consts, more = constants_findings(scenario)
    findings += more
    levels = {"hypotheses": hypotheses_level(findings)}
    events = []
    if arm is None:
        arm, events = build_scenario_arm(scenario)
    proper = not any(f.code in HYPOTHESIS_CODES for f in findings)
    usable = proper and consts is not None and math.isfinite(consts.gamma) and consts.gamma > 0 and c.Tc > 0
    extra = {}
    if usable:
        check_numerical_range(scenario, consts)
    why = "a hypothesis of Theorem 1 fails, so s = gamma/Tc and the law are not defined" if not usable else ""
    torque, limits = None, []
    if usable:
        practical, torque, limits = _practical(scenario, consts, arm, events, tol, samples, seed, extra)
        findings += practical
        levels["practical"] = practical_level(practical + limits, h=scenario.simulation.dt, samples=samples)
    else:
        levels["practical"] = practical_level([], ran=False, why_not=why)
    if usable and arm is not None:
        cover = coverage_findings(scenario, arm, events, _controller(scenario, consts, arm), torque, samples, seed,
                                  consts=consts, out=extra)
        findings += cover
        levels["coverage"] = coverage_level(cover)
    else:
        levels["coverage"] = coverage_level([], ran=False, why_not=why or "no [arm]: the input gain is unknown")
    if usable:
        findings.append(theorem1p_settling_finding(c, consts))  # Theorem 1′'s β′ and T_c″ (hypotheses level)
    findings += limits
    if not simulate:
        levels["empirical"] = empirical_level(ran=False, why_not="--no-simulate")
    elif not usable or arm is None:
        levels["empirical"] = empirical_level(ran=False, why_not=why or "no [arm] to simulate")
    else:
        result = falsify(scenario, tol, budget, arm.n, replay=replay, controller=controller)
        levels["empirical"] = empirical_level(result)
        levels["coverage"] = _declared_eta_bar(scenario, levels["coverage"], result)
    constants = consts.as_dict() if consts is not None else _partial_constants(c)
    constants.update(extra)
    ladder = tuple(levels[name] for name in ("hypotheses", "coverage", "practical", "empirical"))
    findings = [f.cleaned() for f in findings]
    ladder = tuple(replace(level, words=clean_text(level.words), reasons=tuple(clean_text(r) for r in level.reasons))
                   for level in ladder)
    violations = tuple(f for f in findings if f.severity == "violation")
    others = tuple(f for f in findings if f.severity != "violation")
    settings = {"tol": tol, "samples": samples, "seed": seed, "dt": scenario.simulation.dt,
                "mode": scenario.simulation.mode, "simulate": bool(simulate),
                "budget": budget.as_dict() if simulate else None, "strict": bool(strict),
                "replay": bool(replay)}
    if controller is not None:
        settings["controller"] = getattr(controller, "name", "controller")
    return CheckReport(levels=ladder, constants=constants, violations=violations, warnings=others,
                       settings=settings, strict=bool(strict))
