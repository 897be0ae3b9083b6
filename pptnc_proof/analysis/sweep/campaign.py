"""A sweep campaign: plan, run on Dask, gather.

1. :func:`plan_campaign` (in the client, before anything runs): parse and
   validate every grid point (a bad value is an ``InputError`` naming it),
   run the checker on each point (:mod:`pptnc_proof.analysis.sweep.verdict`), and
   build one :class:`~pptnc_proof.analysis.sweep.tasks.SweepTask` per (grid point,
   batch of initial states) for the points whose theorem hypotheses hold
   (all points with ``include_invalid``), and one
   :class:`~pptnc_proof.analysis.sweep.tasks.AuditTask` per such point (the audit's
   σ–δ fit and residual bound on the nominal run; off with ``audit=False``).
2. :func:`run_campaign`: submit the tasks whose result fragment is missing to
   a ``dask.distributed`` client (a :func:`local_client` LocalCluster of
   worker *processes* by default, or any scheduler address), save each
   result as it completes (``distributed.as_completed``), report progress
   through a callback. ``KeyboardInterrupt`` cancels the pending futures and
   returns what finished; a re-run with the same store recomputes only the
   missing tasks.
3. :func:`gather_tables`: one row per grid point (checker verdict, theorem
   constants, Monte Carlo summary) and one row per initial state, with the
   campaign's provenance.
"""

import contextlib
import datetime
import logging
import math
import signal
import threading
import uuid
from dataclasses import dataclass

import numpy as np

from pptnc_proof.version import __version__
from pptnc_proof.errors import InputError, PPTNCError
from pptnc_proof.analysis.sweep.grid import apply_point, grid_points
from pptnc_proof.analysis.sweep.summary import point_summary
from pptnc_proof.analysis.sweep.tasks import (
    AUDIT_COLUMNS,
    audit_task,
    check_point,
    make_audit_tasks,
    make_tasks,
    scenario_fingerprint,
    simulate_task,
)

__all__ = [
    "CampaignSpec",
    "CampaignPlan",
    "CampaignProgress",
    "CampaignOutcome",
    "CONVENTIONS",
    "plan_campaign",
    "check_scheduler_address",
    "local_client",
    "run_campaign",
    "gather_tables",
    "task_parameters",
    "provenance",
]

#: How the sweep's numbers are defined (stored in every table's provenance).
CONVENTIONS = (
    "settling_time: first time after which |e1| <= tol on every later sample (max over joints; inf = "
    "never settled within the run); meets_Tc: settling_time <= Tc; diverged trajectories (NaN/inf or "
    "|dq| > dq_max, reported by the simulator) count as not meeting Tc and are excluded from the error, "
    "settling and saturation statistics; max_abs_error_after_Tc: max |e1| over joints and samples with "
    "t >= Tc (NaN if the run ends before Tc); theorem1_settling_bound = Tc*gamma_required/gamma, "
    "eqs. (28), (62) [recon]; sampling floors and physical lower bound from pptnc_proof.analysis.checker at the "
    "control period dt; residual_bound_e1 of the checker from [bounds] sigma, delta when given; audit_* "
    "columns from pptnc_proof.analysis.audit.audit(samples=0) on each point's nominal run (sigma-delta fit, "
    "residual bound at the best trade-off point and with the empirical Lambda; audit_fit_status gives the "
    "solver status of the fits, audit_warnings other warnings); residual_over_observed uses the [bounds] residual bound if given, else the audit's "
    "(residual_bound_source); per-state numbers from pptnc_proof.analysis.audit.settling.monte_carlo; initial "
    "states uniform in q_d(0) +- box_q, dq_d(0) +- box_dq, seeded by hash(seed, grid point)."
)


