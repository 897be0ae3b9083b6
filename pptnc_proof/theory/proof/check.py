"""Discharge one step: identity, lemma instance or solver, with an optional cvc5 cross-check.

Order of attempts for a step ``lhs ≤ rhs`` (:class:`.steps.Step`):

1. ``identity`` steps — sympy shows ``lhs − rhs ≡ 0`` (exact sign case split);
2. ``lemma`` steps — the lemma's verified status, the multiplier ``m ≥ 0``,
   the lemma's hypotheses at the substitution and the match residual ``≥ 0``
   (:mod:`.lemma_use`), each by identity or by the solver;
3. otherwise, or when 1./2. do not go through, the solver on the step
   itself: *proved*, *refuted* (with the replayed counterexample) or *unknown*.

With ``cross_check``, every solver query behind a verdict is run again by
cvc5 (cylindrical algebraic coverings); a contradicting answer turns the
verdict into ``unknown``.
"""

import time

import sympy as sp

from pptnc_proof.theory.proof.lemma_use import lemma_status
from pptnc_proof.theory.proof.obligation import Obligation
from pptnc_proof.theory.proof.solver import check_implication
from pptnc_proof.theory.proof.symbolic import identically_zero, plain

__all__ = ["Options", "relevant", "prove_relation", "discharge", "statement_text"]


class Options:
    """Settings of a proof run.

    Parameters
    ----------
    timeout : float, optional
        Seconds per solver query.
    cross_check : bool, optional
        Re-check every solver verdict with cvc5.
    """

    def __init__(self, timeout=10.0, cross_check=False):
        self.timeout = float(timeout)
        self.cross_check = bool(cross_check)


def relevant(hypotheses, exprs):
    """The hypotheses connected to the symbols of ``exprs`` (closure over shared symbols).

    Parameters
    ----------
    hypotheses : sequence of sympy relations
    exprs : sequence of sympy.Basic

    Returns
    -------
    list of sympy relations
    """
    symbols = set()
    for e in exprs:
        symbols |= sp.sympify(e).free_symbols
    chosen, pending = [], list(hypotheses)
    grew = True
    while grew:
        grew = False
        for h in list(pending):
            if h.free_symbols & symbols:
                chosen.append(h)
                pending.remove(h)
                symbols |= h.free_symbols
                grew = True
    return chosen


def statement_text(lhs, rhs, hypotheses=(), relation="<="):
    """``h1, h2 ⇒ lhs ≤ rhs`` in plain text.

    Parameters
    ----------
    lhs, rhs : sympy.Expr
    hypotheses : sequence of sympy relations, optional
    relation : str, optional

    Returns
    -------
    str
    """
    text = f"{plain(lhs)} {relation} {plain(rhs)}"
    if hypotheses:
        text = ", ".join(plain(h) for h in hypotheses) + "  =>  " + text
    return text


def _cross(goal, hyps, options, z3_verdict, point=None):
    """cvc5's answer to the same query, and whether it contradicts z3.

    A proof is re-proved from scratch; a refutation is re-checked at z3's
    counterexample (the point as a slice: cvc5 must find the auxiliaries and
    the replay must confirm it again).
    """
    if z3_verdict == "refuted" and point:
        result = check_implication(goal, hyps, solver="cvc5", timeout=options.timeout, simplify=False,
                                   slices=[point], slices_only=True)
    else:
        result = check_implication(goal, hyps, solver="cvc5", timeout=options.timeout, simplify=False)
    contradicts = {z3_verdict, result.verdict} == {"proved", "refuted"}
    return {"solver": result.solver, "verdict": result.verdict, "seconds": round(result.seconds, 4),
            "agrees": result.verdict == z3_verdict, "contradicts": contradicts, "detail": result.detail}


def prove_relation(goal, hypotheses, options, identity_first=True, slices=()):
    """Prove a relation by identity (for ``≤``/``=`` whose difference is 0) or by the solver.

    Parameters
    ----------
    goal : sympy relation
    hypotheses : sequence of sympy relations
    options : Options
    identity_first : bool, optional
    slices : sequence of dict, optional
        Sub-spaces searched first for a counterexample (:func:`check_implication`).

    Returns
    -------
    dict
        ``{"verdict", "method", "solver", "seconds", "counterexample", "detail", "cross_check"}``.
    """
    start = time.perf_counter()
    if goal is sp.true or goal is True:
        return {"verdict": "proved", "method": "identity", "solver": None, "seconds": 0.0,
                "counterexample": None, "detail": "holds by sympy's evaluation", "cross_check": None}
    if identity_first and isinstance(goal, (sp.LessThan, sp.GreaterThan, sp.Equality)) \
            and identically_zero(goal.lhs - goal.rhs):
        return {"verdict": "proved", "method": "identity", "solver": None, "seconds": time.perf_counter() - start,
                "counterexample": None, "detail": "lhs − rhs ≡ 0 (sympy, exact sign case split)",
                "cross_check": None}
    hyps = relevant(hypotheses, [goal])
    res = check_implication(goal, hyps, solver="z3", timeout=options.timeout, slices=slices)
    out = {"verdict": res.verdict, "method": "smt", "solver": res.solver, "seconds": time.perf_counter() - start,
           "counterexample": res.counterexample, "detail": res.detail, "cross_check": None,
           "relaxed": res.relaxed, "auxiliaries": res.auxiliaries}
    if options.cross_check and res.verdict in ("proved", "refuted"):
        out["cross_check"] = _cross(goal, hyps, options, res.verdict, res.point)
        if out["cross_check"]["contradicts"]:
            out["verdict"] = "unknown"
            out["detail"] += "; cvc5 contradicts z3: verdict withdrawn"
    return out


