"""A simulated run's own verdict, and whose outcome it is: the implementation's or the law's.

What ``pptnc simulate`` and ``pptnc audit --attribute`` decide about a run, kept out of the commands:

* :func:`run_failures` — the plain statements of what FAILS in a run (a joint saturated half the run or
  more, or max |e1| after T_c above 10 × tol), with the checker's sampled-loop violations at the run's
  control period as a closing hint (:func:`loop_gain_hint`); a run with any FAILS (the verdict
  ``fails``, simulated evidence);
* :func:`settles` and :func:`attribution` — whether every joint settles within tol by T_c, in one
  sentence naming the system (:class:`pptnc_proof.evidence.System`);
* :func:`reference_verdict` and :func:`audit_attribution` — the law's converged reference replays the
  start(s) (:mod:`pptnc_proof.analysis.fidelity`), and each outcome gets a
  :class:`pptnc_proof.evidence.AttributionVerdict` word (mapped to the verdict of the claim "this outcome is
  the law's" by :func:`pptnc_proof.evidence.attribution_verdict`).
"""

from pptnc_proof.evidence import AttributionVerdict, attribution_verdict

__all__ = ["SATURATION_FAILS", "TRACKING_FAILS", "settles", "attribution", "run_failures", "loop_gain_hint",
           "reference_outcome", "reference_verdict", "audit_attribution"]

#: A joint saturated (``|τ| ≥ τ_max``) at least this fraction of the run FAILS.
SATURATION_FAILS = 0.5
#: A joint whose max |e1| after T_c exceeds this many times tol FAILS (does not track).
TRACKING_FAILS = 10


def settles(joint_metrics, Tc):
    """True when every joint is within the tolerance from some time ≤ T_c to the end of the run.

    Parameters
    ----------
    joint_metrics : list of dict
        From :func:`pptnc_proof.dynamics.metrics.metrics`.
    Tc : float

    Returns
    -------
    bool
    """
    return all(m["settling_time"] is not None and m["settling_time"] <= Tc for m in joint_metrics)


def attribution(record, joint_metrics, tol):
    """Which system the run's result is about, in one sentence.

    A digital run is one implementation of the law (a control period and a
    named update scheme); whether a failure to settle belongs to that
    implementation or to the law itself is decided by the law's converged
    reference (``--reference``, or ``pptnc fidelity``).

    Parameters
    ----------
    record : pptnc_proof.dynamics.record.SimulationRecord
    joint_metrics : list of dict
    tol : float

    Returns
    -------
    str
    """
    if settles(joint_metrics, record.Tc):
        return f"{record.system}: settles within {tol:g} rad by T_c = {record.Tc:g} s"
    text = f"{record.system}: does not settle within {tol:g} rad by T_c = {record.Tc:g} s"
    if record.mode == "digital":
        return (text + "; this is a finding about this implementation, not yet about the law: "
                "`pptnc simulate --reference` replays the start on the law's converged reference")
    return text + " (a fixed step: `pptnc simulate --reference` certifies a step for the law)"


def run_failures(scenario, record, joint_metrics, tol, arm=None):
    """Plain statements of what fails in a run (saturation, no tracking after T_c); empty when nothing does.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    joint_metrics : list of dict
    tol : float
    arm : pptnc_proof.dynamics.arms.Arm, optional
        The simulated arm (its input gain bound enters the loop-gain hint).

    Returns
    -------
    list of str
    """
    messages = []
    for i, m in enumerate(joint_metrics):
        if m["saturated_fraction"] >= SATURATION_FAILS:
            messages.append(f"joint {i + 1} is saturated {100 * m['saturated_fraction']:.0f}% of the run "
                            f"(|tau| >= tau_max = {record.tau_max[i]:g} N m)")
        error = m["max_abs_error_after_Tc"]
        if error is not None and error > TRACKING_FAILS * tol:
            messages.append(f"joint {i + 1} does not track: max |e1| after T_c = {error:.3g} rad "
                            f"(> {TRACKING_FAILS} x tol = {TRACKING_FAILS * tol:g} rad)")
    if messages:
        hint = loop_gain_hint(scenario, record.dt, tol, arm)
        if hint:
            messages.append(hint)
    return messages


def loop_gain_hint(scenario, dt, tol, arm=None):
    """The checker's sampled-loop violations at the run's control period, as one hint, or None.

    Reuses :func:`pptnc_proof.analysis.checker.loop_analysis` and
    :func:`~pptnc_proof.analysis.checker.sampling_findings` (eqs. (26)-(27),
    (36)-(37) [recon]) with the arm's input gain bound ``b̄ = max (M⁻¹)_ii``,
    as ``pptnc check`` does. Nothing is said when the sampled loops are fine
    at this period (the failure then has another cause, e.g. the torque limits).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    dt : float
        The run's control period, s.
    tol : float
    arm : pptnc_proof.dynamics.arms.Arm, optional

    Returns
    -------
    str or None
    """
    from dataclasses import replace

    from pptnc_proof.analysis.checker import DEFAULT_SAMPLES, loop_analysis, sampling_findings

    s = _loop_gain_factor(scenario)
    if s is None:
        return None
    b_bar = None
    if arm is not None:
        from pptnc_proof.dynamics.arms.analysis import inverse_inertia_diagonal_bounds

        b_bar = [float(b) for b in inverse_inertia_diagonal_bounds(arm, DEFAULT_SAMPLES, 0)[1]]
    at_dt = replace(scenario, simulation=replace(scenario.simulation, dt=dt))
    try:
        findings = sampling_findings(at_dt, loop_analysis(at_dt, s, b_bar), s, tol)
    except (ArithmeticError, ValueError):
        return None
    violations = [f for f in findings if f.severity == "violation"]
    if not violations:
        return None
    return ("the sampled loops cannot settle at this control period: "
            + "; ".join(f"{f.message} ({f.suggestion})" if f.suggestion else f.message for f in violations)
            + "; `pptnc check --suggest` proposes gains with the same alpha, beta, gamma")


