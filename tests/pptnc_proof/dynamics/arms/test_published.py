"""The arms of example-robot-data as published: survey_robot loads each one unedited or says why not."""

import json
import math

import numpy as np
import pytest

from pptnc_proof.dynamics.arms import published
from pptnc_proof.dynamics.arms.published import RobotSummary, survey_robot, survey_robots
from pptnc_proof.errors import InputError
from pptnc_proof.input import robots
from pptnc_proof.input.robots import ROBOTS

needs_robots = pytest.mark.skipif(robots.robots_dir() is None,
                                  reason="example-robot-data is not installed (optional extra [robots])")


@needs_robots
def test_panda_loads_with_its_seven_arm_joints_and_published_limits():
    """Panda: 7 joints (2 fingers locked), efforts 87/12 N m, joint 4 limited to [-3.07, -0.07], no armature."""
    row = survey_robot("panda", samples=50)
    assert row.loads and row.reason == "" and len(row.joints) == 7 and row.locked == ("panda_finger_joint1",
                                                                                       "panda_finger_joint2")
    assert row.effort == (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)
    assert row.lower[3] == pytest.approx(-3.0718) and row.upper[3] == pytest.approx(-0.0698)
    assert row.armature == "none (zero)" and row.b_max > 50 and 15 < row.mass < 20 and row.warnings == ()


@needs_robots
def test_effort_zero_arm_is_refused_in_one_line():
    """The double pendulum states effort 0 on both joints: not loaded, the reason names them."""
    row = survey_robot("double_pendulum")
    assert not row.loads and "joint1, joint2" in row.reason and "\n" not in row.reason and math.isnan(row.b_max)
    assert "/" not in row.reason.split(":")[0]  # the path is left out of the one line


@needs_robots
def test_continuous_and_placeholder_arms():
    """Kinova (3 continuous joints) loads with unbounded limits there; finger_edu's 1000 N m is flagged."""
    kinova = survey_robot("kinova", samples=20)
    assert kinova.loads and sum(math.isinf(v) for v in kinova.lower) == 3
    finger = survey_robot("finger_edu", samples=20)
    assert finger.loads and any("placeholder" in w for w in finger.warnings)


@pytest.mark.slow
@needs_robots
def test_every_registered_arm_loads_or_says_why():
    """The whole registry: each arm loads or has a one-line reason; the JSON form has no inf/nan."""
    rows = survey_robots(samples=5)
    assert [row.name for row in rows] == list(ROBOTS)
    for row in rows:
        assert row.loads == (row.reason == "") and "\n" not in row.reason
        json.dumps(row.as_dict(), allow_nan=False)
    assert sum(row.loads for row in rows) >= 15


def test_as_dict_cleans_non_finite_numbers():
    row = RobotSummary("x", "d", True, lower=(-math.inf, -1.0), upper=(math.inf, 1.0), b_max=float("nan"))
    data = row.as_dict()
    assert data["lower"] == [None, -1.0] and data["upper"] == [None, 1.0] and data["b_max"] is None


def test_unknown_name_and_missing_package(monkeypatch):
    """An unknown arm is an input error; without the package the message says how to install it."""
    with pytest.raises(InputError, match="unknown arm"):
        survey_robot("no_such_arm")
    monkeypatch.setattr(robots, "robots_dir", lambda: None)
    with pytest.raises(InputError, match="robots"):
        survey_robot("panda")


def test_a_refused_description_in_a_folder(tmp_path, monkeypatch):
    """A registry path holding a kinematic-only file gives loads=False with the loader's reason."""
    target = tmp_path / ROBOTS["asr_twodof"].path
    target.parent.mkdir(parents=True)
    target.write_text('<robot name="k"><link name="base"/><link name="a"/><joint name="j" type="revolute">'
                      '<parent link="base"/><child link="a"/><limit lower="-1" upper="1" effort="5" velocity="1"/>'
                      '</joint></robot>')
    original = robots.robot_urdf
    monkeypatch.setattr(robots, "robot_urdf", lambda name, folder=None: original(name, tmp_path))
    row = published.survey_robot("asr_twodof")
    assert not row.loads and "kinematic only" in row.reason and np.isnan(row.mass)
