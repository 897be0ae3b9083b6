"""Tests of ``pptnc audit``: the JSON contract on a short run, tables and figures, exit codes."""

import json
from pathlib import Path
import math

import pytest

from pptnc_proof.cli import main
from pptnc_proof.input.scenarios import EXAMPLES_DIR


def run(args, capsys):
    """Run the CLI in-process; return (exit code, stdout, stderr)."""
    with pytest.raises(SystemExit) as done:
        main(args)
    out = capsys.readouterr()
    return done.value.code, out.out, out.err


@pytest.fixture(scope="module")
def short_tuned(tmp_path_factory):
    """paper-2dof-tuned shortened to 4.5 s (just past T_c = 4 s)."""
    text = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text().replace("duration = 10.0", "duration = 4.5")
    path = tmp_path_factory.mktemp("audit") / "short_tuned.toml"
    path.write_text(text)
    return path


CONSTANT_KEYS = ("alpha", "beta", "gamma", "gamma_required", "guaranteed_settling_time", "sigma", "delta",
                 "d_bar", "Delta_bar", "Lambda1", "Lambda2", "residual_bound_V", "residual_bound_e1",
                 "empirical_Lambda", "empirical_residual_bound_e1", "basis_condition_number")


@pytest.mark.slow
def test_json_contract_on_short_tuned_run(short_tuned, tmp_path, capsys, monkeypatch):
    """--json prints the documented audit object (all keys, JSON-safe), writes tables/figures, and exits 0 or 1
    consistently; the progress (PPTNC_PROGRESS=lines) goes to stderr, each stage with the time left."""
    monkeypatch.setenv("PPTNC_PROGRESS", "lines")
    code, out, err = run(["audit", str(short_tuned), "--samples", "4", "--seed", "1", "--json",
                          "--out", str(tmp_path)], capsys)
    err = " ".join(err.split())
    for k, stage in enumerate(("nominal simulation", "network fits", "proof steps", "settling", "proof check",
                               "writing tables and figures"), start=1):
        assert f"audit short_tuned: {stage} (stage {k} of 6, " in err or f": {stage} (stage {k} of 6, " in err, stage
    assert "left" in err and "stage" not in out
    data = json.loads(out, parse_constant=lambda c: pytest.fail(f"non-JSON constant {c}"))
    assert set(data) >= {"scenario", "holds", "constants", "steps", "gaps", "settling",
                         "observed_max_abs_error_after_Tc"}
    assert all(key in data["constants"] for key in CONSTANT_KEYS)
    for step in data["steps"]:
        assert set(step) >= {"equation", "description", "method", "holds_fraction", "worst_margin",
                             "worst_time", "worst_joint"}
        assert step["method"] in ("identity", "lemma", "sampled")
    assert {"e1*eta", "s2*(b-1)*g(tau)"} <= {g["term"] for g in data["gaps"]}
    assert set(data["settling"]) >= {"Tc", "guaranteed", "physical_lower_bound", "observed_max",
                                     "fraction_meeting_Tc", "samples"}
    assert data["settling"]["samples"] == 4
    assert code == (0 if data["holds"] and not data["vacuous"] else 1)
    assert data["constants"]["basis_condition_number"] > 1e10  # the diagonal centres' weakness
    assert math.isfinite(data["observed_max_abs_error_after_Tc"]) and data["observed_max_abs_error_after_Tc"] < 0.05
    names = ("steps.csv", "gaps.csv", "tradeoff.csv", "monte_carlo.csv", "audit.json",
             "lyapunov.png", "margins.png", "tradeoff.png", "residual.png", "settling.png")
    for name in names:
        assert (tmp_path / name).stat().st_size > 0, name
    assert sorted(Path(f).name for f in data["files"]) == sorted(names + ("audit.manifest.json",))
    status = data["fit_status"]  # the solver status of every fit is reported, not suppressed
    assert status["solver"] == "CLARABEL" and len(status["minimax"]) == len(status["best"]) == 2
    assert set(status["minimax"] + status["best"]) <= {"optimal", "optimal_inaccurate"}
    assert status["all_optimal"] == (set(status["minimax"] + status["best"]) == {"optimal"}
                                     and not any(status["tradeoff_inaccurate"]))


def test_bad_input_exit_2(capsys, tmp_path, monkeypatch):
    """A missing file, a negative --samples and a negative --seed exit 2 with an error object, before any
    output directory is made."""
    monkeypatch.chdir(tmp_path)
    code, out, _ = run(["audit", "no-such-scenario.toml", "--json"], capsys)
    assert code == 2 and "error" in json.loads(out)
    code, out, _ = run(["audit", "paper-2dof-tuned", "--samples", "-1", "--json"], capsys)
    assert code == 2 and json.loads(out)["error"]["code"] == "out-of-range"
    code, out, err = run(["audit", "paper-2dof-tuned", "--seed", "-1"], capsys)
    assert code == 2 and "--seed must be an integer >= 0, got -1" in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())


@pytest.mark.slow
def test_attribute_replays_failures_on_the_law(short_tuned, tmp_path, capsys):
    """--eta-update held --attribute: the audit names its system, and every start the held 5 ms scheme does
    not settle from is replayed on the law's converged reference — here each is a discretization failure
    (the law settles) with the finer period at which it disappears."""
    code, out, _ = run(["audit", str(short_tuned), "--samples", "6", "--seed", "0", "--json", "--eta-update", "held",
                        "--attribute", "--out", str(tmp_path)], capsys)
    data = json.loads(out)
    assert data["system"] == "the 5 ms implementation, scheme held"
    found = data["attribution"]
    assert found["implementation"]["system"] == "the 5 ms implementation, scheme held"
    assert sum(found["counts"].values()) == 7 and found["counts"]["law"] == 0
    assert found["counts"]["discretization"] >= 1
    assert found["reference"]["all_converged"]
    assert all(period is not None and period < 0.005 for period in found["fixed_at_period"].values())


def test_audit_stages_weigh_the_monte_carlo_by_samples_and_joints():
    """The settling stage grows with samples × joints, the fits with joints; --attribute adds its replay,
    weighted by its budget; the stage names are the ones audit() announces."""
    from pptnc_proof.cli.audit_cmd import audit_stages

    small, large = audit_stages(2, 20), audit_stages(9, 200)
    assert list(small) == ["nominal simulation", "network fits", "proof steps", "settling", "proof check",
                           "writing tables and figures"]
    assert large["settling"] > 10 * small["settling"] and large["network fits"] == 4.5 * small["network fits"]
    replay = audit_stages(2, 20, attribute=True, attribute_budget=100.0)
    assert len(replay) == 7 and 50.0 in replay.values()
    assert list(audit_stages(2, 20, figures=False))[-1] == "writing tables"
