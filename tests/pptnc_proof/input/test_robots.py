"""Published robot descriptions: the registry, the joints of a URDF and the choice of the controlled chain."""

import math

import pytest

from pptnc_proof.errors import InputError
from pptnc_proof.input import robots
from pptnc_proof.input.robots import ROBOTS, UrdfJoint, robot_entry, robot_urdf, select_joints, urdf_joints

ARM = (
    '<robot name="t"><link name="base"/><link name="a"/><link name="b"/><link name="c"/><link name="tip"/>'
    '<joint name="j1" type="revolute"><parent link="base"/><child link="a"/>'
    '<limit lower="-2" upper="2" effort="40" velocity="3"/></joint>'
    '<joint name="j2" type="continuous"><parent link="a"/><child link="b"/><limit effort="20" velocity="4"/></joint>'
    '<joint name="finger" type="prismatic"><parent link="b"/><child link="c"/>'
    '<limit lower="0.01" upper="0.04" effort="10" velocity="0.2"/></joint>'
    '<joint name="tool" type="fixed"><parent link="c"/><child link="tip"/></joint>'
    '<transmission name="t1"><joint name="j1"/><actuator name="m1"/></transmission></robot>'
)


@pytest.fixture
def joints(tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text(ARM)
    return urdf_joints(path)


def test_urdf_joints_lists_moving_joints_once_with_their_limits(joints):
    """Fixed joints and <transmission> joint references are not joints; a continuous joint is unbounded."""
    assert [j.name for j in joints] == ["j1", "j2", "finger"]
    j1, j2, finger = joints
    assert (j1.lower, j1.upper, j1.effort, j1.velocity) == (-2.0, 2.0, 40.0, 3.0)
    assert j2.type == "continuous" and j2.lower == -math.inf and j2.upper == math.inf and j2.effort == 20.0
    assert finger.type == "prismatic" and finger.child == "c" and finger.lower == 0.01


def test_a_joint_without_a_stated_range_is_unbounded(tmp_path):
    """URDF's default lower = upper = 0 is no range at all: treated as unbounded, not as a joint stuck at 0."""
    path = tmp_path / "a.urdf"
    path.write_text('<robot name="t"><link name="base"/><link name="a"/><joint name="j" type="revolute">'
                    '<parent link="base"/><child link="a"/><limit lower="0" upper="0" effort="0" velocity="0"/>'
                    '</joint></robot>')
    (joint,) = urdf_joints(path)
    assert joint.lower == -math.inf and joint.upper == math.inf and joint.effort == 0.0


def test_urdf_joints_input_errors(tmp_path):
    """A missing file, malformed XML or a non-<robot> root are input errors."""
    with pytest.raises(InputError, match="not found"):
        urdf_joints(tmp_path / "none.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot><link")
    with pytest.raises(InputError, match="malformed URDF"):
        urdf_joints(bad)
    bad.write_text("<sdf/>")
    with pytest.raises(InputError, match="expected <robot>"):
        urdf_joints(bad)


def test_default_chain_is_every_moving_joint(joints):
    assert select_joints(joints) == (("j1", "j2", "finger"), {})


def test_joints_keeps_file_order_and_holds_the_rest_inside_their_limits(joints):
    """joints = [j2, j1]: controlled in file order; the finger held at 0 moved into [0.01, 0.04]."""
    controlled, held = select_joints(joints, ["j2", "j1"])
    assert controlled == ("j1", "j2") and held == {"finger": 0.01}


def test_locked_values_are_used_and_the_rest_controlled(joints):
    controlled, held = select_joints(joints, locked={"finger": 0.03, "j1": -1.5})
    assert controlled == ("j2",) and held == {"j1": -1.5, "finger": 0.03}


def test_default_locked_applies_only_without_a_choice(joints):
    """A registry arm's default hold (the gripper) gives way to an explicit joints/locked."""
    assert select_joints(joints, default_locked=("finger",)) == (("j1", "j2"), {"finger": 0.01})
    assert select_joints(joints, locked={"j2": 0.5}, default_locked=("finger",)) == (("j1", "finger"), {"j2": 0.5})


@pytest.mark.parametrize("controlled, locked, match, code", [
    (["j3"], None, "no moving joint 'j3'.*did you mean 'j2'", "unknown-joint"),
    (None, {"tool": 0.0}, r"\[arm\] locked: no moving joint 'tool'", "unknown-joint"),
    (["j1", "j1"], None, "j1 listed twice", "bad-joints"),
    (["j1"], {"j1": 0.0}, "both in joints and locked", "bad-joints"),
    (None, {"finger": 0.05}, r"finger = 0.05 is outside its position limits \[0.01, 0.04\]", "out-of-range"),
    (None, {"j1": 2.5}, r"j1 = 2.5 is outside", "out-of-range"),
    (None, {"j1": 0.0, "j2": 0.0, "finger": 0.02}, "nothing is left to control", "joint-count"),
])
def test_bad_choices_are_input_errors(joints, controlled, locked, match, code):
    with pytest.raises(InputError, match=match) as exc:
        select_joints(joints, controlled, locked)
    assert exc.value.code == code and exc.value.exit_code == 2


def test_a_value_at_the_limit_is_inside(joints):
    """The boundary of the position range is allowed (j1 = 2 of [-2, 2]; an unbounded joint takes any value)."""
    assert select_joints(joints, locked={"j1": 2.0, "j2": 1e3})[1] == {"j1": 2.0, "j2": 1e3}


def test_registry_names_and_unknown_names():
    """Every entry names its URDF; an unknown name suggests the nearest one."""
    assert ROBOTS["panda"].locked == ("panda_finger_joint1", "panda_finger_joint2")
    assert all(entry.path.endswith(".urdf") for entry in ROBOTS.values())
    with pytest.raises(InputError, match="did you mean 'panda'") as exc:
        robot_entry("pandas")
    assert exc.value.code == "unknown-robot"


def test_missing_package_says_how_to_install(monkeypatch):
    """Without example-robot-data a robot name is an input error naming the extra to install."""
    monkeypatch.setattr(robots, "robots_dir", lambda: None)
    with pytest.raises(InputError, match=r'pip install -e "\.\[robots\]"') as exc:
        robot_urdf("panda")
    assert exc.value.code == "robots-missing"


def test_robot_urdf_in_a_given_folder(tmp_path):
    """The path is the registry's, under the folder; a folder without the file is refused."""
    target = tmp_path / ROBOTS["ur5"].path
    with pytest.raises(InputError, match="is not in the installed example-robot-data"):
        robot_urdf("ur5", tmp_path)
    target.parent.mkdir(parents=True)
    target.write_text(ARM)
    assert robot_urdf("ur5", tmp_path) == target


def test_installed_package_is_found_when_present():
    """With the optional extra installed, the panda's URDF is a file of its robots folder."""
    if robots.robots_dir() is None:
        pytest.skip("example-robot-data is not installed (optional extra [robots])")
    path = robot_urdf("panda")
    assert path.is_file() and [j.name for j in urdf_joints(path)][-1] == "panda_finger_joint2"


def test_urdf_joint_is_a_value():
    assert UrdfJoint("a", "revolute", "l", -1.0, 1.0, 5.0, 2.0) == UrdfJoint("a", "revolute", "l", -1.0, 1.0, 5.0, 2.0)
