"""Level 3 (practical): every rule both ways — sampled loops, torque, armature, range, usability."""

import math
from dataclasses import replace

import numpy as np
import pytest

from pptnc_proof.analysis.checker import (bang_bang_time, check, check_numerical_range, loop_analysis,
                                          sampling_findings)
from pptnc_proof.errors import InputError
from pptnc_proof.input.params import parse_scenario
from pptnc_proof.input.scenarios import resolve_scenario


@pytest.fixture(scope="module")
def tuned():
    return resolve_scenario("paper-2dof-tuned")


@pytest.fixture(scope="module")
def nine():
    return resolve_scenario("paper-9dof")


def quick(scenario, **options):
    """The ladder without its empirical level (fast)."""
    return check(scenario, simulate=False, **options)


def codes(report, severity="violation", level="practical"):
    """Codes of one severity (and level) of a report."""
    return {f.code for f in report.findings(level) if f.severity == severity}


def with_section(scenario, **sections):
    """The scenario with whole sections replaced by parsed TOML-like dicts (through the validator)."""
    from pptnc_proof.analysis.checker import scenario_document

    doc = scenario_document(scenario)
    for key, value in sections.items():
        doc[key] = value
    return parse_scenario(doc, name=scenario.name)


def test_tuned_practical_hold(tuned):
    """paper-2dof-tuned: the practical level holds, with the evidence naming the control period."""
    level = quick(tuned).level("practical")
    assert level.status == "hold" and "h = 0.005 s" in level.evidence


def test_sampling_floor_published_gain(tuned):
    """The published k1 = 20 at 5 ms gives sampling-floor (and the Remark 4 loop-gain warning); 0.3 does not."""
    report = quick(tuned.with_controller(k1=20.0))
    assert codes(report) == {"sampling-floor"} and report.level("practical").fails
    assert "discrete-loop-gain" in codes(report, "warning")
    assert "sampling-floor" not in codes(quick(tuned))
    assert "discrete-loop-gain" not in codes(quick(tuned), "warning")


def test_sampling_floor_tolerance(nine):
    """--tol decides the sampling-floor verdict: the 9-joint floor 0.033 rad fails at 0.01 and passes at 0.05."""
    assert "sampling-floor" in codes(quick(nine, tol=0.01))
    assert "sampling-floor" not in codes(quick(nine, tol=0.05))


def test_sampling_floor_threshold_is_tol_itself(nine):
    """The e1 floor against tol, pinned just inside and just outside: floor·(1 + 1e-6) passes, floor·(1 − 1e-6)
    fails (the rule is ``floor > tol``, not a multiple of tol)."""
    s = quick(nine).constants["s"]
    loops = loop_analysis(nine, s)
    floor = max(loops.floor_e1)
    assert 0.03 < floor < 0.04
    found = lambda tol: {f.code for f in sampling_findings(nine, loops, s, tol)}  # noqa: E731
    assert "sampling-floor" not in found(floor * (1 + 1e-6))
    assert "sampling-floor" in found(floor * (1 - 1e-6))


def test_floor_matches_crude_estimate_without_smoothing(nine):
    """When tanh smoothing is negligible the floor is (s·k1·dt/2)² (9-joint published gains)."""
    s = quick(nine).constants["s"]
    loops = loop_analysis(nine, s)
    assert loops.floor_e1[0] == pytest.approx((s * 20.0 * 0.005 / 2) ** 2, rel=1e-2)
    assert loops.crude_e1[0] == pytest.approx((s * 20.0 * 0.005 / 2) ** 2, rel=1e-12)


def test_scalar_map_chatters_at_the_floor(nine):
    """Iterating the sampled e1 map e ← e − h ξ̄1 tanh(e ξ̄1/l1) settles on the predicted period-2 amplitude."""
    s = quick(nine).constants["s"]
    floor = loop_analysis(nine, s).floor_e1[0]
    c, h, e = nine.controller, 0.005, 0.2
    for _ in range(3000):
        xi = s * (20.0 * math.copysign(math.sqrt(abs(e)), e) + 0.5 * c.c1[0] * e ** 3)
        e = e - h * xi * math.tanh(e * xi / c.l1)
    assert abs(e) == pytest.approx(floor, rel=1e-3)


def test_s2_loop_without_bounded_orbit_is_a_violation(tuned):
    """An input gain b̄ = 50 leaves the sampled s2 loop no bounded orbit: a violation whose text never says inf."""
    s = quick(tuned).constants["s"]
    loops = loop_analysis(tuned, s, b_bar=[50.0, 0.18])
    assert math.isinf(loops.floor_s2[0])
    found = {f.code: f for f in sampling_findings(tuned, loops, s, 0.01)}
    assert found["sampling-floor-s2"].severity == "violation" and "no bounded orbit" in found["sampling-floor-s2"].message
    assert "inf" not in " ".join(f.message + f.suggestion for f in found.values()).replace("info", "")
    ok = {f.code for f in sampling_findings(tuned, loop_analysis(tuned, s, b_bar=[0.18, 0.18]), s, 0.01)}
    assert "sampling-floor-s2" not in ok and "discrete-loop-gain-s2" in ok
    calm = {f.code for f in sampling_findings(tuned, loop_analysis(tuned, s, b_bar=[0.01, 0.01]), s, 0.01)}
    assert "discrete-loop-gain-s2" not in calm