@dataclass(frozen=True)
class CampaignSpec:
    """What to sweep.

    Attributes
    ----------
    scenario : pptnc_proof.input.params.Scenario
        Base scenario (with any CLI overrides applied).
    axes : tuple of pptnc_proof.analysis.sweep.grid.GridAxis
    samples : int
        Initial states per grid point.
    seed : int
        Root seed of the initial states.
    batch_size : int
        Initial states per Dask task.
    tol : float
        Settling tolerance (rad).
    include_invalid : bool
        Simulate points whose theorem hypotheses fail too.
    audit : bool
        Also run the audit (:func:`pptnc_proof.analysis.audit.audit` on the nominal
        run) at every simulated point: its σ, δ fit and residual bound.
    """

    scenario: object
    axes: tuple
    samples: int = 8
    seed: int = 0
    batch_size: int = 64
    tol: float = 0.01
    include_invalid: bool = False
    audit: bool = True


@dataclass(frozen=True)
class CampaignPlan:
    """A validated campaign: its points, their checker verdicts, and its tasks.

    Attributes
    ----------
    spec : CampaignSpec
    points : tuple of dict
        Every grid point, in grid order (``point_id`` = index).
    verdicts : tuple of dict
        :func:`pptnc_proof.analysis.sweep.tasks.check_point` of every point.
    tasks : tuple of pptnc_proof.analysis.sweep.tasks.SweepTask
        The simulation tasks (points that are simulated only).
    fingerprint : str
        Hash of the base scenario's content.
    audits : tuple of pptnc_proof.analysis.sweep.tasks.AuditTask
        One audit per simulated point (empty without ``spec.audit``).
    """

    spec: CampaignSpec
    points: tuple
    verdicts: tuple
    tasks: tuple
    fingerprint: str
    audits: tuple = ()


@dataclass(frozen=True)
class CampaignProgress:
    """One finished task, as reported to a progress callback.

    Attributes
    ----------
    done, total : int
        Tasks finished (including reused ones) and in the plan.
    computed, reused : int
        Tasks computed in this run, and found already finished.
    """

    done: int
    total: int
    computed: int
    reused: int


@dataclass(frozen=True)
class CampaignOutcome:
    """What :func:`run_campaign` did.

    Attributes
    ----------
    total, computed, reused : int
        Tasks in the plan, computed now, found finished in the store.
    interrupted : bool
        The run was cancelled (Ctrl-C) before every task finished.
    """

    total: int
    computed: int
    reused: int
    interrupted: bool = False


def plan_campaign(spec):
    """Validate a campaign, run the checker on every point, list its tasks.

    Parameters
    ----------
    spec : CampaignSpec

    Returns
    -------
    CampaignPlan

    Raises
    ------
    InputError
        Bad ``samples``, ``batch_size`` or ``tol``, or a grid value the
        scenario rejects (the message names the grid point).
    """
    _check_counts(spec)
    points = tuple(grid_points(spec.axes))
    verdicts = tuple(_checked(spec, point_id, point) for point_id, point in enumerate(points))
    simulated = [(i, point) for i, point in enumerate(points)
                 if spec.include_invalid or verdicts[i]["hypotheses_hold"]]
    tasks = make_tasks(spec.scenario, simulated, spec.seed, spec.samples, spec.batch_size, spec.tol)
    audits = make_audit_tasks(spec.scenario, simulated, spec.tol) if spec.audit else []
    return CampaignPlan(spec=spec, points=points, verdicts=verdicts, tasks=tuple(tasks),
                        fingerprint=scenario_fingerprint(spec.scenario), audits=tuple(audits))


def check_scheduler_address(address):
    """Raise an InputError unless ``address`` looks like a Dask scheduler address (``tcp://host:port``).

    Checked before a client is made, so a malformed address is one line
    (exit 2), not a connection attempt that times out.

    Parameters
    ----------
    address : str

    Raises
    ------
    InputError
        Unknown scheme, or a network scheme without host and port.
    """
    from distributed.comm.addressing import parse_address, parse_host_port
    from distributed.comm.registry import backends

    try:
        scheme, location = parse_address(str(address), strict=False)
        if scheme not in backends:
            raise ValueError(f"unknown scheme {scheme!r} (known: {', '.join(sorted(backends))})")
        if scheme in ("tcp", "tls", "ws", "wss"):
            host, port = parse_host_port(location)
            if not host or not port:
                raise ValueError("expected host:port")
    except ValueError as error:
        raise InputError(f"--scheduler {address!r}: not a scheduler address like tcp://host:8786 ({error})",
                         code="scheduler") from None


