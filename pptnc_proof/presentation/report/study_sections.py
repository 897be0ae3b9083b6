"""The report's sections on the studies: the simulated system, the nine-joint study of Sect. 4.2 repeated on
the report's arm, the fidelity study (the law against its implementations) and the paper's experiment (Sect. 5).

Part of the report context (:mod:`pptnc_proof.presentation.report.context`).
"""

from pptnc_proof.presentation.report.latex import LatexSafe, escape_latex, format_number, format_plain, prose_latex
from pptnc_proof.presentation.report.cells import _audit_get, _max_metric, mark

__all__ = ["system_name", "arm_study_block", "fidelity_block", "experiment_block"]

def system_name(simulation):
    """Which system a run of these ``[simulation]`` settings is: the law at a fixed step, or an implementation.

    Parameters
    ----------
    simulation : pptnc_proof.input.params.SimulationSpec

    Returns
    -------
    str
        ``"the 5 ms implementation, scheme implicit"`` or ``"the law (continuous, RK4 at h = 0.005 s)"``.
    """
    if simulation.mode == "digital":
        return f"the {format_plain(simulation.dt * 1e3)} ms implementation, scheme {simulation.scheme}"
    return f"the law (continuous, RK4 at h = {format_plain(simulation.dt)} s)"


def _simulation_note(variant):
    """One sentence on the nominal run of a variant."""
    sim = variant.scenario.simulation
    head = (f"{system_name(sim)}"
            + (f" ({sim.substeps} RK4 sub-steps of the arm per period)" if sim.mode == "digital" else "")
            + f", {format_plain(sim.duration)} s simulated")
    if variant.failure:
        return prose_latex(head + ". " + variant.failure)
    worst = _max_metric(variant, "max_abs_error_after_Tc")
    saturated = _max_metric(variant, "saturated_fraction")
    return prose_latex(head + f"; max |e1| after T_c over the joints: {format_plain(worst)} rad; "
                        f"saturated {format_plain(saturated)} of the time (worst joint).")


def _settling_note(variant):
    """One sentence on the Monte Carlo run of a variant."""
    settling = _audit_get(variant, "settling")
    if not settling:
        return prose_latex(variant.failure or "no Monte Carlo run.")
    return prose_latex(f"{format_plain(settling.get('samples'))} initial states drawn (seed "
                        f"{variant.provenance.seed}) from the box of [initial] around the reference start, "
                        f"simulated as one batch by {system_name(variant.scenario.simulation)}. A start that "
                        "does not settle here is a finding about that system; whether the law itself settles "
                        "from such starts is the subject of the section on the law and its implementations.")


def _seconds(value):
    """A time in seconds as text, or "--" when not available."""
    return "--" if value is None else format_plain(value) + " s"


def _components(values):
    """Three components as numbers separated by commas (LaTeX), or "--"."""
    return "--" if values is None else ", ".join(str(format_number(v, 3)) for v in values)


def _arm_study_row(joint):
    """One joint of the Sect. 4.2 study: settling, errors after the window and T_c, time at the torque limit."""
    if joint["first_saturated_s"] is None:
        span = prose_latex("never")
    else:
        span = LatexSafe(f"{format_number(joint['first_saturated_s'])}--{format_number(joint['last_saturated_s'])}")
    return {"joint": LatexSafe(_code(joint["name"])), "tau_max": format_number(joint.get("tau_max")),
            "settling": format_number(joint["settling_time"]) if joint["settling_time"] is not None
            else prose_latex("not settled"),
            "after": format_number(joint["max_abs_error_after_rad"]),
            "after_Tc": format_number(joint["max_abs_error_after_Tc_rad"]),
            "saturated": format_number(joint["saturated_time_s"]), "span": span}


def _code(name):
    """A joint or frame name in typewriter type (escaped)."""
    return r"\texttt{" + escape_latex(name) + "}"


