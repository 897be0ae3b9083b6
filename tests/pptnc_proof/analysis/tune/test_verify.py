"""The written design: rounding above the keep floors, the TOML round trip, the checker's ladder."""

import tomllib

import pytest

from pptnc_proof.analysis.tune.verify import ladder, round_design, tuned_toml
from pptnc_proof.errors import InputError
from pptnc_proof.input.params import parse_scenario
from pptnc_proof.input.scenarios import resolve_scenario, scenario_path


def test_rounding_keeps_four_digits_and_never_crosses_a_floor():
    """Values go to 4 significant digits; one that would fall below its keep floor is rounded up."""
    floors = {"k": 0.059460355819, "c": 0.0107086908385}
    out = round_design({"k1": 0.0594603558191, "k2": [1.23456, 7.65432], "c1": 0.0107086908386, "l2": 0.00123456},
                       floors)
    assert out["k1"] >= floors["k"] and out["k1"] == pytest.approx(0.05947)
    assert out["k2"] == [1.235, 7.654] and out["l2"] == 0.001235
    assert out["c1"] >= floors["c"] and out["c1"] == pytest.approx(0.01071)
    assert round_design({"k1": 0.5}, {"k": None, "c": None}, digits=2) == {"k1": 0.5}


def test_the_tuned_file_keeps_every_other_section_and_parses_back():
    """Only [controller] values, name, description and the [simulation] keys change; the rest is the file's."""
    path = scenario_path("paper-2dof-load")
    text = path.read_text(encoding="utf-8")
    design = {"k1": 0.2914, "k2": [1.801, 2.5], "l2": 0.006279}
    out = tuned_toml(text, "load-tuned", 'says "hi"', design, {"dt": 0.002, "eta_update": "held"},
                     comments=["tuned"])
    parsed = parse_scenario(tomllib.loads(out), name="x")
    base = resolve_scenario("paper-2dof-load")
    assert parsed.name == "load-tuned" and parsed.description == 'says "hi"'
    assert parsed.controller.k1 == (0.2914,) and parsed.controller.k2 == (1.801, 2.5)
    assert parsed.controller.l2 == 0.006279 and parsed.controller.c1 == base.controller.c1
    assert parsed.simulation.dt == 0.002 and parsed.simulation.eta_update == "held"
    assert parsed.arm == base.arm and parsed.reference == base.reference and parsed.disturbance == base.disturbance
    assert "# tuned" in out and out.count("[controller]") == 1 and out.count("[simulation]") == 1
    no_simulation = text[:text.index("[simulation]")]
    added = tuned_toml(no_simulation, "x", "", {"k1": 2.0}, {"dt": 0.001}, ())
    assert parse_scenario(tomllib.loads(added)).simulation.dt == 0.001
    with pytest.raises(InputError, match="parse back"):
        tuned_toml(text, "x", "", {"k1": float("nan")}, {}, ())


def test_ladder_maps_a_report_onto_the_levels():
    """A checker report becomes the four levels, failing where it has violations."""
    class Finding:
        def __init__(self, code):
            self.code = code

    class Old:
        violations = (Finding("settling-bound-exceeds-Tc"), Finding("sampling-floor"))

    verdict = ladder(Old())
    levels = {level["name"]: level for level in verdict["levels"]}
    assert not verdict["passed"] and levels["hypotheses"]["fails"] and levels["practical"]["fails"]
    assert not levels["empirical"]["ran"] and verdict["violations"] == ["settling-bound-exceeds-Tc", "sampling-floor"]

    class Level:
        def __init__(self, name, fails):
            self.name, self.status, self.ran, self.fails, self.words = name, "x", True, fails, name

    class New:
        violations = ()
        levels = (Level("hypotheses", False), Level("empirical", True))
        passed = False

    assert ladder(New())["levels"][1]["fails"] and not ladder(New())["passed"]
