"""The cells of the report's tables (pptnc_proof.presentation.report.cells)."""

from pptnc_proof.presentation.report import cells


def test_marks_per_state():
    """A check mark for True, a cross for False, a warning sign and an info mark; anything else is an error."""
    import pytest

    assert cells.mark(True) == r"\ok{}" and cells.mark(False) == r"\fail{}"
    assert cells.mark("warning") == r"\warn{}" and cells.mark("info") == r"\textit{i}"
    with pytest.raises((KeyError, ValueError)):
        cells.mark("maybe")


def test_parameter_values_names_as_code_formulas_as_math():
    """A name such as two_link prints as code, a list of numbers with six digits, a plain-text formula as math."""
    assert str(cells._value_text("two_link")) == r"\texttt{two\_\allowbreak{}link}"
    assert str(cells._value_text([0.5, 1.25])) == "0.5, 1.25"
    assert str(cells._value_text("1.25 - 7/5*exp(-t)")).startswith("$")
