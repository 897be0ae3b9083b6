"""AFBTC (ref. [49]): the torque and the weight law against a transcription of the formulas."""

import numpy as np
import pytest

from pptnc_proof.dynamics.comparators.afbtc import AFBTCGains, afbtc_torque, afbtc_weight_dot
from pptnc_proof.dynamics.comparators.basis import DEFAULT_GRID

RNG = np.random.default_rng(23)


def test_afbtc_law_matches_transcription():
    """τ = −z1 − c2 z2 − ŴᵀS, Ŵ̇ = Γ(S z2 − σŴ), joint by joint and member by member."""
    ga = AFBTCGains()
    B, n, L = 3, 2, DEFAULT_GRID.size
    z1, z2 = RNG.normal(size=(2, B, n))
    W, S = RNG.normal(size=(B, n, L)), RNG.uniform(0, 1, (B, n, L))
    tau_a, wdot_a = afbtc_torque(z1, z2, W, S, ga), afbtc_weight_dot(z2, W, S, ga)
    for b in range(B):
        for i in range(n):
            assert tau_a[b, i] == pytest.approx(-z1[b, i] - ga.c2 * z2[b, i] - W[b, i] @ S[b, i])
            assert np.allclose(wdot_a[b, i], ga.Gamma * (S[b, i] * z2[b, i] - ga.sigma * W[b, i]))


def test_controller_wires_the_errors_and_weights_joint_major():
    """AFBTCController.law: z1 = q − q_d, z2 = ė + c1 z1, Ŵ the state reshaped joint-major (B, n, L), per joint."""
    from pptnc_proof.dynamics.comparators.afbtc import AFBTCController
    from pptnc_proof.dynamics.comparators.basis import fuzzy_basis
    from pptnc_proof.input.reference import ReferenceSample

    gains = AFBTCGains(c1=3.0, c2=17.0, Gamma=250.0, sigma=0.03)
    ctrl = AFBTCController(2, (300.0, 120.0), gains=gains)
    q, dq = np.array([[0.3, -0.2]]), np.array([[0.1, 0.4]])
    ref = ReferenceSample(np.array([0.5, 0.1]), np.array([0.0, -0.2]), np.zeros(2))
    state = RNG.normal(size=(1, ctrl.n_states))
    tau, wdot, diag = ctrl.law(0.0, q, dq, ref, state)
    z1 = q - ref.q_d
    z2 = (dq - ref.dq_d) + 3.0 * z1
    S = fuzzy_basis(q, dq)
    W = state.reshape(S.shape)
    np.testing.assert_allclose(diag["z2"], z2)
    np.testing.assert_allclose(tau, -z1 - 17.0 * z2 - np.sum(W * S, axis=-1))
    np.testing.assert_allclose(wdot, (250.0 * (S * z2[..., None] - 0.03 * W)).reshape(state.shape))
    assert ctrl.n_states == 2 * DEFAULT_GRID.size


def test_factory_takes_the_scenario_limits():
    """make_afbtc builds one controller for the scenario's joints with its torque limits."""
    from pptnc_proof.dynamics.comparators.afbtc import make_afbtc
    from pptnc_proof.input.scenarios import resolve_scenario

    ctrl = make_afbtc(resolve_scenario("paper-2dof-tuned"))
    assert ctrl.n == 2 and ctrl.name == "afbtc" and np.array_equal(ctrl.tau_max, [300.0, 300.0])
