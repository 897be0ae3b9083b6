"""Theorem 1′ machine-checked: the paper's law for plants with input gain b ≥ b_lo > 0 and a bounded η.

Theorem 1′ [project] (docs/reconstruction.md, "Theorem 1"). The proof of
Theorem 1 drops two terms from V̇ (Obligation 0 of :mod:`.prover`): ``e1·η``
and ``(b − 1)·s2·sat(τ)`` (for the paper's drive written as
``s2(b − 1)g(τ) + s2(b − 1)ς`` with ``ς = sat(τ) − g(τ)``). Theorem 1′ keeps
them and adds six steps to the chain, each discharged like the others
(identity, an instance of a verified lemma, or z3; cvc5 with ``--cross-check``):

``1p.b``
    ``(b − 1) s2 sat(τ) ≤ D̄|s2|`` for the law's τ (36), given ``b ≥ b_lo`` and
    ``D̄ ≥ τ_max (1 − b_lo)``, ``D̄ ≥ 0``: ``s2·τ = −ϑ tanh(ϑ/l2) ≤ 0`` with
    ``ϑ = s2 ξ̄2`` whatever the sign of ξ̄2, and sat keeps the sign;
``1p.b.young``
    Lemma 5 at ``ι = (1, 3, s c_min)``, ``x = s2``, ``y = D̄^{1/3}``:
    ``D̄|s2| ≤ s c_min s2⁴/4 + (3/4)(s c_min)^{−1/3} D̄^{4/3}``;
``1p.eta``
    ``e1·η ≤ η̄|e1|`` given ``|η| ≤ η̄``;
``1p.eta.young``
    Lemma 5 at the same ι, ``x = e1``, ``y = η̄^{1/3}``;
``59b′``, ``59d′``
    what is left of the cubic decays, ``−s(c_i/2 − c_min/4)x⁴ ≤ −s β′ x⁴/4``.

With Theorem 1's other steps at ``β′`` the right-hand sides telescope into
``(62′) V̇ ≤ −s(α V^{3/4} + (β′/3) V²) + Λ2′`` for the *actual* loop (the chain
residual must be ≡ 0). Every new step has a mutated twin that must be
refuted (``1p.teeth.*``): the check has teeth.

Why ``|η| ≤ η̄`` is a hypothesis: ``1p.e1*eta.family`` proves, for every
``α′, β′ ≥ 0`` and ``Λ′ ≥ 0``, that the actual loop violates
``V̇ ≤ −s(α′V^{3/4} + β′V²) + Λ′`` on the whole family ``s2 = 0, σ̃ = 0,
e1 > 0, e1·η > Λ′ + e1|ξ̄1(e1)|`` — no inequality of the form (62) holds
for the unchanged law with V (38) unless η is bounded.
"""

import time
from dataclasses import dataclass, replace

import sympy as sp

from pptnc_proof.theory.proof.chain import _shown
from pptnc_proof.theory.proof.check import discharge, prove_relation, relevant, statement_text
from pptnc_proof.theory.proof.lemma_use import LemmaUse
from pptnc_proof.theory.proof.model import ClosedLoopModel, ProofConstants, ProofSymbols, _exact
from pptnc_proof.theory.proof.obligation import Obligation, combine_verdicts
from pptnc_proof.theory.proof.steps import Step, proof_steps
from pptnc_proof.theory.proof.symbolic import identically_zero, plain

__all__ = ["T1pSymbols", "NEW_STEPS", "theorem1p_constants_expr", "setting_1p", "theorem1p_model",
           "theorem1p_steps", "theorem1p_twins", "chain_residual_1p", "gap_form_obligation", "family_obligation",
           "theorem1p_obligations"]

#: The ids of the steps Theorem 1′ adds to (or changes in) Theorem 1's chain.
NEW_STEPS = ("1p.b", "1p.b.young", "1p.eta", "1p.eta.young", "59b'", "59d'")


