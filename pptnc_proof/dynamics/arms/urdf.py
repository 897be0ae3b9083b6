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

Published descriptions as they are
----------------------------------
A link without ``<inertial>``, or with mass 0 (a tool or sensor frame), or
with zero rotational inertia (a point mass) is accepted: on a fixed joint
Pinocchio merges it into its parent body. What cannot be simulated is a
*moving* joint that carries nothing: a controlled joint whose inertia about
its axis (its own body and everything beyond it) is zero is refused by name,
and so is a description in which no link has mass (kinematic only).

The controlled chain is chosen with ``joints=``/``locked=``
(:func:`pptnc_proof.input.robots.select_joints`); the other moving joints
are locked at their held positions by ``pin.buildReducedModel``. Revolute
and continuous joints are angles (rad, N·m); a prismatic joint in the chain
is a length (m, N) and the arm carries a note saying so. Floating and planar
joints are refused.

``tau_max`` defaults to the URDF's ``<limit effort>`` of the controlled
joints. An effort of 0 (URDF for "no limit") or a missing one is refused by
name (give ``tau_max``); an effort above :data:`PLACEHOLDER_RATIO` times the
arm's gravity scale (the largest, over the joints, torque that holds
everything beyond a joint at its full reach, ``m g r``) is kept but flagged in the arm's ``warnings`` as a
likely placeholder, and ``pptnc check`` reports it as a violation until the
limit is stated in the file.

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
one angle per joint where Pinocchio's own loader would give ``cos, sin``:
``nq ≠ nv``), floating and planar joints are an :class:`InputError`, and so is
a URDF without moving joints. Only the ``<joint>`` and ``<link>`` children of
``<robot>`` are read (``<transmission>`` blocks name joints too). A joint
that shares its name with a link is renamed while the model is reduced
(Pinocchio looks joint frames up by name) and keeps its name in the arm.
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
    "PLACEHOLDER_RATIO",
    "PLACEHOLDER_WARNING",
    "PRISMATIC_WARNING",
    "gravity_scale",
    "parse_urdf",
    "validate_urdf",
    "read_urdf_armature",
    "from_urdf",
]

#: Joint types loaded as moving joints.
MOVING_JOINT_TYPES = ("revolute", "continuous", "prismatic")

#: An effort limit above this many times the arm's gravity scale (the largest m g r of its joints) is flagged
#: as a placeholder: the limits of the example-robot-data arms are 0.05-13 x it, the placeholders among them
#: (finger_edu's 1000 N m, the SO-100's 35 N m) 32-930 x, Baxter's 50000 N m head joint about 200 x.
PLACEHOLDER_RATIO = 20.0

#: Message of an effort limit that is likely a placeholder (the marker ``placeholder`` is matched by the checker).
PLACEHOLDER_WARNING = ("tau_max from the URDF effort limits of joint(s) {joints} ({efforts}) is up to {ratio:.3g} x the "
                       "torque that holds the whole arm at full reach ({scale:.3g} N m): likely a placeholder; "
                       "state [arm] tau_max")

#: Message of a prismatic joint in the controlled chain.
PRISMATIC_WARNING = "joint(s) {joints} are prismatic: their q is in m, q_dot in m/s and tau in N"

#: Inertia about a joint axis below this (kg m^2, or kg for a prismatic joint) counts as none.
_MASSLESS = 1e-12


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
    _number(mass, "value", f"{what} <mass>", minimum=0.0)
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
    scale = max(float(np.abs(matrix).max()), 1e-300)
    if not eigen.min() >= -1e-12 * scale:
        raise InputError(f"{what} <inertia> is not positive semidefinite (eigenvalues "
                         f"{', '.join(f'{e:.3g}' for e in eigen)} kg m^2)", code="bad-urdf")
    ixx, iyy, izz = eigen  # principal moments: a physical body has each <= the sum of the other two
    if eigen.max() > 0 and not (ixx + iyy >= izz * (1 - 1e-9)):
        raise InputError(f"{what} <inertia> violates the triangle inequality of a rigid body (principal moments "
                         f"{ixx:.3g}, {iyy:.3g}, {izz:.3g} kg m^2)", code="bad-urdf")


