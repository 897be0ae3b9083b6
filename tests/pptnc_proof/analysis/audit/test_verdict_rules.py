"""The audit's verdict rules, both ways, and its formulas against independent transcriptions.

The pointwise tolerance, the identity
tolerance and the "loose" factor decide on both sides of their thresholds;
the decay term of (62), V (38) and the secant are pinned to numbers worked
by hand; each claim (settling within tol, residual bound, vacuity) comes out
negative on data that fails it; and the "actual closed loop" step of (62)
is fed the actual V̇, not the proof model's.
"""

import math

import numpy as np
import pytest

from pptnc_proof.analysis import audit as audit_pkg
from pptnc_proof.analysis.audit import first_failure, is_vacuous, residual, steps

RNG = np.random.default_rng(7)
T, N = 60, 2
t = np.linspace(0.0, 1.0, T)


def rand(scale=1.0):
    """A random (T, N) array."""
    return scale * RNG.normal(size=(T, N))


# ---------------------------------------------------------------- the decay term of (62)
# (every step's margin against an independent transcription: tests/pptnc_proof/analysis/audit/test_steps.py)


def test_decay_term_of_62_pinned():
    """The decay term of (62) used by the secant and the empirical Λ, at worked numbers."""
    # V = 16: V^{3/4} = 8, V² = 256; s = 2, α = 0.1, β = 0.3: 2(0.8 + 25.6) = 52.8
    assert residual.decay_62(np.array([16.0]), 2.0, 0.1, 0.3)[0] == pytest.approx(52.8, rel=1e-15)
    assert residual.rhs_62(np.array([16.0]), 2.0, 0.1, 0.3, 60.0)[0] == pytest.approx(7.2, rel=1e-13)


def test_lyapunov_terms_and_secant_pinned():
    """V (38) = e1²/2 + s2²/2 + σ̃²/(2λ) at worked numbers; the secant slope and trapezoidal decay by hand."""
    V1, V2, V3 = residual.lyapunov_terms(np.array([2.0]), np.array([3.0]), np.array([4.0]), 0.5)
    assert (V1[0], V2[0], V3[0]) == (2.0, 4.5, 16.0)
    tt = np.array([0.0, 0.5, 1.5])
    V = np.array([[16.0], [1.0], [81.0]])
    mid, slope, decay = residual.secant_vdot(tt, V, 2.0, 0.1, 0.3)
    np.testing.assert_allclose(mid, [0.25, 1.0])
    np.testing.assert_allclose(slope[:, 0], [-30.0, 80.0])
    d = lambda v: 2.0 * (0.1 * v ** 0.75 + 0.1 * v ** 2)  # noqa: E731 - (62) at s = 2, α = 0.1, β = 0.3
    np.testing.assert_allclose(decay[:, 0], [(d(16) + d(1)) / 2, (d(1) + d(81)) / 2], rtol=1e-14)


# ---------------------------------------------------------------- tolerances and verdicts, both sides


def test_pointwise_tolerance_both_sides():
    """A violation of 1e-7 relative fails; one of 1e-11 relative is round-off and holds (RTOL = 1e-9)."""
    lhs = np.full((T, N), 100.0)
    assert steps.check_inequality("x", "", "lemma", t, lhs * (1 + 1e-7), lhs).verdict == "fails"
    assert steps.check_inequality("x", "", "lemma", t, lhs * (1 + 1e-11), lhs).verdict == "holds"
    assert steps.RTOL == 1e-9 and steps.ATOL == 1e-12


def test_identity_tolerance_both_sides():
    """An identity off by 2e-7 of its scale fails; by 5e-8 it holds (1e-7 of the largest summed term)."""
    scale = np.full((T, N), 1e3)
    lhs = np.ones((T, N))
    assert steps.check_identity("i", "", t, lhs + 2e-7 * 1e3, lhs, scale).verdict == "fails"
    assert steps.check_identity("i", "", t, lhs + 5e-8 * 1e3, lhs, scale).verdict == "holds"


def test_loose_factor_both_sides():
    """A constant more than 1000× what the data needs is 'holds-loose'; below that 'holds'; a failure stays 'fails'."""
    lhs, var = np.full((T, N), 1.0), np.zeros((T, N))
    assert steps.check_inequality("x", "", "sampled", t, lhs, var, 1001.0).status == "holds-loose"
    assert steps.check_inequality("x", "", "sampled", t, lhs, var, 999.0).verdict == "holds"
    assert steps.check_inequality("x", "", "sampled", t, lhs, var, 0.5).verdict == "fails"


# ---------------------------------------------------------------- claims


