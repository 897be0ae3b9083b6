"""Tests of F(Z) and its parts: the sympy chain rule for ξ̇1 and the plant split (24)."""

import numpy as np
import pytest
import sympy as sp

from pptnc_proof.analysis.audit.features import closed_loop, xi1_derivative, xi1_dot, xi1_symbolic
from pptnc_proof.dynamics.plant import plant_terms
from pptnc_proof.dynamics.law_generated import virtual

S, K1, C1, L1 = 43.8258, 0.3, 0.2, 0.01  # paper-2dof-tuned: s = γ/T_c, k1, c1, l1


def _xi1(e1):
    """ξ1(e1) of (26)-(27) with the tuned gains (the generated law, elementwise)."""
    return np.array([virtual(float(e), S, K1, C1, L1)[1] for e in np.ravel(e1)]).reshape(np.shape(e1))


def test_derivative_limit_at_zero_is_zero():
    """Symbolically, ∂ξ1/∂e1 → 0 as e1 → 0⁺ (the 1/sqrt(e1) is cancelled), and the numeric value at 0 is 0."""
    (x, s, k1, c1, l1), _, expr = xi1_symbolic()
    assert sp.limit(sp.diff(expr, x), x, 0, "+") == 0
    assert xi1_derivative(np.array([0.0]), S, K1, C1, L1)[0] == 0.0


def test_chain_rule_matches_high_resolution_central_difference():
    """ξ̇1 along a smooth trajectory e1(t) agrees with a central difference of ξ1(e1(t)) (h = 1e-6 s) to 1e-5 relative."""
    t = np.linspace(0.05, 3.0, 400)
    h = 1e-6
    for sign in (1.0, -1.0):  # both branches of sig^{1/2}
        e1 = lambda tt: sign * (0.4 * np.exp(-tt) * (1 + 0.5 * np.sin(3 * tt)) + 0.01)  # |e1| >= 0.01
        de1 = lambda tt: sign * 0.4 * np.exp(-tt) * (-1 - 0.5 * np.sin(3 * tt) + 1.5 * np.cos(3 * tt))
        finite = (_xi1(e1(t + h)) - _xi1(e1(t - h))) / (2 * h)
        chain = xi1_dot(e1(t), de1(t), S, K1, C1, L1)
        np.testing.assert_allclose(chain, finite, rtol=1e-5, atol=1e-6 * np.max(np.abs(finite)))


def test_derivative_is_the_sympy_derivative_of_the_law():
    """The audit's ∂ξ1/∂e1 equals sympy's own derivative of the law's ξ1, lambdified here, on errors of both signs."""
    (x, s, k1, c1, l1), _, expr = xi1_symbolic()
    exact = sp.lambdify(x, sp.diff(expr, x).subs({s: S, k1: K1, c1: C1, l1: L1}), "numpy")
    rng = np.random.default_rng(1)
    e1 = np.concatenate([rng.normal(scale=0.01, size=200), rng.normal(scale=1.0, size=200)])
    np.testing.assert_allclose(xi1_derivative(e1, S, K1, C1, L1), exact(np.abs(e1)), rtol=1e-12, atol=1e-12)


@pytest.fixture(scope="module")
def tuned_run():
    """A 1 s paper-2dof-tuned nominal run with its arm."""
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.dynamics.simulate import simulate

    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=1.0)
    plant = resolve(scenario)
    return scenario, plant.arm, plant.events, simulate(plant), plant.s


def test_plant_split_reproduces_recorded_acceleration(tuned_run):
    """(24): q̈_i = f_i + b_i sat(τ_i) + d_i with d = −b τ_d reproduces the recorded q̈ to 1e-9 relative."""
    scenario, arm, events, record, s = tuned_run
    f, b = plant_terms(arm, record.q[:, 0], record.dq[:, 0], record.ddq[:, 0])
    rebuilt = f + b * record.tau_sat[:, 0] - b * record.tau_d[:, 0]
    np.testing.assert_allclose(rebuilt, record.ddq[:, 0], rtol=1e-9, atol=1e-9)


def test_closed_loop_xi1_dot_matches_record(tuned_run):
    """The audit's chain-rule ξ̇1 equals the controller's recorded ξ̇1; F is finite."""
    scenario, arm, events, record, s = tuned_run
    loop = closed_loop(record, scenario, s, arm, events)
    np.testing.assert_allclose(loop.xi1_dot, record.xi1_dot[:, 0], rtol=1e-9, atol=1e-9)
    assert np.all(np.isfinite(loop.F)) and loop.F.shape == (record.t.size, 2)
