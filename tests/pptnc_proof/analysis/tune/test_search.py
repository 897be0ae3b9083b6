"""The CMA-ES search: budget accounting, the file's design first, determinism, and resume from fragments."""

import math

import numpy as np
import pytest

from pptnc_proof.analysis.sweep.store import FragmentStore
from pptnc_proof.analysis.tune.evaluate import REJECTED, start_set
from pptnc_proof.analysis.tune.screen import Screener
from pptnc_proof.analysis.tune.search import TuneSpec, default_popsize, run_search
from pptnc_proof.analysis.tune.space import design_space
from pptnc_proof.analysis.tune.target import parse_target
from pptnc_proof.dynamics.plant import resolve
from pptnc_proof.errors import InputError
from pptnc_proof.input.scenarios import resolve_scenario

_OPTIMUM = {"k1": 0.6, "k2": 1.5, "l2": 0.05}


def _same(a, b):
    """Two histories are equal, NaN equal to NaN."""
    return a.keys() == b.keys() and all(
        len(a[k]) == len(b[k]) and all(x == y or (isinstance(x, float) and isinstance(y, float) and math.isnan(x)
                                                  and math.isnan(y)) for x, y in zip(a[k], b[k])) for k in a)


class FakeEvaluator:
    """An analytic stand-in for the simulator: the error is smallest at _OPTIMUM (log distance)."""

    def __init__(self):
        self.calls, self.candidates = 0, 0

    def __call__(self, values, starts, after, tol, s=None):
        self.calls += 1
        P = len(values["k1"])
        self.candidates += P
        d = sum((np.log10(np.asarray(values[k]).reshape(P, -1)[:, 0]) - math.log10(v)) ** 2
                for k, v in _OPTIMUM.items())
        error = 1e-4 * 10.0 ** d
        return {"error": error, "error_Tc": error, "saturated": np.zeros(P), "diverged": np.zeros(P),
                "settled": np.ones(P), "error_nominal": error}


@pytest.fixture(scope="module")
def setting():
    scenario = resolve_scenario("paper-2dof-tuned")
    space = design_space(scenario, free=("k1", "k2", "l2"))
    screener = Screener(scenario, space, None, 0.01)
    return scenario, space, screener, start_set(resolve(scenario), 2, 0)


def _spec(setting, **options):
    scenario, space, _, _ = setting
    return TuneSpec(scenario=scenario, target=parse_target("max-error-after-Tc=2e-4"), space=space,
                    **{"budget": 40, "popsize": 8, **options})


def test_the_search_starts_from_the_file_and_improves_within_the_budget(setting):
    """Row 0 is the file's design; exactly `budget` candidates are simulated; the best beats the start."""
    _, space, screener, starts = setting
    fake = FakeEvaluator()
    run = run_search(_spec(setting), screener, fake, starts)
    h = run.history
    assert [h[f"x_{n}"][0] for n in space.names] == pytest.approx(list(space.start))
    assert sum(h["simulated"]) == 40 == fake.candidates and run.generations >= 5 and run.rows == 8 * run.generations
    best = run.best_row()
    assert h["objective"][best] < h["objective"][0] and h["error"][best] < 0.5 * h["error"][0]
    assert all(h["objective"][i] >= REJECTED for i in range(run.rows) if not h["admissible"][i])
    assert run.ranked()[0] == best


def test_same_seed_same_history_and_a_rerun_resumes_from_fragments(setting, tmp_path):
    """Two runs with one seed agree exactly; a rerun replays every stored generation and computes none."""
    _, _, screener, starts = setting
    store = FragmentStore(tmp_path)
    first = run_search(_spec(setting), screener, FakeEvaluator(), starts, store=store)
    fresh = run_search(_spec(setting), screener, FakeEvaluator(), starts)
    assert _same(first.history, fresh.history)
    fake = FakeEvaluator()
    again = run_search(_spec(setting), screener, fake, starts, store=FragmentStore(tmp_path))
    assert _same(again.history, first.history) and again.computed == 0 and again.reused == first.generations
    assert fake.calls == 0
    longer = run_search(_spec(setting, budget=64), screener, FakeEvaluator(), starts, store=FragmentStore(tmp_path))
    fresh_longer = run_search(_spec(setting, budget=64), screener, FakeEvaluator(), starts)
    assert _same(longer.history, fresh_longer.history) and longer.reused >= first.generations - 1
    assert longer.reused + longer.computed == longer.generations > first.generations
    other = run_search(_spec(setting, seed=1), screener, FakeEvaluator(), starts)
    assert other.history["x_k1"][1:] != first.history["x_k1"][1:]


def test_a_tampered_fragment_is_recomputed(setting, tmp_path):
    """A generation whose fragment fails verification is simulated again, and the history is unchanged."""
    _, _, screener, starts = setting
    store = FragmentStore(tmp_path)
    first = run_search(_spec(setting, budget=16), screener, FakeEvaluator(), starts, store=store)
    victim = sorted((tmp_path / "fragments").glob("generation-*.parquet"))[0]
    victim.write_bytes(victim.read_bytes()[:-40])
    store = FragmentStore(tmp_path)
    again = run_search(_spec(setting, budget=16), screener, FakeEvaluator(), starts, store=store)
    assert _same(again.history, first.history) and again.computed == 1 and again.reused == first.generations - 1
    replay = FragmentStore(tmp_path)  # the recomputed fragment is whole again
    assert run_search(_spec(setting, budget=16), screener, FakeEvaluator(), starts, store=replay).computed == 0
    assert replay.rejected == {}


def test_spec_validation_and_population_size(setting):
    """Bad budgets, seeds and a target after the end of the run are input errors."""
    _, _, screener, starts = setting
    for options in ({"budget": 0}, {"popsize": 1}, {"seed": -1}, {"starts": -2}, {"sigma0": 0.0}):
        with pytest.raises(InputError):
            _spec(setting, **options).validate()
    late = TuneSpec(scenario=setting[0], target=parse_target("max-error-after-30s=1e-3"), space=setting[1])
    with pytest.raises(InputError, match="run ends"):
        late.validate()
    assert default_popsize(3) == 32 and default_popsize(3, vectorised=False) == 16
    assert default_popsize(10 ** 6) == 4 + int(3 * math.log(10 ** 6))
