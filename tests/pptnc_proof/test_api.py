"""Tests of pptnc_proof.api: the flat public API, lazily imported, and the README's example."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

import pptnc_proof as pp
from pptnc_proof.dynamics.plant import ResolvedScenario
from pptnc_proof.errors import InputError

README = Path(__file__).resolve().parents[2] / "README.md"


def test_import_is_lazy():
    """``import pptnc_proof`` loads neither the API nor sympy, numpy or the simulator."""
    code = ("import sys, pptnc_proof; heavy = [m for m in ('pptnc_proof.api', 'sympy', 'numpy', "
            "'pptnc_proof.dynamics.simulate') if m in sys.modules]; print(heavy)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.stdout.strip() == "[]", done.stdout + done.stderr
    assert {"check", "simulate", "audit", "theorem_constants"} <= set(dir(pp))
    with pytest.raises(AttributeError):
        pp.no_such_function


@pytest.mark.slow
def test_readme_python_example_runs():
    """The README's Python block runs as printed."""
    block = re.search(r"## Python API.*?```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S).group(1)
    assert len(block.strip().splitlines()) == 5
    namespace = {}
    exec(compile(block, "README.md", "exec"), namespace)  # noqa: S102 - the project's own README
    assert namespace["record"].e1.shape[1:] == (1, 2)
    assert namespace["k"].gamma == pytest.approx(175.303, abs=1e-3)


def test_every_input_kind_gives_the_same_constants(tmp_path):
    """Name, path, Scenario, ResolvedScenario and bare ControllerParams; bounds override the file's."""
    from pptnc_proof.input.scenarios import scenario_path

    scenario = pp.load_scenario("paper-2dof-tuned")
    resolved = pp.resolve_scenario(scenario)
    assert isinstance(resolved, ResolvedScenario) and pp.resolve_scenario(resolved) is resolved
    values = {pp.theorem_constants(x).gamma for x in
              ("paper-2dof-tuned", scenario_path("paper-2dof-tuned"), scenario, resolved, scenario.controller)}
    assert len(values) == 1
    with_bounds = pp.theorem_constants(scenario, sigma=0.5, delta=0.1)
    assert with_bounds.Lambda2 is not None and with_bounds.Delta_bar is not None
    assert pp.theorem_constants(scenario.controller).Delta_bar is None
    with pytest.raises(InputError):
        pp.load_scenario(tmp_path / "missing.toml")


def test_check_simulate_audit_return_their_documented_types():
    """check → CheckReport (negative for the published 2-dof gains), simulate → SimulationRecord."""
    from pptnc_proof.analysis.checker import CheckReport
    from pptnc_proof.dynamics.record import SimulationRecord

    tuned = pp.check("paper-2dof-tuned", simulate=False)
    assert isinstance(tuned, CheckReport) and tuned.passed and "empirical" not in tuned.levels_run
    assert not pp.check(pp.resolve_scenario("paper-2dof"), simulate=False).passed  # published gains: sampling floor
    record = pp.simulate(pp.resolve_scenario(pp.load_scenario("paper-2dof-tuned").with_simulation(duration=0.5)))
    short = pp.simulate("paper-2dof-tuned", duration=0.1, mode="continuous", dt=0.001)
    assert isinstance(record, SimulationRecord) and record.duration == 0.5
    assert short.mode == "continuous" and short.t.size == 101
