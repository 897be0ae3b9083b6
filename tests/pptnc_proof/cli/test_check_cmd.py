"""Tests of ``pptnc check`` and ``pptnc scenarios``: exit codes, JSON contract, bad input."""

import json

import pytest

from pptnc_proof.cli import main
from pptnc_proof.input.scenarios import EXAMPLES_DIR

TUNED = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()


def run(args, capsys):
    """Run the CLI in-process; return (exit code, stdout, stderr)."""
    with pytest.raises(SystemExit) as done:
        main(args)
    out = capsys.readouterr()
    return done.value.code, out.out, out.err


def test_no_simulate_exit_0_json_contract(capsys):
    """Without the empirical level paper-2dof-tuned exits 0; --json prints the ladder and the constants."""
    code, out, _ = run(["check", "paper-2dof-tuned", "--json", "--no-simulate"], capsys)
    data = json.loads(out)
    assert code == 0 and data["passed"] is True and "valid" not in data
    assert data["levels_run"] == ["hypotheses", "coverage", "practical"]
    assert {k: v["status"] for k, v in data["ladder"].items()} == {
        "hypotheses": "hold", "coverage": "not covered", "practical": "hold", "empirical": "not simulated"}
    for key in ("alpha", "beta", "gamma", "m_p", "m_q", "gamma_required", "guaranteed_settling_time"):
        assert isinstance(data["constants"][key], float)
    assert data["violations"] == []
    for finding in data["warnings"]:
        assert set(finding) >= {"code", "parameter", "message", "suggestion", "level"}


def test_violation_exit_1(capsys):
    """paper-9dof exits 1 with settling-bound-exceeds-Tc among its violations (the γ finding)."""
    code, out, _ = run(["check", "paper-9dof", "--json", "--no-simulate"], capsys)
    data = json.loads(out)
    assert code == 1 and data["passed"] is False and data["failing_levels"] == ["hypotheses", "practical"]
    assert "settling-bound-exceeds-Tc" in {v["code"] for v in data["violations"]}
    assert data["constants"]["guaranteed_settling_time"] == pytest.approx(11.54, abs=0.01)


def test_empirical_counterexamples_written_and_exit_1(tmp_path, capsys):
    """paper-2dof (published gains, 5 ms): the empirical level fails, its counterexamples are written as TOML
    files that load, and the text names the failing levels and the simulated system."""
    args = ["check", "paper-2dof", "--falsify-samples", "2", "--no-replay", "--out", str(tmp_path)]
    code, out, _ = run(args, capsys)
    flat = " ".join(out.split())  # paragraphs and table cells are wrapped at spaces; the command has its own line
    assert code == 1 and "fails at: practical, empirical" in flat and "5 ms implementation, scheme implicit" in flat
    files = sorted(tmp_path.glob("counterexample-*.toml"))
    assert files and f"wrote {len(files)} file(s) to {tmp_path}" in flat and f"  pptnc simulate {files[0]}\n" in out
    from pptnc_proof.input.params import load_scenario

    assert load_scenario(files[0]).initial.q is not None


def test_text_never_says_guaranteed_when_not_covered(capsys):
    """The proof does not cover the two-link arm: the text output does not contain "guarantee"."""
    code, out, _ = run(["check", "paper-2dof-tuned", "--no-simulate"], capsys)
    assert code == 0 and "guarantee" not in out.lower() and "proof does not cover this plant" in out
    assert "levels run: hypotheses, coverage, practical" in " ".join(out.split())  # a wrapped paragraph


def test_strict_fails_on_coverage(capsys):
    """--strict: the proof's coverage counts; the two-link arm is not covered, so exit 1."""
    code, out, _ = run(["check", "paper-2dof-tuned", "--no-simulate", "--strict", "--json"], capsys)
    assert code == 1 and json.loads(out)["failing_levels"] == ["coverage"]


def test_broken_rho_file_exit_1(capsys):
    """The bundled broken_rho.toml is a readable file with violations rho-range and beta-nonpositive."""
    code, out, _ = run(["check", str(EXAMPLES_DIR / "broken_rho.toml"), "--json"], capsys)
    data = json.loads(out)
    assert code == 1 and {v["code"] for v in data["violations"]} == {"rho-range", "beta-nonpositive"}
    assert data["constants"]["gamma"] is None


def test_table_output(capsys):
    """Without --json a table names the codes and the verdict."""
    code, out, _ = run(["check", "paper-2dof", "--no-simulate"], capsys)
    assert code == 1 and "sampling-floor" in out and "violation" in out and "Verdict ladder" in out


def test_tol_option(capsys):
    """--tol 0.05 lets the 9-joint chattering floor (0.033 rad) pass; the γ finding remains."""
    code, out, _ = run(["check", "paper-9dof", "--json", "--tol", "0.05", "--no-simulate"], capsys)
    codes = {v["code"] for v in json.loads(out)["violations"]}
    assert code == 1 and codes == {"settling-bound-exceeds-Tc"}


def test_bad_tol_is_input_error(capsys):
    """--tol 0 is bad input: exit 2 with a JSON error."""
    code, out, _ = run(["check", "paper-2dof-tuned", "--json", "--tol", "0"], capsys)
    assert code == 2 and json.loads(out)["error"]["code"] == "out-of-range"


