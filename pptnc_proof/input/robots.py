"""Published robot descriptions: the arms of ``example-robot-data`` and the joints of any URDF.

``[arm] robot = "panda"`` names an arm that the ``example-robot-data`` package
ships (an optional extra: ``pip install -e ".[robots]"``); :func:`robot_urdf`
turns the name into the path of its URDF, unedited. Without the package the
name is an :class:`~pptnc_proof.errors.InputError` (exit 2) that says how to
install it.

The controlled chain of a URDF is chosen here, from the XML alone (no
dynamics library): :func:`urdf_joints` lists the moving joints in file order
and :func:`select_joints` applies ``[arm] joints = [...]`` (the controlled
joints; every other moving joint is locked) or ``[arm] locked = {name =
value}`` (those joints locked at the value, the rest controlled). Locked
joints without a value are held at 0, moved into their position limits.
The dynamics stage locks them with Pinocchio's reduced model.
"""

from __future__ import annotations

import difflib
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from pptnc_proof.errors import InputError

__all__ = [
    "ROBOTS",
    "RobotEntry",
    "UrdfJoint",
    "INSTALL_HINT",
    "robots_dir",
    "robot_urdf",
    "robot_entry",
    "urdf_joints",
    "select_joints",
]

#: What a user without the optional package is told.
INSTALL_HINT = 'install the optional robot descriptions: pip install -e ".[robots]" (example-robot-data)'


@dataclass(frozen=True)
class RobotEntry:
    """A fixed-base arm of ``example-robot-data``.

    Attributes
    ----------
    name : str
        The name ``[arm] robot`` takes.
    path : str
        The URDF, relative to the package's ``robots`` folder.
    locked : tuple of str
        Moving joints held by default (grippers, a head, the other arm), each at 0
        moved into its limits; ``[arm] joints``/``locked`` replace this choice.
    description : str
    """

    name: str
    path: str
    locked: tuple = ()
    description: str = ""


def _entries():
    """The registry, in listing order."""
    baxter_right = ("right_s0", "right_s1", "right_e0", "right_e1", "right_w0", "right_w1", "right_w2")
    grippers = ("l_gripper_l_finger_joint", "l_gripper_r_finger_joint", "r_gripper_l_finger_joint",
                "r_gripper_r_finger_joint")
    rows = [
        RobotEntry("panda", "panda_description/urdf/panda.urdf", ("panda_finger_joint1", "panda_finger_joint2"),
                   "Franka Emika Panda, 7 arm joints (fingers locked)"),
        RobotEntry("ur3", "ur_description/urdf/ur3_robot.urdf", (), "Universal Robots UR3, 6 joints"),
        RobotEntry("ur3_limited", "ur_description/urdf/ur3_joint_limited_robot.urdf", (), "UR3, joint-limited"),
        RobotEntry("ur3_gripper", "ur_description/urdf/ur3_gripper.urdf", (), "UR3 with a gripper body"),
        RobotEntry("ur5", "ur_description/urdf/ur5_robot.urdf", (), "Universal Robots UR5, 6 joints"),
        RobotEntry("ur5_limited", "ur_description/urdf/ur5_joint_limited_robot.urdf", (), "UR5, joint-limited"),
        RobotEntry("ur5_gripper", "ur_description/urdf/ur5_gripper.urdf", (), "UR5 with a gripper body"),
        RobotEntry("ur10", "ur_description/urdf/ur10_robot.urdf", (), "Universal Robots UR10, 6 joints"),
        RobotEntry("ur10_limited", "ur_description/urdf/ur10_joint_limited_robot.urdf", (), "UR10, joint-limited"),
        RobotEntry("kinova", "kinova_description/robots/kinova.urdf", (), "Kinova Jaco2 j2s6s200, 6 joints"),
        RobotEntry("xarm7", "xarm_description/urdf/xarm7.urdf", (), "UFactory xArm7, 7 joints"),
        RobotEntry("z1", "z1_description/urdf/z1.urdf", ("jointGripper",), "Unitree Z1, 6 joints (gripper locked)"),
        RobotEntry("so100", "so_arm_description/urdf/so100.urdf", ("gripper",), "SO-100, 5 joints (gripper locked)"),
        RobotEntry("so101", "so_arm_description/urdf/so101.urdf", ("gripper",), "SO-101, 5 joints (gripper locked)"),
        RobotEntry("talos_arm", "talos_data/robots/talos_left_arm.urdf", ("gripper_left_joint",),
                   "TALOS left arm, 6 joints (gripper locked)"),
        RobotEntry("baxter", "baxter_description/urdf/baxter.urdf", ("head_pan",) + baxter_right + grippers,
                   "Baxter left arm, 7 joints (head, right arm and grippers locked)"),
        RobotEntry("double_pendulum", "double_pendulum_description/urdf/double_pendulum.urdf", (),
                   "double pendulum, 2 joints"),
        RobotEntry("double_pendulum_continuous",
                   "double_pendulum_description/urdf/double_pendulum_continuous.urdf", (),
                   "double pendulum, 2 continuous joints"),
        RobotEntry("double_pendulum_simple", "double_pendulum_description/urdf/double_pendulum_simple.urdf", (),
                   "double pendulum (simple geometry), 2 joints"),
        RobotEntry("asr_twodof", "asr_twodof_description/urdf/TwoDofs.urdf", (), "ASR planar two-joint arm"),
        RobotEntry("finger_edu", "finger_edu_description/robots/finger_edu.urdf", (), "TriFinger finger, 3 joints"),
    ]
    return {row.name: row for row in rows}


