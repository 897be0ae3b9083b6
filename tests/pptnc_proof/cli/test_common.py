"""pptnc_proof.cli.common and the terminal contract: help texts, markup, widths, progress, messages."""

import os
import pty
import re
import subprocess
import sys
import tomllib

import pytest

from pptnc_proof.cli import COMMAND_MODULES, app, main
from pptnc_proof.cli.common import StageProgress, command_help, make_console, print_table, print_written

COMMANDS = [name.rsplit(".", 1)[1].removesuffix("_cmd") for name in COMMAND_MODULES]
ANSI = re.compile(r"\x1b\[[0-9;?]*[A-Za-z]")


def _help(command, capsys):
    """The --help text of a command."""
    with pytest.raises(SystemExit) as done:
        main([command, "--help"])
    assert done.value.code == 0
    return capsys.readouterr().out


@pytest.mark.parametrize("command", COMMANDS)
def test_help_lists_exit_codes_without_numpydoc_or_bool_metavars(command, capsys):
    """Every command's --help: its exit codes, no numpydoc section, no double backticks, flags shown as flags."""
    text = _help(command, capsys)
    assert "Exit codes: 0 " in text
    assert "----------" not in text and "``" not in text and "Parameters" not in text
    assert "<bool>" not in text


def test_help_keeps_bracketed_text(capsys):
    """Brackets in help texts ([simulation], [recon]) are printed, not eaten as markup."""
    assert "[simulation]" in _help("simulate", capsys)


def test_command_help_drops_sections_and_old_exit_paragraphs():
    """Teeth for command_help: a numpydoc docstring loses its sections and its own exit-code paragraph."""
    def sample():
        """Do a thing with ``x``.

        Exit code 0 when fine.

        Parameters
        ----------
        x : int
        """

    text = command_help(sample, {0: "fine", 2: "bad input"})
    assert text == "Do a thing with `x`.\n\nExit codes: 0 fine; 2 bad input."


def test_lemmas_table_keeps_bracketed_data(capsys):
    """Data text such as '[ok]' or '[bold]x' reaches the terminal literally."""
    from pptnc_proof.cli.lemmas_cmd import _print_table

    _print_table([{"name": "Lemma [9]", "source": "s", "obligations": [
        {"id": "a[b]", "method": "sampled", "ok": True, "detail": "[ok] all 200 samples; [bold]not bold[/bold]"}]}])
    out = capsys.readouterr().out
    tokens = out.split()
    for word in ("[ok]", "[bold]not", "bold[/bold]", "a[b]", "[9]"):  # cells wrap at spaces, never inside a word
        assert word in tokens, word


def test_piped_tables_are_not_truncated():
    """`pptnc scenarios | cat` at COLUMNS=40: every word of every description whole, no ellipsis, and no line
    over 40 characters but those holding one path or command that cannot be broken."""
    from pptnc_proof.input.scenarios import list_scenarios

    env = dict(os.environ, COLUMNS="40")
    done = subprocess.run([sys.executable, "-m", "pptnc_proof", "scenarios"], capture_output=True, text=True,
                          env=env, timeout=120)
    assert done.returncode == 0
    tokens = set(re.split(r"[\s│┃]+", done.stdout))
    for name, description in list_scenarios():
        assert name in tokens and set(description.split()) <= tokens, name
    assert "…" not in done.stdout
    for line in done.stdout.splitlines():
        assert len(line) <= 40 or len(line.split()) == 1, line  # a path alone on its line may be longer


def test_print_table_fits_the_width_and_never_cuts_a_word(capsys, monkeypatch):
    """At COLUMNS=60 a table with a long number is sized so that the number stays whole; a long title is a
    wrapped paragraph; a word longer than the line is kept whole on its own line; the written files are listed."""
    from rich.table import Table

    monkeypatch.setenv("COLUMNS", "60")
    table = Table(title="t", expand=True)
    table.add_column("a")
    table.add_column("b")
    table.add_row("word " * 30, "0.000412345678")
    console = make_console()
    assert console.width == 60
    print_table(console, table)
    narrow = Table(title="a long title " * 8)
    narrow.add_column("k")
    narrow.add_row("x" * 70)
    print_table(console, narrow)
    print_written(["/d/a.csv", "/d/b.png"], console)
    out = capsys.readouterr().out
    assert "0.000412345678" in out and "x" * 70 in out
    assert max(len(line) for line in out.splitlines() if "x" * 70 not in line) <= 60
    assert "a long title a long title" in out and "…" not in out
    assert "wrote 2 file(s) to /d: a.csv, b.png" in out


