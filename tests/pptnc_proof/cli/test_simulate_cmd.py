"""`pptnc simulate`: JSON contract, files written, exit codes 0 / 2 / 3."""

import json
from pathlib import Path

import numpy as np
import pytest

from pptnc_proof.cli import main


#: Exit codes of a run that completed: 0, or 1 when its own verdict FAILS (a joint saturated half of a short run).
COMPLETED = (0, 1)


def _run(argv, capsys):
    with pytest.raises(SystemExit) as done:
        main(argv)
    return done.value.code, capsys.readouterr()


@pytest.mark.slow
def test_json_contract_and_files(tmp_path, capsys):
    """A completed run that does not fail exits 0 (no FAILS line) and prints the documented JSON; every listed
    file exists."""
    code, out = _run(["simulate", "paper-2dof-tuned", "--duration", "4.5", "--out", str(tmp_path), "--json"],
                     capsys)
    result = json.loads(out.out)
    assert code == 0 and result["warnings"] == []
    for key in ("scenario", "dt", "duration", "Tc", "mode", "joints", "files"):
        assert key in result
    assert result["scenario"] == "paper-2dof-tuned" and result["Tc"] == 4.0 and result["dt"] == 0.005
    assert len(result["joints"]) == 2
    for joint in result["joints"]:
        assert set(joint) >= {"max_abs_error_after_Tc", "settling_time", "saturated_fraction", "max_abs_torque",
                              "iae", "rms_error_after_Tc"}
        assert joint["max_abs_error_after_Tc"] < 0.01
    assert "end_effector" not in result
    assert all(Path(f).exists() for f in result["files"])
    assert any(f.endswith(".pdf") for f in result["files"]) and any(f.endswith(".png") for f in result["files"])
    csv = next(f for f in result["files"] if f.endswith(".csv"))
    header = Path(csv).read_text().splitlines()[0].split(",")
    assert header[:8] == ["t", "q_1", "q_d_1", "e1_1", "tau_1", "tau_sat_1", "sigma_hat_1", "eta_1"]


def test_divergence_exit_3_with_partial_record(tmp_path, capsys):
    """The published gains in continuous mode diverge: exit 3, one-line message with time and joint, partial .npz."""
    code, out = _run(["simulate", "paper-2dof", "--mode", "continuous", "--dt", "2e-5", "--duration", "0.001",
                      "--out", str(tmp_path), "--json"], capsys)
    assert code == 3
    error = json.loads(out.out)["error"]
    assert error["code"] == "divergence" and "joint" in error["message"] and "t = " in error["message"]
    saved = np.load(tmp_path / "paper-2dof-continuous.npz")
    assert "diverged" in saved.files and saved["t"].size >= 1


@pytest.mark.parametrize("argv", [["simulate", "paper-2dof", "--mode", "sideways"],
                                  ["simulate", "no-such-scenario"],
                                  ["simulate", "paper-2dof", "--dt", "-1"]])
def test_bad_input_exit_2(argv, capsys):
    """A bad mode, an unknown scenario or a negative step is a clear input error (exit 2)."""
    code, out = _run(argv + ["--json"], capsys)
    assert code == 2
    assert "error" in json.loads(out.out)


# ------------------------------------------------------------ robustness: names, outputs, Ctrl-C

import os
import resource
import signal
import subprocess
import sys
import time

from pptnc_proof.input.scenarios import EXAMPLES_DIR

TUNED = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()


def _named(tmp_path, name, **simulation):
    """The tuned two-joint file with another name (and [simulation] overrides) in tmp_path/in/."""
    text = TUNED.replace('name = "paper-2dof-tuned"', f"name = {json.dumps(name)}")
    folder = tmp_path / "in"
    folder.mkdir(exist_ok=True)
    path = folder / "scenario.toml"
    path.write_text(text)
    return path


def _pptnc(args, cwd, limit_file_size=None, **popen):
    """The CLI in a subprocess (optionally with a file-size limit, which makes writes fail like a full disk)."""
    def limit():
        if limit_file_size is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit_file_size, limit_file_size))

    return subprocess.Popen([sys.executable, "-m", "pptnc_proof", *args], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=limit, **popen)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["x/../../../../elsewhere", "..", ".", "../.hidden"])
