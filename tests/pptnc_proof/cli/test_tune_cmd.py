"""``pptnc tune``: the JSON contract, files, resume, a Dask scheduler, and bad input before anything runs."""

import json
import tomllib

import pytest

from pptnc_proof.cli import main
from pptnc_proof.input.scenarios import EXAMPLES_DIR


@pytest.fixture()
def short_file(tmp_path):
    """paper-2dof-tuned, 5 s simulated with the held scheme, as a file."""
    text = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()
    text = text.replace('name = "paper-2dof-tuned"', 'name = "short"').replace("duration = 10.0", "duration = 5.0").replace('eta_update = "implicit"', 'eta_update = "held"')
    path = tmp_path / "short.toml"
    path.write_text(text)
    return path


def run(args, capsys):
    """Run the CLI in-process; return (exit code, stdout, stderr)."""
    with pytest.raises(SystemExit) as done:
        main(args)
    out = capsys.readouterr()
    return done.value.code, out.out, out.err


def _args(path, out, *extra):
    return ["tune", str(path), "--target", "max-error-after-Tc=0.1deg", "--budget", "8", "--popsize", "4",
            "--starts", "1", "--out", str(out), "--json", *extra]


@pytest.mark.slow
def test_json_contract_files_and_resume(short_file, tmp_path, capsys):
    """--json has the documented keys; the tuned file parses; a rerun replays every generation."""
    out = tmp_path / "out"
    code, stdout, _ = run(_args(short_file, out), capsys)
    data = json.loads(stdout)
    for key in ("scenario", "system", "target", "space", "search", "start", "result", "tried", "rounds", "front",
                "base_check", "standing", "files", "ok"):
        assert key in data, key
    assert code == (0 if data["ok"] else 1)
    assert data["search"]["simulated"] == 8 and data["search"]["computed"] == data["search"]["generations"]
    assert data["target"]["value_rad"] == pytest.approx(0.0017453292519943296) and data["dt"] == 0.005
    assert "scheme held" in data["system"] and [lv["name"] for lv in data["result"]["check"]["levels"]] == [
        "hypotheses", "coverage", "practical", "empirical"]
    names = sorted(p.name for p in out.iterdir() if p.is_file())
    for name in ("short-tuned.toml", "history.parquet", "history.csv", "front.parquet", "front.csv", "front.png",
                 "tune.json"):
        assert name in names
    tuned = tomllib.loads((out / "short-tuned.toml").read_text())
    assert tuned["name"] == "short-tuned" and tuned["simulation"]["eta_update"] == "held"
    code2, stdout2, _ = run(_args(short_file, out), capsys)
    again = json.loads(stdout2)
    assert code2 == code and again["search"]["computed"] == 0 and again["search"]["reused"] == data["search"][
        "generations"]
    assert again["result"]["design"] == data["result"]["design"] and again["front"] == data["front"]


@pytest.mark.slow
def test_a_scheduler_address_gives_the_same_result(short_file, tmp_path, capsys):
    """--scheduler ADDRESS evaluates on that cluster, to the numbers of the in-process run."""
    from distributed import Client, LocalCluster

    code, stdout, _ = run(_args(short_file, tmp_path / "a"), capsys)
    local = json.loads(stdout)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        code2, stdout2, _ = run(_args(short_file, tmp_path / "b", "--scheduler", cluster.scheduler_address), capsys)
    remote = json.loads(stdout2)
    assert remote["search"]["evaluation"] == f"dask {cluster.scheduler_address}"
    assert remote["result"]["design"] == local["result"]["design"]
    assert remote["result"]["scores"] == local["result"]["scores"] and code2 == code


@pytest.mark.parametrize("extra, message", [
    (["--target", "max-error-after-Tc=1parsec"], "unknown unit"),
    (["--target", "max-error-after-Tc=0.1deg", "--free", "k1,lamda"], "did you mean 'lam'"),
    (["--target", "max-error-after-Tc=0.1deg", "--keep", "gamma"], "gamma needs alpha and beta"),
    (["--target", "max-error-after-Tc=0.1deg", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "not both"),
    (["--target", "max-error-after-Tc=0.1deg", "--scheduler", "not a url"], "scheduler"),
    (["--target", "max-error-after-99s=0.1deg"], "run ends"),
    (["--target", "max-error-after-Tc=0.1deg", "--budget", "0"], "--budget"),
    (["--target", "max-error-after-Tc=0.1deg", "--saturation-weight", "-1"], "saturation-weight"),
    (["--target", "max-error-after-Tc=0.1deg", "--eta-update", "exact"], "--eta-update"),
])
def test_bad_input_is_one_line_and_exit_2(short_file, tmp_path, capsys, extra, message):
    """Every bad option is refused before any simulation, with one line naming it."""
    code, _, err = run(["tune", str(short_file), "--out", str(tmp_path / "o"), *extra], capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
