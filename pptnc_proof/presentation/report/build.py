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

__all__ = ["INSTALL_HINT", "LATEXMK_ARGS", "BuildResult", "tex_available", "latexmk_command",
           "source_date_epoch", "build_pdf"]

#: How to get TeX on Debian/Ubuntu (the packages the report template needs).
INSTALL_HINT = ("TeX is not installed, so only the .tex was written. To build the PDF, install "
                "TeX (Debian/Ubuntu: `apt-get update && apt-get install -y latexmk texlive-latex-base "
                "texlive-latex-recommended texlive-latex-extra texlive-fonts-recommended lmodern "
                "poppler-utils`) and run the same command again.")

#: latexmk options: PDF via pdflatex, never interactive, stop at the first error, no shell escape.
LATEXMK_ARGS = ("-norc", "-pdf", "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape")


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


def latexmk_command(tex_name, outdir=None):
    """The latexmk command line for a ``.tex`` file in the current directory.

    Parameters
    ----------
    tex_name : str
        The file's base name (a safe name chosen by the report, not user text).
    outdir : str, optional
        A relative scratch folder for every file latexmk writes.

    Returns
    -------
    list of str
    """
    extra = [f"-outdir={outdir}"] if outdir else []
    return ["latexmk", *LATEXMK_ARGS, *extra, tex_name]


def _tail(text, lines=25):
    """The last ``lines`` lines of ``text``."""
    return "\n".join(text.splitlines()[-lines:])


def _decode(data):
    """TeX's output as text: UTF-8 where it is, replacement characters where a line break split a character."""
    return (data or b"").decode("utf-8", errors="replace")


def source_date_epoch(dates):
    """``SOURCE_DATE_EPOCH`` for a build: the newest of the results' dates, as Unix seconds.

    A report whose results are unchanged (reused from the cache) is thereby
    built with the same time stamps, so its PDF is byte-identical.
    ``SOURCE_DATE_EPOCH`` already in the environment wins.

    Parameters
    ----------
    dates : iterable of str
        Provenance dates (``"%Y-%m-%d %H:%M UTC"``); unparsable ones are ignored.

    Returns
    -------
    int or None
        None when no date parses and the environment sets none.
    """
    import datetime

    if os.environ.get("SOURCE_DATE_EPOCH", "").isdigit():
        return int(os.environ["SOURCE_DATE_EPOCH"])
    epochs = []
    for text in dates:
        try:
            when = datetime.datetime.strptime(str(text), "%Y-%m-%d %H:%M UTC")
        except ValueError:
            continue
        epochs.append(int(when.replace(tzinfo=datetime.timezone.utc).timestamp()))
    return max(epochs) if epochs else None


def build_pdf(tex_path, timeout=180.0, epoch=None):
    """Compile ``tex_path`` into a PDF beside it, atomically and reproducibly.

    latexmk writes into a scratch folder ``<stem>.build/`` beside the
    ``.tex`` (``-outdir``); only a complete PDF is renamed over
    ``<stem>.pdf``, so a failed build or a full disk never leaves a partial
    or empty PDF, and the scratch folder is removed. With ``epoch``
    (``SOURCE_DATE_EPOCH``, ``FORCE_SOURCE_DATE=1``) pdfTeX's dates and the
    PDF trailer ID are fixed, so the same ``.tex`` gives the same bytes.

    Parameters
    ----------
    tex_path : str or pathlib.Path
        The ``.tex`` file; its directory is the working directory of latexmk.
    timeout : float, optional
        Seconds before latexmk is stopped (the build then counts as failed).
    epoch : int, optional
        Unix time of the build's time stamps.

    Returns
    -------
    BuildResult
        On failure the log is kept as ``<stem>.log`` beside the ``.tex``.
    """
    from pptnc_proof.output import OutputError, atomic_write_bytes

    tex_path = Path(tex_path).resolve()
    if not tex_available():
        return BuildResult(ok=False, pdf=None, tex_missing=True, log_tail=INSTALL_HINT)
    env = dict(os.environ, openin_any="p", openout_any="p")
    if epoch is not None:
        env.update(SOURCE_DATE_EPOCH=str(int(epoch)), FORCE_SOURCE_DATE="1")
    scratch_name = f"{tex_path.stem}.build"
    scratch = tex_path.parent / scratch_name
    shutil.rmtree(scratch, ignore_errors=True)
    pdf = tex_path.with_suffix(".pdf")
    try:
        scratch.mkdir()
        try:
            done = subprocess.run(latexmk_command(tex_path.name, scratch_name), cwd=tex_path.parent, env=env,
                                  capture_output=True, timeout=timeout, check=False, stdin=subprocess.DEVNULL)
        except subprocess.TimeoutExpired:
            return BuildResult(ok=False, pdf=None, tex_missing=False,
                               log_tail=f"latexmk did not finish within {timeout:g} s")
        log_text = _decode(done.stdout) + _decode(done.stderr)
        built = scratch / pdf.name
        ok = done.returncode == 0 and built.is_file() and built.stat().st_size > 0
        if ok:
            os.replace(built, pdf)
            tex_path.with_suffix(".log").unlink(missing_ok=True)  # a failed build's log is stale now
        else:
            log = scratch / f"{tex_path.stem}.log"
            if log.is_file():
                atomic_write_bytes(tex_path.with_suffix(".log"), log.read_bytes())
        return BuildResult(ok=ok, pdf=pdf if ok else None, tex_missing=False, log_tail=_tail(log_text))
    except OSError as error:
        raise OutputError(f"cannot build {pdf} ({error.strerror or error})", code="write-failed") from None
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
