"""Theorem 1′: the new steps proved, each twin refuted, the chain to (62′) exact, mutants of its constants caught."""

from dataclasses import replace

import pytest
import sympy as sp

from pptnc_proof.theory.proof import Options, ProofSetting, ProofSymbols, prove
from pptnc_proof.theory.proof.check import discharge
from pptnc_proof.theory.proof.theorem1p import (NEW_STEPS, T1pSymbols, _discharge_b, _teeth, chain_residual_1p,
                                                family_obligation, gap_form_obligation, setting_1p,
                                                theorem1p_constants_expr, theorem1p_model,
                                                theorem1p_steps, theorem1p_twins)
from pptnc_proof.theory.proof.symbolic import identically_zero

PAPER = dict(s=43.825793, k1=20.0, k2=15.0, c1=1.7, c2=1.7, l1=0.01, l2=0.01, a=2.0, lam=0.1, r1=0.1, r2=0.1,
             rho=0.5, tau_max=300.0, k_min=15.0, c_min=1.7, nodes=11, s0=0.0, d_bar=2.0,
             b_lo=0.0965, D_bar=300.0 * (1 - 0.0965), Tc=4.0, guaranteed_settling_time_1p=1.7412)
OPT = Options(10)


@pytest.fixture(scope="module")
def general():
    """The general-mode model, setting and steps of Theorem 1′ (paper's drive)."""
    model, X = theorem1p_model("g")
    setting = setting_1p(ProofSetting.general(model.sym), model.sym, X)
    setting = replace(setting, hypotheses=setting.hypotheses + (sp.Ge(X.D, model.sym.tau_max * (1 - X.b_lo)),))
    steps = {st.id: st for st in theorem1p_steps(model, X)}
    return model, X, setting, steps


def steps_of(model, X):
    """Theorem 1′'s steps by id."""
    return {st.id: st for st in theorem1p_steps(model, X)}


def test_new_steps_and_the_chain_is_exact(general):
    """The six new steps are in the chain, 59b and 59d are replaced, and the residual N is identically 0."""
    model, X, _, steps = general
    assert set(NEW_STEPS) <= set(steps) and "59b" not in steps and "59d" not in steps
    assert identically_zero(sp.expand(chain_residual_1p(model, X, list(steps.values()))))


def test_gap_form_is_the_sum_of_the_gap_terms(general):
    """V̇ − V̇_proof = e1η + (b − 1)s2 sat(τ) once ς = sat − g (both drives)."""
    model, _, setting, _ = general
    assert gap_form_obligation(model, setting).verdict == "proved"
    sat_model, _ = theorem1p_model("sat")
    assert gap_form_obligation(sat_model, setting).verdict == "proved"


def test_input_gain_step_proved(general):
    """(b − 1)s2 sat(τ) ≤ D̄|s2| for the law's τ, whatever the sign of ξ̄2 (three small parts, all proved)."""
    model, X, setting, steps = general
    ob = _discharge_b(steps["1p.b"], setting, model, OPT, X)
    assert ob.verdict == "proved" and "every torque t" in ob.detail and ob.detail.count("proved") == 3


@pytest.mark.slow
def test_input_gain_twin_refuted(general):
    """With the torque's sign flipped (sat(−τ)) z3 finds a state that the exact replay confirms, in the general
    mode and for a joint whose b_lo ≥ 1 (b is not bounded above); the search goes through tanh: slow."""
    model, X, setting, _ = general
    twin = dict((k, (t, w)) for k, t, w in theorem1p_twins(model, X))["1p.b"]
    teeth = _teeth("1p.b", twin[0], twin[1], setting, model, OPT, X)
    assert teeth.verdict == "proved" and teeth.counterexample["replayed"]
    high = setting_1p(ProofSetting.scenario(model.sym, "x", dict(PAPER, tau_max=135.0, b_lo=1.43, D_bar=309.0)),
                      model.sym, X)
    assert discharge(steps_of(model, X)["1p.b"], high, model, OPT).verdict == "proved"  # b ≥ 1.43: slack
    teeth = _teeth("1p.b", twin[0], twin[1], high, model, OPT, X)
    assert teeth.verdict == "proved" and teeth.counterexample["replayed"]


def test_b_bound_needs_b_lo():
    """Without ``b ≥ b_lo`` the torque part fails (b → 0 with a saturated torque): the hypothesis is used."""
    model, X = theorem1p_model("g")
    S = model.sym
    t = sp.Symbol("t", real=True)
    goal = sp.Le((S.b - 1) * S.s2 * model.law.sat(t), X.D * sp.Abs(S.s2))
    from pptnc_proof.theory.proof.check import prove_relation

    hyps = [sp.Le(S.s2 * t, 0), sp.Ge(X.D, S.tau_max * (1 - X.b_lo))]
    assert prove_relation(goal, hyps, OPT, identity_first=False)["verdict"] == "refuted"
    assert prove_relation(goal, hyps + [sp.Ge(S.b, X.b_lo)], OPT, identity_first=False)["verdict"] == "proved"


@pytest.mark.parametrize("step_id", ["1p.eta", "1p.b.young", "1p.eta.young", "59b'", "59d'"])
def test_each_new_step_proved_and_its_twin_refuted(general, step_id):
    """Every other new step is proved (lemma or z3) and its mutated twin refuted with a replayed state."""
    model, X, setting, steps = general
    assert discharge(steps[step_id], setting, model, OPT).verdict == "proved"
    twins = {k: (t, w) for k, t, w in theorem1p_twins(model, X)}
    twin, what = twins[step_id]
    teeth = _teeth(step_id, twin, what, setting, model, OPT, X)
    assert teeth.verdict == "proved", teeth.detail
    assert teeth.counterexample["replayed"]


