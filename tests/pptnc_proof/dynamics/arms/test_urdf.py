"""URDF validation against the XML: every non-physical number is an input error naming its link or joint."""

import numpy as np
import pytest

from pptnc_proof.dynamics.arms.urdf import from_urdf
from pptnc_proof.errors import InputError

INERTIA = 'ixx="0.01" iyy="0.02" izz="0.015" ixy="0" ixz="0" iyz="0"'


def _write(tmp_path, mass="1.5", inertia=INERTIA, origin='xyz="0 0 0.1"', axis='xyz="0 1 0"',
           limit='lower="-3" upper="3" effort="50" velocity="1"', dynamics='damping="0" armature="0.2"'):
    """A one-joint URDF with the given attribute texts (a link l1 on joint j1)."""
    text = (f'<robot name="t"><link name="base"/>'
            f'<link name="l1"><inertial><origin {origin}/><mass value="{mass}"/><inertia {inertia}/></inertial></link>'
            f'<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.2"/>'
            f'<axis {axis}/><limit {limit}/><dynamics {dynamics}/></joint></robot>')
    path = tmp_path / "arm.urdf"
    path.write_text(text)
    return path


def test_the_reference_file_loads(tmp_path):
    """The unchanged template loads: mass 1.5 kg, armature 0.2 (the negatives below change one attribute)."""
    arm = from_urdf(_write(tmp_path))
    assert np.allclose(arm.masses, [1.5]) and np.allclose(arm.armature, [0.2])


@pytest.mark.parametrize("mass", ["nan", "inf", "1e400", "-1", "heavy", "1 2"])
def test_bad_mass_names_the_link(tmp_path, mass):
    """NaN, inf, overflow, negative or unreadable masses: exit-2 error naming link l1 (not a massless link)."""
    with pytest.raises(InputError, match=r"link 'l1' <mass> value") as exc:
        from_urdf(_write(tmp_path, mass=mass))
    assert exc.value.code == "bad-urdf" and exc.value.exit_code == 2


@pytest.mark.parametrize("inertia, why", [
    ('ixx="-0.01" iyy="0.02" izz="0.015" ixy="0" ixz="0" iyz="0"', "positive semidefinite"),
    ('ixx="0.01" iyy="0.01" izz="0.01" ixy="0.02" ixz="0" iyz="0"', "positive semidefinite"),
    ('ixx="0.01" iyy="0.01" izz="0.05" ixy="0" ixz="0" iyz="0"', "triangle inequality"),
    ('ixx="nan" iyy="0.02" izz="0.015" ixy="0" ixz="0" iyz="0"', "finite"),
    ('iyy="0.02" izz="0.015" ixy="0" ixz="0" iyz="0"', "missing ixx"),
])
def test_bad_inertia_names_the_link(tmp_path, inertia, why):
    """Indefinite, non-physical, non-finite or incomplete inertia tensors are rejected, naming link l1."""
    with pytest.raises(InputError, match=why) as exc:
        from_urdf(_write(tmp_path, inertia=inertia))
    assert "link 'l1'" in exc.value.message


def test_inertia_at_the_triangle_limit_passes(tmp_path):
    """A thin rod (ixx + iyy = izz, the limit of the triangle inequality) is physical and loads."""
    from_urdf(_write(tmp_path, inertia='ixx="0.01" iyy="0.01" izz="0.02" ixy="0" ixz="0" iyz="0"'))


@pytest.mark.parametrize("change, where", [
    ({"origin": 'xyz="0 nan 0.1"'}, "link 'l1' <origin xyz>"),
    ({"origin": 'xyz="0 0"'}, "link 'l1' <origin xyz>"),
    ({"axis": 'xyz="0 0 0"'}, "joint 'j1' <axis xyz> has zero length"),
    ({"axis": 'xyz="0 inf 0"'}, "joint 'j1' <axis xyz>"),
    ({"limit": 'lower="-3" upper="3" effort="-5" velocity="1"'}, "joint 'j1' <limit> effort"),
    ({"limit": 'lower="3" upper="-3" effort="5" velocity="1"'}, "lower = 3 > upper = -3"),
    ({"limit": 'lower="-3" upper="nan" effort="5" velocity="1"'}, "joint 'j1' <limit> upper"),
    ({"dynamics": 'damping="-1"'}, "joint 'j1' <dynamics> damping"),
    ({"dynamics": 'armature="nan"'}, "joint 'j1' <dynamics> armature"),
])
def test_bad_joint_and_origin_attributes(tmp_path, change, where):
    """Origins, axes, limits and dynamics are validated too, naming the element."""
    with pytest.raises(InputError, match=where.replace("(", r"\(").replace(")", r"\)")):
        from_urdf(_write(tmp_path, **change))


def test_link_without_inertial_is_massless_on_purpose(tmp_path):
    """A link with no <inertial> is allowed (e.g. a base), unlike a declared mass of 0."""
    path = tmp_path / "a.urdf"
    path.write_text('<robot name="t"><link name="base"/><link name="l1"><inertial><mass value="1"/>'
                    f'<inertia {INERTIA}/></inertial></link><link name="tool"/>'
                    '<joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>'
                    '</joint><joint name="f" type="fixed"><parent link="l1"/><child link="tool"/></joint></robot>')
    assert from_urdf(path, [5.0], armature=[0.1]).n == 1


def test_zero_joint_urdf_is_input_error(tmp_path):
    """A URDF with only fixed joints has no moving joint: an input error (exit 2)."""
    path = tmp_path / "z.urdf"
    path.write_text('<robot name="t"><link name="base"/><link name="l1"/>'
                    '<joint name="f" type="fixed"><parent link="base"/><child link="l1"/></joint></robot>')
    with pytest.raises(InputError, match="no moving joints"):
        from_urdf(path, [1.0])


def test_a_point_mass_off_the_axis_loads(tmp_path):
    """Zero rotational inertia (a point mass, as published sensor frames have) at 0.1 m from the axis: M = m r^2."""
    arm = from_urdf(_write(tmp_path, inertia='ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"'))
    assert np.allclose(arm.mass_matrix(np.zeros(1)), [[1.5 * 0.1 ** 2 + 0.2]])


def test_a_mass_of_zero_on_the_only_moving_joint_is_kinematic_only(tmp_path):
    """Every link massless: refused as kinematic only (exit 2), not simulated as a zero-inertia arm."""
    with pytest.raises(InputError, match="kinematic only") as exc:
        from_urdf(_write(tmp_path, mass="0", inertia='ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"'))
    assert exc.value.code == "massless"


def test_a_point_mass_on_the_axis_is_a_massless_moving_body(tmp_path):
    """Mass without inertia about the axis (a point on the y axis of a revolute-y joint): refused by joint name."""
    path = _write(tmp_path, origin='xyz="0 0.1 0"', inertia='ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"')
    with pytest.raises(InputError, match="joint 'j1' moves a massless body") as exc:
        from_urdf(path, armature=[0.5])
    assert "locked = {j1 = 0.0}" in exc.value.message
