"""Two-link arm: closed form (Sect. 4.1 of the paper) vs Pinocchio, and model properties."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pptnc_proof.dynamics.arms.pinocchio_arm import two_link_pinocchio
from pptnc_proof.dynamics.arms.two_link import (
    LOAD_CHANGE,
    NOMINAL_PARAMETERS,
    PAPER_PARAMETERS,
    PAPER_TAU_MAX,
    TwoLinkArm,
    TwoLinkParameters,
)
from pptnc_proof.errors import InputError

TOL = 1e-10


def _states(seed, batch=200, scale=3.0):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-np.pi, np.pi, (batch, 2))
    dq = rng.uniform(-scale, scale, (batch, 2))
    tau = rng.uniform(-300, 300, (batch, 2))
    return q, dq, tau


@pytest.mark.parametrize("params", [PAPER_PARAMETERS, NOMINAL_PARAMETERS,
                                    TwoLinkParameters(masses=LOAD_CHANGE["masses"])])
def test_closed_form_matches_pinocchio(params):
    """M, C·q̇, G, bias, forward dynamics and tip pose of the closed form equal Pinocchio's to 1e-10."""
    closed, pino = TwoLinkArm(params), two_link_pinocchio(params)
    q, dq, tau = _states(1)
    assert np.abs(closed.mass_matrix(q) - pino.mass_matrix(q)).max() < TOL
    assert np.abs(closed.gravity(q) - pino.gravity(q)).max() < TOL
    assert np.abs(closed.coriolis_times_dq(q, dq) - pino.coriolis_times_dq(q, dq)).max() < TOL
    assert np.abs(closed.bias(q, dq) - pino.bias(q, dq)).max() < TOL
    assert np.abs(closed.forward_dynamics(q, dq, tau) - pino.forward_dynamics(q, dq, tau)).max() < TOL
    (pc, rc), (pp, rp) = closed.end_effector(q), pino.end_effector(q)
    assert np.abs(pc - pp).max() < TOL and np.abs(rc - rp).max() < TOL


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-10, 10), min_size=6, max_size=6),
       st.tuples(st.floats(0.1, 2), st.floats(0.1, 2)), st.tuples(st.floats(0.1, 5), st.floats(0.1, 5)))
def test_closed_form_matches_pinocchio_hypothesis(x, lengths, masses):
    """For arbitrary states and link lengths/masses, closed-form q̈ equals Pinocchio's ABA."""
    params = TwoLinkParameters(lengths=lengths, masses=masses)
    q, dq, tau = np.array(x[:2]), np.array(x[2:4]), 30 * np.array(x[4:])
    a = TwoLinkArm(params).forward_dynamics(q, dq, tau)
    b = two_link_pinocchio(params).forward_dynamics(q, dq, tau)
    assert np.allclose(a, b, rtol=1e-10, atol=1e-10)


def test_mass_matrix_symmetric_positive_definite():
    """M(q) is symmetric with positive eigenvalues at random poses."""
    m = TwoLinkArm().mass_matrix(_states(2)[0])
    assert np.array_equal(m, np.swapaxes(m, 1, 2))
    assert (np.linalg.eigvalsh(m) > 0).all()


def test_mdot_minus_2c_is_skew_symmetric():
    """Ṁ − 2C is skew-symmetric (Ṁ by central differences along q̇), a property of a correct C."""
    arm = TwoLinkArm()
    q, dq, _ = _states(3)
    h = 1e-6
    mdot = (arm.mass_matrix(q + h * dq) - arm.mass_matrix(q - h * dq)) / (2 * h)
    n = mdot - 2 * arm.coriolis_matrix(q, dq)
    assert np.abs(n + np.swapaxes(n, 1, 2)).max() < 1e-6
    assert np.allclose(np.einsum("bij,bj->bi", arm.coriolis_matrix(q, dq), dq),
                       arm.coriolis_times_dq(q, dq), atol=1e-12)


def _rk4(arm, q, dq, h, steps):
    tau = np.zeros_like(q)
    for _ in range(steps):
        k1q, k1v = dq, arm.forward_dynamics(q, dq, tau)
        k2q, k2v = dq + h / 2 * k1v, arm.forward_dynamics(q + h / 2 * k1q, dq + h / 2 * k1v, tau)
        k3q, k3v = dq + h / 2 * k2v, arm.forward_dynamics(q + h / 2 * k2q, dq + h / 2 * k2v, tau)
        k4q, k4v = dq + h * k3v, arm.forward_dynamics(q + h * k3q, dq + h * k3v, tau)
        q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        dq = dq + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    return q, dq


def test_free_motion_conserves_energy():
    """With zero gravity and zero torque, ½ q̇ᵀM q̇ stays constant over a 1 s RK4 run (h = 1 ms)."""
    arm = TwoLinkArm(TwoLinkParameters(gravity=0.0))
    q0, dq0, _ = _states(4, batch=20)

    def energy(q, dq):
        return 0.5 * np.einsum("bi,bij,bj->b", dq, arm.mass_matrix(q), dq)

    e0 = energy(q0, dq0)
    q1, dq1 = _rk4(arm, q0, dq0, 1e-3, 1000)
    assert np.abs(energy(q1, dq1) - e0).max() < 1e-8 * max(1.0, e0.max())
    assert np.abs(q1 - q0).max() > 0.1  # it did move


