"""The report's variants: a bundled file goes with its bundled ``-tuned`` companion, nothing else does."""

import pytest

from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.presentation.report import DEFAULT_SAMPLES, LEMMA_SAMPLES, LEMMA_SEED, companions


def test_bundled_file_with_a_tuned_twin_gets_it_as_companion():
    """paper-2dof → [("tuned gains", paper-2dof-tuned)]; the same for paper-9dof and the experiment."""
    for name in ("paper-2dof", "paper-9dof", "paper-experiment"):
        (label, tuned), = companions(resolve_scenario(name))
        assert label == "tuned gains" and tuned.name == f"{name}-tuned"


def test_no_companion_for_tuned_files_files_without_a_twin_and_user_files(tmp_path):
    """A -tuned file, a bundled file without a twin (paper-2dof-load) and a copy outside the package have none."""
    assert companions(resolve_scenario("paper-2dof-tuned")) == []
    assert companions(resolve_scenario("paper-2dof-load")) == []
    copy = tmp_path / "paper_2dof.toml"
    copy.write_text(resolve_scenario("paper-2dof").source and open(resolve_scenario("paper-2dof").source).read())
    assert companions(resolve_scenario(copy)) == []


def test_report_defaults():
    """Reports audit 50 Monte Carlo starts by default; the lemma searches use 200 seeded samples."""
    assert (DEFAULT_SAMPLES, LEMMA_SAMPLES, LEMMA_SEED) == (50, 200, 0)


def test_only_the_bundled_nine_joint_report_has_the_experiment_section(tmp_path):
    """paper-9dof (bundled) has the section on the paper's experiment; the two-joint files, the nine-joint tuned
    file, the experiment files themselves and a copy of paper_9dof.toml outside the package do not."""
    from pathlib import Path

    from pptnc_proof.presentation.report import has_experiment_section

    assert has_experiment_section(resolve_scenario("paper-9dof"))
    for name in ("paper-2dof", "paper-2dof-tuned", "paper-9dof-tuned", "paper-experiment", "paper-experiment-tuned"):
        assert not has_experiment_section(resolve_scenario(name)), name
    copy = tmp_path / "paper_9dof.toml"
    copy.write_text(Path(resolve_scenario("paper-9dof").source).read_text())
    assert not has_experiment_section(resolve_scenario(copy))


def test_experiment_study_is_cached_by_both_files_and_the_code(tmp_path, monkeypatch):
    """The study runs once for paper-9dof and is reused (verified) on the next build; a report without the section
    never runs it; another source fingerprint or an edited cache recomputes it."""
    import json

    from pptnc_proof.presentation.report import EXPERIMENT_CACHE, cache, collect, experiment_study

    calls = []

    def fake_study():
        calls.append(1)
        return {"designs": [], "periods_s": [0.005], "value": 0.125 * len(calls)}

    monkeypatch.setattr(collect, "run_experiment_study", fake_study)
    assert experiment_study(resolve_scenario("paper-2dof"), tmp_path) == (None, None) and not calls
    nine = resolve_scenario("paper-9dof")
    first, status = experiment_study(nine, tmp_path)
    assert status == "no cache" and first["value"] == 0.125 and len(calls) == 1
    again, status = experiment_study(nine, tmp_path)
    assert status == "reused" and again == first and len(calls) == 1
    key = json.loads((tmp_path / EXPERIMENT_CACHE).read_text())["key"]
    assert set(key["inputs"]) == {"paper-experiment", "paper-experiment-tuned"}
    assert key["inputs"]["paper-experiment"]["parameter file"] == resolve_scenario("paper-experiment").sha256
    assert key["code"] == cache.source_fingerprint() and key["options"]["periods"] == [0.005, 0.002, 0.001]
    document = json.loads((tmp_path / EXPERIMENT_CACHE).read_text())
    document["results"]["value"] = 9.0
    (tmp_path / EXPERIMENT_CACHE).write_text(json.dumps(document))
    edited, status = experiment_study(nine, tmp_path)
    assert status == "results edited or corrupted" and edited["value"] == 0.25 and len(calls) == 2
    monkeypatch.setattr(cache, "source_fingerprint", lambda: "0" * 64)
    _, status = experiment_study(nine, tmp_path)
    assert status == "other inputs" and len(calls) == 3


@pytest.mark.slow
def test_build_report_renders_the_experiment_section_only_for_paper_9dof(tmp_path, monkeypatch, variant_factory):
    """build_report (variants, lemmas and the study stubbed): the paper-9dof report's .tex has the section with the
    study's numbers and says whether the study was reused; the paper-2dof report has no section and runs no study."""
    import copy

    import pptnc_proof.presentation.report as report
    from pptnc_proof.presentation.report import collect
    from pptnc_proof.presentation.report.latex import format_number

    from .conftest import EXPERIMENT_FIXTURE

    variant = variant_factory(resolve_scenario("paper-2dof"))
    runs = []
    monkeypatch.setattr(report, "report_variants", lambda *args, **kwargs: ([variant], ["no cache"]))
    monkeypatch.setattr(collect, "lemma_obligations", lambda samples, seed: [])
    monkeypatch.setattr(collect, "run_experiment_study",
                        lambda: runs.append(1) or copy.deepcopy(EXPERIMENT_FIXTURE))
    heading = r"\section{The paper's experiment (Sect.~5) at 5 ms}"
    two = report.build_report("paper-2dof", out_dir=tmp_path / "two", samples=0, pdf=False)
    assert heading not in two.tex.read_text() and two.experiment_status is None and not runs
    nine = report.build_report("paper-9dof", out_dir=tmp_path / "nine", samples=0, pdf=False)
    tex = nine.tex.read_text()
    assert tex.count(heading) == 1 and nine.experiment_status == "no cache" and runs == [1]
    section = tex.split(heading, 1)[1]
    for design in EXPERIMENT_FIXTURE["designs"]:
        for run in design["runs"]:
            assert f"& {format_number(run['max_abs_error_after_deg'])} &" in section
    again = report.build_report("paper-9dof", out_dir=tmp_path / "nine", samples=0, pdf=False)
    assert again.experiment_status == "reused" and runs == [1] and again.tex.read_text() == tex


def test_previous_seconds_reads_any_cache_and_says_nothing_without_the_record(tmp_path):
    """The recorded compute time of a cache file (even a stale one); None without a file, a record or valid JSON."""
    import json

    from pptnc_proof.presentation.report import figure_print_width, previous_seconds

    path = tmp_path / "x.results.json"
    assert previous_seconds(path) is None
    path.write_text(json.dumps({"key": "old", "results": {"compute_seconds": 412.5}}))
    assert previous_seconds(path) == 412.5
    path.write_text(json.dumps({"key": "old", "results": {}}))
    assert previous_seconds(path) is None
    path.write_text("{not json")
    assert previous_seconds(path) is None
    assert figure_print_width(2) == pytest.approx(0.48 * 170 / 25.4) and figure_print_width(1) > 6.0