def _le(lhs, rhs):
    """``Le`` without sympy's evaluation of number comparisons into booleans."""
    return sp.Le(lhs, rhs, evaluate=False)


def discharge(step, setting, model, options, ob_id=None):
    """The obligation of one step (see the module docstring).

    Parameters
    ----------
    step : pptnc_proof.theory.proof.steps.Step
    setting : pptnc_proof.theory.proof.model.ProofSetting
    model : pptnc_proof.theory.proof.model.ClosedLoopModel
    options : Options
    ob_id : str, optional

    Returns
    -------
    Obligation
    """
    start = time.perf_counter()
    L, R = setting.fix(step.lhs), setting.fix(step.rhs)
    step_hyps = [h for h, _, _ in step.hypotheses]
    hyps = [setting.fix(h) for h in list(setting.hypotheses) + step_hyps]
    assumptions = [text for _, _, text in step.hypotheses]
    if setting.mode == "general":
        assumptions.append("parameters: Theorem 1's hypotheses (gains > 0, 0 < ρ < (2/3)^(3/2), "
                           "k_min ≤ k1, k2, c_min ≤ c1, c2)")
    else:
        assumptions.append(f"parameters: {setting.label} (exact binary fractions of the file's numbers)")
    base = dict(id=ob_id or f"step.{step.id}", equation=step.equation,
                statement=statement_text(step.lhs, step.rhs, step_hyps), kind="step",
                latex=sp.latex(step.lhs) + r" \le " + sp.latex(step.rhs), assumptions=assumptions,
                joints=list(setting.joints), audit_step=step.audit)
    notes = []
    if step.method == "identity":
        if identically_zero(L - R):
            return Obligation(**base, method="identity", verdict="proved", seconds=time.perf_counter() - start,
                              detail=f"{step.title}: lhs − rhs ≡ 0 (sympy, exact sign case split)")
        notes.append("not an identity")
    if step.lemma is not None:
        lemma_result = _lemma_instance(step, setting, hyps, options, L, R)
        if lemma_result["ok"]:
            return Obligation(**base, method="lemma", verdict="proved", seconds=time.perf_counter() - start,
                              solver=lemma_result["solver"], cross_check=lemma_result["cross_check"],
                              detail=f"{step.title}: {step.lemma.text}. " + lemma_result["detail"])
        notes.append(f"{step.lemma.text}: the instance does not match ({lemma_result['detail']})")
    res = prove_relation(_le(L, R), hyps, options, identity_first=False)
    detail = f"{step.title}: {res['detail']}"
    if notes:
        detail += "; " + "; ".join(notes)
    return Obligation(**base, method="smt", verdict=res["verdict"], solver=res["solver"],
                      seconds=time.perf_counter() - start, counterexample=res["counterexample"],
                      detail=detail, cross_check=res["cross_check"])


def _lemma_instance(step, setting, hyps, options, L, R):
    """Check that a step is an instance of its lemma (verified status, multiplier, hypotheses, match)."""
    use = step.lemma
    ok_lemma, name, ids = lemma_status(use.key)
    if not ok_lemma:
        return {"ok": False, "detail": f"{name} is not verified", "solver": None, "cross_check": None}
    checks = [("m ≥ 0", sp.Ge(setting.fix(use.multiplier), 0, evaluate=False))]
    checks += [(f"lemma hypothesis {plain(h)}", setting.fix(h)) for h in use.hypotheses]
    residual = setting.fix(use.residual(step.lhs, step.rhs))
    checks.append(("match: (R − L) − m·(λR − λL)[σ] ≥ 0", sp.Ge(residual, 0, evaluate=False)))
    solver, crosses, parts = None, [], []
    for label, relation in checks:
        if relation is sp.true:
            parts.append(f"{label} [sympy]")
            continue
        if relation is sp.false:
            return {"ok": False, "detail": f"{label} is false", "solver": solver, "cross_check": None}
        res = prove_relation(relation, hyps, options)
        if res["verdict"] != "proved":
            return {"ok": False, "detail": f"{label}: {res['verdict']}", "solver": res["solver"],
                    "cross_check": res["cross_check"]}
        solver = res["solver"] or solver
        if res["cross_check"]:
            crosses.append(res["cross_check"])
        parts.append(f"{label} [{res['method']}]")
    cross = None
    if crosses:
        contradicts = any(c["contradicts"] for c in crosses)
        agrees = all(c["agrees"] for c in crosses)
        verdict = "proved" if agrees else ("refuted" if contradicts else "unknown")
        cross = {"solver": crosses[0]["solver"], "verdict": verdict,
                 "seconds": round(sum(c["seconds"] for c in crosses), 4), "agrees": agrees,
                 "contradicts": contradicts,
                 "detail": f"{sum(c['agrees'] for c in crosses)} of {len(crosses)} solver sub-check(s) re-proved"}
    return {"ok": True, "solver": solver, "cross_check": cross,
            "detail": "; ".join(parts) + f"; {name} verified ({', '.join(ids)})"}