BAD_INPUTS = {
    "missing": None,
    "not-toml": "k1 = = 3 [[[",
    "empty": "",
    "binary": b"\x00\xff\xfe\x89garbage\x00",
    "missing-key": TUNED.replace("lam = 0.1\n", ""),
    "unknown-key": TUNED.replace("k1 = 0.3", "kk1 = 0.3"),
    "string": TUNED.replace("k1 = 0.3", 'k1 = "twenty"'),
    "nan": TUNED.replace("q = 1.2", "q = nan"),
    "inf": TUNED.replace("a = 2.0", "a = inf"),
}


@pytest.mark.parametrize("case", sorted(BAD_INPUTS))
@pytest.mark.parametrize("as_json", [True, False])
def test_bad_input_exit_2(tmp_path, capsys, case, as_json):
    """Every kind of bad file exits 2 with a one-line reason (JSON error object with --json), no traceback."""
    path = tmp_path / f"{case}.toml"
    content = BAD_INPUTS[case]
    if isinstance(content, bytes):
        path.write_bytes(content)
    elif content is not None:
        path.write_text(content)
    code, out, err = run(["check", str(path)] + (["--json"] if as_json else []), capsys)
    assert code == 2
    assert "Traceback" not in out + err
    if as_json:
        error = json.loads(out)["error"]
        assert error["code"] and "\n" not in error["message"]
    else:
        assert err.startswith("error [") and err.count("\n") == 1
    if case == "unknown-key":
        assert "did you mean 'k1'" in out + err


def test_unknown_scenario_name(capsys):
    """An unknown scenario name exits 2 and suggests the nearest bundled one."""
    code, _, err = run(["check", "paper-2dof-tund"], capsys)
    assert code == 2 and "paper-2dof-tuned" in err


def test_scenarios_lists_bundled(capsys):
    """`pptnc scenarios --json` lists the paper's examples and no broken file."""
    code, out, _ = run(["scenarios", "--json"], capsys)
    names = {row["name"] for row in json.loads(out)}
    assert code == 0 and {"paper-2dof", "paper-2dof-load", "paper-9dof", "paper-experiment"} <= names
    assert not any(n.startswith("broken") for n in names)


def test_suggest_option(capsys):
    """--suggest adds a TOML [controller] snippet (JSON key "suggest") run through the ladder; the exit code
    still reflects the file."""
    import tomllib

    code, out, _ = run(["check", "paper-2dof", "--json", "--suggest", "--no-simulate"], capsys)
    data = json.loads(out)
    assert code == 1 and data["suggest"]["toml"].startswith("[controller]")
    assert set(data["suggest"]["changes"]) == {"k1", "k2"}
    assert tomllib.loads(data["suggest"]["toml"])["controller"]["k1"] == data["suggest"]["controller"]["k1"]
    assert data["suggest"]["passes"] is True and data["suggest"]["ladder"]["levels"]["practical"]["status"] == "hold"


@pytest.mark.slow
def test_suggest_that_still_fails_is_not_offered_as_valid(tmp_path, capsys):
    """With the empirical level on, the paper-2dof suggestion still fails in simulation (5 ms, held η update):
    the output says so instead of offering it as valid."""
    code, out, _ = run(["check", "paper-2dof", "--json", "--suggest", "--falsify-samples", "8",
                        "--falsify-generations", "0", "--out", str(tmp_path)], capsys)
    suggestion = json.loads(out)["suggest"]
    if suggestion["passes"]:
        assert "passes every level that ran" in suggestion["notes"][-1]
    else:
        assert suggestion["notes"][-1].startswith("NOT offered as valid") and "empirical" in suggestion["notes"][-1]


@pytest.mark.slow
def test_check_path_imports_no_heavy_library():
    """`pptnc check` of a two-joint scenario without the empirical level imports neither sympy nor Pinocchio
    nor cvxpy (what made it take 1.5-4 s); `--suggest` does import cvxpy (teeth: the probe sees imports)."""
    import subprocess
    import sys

    def imported(*args):
        done = subprocess.run([sys.executable, "-X", "importtime", "-m", "pptnc_proof", *args],
                              capture_output=True, text=True, timeout=300)
        return {line.rsplit("|", 1)[1].strip().split(".")[0] for line in done.stderr.splitlines() if "|" in line}

    heavy = {"sympy", "pinocchio", "cvxpy", "matplotlib"}
    assert not imported("check", "paper-2dof-tuned", "--no-simulate") & heavy
    assert "cvxpy" in imported("check", "paper-2dof-tuned", "--no-simulate", "--suggest")


@pytest.mark.slow
@pytest.mark.parametrize("tc", ["1e-6", "1e9"])
def test_suggest_at_the_edges_of_the_tc_range(tc, tmp_path, capsys):
    """`check --suggest` at the smallest and largest T_c a file may carry: a verdict (0 or 1), no traceback."""
    from pptnc_proof.input.scenarios import EXAMPLES_DIR

    text = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()
    path = tmp_path / "edge.toml"
    path.write_text("\n".join(f"Tc = {tc}" if line.startswith("Tc =") else line for line in text.splitlines()))
    with pytest.raises(SystemExit) as done:
        main(["check", str(path), "--suggest", "--no-simulate", "--out", str(tmp_path / "out")])
    out = capsys.readouterr()
    assert done.value.code in (0, 1) and "Traceback" not in out.err
    assert "# Suggested parameters" in out.out
