"""The gaps between the derived V̇ and the proof's, each refuted, bounded below and repaired.

:attr:`ClosedLoopModel.gap_terms` are found by sympy (Obligation 0). For
each term ``t`` the prover

1. asks the solver for a state with ``t > 0`` (τ the law's torque (36), so
   the state is one of the loop's) — the step "V̇ = V̇_proof" the proof takes
   for granted is refuted there, the counterexample replayed;
2. shows that no *bound* short of the term's zero set will do: with
   ``|η| ≤ ε`` (for ``e1·η``) or ``|b − 1| ≤ ε`` (for the terms carrying
   ``b − 1``), ``ε = 10⁻⁶``, the solver still finds a replayed state with
   ``t > 0`` — so the extra assumption below is the weakest of that family;
3. re-proves ``t ≤ 0`` under the extra assumption ``η = 0`` or ``b = 1``.

Then the whole of (38)–(42) (``V̇ ≤ V̇_proof``) and (62) for the *actual*
loop are put to the solver, and re-proved under all extra assumptions at
once. Finally, what ``η ≡ 0`` means along a trajectory: ``η = 0`` stays 0
only where ``η̇ = 0``, i.e. ``g(τ) = τ`` — only ``τ = 0`` — for the paper's
drive, and ``sat(τ) = τ`` — no saturation — for the ``sat`` drive.
"""

import sympy as sp

from pptnc_proof.theory.proof.check import prove_relation, relevant, statement_text
from pptnc_proof.theory.proof.obligation import Obligation

__all__ = ["EPSILON", "gap_obligations", "actual_loop_obligations", "eta_invariance"]

#: The bound of the "weaker assumption" checks: ``|η| ≤ ε``, ``|b − 1| ≤ ε``.
EPSILON = sp.Rational(1, 10 ** 6)


def _slices(model, keep, setting):
    """Sub-spaces to search first: every state and unknown not in ``keep`` pinned to 0 (and, in the
    general mode, the parameters at the setting's witness point, then free)."""
    S = model.sym
    names = (S.e1, S.s2, S.eta, S.sigma_tilde, S.sigma, S.psi2, S.w, S.Delta, S.d, S.varsigma, S.delta,
             S.d_bar, S.Delta_bar)
    pins = {x: 0 for x in names if x not in keep}
    out = []
    if setting.witness:
        out.append({**{x: v for x, v in setting.witness.items() if x not in keep}, **pins})
    return out + [pins]


def _hyps(model, setting, exprs):
    """The state and parameter hypotheses relevant to ``exprs``, with the scenario's numbers."""
    pool = [setting.fix(h) for h, _, _ in model.state_hypotheses()] + list(setting.hypotheses)
    return relevant(pool, exprs)


def _assumption_texts(model, exprs):
    """Justifications of the state hypotheses that ``exprs`` touch."""
    symbols = set()
    for e in exprs:
        symbols |= sp.sympify(e).free_symbols
    return [text for h, _, text in model.state_hypotheses() if h.free_symbols & symbols]


def _obligation(ob_id, equation, kind, lhs, rhs, res, setting, assumptions, detail, extra=()):
    """An Obligation from a :func:`prove_relation` result."""
    return Obligation(id=ob_id, equation=equation, kind=kind, statement=statement_text(lhs, rhs, extra),
                      latex=sp.latex(lhs) + r" \le " + sp.latex(rhs), method=res["method"],
                      verdict=res["verdict"], counterexample=res["counterexample"], assumptions=assumptions,
                      solver=res["solver"], seconds=res["seconds"], detail=detail + res["detail"],
                      cross_check=res["cross_check"], joints=list(setting.joints),
                      audit_step="(38)-(62) decomposition")


def gap_obligations(model, setting, options):
    """Per gap term: refuted, the weaker bound refuted, re-proved under the extra assumption.

    Parameters
    ----------
    model : pptnc_proof.theory.proof.model.ClosedLoopModel
    setting : pptnc_proof.theory.proof.model.ProofSetting
    options : pptnc_proof.theory.proof.check.Options

    Returns
    -------
    list of Obligation
    """
    S = model.sym
    out = []
    for term in model.gap_terms:
        t = setting.fix(model.fix_tau(term.expr))
        hyps = _hyps(model, setting, [t])
        texts = _assumption_texts(model, [t]) + ["τ = the law's torque (36)"]
        slices = _slices(model, term.expr.free_symbols, setting)
        res = prove_relation(sp.Le(t, 0, evaluate=False), hyps, options, identity_first=False, slices=slices)
        out.append(_obligation(f"gap.{term.name}", "(38)-(42)", "gap", term.expr, sp.Integer(0), res, setting,
                               texts, f"the proof drops {term.name} from V̇ (it needs it ≤ 0): "))
        if term.expr.has(S.eta):
            weaker = sp.Le(S.eta ** 2, EPSILON ** 2)
            weak_text = "|eta| <= 1e-6"
        else:
            weaker = sp.Le((S.b - 1) ** 2, EPSILON ** 2)
            weak_text = "|b - 1| <= 1e-6"
        res = prove_relation(sp.Le(t, 0, evaluate=False), hyps + [weaker], options, identity_first=False,
                             slices=slices)
        out.append(_obligation(f"gap.{term.name}.bounded", "(38)-(42)", "repair", term.expr, sp.Integer(0), res,
                               setting, texts + [f"extra: {weak_text}"],
                               f"weaker extra assumption {weak_text}: ", extra=(weaker,)))
        fixed = setting.fix(model.fix_tau(term.expr.xreplace({term.assumption.lhs: term.assumption.rhs})))
        res = prove_relation(sp.Le(fixed, 0, evaluate=False), hyps, options)
        out.append(_obligation(f"gap.{term.name}.repaired", "(38)-(42)", "repair", term.expr, sp.Integer(0), res,
                               setting, texts + [f"extra: {term.assumption_text}"],
                               f"under the extra assumption {term.assumption_text}: ", extra=(term.assumption,)))
    return out


