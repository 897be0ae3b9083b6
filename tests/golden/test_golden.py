"""The redesign changes no result: ``--json`` outputs equal the copies saved before it.

``tests/golden/before/`` holds the outputs of ``check``, ``simulate``,
``audit --samples 20`` and ``compare`` for every bundled scenario, generated
by ``tests/golden/regenerate.py`` from the revision before the layout
redesign. Each run here must reproduce every verdict string exactly and every
number to a relative tolerance derived from the scenario's own measured
sensitivity (:func:`scenario_rtol`): the nominal start and the start moved by
1e-12 rad are simulated, and the tolerance is ``max(1e-8, 100·max|Δq|)`` — a
saturated, chattering run amplifies rounding-level differences (another
compiler, another numpy, the compiled loop's arithmetic) as much as it
amplifies that 1e-12, so it cannot be pinned closer. New keys may appear; free
text (messages, notes), temporary file paths and timings are not compared;
the ill-posed quantities of the minimax fit (:data:`ILL_POSED`) are compared
by sign and finiteness only.
Changes made on purpose since then are listed in :data:`DELIBERATE` with the
reason, so a change cannot slip in unannounced.
"""

import json
import math
from pathlib import Path

import pytest

from regenerate import COMMANDS, PINNED, SCENARIOS, run_command

__all__ = []

HERE = Path(__file__).resolve().parent
BEFORE = HERE / "before"
RTOL = 1e-8
#: Absolute floor of the comparison, in the outputs' units (rad, rad·s, N·m): differences below it are rounding
#: level for trajectories that agree to ~1e-9 rad (margins at rounding level, -9e-13 against -1.8e-12; an IAE
#: of 0.02 changing by 4e-9 where the implicit η update's last bit differs at every period).
ATOL = 1e-8
#: Key path fragments of quantities that are ill-posed by construction: the minimax fit of the network's
#: rank-deficient basis (condition number ~1e16, README "What the paper's own parameters give") moves σ = ‖W*‖²
#: and everything derived from it by orders of magnitude under rounding-level changes of the data.
ILL_POSED = ("minimax_", "basis_condition_number")
#: Above this tolerance a scenario is chaotic at the rounding level (its 1e-12 perturbation moves q by more than
#: 1e-5 rad): its warning texts (which quote per-joint numbers and list the joints that fail) and whether a
#: joint's settling time exists at all are not pinned, only its numbers within the tolerance and its verdicts.
CHAOTIC = 1e-3

#: Keys whose values are text, paths or timings (not results).
TEXT_KEYS = {"message", "messages", "suggestion", "description", "notes", "note", "files", "title",
             "seconds", "elapsed", "wall", "timing_s", "date", "revision", "source", "hint", "detail", "statement"}

_LADDER = ("the check's verdict is a ladder of levels (hypotheses, coverage, practical, empirical): "
           "'valid' is replaced by 'passed', 'failing_levels' and 'ladder'")
_TOL_CLAIM = ("the settling claim is judged on the runs against T_c and --tol (nominal and Monte Carlo members), "
              "so the audit's first failing claim and 'holds' change where members never settle")

_HINT = ("the closing hint of a failing run now gives the checker's sampled-loop violations at the run's dt "
         "(or nothing when the sampled loops pass) instead of printing s*k1 as 'far beyond what dt allows' for "
         "every failing run")
_IMPLICIT = ("the default digital scheme is the 'implicit' eta update: at 5 ms it agrees with the law's converged "
             "reference on the [initial] boxes, the 'held' update does not (pptnc fidelity; README, 'The law and "
             "its implementation'); the held numbers are pinned by the '-held' variants (PINNED)")
_TUNED = ("paper-9dof-tuned and paper-experiment-tuned carry the gains `pptnc tune` found for the 5 ms loop, with "
          "r2 lowered 2 -> 0.79 so that Theorem 1's own bound T_c*gamma_required/gamma is below T_c (their hypotheses "
          "now hold; every level of `pptnc check` passes); the earlier per-joint suggestion gains left the nominal "
          "error above tol after T_c and failed from the [initial] box")
