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
    assert "apt-get update && apt-get install -y latexmk" in result.log_tail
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


SIMPLE = "\\documentclass{article}\\begin{document}Hello, reproducible world.\\end{document}\n"


@needs_tex
def test_identical_sources_give_identical_pdf_bytes(tmp_path):
    """The same .tex built twice with the same epoch gives byte-identical PDFs (dates and trailer ID fixed);
    another epoch gives other bytes (the epoch really sets them)."""
    tex = tmp_path / "r.tex"
    tex.write_text(SIMPLE)
    first = build_pdf(tex, timeout=120, epoch=1_700_000_000).pdf.read_bytes()
    second = build_pdf(tex, timeout=120, epoch=1_700_000_000).pdf.read_bytes()
    assert first == second
    assert build_pdf(tex, timeout=120, epoch=1_600_000_000).pdf.read_bytes() != first
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.pdf", "r.tex"]  # no scratch folder, no aux files


@needs_tex
def test_failed_build_keeps_the_previous_pdf_and_leaves_no_empty_one(tmp_path):
    """A build that fails leaves the previous complete PDF untouched (never a 0-byte one) and keeps the log."""
    tex = tmp_path / "r.tex"
    tex.write_text(SIMPLE)
    good = build_pdf(tex, timeout=120, epoch=1).pdf.read_bytes()
    tex.write_text("\\documentclass{article}\\begin{document}\\undefinedmacro\\end{document}\n")
    failed = build_pdf(tex, timeout=120, epoch=1)
    assert not failed.ok and (tmp_path / "r.pdf").read_bytes() == good
    assert (tmp_path / "r.log").exists() and not (tmp_path / "r.build").exists()
    fresh = tmp_path / "new.tex"
    fresh.write_text(tex.read_text())
    assert not build_pdf(fresh, timeout=120).ok and not (tmp_path / "new.pdf").exists()


@needs_tex
def test_log_with_split_multibyte_characters_is_decoded(tmp_path):
    """TeX breaks long log lines inside UTF-8 characters; the build output is decoded with replacement, the
    PDF is built and no UnicodeDecodeError escapes."""
    tex = tmp_path / "u.tex"
    line = "é" * 400
    tex.write_text("\\documentclass{article}\\usepackage[utf8]{inputenc}\\usepackage[T1]{fontenc}"
                   f"\\begin{{document}}\\typeout{{{line}}}\\message{{{line}}}{line}\\end{{document}}\n",
                   encoding="utf-8")
    result = build_pdf(tex, timeout=120)
    assert result.ok and result.pdf.stat().st_size > 0