@contextlib.contextmanager
def local_client(scheduler=None, workers=2):
    """A ``dask.distributed`` client: to ``scheduler`` if given, else a new LocalCluster.

    The LocalCluster has ``workers`` worker processes with one thread each
    (the batch engine is numpy code holding the GIL), no dashboard, no
    statistical profiler in the workers (it samples every thread's stack
    every 10 ms; 16 benchmark tasks took 3.7 s with it off against 5.5 and
    8.1 s with it on, on a shared 2-core machine), and
    workers that ignore SIGINT (Ctrl-C is handled by the client, which
    cancels the futures); it is closed on exit.

    Parameters
    ----------
    scheduler : str, optional
        Address of a running scheduler (``tcp://host:8786``).
    workers : int
        Worker processes of the LocalCluster.

    Yields
    ------
    distributed.Client
    """
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        check_scheduler_address(scheduler)
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as error:
            raise InputError(f"--scheduler {scheduler}: cannot connect ({error})", code="scheduler") from None
        with client:
            yield client
        return
    if workers < 1:
        raise InputError(f"--workers must be >= 1, got {workers}", code="out-of-range")
    with _workers_ignore_sigint(), dask.config.set({"distributed.worker.profile.enabled": False}):
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.CRITICAL)
    try:
        with Client(cluster) as client:
            yield client
    finally:
        cluster.close()