def test_gravity_convention_and_tip():
    """q = 0 is horizontal: G = ((m1+m2) g l1 + m2 g l2, m2 g l2), tip at (l1+l2, 0, 0); q1 = π/2 is upright."""
    arm = TwoLinkArm()
    (l1, l2), (m1, m2), g = PAPER_PARAMETERS.lengths, PAPER_PARAMETERS.masses, 9.81
    assert np.allclose(arm.gravity([0.0, 0.0]), [(m1 + m2) * g * l1 + m2 * g * l2, m2 * g * l2])
    assert np.allclose(arm.gravity([np.pi / 2, 0.0]), 0.0, atol=1e-12)
    pos, rot = arm.end_effector([np.pi / 2, 0.0])
    assert np.allclose(pos, [0.0, l1 + l2, 0.0]) and np.allclose(rot[:2, :2], [[0, -1], [1, 0]])


def test_load_change_changes_m22():
    """with_parameters(masses=LOAD_CHANGE) turns M22 = m2 l2² + I2 from 1.5·0.64+5 into 3·0.64+5 (both backends)."""
    assert LOAD_CHANGE == {"time": 5.0, "masses": (0.5, 3.0)}
    for arm in (TwoLinkArm(), two_link_pinocchio()):
        heavy = arm.with_parameters(masses=LOAD_CHANGE["masses"])
        q = np.array([0.3, -1.1])
        assert arm.mass_matrix(q)[1, 1] == pytest.approx(1.5 * 0.64 + 5)
        assert heavy.mass_matrix(q)[1, 1] == pytest.approx(3.0 * 0.64 + 5)
        assert np.allclose(heavy.tau_max, PAPER_TAU_MAX)
        with pytest.raises(InputError, match="unknown"):
            arm.with_parameters(mass=(1, 2))


def test_single_and_batch_shapes_agree():
    """A (2,) state gives the unbatched version of the (1, 2) batch result for every method."""
    arm = TwoLinkArm()
    q, dq, tau = (x[0] for x in _states(5, batch=1))
    assert arm.mass_matrix(q).shape == (2, 2)
    assert np.array_equal(arm.forward_dynamics(q, dq, tau), arm.forward_dynamics(q[None], dq[None], tau[None])[0])
    assert arm.end_effector(q)[0].shape == (3,) and arm.end_effector(q[None])[1].shape == (1, 3, 3)
    assert arm.bias(q, dq).shape == (2,)


@pytest.mark.parametrize("call, match", [
    (lambda a: a.mass_matrix(np.zeros((4, 3))), "shape"),
    (lambda a: a.gravity(np.zeros((2, 2, 2))), "shape"),
    (lambda a: a.gravity([np.nan, 0.0]), "NaN"),
    (lambda a: a.bias(np.zeros((3, 2)), np.zeros((4, 2))), "share one shape"),
    (lambda a: a.bias(np.zeros(2), np.zeros((1, 2))), "share one shape"),
    (lambda a: a.forward_dynamics(np.zeros(2), np.zeros(2), ["x", 1]), "numeric"),
])
def test_bad_inputs_raise_input_error(call, match):
    """Wrong widths, ranks, NaN, mixed batch sizes and non-numbers raise InputError."""
    with pytest.raises(InputError, match=match):
        call(TwoLinkArm())


@pytest.mark.parametrize("kwargs", [dict(lengths=(1.0, -0.8)), dict(masses=(0.5, float("nan"))),
                                    dict(inertias=(5.0,)), dict(gravity=-1.0), dict(lengths="ab")])
def test_parameters_validated(kwargs):
    """TwoLinkParameters rejects non-positive, non-finite or malformed values."""
    with pytest.raises(InputError):
        TwoLinkParameters(**kwargs)


def test_tau_max_validated():
    """tau_max must have 2 positive finite entries."""
    for bad in ((300.0,), (300.0, 0.0), (300.0, np.inf), (1, 2, 3)):
        with pytest.raises(InputError, match="tau_max"):
            TwoLinkArm(tau_max=bad)


@pytest.mark.parametrize("params", [PAPER_PARAMETERS, NOMINAL_PARAMETERS,
                                    TwoLinkParameters(masses=LOAD_CHANGE["masses"])])
def test_unchecked_forward_dynamics_is_bitwise_the_checked_one(params):
    """forward_dynamics_unchecked (the simulator's hot path) equals forward_dynamics bit for bit."""
    arm = TwoLinkArm(params)
    q, dq, tau = _states(21, batch=500)
    assert np.array_equal(arm.forward_dynamics_unchecked(q, dq, tau), arm.forward_dynamics(q, dq, tau))
    assert np.array_equal(arm.forward_dynamics_unchecked(q[:1], dq[:1], tau[:1]),
                          arm.forward_dynamics(q[:1], dq[:1], tau[:1]))
