"""Every command's human output at COLUMNS=80: no line longer, no cut cell, no word broken.

Each command runs in-process on a bundled scenario or on a short two-joint
or nine-joint copy (T_c = 1 s, 1.2 s simulated, so that the heavy commands
take seconds rather than minutes). The checks:

- no line is longer than 80 characters;
- no table cell ends in an ellipsis;
- the words that must be copied or read whole — verdict words, finding
  codes, obligation names, file names, the replay command — appear
  unbroken in the text (on one line).
"""

import re
from pathlib import Path
from types import SimpleNamespace

import pytest

from pptnc_proof.cli import main
from pptnc_proof.input.scenarios import EXAMPLES_DIR

WIDTH = 80
CUT_CELL = re.compile(r"…\s*([│┃|]|$)", re.MULTILINE)


def _short_copy(tmp_path, example, name):
    """A copy of a bundled file with T_c = 1 s and 1.2 s simulated (the commands run in seconds)."""
    text = (EXAMPLES_DIR / example).read_text()
    text = re.sub(r"(?m)^name = .*$", f'name = "{name}"', text)
    text = re.sub(r"(?m)^Tc = .*$", "Tc = 1.0", text)
    text = re.sub(r"(?m)^duration = .*$", "duration = 1.2", text)
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


def _run(args, capsys):
    """Run the CLI in-process; return (exit code, stdout)."""
    with pytest.raises(SystemExit) as done:
        main(args)
    return done.value.code, capsys.readouterr().out


def _assert_fits(out, whole=()):
    """No line over WIDTH, no cell cut with an ellipsis, each of ``whole`` on one line."""
    long = [line for line in out.splitlines() if len(line) > WIDTH]
    assert not long, "\n".join(long[:5])
    assert not CUT_CELL.search(out), CUT_CELL.search(out).group(0)
    lines = out.splitlines()
    broken = [word for word in whole if word and not any(word in line for line in lines)]
    assert not broken, broken[:10]


@pytest.fixture
def width80(monkeypatch, tmp_path):
    """COLUMNS=80 and the working directory in ``tmp_path`` (printed paths are relative to it)."""
    monkeypatch.setenv("COLUMNS", str(WIDTH))
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _capture(monkeypatch, module, name):
    """Wrap ``module.name`` so that its last result is kept in the returned list."""
    import importlib

    target = importlib.import_module(module)
    original = getattr(target, name)
    kept = []

    def wrapper(*args, **kwargs):
        kept.append(original(*args, **kwargs))
        return kept[-1]

    monkeypatch.setattr(target, name, wrapper)
    return kept


@pytest.mark.parametrize("command", [name.rsplit(".", 1)[1].removesuffix("_cmd") for name in
                                     __import__("pptnc_proof.cli", fromlist=["COMMAND_MODULES"]).COMMAND_MODULES])
def test_help_fits_and_keeps_paths_whole(command, width80, capsys):
    """`pptnc COMMAND --help` at 80 columns: no line longer, and the default output folder never split."""
    code, out = _run([command, "--help"], capsys)
    assert code == 0
    _assert_fits(out, [f"pptnc-runs/{command}/<scenario>"] if f"pptnc-runs/{command}/" in " ".join(out.split())
                 else [])
    assert "pptnc-\n" not in out


def test_scenarios_fit_and_show_their_files(width80, capsys):
    """`pptnc scenarios`: every name, file name and the folder, whole; the copy command on its own line."""
    from pptnc_proof.input.scenarios import list_scenarios, scenario_path

    code, out = _run(["scenarios"], capsys)
    names = [name for name, _ in list_scenarios()]
    files = [scenario_path(name).name for name in names]
    assert code == 0
    _assert_fits(out, names + files + [str(EXAMPLES_DIR)])


@pytest.mark.parametrize("scenario", ["paper-2dof", "paper-9dof"])
def test_check_without_simulation_fits(scenario, width80, capsys, monkeypatch):
    """`pptnc check --no-simulate` on the two- and nine-joint files: every code, status and level whole."""
    kept = _capture(monkeypatch, "pptnc_proof.analysis.checker", "check")
    code, out = _run(["check", scenario, "--no-simulate"], capsys)
    report = kept[-1]
    words = [f.code for f in report.violations + report.warnings] + [level.name for level in report.levels]
    assert code == 1 and "fails at:" in out
    _assert_fits(out, words)
    for level in report.levels:  # a status word such as "not covered" may wrap at its space, never inside a word
        for word in level.status.split():
            assert re.search(rf"\b{re.escape(word)}\b", out), word


