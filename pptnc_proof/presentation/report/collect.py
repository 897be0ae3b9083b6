"""Run the toolkit's computations for one report variant (no files written).

For one scenario: the checker (exactly :func:`pptnc_proof.analysis.checker.check`, the
computation behind ``pptnc check --json``), the certified enclosures
(:func:`pptnc_proof.theory.theorem.certified_constants`), the nominal simulation
and its metrics and figures (:mod:`pptnc_proof.dynamics.simulate`,
:mod:`pptnc_proof.dynamics.metrics`, :mod:`pptnc_proof.presentation.figures`), the audit
(:func:`pptnc_proof.analysis.audit.audit`, the computation behind
``pptnc audit --json``, with the same samples and seed), the proof check
(:func:`pptnc_proof.analysis.proof_check.prove_scenario`, behind ``pptnc prove
--json``), and, when the checker finds a violation, the parameter set
``pptnc check --suggest`` proposes, and the fidelity study of the law against
its digital schemes (:func:`pptnc_proof.analysis.fidelity.fidelity_study`, the
computation behind ``pptnc fidelity --json``). Nothing is re-implemented here.

For the nine-joint report, :func:`run_experiment_study` also simulates the
paper's experiment (Sect. 5: a steady joint error below 0.2° within 6 s at
a 5 ms control period) with the bundled ``paper-experiment`` and
``paper-experiment-tuned`` files at several control periods, each file with
its own digital scheme, next to the checker's Theorem 1 constants and
sampled-loop numbers at each period.

For an arm of more than two joints, :func:`arm_study` repeats the paper's
nine-joint study (Sect. 4.2: convergence, saturation time, end-effector
error) on the nominal run of the report's own arm.
"""

from dataclasses import dataclass, field

from pptnc_proof.output import cached_json
from pptnc_proof.errors import DivergenceError, PPTNCError

__all__ = ["VariantComputation", "lemma_obligations", "run_check", "run_simulation", "ARM_STUDY_AFTER",
           "ARM_STUDY_EVIDENCE", "arm_study", "run_audit",
           "run_suggest", "run_proof", "run_fidelity", "fidelity_samples", "compute_variant",
           "EXPERIMENT_SCENARIOS", "EXPERIMENT_PERIODS", "EXPERIMENT_TARGET_DEG", "EXPERIMENT_AFTER",
           "EXPERIMENT_EVIDENCE", "run_experiment_study"]


@dataclass(frozen=True)
class VariantComputation:
    """JSON-ready results of one variant, and the figures (matplotlib) to save.

    Attributes
    ----------
    results : dict
        ``{"check", "certified", "metrics", "arm_study", "audit", "suggestion", "failure", "proof",
        "fidelity"}``.
    figures : dict
        Figure kind -> matplotlib figure.
    """

    results: dict
    figures: dict = field(default_factory=dict)


def lemma_obligations(samples=200, seed=0):
    """Discharge every obligation of Lemmas 1-5 and of the proof's elementary bounds (reused from the result cache
    when the code, the options and the libraries are unchanged and every obligation held).

    Parameters
    ----------
    samples : int, optional
        Samples of each sampled counterexample search.
    seed : int, optional
        Seed of those searches.

    Returns
    -------
    list of (str, lemmas.base.Obligation)
        Lemma name and obligation, in the lemmas' order.
    """
    import importlib.metadata

    import lemmas
    from lemmas.base import Obligation

    def compute():
        return [[lemma.name.split(":")[0], ob.as_dict()] for lemma in lemmas.ALL
                for ob in lemma.verify(samples=samples, seed=seed)]

    versions = {name: importlib.metadata.version(name)
                for name in ("sympy", "mpmath", "python-flint", "z3-solver", "numpy", "scipy")}
    found, _ = cached_json("lemma-obligations", {"samples": int(samples), "seed": int(seed), "versions": versions},
                           compute, store=lambda value: all(ob["ok"] for _, ob in value))
    return [(name, Obligation(**ob)) for name, ob in found]


