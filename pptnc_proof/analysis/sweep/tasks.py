"""The units of work of a sweep, as pure functions a Dask worker runs.

Two kinds of task, both pure (inputs in, plain columns out, no files):

- :func:`check_point` — one per grid point: the checker's verdict (codes and
  messages of the violated hypotheses) and the theorem's constants (γ (28),
  the Theorem 1's bound ``T_c·γ_required/γ`` of (62) [recon], the sampling
  floor, the residual bound when ``[bounds]`` gives σ and δ);
- :func:`simulate_task` — one per (grid point, batch of initial states): the
  audit's Monte Carlo batch (:func:`pptnc_proof.analysis.audit.settling.monte_carlo`:
  one batch simulation, diverging members dropped and counted) and its
  per-initial-state numbers (:mod:`pptnc_proof.analysis.sweep.summary`).

Seeding: the initial states of a grid point are drawn from the ``[initial]``
box around the reference start (the audit's
:func:`~pptnc_proof.analysis.audit.settling.box_initial_states`) by a generator
seeded with a hash of (root seed, the point's values), so they depend neither
on the order of the grid, nor on the batch size, nor on which worker runs the
task; a batch takes its slice of the point's states.
"""

from dataclasses import dataclass, replace

import numpy as np

from pptnc_proof.version import __version__
from pptnc_proof.errors import PPTNCError
from pptnc_proof.analysis.sweep.grid import apply_point, point_hash, point_label
from pptnc_proof.analysis.sweep.summary import sample_columns

__all__ = [
    "SweepTask",
    "AuditTask",
    "AUDIT_COLUMNS",
    "scenario_fingerprint",
    "point_seed",
    "initial_states",
    "make_tasks",
    "check_point",
    "simulate_task",
    "make_audit_tasks",
    "audit_task",
]

#: Columns of an audit task's one-row result (prefixed ``audit_``), from :class:`pptnc_proof.analysis.audit.AuditResult`.
AUDIT_COLUMNS = ("audit_holds", "audit_vacuous", "audit_first_failure", "audit_residual_bound_e1",
                 "audit_empirical_residual_bound_e1", "audit_sigma", "audit_delta", "audit_Lambda2",
                 "audit_empirical_Lambda", "audit_nominal_error_after_Tc", "audit_error", "audit_warnings",
                 "audit_fit_status")
_AUDIT_CONSTANTS = ("residual_bound_e1", "empirical_residual_bound_e1", "sigma", "delta", "Lambda2",
                    "empirical_Lambda")


@dataclass(frozen=True)
class SweepTask:
    """One simulation task: a grid point and a slice of its initial states.

    Attributes
    ----------
    key : str
        Hash of every input (version, scenario, point, seed, slice, tol):
        the name of the task's result fragment, and what resume compares.
    point_id : int
        Index of the grid point.
    point : tuple of (str, value)
        The point's values, in axis order.
    seed : int
        The point's seed (:func:`point_seed`).
    samples : int
        Number of initial states of the point (all batches).
    start, count : int
        The slice ``[start, start + count)`` of the point's initial states.
    tol : float
        Settling tolerance in rad.
    """

    key: str
    point_id: int
    point: tuple
    seed: int
    samples: int
    start: int
    count: int
    tol: float


@dataclass(frozen=True)
class AuditTask:
    """One audit task: ``pptnc audit`` of a grid point's nominal run (no Monte Carlo).

    Attributes
    ----------
    key : str
        Hash of every input (version, scenario, point, tol).
    point_id : int
    point : tuple of (str, value)
    tol : float
        Settling tolerance in rad.
    """

    key: str
    point_id: int
    point: tuple
    tol: float


def scenario_fingerprint(scenario):
    """A hash of the scenario's content (its file hash alone misses CLI overrides).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    str
    """
    return point_hash(__version__, repr(replace(scenario, source=None)))


def point_seed(root_seed, point):
    """The seed of a grid point's initial states: a hash of (root seed, point).

    Parameters
    ----------
    root_seed : int
        The campaign's ``--seed``.
    point : dict
        The grid point.

    Returns
    -------
    int
        A 63-bit integer for :func:`numpy.random.default_rng`.
    """
    return int(point_hash("initial-states", int(root_seed), point_label(point)), 16) & (2**63 - 1)