def _arm_study_findings(study):
    """The sentences under one variant's Sect. 4.2 table: convergence, saturation, the end effector."""
    joints, after, tol = study["joints"], format_plain(study["after_s"]), study["tol"]
    errors = [(j["max_abs_error_after_rad"], j["name"]) for j in joints if j["max_abs_error_after_rad"] is not None]
    out = []
    if errors:
        worst, name = max(errors)
        within = [j for j in joints if j["max_abs_error_after_rad"] is not None and j["max_abs_error_after_rad"] < tol]
        head = (f"Every joint is within {format_plain(tol)} rad from t = {after} s on"
                if len(within) == len(joints) else
                f"{len(joints) - len(within)} of {len(joints)} joints are not within {format_plain(tol)} rad "
                f"from t = {after} s on")
        out.append(prose_latex(f"{head} (largest: {format_plain(worst)} rad,") + " " + _code(name) + ").")
    else:
        out.append(prose_latex(f"The run ends before t = {after} s."))
    saturating = [j for j in joints if j["first_saturated_s"] is not None]
    if saturating:
        last = max(j["last_saturated_s"] for j in saturating)
        out.append(prose_latex(f"{len(saturating)} of {len(joints)} joints reach their torque limit (")
                   + ", ".join(_code(j["name"]) for j in saturating)
                   + prose_latex(f"); the last saturated sample is at t = {format_plain(last)} s."))
    else:
        out.append(prose_latex("No joint reaches its torque limit."))
    frame = (" (frame " + _code(study["frame"]) + ")") if study.get("frame") else ""
    for key in ("after", "after_Tc"):
        ee = study["end_effector"][key]
        out.append("End effector" + frame + prose_latex(f", t ≥ {format_plain(ee['from_s'])} s:") + " "
                   + (prose_latex("the run ends before.") if ee["max_position_norm_m"] is None else
                      "largest position error " + format_number(ee["max_position_norm_m"]) + " m (per axis x, y, z: "
                      + _components(ee["max_position_error_m"]) + " m), largest attitude error (roll, pitch, yaw) "
                      + _components(ee["max_attitude_error_deg"]) + prose_latex("°.")))
    return LatexSafe(" ".join(str(part) for part in out))


def arm_study_block(variants):
    """The nine-joint study of Sect. 4.2 repeated on the report's arm, or None when no variant has it.

    Parameters
    ----------
    variants : list of VariantResult
        Variants with ``arm_study`` (:func:`pptnc_proof.presentation.report.collect.arm_study`) for
        arms of more than two joints.

    Returns
    -------
    dict or None
        ``{"intro", "after", "groups", "evidence"}``; one group per variant
        (``{"label", "name", "rows", "findings", "missing"}``), one row per
        joint (``{"joint", "tau_max", "settling", "after", "after_Tc",
        "saturated", "span"}``); every string escaped, every number the study's.
    """
    studies = [v.arm_study for v in variants if v.arm_study]
    if not studies:
        return None
    first = studies[0]
    after, tol = format_plain(first["after_s"]), format_plain(first["tol"])
    intro = (f"Sect. 4.2 studies the nine-joint arm from its nominal start: whether every joint's error converges "
             f"within {after} s, when the actuators saturate, and the end-effector error. The same quantities for "
             "this report's arm, from the nominal run of the section on the simulation: per joint the settling "
             f"time (the first sample after which |e1| < {tol} rad), max |e1| over the samples t ≥ {after} s and "
             "t ≥ T_c, and the time the commanded torque spends at its limit (each sample with |τ| ≥ τ_max counts "
             "its control period, over which the torque is held) with the first and last saturated sample; the "
             "end-effector error is the forward kinematics of q against that of q_d (Pinocchio's, for a loaded "
             "URDF), the attitude error the roll, pitch and yaw of the rotation from the desired to the actual "
             "end-effector frame.")
    groups = []
    for v in variants:
        study = v.arm_study
        groups.append({"label": escape_latex(v.label), "name": escape_latex(v.scenario.name),
                       "rows": [_arm_study_row(j) for j in study["joints"]] if study else [],
                       "findings": _arm_study_findings(study) if study else None,
                       "missing": None if study else prose_latex(v.failure or "The study was not computed.")})
    return {"intro": prose_latex(intro), "after": format_number(first["after_s"]), "groups": groups,
            "evidence": prose_latex(f"Evidence: {first['evidence']}.")}


def _fidelity_count(entry):
    """``"settling/samples"`` of a fidelity JSON entry."""
    return f"{entry['settling']}/{entry['samples']}"


