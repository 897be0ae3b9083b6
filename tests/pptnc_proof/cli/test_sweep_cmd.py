"""Tests of ``pptnc sweep``: JSON contract, resume through the CLI, bad input before anything runs."""

import json

import pytest

from pptnc_proof.cli import main
from pptnc_proof.input.scenarios import EXAMPLES_DIR
from pptnc_proof.analysis.sweep.campaign import local_client
from pptnc_proof.analysis.sweep.store import read_provenance


@pytest.fixture(scope="module")
def scheduler():
    """Address of a LocalCluster with 2 worker processes (closed after the module)."""
    with local_client(workers=2) as client:
        yield client.scheduler.address


@pytest.fixture()
def tiny_file(tmp_path):
    """paper-2dof-tuned with a ±0.2 initial box, as a file."""
    text = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()
    path = tmp_path / "tiny.toml"
    path.write_text(text.replace("box_q = 1.0", "box_q = 0.2").replace("box_dq = 1.0", "box_dq = 0.2"))
    return path


def run(args, capsys):
    """Run the CLI in-process; return (exit code, stdout, stderr)."""
    with pytest.raises(SystemExit) as done:
        main(args)
    out = capsys.readouterr()
    return done.value.code, out.out, out.err


def _args(tiny_file, out, scheduler, *extra):
    """A 2×2 sweep (Tc × rho, rho = 0.7 invalid) of 2 states per point, 0.5 s runs."""
    return ["sweep", str(tiny_file), "--grid", "Tc=4,6", "--grid", "rho=0.5,0.7", "--samples", "2",
            "--batch-size", "2", "--duration", "0.5", "--out", str(out), "--scheduler", scheduler, *extra]


@pytest.mark.slow
def test_json_contract_then_resume(tiny_file, tmp_path, scheduler, capsys):
    """--json prints the documented keys; a second run with the same --out computes no task."""
    out = tmp_path / "out"
    code, stdout, _ = run(_args(tiny_file, out, scheduler, "--json"), capsys)
    data = json.loads(stdout)
    assert code == 0
    for key in ("scenario", "out", "grid", "samples", "seed", "tol", "dt", "mode", "duration", "points",
                "tasks", "interrupted", "files", "plots_skipped", "table"):
        assert key in data, key
    assert data["points"] == {"total": 4, "simulated": 2, "hypotheses_violated": 2, "incomplete": 0}
    assert data["tasks"] == {"total": 4, "computed": 4, "reused": 0, "rejected": []} and data["interrupted"] is False
    rows = {(row["grid"]["Tc"], row["grid"]["rho"]): row for row in data["table"]}
    assert "rho-range" in rows[(4.0, 0.7)]["codes"] and rows[(4.0, 0.7)]["samples"] == 0
    assert rows[(4.0, 0.7)]["gamma"] is None                     # NaN becomes null
    assert rows[(6.0, 0.5)]["samples"] == 2 and isinstance(rows[(6.0, 0.5)]["theorem1_bound_over_Tc"], float)
    assert isinstance(rows[(6.0, 0.5)]["audit_residual_bound_e1"], float)
    assert "residual_over_observed" in data["plots_skipped"]     # 0.5 s runs: no error after T_c to compare
    assert (out / "points.parquet").exists() and (out / "samples.csv").exists()
    assert read_provenance(out / "points.parquet")["grid"] == ["Tc=4,6", "rho=0.5,0.7"]
    code, stdout, _ = run(_args(tiny_file, out, scheduler, "--json"), capsys)
    assert code == 0 and json.loads(stdout)["tasks"] == {"total": 4, "computed": 0, "reused": 4, "rejected": []}


@pytest.mark.slow
def test_human_output(tiny_file, tmp_path, scheduler, capsys):
    """Without --json a table and the task counts are printed (--no-audit: simulation tasks only)."""
    code, stdout, _ = run(_args(tiny_file, tmp_path / "h", scheduler, "--no-plots", "--no-audit"), capsys)
    assert code == 0 and "2 task(s) computed" in stdout and "rho-range" in stdout


@pytest.mark.parametrize("grid,code_name,text", [("k3=1,2", "unknown-key", "did you mean 'k2'"),
                                                 ("Tc=2:8:0", "grid-range", "count"),
                                                 ("dt=0.005,1", "out-of-range", "grid point")])
def test_bad_grid_exit_2_before_running(tiny_file, tmp_path, capsys, grid, code_name, text):
    """A bad grid is exit 2 with a JSON error naming the problem; no output directory is created."""
    out = tmp_path / "never"
    code, stdout, _ = run(["sweep", str(tiny_file), "--grid", grid, "--duration", "0.5", "--out", str(out),
                           "--json"], capsys)
    error = json.loads(stdout)["error"]
    assert code == 2 and error["code"] == code_name and text in error["message"]
    assert not out.exists()
