"""The mutation benchmark stays true to the sources: every mutant applies exactly once and yields valid Python.

``benchmarks/mutation.py`` runs each mutant against the quick loop (by hand:
minutes per mutant); this test only runs its apply step on every mutant, so
an edit that makes a mutant's text disappear fails the quick loop instead of
silently shrinking the benchmark.
"""

import ast
import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def mutation():
    """The benchmark module (benchmarks/ is not a package)."""
    spec = importlib.util.spec_from_file_location("mutation_benchmark", ROOT / "benchmarks" / "mutation.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_mutant_applies_to_the_sources(mutation):
    """No stale mutant: each old text occurs exactly once in its file."""
    assert mutation.stale_mutants(ROOT) == []


def test_every_mutant_is_valid_python_and_a_change(mutation):
    """Each mutated file still parses (a syntax error would be 'killed' for the wrong reason)."""
    for mutant in mutation.MUTANTS:
        text, why = mutation.apply_mutant(mutant, ROOT)
        assert text is not None, (mutant[4], why)
        assert text != (ROOT / mutant[1]).read_text()
        ast.parse(text, filename=mutant[1])


def test_descriptions_are_unique_and_areas_have_tests(mutation):
    """Every mutant is named once, and every area's test paths exist."""
    names = [m[4] for m in mutation.MUTANTS]
    assert len(names) == len(set(names))
    for area, paths in mutation.TESTS.items():
        assert all((ROOT / p.split("::")[0]).exists() for p in paths), area  # a path or a test node id
    assert {m[0] for m in mutation.MUTANTS} <= set(mutation.TESTS)


def test_a_stale_mutant_is_reported(mutation, tmp_path):
    """The apply step has teeth: text missing, text twice, no change and a missing file are each reported."""
    (tmp_path / "m.py").write_text("x = 1\ny = 1\n")
    for old, new, reason in (("z = 1", "z = 2", "occurs 0 times"), ("= 1", "= 2", "occurs 2 times"),
                             ("x = 1", "x = 1", "changes nothing")):
        text, why = mutation.apply_mutant(("lemmas", "m.py", old, new, "t"), tmp_path)
        assert text is None and reason in why
    assert mutation.apply_mutant(("lemmas", "absent.py", "a", "b", "t"), tmp_path)[0] is None
    assert mutation.apply_mutant(("lemmas", "m.py", "x = 1", "x = 3", "t"), tmp_path)[0] == "x = 3\ny = 1\n"
