"""Level 1 (hypotheses): each condition broken alone gives its code, and holds just inside its range."""

import json
import math

import pytest

from pptnc_proof.analysis.checker import RHO_MAX, check, constants_findings, hypothesis_findings
from pptnc_proof.input.scenarios import EXAMPLES_DIR, resolve_scenario


@pytest.fixture(scope="module")
def tuned():
    return resolve_scenario("paper-2dof-tuned")


def quick(scenario, **options):
    """The ladder without its empirical level (fast)."""
    return check(scenario, simulate=False, **options)


def codes(report, severity="violation"):
    """The codes of a report's findings of one severity."""
    pool = report.violations if severity == "violation" else report.warnings
    return {f.code for f in pool if f.severity == severity}


def test_tuned_hypotheses_hold(tuned):
    """paper-2dof-tuned: every hypothesis holds, the theorem's bound is below T_c (info), level "hold"."""
    report = quick(tuned)
    level = report.level("hypotheses")
    assert level.status == "hold" and not level.fails and level.words == "hypotheses hold"
    assert codes(report) == set()
    assert "settling-bound-conservative" in codes(report, "info")


@pytest.mark.parametrize("change, code", [
    ({"p": 1.2}, "p-range"),
    ({"p": 0.0}, "p-range"),
    ({"p": 1.0}, "p-range"),
    ({"q": 0.9}, "q-range"),
    ({"q": 1.0}, "q-range"),
    ({"phi": 1.0}, "phi-range"),
    ({"phi": 0.0}, "phi-range"),
    ({"rho": -0.1}, "rho-range"),
    ({"rho": 0.0}, "rho-range"),
    ({"k1": 0.0}, "gain-nonpositive"),
    ({"k2": -1.0}, "gain-nonpositive"),
    ({"k1": [0.3, 0.0]}, "gain-nonpositive"),
    ({"c1": 0.0}, "gain-nonpositive"),
    ({"c2": -0.2}, "gain-nonpositive"),
    ({"a": -2.0}, "gain-nonpositive"),
    ({"l1": 0.0}, "gain-nonpositive"),
    ({"l2": -0.01}, "gain-nonpositive"),
    ({"r1": 0.0}, "gain-nonpositive"),
    ({"r2": 0.0}, "gain-nonpositive"),
    ({"lam": 0.0}, "gain-nonpositive"),
    ({"Tc": -4.0}, "gain-nonpositive"),
])
def test_hypothesis_broken_alone(tuned, change, code):
    """Breaking one hypothesis of Theorem 1 gives exactly that violation code, and the level fails."""
    report = quick(tuned.with_controller(**change))
    assert codes(report) == {code}
    (finding,) = report.violations
    assert finding.level == "hypotheses" and finding.suggestion
    assert finding.parameter in change or code != "gain-nonpositive"
    assert report.level("hypotheses").status == "violated" and report.exit_code == 1
    assert report.level("practical").status == "not run"  # s is meaningless without the hypotheses


@pytest.mark.parametrize("change", [{"p": 0.999}, {"p": 1e-3}, {"q": 1.001}, {"phi": 0.999}, {"phi": 1e-3},
                                    {"rho": RHO_MAX * 0.999}, {"rho": 1e-3}, {"k1": 1e-3}, {"c2": 1e-3},
                                    {"k1": [0.3, 0.25]}])
def test_hypothesis_just_inside_holds(tuned, change):
    """Just inside each range every hypothesis proper holds (the other side of each threshold)."""
    assert not {f.code for f in hypothesis_findings(tuned.with_controller(**change).controller)}


def test_rho_range_makes_beta_nonpositive(tuned):
    """ρ ≥ (2/3)^{3/2} is the only way (with positive gains) to make β ≤ 0: both codes are reported."""
    report = quick(tuned.with_controller(rho=RHO_MAX * 1.01))
    assert codes(report) == {"rho-range", "beta-nonpositive"}
    assert report.constants["beta"] <= 0


def test_gamma_not_finite(tuned):
    """An α/β ratio that overflows gives gamma-not-finite and JSON-safe constants. (A file or a CLI override
    cannot carry such numbers -- they are input errors, outside the numeric range -- so the controller is
    built directly, as a library caller could.)"""
    from dataclasses import replace

    extreme = replace(tuned.controller, k1=(1e300,), k2=(1e300,), r1=1e300, c1=(1e-300,), c2=(1e-300,))
    report = quick(replace(tuned, controller=extreme))
    assert codes(report) == {"gamma-not-finite"}
    json.dumps(report.as_dict(), allow_nan=False)


