"""The comparison: controller names, the load-change metrics, each controller's own guarantee, the rows and
the JSON contract — on hand-made records (exact answers) and one short run of the real pipeline."""

import math

import numpy as np
import pytest

from pptnc_proof.analysis.compare import (Comparison, ControllerRun, comparison_json, comparison_rows,
                                          load_change_metrics, resolve_controller_names, run_comparison,
                                          settling_guarantee)
from pptnc_proof.dynamics.comparators import COMPARATORS
from pptnc_proof.dynamics.record import SimulationRecord
from pptnc_proof.errors import InputError
from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.theory.theorem import theorem_constants


def _record(t, e1):
    """A one-member record with the given ``(T, n)`` errors."""
    e1 = np.asarray(e1, dtype=float)[:, None, :]
    zeros = np.zeros_like(e1)
    return SimulationRecord(t=np.asarray(t, dtype=float), e1=e1, tau=zeros, tau_sat=zeros, Tc=1.0,
                            tau_max=np.full(e1.shape[2], 10.0))


def test_controller_names_all_or_a_list_in_order_without_duplicates():
    """``None``, '' and 'all' mean every comparator; a list keeps its order, drops repeats and 'pptnc', ignores case."""
    assert resolve_controller_names(None) == resolve_controller_names("all") == resolve_controller_names("") \
        == list(COMPARATORS)
    assert resolve_controller_names(" SFSMC,pid,pptnc,sfsmc ") == ["sfsmc", "pid"]


def test_unknown_controller_names_the_nearest():
    """A misspelt name is an InputError (unknown-controller) naming the closest comparator and the valid ones."""
    with pytest.raises(InputError) as info:
        resolve_controller_names("pid,sopsmk")
    assert info.value.code == "unknown-controller"
    assert "'sopsmc'" in info.value.message and "valid:" in info.value.message


def test_load_change_peak_and_recovery_by_hand():
    """Peak |e| after the event and the time until |e| < tol for good, per joint: joint 1 leaves the band at
    the event and is back inside from t = 0.8 (recovery 0.3 s), joint 2 never leaves it (0), joint 3 never recovers (None)."""
    t = np.round(np.arange(0, 1.01, 0.1), 10)
    e1 = np.zeros((t.size, 3))
    e1[6, 0], e1[7, 0] = -0.3, 0.02  # after the event at 0.5: peak 0.3, last outside sample at 0.6
    e1[:, 1] = 0.004
    e1[:, 1][0] = 0.5  # outside before the event only
    e1[8:, 2] = 0.05
    out = load_change_metrics(_record(t, e1), event_time=0.5, tol=0.01)
    assert out[0]["peak_error_after_event"] == pytest.approx(0.3)
    assert out[0]["recovery_time"] == pytest.approx(0.8 - 0.5)
    assert out[1] == {"peak_error_after_event": pytest.approx(0.004), "recovery_time": 0.0}
    assert out[2]["recovery_time"] is None and out[2]["peak_error_after_event"] == pytest.approx(0.05)


def test_load_change_tolerance_is_strict_on_both_sides():
    """An error exactly at tol is outside the band (|e| < tol is required); just below it is inside."""
    t = np.array([0.0, 1.0, 2.0, 3.0])
    at = load_change_metrics(_record(t, [[0.0], [0.01], [0.01], [0.01]]), 0.5, tol=0.01)
    below = load_change_metrics(_record(t, [[0.0], [0.0099], [0.0099], [0.0099]]), 0.5, tol=0.01)
    assert at[0]["recovery_time"] is None and below[0]["recovery_time"] == 0.0


def test_load_change_after_the_run_has_no_numbers():
    """A run that ends before the event has no peak and no recovery time (None), for every joint."""
    out = load_change_metrics(_record([0.0, 0.1], [[0.1, 0.2], [0.1, 0.2]]), event_time=5.0, tol=0.01)
    assert out == [{"peak_error_after_event": None, "recovery_time": None}] * 2


def test_pptnc_guarantee_is_the_theorem_bound_not_tc():
    """PPTNC's guarantee is T_c·γ_required/γ of Theorem 1 (1.74 s for Sect. 4.1, below T_c = 4; 11.5 s for Sect. 4.2,
    above T_c = 8)."""
    for name, expect in (("paper-2dof", 1.74), ("paper-9dof", 11.54)):
        scenario = resolve_scenario(name)
        g = settling_guarantee("pptnc", None, scenario)
        assert g["settling_bound"] == pytest.approx(theorem_constants(scenario.controller).guaranteed_settling_time)
        assert round(g["settling_bound"], 2) == expect and "Theorem 1" in g["source"]


def test_pptnc_guarantee_when_a_hypothesis_fails():
    """With β ≤ 0 (ρ too large) there is no bound: None, and the reason instead."""
    g = settling_guarantee("pptnc", None, resolve_scenario("paper-2dof").with_controller(rho=0.6))
    assert g["settling_bound"] is None and "beta" in g["conditions"]