_LOOSE = ("every verdict word is one of pptnc_proof.evidence.Verdict: an audit step that holds only because its "
          "constant is far larger than the data needs is now verdict 'holds' with 'loose': true (was 'holds-loose')")
#: ``(command, scenario or "*", key path prefix) -> reason`` for results changed on purpose.
DELIBERATE = {
    ("check", "*", ".valid"): _LADDER,
    ("audit", "*", ".first_failure"): _TOL_CLAIM,
    ("audit", "*", ".holds"): _TOL_CLAIM,
    ("audit", "paper-2dof-tuned", ".steps[12].worst_joint"): "the worst joint of a step whose margin is at rounding "
                                                           "level on both joints (|margin| ~ 1e-12) is decided by "
                                                           "rounding",
    ("audit", "paper-2dof", ".steps[12].worst_"): "the worst margin of a step that fails by millions on the published "
                                                 "gains' saturated run, and its time, move with rounding-level "
                                                 "differences of the held scheme (not a change of the step)",
    ("audit", "*", ".steps[16].equation"): "the label says what was tested: 'Theorem 1 (settling)' is now "
                                            "'residual bound by Tc' (|e1| enters the residual bound by T_c)",
    **{("audit", "*", f".steps[{i}].verdict"): _LOOSE for i in (13, 14)},
    ("simulate", "paper-2dof", ".warnings[4]"): _HINT,
    ("simulate", "paper-9dof", ".warnings[8]"): _HINT,
    ("simulate", "paper-experiment", ".warnings[14]"): _HINT,
    ("simulate", "*", ".exit_code"): "`pptnc simulate` exits 1 when its own verdict FAILS (saturation, no "
                                     "tracking after T_c), so a script checking $? does not take a failed run "
                                     "as fine; it exited 0 before",
    **{(command, "*", ""): _IMPLICIT for command in ("simulate", "audit", "compare")},
    **{(command, scenario, ""): _TUNED for command in ("check", "simulate", "audit", "compare")
       for scenario in ("paper-9dof-tuned", "paper-experiment-tuned")},
}

#: ``(command, scenario or "*", key path) -> reason`` for lists that grew at their end on purpose: the golden
#: entries must still equal the first entries of the fresh list.
APPENDED = {
    ("check", "*", ".warnings"): "coverage findings (input gain, e1*eta, |tau_d| <= d_bar, reference torque) and "
                                 "the reference-torque information follow the earlier findings",
    ("audit", "*", ".steps"): "the settling-within-tol claim over the runs follows the residual-bound claim",
}


def _deliberate(command, scenario, path):
    """The reason a key path may differ, or None (an entry naming the scenario before a ``"*"`` entry)."""
    for wanted in (scenario, "*"):
        for (cmd, scen, prefix), reason in DELIBERATE.items():
            if cmd == command and scen == wanted and path.startswith(prefix):
                return reason
    return None


def _replaced(command, scenario):
    """True when every output of ``command`` on ``scenario`` changed on purpose (its file was replaced)."""
    return (command, scenario, "") in DELIBERATE


def _appended(command, scenario, path):
    """True when the list at ``path`` may have grown at its end (:data:`APPENDED`)."""
    return any(cmd == command and scen in ("*", scenario) and key == path for (cmd, scen, key) in APPENDED)


def scenario_rtol(scenario, eta_update=None, _cache={}):
    """The relative tolerance of a scenario's numbers: ``max(RTOL, 100·max|q(q0) − q(q0 + 1e-12)|)``.

    Both runs are the nominal start over the scenario's own ``[simulation]`` (the compiled loop, in process),
    with its own η scheme or ``eta_update``.

    Parameters
    ----------
    scenario : str
    eta_update : str, optional

    Returns
    -------
    float
    """
    key = (scenario, eta_update)
    if key not in _cache:
        import numpy as np

        import pptnc_proof as pp
        from pptnc_proof.dynamics.simulate import simulate

        plant = pp.resolve_scenario(scenario)
        if eta_update is not None:
            plant = plant.with_simulation(eta_update=eta_update, sigma_update=eta_update)
        initial = plant.scenario.initial
        q0 = np.zeros(plant.n) if initial.q is None else np.asarray(initial.q, dtype=float)
        dq0 = np.zeros(plant.n) if initial.dq is None else np.asarray(initial.dq, dtype=float)
        runs = [simulate(plant, batch_initial=((q0 + shift)[None], dq0[None]), keep=("q",)).q
                for shift in (0.0, 1e-12)]
        rows = min(len(runs[0]), len(runs[1]))
        _cache[key] = max(RTOL, 100.0 * float(np.nanmax(np.abs(runs[0][:rows] - runs[1][:rows]))))
    return _cache[key]


