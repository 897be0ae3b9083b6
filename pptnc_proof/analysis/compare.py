"""Run the PPTNC law and the comparators on one scenario and measure them alike.

Every controller is simulated by :func:`pptnc_proof.dynamics.simulate.simulate` on the
same scenario (arm, events, reference, disturbance, mode, step, torque
limits). Per controller and joint we report the metrics of
:func:`pptnc_proof.dynamics.metrics.metrics` (max |e| and RMS error after ``T_c``,
settling time to ``tol``, IAE, max |τ| commanded, saturated fraction) and,
when the scenario has ``[[arm.events]]`` (the load change of Sect. 4.1), the
peak |e| after the first event and the recovery time: the time from the
event to the first sample after which ``|e| < tol`` at every later sample.
The guaranteed settling time of each controller that has one is reported next
to the measurements: PPTNC (Theorem 1 with the powers of (62),
:func:`pptnc_proof.theory.theorem.theorem_constants`), SOPSMC (``T1 + T2``) and
SFSMC (Polyakov's bound; its exact supremum as well).
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field

import numpy as np

from pptnc_proof.errors import DivergenceError, InputError
from pptnc_proof.evidence import System

__all__ = [
    "ControllerRun",
    "Comparison",
    "resolve_controller_names",
    "load_change_metrics",
    "settling_guarantee",
    "run_comparison",
    "comparison_rows",
    "comparison_json",
]


@dataclass(frozen=True)
class ControllerRun:
    """One controller's run on the scenario.

    Attributes
    ----------
    name : str
        ``"pptnc"`` or a comparator name.
    record : pptnc_proof.dynamics.simulate.SimulationRecord
        The run (partial after a divergence).
    metrics : list of dict
        Per joint, :func:`pptnc_proof.dynamics.metrics.metrics`.
    load_change : list of dict or None
        Per joint ``peak_error_after_event``, ``recovery_time`` (None without events).
    guarantee : dict or None
        ``{"settling_bound": float, "source": str, ...}`` for controllers with one.
    diverged : dict or None
        ``{"time", "joint", "message"}`` when the run diverged.
    info : dict
        Extra facts (PID tuning result, ...).
    """

    name: str
    record: object
    metrics: list
    load_change: list | None
    guarantee: dict | None
    diverged: dict | None = None
    info: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Comparison:
    """All runs of one comparison.

    Attributes
    ----------
    scenario : str
        Scenario name.
    tol : float
        Settling / recovery tolerance on |e| (rad).
    mode : str
        Simulation mode.
    dt : float
        Step or control period (s).
    Tc : float
        The PPTNC's predefined time (metrics "after T_c" use it for every controller).
    event_time : float or None
        Time of the first ``[[arm.events]]`` entry.
    runs : tuple of ControllerRun
    pptnc_system : str
        Which PPTNC system ran: the law at a fixed RK4 step, or the
        implementation (control period and update scheme).
    """

    scenario: str
    tol: float
    mode: str
    dt: float
    Tc: float
    event_time: float | None
    runs: tuple
    pptnc_system: str = ""


def resolve_controller_names(text):
    """Parse ``--controllers a,b,...`` into comparator names (``all`` or empty: every one).

    Parameters
    ----------
    text : str or None
        Comma-separated names.

    Returns
    -------
    list of str
        Valid comparator names, in the given order, without duplicates.

    Raises
    ------
    InputError
        An unknown name, naming the nearest valid one.
    """
    from pptnc_proof.dynamics.comparators import COMPARATORS

    valid = list(COMPARATORS)
    if text is None or text.strip() in ("", "all"):
        return valid
    names = []
    for raw in text.split(","):
        name = raw.strip().lower()
        if not name or name == "pptnc":
            continue
        if name not in COMPARATORS:
            close = difflib.get_close_matches(name, valid, n=1, cutoff=0.0)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"unknown controller {raw.strip()!r}{hint} (valid: {', '.join(valid)})",
                             code="unknown-controller")
        if name not in names:
            names.append(name)
    return names


#: The load-change keys of a joint without a measurement (no event, or the run ends before it).
_NO_LOAD_CHANGE = {"peak_error_after_event": None, "recovery_time": None}


def _joint_load_change(run, i):
    """Joint ``i``'s load-change keys of ``run`` (None values without an event)."""
    return run.load_change[i] if run.load_change else _NO_LOAD_CHANGE


