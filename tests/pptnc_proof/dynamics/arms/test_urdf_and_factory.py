"""URDF loading errors/warnings and the build_arm factory."""

import numpy as np
import pytest

from pptnc_proof.dynamics.arms import MODELS, Arm, build_arm, from_urdf
from pptnc_proof.dynamics.arms.nine_link import NINE_LINK_URDF
from pptnc_proof.errors import InputError

LINK = ('<link name="{name}"><inertial><origin xyz="0 0 0.1"/><mass value="1"/>'
        '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>')


def _urdf(tmp_path, joints, name="arm.urdf"):
    """Write a chain URDF; joints: list of (type, extra xml inside <joint>)."""
    parts = ['<robot name="test">', '<link name="base"/>']
    parent = "base"
    for k, (kind, extra) in enumerate(joints, start=1):
        parts.append(LINK.format(name=f"l{k}"))
        parts.append(f'<joint name="j{k}" type="{kind}"><parent link="{parent}"/><child link="l{k}"/>'
                     f'<origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>{extra}</joint>')
        parent = f"l{k}"
    parts.append("</robot>")
    path = tmp_path / name
    path.write_text("\n".join(parts))
    return path


LIMIT = '<limit lower="-3" upper="3" effort="50" velocity="1"/>'


def test_missing_file(tmp_path):
    """A path that does not exist → InputError 'URDF file not found'."""
    with pytest.raises(InputError, match="URDF file not found") as exc:
        from_urdf(tmp_path / "absent.urdf", [1.0])
    assert exc.value.code == "missing-file"


def test_malformed_xml(tmp_path):
    """Broken XML → InputError 'malformed URDF' with the parser's line/column."""
    path = tmp_path / "bad.urdf"
    path.write_text('<robot name="x"><link name="a">')
    with pytest.raises(InputError, match="malformed URDF .*line 1"):
        from_urdf(path, [1.0])


def test_not_a_robot(tmp_path):
    """Well-formed XML whose root is not <robot> → InputError naming the root."""
    path = tmp_path / "sdf.urdf"
    path.write_text("<sdf/>")
    with pytest.raises(InputError, match="root element is <sdf>"):
        from_urdf(path, [1.0])


def test_invalid_urdf_structure(tmp_path):
    """A revolute joint without <limit> is rejected by urdfdom → InputError 'invalid URDF'."""
    path = _urdf(tmp_path, [("revolute", "")])
    with pytest.raises(InputError, match="invalid URDF"):
        from_urdf(path, [1.0])


def test_joint_count_mismatch():
    """tau_max with 8 entries for the 9-joint URDF → InputError naming both counts."""
    with pytest.raises(InputError, match="tau_max has 8 entries but the URDF has 9 moving joints") as exc:
        from_urdf(NINE_LINK_URDF, [100.0] * 8)
    assert exc.value.code == "joint-count"


def test_prismatic_joint_loads_in_metres_with_a_note(tmp_path):
    """A prismatic joint is a length in the chain (the law is joint-space): it loads, and the arm says m and N."""
    arm = from_urdf(_urdf(tmp_path, [("revolute", LIMIT), ("prismatic", LIMIT)]), armature=[0.1, 0.1])
    assert arm.n == 2 and any("joint(s) j2 are prismatic" in w and "tau in N" in w for w in arm.warnings)


def test_floating_joint_rejected(tmp_path):
    """A floating joint → InputError naming the joint and its type (only fixed-base arms)."""
    path = _urdf(tmp_path, [("revolute", LIMIT), ("floating", "")])
    with pytest.raises(InputError, match="joint 'j2' has type 'floating'"):
        from_urdf(path, [10.0, 10.0])


def test_no_armature_warns_and_override(tmp_path):
    """A URDF without armature loads with a warning naming the joints; armature= removes it."""
    path = _urdf(tmp_path, [("revolute", LIMIT), ("revolute", LIMIT)])
    arm = from_urdf(path)
    assert len(arm.warnings) == 1 and "j1, j2" in arm.warnings[0] and "armature" in arm.warnings[0]
    assert np.array_equal(arm.tau_max, [50.0, 50.0])  # URDF effort limits as default
    fixed = from_urdf(path, armature=[0.2, 0.1])
    assert fixed.warnings == () and np.allclose(fixed.armature, [0.2, 0.1])
    assert fixed.mass_matrix(np.zeros(2))[1, 1] == pytest.approx(arm.mass_matrix(np.zeros(2))[1, 1] + 0.1)
    with pytest.raises(InputError, match="armature has 3 entries"):
        from_urdf(path, armature=[0.2, 0.1, 0.1])