def test_hostile_names_stay_in_the_default_folder(tmp_path, monkeypatch, capsys, name):
    """A scenario name with separators or dots writes only under pptnc-runs/simulate/<safe stem>/ of the
    working directory: nothing outside it, no hidden files."""
    path = _named(tmp_path, name)
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    code, out = _run(["simulate", str(path), "--duration", "0.05", "--json"], capsys)
    assert code in COMPLETED, out.err
    files = [Path(f).resolve() for f in json.loads(out.out)["files"]]
    root = (work / "pptnc-runs" / "simulate").resolve()
    assert files and all(f.parent.parent == root and not f.name.startswith(".") for f in files)
    everything = [p for p in tmp_path.rglob("*") if p.is_file()]
    assert all(p.resolve().is_relative_to(root) or p == path for p in everything), everything


def test_out_naming_a_file_is_exit_2_without_traceback(tmp_path, capsys):
    """--out naming an existing file: one line, exit 2, before any simulation."""
    target = tmp_path / "a-file"
    target.write_text("keep")
    code, out = _run(["simulate", "paper-2dof-tuned", "--out", str(target)], capsys)
    assert code == 2 and "exists and is a file" in out.err and "Traceback" not in out.err
    assert len(out.err.strip().splitlines()) == 1 and target.read_text() == "keep"
    code, out = _run(["simulate", "paper-2dof-tuned", "--out", "/dev/full", "--json"], capsys)
    assert code == 2 and json.loads(out.out)["error"]["code"] == "bad-out"


@pytest.mark.slow
def test_full_disk_is_exit_2_and_leaves_no_partial_files(tmp_path):
    """Writes failing like a full disk (a 40 kB file-size limit): one line naming the file, exit 2, and no
    0-byte, half-written or temporary files; an earlier complete run in the folder is untouched."""
    out = tmp_path / "o"
    first = _pptnc(["simulate", "paper-2dof-tuned", "--duration", "0.05", "--out", str(out)], tmp_path)
    assert first.wait(timeout=120) in COMPLETED
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    proc = _pptnc(["simulate", "paper-2dof-tuned", "--duration", "0.5", "--out", str(out)], tmp_path,
                  limit_file_size=40_000)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 2, stderr
    assert "File too large" in stderr and "Traceback" not in stderr and len(stderr.strip().splitlines()) == 1
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_run_names_carry_the_mode():
    """The files of a run are named after the scenario's safe stem and its mode."""
    from dataclasses import replace

    from pptnc_proof.cli.common import run_name
    from pptnc_proof.input.scenarios import resolve_scenario

    scenario = resolve_scenario("paper-2dof")
    hostile = replace(scenario, name="../x")
    assert run_name(scenario.with_simulation(mode="digital")) == "paper-2dof-digital-implicit"  # the default
    assert run_name(scenario.with_simulation(mode="digital", eta_update="held")) == "paper-2dof-digital-held"
    assert run_name(scenario.with_simulation(mode="digital", eta_update="implicit", sigma_update="held")) == \
        "paper-2dof-digital-eta_implicit_sigma_held"
    assert run_name(scenario.with_simulation(mode="continuous")) == "paper-2dof-continuous"
    assert run_name(hostile.with_simulation(mode="digital")) == "x-digital-implicit"


@pytest.mark.slow
def test_continuous_divergence_keeps_the_digital_record(tmp_path, capsys):
    """A diverging continuous run of a scenario writes its own record; the digital run's files stay."""
    code, _ = _run(["simulate", "paper-2dof", "--duration", "0.05", "--out", str(tmp_path), "--json"], capsys)
    assert code in COMPLETED
    digital = {p.name: p.read_bytes() for p in tmp_path.glob("paper-2dof-digital*")}
    assert "paper-2dof-digital-implicit.npz" in digital
    code, _ = _run(["simulate", "paper-2dof", "--mode", "continuous", "--dt", "2e-5", "--duration", "0.001",
                    "--out", str(tmp_path), "--json"], capsys)
    assert code == 3
    assert {p.name: p.read_bytes() for p in tmp_path.glob("paper-2dof-digital*")} == digital
    assert (tmp_path / "paper-2dof-continuous.npz").exists()


