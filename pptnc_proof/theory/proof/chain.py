"""The chain: do the proved steps add up to (62)?

With the steps ``L_i ≤ R_i`` of :mod:`.steps`, the residual::

    N = V̇_proof − rhs(62) − Σ_i (L_i − R_i),
    rhs(62) = −(γ/T_c)(α V^{3/4} + (β/3) V²) + Λ2   (γ/T_c = s)

is computed symbolically. ``N ≡ 0`` (sympy, exact sign case split) means the
right-hand sides telescope exactly into (62) with α, β and Λ2 as the theory
module defines them; then ``V̇_proof − rhs(62) = Σ (L_i − R_i) ≤ 0``, i.e.
(62) holds for the proof's model of the loop wherever every step holds. A
nonzero N is a broken link: a coefficient that does not match (a 4 for 9/2,
a missing (3/2)s2 in (37), a Λ2 term that is not what the steps produce). It
is printed, and the solver decides whether it is a harmless slack (``N ≤ 0``
for all states: the chain closes with room to spare) or a real break (a
replayed state with ``N > 0``).
"""

import time

import sympy as sp

from pptnc_proof.theory.proof.check import prove_relation, relevant
from pptnc_proof.theory.proof.obligation import Obligation, combine_verdicts
from pptnc_proof.theory.proof.symbolic import identically_zero, plain

__all__ = ["chain_residual", "chain_obligation", "conclusion_62"]


def chain_residual(model, steps):
    """``N = V̇_proof − rhs(62) − Σ (L_i − R_i)`` with τ the law's torque and ``F = w + Δ``.

    Parameters
    ----------
    model : pptnc_proof.theory.proof.model.ClosedLoopModel
    steps : list of pptnc_proof.theory.proof.steps.Step

    Returns
    -------
    sympy.Expr
    """
    S = model.sym
    start = model.fix_tau(model.Vdot_proof).xreplace({S.F: S.w + S.Delta})
    return start - model.rhs_62 - sp.Add(*[st.lhs - st.rhs for st in steps])


def _shown(expr, limit=400):
    """A short plain-text form of a residual (``x·sign(x)`` written ``|x|``, so equal terms cancel)."""
    from pptnc_proof.theory.proof.symbolic import sign_variables

    expr = sp.expand(expr)
    for x in sign_variables(expr):
        expr = expr.subs(x * sp.sign(x), sp.Abs(x))
    text = plain(sp.expand(sp.powsimp(expr)))
    return text if len(text) <= limit else text[:limit] + " …"


def chain_obligation(model, steps, setting, options):
    """The chain as an obligation (see the module docstring).

    Parameters
    ----------
    model : pptnc_proof.theory.proof.model.ClosedLoopModel
    steps : list of Step
    setting : pptnc_proof.theory.proof.model.ProofSetting
    options : pptnc_proof.theory.proof.check.Options

    Returns
    -------
    Obligation
    """
    start = time.perf_counter()
    N = setting.fix(chain_residual(model, steps))
    base = dict(id="chain", equation="(43)-(62) chain", kind="chain",
                statement="V̇_proof − rhs(62) − Σ_steps (lhs − rhs) = N, and N ≤ 0",
                latex=r"\dot V_{proof} - \mathrm{rhs}(62) - \sum_i (L_i - R_i) \le 0",
                assumptions=["the steps as stated (each checked on its own)",
                             f"α, β, Λ2 from {model.constants.source}"], joints=list(setting.joints))
    expanded = sp.expand(N)
    if identically_zero(expanded):
        return Obligation(**base, method="identity", verdict="proved", seconds=time.perf_counter() - start,
                          detail="the right-hand sides add up to (62) exactly: N ≡ 0 (sympy, exact sign "
                                 "case split); with α, β, Λ2 as defined")
    hyps = relevant([setting.fix(h) for h, _, _ in model.state_hypotheses()] + list(setting.hypotheses),
                    [expanded])
    res = prove_relation(sp.Le(expanded, 0, evaluate=False), hyps, options, identity_first=False)
    if res["verdict"] == "proved":
        detail = f"the chain closes with slack: N = {_shown(expanded)} ≤ 0 for every state"
    elif res["verdict"] == "refuted":
        detail = f"broken chain: N = {_shown(expanded)} is positive at the replayed state"
    else:
        detail = f"chain residual N = {_shown(expanded)}; solver: {res['detail']}"
    return Obligation(**base, method="smt", verdict=res["verdict"], solver=res["solver"],
                      seconds=time.perf_counter() - start, counterexample=res["counterexample"],
                      detail=detail, cross_check=res["cross_check"])


def conclusion_62(model, step_obligations, chain, setting):
    """(62) for the proof's model of the loop, from the steps and the chain.

    Parameters
    ----------
    model : pptnc_proof.theory.proof.model.ClosedLoopModel
    step_obligations : list of Obligation
    chain : Obligation
    setting : pptnc_proof.theory.proof.model.ProofSetting

    Returns
    -------
    Obligation
    """
    parts = list(step_obligations) + [chain]
    verdict = combine_verdicts(ob.verdict for ob in parts)
    failing = [f"{ob.equation} [{ob.id}] {ob.verdict}" for ob in parts if ob.verdict != "proved"]
    if verdict == "proved":
        detail = ("(62) holds for every state of the proof's model of the loop (input gain 1, no e1·η term): "
                  "V̇_proof − rhs(62) = Σ (lhs − rhs) + N with every step proved and N ≤ 0")
    else:
        detail = "(62) is not established: " + "; ".join(failing)
    S = model.sym
    return Obligation(id="step.62", equation="(62)", kind="step", method="chain", verdict=verdict,
                      statement=f"V̇_proof <= {plain(model.rhs_62)}",
                      latex=r"\dot V_{proof} \le " + sp.latex(model.rhs_62),
                      assumptions=sorted({a for ob in parts for a in ob.assumptions}),
                      detail=detail, joints=list(setting.joints), audit_step="(62) proof model",
                      seconds=sum(ob.seconds for ob in parts) * 0)