def test_list_layout_when_columns_cannot_fit(width80, capsys):
    """Teeth for the policy: a table whose longest words cannot stand side by side becomes a list, whole."""
    from rich.table import Table

    from pptnc_proof.cli.common import make_console, print_table

    table = Table(title="t")
    for col in ("a", "b", "c"):
        table.add_column(col)
    words = ["settling-bound-conservative-and-long", "obligation.step.62.actual.repaired", "0.000412345678901"]
    table.add_row(*words)
    print_table(make_console(), table)
    out = capsys.readouterr().out
    _assert_fits(out, words)
    assert "b: obligation.step.62.actual.repaired" in out and "┃" not in out


@pytest.mark.slow
def test_check_with_counterexamples_fits_and_the_replay_command_is_whole(width80, capsys):
    """`pptnc check` with its empirical level on a short two-joint file: the replay command is on one line."""
    path = _short_copy(width80, "paper_2dof.toml", "short-2dof")
    code, out = _run(["check", str(path), "--falsify-samples", "2", "--falsify-generations", "0",
                      "--out", "cex"], capsys)
    files = sorted(Path("cex").glob("counterexample-*.toml"))
    assert code == 1
    whole = [f.name for f in files] + ([f"pptnc simulate {Path('cex') / files[0].name}"] if files else [])
    _assert_fits(out, whole + ["sampling-floor"])


@pytest.mark.slow
def test_lemmas_fit(width80, capsys, monkeypatch):
    """`pptnc lemmas`: every obligation name whole (a list when the table cannot fit)."""
    kept = _capture(monkeypatch, "pptnc_proof.cli.lemmas_cmd", "collect")
    code, out = _run(["lemmas", "--samples", "5"], capsys)
    assert code == 0
    _assert_fits(out, [ob["id"] for entry in kept[-1] for ob in entry["obligations"]])


@pytest.mark.slow
def test_prove_summary_fits(width80, capsys, monkeypatch):
    """`pptnc prove paper-2dof`: a summary (not hundreds of lines), every obligation and verdict whole."""
    kept = _capture(monkeypatch, "pptnc_proof.analysis.proof_check", "prove_scenario")
    code, out = _run(["prove", "paper-2dof"], capsys)
    proof = kept[-1]
    assert code == 1 and len(out.splitlines()) < 120 and "--details" in out
    _assert_fits(out, [ob.id for ob in proof.obligations] + ["refuted", "proved", "assumed"])


@pytest.mark.slow
@pytest.mark.parametrize("example", ["paper_2dof.toml", "paper_9dof.toml"])
def test_simulate_fits_and_exits_1_when_it_fails(example, width80, capsys, monkeypatch):
    """`pptnc simulate` on short two- and nine-joint copies: the FAILS lines wrapped, every file name whole
    (the figures are left out: their rendering is not what is tested here)."""
    monkeypatch.setattr("pptnc_proof.cli.simulate_cmd._stage_figures", lambda run, figures, name: None)
    monkeypatch.setattr("pptnc_proof.presentation.figures.simulation_figures", lambda *args, **kwargs: {})
    path = _short_copy(width80, example, "short-" + example.split("_")[1].split(".")[0])
    code, out = _run(["simulate", str(path), "--out", "sim", "--quiet"], capsys)
    assert code in (0, 1) and (code == 1) == ("FAILS:" in out)
    _assert_fits(out, [p.name for p in Path("sim").iterdir()])


@pytest.mark.slow
def test_compare_fits(width80, capsys):
    """`pptnc compare` (PPTNC and PID) on the short two-joint copy."""
    path = _short_copy(width80, "paper_2dof_tuned.toml", "short-tuned")
    code, out = _run(["compare", str(path), "--controllers", "pid", "--no-figures", "--out", "cmp"], capsys)
    assert code == 0
    _assert_fits(out, ["pptnc", "pid"] + [p.name for p in Path("cmp").iterdir()])


