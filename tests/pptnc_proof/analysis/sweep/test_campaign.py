"""Tests of pptnc_proof.analysis.sweep.campaign on a LocalCluster of 2 worker processes (the fragment store's
tests on an in-process client)."""

import csv

import numpy as np
import pytest

from pptnc_proof.errors import InputError
from pptnc_proof.analysis.sweep.campaign import CampaignSpec, gather_tables, local_client, plan_campaign, run_campaign
from pptnc_proof.analysis.sweep.grid import parse_grid
from pptnc_proof.analysis.sweep.store import FragmentStore, columns_to_table, read_provenance, write_table
from pptnc_proof.analysis.sweep.tasks import make_tasks, simulate_task


@pytest.fixture(scope="module")
def client():
    """A LocalCluster with 2 worker processes, closed after the module."""
    with local_client(workers=2) as dask_client:
        yield dask_client


@pytest.fixture(scope="module")
def threads_client():
    """An in-process dask client (one worker thread): for the tests of the fragment store, which do not depend on
    where a task runs (the cluster of processes is tested by the slow tests)."""
    from distributed import Client

    with Client(processes=False, n_workers=1, threads_per_worker=1, dashboard_address=None) as dask_client:
        yield dask_client


@pytest.fixture(scope="module")
def plan(tiny):
    """A 2×2 grid (Tc × rho), rho = 0.7 breaking the hypotheses; 3 states per point in batches of 2."""
    spec = CampaignSpec(scenario=tiny, axes=parse_grid(["Tc=4,6", "rho=0.5,0.7"]), samples=3, seed=5,
                        batch_size=2)
    return plan_campaign(spec)


def test_invalid_points_recorded_not_simulated(plan):
    """Points with rho = 0.7 carry the checker's codes and have no tasks."""
    invalid = [v for v in plan.verdicts if not v["hypotheses_hold"]]
    assert len(invalid) == 2 and all("rho-range" in v["codes"] for v in invalid)
    assert all("rho" in v["messages"] for v in invalid)
    simulated = {task.point_id for task in plan.tasks}
    assert simulated == {i for i, v in enumerate(plan.verdicts) if v["hypotheses_hold"]}
    assert len(plan.tasks) == 2 * 2  # two valid points, ceil(3/2) batches each
    assert {task.point_id for task in plan.audits} == simulated


@pytest.mark.slow
def test_sweep_on_cluster_equals_direct_runs_and_resumes(plan, client, tmp_path):
    """The gathered table equals direct in-process runs of the same tasks; a re-run computes nothing."""
    store = FragmentStore(tmp_path)
    seen = []
    total = len(plan.tasks) + len(plan.audits)
    first = run_campaign(plan, client, store, seen.append)
    assert (first.computed, first.reused, first.interrupted) == (total, 0, False)
    assert seen[-1].done == seen[-1].total == total
    points, samples = gather_tables(plan, store)
    for task in plan.tasks:
        direct = simulate_task(plan.spec.scenario, task)
        rows = (samples["point_id"] == task.point_id) & (samples["sample"] >= task.start) & \
               (samples["sample"] < task.start + task.count)
        for key in ("q0_0", "dq0_1", "settling_time", "max_abs_error_after_Tc", "saturated_fraction"):
            assert np.array_equal(samples[key][rows], direct[key], equal_nan=True), key
    assert list(points["status"]) == ["simulated", "not simulated (hypotheses violated)", "simulated", "not simulated (hypotheses violated)"]
    assert list(points["samples"]) == [3, 0, 3, 0]
    assert list(points["residual_bound_source"]) == ["audit", "", "audit", ""]
    assert np.isfinite(points["audit_residual_bound_e1"][[0, 2]]).all()
    assert list(points["audit_error"][[1, 3]]) == ["not audited"] * 2
    assert all(status == "optimal" or "trade-off fits inaccurate" in status for status in points["audit_fit_status"][[0, 2]])
    assert not any("may be inaccurate" in str(w) for w in points["audit_warnings"])  # reported as fit status
    second = run_campaign(plan, client, store)
    assert (second.computed, second.reused) == (0, total)
    again, _ = gather_tables(plan, store)
    assert np.array_equal(again["settling_over_Tc"], points["settling_over_Tc"], equal_nan=True)


@pytest.mark.slow
def test_partial_store_resumes_only_missing_tasks(plan, client, tmp_path):
    """With one fragment present, a run computes exactly the other tasks."""
    store = FragmentStore(tmp_path)
    first = plan.tasks[0]
    store.save("simulate", first.key, simulate_task(plan.spec.scenario, first))
    outcome = run_campaign(plan, client, store)
    assert (outcome.computed, outcome.reused) == (len(plan.tasks) + len(plan.audits) - 1, 1)


