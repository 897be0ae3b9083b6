"""lemmas has its own exceptions and imports without pptnc_proof; pptnc_proof translates them at its boundary."""

import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import lemmas
from lemmas.errors import DomainError, HypothesisViolation, LemmaError
from lemmas.lemma1 import gamma_lemma1
from lemmas.lemma2 import gamma_bar

#: Run in a clean interpreter: pptnc_proof cannot be found, then every lemma module is imported and used.
ISOLATED = textwrap.dedent("""
    import importlib, pkgutil, sys

    class Block:
        def find_spec(self, name, path=None, target=None):
            if name == "pptnc_proof" or name.startswith("pptnc_proof."):
                raise ImportError("pptnc_proof is not importable in this test")
            return None

    sys.meta_path.insert(0, Block())
    import lemmas
    for info in pkgutil.walk_packages(lemmas.__path__, "lemmas."):
        importlib.import_module(info.name)
    from lemmas.errors import HypothesisViolation
    from lemmas.lemma2 import gamma_bar
    assert abs(gamma_bar(0.1, 0.021417381653577, 0.7, 1.2, 0.95) - 175.3033) < 1e-3
    try:
        gamma_bar(0.1, 0.02, 0.7, 1.2, 1.5)
    except HypothesisViolation as error:
        assert error.code == "lemma2-phi"
    else:
        raise AssertionError("phi = 1.5 accepted")
    assert not any(name.startswith("pptnc_proof") for name in sys.modules)
    print("isolated ok", lemmas.__file__)
""")


def test_lemmas_import_and_run_without_pptnc_proof(tmp_path):
    """A copy of lemmas/ alone on a clean path (-I, pptnc_proof blocked) imports, computes and raises its own errors."""
    shutil.copytree(Path(lemmas.__file__).parent, tmp_path / "lemmas",
                    ignore=shutil.ignore_patterns("__pycache__"))
    script = f"import sys; sys.path.insert(0, {str(tmp_path)!r})\n" + ISOLATED
    done = subprocess.run([sys.executable, "-I", "-c", script], capture_output=True, text=True, cwd=tmp_path,
                          timeout=120)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "isolated ok" in done.stdout and str(tmp_path) in done.stdout


def test_error_kinds_and_codes():
    """A non-finite constant is a DomainError, a failed hypothesis a HypothesisViolation; both carry codes."""
    with pytest.raises(DomainError) as info:
        gamma_lemma1(float("nan"), 1.0, 0.5, 2.0)
    assert info.value.code == "lemma1-domain" and isinstance(info.value, LemmaError)
    with pytest.raises(HypothesisViolation) as info:
        gamma_bar(0.1, 0.1, 1.5, 2.0, 0.5)
    assert info.value.code == "lemma2-p" and "0 < p < 1" in info.value.message
    assert LemmaError("x").code == "lemma" and DomainError("x", code="c").code == "c"
