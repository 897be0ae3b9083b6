"""The sampled-loop rule: its constants re-derived from the law, its solutions both ways, and one home for it."""

import io
import re
import tokenize
from pathlib import Path

import numpy as np
import pytest

from pptnc_proof.analysis.checker import sampled_loops as rule

PACKAGE = Path(rule.__file__).resolve().parents[2]


def test_peak_slope_is_the_largest_slope_of_the_smoothed_root_term():
    """1.09 rounds down max_y d/dy(√y tanh y^{3/2}) = 1.0909…: the generated law's e1 loop (cubic off) has the
    peak slope 1.0909 (s k)^{4/3}/l^{1/3} at asymmetric s, k, l — so the rule is on the safe side by 0.09 %."""
    from pptnc_proof.dynamics import law_generated as law

    for s, k, l in ((1.0, 1.0, 1.0), (43.8, 2.7, 0.013), (3.1, 0.4, 0.2)):
        scale = (s * k) ** (4 / 3) / l ** (1 / 3)
        x = np.linspace(1e-9, 4.0, 400001) * (l / (s * k)) ** (2 / 3)
        u = law.loop_u_e1_array(x, s, k, 0.0, l)
        peak = float(np.max(np.diff(u) / np.diff(x))) / scale
        assert peak == pytest.approx(1.09095, rel=2e-5)
        assert rule.PEAK_SLOPE <= peak < rule.PEAK_SLOPE * 1.001


def test_the_linear_slope_of_the_s2_loop_is_the_laws():
    """S2_LINEAR_SLOPE is the coefficient of s2 in ξ̄2 (37) at σ̂ = η = 0 without the root and cubic terms; the
    cubic slope factor is d/dx (x³/2)."""
    import sympy as sp

    from pptnc_proof.theory.law import law

    L = law()
    S = L.symbols
    s2 = sp.Symbol("s2", real=True)
    bar = L.xi2_bar(s2, 0, S.psi2, 0).xreplace({S.k2: 0, S.c2: 0})
    assert sp.diff(bar, s2) == sp.Rational(3, 2) == sp.nsimplify(rule.S2_LINEAR_SLOPE)
    x = sp.Symbol("x")
    assert sp.diff(x ** 3 / 2, x) / x ** 2 == sp.nsimplify(rule.CUBIC_SLOPE)
    assert rule.E1_GAIN_TARGET < rule.S2_GAIN_TARGET < rule.LOOP_GAIN_LIMIT == 2.0


def test_gain_for_target_both_ways():
    """The k the rule gives puts the peak gain exactly at the target; 1 % more k exceeds it; an input gain so
    large that the linear term alone passes the target leaves no k (0)."""
    h, s, l2 = 0.005, 43.8, 0.021
    k1 = rule.gain_for_target(h, s, 0.013)
    assert rule.peak_loop_gain(h, s, k1, 0.013) == pytest.approx(rule.E1_GAIN_TARGET, rel=1e-12)
    assert rule.peak_loop_gain(h, s, 1.01 * k1, 0.013) > rule.E1_GAIN_TARGET
    b = np.array([0.1, 2.0, 250.0])
    k2 = rule.gain_for_target(h, s, l2, rule.S2_GAIN_TARGET, b, rule.S2_LINEAR_SLOPE)
    assert k2[2] == 0.0 and k2[0] > k2[1] > 0
    np.testing.assert_allclose(rule.peak_loop_gain(h, s, k2[:2], l2, b[:2], rule.S2_LINEAR_SLOPE),
                               rule.S2_GAIN_TARGET, rtol=1e-12)
    l1 = rule.smoothing_for_target(h, s, 5.0)
    assert rule.peak_loop_gain(h, s, 5.0, l1) == pytest.approx(rule.E1_GAIN_TARGET, rel=1e-12)


def test_c2_cap_puts_the_cubic_slope_at_the_target():
    """At c2 = cap, the cubic's slope h b (3/2) s c2 x² at the amplitude where (s c2/2) x³ = τ_max is the s2
    target; the cap falls with the input gain."""
    h, s, b, tau = 0.005, 43.8, np.array([0.2, 0.9]), np.array([300.0, 69.0])
    c2 = rule.c2_cap(h, s, b, tau)
    x = (2 * tau / (s * c2)) ** (1 / 3)
    np.testing.assert_allclose(h * b * 1.5 * s * c2 * x ** 2, rule.S2_GAIN_TARGET, rtol=1e-12)
    assert rule.c2_cap(h, s, 2 * b, tau)[0] < c2[0]


def _tokens(source):
    """Space-separated code tokens of ``source``: comments and strings left out, f-strings' expressions kept."""
    out = []
    try:
        for tok in tokenize.generate_tokens(io.StringIO(source).readline):
            if tok.type == tokenize.STRING:
                if re.match(r"[rRbB]?[fF]", tok.string):
                    out += [_tokens(expr) for expr in re.findall(r"\{([^{}]*)\}", tok.string)]
            elif tok.type not in (tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE):
                out.append(tok.string)
    except (tokenize.TokenError, SyntaxError, IndentationError):  # an f-string field with a format spec
        return " ".join(out + [source])
    return " ".join(out)


def _code(path):
    """The source of ``path`` without comments and strings (:func:`_tokens`)."""
    return _tokens(path.read_text())


def test_each_rule_constant_has_one_home():
    """Grep of the package's code (comments and strings aside): the sampled-loop numbers 1.09, 1.4, 1.5 (and the
    limit 2.0) of the analysis stage live in :mod:`sampled_loops` only; the α floor r1/2^{3/4} and the ρ limit
    (2/3)^{3/2} are written nowhere outside the theory's constants (one sympy definition each, with
    :func:`~pptnc_proof.theory.theorem.alpha_keeping_k_min` and :func:`~pptnc_proof.theory.theorem.rho_max`)."""
    home = Path(rule.__file__).resolve()
    generated = {PACKAGE / "theory" / "constants_numeric.py", PACKAGE / "dynamics" / "law_generated.py",
                 PACKAGE / "dynamics" / "kernel.py"}
    rho_limit = [r"\( 2(\.0)? / 3(\.0)? \) \*\* 1\.5", r"Rational \( 8 , 27 \)",
                 r"\b0\.544\d*", r"\( 4 / 9 \) \*\* 0\.75"]
    alpha_floor = [r"2 \*\* 0\.75", r"2 \*\* \( 3 / 4 \)", r"2\.0 \*\* 0\.75"]
    counts = {"1.09": 0}
    for path in sorted(PACKAGE.rglob("*.py")):
        text = path.read_text()
        if path in generated or not any(mark in text for mark in ("1.09", "1.4", "1.5", "0.75", "27", "/ 3", "/ 4", "0.544")):
            continue  # none of the numbers can occur (a cheap filter before tokenizing)
        code = _tokens(text)
        counts["1.09"] += len(re.findall(r"(?<![\d.])1\.09(?!\d)", code))
        if path.parent.name in ("checker", "analysis") and path != home:
            assert not re.search(r"(?<![\d.])1\.(09|4|5)(?!\d)", code), path.name
        for pattern in rho_limit + alpha_floor:
            assert not re.search(pattern, code), (path.relative_to(PACKAGE), pattern)
    assert counts["1.09"] == 1
    defs = [p for p in PACKAGE.rglob("*.py") if p not in generated and re.search(r"^def rho_max\(", p.read_text(), re.M)]
    assert [p.relative_to(PACKAGE).as_posix() for p in defs] == ["theory/theorem.py"]
