"""The converged reference of the law and the digital schemes against it (analysis/fidelity.py)."""

import math

import numpy as np
import pytest

from pptnc_proof.analysis.fidelity import (Agreement, Outcome, converged_reference, fidelity_starts,
                                           fidelity_study, outcome, run_scheme)
from pptnc_proof.errors import InputError
from pptnc_proof.input.scenarios import resolve_scenario

#: The starts of the law-vs-implementation finding: the held 5 ms scheme winds up there, the law settles.
TABLE_STARTS = (np.array([[1.0, -0.6], [-0.49, 0.29]]), np.array([[0.0, 0.0], [0.009, 0.107]]))


def _short():
    """paper-2dof-tuned with a 4.1 s run (T_c = 4 s)."""
    return resolve_scenario("paper-2dof-tuned").with_simulation(duration=4.1)


def _outcome(settles, error, settle, saturated, diverged=None):
    B = len(settles)
    return Outcome(settles=np.array(settles), error_after_Tc=np.array(error, dtype=float),
                   settling_time=np.array(settle, dtype=float), saturated_fraction=np.array(saturated, dtype=float),
                   divergence_time=np.full(B, np.nan) if diverged is None else np.array(diverged, dtype=float),
                   tol=0.01, Tc=4.0)


def test_agreement_checks_every_metric_both_ways():
    """Two outcomes agree only when settling, error, settling time and saturation all agree; diverged never."""
    base = _outcome([True, True, False, True], [1e-3, 2e-4, 1.0, 5e-4], [1.0, 2.0, math.inf, 3.0],
                    [0.1, 0.2, 1.0, 0.0])
    agreement = Agreement()
    np.testing.assert_array_equal(base.agrees_with(base, agreement), [True] * 4)
    other = _outcome([True, False, False, False], [1.04e-3, 2e-4, 1.0, np.nan], [1.015, 2.0, math.inf, np.nan],
                     [0.105, 0.2, 1.0, np.nan], diverged=[np.nan, np.nan, np.nan, 2.5])
    np.testing.assert_array_equal(base.agrees_with(other, agreement), [True, False, True, False])
    tight = Agreement(error_rtol=0.01, error_atol=0.0, settling_atol=0.01, saturation_atol=0.001)
    np.testing.assert_array_equal(base.agrees_with(other, tight), [False, False, True, False])
    assert base.differences(other)["settles_disagree"] == 2


def test_outcome_of_a_record_on_the_control_grid():
    """settles / error after T_c / settling time / saturation from the rows of a record, grid-thinned; the
    held scheme at 5 ms fails from the first finding start (saturated, far from the reference)."""
    from pptnc_proof.dynamics.simulate import simulate

    scenario = _short().with_simulation(eta_update="held")
    record = simulate(scenario, batch_initial=TABLE_STARTS, keep=("e1", "tau"))
    result = outcome(record, 0.01, grid=2)
    assert result.samples == 2 and not result.diverged.any()
    t, e1 = record.t[::2], np.abs(record.e1[::2])
    np.testing.assert_allclose(result.error_after_Tc, np.max(e1[t >= 4.0], axis=(0, 2)))
    assert (result.settles == (result.settling_time <= 4.0)).all()
    assert not result.settles[0] and result.error_after_Tc[0] > 1.0 and result.saturated_fraction[0] > 0.9


@pytest.mark.slow
def test_converged_reference_reports_its_step_and_cannot_tell_when_resolutions_disagree():
    """At 2.5 and 1.25 ms the nominal start's worst error after T_c differs between the two resolutions: with
    zero tolerances the ladder stops at h_min without converging (verdict None: cannot tell, not False); with
    loose tolerances it reports convergence at h = 1.25 ms checked against 2.5 ms. A budget stops it after one
    level (reported)."""
    scenario = _short()
    ref = converged_reference(scenario, None, agreement=Agreement(0.0, 0.0, 0.0, 0.0), h0=0.0025, h_min=0.00125)
    assert not ref.all_converged and ref.reason == "h_min" and ref.settles() == [None]
    assert "not converged" in ref.system and ref.differences["error_after_Tc_rel"] > 0
    loose = converged_reference(scenario, None, agreement=Agreement(1.0, 1.0, 10.0, 1.0), h0=0.0025,
                                h_min=0.00125)
    assert loose.all_converged and loose.reason == "converged" and loose.settles() == [True]
    assert loose.h_checked == pytest.approx(2 * loose.h) and loose.grid_dt == 0.005
    # the IMEX reference: the implicit η and σ̂ updates at the step h, the arm by RK4
    assert loose.record.mode == "digital" and loose.record.eta_update == "implicit" and loose.record.dt == loose.h
    assert loose.h == 0.00125
    assert loose.system == "the law (continuous, converged at h = 0.00125 s, checked against 0.0025 s)"
    assert loose.record.t[1] == pytest.approx(0.005)  # rows on the control-period grid
    data = loose.to_json()
    assert data["converged"] == 1 and [level["h"] for level in data["ladder"]] == [0.0025, 0.00125]
    budget = converged_reference(scenario, None, h0=0.0025, max_seconds=1e-6)
    assert budget.reason == "budget" and len(budget.ladder) == 1 and budget.h_checked is None
    assert budget.settles() == [None]


