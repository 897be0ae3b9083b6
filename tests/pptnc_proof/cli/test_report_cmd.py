"""``pptnc report``: the flagship report's numbers are those of ``pptnc audit --json``; cache; no TeX; bad input."""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pptnc_proof.presentation.report.latex import format_plain

needs_tex = pytest.mark.skipif(shutil.which("latexmk") is None or shutil.which("pdftotext") is None,
                               reason="latexmk/pdftotext not installed")

SAMPLES = "2"

#: One worker runs this module: its tests share the flagship report (minutes to compute).
pytestmark = pytest.mark.xdist_group("report-flagship")


def _pptnc(*args, env=None, cwd=None):
    """Run the CLI in a subprocess of the current interpreter."""
    return subprocess.run([sys.executable, "-m", "pptnc_proof", *args], capture_output=True, text=True,
                          env=env, cwd=cwd, timeout=600)


def _pdf_text(pdf):
    """pdftotext of the PDF, whitespace removed."""
    done = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True, check=True)
    return "".join(done.stdout.split())


def _audit_numbers(data):
    """Distinctive numbers of an audit JSON that the report must print, with where they come from."""
    c = data["constants"]
    numbers = {f"constants.{key}": c[key] for key in ("Lambda1", "Lambda2", "residual_bound_e1",
                                                      "empirical_residual_bound_e1", "empirical_Lambda",
                                                      "basis_condition_number", "delta")}
    numbers["observed_max_abs_error_after_Tc"] = data["observed_max_abs_error_after_Tc"]
    for i, step in enumerate(data["steps"]):
        numbers[f"steps[{i}].worst_margin"] = step["worst_margin"]
    for gap in data["gaps"]:
        numbers[f"gaps.{gap['term']}"] = gap["max_abs"]
    numbers["settling.physical_lower_bound"] = data["settling"]["physical_lower_bound"]
    return {k: v for k, v in numbers.items() if v is not None}


@pytest.fixture(scope="module")
def flagship(tmp_path_factory):
    """``pptnc audit paper-2dof --json`` and ``pptnc report paper-2dof`` with the same few samples and seed."""
    out = tmp_path_factory.mktemp("report") / "paper-2dof"
    audit = _pptnc("audit", "paper-2dof", "--json", "--samples", SAMPLES, "--seed", "0", "--out", str(out.parent / "audit"))
    assert audit.returncode in (0, 1), audit.stderr
    report = _pptnc("report", "paper-2dof", "--out", str(out), "--samples", SAMPLES, "--seed", "0")
    return json.loads(audit.stdout), report, out


@pytest.mark.slow
@needs_tex
def test_pdf_numbers_match_the_audit_json(flagship):
    """Every distinctive audit number (constants, step margins, gaps, settling) appears in the PDF text
    exactly as format_plain renders it; both the published and the tuned gains are in the document."""
    audit, report, out = flagship
    assert report.returncode == 0, report.stderr + report.stdout
    pdf = out / "paper-2dof.pdf"
    assert pdf.exists() and (out / "paper-2dof.tex").exists()
    text = _pdf_text(pdf)
    missing = {key: format_plain(value) for key, value in _audit_numbers(audit).items()
               if format_plain(value) not in text}
    assert not missing, missing
    for phrase in ("publishedgains", "tunedgains", "paper-2dof-tuned", "pptnccheck--suggest",
                   "Reconstructedformulasused", "Provenance", "Lemmas:obligations"):
        assert phrase in text, phrase
    assert list(out.glob("paper-2dof-*.pdf")), "figures are written beside the report"


@pytest.mark.slow
@needs_tex
def test_second_run_reuses_and_no_tex_writes_tex(flagship, tmp_path):
    """Same file and options reuse the cached results; without TeX the .tex is written, a hint printed, exit 0."""
    _, _, out = flagship
    again = _pptnc("report", "paper-2dof", "--out", str(out), "--samples", SAMPLES, "--seed", "0", "--no-pdf")
    assert again.returncode == 0, again.stderr
    assert again.stdout.count("reused cached results") == 2
    bare = tmp_path / "bin"
    bare.mkdir()
    (bare / "python").symlink_to(sys.executable)
    env = dict(os.environ, PATH=str(bare))
    no_tex = _pptnc("report", "paper-2dof", "--out", str(out), "--samples", SAMPLES, "--seed", "0", env=env)
    assert no_tex.returncode == 0, no_tex.stderr
    assert "apt-get update && apt-get install -y latexmk" in no_tex.stdout
    assert (out / "paper-2dof.tex").exists()