def initial_states(scenario, seed, samples):
    """A grid point's initial states: the audit's draw from the ``[initial]`` box.

    :func:`pptnc_proof.analysis.audit.settling.box_initial_states`: uniform in
    ``q_d(0) ± box_q``, ``q̇_d(0) ± box_dq`` around the reference start, so
    a sweep and ``pptnc audit`` mean the same thing by "initial states".

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    seed : int
        From :func:`point_seed`.
    samples : int
        Number of states.

    Returns
    -------
    tuple of numpy.ndarray
        ``(q0, dq0)``, each of shape ``(samples, n)``.
    """
    from pptnc_proof.analysis.audit.settling import box_initial_states

    return box_initial_states(scenario, _joint_count(scenario), samples, seed)


def make_tasks(scenario, points, root_seed, samples, batch_size, tol):
    """Every simulation task of a campaign (grid points × batches).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The base scenario (overrides applied).
    points : sequence of (int, dict)
        ``(point_id, point)`` of the points to simulate.
    root_seed : int
        The campaign seed.
    samples : int
        Initial states per point.
    batch_size : int
        Initial states per task.
    tol : float
        Settling tolerance in rad.

    Returns
    -------
    list of SweepTask
    """
    fingerprint = scenario_fingerprint(scenario)
    tasks = []
    for point_id, point in points:
        seed = point_seed(root_seed, point)
        for start in range(0, samples, batch_size):
            count = min(batch_size, samples - start)
            key = point_hash("simulate", fingerprint, point_label(point), seed, samples, start, count, tol)
            tasks.append(SweepTask(key=key, point_id=int(point_id), point=tuple(point.items()), seed=seed,
                                   samples=samples, start=start, count=count, tol=float(tol)))
    return tasks


def check_point(scenario, point_id, point, tol):
    """The checker's verdict and the theorem's constants at one grid point.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The base scenario.
    point_id : int
        Index of the point.
    point : dict
        The grid point.
    tol : float
        Tolerance (rad) of the checker's sampling floor.

    Returns
    -------
    dict
        ``point_id`` and the entries of
        :func:`pptnc_proof.analysis.sweep.verdict.checker_verdict`.
    """
    from pptnc_proof.analysis.sweep.verdict import checker_verdict

    return {"point_id": int(point_id), **checker_verdict(apply_point(scenario, point), tol)}


def simulate_task(scenario, task):
    """Simulate one batch of a grid point's initial states and summarise each.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The base scenario.
    task : SweepTask

    Returns
    -------
    dict of numpy.ndarray
        One entry per initial state: ``point_id``, ``sample``, ``q0_<j>``,
        ``dq0_<j>``, the columns of
        :func:`pptnc_proof.analysis.sweep.summary.sample_columns`, ``diverged_time``
        (NaN unless diverged) and ``error`` (empty, or ``"code: message"``
        when the simulation could not start, e.g. a point without γ (28)
        simulated with ``--include-invalid``; its numbers are then NaN).
    """
    from pptnc_proof.analysis.audit.settling import monte_carlo

    point = dict(task.point)
    point_scenario = apply_point(scenario, point)
    q0, dq0 = initial_states(point_scenario, task.seed, task.samples)
    q0, dq0 = q0[task.start:task.start + task.count], dq0[task.start:task.start + task.count]
    columns = {"point_id": np.full(task.count, task.point_id, dtype=np.int64),
               "sample": np.arange(task.start, task.start + task.count, dtype=np.int64)}
    for j in range(q0.shape[1]):
        columns[f"q0_{j}"] = q0[:, j]
        columns[f"dq0_{j}"] = dq0[:, j]
    try:
        residual = _residual_bound_e1(point_scenario)
        result = monte_carlo(point_scenario, q0, dq0, task.tol, np.inf if residual is None else residual)
    except PPTNCError as error:                      # e.g. no γ (28) at a point breaking the hypotheses
        return {**columns, **_failed_columns(task.count, error)}
    columns.update(sample_columns(result, residual is not None))
    columns["error"] = np.array([""] * task.count, dtype=object)
    return columns


def make_audit_tasks(scenario, points, tol):
    """One audit task per grid point.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The base scenario.
    points : sequence of (int, dict)
        ``(point_id, point)``.
    tol : float
        Settling tolerance in rad.

    Returns
    -------
    list of AuditTask
    """
    fingerprint = scenario_fingerprint(scenario)
    return [AuditTask(key=point_hash("audit", fingerprint, point_label(point), tol), point_id=int(point_id),
                      point=tuple(point.items()), tol=float(tol)) for point_id, point in points]