@contextlib.contextmanager
def _workers_ignore_sigint():
    """Ignore SIGINT while worker processes are spawned, so that they inherit it ignored.

    Ctrl-C in a terminal reaches the whole process group; the client (this
    process) handles it by cancelling the futures, and the workers are shut
    down by ``cluster.close()`` instead of dying with tracebacks.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def run_campaign(plan, client, store, on_progress=None):
    """Compute the plan's missing tasks on ``client``, saving each result as it finishes.

    Parameters
    ----------
    plan : CampaignPlan
    client : distributed.Client
    store : pptnc_proof.analysis.sweep.store.FragmentStore
        Where finished tasks are (and are saved).
    on_progress : callable, optional
        Called with a :class:`CampaignProgress` after the reused tasks are
        counted and after every computed task.

    Returns
    -------
    CampaignOutcome

    Raises
    ------
    PPTNCError
        The first task that failed with one (the pending tasks are cancelled
        first; finished fragments are kept).
    """
    from distributed import as_completed

    jobs = [("simulate", task, simulate_task) for task in plan.tasks] + \
        [("audit", task, audit_task) for task in plan.audits]
    missing = [job for job in jobs if not store.has(job[0], job[1].key)]
    total, reused = len(jobs), len(jobs) - len(missing)
    _notify(on_progress, CampaignProgress(reused, total, 0, reused))
    if not missing:
        return CampaignOutcome(total=total, computed=0, reused=reused)
    # a fresh key (hash=False): a content-hashed key could be released by a previous run mid-submit
    scenario = client.scatter(plan.spec.scenario, broadcast=True, hash=False)
    run = uuid.uuid4().hex[:8]                      # fresh Dask keys: a cancelled run may still release its own
    futures = [client.submit(function, scenario, task, key=f"pptnc-{kind}-{task.key}-{run}")
               for kind, task, function in missing]
    by_key = {future.key: (kind, task) for future, (kind, task, _) in zip(futures, missing)}
    computed = 0
    try:
        for future in as_completed(futures):
            columns = _result(future, client, futures)
            kind, task = by_key[future.key]
            store.save(kind, task.key, columns, parameters=task_parameters(task))
            future.release()
            computed += 1
            _notify(on_progress, CampaignProgress(reused + computed, total, computed, reused))
    except KeyboardInterrupt:
        client.cancel(futures)
        return CampaignOutcome(total=total, computed=computed, reused=reused, interrupted=True)
    return CampaignOutcome(total=total, computed=computed, reused=reused)


def task_parameters(task):
    """A task's inputs as a JSON-ready dict (stored in its fragment's metadata).

    Parameters
    ----------
    task : pptnc_proof.analysis.sweep.tasks.SweepTask or pptnc_proof.analysis.sweep.tasks.AuditTask

    Returns
    -------
    dict
    """
    import dataclasses

    out = {}
    for item in dataclasses.fields(task):
        value = getattr(task, item.name)
        out[item.name] = dict(value) if item.name == "point" else value
    return out


def gather_tables(plan, store):
    """The points table and the samples table from the finished fragments.

    Parameters
    ----------
    plan : CampaignPlan
    store : pptnc_proof.analysis.sweep.store.FragmentStore

    Returns
    -------
    tuple of dict
        ``(points, samples)``: column name to numpy array. ``points`` has one
        row per grid point: the grid values, the checker's verdict
        (:func:`pptnc_proof.analysis.sweep.verdict.checker_verdict`), ``status``
        (``"simulated"``, ``"not simulated (hypotheses violated)"`` or ``"incomplete"``),
        ``tasks_done``/``tasks_total`` and the summary of
        :func:`pptnc_proof.analysis.sweep.summary.point_summary`. ``samples`` has one
        row per simulated initial state, with the grid values.
    """
    fragments = {}
    for task in plan.tasks:
        if store.has("simulate", task.key):
            columns = store.load("simulate", task.key)
            columns["point_id"] = np.full(task.count, task.point_id, dtype=np.int64)
            fragments.setdefault(task.point_id, []).append(columns)
    planned = {}
    for task in plan.tasks:
        planned[task.point_id] = planned.get(task.point_id, 0) + 1
    audits = {task.point_id: store.load("audit", task.key) for task in plan.audits if store.has("audit", task.key)}
    rows = [_point_row(plan, i, fragments.get(i, []), planned.get(i, 0), audits.get(i))
            for i in range(len(plan.points))]
    samples = [_with_grid(plan, columns) for i in sorted(fragments) for columns in fragments[i]]
    return _stack_rows(rows), _concat(samples)


def provenance(plan, outcome=None):
    """The run's provenance, stored in the tables' Parquet metadata.

    Parameters
    ----------
    plan : CampaignPlan
    outcome : CampaignOutcome, optional

    Returns
    -------
    dict
        ``version``, ``scenario``, ``file``, ``file_sha256``, ``fingerprint``,
        ``seed``, ``samples``, ``batch_size``, ``tol``, ``grid`` (the grid options as given),
        ``grid_values``, ``include_invalid``, ``simulation`` (mode, dt,
        duration, substeps and, for the digital mode, the update scheme of η
        and σ̂), ``conventions``, ``created`` (UTC), and the
        task counts of ``outcome``.
    """
    spec, scenario = plan.spec, plan.spec.scenario
    out = {
        "tool": "pptnc sweep", "version": __version__, "scenario": scenario.name,
        "file": scenario.source, "file_sha256": scenario.sha256, "fingerprint": plan.fingerprint,
        "seed": spec.seed, "samples": spec.samples, "batch_size": spec.batch_size, "tol": spec.tol,
        "grid": [axis.spec for axis in spec.axes],
        "grid_values": {axis.name: list(axis.values) for axis in spec.axes},
        "include_invalid": spec.include_invalid, "audit": spec.audit,
        "simulation": {"mode": scenario.simulation.mode, "dt": scenario.simulation.dt,
                       "duration": scenario.simulation.duration, "substeps": scenario.simulation.substeps,
                       "eta_update": scenario.simulation.eta_update,
                       "sigma_update": scenario.simulation.sigma_scheme},
        "conventions": CONVENTIONS,
        "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
    if outcome is not None:
        out.update(tasks_total=outcome.total, tasks_computed=outcome.computed, tasks_reused=outcome.reused,
                   interrupted=outcome.interrupted)
    return out


def _check_counts(spec):
    """InputError for a non-positive sample count, batch size or tolerance."""
    for name, value in (("samples", spec.samples), ("batch-size", spec.batch_size)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise InputError(f"--{name} must be an integer >= 1, got {value!r}", code="out-of-range")
    if not (isinstance(spec.tol, (int, float)) and math.isfinite(spec.tol) and spec.tol > 0):
        raise InputError(f"--tol must be a finite number > 0, got {spec.tol!r}", code="out-of-range")


def _checked(spec, point_id, point):
    """The checker's verdict of one point; an InputError names the point."""
    try:
        apply_point(spec.scenario, point)
        return check_point(spec.scenario, point_id, point, spec.tol)
    except InputError as error:
        raise InputError(f"grid point {point}: {error.message}", code=error.code) from None


