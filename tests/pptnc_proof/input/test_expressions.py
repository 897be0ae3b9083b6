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


# ------------------------------------------------------------ bounds, piecewise functions, run checks

import time

import numpy as np

from pptnc_proof.input.expressions import MAX_LENGTH, PIECEWISE_NOTE, check_over_run, parse_expression
from pptnc_proof.input.reference import Reference, reference_expressions

WHERE = "[reference] q_d[0]"


@pytest.mark.parametrize("text, message", [
    ("10**10**10", "overflows"),
    ("t" + "+1" * 700, "too large"),
    ("-" * 1500 + "t", "too large"),
    ("sin(" * 100 + "t" + ")" * 100, "nesting deeper"),
    ("sin(t, t)", "takes exactly one argument, got 2"),
    ("sin()", "takes exactly one argument, got 0"),
    ("1/0", "division by zero"),
    ("t/(2-2)", "division by zero"),
    ("0**-1", "division by zero"),
    ("(-8)**(1/3)", "negative number to a fractional power"),
    ("exp(1000)", "undefined or overflows"),
    ("9" * 1500, "too large"),
    ("t" * (MAX_LENGTH + 1), "longer than"),
])
def test_hostile_expressions_fail_fast_with_the_key(text, message):
    """Each is an InputError naming the key, within a fraction of a second (no hang, no RecursionError)."""
    start = time.process_time()
    with pytest.raises(InputError, match=message) as caught:
        check_over_run(parse_expression(text, WHERE), 10.0, 0.005)
    assert time.process_time() - start < 2.0  # a hang guard in CPU seconds (load-independent); typically a few ms
    assert caught.value.message.startswith(WHERE) and len(caught.value.message) < 400


@pytest.mark.parametrize("text, when, what", [
    ("asin(2 + t)", "t = 0 s", "undefined"),
    ("asin(t/2 - 0.5)", "t = 3 s", "first derivative"),
    ("exp(exp(exp(t)))", "t = 1.88", "infinite first derivative"),
    ("sqrt(t)", "t = 0 s", "first derivative"),
    ("tan(t)", "t = 1.57", "pole"),
    ("1/(t - 3)", "t = 3 s", "undefined or overflows"),
    ("1/(t - 3.0001)", "t = 3..3.0025 s", "pole"),
    ("log(2 + sin(t)) / (t - 7.2001)", "t = 7.2", "pole"),
])
def test_domain_errors_and_poles_name_the_first_failing_time(text, when, what):
    """Domain errors, overflows and poles inside the run name the expression and the time."""
    with pytest.raises(InputError) as caught:
        check_over_run(parse_expression(text, WHERE), 10.0, 0.005)
    assert what in caught.value.message and when in caught.value.message and repr(text) in caught.value.message


@pytest.mark.parametrize("text, duration", [("tan(t)", 1.5), ("1/(t - 3)", 2.9), ("asin(t/2 - 0.5)", 2.9),
                                            ("log(t + 1)", 10.0), ("sqrt(t + 1)", 10.0)])
def test_the_same_expressions_pass_where_they_are_defined(text, duration):
    """Teeth: the same functions over a run that avoids their poles and domain edges are accepted."""
    chain = check_over_run(parse_expression(text, WHERE), duration, 0.005)
    assert len(chain) == 3


def test_piecewise_functions_evaluate_and_say_how_they_are_differentiated():
    """Heaviside, sign and abs (on the allowed list) give numbers, with derivatives 0 / sign away from the
    jumps; the reference says it dropped the impulses; a smooth reference says nothing."""
    reference = Reference(reference_expressions(["Heaviside(t - 5) + abs(t - 1) + sign(t - 2)"], 1,
                                                "[reference] q_d"))
    sample = reference.sample(np.array([0.0, 1.5, 6.0]))
    np.testing.assert_allclose(sample.q_d[:, 0], [0.0, -0.5, 7.0])
    np.testing.assert_allclose(sample.dq_d[:, 0], [-1.0, 1.0, 1.0])
    np.testing.assert_allclose(sample.ddq_d[:, 0], [0.0, 0.0, 0.0])
    assert len(reference.notes) == 1 and PIECEWISE_NOTE in reference.notes[0]
    smooth = Reference(reference_expressions(["sin(t)"], 1, "[reference] q_d"))
    assert smooth.notes == ()
    tree = parse_expression("abs(t - 1)", WHERE).derivative()
    np.testing.assert_allclose(tree(np.array([0.0, 2.0])), [-1.0, 1.0])
    assert PIECEWISE_NOTE in tree.notes


def _random_expression(rng, depth=0):
    """A random well-conditioned expression in t (sums of products of smooth functions)."""
    leaf = lambda: rng.choice(["t", f"{rng.uniform(-2, 2):.3f}", "pi", "E", f"({rng.integers(1, 9)}/7)"])
    if depth >= 3 or rng.random() < 0.25:
        return leaf()
    inner = _random_expression(rng, depth + 1)
    kind = rng.integers(0, 9)
    if kind == 0:
        return f"({inner} + {_random_expression(rng, depth + 1)})"
    if kind == 1:
        return f"({inner} - {_random_expression(rng, depth + 1)})"
    if kind == 2:
        return f"({inner})*({_random_expression(rng, depth + 1)})"
    if kind == 3:
        return f"({inner})/(2 + sin({_random_expression(rng, depth + 1)}))"
    if kind == 4:
        return f"({inner})**{rng.integers(2, 4)}"
    if kind == 5:
        return f"{rng.choice(['sin', 'cos', 'tanh', 'atan'])}({inner})"
    if kind == 6:
        return f"exp(sin({inner}))"
    if kind == 7:
        return f"sqrt(1 + ({inner})**2)"
    return f"log(3 + cos({inner}))"


def test_checker_fast_path_agrees_with_sympy_to_1e_12():
    """The parsed tree's values and first two derivatives (the checker's path, no sympy) equal sympy's exact
    derivatives, lambdified, to 1e-12 relative on 60 random expressions x 400 times (24 000 points per order)."""
    import sympy

    rng = np.random.default_rng(7)
    times = np.linspace(0.0, 5.0, 400)
    t = time_symbol()
    compared = 0
    for _ in range(60):
        text = _random_expression(rng)
        parsed = parse_expression(text, WHERE)
        exact = parsed.to_sympy()
        mine = parsed
        for order in range(3):
            reference = np.broadcast_to(sympy.lambdify(t, sympy.diff(exact, t, order), "numpy")(times), times.shape)
            scale = max(float(np.max(np.abs(reference))), 1e-300)
            np.testing.assert_allclose(mine(times), reference, rtol=1e-12, atol=1e-12 * scale, err_msg=text)
            compared += times.size
            mine = mine.derivative()
    assert compared >= 3 * 24_000


def test_cli_duration_override_rechecks_the_run(tmp_path):
    """A reference valid over the file's run but with a pole inside a longer --duration is refused then."""
    from pptnc_proof.input.params import load_scenario
    from pptnc_proof.input.scenarios import EXAMPLES_DIR

    text = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()
    text = "\n".join('q_d = "tan(t)"' if line.startswith("q_d =") else line for line in text.splitlines())
    text = text.replace("duration = 10.0", "duration = 1.5")
    path = tmp_path / "tan.toml"
    path.write_text(text + "\n")
    scenario = load_scenario(path).with_simulation(duration=1.5)
    with pytest.raises(InputError, match="pole"):
        scenario.with_simulation(duration=3.0)
