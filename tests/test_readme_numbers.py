"""The README's result tables against the commands: every number shown is re-derived, so the README cannot drift.

Two tables are parsed from README.md and each cell compared with what the code gives today:

* "What the paper's own parameters give (`pptnc check`)": γ / γ_required, Theorem 1's bound against T_c,
  the hypotheses, coverage and practical levels (``pptnc check --no-simulate``'s API equivalent, fast), and
  the empirical column and exit code — from the committed ``reports/*/NAME.results.json`` where one exists
  (the check those reports ran at the default settings), else from a fresh check (``slow``);
* "Theorem 1′ …": ``b_lo · D̄`` and ``T_c″`` against T_c (fast), and the simulated error after T_c from
  the committed reports' audit;
* the ``pptnc fidelity paper-2dof-tuned`` table: the law's converged step, each scheme's settling starts and
  worst error at 5, 2, 1 and 0.5 ms, from the committed report's fidelity study (nominal start + 20 draws,
  seed 0, as the README states).

A number is compared at the precision the README prints it (its significant digits).
"""

import json
import math
import re
from pathlib import Path

import pytest

from pptnc_proof.input.params import per_joint

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
REPORTS = ROOT / "reports"


def table(header_start):
    """The README table whose header row starts with ``header_start``: a list of ``{column: cell}``."""
    lines = README.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(header_start))
    header = [c.strip() for c in re.split(r"(?<!\\)\|", lines[start].strip().strip("|"))]
    rows = []
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip().strip("|"))]
        rows.append(dict(zip(header, cells)))
    return rows


def scenario_of(cell):
    """The scenario name of a row: its first `code` span, or its first word."""
    found = re.search(r"`([a-z0-9-]+)`", cell)
    return found.group(1) if found else cell.split()[0]


def same_digits(shown, value):
    """True when ``value`` printed with as many significant digits as the README's ``shown`` gives ``shown``."""
    mantissa = shown.lower().split("e")[0].lstrip("-").replace(".", "").lstrip("0")
    digits = max(len(mantissa), 1)
    return math.isclose(float(f"{value:.{digits}g}"), float(shown), rel_tol=1e-9)


CHECK = table("| scenario | γ (28) / γ_required")
THEOREM_1P = table("| scenario | covered by Theorem 1′?")


def committed(name):
    """The committed report results of a scenario (``reports/*/NAME.results.json``), or None."""
    found = sorted(REPORTS.glob(f"*/{name}.results.json"))
    return json.loads(found[0].read_text())["results"] if found else None


_QUICK = {}


def quick(name):
    """``pptnc check NAME --no-simulate`` as a report (cached per process)."""
    if name not in _QUICK:
        from pptnc_proof.analysis.checker import check
        from pptnc_proof.input.scenarios import resolve_scenario

        _QUICK[name] = check(resolve_scenario(name), simulate=False)
    return _QUICK[name]


def level_word(cell):
    """``hold`` / ``violated`` / … of a level cell (bold and trailing detail dropped)."""
    return cell.replace("*", "").split(":")[0].strip()


def test_the_tables_are_found_and_name_every_bundled_paper_scenario():
    """Both tables parse, with one row per bundled paper scenario (a renamed column would empty them)."""
    names = {"paper-2dof", "paper-2dof-tuned", "paper-2dof-load", "paper-9dof", "paper-9dof-tuned",
             "paper-experiment", "paper-experiment-tuned"}
    assert {scenario_of(r["scenario"]) for r in CHECK} == names
    assert {scenario_of(r["scenario"]) for r in THEOREM_1P} == names


def test_same_digits_has_teeth():
    """The comparison at printed precision accepts the rounding and rejects the next digit."""
    assert same_digits("3.97", 3.9679) and not same_digits("27", 3.9679) and not same_digits("3.96", 3.9679)
    assert same_digits("6.6e-4", 6.5596e-4) and same_digits("0.0012", 0.0011853) and same_digits("876", 876.3)