def _fidelity_error(value):
    """The worst error after T_c, or "a start diverged"."""
    return "a start diverged" if value is None else format_plain(value) + " rad"


def fidelity_block(variant):
    """The section on the law and its implementations for one variant, or None without a study.

    Parameters
    ----------
    variant : VariantResult

    Returns
    -------
    dict or None
        ``{"label", "name", "intro", "rows", "period_rows", "verdict"}``; rows
        are ``{"system", "settling", "worst", "agrees"}`` (escaped text).
    """
    data = variant.fidelity
    if not data:
        return None
    ref = data["reference"]
    rows = [{"system": prose_latex(ref["system"]), "settling": prose_latex(_fidelity_count(ref["outcome"])),
             "worst": prose_latex(_fidelity_error(ref["outcome"]["worst_error_after_Tc"])),
             "agrees": prose_latex(f"{ref['converged']}/{ref['samples']} converged")}]
    for run in data["schemes"]:
        rows.append({"system": prose_latex(run["system"]), "settling": prose_latex(_fidelity_count(run)),
                     "worst": prose_latex(_fidelity_error(run["worst_error_after_Tc"])),
                     "agrees": prose_latex(f"{run['agrees_with_reference']}/{run['samples']}")})
    period_rows = [{"system": prose_latex(run["system"]), "settling": prose_latex(_fidelity_count(run)),
                    "worst": prose_latex(_fidelity_error(run["worst_error_after_Tc"])),
                    "agrees": prose_latex(f"{run['agrees_with_reference']}/{run['samples']}")}
                   for run in data["periods"]]
    agreement = ref["agreement"]
    intro = (f"{data['samples']} starts: the nominal one, then draws (seed {variant.provenance.seed}) from the box "
             f"of [initial]. The law is the continuous closed loop integrated by classical RK4 (controller states "
             f"in the ODE) at steps halved from T_s/4 until two resolutions agree on every start: settling within "
             f"{format_plain(data['tol'])} rad by T_c, the worst error after T_c (within "
             f"{format_plain(agreement['error_rtol'] * 100)} % + {format_plain(agreement['error_atol'])} rad), "
             f"the settling time (within {format_plain(agreement['settling_atol_s'])} s) and the saturated "
             f"fraction (within {format_plain(agreement['saturation_atol'])}); metrics on the control-period grid. "
             f"Reference: {ref['reason']} after {format_plain(ref['seconds'])} s.")
    failing = [run for run in data["schemes"] if run["discretization_failures"]]
    verdict = (f"Schemes that agree with the law on every start at the scenario's period: "
               f"{', '.join(data['agreeing_schemes']) or 'none'}; the scenario runs {data['default_scheme']}.")
    if failing:
        verdict += " " + "; ".join(f"{run['system']} fails on {len(run['discretization_failures'])} starts where "
                                   "the law settles" for run in failing) + (
            ": those are discretization failures, not counterexamples to Theorem 1.")
    return {"label": variant.label, "name": variant.scenario.name, "intro": prose_latex(intro), "rows": rows,
            "period_rows": period_rows, "verdict": prose_latex(verdict)}


def _degrees(value):
    """An angle in degrees as text, or "--" when not available."""
    return "--" if value is None else format_plain(value) + "°"


def _period_text(dt):
    """A control period in milliseconds (``"5 ms"``)."""
    return format_plain(dt * 1e3) + " ms"


def _experiment_run_row(run):
    """One table row of the experiment study: one design at one control period."""
    if run["max_abs_error_after_deg"] is None:
        target = LatexSafe("--")
    else:
        target = LatexSafe(mark(bool(run["meets_target"])) + " " + ("met" if run["meets_target"] else "not met"))
    if run["s2_orbit_bounded"]:
        ripple = format_number(run["s2_ripple_rad"])
    else:
        ripple = prose_latex("no bounded orbit")
    return {"system": prose_latex(run["system"]),
            "error": format_number(run["max_abs_error_after_deg"]) if run["failure"] is None
            else prose_latex(run["failure"]),
            "target": target, "joint": format_number(run["worst_joint"]),
            "saturated": format_number(run["saturated_fraction"]),
            "practical": prose_latex(run["practical"] or "--"),
            "s2_gain": format_number(run["s2_loop_gain"]), "s2_ripple": ripple}