def test_family_proved_for_every_constant(general):
    """No (62)-form bound with V (38) holds without |η| ≤ η̄: the family is proved for all α′, β′, Λ′."""
    model, _, setting, _ = general
    ob = family_obligation(model, setting, OPT)
    assert ob.verdict == "proved" and "whole family" in ob.detail


def test_constants_come_from_the_theory_module():
    """β′ = min{c_min, 2r2 − (9/2)ρ^{4/3}r2} and Λ2′ − Λ2 = (3/4)(s c_min)^{−1/3}(D̄^{4/3} + η̄^{4/3})."""
    from pptnc_proof.theory.proof.model import theorem_constants_expr

    sym, X = ProofSymbols.make(), T1pSymbols.make()
    C1, C1p = theorem_constants_expr(sym), theorem1p_constants_expr(sym, X)
    assert sp.simplify(C1p.beta - sp.Min(sym.c_min, 2 * sym.r2 - sp.Rational(9, 2) * sym.rho ** sp.Rational(4, 3)
                                         * sym.r2)) == 0
    extra = sp.Rational(3, 4) * (sym.s * sym.c_min) ** sp.Rational(-1, 3) * (
        X.D ** sp.Rational(4, 3) + X.eta_bar ** sp.Rational(4, 3))
    assert sp.simplify(C1p.Lambda2 - C1.Lambda2 - extra) == 0
    assert C1p.alpha == C1.alpha and "constants_expr_1p" in C1p.source


def test_scenario_numbers_fix_b_lo_and_D_but_not_eta_bar():
    """Scenario mode: b_lo and D̄ are the file's exact binary fractions; η̄ stays a variable (every η̄ ≥ 0)."""
    sym, X = ProofSymbols.make(), T1pSymbols.make()
    setting = setting_1p(ProofSetting.scenario(sym, "x", PAPER), sym, X)
    assert float(setting.values[X.b_lo]) == 0.0965 and float(setting.values[X.D]) == PAPER["D_bar"]
    assert X.eta_bar not in setting.values


@pytest.mark.parametrize("mutation", ["beta_gain_branch_2c", "lambda_b_dropped", "lambda_eta_halved"])
def test_constant_mutants_are_caught(mutation):
    """A wrong β′ breaks 59b′; Λ2′ without Λ_b or with Λ_η halved breaks the chain (a replayed N > 0).

    Scenario numbers with c_min = 0.01 < 2r2 − (9/2)ρ^{4/3}r2, so that β′ is on its gain branch.
    """
    from pptnc_proof.theory.proof.check import prove_relation

    sym, X = ProofSymbols.make(), T1pSymbols.make()
    base = theorem1p_constants_expr(sym, X)
    third = sp.Rational(3, 4) * (sym.s * sym.c_min) ** sp.Rational(-1, 3)
    changes = {
        "beta_gain_branch_2c": dict(beta=sp.Min(2 * sym.c_min, 2 * sym.r2 - sp.Rational(9, 2) * sym.rho
                                                ** sp.Rational(4, 3) * sym.r2)),
        "lambda_b_dropped": dict(Lambda2=base.Lambda2 - third * X.D ** sp.Rational(4, 3)),
        "lambda_eta_halved": dict(Lambda2=base.Lambda2 - third * X.eta_bar ** sp.Rational(4, 3) / 2),
    }[mutation]
    numbers = dict(PAPER, c1=0.01, c2=0.01, c_min=0.01)
    model, _ = theorem1p_model("g", constants=base.replace(**changes), X=X)
    setting = setting_1p(ProofSetting.scenario(sym, "x", numbers), sym, X)
    if mutation.startswith("beta"):
        good, _ = theorem1p_model("g", constants=base, X=X)
        for m, verdict in ((model, "refuted"), (good, "proved")):
            step = {st.id: st for st in theorem1p_steps(m, X)}["59b'"]
            assert discharge(step, setting, m, OPT).verdict == verdict
        return
    N = sp.expand(setting.fix(chain_residual_1p(model, X, theorem1p_steps(model, X))))
    assert not identically_zero(N)
    res = prove_relation(sp.Le(N, 0, evaluate=False), [], OPT, identity_first=False)
    assert res["verdict"] == "refuted" and res["counterexample"]["replayed"]


@pytest.mark.slow
def test_prove_theorem_1p_general_every_obligation_proved():
    """``prove(..., theorem="1'")``: every obligation proved or assumed, with a verdict naming b_lo and η̄."""
    report = prove(ProofSetting.general(ProofSymbols.make()), options=OPT, theorem="1'")
    assert report.exit_code == 0 and report.theorem == "1'"
    assert report.counts()["refuted"] == 0 and report.counts()["unknown"] == 0
    kinds = [ob.kind for ob in report.obligations]
    assert kinds.count("teeth") == len(NEW_STEPS)
    assert "Theorem 1′ is proved for every parameter" in report.verdict and "η̄ cannot be dropped" in report.verdict


def test_unknown_theorem_is_rejected():
    """Only Theorem 1 and Theorem 1′ exist."""
    with pytest.raises(ValueError):
        prove(ProofSetting.general(ProofSymbols.make()), theorem="2")
