"""Hostile user strings reach the .tex only escaped, and the PDF prints them literally."""

import pytest

from pptnc_proof.input.params import load_scenario
from pptnc_proof.presentation.report import render_report
from pptnc_proof.presentation.report.build import build_pdf
from pptnc_proof.presentation.report.latex import escape_latex
from pptnc_proof.output import safe_stem
from pptnc_proof.presentation.report.cache import write_text
from pptnc_proof.input.scenarios import EXAMPLES_DIR

from .conftest import needs_tex, pdf_text

HOSTILE_NAME = r"\input{/etc/passwd} $ % # _ {} \write18{touch pwned.txt} & ^ ~"
HOSTILE_FILE = "evil$%#_{}.toml"
HOSTILE_COMMENT = r"\input{/etc/passwd} \write18{touch pwned2.txt} 100% $x$"


def _hostile_scenario(tmp_path):
    """The paper's two-joint file with a hostile name, description, file name and expression comment."""
    text = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()
    lines = []
    for line in text.splitlines():
        if line.startswith("name ="):
            line = f"name = '{HOSTILE_NAME}'"
        elif line.startswith("description ="):
            line = f"description = 'desc {HOSTILE_NAME}'"
        elif line.startswith("q_d ="):
            line = f"q_d = '1.25 - 7/5*exp(-t) + 7/20*exp(-4*t) # {HOSTILE_COMMENT}'"
        lines.append(line)
    path = tmp_path / HOSTILE_FILE
    path.write_text("\n".join(lines) + "\n")
    return load_scenario(path)


def test_tex_contains_user_strings_only_escaped(tmp_path, variant_factory, obligations):
    """Scenario name, file name and expression appear escaped; no raw \\input, \\write18 or specials."""
    scenario = _hostile_scenario(tmp_path)
    assert scenario.name == HOSTILE_NAME
    tex = render_report([variant_factory(scenario)], obligations)
    for raw in (r"\input{/etc/passwd}", r"\write18", "$ % #", "{/etc/passwd}", HOSTILE_FILE):
        assert raw not in tex, raw
    assert escape_latex(HOSTILE_NAME) in tex
    assert escape_latex(HOSTILE_FILE) in tex
    assert escape_latex(HOSTILE_COMMENT) in tex


@pytest.mark.slow
@needs_tex
def test_pdf_builds_and_shows_them_literally(tmp_path, variant_factory, obligations):
    """The PDF compiles, shows the hostile strings as text, and no command was executed."""
    scenario = _hostile_scenario(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    tex = write_text(out / f"{safe_stem(scenario.name)}.tex", render_report([variant_factory(scenario)], obligations))
    result = build_pdf(tex, timeout=180)
    assert result.ok, result.log_tail
    text = pdf_text(result.pdf)
    for literal in (HOSTILE_NAME, HOSTILE_FILE, HOSTILE_COMMENT):
        assert "".join(literal.split()) in text, literal
    assert not list(tmp_path.rglob("pwned*"))