def test_print_written_names_each_file_once(capsys, tmp_path, monkeypatch):
    """A file written twice, or named once relative and once absolute, is listed once, in one folder (shown
    relative to the working directory)."""
    monkeypatch.chdir(tmp_path)
    console = make_console()
    print_written(["out/a.pdf", "out/a.pdf", str(tmp_path / "out" / "a.pdf"), "out/b.tex"], console)
    out = capsys.readouterr().out
    assert "wrote 2 file(s) to out: a.pdf, b.tex" in out


def test_progress_only_on_a_terminal(capsys, monkeypatch):
    """The stage progress is silent when stderr is not a terminal (as under pytest) or when disabled."""
    monkeypatch.delenv("PPTNC_PROGRESS", raising=False)
    with StageProgress("audit x") as progress:
        progress("network fits")
    assert progress.status is None and capsys.readouterr().err == ""
    assert StageProgress("x", enabled=False).enabled is False


class _Clock:
    """A settable time.monotonic."""

    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def test_progress_lines_estimate_the_time_left_from_the_weights_done(monkeypatch):
    """With weights a=1, b=3, c=1: entering b after 2 s extrapolates 2 s × 4/1 = 8 s left, entering c after
    8 s gives 8 s × 1/4 = 2 s; no estimate before one stage has finished; a stage not in the plan has no
    "of N" and weight 0; the stated limit is shown; PPTNC_PROGRESS=off silences even lines."""
    import io

    import pptnc_proof.cli.common as common

    clock = _Clock()
    monkeypatch.setattr(common.time, "monotonic", clock)
    monkeypatch.delenv("PPTNC_PROGRESS", raising=False)
    stream = io.StringIO()
    progress = StageProgress("audit x", stages={"a": 1, "b": 3, "c": 1}, lines=True, stream=stream,
                             estimate="budget 9 s")
    progress("a")
    clock.now += 2
    progress("b")
    clock.now += 6
    progress("c")
    clock.now += 2
    progress("extra")
    lines = stream.getvalue().splitlines()
    assert lines[0] == "audit x: a (stage 1 of 3, 0 s elapsed, budget 9 s)"
    assert lines[1] == "audit x: b (stage 2 of 3, 2 s elapsed, about 8 s left, budget 9 s)"
    assert lines[2] == "audit x: c (stage 3 of 3, 8 s elapsed, about 2 s left, budget 9 s)"
    assert lines[3] == "audit x: extra (stage 4, 10 s elapsed, about 0 s left, budget 9 s)"
    positional = StageProgress("report x", stages=[10.0, 30.0], lines=True, stream=io.StringIO())
    positional("first variant")
    clock.now += 5
    positional("second variant")
    assert "about 15 s left" in positional.stream.getvalue()  # 5 s × 30/10
    monkeypatch.setenv("PPTNC_PROGRESS", "off")
    quiet = StageProgress("x", stages=2, lines=True, stream=io.StringIO())
    quiet("a")
    assert quiet.stream.getvalue() == "" and not quiet.enabled


def test_progress_env_lines_prints_on_stderr_only(monkeypatch, capsys):
    """PPTNC_PROGRESS=lines prints one line per stage on stderr (wrapped), nothing on stdout, without a terminal."""
    monkeypatch.setenv("PPTNC_PROGRESS", "lines")
    with StageProgress("compare x", stages=["pptnc", "pid"]) as progress:
        progress("pptnc")
        progress("pid")
    out = capsys.readouterr()
    assert out.out == "" and "compare x: pptnc (stage 1 of 2" in out.err and "compare x: pid (stage 2 of 2" in out.err


def test_audit_summary_formats_its_numbers():
    """The physical lower bound is printed with four significant digits, 'n/a' when unknown."""
    from pptnc_proof.cli.audit_cmd import _number

    assert _number(0.1106698936112256) == "0.1107" and _number(None) == "n/a"


