"""Discharging one step: identity, lemma instance, solver; the hypotheses that matter are found."""

import sympy as sp

from pptnc_proof.theory.proof.check import Options, discharge, prove_relation, relevant
from pptnc_proof.theory.proof.model import ClosedLoopModel, ProofSetting
from pptnc_proof.theory.proof.steps import proof_steps

x, y, z = sp.symbols("x y z", real=True)


def test_relevant_hypotheses_are_the_connected_ones():
    """A hypothesis on y is pulled in through one on x and y; one on z alone is not."""
    hyps = [sp.Le(x, y), sp.Le(y, 1), sp.Le(z, 3)]
    assert relevant(hyps, [x]) == [sp.Le(x, y), sp.Le(y, 1)]


def test_prove_relation_identity_then_solver():
    """An identity needs no solver; an inequality goes to z3."""
    assert prove_relation(sp.Eq(x * (x + 1), x ** 2 + x), [], Options(5))["method"] == "identity"
    out = prove_relation(sp.Le(2 * x * y, x ** 2 + y ** 2), [], Options(5))
    assert out["method"] == "smt" and out["verdict"] == "proved" and out["solver"].startswith("z3")


def test_steps_43_and_45_are_discharged():
    """(43) as an instance of Lemma 3 (κ from the lemma), (45) by z3 with Cauchy–Schwarz and |Δ| ≤ δ."""
    model = ClosedLoopModel()
    setting = ProofSetting.general(model.sym)
    steps = {st.id: st for st in proof_steps(model)}
    ob43 = discharge(steps["43"], setting, model, Options(5))
    assert ob43.verdict == "proved" and ob43.method == "lemma" and "Lemma 3" in ob43.detail
    ob45 = discharge(steps["45"], setting, model, Options(5))
    assert ob45.verdict == "proved" and ob45.method == "smt"
    assert any("assumed" in a for a in ob45.assumptions)
