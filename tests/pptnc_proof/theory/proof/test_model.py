"""The closed-loop model: constants from the theory module, exact scenario numbers, the gap terms sympy finds."""

import math

import sympy as sp

from pptnc_proof.theory.proof.model import ClosedLoopModel, ProofSetting, ProofSymbols, theorem_constants_expr

NUMBERS = dict(s=43.8257, k1=0.3, k2=5.0, c1=0.2, c2=0.37, l1=0.013, l2=0.021, a=2.3, lam=0.07, r1=0.1,
               r2=0.17, rho=0.5, tau_max=300.0, k_min=0.3, c_min=0.2, nodes=11, s0=0.0, d_bar=2.0)


def test_constants_equal_the_theory_module_numerically():
    """Λ2 with γ/T_c = s equals theorem.Lambda2 (asymmetric r1 ≠ r2 ≠ λ), and α, β its α, β."""
    from pptnc_proof.theory.theorem import Lambda2, alpha, beta, theorem_constants
    from pptnc_proof.input.scenarios import resolve_scenario
    from dataclasses import replace

    sym = ProofSymbols.make()
    C = theorem_constants_expr(sym)
    ctrl = replace(resolve_scenario("paper-2dof").controller, r1=0.1, r2=0.17, lam=0.07, l1=0.013, l2=0.021, a=2.3)
    consts = theorem_constants(ctrl)
    values = {sym.s: consts.s, sym.r1: 0.1, sym.r2: 0.17, sym.lam: 0.07, sym.l1: 0.013, sym.l2: 0.021, sym.a: 2.3,
              sym.rho: ctrl.rho, sym.sigma: 1.7, sym.delta: 3.0, sym.d_bar: 2.0, sym.Delta_bar: 71.5,
              sym.k_min: ctrl.k_min, sym.c_min: ctrl.c_min}
    lam1 = 0.013 + 0.021 + 0.5 * (2.3 ** 2 + 71.5 ** 2 + 4.0 + 9.0)
    assert math.isclose(float(C.Lambda2.subs(values)), Lambda2(ctrl, consts.gamma, 1.7, lam1), rel_tol=1e-12)
    assert math.isclose(float(C.alpha.subs(values)), alpha(ctrl), rel_tol=1e-14)
    assert math.isclose(float(C.beta.subs(values)), beta(ctrl), rel_tol=1e-14)


def test_scenario_numbers_are_exact_binary_fractions():
    """0.1 is taken as the double the program holds (not 1/10); Δ̄ = τ_max(1 − tanh 1) exactly."""
    sym = ProofSymbols.make()
    st = ProofSetting.scenario(sym, "x", NUMBERS)
    assert st.values[sym.r1] == sp.Rational(*(0.1).as_integer_ratio()) != sp.Rational(1, 10)
    assert st.values[sym.Delta_bar] == 300 * (1 - sp.tanh(1))
    assert st.fix(sym.k1 + sym.sigma) == st.values[sym.k1] + sym.sigma  # σ stays a variable


def test_gap_terms_and_their_extra_assumptions():
    """The paper's drive: e1·η (vanishes if η = 0), s2(b−1)ς and s2(b−1)g(τ) (vanish if b = 1); the sat drive: s2(b−1)sat(τ)."""
    names = {t.name: t.assumption_text for t in ClosedLoopModel().gap_terms}
    assert names == {"e1*eta": "eta = 0", "s2*(b-1)*varsigma": "b = 1", "s2*(b-1)*g(tau)": "b = 1"}
    names = {t.name for t in ClosedLoopModel(eta_drive="sat").gap_terms}
    assert names == {"e1*eta", "s2*(b-1)*sat(tau)"}


def test_constants_can_be_replaced():
    """A mutant constant set keeps the others and says it is a mutant."""
    sym = ProofSymbols.make()
    C = theorem_constants_expr(sym)
    M = C.replace(beta=sym.c_min, source="mutant: beta = c_min")
    assert M.beta == sym.c_min and M.alpha == C.alpha and M.source.startswith("mutant")