@dataclass(frozen=True)
class T1pSymbols:
    """The symbols Theorem 1′ adds.

    Attributes
    ----------
    b_lo : sympy.Symbol
        The smallest input gain covered, ``> 0``.
    D : sympy.Symbol
        ``D̄ ≥ τ_max (1 − b_lo)``, ``D̄ ≥ 0`` (the input-gain deficit).
    eta_bar : sympy.Symbol
        ``η̄ ≥ |η|``.
    """

    b_lo: sp.Symbol
    D: sp.Symbol
    eta_bar: sp.Symbol

    @classmethod
    def make(cls):
        """The standard symbols.

        Returns
        -------
        T1pSymbols
        """
        return cls(b_lo=sp.Symbol("b_{lo}", positive=True), D=sp.Symbol(r"\bar{D}", nonnegative=True),
                   eta_bar=sp.Symbol(r"\bar{\eta}", nonnegative=True))


def theorem1p_constants_expr(sym, X, eta_drive="g"):
    """α, β′, Λ1, Λ2′ from the theory module, in the prover's symbols with ``γ/T_c = s``.

    Theorem 1′ [project]: :func:`pptnc_proof.theory.theorem.constants_expr_1p`
    (no formula retyped), ``T_c = γ/s``, ``D̄`` and ``η̄`` as in :class:`T1pSymbols`.

    Parameters
    ----------
    sym : ProofSymbols
    X : T1pSymbols
    eta_drive : {"g", "sat"}, optional

    Returns
    -------
    ProofConstants
    """
    from pptnc_proof.theory.theorem import constants_expr_1p

    C = constants_expr_1p(eta_drive)
    T = C["symbols"]
    names = {"rho": sym.rho, "k_min": sym.k_min, "c_min": sym.c_min, "a": sym.a, "l1": sym.l1, "l2": sym.l2,
             "r1": sym.r1, "r2": sym.r2, "lam": sym.lam, "Delta_bar": sym.Delta_bar, "d_bar": sym.d_bar,
             "delta": sym.delta, "sigma": sym.sigma, "input_gain_deficit": X.D, "eta_bar": X.eta_bar,
             "b_lo": X.b_lo}
    mapping = {T[key]: value for key, value in names.items()}
    mapping[T["Tc"]] = C["gamma"] / sym.s  # γ/T_c = s

    def conv(expr):
        return sp.sympify(expr).xreplace(mapping)

    return ProofConstants(alpha=conv(C["alpha"]), beta=conv(C["beta"]), Lambda1=conv(C["Lambda1"]),
                          Lambda2=conv(C["Lambda2"]), source="pptnc_proof.theory.theorem.constants_expr_1p")


def setting_1p(setting, sym, X):
    """The setting with Theorem 1′'s parameters: ``b_lo`` and ``D̄`` fixed for a scenario, ``η̄`` always free.

    General mode: ``b_lo > 0`` and ``D̄ ≥ τ_max(1 − b_lo)`` are variables (witness
    ``b_lo = 1/2``, ``D̄ = 1/2``). Scenario mode: ``numbers["b_lo"]`` (the
    smallest sampled input gain of the joints) and ``numbers["D_bar"]`` (the
    largest ``τ_max,i (1 − b_lo,i)⁺`` over every joint) as exact binary fractions.

    Parameters
    ----------
    setting : pptnc_proof.theory.proof.model.ProofSetting
    sym : ProofSymbols
    X : T1pSymbols

    Returns
    -------
    pptnc_proof.theory.proof.model.ProofSetting
    """
    if setting.mode == "general":
        witness = dict(setting.witness)
        witness.update({X.b_lo: sp.Rational(1, 2), X.D: sp.Rational(1, 2)})
        return replace(setting, witness=witness,
                       label=setting.label.replace("Theorem 1's", "Theorem 1′'s"))
    values = dict(setting.values)
    if "b_lo" in setting.numbers:
        values[X.b_lo] = _exact(float(setting.numbers["b_lo"]))
    if "D_bar" in setting.numbers:
        values[X.D] = _exact(float(setting.numbers["D_bar"]))
    return replace(setting, values=values)


