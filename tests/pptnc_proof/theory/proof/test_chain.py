"""The chain: the proved steps add up to (62) exactly, and a wrong coefficient is a broken link."""

import pytest
import sympy as sp

from pptnc_proof.theory.law import PPTNCLaw
from pptnc_proof.theory.proof.chain import chain_obligation, chain_residual
from pptnc_proof.theory.proof.check import Options
from pptnc_proof.theory.proof.model import ClosedLoopModel, ProofSetting, ProofSymbols
from pptnc_proof.theory.proof.steps import proof_steps
from pptnc_proof.theory.proof.symbolic import identically_zero


@pytest.mark.slow
def test_the_chain_closes_exactly():
    """N ≡ 0: the right-hand sides telescope into (62) with α, β, Λ2 of the theory module."""
    model = ClosedLoopModel()
    assert identically_zero(chain_residual(model, proof_steps(model)))


@pytest.mark.slow
def test_dropping_three_halves_s2_breaks_the_chain():
    """Teeth: without the (3/2)s2 of (37) the residual is +(3/2)s2², refuted at s2 ≠ 0 and replayed."""
    sym = ProofSymbols.make()

    class NoThreeHalves(PPTNCLaw):
        def xi2_bar(self, s2, sigma_hat, psi2, eta):
            return super().xi2_bar(s2, sigma_hat, psi2, eta) - sp.Rational(3, 2) * s2

    model = ClosedLoopModel(law=NoThreeHalves(symbols=sym.law), symbols=sym)
    steps = proof_steps(model)
    assert identically_zero(chain_residual(model, steps) - sp.Rational(3, 2) * sym.s2 ** 2)
    ob = chain_obligation(model, steps, ProofSetting.general(sym), Options(5))
    assert ob.verdict == "refuted" and ob.counterexample["replayed"]
    assert ob.counterexample["values"]["s2"] != "0" and "broken chain" in ob.detail


@pytest.mark.slow
def test_the_nonsingular_variant_64_does_not_close_the_chain():
    """(64)'s s2(s2² + s0²)^{−1/4} decays more weakly than sig^{1/2}(s2): the residual s·k2(|s2|^{3/2} −
    s2²(s2² + s0²)^{−1/4}) is positive, so the reconstructed proof does not cover (64) as it stands."""
    model = ClosedLoopModel(nonsingular=True)
    ob = chain_obligation(model, proof_steps(model), ProofSetting.general(model.sym, nonsingular=True), Options(5))
    assert ob.verdict == "refuted" and "(s0**2 + s2**2)**(1/4)" in ob.detail
    assert ob.counterexample["values"]["s2"] != "0"
