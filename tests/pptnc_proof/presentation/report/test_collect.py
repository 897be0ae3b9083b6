"""A report variant's computations are the toolkit's own: the nominal run's metrics and figures, a divergence
turned into one sentence, the checker's suggestion only for a failing file, certificates only when defined."""

import numpy as np
import pytest

from pptnc_proof.dynamics.metrics import metrics
from pptnc_proof.dynamics.simulate import simulate
from pptnc_proof.input.scenarios import resolve_scenario, unavailable_reason
from pptnc_proof.presentation.report.collect import arm_study, run_check, run_simulation, run_suggest


def test_run_simulation_reports_the_simulators_metrics_and_figures():
    """Metrics are metrics(simulate(scenario)) exactly; the figures are the run's, without the ‖Ψ‖ one; no failure."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.2)
    got, figures, failure, study = run_simulation(scenario)
    assert got == metrics(simulate(scenario)) and failure is None and study is None  # two joints: no Sect. 4.2 study
    assert {"tracking", "errors", "torques", "sigma_hat", "network"} <= set(figures) and "psi_norm" not in figures
    assert "end_effector" not in figures  # two joints: no end-effector figure


def _study_record(arm):
    """A hand-made record of two joints, 1 s apart samples up to 6 s, T_c = 5 s: joint 1 leaves the 0.01 rad band
    at t = 4 s (0.02 rad) and is saturated at t = 1 and 3 s; joint 2 stays at 0.003 rad after t = 0 and never
    saturates; q = q_d + e1 at a fixed pose."""
    from types import SimpleNamespace

    t = np.arange(7.0)
    e1 = np.zeros((7, 1, 2))
    e1[:, 0, 0] = [0.5, 0.05, 0.004, 0.002, 0.02, 0.001, 0.0005]
    e1[:, 0, 1] = [0.3, 0.003, -0.003, 0.003, -0.003, 0.003, 0.002]
    tau = np.zeros((7, 1, 2))
    tau[[1, 3], 0, 0] = [-7.0, 9.5]
    tau[:, 0, 1] = 3.0
    q_d = np.tile(np.array([0.4, -0.7]), (7, 1, 1))
    return SimpleNamespace(t=t, e1=e1, tau=tau, tau_max=np.array([7.0, 5.0]), q=q_d + e1, q_d=q_d, Tc=5.0, n=2)


def test_arm_study_measures_convergence_saturation_and_the_end_effector():
    """The Sect. 4.2 study of a run: per joint the error from 4 s on and from T_c on, the settling time, the time at
    the limit (|tau| >= tau_max, each saturated sample counting its period; exactly at the limit counts) and the
    first/last saturated sample; the end-effector error is the arm's forward kinematics of q against q_d over each
    window (norm and components), the attitude error in degrees; a window past the run's end is None; JSON-ready."""
    import json

    from pptnc_proof.dynamics.plant import resolve

    arm = resolve(resolve_scenario("paper-2dof")).arm
    record = _study_record(arm)
    study = arm_study(record, arm)
    assert json.loads(json.dumps(study, allow_nan=False)) == study
    assert (study["after_s"], study["Tc"], study["tol"], study["duration"]) == (4.0, 5.0, 0.01, 6.0)
    one, two = study["joints"]
    assert one["max_abs_error_after_rad"] == 0.02 and one["max_abs_error_after_Tc_rad"] == 0.001
    assert one["settling_time"] == 5.0  # back in the band after the 0.02 rad sample at t = 4 s
    assert (one["saturated_time_s"], one["first_saturated_s"], one["last_saturated_s"]) == (2.0, 1.0, 3.0)
    assert two["max_abs_error_after_rad"] == 0.003 and two["settling_time"] == 1.0
    assert (two["saturated_time_s"], two["first_saturated_s"], two["last_saturated_s"]) == (0.0, None, None)
    assert (one["tau_max"], two["tau_max"]) == (7.0, 5.0)
    position, _ = arm.end_effector(record.q[:, 0])
    position_d, _ = arm.end_effector(record.q_d[:, 0])
    gap = np.abs(position - position_d)
    ee = study["end_effector"]
    assert ee["after"]["max_position_error_m"] == pytest.approx(gap[4:].max(axis=0).tolist(), rel=1e-12)
    assert ee["after"]["max_position_norm_m"] == pytest.approx(np.linalg.norm(position - position_d, axis=1)[4:].max())
    assert ee["after_Tc"]["max_position_norm_m"] < ee["after"]["max_position_norm_m"]  # the 0.02 rad sample is at 4 s
    assert ee["after"]["max_attitude_error_deg"][2] == pytest.approx(np.degrees(0.02 - 0.003), rel=1e-9)  # planar: yaw = q1 + q2
    late = arm_study(record, arm, after=6.5)
    assert late["joints"][0]["max_abs_error_after_rad"] is None
    assert late["end_effector"]["after"]["max_position_error_m"] is None
    assert arm_study(record, arm, tol=0.001)["joints"][1]["settling_time"] is None  # never below 0.001 rad at the end


