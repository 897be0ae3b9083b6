"""Identities with |x| and sign x resolved by the exact case split, and the plain-text names."""

import sympy as sp

from pptnc_proof.theory.proof.symbolic import identically_zero, plain, plain_name, sign_variables


def test_signed_root_is_an_absolute_power():
    """e1·sign(e1)·|e1|^{1/2} = |e1|^{3/2} and (e1²/2)^{3/4} = 2^{−3/4}|e1|^{3/2} for every real e1."""
    e = sp.Symbol("e_1", real=True)
    assert identically_zero(e * sp.sign(e) * sp.sqrt(sp.Abs(e)) - sp.Abs(e) ** sp.Rational(3, 2))
    assert identically_zero((e ** 2 / 2) ** sp.Rational(3, 4) - 2 ** sp.Rational(-3, 4) * sp.Abs(e) ** sp.Rational(3, 2))
    assert sign_variables(sp.Abs(e) + sp.sign(e)) == [e]


def test_the_zero_case_is_checked():
    """Teeth: sign(x)² − 1 vanishes for x ≠ 0 but not at 0, so it is not an identity; nor is |x| − x."""
    x = sp.Symbol("x", real=True)
    assert not identically_zero(sp.sign(x) ** 2 - 1)
    assert not identically_zero(sp.Abs(x) - x)


def test_plain_names():
    """LaTeX-named symbols print in plain text."""
    st, eta = sp.Symbol(r"\tilde{\sigma}", real=True), sp.Symbol(r"\eta", real=True)
    assert plain_name(st) == "sigma_tilde" and plain_name(sp.Symbol("e_1")) == "e1"
    assert plain(st * eta) in ("eta*sigma_tilde", "sigma_tilde*eta")
