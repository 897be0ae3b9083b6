"""Provenance of a report (pptnc_proof.presentation.report.provenance)."""

import datetime
import hashlib

from pptnc_proof import __version__
from pptnc_proof.presentation.report.provenance import collect_provenance, git_revision
from pptnc_proof.input.scenarios import resolve_scenario


def test_provenance_fields(tmp_path):
    """Version, file base name, SHA-256 of the file's bytes, seed, samples, step size and mode are recorded."""
    scenario = resolve_scenario("paper-2dof")
    now = datetime.datetime(2026, 1, 2, 3, 4, tzinfo=datetime.timezone.utc)
    prov = collect_provenance(scenario, seed=7, samples=11, now=now)
    with open(scenario.source, "rb") as handle:
        assert prov.sha256 == hashlib.sha256(handle.read()).hexdigest()
    assert prov.toolkit_version == __version__
    assert prov.source == "paper_2dof.toml" and "/" not in prov.source
    assert (prov.seed, prov.samples, prov.mode, prov.dt) == (7, 11, "digital", 0.005)
    assert prov.date == "2026-01-02 03:04 UTC"


def test_git_revision_outside_a_checkout_is_none(tmp_path):
    """Outside a git checkout (or without git) the revision is None, not an error."""
    assert git_revision(tmp_path) is None
