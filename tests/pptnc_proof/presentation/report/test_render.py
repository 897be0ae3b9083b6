"""The Jinja2 environment: LaTeX-safe delimiters and escaping by default (pptnc_proof.presentation.report.render)."""

import jinja2
import pytest

from pptnc_proof.presentation.report.latex import LatexSafe
from pptnc_proof.presentation.report.render import finalize_value, latex_environment


def test_values_are_escaped_unless_latex_safe():
    """A printed string is escaped; LatexSafe and numbers are not altered beyond formatting."""
    template = latex_environment().from_string(r"\VAR{a}|\VAR{b}|\VAR{c}|\VAR{d}")
    out = template.render(a="$x_1$ 50%", b=LatexSafe(r"$x_1$"), c=0.021417381, d=None)
    assert out == r"\$x\_\allowbreak{}1\$ 50\%|$x_1$|0.02142|"


def test_block_and_comment_delimiters():
    """\\BLOCK{} runs statements, \\#{} comments vanish, ordinary braces are untouched."""
    template = latex_environment().from_string(r"\#{ note }\BLOCK{for x in xs}\textbf{\VAR{x}}\BLOCK{endfor}")
    assert template.render(xs=["a_b", "c"]) == r"\textbf{a\_\allowbreak{}b}\textbf{c}"


def test_undefined_variable_is_an_error():
    """A misspelt variable raises instead of printing nothing."""
    with pytest.raises(jinja2.UndefinedError):
        latex_environment().from_string(r"\VAR{missing}").render()


def test_finalize_booleans():
    """Booleans print as yes/no."""
    assert finalize_value(True) == "yes" and finalize_value(False) == "no"
