"""The derivative obligation has teeth: with the gap split broken on purpose it is not proved.

Obligation 0 says ``V̇_derived = V̇_proof + Σ gap terms``; its verdict must
come from sympy reducing the difference to 0, never from the gap terms
being what we expect. A model that drops the e1·η term, or doubles one of
the (b − 1) terms, must leave a non-zero residual and a verdict that is
not ``proved`` (and a non-zero exit code).
"""

from functools import cached_property

import pytest

from pptnc_proof.evidence import Verdict
from pptnc_proof.theory.proof.model import ClosedLoopModel, GapTerm, ProofSetting
from pptnc_proof.theory.proof.prover import derivative_obligation, exit_code


class DroppedEta(ClosedLoopModel):
    """The gap split without its e1·η term."""

    @cached_property
    def gap_terms(self):
        return tuple(t for t in super().gap_terms if t.name != "e1*eta")


class DoubledTerm(ClosedLoopModel):
    """The gap split with the last (b − 1) term counted twice."""

    @cached_property
    def gap_terms(self):
        terms = super().gap_terms
        last = terms[-1]
        return terms[:-1] + (GapTerm(last.name, 2 * last.expr, last.latex, last.assumption, last.assumption_text),)


@pytest.fixture(scope="module")
def intact():
    """The paper's model (g drive) and the general setting."""
    model = ClosedLoopModel()
    return model, ProofSetting.general(model.sym)


def test_the_intact_split_is_proved_with_the_three_gap_terms(intact):
    """Control: sympy finds e1·η and the two (b − 1) terms, and the identity closes."""
    model, setting = intact
    assert [t.name for t in model.gap_terms] == ["e1*eta", "s2*(b-1)*varsigma", "s2*(b-1)*g(tau)"]
    ob = derivative_obligation(model, setting)
    assert ob.verdict == Verdict.PROVED and exit_code([ob]) == 0


@pytest.mark.parametrize("broken", [DroppedEta, DoubledTerm])
def test_a_broken_split_is_not_proved(intact, broken):
    """Dropping a term or doubling one leaves a residual: not proved, exit 1, the detail says so."""
    model, setting = intact
    bad = broken(law=model.law, symbols=model.sym)
    for shared in ("derivation", "Vdot_proof", "gap"):            # the same law: reuse sympy's work
        bad.__dict__[shared] = getattr(model, shared)
    ob = derivative_obligation(bad, setting)
    assert ob.verdict != Verdict.PROVED and not ob.proved
    assert "did not reduce to 0" in ob.detail and exit_code([ob]) == 1


@pytest.mark.parametrize("verdict", ["refuted", "unknown", "proved"])
def test_a_gap_obligation_keeps_the_solvers_verdict(verdict):
    """A gap's obligation carries what the solver answered: a refuted gap is never reported proved."""
    import sympy as sp

    from pptnc_proof.theory.proof.gaps import _obligation

    x = sp.Symbol("x", real=True)
    res = {"method": "smt", "verdict": verdict, "counterexample": None, "solver": "z3", "seconds": 0.0,
           "detail": "", "cross_check": None}
    setting = ProofSetting.general(_symbols())
    ob = _obligation("gap.x", "(38)-(42)", "gap", x, sp.Integer(0), res, setting, [], "")
    assert ob.verdict == verdict


def _symbols():
    """The proof's symbols (no model built)."""
    from pptnc_proof.theory.proof.model import ProofSymbols

    return ProofSymbols.make()
