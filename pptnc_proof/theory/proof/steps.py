"""The steps of the proof of Theorem 1, each an inequality ``lhs ≤ rhs`` over the closed loop of one joint.

Sai, Xu & Zhang 2023, proof of Theorem 1, eqs. (43)–(62); the displays are
lost and the steps are the project's reconstruction [recon]
(docs/reconstruction.md, "Theorem 1"). The *left-hand sides of the first
stage are taken from V̇* as the prover derived it — ``e1·ξ1`` and ``s2·τ``
with the law's ξ1 and τ, ``s2·F``, ``s2·d``, ``s2·ς``, and the terms of
``−σ̃σ̂̇/λ`` linear and cubic in σ̂, split by sympy from the law's (30) —
so a change in the law shows up in the step it breaks. The right-hand sides
are the proof's claims, with every lemma constant read from its lemma
object (:mod:`.lemma_use`). Stage two turns the collected terms into the
decay of (62): the per-term bounds that α and β must satisfy ("(59)"), then
Lemma 4 ((60), (61)).

The steps telescope: ``V̇_proof − rhs(62) = Σ (lhs − rhs) + N`` with ``N``
computed by :mod:`.chain` — 0 when every right-hand side is what the next
step consumes and the constants are those of Theorem 1.
"""

from dataclasses import dataclass

import sympy as sp

from pptnc_proof.theory.proof.lemma_use import LemmaUse, kappa, lemma_relation

__all__ = ["Step", "proof_steps", "conclusion_steps", "sigma_hat_parts"]


@dataclass(frozen=True)
class Step:
    """One step ``lhs ≤ rhs`` of the proof.

    Attributes
    ----------
    id : str
        ``"43"``, ``"59a"``, …
    equation : str
        The label shown, e.g. ``"(43)"``.
    title : str
        What the step does.
    lhs, rhs : sympy.Expr
    method : {"identity", "lemma", "smt"}
        How it is to be discharged (the solver is the fallback of the others).
    hypotheses : tuple of (sympy relation, str, str)
        ``(relation, kind, justification)`` the step needs.
    lemma : LemmaUse or None
    audit : str or None
        The key of the audit's pointwise check of the same inequality
        (:func:`pptnc_proof.analysis.audit.steps.pointwise_checks`, which evaluates this object's
        ``lhs`` and ``rhs`` on recorded trajectories).
    """

    id: str
    equation: str
    title: str
    lhs: sp.Expr
    rhs: sp.Expr
    method: str
    hypotheses: tuple = ()
    lemma: LemmaUse | None = None
    audit: str | None = None


def sigma_hat_parts(model):
    """``−σ̃σ̂̇/λ`` of the law split by powers of σ̂: the linear, the cubic and the remaining part.

    Parameters
    ----------
    model : pptnc_proof.theory.proof.model.ClosedLoopModel

    Returns
    -------
    tuple of sympy.Expr
        ``(linear, cubic, rest)`` with ``σ̂ = σ − σ̃`` substituted; their sum is
        ``−σ̃σ̂̇/λ``.
    """
    S = model.sym
    rate = sp.expand(model.law.sigma_hat_dot(S.sigma_hat, S.s2, S.psi2))
    terms = {1: sp.Integer(0), 3: sp.Integer(0)}
    rest = sp.Integer(0)
    for term in sp.Add.make_args(rate):
        power = sp.degree(term, S.sigma_hat) if term.is_polynomial(S.sigma_hat) else None
        if power in terms:
            terms[power] += term
        else:
            rest += term
    back = {S.sigma_hat: model.sigma_hat}
    scale = -S.sigma_tilde / S.lam
    return tuple((scale * part).xreplace(back) for part in (terms[1], terms[3], rest))


def _state_hyp(model, symbol):
    """The state hypotheses of ``model`` that involve ``symbol``."""
    return tuple(h for h in model.state_hypotheses() if symbol in h[0].free_symbols)


