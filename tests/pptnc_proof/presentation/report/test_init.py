"""The report's variants: a bundled file goes with its bundled ``-tuned`` companion, nothing else does."""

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
