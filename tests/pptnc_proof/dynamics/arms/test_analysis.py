"""Pose-sampled arm properties: the gravity load against the limits, bounds of (M⁻¹)_ii and cond(M)."""

import numpy as np
import pytest

from pptnc_proof.dynamics.arms import build_arm
from pptnc_proof.dynamics.arms.analysis import (inverse_inertia_diagonal_bounds, mass_matrix_condition,
                                                sample_poses, static_gravity_ratio)
from pptnc_proof.errors import InputError


@pytest.fixture(scope="module")
def arm():
    """The two-link arm of Sect. 4.1 with different limits per joint (so a ratio taken against the wrong
    joint's limit shows)."""
    return build_arm(model="two_link", tau_max=[300.0, 40.0])


def test_sample_poses_are_seeded_in_the_box_with_the_zero_pose_first():
    """Poses lie in [−π, π]^n, the first is 0, and the same seed gives the same poses."""
    q = sample_poses(3, 50, seed=4)
    assert q.shape == (50, 3) and np.all(q[0] == 0) and np.all(np.abs(q) <= np.pi)
    np.testing.assert_array_equal(q, sample_poses(3, 50, seed=4))
    assert not np.array_equal(q, sample_poses(3, 50, seed=5))
    for bad in (0, -3, 2.5, True):
        with pytest.raises(InputError):
            sample_poses(3, bad, seed=0)


def test_gravity_ratio_is_the_worst_load_over_each_joints_own_limit(arm):
    """max_{q,i} |G_i(q)|/τ_max,i, its joint and pose; the per-joint maxima divide by that joint's limit."""
    r = static_gravity_ratio(arm, samples=400, seed=1)
    q = sample_poses(2, 400, seed=1)
    ratio = np.abs(arm.gravity(q)) / np.array([300.0, 40.0])
    assert r.worst == pytest.approx(ratio.max()) and r.worst == pytest.approx(r.per_joint.max())
    np.testing.assert_allclose(r.per_joint, ratio.max(axis=0))
    assert ratio[:, r.joint].max() == pytest.approx(r.worst)
    assert np.abs(arm.gravity(r.pose[None, :]))[0, r.joint] / arm.tau_max[r.joint] == pytest.approx(r.worst)


def test_gravity_ratio_is_zero_without_gravity():
    """With g = 0 no pose loads the joints."""
    r = static_gravity_ratio(build_arm(model="two_link", parameters={"gravity": 0.0}), samples=50)
    assert r.worst == 0.0


def test_inverse_inertia_bounds_enclose_every_sampled_pose(arm):
    """min_q ≤ (M⁻¹(q))_ii ≤ max_q over the sample, per joint, both attained; at the zero pose by hand."""
    lower, upper = inverse_inertia_diagonal_bounds(arm, samples=300, seed=2)
    q = sample_poses(2, 300, seed=2)
    diag = np.diagonal(np.linalg.inv(arm.mass_matrix(q)), axis1=1, axis2=2)
    np.testing.assert_allclose(lower, diag.min(axis=0))
    np.testing.assert_allclose(upper, diag.max(axis=0))
    assert np.all(lower <= np.linalg.inv(arm.mass_matrix(np.zeros((1, 2))))[0].diagonal())
    assert np.all(lower < upper)


def test_condition_number_grows_when_a_link_is_nearly_massless():
    """cond(M) over poses is ≥ 1 and much larger for a light outer link with tiny inertia."""
    base = mass_matrix_condition(build_arm(model="two_link"), samples=100)
    light = mass_matrix_condition(build_arm(model="two_link", parameters={"masses": [0.5, 1e-3],
                                                                           "inertias": [5.0, 1e-4]}), samples=100)
    assert 1.0 <= base < light
