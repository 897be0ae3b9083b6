"""`pptnc fidelity`: options, exit codes, the printed account."""

import json

import pytest

from pptnc_proof.cli import main
from pptnc_proof.cli.fidelity_cmd import parse_periods, summary_lines


def _run(argv, capsys):
    with pytest.raises(SystemExit) as done:
        main(argv)
    return done.value.code, capsys.readouterr()


def test_periods_in_milliseconds():
    """--periods is a comma-separated list of milliseconds; 'none' is no period study."""
    assert parse_periods("5,2,1,0.5") == (0.005, 0.002, 0.001, 0.0005)
    assert parse_periods("none") == ()


@pytest.mark.parametrize("argv, message", [
    (["--schemes", "held,backward"], "--schemes: backward given; choose from held, implicit, explicit"),
    (["--periods", "5,x"], "--periods: 'x' is not a number of milliseconds"),
    (["--periods", "-1"], "--periods: -1.0 ms must be a finite number > 0"),
    (["--samples", "-1"], "--samples must be >= 0, got -1"),
    (["--duration", "2"], "shorter than Tc"),
])
def test_bad_options_exit_2(argv, message, capsys, tmp_path):
    """Every bad option is one line, exit 2."""
    code, out = _run(["fidelity", "paper-2dof-tuned", "--json", "--out", str(tmp_path)] + argv, capsys)
    assert code == 2 and message in json.loads(out.out)["error"]["message"]


def test_summary_names_each_system():
    """The text account names the law's reference and each implementation."""
    data = {
        "scenario": "s", "samples": 2, "tol": 0.01, "default_scheme": "implicit", "agreeing_schemes": ["implicit"],
        "reference": {"system": "the law (continuous, converged at h = 0.00015625 s, checked against 0.0003125 s)",
                      "outcome": {"settling": 2, "samples": 2, "worst_error_after_Tc": 4e-4}, "converged": 2,
                      "samples": 2, "reason": "converged", "seconds": 3.0},
        "schemes": [{"system": "the 5 ms implementation, scheme held", "settling": 1, "samples": 2,
                     "worst_error_after_Tc": 6.3, "diverged": 0, "agrees_with_reference": 1,
                     "discretization_failures": [{"index": 1}]}],
        "periods": [{"period": 0.002, "scheme": "held", "settling": 2, "samples": 2, "worst_error_after_Tc": None}],
    }
    text = "\n".join(summary_lines(data))
    assert "the law (continuous, converged at h = 0.00015625 s" in text
    assert "the 5 ms implementation, scheme held: 1/2 settle" in text and "fails on 1 starts where the law" in text
    assert "2 ms, held: 2/2, a start diverged" in text and "worst 6.3 rad" in text


@pytest.mark.slow
def test_fidelity_end_to_end_writes_its_json(tmp_path, capsys):
    """A one-draw study without the period study: the JSON names the law's step and each scheme, and is written."""
    code, out = _run(["fidelity", "paper-2dof-tuned", "--samples", "1", "--duration", "4.2", "--periods", "none",
                      "--schemes", "held,implicit", "--json", "--out", str(tmp_path)], capsys)
    data = json.loads(out.out)
    assert code == 0 and data["samples"] == 2 and [run["scheme"] for run in data["schemes"]] == ["held", "implicit"]
    assert data["reference"]["all_converged"] and data["reference"]["system"].startswith("the law (continuous")
    assert (tmp_path / "fidelity.json").exists() and data["periods"] == []
