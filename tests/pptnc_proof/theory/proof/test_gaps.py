"""The gaps: each term refuted at a replayed state, no small bound suffices, the extra assumption repairs it."""

from fractions import Fraction

import pytest

from pptnc_proof.theory.proof.check import Options
from pptnc_proof.theory.proof.gaps import EPSILON, eta_invariance, gap_obligations
from pptnc_proof.theory.proof.model import ClosedLoopModel, ProofSetting


@pytest.mark.slow
def test_gap_terms_refuted_bounded_repaired():
    """e1·η: refuted at e1 = η = 1, still refuted with |η| ≤ 1e-6, proved with η = 0; likewise b − 1 with b = 1."""
    model = ClosedLoopModel()
    obs = {ob.id: ob for ob in gap_obligations(model, ProofSetting.general(model.sym), Options(10))}
    e1eta = obs["gap.e1*eta"]
    assert e1eta.verdict == "refuted" and e1eta.counterexample["values"] == {"eta": "1", "e1": "1"}
    assert obs["gap.e1*eta.bounded"].verdict == "refuted"
    assert abs(Fraction(obs["gap.e1*eta.bounded"].counterexample["values"]["eta"])) <= Fraction(str(EPSILON))
    assert obs["gap.e1*eta.repaired"].verdict == "proved"
    for name in ("s2*(b-1)*g(tau)", "s2*(b-1)*varsigma"):
        assert obs[f"gap.{name}"].verdict == "refuted" and obs[f"gap.{name}"].counterexample["replayed"]
        assert obs[f"gap.{name}.bounded"].verdict == "refuted"
        assert obs[f"gap.{name}.repaired"].verdict == "proved" and "b = 1" in obs[f"gap.{name}.repaired"].detail


def test_eta_stays_zero_only_without_torque():
    """Paper's drive: η = η̇ = 0 forces τ = 0 (proved); sat drive: it forces |τ| ≤ τ_max (proved)."""
    for drive in ("g", "sat"):
        model = ClosedLoopModel(eta_drive=drive)
        ob = eta_invariance(model, ProofSetting.general(model.sym, drive), Options(5))
        assert ob.verdict == "proved", drive
