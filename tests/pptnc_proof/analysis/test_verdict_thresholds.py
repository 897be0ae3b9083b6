"""Each tolerance behind a verdict, just inside and just outside: fidelity's agreement, tune's target,
the audit's settling fraction (only members settled by T_c count).

Every threshold is probed at ``value·(1 ± 1e-6)`` (or ``± 1e-6`` absolute where the threshold is 0), so a
threshold loosened or tightened by any factor worth noticing turns one of the two assertions.
"""

import math
import types

import numpy as np
import pytest

from pptnc_proof.analysis.audit.settling import MonteCarloResult
from pptnc_proof.analysis.fidelity import Agreement, FidelityStudy, Outcome
from pptnc_proof.analysis.tune.verify import Verification

EPS = 1e-6


def _outcome(error=1e-3, settling=1.0, saturation=0.2, settles=True, diverged=False, tol=0.01, Tc=4.0):
    """A one-start Outcome."""
    return Outcome(settles=np.array([settles]), error_after_Tc=np.array([error]),
                   settling_time=np.array([settling]), saturated_fraction=np.array([saturation]),
                   divergence_time=np.array([2.0 if diverged else math.nan]), tol=tol, Tc=Tc)


def _agree(a, b, agreement=None):
    """The one start's agreement."""
    return bool(a.agrees_with(b, agreement or Agreement())[0])


def test_the_default_agreement_tolerances():
    """The documented numbers: 5 % + 1e-5 rad on the error, 0.02 s on settling, 0.01 on saturation."""
    assert Agreement().as_dict() == {"error_rtol": 0.05, "error_atol": 1e-5, "settling_atol_s": 0.02,
                                     "saturation_atol": 0.01}


def test_settling_time_agreement_is_0_02_s():
    """Settling times 0.02 s apart (less a hair) agree; a hair more than 0.02 s does not."""
    base = _outcome(settling=1.0)
    assert _agree(base, _outcome(settling=1.0 + 0.02 * (1 - EPS)))
    assert not _agree(base, _outcome(settling=1.0 + 0.02 * (1 + EPS)))
    assert _agree(_outcome(settling=math.inf), _outcome(settling=math.inf))   # both never settle
    assert not _agree(_outcome(settling=math.inf), base)


def test_error_agreement_is_atol_plus_rtol():
    """|a − b| ≤ 1e-5 + 0.05·max(|a|, |b|): just inside agrees, just outside does not."""
    a = 1e-3
    # b = a + d with d = atol + rtol*b  =>  b = (a + atol) / (1 - rtol)
    b_edge = (a + 1e-5) / (1 - 0.05)
    assert _agree(_outcome(error=a), _outcome(error=a + (b_edge - a) * (1 - EPS)))
    assert not _agree(_outcome(error=a), _outcome(error=a + (b_edge - a) * (1 + EPS)))


def test_saturation_agreement_is_0_01():
    """Saturated fractions 0.01 apart (less a hair) agree; more do not."""
    assert _agree(_outcome(saturation=0.2), _outcome(saturation=0.2 + 0.01 * (1 - EPS)))
    assert not _agree(_outcome(saturation=0.2), _outcome(saturation=0.2 + 0.01 * (1 + EPS)))


def test_agreement_needs_the_same_settling_verdict_and_no_divergence():
    """A different settling verdict or a diverged start never agrees, whatever the numbers."""
    assert not _agree(_outcome(), _outcome(settles=False))
    assert not _agree(_outcome(), _outcome(diverged=True))


def _study_agrees(ref, mine, tol=0.01, converged=True):
    """FidelityStudy.agrees on one start, without a study around it."""
    study = types.SimpleNamespace(reference=types.SimpleNamespace(outcome=ref, converged=np.array([converged])),
                                  tol=tol)
    return bool(FidelityStudy.agrees(study, types.SimpleNamespace(outcome=mine))[0])


def test_a_scheme_agrees_with_the_reference_within_tol():
    """The implementation's answer is the law's when its worst error is within tol of the law's."""
    ref = _outcome(error=0.004)
    assert _study_agrees(ref, _outcome(error=0.004 + 0.01 * (1 - EPS)))
    assert not _study_agrees(ref, _outcome(error=0.004 + 0.01 * (1 + EPS)))
    assert not _study_agrees(ref, _outcome(error=0.004), converged=False)       # reference not converged
    assert not _study_agrees(ref, _outcome(error=0.004, settles=False))


def _verification(error, target=0.0017):
    """A Verification whose re-simulated worst error is ``error`` against ``target`` (rad)."""
    return Verification(row=1, design={}, text="", scenario=None,
                        screen=types.SimpleNamespace(admissible=True, codes=()), check={"passed": True},
                        scores={"error": error}, held_out={}, target=types.SimpleNamespace(value=target))


def test_tunes_target_is_met_only_up_to_the_target():
    """error ≤ target meets it; a hair above does not; NaN or inf (a diverged start) never does."""
    target = 0.0017453292519943296
    assert _verification(target * (1 - EPS), target).target_met
    assert _verification(target, target).target_met
    assert not _verification(target * (1 + EPS), target).target_met
    assert not _verification(10 * target, target).target_met
    assert not _verification(math.nan, target).target_met and not _verification(math.inf, target).target_met
    assert _verification(target * 0.5, target).ok
    failing = _verification(target * 0.5, target)
    failing.passed = False
    assert not failing.ok


def _mc(settling, diverged=None, Tc=4.0):
    """A MonteCarloResult with these per-member (one-joint) settling times."""
    settling = np.asarray(settling, dtype=float)[:, None]
    B = settling.shape[0]
    div = np.zeros(B, dtype=bool) if diverged is None else np.asarray(diverged)
    return MonteCarloResult(q0=np.zeros((B, 1)), dq0=np.zeros((B, 1)), diverged=div,
                            divergence_time=np.where(div, 1.0, np.nan), settling_tol=settling,
                            settling_residual=settling, saturated_fraction=np.zeros(B),
                            max_abs_error_after_Tc=np.zeros(B), tol=0.01, residual_e1=0.1, Tc=Tc)


def test_fraction_meeting_Tc_counts_only_members_settled_by_Tc():
    """Settled at T_c (and a hair before) counts; a hair after T_c, at 2 T_c, never or diverged does not."""
    Tc = 4.0
    mc = _mc([Tc * (1 - EPS), Tc, Tc * (1 + EPS), 2 * Tc, math.inf, 1.0], diverged=[0, 0, 0, 0, 0, 1], Tc=Tc)
    assert mc.fraction_meeting_Tc() == pytest.approx(2 / 6)
    assert _mc([1.0, 2.0], Tc=Tc).fraction_meeting_Tc() == 1.0
    assert _mc([Tc * 1.5, 2 * Tc], Tc=Tc).fraction_meeting_Tc() == 0.0


def test_the_slowest_joint_decides_a_member():
    """A member meets T_c only when every joint settles by T_c."""
    mc = _mc([1.0])
    two = MonteCarloResult(**{**mc.__dict__, "q0": np.zeros((1, 2)), "dq0": np.zeros((1, 2)),
                              "settling_tol": np.array([[1.0, 4.0 * (1 + EPS)]])})
    assert two.fraction_meeting_Tc() == 0.0
