"""Tests of lemmas.lemma4 (Lemma 4, Zuo; Sai, Xu & Zhang 2023)."""

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st

from lemmas.lemma4 import LEMMA4, power_sum, zuo_lower_bound

xis = st.lists(st.floats(0.0, 1e3), min_size=1, max_size=12)


@settings(max_examples=150, deadline=None)
@given(xis, st.floats(0.01, 1.0))
def test_p_le_1(xi, p):
    """For 0 < p ≤ 1: Σξ_i^p ≥ (Σξ_i)^p."""
    xi = np.array(xi)
    assert power_sum(xi, p) >= np.sum(xi) ** p * (1 - 1e-12)


@settings(max_examples=150, deadline=None)
@given(xis, st.floats(1.0, 8.0))
def test_p_gt_1(xi, p):
    """For p > 1: Σξ_i^p ≥ n^{1−p}(Σξ_i)^p."""
    xi = np.array(xi)
    assert power_sum(xi, p) >= len(xi) ** (1 - p) * np.sum(xi) ** p * (1 - 1e-12) - 1e-300
    assert zuo_lower_bound(xi, p) == pytest.approx(len(xi) ** (1 - p) * np.sum(xi) ** p)


@settings(max_examples=50, deadline=None)
@given(st.integers(2, 12), st.floats(1.05, 6.0), st.floats(0.1, 10.0))
def test_teeth_p_gt_1_without_factor_fails(n, p, level):
    """Dropping n^{1−p} for p > 1: equal ξ_i violate Σξ_i^p ≥ (Σξ_i)^p."""
    xi = np.full(n, level)
    assert power_sum(xi, p) < np.sum(xi) ** p


@settings(max_examples=50, deadline=None)
@given(st.integers(2, 12), st.floats(0.05, 0.95), st.floats(0.1, 10.0))
def test_teeth_p_lt_1_with_factor_fails(n, p, level):
    """Using the p > 1 form n^{1−p}(Σξ)^p for p < 1 is false: one nonzero ξ violates it."""
    xi = np.zeros(n)
    xi[0] = level
    assert power_sum(xi, p) < n ** (1 - p) * np.sum(xi) ** p


def test_equality_cases():
    """Equality: one nonzero ξ for p ≤ 1; all ξ equal for p > 1 (the constants are sharp)."""
    assert power_sum([3.0, 0.0, 0.0], 0.75) == pytest.approx(zuo_lower_bound([3.0, 0.0, 0.0], 0.75))
    assert power_sum([2.0, 2.0, 2.0], 2.0) == pytest.approx(zuo_lower_bound([2.0, 2.0, 2.0], 2.0))


def test_negative_input_rejected():
    """Negative ξ is outside the lemma and rejected."""
    with pytest.raises(ValueError):
        zuo_lower_bound([1.0, -1.0], 0.5)


def test_verify_all_obligations_hold():
    """Every Lemma 4 obligation holds; symbolic instances and sampled search with teeth."""
    obs = LEMMA4.verify(samples=100, seed=2)
    assert all(o.ok for o in obs), [o for o in obs if not o.ok]
    assert {o.method for o in obs} == {"symbolic", "smt", "sampled"}