def run_check(scenario):
    """The checker's report and the certified constants.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    tuple (dict, dict or None)
        The ``pptnc check --json`` object and the arb enclosures (None when a
        hypothesis makes γ undefined).
    """
    from pptnc_proof.analysis.checker import check
    from pptnc_proof.theory.theorem import certified_constants

    report = check(scenario).as_dict()
    try:
        certified = certified_constants(scenario.controller)
    except (PPTNCError, ValueError, ZeroDivisionError):
        certified = None
    return report, certified


def _divergence_text(error):
    """A sentence on a diverged simulation."""
    joint = getattr(error, "joint", None)
    where = f" on joint {joint + 1}" if isinstance(joint, int) else ""
    return f"The nominal simulation diverged at t = {getattr(error, 'time', float('nan')):.4g} s{where}: {error.message}"


def run_simulation(scenario):
    """Simulate the nominal initial state; metrics, figures and the Sect. 4.2 study of the run.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    tuple (list of dict or None, dict, str or None, dict or None)
        Per-joint metrics, figure kind -> matplotlib figure, the divergence
        sentence (None when the run finished), and :func:`arm_study` of the
        run (None for two joints or without a finished run).
    """
    from pptnc_proof.presentation.figures import simulation_figures
    from pptnc_proof.dynamics.metrics import end_effector_errors, metrics
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.dynamics.simulate import simulate

    plant = resolve(scenario)
    arm, events = plant.arm, plant.events
    failure = None
    try:
        record = simulate(plant)
    except DivergenceError as error:
        record, failure = error.partial, _divergence_text(error)
    if record is None or record.t.size < 2:
        return None, {}, failure, None
    ee = end_effector_errors(record, arm) if arm.n > 2 else None
    figures = simulation_figures(record, arm=arm, events=events, ee_errors=ee)
    figures.pop("psi_norm", None)
    study = arm_study(record, arm) if arm.n > 2 and failure is None else None
    return metrics(record), figures, failure, study


#: Sect. 4.2 reports its nine-joint arm's tracking errors from this time on [s].
ARM_STUDY_AFTER = 4.0
#: What kind of evidence that study is.
ARM_STUDY_EVIDENCE = "simulated, nominal start, not a proof"


def _saturation_times(t, saturated):
    """Time at the torque limit (each saturated sample's period, the torque being held over it), first and last
    saturated sample times; ``(0.0, None, None)`` when no sample is saturated."""
    import numpy as np

    periods = np.diff(t, append=t[-1] + (t[-1] - t[-2]))
    hits = np.flatnonzero(saturated)
    if hits.size == 0:
        return 0.0, None, None
    return float(np.sum(periods[hits])), float(t[hits[0]]), float(t[hits[-1]])


