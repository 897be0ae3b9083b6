"""Fixed-base arms from URDF files: read, validate against the XML, build a Pinocchio arm.

Validation comes first, on the XML itself, because the URDF parser silently
turns what it cannot read into zeros: ``<mass value="nan"/>``, ``"1e400"``
or a negative mass would otherwise become a massless link and be simulated.
:func:`validate_urdf` rejects, naming the link or joint (an
:class:`~pptnc_proof.errors.InputError`, exit 2 in every command):

- a ``<mass value>`` that is not a finite number ``> 0``;
- an ``<inertia>`` whose six entries are not finite, or whose matrix is not
  positive definite, or violates the triangle inequalities of a physical body
  (``ixx + iyy ≥ izz`` and its permutations);
- an ``<origin>`` ``xyz``/``rpy`` or an ``<axis xyz>`` that is not three finite
  numbers (an axis of zero length too);
- ``<limit>`` ``lower``/``upper``/``effort``/``velocity`` that are not finite
  (effort and velocity ``≥ 0``, ``lower ≤ upper``);
- ``<dynamics>`` ``damping``/``friction``/``armature`` that are not finite
  numbers ``≥ 0``.

A link without ``<inertial>`` is massless on purpose and allowed.

Joint armature (URDF extension)
-------------------------------
Joint armature (rotor inertia × gear ratio²) decides whether any gains work
on a nine-joint arm (docs/reconstruction.md, "Arms"), but standard URDF has
no armature field and Pinocchio's parser leaves ``model.armature`` at zero.
:func:`from_urdf` therefore reads a **non-standard attribute** on the joint's
dynamics tag::

    <joint name="j1" type="revolute"> ... <dynamics damping="0" friction="0" armature="0.5"/> </joint>

(urdfdom and Pinocchio ignore unknown attributes, so such a file still loads
in other tools). An explicit ``armature=`` argument overrides the file. When a
moving joint has no (or zero) armature the loaded arm carries a message in
its ``warnings`` attribute; every command reports it.

Other URDF rules: fixed joints are merged (Pinocchio's usual behaviour),
``continuous`` joints are loaded as unbounded revolute joints (so ``q`` has
one angle per joint), every other moving joint type is an :class:`InputError`,
and so is a URDF without moving joints.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

from pptnc_proof.dynamics.arms.pinocchio_arm import PinocchioArm, nonneg_vector, refresh_warnings, set_gravity
from pptnc_proof.errors import InputError

__all__ = [
    "MOVING_JOINT_TYPES",
    "parse_urdf",
    "validate_urdf",
    "read_urdf_armature",
    "from_urdf",
]

#: Joint types loaded as moving joints.
MOVING_JOINT_TYPES = ("revolute", "continuous")


def parse_urdf(path: Path) -> ET.Element:
    """Read and XML-parse a URDF file.

    Parameters
    ----------
    path : pathlib.Path

    Returns
    -------
    xml.etree.ElementTree.Element
        The ``<robot>`` element.

    Raises
    ------
    InputError
        Missing/unreadable file, malformed XML, root not ``<robot>``.
    """
    if not path.is_file():
        raise InputError(f"URDF file not found: {path}", code="missing-file")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise InputError(f"malformed URDF {path}: {exc}", code="bad-urdf") from None
    except OSError as exc:
        raise InputError(f"cannot read URDF {path}: {exc}", code="missing-file") from None
    if root.tag != "robot":
        raise InputError(f"{path} is not a URDF: root element is <{root.tag}>, expected <robot>",
                         code="bad-urdf")
    return root


def _numbers(raw, count, what):
    """``count`` finite floats from a space-separated attribute, or an InputError naming ``what``."""
    try:
        values = [float(v) for v in str(raw).split()]
    except ValueError:
        values = []
    if len(values) != count or not all(math.isfinite(v) for v in values):
        need = "a finite number" if count == 1 else f"{count} finite numbers"
        raise InputError(f"{what} must be {need}, got {raw!r}", code="bad-urdf")
    return values


def _number(element, key, what, minimum=None, strict=False):
    """One finite float attribute (None when absent), checked against ``minimum``."""
    raw = element.get(key)
    if raw is None:
        return None
    (value,) = _numbers(raw, 1, f"{what} {key}")
    if minimum is not None and (value <= minimum if strict else value < minimum):
        need = f"> {minimum:g}" if strict else f">= {minimum:g}"
        raise InputError(f"{what} {key} must be a finite number {need}, got {raw!r}", code="bad-urdf")
    return value


def _origin(element, what):
    """Validate an ``<origin>`` child's ``xyz`` and ``rpy``."""
    origin = element.find("origin")
    if origin is None:
        return
    for key in ("xyz", "rpy"):
        if origin.get(key) is not None:
            _numbers(origin.get(key), 3, f"{what} <origin {key}>")