def audit_task(scenario, task):
    """The audit's summary numbers at one grid point (:func:`pptnc_proof.analysis.audit.audit`, ``samples=0``,
    no settling claims: the sweep's own simulations of the point measure settling).

    The audit fits the network on the point's nominal run (the ``[initial]``
    state), estimates σ, δ (Chebyshev LP and σ–δ SOCP, CLARABEL), checks the
    proof's steps and gives the residual bound on ``|e1|`` — Lemma 2 (7) with
    (62) [recon] — at the best trade-off point and with the empirical Λ.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The base scenario.
    task : AuditTask

    Returns
    -------
    dict of numpy.ndarray
        One row: :data:`AUDIT_COLUMNS` and ``point_id``. A run the audit cannot
        do (diverging nominal run, undefined constants) gives NaN numbers and
        ``audit_error = "code: message"``; the solver status of the fits is in
        ``audit_fit_status`` (``optimal``, or which fits were inaccurate), other
        warnings in ``audit_warnings``.
    """
    import warnings

    from pptnc_proof.analysis.audit import audit

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = audit(apply_point(scenario, dict(task.point)), samples=0, tol=task.tol, settling_claims=False)
        except PPTNCError as error:
            result = error
    # the solver's accuracy warnings are reported, per fit, in audit_fit_status; other warnings are kept
    notes = "; ".join(sorted({str(w.message) for w in caught if "may be inaccurate" not in str(w.message)}))
    return {"point_id": np.array([task.point_id], dtype=np.int64), **_audit_row(result, notes)}


def _fit_status_text(status):
    """One cell for a point's fit status: ``optimal`` or what was inaccurate."""
    if not status:
        return ""
    if status.get("all_optimal"):
        return "optimal"
    parts = []
    for i, (minimax, best, bad, total) in enumerate(zip(status["minimax"], status["best"],
                                                         status["tradeoff_inaccurate"], status["tradeoff_fits"])):
        parts.append(f"joint {i + 1}: minimax {minimax}, chosen point {best}, {bad}/{total} trade-off fits inaccurate")
    return "; ".join(parts)


def _audit_row(result, notes):
    """The one-row audit columns of an AuditResult (or of the error that stopped it)."""
    if isinstance(result, PPTNCError):
        numbers = {f"audit_{key}": np.array([np.nan]) for key in _AUDIT_CONSTANTS}
        return {"audit_holds": np.array([False]), "audit_vacuous": np.array([True]),
                "audit_first_failure": np.array([""], dtype=object), **numbers,
                "audit_nominal_error_after_Tc": np.array([np.nan]),
                "audit_error": np.array([f"{result.code}: {result.message}"], dtype=object),
                "audit_warnings": np.array([notes], dtype=object), "audit_fit_status": np.array([""], dtype=object)}
    numbers = {f"audit_{key}": np.array([_float(result.constants.get(key))]) for key in _AUDIT_CONSTANTS}
    return {"audit_holds": np.array([bool(result.holds)]), "audit_vacuous": np.array([bool(result.vacuous)]),
            "audit_first_failure": np.array([result.first_failure or ""], dtype=object), **numbers,
            "audit_nominal_error_after_Tc": np.array([_float(result.observed_max_abs_error_after_Tc)]),
            "audit_error": np.array([""], dtype=object), "audit_warnings": np.array([notes], dtype=object),
            "audit_fit_status": np.array([_fit_status_text(result.fit_status)], dtype=object)}


def _float(value):
    """A float, NaN for None."""
    return np.nan if value is None else float(value)


def _failed_columns(count, error):
    """Sample columns of a batch whose simulation could not even start."""
    nan = np.full(count, np.nan)
    return {"settling_time": nan, "settling_joint": np.zeros(count, dtype=np.int64),
            "settling_time_residual": nan, "max_abs_error_after_Tc": nan, "meets_Tc": np.zeros(count, dtype=bool),
            "saturated_fraction": nan, "diverged": np.zeros(count, dtype=bool), "diverged_time": nan,
            "error": np.array([f"{error.code}: {error.message}"] * count, dtype=object)}


def _joint_count(scenario):
    """Number of joints of a scenario (from the file, else from its arm)."""
    if scenario.n_joints is not None:
        return int(scenario.n_joints)
    from pptnc_proof.dynamics.plant import build_plant

    return int(build_plant(scenario)[0].n)


def _residual_bound_e1(scenario):
    """The residual bound on ``|e1|`` (Lemma 2 (7) with (62) [recon]) when ``[bounds]`` gives σ, δ."""
    from pptnc_proof.dynamics.plant import constants_for_scenario

    return constants_for_scenario(scenario).residual_bound_e1