def test_settling_bound_exceeds_tc_both_sides(tuned):
    """r2 = 2 (Sect. 4.2) puts the theorem's bound above T_c; the r2 where it equals T_c splits the two verdicts."""
    from pptnc_proof.analysis.suggest import fix_settling_bound

    report = quick(tuned.with_controller(r2=2.0))
    assert codes(report) == {"settling-bound-exceeds-Tc"}
    assert report.constants["guaranteed_settling_time"] > report.constants["Tc"]
    assert "guarantee" not in report.violations[0].message  # the theorem's bound, not a guarantee
    limit, _ = fix_settling_bound(tuned.with_controller(r2=2.0).controller, margin=0.0)
    below = {f.code for f in constants_findings(tuned.with_controller(r2=limit * (1 - 1e-6)))[1]}
    above = {f.code for f in constants_findings(tuned.with_controller(r2=limit * (1 + 1e-3)))[1]}
    assert "settling-bound-conservative" in below and "settling-bound-exceeds-Tc" not in below
    assert "settling-bound-exceeds-Tc" in above


def test_residual_bound_with_bounds(tuned):
    """With [bounds] sigma and delta the report gives Λ2 and |e1| bound (info); without, a warning."""
    from dataclasses import replace

    with_bounds = replace(tuned, bounds=replace(tuned.bounds, sigma=0.5, delta=0.1))
    report = quick(with_bounds)
    assert "residual-bound" in codes(report, "info")
    assert report.constants["residual_bound_e1"] > 0
    assert "residual-bound-unknown" in codes(quick(tuned), "warning")


def test_branch_info(tuned):
    """Sect. 4.1: α is set by r1 and β by r2; the info names the thresholds 0.05946 and 0.01071."""
    report = quick(tuned)
    text = {f.code: f.message for f in report.warnings}
    assert "0.05946" in text["alpha-branch"] and "0.01071" in text["beta-branch"]


def test_branch_info_other_branches(tuned):
    """Below the thresholds the other branch of each min is named (α = 2^{3/4} k_min, β = 2 c_min)."""
    report = quick(tuned.with_controller(k1=0.03, k2=0.04, c1=0.005, c2=0.006))
    text = {f.code: f.message for f in report.warnings}
    assert text["alpha-branch"].startswith("alpha = 2^(3/4) k_min") and "0.05946" in text["alpha-branch"]
    assert text["beta-branch"].startswith("beta = 2 c_min") and math.isclose(report.constants["beta"], 0.01)


@pytest.mark.parametrize("name, status", [
    ("paper-2dof", "hold"), ("paper-2dof-load", "hold"), ("paper-2dof-tuned", "hold"),
    ("paper-9dof", "violated"), ("paper-9dof-tuned", "hold"),
    ("paper-experiment", "violated"), ("paper-experiment-tuned", "hold"),
])
def test_paper_examples_hypotheses(name, status):
    """4.1: the hypotheses hold; 4.2 and Sect. 5 put the theorem's own bound above T_c (the tuned files lower r2)."""
    report = quick(resolve_scenario(name))
    assert report.level("hypotheses").status == status
    if status == "violated":
        assert "settling-bound-exceeds-Tc" in {f.code for f in report.findings("hypotheses")}


def test_broken_files_listed_nowhere():
    """The broken example files exist (for the tests) but are not listed as scenarios."""
    from pptnc_proof.input.scenarios import list_scenarios

    assert len(list(EXAMPLES_DIR.glob("broken_*.toml"))) >= 4
    assert not any(name.startswith("broken") for name, _ in list_scenarios())


def test_theorem_1p_settling_bound_both_sides(tuned):
    """Theorem 1′'s bound: info at β′ = β (c_min above the leakage branch); a warning when c_min is just below
    the leakage branch of the nine-joint tuned design (β′ = c_min = 0.15 < β = 0.1692 pushes T_c″ above T_c)."""
    from pptnc_proof.analysis.checker.hypotheses import theorem1p_settling_finding
    from pptnc_proof.theory.theorem import theorem_constants

    ok = next(f for f in quick(tuned).warnings if f.code == "theorem-1p-settling-bound")
    assert ok.severity == "info" and "(= beta)" in ok.message and "1.741 s <= Tc" in ok.message
    nine = resolve_scenario("paper-9dof-tuned")
    for c, severity, text in ((0.15, "warning", "8.154 s > Tc = 8 s"), (0.2, "info", "7.96 s <= Tc = 8 s")):
        changed = nine.with_controller(c1=c, c2=c).controller
        found = theorem1p_settling_finding(changed, theorem_constants(changed))
        assert found.severity == severity and text in found.message