@pytest.mark.parametrize("row", CHECK, ids=lambda r: scenario_of(r["scenario"]))
def test_check_table_constants_and_levels(row):
    """γ / γ_required, T_c·γ_required/γ against T_c, hypotheses, coverage, practical (and its codes, s·k1)."""
    name = scenario_of(row["scenario"])
    report = quick(name)
    c = report.constants
    gamma, required = (v.strip() for v in row["γ (28) / γ_required"].split("/"))
    assert gamma == f"{c['gamma']:.2f}" and required == f"{c['gamma_required']:.2f}"
    bound = re.fullmatch(r"([\d.]+) s ([≤>]) ([\d.]+) s", row["Theorem 1's bound vs T_c"].replace("*", ""))
    assert bound, row["Theorem 1's bound vs T_c"]
    assert same_digits(bound.group(1), c["guaranteed_settling_time"])
    Tc = resolve(name).controller.Tc
    assert float(bound.group(3)) == Tc and (bound.group(2) == ">") == (c["guaranteed_settling_time"] > Tc)
    for column in ("hypotheses", "coverage", "practical"):
        assert level_word(row[column]) == report.level(column).status, (column, row[column])
    codes = set(re.findall(r"`([a-z0-9-]+)`", row["practical"]))
    assert codes <= {v.code for v in report.violations}, (codes, [v.code for v in report.violations])
    product = re.search(r"s·k1 = ([\d.]+)", row["practical"])
    if product:
        k1 = max(per_joint(resolve(name).controller.k1, 1))
        assert same_digits(product.group(1), c["s"] * k1)


def resolve(name):
    """The bundled scenario."""
    from pptnc_proof.input.scenarios import resolve_scenario

    return resolve_scenario(name)


def empirical_matches(cell, exit_cell, result, budgeted=None):
    """Compare an empirical cell and the exit code with a check's JSON (``pptnc check --json``).

    ``budgeted``: the number of starts the check runs before refining (the nominal one and the Sobol sample),
    when it ran now under its wall-time refinement budget (``--falsify-seconds``): how many trajectories it
    reached then depends on the machine, so a passing row's count is not pinned (no counterexample, and at
    least those starts), nor the worst error of a different set of trajectories."""
    details = result["ladder"]["empirical"]["details"]
    count, runs = details["counterexample_count"], details["trajectories"]
    failing = re.search(r"\*\*(\d+) (?:counterexamples )?in (\d+)\*\*", cell)
    passing = re.search(r"no counterexample in (\d+)(?:–(\d+))? trajectories", cell)
    assert failing or passing, cell
    if failing:
        assert (int(failing.group(1)), int(failing.group(2))) == (count, runs), (cell, count, runs)
    else:
        low, high = int(passing.group(1)), int(passing.group(2) or passing.group(1))
        if budgeted:
            assert count == 0 and runs >= min(low, budgeted), (cell, count, runs)
        else:
            assert count == 0 and low <= runs <= high, (cell, count, runs)
    worst = re.search(r"worst ([\d.e-]+) rad after T_c", cell)
    if worst and not (budgeted and passing and not int(passing.group(1)) <= runs <= int(passing.group(2) or
                                                                                     passing.group(1))):
        assert same_digits(worst.group(1), details["worst"]["error_after_Tc"]), (cell, details["worst"])
    scheme = re.search(r"(held|implicit|explicit) η update", cell)
    if scheme:
        assert details["system"].endswith(f"scheme {scheme.group(1)}"), (cell, details["system"])
    assert int(exit_cell) == result["exit_code"]


def _default_check(result):
    """True when a committed check ran at the settings the README's table states (tol 0.01, 5 ms, simulated)."""
    s = result["settings"]
    return s["tol"] == 0.01 and s["dt"] == 0.005 and s["simulate"] and s["samples"] == 1000 and s["seed"] == 0


@pytest.mark.parametrize("row", [r for r in CHECK if committed(scenario_of(r["scenario"]))],
                         ids=lambda r: scenario_of(r["scenario"]))
def test_check_table_empirical_column_against_the_committed_reports(row):
    """Counterexamples in trajectories, the worst error after T_c, the scheme and the exit code, as the
    committed report's check (default settings) gives them."""
    result = committed(scenario_of(row["scenario"]))["check"]
    assert _default_check(result)
    empirical_matches(row["empirical (simulated, not a proof)"], row["exit"], result)


@pytest.mark.slow
@pytest.mark.parametrize("row", [r for r in CHECK if not committed(scenario_of(r["scenario"]))],
                         ids=lambda r: scenario_of(r["scenario"]))
