"""Each comparator's control law against a direct transcription of its formula, on random inputs."""

import math

import numpy as np
import pytest

from pptnc_proof.dynamics.comparators.afbtc import AFBTCGains, afbtc_torque, afbtc_weight_dot
from pptnc_proof.dynamics.comparators.arbfnn import ARBFNNGains, arbfnn_torque, arbfnn_weight_dot
from pptnc_proof.dynamics.comparators.basis import DEFAULT_GRID, fuzzy_basis, gaussian_grid
from pptnc_proof.dynamics.comparators.dafc import DAFCGains, dafc_theta_dot, dafc_torque
from pptnc_proof.dynamics.comparators.pid import pid_integral_dot, pid_output
from pptnc_proof.dynamics.comparators.sfsmc import (SFSMCGains, sfsmc_acceleration, singularity_free_power,
                                           singularity_free_power_slope)
from pptnc_proof.dynamics.comparators.sopsmc import (SOPSMCGains, predefined_time_function,
                                            predefined_time_function_slope, sopsmc_acceleration)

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


def test_sfsmc_power_is_c1_and_acceleration_matches_transcription():
    """φ_a is C¹ at ±ε_s, its slope is the derivative, and v matches the written-out law."""
    g = SFSMCGains()
    for side in (1.0, -1.0):
        edge = side * g.eps_s
        assert singularity_free_power(np.array([edge * (1 - 1e-12)]), g.a, g.eps_s)[0] == pytest.approx(
            _sgn_pow(edge, g.a), rel=1e-9)
        assert singularity_free_power_slope(np.array([edge * (1 - 1e-12)]), g.a, g.eps_s)[0] == pytest.approx(
            g.a * g.eps_s ** (g.a - 1), rel=1e-9)
    x = RNG.uniform(-0.05, 0.05, 60)
    h = 1e-7
    numeric = (singularity_free_power(x + h, g.a, g.eps_s) - singularity_free_power(x - h, g.a, g.eps_s)) / (2 * h)
    assert np.allclose(singularity_free_power_slope(x, g.a, g.eps_s), numeric, rtol=1e-5, atol=1e-6)
    e, de, dd = RNG.normal(0, 0.3, (3, 50))
    v, s_out = sfsmc_acceleration(e, de, dd, g)
    for j in range(50):
        ej = e[j]
        l1, l2 = (2 - g.a) * g.eps_s ** (g.a - 1), (g.a - 1) * g.eps_s ** (g.a - 2)
        phi = _sgn_pow(ej, g.a) if abs(ej) >= g.eps_s else l1 * ej + l2 * _sgn_pow(ej, 2)
        dphi = g.a * abs(ej) ** (g.a - 1) if abs(ej) >= g.eps_s else l1 + 2 * l2 * abs(ej)
        s = de[j] + g.k1 * phi + g.k2 * _sgn_pow(ej, g.b)
        expected = (dd[j] - (g.k1 * dphi + g.k2 * g.b * abs(ej) ** (g.b - 1)) * de[j]
                    - g.k3 * _sgn_pow(s, g.c) - g.k4 * _sgn_pow(s, g.d) - g.K * math.tanh(s / g.boundary))
        assert s_out[j] == pytest.approx(s, rel=1e-12, abs=1e-14)
        assert v[j] == pytest.approx(expected, rel=1e-11, abs=1e-11)


def test_dafc_law_matches_transcription():
    """τ = −(k2+½)z2 − z2 θ̂‖S‖²/(2a²) and θ̂̇ = r z2²‖S‖²/(2a²) − γθ̂."""
    g = DAFCGains()
    z2, theta, s2 = RNG.normal(size=20), RNG.uniform(0, 5, 20), RNG.uniform(0, 1, 20)
    for j in range(20):
        assert dafc_torque(z2, theta, s2, g)[j] == pytest.approx(
            -(g.k2 + 0.5) * z2[j] - z2[j] * theta[j] * s2[j] / (2 * g.a ** 2))
        assert dafc_theta_dot(z2, theta, s2, g)[j] == pytest.approx(
            g.r * z2[j] ** 2 * s2[j] / (2 * g.a ** 2) - g.gamma * theta[j])


def test_afbtc_and_arbfnn_laws_match_transcription():
    """AFBTC τ = −z1 − c2 z2 − ŴᵀS, Ŵ̇ = Γ(S z2 − σŴ); ARBFNN τ = Ŵᵀφ − Ks, Ŵ̇ = −Γ(φs + κ|s|Ŵ)."""
    ga, gr = AFBTCGains(), ARBFNNGains()
    B, n, L = 3, 2, DEFAULT_GRID.size
    z1, z2 = RNG.normal(size=(2, B, n))
    W, S = RNG.normal(size=(B, n, L)), RNG.uniform(0, 1, (B, n, L))
    tau_a, wdot_a = afbtc_torque(z1, z2, W, S, ga), afbtc_weight_dot(z2, W, S, ga)
    tau_r, wdot_r = arbfnn_torque(z2, W, S, gr), arbfnn_weight_dot(z2, W, S, gr)
    for b in range(B):
        for i in range(n):
            assert tau_a[b, i] == pytest.approx(-z1[b, i] - ga.c2 * z2[b, i] - W[b, i] @ S[b, i])
            assert tau_r[b, i] == pytest.approx(W[b, i] @ S[b, i] - gr.K * z2[b, i])
            assert np.allclose(wdot_a[b, i], ga.Gamma * (S[b, i] * z2[b, i] - ga.sigma * W[b, i]))
            assert np.allclose(wdot_r[b, i], -gr.Gamma * (S[b, i] * z2[b, i]
                                                          + gr.kappa * abs(z2[b, i]) * W[b, i]))


def test_pid_back_calculation_matches_transcription():
    """u = Kp e + Ki I + Kd ė; İ = e + (sat(u) − u)/√(Ki Kd), zero correction inside the limits."""
    e, de, integral = RNG.normal(0, 1, (3, 40))
    kp, ki, kd = 300.0, 20.0, 40.0
    tau_max = np.array([100.0])
    u = pid_output(e, de, integral, kp, ki, kd)
    assert np.allclose(u, kp * e + ki * integral + kd * de)
    dot = pid_integral_dot(e[:, None], u[:, None], tau_max, ki, kd)[:, 0]
    expected = e + (np.clip(u, -100, 100) - u) / math.sqrt(ki * kd)
    assert np.allclose(dot, expected)
    inside = np.abs(u) < 100
    assert np.allclose(dot[inside], e[inside])


def test_bases_shapes_and_normalisation():
    """RBF activations lie in (0, 1]; the fuzzy basis sums to 1 for every joint."""
    q, dq = RNG.normal(0, 2, (2, 4, 3))
    phi, S = gaussian_grid(q, dq), fuzzy_basis(q, dq)
    assert phi.shape == S.shape == (4, 3, DEFAULT_GRID.size)
    assert np.all((phi > 0) & (phi <= 1))
    assert np.allclose(S.sum(axis=-1), 1.0)
    c = DEFAULT_GRID
    expected = math.exp(-((q[0, 0] - c.q_centres[0]) / c.q_width) ** 2 - ((dq[0, 0] - c.dq_centres[0]) / c.dq_width) ** 2)
    assert phi[0, 0, 0] == pytest.approx(expected)
