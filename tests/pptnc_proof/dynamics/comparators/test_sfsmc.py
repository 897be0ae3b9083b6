"""SFSMC (ref. [51]): the C¹ singularity-free power, the law against a transcription, the fixed-time bounds."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from pptnc_proof.dynamics.comparators.sfsmc import (SFSMCGains, fixed_time_bound, fixed_time_supremum, sfsmc_acceleration,
                                                    sfsmc_settling_bound, singularity_free_power,
                                                    singularity_free_power_slope)

RNG = np.random.default_rng(11)


def _sgn_pow(x, a):
    """Scalar sig^a written out."""
    return math.copysign(abs(x) ** a, x) if x != 0 else 0.0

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

@pytest.mark.parametrize("alpha, beta, mu", [(1.0, 1.0, 2.0), (5.0, 0.5, 3.0), (2.0, 8.0, 1.5)])
def test_fixed_time_supremum_closed_form(alpha, beta, mu):
    """For p = 1 − 1/μ, q = 1 + 1/μ: z = y^{1/μ} gives ż = −(α + βz²)/μ, sup T = μπ/(2√(αβ)),
    which the Beta-function formula reproduces and Polyakov's bound exceeds."""
    p, q = 1 - 1 / mu, 1 + 1 / mu
    exact = mu * math.pi / (2 * math.sqrt(alpha * beta))
    assert fixed_time_supremum(alpha, beta, p, q) == pytest.approx(exact, rel=1e-10)
    assert fixed_time_bound(alpha, beta, p, q) == pytest.approx(mu / alpha + mu / beta)
    assert fixed_time_bound(alpha, beta, p, q) >= exact

def test_fixed_time_supremum_matches_quadrature():
    """sup T = ∫_0^∞ dy/(αy^p + βy^q) for an asymmetric pair of powers."""
    alpha, beta, p, q = 2.0, 3.0, 0.4, 1.7
    integral = quad(lambda y: 1 / (alpha * y ** p + beta * y ** q), 0, 1)[0] + \
        quad(lambda y: 1 / (alpha * y ** p + beta * y ** q), 1, np.inf)[0]
    assert fixed_time_supremum(alpha, beta, p, q) == pytest.approx(integral, rel=1e-8)

def test_sfsmc_bound_sums_reaching_and_sliding():
    """Default gains: reaching 1/(5·0.5) + 1/(5·0.5) = 0.8 s, sliding 1/(2·0.5) + 1/(2·0.5) = 2 s."""
    g = SFSMCGains()
    assert sfsmc_settling_bound(g) == pytest.approx(2.8)
    assert sfsmc_settling_bound(g, exact=True) == pytest.approx(
        fixed_time_supremum(5, 5, 0.5, 1.5) + fixed_time_supremum(2, 2, 0.5, 1.5))
    assert sfsmc_settling_bound(g, exact=True) < sfsmc_settling_bound(g)


def test_sfsmc_bound_pairs_each_gain_with_its_power():
    """Asymmetric gains: reaching 1/(k3(1−c)) + 1/(k4(d−1)), sliding 1/(k1(1−a)) + 1/(k2(b−1)), summed
    (a gain paired with the wrong power gives another number)."""
    g = SFSMCGains(k1=2.0, k2=3.0, a=0.6, b=1.25, k3=5.0, k4=7.0, c=0.4, d=1.8)
    reaching = 1 / (5.0 * (1 - 0.4)) + 1 / (7.0 * (1.8 - 1))
    sliding = 1 / (2.0 * (1 - 0.6)) + 1 / (3.0 * (1.25 - 1))
    assert sfsmc_settling_bound(g) == pytest.approx(reaching + sliding, rel=1e-14)
    assert sfsmc_settling_bound(g, exact=True) == pytest.approx(
        fixed_time_supremum(5.0, 7.0, 0.4, 1.8) + fixed_time_supremum(2.0, 3.0, 0.6, 1.25), rel=1e-12)