def arm_study(record, arm, after=ARM_STUDY_AFTER, tol=None, b=0):
    """The paper's nine-joint study (Sect. 4.2) on one run: convergence, saturation time, end-effector error.

    Per joint: ``max |e1(t_k)|`` over the samples ``t_k >= after`` and over
    ``t_k >= T_c``, the settling time (:func:`pptnc_proof.dynamics.metrics.settling_time`,
    band ``tol``), and the time the commanded torque spends at its limit
    (``|tau| >= tau_max`` at a sample counts that sample's period, the torque
    being held over it) with the first and last saturated sample. The
    end-effector error is :func:`pptnc_proof.dynamics.metrics.end_effector_errors`
    (the arm's forward kinematics of ``q`` against that of ``q_d``; Pinocchio
    for a loaded URDF): its largest absolute components and norm, and the
    attitude error, over ``t_k >= after`` and ``t_k >= T_c``.

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
        Needs ``t``, ``e1``, ``tau``, ``q`` and ``q_d``.
    arm : pptnc_proof.dynamics.arms.Arm
        Provides ``end_effector`` (and ``joint_names``, ``end_effector_frame`` when it has them).
    after : float, optional
        Start of the convergence window [s] (Sect. 4.2: 4 s).
    tol : float, optional
        Settling band on ``|e1|`` [rad] (default :data:`pptnc_proof.dynamics.metrics.DEFAULT_TOL`).
    b : int, optional
        Batch member.

    Returns
    -------
    dict
        JSON-ready: ``{"after_s", "Tc", "tol", "duration", "evidence", "frame",
        "joints", "end_effector"}``; each joint ``{"name", "tau_max",
        "max_abs_error_after_rad", "max_abs_error_after_Tc_rad",
        "settling_time", "saturated_time_s", "first_saturated_s",
        "last_saturated_s"}`` (None where the run ends before the window or
        never settles / never saturates); ``end_effector`` maps ``"after"``
        and ``"after_Tc"`` to ``{"from_s", "max_position_error_m" (x, y, z),
        "max_position_norm_m", "max_attitude_error_deg" (roll, pitch, yaw)}``
        (values None when the run ends first).
    """
    import numpy as np

    from pptnc_proof.dynamics.metrics import DEFAULT_TOL, end_effector_errors, settling_time

    tol = DEFAULT_TOL if tol is None else float(tol)
    after = float(after)
    t = np.asarray(record.t)
    names = list(getattr(arm, "joint_names", None) or [f"joint {i + 1}" for i in range(record.n)])
    joints = []
    for i in range(record.n):
        error = np.abs(record.e1[:, b, i])
        window, window_Tc = t >= after, t >= record.Tc
        saturated_time, first, last = _saturation_times(t, np.abs(record.tau[:, b, i]) >= record.tau_max[i])
        joints.append({"name": str(names[i]), "tau_max": float(record.tau_max[i]),
                       "max_abs_error_after_rad": float(error[window].max()) if window.any() else None,
                       "max_abs_error_after_Tc_rad": float(error[window_Tc].max()) if window_Tc.any() else None,
                       "settling_time": settling_time(t, record.e1[:, b, i], tol),
                       "saturated_time_s": saturated_time, "first_saturated_s": first, "last_saturated_s": last})
    ee = end_effector_errors(record, arm, after=after, b=b)
    norm = np.linalg.norm(ee["position_error"], axis=-1)

    def window_errors(start):
        mask = t >= start
        if not mask.any():
            return {"from_s": float(start), "max_position_error_m": None, "max_position_norm_m": None,
                    "max_attitude_error_deg": None}
        return {"from_s": float(start),
                "max_position_error_m": np.abs(ee["position_error"][mask]).max(axis=0).tolist(),
                "max_position_norm_m": float(norm[mask].max()),
                "max_attitude_error_deg": np.abs(ee["attitude_error_deg"][mask]).max(axis=0).tolist()}

    frame = getattr(arm, "end_effector_frame", None)
    return {"after_s": after, "Tc": float(record.Tc), "tol": tol, "duration": float(t[-1]),
            "evidence": ARM_STUDY_EVIDENCE, "frame": None if frame is None else str(frame), "joints": joints,
            "end_effector": {"after": window_errors(after), "after_Tc": window_errors(record.Tc)}}


def run_audit(scenario, samples, seed):
    """The audit's JSON (the ``pptnc audit --json`` object) and its figures.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    samples, seed : int
        Monte Carlo initial states and their seed (as ``pptnc audit --samples --seed``).

    Returns
    -------
    tuple (dict or None, dict, str or None)
        The JSON object, figure kind -> matplotlib figure, and why the audit
        could not run (None when it ran).
    """
    import warnings

    from pptnc_proof.analysis.audit import audit
    from pptnc_proof.presentation.audit_figures import all_figures

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # solver accuracy notes; the audit reports its own
            result = audit(scenario, samples=samples, seed=seed, proof=True)
    except DivergenceError as error:
        return None, {}, "The audit's simulation diverged: " + _divergence_text(error)
    return result.to_json(), all_figures(result), None