@pytest.mark.slow
@needs_tex
def test_unchanged_report_is_rebuilt_byte_for_byte(flagship):
    """Two runs on unchanged inputs (both reusing the verified cache) write the same .tex and the same PDF
    bytes, so the README's main command leaves a checkout clean; the PDF says the results were reused."""
    _, _, out = flagship
    args = ("report", "paper-2dof", "--out", str(out), "--samples", SAMPLES, "--seed", "0")
    first = _pptnc(*args)
    assert first.returncode == 0, first.stderr + first.stdout
    pdf, tex = (out / "paper-2dof.pdf").read_bytes(), (out / "paper-2dof.tex").read_bytes()
    second = _pptnc(*args)
    assert second.returncode == 0 and second.stdout.count("reused cached results") == 2
    assert (out / "paper-2dof.tex").read_bytes() == tex and (out / "paper-2dof.pdf").read_bytes() == pdf
    assert "reusedresultscomputedatrevision" in _pdf_text(out / "paper-2dof.pdf")


def test_report_stages_weigh_each_variant_by_its_last_computation(tmp_path):
    """paper-2dof: the published and tuned variants (their recorded compute_seconds, else the default), the
    LaTeX and latexmk; paper-9dof adds the experiment study; --no-pdf drops latexmk."""
    from pptnc_proof.cli.report_cmd import EXPERIMENT_SECONDS, VARIANT_SECONDS, report_stages
    from pptnc_proof.input.scenarios import resolve_scenario

    (tmp_path / "paper-2dof.results.json").write_text(json.dumps({"results": {"compute_seconds": 42.5}}))
    assert report_stages(resolve_scenario("paper-2dof"), tmp_path) == [42.5, VARIANT_SECONDS, 5.0, 30.0]
    assert report_stages(resolve_scenario("paper-2dof"), tmp_path, pdf=False) == [42.5, VARIANT_SECONDS, 5.0]
    nine = report_stages(resolve_scenario("paper-9dof"), tmp_path)
    assert EXPERIMENT_SECONDS in nine and len(nine) == 5


def test_bad_input_exits_2(tmp_path):
    """An unknown scenario, a broken file or a negative sample count give exit 2 and one line, no traceback."""
    unknown = _pptnc("report", "no-such-scenario", "--out", str(tmp_path / "x"), "--no-pdf")
    assert unknown.returncode == 2 and "unknown scenario" in unknown.stderr and "Traceback" not in unknown.stderr
    broken = tmp_path / "broken.toml"
    broken.write_text("[controller]\np = 'x'\n")
    bad = _pptnc("report", str(broken), "--out", str(tmp_path / "y"), "--no-pdf")
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
    negative = _pptnc("report", "paper-2dof", "--samples", "-1", "--out", str(tmp_path / "z"), "--no-pdf")
    assert negative.returncode == 2 and "Traceback" not in negative.stderr


HOSTILE = r"\input{/etc/passwd} $ % # _ {} \write18{touch pwned.txt}"


@pytest.mark.slow
@needs_tex
def test_hostile_file_end_to_end(tmp_path):
    """A parameter file with a hostile name, file name and expression comment goes through the whole
    pipeline: output files get safe names, the .tex holds the strings only escaped, the PDF shows them."""
    from pptnc_proof.presentation.report.latex import escape_latex
    from pptnc_proof.input.scenarios import EXAMPLES_DIR

    lines = []
    for line in (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text().splitlines():
        if line.startswith("name ="):
            line = f"name = '{HOSTILE}'"
        elif line.startswith("q_d ="):
            line = f"q_d = '1.25 - 7/5*exp(-t) + 7/20*exp(-4*t) # {HOSTILE}'"
        elif line.startswith("duration ="):
            line = "duration = 4.5"
        lines.append(line)
    source = tmp_path / "evil$%#_{}.toml"
    source.write_text("\n".join(lines) + "\n")
    out = tmp_path / "out"
    done = _pptnc("report", str(source), "--out", str(out), "--samples", "0", cwd=tmp_path)
    assert done.returncode == 0, done.stderr + done.stdout
    texs = list(out.glob("*.tex"))
    assert len(texs) == 1 and re.fullmatch(r"input_etc_passwd[A-Za-z0-9._-]*\.tex", texs[0].name)
    assert all(re.fullmatch(r"[A-Za-z0-9._-]+", p.name) for p in out.iterdir())
    tex = texs[0].read_text()
    assert r"\input{/etc/passwd}" not in tex and r"\write18" not in tex and escape_latex(HOSTILE) in tex
    text = _pdf_text(texs[0].with_suffix(".pdf"))
    assert "".join(HOSTILE.split()) in text and "".join(source.name.split()) in text
    assert not list(tmp_path.rglob("pwned*"))