def _validate_joint(joint, path):
    """Origin, axis, limits and dynamics of one joint (module docstring)."""
    what = f"{path}: joint {joint.get('name')!r}"
    _origin(joint, what)
    axis = joint.find("axis")
    if joint.get("type") != "fixed" and axis is not None and axis.get("xyz") is not None:  # a fixed joint's is unused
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
    for link in root.findall("link"):
        _validate_link(link, path)
    for joint in root.findall("joint"):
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
    for joint in root.findall("joint"):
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
        A moving joint that is neither revolute, continuous nor prismatic.
    """
    for joint in root.findall("joint"):
        kind = joint.get("type")
        if kind == "fixed":
            continue
        if kind not in MOVING_JOINT_TYPES:
            raise InputError(f"{path}: joint {joint.get('name')!r} has type {kind!r}; only revolute, continuous "
                             "and prismatic joints of a fixed-base arm are supported", code="joint-type")
        if kind == "continuous":
            joint.set("type", "revolute")
            limit = joint.find("limit")
            if limit is None:
                limit = ET.SubElement(joint, "limit", effort="0", velocity="0")
            limit.set("lower", "-1e10")
            limit.set("upper", "1e10")


#: Suffix given to a joint that shares its name with a link while the model is reduced (Pinocchio looks the
#: joint's frame up by name and refuses an ambiguous one); the name is restored afterwards.
_RENAMED = "__joint"


def _rename_clashes(root: ET.Element) -> dict:
    """Rename, in place, joints whose name is also a link's; returns new name → original name."""
    links = {link.get("name") for link in root.findall("link")}
    renamed = {}
    for joint in root.findall("joint"):
        if joint.get("name") in links:
            renamed[joint.get("name") + _RENAMED] = joint.get("name")
            joint.set("name", joint.get("name") + _RENAMED)
    originals = {v: k for k, v in renamed.items()}
    for mimic in root.iter("mimic"):
        if mimic.get("joint") in originals:
            mimic.set("joint", originals[mimic.get("joint")])
    return renamed


def _reduce(model: "pin.Model", held: dict, renamed: dict) -> tuple["pin.Model", np.ndarray]:
    """Lock the ``held`` joints at their values (``pin.buildReducedModel``); the reduced model and its q_ref."""
    internal = {v: k for k, v in renamed.items()}
    q_ref = pin.neutral(model)
    for name, value in held.items():
        q_ref[model.idx_qs[model.getJointId(internal.get(name, name))]] = value
    if held:
        reduced = pin.buildReducedModel(model, [model.getJointId(internal.get(n, n)) for n in held], q_ref)
        keep = [model.idx_qs[model.getJointId(reduced.names[j])] for j in range(1, reduced.njoints)]
        model, q_ref = reduced, q_ref[keep]
    for j in range(1, model.njoints):
        model.names[j] = renamed.get(model.names[j], model.names[j])
    return model, q_ref


def gravity_scale(model: "pin.Model", q: np.ndarray, g: float = 9.81) -> np.ndarray:
    """Per joint, ``m g r``: the subtree's mass at the farthest reach of the subtree (N·m; N for prismatic).

    ``m`` is the mass of everything the joint moves; ``r`` the largest distance
    from the joint's origin to a frame or centre of mass beyond it at ``q``
    (at least 5 cm). A torque limit many times this is out of proportion with
    the arm (the module's placeholder test).

    Parameters
    ----------
    model : pinocchio.Model
    q : numpy.ndarray
    g : float, optional

    Returns
    -------
    numpy.ndarray
        ``(nv,)``.
    """
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    out = np.zeros(model.nv)
    for j in range(1, model.njoints):
        subtree = set(model.subtrees[j])
        mass = sum(model.inertias[k].mass for k in subtree)
        origin = data.oMi[j].translation
        points = [data.oMi[k].act(model.inertias[k].lever) for k in subtree]
        points += [data.oMf[f].translation for f in range(len(model.frames)) if model.frames[f].parentJoint in subtree]
        reach = max([0.05] + [float(np.linalg.norm(p - origin)) for p in points])
        out[model.idx_vs[j]] = mass * g * reach
    return out


def _check_inertia(model: "pin.Model", q_ref: np.ndarray, children: dict, path: Path) -> None:
    """Refuse a kinematic-only model, and a controlled joint that moves no inertia (by name)."""
    total = sum(model.inertias[j].mass for j in range(model.njoints))
    if total <= 0:
        raise InputError(f"{path}: kinematic only: no link carries mass (every <mass> is 0 or absent); "
                         "the law needs the arm's dynamics: give the links <inertial> data or use a description "
                         "that has them", code="massless")
    bare = pin.Model(model)
    bare.armature = np.zeros(model.nv)
    data = bare.createData()
    lower = np.where(np.isfinite(model.lowerPositionLimit) & (np.abs(model.lowerPositionLimit) < 1e9),
                     model.lowerPositionLimit, -np.pi)
    upper = np.where(np.isfinite(model.upperPositionLimit) & (np.abs(model.upperPositionLimit) < 1e9),
                     model.upperPositionLimit, np.pi)
    poses = [q_ref, 0.5 * (lower + upper), lower + 0.3 * (upper - lower)]
    diagonal = np.max([np.diag(pin.crba(bare, data, np.asarray(q, dtype=float))) for q in poses], axis=0)
    for j in range(1, model.njoints):
        if diagonal[model.idx_vs[j]] <= _MASSLESS:
            name = model.names[j]
            raise InputError(f"{path}: joint {name!r} moves a massless body (link {children.get(name, '?')!r} and "
                             "everything beyond it carry no inertia about its axis); lock it ([arm] locked = "
                             f"{{{name} = 0.0}}) or give the link an <inertial>", code="massless")


