"""The proof's steps: their left-hand sides come from the law, split by sympy."""

import sympy as sp

from pptnc_proof.theory.law import PPTNCLaw
from pptnc_proof.theory.proof.model import ClosedLoopModel, ProofSymbols
from pptnc_proof.theory.proof.steps import proof_steps, sigma_hat_parts


def test_sigma_hat_parts_add_up():
    """Linear + cubic + rest = −σ̃σ̂̇/λ of the law."""
    model = ClosedLoopModel()
    S = model.sym
    parts = sigma_hat_parts(model)
    assert sp.expand(sum(parts) + S.sigma_tilde * model.sigma_hat_dot / S.lam) == 0
    assert parts[1].has(S.r2) and not parts[0].has(S.r2)


def test_the_steps_and_their_labels():
    """Every step the audit checks is present, with the lemma it cites."""
    steps = {st.id: st for st in proof_steps(ClosedLoopModel())}
    assert {"43", "44", "45", "47d", "47s", "49", "52", "53-56", "57", "58", "60", "61"} <= set(steps)
    assert steps["43"].lemma.key == "LEMMA3" and steps["60"].lemma.key == "LEMMA4"
    assert "47s" not in {st.id for st in proof_steps(ClosedLoopModel(eta_drive="sat"))}


def test_a_leakage_mutant_changes_the_lhs_of_49():
    """With the sign of (30)'s leakage flipped, the linear part of −σ̃σ̂̇/λ changes sign."""
    sym = ProofSymbols.make()

    class Flip(PPTNCLaw):
        def sigma_hat_dot(self, sigma_hat, s2, psi2):
            S = self.symbols
            return S.lam / (2 * S.a ** 2) * s2 ** 2 * psi2 + S.s * (S.r1 * sigma_hat + S.r2 / S.lam * sigma_hat ** 3)

    good = sigma_hat_parts(ClosedLoopModel(symbols=sym))[0]
    bad = sigma_hat_parts(ClosedLoopModel(law=Flip(symbols=sym.law), symbols=sym))[0]
    assert sp.expand(good + bad) == 0