def compare(golden, fresh, path="", grown=lambda path: False, rtol=RTOL):
    """Differences between a golden JSON value and a fresh one, as ``[(path, golden, fresh)]``.

    Parameters
    ----------
    golden, fresh : object
        Parsed JSON values.
    path : str
        Key path of these values (for the report).
    grown : callable, optional
        ``grown(path)`` is True where a fresh list may be longer than the golden one (its first entries
        are compared).

    Returns
    -------
    list of tuple
    """
    diffs = []
    if rtol > CHAOTIC and (path.endswith(".warnings") or (golden is None) != (fresh is None)):
        return []
    if isinstance(golden, dict):
        if not isinstance(fresh, dict):
            return [(path, golden, fresh)]
        for key, value in golden.items():
            if key in TEXT_KEYS:
                continue
            if key not in fresh:
                diffs.append((f"{path}.{key}", value, "<missing>"))
                continue
            diffs += compare(value, fresh[key], f"{path}.{key}", grown, rtol)
        return diffs
    if isinstance(golden, list):
        if not isinstance(fresh, list):
            return [(path, golden, fresh)]
        if len(golden) != len(fresh) and not (grown(path) and len(fresh) > len(golden)):
            return [(path, golden, fresh)]
        for i, (g, f) in enumerate(zip(golden, fresh)):
            diffs += compare(g, f, f"{path}[{i}]", grown, rtol)
        return diffs
    if isinstance(golden, bool) or golden is None or isinstance(golden, str):
        return [] if golden == fresh else [(path, golden, fresh)]
    if isinstance(golden, (int, float)):
        if isinstance(fresh, bool) or not isinstance(fresh, (int, float)):
            return [(path, golden, fresh)]
        if math.isnan(golden) and math.isnan(fresh):
            return []
        if any(fragment in path for fragment in ILL_POSED):
            same = (math.isfinite(golden) == math.isfinite(fresh)) and (golden > 0) == (fresh > 0)
            return [] if same else [(path, golden, fresh)]
        if golden == fresh or math.isclose(golden, fresh, rel_tol=rtol, abs_tol=ATOL):
            return []
        return [(path, golden, fresh)]
    return [] if golden == fresh else [(path, golden, fresh)]


def test_deliberate_prefers_the_scenario_entry_and_replaced_files_leave_the_pinned_set():
    """A scenario-specific reason wins over a "*" one; only the replaced files drop out of the pinned runs."""
    assert _deliberate("simulate", "paper-9dof-tuned", ".final_error") == _TUNED
    assert _deliberate("simulate", "paper-2dof-tuned", ".final_error") == _IMPLICIT
    assert _deliberate("check", "paper-2dof", ".gamma") is None
    assert _replaced("audit", "paper-experiment-tuned") and not _replaced("audit", "paper-experiment")


