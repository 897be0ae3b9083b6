"""``pptnc prove``: the JSON contract, the exit codes (0 proved, 1 refuted or unknown, 2 bad input)."""

import json

import pytest

from pptnc_proof.cli import main


def run(args, capsys):
    """Run the CLI in-process; return (exit code, stdout, stderr)."""
    with pytest.raises(SystemExit) as done:
        main(args)
    out = capsys.readouterr()
    return done.value.code, out.out, out.err


@pytest.mark.parametrize("args", [["prove"], ["prove", "paper-2dof", "--general"], ["prove", "--general",
                                  "--timeout", "0"], ["prove", "no-such-scenario"], ["prove", "--general",
                                  "--eta-drive", "tanh"]])
def test_bad_input_exits_2(args, capsys):
    """No scenario and no --general, both, a non-positive timeout, an unknown scenario, a bad drive: exit 2."""
    code, out, err = run(args + ["--json"], capsys)
    assert code == 2 and "error" in json.loads(out)


@pytest.mark.slow
def test_paper_2dof_json(capsys):
    """Every non-gap step proved, the gaps refuted with replayed counterexamples; exit 1; the b range named."""
    code, out, _ = run(["prove", "paper-2dof", "--json"], capsys)
    data = json.loads(out)
    assert code == 1 == data["exit_code"]
    by_id = {ob["id"]: ob for ob in data["obligations"]}
    assert by_id["step.62"]["verdict"] == "proved" and by_id["chain"]["method"] == "identity"
    assert by_id["gap.e1*eta"]["verdict"] == "refuted" and by_id["gap.e1*eta"]["counterexample"]["replayed"]
    assert by_id["step.62.actual.repaired"]["verdict"] == "proved"
    assert data["b_range"][0][0] < 0.1 < 0.17 < data["b_range"][0][1]
    assert "For this arm the proof does not cover b ∈ [0.0965" in data["verdict"]
    assert data["counts"]["unknown"] == 0


@pytest.mark.slow
def test_general_text_output(capsys):
    """The table, the gap terms, the verdict and what "proved" means are printed; exit 1 (the gaps)."""
    code, out, _ = run(["prove", "--general", "--eta-drive", "sat"], capsys)
    assert code == 1
    assert "s2*(b-1)*sat(tau)" in out and "Verdict: Theorem 1 is proved" in out and "every state" in out


def test_bad_theorem_exits_2(capsys):
    """--theorem accepts 1 or 1' (1p, 1′ as spellings of 1')."""
    code, out, _ = run(["prove", "--general", "--theorem", "2", "--json"], capsys)
    assert code == 2 and "--theorem" in json.loads(out)["error"]["message"]


@pytest.mark.slow
def test_theorem_1p_scenario_json(capsys):
    """``prove paper-2dof-tuned --theorem 1'``: every obligation proved, exit 0, the b range and T_c″ named."""
    code, out, _ = run(["prove", "paper-2dof-tuned", "--theorem", "1p", "--json"], capsys)
    data = json.loads(out)
    assert code == 0 == data["exit_code"] and data["theorem"] == "1'"
    assert data["counts"]["refuted"] == 0 == data["counts"]["unknown"]
    by_id = {ob["id"]: ob for ob in data["obligations"]}
    assert by_id["1p.62"]["verdict"] == "proved" and by_id["1p.chain"]["method"] == "identity"
    assert by_id["1p.teeth.1p.b"]["verdict"] == "proved" and by_id["1p.e1*eta.family"]["verdict"] == "proved"
    assert "b_lo = 0.0965" in data["verdict"] and "1.741 s" in data["verdict"]


def _flat(text):
    """Printed text with the table rules and line breaks gone (a wrapped sentence reads as one line)."""
    return " ".join(text.replace("│", " ").split())


@pytest.mark.slow
def test_prove_and_check_print_the_same_input_gain_range_and_its_sampling(capsys):
    """For one file, `pptnc prove` and `pptnc check` give the same per-joint range of b = 1/M_ii (the load
    scenario: both arms) and state the same sampling, in --json and in the text."""
    code, out, _ = run(["prove", "paper-2dof-load", "--json"], capsys)
    proof = json.loads(out)
    code, out, _ = run(["check", "paper-2dof-load", "--json", "--no-simulate"], capsys)
    gain = json.loads(out)["constants"]["input_gain"]
    assert proof["b_range"] == [list(pair) for pair in zip(gain["lower"], gain["upper"])]
    assert proof["b_sampling"] == gain["sampling"] and "for each of the 2 arms" in gain["sampling"]
    code, out, _ = run(["prove", "paper-2dof-load"], capsys)
    assert "Input gain b = M_ii^-1 (joint 1: [0.0657, 0.18], joint 2: [0.145, 0.168]) over 1004 poses" in _flat(out)
    assert gain["sampling"] in _flat(out)
    code, out, _ = run(["check", "paper-2dof-load", "--no-simulate"], capsys)
    cells = " ".join(line.split("│")[-2] for line in out.splitlines() if line.count("│") >= 3)  # the message column
    assert "(joint 1: [0.0657, 0.18], joint 2: [0.145, 0.168]; b = 1/M_ii over 1004 poses" in _flat(cells)
    assert gain["sampling"] in _flat(cells)