def test_settling_claim_both_sides():
    """Every run settled by T_c: holds (fraction 1); one run never settled (inf) or diverged (NaN): fails."""
    claim = audit_pkg._settling_claim
    ok = claim(np.array([[1.0, 2.0], [3.9, 0.5]]), 4.0, "settling within tol by Tc", "")
    assert ok.holds and ok.holds_fraction == 1.0
    late = claim(np.array([[1.0, 2.0], [4.1, 0.5]]), 4.0, "settling within tol by Tc", "")
    assert not late.holds and late.holds_fraction == 0.5 and late.worst_margin == pytest.approx(-0.1)
    never = claim(np.array([[1.0, np.inf]]), 4.0, "settling within tol by Tc", "")
    diverged = claim(np.array([[np.nan, 1.0]]), 4.0, "settling within tol by Tc", "")
    assert not never.holds and not diverged.holds


def test_vacuity_rule_both_sides():
    """A bound below π is not vacuous; π, above, infinite or NaN is."""
    assert not is_vacuous([0.5, 3.14])
    assert is_vacuous([0.5, math.pi]) and is_vacuous([4.0]) and is_vacuous([math.inf]) and is_vacuous([math.nan])


def _result(verdict):
    return steps.StepResult(equation="(43)", description="d", method="lemma", holds_fraction=1.0, worst_margin=0.0,
                            worst_relative_margin=0.0, worst_time=0.0, worst_joint=0, constant=None,
                            needed_constant=None, tightness=None, verdict=verdict, margins=np.zeros(1))


def test_first_failure_rule():
    """The first failing step wins; with none failing a vacuous bound is named; else no failure."""
    assert first_failure([_result("holds"), _result("fails")], [0.1]).startswith("(43)")
    assert first_failure([_result("holds")], [5.0]).startswith("residual bound vacuous")
    assert first_failure([_result("holds-loose")], [0.1]) is None


# ---------------------------------------------------------------- the actual closed loop's (62)


def test_actual_62_is_fed_the_actual_vdot():
    """With Λ2 the model's own empirical Λ, (62) for the proof model holds exactly while (62) for the actual
    closed loop fails wherever the gap terms are positive: the two steps see different V̇."""
    from pptnc_proof.analysis.audit.features import ClosedLoop
    from pptnc_proof.dynamics.plant import constants_for_scenario
    from pptnc_proof.input.scenarios import resolve_scenario

    scenario = resolve_scenario("paper-2dof-tuned")
    consts = constants_for_scenario(scenario)
    names = [f for f in ClosedLoop.__dataclass_fields__ if f != "t"]
    values = {name: rand() for name in names}
    values["b"] = np.full((T, N), 0.15)
    values["eta"] = np.abs(rand()) * np.sign(values["e1"])  # e1*eta > 0: the gap adds to V-dot
    values["tau_sat"] = values["g_tau"] + values["varsigma"]
    values["ds2"] = (values["F"] - values["e1"] + values["b"] * values["tau_sat"] + values["d"]
                     + values["kappa_eta"] - values["g_tau"] + values["tau"])
    values["de1"] = values["s2"] + values["xi1"] + values["eta"]
    loop = ClosedLoop(t=t, **values)
    sigma = np.array([0.4, 0.9])
    V = sum(residual.lyapunov_terms(loop.e1, loop.s2, sigma - loop.sigma_hat, scenario.controller.lam))
    model = residual.vdot_assumed(loop, sigma, scenario.controller.lam)
    lam2 = residual.empirical_Lambda(model, V, consts.s, consts.alpha, consts.beta)
    results, *_ = audit_pkg._step_stage(scenario, consts, loop, sigma, np.ones(N), np.ones(N), np.ones(N), lam2)
    by_name = {r.equation: r for r in results}
    assert by_name["(62) proof model"].holds
    assert not by_name["(62)"].holds


def test_a_run_not_longer_than_tc_is_an_input_error():
    """duration ≤ T_c: settling by T_c cannot be audited — an input error naming [simulation] duration, raised
    before anything is simulated; without the settling claims (the sweep's use) the same run is accepted."""
    from pptnc_proof.errors import InputError
    from pptnc_proof.input.scenarios import resolve_scenario

    short = resolve_scenario("paper-2dof-tuned").with_simulation(duration=4.0)
    with pytest.raises(InputError, match=r"\[simulation\] duration = 4 s does not exceed Tc = 4 s"):
        audit_pkg.audit(short, samples=0)
    result = audit_pkg.audit(short.with_simulation(duration=0.5), samples=0, settling_claims=False,
                             max_fit_samples=50, sigma_grid=[1.0])
    assert not any(s.equation in ("residual bound by Tc", "settling within tol by Tc") for s in result.step_results)


def test_the_settling_claims_enter_the_verdict():
    """The claims follow the proof's steps and decide the verdict; left out only on request (short runs)."""
    from pptnc_proof.analysis.audit import with_settling_claims

    steps_, claims = [_result("holds")], [_result("holds"), _result("fails")]
    combined = with_settling_claims(steps_, claims)
    assert len(combined) == 3 and combined[-1] is claims[-1]
    assert not all(s.holds for s in combined)                    # a failing claim fails the audit
    assert with_settling_claims(steps_, claims, settling_claims=False) == tuple(steps_)
