"""Tests of pptnc_proof.analysis.sweep.tasks: seeding, batching, agreement with direct simulations."""

import numpy as np
import pytest

from pptnc_proof.dynamics.simulate import simulate
from pptnc_proof.analysis.sweep.grid import apply_point
from pptnc_proof.analysis.sweep.tasks import initial_states, make_tasks, point_seed, simulate_task

from .conftest import tiny_scenario


def test_point_seed_depends_on_seed_and_values_only():
    """A point's seed ignores key order and grid position, and changes with the root seed or a value."""
    assert point_seed(0, {"k1": 1.0, "Tc": 4.0}) == point_seed(0, {"Tc": 4.0, "k1": 1.0})
    assert point_seed(0, {"k1": 1.0}) != point_seed(1, {"k1": 1.0})
    assert point_seed(0, {"k1": 1.0}) != point_seed(0, {"k1": 2.0})


def test_initial_states_inside_box_and_reproducible(tiny):
    """States lie in q_d(0) ± box_q, dq_d(0) ± box_dq (the audit's box) and repeat for the same seed."""
    from pptnc_proof.input.reference import Reference

    start = Reference.from_scenario(tiny, 2).sample(np.zeros(1))
    q0, dq0 = initial_states(tiny, 123, 50)
    assert q0.shape == (50, 2) and dq0.shape == (50, 2)
    assert np.all(np.abs(q0 - start.q_d[0]) <= tiny.initial.box_q)
    assert np.all(np.abs(dq0 - start.dq_d[0]) <= tiny.initial.box_dq)
    again = initial_states(tiny, 123, 50)
    assert np.array_equal(q0, again[0]) and np.array_equal(dq0, again[1])
    assert not np.array_equal(q0, initial_states(tiny, 124, 50)[0])


def test_states_independent_of_batching_and_grid_order(tiny):
    """Sample i of a point gets the same state whatever the batch size and the point's grid index."""
    points = [(0, {"Tc": 4.0}), (1, {"Tc": 6.0})]
    small = make_tasks(tiny, points, 7, 5, 2, 0.01)
    large = make_tasks(tiny, list(reversed([(i, p) for i, p in points])), 7, 5, 5, 0.01)
    assert len(small) == 6 and len(large) == 2
    by_point = {t.point: t.seed for t in large}
    for task in small:
        assert by_point[task.point] == task.seed
    keys = [t.key for t in small]
    assert len(set(keys)) == len(keys)


def test_task_rows_equal_a_direct_simulation(tiny):
    """simulate_task's numbers equal a direct simulate() of the same initial states, summarised by hand."""
    point = {"Tc": 6.0}
    task = make_tasks(tiny, [(3, point)], 0, 4, 4, 0.01)[0]
    rows = simulate_task(tiny, task)
    scenario = apply_point(tiny, point)
    q0, dq0 = initial_states(scenario, task.seed, 4)
    record = simulate(scenario, batch_initial=(q0, dq0))
    assert np.array_equal(rows["q0_0"], q0[:, 0]) and np.array_equal(rows["dq0_1"], dq0[:, 1])
    for b in range(4):
        error = np.abs(record.e1[:, b, :]).max(axis=1)
        outside = np.nonzero(error > 0.01)[0]
        expected = record.t[0] if outside.size == 0 else (
            np.inf if outside[-1] == len(record.t) - 1 else record.t[outside[-1] + 1])
        assert rows["settling_time"][b] == expected
        assert rows["meets_Tc"][b] == (expected <= 6.0)
    assert list(rows["point_id"]) == [3] * 4 and not rows["diverged"].any()


def test_diverged_trajectories_are_counted_not_fatal():
    """From the ±1 box the continuous form diverges for some states: they are flagged, the rest simulated."""
    wide = tiny_scenario(box=1.0, duration=0.3, mode="continuous")
    task = make_tasks(wide, [(0, {"Tc": 4.0})], 0, 6, 6, 0.01)[0]
    rows = simulate_task(wide, task)
    assert rows["diverged"].any()
    assert np.all(np.isfinite(rows["diverged_time"][rows["diverged"]]))
    assert np.all(np.isnan(rows["settling_time"][rows["diverged"]]))
    assert not rows["meets_Tc"][rows["diverged"]].any()
    if (~rows["diverged"]).any():
        assert np.all(~np.isnan(rows["settling_time"][~rows["diverged"]]))


def test_point_without_gamma_gives_error_rows(tiny):
    """A point breaking a hypothesis (rho too large, no γ) yields rows with the error, not an exception."""
    task = make_tasks(tiny, [(0, {"rho": 0.7})], 0, 2, 2, 0.01)[0]
    rows = simulate_task(tiny, task)
    assert all("beta" in message for message in rows["error"])
    assert np.isnan(rows["settling_time"]).all() and not rows["meets_Tc"].any()


@pytest.mark.parametrize("mode", ["continuous", "digital"])
def test_both_modes_run(tiny, mode):
    """A task runs in either simulation mode (grid key mode)."""
    task = make_tasks(tiny, [(0, {"mode": mode})], 0, 2, 2, 0.01)[0]
    rows = simulate_task(tiny, task)
    assert rows["settling_time"].shape == (2,) and (rows["error"] == "").all()


def test_audit_task_row_and_error_row(tiny):
    """The audit task returns one row with the audit's residual bound; a point without γ gives the error."""
    from pptnc_proof.analysis.sweep.tasks import AUDIT_COLUMNS, audit_task, make_audit_tasks

    good, bad = make_audit_tasks(tiny, [(0, {"Tc": 6.0}), (1, {"rho": 0.7})], 0.01)
    row = audit_task(tiny, good)
    assert set(AUDIT_COLUMNS) <= set(row) and row["audit_error"][0] == ""
    assert row["audit_residual_bound_e1"][0] > 0 and row["audit_sigma"][0] >= 0
    failed = audit_task(tiny, bad)
    assert "beta" in failed["audit_error"][0] and np.isnan(failed["audit_residual_bound_e1"][0])