def test_compare_sees_a_change_in_the_last_digits():
    """The comparison itself has teeth: a 1e-10 relative change and a changed verdict are reported."""
    golden = {"a": [1.0, {"b": 2.0}], "verdict": "holds", "message": "free text"}
    assert compare(golden, {"a": [1.0, {"b": 2.0}], "verdict": "holds", "message": "other", "new": 1}) == []
    assert compare(golden, {"a": [1.0, {"b": 2.0 * (1 + 1e-7)}], "verdict": "holds"}) != []
    assert compare(golden, {"a": [1.0, {"b": 2.0 * (1 + 1e-9)}], "verdict": "holds"}) == []
    assert compare(golden, {"a": [1.0, {"b": 2.0 * (1 + 1e-3)}], "verdict": "holds"}, rtol=1e-2) == []
    assert compare({"minimax_sigma": 1e15}, {"minimax_sigma": 1e13}) == []
    assert compare({"minimax_sigma": 1e15}, {"minimax_sigma": -1e13}) != []
    chaotic = {"warnings": ["joint 3 fails"], "settling_time": None, "x": 1.0}
    assert compare(chaotic, {"warnings": ["joint 1 fails"], "settling_time": 9.9, "x": 1.5}, rtol=1.0) == []
    assert compare(chaotic, {"warnings": ["joint 1 fails"], "settling_time": 9.9, "x": 1.5}, rtol=1e-8) != []
    assert compare(golden, {"a": [1.0, {"b": 2.0}], "verdict": "fails"}) != []
    assert compare(golden, {"a": [1.0], "verdict": "holds"}) != []
    grown = {"a": [1.0, {"b": 2.0}, 3.0], "verdict": "holds"}
    assert compare(golden, grown) != [] and compare(golden, grown, grown=lambda p: p == ".a") == []
    assert compare(golden, {"a": [1.5, {"b": 2.0}, 3.0], "verdict": "holds"}, grown=lambda p: p == ".a") != []


@pytest.mark.slow
@pytest.mark.parametrize("command", list(COMMANDS))
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_output_equals_the_copy_from_before_the_redesign(command, scenario):
    """Every number and verdict of ``pptnc COMMAND SCENARIO --json`` equals its golden copy."""
    golden = json.loads((BEFORE / f"{command}--{scenario}.json").read_text())
    code, data, err = run_command(command, scenario, in_process=True)
    assert data is not None, err[-2000:]
    diffs = [(p, g, f) for p, g, f in compare(golden["output"], data, grown=lambda p: _appended(command, scenario, p),
                                              rtol=scenario_rtol(scenario))
             if _deliberate(command, scenario, p) is None]
    if _deliberate(command, scenario, ".exit_code") is None:
        assert code == golden["exit_code"], err[-2000:]
    assert not diffs, "\n".join(f"{p}: {g!r} -> {f!r}" for p, g, f in diffs[:20])


@pytest.mark.slow
@pytest.mark.parametrize("variant, scenario", [(v, s) for v, (command, scenarios, _) in PINNED.items()
                                               for s in scenarios if not _replaced(command, s)])
def test_pinned_old_behaviour_reproduces_the_golden_copy(variant, scenario):
    """A default changed on purpose: selecting the old behaviour explicitly gives the golden numbers again
    (for every scenario whose parameter file was not itself replaced on purpose)."""
    command = PINNED[variant][0]
    golden = json.loads((BEFORE / f"{command}--{scenario}.json").read_text())
    code, data, err = run_command(variant, scenario, in_process=True)
    assert data is not None, err[-2000:]
    grown = lambda path: _appended(command, scenario, path)  # noqa: E731
    diffs = [(p, g, f) for p, g, f in compare(golden["output"], data, grown=grown,
                                              rtol=scenario_rtol(scenario, eta_update="held"))
             if _deliberate(command, scenario, p) in (None, _IMPLICIT)]
    if _deliberate(command, scenario, ".exit_code") in (None, _IMPLICIT):
        assert code == golden["exit_code"], err[-2000:]
    assert not diffs, "\n".join(f"{p}: {g!r} -> {f!r}" for p, g, f in diffs[:20])


def test_scenario_tolerance_follows_the_measured_sensitivity():
    """An insensitive run (the tuned two-joint design settles smoothly) is pinned at the floor; the published
    two-joint gains, saturated and chattering, move by far more than 1e-12 when their start moves by 1e-12."""
    assert scenario_rtol("paper-2dof-tuned") == RTOL
    assert scenario_rtol("paper-2dof") > 10 * RTOL


@pytest.mark.slow
def test_the_in_process_run_is_the_command_run():
    """The suite's in-process runner gives the exit code and JSON of ``python -m pptnc_proof`` in a child."""
    child = run_command("simulate", "paper-2dof", extra=["--duration", "0.5"])
    here = run_command("simulate", "paper-2dof", extra=["--duration", "0.5"], in_process=True)
    assert child[0] == here[0] == 1 and child[1] is not None  # the published gains' run FAILS: exit 1
    assert compare(child[1], here[1], rtol=0.0) == []
    assert run_command("check", "no-such-scenario", in_process=True)[0] == 2