def test_armature_extension_read_and_validated(tmp_path):
    """<dynamics armature="..."/> fills model.armature; a negative value → InputError."""
    ok = _urdf(tmp_path, [("revolute", LIMIT + '<dynamics damping="0" armature="0.3"/>')])
    assert np.allclose(from_urdf(ok).armature, [0.3])
    bad = _urdf(tmp_path, [("revolute", LIMIT + '<dynamics armature="-1"/>')], name="neg.urdf")
    with pytest.raises(InputError, match="armature must be a finite number"):
        from_urdf(bad)


def test_continuous_joint_is_one_angle(tmp_path):
    """A continuous joint loads as one revolute angle (nq = nv = 1) and matches the revolute version."""
    cont = from_urdf(_urdf(tmp_path, [("continuous", "")], "c.urdf"), [10.0], armature=[0.1])
    rev = from_urdf(_urdf(tmp_path, [("revolute", LIMIT)], "r.urdf"), [10.0], armature=[0.1])
    assert cont.n == 1 and cont.model.nq == 1
    q = np.array([[0.7], [-2.0]])
    assert np.allclose(cont.gravity(q), rev.gravity(q)) and np.allclose(cont.mass_matrix(q), rev.mass_matrix(q))


def test_unknown_frame_and_no_joints(tmp_path):
    """An unknown end-effector frame, and a URDF without moving joints → InputError."""
    with pytest.raises(InputError, match="no frame 'flange'"):
        from_urdf(NINE_LINK_URDF, end_effector_frame="flange")
    path = tmp_path / "fixed.urdf"
    path.write_text('<robot name="f"><link name="a"/></robot>')
    with pytest.raises(InputError, match="no moving joints"):
        from_urdf(path, [1.0])


@pytest.mark.parametrize("model", MODELS)
def test_every_model_implements_the_interface(model):
    """Each built-in model satisfies the Arm protocol and returns the documented shapes for B = 3."""
    arm = build_arm(model)
    assert isinstance(arm, Arm)
    b, n = 3, arm.n
    z = np.zeros((b, n))
    assert arm.mass_matrix(z).shape == (b, n, n)
    for out in (arm.bias(z, z), arm.coriolis_times_dq(z, z), arm.gravity(z), arm.forward_dynamics(z, z, z)):
        assert out.shape == (b, n)
    pos, rot = arm.end_effector(z)
    assert pos.shape == (b, 3) and rot.shape == (b, 3, 3)
    assert np.allclose(rot @ np.swapaxes(rot, 1, 2), np.eye(3))
    with pytest.raises(InputError, match="unknown"):
        arm.with_parameters(wingspan=2.0)


def test_two_link_parameters_through_factory():
    """parameters={'masses': ...} reaches both two-link backends identically."""
    a = build_arm("two_link", parameters={"masses": [0.5, 3.0]})
    b = build_arm("two_link_pinocchio", parameters={"masses": [0.5, 3.0]})
    q = np.array([[0.2, 0.9]])
    assert np.allclose(a.mass_matrix(q), b.mass_matrix(q), atol=1e-12)
    assert a.parameters.masses == (0.5, 3.0)


def test_urdf_through_factory():
    """build_arm(urdf=...) loads a URDF; a scalar tau_max applies to every joint; armature override works."""
    arm = build_arm(urdf=str(NINE_LINK_URDF), tau_max=100.0, parameters={"armature": [0.4] * 9})
    assert arm.n == 9 and np.array_equal(arm.tau_max, [100.0] * 9) and np.allclose(arm.armature, 0.4)


@pytest.mark.parametrize("kwargs, match", [
    (dict(model="nine_lnk"), "did you mean 'nine_link'"),
    (dict(model="two-link"), "did you mean 'two_link'"),
    (dict(), "exactly one"),
    (dict(model="two_link", urdf="x.urdf"), "exactly one"),
    (dict(model="two_link", tau_max=[300.0]), "1 entries but the arm has 2"),
    (dict(model="nine_link", tau_max=[300.0] * 8), "8 entries but the arm has 9"),
    (dict(model="two_link", tau_max=[300.0, -1.0]), "positive and finite"),
    (dict(model="two_link", tau_max=[300.0, float("nan")]), "positive and finite"),
    (dict(model="nine_link", tau_max=float("inf")), "positive and finite"),
    (dict(model="two_link", parameters={"mass": [1, 2]}), "did you mean 'masses'"),
    (dict(model="nine_link", parameters={"armatures": [1] * 9}), "did you mean 'armature'"),
    (dict(urdf="/no/such.urdf"), "not found"),
])
def test_factory_errors(kwargs, match):
    """Unknown model (nearest name suggested), neither/both sources, bad tau_max, unknown parameters."""
    with pytest.raises(InputError, match=match):
        build_arm(**kwargs)
