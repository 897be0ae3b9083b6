"""Displayed formulas come from pptnc_proof.theory.theorem's sympy objects (pptnc_proof.presentation.report.formulas)."""

import pytest
import sympy as sp

from pptnc_proof.presentation.report import formulas
from pptnc_proof.presentation.report.formulas import FormulaMismatch, theorem_formulas


def test_formulas_render_and_match_the_theorem():
    """Every displayed formula renders with sympy.latex; the Lambda2 display factors gamma/T_c out."""
    shown = {lhs: expr for lhs, _, expr in theorem_formulas()}
    assert set(shown) == {r"\alpha", r"\beta", r"\gamma", r"\gamma_{required}", r"T_{bound}",
                          r"\Lambda_1", r"\Lambda_2"}
    assert r"\Gamma" in sp.latex(shown[r"\gamma"])
    assert r"\Lambda_{1}" in sp.latex(shown[r"\Lambda_2"])
    assert r"\bar{\Delta}" in sp.latex(shown[r"\Lambda_1"])
    assert r"\bar{\Delta}" not in sp.latex(dict((l, e) for l, _, e in theorem_formulas("sat"))[r"\Lambda_1"])


def test_a_drifted_display_is_detected():
    """The numeric comparison rejects a display that differs from the theorem's expression."""
    x = sp.Symbol("x", positive=True)
    with pytest.raises(FormulaMismatch):
        formulas._checked(2 * x, {}, x + x ** 2, "test")
    assert formulas._checked(2 * x, {}, x + x, "test") == 2 * x
