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


# ------------------------------------------------------------------ house rules of the API (every public function)

import doctest  # noqa: E402
import inspect  # noqa: E402

from pptnc_proof import api  # noqa: E402

#: Positional arguments that get each function past binding (nothing runs: the keyword is refused first).
_REQUIRED = {"load_scenario": ("paper-2dof-tuned",), "tune": ("paper-2dof-tuned", "max-error-after-Tc=0.1deg"),
             "sweep": ("paper-2dof-tuned", ["Tc=4"]), "prove": ()}
#: Examples that simulate or solve for more than a second or two: run in the slow suite.
_SLOW_EXAMPLES = {"audit", "prove", "fidelity", "tune", "sweep", "report", "audit_figures", "metrics",
                  "end_effector_errors", "error_figure", "end_effector_figure", "simulation_figures"}


def test_the_api_covers_every_command():
    """One function per command (report included), all exported by the package."""
    assert {"load_scenario", "resolve_scenario", "theorem_constants", "check", "simulate", "audit", "prove",
            "fidelity", "compare", "tune", "sweep", "report"} <= set(api.__all__)
    assert set(pp.__all__) == set(api.__all__) | {"__version__", "lemmas", "theory"}


@pytest.mark.parametrize("name", api.__all__)
def test_options_are_spelled_out(name):
    """No ``**options``: every keyword is in the signature (so help() and an IDE show it)."""
    params = inspect.signature(getattr(api, name)).parameters.values()
    assert not [p for p in params if p.kind in (p.VAR_KEYWORD, p.VAR_POSITIONAL)]


@pytest.mark.parametrize("name", api.__all__)
def test_an_unknown_keyword_is_an_input_error(name):
    """A typo is an InputError naming the function and the option (and the nearest one), not a TypeError."""
    func = getattr(api, name)
    args = _REQUIRED.get(name, ("paper-2dof-tuned",))
    with pytest.raises(InputError, match=rf"{name}\(\) has no option 'no_such_option'"):
        func(*args, no_such_option=1)
    keywords = [p.name for p in inspect.signature(func).parameters.values() if p.default is not p.empty]
    if keywords:
        word = keywords[0]
        typo = word[:-1] + ("q" if word[-1] != "q" else "z") if len(word) > 3 else word + "q"
        with pytest.raises(InputError, match=f"did you mean '{keywords[0]}'"):
            func(*args, **{typo: 1})
    with pytest.raises(InputError):
        func(*args, *range(20))                       # too many positional arguments


def test_a_valid_keyword_still_reaches_the_function():
    """The guard passes valid calls through unchanged."""
    assert pp.check("paper-2dof-tuned", simulate=False, tol=0.05).settings["tol"] == 0.05


def _examples(name):
    """The doctest examples of one API function."""
    func = getattr(api, name)
    return doctest.DocTestParser().get_examples(inspect.getdoc(func))


@pytest.mark.parametrize("name", api.__all__)
def test_every_function_has_examples(name):
    """A numpydoc Examples section with at least one example that checks an output."""
    doc = inspect.getdoc(getattr(api, name))
    assert "\nExamples\n--------\n" in doc
    examples = _examples(name)
    assert examples and any(ex.want for ex in examples)
    assert all("+SKIP" not in ex.source and not ex.options for ex in examples), "examples run; none is skipped"


def _run_doctest(name):
    """Run one function's examples; the failures as text."""
    func = getattr(api, name)
    test = doctest.DocTestParser().get_doctest(inspect.getdoc(func), {}, f"pptnc_proof.api.{name}", None, 0)
    out = []
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    runner.run(test, out=out.append)
    return runner.failures, "".join(out)


@pytest.mark.parametrize("name", [n for n in api.__all__ if n not in _SLOW_EXAMPLES])
def test_examples_run(name):
    """The cheap examples, as doctests, in the quick loop."""
    failures, text = _run_doctest(name)
    assert failures == 0, text


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(_SLOW_EXAMPLES))
def test_slow_examples_run(name, tmp_path, monkeypatch):
    """The examples that simulate or solve (seconds to a minute each), as doctests."""
    monkeypatch.chdir(tmp_path)                                  # report and sweep write under ./pptnc-runs
    failures, text = _run_doctest(name)
    assert failures == 0, text


def test_every_wall_time_budget_has_the_commands_default():
    """pp.fidelity's reference budget is pptnc fidelity's --max-seconds default (never unlimited unless asked),
    and the other budgets of the API are finite by default."""
    import inspect

    from pptnc_proof.cli.fidelity_cmd import DEFAULT_MAX_SECONDS

    assert inspect.signature(api.fidelity).parameters["max_seconds"].default == DEFAULT_MAX_SECONDS
    assert inspect.signature(api.prove).parameters["timeout"].default == 10.0
    assert inspect.signature(api.report).parameters["timeout"].default == 300.0
