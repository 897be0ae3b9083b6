"""Tests of pptnc_proof.dynamics.record: the recorder's buffers and the record's accessors."""

import numpy as np
import pytest

from pptnc_proof.dynamics.record import DIAGNOSTIC_SIGNALS, SIGNALS, Recorder, SimulationRecord


def test_recorder_stores_rows_and_cuts_at_the_last_one():
    """Rows written come back as (rows, B, n); unwritten rows are dropped; metadata passes through."""
    rec = Recorder(steps=5, batch=2, n=3, keep=("q", "tau", "e1"))
    for k in range(3):
        value = np.full((2, 3), float(k))
        rec.store(k, 0.1 * k, {"e1": -value}, q=value, dq=value, tau=2 * value, state=np.zeros((2, 6)))
    record = rec.record(scenario="x", tau_max=np.array([1.0, 2.0, 3.0]))
    assert isinstance(record, SimulationRecord)
    assert record.q.shape == (3, 2, 3) and record.dq is None and record.n == 3 and record.batch == 2
    np.testing.assert_array_equal(record.tau[2], np.full((2, 3), 4.0))
    np.testing.assert_array_equal(record.e1[1], np.full((2, 3), -1.0))  # taken from the diagnostics
    assert record.joint(2, b=1)["q"].tolist() == [0.0, 1.0, 2.0]
    assert set(record.arrays()) >= {"t", "q", "tau", "e1", "scenario", "tau_max"}


def test_rebuilt_diagnostics_come_from_the_controller():
    """With ``rebuild`` the diagnostics are evaluated from stored q, q̇, state after the loop."""
    class Doubling:
        """Diagnostics are 2q (a stand-in for the law, a pure function of the state)."""

        def diagnostics(self, q, dq, ref, state, keys=None):
            return {key: 2 * q + ref.q_d for key in keys}

    class Grid:
        q_d = np.ones((4, 2))
        dq_d = np.zeros((4, 2))
        ddq_d = np.zeros((4, 2))

    rec = Recorder(steps=4, batch=1, n=2, keep=("q", "xi1", "eta"), rebuild=(Doubling(), Grid()), n_states=4)
    assert set(rec.rebuilt) == {"xi1", "eta"}
    for k in range(4):
        rec.store(k, float(k), None, q=np.full((1, 2), k), dq=np.zeros((1, 2)), state=np.zeros((1, 4)))
    record = rec.record()
    np.testing.assert_array_equal(record.xi1[:, 0, 0], 2 * np.arange(4) + 1)


def test_signal_names():
    """The diagnostic signals are a suffix of the signals; nothing is listed twice."""
    assert SIGNALS[-len(DIAGNOSTIC_SIGNALS):] == DIAGNOSTIC_SIGNALS
    assert len(set(SIGNALS)) == len(SIGNALS)
    with pytest.raises(StopIteration):
        SimulationRecord(t=np.zeros(1)).batch
