"""Escaping of user strings and number formatting (pptnc_proof.presentation.report.latex)."""

import re

import pytest

from hypothesis import given, settings
from hypothesis import strategies as st

from pptnc_proof.presentation.report import latex
from pptnc_proof.presentation.report.latex import LatexSafe, escape_code, escape_latex, format_interval, format_number, format_plain

SPECIALS = "\\{}$%#_&^~"


def _strip_commands(text):
    """Remove every sequence escape_latex may produce (from its own tables), leaving raw characters."""
    text = re.sub(r"\\\(.*?\\\)", "", text)  # math made by the package from non-ASCII characters
    text = re.sub(r"\\texttt\{\[U\+[0-9A-F]{4,6}\]\}", "", text)
    made = sorted(set(latex._ASCII_SPECIAL.values()) | set(latex._UNICODE_TEXT.values()), key=len, reverse=True)
    for sequence in made:
        if "\\" in sequence or "{" in sequence:
            text = text.replace(sequence, "")
    return text


def test_hostile_strings_become_inert():
    """\\input{...}, \\write18, $, %, #, _, {} are replaced by commands that print them."""
    hostile = r"\input{/etc/passwd} \write18{rm -rf /} $x$ 100% #1 a_b {} & ^ ~"
    escaped = escape_latex(hostile)
    assert r"\input" not in escaped and r"\write18" not in escaped
    assert escaped.startswith(r"\textbackslash{}input\{/")
    for char in SPECIALS:
        assert char not in _strip_commands(escaped), char


@settings(max_examples=300, deadline=None)
@given(st.text(alphabet=st.characters(min_codepoint=1, max_codepoint=0x2FFF), max_size=40))
def test_no_raw_special_character_survives(text):
    """For any text, the escaped form contains no unescaped LaTeX special character."""
    escaped = escape_latex(text)
    rest = _strip_commands(escaped)
    for char in "\\$%#&^~_":
        assert char not in rest, (text, escaped)
    assert rest.count("{") == rest.count("}")


def test_latex_safe_passes_through_and_none_is_empty():
    """Package-made LaTeX is not escaped twice; None prints nothing."""
    assert escape_latex(LatexSafe(r"\alpha")) == r"\alpha"
    assert escape_latex(None) == ""


def test_unicode_of_the_spec_is_typeset():
    """Greek letters, combining hats and bars, superscripts become math; unknown characters a code point."""
    assert escape_latex("σ̂") == r"\(\hat{\sigma}\)"
    assert escape_latex("ξ̄1") == r"\(\bar{\xi}\)1"
    assert escape_latex("a²") == r"a\(^{2}\)"
    assert escape_latex("中") == r"\texttt{[U+4E2D]}"
    assert escape_latex("a--b") == r"a-{}-{}b"
    assert escape_code("a-b") == r"a-{}\allowbreak{}b"


def test_format_plain_digits_and_notation():
    """Four significant digits, fixed notation in [1e-3, 1e5), scientific outside, n/a for None."""
    assert format_plain(175.30330827) == "175.3"
    assert format_plain(0.021417381) == "0.02142"
    assert format_plain(0.1) == "0.1"
    assert format_plain(4.0) == "4"
    assert format_plain(1.744999e-06) == "1.745e-06"
    assert format_plain(1.991711e16) == "1.992e+16"
    assert format_plain(-12.34567) == "-12.35"
    assert format_plain(None) == "n/a"
    assert format_plain(float("inf")) == "inf"


def test_format_number_has_no_ligature_dash():
    """Minus signs are written -{} inside a box so TeX neither ligates nor breaks them."""
    assert format_number(-12.34567) == r"\mbox{-{}12.35}"
    assert format_number(1.5e-7) == r"\mbox{1.500e-{}07}"
    assert format_number(3.25) == "3.25"
    assert format_interval(1.0, 2.0) == "[1, 2]"


@pytest.mark.parametrize("text, expected", [
    ("input gain b != 1", r"input gain $b \ne  1$"),
    ("loop gain s*k1 = 876.5", r"loop gain $s\,k_{1} = 876.5$"),
    ("beta = 2 r2 - 4.5 rho^(4/3) r2", r"$\beta = 2 r_{2} - 4.5 \rho^{4/3} r_{2}$"),
    ("sigma = ||W*||^2 and delta", r"$\sigma = \|W^{*}\|^{2}$ and delta"),
    ("references q_d (nominal", r"references $q_{d}$ (nominal"),
    ("converged at h = 0.005 s, checked", r"converged at $h = 0.005$ s, checked"),
    ("|e1| ≤ sqrt(2V) here", r"$|e_{1}| \le  \sqrt{2V}$ here"),
    ("d = −M_ii⁻¹ τ_di, which", r"$d = -M_{ii}^{-1} \tau_{di}$, which"),
])
def test_prose_latex_typesets_plain_text_formulas(text, expected):
    """Formulas written in program syntax become math; the words around them stay text."""
    from pptnc_proof.presentation.report.latex import prose_latex

    assert prose_latex(text) == expected


def test_prose_latex_leaves_names_files_and_hostile_text_alone():
    """Codes, file names and words stay text; TeX commands and specials are escaped, never entered into math."""
    from pptnc_proof.presentation.report.latex import escape_latex, prose_latex

    for text in ("settling-bound-exceeds-Tc", "paper_2dof.toml", "Theorem 1's bound", "and/or the (24)"):
        assert prose_latex(text) == escape_latex(text), text
    hostile = prose_latex(r"\input{/etc/passwd} $x^2$ 100% #1 ~ & k_min >= 1 } ^{")
    assert r"\input" not in hostile.replace(r"\textbackslash{}input", "")
    assert "$k_{\\min} \\ge  1$" in hostile and r"\$x" in hostile and r"\%" in hostile and r"\#" in hostile
    math = re.findall(r"(?<!\\)\$(.*?)(?<!\\)\$", hostile)
    assert all("\\input" not in m and "%" not in m and "#" not in m for m in math)


def test_a_formula_tex_would_reject_stays_text():
    """A converted formula with a double superscript or subscript is printed as escaped text, not as math
    (it would stop the PDF build); a nested one is math."""
    from pptnc_proof.presentation.report.latex import _double_script, prose_latex

    assert _double_script(r"A^{\mathrm{wB}}^{1-w}") and _double_script(r"V_{1}_\mathrm{dot}")
    assert not _double_script(r"x^{a^{b}}") and not _double_script(r"x^{2}_{1}")
    assert str(prose_latex("V1-dot")) == r"$\dot{V_{1}}$"
