"""Tests of pptnc_proof.analysis.checker: each condition broken alone gives its code."""

import json
import math
from dataclasses import replace

import pytest

from pptnc_proof.analysis.checker import (RHO_MAX, bang_bang_time, check, loop_analysis)
from pptnc_proof.input.scenarios import EXAMPLES_DIR, resolve_scenario


@pytest.fixture(scope="module")
def tuned():
    return resolve_scenario("paper-2dof-tuned")


def codes(report, severity="violation"):
    """The codes of a report's findings of one severity."""
    pool = report.violations if severity == "violation" else report.warnings
    return {f.code for f in pool if f.severity == severity}


def test_tuned_is_valid(tuned):
    """paper-2dof-tuned satisfies every hypothesis and practical condition (no violation)."""
    report = check(tuned)
    assert report.valid and codes(report) == set()
    assert "settling-bound-conservative" in codes(report, "info")


@pytest.mark.parametrize("change, code", [
    ({"p": 1.2}, "p-range"),
    ({"p": 0.0}, "p-range"),
    ({"q": 0.9}, "q-range"),
    ({"phi": 1.0}, "phi-range"),
    ({"rho": -0.1}, "rho-range"),
    ({"k1": 0.0}, "gain-nonpositive"),
    ({"k2": -1.0}, "gain-nonpositive"),
    ({"c1": 0.0}, "gain-nonpositive"),
    ({"a": -2.0}, "gain-nonpositive"),
    ({"l1": 0.0}, "gain-nonpositive"),
    ({"l2": -0.01}, "gain-nonpositive"),
    ({"r1": 0.0}, "gain-nonpositive"),
    ({"r2": 0.0}, "gain-nonpositive"),
    ({"lam": 0.0}, "gain-nonpositive"),
    ({"Tc": -4.0}, "gain-nonpositive"),
])
def test_hypothesis_broken_alone(tuned, change, code):
    """Breaking one hypothesis of Theorem 1 gives exactly that violation code."""
    report = check(tuned.with_controller(**change))
    assert codes(report) == {code}
    (finding,) = report.violations
    assert finding.parameter in change or code != "gain-nonpositive"
    assert finding.suggestion


def test_rho_range_makes_beta_nonpositive(tuned):
    """ρ ≥ (2/3)^{3/2} is the only way (with positive gains) to make β ≤ 0: both codes are reported."""
    report = check(tuned.with_controller(rho=RHO_MAX * 1.01))
    assert codes(report) == {"rho-range", "beta-nonpositive"}
    assert report.constants["beta"] <= 0


def test_gamma_not_finite(tuned):
    """An α/β ratio that overflows gives gamma-not-finite and JSON-safe constants."""
    report = check(tuned.with_controller(k1=1e300, k2=1e300, r1=1e300, c1=1e-300, c2=1e-300))
    assert codes(report) == {"gamma-not-finite"}
    json.dumps(report.as_dict(), allow_nan=False)


def test_settling_bound_exceeds_tc(tuned):
    """r2 = 2 (as in Sect. 4.2) makes the guaranteed time exceed T_c: settling-bound-exceeds-Tc alone."""
    report = check(tuned.with_controller(r2=2.0))
    assert codes(report) == {"settling-bound-exceeds-Tc"}
    assert report.constants["guaranteed_settling_time"] > report.constants["Tc"]


def test_sampling_floor(tuned):
    """The published k1 = 20 at 5 ms gives sampling-floor (and the Remark 4 loop-gain warning)."""
    report = check(tuned.with_controller(k1=20.0))
    assert codes(report) == {"sampling-floor"}
    assert "discrete-loop-gain" in codes(report, "warning")


def test_sampling_floor_tolerance(tuned):
    """--tol decides the sampling-floor verdict: the 9-joint floor 0.033 rad passes at tol = 0.05."""
    nine = resolve_scenario("paper-9dof")
    assert "sampling-floor" in codes(check(nine, tol=0.01))
    assert "sampling-floor" not in codes(check(nine, tol=0.05))


