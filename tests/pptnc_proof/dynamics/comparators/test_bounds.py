"""The SOPSMC and SFSMC settling-time bound functions against hand-derivable cases."""

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from pptnc_proof.dynamics.comparators.sfsmc import SFSMCGains, fixed_time_bound, fixed_time_supremum, sfsmc_settling_bound
from pptnc_proof.dynamics.comparators.sopsmc import (SOPSMCGains, predefined_time_function, predefined_time_settling,
                                            sopsmc_settling_bound)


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