def theorem1p_model(eta_drive="g", nonsingular=False, law=None, constants=None, X=None):
    """The closed-loop model with Theorem 1′'s constants (β′, Λ2′).

    Parameters
    ----------
    eta_drive : {"g", "sat"}, optional
    nonsingular : bool, optional
    law : pptnc_proof.theory.law.PPTNCLaw, optional
    constants : ProofConstants, optional
        Default :func:`theorem1p_constants_expr` (replace one to make a mutant).
    X : T1pSymbols, optional

    Returns
    -------
    tuple
        ``(model, X)``.
    """
    X = X or T1pSymbols.make()
    sym = ProofSymbols.make(law.symbols if law is not None else None)
    base = ClosedLoopModel(law=law, symbols=sym, eta_drive=eta_drive, nonsingular=nonsingular,
                           constants=constants or theorem1p_constants_expr(sym, X, eta_drive))
    return base, X


def _young(model, x, bound):
    """Lemma 5 at ι = (1, 3, s c_min), ``x``, ``y = bound^{1/3}``: the instance and its use."""
    S = model.sym
    use = LemmaUse("LEMMA5", {"iota1": 1, "iota2": 3, "iota3": S.s * S.c_min},
                   {"x": x, "y": bound ** sp.Rational(1, 3)}, sp.Integer(1),
                   text=f"Lemma 5 at ι1 = 1, ι2 = 3, ι3 = s c_min, x = {plain(x)}, y = {plain(bound)}^(1/3)")
    return use


def theorem1p_steps(model, X):
    """Theorem 1's steps at β′ (59b, 59d replaced by 59b′, 59d′) and the four new steps (module docstring).

    Parameters
    ----------
    model : ClosedLoopModel
        From :func:`theorem1p_model`.
    X : T1pSymbols

    Returns
    -------
    list of Step
    """
    S, C = model.sym, model.constants
    s = S.s
    V1, V2, _ = model.lyapunov.terms
    quarter = sp.Rational(1, 4)
    b_young = _young(model, S.s2, X.D)
    e_young = _young(model, S.e1, X.eta_bar)
    b_hyps = ((sp.Ge(S.b, X.b_lo), "assumed",
               "b ≥ b_lo: the smallest input gain b = M_ii⁻¹ of the joint (the arm's range over reachable poses)"),
              (sp.Ge(X.D, S.tau_max * (1 - X.b_lo)), "theorem", "D̄ ≥ τ_max(1 − b_lo) and D̄ ≥ 0 (definition of D̄)"))
    e_hyps = ((sp.Le(S.eta ** 2, X.eta_bar ** 2), "assumed", "|η| ≤ η̄ along the trajectory (Theorem 1′'s hypothesis)"),)
    kept = [st for st in proof_steps(model) if st.id not in ("59b", "59d")]
    new = [
        Step("1p.b", "Theorem 1′", "the input-gain term: the law's τ opposes s2, sat keeps its sign",
             model.fix_tau((S.b - 1) * S.s2 * model.law.sat(S.tau)), X.D * sp.Abs(S.s2), "smt", hypotheses=b_hyps),
        Step("1p.b.young", "Theorem 1′", "Lemma 5 on D̄|s2| (a quarter of s c_min s2⁴)", X.D * sp.Abs(S.s2),
             b_young.instance()[1], "lemma", lemma=b_young),
        Step("1p.eta", "Theorem 1′", "the cross term under |η| ≤ η̄", S.e1 * S.eta, X.eta_bar * sp.Abs(S.e1), "smt",
             hypotheses=e_hyps),
        Step("1p.eta.young", "Theorem 1′", "Lemma 5 on η̄|e1| (a quarter of s c_min e1⁴)", X.eta_bar * sp.Abs(S.e1),
             e_young.instance()[1], "lemma", lemma=e_young),
        Step("59b'", "(59′)", "decay of e1, cubic term, after Lemma 5's share: needs β′ ≤ 2c1 − c_min",
             -s * S.c1 / 2 * S.e1 ** 4 + quarter * s * S.c_min * S.e1 ** 4, -s * C.beta * V1 ** 2, "smt"),
        Step("59d'", "(59′)", "decay of s2, cubic term, after Lemma 5's share: needs β′ ≤ 2c2 − c_min",
             -s * S.c2 / 2 * S.s2 ** 4 + quarter * s * S.c_min * S.s2 ** 4, -s * C.beta * V2 ** 2, "smt"),
    ]
    return kept + new


