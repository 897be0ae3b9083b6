"""Level 2 (coverage): each gap opens where the plant leaves the proof's model, and closes where it does not."""

import pytest

from pptnc_proof.analysis.checker import Finding, check, coverage_level, scenario_document
from pptnc_proof.input.params import parse_scenario
from pptnc_proof.input.scenarios import resolve_scenario


@pytest.fixture(scope="module")
def tuned():
    return resolve_scenario("paper-2dof-tuned")


def quick(scenario, **options):
    """The ladder without its empirical level (fast)."""
    return check(scenario, simulate=False, **options)


def items(report):
    """Coverage code -> severity."""
    return {f.code: f.severity for f in report.findings("coverage")}


def with_section(scenario, **sections):
    """The scenario with whole sections replaced (through the validator)."""
    doc = scenario_document(scenario)
    doc.update(sections)
    return parse_scenario(doc, name=scenario.name)


def test_two_link_is_not_covered(tuned):
    """The two-link arm: b = 1/M_ii ∈ [0.097, 0.17] and η driven by g(τ) − τ — two gaps, not covered."""
    report = quick(tuned)
    assert items(report) == {"input-gain": "gap", "cross-term": "gap", "disturbance-bound": "info",
                             "reference-limits": "info", "theorem-1p": "gap"}
    level = report.level("coverage")
    assert level.status == "not covered" and not level.fails and "does not cover" in level.words
    assert report.exit_code == 0  # coverage does not fail the exit code ...
    assert check(tuned, simulate=False, strict=True).exit_code == 1  # ... except with --strict


def test_input_gain_item_states_the_one_range_and_its_sampling(tuned):
    """The input-gain and theorem-1p items quote the range of dynamics.arms.analysis.input_gain_range (the joint
    box, every configuration: q2 = π counts although the reference stays near 1 rad) with its sampling; the
    constants carry it; samples/seed change the stated sampling."""
    from pptnc_proof.dynamics.arms import build_arm
    from pptnc_proof.dynamics.arms.analysis import input_gain_range

    gain = input_gain_range(build_arm(model="two_link"), samples=300, seed=3)
    report = quick(tuned, samples=300, seed=3)
    found = {f.code: f.message for f in report.findings("coverage")}
    assert gain.ranges() in found["input-gain"] and gain.sampling() in found["input-gain"]
    assert gain.sampling() in found["theorem-1p"] and "300 uniform (seed 3)" in gain.sampling()
    assert gain.upper[0] == pytest.approx(1 / (7.96 - 2.4), rel=1e-12)  # q2 = π: off the reference, on the grid
    assert report.constants["input_gain"] == gain.as_dict()
    assert quick(tuned, samples=50, seed=3).constants["input_gain"]["poses"] == 54


def _unit_arm_urdf(path):
    """One joint about y, the link's mass on the axis, iyy + armature = 1: M ≡ 1, so b ≡ 1."""
    path.write_text('<robot name="unit"><link name="base"/><link name="l1"><inertial><origin xyz="0 0 0"/>'
                    '<mass value="1"/><inertia ixx="0.6" iyy="0.6" izz="0.6" ixy="0" ixz="0" iyz="0"/>'
                    '</inertial></link><joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>'
                    '<axis xyz="0 1 0"/><limit lower="-6" upper="6" effort="1000" velocity="5"/>'
                    '<dynamics damping="0" armature="0.4"/></joint></robot>')
    return path


def test_input_gain_closes_for_a_unit_inertia_arm(tuned, tmp_path):
    """A one-joint arm with M ≡ 1 closes the input-gain gap (the other side of the rule)."""
    unit = with_section(tuned, arm={"urdf": str(_unit_arm_urdf(tmp_path / "u.urdf")), "tau_max": [1000.0]},
                        initial={"q": [0.0], "dq": [0.0], "box_q": 0.2, "box_dq": 0.2},
                        reference={"q_d": "0.2*sin(0.5*t)"}, disturbance={})
    assert items(quick(unit))["input-gain"] == "info"


def test_cross_term_reasons(tuned):
    """e1·η: g drive — always a gap; sat drive with η(0) ≠ 0 — a gap; sat drive, η(0) = 0 — saturation at t = 0
    in the box, or (small box, huge τ_max) "cannot be excluded"."""
    def message(scenario):
        return next(f.message for f in quick(scenario).findings("coverage") if f.code == "cross-term")

    assert "g(tau) - tau" in message(tuned)
    assert "eta(0) = 0.5" in message(tuned.with_controller(eta_drive="sat", eta0=0.5))
    assert "saturates" in message(tuned.with_controller(eta_drive="sat"))
    calm = with_section(tuned.with_controller(eta_drive="sat"),
                        initial={"q": [0.2, 0.2], "dq": [0.0, 0.0], "box_q": 0.01, "box_dq": 0.01},
                        arm={**scenario_document(tuned)["arm"], "tau_max": [1e6, 1e6]})
    assert "cannot be excluded" in message(calm)