def _experiment_bound_row(design):
    """The Theorem 1 row of one design: r2, α, β, γ, γ_required, the settling bound against T_c."""
    within = design["bound_within_Tc"]
    hypotheses = prose_latex(f"hypotheses {design['hypotheses'] or 'not evaluated'}")
    if within is None:
        verdict = hypotheses
    else:
        verdict = LatexSafe(mark(bool(within)) + (r" $\le T_c$; " if within else r" $> T_c$; ") + hypotheses)
    return {"design": LatexSafe(r"\texttt{" + escape_latex(design["scenario"]) + "}"),
            "r2": format_number(design["r2"]),
            "alpha": LatexSafe(format_number(design["alpha"]) + " (" + prose_latex(design["alpha_branch"] or "--")
                               + ")"),
            "beta": LatexSafe(format_number(design["beta"]) + " (" + prose_latex(design["beta_branch"] or "--")
                              + ")"),
            "gamma": format_number(design["gamma"]), "gamma_required": format_number(design["gamma_required"]),
            "bound": format_number(design["guaranteed_settling_time"]), "Tc": format_number(design["Tc"]),
            "verdict": verdict}


def _bound_sentence(design):
    """Theorem 1's settling bound of one design against T_c, in one sentence."""
    bound, Tc = design["guaranteed_settling_time"], design["Tc"]
    head = f"{design['scenario']} (r2 = {format_plain(design['r2'])}): "
    if bound is None or Tc is None:
        return head + "Theorem 1's settling bound is not computable (see the checker's hypotheses)."
    branches = (f"α = {format_plain(design['alpha'])} is set by {design['alpha_branch']} and "
                f"β = {format_plain(design['beta'])} by {design['beta_branch']}")
    if bound > Tc:
        return (head + f"Theorem 1's own settling bound T_c·γ_required/γ = {format_plain(bound)} s exceeds "
                f"T_c = {format_plain(Tc)} s (hypotheses level: {design['hypotheses']}); {branches}, and the "
                "bound depends on the gains only through α and β, so a retuning that keeps them (as pptnc tune "
                "does by default, --keep alpha,beta,gamma) keeps the bound.")
    return (head + f"the bound is {format_plain(bound)} s ≤ T_c = {format_plain(Tc)} s ({branches}); the "
            f"hypotheses level: {design['hypotheses']}.")


def _worst_joints_text(design, run, count=3):
    """The joints with the largest errors of a run, with their errors and the share of τ_max their reference needs."""
    per_joint = run["per_joint_deg"] or []
    ratio = design.get("reference_torque_ratio") or []
    order = sorted(range(len(per_joint)), key=lambda j: -per_joint[j])[:count]
    parts = []
    for j in order:
        share = f", reference torque {format_plain(ratio[j] * 100, 3)} % of τ_max" if j < len(ratio) and \
            ratio[j] is not None else ""
        parts.append(f"joint {j + 1}: {_degrees(per_joint[j])}{share}")
    return "; ".join(parts)


def _s2_text(run):
    """The checker's s2-loop numbers of one run in words: gain, and the ripple of its orbit (if any)."""
    gain = format_plain(run["s2_loop_gain"])
    if not run["s2_orbit_bounded"]:
        return gain + " with no bounded orbit"
    if not run["s2_ripple_rad"]:
        return gain + " (below 2: no chattering orbit)"
    return f"{gain} with a position ripple h·A of {format_plain(run['s2_ripple_rad'])} rad"