#: The fixed-base arms of ``example-robot-data`` by name.
ROBOTS = _entries()


def robots_dir() -> Path | None:
    """The ``robots`` folder of the installed ``example-robot-data``, or None when it is not installed.

    Returns
    -------
    pathlib.Path or None
    """
    from importlib import metadata

    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        return None
    folder = Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))
    return folder if folder.is_dir() else None


def robot_entry(name: str) -> RobotEntry:
    """The registry entry of an arm name.

    Parameters
    ----------
    name : str

    Returns
    -------
    RobotEntry

    Raises
    ------
    InputError
        An unknown name (the nearest one suggested).
    """
    if name not in ROBOTS:
        close = difflib.get_close_matches(str(name), list(ROBOTS), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise InputError(f"[arm] robot: unknown arm {name!r}{hint} (see `pptnc robots`)", code="unknown-robot")
    return ROBOTS[name]


def robot_urdf(name: str, folder: Path | None = None) -> Path:
    """The URDF file of an ``example-robot-data`` arm.

    Parameters
    ----------
    name : str
        A key of :data:`ROBOTS`.
    folder : pathlib.Path, optional
        The ``robots`` folder; default :func:`robots_dir`.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    InputError
        Unknown name, or the package is not installed (with :data:`INSTALL_HINT`).
    """
    entry = robot_entry(name)
    folder = robots_dir() if folder is None else Path(folder)
    if folder is None:
        raise InputError(f"[arm] robot = {name!r} needs the example-robot-data package; {INSTALL_HINT}",
                         code="robots-missing")
    path = folder / entry.path
    if not path.is_file():
        raise InputError(f"[arm] robot = {name!r}: {path} is not in the installed example-robot-data",
                         code="robots-missing")
    return path


@dataclass(frozen=True)
class UrdfJoint:
    """A moving joint as the URDF states it (``nan`` where a limit is absent).

    Attributes
    ----------
    name, type, child : str
    lower, upper : float
        Position limits (rad or m); ``-inf``/``inf`` for a continuous joint or
        one without a stated range (absent, or ``lower = upper``).
    effort, velocity : float
        ``<limit effort>`` (N·m or N) and ``<limit velocity>``; ``nan`` when absent.
    """

    name: str
    type: str
    child: str
    lower: float
    upper: float
    effort: float
    velocity: float


def _attr(element, key):
    """A float attribute, ``nan`` when absent or unreadable (the dynamics stage validates numbers)."""
    if element is None or element.get(key) is None:
        return math.nan
    try:
        return float(element.get(key))
    except ValueError:
        return math.nan


def urdf_joints(path) -> list[UrdfJoint]:
    """The moving (non-fixed) joints of a URDF, in file order.

    Parameters
    ----------
    path : str or pathlib.Path

    Returns
    -------
    list of UrdfJoint

    Raises
    ------
    InputError
        Missing or malformed file, or not a ``<robot>``.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"URDF file not found: {path}", code="missing-file")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise InputError(f"malformed URDF {path}: {exc}", code="bad-urdf") from None
    if root.tag != "robot":
        raise InputError(f"{path} is not a URDF: root element is <{root.tag}>, expected <robot>", code="bad-urdf")
    out = []
    for joint in root.findall("joint"):  # direct children: <transmission> has <joint> elements too
        kind = joint.get("type")
        if kind == "fixed":
            continue
        limit = joint.find("limit")
        child = joint.find("child")
        lower, upper = _attr(limit, "lower"), _attr(limit, "upper")
        if kind == "continuous" or not (math.isfinite(lower) and math.isfinite(upper) and lower < upper):
            lower, upper = -math.inf, math.inf  # continuous, or no range stated (URDF's default 0, 0)
        out.append(UrdfJoint(str(joint.get("name")), str(kind), "" if child is None else str(child.get("link")),
                             lower, upper, _attr(limit, "effort"), _attr(limit, "velocity")))
    return out


def _hold_value(joint: UrdfJoint) -> float:
    """0 moved into the joint's position limits (the default hold of a locked joint)."""
    value = 0.0
    if math.isfinite(joint.lower):
        value = max(value, joint.lower)
    if math.isfinite(joint.upper):
        value = min(value, joint.upper)
    return value


def _unknown(names, valid, where):
    """InputError for joint names not in ``valid``, with the nearest one."""
    for name in names:
        if name not in valid:
            close = difflib.get_close_matches(str(name), valid, n=1, cutoff=0.5)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"{where}: no moving joint {name!r} in the URDF{hint} (moving joints: "
                             f"{', '.join(valid)})", code="unknown-joint")


