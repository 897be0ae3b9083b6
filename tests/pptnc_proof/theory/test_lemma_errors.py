"""Tests of pptnc_proof.theory.lemma_errors: lemma errors become pptnc_proof errors at the theory boundary."""

import pytest

from lemmas.errors import DomainError, HypothesisViolation, LemmaError
from pptnc_proof.errors import ConditionViolation, InputError
from pptnc_proof.theory.lemma_errors import translate, translated


def test_pptnc_proof_translates_lemma_errors_at_the_theory_boundary():
    """Through pptnc_proof's theory the same failures are InputError (exit 2) and ConditionViolation (exit 1)."""
    assert isinstance(translate(DomainError("d", code="k")), InputError)
    violation = translate(HypothesisViolation("h", code="lemma2-q"))
    assert isinstance(violation, ConditionViolation) and violation.code == "lemma2-q" and violation.exit_code == 1
    with pytest.raises(InputError) as info:
        with translated():
            raise DomainError("bad", code="lemma2-domain")
    assert info.value.exit_code == 2 and isinstance(info.value.__cause__, DomainError)


def test_a_lemma_failure_inside_the_theory_exits_like_a_pptnc_error():
    """Through theorem_constants, Lemma 2's φ hypothesis is a ConditionViolation (exit 1) with its code."""
    from dataclasses import replace

    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.theory.theorem import theorem_constants

    controller = replace(resolve_scenario("paper-2dof-tuned").controller, phi=1.5)
    with pytest.raises(ConditionViolation) as info:
        theorem_constants(controller)
    assert info.value.code == "lemma2-phi" and isinstance(info.value.__cause__, LemmaError)
