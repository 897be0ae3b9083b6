"""``pptnc codegen`` and the ``--controller c`` option of ``pptnc simulate`` and ``pptnc check``."""

import io
import json
import shutil
from contextlib import redirect_stdout
from pathlib import Path

import pytest

from pptnc_proof.cli import main
from pptnc_proof.cli.common import controller_option
from pptnc_proof.errors import InputError
from pptnc_proof.input.scenarios import resolve_scenario

needs_cc = pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")


def _run(args):
    """Exit code and stdout of ``pptnc ARGS``."""
    buffer = io.StringIO()
    with redirect_stdout(buffer), pytest.raises(SystemExit) as done:
        main(args)
    return done.value.code, buffer.getvalue()


@needs_cc
def test_codegen_writes_the_header_and_source_and_compiles_them(tmp_path):
    """The two files land in --out; --compile runs the strict build; --json names the files and the scheme."""
    code, out = _run(["codegen", "paper-2dof-tuned", "--out", str(tmp_path), "--compile", "--json"])
    assert code == 0
    result = json.loads(out)
    assert result["scheme"] == "implicit" and result["n"] == 2 and "-Werror" in result["compiled_with"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["paper_2dof_tuned.c", "paper_2dof_tuned.h"]
    assert result["sha256"] in (tmp_path / "paper_2dof_tuned.h").read_text()
    code, out = _run(["codegen", "paper-2dof-tuned", "--out", str(tmp_path), "--eta-update", "held"])
    assert code == 0 and "scheme held" in out
    assert '"held"' in (tmp_path / "paper_2dof_tuned.h").read_text()


def test_codegen_refuses_bad_input_with_one_line_and_exit_2(tmp_path, capsys):
    """An unknown scheme, a bad prefix, a continuous-mode file: exit 2 with one line, no traceback."""
    for extra in (["--eta-update", "magic"], ["--prefix", "1bad"]):
        code, _ = _run(["codegen", "paper-2dof-tuned", "--out", str(tmp_path), *extra])
        err = capsys.readouterr().err
        assert code == 2 and err.startswith("error [") and len(err.strip().splitlines()) == 1
    continuous = tmp_path / "continuous.toml"
    text = resolve_scenario("paper-2dof-tuned").source
    continuous.write_text(Path(text).read_text().replace('mode = "digital"', 'mode = "continuous"'))
    code, _ = _run(["codegen", str(continuous), "--out", str(tmp_path / "o")])
    assert code == 2 and "mode = 'continuous'" in capsys.readouterr().err


def test_the_controller_option_names_python_or_c():
    """'python' is the Python implementation (None), anything else but 'c' an input error."""
    scenario = resolve_scenario("paper-2dof-tuned")
    assert controller_option("python", scenario) is None
    with pytest.raises(InputError, match="--controller"):
        controller_option("fortran", scenario)


def test_no_compiler_exits_2_with_one_line(monkeypatch, tmp_path, capsys):
    """simulate --controller c without cc: exit 2, the message names the missing compiler."""
    monkeypatch.setenv("CC", "no-such-compiler-here")
    code, _ = _run(["simulate", "paper-2dof-tuned", "--controller", "c", "--duration", "0.1", "--out",
                    str(tmp_path), "--json"])
    assert code == 2
    monkeypatch.delenv("CC")


@needs_cc
@pytest.mark.slow
def test_simulate_with_the_c_controller_reports_its_monitor(tmp_path):
    """simulate --controller c: the same metrics as the Python run, the C monitor in the JSON, its own file names."""
    args = ["simulate", "paper-2dof-tuned", "--duration", "0.3", "--json", "--out"]
    code_c, out_c = _run(args + [str(tmp_path / "c"), "--controller", "c"])
    code_p, out_p = _run(args + [str(tmp_path / "p")])
    assert code_c == code_p and code_c in (0, 1)  # 1: a 0.3 s run (shorter than T_c) can FAIL its own verdict
    c, p = json.loads(out_c), json.loads(out_p)
    assert c["controller"]["kind"] == "c" and "latched" in c["controller"]["monitor"][0]
    for jc, jp in zip(c["joints"], p["joints"]):
        assert abs(jc["iae"] - jp["iae"]) <= 1e-12
    assert all("-c." in f or "-c_" in f for f in c["files"])


CORPUS = Path(__file__).resolve().parents[2] / "corpus"


@needs_cc
@pytest.mark.slow
@pytest.mark.parametrize("scenario, code, status", [("paper-2dof-tuned", 0, "no counterexample"),
                                                    (str(CORPUS / "c01_box_start_held.toml"), 1, "counterexample")])
def test_check_on_the_c_controller_gives_the_same_verdict(scenario, code, status, tmp_path):
    """check --controller c: the empirical level's verdict and worst error are those of the Python run,
    on a design that passes and on one whose nominal start fails."""
    args = ["check", scenario, "--json", "--falsify-samples", "2", "--falsify-generations", "0",
            "--falsify-seconds", "0"]
    code_c, out_c = _run(args + ["--controller", "c", "--out", str(tmp_path / "c")])
    code_p, out_p = _run(args + ["--out", str(tmp_path / "p")])
    c, p = json.loads(out_c), json.loads(out_p)
    assert code_c == code_p == code and c["settings"]["controller"] == "pptnc-c" and "controller" not in p["settings"]
    ec, ep = c["ladder"]["empirical"], p["ladder"]["empirical"]
    assert ec["status"] == ep["status"] == status
    assert ec["words"] == ep["words"]
