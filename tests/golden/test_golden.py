"""The redesign changes no result: ``--json`` outputs equal the copies saved before it.

``tests/golden/before/`` holds the outputs of ``check``, ``simulate``,
``audit --samples 20`` and ``compare`` for every bundled scenario, generated
by ``tests/golden/regenerate.py`` from the revision before the layout
redesign. Each run here must reproduce every number of its golden copy to
1e-12 relative and every verdict string exactly. New keys may appear; free
text (messages, notes), temporary file paths and timings are not compared.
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
RTOL = 1e-12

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
    ("audit", "*", ".steps[16].equation"): "the label says what was tested: 'Theorem 1 (settling)' is now "
                                            "'residual bound by Tc' (|e1| enters the residual bound by T_c)",
    **{("audit", "*", f".steps[{i}].verdict"): _LOOSE for i in (13, 14)},
    ("simulate", "paper-2dof", ".warnings[4]"): _HINT,
    ("simulate", "paper-9dof", ".warnings[8]"): _HINT,
    ("simulate", "paper-experiment", ".warnings[14]"): _HINT,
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


def compare(golden, fresh, path="", grown=lambda path: False):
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
    if isinstance(golden, dict):
        if not isinstance(fresh, dict):
            return [(path, golden, fresh)]
        for key, value in golden.items():
            if key in TEXT_KEYS:
                continue
            if key not in fresh:
                diffs.append((f"{path}.{key}", value, "<missing>"))
                continue
            diffs += compare(value, fresh[key], f"{path}.{key}", grown)
        return diffs
    if isinstance(golden, list):
        if not isinstance(fresh, list):
            return [(path, golden, fresh)]
        if len(golden) != len(fresh) and not (grown(path) and len(fresh) > len(golden)):
            return [(path, golden, fresh)]
        for i, (g, f) in enumerate(zip(golden, fresh)):
            diffs += compare(g, f, f"{path}[{i}]", grown)
        return diffs
    if isinstance(golden, bool) or golden is None or isinstance(golden, str):
        return [] if golden == fresh else [(path, golden, fresh)]
    if isinstance(golden, (int, float)):
        if isinstance(fresh, bool) or not isinstance(fresh, (int, float)):
            return [(path, golden, fresh)]
        if math.isnan(golden) and math.isnan(fresh):
            return []
        if golden == fresh or math.isclose(golden, fresh, rel_tol=RTOL, abs_tol=1e-300):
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
    assert compare(golden, {"a": [1.0, {"b": 2.0 * (1 + 1e-10)}], "verdict": "holds"}) != []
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
    code, data, err = run_command(command, scenario)
    assert data is not None, err[-2000:]
    diffs = [(p, g, f) for p, g, f in compare(golden["output"], data, grown=lambda p: _appended(command, scenario, p))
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
    code, data, err = run_command(variant, scenario)
    assert data is not None, err[-2000:]
    grown = lambda path: _appended(command, scenario, path)  # noqa: E731
    diffs = [(p, g, f) for p, g, f in compare(golden["output"], data, grown=grown)
             if _deliberate(command, scenario, p) in (None, _IMPLICIT)]
    if _deliberate(command, scenario, ".exit_code") in (None, _IMPLICIT):
        assert code == golden["exit_code"], err[-2000:]
    assert not diffs, "\n".join(f"{p}: {g!r} -> {f!r}" for p, g, f in diffs[:20])
