"""Obligations: only the four verdicts and five methods exist, and a conjunction is refuted if any part is."""

import pytest

from pptnc_proof.theory.proof.obligation import METHODS, VERDICTS, Obligation, combine_verdicts


def test_unknown_verdict_or_method_is_rejected():
    """'valid' or 'holds' cannot be a verdict; 'sampled' cannot be a method of a proof."""
    with pytest.raises(ValueError):
        Obligation("x", "(1)", "s", "l", "smt", "valid")
    with pytest.raises(ValueError):
        Obligation("x", "(1)", "s", "l", "sampled", "proved")
    assert set(VERDICTS) == {"proved", "refuted", "unknown", "assumed"} and "sampled" not in METHODS


def test_json_fields_and_combination():
    """The JSON object carries the contract's fields; unknown beats proved, refuted beats both."""
    ob = Obligation("step.1", "(1)", "a <= b", "a \\le b", "smt", "proved", solver="z3", seconds=0.5)
    assert set(ob.as_dict()) >= {"equation", "statement", "latex", "method", "verdict", "counterexample",
                                 "assumptions", "solver", "seconds"}
    assert ob.proved and not Obligation("x", "(1)", "s", "l", "smt", "unknown").proved
    assert combine_verdicts(["proved", "unknown"]) == "unknown"
    assert combine_verdicts(["proved", "unknown", "refuted"]) == "refuted"
    assert combine_verdicts(["proved", "proved"]) == "proved"
