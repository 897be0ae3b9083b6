"""SOPSMC (ref. [30]): the law against a transcription of its formula, and its predefined-time bound against integration."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from pptnc_proof.dynamics.comparators.sopsmc import (SOPSMCGains, predefined_time_function, predefined_time_function_slope,
                                                     predefined_time_settling, sopsmc_acceleration, sopsmc_settling_bound)

RNG = np.random.default_rng(7)


def _sgn_pow(x, a):
    """Scalar sig^a written out."""
    return math.copysign(abs(x) ** a, x) if x != 0 else 0.0

def test_sopsmc_acceleration_matches_transcription():
    """v = q̈_d − Φ'(e)ė − Φ_{p2}(σ) − k tanh(σ/ε), σ = ė + Φ_{p1}(e), scalar by scalar."""
    g = SOPSMCGains()
    e, de, dd = RNG.normal(0, 0.5, (3, 50))
    v, sigma = sopsmc_acceleration(e, de, dd, g)
    for j in range(50):
        phi1 = math.exp(abs(e[j]) ** g.p1) * _sgn_pow(e[j], 1 - g.p1) / (g.p1 * g.T1)
        s = de[j] + phi1
        ae = max(abs(e[j]), g.e_floor)
        slope = math.exp(ae ** g.p1) * (g.p1 + (1 - g.p1) * ae ** (-g.p1)) / (g.p1 * g.T1)
        phi2 = math.exp(abs(s) ** g.p2) * _sgn_pow(s, 1 - g.p2) / (g.p2 * g.T2)
        expected = dd[j] - slope * de[j] - phi2 - g.k * math.tanh(s / g.boundary)
        assert sigma[j] == pytest.approx(s, rel=1e-12, abs=1e-14)
        assert v[j] == pytest.approx(expected, rel=1e-12, abs=1e-12)

def test_predefined_time_slope_is_the_derivative():
    """Φ'_p agrees with a central difference of Φ_p away from the floor."""
    x = RNG.uniform(0.05, 2.0, 40) * RNG.choice([-1, 1], 40)
    h = 1e-6
    numeric = (predefined_time_function(x + h, 0.5, 2.0) - predefined_time_function(x - h, 0.5, 2.0)) / (2 * h)
    assert np.allclose(predefined_time_function_slope(x, 0.5, 2.0, 1e-4), numeric, rtol=1e-6)

@pytest.mark.parametrize("x0, p, T", [(0.3, 0.5, 2.0), (2.0, 0.5, 1.0), (5.0, 0.8, 3.0)])
def test_predefined_time_settling_matches_integration(x0, p, T):
    """ẋ = −Φ_p(x; T) from x0 reaches 0 at T(1 − e^{−|x0|^p}) < T (w = |x|^p gives ẇ = −e^w/T)."""
    expected = predefined_time_settling(x0, p, T)
    assert expected < T

    def rhs(t, x):
        return -predefined_time_function(np.maximum(x, 0.0), p, T)

    hit = lambda t, x: x[0] - 1e-10  # noqa: E731
    hit.terminal = True
    sol = solve_ivp(rhs, (0, 2 * T), [x0], events=hit, rtol=1e-10, atol=1e-13, max_step=1e-3)
    assert sol.t_events[0][0] == pytest.approx(expected, abs=2e-3)

def test_predefined_time_supremum_is_T():
    """The settling time tends to T as |x0| → ∞ (the predefined time is the supremum)."""
    assert predefined_time_settling(1e3, 0.5, 2.5) == pytest.approx(2.5, rel=1e-12)

def test_sopsmc_bound_is_T1_plus_T2():
    """SOPSMC's bound is reaching (T2) plus sliding (T1)."""
    assert sopsmc_settling_bound(SOPSMCGains(T1=1.5, T2=0.7)) == pytest.approx(2.2)


def test_sopsmc_bound_is_not_symmetric_in_its_times():
    """T1 + T2 with T1 ≠ T2 (each time counted once)."""
    assert sopsmc_settling_bound(SOPSMCGains(T1=0.4, T2=2.9)) == pytest.approx(3.3)


def test_controller_is_computed_torque_with_the_nominal_model():
    """SOPSMCController.law: τ = M⁰(q) v + C⁰q̇ + G⁰ with (v, σ) of sopsmc_acceleration(q − q_d, ė, q̈_d)."""
    from pptnc_proof.dynamics.comparators.nominal import nominal_arm
    from pptnc_proof.dynamics.comparators.sopsmc import SOPSMCController
    from pptnc_proof.input.reference import ReferenceSample
    from pptnc_proof.input.scenarios import resolve_scenario

    scenario = resolve_scenario("paper-2dof-tuned")
    ctrl = SOPSMCController.for_scenario(scenario)
    nominal = nominal_arm(scenario)
    q, dq = np.array([[0.3, -0.2]]), np.array([[0.1, 0.4]])
    ref = ReferenceSample(np.array([0.5, 0.1]), np.array([0.0, -0.2]), np.array([0.3, -0.1]))
    tau, state_dot, diag = ctrl.law(0.0, q, dq, ref, np.zeros((1, 0)))
    v, sigma = sopsmc_acceleration(q - ref.q_d, dq - ref.dq_d, np.broadcast_to(ref.ddq_d, q.shape), ctrl.gains)
    np.testing.assert_allclose(tau, np.einsum("bij,bj->bi", nominal.mass_matrix(q), v) + nominal.bias(q, dq))
    np.testing.assert_allclose(diag[ctrl.surface], sigma)
    assert state_dot.shape == (1, 0) and ctrl.n_states == 0