def load_change_metrics(record, event_time, tol):
    """Peak |e| after a load change and the time to recover to ``tol``.

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
        Needs ``e1``.
    event_time : float
        Time of the change (s).
    tol : float
        Tolerance on |e| (rad).

    Returns
    -------
    list of dict
        Per joint: ``peak_error_after_event`` (rad; None when the run ends
        before the event) and ``recovery_time`` (s after the event until
        ``|e| < tol`` for good; 0 when it never leaves the band; None when it
        has not recovered by the end of the run).
    """
    from pptnc_proof.dynamics.metrics import settling_time

    t = record.t
    mask = t > event_time
    if not mask.any():
        return [dict(_NO_LOAD_CHANGE) for _ in range(record.n)]
    out = []
    for i in range(record.n):
        e = record.e1[:, 0, i]
        settle = settling_time(t[mask], e[mask], tol)
        if np.all(np.abs(e[mask]) < tol):
            recovery = 0.0
        else:
            recovery = None if settle is None else max(0.0, float(settle) - float(event_time))
        out.append({"peak_error_after_event": float(np.max(np.abs(e[mask]))), "recovery_time": recovery})
    return out


def settling_guarantee(name, controller, scenario):
    """The settling-time guarantee a controller's own theory gives, if any.

    Parameters
    ----------
    name : str
        ``"pptnc"``, ``"sopsmc"``, ``"sfsmc"`` or another comparator.
    controller : object
        The controller (its ``gains``).
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    dict or None
        ``settling_bound`` (s), ``source``, ``conditions``.
    """
    if name == "pptnc":
        from pptnc_proof.errors import ConditionViolation
        from pptnc_proof.theory.theorem import theorem_constants

        try:
            constants = theorem_constants(scenario.controller)
        except ConditionViolation as error:
            return {"settling_bound": None, "source": "Theorem 1", "conditions": error.message}
        return {"settling_bound": float(constants.guaranteed_settling_time),
                "source": "Theorem 1 with the powers of (62) [recon]; T_c = %g" % scenario.controller.Tc,
                "conditions": "practical: to the residual set; no saturation assumed"}
    if name == "sopsmc":
        from pptnc_proof.dynamics.comparators.sopsmc import sopsmc_settling_bound

        return {"settling_bound": sopsmc_settling_bound(controller.gains),
                "source": "ref. [30]: T1 + T2 [recon]",
                "conditions": f"mismatch <= k = {controller.gains.k} rad/s^2, sign law, no saturation"}
    if name == "sfsmc":
        from pptnc_proof.dynamics.comparators.sfsmc import sfsmc_settling_bound

        return {"settling_bound": sfsmc_settling_bound(controller.gains),
                "exact_supremum": sfsmc_settling_bound(controller.gains, exact=True),
                "source": "ref. [51]: Polyakov bounds, reaching + sliding [recon]",
                "conditions": f"mismatch <= K = {controller.gains.K} rad/s^2, sign law, no saturation; "
                              f"to |e| <= {controller.gains.eps_s} rad"}
    return None


def _simulate_one(scenario, controller):
    """Simulate; return ``(record, diverged)`` keeping the partial record on divergence."""
    from pptnc_proof.dynamics.simulate import simulate

    try:
        return simulate(scenario, controller=controller), None
    except DivergenceError as error:
        return error.partial, {"time": float(error.time), "joint": int(error.joint) + 1,
                               "message": error.message}


def _run(name, controller, plant, tol, event_time, info):
    """Simulate one controller on the resolved scenario ``plant`` and measure it."""
    from pptnc_proof.dynamics.metrics import metrics

    scenario = plant.scenario
    record, diverged = _simulate_one(plant, controller)
    if record is None or record.t.size < 2:
        raise DivergenceError(f"{name}: diverged at once", time=0.0, joint=0)
    load = load_change_metrics(record, event_time, tol) if event_time is not None else None
    return ControllerRun(name=name, record=record, metrics=metrics(record, tol), load_change=load,
                         guarantee=settling_guarantee(name, controller, scenario),
                         diverged=diverged, info=info)


