"""A solver that gives up is ``unknown``, never ``proved``, and a report with unknowns (and no refutation) fails.

The give-up branches are reached on purpose: z3 answering ``unknown`` (its
timeout or resource limit), z3 raising, and an encoding z3 cannot take; each
next to the same query answered normally, so the test fails if the branch
is hard-wired either way.
"""

import types

import pytest
import sympy as sp

from pptnc_proof.evidence import Verdict
from pptnc_proof.theory.proof import solver
from pptnc_proof.theory.proof.check import Options, prove_relation
from pptnc_proof.theory.proof.obligation import Obligation
from pptnc_proof.theory.proof.prover import ProofReport, exit_code

x, y = sp.symbols("x y", real=True)
TRUE_GOAL = sp.Ge(x**2 + y**2 + 2 * x * y, 0, evaluate=False)     # (x + y)^2 >= 0: z3 proves it
FALSE_GOAL = sp.Ge(x**2 - 3 * x * y, 0, evaluate=False)           # fails at x = 1, y = 1


class _GivingUp:
    """A z3 solver whose check() answers 'unknown' like a timeout (every other call passes through)."""

    def __init__(self, inner):
        self._inner = inner

    def check(self, *args):
        import z3

        return z3.unknown

    def reason_unknown(self):
        return "timeout"

    def __getattr__(self, name):
        return getattr(self._inner, name)


@pytest.fixture()
def giving_up(monkeypatch):
    """z3 gives up on every query."""
    real = solver._make_solver
    monkeypatch.setattr(solver, "_make_solver", lambda enc, timeout: _GivingUp(real(enc, timeout)))


def test_the_queries_decide_when_the_solver_answers():
    """The control: unpatched, the true goal is proved and the false one refuted."""
    assert solver.check_implication(TRUE_GOAL, timeout=5).verdict == "proved"
    assert solver.check_implication(FALSE_GOAL, timeout=5).verdict == "refuted"


def test_a_solver_timeout_is_unknown_not_proved(giving_up):
    """z3's 'unknown' (timeout) on a true goal and on a false one: unknown both times, the reason kept."""
    for goal in (TRUE_GOAL, FALSE_GOAL):
        res = solver.check_implication(goal, timeout=5)
        assert res.verdict == Verdict.UNKNOWN and "gave up" in res.detail and "timeout" in res.detail


def test_a_crashing_solver_is_unknown(monkeypatch):
    """An exception inside the solver is unknown, with the error named."""
    def boom(*args, **kwargs):
        raise RuntimeError("solver exploded")

    monkeypatch.setattr(solver, "_query", boom)
    res = solver.check_implication(TRUE_GOAL, timeout=5)
    assert res.verdict == "unknown" and "solver exploded" in res.detail


def test_an_unencodable_goal_is_unknown():
    """A relation z3 cannot encode exactly (a transcendental function) is unknown, not proved."""
    goal = sp.Ge(sp.exp(x) - 1 - x, 0, evaluate=False)
    assert solver.check_implication(goal, timeout=5).verdict == "unknown"


def test_prove_relation_passes_a_give_up_on(giving_up):
    """The obligation level keeps the solver's unknown (method smt), for a goal that is in fact true."""
    res = prove_relation(TRUE_GOAL, [], Options(timeout=5), identity_first=False)
    assert res["verdict"] == "unknown" and res["method"] == "smt"


def _ob(verdict, ob_id):
    """A minimal obligation with a given verdict."""
    return Obligation(id=ob_id, equation="(43)", statement="", latex="", method="smt" if verdict != "assumed"
                      else "assumed", verdict=verdict)


def _report(*verdicts):
    """A ProofReport whose obligations have these verdicts."""
    setting = types.SimpleNamespace(label="test", joints=(1,), eta_drive="g", mode="general")
    return ProofReport(setting=setting, obligations=[_ob(v, f"o{i}") for i, v in enumerate(verdicts)],
                       gap_terms=[], Vdot_latex="", Vdot_proof_latex="", constants_source="", seconds=0.0,
                       verdict="test")


def test_unknowns_without_a_refutation_fail_the_exit_code():
    """proved + unknown + assumed, nothing refuted: exit 1; proved + assumed alone: exit 0."""
    assert _report("proved", "unknown", "assumed").exit_code == 1
    assert exit_code([_ob("unknown", "a")]) == 1
    assert _report("proved", "assumed").exit_code == 0
    assert _report("proved", "refuted").exit_code == 1
    assert _report("proved", "unknown", "assumed").counts() == {"proved": 1, "refuted": 0, "unknown": 1,
                                                               "assumed": 1}


def test_pptnc_prove_exits_1_on_unknowns(monkeypatch, capsys):
    """The command: a run whose only non-proved obligation is unknown exits 1 and says so in its JSON."""
    import json

    from pptnc_proof.analysis import proof_check
    from pptnc_proof.cli import main

    for verdicts, expected in ((("proved", "unknown", "assumed"), 1), (("proved", "assumed"), 0)):
        monkeypatch.setattr(proof_check, "prove_general",
                            lambda eta_drive="g", options=None, v=verdicts, **k: proof_check.ScenarioProof(
                                name=None, mode="general", reports=[_report(*v)], seconds=0.0))
        with pytest.raises(SystemExit) as done:
            main(["prove", "--general", "--json"])
        data = json.loads(capsys.readouterr().out)
        assert done.value.code == expected == data["exit_code"]
        assert data["counts"]["refuted"] == 0
