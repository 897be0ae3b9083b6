"""Tests of the ``pptnc lemmas`` command (pptnc_proof.cli.lemmas_cmd)."""

import json
import subprocess
import sys

import pytest

from pptnc_proof.cli import main


def _run(args, capsys):
    """Run pptnc in-process; return (exit code, stdout)."""
    with pytest.raises(SystemExit) as done:
        main(args)
    return done.value.code, capsys.readouterr().out


@pytest.mark.slow
def test_json_contract_and_exit_code(capsys):
    """--json prints {"lemmas": [{"name", "obligations": [{id, method, ok, detail}]}]} and exits 0."""
    code, out = _run(["lemmas", "--json", "--samples", "30", "--seed", "1"], capsys)
    data = json.loads(out)
    assert code == 0
    names = [entry["name"] for entry in data["lemmas"]]
    assert names[:5] == ["Lemma 1", "Lemma 2", "Lemma 3", "Lemma 4", "Lemma 5"]
    assert any(n.startswith("Bound") for n in names)
    for entry in data["lemmas"]:
        assert entry["obligations"]
        for ob in entry["obligations"]:
            assert set(ob) == {"id", "method", "ok", "detail", "verdict"}
            assert ob["method"] in ("symbolic", "certified", "smt", "sampled")
            assert ob["ok"] is True and isinstance(ob["detail"], str) and isinstance(ob["id"], str)


@pytest.mark.slow
def test_table_output(capsys):
    """The default output is a table with ✓ marks and a summary line."""
    code, out = _run(["lemmas", "--samples", "20"], capsys)
    assert code == 0
    assert "✓" in out and "obligations hold" in out and "lemma1.symbolic" in out


def test_latex_output(capsys):
    """--latex prints each lemma's LaTeX statement."""
    code, out = _run(["lemmas", "--latex"], capsys)
    assert code == 0
    assert r"\Gamma" in out and "Lemma 5" in out and r"\tanh" in out


@pytest.mark.slow
def test_failing_obligation_exits_1(capsys, monkeypatch):
    """If any obligation fails the command exits with code 1."""
    from lemmas.base import Obligation
    from lemmas.lemma4 import Lemma4

    monkeypatch.setattr(Lemma4, "verify", lambda self, samples=0, seed=0:
                        (Obligation("lemma4.fake", "sampled", False, "forced failure"),))
    code, out = _run(["lemmas", "--json", "--samples", "10"], capsys)
    assert code == 1
    data = json.loads(out)
    assert any(not ob["ok"] for e in data["lemmas"] for ob in e["obligations"])


def test_cli_startup_does_not_import_sympy():
    """Registering the commands (pptnc --help) does not import sympy."""
    code = ("import sys, pptnc_proof.cli as c; c._register_all(); print('sympy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