def _info(controller):
    """Facts worth reporting about a built comparator (the PID's tuning)."""
    tuning = getattr(controller, "tuning", None)
    if tuning is None:
        return {}
    return {"pid_tuning": {"kp": list(tuning.gains.kp), "ki": list(tuning.gains.ki),
                           "kd": list(tuning.gains.kd), "ise": tuning.ise, "horizon": tuning.horizon,
                           "evaluations": tuning.evaluations, "dt": tuning.dt}}


def run_comparison(scenario, names=None, tol=None, progress=None):
    """Simulate the PPTNC law and the selected comparators on ``scenario``.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        Must have an ``[arm]`` section.
    names : list of str, optional
        Comparator names (default all, see :func:`resolve_controller_names`).
    tol : float, optional
        Tolerance on |e| for settling and recovery (rad); default
        :data:`pptnc_proof.dynamics.metrics.DEFAULT_TOL`.
    progress : callable, optional
        ``progress(name)`` before each controller.

    Returns
    -------
    Comparison

    Raises
    ------
    InputError
        No ``[arm]`` section, a bad tolerance or an unknown name.
    """
    from pptnc_proof.dynamics.comparators import COMPARATORS
    from pptnc_proof.dynamics.metrics import DEFAULT_TOL
    from pptnc_proof.dynamics.plant import resolve

    if scenario.arm is None:
        raise InputError("the scenario has no [arm] section: nothing to simulate", code="missing-key")
    tol = DEFAULT_TOL if tol is None else float(tol)
    if not np.isfinite(tol) or tol <= 0:
        raise InputError(f"--tol must be a positive number of radians, got {tol}", code="out-of-range")
    names = resolve_controller_names(None) if names is None else list(names)
    plant = resolve(scenario)
    events = plant.events
    event_time = float(events[0][0]) if events else None
    runs = []
    if progress is not None:
        progress("pptnc")
    pptnc = plant.pptnc_controller()
    runs.append(_run("pptnc", pptnc, plant, tol, event_time, {}))
    for name in names:
        if progress is not None:
            progress(name)
        controller = COMPARATORS[name](scenario)
        runs.append(_run(name, controller, plant, tol, event_time, _info(controller)))
    sim = scenario.simulation
    system = str(System.law(sim.dt) if sim.mode == "continuous" else System.implementation(sim.dt, pptnc.scheme))
    return Comparison(scenario=scenario.name, tol=tol, mode=sim.mode, dt=float(sim.dt),
                      Tc=float(scenario.controller.Tc), event_time=event_time, runs=tuple(runs),
                      pptnc_system=system)


def comparison_rows(comparison):
    """Flat rows (one per controller and joint) for the table and the CSV.

    Parameters
    ----------
    comparison : Comparison

    Returns
    -------
    list of dict
        Keys: ``controller``, ``joint`` (1-based), the metric names, the
        load-change keys (None without an event), ``settling_bound``, ``diverged_at``.
    """
    rows = []
    for run in comparison.runs:
        bound = (run.guarantee or {}).get("settling_bound")
        for i, joint_metrics in enumerate(run.metrics):
            load = _joint_load_change(run, i)
            rows.append({"controller": run.name, "joint": i + 1, **joint_metrics,
                         "peak_error_after_event": load["peak_error_after_event"],
                         "recovery_time": load["recovery_time"],
                         "settling_bound": bound,
                         "diverged_at": None if run.diverged is None else run.diverged["time"]})
    return rows


def comparison_json(comparison):
    """The JSON contract of ``pptnc compare --json``.

    Parameters
    ----------
    comparison : Comparison

    Returns
    -------
    dict
        ``{"scenario", "mode", "dt", "Tc", "tol", "event_time", "controllers":
        [{"name", "joints": [metrics + load-change keys], "guarantee",
        "diverged", "info"}]}``.
    """
    controllers = []
    for run in comparison.runs:
        joints = []
        for i, joint_metrics in enumerate(run.metrics):
            joints.append({"joint": i + 1, **joint_metrics, **_joint_load_change(run, i)})
        controllers.append({"name": run.name, "joints": joints, "guarantee": run.guarantee,
                            "diverged": run.diverged, "info": run.info})
    return {"scenario": comparison.scenario, "mode": comparison.mode, "dt": comparison.dt,
            "pptnc_system": comparison.pptnc_system,
            "Tc": comparison.Tc, "tol": comparison.tol, "event_time": comparison.event_time,
            "controllers": controllers}