@pytest.mark.skipif(bool(unavailable_reason("ur5")), reason="optional extra [robots] (example-robot-data) not installed")
def test_a_published_urdf_arm_gets_the_study_with_its_joint_names_and_tool_frame():
    """The bundled UR5 (URDF as published, six joints): the Sect. 4.2 study of its run is named by the URDF's
    joints, its end effector is the tool0 frame placed by Pinocchio's forward kinematics; a window past the run's
    end is None."""
    from pptnc_proof.dynamics.plant import resolve

    scenario = resolve_scenario("ur5").with_simulation(duration=0.3)
    arm = resolve(scenario).arm
    record = simulate(scenario)
    study = arm_study(record, arm)
    assert [j["name"] for j in study["joints"]] == list(arm.joint_names) and len(study["joints"]) == 6
    assert study["frame"] == "tool0" and study["end_effector"]["after"]["max_position_norm_m"] is None
    short = arm_study(record, arm, after=0.1)
    position, _ = arm.end_effector(record.q[:, 0])
    position_d, _ = arm.end_effector(record.q_d[:, 0])
    assert short["end_effector"]["after"]["max_position_norm_m"] == pytest.approx(
        np.linalg.norm(position - position_d, axis=1)[record.t >= 0.1].max(), rel=1e-12)
    assert short["end_effector"]["after"]["max_position_norm_m"] > 0


def test_a_divergence_becomes_one_sentence_with_time_and_joint():
    """The published gains in continuous form diverge at once: the failure names the time and the joint,
    and what was recorded before it is still measured (or nothing when fewer than two samples exist)."""
    scenario = resolve_scenario("paper-2dof").with_simulation(mode="continuous", duration=0.5)
    got, figures, failure, study = run_simulation(scenario)
    assert study is None
    assert failure.startswith("The nominal simulation diverged at t = ") and " on joint " in failure
    assert "\n" not in failure
    assert (got is None and figures == {}) or len(got) == 2


def test_suggestion_only_for_a_failing_file(monkeypatch):
    """A check whose every level holds gives no suggestion (None); a failing one gives the suggester's notes as
    comments and the changed [controller] keys as TOML (4 significant digits, the old value beside it); no change
    or a refusal say so. The suggester itself (seconds, through the checker) is tested in test_suggest and
    stubbed here."""
    import tomllib
    from types import SimpleNamespace

    import pptnc_proof.analysis.suggest as suggest
    from pptnc_proof.errors import InputError

    scenario = resolve_scenario("paper-2dof")
    proposal = SimpleNamespace(notes=["lower k1"], changes={"k1": (20.0, 0.463219), "k2": ([15.0, 15.0], [1.76, 1.75])})
    monkeypatch.setattr(suggest, "suggest_parameters", lambda sc: proposal)
    assert run_suggest(scenario, {"passed": True}) is None
    text = run_suggest(scenario, {"passed": False})
    assert text.startswith("# lower k1\n[controller]  # only the changed keys\n")
    assert "k1 = 0.4632  # was 20\n" in text and "k2 = [1.76, 1.75]  # was [15, 15]\n" in text
    body = text.split("[controller]", 1)[1].split("\n", 1)[1]
    assert tomllib.loads(body) == {"k1": 0.4632, "k2": [1.76, 1.75]}
    monkeypatch.setattr(suggest, "suggest_parameters", lambda sc: SimpleNamespace(notes=["nothing"], changes={}))
    assert run_suggest(scenario, {"passed": False}) is None

    def refuse(sc):
        raise InputError("no arm")

    monkeypatch.setattr(suggest, "suggest_parameters", refuse)
    assert run_suggest(scenario, {"passed": False}) == "# no suggestion: no arm"


def test_certificate_is_none_when_gamma_is_undefined(monkeypatch):
    """run_check returns the checker's JSON object as it is, and the arb certificate: None with ρ too large
    (β ≤ 0), not a made-up ball; for a valid file a narrow ball around γ (the float γ is within a few ulps of it:
    it is an evaluation, the ball encloses the exact value). The checker itself (seconds, with its falsification
    runs) is tested in tests/pptnc_proof/analysis/checker/ and stubbed here."""
    import pptnc_proof.analysis.checker as checker
    from pptnc_proof.theory.theorem import theorem_constants

    class Report:
        def __init__(self, scenario):
            self.scenario = scenario

        def as_dict(self):
            return {"scenario": self.scenario.name, "passed": None}

    monkeypatch.setattr(checker, "check", Report)
    report, cert = run_check(resolve_scenario("paper-2dof").with_controller(rho=0.6))
    assert cert is None and report == {"scenario": "paper-2dof", "passed": None}
    _, cert = run_check(resolve_scenario("paper-2dof"))
    gamma = theorem_constants(resolve_scenario("paper-2dof").controller).gamma
    assert cert["gamma"]["lower"] <= gamma * (1 + 1e-14) and gamma * (1 - 1e-14) <= cert["gamma"]["upper"]
    assert cert["gamma"]["upper"] - cert["gamma"]["lower"] < 1e-12 * gamma
    assert np.isfinite(cert["guaranteed_settling_time"]["mid"])


