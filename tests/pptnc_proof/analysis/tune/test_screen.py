"""Hard constraints before simulation: the checker's own rules, kept constants, standing violations."""

import pytest

from pptnc_proof.analysis.checker import check
from pptnc_proof.analysis.tune.screen import Screener
from pptnc_proof.analysis.tune.space import design_space
from pptnc_proof.input.scenarios import resolve_scenario


def _screener(name, b_bar=None, **space_options):
    scenario = resolve_scenario(name)
    return Screener(scenario, design_space(scenario, **space_options), b_bar, 0.01)


def test_an_admissible_file_and_the_published_gains():
    """paper-2dof-tuned passes; the published gains fail the sampling floor, as `pptnc check` says."""
    tuned = _screener("paper-2dof-tuned")
    verdict = tuned.screen(tuned.space.start)
    assert verdict.admissible and verdict.measure == 0 and verdict.codes == ()
    assert verdict.s == pytest.approx(tuned.base_constants.s) and verdict.guaranteed_settling_time == pytest.approx(1.7411,
                                                                                                                  rel=1e-4)
    from pptnc_proof.dynamics.arms.analysis import inverse_inertia_diagonal_bounds
    from pptnc_proof.dynamics.plant import resolve

    arm = resolve(resolve_scenario("paper-2dof")).arm
    published = _screener("paper-2dof", b_bar=inverse_inertia_diagonal_bounds(arm, 1000, 0)[1])  # the checker's
    bad = published.screen(published.space.start)
    assert not bad.admissible and "sampling-floor" in bad.rejected_by and bad.measure > 0
    report = check(published.scenario, simulate=False)
    assert set(bad.rejected_by) == {f.code for f in report.violations if f.code.startswith("sampling-floor")}


def test_the_measure_falls_toward_admissible_gains():
    """Lower k1, k2 (towards the loop-gain limit) lower the violation measure until the design is admissible."""
    s = _screener("paper-2dof")
    measures = [s.screen_design({"k1": k1, "k2": k2}).measure for k1, k2 in ((20.0, 15.0), (5.0, 8.0), (1.5, 5.0),
                                                                              (0.3, 2.0))]
    assert measures[0] > measures[1] > measures[2] > measures[3] == 0.0


def test_kept_constants_are_enforced_and_fixed_violations_stand():
    """A gain below the keep floor moves alpha (rejected); the guaranteed time the kept constants fix stands."""
    s = _screener("paper-2dof-tuned")
    low = s.screen_design({"k1": 0.01})
    assert "keep-alpha" in low.rejected_by and not low.admissible
    experiment = _screener("paper-experiment")  # r2 = 2: the kept constants put the bound above Tc
    assert experiment.standing == ("settling-bound-exceeds-Tc",)
    tame = {"k1": 6.984, "k2": [4.52, 10.82, 3.033, 4.287, 1.768, 2.54, 0.8514, 0.9149, 0.8384], "c1": 1.7,
            "c2": [1.7, 1.7, 0.369, 1.446, 0.2142, 0.571, 0.2142, 0.2142, 0.2142]}
    verdict = experiment.screen_design(tame)
    assert verdict.admissible and verdict.codes == ("settling-bound-exceeds-Tc",)
    free = _screener("paper-experiment", keep=())
    assert free.standing == () and not free.screen_design(tame).admissible
    assert _screener("paper-experiment-tuned").standing == ()  # r2 = 0.79: the bound is below Tc


def test_standing_codes_of_a_checker_report():
    """Only practical violations that no gain moves stand (not the sampled loops, not the hypotheses)."""
    class Finding:
        def __init__(self, code):
            self.code = code

    class Report:
        violations = [Finding("sampling-floor"), Finding("reference-unholdable"), Finding("rho-range"),
                      Finding("torque-limit-settling-time")]

    assert Screener.standing_codes(Report()) == ("reference-unholdable", "torque-limit-settling-time")
    negative = _screener("paper-2dof-tuned").screen_design({"k1": -1.0})
    assert "gain-nonpositive" in negative.rejected_by and negative.measure > 0