def test_s2_ripple_against_tol(tuned):
    """The tuned s2 orbit (~0.0099 rad/s, ripple h·A ≈ 4.9e-5 rad) fails tol = 1e-5 and passes tol = 1e-4."""
    s = quick(tuned).constants["s"]
    loops = loop_analysis(tuned, s, b_bar=quick(tuned).constants["b_bar"])
    assert 4e-5 < 0.005 * max(loops.floor_s2) < 6e-5
    assert "sampling-floor-s2" in {f.code for f in sampling_findings(tuned, loops, s, 1e-5)}
    assert "sampling-floor-s2" not in {f.code for f in sampling_findings(tuned, loops, s, 1e-4)}


def test_torque_limit_settling_time(tuned):
    """An initial error of 300 rad cannot be removed within T_c = 4 s at ≤ 62 rad/s²; the nominal start can."""
    far = replace(tuned, initial=replace(tuned.initial, q=(-300.0, 0.4)))
    report = quick(far)
    assert "torque-limit-settling-time" in codes(report)
    A = 62.1
    assert max(report.constants["physical_settling_lower_bound"]) > 2 * math.sqrt(299.0 / (A * 1.01))
    assert "torque-limit-settling-ok" in codes(quick(tuned), "info")


def test_reference_unholdable(tuned):
    """τ_max = 25 N·m cannot hold joint 1 on the reference near t = 0 (about 30 N·m of gravity); 300 N·m can.
    After T_c (q_d → 1.25 rad) 25 N·m suffice: no reference-torque-infeasible, but a coverage gap."""
    from pptnc_proof.dynamics.arms import build_arm

    report = quick(tuned, arm=build_arm(model="two_link", tau_max=(25.0, 25.0)))
    assert "reference-unholdable" in codes(report) and "reference-torque-infeasible" not in codes(report)
    assert "reference-limits" in codes(report, "gap", "coverage")
    assert "gravity-workspace" in codes(report, "warning")
    assert "reference-unholdable" not in codes(quick(tuned)) and "gravity-workspace" not in codes(quick(tuned), "warning")


def test_bang_bang_time():
    """Rest-to-rest: 2 sqrt(x/A); moving toward the target on the switching curve: |v|/A."""
    assert bang_bang_time(1.0, 0.0, 4.0) == pytest.approx(1.0)
    assert bang_bang_time(-1.0, 0.0, 4.0) == pytest.approx(1.0)
    assert bang_bang_time(2.0, -4.0, 4.0) == pytest.approx(1.0)
    assert bang_bang_time(0.0, 0.0, 1.0) == 0.0


def test_reference_torque_independent_transcription(tuned):
    """The reference torque equals M q̈_d + C q̇_d + G + τ_d written out for the two-link arm (independently)."""
    from pptnc_proof.analysis.checker import reference_torque
    from pptnc_proof.dynamics.arms import build_arm

    arm = build_arm(model="two_link", tau_max=(300.0, 300.0))
    torque = reference_torque(tuned, arm)
    t = torque.t[::400]
    qd = 1.25 - 1.4 * np.exp(-t) + 0.35 * np.exp(-4 * t)
    dqd = 1.4 * np.exp(-t) - 1.4 * np.exp(-4 * t)
    ddqd = -1.4 * np.exp(-t) + 5.6 * np.exp(-4 * t)
    m1, m2, l1, l2, i1, i2, g = 0.5, 1.5, 1.0, 0.8, 5.0, 5.0, 9.81
    c2 = np.cos(qd)
    M11 = (m1 + m2) * l1 ** 2 + m2 * l2 ** 2 + 2 * m2 * l1 * l2 * c2 + i1
    M12 = m2 * l2 ** 2 + m2 * l1 * l2 * c2
    M22 = m2 * l2 ** 2 + i2
    h = m2 * l1 * l2 * np.sin(qd)
    C1 = -h * dqd * dqd - h * (dqd + dqd) * dqd
    C2 = h * dqd * dqd
    G1 = (m1 + m2) * g * l1 * np.cos(qd) + m2 * g * l2 * np.cos(2 * qd)
    G2 = m2 * g * l2 * np.cos(2 * qd)
    tau1 = M11 * ddqd + M12 * ddqd + C1 + G1 + 2 * np.sin(t)
    tau2 = M12 * ddqd + M22 * ddqd + C2 + G2 + 2 * np.cos(t)
    np.testing.assert_allclose(torque.tau[::400], np.stack([tau1, tau2], axis=1), rtol=1e-12, atol=1e-9)


