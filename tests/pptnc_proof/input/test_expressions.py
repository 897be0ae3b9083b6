"""Tests of the safe expression parser (no eval, whitelisted grammar)."""

import math

import pytest
import sympy

from pptnc_proof.errors import InputError
from pptnc_proof.input.expressions import parse_time_expression, time_symbol


def test_paper_reference_parses_to_the_right_function():
    """The Sect. 4.1 reference parses and evaluates like the formula it spells."""
    expr = parse_time_expression("1.25 - 7/5*exp(-t) + 7/20*exp(-4*t)")
    value = float(expr.subs(time_symbol(), 0.3))
    assert value == pytest.approx(1.25 - 1.4 * math.exp(-0.3) + 0.35 * math.exp(-1.2), rel=1e-14)


def test_caret_is_power_and_constants_are_known():
    """``^`` means power, and pi and E are the constants."""
    expr = parse_time_expression("pi*t^2 + E")
    assert sympy.simplify(expr - (sympy.pi * time_symbol() ** 2 + sympy.E)) == 0


@pytest.mark.parametrize("text", [
    "__import__('os').system('true')",
    "t.__class__",
    "open('/etc/passwd')",
    "[t for t in range(3)]",
    "lambda: 1",
    "x + t",
    "sin(t, 1)**",
    "exp(t)(1)",
])
def test_hostile_or_invalid_expressions_are_rejected(text):
    """Attribute access, unknown names/functions, comprehensions and syntax
    errors raise InputError instead of being evaluated."""
    with pytest.raises(InputError):
        parse_time_expression(text, "[reference] q_d")


def test_non_finite_numbers_are_rejected():
    """A NaN or inf constant is an input error, not a silent NaN."""
    with pytest.raises(InputError):
        parse_time_expression(float("nan"))
    with pytest.raises(InputError):
        parse_time_expression("1e999*t")
