"""Tests of pptnc_proof.analysis.suggest: the suggestion satisfies the checker and keeps α, β, γ."""

import tomllib

import pytest

from pptnc_proof.analysis.checker import build_scenario_arm, check
from pptnc_proof.input.scenarios import EXAMPLES_DIR, resolve_scenario
from pptnc_proof.analysis.suggest import per_joint_gains, project_hypotheses, suggest_parameters
from pptnc_proof.dynamics.plant import constants_for_scenario


def applied(scenario, suggestion):
    """The scenario with the suggested controller values."""
    return scenario.with_controller(**suggestion.controller)


def test_paper_2dof_suggestion_valid_and_keeps_constants():
    """For paper-2dof --suggest lowers k1, k2 only: hypotheses and practical checks hold, α, β, γ are unchanged,
    and the ladder it carries is the checker's own verdict on it."""
    scenario = resolve_scenario("paper-2dof")
    s = suggest_parameters(scenario, simulate=False)
    fixed = applied(scenario, s)
    report = check(fixed, simulate=False)
    assert report.passed and s.passes is True and s.ladder["summary"] == report.summary
    before, after = constants_for_scenario(scenario), constants_for_scenario(fixed)
    assert (after.alpha, after.beta, after.gamma) == pytest.approx((before.alpha, before.beta, before.gamma))
    assert set(s.changes) == {"k1", "k2"}
    # Why not the bundled paper-2dof-tuned (k1 = 0.3, k2 = 5, c = 0.2): it is a hand-tuned point, not the
    # nearest one; the nearest keeps c1 = c2 = 1.7 (no condition asks to lower c) and puts k1 on its bound.
    assert s.controller["c1"] == 1.7 and s.controller["k1"] == pytest.approx(0.463, abs=1e-3)


def test_suggestion_is_valid_toml():
    """The TOML snippet parses and equals the suggested values."""
    s = suggest_parameters(resolve_scenario("paper-2dof"), ladder=False)
    assert tomllib.loads(s.toml)["controller"] == s.controller and s.ladder is None


def test_nine_joint_suggestion_fixes_gamma_finding():
    """For paper-9dof the suggestion lowers r2 so the theorem's bound is ≤ T_c, and the checker's hypotheses and
    practical levels accept it."""
    scenario = resolve_scenario("paper-9dof")
    s = suggest_parameters(scenario, simulate=False)
    fixed = applied(scenario, s)
    report = check(fixed, simulate=False)
    assert report.passed, [f.code for f in report.violations]
    assert s.passes
    assert report.constants["guaranteed_settling_time"] <= fixed.controller.Tc
    assert s.controller["r2"] < 2.0


def test_hypotheses_projection():
    """Out-of-range p, phi, rho are moved to the nearest admissible values; valid ones stay."""
    values = dict(p=1.3, q=1.2, phi=0.95, rho=0.7, a=2.0, l1=0.01, l2=0.01, r1=0.1, r2=0.1, lam=0.1, Tc=4.0)
    out = project_hypotheses(values)
    assert 0 < out["p"] < 1 and out["p"] == pytest.approx(0.999, abs=1e-6)
    assert out["rho"] < (2 / 3) ** 1.5 and out["Tc"] == pytest.approx(4.0)
    assert out["q"] == pytest.approx(1.2, rel=1e-7)


def test_per_joint_gains_nine_link():
    """The per-joint gain formula of docs/reconstruction.md ("Sampled loops") on our nine-joint model: k1 = 9.94
    and k2 within 3 % of the reconstruction's values."""
    scenario = resolve_scenario("paper-9dof")
    g = per_joint_gains(scenario, build_scenario_arm(scenario)[0])
    assert g["k1"][0] == pytest.approx(9.94, abs=0.01)
    spec = (6.42, 15.31, 4.33, 6.13, 2.54, 3.66, 1.22, 1.31, 1.19)
    assert g["k2"] == pytest.approx(spec, rel=0.03)


def test_tuned_nine_joint_files_scale_the_per_joint_k2_profile():
    """The bundled *-tuned nine-joint files (gains from ``pptnc tune``) keep per_joint_gains' k2 profile over
    the joints, scaled by one factor (4 significant digits in the file), and a single k1."""
    import numpy as np

    for name in ("paper_9dof", "paper_experiment"):
        scenario = resolve_scenario(name.replace("_", "-") + "-tuned")
        g = per_joint_gains(scenario, build_scenario_arm(scenario)[0])
        with (EXAMPLES_DIR / f"{name}_tuned.toml").open("rb") as handle:
            ctrl = tomllib.load(handle)["controller"]
        ratio = np.asarray(ctrl["k2"]) / np.asarray(g["k2"])
        assert np.ptp(ratio) <= 2e-3 * ratio.mean() and ratio.mean() > 1.0
        assert np.ptp(np.asarray(ctrl["k2"]) / np.asarray(g["k2"])[::-1]) > 0.1  # the joint order matters
        assert np.isscalar(ctrl["k1"])


def test_c2_cap_bounds_the_cubic_loop_gain_up_to_the_torque_limit():
    """per_joint_gains' c2_max makes the sampled s2 loop gain of the cubic term of (37),
    h b_bar (3/2) s c2 s2^2, equal 1.5 at the amplitude where (s c2/2) s2^3 = tau_max,
    except where it is clipped up to the beta threshold (which keeps beta unchanged)."""
    import numpy as np

    from pptnc_proof.dynamics.arms import build_arm
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.analysis.suggest import per_joint_gains
    from pptnc_proof.theory.theorem import beta_keeping_c_min

    scenario = resolve_scenario("paper-9dof")
    arm = build_arm(scenario.arm.model, None, scenario.arm.tau_max, scenario.arm.parameters)
    gains = per_joint_gains(scenario, arm, samples=200, seed=0)
    s, h = gains["s"], scenario.simulation.dt
    c2, b_bar, tau_max = np.asarray(gains["c2_max"]), np.asarray(gains["b_bar"]), np.asarray(arm.tau_max)
    floor = beta_keeping_c_min(scenario.controller)
    s2_sat = (2 * tau_max / (s * c2)) ** (1 / 3)
    loop_gain = h * b_bar * 1.5 * s * c2 * s2_sat ** 2
    free = c2 > floor * (1 + 1e-12)
    assert free.any() and (~free).any()
    np.testing.assert_allclose(loop_gain[free], 1.5, rtol=1e-12)
    assert np.all(loop_gain[~free] > 1.5)  # clipped joints keep beta at the cost of a larger gain


def test_a_failing_suggestion_is_not_offered_as_valid(monkeypatch):
    """When the ladder fails on the suggestion (here: a fake checker whose practical level fails), the
    suggestion says it still fails and names the level, instead of presenting itself as valid."""
    import pptnc_proof.analysis.checker as checker
    from pptnc_proof.analysis.checker import CheckReport, Level

    def failing(scenario, **options):
        levels = (Level("hypotheses", "hold", True, False, "hypotheses hold"),
                  Level("coverage", "not covered", True, False, "the proof does not cover this plant"),
                  Level("practical", "violated", True, True, "practical checks fail (sampling-floor)"),
                  Level("empirical", "not simulated", False, False, "not simulated"))
        return CheckReport(levels=levels, constants={}, violations=(), warnings=())

    monkeypatch.setattr(checker, "check", failing)
    s = suggest_parameters(resolve_scenario("paper-2dof"), simulate=False)
    assert s.passes is False and s.notes[-1].startswith("NOT offered as valid")
    assert "practical: practical checks fail (sampling-floor)" in s.notes[-1]
    assert s.as_dict()["passes"] is False
