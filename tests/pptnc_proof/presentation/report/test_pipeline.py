"""build_report: files, companions and the cache keyed by SHA-256 and options (pptnc_proof.presentation.report)."""

import json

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
