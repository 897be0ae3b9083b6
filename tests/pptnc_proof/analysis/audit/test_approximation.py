"""Tests of the Chebyshev fit and the σ–δ trade-off on synthetic data with known answers."""

import numpy as np
import pytest

from pptnc_proof.analysis.audit.approximation import (basis_condition_number, minimax_fit, sigma_max_grid, thin_indices,
                                             tradeoff, zero_weight_point)
from pptnc_proof.errors import InputError


def _basis(N=400, b=6, seed=0):
    """A well-conditioned synthetic Gaussian basis."""
    rng = np.random.default_rng(seed)
    x = np.linspace(-3, 3, N)
    centres = np.linspace(-3, 3, b)
    return np.exp(-((x[:, None] - centres[None, :]) ** 2)), rng


def test_target_in_span_gives_zero_delta():
    """F exactly in the span of Ψ: the LP returns δ ≈ 0 (solver tolerance) and recovers W."""
    Psi, rng = _basis()
    W = rng.normal(size=Psi.shape[1])
    fit = minimax_fit(Psi, Psi @ W)
    assert fit.delta < 1e-6 * np.max(np.abs(Psi @ W))
    assert fit.status in ("optimal", "optimal_inaccurate")
    np.testing.assert_allclose(fit.W, W, atol=1e-5)
    W_fit, delta = fit  # unpacks as (W, delta)
    assert delta == fit.delta and W_fit is fit.W


def test_equioscillation_known_delta():
    """Span plus ±h noise of alternating sign: the minimax error is exactly h (it cannot do better)."""
    Psi, rng = _basis(N=300, b=4)
    W = rng.normal(size=4)
    noise = 0.25 * np.where(np.arange(300) % 2 == 0, 1.0, -1.0)
    fit = minimax_fit(Psi, Psi @ W + noise)
    assert fit.delta == pytest.approx(0.25, rel=1e-4)


def test_zero_weight_point_and_tightest_budget():
    """W = 0 gives δ = max|F|; a tiny budget on ‖W‖² approaches it, a huge one the minimax δ."""
    Psi, rng = _basis()
    F = np.sin(np.linspace(0, 6, Psi.shape[0])) * 3.0
    assert zero_weight_point(F) == pytest.approx(np.max(np.abs(F)))
    curve = tradeoff(Psi, F, [1e-10, 1e8])
    assert curve.delta[0] == pytest.approx(np.max(np.abs(F)), rel=1e-3)
    assert curve.delta[1] == pytest.approx(minimax_fit(Psi, F).delta, rel=1e-4, abs=1e-6)


def test_tradeoff_monotone_and_budget_respected():
    """δ(σ_max) is non-increasing and every point satisfies ‖W‖² ≤ σ_max (solver tolerance)."""
    Psi, _ = _basis()
    F = np.cos(np.linspace(0, 9, Psi.shape[0])) * 5.0
    grid = sigma_max_grid(1e-3, 1e4, 12)
    curve = tradeoff(Psi, F, grid)
    assert np.all(np.diff(curve.delta) <= 1e-6 * curve.delta[0])
    assert np.all(curve.sigma <= grid * (1 + 1e-5) + 1e-9)


def test_thinning_reevaluates_delta_on_all_samples():
    """A fit on a thinned subset reports δ over every sample (≥ the subset's δ)."""
    Psi, _ = _basis(N=1000)
    F = np.abs(np.sin(np.linspace(0, 20, 1000))) * 4.0
    fit = minimax_fit(Psi, F, max_samples=50)
    assert fit.n_samples == 50
    assert fit.delta >= fit.delta_subset - 1e-9
    assert thin_indices(10, None).tolist() == list(range(10))
    assert len(thin_indices(1000, 37)) == 37


def test_condition_number_of_rank_deficient_basis():
    """Two identical columns make Ψ singular to working precision (cond ≥ 1e12)."""
    Psi, _ = _basis()
    assert basis_condition_number(Psi) < 1e6
    assert basis_condition_number(np.hstack([Psi, Psi[:, :1]])) > 1e12


def test_bad_input_rejected():
    """Shape mismatch, NaN and non-positive budgets raise InputError."""
    Psi, _ = _basis()
    with pytest.raises(InputError):
        minimax_fit(Psi, np.zeros(3))
    with pytest.raises(InputError):
        minimax_fit(Psi, np.full(Psi.shape[0], np.nan))
    with pytest.raises(InputError):
        tradeoff(Psi, np.zeros(Psi.shape[0]), [0.0])