def _suggest_on_a_terminal(columns):
    """`pptnc check paper-2dof --suggest --no-simulate` on a pseudo-terminal COLUMNS wide (the suggestion comes
    from the checker's levels, not from the falsification); the text with ANSI codes removed."""
    leader, follower = pty.openpty()
    env = dict(os.environ, COLUMNS=str(columns), LINES="50", TERM="xterm")
    proc = subprocess.Popen([sys.executable, "-m", "pptnc_proof", "check", "paper-2dof", "--suggest", "--no-simulate"],
                            stdin=follower, stdout=follower, stderr=follower, env=env, close_fds=True)
    os.close(follower)
    chunks = []
    while True:
        try:
            chunk = os.read(leader, 65536)
        except OSError:
            break
        if not chunk:
            break
        chunks.append(chunk)
    proc.wait(timeout=300)
    os.close(leader)
    return ANSI.sub("", b"".join(chunks).decode("utf-8", "replace")).replace("\r", "")


@pytest.mark.slow
@pytest.mark.parametrize("columns", [40, 80, 120])
def test_suggested_toml_parses_as_printed_on_a_terminal(columns):
    """The suggestion is printed plain on a terminal of any width: the lines after its header parse as TOML,
    every comment line still starts with '#'."""
    text = _suggest_on_a_terminal(columns)
    snippet = text.split("# Suggested parameters (`pptnc check --suggest`):", 1)[1]
    data = tomllib.loads(snippet)
    assert "controller" in data and data["controller"]["Tc"] > 0


@pytest.mark.parametrize("argv, target", [
    (["audit", "paper-2dof-tuned", "--samples", "0"], "pptnc_proof.analysis.audit.audit"),
    (["compare", "paper-2dof-tuned", "--controllers", "pid"], "pptnc_proof.analysis.compare.run_comparison"),
    (["report", "paper-2dof-tuned", "--no-pdf"], "pptnc_proof.presentation.report.collect.compute_variant"),
])
def test_ctrl_c_exits_130_and_leaves_the_folder_as_it_was(argv, target, tmp_path, capsys):
    """Ctrl-C in the middle of audit, compare or report: exit 130, a line saying what was kept, and the
    output folder exactly as before (here: a previous file untouched, nothing half-written)."""
    from unittest import mock

    keep = tmp_path / "earlier.txt"
    keep.write_text("previous run")
    with mock.patch(target, side_effect=KeyboardInterrupt):
        with pytest.raises(SystemExit) as done:
            main(argv + ["--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert done.value.code == 130 and "interrupted" in err and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["earlier.txt"] and keep.read_text() == "previous run"


def test_bad_scheduler_address_is_one_line(capsys):
    """`sweep --scheduler 'not a url'`: exit 2 with one line, before any work."""
    with pytest.raises(SystemExit) as done:
        main(["sweep", "paper-2dof-tuned", "--grid", "k1=0.3", "--scheduler", "not a url"])
    err = capsys.readouterr().err
    assert done.value.code == 2 and "--scheduler 'not a url'" in err and len(err.strip().splitlines()) == 1


def test_angle_and_time_options_accept_units():
    """--tol 1deg, 2mrad, 0.01 and --dt 5ms, 200us, 0.005 are converted; an unknown unit is one line naming the
    option and the units (click's usage error, exit 2)."""
    import math

    import click

    from pptnc_proof.cli.common import angle, seconds

    tol = angle("--tol")
    assert tol("1deg") == pytest.approx(math.pi / 180) and tol("2mrad") == pytest.approx(2e-3)
    assert tol("0.01") == 0.01 and tol(0.01) == 0.01 and tol(None) is None
    dt = seconds("--dt")
    assert dt("5ms") == pytest.approx(5e-3) and dt("200us") == pytest.approx(2e-4) and dt("0.005") == 0.005
    with pytest.raises(click.BadParameter, match=r"--tol: '1xyz' is not an angle .*deg"):
        tol("1xyz")
    with pytest.raises(click.BadParameter, match=r"--dt: '5 parsecs' is not a time"):
        dt("5 parsecs")


def test_tol_in_degrees_reaches_the_check(capsys):
    """`pptnc check --tol 1deg` runs with 0.01745 rad; `--tol 1xyz` exits 2."""
    import json as _json

    with pytest.raises(SystemExit) as done:
        main(["check", "paper-2dof-tuned", "--no-simulate", "--tol", "1deg", "--json"])
    assert done.value.code == 0
    assert _json.loads(capsys.readouterr().out)["settings"]["tol"] == pytest.approx(0.0174533, rel=1e-5)
    with pytest.raises(SystemExit) as done:
        main(["check", "paper-2dof-tuned", "--no-simulate", "--tol", "1xyz"])
    assert done.value.code == 2