def test_converged_reference_rejects_bad_steps_and_short_runs():
    """h0/h_min must be T_s/2^j; a run shorter than T_c cannot judge settling by T_c."""
    scenario = _short()
    with pytest.raises(InputError, match="h0 = 0.003 must be the control period"):
        converged_reference(scenario, h0=0.003)
    with pytest.raises(InputError, match="h_min"):
        converged_reference(scenario, h0=0.00125, h_min=0.0025)
    with pytest.raises(InputError, match="shorter than Tc"):
        converged_reference(scenario.with_simulation(duration=3.0))
    with pytest.raises(InputError, match="shorter than Tc"):
        run_scheme(scenario.with_simulation(duration=3.0))


def test_schemes_named_and_starts_nominal_first():
    """run_scheme names its system; the study's starts are the nominal start then box draws."""
    scenario = _short()
    q0, dq0 = fidelity_starts(scenario, 3, 1)
    assert q0.shape == (4, 2)
    np.testing.assert_array_equal(q0[0], [0.0, 0.4])
    run, record = run_scheme(scenario.with_simulation(duration=4.0), (q0, dq0), eta_update="implicit")
    assert run.system == "the 5 ms implementation, scheme implicit" and record.scheme == "implicit"
    assert record.system == "the 5 ms implementation, scheme implicit"
    explicit, record = run_scheme(scenario.with_simulation(duration=4.0), (q0, dq0), eta_update="explicit")
    assert explicit.outcome.diverged.all() and record is None and explicit.outcome.worst_error() == math.inf


@pytest.mark.slow
def test_fidelity_study_small_box_reference_and_default_scheme_agree():
    """paper-2dof-tuned on the two starts of the law-vs-implementation finding and two box draws:
    the converged law settles from all; the default scheme agrees with it on every start; held fails on
    the two finding starts (so those are discretization failures of held, not of the law)."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=5.0)
    box = fidelity_starts(scenario, 2, 3)
    starts = (np.vstack([TABLE_STARTS[0], box[0]]), np.vstack([TABLE_STARTS[1], box[1]]))
    study = fidelity_study(scenario, starts, schemes=("held", "implicit"), periods=(), h0=0.000625)
    ref = study.reference
    assert ref.all_converged and ref.outcome.settles.all()
    default = next(run for run in study.schemes if run.eta_update == scenario.simulation.eta_update)
    assert study.agrees(default).all()
    held = next(run for run in study.schemes if run.eta_update == "held")
    assert set(study.discretization_failures(held)) >= {0, 1}
    assert "implicit" in study.agreeing_schemes() and "held" not in study.agreeing_schemes()


def test_a_scheme_agrees_with_the_law_only_when_its_answer_is_the_laws():
    """Both miss tol by a hair: agree; a scheme failing by 50 rad where the law misses by 1.4e-3 rad does not;
    a diverged start never agrees with a law that does not diverge; an unconverged reference agrees with nothing."""
    from pptnc_proof.analysis.fidelity import ConvergedRun, FidelityStudy, SchemeRun

    law = _outcome([False, False, True, True], [0.0114, 0.0114, 4e-4, 4e-4], [math.inf, math.inf, 1.0, 1.2],
                   [0.0, 0.0, 0.1, 0.1])
    reference = ConvergedRun(record=None, h=1.5625e-4, h_checked=3.125e-4, converged=np.array([True, True, True,
                             False]), outcome=law, outcome_checked=law, agreement=Agreement(), differences={},
                             ladder=[], grid_dt=0.005, reason="h_min", seconds=1.0)
    scheme = _outcome([False, False, False, True], [0.0116, 50.2, np.nan, 4e-4], [math.inf, math.inf, np.nan, 1.2],
                      [0.0, 1.0, np.nan, 0.1], diverged=[np.nan, np.nan, 0.03, np.nan])
    run = SchemeRun("held", "held", 0.005, 1, scheme, 0.1)
    study = FidelityStudy("s", np.zeros((4, 2)), np.zeros((4, 2)), 0.01, reference, [run])
    np.testing.assert_array_equal(study.agrees(run), [True, False, False, False])
    assert study.error_ratio(run) == math.inf and list(study.discretization_failures(run)) == [2]
    assert study.agreeing_schemes() == []
    data = study.to_json()
    assert data["schemes"][0]["per_start"]["error_after_Tc"][2] is None
    assert data["reference_verdicts"] == [False, False, True, None]
