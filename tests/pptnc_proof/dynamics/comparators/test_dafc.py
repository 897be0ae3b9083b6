"""DAFC (ref. [50]): the torque and the adaptive law against a transcription of the formulas."""

import numpy as np
import pytest

from pptnc_proof.dynamics.comparators.dafc import DAFCGains, dafc_theta_dot, dafc_torque

RNG = np.random.default_rng(13)


def test_dafc_law_matches_transcription():
    """τ = −(k2+½)z2 − z2 θ̂‖S‖²/(2a²) and θ̂̇ = r z2²‖S‖²/(2a²) − γθ̂."""
    g = DAFCGains()
    z2, theta, s2 = RNG.normal(size=20), RNG.uniform(0, 5, 20), RNG.uniform(0, 1, 20)
    for j in range(20):
        assert dafc_torque(z2, theta, s2, g)[j] == pytest.approx(
            -(g.k2 + 0.5) * z2[j] - z2[j] * theta[j] * s2[j] / (2 * g.a ** 2))
        assert dafc_theta_dot(z2, theta, s2, g)[j] == pytest.approx(
            g.r * z2[j] ** 2 * s2[j] / (2 * g.a ** 2) - g.gamma * theta[j])


def test_controller_wires_the_error_and_the_fuzzy_norm():
    """DAFCController.law: z2 = ė + k1 e, ‖S‖² of the fuzzy basis, θ̂ the state (one per joint)."""
    from pptnc_proof.dynamics.comparators.basis import fuzzy_basis
    from pptnc_proof.dynamics.comparators.dafc import DAFCController
    from pptnc_proof.input.reference import ReferenceSample

    gains = DAFCGains(k1=3.0, k2=11.0, a=0.7, r=900.0, gamma=0.2)
    ctrl = DAFCController(2, (300.0, 120.0), gains=gains)
    q, dq = np.array([[0.3, -0.2]]), np.array([[0.1, 0.4]])
    ref = ReferenceSample(np.array([0.5, 0.1]), np.array([0.0, -0.2]), np.zeros(2))
    theta = np.array([[0.5, 2.0]])
    tau, theta_dot, diag = ctrl.law(0.0, q, dq, ref, theta)
    z2 = (dq - ref.dq_d) + 3.0 * (q - ref.q_d)
    s2 = np.sum(fuzzy_basis(q, dq) ** 2, axis=-1)
    np.testing.assert_allclose(tau, -(11.0 + 0.5) * z2 - z2 * theta * s2 / (2 * 0.7 ** 2))
    np.testing.assert_allclose(theta_dot, 900.0 * z2 ** 2 * s2 / (2 * 0.7 ** 2) - 0.2 * theta)
    assert ctrl.n_states == 2 and np.array_equal(diag["theta_hat"], theta)