@pytest.mark.slow
def test_experiment_study_is_the_simulators_error_in_degrees():
    """At 5 ms over 6.5 s: both designs, each file's own scheme; the error is max |e1| over t >= 6 s and the joints of
    a direct pp.simulate of the same file at the same period, in degrees; the worst joint and its saturated fraction
    are the record's; the target flag is "below 0.2 degrees" (the published gains miss it, the tuned ones meet it);
    Theorem 1's bound is pp.theorem_constants' (above T_c with r2 = 2, below with r2 = 0.79); the dict is JSON."""
    import json
    import math

    import pptnc_proof as pp
    from pptnc_proof.presentation.report.collect import run_experiment_study

    study = run_experiment_study(periods=(0.005,), duration=6.5)
    assert json.loads(json.dumps(study, allow_nan=False)) == study
    assert [d["scenario"] for d in study["designs"]] == ["paper-experiment", "paper-experiment-tuned"]
    assert (study["target_deg"], study["after_s"], study["periods_s"]) == (0.2, 6.0, [0.005])
    flags = []
    for design in study["designs"]:
        (run,) = design["runs"]
        scenario = pp.load_scenario(design["scenario"])
        assert design["scheme"] == scenario.simulation.scheme
        record = pp.simulate(scenario, dt=0.005, duration=6.5)
        per_joint = np.max(np.abs(record.e1[record.t >= 6.0, 0, :]), axis=0)
        worst = int(np.argmax(per_joint))
        assert run["max_abs_error_after_rad"] == float(per_joint[worst])
        assert run["max_abs_error_after_deg"] == pytest.approx(float(per_joint[worst]) * 180.0 / math.pi, rel=1e-12)
        assert run["per_joint_deg"] == pytest.approx(np.degrees(per_joint).tolist(), rel=1e-12)
        assert run["worst_joint"] == worst + 1 and run["failure"] is None
        assert run["saturated_fraction"] == metrics(record)[worst]["saturated_fraction"]
        assert run["meets_target"] is (run["max_abs_error_after_deg"] < 0.2)
        assert run["system"] == record.system == f"the 5 ms implementation, scheme {scenario.simulation.scheme}"
        constants = pp.theorem_constants(scenario)
        assert design["guaranteed_settling_time"] == pytest.approx(constants.guaranteed_settling_time, rel=1e-12)
        assert design["bound_within_Tc"] is (constants.guaranteed_settling_time <= scenario.controller.Tc)
        assert run["s2_loop_gain"] > 0 and run["practical"] in ("hold", "violated", "not covered")
        flags.append((run["meets_target"], design["bound_within_Tc"]))
    assert flags == [(False, False), (True, True)]


def test_lemma_obligations_are_reused_only_when_every_one_held(tmp_path, monkeypatch):
    """The report's lemma obligations come back equal from the result cache; a run with a failing obligation is
    not stored (the next call verifies again)."""
    import lemmas
    from lemmas.base import Obligation

    from pptnc_proof.presentation.report import collect

    monkeypatch.setenv("PPTNC_CACHE_DIR", str(tmp_path))
    calls = []

    class Fake:
        name = "Lemma 9: fake"

        def __init__(self, ok):
            self.ok = ok

        def verify(self, samples, seed):
            calls.append((samples, seed))
            return [Obligation("lemma9.sampled.x", "sampled", self.ok, f"{samples} samples")]

    monkeypatch.setattr(lemmas, "ALL", [Fake(True)])
    first = collect.lemma_obligations(7, 3)
    assert first == collect.lemma_obligations(7, 3) == [("Lemma 9", Obligation("lemma9.sampled.x", "sampled", True,
                                                                                 "7 samples"))]
    assert calls == [(7, 3)]
    collect.lemma_obligations(8, 3)
    assert calls[-1] == (8, 3)
    monkeypatch.setattr(lemmas, "ALL", [Fake(False)])
    collect.lemma_obligations(5, 1)
    collect.lemma_obligations(5, 1)
    assert calls[-2:] == [(5, 1), (5, 1)]