def test_floor_matches_crude_estimate_without_smoothing(tuned):
    """When tanh smoothing is negligible the floor is the crude (s·k1·dt/2)² (9-joint published gains)."""
    nine = resolve_scenario("paper-9dof")
    s = check(nine).constants["s"]
    loops = loop_analysis(nine, s)
    assert loops.floor_e1[0] == pytest.approx((s * 20.0 * 0.005 / 2) ** 2, rel=1e-2)
    assert loops.crude_e1[0] == pytest.approx((s * 20.0 * 0.005 / 2) ** 2, rel=1e-12)


def test_scalar_map_chatters_at_the_floor(tuned):
    """Iterating the sampled e1 map e ← e − h ξ̄1 tanh(e ξ̄1/l1) settles on the predicted period-2 amplitude."""
    nine = resolve_scenario("paper-9dof")
    s = check(nine).constants["s"]
    floor = loop_analysis(nine, s).floor_e1[0]
    c, h, e = nine.controller, 0.005, 0.2
    for _ in range(3000):
        xi = s * (20.0 * math.copysign(math.sqrt(abs(e)), e) + 0.5 * c.c1[0] * e ** 3)
        e = e - h * xi * math.tanh(e * xi / c.l1)
    assert abs(e) == pytest.approx(floor, rel=1e-3)


def test_torque_limit_settling_time(tuned):
    """An initial error of 300 rad cannot be removed within T_c = 4 s at ≤ 62 rad/s²: torque-limit-settling-time."""
    far = replace(tuned, initial=replace(tuned.initial, q=(-300.0, 0.4)))
    report = check(far)
    assert codes(report) == {"torque-limit-settling-time"}
    A = 62.1
    assert max(report.constants["physical_settling_lower_bound"]) > 2 * math.sqrt(299.0 / (A * 1.01))


def test_reference_unholdable(tuned):
    """τ_max = 25 N·m cannot hold joint 1 on the reference near t = 0 (about 30 N·m of gravity)."""
    from pptnc_proof.dynamics.arms import build_arm

    arm = build_arm(model="two_link", tau_max=(25.0, 25.0))
    report = check(tuned, arm=arm)
    assert codes(report) == {"reference-unholdable"}
    assert "gravity-workspace" in codes(report, "warning")


def test_bang_bang_time():
    """Rest-to-rest: 2 sqrt(x/A); moving toward the target on the switching curve: |v|/A."""
    assert bang_bang_time(1.0, 0.0, 4.0) == pytest.approx(1.0)
    assert bang_bang_time(-1.0, 0.0, 4.0) == pytest.approx(1.0)
    assert bang_bang_time(2.0, -4.0, 4.0) == pytest.approx(1.0)
    assert bang_bang_time(0.0, 0.0, 1.0) == 0.0


def test_residual_bound_with_bounds(tuned):
    """With [bounds] sigma and delta the report gives Λ2 and |e1| bound (info); without, a warning."""
    with_bounds = replace(tuned, bounds=replace(tuned.bounds, sigma=0.5, delta=0.1))
    report = check(with_bounds)
    assert "residual-bound" in codes(report, "info")
    assert report.constants["residual_bound_e1"] > 0
    assert "residual-bound-unknown" in codes(check(tuned), "warning")


def test_branch_info(tuned):
    """Sect. 4.1: α is set by r1 and β by r2; the info names the thresholds 0.05946 and 0.01071."""
    report = check(tuned)
    text = {f.code: f.message for f in report.warnings}
    assert "0.05946" in text["alpha-branch"] and "0.01071" in text["beta-branch"]


@pytest.mark.parametrize("name, valid, expected", [
    ("paper-2dof", False, {"sampling-floor"}),
    ("paper-2dof-load", True, set()),
    ("paper-9dof", False, {"settling-bound-exceeds-Tc", "sampling-floor"}),
    ("paper-experiment", False, {"settling-bound-exceeds-Tc", "sampling-floor"}),
])
def test_paper_examples(name, valid, expected):
    """The paper's four examples: 4.1 published gains fail the sampling check at 5 ms; 4.2 and 5 violate the γ finding."""
    report = check(resolve_scenario(name))
    assert report.valid is valid and codes(report) == expected


def test_broken_files_listed_nowhere():
    """The broken example files exist (for the tests) but are not listed as scenarios."""
    from pptnc_proof.input.scenarios import list_scenarios

    assert len(list(EXAMPLES_DIR.glob("broken_*.toml"))) >= 4
    assert not any(name.startswith("broken") for name, _ in list_scenarios())
