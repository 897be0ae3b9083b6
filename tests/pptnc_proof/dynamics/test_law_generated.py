"""The generated numeric law: its functions evaluate the sympy law (spot values worked out by sympy here)."""

import math

import numpy as np
import sympy as sp

from pptnc_proof.dynamics import law_generated as G
from pptnc_proof.theory.law import law


def _symbolic(name, **values):
    """The sympy term ``name`` at ``values`` (plain names), exactly, as a float."""
    L = law()
    symbols = L.symbols.as_dict()
    return float(L[name].expr.xreplace({symbols[k]: sp.nsimplify(v) for k, v in values.items()}).evalf(30))


def test_virtual_control_equals_the_sympy_law_on_both_signs():
    """(ξ̄1, ξ1) of (27), (26) at e1 = ±0.37 (asymmetric gains k1 ≠ c1) equal sympy's values to 1e-14."""
    for e1 in (0.37, -0.37, 1e-7):
        bar, xi1 = G.virtual(e1, 43.8, 0.3, 0.21, 0.013)
        assert math.isclose(bar, _symbolic("xi1_bar", e1=e1, s=43.8, k1=0.3, c1=0.21), rel_tol=1e-14)
        assert math.isclose(xi1, _symbolic("xi1", e1=e1, s=43.8, k1=0.3, c1=0.21, l1=0.013), rel_tol=1e-14)


def test_torque_equals_the_sympy_law():
    """τ of (36) from eta_part_g equals sympy's τ at a state with s2 and η of opposite signs."""
    A, sigma_hat, psi2, eta = 0.2, 1.3, 2.7, -0.05
    values = dict(s=43.8, k2=5.0, c2=0.17, l2=0.013, a=2.1)
    out = G.eta_part_g(A, sigma_hat, psi2, eta, values["s"], values["k2"], values["c2"], values["l2"], values["a"],
                       300.0, 0.0)
    e1, x2 = 0.0, A  # s2 = x2 − ẏ_d − ξ1(0) − η with ξ1(0) = 0, ẏ_d = 0
    want = _symbolic("tau", e1=e1, x2=x2, dy_d=0.0, eta=eta, sigma_hat=sigma_hat, psi2=psi2, l1=0.01, k1=0.3,
                     c1=0.2, **values)
    assert math.isclose(out[4], want, rel_tol=1e-13)
    assert out[0] == A - eta  # s2 (35)


def test_leakage_and_kappa_coefficients_are_read_from_the_law():
    """σ̂̇ = drive − (s r1 σ̂ + s (r2/λ) σ̂³) and κ_η = s k2 sig^{1/2}(η) + s (c2/2) η³, asymmetric gains."""
    assert G.sigma_leak(2.0, 0.1, 0.3, 0.07) == (2.0 * 0.1, 2.0 * 0.3 / 0.07)
    assert G.kappa_coefficients(2.0, 5.0, 0.17) == (10.0, 0.5 * 0.17 * 2.0)


def test_array_flavours_equal_the_scalar_ones():
    """loop_u and ∂ξ1/∂e1: the numpy flavour equals the scalar (math) flavour elementwise."""
    x = np.array([1e-9, 1e-3, 0.2, 3.0])
    for i, value in enumerate(x):
        assert math.isclose(G.loop_u_e1_array(x, 43.8, 0.3, 0.2, 0.01)[i], G.loop_u_e1(value, 43.8, 0.3, 0.2, 0.01),
                            rel_tol=1e-15)
        assert math.isclose(G.loop_u_s2_array(x, 43.8, 5.0, 0.2, 0.02)[i], G.loop_u_s2(value, 43.8, 5.0, 0.2, 0.02),
                            rel_tol=1e-15)
    e1 = np.array([-0.4, -1e-6, 0.0, 2e-6, 0.5])
    scalar = [G.xi1_slope(v, 43.8, 0.3, 0.2, 0.01) for v in e1]
    np.testing.assert_allclose(G.xi1_slope_array(e1, 43.8, 0.3, 0.2, 0.01), scalar, rtol=1e-15)
    assert G.xi1_slope(0.0, 43.8, 0.3, 0.2, 0.01) == 0.0
