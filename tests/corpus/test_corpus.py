"""The adversarial corpus: ``pptnc check`` and a long simulation of each file agree.

For every ``tests/corpus/c*.toml`` (written by ``make_corpus.py``):

- the file's own nominal run is simulated over its whole duration (12 s,
  T_c = 4 s, in the file's ``[simulation]`` implementation); it *fails* when it
  diverges or leaves ``|e1| ≤ 0.01 rad`` after T_c;
- ``pptnc check FILE --json`` runs (falsification budget reduced to 8 Sobol
  points and one generation of 8 with no time limit (reproducible), to keep the corpus within its time budget:
  the nominal start, which the simulation judges, is always among them);
- they must agree: **no exit 0 for a file whose simulation fails**, and then
  the empirical level is among the failing ones; the levels that fail are
  exactly the file's declared ``expect``; ``input`` files exit 2 with one line.
"""

import io
import json
import tomllib
from contextlib import redirect_stdout
from pathlib import Path

import numpy as np
import pytest

from pptnc_proof.cli import main
from pptnc_proof.errors import DivergenceError, PPTNCError

HERE = Path(__file__).resolve().parent
FILES = sorted(HERE.glob("c*.toml"))
TOL = 0.01

#: Coverage gaps a file must show (besides the two-link arm's own input gain and e1*eta).
GAPS = {"c09_disturbance_above_d_bar_large": "disturbance-bound", "c10_disturbance_above_d_bar_small":
        "disturbance-bound", "c11_fast_reference": "reference-limits", "c08_disturbance_above_tau_max":
        "reference-limits"}


def expectation(path):
    """The ``# corpus: expect = "..."`` of a file: a set of levels, {"none"} or {"input"}."""
    first = path.read_text().splitlines()[0]
    assert first.startswith("# corpus: expect = "), path.name
    value = tomllib.loads(first[len("# corpus: "):])["expect"]
    return {part.strip() for part in value.split(",")}


def simulate_nominal(path):
    """``"fails"``, ``"settles"`` or ``"input"`` for the file's own nominal run."""
    from pptnc_proof.dynamics.simulate import simulate
    from pptnc_proof.input.params import load_scenario

    try:
        scenario = load_scenario(path)
        record = simulate(scenario, keep=("e1",))
    except DivergenceError:
        return "fails"
    except PPTNCError:
        return "input"
    late = record.t >= scenario.controller.Tc
    if not late.any():
        return "input"
    return "fails" if float(np.max(np.abs(record.e1[late]))) > TOL else "settles"


def run_check(path, out):
    """Exit code and JSON of ``pptnc check PATH --json`` (reduced falsification budget; no replay of the
    counterexamples on the law's reference: the levels do not depend on it, and the replay has its own tests)."""
    buffer = io.StringIO()
    with redirect_stdout(buffer), pytest.raises(SystemExit) as done:
        main(["check", str(path), "--json", "--tol", str(TOL), "--falsify-samples", "8",
              "--falsify-generations", "1", "--falsify-seconds", "0", "--no-replay", "--out", str(out)])
    return done.value.code, json.loads(buffer.getvalue())


def test_the_corpus_is_large_and_current():
    """At least 30 files, each with an expectation, and the committed files are the generator's output."""
    import make_corpus  # noqa: F401 - importable through conftest

    assert len(FILES) >= 30
    assert {p.stem for p in FILES} == set(make_corpus.CASES)
    for path in FILES:
        expectation(path)


@pytest.mark.slow
@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_check_agrees_with_the_simulation(path, tmp_path):
    """No exit 0 for a file whose simulation fails; the failing levels are the declared ones."""
    expect = expectation(path)
    sim = simulate_nominal(path)
    code, data = run_check(path, tmp_path)
    if "input" in expect:
        assert code == 2 and "\n" not in data["error"]["message"], data
        return
    assert code in (0, 1), data
    if sim == "fails":
        assert code == 1, f"{path.name}: the simulation fails but check exits 0"
        assert "empirical" in data["failing_levels"], data["failing_levels"]
        nominal = data["ladder"]["empirical"]["details"]["counterexamples"]
        assert nominal, "the nominal start that fails in simulation is not among the counterexamples"
    failing = set(data["failing_levels"]) or {"none"}
    assert failing == expect, f"{path.name}: failing levels {failing}, declared {expect} (simulation: {sim})"
    if code == 0:
        assert sim == "settles" and data["ladder"]["empirical"]["status"] == "no counterexample"
        assert "not a proof" in data["ladder"]["empirical"]["words"]
    gaps = {f["code"] for f in data["warnings"] if f["severity"] == "gap"}
    if data["ladder"]["coverage"]["ran"]:
        assert data["ladder"]["coverage"]["status"] == "not covered" and "input-gain" in gaps
    if path.stem in GAPS:
        assert GAPS[path.stem] in gaps, gaps
    for item in data["ladder"]["empirical"]["details"].get("counterexamples") or []:
        tomllib.loads(item["toml"])  # replayable TOML
