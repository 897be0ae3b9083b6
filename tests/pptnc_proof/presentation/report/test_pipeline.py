"""build_report: files, companions and the cache keyed by SHA-256 and options (pptnc_proof.presentation.report)."""

import json

import pytest

import matplotlib
import pytest

from matplotlib.figure import Figure

from pptnc_proof.presentation.report import build_report, collect, companions
from pptnc_proof.presentation.report.collect import VariantComputation
from pptnc_proof.input.scenarios import EXAMPLES_DIR, resolve_scenario

from .conftest import AUDIT_FIXTURE, METRICS_FIXTURE

matplotlib.use("Agg")


def _fake_compute(calls):
    """A stand-in for compute_variant: the real checker, fixture audit, one small figure."""
    def compute(scenario, samples, seed):
        calls.append((scenario.name, samples, seed))
        check_json, certified = collect.run_check(scenario)
        figure = Figure(figsize=(2, 1))
        figure.add_subplot().plot([0, 1], [0, 1])
        results = {"check": check_json, "certified": certified, "metrics": METRICS_FIXTURE, "audit": AUDIT_FIXTURE,
                   "suggestion": None, "failure": None}
        return VariantComputation(results=results, figures={"tracking": figure})
    return compute


def test_companion_of_the_flagship():
    """paper-2dof is reported beside paper-2dof-tuned; a tuned file and user files have no companion."""
    assert [s.name for _, s in companions(resolve_scenario("paper-2dof"))] == ["paper-2dof-tuned"]
    assert companions(resolve_scenario("paper-2dof-tuned")) == []


