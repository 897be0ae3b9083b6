"""A scenario's numbers for the prover: the arm's input gain, the joint groups, the audit's verdict table."""

import json
import math

import numpy as np
import pytest

from pptnc_proof.analysis import proof_check
from pptnc_proof.analysis.audit.steps import AUDIT_KEYS
from pptnc_proof.analysis.proof_check import label_verdicts, scenario_input_gain, scenario_settings
from pptnc_proof.input.scenarios import resolve_scenario


def test_input_gain_of_the_two_link_arm():
    """b = 1/M_ii: joint 1 exactly between 1/(7.96 + 2.4) and 1/(7.96 − 2.4) (cos q2 = ±1 on the grid), joint 2 =
    1/5.96; stated as exact."""
    b = scenario_input_gain(resolve_scenario("paper-2dof"), samples=20, seed=1)
    assert math.isclose(b.lower[0], 1 / 10.36, rel_tol=1e-12) and math.isclose(b.upper[0], 1 / 5.56, rel_tol=1e-12)
    assert np.allclose([b.lower[1], b.upper[1]], 1 / 5.96, rtol=1e-12)
    assert b.evidence == "exact" and "over 24 poses of the joint box" in b.sampling()


def test_load_event_widens_the_range():
    """paper-2dof-load's heavier second link after t = 5 s lowers the smallest b of joint 1; both arms counted."""
    plain = scenario_input_gain(resolve_scenario("paper-2dof"), samples=200)
    loaded = scenario_input_gain(resolve_scenario("paper-2dof-load"), samples=200)
    assert loaded.lower[0] < plain.lower[0] and loaded.arms == 2 and plain.arms == 1
    assert "each of the 2 arms" in loaded.sampling() and "arms" not in plain.sampling()


def test_joint_groups_and_numbers():
    """Equal gains share one proof; per-joint k2 of the nine-joint tuned file splits them; numbers are the file's."""
    settings, b_range, notes, sampling = scenario_settings(resolve_scenario("paper-2dof"), samples=50)
    assert len(settings) == 1 and settings[0].joints == (1, 2) and len(b_range) == 2
    numbers = settings[0].numbers
    assert numbers["k1"] == 20.0 and numbers["d_bar"] == 2.0 and math.isclose(numbers["s"], 43.8258, rel_tol=1e-4)
    assert settings[0].b_sampling == sampling and sampling.startswith("over 54 poses") and sampling in notes[0]
    settings, _, _, _ = scenario_settings(resolve_scenario("paper-9dof-tuned"), samples=20)
    assert len(settings) > 1 and sorted(j for s in settings for j in s.joints) == list(range(1, 10))


@pytest.mark.slow
def test_proof_verdicts_for_the_audit():
    """Every audit label has a verdict: the proof steps proved, (62) for the actual loop refuted (the prover's
    run of this test session: the suite's result cache starts empty, see tests/conftest.py)."""
    verdicts = proof_check.proof_verdicts(AUDIT_KEYS, "g")
    assert set(verdicts) == set(AUDIT_KEYS)
    assert verdicts["(43)"]["verdict"] == "proved" and verdicts["(52)-(57)"]["verdict"] == "proved"
    assert verdicts["(62) proof model"]["verdict"] == "proved" and verdicts["(62)"]["verdict"] == "refuted"
    assert all(v["mode"] == "general" for v in verdicts.values())


def test_check_and_prove_take_one_range_of_the_input_gain():
    """The check's coverage constants and the prover's settings carry the same range and the same sampling
    sentence for one file (the load scenario: two arms); a different seed changes both the same way."""
    from pptnc_proof.analysis.checker import check

    scenario = resolve_scenario("paper-2dof-load")
    for seed in (0, 4):
        gain = check(scenario, simulate=False, samples=40, seed=seed).constants["input_gain"]
        _, b_range, notes, sampling = scenario_settings(scenario, samples=40, seed=seed)
        assert b_range == [list(pair) for pair in zip(gain["lower"], gain["upper"])]
        assert sampling == gain["sampling"] and f"(seed {seed})" in sampling and sampling in notes[0]