def actual_loop_obligations(model, setting, options, chain_verdict):
    """(38)–(42) ``V̇ ≤ V̇_proof`` and (62) for the actual loop; both re-proved under every extra assumption.

    Parameters
    ----------
    model : pptnc_proof.theory.proof.model.ClosedLoopModel
    setting : pptnc_proof.theory.proof.model.ProofSetting
    options : pptnc_proof.theory.proof.check.Options
    chain_verdict : str
        The verdict of (62) for the proof's model (the repaired (62) rests on it).

    Returns
    -------
    list of Obligation
    """
    S = model.sym
    Vdot = model.Vdot_proof + model.gap  # = the derived V̇ (sympy's expansion, Obligation 0)
    gap = setting.fix(model.fix_tau(model.gap))
    hyps = _hyps(model, setting, [gap])
    texts = _assumption_texts(model, [gap]) + ["τ = the law's torque (36)"]
    out = []
    res = prove_relation(sp.Le(gap, 0, evaluate=False), hyps, options, identity_first=False,
                         slices=_slices(model, {S.s2, S.b}, setting) + _slices(model, {S.e1, S.eta}, setting))
    out.append(_obligation("gap.total", "(38)-(42)", "gap", sp.Symbol("Vdot"), sp.Symbol("Vdot_proof"), res,
                           setting, texts, "V̇ (derived) ≤ V̇_proof, the step the proof takes as an identity: "))
    actual = setting.fix(model.fix_tau(Vdot).xreplace({S.F: S.w + S.Delta}))
    rhs = setting.fix(model.rhs_62)
    hyps62 = _hyps(model, setting, [actual, rhs])
    texts62 = _assumption_texts(model, [actual, rhs]) + ["τ = the law's torque (36)"]
    res = prove_relation(sp.Le(actual, rhs, evaluate=False), hyps62, options, identity_first=False,
                         slices=_slices(model, {S.e1, S.eta}, setting) + _slices(model, {S.s2, S.b}, setting))
    out.append(_obligation("step.62.actual", "(62) actual loop", "gap", sp.Symbol("Vdot"), model.rhs_62, res,
                           setting, texts62, "(62) for the actual closed loop (input gain b, e1·η kept): "))
    extra = {}
    for term in model.gap_terms:
        extra[term.assumption.lhs] = term.assumption.rhs
    assumptions = sorted({term.assumption_text for term in model.gap_terms})
    vanished = setting.fix(model.fix_tau(model.gap.xreplace(extra)))
    res = prove_relation(sp.Eq(vanished, 0, evaluate=False), [], options)
    verdict = "proved" if res["verdict"] == "proved" and chain_verdict == "proved" else (
        "refuted" if "refuted" in (res["verdict"], chain_verdict) else "unknown")
    out.append(Obligation(
        id="step.62.actual.repaired", equation="(62) actual loop", kind="repair", method="chain", verdict=verdict,
        statement=f"{', '.join(assumptions)}  =>  V̇ <= rhs(62)", latex=r"\dot V \le " + sp.latex(model.rhs_62),
        assumptions=texts62 + [f"extra: {a}" for a in assumptions], solver=res["solver"], seconds=res["seconds"],
        detail=(f"under {' and '.join(assumptions)} every gap term vanishes ({res['method']}: {res['detail']}), so "
                f"V̇ = V̇_proof and (62) follows from the proof's model ({chain_verdict})"),
        joints=list(setting.joints), audit_step="(62)"))
    return out


def eta_invariance(model, setting, options):
    """What ``η ≡ 0`` along a trajectory requires of the torque: ``η = 0 ∧ η̇ = 0 ⇒ …``.

    Paper's drive ``g(τ) − τ``: ``⇒ τ = 0``; ``sat`` drive: ``⇒ |τ| ≤ τ_max``
    (and conversely, since then the drive is 0).

    Parameters
    ----------
    model : pptnc_proof.theory.proof.model.ClosedLoopModel
    setting : pptnc_proof.theory.proof.model.ProofSetting
    options : pptnc_proof.theory.proof.check.Options

    Returns
    -------
    Obligation
    """
    S, L = model.sym, model.law
    rate = setting.fix(L.eta_dot(sp.Integer(0), S.tau))
    if model.eta_drive == "g":
        goal = sp.Eq(S.tau, 0, evaluate=False)
        meaning = ("with the paper's drive g(τ) − τ, η stays 0 only while τ = 0: the extra assumption η ≡ 0 "
                   "holds on no interval where the controller applies torque")
    else:
        goal = sp.Le(S.tau ** 2, setting.fix(S.tau_max) ** 2, evaluate=False)
        meaning = "with the sat drive, η stays 0 exactly while the actuator is not saturated (|τ| ≤ τ_max)"
    hyp = sp.Eq(rate, 0, evaluate=False)
    res = prove_relation(goal, [hyp], options, identity_first=False)
    return Obligation(id="gap.eta_invariance", equation="(34)", kind="repair", method=res["method"],
                      verdict=res["verdict"], statement=statement_text(goal.lhs, goal.rhs, [sp.Eq(S.eta, 0), hyp],
                                                                       relation="=" if model.eta_drive == "g" else "<="),
                      latex=sp.latex(goal), assumptions=["η = 0 and η̇ = 0 (η ≡ 0 along a trajectory)"],
                      solver=res["solver"], seconds=res["seconds"], counterexample=res["counterexample"],
                      detail=f"{meaning}: {res['detail']}", cross_check=res["cross_check"],
                      joints=list(setting.joints))
