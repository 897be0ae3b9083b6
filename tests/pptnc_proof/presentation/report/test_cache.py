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