def _notify(callback, progress):
    """Call the progress callback when there is one."""
    if callback is not None:
        callback(progress)


def _result(future, client, futures):
    """A finished future's result; on a PPTNCError cancel the rest and re-raise it."""
    try:
        return future.result()
    except PPTNCError:
        client.cancel(futures)
        raise


def _point_row(plan, point_id, fragments, planned, audit=None):
    """One row of the points table (the residual bound: ``[bounds]``'s if given, else the audit's)."""
    verdict = plan.verdicts[point_id]
    samples = _concat(fragments)
    audit_row = _audit_values(audit)
    residual = _finite_or_none(verdict["residual_bound_e1"])
    source = "[bounds]" if residual is not None else ""
    if residual is None and _finite_or_none(audit_row["audit_residual_bound_e1"]) is not None:
        residual, source = audit_row["audit_residual_bound_e1"], "audit"
    summary = point_summary(samples, verdict["Tc"], _finite_or_none(verdict["theorem1_settling_bound"]), residual)
    if planned == 0:
        status = "not simulated (hypotheses violated)"
    else:
        status = "simulated" if len(fragments) == planned else "incomplete"
    row = {"point_id": point_id}
    row.update({f"grid_{name}": value for name, value in plan.points[point_id].items()})
    row.update(status=status, tasks_done=len(fragments), tasks_total=planned)
    row.update({key: value for key, value in verdict.items() if key != "point_id"})
    row.update(summary)
    row["residual_bound_source"] = source
    row.update(audit_row)
    row["empirical_residual_over_observed"] = _ratio(audit_row["audit_empirical_residual_bound_e1"],
                                                     summary["observed_max_abs_error_after_Tc"])
    return row


def _audit_values(audit):
    """The audit columns of one point (NaN / empty when it was not audited)."""
    if audit is None:
        empty = {key: math.nan for key in AUDIT_COLUMNS}
        empty.update(audit_holds=False, audit_vacuous=True, audit_first_failure="", audit_error="not audited",
                     audit_warnings="", audit_fit_status="")
        return empty
    return {key: audit[key][0].item() if hasattr(audit[key][0], "item") else audit[key][0] for key in AUDIT_COLUMNS}


def _ratio(bound, observed):
    """``bound / observed``, NaN when either is unknown or the observed error is 0."""
    if bound is None or not (math.isfinite(bound) and math.isfinite(observed)) or observed <= 0:
        return math.nan
    return float(bound) / observed


def _with_grid(plan, columns):
    """A samples fragment with the grid values of its point as columns."""
    point_id = int(columns["point_id"][0])
    count = len(columns["point_id"])
    out = {"point_id": columns["point_id"]}
    for name, value in plan.points[point_id].items():
        out[f"grid_{name}"] = np.array([value] * count)
    out.update({key: value for key, value in columns.items() if key != "point_id"})
    return out


def _finite_or_none(value):
    """``None`` for NaN (unknown), else the float."""
    return None if value is None or not math.isfinite(value) else float(value)


def _stack_rows(rows):
    """A list of row dicts (same keys) as columns."""
    if not rows:
        return {}
    return {key: np.array([row[key] for row in rows]) for key in rows[0]}


def _concat(fragments):
    """Concatenate column dicts with the same keys."""
    if not fragments:
        return {}
    return {key: np.concatenate([np.asarray(f[key]) for f in fragments]) for key in fragments[0]}