def fidelity_samples(scenario, samples):
    """Box draws of a report's fidelity study: at most 20 (two- and three-joint arms) or 4 (more joints).

    The law's converged reference needs RK4 steps down to about T_s/32, so
    each start costs hundreds of times a digital run; the nine-joint arm
    (per-state dynamics) costs about nine times more per step again.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    samples : int
        The report's Monte Carlo samples.

    Returns
    -------
    int
    """
    from pptnc_proof.dynamics.plant import resolve

    cap = 20 if resolve(scenario).n <= 3 else 4
    return min(int(samples), cap)


def run_fidelity(scenario, samples, seed):
    """The fidelity study's JSON (the ``pptnc fidelity --json`` object), or None without samples.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    samples, seed : int
        The report's Monte Carlo options (the box draws are capped by
        :func:`fidelity_samples`; 0 runs no study).

    Returns
    -------
    tuple (dict or None, str or None)
        The JSON object and why it is missing (None when it ran or was not asked for).
    """
    from pptnc_proof.analysis.fidelity import fidelity_study

    draws = fidelity_samples(scenario, samples)
    if draws <= 0:
        return None, None
    try:
        return fidelity_study(scenario, samples=draws, seed=seed).to_json(), None
    except PPTNCError as error:
        return None, f"The fidelity study could not run: {error.message}"


def run_suggest(scenario, check_json):
    """What ``pptnc check --suggest`` proposes: its notes and the changed ``[controller]`` keys, as TOML.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    check_json : dict
        The checker's report (nothing is suggested when every level that ran holds).

    Returns
    -------
    str or None
    """
    if check_json["passed"]:
        return None
    from pptnc_proof.analysis.suggest import suggest_parameters

    try:
        suggestion = suggest_parameters(scenario)
    except PPTNCError as error:
        return f"# no suggestion: {error.message}"
    lines = [f"# {note}" for note in suggestion.notes] + ["[controller]  # only the changed keys"]
    lines += [f"{key} = {_toml_value(new)}  # was {_toml_value(old)}" for key, (old, new) in suggestion.changes.items()]
    return "\n".join(lines) + "\n" if suggestion.changes else None


def _toml_value(value):
    """A number or list of numbers as TOML (4 significant digits)."""
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def run_proof(scenario):
    """The proof check's JSON (the ``pptnc prove --json`` object) for the scenario's numbers (reused from the
    result cache when the same scenario was proved by the same code).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    dict or None
        None when the scenario's constants are undefined (the checker says why).
    """
    from pptnc_proof.analysis.proof_check import cached_scenario_proof
    from pptnc_proof.presentation.report.cache import input_digests

    try:
        return cached_scenario_proof(scenario, input_digests(scenario))
    except PPTNCError:
        return None


def compute_variant(scenario, samples, seed):
    """Every computation of one variant.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    samples, seed : int
        Monte Carlo options of the audit.

    Returns
    -------
    VariantComputation
    """
    check_json, certified = run_check(scenario)
    metrics_, sim_figures, sim_failure, study = run_simulation(scenario)
    audit_json, audit_figs, audit_failure = run_audit(scenario, samples, seed)
    fidelity_json, fidelity_failure = run_fidelity(scenario, samples, seed)
    failures = [text for text in (sim_failure, audit_failure, fidelity_failure) if text]
    results = {"check": check_json, "certified": certified, "metrics": metrics_, "arm_study": study,
               "audit": audit_json,
               "suggestion": run_suggest(scenario, check_json), "failure": " ".join(failures) or None,
               "proof": run_proof(scenario), "fidelity": fidelity_json}
    return VariantComputation(results=results, figures={**sim_figures, **audit_figs})


