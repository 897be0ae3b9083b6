"""`pptnc compare`: JSON contract, files written (CSV, JSON, figures), bad controller names (exit 2)."""

import csv
import json
from pathlib import Path

import pytest

from pptnc_proof.cli import main


def _run(argv, capsys):
    with pytest.raises(SystemExit) as done:
        main(argv)
    return done.value.code, capsys.readouterr()


@pytest.mark.slow
def test_json_contract_with_load_change(tmp_path, capsys):
    """Under the load change the JSON lists pptnc first, per-joint metrics with peak error and
    recovery after t = 5 s, the bounds of PPTNC/SOPSMC, and every file it names exists."""
    code, out = _run(["compare", "paper-2dof-load", "--controllers", "sopsmc,dafc", "--duration", "5.6",
                      "--out", str(tmp_path), "--json"], capsys)
    assert code == 0
    doc = json.loads(out.out)
    assert doc["scenario"] == "paper-2dof-load" and doc["event_time"] == 5.0 and doc["tol"] == 0.01
    assert doc["dt"] == 0.005 and doc["Tc"] == 4.0
    assert [c["name"] for c in doc["controllers"]] == ["pptnc", "sopsmc", "dafc"]
    keys = {"joint", "max_abs_error_after_Tc", "settling_time", "iae", "rms_error_after_Tc", "max_abs_torque",
            "saturated_fraction", "peak_error_after_event", "recovery_time"}
    for entry in doc["controllers"]:
        assert len(entry["joints"]) == 2 and entry["diverged"] is None
        for joint in entry["joints"]:
            assert set(joint) >= keys
            assert joint["peak_error_after_event"] >= 0
    by_name = {c["name"]: c for c in doc["controllers"]}
    assert by_name["sopsmc"]["guarantee"]["settling_bound"] == pytest.approx(3.0)
    assert by_name["pptnc"]["guarantee"]["settling_bound"] == pytest.approx(1.74, abs=0.01)
    assert by_name["dafc"]["guarantee"] is None
    files = doc["files"]
    assert all(Path(f).exists() for f in files)
    run = "paper-2dof-load-digital-implicit"
    assert any(f.endswith(f"{run}_load_change.png") for f in files)
    assert any(f.endswith(f"{run}_end_effector.pdf") for f in files)
    rows = list(csv.DictReader((tmp_path / f"{run}.csv").open()))
    assert len(rows) == 6 and rows[0]["controller"] == "pptnc"
    saved = json.loads((tmp_path / f"{run}.json").read_text())
    assert saved["controllers"][1]["name"] == "sopsmc" and saved["files"] == files


def test_table_output_without_figures(tmp_path, capsys):
    """Without --json a table is printed naming each controller; --no-figures writes only CSV and JSON."""
    code, out = _run(["compare", "paper-2dof-tuned", "--controllers", "sfsmc", "--duration", "1",
                      "--out", str(tmp_path), "--no-figures"], capsys)
    assert code == 0
    assert "sfsmc" in out.out and "pptnc" in out.out and "[recon]" in out.out
    run = "paper-2dof-tuned-digital-implicit"
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"{run}.csv", f"{run}.json", f"{run}.manifest.json"]
    assert f"wrote 3 file(s) to {tmp_path}" in " ".join(out.out.split())  # a wrapped paragraph


def test_progress_is_on_stderr_with_an_estimate_and_stdout_stays_json(tmp_path, capsys, monkeypatch):
    """With PPTNC_PROGRESS=lines and --json: one progress line per controller on stderr (stage k of 3, the time
    left from the second on), and stdout parses as the JSON object alone."""
    monkeypatch.setenv("PPTNC_PROGRESS", "lines")
    code, out = _run(["compare", "paper-2dof-tuned", "--controllers", "sfsmc", "--duration", "1",
                      "--out", str(tmp_path), "--no-figures", "--json"], capsys)
    assert code == 0 and json.loads(out.out)["scenario"] == "paper-2dof-tuned"
    err = " ".join(out.err.split())
    assert "compare paper-2dof-tuned: pptnc (stage 1 of 3, " in err and "left" not in err.split("sfsmc")[0]
    assert "compare paper-2dof-tuned: sfsmc (stage 2 of 3, " in err and " left)" in err
    assert "writing tables and figures (stage 3 of 3" in err and "stage" not in out.out


@pytest.mark.parametrize("bad, nearest", [("sopsmx", "sopsmc"), ("pid,arbfn", "arbfnn")])
def test_unknown_controller_names_nearest(bad, nearest, tmp_path, capsys):
    """An unknown name exits 2 before simulating, naming the nearest valid controller."""
    code, out = _run(["compare", "paper-2dof-tuned", "--controllers", bad, "--out", str(tmp_path), "--json"],
                     capsys)
    assert code == 2
    error = json.loads(out.out)["error"]
    assert error["code"] == "unknown-controller" and nearest in error["message"]
    assert not any(tmp_path.iterdir())
