"""Compile a report's ``.tex`` into a PDF with latexmk, safely.

latexmk runs ``pdflatex`` in the output directory with
``-pdf -interaction=nonstopmode -halt-on-error -no-shell-escape``, ``-norc``
(no latexmkrc from the output directory is read) and kpathsea's paranoid file
access (``openin_any=p``, ``openout_any=p``: no absolute paths, no parent
directories), under a timeout. The text that reaches LaTeX is escaped anyway
(:mod:`pptnc_proof.presentation.report.latex`); these are a second line of defence.

When latexmk or pdflatex is not installed, nothing fails: the ``.tex`` stays,
and :data:`INSTALL_HINT` says how to install TeX.
"""

import os
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

__all__ = ["INSTALL_HINT", "LATEXMK_ARGS", "AUX_SUFFIXES", "BuildResult", "tex_available", "latexmk_command",
           "build_pdf"]

#: How to get TeX on Debian/Ubuntu (the packages the report template needs).
INSTALL_HINT = ("TeX is not installed, so only the .tex was written. To build the PDF, install "
                "TeX (Debian/Ubuntu: `apt-get install latexmk texlive-latex-base "
                "texlive-latex-recommended texlive-latex-extra texlive-fonts-recommended lmodern "
                "poppler-utils`) and run the same command again.")

#: latexmk options: PDF via pdflatex, never interactive, stop at the first error, no shell escape.
LATEXMK_ARGS = ("-norc", "-pdf", "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape")


#: Build products removed after a successful build (the ``.log`` stays when the build fails).
AUX_SUFFIXES = (".aux", ".fls", ".fdb_latexmk", ".out", ".log", ".toc")


@dataclass(frozen=True)
class BuildResult:
    """The outcome of one PDF build.

    Attributes
    ----------
    ok : bool
        Whether the PDF was produced.
    pdf : pathlib.Path or None
        The PDF, when produced.
    tex_missing : bool
        True when latexmk/pdflatex are not installed (then ``ok`` is False and
        nothing was run).
    log_tail : str
        The last lines of latexmk's output (for error messages).
    """

    ok: bool
    pdf: Path | None
    tex_missing: bool
    log_tail: str


def tex_available():
    """Whether latexmk and pdflatex are on the PATH.

    Returns
    -------
    bool
    """
    return shutil.which("latexmk") is not None and shutil.which("pdflatex") is not None


def latexmk_command(tex_name):
    """The latexmk command line for a ``.tex`` file in the current directory.

    Parameters
    ----------
    tex_name : str
        The file's base name (a safe name chosen by the report, not user text).

    Returns
    -------
    list of str
    """
    return ["latexmk", *LATEXMK_ARGS, tex_name]


def _tail(text, lines=25):
    """The last ``lines`` lines of ``text``."""
    return "\n".join(text.splitlines()[-lines:])


def _remove_aux(tex_path):
    """Delete the auxiliary files of a successful build."""
    for suffix in AUX_SUFFIXES:
        tex_path.with_suffix(suffix).unlink(missing_ok=True)


def build_pdf(tex_path, timeout=180.0):
    """Compile ``tex_path`` into a PDF beside it.

    Parameters
    ----------
    tex_path : str or pathlib.Path
        The ``.tex`` file; its directory is the working directory of latexmk.
    timeout : float, optional
        Seconds before latexmk is stopped (the build then counts as failed).

    Returns
    -------
    BuildResult
        On success the auxiliary files (:data:`AUX_SUFFIXES`) are removed.
    """
    tex_path = Path(tex_path).resolve()
    if not tex_available():
        return BuildResult(ok=False, pdf=None, tex_missing=True, log_tail=INSTALL_HINT)
    env = dict(os.environ, openin_any="p", openout_any="p")
    try:
        done = subprocess.run(latexmk_command(tex_path.name), cwd=tex_path.parent, env=env,
                              capture_output=True, text=True, timeout=timeout, check=False,
                              stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return BuildResult(ok=False, pdf=None, tex_missing=False,
                           log_tail=f"latexmk did not finish within {timeout:g} s")
    pdf = tex_path.with_suffix(".pdf")
    ok = done.returncode == 0 and pdf.exists()
    if ok:
        _remove_aux(tex_path)
    return BuildResult(ok=ok, pdf=pdf if ok else None, tex_missing=False,
                       log_tail=_tail(done.stdout + done.stderr))