@pytest.mark.slow
def test_audit_fits_and_states_failed_claims_as_observed(width80, capsys, monkeypatch):
    """`pptnc audit --samples 0` on the short two-joint copy: each step and verdict whole (the proof's verdicts
    and the figures stubbed: they are tested with the prover and the figures)."""
    from pptnc_proof.analysis.audit.steps import AUDIT_KEYS

    # the proof's verdicts as the prover gives them (the longest method name included), without the prover's run
    fake = {label: {"verdict": "proved", "method": "identity+lemma"} for label in AUDIT_KEYS}
    monkeypatch.setattr("pptnc_proof.analysis.proof_check.proof_verdicts", lambda *args: fake)
    monkeypatch.setattr("pptnc_proof.cli.audit_cmd.write_figures", lambda result, run: None)
    kept = _capture(monkeypatch, "pptnc_proof.analysis.audit", "audit")
    path = _short_copy(width80, "paper_2dof.toml", "short-2dof")
    code, out = _run(["audit", str(path), "--samples", "0", "--out", "aud"], capsys)
    result = kept[-1]
    # a multi-word step label may wrap at its spaces, like prose; each of its words stays whole
    labels = [word for s in result.step_results for word in s.equation.split()]
    words = labels + [str(s.verdict) for s in result.step_results]
    _assert_fits(out, words + [p.name for p in Path("aud").iterdir()])
    for step in result.step_results:
        if step.equation == "settling within tol by Tc" and not step.holds:
            assert step.description.startswith("observed: ") and "runs do not settle" in step.description


@pytest.mark.slow
def test_fidelity_fits(width80, capsys):
    """`pptnc fidelity` (nominal start, implicit scheme, no period study, a 3 s reference budget) on the short
    two-joint copy."""
    path = _short_copy(width80, "paper_2dof_tuned.toml", "short-tuned")
    code, out = _run(["fidelity", str(path), "--samples", "0", "--periods", "none", "--schemes", "implicit",
                      "--max-seconds", "3", "--out", "fid"], capsys)
    assert code == 0
    _assert_fits(out, ["fidelity.json"])


@pytest.mark.slow
def test_sweep_fits(width80, capsys):
    """`pptnc sweep` over two values of T_c on the short two-joint copy: no value cut to three characters."""
    path = _short_copy(width80, "paper_2dof_tuned.toml", "short-tuned")
    code, out = _run(["sweep", str(path), "--grid", "Tc=1,1.5", "--samples", "1", "--workers", "1", "--no-plots",
                      "--out", "swp"], capsys)
    assert code == 0
    _assert_fits(out, ["simulated", "not covered", "points.csv"])


@pytest.mark.slow
def test_tune_fits(width80, capsys):
    """`pptnc tune` with a tiny budget on the short two-joint copy: the front's column says Theorem 1's bound."""
    path = _short_copy(width80, "paper_2dof_tuned.toml", "short-tuned")
    code, out = _run(["tune", str(path), "--target", "max-error-after-Tc=0.01", "--budget", "4", "--popsize", "4",
                      "--starts", "1", "--rounds", "1", "--out", "tun"], capsys)
    assert code in (0, 1)
    _assert_fits(out, [])
    assert "guaranteed" not in out.lower()


def test_report_reuse_says_how_to_recompute(width80, capsys, monkeypatch):
    """`pptnc report` reusing caches: the lines fit, the recompute command is whole with the time it took."""
    import pptnc_proof.presentation.report as report

    provenance = SimpleNamespace(git_revision="0123456789abcdef0123", date="2026-12-22T10:00:00+00:00",
                                 sha256="f" * 64)
    variants = [SimpleNamespace(scenario=SimpleNamespace(name=name), provenance=provenance, compute_seconds=seconds)
                for name, seconds in (("paper-2dof", 400.0), ("paper-2dof-tuned", 320.0))]
    fake = SimpleNamespace(variants=variants, cache_status=("reused", "reused"), experiment_status=None,
                           experiment=None, build=None, pdf=None, tex=Path("paper-2dof.tex"))
    monkeypatch.setattr(report, "build_report", lambda *args, **kwargs: fake)
    code, out = _run(["report", "paper-2dof", "--no-pdf"], capsys)
    assert code == 0
    _assert_fits(out, ["pptnc report paper-2dof --recompute", "about 12 min"])
    assert out.count("reused cached results") == 2
