"""Pinocchio arms: the dynamics are one consistent model (M q̈ + C q̇ + G = τ), and parameter changes act."""

import numpy as np
import pytest

from pptnc_proof.dynamics.arms import PAPER_PARAMETERS, TwoLinkArm, nine_link_arm, two_link_pinocchio
from pptnc_proof.errors import InputError

RNG = np.random.default_rng(31)


@pytest.fixture(scope="module")
def nine():
    return nine_link_arm()


def test_forward_dynamics_solves_the_equation_of_motion(nine):
    """q̈ = FD(q, q̇, τ) satisfies M(q) q̈ + bias(q, q̇) = τ, and bias = C q̇ + G, on random batched states."""
    q, dq, tau = RNG.normal(size=(3, 4, 9))
    ddq = nine.forward_dynamics(q, dq, tau)
    M = nine.mass_matrix(q)
    np.testing.assert_allclose(np.einsum("bij,bj->bi", M, ddq) + nine.bias(q, dq), tau, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(nine.bias(q, dq), nine.coriolis_times_dq(q, dq) + nine.gravity(q), atol=1e-10)
    np.testing.assert_allclose(nine.forward_dynamics_unchecked(q, dq, tau), ddq)


def test_mass_matrix_is_symmetric_positive_definite(nine):
    """M(q) = M(q)ᵀ ≻ 0 at random poses."""
    M = nine.mass_matrix(RNG.normal(size=(5, 9)))
    np.testing.assert_allclose(M, np.swapaxes(M, 1, 2), atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M) > 0)


def test_single_state_is_returned_unbatched(nine):
    """One state (n,) in, (n,), (n, n), (3,), (3, 3) out — the same numbers as the batched call."""
    q = RNG.normal(size=9)
    assert nine.mass_matrix(q).shape == (9, 9)
    np.testing.assert_allclose(nine.gravity(q), nine.gravity(q[None, :])[0])
    pos, rot = nine.end_effector(q)
    assert pos.shape == (3,) and rot.shape == (3, 3)
    np.testing.assert_allclose(rot @ rot.T, np.eye(3), atol=1e-12)


def test_masses_change_gravity_and_leave_geometry(nine):
    """Doubling every mass doubles G at any pose; the end-effector pose does not change."""
    heavy = nine.with_parameters(masses=2 * nine.masses)
    q = RNG.normal(size=(3, 9))
    np.testing.assert_allclose(heavy.gravity(q), 2 * nine.gravity(q), rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(heavy.end_effector(q)[0], nine.end_effector(q)[0])
    np.testing.assert_allclose(heavy.masses, 2 * nine.masses)


def test_armature_adds_to_the_diagonal_only(nine):
    """M with armature a = M without it + diag(a) (a different value per joint)."""
    a = np.linspace(0.01, 0.09, 9)
    q = RNG.normal(size=(2, 9))
    diff = nine.with_parameters(armature=a).mass_matrix(q) - nine.with_parameters(armature=np.zeros(9)).mass_matrix(q)
    np.testing.assert_allclose(diff, np.broadcast_to(np.diag(a), diff.shape), atol=1e-12)


def test_gravity_off_and_unknown_parameters(nine):
    """gravity = 0 removes G; an unknown parameter name or a negative mass is an InputError."""
    assert np.allclose(nine.with_parameters(gravity=0.0).gravity(RNG.normal(size=(2, 9))), 0.0)
    with pytest.raises(InputError):
        nine.with_parameters(lengths=[1.0] * 9)
    with pytest.raises(InputError):
        nine.with_parameters(masses=-nine.masses)


def test_two_link_pinocchio_equals_the_closed_form_with_asymmetric_links():
    """The two-link arm built in Pinocchio equals the closed form (l1 ≠ l2, m1 ≠ m2, I1 ≠ I2), also after a mass change."""
    from dataclasses import replace

    params = replace(PAPER_PARAMETERS, lengths=(1.1, 0.7), masses=(0.8, 1.9), inertias=(4.0, 2.5))
    pin_arm, closed = two_link_pinocchio(params, (300.0, 200.0)), TwoLinkArm(params, (300.0, 200.0))
    q, dq, tau = RNG.normal(size=(3, 6, 2))
    np.testing.assert_allclose(pin_arm.mass_matrix(q), closed.mass_matrix(q), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(pin_arm.forward_dynamics(q, dq, tau), closed.forward_dynamics(q, dq, tau),
                               rtol=1e-10, atol=1e-10)
    heavier_pin = pin_arm.with_parameters(masses=(0.8, 3.0))
    heavier = closed.with_parameters(masses=(0.8, 3.0))
    np.testing.assert_allclose(heavier_pin.gravity(q), heavier.gravity(q), rtol=1e-10, atol=1e-10)
    assert np.array_equal(pin_arm.tau_max, [300.0, 200.0])
