"""The tests mirror the package: every module of ``pptnc_proof/`` and ``lemmas/`` has its own test module.

The mirror of ``pkg/a/b.py`` is ``tests/pkg/a/test_b.py``; the mirror of a
package's ``pkg/a/__init__.py`` is ``tests/pkg/a/test_init.py``. A module
without its mirror fails :func:`test_every_module_has_a_mirror_test_module`
unless it is on :data:`ALLOWED` below, which is kept small and explicit:

- packages whose ``__init__.py`` holds only a docstring and ``__all__``
  (nothing to test);
- modules another developer is rewriting right now and will land with
  their own tests — each entry names its owner so the list can shrink as
  they land (a stale entry is reported as a warning).
"""

import fnmatch
import re
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("pptnc_proof", "lemmas")

#: Modules (paths relative to the repository, ``*`` globs allowed) that may lack a mirror test module,
#: with the reason. Keep it short; remove an entry as soon as its mirror exists.
ALLOWED = {
    # __init__-only packages: a docstring and an empty __all__, nothing to test.
    "pptnc_proof/analysis/__init__.py": "docstring-only package",
    "pptnc_proof/dynamics/__init__.py": "docstring-only package",
    "pptnc_proof/input/__init__.py": "docstring-only package",
    "pptnc_proof/presentation/__init__.py": "docstring-only package",
    "pptnc_proof/theory/__init__.py": "docstring-only package",
    "pptnc_proof/analysis/sweep/__init__.py": "docstring-only package",
}


def package_modules():
    """Every ``.py`` module of the two packages, as repository-relative POSIX paths."""
    found = []
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            if "__pycache__" in path.parts:
                continue
            found.append(path.relative_to(ROOT).as_posix())
    return found


def mirror_of(module):
    """The repository-relative path of the test module that mirrors ``module``."""
    path = Path(module)
    name = "test_init.py" if path.name == "__init__.py" else f"test_{path.stem}.py"
    return (Path("tests") / path.parent / name).as_posix()


def allowed(module):
    """The allow-list entry matching ``module`` (exact path or glob), or None."""
    for pattern in ALLOWED:
        if fnmatch.fnmatchcase(module, pattern):
            return pattern
    return None


def missing_mirrors(modules, exists):
    """Modules whose mirror test module does not exist and that are not allow-listed."""
    return [m for m in modules if not exists(mirror_of(m)) and allowed(m) is None]


def test_mirror_paths():
    """The mirror rule: ``pkg/a/b.py`` → ``tests/pkg/a/test_b.py``, ``pkg/a/__init__.py`` → ``tests/pkg/a/test_init.py``."""
    assert mirror_of("pptnc_proof/dynamics/law.py") == "tests/pptnc_proof/dynamics/test_law.py"
    assert mirror_of("pptnc_proof/analysis/audit/__init__.py") == "tests/pptnc_proof/analysis/audit/test_init.py"
    assert mirror_of("lemmas/lemma3.py") == "tests/lemmas/test_lemma3.py"


def test_missing_mirror_is_detected():
    """A new module without a test module is reported; an allow-listed or mirrored one is not."""
    modules = ["pptnc_proof/dynamics/new_thing.py", "pptnc_proof/analysis/sweep/__init__.py",
               "pptnc_proof/dynamics/law.py"]
    exists = {"tests/pptnc_proof/dynamics/test_law.py"}.__contains__
    assert missing_mirrors(modules, exists) == ["pptnc_proof/dynamics/new_thing.py"]


def test_every_module_has_a_mirror_test_module():
    """Every package module not on the allow-list has ``tests/<mirror path>/test_<module>.py``, and every
    allow-list entry gives its reason. Entries that are mirrored now are reported as a warning (so that a
    teammate landing the tests is not blocked; the lead removes the entry)."""
    modules = package_modules()
    exists = lambda p: (ROOT / p).is_file()  # noqa: E731
    assert all(reason.strip() for reason in ALLOWED.values())
    stale = stale_entries(modules, exists)
    if stale:
        warnings.warn(f"allow-list entries now mirrored, remove them from tests/test_mirror.py: {stale}",
                      stacklevel=1)
    missing = missing_mirrors(modules, exists)
    assert not missing, ("modules without a mirror test module (add one, with property tests):\n  "
                         + "\n  ".join(f"{m} -> {mirror_of(m)}" for m in missing))


def test_mirror_test_modules_hold_tests():
    """A mirror test module defines at least one test function (an empty file does not count)."""
    empty = []
    for module in package_modules():
        test = ROOT / mirror_of(module)
        if test.is_file() and not re.search(r"^\s*(async\s+)?def test_", test.read_text(encoding="utf-8"), re.M):
            empty.append(test.relative_to(ROOT).as_posix())
    assert not empty, f"mirror test modules without a test: {empty}"


def stale_entries(modules, exists, allow=None):
    """Allow-list entries all of whose matching modules have a mirror now (the entry can go)."""
    stale = []
    for pattern in ALLOWED if allow is None else allow:
        matched = [m for m in modules if fnmatch.fnmatchcase(m, pattern)]
        if matched and all(exists(mirror_of(m)) for m in matched):
            stale.append(pattern)
    return stale


def test_stale_entry_is_detected():
    """An allow-listed module that has its mirror now is reported as stale; one still without it is not."""
    modules = ["pptnc_proof/output.py", "pptnc_proof/analysis/fidelity.py", "pptnc_proof/theory/proof/step.py"]
    allow = {"pptnc_proof/output.py": "x", "pptnc_proof/analysis/fidelity.py": "y", "pptnc_proof/theory/proof/*": "z"}
    exists = {"tests/pptnc_proof/test_output.py"}.__contains__
    assert stale_entries(modules, exists, allow) == ["pptnc_proof/output.py"]