def _validate_link(link, path):
    """Mass and inertia of one link against the physics (module docstring)."""
    name = link.get("name")
    what = f"{path}: link {name!r}"
    inertial = link.find("inertial")
    if inertial is None:
        return
    _origin(inertial, what)
    mass = inertial.find("mass")
    if mass is None or mass.get("value") is None:
        raise InputError(f"{what}: <inertial> without <mass value>", code="bad-urdf")
    _number(mass, "value", f"{what} <mass>", minimum=0.0, strict=True)
    inertia = inertial.find("inertia")
    if inertia is None:
        raise InputError(f"{what}: <inertial> without <inertia>", code="bad-urdf")
    keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    values = {}
    for key in keys:
        if inertia.get(key) is None:
            raise InputError(f"{what} <inertia>: missing {key}", code="bad-urdf")
        values[key] = _number(inertia, key, f"{what} <inertia>")
    matrix = np.array([[values["ixx"], values["ixy"], values["ixz"]],
                       [values["ixy"], values["iyy"], values["iyz"]],
                       [values["ixz"], values["iyz"], values["izz"]]])
    eigen = np.linalg.eigvalsh(matrix)
    if not eigen.min() > 0:
        raise InputError(f"{what} <inertia> is not positive definite (eigenvalues "
                         f"{', '.join(f'{e:.3g}' for e in eigen)} kg m^2)", code="bad-urdf")
    ixx, iyy, izz = eigen  # principal moments: a physical body has each <= the sum of the other two
    if not (ixx + iyy >= izz * (1 - 1e-9)):
        raise InputError(f"{what} <inertia> violates the triangle inequality of a rigid body (principal moments "
                         f"{ixx:.3g}, {iyy:.3g}, {izz:.3g} kg m^2)", code="bad-urdf")


def _validate_joint(joint, path):
    """Origin, axis, limits and dynamics of one joint (module docstring)."""
    what = f"{path}: joint {joint.get('name')!r}"
    _origin(joint, what)
    axis = joint.find("axis")
    if axis is not None and axis.get("xyz") is not None:
        xyz = _numbers(axis.get("xyz"), 3, f"{what} <axis xyz>")
        if math.hypot(*xyz) == 0:
            raise InputError(f"{what} <axis xyz> has zero length", code="bad-urdf")
    limit = joint.find("limit")
    if limit is not None:
        lower, upper = _number(limit, "lower", f"{what} <limit>"), _number(limit, "upper", f"{what} <limit>")
        _number(limit, "effort", f"{what} <limit>", minimum=0.0)
        _number(limit, "velocity", f"{what} <limit>", minimum=0.0)
        if lower is not None and upper is not None and lower > upper:
            raise InputError(f"{what} <limit>: lower = {lower:g} > upper = {upper:g}", code="bad-urdf")
    dynamics = joint.find("dynamics")
    if dynamics is not None:
        for key in ("damping", "friction", "armature"):
            _number(dynamics, key, f"{what} <dynamics>", minimum=0.0)


def validate_urdf(root: ET.Element, path: Path) -> None:
    """Reject non-physical or unreadable numbers in a URDF before the parser can zero them.

    Parameters
    ----------
    root : xml.etree.ElementTree.Element
        The ``<robot>`` element.
    path : pathlib.Path
        For messages.

    Raises
    ------
    InputError
        The first bad attribute, naming the link or joint (module docstring).
    """
    for link in root.iter("link"):
        _validate_link(link, path)
    for joint in root.iter("joint"):
        _validate_joint(joint, path)