def _loop_gain_factor(scenario):
    """``s = γ/T_c`` of the scenario, or None when γ is undefined."""
    from pptnc_proof.dynamics.plant import loop_gain
    from pptnc_proof.errors import PPTNCError

    try:
        return loop_gain(scenario.controller)
    except PPTNCError:
        return None


def reference_outcome(law_settles, run_settles, law_system, run_system, reason=""):
    """The attribution of one run against the law's converged reference from the same start, and a sentence.

    Parameters
    ----------
    law_settles : bool or None
        Whether the converged reference settles (None: it did not converge).
    run_settles : bool
        Whether the run settles.
    law_system, run_system : str
        The two systems in words.
    reason : str, optional
        Why the reference did not converge.

    Returns
    -------
    tuple
        ``(AttributionVerdict, statement)``: ``agree``, ``discretization`` (the law settles, the run does
        not), ``implementation settles, law does not`` or ``cannot tell``.
    """
    if law_settles is None:
        return AttributionVerdict.CANNOT_TELL, (f"{law_system}: the reference did not converge ({reason}); whether "
                                                "the law settles from this start cannot be told")
    if law_settles == run_settles:
        return AttributionVerdict.AGREE, (f"{law_system} {'settles' if law_settles else 'does not settle'} from this "
                                          f"start too: {run_system} agrees with the law")
    if law_settles:
        return AttributionVerdict.DISCRETIZATION, (f"{law_system} settles from this start: the failure belongs to "
                                                   f"{run_system}, not to the law")
    return AttributionVerdict.IMPLEMENTATION_ONLY, (f"{law_system} does not settle from this start, although "
                                                    f"{run_system} does")


def reference_verdict(plant, record, joint_metrics, tol, budget, progress=None):
    """The law's converged reference from the run's start, and what it says about the run.

    Parameters
    ----------
    plant : pptnc_proof.dynamics.plant.ResolvedScenario
    record : pptnc_proof.dynamics.record.SimulationRecord
        The run (its start is the first row).
    joint_metrics : list of dict
    tol : float
    budget : float
        Wall seconds for the reference.
    progress : callable, optional

    Returns
    -------
    dict
        ``reference`` (:meth:`pptnc_proof.analysis.fidelity.ConvergedRun.to_json`),
        ``verdict`` (an :class:`~pptnc_proof.evidence.AttributionVerdict`: :func:`reference_outcome`),
        ``evidence_verdict`` (the verdict of "this outcome is the law's",
        :func:`~pptnc_proof.evidence.attribution_verdict`) and a one-line ``statement``.
    """
    from pptnc_proof.analysis.fidelity import converged_reference

    start = (record.q[:1, 0], record.dq[:1, 0])
    ref = converged_reference(plant, start, tol, max_seconds=budget, progress=progress)
    verdict, statement = reference_outcome(ref.settles()[0], settles(joint_metrics, record.Tc), ref.system,
                                           record.system, ref.reason)
    return {"reference": ref.to_json(), "verdict": verdict, "evidence_verdict": attribution_verdict(verdict),
            "statement": statement}


def audit_attribution(scenario, result, tol, budget):
    """The nominal start and the Monte Carlo starts attributed to a system (:func:`pptnc_proof.analysis.fidelity.attribute`).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    result : pptnc_proof.analysis.audit.AuditResult
    tol : float
    budget : float
        Wall seconds for the law's reference.

    Returns
    -------
    dict
        :meth:`pptnc_proof.analysis.fidelity.Attribution.to_json` with the
        starts (index 0 is the nominal start, then the Monte Carlo members)
        and a ``counts`` summary per :class:`~pptnc_proof.evidence.AttributionVerdict` word
        (``settles``, ``discretization``, ``law``, ``cannot tell``).
    """
    import numpy as np

    from pptnc_proof.analysis.fidelity import attribute, fidelity_starts

    q0, dq0 = fidelity_starts(scenario, 0)
    mc = result.monte_carlo
    if mc is not None:
        q0, dq0 = np.vstack([q0, mc.q0]), np.vstack([dq0, mc.dq0])
    found = attribute(scenario, (q0, dq0), tol=tol, max_seconds=budget)
    data = found.to_json()
    data["starts"] = {"q0": q0.tolist(), "dq0": dq0.tolist(), "order": "the nominal start, then the Monte Carlo members"}
    words = (AttributionVerdict.SETTLES, AttributionVerdict.DISCRETIZATION, AttributionVerdict.LAW,
             AttributionVerdict.CANNOT_TELL)
    data["verdicts"] = [AttributionVerdict(v) for v in data["verdicts"]]
    data["counts"] = {str(word): data["verdicts"].count(word) for word in words}
    return data