def theorem1p_twins(model, X):
    """One mutated twin per new step; each must be refuted (the step's check has teeth).

    Parameters
    ----------
    model : ClosedLoopModel
    X : T1pSymbols

    Returns
    -------
    list of tuple
        ``(step id, twin Step, what was mutated)``.
    """
    steps = {st.id: st for st in theorem1p_steps(model, X)}
    S = model.sym
    s = S.s
    half = sp.Rational(1, 2)
    out = []
    st = steps["1p.b"]
    flipped = model.fix_tau((S.b - 1) * S.s2 * model.law.sat(-S.tau))
    out.append(("1p.b", replace(st, lhs=flipped, method="smt"),
                "the torque's sign flipped: sat(−τ), a torque that does not oppose s2"))
    st = steps["1p.eta"]
    out.append(("1p.eta", replace(st, rhs=half * st.rhs, method="smt"), "η̄ halved"))
    for key, x in (("1p.b.young", S.s2), ("1p.eta.young", S.e1)):
        st = steps[key]
        constant = st.rhs.xreplace({x: 0})
        out.append((key, replace(st, rhs=st.rhs - constant / 3, lemma=None, method="smt"),
                    "Lemma 5's constant 3/4 replaced by 1/2"))
    for key, x in (("59b'", S.e1), ("59d'", S.s2)):
        st = steps[key]
        out.append((key, replace(st, lhs=st.lhs + sp.Rational(1, 4) * s * S.c_min * x ** 4),
                    "Lemma 5's share of the cubic decay doubled (c_min/2 instead of c_min/4)"))
    return out


def chain_residual_1p(model, X, steps):
    """``N = V̇_actual − rhs(62′) − Σ (L_i − R_i)`` with ``V̇_actual = V̇_proof + e1η + (b − 1)s2 sat(τ)``.

    Parameters
    ----------
    model : ClosedLoopModel
    X : T1pSymbols
    steps : list of Step

    Returns
    -------
    sympy.Expr
    """
    S = model.sym
    actual = model.Vdot_proof + S.e1 * S.eta + (S.b - 1) * S.s2 * model.law.sat(S.tau)
    start = model.fix_tau(actual).xreplace({S.F: S.w + S.Delta})
    return start - model.rhs_62 - sp.Add(*[st.lhs - st.rhs for st in steps])


def gap_form_obligation(model, setting):
    """``V̇ − V̇_proof = e1η + (b − 1) s2 sat(τ)`` once ``ς = sat(τ) − g(τ)`` is substituted (identity).

    Parameters
    ----------
    model : ClosedLoopModel
    setting : ProofSetting

    Returns
    -------
    Obligation
    """
    start = time.perf_counter()
    S, L = model.sym, model.law
    target = S.e1 * S.eta + (S.b - 1) * S.s2 * L.sat(S.tau)
    gap = model.gap.xreplace({S.varsigma: L.sat(S.tau) - L.g(S.tau)})
    ok = identically_zero(sp.expand(gap - target))
    return Obligation(
        id="1p.gap_form", equation="(38)-(42)", kind="identity", method="identity",
        verdict="proved" if ok else "unknown", statement=f"Vdot - Vdot_proof = {plain(target)}",
        latex=r"\dot V - \dot V_{proof} = " + sp.latex(target),
        assumptions=["ς = sat(τ) − g(τ) (its definition)"], seconds=time.perf_counter() - start,
        joints=list(setting.joints),
        detail=("the gap terms sympy found add up to e1·η + (b − 1)·s2·sat(τ) (sympy, exact sign case split)"
                if ok else "the gap terms do not reduce to e1·η + (b − 1)·s2·sat(τ)"))