def read_urdf_armature(root: ET.Element) -> dict[str, float | None]:
    """Armature per moving joint from the non-standard ``<dynamics armature=".."/>``.

    Parameters
    ----------
    root : xml.etree.ElementTree.Element
        The ``<robot>`` element.

    Returns
    -------
    dict
        Joint name → armature in kg·m², ``None`` where absent.

    Raises
    ------
    InputError
        An armature value that is not a finite number ``≥ 0``.
    """
    out: dict[str, float | None] = {}
    for joint in root.iter("joint"):
        if joint.get("type") not in MOVING_JOINT_TYPES:
            continue
        dyn = joint.find("dynamics")
        raw = None if dyn is None else dyn.get("armature")
        if raw is None:
            out[joint.get("name")] = None
            continue
        try:
            value = float(raw)
        except ValueError:
            value = math.nan
        if not math.isfinite(value) or value < 0:
            raise InputError(f"joint {joint.get('name')!r}: armature must be a finite number >= 0, "
                             f"got {raw!r}", code="bad-urdf")
        out[joint.get("name")] = value
    return out


def _normalise_joints(root: ET.Element, path: Path) -> None:
    """Reject unsupported joint types; turn continuous joints into unbounded revolute ones.

    Parameters
    ----------
    root : xml.etree.ElementTree.Element
        Modified in place.
    path : pathlib.Path
        For messages.

    Raises
    ------
    InputError
        A moving joint that is neither revolute nor continuous.
    """
    for joint in root.iter("joint"):
        kind = joint.get("type")
        if kind == "fixed":
            continue
        if kind not in MOVING_JOINT_TYPES:
            raise InputError(f"{path}: joint {joint.get('name')!r} has type {kind!r}; only revolute "
                             "and continuous joints are supported", code="joint-type")
        if kind == "continuous":
            joint.set("type", "revolute")
            limit = joint.find("limit")
            if limit is None:
                limit = ET.SubElement(joint, "limit", effort="0", velocity="0")
            limit.set("lower", "-1e10")
            limit.set("upper", "1e10")


def from_urdf(path, tau_max=None, end_effector_frame: str | None = None,
              armature=None, gravity: float | None = None) -> PinocchioArm:
    """Load a fixed-base arm from a URDF file (validated first: module docstring).

    Parameters
    ----------
    path : str or pathlib.Path
        The URDF file.
    tau_max : array_like, optional
        ``(n,)`` torque limits in N·m; default: the URDF ``<limit effort>`` values
        (all must be positive).
    end_effector_frame : str, optional
        Tool frame; default: the model's last frame.
    armature : array_like, optional
        ``(n,)`` kg·m² in Pinocchio joint order; overrides the URDF's
        ``<dynamics armature>`` extension (see module docstring).
    gravity : float, optional
        Magnitude along −z; default: Pinocchio's 9.81.

    Returns
    -------
    PinocchioArm
        With ``warnings`` naming joints without armature.

    Raises
    ------
    InputError
        Missing file, malformed XML or URDF, a non-physical or unreadable
        number, an unsupported joint type, no moving joint,
        ``tau_max``/``armature`` length ≠ number of joints, bad values.
    """
    path = Path(path)
    root = parse_urdf(path)
    validate_urdf(root, path)
    urdf_armature = read_urdf_armature(root)
    _normalise_joints(root, path)
    try:
        model = pin.buildModelFromXML(ET.tostring(root, encoding="unicode"))
    except (ValueError, RuntimeError) as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise InputError(f"invalid URDF {path}: {first}", code="bad-urdf") from None
    n = model.nv
    if n == 0:
        raise InputError(f"{path}: the URDF has no moving joints", code="joint-count")
    names = [model.names[j] for j in range(1, model.njoints)]
    if tau_max is None:
        tau_max = np.array(model.effortLimit, dtype=float)
        if not (tau_max > 0).all():
            raise InputError(f"{path}: give tau_max (the URDF effort limits are {tau_max.tolist()})",
                             code="bad-tau-max")
    if np.ndim(tau_max) == 1 and len(tau_max) != n:
        raise InputError(f"{path}: tau_max has {len(tau_max)} entries but the URDF has {n} moving "
                         f"joints {names}", code="joint-count")
    if armature is not None:
        model.armature = nonneg_vector(armature, n, "armature")
    else:
        model.armature = np.array([urdf_armature.get(nm) or 0.0 for nm in names])
    if gravity is not None:
        set_gravity(model, gravity, direction=np.array([0.0, 0.0, -1.0]))
    model.name = root.get("name") or path.stem
    return PinocchioArm(model, tau_max, end_effector_frame, model.name, refresh_warnings((), model))