def from_urdf(path, tau_max=None, end_effector_frame: str | None = None,
              armature=None, gravity: float | None = None, joints=None, locked=None) -> PinocchioArm:
    """Load a fixed-base arm from a URDF file as it is published (module docstring).

    Parameters
    ----------
    path : str or pathlib.Path
        The URDF file.
    tau_max : array_like, optional
        ``(n,)`` torque limits in N·m of the controlled joints; default: the
        URDF ``<limit effort>`` values (0 or absent is refused, a placeholder flagged).
    end_effector_frame : str, optional
        Tool frame; default: the model's last frame.
    armature : array_like, optional
        ``(n,)`` kg·m² in Pinocchio joint order; overrides the URDF's
        ``<dynamics armature>`` extension (see module docstring).
    gravity : float, optional
        Magnitude along −z; default: Pinocchio's 9.81.
    joints : sequence of str, optional
        The controlled joints (the others are locked); default all but ``locked``.
    locked : dict, optional
        Joint name → held position.

    Returns
    -------
    PinocchioArm
        With ``warnings`` (armature, placeholder effort limits, prismatic
        joints), ``joint_names``, ``position_limits``, ``velocity_limits``,
        ``effort_limits``, ``tau_max_source``, ``armature_source`` and ``locked``.

    Raises
    ------
    InputError
        Missing file, malformed XML or URDF, a non-physical or unreadable
        number, an unsupported joint type, no moving joint, a massless moving
        body or a kinematic-only model, an effort limit 0 when ``tau_max`` is
        not given, ``tau_max``/``armature`` length ≠ number of joints, bad values.
    """
    from pptnc_proof.input.robots import select_joints, urdf_joints

    path = Path(path)
    root = parse_urdf(path)
    validate_urdf(root, path)
    urdf_armature = read_urdf_armature(root)
    listed = urdf_joints(path)
    if not listed:
        raise InputError(f"{path}: the URDF has no moving joints", code="joint-count")
    controlled, held = select_joints(listed, joints, locked)
    by_name = {j.name: j for j in listed}
    _normalise_joints(root, path)
    renamed = _rename_clashes(root)
    try:
        full = pin.buildModelFromXML(ET.tostring(root, encoding="unicode"))
    except (ValueError, RuntimeError) as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise InputError(f"invalid URDF {path}: {first}", code="bad-urdf") from None
    model, q_ref = _reduce(full, held, renamed)
    n = model.nv
    names = [model.names[j] for j in range(1, model.njoints)]
    if n == 0:
        raise InputError(f"{path}: the URDF has no moving joints", code="joint-count")
    _check_inertia(model, q_ref, {j.name: j.child for j in listed}, path)
    if armature is not None:
        model.armature = nonneg_vector(armature, n, "armature")
        armature_source = "[arm] armature"
    else:
        model.armature = np.array([urdf_armature.get(nm) or 0.0 for nm in names])
        armature_source = "urdf" if all(urdf_armature.get(nm) for nm in names) else "unknown (zero)"
    if gravity is not None:
        set_gravity(model, gravity, direction=np.array([0.0, 0.0, -1.0]))
    efforts = np.array([by_name[nm].effort for nm in names])
    notes = []
    if tau_max is None:
        unusable = [nm for nm, e in zip(names, efforts) if not (math.isfinite(e) and e > 0)]
        if unusable:
            raise InputError(f"{path}: the URDF gives no usable effort limit for joint(s) {', '.join(unusable)} "
                             "(effort 0 means 'unlimited' in URDF); give [arm] tau_max", code="bad-tau-max")
        tau_max, tau_source = efforts.copy(), "urdf effort"
        sc = float(gravity_scale(model, q_ref, float(np.linalg.norm(model.gravity.linear)) or 9.81).max())
        odd = [(nm, e) for nm, e in zip(names, efforts) if e > PLACEHOLDER_RATIO * sc]
        if odd:
            notes.append(PLACEHOLDER_WARNING.format(joints=", ".join(nm for nm, _ in odd),
                                                    efforts=", ".join(f"{e:g}" for _, e in odd),
                                                    ratio=max(e for _, e in odd) / sc, scale=sc))
    else:
        tau_source = "given"
    if np.ndim(tau_max) == 1 and len(tau_max) != n:
        raise InputError(f"{path}: tau_max has {len(tau_max)} entries but the URDF has {n} moving "
                         f"joints {names}", code="joint-count")
    prismatic = [nm for nm in names if by_name[nm].type == "prismatic"]
    if prismatic:
        notes.append(PRISMATIC_WARNING.format(joints=", ".join(prismatic)))
    model.name = root.get("name") or path.stem
    arm = PinocchioArm(model, tau_max, end_effector_frame, model.name, refresh_warnings(tuple(notes), model))
    arm.joint_names = tuple(names)
    arm.position_limits = (np.array([by_name[nm].lower for nm in names]), np.array([by_name[nm].upper for nm in names]))
    velocity = np.array([by_name[nm].velocity for nm in names])
    arm.velocity_limits = np.where(np.isfinite(velocity) & (velocity > 0), velocity, np.inf)
    arm.effort_limits = efforts
    arm.tau_max_source = tau_source
    arm.armature_source = armature_source
    arm.locked = dict(held)
    return arm