def _discharge_b(step, setting, model, options, X):
    """Step ``1p.b`` in three small parts (each a tiny query, so that z3 and cvc5 both decide it).

    1. identity: ``s2·τ = −ϑ tanh(ϑ/l2)`` at ``ϑ = s2 ξ̄2`` (the law's (36), sympy);
    2. solver: ``ϑ tanh(ϑ/l2) ≥ 0`` for every real ϑ — hence ``s2·τ ≤ 0`` whatever the sign of ξ̄2;
    3. solver, for an arbitrary torque t: ``s2·t ≤ 0, b ≥ b_lo, D̄ ≥ τ_max(1 − b_lo)
       ⇒ (b − 1) s2 sat(t) ≤ D̄|s2|``; instantiated at t = τ (36) by 1. and 2.
    """
    start = time.perf_counter()
    S, L = model.sym, model.law
    theta = sp.Symbol(r"\vartheta", real=True)
    t_ = sp.Symbol("t", real=True)
    xi2_bar = L.xi2_bar(S.s2, model.sigma_hat, S.psi2, S.eta)
    parts, crosses, solver = [], [], None
    ok = identically_zero(sp.expand(S.s2 * model.tau - (-theta * sp.tanh(theta / S.l2)).xreplace({theta: S.s2 * xi2_bar})))
    parts.append(("s2·τ = −ϑ tanh(ϑ/l2) at ϑ = s2 ξ̄2", "proved" if ok else "unknown", "identity"))
    hyps = [setting.fix(h) for h in setting.hypotheses]
    res = prove_relation(sp.Ge(theta * sp.tanh(theta / setting.fix(S.l2)), 0, evaluate=False), [], options,
                         identity_first=False)
    parts.append(("ϑ tanh(ϑ/l2) ≥ 0", res["verdict"], res["method"]))
    crosses.append(res["cross_check"])
    solver = res["solver"]
    step_hyps = [setting.fix(h) for h, _, _ in step.hypotheses]
    goal = sp.Le(setting.fix((S.b - 1) * S.s2 * L.sat(t_)), setting.fix(X.D * sp.Abs(S.s2)), evaluate=False)
    res = prove_relation(goal, hyps + step_hyps + [sp.Le(S.s2 * t_, 0)], options, identity_first=False)
    parts.append(("s2·t ≤ 0 ⇒ (b − 1) s2 sat(t) ≤ D̄|s2| for every torque t", res["verdict"], res["method"]))
    crosses.append(res["cross_check"])
    verdict = combine_verdicts(v for _, v, _ in parts)
    cross = None
    crosses = [c for c in crosses if c]
    if crosses:
        agrees = all(c["agrees"] for c in crosses)
        cross = {"solver": crosses[0]["solver"], "verdict": verdict if agrees else "unknown",
                 "seconds": round(sum(c["seconds"] for c in crosses), 4), "agrees": agrees,
                 "contradicts": any(c["contradicts"] for c in crosses),
                 "detail": f"{sum(c['agrees'] for c in crosses)} of {len(crosses)} solver sub-check(s) agree"}
        if any(c["contradicts"] for c in crosses):
            verdict = "unknown"
    return Obligation(id=step.id, equation=step.equation, kind="step", method="smt", verdict=verdict,
                      statement=statement_text(step.lhs, step.rhs, [h for h, _, _ in step.hypotheses]),
                      latex=sp.latex(step.lhs) + r" \le " + sp.latex(step.rhs), solver=solver,
                      seconds=time.perf_counter() - start, cross_check=cross, joints=list(setting.joints),
                      assumptions=[text for _, _, text in step.hypotheses],
                      detail=f"{step.title}: " + "; ".join(f"{a} [{m}: {v}]" for a, v, m in parts)
                      + "; the last for every t, hence at t = τ (36)")


