"""Published-URDF quirks (``tests/corpus/quirk_*.urdf``): each loads as published or is refused in one line.

Small hand-written URDFs with one quirk each, as the arms of
``example-robot-data`` have them (no optional package needed): massless
frames on fixed joints, gripper joints, a continuous joint, effort 0, a
placeholder effort, a kinematic-only model, and a massless moving body.
Each test checks what the user sees: the loaded arm, and ``pptnc check
--no-simulate`` on a scenario naming the file (exit code, finding, message).
"""

import io
import json
from contextlib import redirect_stdout
from pathlib import Path

import numpy as np
import pytest

from pptnc_proof.cli import main
from pptnc_proof.dynamics.arms.urdf import from_urdf
from pptnc_proof.errors import InputError

HERE = Path(__file__).resolve().parent

SCENARIO = """
[controller]
p = 0.7
q = 1.2
phi = 0.95
rho = 0.5
k1 = 0.3
k2 = 5.0
c1 = 0.2
c2 = 0.2
a = 2.0
l1 = 0.01
l2 = 0.01
r1 = 0.1
r2 = 0.1
lam = 0.1
Tc = 4.0
eta0 = 0.0
sigma_hat0 = 0.0

[arm]
urdf = "{urdf}"
armature = [0.5, 0.3]
{arm}

[initial]
box_q = {box_q}
box_dq = 0.05

[reference]
q_d = ["{q_d}", "0.2*sin(0.5*t)"]

[simulation]
mode = "digital"
dt = 0.001
duration = 5.0
"""


def _scenario(tmp_path, urdf, arm="", q_d="0.3*sin(0.5*t)", box_q=0.05):
    path = tmp_path / "s.toml"
    path.write_text(SCENARIO.format(urdf=HERE / urdf, arm=arm, q_d=q_d, box_q=box_q))
    return path


def _check(path):
    """Exit code and JSON of ``pptnc check PATH --json --no-simulate`` (100 sampled poses)."""
    buffer = io.StringIO()
    with redirect_stdout(buffer), pytest.raises(SystemExit) as done:
        main(["check", str(path), "--json", "--no-simulate", "--samples", "100"])
    return done.value.code, json.loads(buffer.getvalue())


def _codes(data):
    return {f["code"] for f in data["violations"] + data["warnings"]}


def test_massless_frames_on_fixed_joints_are_merged(tmp_path):
    """A tool frame of mass 0 and a zero-inertia sensor of 0.05 kg: loaded, merged into link2 (1 + 0.05 kg)."""
    arm = from_urdf(HERE / "quirk_massless_frame.urdf")
    assert arm.n == 2 and np.allclose(arm.masses, [2.0, 1.05])
    assert arm.model.existFrame("tool_frame") and arm.model.existFrame("ft_sensor")
    code, data = _check(_scenario(tmp_path, "quirk_massless_frame.urdf"))
    assert code == 0 and "joint-limits-ok" in _codes(data)


def test_a_massless_moving_body_is_refused_by_name(tmp_path):
    """joint2 moves a link of mass 0: exit 2, one line naming the joint and the link, and how to lock it."""
    code, data = _check(_scenario(tmp_path, "quirk_massless_moving.urdf", arm='tau_max = [60.0, 30.0]'))
    message = data["error"]["message"]
    assert code == 2 and "\n" not in message
    assert "joint 'joint2' moves a massless body (link 'link2'" in message and "locked = {joint2 = 0.0}" in message


def test_gripper_joints_locked_leave_the_arm_joints(tmp_path):
    """locked = {fingers}: the two revolute joints are controlled, the fingers' mass rides on link2."""
    arm = from_urdf(HERE / "quirk_gripper.urdf", locked={"finger_joint1": 0.02, "finger_joint2": 0.0})
    assert arm.n == 2 and arm.joint_names == ("joint1", "joint2") and arm.locked == {"finger_joint1": 0.02,
                                                                                         "finger_joint2": 0.0}
    assert np.isclose(arm.masses[1], 1.03)
    code, data = _check(_scenario(tmp_path, "quirk_gripper.urdf",
                                  arm="locked = {finger_joint1 = 0.0, finger_joint2 = 0.0}"))
    assert code == 0


def test_gripper_joints_choose_the_chain_with_joints(tmp_path):
    """joints = [joint1, joint2] is the same chain; without a choice the fingers are prismatic joints in m and N."""
    chosen = from_urdf(HERE / "quirk_gripper.urdf", joints=["joint1", "joint2"])
    assert chosen.joint_names == ("joint1", "joint2") and chosen.locked == {"finger_joint1": 0.0, "finger_joint2": 0.0}
    every = from_urdf(HERE / "quirk_gripper.urdf")
    assert every.n == 4 and list(every.tau_max) == [60.0, 30.0, 20.0, 20.0]
    assert any("finger_joint1, finger_joint2 are prismatic" in w for w in every.warnings)
    code, data = _check(_scenario(tmp_path, "quirk_gripper.urdf", arm='locked = {finger_joint1 = 0.05}'))
    assert code == 2 and "finger_joint1 = 0.05 is outside its position limits [0, 0.04]" in data["error"]["message"]


