"""Tests of V̇, the proof's gaps, the empirical Λ and the residual bound."""

import numpy as np
import pytest

from pptnc_proof.analysis.audit import residual
from pptnc_proof.analysis.audit.features import ClosedLoop


def _loop(seed=0, T=300, n=2):
    """A ClosedLoop of random consistent-shape arrays (the algebra does not need a real run)."""
    rng = np.random.default_rng(seed)
    names = [f for f in ClosedLoop.__dataclass_fields__ if f != "t"]
    values = {name: rng.normal(size=(T, n)) for name in names}
    values["b"] = rng.uniform(0.1, 0.2, size=(T, n))
    values["tau_sat"] = values["g_tau"] + values["varsigma"]
    values["ds2"] = (values["F"] - values["e1"] + values["b"] * values["tau_sat"] + values["d"]
                     + values["kappa_eta"] - values["g_tau"] + values["tau"])
    values["de1"] = values["s2"] + values["xi1"] + values["eta"]
    return ClosedLoop(t=np.linspace(0, 1, T), **values)


def test_gaps_account_for_the_whole_difference():
    """V̇_actual − V̇_assumed = e1η + s2(b−1)g + s2(b−1)ς when the loop obeys (24), (34), (35)."""
    loop = _loop()
    gaps = residual.proof_gaps(loop)
    diff = residual.vdot_actual(loop, 2.0, 0.1) - residual.vdot_assumed(loop, 2.0, 0.1)
    total = gaps["e1*eta"] + gaps["s2*(b-1)*g(tau)"] + gaps["s2*(b-1)*varsigma"]
    np.testing.assert_allclose(diff, total, atol=1e-10)
    np.testing.assert_allclose(gaps["s2*(b-1)*sat(tau)"], gaps["s2*(b-1)*g(tau)"] + gaps["s2*(b-1)*varsigma"],
                               atol=1e-12)


def test_empirical_Lambda_is_the_tight_constant():
    """With Λ = Λ_emp, (62) holds everywhere with a zero worst margin; any smaller Λ fails somewhere."""
    rng = np.random.default_rng(3)
    V, Vdot = rng.exponential(size=(200, 2)), rng.normal(size=(200, 2))
    emp = residual.empirical_Lambda(Vdot, V, 40.0, 0.1, 0.02)
    margin = residual.rhs_62(V, 40.0, 0.1, 0.02, emp) - Vdot
    assert np.all(margin >= -1e-12) and np.allclose(margin.min(axis=0), 0.0, atol=1e-12)
    assert np.any(residual.rhs_62(V, 40.0, 0.1, 0.02, emp - 1e-6) - Vdot < 0)


def test_residual_bound_monotone_and_edge_cases():
    """The residual bound grows with Λ; Λ ≤ 0 gives 0, Λ = inf gives inf (no NaN)."""
    from pptnc_proof.input.params import ControllerParams
    from pptnc_proof.theory.theorem import theorem_constants

    c = ControllerParams(p=0.7, q=1.2, phi=0.95, rho=0.5, k1=(0.3,), k2=(5.0,), c1=(0.2,), c2=(0.23,), a=2.3,
                         l1=0.013, l2=0.021, r1=0.1, r2=0.17, lam=0.07, Tc=4.0, eta0=0.0, sigma_hat0=0.0)
    consts = theorem_constants(c)
    small, large = residual.residual_bound(consts, 1.0), residual.residual_bound(consts, 100.0)
    assert 0 < small[1] < large[1]
    assert small[1] == pytest.approx(np.sqrt(2 * small[0]))
    assert residual.residual_bound(consts, -1.0) == (0.0, 0.0)
    assert residual.residual_bound(consts, np.inf) == (np.inf, np.inf)
