"""The import-linter contracts of pyproject.toml hold (stages layered, lemmas alone, no sibling cycles), with teeth."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _lint(root):
    """Run ``lint-imports`` on the packages under ``root``; return the completed process."""
    import os

    env = {**os.environ, "PYTHONPATH": str(root)}
    return subprocess.run([sys.executable, "-c", "from importlinter.cli import lint_imports_command; "
                           "lint_imports_command()"], cwd=root, env=env, capture_output=True, text=True,
                          timeout=300)


def test_contracts_are_kept():
    """``lint-imports`` on the repository: every contract kept."""
    done = _lint(ROOT)
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]
    assert "broken" not in done.stdout.split("Contracts:")[-1].replace("0 broken", "")


@pytest.mark.parametrize("module, line, contract", [
    ("pptnc_proof/theory/theorem.py", "import pptnc_proof.analysis.checker  # upward\n", "stage"),
    ("lemmas/lemma3.py", "import pptnc_proof.errors  # lemmas must stand alone\n", "lemmas stands alone"),
])
def test_an_upward_import_breaks_a_contract(tmp_path, module, line, contract):
    """Teeth: one upward import (theory → analysis) or a lemmas → pptnc_proof import breaks its contract."""
    for package in ("pptnc_proof", "lemmas"):
        shutil.copytree(ROOT / package, tmp_path / package, ignore=shutil.ignore_patterns("__pycache__", "data"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    target = tmp_path / module
    target.write_text(target.read_text(encoding="utf-8") + "\n" + line, encoding="utf-8")
    done = _lint(tmp_path)
    assert done.returncode != 0, done.stdout[-3000:]
    broken = [row for row in done.stdout.splitlines() if " BROKEN" in row]  # "BROKEN (1 ignored import)"
    assert any(contract in row for row in broken), done.stdout[-3000:]
