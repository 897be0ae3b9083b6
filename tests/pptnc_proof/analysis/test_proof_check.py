"""A scenario's numbers for the prover: the arm's input gain, the joint groups, the audit's verdict table."""

import math

import numpy as np
import pytest

from pptnc_proof.analysis.audit.steps import AUDIT_KEYS
from pptnc_proof.analysis.proof_check import input_gain_range, proof_verdicts, scenario_settings
from pptnc_proof.input.scenarios import resolve_scenario


def test_input_gain_of_the_two_link_arm():
    """b = 1/M_ii: joint 1 between 1/(7.96 + 2.4) and 1/(7.96 − 2.4) (cos q2 = ∓1 sampled closely), joint 2 = 1/5.96."""
    b = input_gain_range(resolve_scenario("paper-2dof"), samples=2000, seed=1)
    assert math.isclose(b[0, 0], 1 / 10.36, rel_tol=1e-3) and math.isclose(b[0, 1], 1 / 5.56, rel_tol=1e-3)
    assert b[0, 0] >= 1 / 10.36 - 1e-12 and b[0, 1] <= 1 / 5.56 + 1e-12
    assert np.allclose(b[1], 1 / 5.96, rtol=1e-12)


def test_load_event_widens_the_range():
    """paper-2dof-load's heavier second link after t = 5 s lowers the smallest b of joint 1."""
    plain = input_gain_range(resolve_scenario("paper-2dof"), samples=200)
    loaded = input_gain_range(resolve_scenario("paper-2dof-load"), samples=200)
    assert loaded[0, 0] < plain[0, 0]


def test_joint_groups_and_numbers():
    """Equal gains share one proof; per-joint k2 of the nine-joint tuned file splits them; numbers are the file's."""
    settings, b_range, notes = scenario_settings(resolve_scenario("paper-2dof"), samples=50)
    assert len(settings) == 1 and settings[0].joints == (1, 2) and len(b_range) == 2
    numbers = settings[0].numbers
    assert numbers["k1"] == 20.0 and numbers["d_bar"] == 2.0 and math.isclose(numbers["s"], 43.8258, rel_tol=1e-4)
    settings, _, _ = scenario_settings(resolve_scenario("paper-9dof-tuned"), samples=20)
    assert len(settings) > 1 and sorted(j for s in settings for j in s.joints) == list(range(1, 10))


@pytest.mark.slow
def test_proof_verdicts_for_the_audit():
    """Every audit label has a verdict: the proof steps proved, (62) for the actual loop refuted."""
    verdicts = proof_verdicts(AUDIT_KEYS, "g")
    assert set(verdicts) == set(AUDIT_KEYS)
    assert verdicts["(43)"]["verdict"] == "proved" and verdicts["(52)-(57)"]["verdict"] == "proved"
    assert verdicts["(62) proof model"]["verdict"] == "proved" and verdicts["(62)"]["verdict"] == "refuted"
    assert all(v["mode"] == "general" for v in verdicts.values())