def test_damaged_and_foreign_fragments_are_recomputed_and_named(plan, threads_client, tmp_path):
    """Resume after one fragment was truncated and another replaced by a copy of a third task's: both are
    recomputed (and named), and the gathered table equals the undamaged one."""
    import shutil

    store = FragmentStore(tmp_path)
    run_campaign(plan, threads_client, store)
    clean, _ = gather_tables(plan, store)
    a, b, c = plan.tasks[0], plan.tasks[1], plan.tasks[2]
    path_a = store.path("simulate", a.key)
    path_a.write_bytes(path_a.read_bytes()[:40])
    shutil.copy(store.path("simulate", c.key), store.path("simulate", b.key))
    resumed = FragmentStore(tmp_path)
    outcome = run_campaign(plan, threads_client, resumed)
    assert outcome.computed == 2 and outcome.reused == len(plan.tasks) + len(plan.audits) - 2
    assert "unreadable" in resumed.rejected[path_a.name]
    assert "another task" in resumed.rejected[store.path("simulate", b.key).name]
    assert resumed.recomputed == {path_a.name, store.path("simulate", b.key).name}
    again, _ = gather_tables(plan, resumed)
    for key in ("settling_over_Tc", "fraction_meeting_Tc", "observed_max_abs_error_after_Tc"):
        assert np.array_equal(again[key], clean[key], equal_nan=True), key
    checker = FragmentStore(tmp_path)
    path_a.write_bytes(b"")
    assert not checker.has("simulate", a.key) and "unreadable" in checker.rejected[path_a.name]


def test_tables_carry_provenance(plan, tmp_path):
    """The Parquet metadata holds version, file hash, seed and grid; CSV is written alongside."""
    from pptnc_proof.analysis.sweep.campaign import provenance

    store = FragmentStore(tmp_path)
    points, _ = gather_tables(plan, store)
    files = write_table(columns_to_table(points, provenance(plan)), tmp_path / "points")
    meta = read_provenance(files[0])
    assert meta["seed"] == 5 and meta["grid"] == ["Tc=4,6", "rho=0.5,0.7"]
    assert meta["version"] and "fingerprint" in meta and "file_sha256" in meta
    with open(files[1], newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 4 and rows[1]["codes"].startswith("rho-range")


def test_include_invalid_simulates_and_records_errors(tiny):
    """With include_invalid the rho = 0.7 points get tasks, whose rows carry the error."""
    spec = CampaignSpec(scenario=tiny, axes=parse_grid(["rho=0.5,0.7"]), samples=2, batch_size=2,
                        include_invalid=True)
    plan = plan_campaign(spec)
    assert {task.point_id for task in plan.tasks} == {0, 1}
    rows = simulate_task(tiny, [t for t in plan.tasks if t.point_id == 1][0])
    assert all(rows["error"])


def test_bad_counts_and_points_rejected_before_running(tiny):
    """samples < 1 and a grid value the scenario rejects (dt > duration) fail at planning."""
    with pytest.raises(InputError, match="samples"):
        plan_campaign(CampaignSpec(scenario=tiny, axes=parse_grid(["k1=1"]), samples=0))
    with pytest.raises(InputError, match="grid point"):
        plan_campaign(CampaignSpec(scenario=tiny, axes=parse_grid(["dt=0.005,1"])))


def test_changed_inputs_change_task_keys(tiny):
    """Another seed, tolerance or sample count gives other fragment keys (no stale reuse)."""
    base = {t.key for t in make_tasks(tiny, [(0, {"k1": 1.0})], 0, 4, 2, 0.01)}
    assert base.isdisjoint({t.key for t in make_tasks(tiny, [(0, {"k1": 1.0})], 1, 4, 2, 0.01)})
    assert base.isdisjoint({t.key for t in make_tasks(tiny, [(0, {"k1": 1.0})], 0, 4, 2, 0.02)})
    assert base.isdisjoint({t.key for t in make_tasks(tiny.with_simulation(duration=0.4),
                                                       [(0, {"k1": 1.0})], 0, 4, 2, 0.01)})


@pytest.mark.slow
def test_interrupt_keeps_finished_and_resume_completes(plan, client, tmp_path):
    """A KeyboardInterrupt mid-run (here from the progress callback) cancels the rest, keeps what finished,
    and a re-run computes only the remainder."""
    store = FragmentStore(tmp_path)
    calls = []

    def interrupt_after_first(progress):
        """Raise Ctrl-C once the first task has been saved."""
        calls.append(progress)
        if progress.computed == 1:
            raise KeyboardInterrupt

    outcome = run_campaign(plan, client, store, interrupt_after_first)
    assert outcome.interrupted and outcome.computed == 1
    assert sum(store.has("simulate", t.key) for t in plan.tasks) + sum(store.has("audit", t.key)
                                                                     for t in plan.audits) == 1
    points, _ = gather_tables(plan, store)
    assert "incomplete" in list(points["status"]) or "not audited" in list(points["audit_error"])
    rest = run_campaign(plan, client, store)
    assert (rest.computed, rest.reused, rest.interrupted) == (len(plan.tasks) + len(plan.audits) - 1, 1, False)