def test_general_verdicts_are_cached_only_when_every_obligation_was_decided(tmp_path, monkeypatch):
    """A general proof that decided everything is reused by the next process-level call; one with an unknown
    (a solver's time limit) is computed again; the key holds the drive and the solver versions."""
    monkeypatch.setenv("PPTNC_CACHE_DIR", str(tmp_path))
    runs = []

    def fake(eta_drive, nonsingular, decided):
        runs.append((eta_drive, nonsingular))
        return {"(43)": {"verdict": "proved" if decided else "unknown", "method": "lemma", "obligations": ["step.43"],
                         "mode": "general"}}, decided

    monkeypatch.setattr(proof_check, "_general_verdicts", lambda e, n: fake(e, n, decided=False))
    assert proof_check._cached_verdicts("g", False)[0]["(43)"]["verdict"] == "unknown"
    assert proof_check._cached_verdicts("g", False)[1] is False and len(runs) == 2
    monkeypatch.setattr(proof_check, "_general_verdicts", lambda e, n: fake(e, n, decided=True))
    assert proof_check._cached_verdicts("g", False) == (fake("g", False, True)[0], False)
    assert proof_check._cached_verdicts("g", False) == (fake("g", False, True)[0], True)
    assert proof_check._cached_verdicts("sat", False)[1] is False and runs[-1] == ("sat", False)
    assert proof_check._cached_verdicts("g", True)[1] is False
    entry = json.loads(next((tmp_path / "general-proof").iterdir()).read_text())
    assert {"eta_drive", "nonsingular", "sympy", "solvers"} <= set(entry["record"]["inputs"])


def test_label_verdicts_combine_the_obligations_behind_each_label():
    """A label is proved only when every obligation behind it is: one refuted or unknown part decides it; a label
    whose obligations the proof does not have is left out; the methods are joined."""
    obligations = {"a": {"verdict": "proved", "method": "lemma"}, "b": {"verdict": "proved", "method": "identity"},
                   "c": {"verdict": "refuted", "method": "smt"}, "d": {"verdict": "unknown", "method": "smt"}}
    out = label_verdicts({"ab": ("a", "b"), "ac": ("a", "c"), "ad": ("a", "d"), "zz": ("z",)}, obligations)
    assert out["ab"]["verdict"] == "proved" and out["ab"]["method"] == "identity+lemma"
    assert out["ac"]["verdict"] == "refuted" and out["ad"]["verdict"] == "unknown" and "zz" not in out
    assert out["ab"]["obligations"] == ["a", "b"] and out["ab"]["mode"] == "general"


def test_a_scenario_proof_is_reused_only_for_the_same_content(tmp_path, monkeypatch):
    """The report's scenario proof comes from the cache for the same scenario and file digests; another gain,
    other file digests or a proof with an unknown are proved (again)."""
    import dataclasses

    monkeypatch.setenv("PPTNC_CACHE_DIR", str(tmp_path))
    runs = []

    class Fake:
        def __init__(self, scenario):
            self.k1 = list(scenario.controller.k1)

        def to_json(self):
            return {"k1": self.k1, "counts": {"unknown": 1 if self.k1[0] == 7.0 else 0}}

    monkeypatch.setattr(proof_check, "prove_scenario", lambda scenario: runs.append(1) or Fake(scenario))
    scenario = resolve_scenario("paper-2dof-tuned")
    other = dataclasses.replace(scenario, controller=dataclasses.replace(scenario.controller, k1=(7.0, 9.0)))
    first = proof_check.cached_scenario_proof(scenario, {"parameter file": "a"})
    assert proof_check.cached_scenario_proof(scenario, {"parameter file": "a"}) == first and len(runs) == 1
    assert proof_check.cached_scenario_proof(scenario, {"parameter file": "b"}) == first and len(runs) == 2
    assert proof_check.cached_scenario_proof(other, {"parameter file": "a"})["k1"] == [7.0, 9.0] and len(runs) == 3
    proof_check.cached_scenario_proof(other, {"parameter file": "a"})
    assert len(runs) == 4  # the proof with an unknown was not stored