def _teeth(step_id, twin, what, setting, model, options, X):
    """The obligation "the twin is refuted" (proved when z3 refutes it with a replayed counterexample).

    The twin is searched first in the slice ``σ̃ = σ = ‖Ψ‖² = 0`` (and ``η = 0`` for
    ``1p.b``; in the general mode, the parameters at the witness point), then everywhere.
    """
    S = model.sym
    L, R = setting.fix(twin.lhs), setting.fix(twin.rhs)
    hyps = [setting.fix(h) for h in list(setting.hypotheses) + [h for h, _, _ in twin.hypotheses]]
    pins = {S.sigma_tilde: 0, S.sigma: 0, S.psi2: 0}
    if step_id == "1p.b":
        pins[S.eta] = 0
    free = (L - R).free_symbols | set().union(*[h.free_symbols for h in hyps])
    slice_ = {k: v for k, v in {**setting.witness, **pins}.items() if k in free and v is not None}
    res = prove_relation(sp.Le(L, R, evaluate=False), hyps, options, identity_first=False, slices=[slice_])
    if res["verdict"] == "refuted":
        verdict, detail = "proved", f"the twin ({what}) is refuted: {res['detail']}"
    elif res["verdict"] == "proved":
        verdict, detail = "refuted", f"the twin ({what}) is proved too: the step's check has no teeth"
    else:
        verdict, detail = "unknown", f"the twin ({what}) was neither refuted nor proved: {res['detail']}"
    return Obligation(id=f"1p.teeth.{step_id}", equation=twin.equation, kind="teeth", method="smt",
                      verdict=verdict, statement=statement_text(twin.lhs, twin.rhs), latex=sp.latex(twin.lhs)
                      + r" \le " + sp.latex(twin.rhs), counterexample=res["counterexample"], solver=res["solver"],
                      seconds=res["seconds"], cross_check=res["cross_check"], joints=list(setting.joints),
                      assumptions=[text for _, _, text in twin.hypotheses], detail=detail)


def family_obligation(model, setting, options):
    """No (62)-form inequality with V (38) holds for the unchanged law: a counterexample family, proved.

    For every ``α′, β′ ≥ 0`` and ``Λ′ ≥ 0`` and every state with ``s2 = 0``,
    ``σ̃ = 0``, ``e1 > 0`` and ``e1·η > Λ′ + e1|ξ̄1(e1)|`` (any b, any unknowns):
    ``V̇ > −s(α′V^{3/4} + β′V²) + Λ′``. There τ = 0, so V̇ = e1ξ1 + e1η, and
    ``e1ξ1 ≥ −e1|ξ̄1|`` (|tanh| < 1).

    Parameters
    ----------
    model : ClosedLoopModel
    setting : ProofSetting
    options : pptnc_proof.theory.proof.check.Options

    Returns
    -------
    Obligation
    """
    S, L = model.sym, model.law
    a_, b_, lam_ = (sp.Symbol("alpha'", nonnegative=True), sp.Symbol("beta'", nonnegative=True),
                    sp.Symbol("Lambda'", nonnegative=True))
    at = {S.s2: 0, S.sigma_tilde: 0}
    vdot = model.fix_tau(model.Vdot_proof + model.gap).xreplace({S.F: S.w + S.Delta}).xreplace(at)
    V = model.lyapunov.V.xreplace(at)
    rhs = -S.s * (a_ * V ** sp.Rational(3, 4) + b_ * V ** 2) + lam_
    hyps = [sp.Gt(S.e1, 0), sp.Gt(S.e1 * S.eta, lam_ + S.e1 * sp.Abs(L.xi1_bar(S.e1)))]
    goal = sp.Gt(setting.fix(vdot), setting.fix(rhs), evaluate=False)
    fixed = [setting.fix(h) for h in hyps] + list(setting.hypotheses)
    res = prove_relation(goal, fixed, options, identity_first=False)
    return Obligation(
        id="1p.e1*eta.family", equation="(62) with V (38)", kind="gap", method=res["method"], verdict=res["verdict"],
        statement=statement_text(sp.Symbol("Vdot"), rhs, [sp.Eq(S.s2, 0), sp.Eq(S.sigma_tilde, 0)] + hyps,
                                 relation=">"),
        latex=r"\dot V > " + sp.latex(rhs), solver=res["solver"], seconds=res["seconds"],
        counterexample=res["counterexample"], cross_check=res["cross_check"], joints=list(setting.joints),
        assumptions=["every α′, β′ ≥ 0, Λ′ ≥ 0; any b > 0, any σ, P, w, Δ, d, ς", "τ = the law's torque (36)"],
        detail=("for the unchanged law, every inequality V̇ ≤ −s(α′V^{3/4} + β′V²) + Λ′ with V (38) fails on the "
                "whole family s2 = 0, σ̃ = 0, e1 > 0, e1·η > Λ′ + e1|ξ̄1(e1)| (there τ = 0 and V̇ = e1ξ1 + e1η "
                "grows without bound in η): the e1·η gap closes only with a bound |η| ≤ η̄ — "
                + res["detail"]))


