"""The shipped nine-link arm (the workable model of docs/reconstruction.md, "Arms")."""

import numpy as np
import pinocchio as pin
import pytest

from pptnc_proof.dynamics.arms import (
    build_arm,
    inverse_inertia_diagonal_bounds,
    mass_matrix_condition,
    nine_link_arm,
    static_gravity_ratio,
)
from pptnc_proof.dynamics.arms.analysis import sample_poses
from pptnc_proof.dynamics.arms.nine_link import (
    NINE_LINK_ARMATURE,
    NINE_LINK_MASSES,
    NINE_LINK_SPACINGS,
    NINE_LINK_TAU_MAX,
    NINE_LINK_URDF,
    render_nine_link_urdf,
)


@pytest.fixture(scope="module")
def arm():
    return nine_link_arm()


def test_loads_with_paper_limits_and_armature(arm):
    """n = 9, the Sect. 4.2 limits, the model's masses and armature, no warnings, gravity −9.8 ẑ."""
    assert arm.n == 9 and arm.name == "nine_link" and arm.end_effector_frame == "tool0"
    assert np.array_equal(arm.tau_max, NINE_LINK_TAU_MAX)
    assert np.allclose(arm.masses, NINE_LINK_MASSES) and arm.masses.sum() == pytest.approx(23.9)
    assert np.allclose(arm.armature, NINE_LINK_ARMATURE)
    assert arm.warnings == ()
    assert np.allclose(arm.model.gravity.linear, [0, 0, -9.8])


def test_shipped_file_is_the_generator_output():
    """pptnc_proof/data/nine_link.urdf equals render_nine_link_urdf() (file and constants cannot drift)."""
    assert NINE_LINK_URDF.read_text() == render_nine_link_urdf()


def test_axes_alternate_and_are_perpendicular(arm):
    """At q = 0 the world joint axes are z, y, z, y, …; consecutive axes are perpendicular."""
    q = np.zeros(9)
    pin.computeJointJacobians(arm.model, arm.data, q)
    axes = np.array([pin.getJointJacobian(arm.model, arm.data, j, pin.ReferenceFrame.WORLD)[3:, j - 1]
                     for j in range(1, 10)])
    expected = np.array([[0, 0, 1] if i % 2 == 0 else [0, 1, 0] for i in range(9)])
    assert np.allclose(axes, expected)
    assert np.allclose(np.einsum("ij,ij->i", axes[1:], axes[:-1]), 0.0)


def test_reach_straight_up(arm):
    """At q = 0 the tool frame is 1.54 m straight above the base (sum of spacings + flange)."""
    pos, rot = arm.end_effector(np.zeros(9))
    assert sum(NINE_LINK_SPACINGS) == pytest.approx(1.54)
    assert np.allclose(pos, [0, 0, 1.54]) and np.allclose(rot, np.eye(3))


def test_holds_against_gravity_well_under_limits(arm):
    """Worst |G_i(q)|/τ_max,i over 2000 random poses is ≤ 37 % (the reconstruction's sizing), attained at a pitch joint."""
    ratio = static_gravity_ratio(arm, samples=2000, seed=0)
    assert 0.30 < ratio.worst <= 0.37
    assert ratio.joint in (1, 3, 5, 7)
    assert np.abs(arm.gravity(ratio.pose))[ratio.joint] / arm.tau_max[ratio.joint] == pytest.approx(ratio.worst)


def test_mass_matrix_well_conditioned(arm):
    """M is symmetric positive definite and cond(M) ≤ 260 over random poses (reconstruction: ≤ ~250; seen ≈ 247)."""
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, (300, 9))
    m = arm.mass_matrix(q)
    assert np.allclose(m, np.swapaxes(m, 1, 2), atol=1e-12)
    assert (np.linalg.eigvalsh(m) > 0).all()
    assert mass_matrix_condition(arm, samples=2000, seed=0) <= 260


