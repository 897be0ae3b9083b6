"""The whole proof: every non-gap step proved, gaps refuted and repaired; mutants refuted at the step they break."""

import pytest
import sympy as sp

from pptnc_proof.theory.law import PPTNCLaw
from pptnc_proof.theory.proof import Options, ProofSetting, ProofSymbols, prove
from pptnc_proof.theory.proof.model import theorem_constants_expr

PAPER = dict(s=43.825793, k1=20.0, k2=15.0, c1=1.7, c2=1.7, l1=0.01, l2=0.01, a=2.0, lam=0.1, r1=0.1, r2=0.1,
             rho=0.5, tau_max=300.0, k_min=15.0, c_min=1.7, nodes=11, s0=0.0, d_bar=2.0)

#: Obligations that must be proved (every step of the proof's model, the chain, (62), Lemma 2).
MUST_PROVE = ("derivative", "step.43", "step.44", "step.45", "step.47d", "step.47s", "step.49", "step.52",
              "step.53-56", "step.57", "step.58", "step.59a", "step.59b", "step.59c", "step.59d", "step.59e",
              "step.59f", "step.59g", "step.60", "step.61", "chain", "step.62", "lemma2")


@pytest.fixture(scope="module")
def general_report():
    """The general-mode proof of the paper's law."""
    return prove(ProofSetting.general(ProofSymbols.make()), options=Options(10))


@pytest.mark.slow
def test_general_mode_verdicts(general_report):
    """Every step proved for all parameters; the gaps refuted with replayed counterexamples and repaired."""
    r = general_report
    for ob_id in MUST_PROVE:
        assert r.by_id(ob_id).verdict == "proved", ob_id
    for ob in r.obligations:
        if ob.kind == "gap":
            assert ob.verdict == "refuted" and ob.counterexample["replayed"], ob.id
        if ob.id.endswith(".repaired"):
            assert ob.verdict == "proved", ob.id
    assert r.by_id("assumed.network").verdict == "assumed"
    assert r.exit_code == 1 and r.counts()["unknown"] == 0
    assert r.verdict.startswith("Theorem 1 is proved for plants with unit input gain (b = 1) and η ≡ 0")
    data = r.to_json()
    assert {g["name"] for g in data["derivative"]["gap_terms"]} == {"e1*eta", "s2*(b-1)*varsigma", "s2*(b-1)*g(tau)"}
    for ob in data["obligations"]:
        assert set(ob) >= {"equation", "statement", "latex", "method", "verdict", "counterexample", "assumptions",
                           "solver", "seconds"}


@pytest.mark.slow
def test_scenario_numbers_and_the_input_gain():
    """With the paper's numbers and an input gain range, the verdict names the range and (62) fails for the actual loop."""
    setting = ProofSetting.scenario(ProofSymbols.make(), "paper-2dof", PAPER, b_range=(0.0965, 0.1799))
    r = prove(setting, options=Options(10))
    for ob_id in MUST_PROVE:
        assert r.by_id(ob_id).verdict == "proved", ob_id
    assert r.by_id("step.62.actual").verdict == "refuted"
    assert "b ∈ [0.0965, 0.18]" in r.verdict and "(62) itself fails for the actual closed loop" in r.verdict


def _refuted(report):
    return [ob.id for ob in report.obligations if ob.verdict == "refuted"]


