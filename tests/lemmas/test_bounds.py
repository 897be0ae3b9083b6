"""Tests of lemmas.bounds (elementary bounds of the proof of Theorem 1)."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import minimize_scalar

from lemmas.bounds import (BOUNDS, cubic_split_bound_rhs, power_bound_constant, rho_max,
                           sigma_hat_bound_rhs, sigma_hat_cubed_bound_rhs)

reals = st.floats(-1e2, 1e2)


def test_power_bound_instance_constant():
    """At p = 3/4 the constant (1−p)p^{p/(1−p)} is ¼(¾)³ and is attained at x = (3/4)⁴."""
    c = power_bound_constant(0.75)
    assert c == pytest.approx(0.25 * 0.75 ** 3)
    x = 0.75 ** 4
    assert x ** 0.75 == pytest.approx(x + c)


@settings(max_examples=100, deadline=None)
@given(st.floats(0.02, 0.98))
def test_power_bound_is_the_max(p):
    """The constant equals max_{x≥0}(x^p − x) found by scipy bounded minimisation."""
    res = minimize_scalar(lambda x: -(x ** p - x), bounds=(0, 10), method="bounded",
                          options={"xatol": 1e-12})
    assert -res.fun == pytest.approx(power_bound_constant(p), rel=1e-6, abs=1e-12)


@settings(max_examples=150, deadline=None)
@given(reals, reals)
def test_sigma_hat_bound(st_, s):
    """σ̃σ̂ ≤ −σ̃²/2 + σ²/2 with σ̂ = σ − σ̃."""
    assert st_ * (s - st_) <= sigma_hat_bound_rhs(st_, s) + 1e-9 * (st_ ** 2 + s ** 2)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.01, 100))
def test_cubic_split_bound_is_sharp(s):
    """max over σ̃ of σ̃σ³ − 3σ̃²σ² equals σ⁴/12 (attained at σ̃ = σ/6): the 1/12 is right and sharp."""
    res = minimize_scalar(lambda t: -(t * s ** 3 - 3 * t ** 2 * s ** 2))
    assert -res.fun == pytest.approx(cubic_split_bound_rhs(s), rel=1e-9)
    assert res.x == pytest.approx(s / 6, rel=1e-6)


@settings(max_examples=200, deadline=None)
@given(reals, reals, st.floats(0.01, 2.0))
def test_sigma_hat_cubed_bound(st_, s, rho):
    """σ̃σ̂³ ≤ σ⁴/12 + (3/4)ρ^{−4}σ⁴ − (1 − (9/4)ρ^{4/3})σ̃⁴ for every ρ > 0."""
    lhs = st_ * (s - st_) ** 3
    scale = st_ ** 4 + s ** 4 * (1 + rho ** -4)
    assert lhs <= sigma_hat_cubed_bound_rhs(st_, s, rho) + 1e-9 * scale


def test_teeth_cubic_split_constant_too_small():
    """σ⁴/13 instead of σ⁴/12 is violated at σ̃ = σ/6."""
    s = 1.7
    assert (s / 6) * s ** 3 - 3 * (s / 6) ** 2 * s ** 2 > s ** 4 / 13


def test_rho_max():
    """ρ_max = (2/3)^{3/2} is where 1 − (9/4)ρ^{4/3} vanishes."""
    assert 1 - 2.25 * rho_max() ** (4 / 3) == pytest.approx(0, abs=1e-14)


def test_verify_all_bounds_hold():
    """Every obligation of every bound holds (every bound of the reconstruction, docs/reconstruction.md, is correct)."""
    for bound in BOUNDS:
        obs = bound.verify(samples=50, seed=6)
        assert all(o.ok for o in obs), [o for o in obs if not o.ok]
        assert any(o.method == "symbolic" for o in obs)