def proof_steps(model):
    """Every step of the proof for ``model`` (see the module docstring).

    Parameters
    ----------
    model : pptnc_proof.theory.proof.model.ClosedLoopModel

    Returns
    -------
    list of Step
    """
    S, L, C = model.sym, model.law, model.constants
    s, k = S.s, kappa()
    V1, V2, V3 = model.lyapunov.terms
    V = V1 + V2 + V3
    sh = model.sigma_hat
    linear, cubic, _ = sigma_hat_parts(model)
    m49 = s * S.r1 / S.lam
    m52 = s * S.r2 / S.lam ** 2
    three_quarters = sp.Rational(3, 4)
    b1_const = lemma_relation("POWER_BOUND", p=three_quarters)[1] - sp.Symbol("x", real=True)
    l5 = LemmaUse("LEMMA5", {"iota1": 3, "iota2": 1, "iota3": S.rho ** sp.Rational(4, 3)},
                  {"x": S.sigma_tilde, "y": S.sigma}, 3 * m52,
                  text="Lemma 5 at ι1 = 3, ι2 = 1, ι3 = ρ^{4/3}, x = σ̃, y = σ, scaled by 3 s r2/λ²")
    xi1_bar = L.xi1_bar(S.e1)
    xi2_bar = L.xi2_bar(S.s2, sh, S.psi2, S.eta)
    steps = [
        Step("43", "(43)", "Lemma 3 on the virtual control (26)", S.e1 * L.xi1(S.e1),
             -S.e1 * xi1_bar + k * S.l1, "lemma",
             lemma=LemmaUse("LEMMA3", {}, {"vartheta": S.e1 * xi1_bar, "varsigma": S.l1, "kappa": k},
                            text="Lemma 3 at ϑ = e1·ξ̄1, ς = l1 (κ from Lemma 3), scaled by 1; −|ϑ| ≤ −ϑ"),
             audit="(43)"),
        Step("44", "(44)", "Lemma 3 on the torque law (36)", S.s2 * model.tau,
             -S.s2 * xi2_bar + k * S.l2, "lemma",
             lemma=LemmaUse("LEMMA3", {}, {"vartheta": S.s2 * xi2_bar, "varsigma": S.l2, "kappa": k},
                            text="Lemma 3 at ϑ = s2·ξ̄2, ς = l2 (κ from Lemma 3), scaled by 1; −|ϑ| ≤ −ϑ"),
             audit="(44)"),
        Step("45", "(45)", "Young and Cauchy–Schwarz on s2·F, F = W*ᵀΨ + Δ (29)", S.s2 * (S.w + S.Delta),
             S.s2 ** 2 * S.sigma * S.psi2 / (2 * S.a ** 2) + S.a ** 2 / 2 + S.s2 ** 2 / 2 + S.delta ** 2 / 2,
             "smt", hypotheses=_state_hyp(model, S.w) + _state_hyp(model, S.Delta), audit="(45)"),
        Step("47d", "(47)", "Young on the disturbance term s2·d", S.s2 * S.d, S.s2 ** 2 / 2 + S.d_bar ** 2 / 2,
             "smt", hypotheses=_state_hyp(model, S.d), audit="(47)"),
    ]
    if model.eta_drive == "g":
        steps.append(Step("47s", "(47)", "Young on the saturation gap s2·ς", S.s2 * S.varsigma,
                          S.s2 ** 2 / 2 + S.Delta_bar ** 2 / 2, "smt",
                          hypotheses=_state_hyp(model, S.varsigma), audit="(47) saturation gap"))
    b2_lhs, b2_rhs = lemma_relation("SIGMA_HAT_BOUND")
    steps += [
        Step("49", "(49)", "Bound B2 on the linear leakage term of (30)", linear,
             m49 * b2_rhs.xreplace(_names(b2_rhs, sigmatilde=S.sigma_tilde, sigma=S.sigma)), "lemma",
             lemma=LemmaUse("SIGMA_HAT_BOUND", {}, {"sigmatilde": S.sigma_tilde, "sigma": S.sigma}, m49,
                            text="Bound B2 at σ̃, σ (σ̂ = σ − σ̃), scaled by s r1/λ"),
             audit="(49)"),
        Step("52", "(52)", "expansion of the cubic leakage term of (30), σ̂ = σ − σ̃", cubic,
             m52 * (S.sigma_tilde * S.sigma ** 3 - 3 * S.sigma_tilde ** 2 * S.sigma ** 2
                    + 3 * S.sigma_tilde ** 3 * S.sigma - S.sigma_tilde ** 4), "identity"),
    ]
    b3_lhs, b3_rhs = lemma_relation("CUBIC_SPLIT_BOUND")
    b3 = _names(b3_lhs + b3_rhs, sigmatilde=S.sigma_tilde, sigma=S.sigma)
    steps += [
        Step("53-56", "(53)-(56)", "Bound B3 (completing the square) on σ̃σ³ − 3σ̃²σ²",
             m52 * b3_lhs.xreplace(b3), m52 * b3_rhs.xreplace(b3), "lemma",
             lemma=LemmaUse("CUBIC_SPLIT_BOUND", {}, {"sigmatilde": S.sigma_tilde, "sigma": S.sigma}, m52,
                            text="Bound B3 at σ̃, σ, scaled by s r2/λ²"), audit="(52)-(57) AM-GM"),
        Step("57", "(57)", "Lemma 5 on the cross term 3σ̃³σ", 3 * m52 * S.sigma_tilde ** 3 * S.sigma,
             l5.instance()[1], "lemma", lemma=l5, audit="(52)-(57) Lemma 5"),
        Step("58", "(58)", "Bound B1 at p = 3/4: −r1V3 ≤ −r1V3^{3/4} + r1·¼(¾)³", -s * S.r1 * V3,
             -s * S.r1 * V3 ** three_quarters + s * S.r1 * b1_const, "lemma",
             lemma=LemmaUse("POWER_BOUND", {"p": three_quarters}, {"x": V3}, s * S.r1,
                            text="Bound B1 at p = 3/4, x = V3, scaled by s r1"), audit="(58)"),
        Step("59a", "(59)", "decay of e1, root term: needs α ≤ 2^{3/4} k1", -s * S.k1 * sp.Abs(S.e1) ** sp.Rational(3, 2),
             -s * C.alpha * V1 ** three_quarters, "smt"),
        Step("59b", "(59)", "decay of e1, cubic term: needs β ≤ 2 c1", -s * S.c1 / 2 * S.e1 ** 4,
             -s * C.beta * V1 ** 2, "smt"),
        Step("59c", "(59)", "decay of s2, root term: needs α ≤ 2^{3/4} k2", -s * S.k2 * sp.Abs(S.s2) ** sp.Rational(3, 2),
             -s * C.alpha * V2 ** three_quarters, "smt"),
        Step("59d", "(59)", "decay of s2, cubic term: needs β ≤ 2 c2", -s * S.c2 / 2 * S.s2 ** 4,
             -s * C.beta * V2 ** 2, "smt"),
        Step("59e", "(59)", "decay of σ̃, linear leakage: needs α ≤ r1", -s * S.r1 * V3 ** three_quarters,
             -s * C.alpha * V3 ** three_quarters, "smt"),
        Step("59f", "(59)", "decay of σ̃, cubic leakage: needs β ≤ 4r2 − 9ρ^{4/3}r2 (β takes half of it)",
             -m52 * (1 - sp.Rational(9, 4) * S.rho ** sp.Rational(4, 3)) * S.sigma_tilde ** 4,
             -s * C.beta * V3 ** 2, "smt"),
        Step("59g", "(59)", "Lemma 3's κ(l1 + l2) within Λ1's l1 + l2", k * (S.l1 + S.l2), S.l1 + S.l2, "smt"),
        Step("60", "(60)", "Lemma 4, p = 3/4, over the three terms of V",
             -s * C.alpha * (V1 ** three_quarters + V2 ** three_quarters + V3 ** three_quarters),
             -s * C.alpha * V ** three_quarters, "lemma",
             lemma=LemmaUse("LEMMA4", {"n": 3, "p": three_quarters}, {"xi1": V1, "xi2": V2, "xi3": V3},
                            s * C.alpha, hypotheses=(sp.Ge(V1, 0), sp.Ge(V2, 0), sp.Ge(V3, 0)),
                            text="Lemma 4 at n = 3, p = 3/4, ξ = (V1, V2, V3), scaled by sα"),
             audit="(60)"),
        Step("61", "(61)", "Lemma 4, p = 2, over the three terms of V",
             -s * C.beta * (V1 ** 2 + V2 ** 2 + V3 ** 2), -s * C.beta / 3 * V ** 2, "lemma",
             lemma=LemmaUse("LEMMA4", {"n": 3, "p": 2}, {"xi1": V1, "xi2": V2, "xi3": V3}, s * C.beta,
                            hypotheses=(sp.Ge(V1, 0), sp.Ge(V2, 0), sp.Ge(V3, 0)),
                            text="Lemma 4 at n = 3, p = 2, ξ = (V1, V2, V3), scaled by sβ"),
             audit="(61)"),
    ]
    return steps


