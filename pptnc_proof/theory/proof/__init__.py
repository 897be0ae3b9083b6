"""Theorem 1's proof machine-checked step by step (``pptnc prove``).

The closed loop of one joint as sympy expressions built from the law the
simulator runs (:mod:`pptnc_proof.theory.law`), V̇ derived by differentiation
(:mod:`pptnc_proof.theory.lyapunov`), every step of the proof as an
obligation ``hypotheses ⇒ lhs ≤ rhs`` for all states, discharged by
identity, by a verified lemma or by z3 after an exact polynomial encoding,
with replayed counterexamples where a step breaks. No arm is imported here:
a scenario's numbers (gains, the input gain's range) are passed in.

Modules: :mod:`.model` (symbols, the closed loop, the gaps), :mod:`.steps`,
:mod:`.lemma_use`, :mod:`.encode`, :mod:`.solver`, :mod:`.check`,
:mod:`.chain`, :mod:`.gaps`, :mod:`.theorem1p` (Theorem 1′), :mod:`.prover` (:func:`prove`).
"""

from pptnc_proof.theory.proof.check import Options
from pptnc_proof.theory.proof.model import ClosedLoopModel, ProofConstants, ProofSetting, ProofSymbols
from pptnc_proof.theory.proof.obligation import Obligation
from pptnc_proof.theory.proof.prover import PROVED_MEANS, THEOREMS, ProofReport, prove

__all__ = ["Options", "ClosedLoopModel", "ProofConstants", "ProofSetting", "ProofSymbols", "Obligation",
           "PROVED_MEANS", "THEOREMS", "ProofReport", "prove"]