def _experiment_explanation(study):
    """The sentences under the experiment table: what meets the target, where the error sits, what limits it."""
    designs = study["designs"]
    target = _degrees(study["target_deg"])
    after = format_plain(study["after_s"])
    out = []
    first_period = study["periods_s"][0]
    met = [d for d in designs if d["runs"] and d["runs"][0]["meets_target"]]
    missed = [d for d in designs if d["runs"] and not d["runs"][0]["meets_target"]]
    verdict = f"At {_period_text(first_period)} the target (below {target} after {after} s) is "
    if met:
        verdict += "met by " + ", ".join(f"{d['scenario']} ({_degrees(d['runs'][0]['max_abs_error_after_deg'])}, "
                                         f"{d['runs'][0]['system']})" for d in met)
    else:
        verdict += "met by none of the designs"
    if missed:
        verdict += "; it is not met by " + ", ".join(
            f"{d['scenario']} ({_degrees(d['runs'][0]['max_abs_error_after_deg'])}, worst joint "
            f"{format_plain(d['runs'][0]['worst_joint'])} saturated "
            f"{format_plain(d['runs'][0]['saturated_fraction'])} of the run, practical level "
            f"{d['runs'][0]['practical']})" for d in missed)
    out.append(prose_latex(verdict + "."))
    design = (met or designs)[-1]
    runs = [r for r in design["runs"] if r["per_joint_deg"]]
    if runs:
        first, last = runs[0], runs[-1]
        text = (f"Where the error sits ({design['scenario']}, {first['system']}): {_worst_joints_text(design, first)}. "
                "The residual error sits in the gravity-loaded pitch joints, and the law has no integral action to "
                "remove it. At the paper's period the stiffness that would remove it is capped by the sampled s2 "
                "loop, which the checker's practical level bounds: there its largest loop gain h·b̄·max u/s2 is "
                f"{_s2_text(first)}")
        if last is not first:
            text += (f", against {_s2_text(last)} at {_period_text(last['dt'])}. A shorter period lifts the cap; "
                     f"with these gains unchanged the error goes from {_degrees(first['max_abs_error_after_deg'])} at "
                     f"{_period_text(first['dt'])} to {_degrees(last['max_abs_error_after_deg'])} at "
                     f"{_period_text(last['dt'])}")
        out.append(prose_latex(text + "."))
    return out


def experiment_block(study):
    """The section on the paper's experiment (Sect. 5) from the study's JSON, or None without a study.

    Parameters
    ----------
    study : dict or None
        :func:`pptnc_proof.presentation.report.collect.run_experiment_study`'s result.

    Returns
    -------
    dict or None
        ``{"period", "after", "target", "intro", "groups", "bound_rows", "bounds", "explanation",
        "evidence"}``: the table, one group per design (``{"design",
        "scheme", "rows"}``) with one row per control period (``{"system",
        "error", "target", "joint", "saturated", "practical", "s2_gain",
        "s2_ripple"}``), Theorem 1's rows and sentences per design, the
        explanation paragraphs; every string escaped, every number computed
        from the study.
    """
    if not study:
        return None
    designs = study["designs"]
    files = "; ".join(f"{d['scenario']}: {d['mode']}, scheme {d['scheme']}, {format_plain(d['duration'])} s"
                      for d in designs)
    periods = ", ".join(_period_text(dt) for dt in study["periods_s"])
    paper_period = _period_text(designs[0]["dt_file"]) if designs else "--"
    intro = (f"Sect. 5 claims a steady joint error below {_degrees(study['target_deg'])} within "
             f"{format_plain(study['after_s'])} s on the nine-joint arm at a {paper_period} control period. Each "
             f"bundled file of the experiment is simulated from its nominal start with its own [simulation] settings "
             f"({files}), only the control period changed ({periods}). The error is max |e1| over the joints and the "
             f"recorded samples t ≥ {format_plain(study['after_s'])} s, in degrees; the saturated fraction is that "
             "of the joint with the largest error, over the whole run; the practical level and the sampled s2 loop's "
             "largest gain and position ripple h·A are the checker's at each period.")
    groups = [{"design": LatexSafe(r"\texttt{" + escape_latex(d["scenario"]) + "}"),
               "scheme": prose_latex(f"scheme {d['scheme']} (the file's)"),
               "rows": [_experiment_run_row(run) for run in d["runs"]]} for d in designs]
    return {"period": prose_latex(paper_period), "after": format_number(study["after_s"]),
            "target": prose_latex(_degrees(study["target_deg"])), "intro": prose_latex(intro), "groups": groups,
            "bound_rows": [_experiment_bound_row(d) for d in designs],
            "bounds": [prose_latex(_bound_sentence(d)) for d in designs],
            "explanation": _experiment_explanation(study),
            "evidence": prose_latex(f"Evidence: {study['evidence']}.")}