def test_model_based_guarantees_and_none_for_the_others():
    """SOPSMC reports T1 + T2, SFSMC its Polyakov bound with the exact supremum below it; model-free ones have none."""
    scenario = resolve_scenario("paper-2dof-tuned")
    sop = COMPARATORS["sopsmc"](scenario)
    g = settling_guarantee("sopsmc", sop, scenario)
    assert g["settling_bound"] == pytest.approx(sop.gains.T1 + sop.gains.T2)
    sf = settling_guarantee("sfsmc", COMPARATORS["sfsmc"](scenario), scenario)
    assert 0 < sf["exact_supremum"] <= sf["settling_bound"]
    assert settling_guarantee("afbtc", COMPARATORS["afbtc"](scenario), scenario) is None


def _comparison():
    """A two-controller comparison from hand-made records (one with a load change, one diverged)."""
    t = np.arange(0, 3.01, 0.5)
    rec = _record(t, np.zeros((t.size, 2)))
    joint_metrics = [{"max_abs_error_after_Tc": 0.0, "settling_time": 0.0}, {"max_abs_error_after_Tc": 0.1,
                                                                          "settling_time": None}]
    a = ControllerRun(name="pptnc", record=rec, metrics=joint_metrics,
                      load_change=[{"peak_error_after_event": 0.2, "recovery_time": 0.5},
                                   {"peak_error_after_event": 0.3, "recovery_time": None}],
                      guarantee={"settling_bound": 1.74, "source": "Theorem 1"})
    b = ControllerRun(name="pid", record=rec, metrics=joint_metrics, load_change=None, guarantee=None,
                      diverged={"time": 2.5, "joint": 2, "message": "diverged"}, info={"pid_tuning": {"ise": 1.0}})
    return Comparison(scenario="x", tol=0.01, mode="digital", dt=0.005, Tc=4.0, event_time=1.0, runs=(a, b))


def test_rows_one_per_controller_and_joint():
    """Rows are controller × joint (1-based) with the metrics, the load change (None when the run has none), the
    controller's bound and the divergence time."""
    rows = comparison_rows(_comparison())
    assert [(r["controller"], r["joint"]) for r in rows] == [("pptnc", 1), ("pptnc", 2), ("pid", 1), ("pid", 2)]
    assert rows[1]["peak_error_after_event"] == 0.3 and rows[1]["recovery_time"] is None
    assert rows[0]["settling_bound"] == 1.74 and rows[2]["settling_bound"] is None
    assert rows[2]["peak_error_after_event"] is None and rows[3]["diverged_at"] == 2.5 and rows[0]["diverged_at"] is None
    assert rows[1]["max_abs_error_after_Tc"] == 0.1


def test_json_contract():
    """``compare --json``: the header fields and per controller its joints (metrics + load change), guarantee,
    divergence and info."""
    data = comparison_json(_comparison())
    assert {k: data[k] for k in ("scenario", "mode", "dt", "Tc", "tol", "event_time")} == \
        {"scenario": "x", "mode": "digital", "dt": 0.005, "Tc": 4.0, "tol": 0.01, "event_time": 1.0}
    pptnc, pid = data["controllers"]
    assert pptnc["joints"][0] == {"joint": 1, "max_abs_error_after_Tc": 0.0, "settling_time": 0.0,
                                  "peak_error_after_event": 0.2, "recovery_time": 0.5}
    assert pid["joints"][1]["recovery_time"] is None and pid["diverged"]["joint"] == 2
    assert pid["info"] == {"pid_tuning": {"ise": 1.0}} and pptnc["guarantee"]["settling_bound"] == 1.74


def test_run_comparison_rejects_bad_tolerance_and_missing_arm():
    """A non-positive or NaN tolerance and a scenario without an arm are input errors, before any simulation."""
    scenario = resolve_scenario("paper-2dof-tuned")
    for tol in (0.0, -1.0, math.nan):
        with pytest.raises(InputError):
            run_comparison(scenario, names=[], tol=tol)
    from dataclasses import replace

    with pytest.raises(InputError):
        run_comparison(replace(scenario, arm=None), names=[])


def test_run_comparison_measures_every_controller_on_the_same_run():
    """A short comparison runs PPTNC first and then each named controller on the same time grid, with the
    load-change event of the scenario and every controller's metrics per joint."""
    scenario = resolve_scenario("paper-2dof-load").with_simulation(duration=0.3)
    seen = []
    comparison = run_comparison(scenario, names=["sopsmc"], progress=seen.append)
    assert seen == ["pptnc", "sopsmc"] and [r.name for r in comparison.runs] == ["pptnc", "sopsmc"]
    assert comparison.event_time == 5.0 and comparison.Tc == 4.0 and comparison.mode == scenario.simulation.mode
    for run in comparison.runs:
        assert len(run.metrics) == 2 and run.record.t.shape == comparison.runs[0].record.t.shape
        assert run.load_change == [{"peak_error_after_event": None, "recovery_time": None}] * 2  # ends before 5 s