def test_disturbance_bound_both_sides(tuned):
    """τ_d = (2 sin t, 2 cos t) within d̄ = 2: closed; the same τ_d with a declared d̄ = 1: a gap naming d_bar."""
    assert items(quick(tuned))["disturbance-bound"] == "info"
    low = with_section(tuned, disturbance={"tau_d": ["2*sin(t)", "2*cos(t)"], "d_bar": [1.0, 1.0]})
    finding = next(f for f in quick(low).findings("coverage") if f.code == "disturbance-bound")
    assert finding.severity == "gap" and "d_bar = 1" in finding.message and "2" in finding.message


def test_reference_limits_both_sides(tuned):
    """The paper's reference takes 0.275 τ_max (closed); sin(10 t) needs far more (a gap)."""
    assert items(quick(tuned))["reference-limits"] == "info"
    fast = with_section(tuned, reference={"q_d": "sin(10*t)"})
    assert items(quick(fast))["reference-limits"] == "gap"


def test_coverage_level_from_findings():
    """Only closed items give "covered" and the words "proof covers this plant"; one gap gives "not covered"."""
    closed = [Finding("input-gain", "", "b = 1", "", "info", "coverage")]
    gap = [Finding("cross-term", "", "eta != 0", "", "gap", "coverage")]
    covered = coverage_level(closed)
    assert covered.status == "covered" and covered.words == "proof covers this plant"
    not_covered = coverage_level(closed + gap)
    assert not_covered.status == "not covered" and "e1*eta cross term" in not_covered.words
    assert not_covered.reasons == ("eta != 0",)
    assert coverage_level([], ran=False, why_not="no arm").ran is False


def test_theorem_1p_covers_the_input_gain_but_not_an_unbounded_eta(tuned):
    """Theorem 1′ item without [bounds] eta_bar: a gap naming the b ranges, D̄ and the missing bound of |η|."""
    report = quick(tuned)
    item = next(f for f in report.findings("coverage") if f.code == "theorem-1p")
    assert item.severity == "gap" and "joint 1: [0.0965" in item.message and "eta_bar" in item.message
    assert "does not bound a priori" in item.message and "D_bar = 271" in item.message
    assert report.level("coverage").status == "not covered" and "nor does Theorem 1′" in report.level("coverage").words
    t1p = report.constants["theorem_1p"]
    assert t1p["b_lo"][0] == pytest.approx(0.0965, abs=5e-4) and t1p["eta_bar"] == 0.0
    assert t1p["input_gain_deficit"] == pytest.approx(300 * (1 - t1p["b_lo"][0]), rel=1e-12)


def test_theorem_1p_covers_with_a_declared_eta_bar(tuned):
    """With [bounds] eta_bar = 0.5: "covered by Theorem 1′", naming what it guarantees; not failing --strict."""
    declared = with_section(tuned, bounds={"eta_bar": 0.5})
    report = quick(declared)
    level = report.level("coverage")
    assert level.status == "covered by Theorem 1′" and "guarantees" in level.words and "1.741 s" in level.words
    assert "eta_bar = 0.5 as declared in [bounds] (assumed)" in level.words
    assert check(declared, simulate=False, strict=True).exit_code == 0
    t1p = report.constants["theorem_1p"]
    assert t1p["eta_bar"] == 0.5 and t1p["Lambda_eta"] > 0


def test_theorem_1p_needs_the_disturbance_bound(tuned):
    """A declared η̄ does not cover a plant whose τ_d exceeds d̄: the other side of the rule."""
    low = with_section(tuned, bounds={"eta_bar": 0.5},
                       disturbance={"tau_d": ["2*sin(t)", "2*cos(t)"], "d_bar": [1.0, 1.0]})
    report = quick(low)
    assert items(report)["theorem-1p"] == "gap" and report.level("coverage").status == "not covered"


def test_coverage_level_by_theorem_1p_from_findings():
    """A Theorem-1 gap with the theorem-1p item closed gives "covered by Theorem 1′"; open, "not covered"."""
    gap = [Finding("input-gain", "", "b != 1", "", "gap", "coverage")]
    closed = Finding("theorem-1p", "", "covered by Theorem 1′, which guarantees x", "", "info", "coverage")
    opened = Finding("theorem-1p", "", "needs eta_bar", "", "gap", "coverage")
    assert coverage_level(gap + [closed]).status == "covered by Theorem 1′"
    level = coverage_level(gap + [opened])
    assert level.status == "not covered" and level.reasons == ("b != 1", "needs eta_bar")
