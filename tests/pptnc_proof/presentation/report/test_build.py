"""Safe PDF builds with latexmk (pptnc_proof.presentation.report.build)."""

from pptnc_proof.presentation.report import build
from pptnc_proof.presentation.report.build import LATEXMK_ARGS, build_pdf, latexmk_command

from .conftest import needs_tex


def test_command_line_is_safe():
    """latexmk runs non-interactively, halts on errors, without shell escape and without rc files."""
    command = latexmk_command("report.tex")
    for flag in ("-pdf", "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape", "-norc"):
        assert flag in command
    assert command[-1] == "report.tex" and tuple(command[1:-1]) == LATEXMK_ARGS


def test_missing_tex_is_not_an_error(tmp_path, monkeypatch):
    """Without latexmk the build reports tex_missing with the install hint and runs nothing."""
    tex = tmp_path / "r.tex"
    tex.write_text("\\documentclass{article}\\begin{document}x\\end{document}\n")
    monkeypatch.setattr(build.shutil, "which", lambda name: None)
    result = build_pdf(tex)
    assert result.tex_missing and not result.ok and result.pdf is None
    assert "apt-get install latexmk" in result.log_tail
    assert not (tmp_path / "r.pdf").exists()


@needs_tex
def test_shell_escape_and_absolute_input_are_refused(tmp_path):
    """A document that tries \\write18 and \\input of an absolute path neither runs a command nor reads it."""
    tex = tmp_path / "evil.tex"
    tex.write_text("\\documentclass{article}\\begin{document}"
                   "\\immediate\\write18{touch pwned.txt}\\input{/etc/hostname}\\end{document}\n")
    result = build_pdf(tex, timeout=120)
    assert not result.ok
    assert not (tmp_path / "pwned.txt").exists()
    assert "openin_any" in (tmp_path / "evil.log").read_text(errors="replace") or "not found" in result.log_tail
