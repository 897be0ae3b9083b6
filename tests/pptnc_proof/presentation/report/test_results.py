"""A report variant's results: what is missing is None (never invented), and a variant cannot be changed."""

import dataclasses

import pytest

from pptnc_proof.presentation.report.results import VariantResult


def test_missing_results_default_to_none_and_own_figure_maps():
    """Without an audit, metrics, certificate or suggestion the fields are None; each variant has its own
    figures dict."""
    a = VariantResult(label="published gains", scenario=None, provenance=None, check={"valid": False})
    b = VariantResult(label="tuned gains", scenario=None, provenance=None, check={"valid": True})
    assert (a.certified, a.audit, a.metrics, a.suggestion, a.failure) == (None,) * 5
    assert a.figures == {} and a.figures is not b.figures


def test_variant_is_frozen():
    """A computed variant cannot be altered after the fact (the PDF shows what was computed)."""
    v = VariantResult(label="x", scenario=None, provenance=None, check={})
    with pytest.raises(dataclasses.FrozenInstanceError):
        v.audit = {}