def test_a_continuous_joint_is_one_unbounded_angle(tmp_path):
    """joint1 continuous: nq = nv = 2, no position limit on it, the same M as a revolute joint at the same angle."""
    arm = from_urdf(HERE / "quirk_continuous.urdf")
    assert arm.model.nq == arm.model.nv == 2
    assert arm.position_limits[0][0] == -np.inf and arm.position_limits[1][0] == np.inf
    revolute = from_urdf(HERE / "quirk_effort_zero.urdf", tau_max=[60.0, 30.0])  # the same links, joint1 revolute
    q = np.array([2.9, -0.4])  # 2.9 rad is beyond the revolute file's limits but not the continuous joint's
    assert np.allclose(arm.mass_matrix(q), revolute.mass_matrix(q), rtol=1e-12)
    assert np.allclose(arm.gravity(q), revolute.gravity(q), rtol=1e-12) and abs(arm.gravity(q)[0]) > 1
    code, data = _check(_scenario(tmp_path, "quirk_continuous.urdf", q_d="4 + 0.3*sin(0.5*t)"))
    assert code == 0 and "reference-outside-limits" not in _codes(data)


def test_effort_zero_is_refused_until_tau_max_is_given(tmp_path):
    """Effort 0 ('unlimited' in URDF) is never used as a limit: exit 2 naming both joints; with tau_max it loads."""
    with pytest.raises(InputError, match="no usable effort limit for joint\\(s\\) joint1, joint2"):
        from_urdf(HERE / "quirk_effort_zero.urdf")
    code, data = _check(_scenario(tmp_path, "quirk_effort_zero.urdf"))
    assert code == 2 and "give [arm] tau_max" in data["error"]["message"]
    code, data = _check(_scenario(tmp_path, "quirk_effort_zero.urdf", arm="tau_max = [60.0, 30.0]"))
    assert code == 0


def test_a_placeholder_effort_is_flagged_by_name(tmp_path):
    """Effort 50000 on joint2 (about 3000 x the arm's gravity scale): loaded, flagged, a violation in check."""
    arm = from_urdf(HERE / "quirk_placeholder_effort.urdf")
    (note,) = [w for w in arm.warnings if "placeholder" in w]
    assert "joint(s) joint2 (50000)" in note and "joint1" not in note
    code, data = _check(_scenario(tmp_path, "quirk_placeholder_effort.urdf"))
    assert code == 1 and "tau-max-placeholder" in {f["code"] for f in data["violations"]}
    code, data = _check(_scenario(tmp_path, "quirk_placeholder_effort.urdf", arm="tau_max = [60.0, 30.0]"))
    assert code == 0 and "tau-max-placeholder" not in _codes(data)


def test_a_kinematic_only_model_is_refused(tmp_path):
    """Every link of mass 0 (a kinematic description): exit 2 saying so, in one line."""
    code, data = _check(_scenario(tmp_path, "quirk_kinematic_only.urdf"))
    assert code == 2 and "kinematic only" in data["error"]["message"] and "\n" not in data["error"]["message"]


def test_reference_and_box_outside_the_limits_are_findings(tmp_path):
    """joint1 is limited to [-2.5, 2.5]: a reference reaching 2.6, a box of +-3 rad and a reference faster than
    2 rad/s are violations, by joint; just inside each limit they are not."""
    code, data = _check(_scenario(tmp_path, "quirk_massless_frame.urdf", q_d="2.3 + 0.3*sin(0.5*t)"))
    violations = {f["code"]: f for f in data["violations"]}
    text = violations["reference-outside-limits"]["message"]
    assert code == 1 and "joint 1 (joint1) is 2.5" in text and "outside its position limits [-2.5, 2.5]" in text
    code, data = _check(_scenario(tmp_path, "quirk_massless_frame.urdf", q_d="2.1 + 0.3*sin(0.5*t)"))
    assert code == 0 and "joint-limits-ok" in _codes(data)  # at most 2.4 < 2.5
    arm = from_urdf(HERE / "quirk_massless_frame.urdf")
    assert _limit_codes(tmp_path, arm, box_q=2.6) == {"initial-box-outside-limits"}
    assert _limit_codes(tmp_path, arm, box_q=1.9) == {"joint-limits-ok"}  # 0 +- 1.9 inside [-2, 2] and [-2.5, 2.5]
    assert _limit_codes(tmp_path, arm, q_d="0.3*sin(7*t)") == {"reference-velocity-limit"}  # 2.1 rad/s > 2
    assert _limit_codes(tmp_path, arm, q_d="0.3*sin(5*t)") == {"joint-limits-ok"}  # 1.5 rad/s < 2


def _limit_codes(tmp_path, arm, **changes):
    """The codes of the checker's limit findings for the scenario with ``changes``."""
    from pptnc_proof.analysis.checker import limit_findings
    from pptnc_proof.input.params import load_scenario

    return {f.code for f in limit_findings(load_scenario(_scenario(tmp_path, arm_file(arm), **changes)), arm)}


def arm_file(arm):
    """The corpus file of an arm loaded from it (by its robot name)."""
    return f"{arm.name}.urdf"