def test_fast_reference_is_infeasible(tuned):
    """q_d = sin(10 t) needs ~1e3 N m of inertial torque after T_c: reference-torque-infeasible; sin(0.2 t) does not."""
    fast = with_section(tuned, reference={"q_d": "sin(10*t)"})
    report = quick(fast)
    assert "reference-torque-infeasible" in codes(report)
    assert "reference-limits" in codes(report, "gap", "coverage")
    slow = quick(with_section(tuned, reference={"q_d": "0.3*sin(0.2*t)"}))
    assert "reference-torque-infeasible" not in codes(slow) and "reference-torque-ok" in codes(slow, "info")


def test_load_event_after_tc(tuned):
    """A load change to 100 kg at t = 5 s (after T_c) needs more torque than 300 N m to stay on the reference;
    a change to 3 kg (the paper's) does not."""
    heavy = with_section(tuned, arm={**_arm(tuned), "events": [{"time": 5.0, "masses": [0.5, 100.0]}]})
    report = quick(heavy)
    assert "reference-torque-infeasible" in codes(report)
    message = next(f.message for f in report.violations if f.code == "reference-torque-infeasible")
    assert "for about 5 s after Tc" in message
    light = with_section(tuned, arm={**_arm(tuned), "events": [{"time": 5.0, "masses": [0.5, 3.0]}]})
    assert "reference-torque-infeasible" not in codes(quick(light))


def test_excess_before_tc_only_is_a_coverage_gap_not_a_violation(tuned):
    """A disturbance pulse of 400 N m before T_c only (t < 1 s) forces saturation there (coverage gap),
    but staying on the reference after T_c is possible: no practical violation."""
    pulse = with_section(tuned, disturbance={"tau_d": ["400*exp(-20*t)", "0"], "d_bar": [400.0, 0.0]})
    report = quick(pulse)
    assert "reference-torque-infeasible" not in codes(report)
    assert "reference-limits" in codes(report, "gap", "coverage")


def test_disturbance_above_tau_max(tuned):
    """τ_d = 400 sin t (> τ_max = 300, declared d̄ = 400): following the reference is infeasible after T_c."""
    big = with_section(tuned, disturbance={"tau_d": ["400*sin(t)", "0"], "d_bar": [400.0, 0.0]})
    assert "reference-torque-infeasible" in codes(quick(big))


def _arm(scenario):
    """The [arm] table of a scenario as a dict."""
    from pptnc_proof.analysis.checker import scenario_document

    return dict(scenario_document(scenario)["arm"])


URDF_LINK = ('<link name="l{k}"><inertial><origin xyz="0 0 {c}"/><mass value="{m}"/>'
             '<inertia ixx="{i}" iyy="{i}" izz="{iz}" ixy="0" ixz="0" iyz="0"/></inertial></link>')


def _chain_urdf(path, masses, lengths, armature=None):
    """A vertical chain of revolute-y joints (a user's arm)."""
    parts = ['<robot name="user">', '<link name="l0"/>']
    for k, (m, l) in enumerate(zip(masses, lengths), start=1):
        i = m * l * l / 12
        parts.append(URDF_LINK.format(k=k, c=l / 2, m=m, i=i, iz=i / 10))
        dyn = f'<dynamics damping="0" armature="{armature[k - 1]}"/>' if armature else ""
        z = 0.0 if k == 1 else lengths[k - 2]
        parts.append(f'<joint name="j{k}" type="revolute"><parent link="l{k - 1}"/><child link="l{k}"/>'
                     f'<origin xyz="0 0 {z}"/><axis xyz="0 1 0"/>'
                     f'<limit lower="-6" upper="6" effort="100" velocity="5"/>{dyn}</joint>')
    parts.append("</robot>")
    path.write_text("\n".join(parts))
    return path


def _urdf_scenario(tuned, path, n, tau_max=50.0):
    """paper-2dof-tuned's controller on a URDF arm of n joints."""
    doc_arm = {"urdf": str(path), "tau_max": [tau_max] * n}
    return with_section(tuned, arm=doc_arm, initial={"q": [0.0] * n, "dq": [0.0] * n, "box_q": 0.2, "box_dq": 0.2},
                        reference={"q_d": "0.2*sin(0.5*t)"}, disturbance={})