@pytest.mark.slow
def test_cache_is_reused_and_invalidated(tmp_path, monkeypatch, obligations):
    """A second run with the same file and options reuses the results; other samples or bytes recompute."""
    calls = []
    monkeypatch.setattr(collect, "compute_variant", _fake_compute(calls))
    monkeypatch.setattr(collect, "lemma_obligations", lambda samples, seed: obligations)
    user = tmp_path / "mine.toml"
    user.write_text((EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text().replace('name = "paper-2dof-tuned"',
                                                                               'name = "mine"'))
    out = tmp_path / "out"
    first = build_report(str(user), out, samples=3, seed=1, pdf=False)
    assert first.reused == (False,) and calls == [("mine", 3, 1)]
    assert first.tex.name == "mine.tex" and (out / "mine-tracking.pdf").exists()
    cached = json.loads((out / "mine.results.json").read_text())
    assert cached["key"]["samples"] == 3 and cached["key"]["sha256"] == first.variants[0].provenance.sha256
    again = build_report(str(user), out, samples=3, seed=1, pdf=False)
    assert again.reused == (True,) and len(calls) == 1
    build_report(str(user), out, samples=4, seed=1, pdf=False)
    assert len(calls) == 2
    user.write_text(user.read_text() + "\n# edited\n")
    build_report(str(user), out, samples=4, seed=1, pdf=False)
    assert len(calls) == 3
    tex = first.tex.read_text()
    assert r"\includegraphics[width=\linewidth]{mine-tracking.pdf}" in tex
    assert "Reconstructed formulas used" in tex


# ------------------------------------------------------------ honest caches

def _user_file(tmp_path, text=None, name="mine"):
    """The tuned two-joint file under another name (optionally other text)."""
    user = tmp_path / f"{name}.toml"
    base = text if text is not None else (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()
    user.write_text(base.replace('name = "paper-2dof-tuned"', f'name = "{name}"'))
    return user


@pytest.mark.slow
def test_cache_keys_on_a_urdf_the_file_reads(tmp_path, monkeypatch, obligations):
    """Editing a link mass in the user's URDF recomputes (the parameter file's bytes did not change)."""
    from pptnc_proof.paths import DATA_DIR

    calls = []
    monkeypatch.setattr(collect, "compute_variant", _fake_compute(calls))
    monkeypatch.setattr(collect, "lemma_obligations", lambda samples, seed: obligations)
    urdf = tmp_path / "arm.urdf"
    urdf.write_text((DATA_DIR / "nine_link.urdf").read_text())
    text = (EXAMPLES_DIR / "paper_9dof_tuned.toml").read_text()
    lines = ['urdf = "arm.urdf"' if line.startswith("model =") else line for line in text.splitlines()]
    user = tmp_path / "mine9.toml"
    user.write_text("\n".join(lines).replace('name = "paper-9dof-tuned"', 'name = "mine9"') + "\n")
    out = tmp_path / "out"
    build_report(str(user), out, samples=1, seed=0, pdf=False)
    again = build_report(str(user), out, samples=1, seed=0, pdf=False)
    assert again.reused == (True,) and len(calls) == 1
    urdf.write_text(urdf.read_text().replace('<mass value="5"/>', '<mass value="5.5"/>', 1))
    changed = build_report(str(user), out, samples=1, seed=0, pdf=False)
    assert changed.reused == (False,) and changed.cache_status == ("other inputs",) and len(calls) == 2


@pytest.mark.slow
def test_edited_cache_or_figure_is_recomputed(tmp_path, monkeypatch, obligations):
    """A cache whose results were edited, or whose figure was replaced, is not trusted: recomputed, saying why."""
    calls = []
    monkeypatch.setattr(collect, "compute_variant", _fake_compute(calls))
    monkeypatch.setattr(collect, "lemma_obligations", lambda samples, seed: obligations)
    user, out = _user_file(tmp_path), tmp_path / "out"
    build_report(str(user), out, samples=2, seed=0, pdf=False)
    cache = out / "mine.results.json"
    data = json.loads(cache.read_text())
    data["results"]["audit"]["constants"]["residual_bound_e1"] = 0.001  # a better-looking number
    cache.write_text(json.dumps(data))
    edited = build_report(str(user), out, samples=2, seed=0, pdf=False)
    assert edited.cache_status == ("results edited or corrupted",) and len(calls) == 2
    (out / "mine-tracking.pdf").write_bytes(b"%PDF-1.4 not the figure")
    replaced = build_report(str(user), out, samples=2, seed=0, pdf=False)
    assert replaced.cache_status == ("figure missing or changed",) and len(calls) == 3
    cache.write_text("{not json")
    assert build_report(str(user), out, samples=2, seed=0, pdf=False).cache_status == ("unreadable",)


@pytest.mark.slow
def test_a_cache_hit_says_where_the_numbers_come_from(tmp_path, monkeypatch, obligations):
    """First run: 'computed by this run'; a cache hit: 'reused results computed at revision R on D'."""
    calls = []
    monkeypatch.setattr(collect, "compute_variant", _fake_compute(calls))
    monkeypatch.setattr(collect, "lemma_obligations", lambda samples, seed: obligations)
    user, out = _user_file(tmp_path), tmp_path / "out"
    first = build_report(str(user), out, samples=2, seed=0, pdf=False)
    assert "computed by this run" in first.tex.read_text() and "reused results" not in first.tex.read_text()
    again = build_report(str(user), out, samples=2, seed=0, pdf=False)
    provenance = again.variants[0].provenance
    tex = again.tex.read_text()
    from pptnc_proof.presentation.report.latex import escape_latex

    assert f"reused results computed at revision {provenance.git_revision}" in tex
    assert escape_latex(provenance.date) in tex
    assert "computed by this run" not in tex


def test_huge_description_is_shortened_in_the_report(tmp_path, monkeypatch, obligations):
    """A 200 kB description (accented, one line) reaches the .tex shortened, saying how long it was."""
    from pptnc_proof.presentation.report import MAX_DESCRIPTION

    calls = []
    monkeypatch.setattr(collect, "compute_variant", _fake_compute(calls))
    monkeypatch.setattr(collect, "lemma_obligations", lambda samples, seed: obligations)
    text = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()
    long = "é" * 200_000
    lines = [f'description = "{long}"' if line.startswith("description =") else line for line in text.splitlines()]
    user = _user_file(tmp_path, "\n".join(lines) + "\n")
    tex = build_report(str(user), tmp_path / "out", samples=2, seed=0, pdf=False).tex.read_text()
    assert "description shortened: 200000 characters" in tex and "é" * (MAX_DESCRIPTION + 1) not in tex