def test_check_table_empirical_column_of_a_fresh_check(row):
    """The rows without a committed report: a fresh ``pptnc check`` (default settings; up to ~2 min)."""
    from pptnc_proof.analysis.checker import check

    from pptnc_proof.analysis.checker.empirical import DEFAULT_BUDGET

    scenario = resolve(scenario_of(row["scenario"]))
    report = check(scenario, replay=False)  # the replay changes no count nor exit
    sampled = 1 + DEFAULT_BUDGET.for_joints(scenario.n_joints).samples
    empirical_matches(row["empirical (simulated, not a proof)"], row["exit"], report.as_dict(), budgeted=sampled)


@pytest.mark.parametrize("row", THEOREM_1P, ids=lambda r: scenario_of(r["scenario"]))
def test_theorem_1p_table(row):
    """b_lo (smallest joint) · D̄ and T_c″ against T_c from the check's constants; the simulated error after
    T_c from the committed report's audit where there is one."""
    name = scenario_of(row["scenario"])
    t1p = quick(name).constants["theorem_1p"]
    b_lo, deficit = re.fullmatch(r"([\d.]+) · ([\d.]+) N·m", row["b_lo (smallest joint) · D̄"]).groups()
    assert same_digits(b_lo, min(t1p["b_lo"])) and same_digits(deficit, t1p["input_gain_deficit"])
    settle = re.fullmatch(r"([\d.]+) s ([≤>]) ([\d.]+) s", row["T_c″ vs T_c"])
    Tc = resolve(name).controller.Tc
    assert same_digits(settle.group(1), t1p["guaranteed_settling_time"]) and float(settle.group(3)) == Tc
    assert (settle.group(2) == ">") == (t1p["guaranteed_settling_time"] > Tc)
    results = committed(name)
    if results is not None:
        shown = re.fullmatch(r"([\d.e-]+) rad", row["simulated error after T_c"]).group(1)
        assert same_digits(shown, results["audit"]["observed_max_abs_error_after_Tc"])


FIDELITY = table("| system | starts settling by T_c | worst error after T_c |")


def _fidelity():
    """The committed fidelity study of paper-2dof-tuned (the report's: nominal start + 20 draws, seed 0)."""
    return committed("paper-2dof-tuned")["fidelity"]


def _outcome_matches(settle_cell, error_cell, entry):
    """``a/b`` starts settling and the worst error (or "—"/"diverges" when a start diverges)."""
    settled = re.match(r"(\d+)/(\d+)", settle_cell)
    assert (int(settled.group(1)), int(settled.group(2))) == (entry["settling"], entry["samples"]), settle_cell
    shown = re.match(r"([\d.e-]+) rad", error_cell)
    if entry["diverged"]:
        assert error_cell in ("—", "diverges"), (error_cell, entry)
    else:
        assert shown and same_digits(shown.group(1), entry["worst_error_after_Tc"]), (error_cell, entry)


def test_fidelity_table_rows_against_the_committed_study():
    """The law's row (its step h and the step it was checked against, settling starts, worst error), each 5 ms
    scheme's row, and the period rows ("2 ms: held / implicit / explicit") as the committed study gives them."""
    study = _fidelity()
    assert study["samples"] == 21 and study["tol"] == 0.01
    by_key = {(e["scheme"], e["period"]): e for e in study["periods"]}
    for row in FIDELITY:
        system = row["system"]
        if system.startswith("the law"):
            law = study["reference"]
            h, checked = re.search(r"converged at h = ([\d.e-]+) s, checked against ([\d.e-]+) s", system).groups()
            assert float(h) == law["h"] and float(checked) == law["h_checked"], (system, law["system"])
            _outcome_matches(row["starts settling by T_c"], row["worst error after T_c"], law["outcome"])
        elif system.startswith("the 5 ms implementation"):
            scheme = system.rsplit(" ", 1)[1]
            _outcome_matches(row["starts settling by T_c"], row["worst error after T_c"], by_key[(scheme, 0.005)])
        else:
            period, names = re.fullmatch(r"([\d.]+) ms: (.+)", system).groups()
            counts = [c.strip() for c in row["starts settling by T_c"].split("/")]
            errors = [c.strip() for c in row["worst error after T_c"].replace(" rad", "").split("/")]
            for name, count, error in zip(names.split(" / "), counts, errors):
                entry = by_key[(name, float(period) / 1000)]
                assert int(count) == entry["settling"], (system, name)
                if entry["diverged"]:
                    assert error == "diverges", (system, name)
                else:
                    assert same_digits(error, entry["worst_error_after_Tc"]), (system, name, error)