def test_armature_missing_violation_and_warning(tuned, tmp_path):
    """A 3-joint URDF without armature (cond(M) ≥ 1e3) is a violation; a 1-joint one (cond 1) only a warning;
    with armature the finding is gone."""
    three = _urdf_scenario(tuned, _chain_urdf(tmp_path / "a.urdf", [2.0, 1.0, 0.2], [0.4, 0.3, 0.1]), 3)
    found = {f.code: f for f in quick(three).findings("practical")}
    assert found["armature-missing"].severity == "violation" and "j1, j2, j3" in found["armature-missing"].message
    assert quick(three).constants["arm_warnings"]
    one = _urdf_scenario(tuned, _chain_urdf(tmp_path / "b.urdf", [2.0], [0.4]), 1)
    assert {f.code: f.severity for f in quick(one).findings("practical")}["armature-missing"] == "warning"
    fixed = _urdf_scenario(tuned, _chain_urdf(tmp_path / "c.urdf", [2.0, 1.0, 0.2], [0.4, 0.3, 0.1],
                                              [0.5, 0.3, 0.1]), 3)
    assert "armature-missing" not in {f.code for f in quick(fixed).findings()}


@pytest.mark.parametrize("Tc", [1e-307, 1e-306])
def test_overflowing_s_is_input_error(tuned, Tc):
    """T_c so small that s = γ/T_c (or the law at the state scale) overflows float64: an input error naming Tc."""
    with pytest.raises(InputError, match=r"\[controller\] Tc") as error:
        quick(tuned.with_controller(Tc=Tc))
    assert error.value.exit_code == 2 and "inf" not in error.value.message


def test_huge_gain_is_input_error_naming_it(tuned):
    """k1 = 1e300 keeps γ finite (α = r1) but makes the law overflow: an input error naming k1."""
    with pytest.raises(InputError, match=r"\[controller\] k1\b"):  # the file's range check, or the checker's
        quick(tuned.with_controller(k1=1e300))


def test_moderate_tc_is_in_range(tuned):
    """T_c from 1e-3 to 1e6 s passes the range check (the other side of the threshold)."""
    from pptnc_proof.dynamics.plant import constants_for_scenario

    for Tc in (1e-3, 4.0, 1e6):
        scenario = tuned.with_controller(Tc=Tc)
        check_numerical_range(scenario, constants_for_scenario(scenario))


@pytest.mark.parametrize("text", ["", '<robot name="x"><link', '<robot name="z"><link name="a"/></robot>'])
def test_unusable_urdf_is_input_error_in_check(tuned, tmp_path, text):
    """Missing, malformed or zero-joint URDFs: check raises an input error (exit 2), as simulate does."""
    path = tmp_path / "arm.urdf"
    if text:
        path.write_text(text)
    scenario = with_section(tuned, arm={"urdf": str(path), "tau_max": [10.0, 10.0]})
    with pytest.raises(InputError) as error:
        quick(scenario)
    assert error.value.exit_code == 2


def test_reference_pole_on_the_grid_is_input_error(tuned):
    """A reference with a pole at a grid time (1/(t-3)) is an input error naming [reference] q_d and the time."""
    with pytest.raises(InputError, match=r"\[reference\] q_d\[0\].*t = 3"):
        quick(with_section(tuned, reference={"q_d": "1/(t-3)"}))


def test_reference_pole_between_grid_points_is_an_input_error(tuned):
    """tan(t/2) has a pole at π (not a grid time): the file is refused when read, naming the key, the
    expression and where the pole is (the denominator cos(t/2) changes sign inside the run)."""
    with pytest.raises(InputError, match=r"\[reference\] q_d\[0\]: '0.1\*tan\(t/2\)' has a pole .* t = 3.14"):
        quick(with_section(tuned, reference={"q_d": "0.1*tan(t/2)"}))


def test_limit_findings_need_stated_limits(tuned):
    """The closed-form two-link arm states no limits: no finding at all (not even the 'ok' note)."""
    from pptnc_proof.analysis.checker import limit_findings
    from pptnc_proof.dynamics.arms import build_arm

    assert limit_findings(tuned, build_arm(model="two_link")) == []
    assert limit_findings(tuned, build_arm(model="two_link_pinocchio")) == []


def test_limit_findings_on_a_pinocchio_arm_with_limits(tuned):
    """The same arm given position limits: +-5 rad contain the reference and the box (the 'ok' note); a lower
    limit of 0.5 rad on joint 1 is above the reference's start, a violation naming joint 1."""
    from pptnc_proof.analysis.checker import limit_findings
    from pptnc_proof.dynamics.arms import build_arm

    arm = build_arm(model="two_link_pinocchio")
    arm.position_limits = (np.array([-5.0, -5.0]), np.array([5.0, 5.0]))
    assert [f.code for f in limit_findings(tuned, arm)] == ["joint-limits-ok"]
    arm.position_limits = (np.array([0.5, -5.0]), np.array([5.0, 5.0]))
    (finding,) = [f for f in limit_findings(tuned, arm) if f.code == "reference-outside-limits"]
    assert finding.severity == "violation" and "joint 1" in finding.message and finding.level == "practical"
