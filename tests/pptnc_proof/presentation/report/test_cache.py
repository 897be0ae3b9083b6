"""Tests of the report cache key (pptnc_proof.presentation.report.cache)."""

from pptnc_proof.presentation.report import cache as output
from pptnc_proof.input.scenarios import resolve_scenario


def test_cache_key_carries_the_source_fingerprint(tmp_path):
    """The key names the toolkit's source fingerprint, and cached results stored under
    another fingerprint (other code, same version) are not reused."""
    scenario = resolve_scenario("paper-2dof-tuned")
    key = output.cache_key(scenario, samples=3, seed=1)
    fingerprint = output.source_fingerprint()
    assert key["code"] == fingerprint and len(fingerprint) == 64
    cache = tmp_path / "x.results.json"
    output.store_cached(cache, key, {"figures": {}})
    assert output.load_cached(cache, key) is not None
    stale = dict(key, code="0" * 64)
    assert output.load_cached(cache, stale) is None


def test_source_fingerprint_is_deterministic():
    """Two computations over the same files agree (sorted, path-qualified hashing)."""
    first = output.source_fingerprint()
    output.source_fingerprint.cache_clear()
    assert output.source_fingerprint() == first


def test_save_figures_draws_each_figure_at_its_printed_width(tmp_path):
    """A 9 in figure saved for a 3.2 in column is drawn 3.2 in wide with no text under 7.5 pt; its PDF (tight
    bounding box, 0.1 in padding) scaled to the column prints that text at 7 pt or more."""
    import re as _re

    from matplotlib.text import Text

    from pptnc_proof.presentation.figures import new_figure
    from pptnc_proof.presentation.report.cache import save_figures

    figure = new_figure(figsize=(9.0, 4.0), layout="constrained")
    ax = figure.subplots()
    ax.plot([0, 1], [1, 0], label="a line")
    ax.set_title("a title", fontsize=5)
    ax.tick_params(labelsize=4)
    ax.legend(fontsize=4)
    names = save_figures({"test": figure}, tmp_path, "x", width_in=3.2)
    assert figure.get_size_inches()[0] == 3.2
    assert min(t.get_fontsize() for t in figure.findobj(Text) if t.get_text()) >= 7.5
    box = _re.search(rb"/MediaBox \[\s*0 0 ([0-9.]+) ([0-9.]+)", (tmp_path / names["test"]).read_bytes())
    width_pt = float(box.group(1))
    assert 2.0 * 72 < width_pt <= 3.4 * 72 and 7.5 * (3.2 * 72) / width_pt >= 7.0