#: The bundled files of the paper's experiment (Sect. 5): published gains, then the tuned ones.
EXPERIMENT_SCENARIOS = ("paper-experiment", "paper-experiment-tuned")
#: Control periods of the experiment study [s]: the paper's 5 ms, then two shorter ones.
EXPERIMENT_PERIODS = (0.005, 0.002, 0.001)
#: Sect. 5's claim: a steady joint error below this many degrees ...
EXPERIMENT_TARGET_DEG = 0.2
#: ... from this time on [s].
EXPERIMENT_AFTER = 6.0
#: What kind of evidence the study is.
EXPERIMENT_EVIDENCE = "simulated, nominal start, not a proof"


def _finite(value):
    """Whether a JSON number is present and finite."""
    import math

    return value is not None and math.isfinite(float(value))


def _max_or_none(values):
    """The largest finite entry of a list (None and non-finite entries skipped), or None."""
    present = [float(v) for v in values or () if _finite(v)]
    return max(present) if present else None


def _sampled_loop_numbers(check_json):
    """The checker's s2-loop numbers at the run's period: largest gain, largest ripple h·A, the s2 findings."""
    constants = check_json["constants"]
    h = constants.get("control_period")
    floors = constants.get("chattering_floor_s2") or []
    codes = sorted({f["code"] for f in check_json["violations"] + check_json["warnings"]
                    if f["code"] in ("sampling-floor-s2", "discrete-loop-gain-s2")})
    practical = (check_json.get("ladder") or {}).get("practical") or {}
    return {"practical": practical.get("status"), "s2_loop_gain": _max_or_none(constants.get("loop_gain_s2")),
            "s2_ripple_rad": _max_or_none([h * a for a in floors if _finite(a)]) if h is not None else None,
            "s2_orbit_bounded": all(_finite(a) for a in floors), "s2_findings": codes}


def _experiment_run(scenario, after, target_deg, check_json=None):
    """One (design, period) of the study: the nominal run's error after ``after`` and the checker's loop numbers
    (``check_json``: the checker's report at this period when already computed)."""
    import math

    import numpy as np

    from pptnc_proof.analysis.checker import check
    from pptnc_proof.analysis.checker.empirical import system_description
    from pptnc_proof.dynamics.metrics import metrics
    from pptnc_proof.dynamics.simulate import simulate

    run = {"dt": scenario.simulation.dt, "system": system_description(scenario), "max_abs_error_after_rad": None,
           "max_abs_error_after_deg": None, "per_joint_deg": None, "worst_joint": None,
           "saturated_fraction": None, "meets_target": False, "failure": None}
    try:
        record = simulate(scenario, keep=("e1", "tau", "tau_sat"))
    except DivergenceError as error:
        run["failure"] = _divergence_text(error)
        if error.partial is not None:
            run["system"] = error.partial.system
        record = None
    if record is not None:
        run["system"] = record.system
        mask = record.t >= after
        if mask.any():
            per_joint = np.max(np.abs(record.e1[mask, 0, :]), axis=0)
            worst = int(np.argmax(per_joint))
            error_rad = float(per_joint[worst])
            run.update(max_abs_error_after_rad=error_rad, max_abs_error_after_deg=math.degrees(error_rad),
                       per_joint_deg=[math.degrees(float(v)) for v in per_joint], worst_joint=worst + 1,
                       saturated_fraction=metrics(record)[worst]["saturated_fraction"],
                       meets_target=bool(math.degrees(error_rad) < target_deg))
        else:
            run["failure"] = f"The run ends before t = {after:g} s."
    if check_json is None:
        check_json = check(scenario, simulate=False).as_dict()
    run.update(_sampled_loop_numbers(check_json))
    return run