def conclusion_steps(model):
    """The conclusion (62) as steps ``V̇ ≤ rhs(62)``: for the proof's model of the loop, and for the loop derived
    from the law.

    Sai, Xu & Zhang 2023, eq. (62) [recon]. The prover reaches the first by the
    chain of :func:`proof_steps` (:mod:`.chain`, obligation ``step.62``) and
    judges the second with the proof's gaps (:mod:`.gaps`, ``step.62.actual``);
    the audit evaluates both on recorded trajectories.

    Parameters
    ----------
    model : pptnc_proof.theory.proof.model.ClosedLoopModel

    Returns
    -------
    list of Step
        ``"62"`` (``V̇_proof``, (38)–(42)) and ``"62.actual"`` (the V̇ derived from the law,
        :attr:`~pptnc_proof.theory.proof.model.ClosedLoopModel.derivation`: ``V̇_proof`` plus the gap terms).
    """
    return [
        Step("62", "(62)", "the conclusion (62) for the proof's model of the loop (b = 1, no e1*eta)",
             model.Vdot_proof, model.rhs_62, "chain", audit="(62) proof model"),
        Step("62.actual", "(62)", "the conclusion (62) for the closed loop derived from the law",
             model.derivation.Vdot, model.rhs_62, "chain", audit="(62)"),
    ]


def _names(expr, **by_name):
    """A substitution from a lemma's own symbols (by name) to the prover's expressions."""
    symbols = {str(x): x for x in sp.sympify(expr).free_symbols}
    return {symbols[name]: value for name, value in by_name.items() if name in symbols}