def test_armature_decides_conditioning(arm):
    """Armature governs cond(M): 0.005 kg·m² gives > 10× the shipped value (seen ≈ 2.8e3), zero > 1e4 (≈ 6.9e4).

    The reconstruction's prototype saw ~5e4 at 0.005 kg·m²; our thicker cylinders (radii
    are not in the reconstruction) carry more rotational inertia of their own.
    """
    base = mass_matrix_condition(arm, samples=2000, seed=0)
    assert mass_matrix_condition(arm.with_parameters(armature=[0.005] * 9), samples=2000, seed=0) > 10 * base
    assert mass_matrix_condition(arm.with_parameters(armature=[0.0] * 9), samples=2000, seed=0) > 1e4
    assert arm.with_parameters(armature=[0.0] * 9).warnings  # zero armature is flagged


def test_inverse_inertia_bounds(arm):
    """min ≤ max, positive, equal to the extremes of (M⁻¹)_ii over the same poses, and b̄ ≥ 1/M_ii pointwise."""
    lo, hi = inverse_inertia_diagonal_bounds(arm, samples=500, seed=2)
    assert (lo > 0).all() and (lo <= hi).all()
    q = sample_poses(9, 500, 2)
    d = np.diagonal(np.linalg.inv(arm.mass_matrix(q)), axis1=1, axis2=2)
    assert np.allclose(d.min(axis=0), lo) and np.allclose(d.max(axis=0), hi)
    # (M⁻¹)_ii ≥ 1/M_ii for SPD M, so the per-joint model's b = 1/M_ii never exceeds b̄
    assert (1 / np.diagonal(arm.mass_matrix(q), axis1=1, axis2=2) <= hi + 1e-12).all()


def test_forward_dynamics_batch_matches_single_and_equation(arm):
    """Batched ABA equals per-state calls, and M q̈ + C q̇ + G = tau holds to 1e-9."""
    rng = np.random.default_rng(3)
    q, dq = rng.uniform(-np.pi, np.pi, (20, 9)), rng.uniform(-2, 2, (20, 9))
    tau = rng.uniform(-1, 1, (20, 9)) * arm.tau_max
    ddq = arm.forward_dynamics(q, dq, tau)
    single = np.array([arm.forward_dynamics(q[k], dq[k], tau[k]) for k in range(20)])
    assert np.array_equal(ddq, single)
    resid = np.einsum("bij,bj->bi", arm.mass_matrix(q), ddq) + arm.bias(q, dq) - tau
    assert np.abs(resid).max() < 1e-9
    assert np.allclose(arm.bias(q, dq), arm.coriolis_times_dq(q, dq) + arm.gravity(q), atol=1e-10)


def test_sect5_limits_and_gravity_off():
    """build_arm passes Sect. 5 limits (joints 1–2 at 120 N·m) and gravity = 0 gives G ≡ 0."""
    limits = (120, 120) + NINE_LINK_TAU_MAX[2:]
    arm = build_arm("nine_link", tau_max=limits, parameters={"gravity": 0.0})
    assert arm.tau_max[:2].tolist() == [120, 120]
    assert np.abs(arm.gravity(np.random.default_rng(4).uniform(-3, 3, (10, 9)))).max() == 0.0


def test_mass_change_scales_gravity(arm):
    """with_parameters(masses=2×) doubles G (inertias scaled, centres of mass kept)."""
    heavy = arm.with_parameters(masses=2 * np.array(NINE_LINK_MASSES))
    q = np.random.default_rng(5).uniform(-np.pi, np.pi, (10, 9))
    assert np.allclose(heavy.gravity(q), 2 * arm.gravity(q))
    assert np.allclose(heavy.armature, arm.armature)


def test_unchecked_forward_dynamics_is_the_checked_one(arm):
    """The simulator's unchecked ABA fast path returns bitwise the checked forward_dynamics, batched and B = 1."""
    from pptnc_proof.dynamics.arms.base import unchecked_forward_dynamics

    rng = np.random.default_rng(8)
    q, dq = rng.uniform(-np.pi, np.pi, (7, 9)), rng.uniform(-2, 2, (7, 9))
    tau = rng.uniform(-1, 1, (7, 9)) * arm.tau_max
    fast = unchecked_forward_dynamics(arm)
    assert np.array_equal(fast(q, dq, tau), arm.forward_dynamics(q, dq, tau))
    assert np.array_equal(fast(q[:1], dq[:1], tau[:1]), arm.forward_dynamics(q[:1], dq[:1], tau[:1]))