def run_experiment_study(periods=EXPERIMENT_PERIODS, duration=None, scenarios=EXPERIMENT_SCENARIOS,
                         after=EXPERIMENT_AFTER, target_deg=EXPERIMENT_TARGET_DEG):
    """The paper's experiment (Sect. 5) simulated at several control periods, with Theorem 1's settling bound.

    Each bundled file is simulated from its nominal start with its own
    ``[simulation]`` settings (mode, update scheme ``eta_update``,
    sub-steps) and only the control period ``dt`` changed (and the duration,
    when given); the error is ``max |e1(t_k)|`` over the joints and the
    recorded samples ``t_k >= after``. At each period the checker
    (:func:`pptnc_proof.analysis.checker.check` without its empirical level)
    gives the sampled s2 loop's gain and position ripple; at the file's own
    period it gives Theorem 1's constants. Simulated evidence from one start,
    never a proof.

    Parameters
    ----------
    periods : sequence of float, optional
        Control periods [s], default 5, 2 and 1 ms.
    duration : float, optional
        Simulated time [s]; default each file's own.
    scenarios : sequence of str, optional
        Bundled scenario names (default :data:`EXPERIMENT_SCENARIOS`).
    after : float, optional
        Time [s] from which the error counts (Sect. 5: 6 s).
    target_deg : float, optional
        The target on that error, degrees (Sect. 5: 0.2).

    Returns
    -------
    dict
        JSON-ready: ``{"target_deg", "after_s", "periods_s", "evidence",
        "designs"}``; each design is ``{"scenario", "description",
        "sha256", "scheme", "dt_file", "duration", "r1", "r2", "Tc",
        "alpha", "alpha_branch", "beta", "beta_branch", "gamma",
        "gamma_required", "guaranteed_settling_time", "bound_within_Tc",
        "hypotheses", "reference_torque_ratio", "runs"}`` (the ratio: per
        joint, the largest share of τ_max the reference needs, from the
        checker) and each run ``{"dt", "system",
        "max_abs_error_after_rad", "max_abs_error_after_deg",
        "per_joint_deg", "worst_joint" (1-based, the joint of the largest
        error), "saturated_fraction" (of that joint, over the whole run),
        "meets_target" (error below ``target_deg``), "failure",
        "practical" (the checker's practical level at that period),
        "s2_loop_gain" (largest over the joints), "s2_ripple_rad" (largest
        position ripple h·A of a bounded s2 orbit), "s2_orbit_bounded",
        "s2_findings"}``.
    """
    from pptnc_proof.analysis.checker import check
    from pptnc_proof.input.scenarios import resolve_scenario

    designs = []
    for name in scenarios:
        scenario = resolve_scenario(name)
        own = check(scenario, simulate=False).as_dict()
        constants = own["constants"]
        bound, Tc = constants.get("guaranteed_settling_time"), constants.get("Tc")
        hypotheses = ((own.get("ladder") or {}).get("hypotheses") or {}).get("status")
        runs = [_experiment_run(scenario.with_simulation(dt=float(dt), duration=duration), after, target_deg,
                                own if duration is None and float(dt) == scenario.simulation.dt else None)
                for dt in periods]
        designs.append({
            "scenario": scenario.name, "description": scenario.description, "sha256": scenario.sha256,
            "scheme": scenario.simulation.scheme, "mode": scenario.simulation.mode,
            "dt_file": scenario.simulation.dt,
            "duration": scenario.simulation.duration if duration is None else float(duration),
            "r1": scenario.controller.r1, "r2": scenario.controller.r2, "Tc": Tc,
            **{key: constants.get(key) for key in ("alpha", "alpha_branch", "beta", "beta_branch", "gamma",
                                                   "gamma_required", "guaranteed_settling_time")},
            "bound_within_Tc": None if None in (bound, Tc) else bool(bound <= Tc),
            "hypotheses": hypotheses, "reference_torque_ratio": constants.get("reference_torque_ratio"),
            "runs": runs})
    return {"target_deg": float(target_deg), "after_s": float(after), "periods_s": [float(dt) for dt in periods],
            "evidence": EXPERIMENT_EVIDENCE, "designs": designs}