@pytest.mark.slow
def test_mutants_are_refuted_at_the_step_they_break():
    """Teeth: the leakage sign of (30) breaks (49) and (52); dropping (3/2)s2 of (37) breaks the chain;
    β with 4 for 9/2 breaks (59f) in the general mode (ρ near (2/3)^{3/2}) but not at ρ = 1/2, where the
    proof's β is still within what the steps give; α with 2 for 2^{3/4} breaks (59a), (59c); α with 2^{1/2}
    is a *smaller* α, still a valid rate, and is proved."""
    sym = ProofSymbols.make()
    general = ProofSetting.general(sym)
    scenario = ProofSetting.scenario(sym, "paper-2dof", PAPER)
    options = Options(10)

    class FlipLeak(PPTNCLaw):
        def sigma_hat_dot(self, sigma_hat, s2, psi2):
            S = self.symbols
            return S.lam / (2 * S.a ** 2) * s2 ** 2 * psi2 + S.s * (S.r1 * sigma_hat + S.r2 / S.lam * sigma_hat ** 3)

    class NoThreeHalves(PPTNCLaw):
        def xi2_bar(self, s2, sigma_hat, psi2, eta):
            return super().xi2_bar(s2, sigma_hat, psi2, eta) - sp.Rational(3, 2) * s2

    r = prove(scenario, law=FlipLeak(symbols=sym.law), options=options, gaps=False)
    assert _refuted(r) == ["step.49", "step.52", "step.62"] or set(_refuted(r)) >= {"step.49", "step.52"}
    assert r.by_id("step.49").counterexample["values"]["sigma_tilde"] != "0"
    assert r.verdict.startswith("The proof of Theorem 1 does not go through: (49) [step.49]")
    r = prove(scenario, law=NoThreeHalves(symbols=sym.law), options=options, gaps=False)
    assert set(_refuted(r)) == {"chain", "step.62"}
    base = theorem_constants_expr(sym)
    beta4 = base.replace(beta=sp.Min(2 * sym.c_min, 2 * sym.r2 - 4 * sym.rho ** sp.Rational(4, 3) * sym.r2))
    r = prove(general, constants=beta4, options=options, gaps=False)
    assert set(_refuted(r)) == {"step.59f", "step.62"}
    rho = sp.Rational(r.by_id("step.59f").counterexample["values"]["rho"])
    assert sp.Rational(1, 2) < rho < sp.Rational(2, 3) ** sp.Rational(3, 2)
    assert prove(scenario, constants=beta4, options=options, gaps=False).by_id("step.62").verdict == "proved"
    alpha2 = base.replace(alpha=sp.Min(2 * sym.k_min, sym.r1))
    r = prove(general, constants=alpha2, options=options, gaps=False)
    assert set(_refuted(r)) == {"step.59a", "step.59c", "step.62"}
    alpha_sqrt2 = base.replace(alpha=sp.Min(sp.sqrt(2) * sym.k_min, sym.r1))
    assert prove(general, constants=alpha_sqrt2, options=options, gaps=False).by_id("step.62").verdict == "proved"


def test_verdict_names_the_input_gain_range_honestly():
    """A range without 1: 'does not cover b ∈ [...]'; a range through 1 (the nine-joint arm): covered only where b = 1."""
    from pptnc_proof.theory.proof.obligation import Obligation
    from pptnc_proof.theory.proof.prover import _verdict_text

    obs = [Obligation(i, "(62)", "s", "l", "chain", "proved") for i in ("step.62", "step.62.actual.repaired")]
    obs.append(Obligation("gap.eta_invariance", "(34)", "s", "l", "smt", "proved", kind="repair"))
    gaps = [{"extra_assumption": "b = 1"}, {"extra_assumption": "eta = 0"}]
    sym = ProofSymbols.make()
    low = _verdict_text(ProofSetting.scenario(sym, "x", PAPER, b_range=(0.0965, 0.18)), obs, gaps, "g")
    assert "does not cover b ∈ [0.0965, 0.18]" in low and "b ≠ 1 at every one" in low
    through = _verdict_text(ProofSetting.scenario(sym, "x", PAPER, b_range=(0.09, 1.9)), obs, gaps, "sat")
    assert "ranges over [0.09, 1.9]" in through and "b = 1 exactly" in through and "saturated intervals" in through
    stated = _verdict_text(ProofSetting.scenario(sym, "x", PAPER, b_range=(0.0965, 0.18),
                                                 b_sampling="over 7 poses: the stated set"), obs, gaps, "g")
    assert "(b = M_ii⁻¹ over 7 poses: the stated set; b ≠ 1" in stated and "over sampled poses" in low
