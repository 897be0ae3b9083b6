"""The audit pipeline (:func:`audit`): options checked before any simulation, the JSON contract, and on one
short run the rules that combine the stages — "holds" is every claim holding, the first failure is the first
failing claim, the vacuity rule is the bound against π, and the constants are Theorem 1's."""

import math
from dataclasses import replace

import numpy as np
import pytest

from pptnc_proof.analysis.audit import VACUOUS_E1, AuditResult, audit
from pptnc_proof.analysis.audit.steps import StepResult
from pptnc_proof.errors import InputError
from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.theory.theorem import TANH_GAP, theorem_constants


def test_vacuity_threshold_is_pi():
    """A residual bound on |e1| of π rad or more says nothing about tracking."""
    assert VACUOUS_E1 == math.pi


@pytest.mark.parametrize("kwargs", [{"tol": 0.0}, {"tol": -0.01}, {"tol": math.nan}, {"tol": math.inf},
                                    {"samples": -1}, {"samples": True}])
def test_bad_options_are_input_errors_before_simulating(kwargs):
    """A non-positive or non-finite tolerance and a negative or boolean sample count are refused (exit 2)."""
    with pytest.raises(InputError):
        audit(resolve_scenario("paper-2dof-tuned"), **kwargs)


def _step(verdict="holds", margin=0.5):
    return StepResult(equation="(43)", description="d", method="sampled", holds_fraction=1.0,
                      worst_margin=margin, worst_relative_margin=margin, worst_time=1.0, worst_joint=0,
                      constant=None, needed_constant=None, tightness=None, verdict=verdict,
                      margins=np.array([margin]))


def test_json_replaces_nan_and_inf_by_null_and_numpy_by_python():
    """to_json(): NaN/inf → None, numpy scalars and arrays → Python numbers and lists, gaps as term/max pairs."""
    result = AuditResult(scenario="x", holds=np.bool_(True), vacuous=False, first_failure=None,
                         constants={"gamma": np.float64(175.3), "bound": [np.inf, 1.0], "n": np.int64(2),
                                    "arr": np.array([0.5, np.nan])},
                         step_results=(_step(),), gaps={"e1*eta": 0.25}, settling={"guaranteed": math.nan},
                         observed_max_abs_error_after_Tc=math.inf, tradeoff={})
    data = result.to_json()
    assert data["holds"] is True and data["constants"]["gamma"] == 175.3 and type(data["constants"]["n"]) is int
    assert data["constants"]["bound"] == [None, 1.0] and data["constants"]["arr"] == [0.5, None]
    assert data["settling"]["guaranteed"] is None and data["observed_max_abs_error_after_Tc"] is None
    assert data["gaps"] == [{"term": "e1*eta", "max_abs": 0.25}] and data["steps"][0]["equation"] == "(43)"


@pytest.fixture(scope="module")
def short_audit():
    """A 4.5 s audit of the tuned two-joint design with asymmetric l1 ≠ l2, r1 ≠ r2 ≠ λ, τ_max = (300, 210) and
    a small fit."""
    base = resolve_scenario("paper-2dof-tuned")
    scenario = (replace(base, arm=replace(base.arm, tau_max=(300.0, 210.0))).with_simulation(duration=4.5)
                .with_controller(l1=0.013, l2=0.021, r2=0.17, lam=0.07))
    return scenario, audit(scenario, samples=0, max_fit_samples=100, sigma_grid=[1.0, 30.0])


@pytest.mark.slow
def test_verdict_combines_every_claim(short_audit):
    """holds = every step (the settling claim last) holds; the first failure is the first failing step, else the
    vacuity note when the bound is ≥ π; vacuous = a bound on |e1| that is infinite or ≥ π."""
    _, r = short_audit
    assert [s.equation for s in r.step_results[-2:]] == ["residual bound by Tc", "settling within tol by Tc"]
    assert r.holds == all(s.holds for s in r.step_results)
    bound = np.asarray(r.constants["per_joint"]["residual_bound_e1"], dtype=float)
    assert r.vacuous == (not (np.all(np.isfinite(bound)) and bound.max() < math.pi))
    failing = [s for s in r.step_results if not s.holds]
    if failing:
        assert r.first_failure.startswith(failing[0].equation)
    elif r.vacuous:
        assert r.first_failure.startswith("residual bound vacuous")
    else:
        assert r.first_failure is None


@pytest.mark.slow
def test_constants_are_theorem_1s_with_the_fitted_bounds(short_audit):
    """γ, s, α, β are theorem_constants'; per joint i, Δ̄_i = τ_max,i (1 − tanh 1) of its own limit and Λ1, Λ2
    follow Theorem 1 term by term at that joint's fitted σ_i, δ_i and d̄_i (hand formula with l1 ≠ l2,
    r1 ≠ r2 ≠ λ); the headline numbers are the worst joint's."""
    scenario, r = short_audit
    c = scenario.controller
    k = theorem_constants(c)
    s = k.gamma / c.Tc
    data = r.to_json()["constants"]
    per = data["per_joint"]
    for key in ("alpha", "beta", "gamma", "s", "gamma_required", "guaranteed_settling_time"):
        assert data[key] == pytest.approx(getattr(k, key), rel=1e-12)
    assert per["Delta_bar"] == pytest.approx([300 * TANH_GAP, 210 * TANH_GAP], rel=1e-12)
    for i in range(2):
        sigma, delta, d_bar = per["sigma"][i], per["delta"][i], per["d_bar_used"][i]
        lam1 = 0.013 + 0.021 + 0.5 * (c.a ** 2 + per["Delta_bar"][i] ** 2 + d_bar ** 2 + delta ** 2)
        lam2 = (s / 2 * 0.1 / 0.07 * sigma ** 2 + s / 4 * 0.1 * 27 / 64 + s / 12 * 0.17 / 0.07 ** 2 * sigma ** 4
                + 3 * s / 4 * 0.17 / (0.07 ** 2 * c.rho ** 4) * sigma ** 4 + lam1)
        assert per["Lambda1"][i] == pytest.approx(lam1, rel=1e-9)
        assert per["Lambda2"][i] == pytest.approx(lam2, rel=1e-9)
    assert data["Lambda2"] == pytest.approx(max(per["Lambda2"])) and data["Delta_bar"] == pytest.approx(300 * TANH_GAP)


@pytest.mark.slow
def test_each_step_shows_its_proof_verdict(short_audit):
    """Next to each sampled margin: the verdict for all states — the steps proved, (62) of the actual loop
    refuted although it holds on the samples; the secant and the settling claims have no proof counterpart."""
    from pptnc_proof.analysis.audit import _with_proof
    from pptnc_proof.analysis.audit.steps import AUDIT_KEYS

    scenario, r = short_audit
    assert all(s.proof == "not checked" for s in r.step_results)  # the library default: no proof check
    results = _with_proof(r.step_results, scenario.controller)
    by_eq = {s.equation: s for s in results}
    for label in ("(43)", "(44)", "(45)", "(49)", "(58)", "(60)", "(61)", "(62) proof model"):
        assert by_eq[label].proof.startswith("proved ("), label
    assert by_eq["(62)"].proof.startswith("refuted")
    assert by_eq["(38)-(62) decomposition"].proof == "proved (identity, for all states)"
    assert by_eq["(62) secant"].proof == "no step of the proof"
    assert all(s.proof == "no step of the proof" for s in results if s.equation not in AUDIT_KEYS)
    assert sum(1 for s in results if s.equation == "(52)-(57)" and s.proof.startswith("proved")) == 3
    assert all("proof" in step for step in replace(r, step_results=tuple(results)).to_json()["steps"])
