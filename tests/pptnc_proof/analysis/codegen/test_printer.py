"""pptnc_proof.analysis.codegen.printer: C99 printed from the sympy law, and constants read off it."""

import numpy as np
import pytest
import sympy as sp

from pptnc_proof.analysis.codegen import printer
from pptnc_proof.analysis.codegen.printer import (law_functions, monitor_functions, plain_symbols, print_block,
                                                  solve_constants)
from pptnc_proof.dynamics.law_generated import kappa_coefficients, sigma_leak
from pptnc_proof.theory.law import PPTNCLaw


def test_plain_symbols_keep_the_assumptions_and_take_c_names():
    """Every law symbol gets its field name as a C identifier and keeps real/positive/nonnegative."""
    symbols, mapping = plain_symbols()
    for standard, plain in mapping.items():
        assert plain.name.isidentifier()
        assert standard.assumptions0 == plain.assumptions0
    assert symbols.psi2.is_nonnegative and symbols.k1.is_positive and symbols.e1.is_real


def test_print_block_shares_subexpressions_and_expands_small_powers():
    """A repeated subexpression becomes one temporary; x**3 is printed as a product; names are reported."""
    x, y = sp.symbols("x y", real=True)
    text, used = print_block({"*a": sp.tanh(x + y) * (x + y) ** 3, "*b": sp.tanh(x + y)})
    assert text.count("tanh(") == 1
    assert "pow(" not in text and "*" in text
    assert used == {"x", "y"}


def test_the_printed_law_is_c_without_latex_and_declares_only_what_it_reads():
    """No LaTeX symbol leaks into the C text; each function declares the parameters it uses (and no others)."""
    for variant in (("g", False), ("sat", False), ("g", True)):
        functions = law_functions(*variant) + monitor_functions(variant[1])
        for function in functions:
            assert "\\" not in function.text and "{" in function.text
            for line in function.text.splitlines():
                if line.strip().startswith("const double") and "= P_" in line:
                    name = line.split()[2]
                    body = function.text.split(line, 1)[1]
                    assert name in body.replace(f"const double {name}", "")
    sat = "\n".join(f.text for f in law_functions("sat", False))
    assert "fmin(" in sat and "fmax(" in sat
    nonsingular = "\n".join(f.text for f in law_functions("g", True))
    assert "s0" in nonsingular and "pow(" in nonsingular


def test_a_negative_fractional_power_is_a_division_as_in_the_kernels_printed_law():
    """k/(x² + s0²)^(1/4) is printed as a division by pow(.., 1/4) (one rounding less than k*pow(.., -1/4))."""
    x, s0, k = sp.symbols("x s0 k", real=True)
    text, _ = print_block({"*y": 2 * k / (x ** 2 + s0 ** 2) ** sp.Rational(1, 4), "*z": x / (x + s0)})
    assert "2*k/pow(" in text and ", 1.0/4.0)" in text and "-1.0/4.0" not in text
    assert "*z = x/(s0 + x);" in text
    nonsingular = "\n".join(f.text for f in law_functions("g", True))
    assert "/pow(" in nonsingular and "-1.0/4.0" not in nonsingular


def test_an_unknown_symbol_is_refused():
    """A block reading a symbol that is neither an input nor a parameter cannot be printed."""
    with pytest.raises(ValueError, match="unprinted"):
        printer._declarations({"mystery"}, ("x",))


@pytest.mark.parametrize("h, s, k2, c2, r1, r2, lam", [(0.005, 0.93, 5.0, 0.2, 0.1, 0.3, 0.7),
                                                       (0.001, 2.4, 17.0, 1.7, 0.4, 2.0, 0.1)])
def test_solve_constants_equal_the_kernels_to_an_ulp(h, s, k2, c2, r1, r2, lam):
    """lin, six of (34) and A, B of (30) read off the sympy law equal the kernel's h c_½, h c3, h c3', 1 + h c1'."""
    got = solve_constants(dict(s=s, k2=k2, c2=c2, r1=r1, r2=r2, lam=lam), h)
    c_half, c3 = kappa_coefficients(s, k2, c2)
    leak_lin, leak_cub = sigma_leak(s, r1, r2, lam)
    np.testing.assert_allclose([got["lin"], got["six"], got["sigma_A"], got["sigma_B"]],
                               [h * c_half, h * c3, h * leak_cub, 1.0 + h * leak_lin], rtol=4.5e-16, atol=0)


def test_solve_constants_refuse_a_law_of_another_form(monkeypatch):
    """A compensator decay that is not lin*u + six*u^6 in u = sqrt|eta| is not what the C solver solves."""

    class Linear(PPTNCLaw):
        def kappa_eta(self, eta):
            return self.symbols.s * self.symbols.k2 * eta

    monkeypatch.setattr(printer, "law", lambda *args: Linear())
    with pytest.raises(ValueError, match="kappa_eta"):
        solve_constants(dict(s=1.0, k2=1.0, c2=1.0, r1=0.1, r2=0.1, lam=0.1), 0.005)