def theorem1p_obligations(setting, options, law=None, constants=None, nonsingular=False, teeth=True):
    """Every obligation of Theorem 1′ for one setting (after Theorem 1's derivative and assumptions).

    Parameters
    ----------
    setting : ProofSetting
        As for Theorem 1; :func:`setting_1p` is applied here.
    options : pptnc_proof.theory.proof.check.Options
    law : PPTNCLaw, optional
    constants : ProofConstants, optional
        Theorem 1′'s constants (replace one to make a mutant).
    nonsingular : bool, optional
    teeth : bool, optional
        Also refute each new step's twin.

    Returns
    -------
    tuple
        ``(model, setting′, list of Obligation)``: the gap form, the steps, the chain, (62′),
        the teeth, the e1·η family and Lemma 2's hypotheses at (62′).
    """
    model, X = theorem1p_model(setting.eta_drive, nonsingular or setting.nonsingular, law=law,
                               constants=constants)
    setting = setting_1p(setting, model.sym, X)
    S, C = model.sym, model.constants
    if setting.mode == "general":
        setting = replace(setting, hypotheses=tuple(setting.hypotheses)
                          + (sp.Ge(X.D, S.tau_max * (1 - X.b_lo)),))
    out = [gap_form_obligation(model, setting)]
    steps = theorem1p_steps(model, X)
    step_obs = []
    for st in steps:
        if st.id == "1p.b":
            ob = _discharge_b(st, setting, model, options, X)
        else:
            ob = discharge(st, setting, model, options, ob_id=f"1p.step.{st.id}" if not st.id.startswith("1p") else st.id)
        step_obs.append(ob)
    out += step_obs
    start = time.perf_counter()
    N = sp.expand(setting.fix(chain_residual_1p(model, X, steps)))
    zero = identically_zero(N)
    if zero:
        chain = Obligation(id="1p.chain", equation="(62′) chain", kind="chain", method="identity", verdict="proved",
                           statement="V̇_actual − rhs(62′) − Σ_steps (lhs − rhs) = 0",
                           latex=r"\dot V - \mathrm{rhs}(62') - \sum_i (L_i - R_i) = 0",
                           assumptions=[f"α, β′, Λ2′ from {C.source}"], seconds=time.perf_counter() - start,
                           joints=list(setting.joints),
                           detail="the right-hand sides add up to (62′) exactly for the actual loop (input gain b, "
                                  "e1·η kept): N ≡ 0 (sympy, exact sign case split)")
    else:
        hyps = relevant([setting.fix(h) for h, _, _ in model.state_hypotheses()] + list(setting.hypotheses), [N])
        res = prove_relation(sp.Le(N, 0, evaluate=False), hyps, options, identity_first=False)
        chain = Obligation(id="1p.chain", equation="(62′) chain", kind="chain", method="smt", verdict=res["verdict"],
                           statement="V̇_actual − rhs(62′) − Σ_steps (lhs − rhs) = N, and N ≤ 0",
                           latex=r"N \le 0", assumptions=[f"α, β′, Λ2′ from {C.source}"],
                           seconds=time.perf_counter() - start, counterexample=res["counterexample"],
                           solver=res["solver"], cross_check=res["cross_check"], joints=list(setting.joints),
                           detail=f"chain residual N = {_shown(N)}: {res['detail']}")
    out.append(chain)
    parts = [out[0]] + step_obs + [chain]
    verdict = combine_verdicts(ob.verdict for ob in parts)
    failing = [f"{ob.equation} [{ob.id}] {ob.verdict}" for ob in parts if ob.verdict != "proved"]
    out.append(Obligation(
        id="1p.62", equation="(62′) actual loop", kind="conclusion", method="chain", verdict=verdict,
        statement=f"b >= b_lo, |eta| <= eta_bar  =>  Vdot <= {plain(model.rhs_62)}",
        latex=r"\dot V \le " + sp.latex(model.rhs_62),
        assumptions=sorted({a for ob in parts for a in ob.assumptions}), joints=list(setting.joints),
        detail=("(62′) holds for every state of the actual closed loop (input gain b ≥ b_lo, e1·η kept, "
                "|η| ≤ η̄): V̇ − rhs(62′) = Σ (lhs − rhs) with every step proved and N ≡ 0"
                if verdict == "proved" else "(62′) is not established: " + "; ".join(failing))))
    if teeth:
        for step_id, twin, what in theorem1p_twins(model, X):
            out.append(_teeth(step_id, twin, what, setting, model, options, X))
    out.append(family_obligation(model, setting, options))
    goals = [sp.Gt(setting.fix(C.alpha), 0, evaluate=False), sp.Gt(setting.fix(C.beta), 0, evaluate=False)]
    goals += [sp.Ge(setting.fix(term), 0, evaluate=False) for term in sp.Add.make_args(sp.expand(C.Lambda2))]
    results = [prove_relation(g, list(setting.hypotheses), options, identity_first=False) for g in goals]
    crosses = [r["cross_check"] for r in results if r["cross_check"]]
    res = {"verdict": combine_verdicts(r["verdict"] for r in results), "solver": results[0]["solver"],
           "seconds": sum(r["seconds"] for r in results),
           "counterexample": next((r["counterexample"] for r in results if r["verdict"] == "refuted"), None),
           "cross_check": None if not crosses else {
               "solver": crosses[0]["solver"], "agrees": all(c["agrees"] for c in crosses),
               "contradicts": any(c["contradicts"] for c in crosses),
               "verdict": "proved" if all(c["verdict"] == "proved" for c in crosses) else "unknown",
               "seconds": round(sum(c["seconds"] for c in crosses), 4),
               "detail": f"{sum(c['agrees'] for c in crosses)} of {len(crosses)} solver sub-check(s) agree"},
           "detail": f"α > 0, β′ > 0 and each of the {len(goals) - 2} terms of Λ2′ ≥ 0, one query each: "
                     + ", ".join(r["verdict"] for r in results)}
    out.append(Obligation(
        id="1p.lemma2", equation="Lemma 2 at (62′)", kind="conclusion", method="smt", verdict=res["verdict"],
        statement="alpha > 0, beta'/3 > 0, Lambda2' >= 0 (p = 3/4 in (0, 1), q = 2 > 1)",
        latex=r"\alpha > 0,\ \beta'/3 > 0,\ \Lambda_2' \ge 0", solver=res["solver"], seconds=res["seconds"],
        counterexample=res["counterexample"], cross_check=res["cross_check"], joints=list(setting.joints),
        assumptions=["(62′) as proved above", "0 < φ < 1 (checked by `pptnc check`)"],
        detail=("Lemma 2 (verified by `pptnc lemmas`) applies to (62′) with ᾱ = α, β̄ = β′/3, p = 3/4, q = 2, "
                "η = Λ2′: the residual set (7) is reached within T_c*gamma_req'/gamma: " + res["detail"])))
    return model, setting, out