@pytest.mark.slow
def test_ctrl_c_keeps_the_previous_run_and_exits_130(tmp_path):
    """Ctrl-C during a long simulation: exit 130, a line saying nothing of this run was written, and the
    previous run's files byte for byte, with no temporary files."""
    out = tmp_path / "o"
    first = _pptnc(["simulate", "paper-2dof-tuned", "--duration", "0.05", "--out", str(out)], tmp_path)
    assert first.wait(timeout=120) in COMPLETED
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    proc = _pptnc(["simulate", "paper-2dof-tuned", "--duration", "400", "--out", str(out), "--quiet"], tmp_path)
    time.sleep(4.0)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert "interrupted" in stderr and "Traceback" not in stderr
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


@pytest.mark.slow
@pytest.mark.parametrize("q0, dq0", [("[1.0, -0.6]", "[0.0, 0.0]"), ("[-0.49, 0.29]", "[0.009, 0.107]")])
def test_scheme_named_in_the_output_and_overridable(q0, dq0, tmp_path, capsys):
    """From each start of the law-vs-implementation finding, the default settles within 0.01 rad by T_c and the
    JSON names the system (control period and scheme); --eta-update held fails there and says it is the
    implementation."""
    scenario = tmp_path / "start.toml"
    text = Path(__file__).resolve().parents[3].joinpath("pptnc_proof", "examples", "paper_2dof_tuned.toml")
    scenario.write_text(text.read_text().replace("q = [0.0, 0.4]", f"q = {q0}").replace("dq = [0.0, 0.0]",
                                                                                         f"dq = {dq0}"))
    code, out = _run(["simulate", str(scenario), "--duration", "4.5", "--out", str(tmp_path), "--json"], capsys)
    result = json.loads(out.out)
    assert code == 0 and result["eta_update"] == "implicit" and result["sigma_update"] == "implicit"
    assert result["system"] == "the 5 ms implementation, scheme implicit"
    assert result["attribution"].endswith("settles within 0.01 rad by T_c = 4 s")
    code, out = _run(["simulate", str(scenario), "--duration", "4.5", "--out", str(tmp_path), "--json",
                      "--eta-update", "held"], capsys)
    result = json.loads(out.out)
    assert result["system"] == "the 5 ms implementation, scheme held"
    assert "does not settle" in result["attribution"] and "not yet about the law" in result["attribution"]
    assert max(j["max_abs_error_after_Tc"] for j in result["joints"]) > 1.0


@pytest.mark.parametrize("option", ["--eta-update", "--sigma-update"])
def test_unknown_scheme_exit_2_naming_the_option_and_choices(option, capsys):
    """An unknown scheme is exit 2 with one line naming the option and the valid choices."""
    code, out = _run(["simulate", "paper-2dof-tuned", option, "backward", "--json"], capsys)
    message = json.loads(out.out)["error"]["message"]
    assert code == 2 and message == f"{option}: 'backward' is not one of held, implicit, explicit"


@pytest.mark.slow
def test_reference_says_a_held_failure_is_the_discretizations(tmp_path, capsys):
    """--eta-update held from the first start of the law-vs-implementation finding fails; --reference replays the
    start on the law's converged reference, which settles: the failure belongs to the implementation."""
    scenario = tmp_path / "start.toml"
    text = Path(__file__).resolve().parents[3].joinpath("pptnc_proof", "examples", "paper_2dof_tuned.toml")
    scenario.write_text(text.read_text().replace("q = [0.0, 0.4]", "q = [1.0, -0.6]"))
    code, out = _run(["simulate", str(scenario), "--duration", "4.5", "--out", str(tmp_path), "--json",
                      "--eta-update", "held", "--reference"], capsys)
    result = json.loads(out.out)
    assert code == 1 and result["reference"]["verdict"] == "discretization"  # the run itself FAILS
    assert result["reference"]["reference"]["all_converged"]
    assert "not to the law" in result["reference"]["statement"]


def test_exit_1_when_the_run_fails(tmp_path, capsys):
    """The published two-joint gains saturate at 5 ms: the run FAILS and exits 1, in JSON too (a run that does
    not fail exits 0: test_json_contract_and_files)."""
    code, out = _run(["simulate", "paper-2dof", "--duration", "0.3", "--out", str(tmp_path / "a"), "--json",
                      "--quiet", "--no-figures"], capsys)
    data = json.loads(out.out)
    assert code == 1 and any("saturated" in w for w in data["warnings"])
    assert not [f for f in data["files"] if f.endswith((".pdf", ".png"))] and data["files"]  # --no-figures
