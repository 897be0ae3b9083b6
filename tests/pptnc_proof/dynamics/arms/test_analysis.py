"""Pose-sampled arm properties: the gravity load against the limits, bounds of (M⁻¹)_ii and cond(M)."""

import numpy as np
import pytest

from pptnc_proof.dynamics.arms import build_arm
from pptnc_proof.dynamics.arms.analysis import (gain_poses, input_gain_range, inverse_inertia_diagonal_bounds,
                                                mass_matrix_condition, sample_poses, static_gravity_ratio)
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


def test_gain_poses_are_the_grid_then_a_seeded_sample_of_the_joint_box():
    """{0, π}^n first (2^n poses, the zero pose among them), then `samples` seeded uniform poses in [−π, π]^n;
    above GRID_JOINTS joints only the zero pose; a bad count is refused."""
    q, grid = gain_poses(3, 40, seed=2)
    assert grid == 8 and q.shape == (48, 3) and np.all(np.abs(q) <= np.pi)
    assert {tuple(row) for row in q[:8]} == {(a, b, c) for a in (0, np.pi) for b in (0, np.pi) for c in (0, np.pi)}
    np.testing.assert_array_equal(q, gain_poses(3, 40, seed=2)[0])
    assert not np.array_equal(q[8:], gain_poses(3, 40, seed=3)[0][8:])
    wide, one = gain_poses(11, 5, seed=0)
    assert one == 1 and np.all(wide[0] == 0) and wide.shape == (6, 11)
    for bad in (0, 2.5, True):
        with pytest.raises(InputError):
            gain_poses(2, bad)


def test_input_gain_range_of_the_two_link_arm_is_exact_and_says_so(arm):
    """b_1 = 1/(A + B cos q2) is extreme at q2 = 0, π (on the grid): the range equals the closed form's, a dense
    sweep of q2 never leaves it, and the sampling and the word 'exact' are stated."""
    gain = input_gain_range(arm, samples=10, seed=5)
    (l1, l2), (m1, m2), (i1, i2) = arm.parameters.lengths, arm.parameters.masses, arm.parameters.inertias
    a, b = (m1 + m2) * l1**2 + m2 * l2**2 + i1, 2 * m2 * l1 * l2
    np.testing.assert_allclose(gain.lower, [1 / (a + b), 1 / (m2 * l2**2 + i2)], rtol=1e-13)
    np.testing.assert_allclose(gain.upper, [1 / (a - b), 1 / (m2 * l2**2 + i2)], rtol=1e-13)
    sweep = np.column_stack([np.zeros(20001), np.linspace(-np.pi, np.pi, 20001)])
    dense = 1 / np.diagonal(arm.mass_matrix(sweep), axis1=1, axis2=2)
    assert np.all(dense >= gain.lower - 1e-15) and np.all(dense <= gain.upper + 1e-15)
    assert gain.evidence == "exact" and gain.poses == 14 and gain.grid == 4
    text = gain.sampling()
    assert text.startswith("over 14 poses of the joint box [-pi, pi]^2") and "10 uniform (seed 5)" in text
    assert "; exact (closed form" in text and gain.as_dict()["sampling"] == text
    assert gain.as_dict()["lower"][0] == gain.lower[0]
    assert gain.ranges() == f"joint 1: [{gain.lower[0]:.3g}, {gain.upper[0]:.3g}], joint 2: [0.168, 0.168]"


def test_input_gain_range_of_a_sampled_arm_covers_every_arm_and_is_not_called_exact():
    """The nine-link arm: sampled (no closed form), every sampled pose within the range; a second arm (a load
    event) widens it and is counted."""
    nine = build_arm(model="nine_link")
    gain = input_gain_range(nine, samples=30, seed=0)
    assert gain.evidence == "sampled" and gain.sampling().endswith("; sampled") and gain.grid == 512
    q, _ = gain_poses(9, 30, seed=0)
    b = 1 / np.diagonal(nine.mass_matrix(q), axis1=1, axis2=2)
    np.testing.assert_allclose(gain.lower, b.min(axis=0)) and np.testing.assert_allclose(gain.upper, b.max(axis=0))
    two = build_arm(model="two_link")
    heavy = two.with_parameters(masses=(0.5, 3.0))
    both = input_gain_range([two, heavy], samples=10)
    assert both.arms == 2 and both.lower[0] < input_gain_range(two, samples=10).lower[0]
    assert "each of the 2 arms" in both.sampling() and both.evidence == "exact"