def select_joints(joints: list[UrdfJoint], controlled=None, locked=None, default_locked=()):
    """Split the moving joints into the controlled chain and the locked ones.

    Parameters
    ----------
    joints : list of UrdfJoint
        From :func:`urdf_joints`.
    controlled : sequence of str, optional
        ``[arm] joints``: the controlled joints (file order is kept).
    locked : dict, optional
        ``[arm] locked``: joint name → held position (rad or m).
    default_locked : sequence of str, optional
        Held when neither ``controlled`` nor ``locked`` is given (a registry arm's grippers).

    Returns
    -------
    tuple
        ``(controlled names, {locked name: value})``, controlled in file order.

    Raises
    ------
    InputError
        An unknown or repeated name, a joint both controlled and locked, a
        held value outside the joint's position limits, or nothing left to control.
    """
    names = [j.name for j in joints]
    by_name = {j.name: j for j in joints}
    locked = dict(locked or {})
    _unknown(locked, names, "[arm] locked")
    if controlled is not None:
        controlled = list(controlled)
        _unknown(controlled, names, "[arm] joints")
        repeated = sorted({n for n in controlled if controlled.count(n) > 1})
        if repeated:
            raise InputError(f"[arm] joints: {', '.join(repeated)} listed twice", code="bad-joints")
        both = [n for n in controlled if n in locked]
        if both:
            raise InputError(f"[arm]: joint(s) {', '.join(both)} are both in joints and locked", code="bad-joints")
        chosen = [n for n in names if n in controlled]
    elif locked:
        chosen = [n for n in names if n not in locked]
    else:
        chosen = [n for n in names if n not in set(default_locked)]
    held = {}
    for name in names:
        if name in chosen:
            continue
        joint = by_name[name]
        value = float(locked[name]) if name in locked else _hold_value(joint)
        if not math.isfinite(value) or (math.isfinite(joint.lower) and value < joint.lower) or \
                (math.isfinite(joint.upper) and value > joint.upper):
            raise InputError(f"[arm] locked: {name} = {value:g} is outside its position limits "
                             f"[{joint.lower:g}, {joint.upper:g}]", code="out-of-range")
        held[name] = value
    if not chosen:
        raise InputError("[arm]: every moving joint is locked; nothing is left to control", code="joint-count")
    return tuple(chosen), held
