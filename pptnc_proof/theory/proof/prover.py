"""The proof of Theorem 1, machine-checked step by step: :func:`prove` and its :class:`ProofReport`.

What "proved" means here: an inequality holds **for every state** (and, in
the general mode, for every parameter satisfying Theorem 1's hypotheses),
for the reconstructed law as :mod:`pptnc_proof.theory.law` defines it and
under the hypotheses and assumptions listed with it. It is not a statement
about simulations, and an assumption (the network's approximation bound,
the disturbance bound) is listed as assumed, never proved.

Order of the obligations:

1. the derivative identity (Obligation 0): V̇ derived from the law equals the
   proof's V̇ plus the gap terms sympy finds;
2. the modelling assumptions (``assumed``);
3. the steps (43)–(61), the chain, and (62) for the proof's model of the loop;
4. the gaps: each term refuted, the weaker bound refuted, the repair proved;
   (38)–(42) and (62) for the actual loop, and their repair; what η ≡ 0 means;
5. Lemma 2's hypotheses at (62), from which the settling bound and the
   residual set follow (Lemma 2 is verified by ``pptnc lemmas``).
"""

import time
from dataclasses import dataclass, field

import sympy as sp

from pptnc_proof import evidence
from pptnc_proof.theory.proof.chain import chain_obligation, conclusion_62
from pptnc_proof.theory.proof.check import Options, discharge, prove_relation
from pptnc_proof.theory.proof.gaps import actual_loop_obligations, eta_invariance, gap_obligations
from pptnc_proof.theory.proof.model import ClosedLoopModel, ProofSetting, ProofSymbols
from pptnc_proof.theory.proof.obligation import Obligation
from pptnc_proof.theory.proof.steps import proof_steps
from pptnc_proof.theory.proof.symbolic import identically_zero, plain

__all__ = ["PROVED_MEANS", "THEOREMS", "ProofReport", "prove", "verify_lemmas", "derivative_obligation",
           "assumed_obligations", "lemma2_obligation", "exit_code"]

#: The theorems ``prove`` checks: the paper's Theorem 1 and the project's Theorem 1′.
THEOREMS = ("1", "1'")

#: The two sentences every output carries.
PROVED_MEANS = ("\"Proved\" means: the inequality holds for every state (and, with --general, for every "
                "parameter satisfying Theorem 1's hypotheses), for the reconstructed law and under the "
                "hypotheses and assumptions listed with it. It is a statement about the mathematics of the "
                "reconstruction, not about simulations; an assumption is reported as assumed, never as proved.")


def derivative_obligation(model, setting):
    """Obligation 0: ``V̇_derived = V̇_proof + Σ gap terms``, the gap terms as sympy found them.

    Parameters
    ----------
    model : pptnc_proof.theory.proof.model.ClosedLoopModel
    setting : pptnc_proof.theory.proof.model.ProofSetting

    Returns
    -------
    Obligation
    """
    start = time.perf_counter()
    terms = model.gap_terms
    residual = model.derivation.Vdot - model.Vdot_proof - sp.Add(*[t.expr for t in terms])
    ok = identically_zero(residual)
    names = " + ".join(t.name for t in terms) or "0"
    return Obligation(
        id="derivative", equation="(38)-(42)", kind="identity", method="identity",
        verdict="proved" if ok else "unknown",
        statement=f"Vdot (derived from V (38) along the loop) = Vdot_proof + {names}",
        latex=r"\dot V = \dot V_{proof} + " + " + ".join(t.latex for t in terms),
        assumptions=["V (38), the law (25)-(37) and the plant (24) as reconstructed",
                     "F = f - ÿ_d - ξ̇1 + e1 (29) with the derivation's own ξ̇1"],
        seconds=time.perf_counter() - start, joints=list(setting.joints), audit_step="(38)-(62) decomposition",
        detail=(f"sympy differentiated V along the closed loop and subtracted the proof's form "
                f"e1(s2 + ξ1) + s2(F − e1 + ς + d + κ_η + τ) − σ̃σ̂̇/λ; the difference is {names} "
                "(computed, not typed in)" + ("" if ok else "; the decomposition did not reduce to 0")))


def assumed_obligations(model, setting):
    """The modelling assumptions, each with where the audit measures it.

    Parameters
    ----------
    model : pptnc_proof.theory.proof.model.ClosedLoopModel
    setting : pptnc_proof.theory.proof.model.ProofSetting

    Returns
    -------
    list of Obligation
    """
    rows = [
        ("assumed.network", "(29), (45)", "|F(Z) - W*^T Psi(Z)| <= delta for Z in Omega_Z (and Z stays in Omega_Z)",
         r"|F - W^{*T}\Psi| \le \delta",
         "no algebra proves it: the audit fits W* and δ on the simulated F(Z) (σ–δ trade-off) and checks (45) "
         "at every sample (audit step (45), constants.delta)", "(45)"),
        ("assumed.disturbance", "(24), (47)", "|d| <= d_bar",
         r"|d| \le \bar d",
         "a property of the environment: the audit compares the recorded d = −M_ii⁻¹τ_d with d̄ "
         "(audit step (47), the note on d_bar)", "(47)"),
    ]
    if model.eta_drive == "g":
        rows.append(("assumed.saturation_gap", "(31)-(33)", "|sat(tau) - g(tau)| <= Delta_bar = tau_max(1 - tanh 1)",
                     r"|\mathrm{sat}(\tau) - g(\tau)| \le \bar\Delta",
                     "a property of the saturation model that this checker does not prove (it is true: x − tanh x "
                     "increases on [0, 1], 1 − tanh x decreases on [1, ∞)); the audit checks it at every sample "
                     "(audit step (47) saturation gap)", "(47) saturation gap"))
    return [Obligation(id=i, equation=eq, statement=st, latex=lx, method="assumed", verdict="assumed",
                       kind="assumed", assumptions=[], detail=dt, joints=list(setting.joints), audit_step=au)
            for i, eq, st, lx, dt, au in rows]


def lemma2_obligation(model, setting, options):
    """Lemma 2's hypotheses at (62): ``ᾱ = α > 0``, ``β̄ = β/3 > 0``, ``η = Λ2 ≥ 0`` (``p = 3/4``, ``q = 2``).

    Parameters
    ----------
    model : pptnc_proof.theory.proof.model.ClosedLoopModel
    setting : pptnc_proof.theory.proof.model.ProofSetting
    options : pptnc_proof.theory.proof.check.Options

    Returns
    -------
    Obligation
    """
    C = model.constants
    goal = sp.And(sp.Gt(setting.fix(C.alpha), 0, evaluate=False), sp.Gt(setting.fix(C.beta), 0, evaluate=False),
                  sp.Ge(setting.fix(C.Lambda2), 0, evaluate=False))
    res = prove_relation(goal, list(setting.hypotheses), options, identity_first=False)
    return Obligation(
        id="lemma2", equation="Lemma 2 at (62)", kind="conclusion", method="smt", verdict=res["verdict"],
        statement="alpha > 0, beta/3 > 0, Lambda2 >= 0 (p = 3/4 in (0, 1), q = 2 > 1)",
        latex=r"\alpha > 0,\ \beta/3 > 0,\ \Lambda_2 \ge 0", solver=res["solver"], seconds=res["seconds"],
        counterexample=res["counterexample"], cross_check=res["cross_check"], joints=list(setting.joints),
        assumptions=["(62) as proved above", "0 < φ < 1 (Theorem 1's hypothesis; checked by `pptnc check`)"],
        detail=("Lemma 2 (verified by `pptnc lemmas`) applies to (62) with ᾱ = α, β̄ = β/3, p = 3/4, q = 2, "
                "η = Λ2: the trajectory reaches the residual set (7) within T_c·γ_required/γ: " + res["detail"]))


def exit_code(obligations):
    """0 when every obligation is proved or assumed, else 1.

    Parameters
    ----------
    obligations : iterable of Obligation

    Returns
    -------
    int
    """
    return evidence.exit_code(ob.verdict for ob in obligations)


@dataclass
class ProofReport:
    """Everything ``pptnc prove`` prints.

    Attributes
    ----------
    setting : ProofSetting
    obligations : list of Obligation
    gap_terms : list of dict
        ``{"name", "latex", "extra_assumption"}`` per term sympy found.
    Vdot_latex, Vdot_proof_latex : str
    constants_source : str
    seconds : float
    verdict : str
        The conclusion in words (see :func:`prove`).
    conclusion : dict
        What follows, under which assumptions.
    options : dict
    lemmas : dict
        The lemmas cited and their verification (:func:`verify_lemmas`).
    """

    setting: ProofSetting
    obligations: list
    gap_terms: list
    Vdot_latex: str
    Vdot_proof_latex: str
    constants_source: str
    seconds: float
    verdict: str
    conclusion: dict = field(default_factory=dict)
    options: dict = field(default_factory=dict)
    lemmas: dict = field(default_factory=dict)
    theorem: str = "1"

    @property
    def exit_code(self):
        """0 when every obligation is proved or assumed, 1 otherwise."""
        return exit_code(self.obligations)

    def counts(self):
        """Number of obligations per verdict.

        Returns
        -------
        dict of str to int
        """
        out = {"proved": 0, "refuted": 0, "unknown": 0, "assumed": 0}
        for ob in self.obligations:
            out[ob.verdict] += 1
        return out

    def by_id(self, ob_id):
        """The obligation with this id (the first, over joint groups).

        Parameters
        ----------
        ob_id : str

        Returns
        -------
        Obligation or None
        """
        return next((ob for ob in self.obligations if ob.id == ob_id), None)

    def to_json(self):
        """The JSON object of ``pptnc prove --json``.

        Returns
        -------
        dict
        """
        return {"theorem": self.theorem, "mode": self.setting.mode, "label": self.setting.label,
                "eta_drive": self.setting.eta_drive,
                "nonsingular": self.setting.nonsingular, "joints": list(self.setting.joints),
                "b_range": list(self.setting.b_range) if self.setting.b_range else None,
                "proved_means": PROVED_MEANS, "verdict": self.verdict, "conclusion": self.conclusion,
                "counts": self.counts(), "exit_code": self.exit_code,
                "derivative": {"Vdot_latex": self.Vdot_latex, "Vdot_proof_latex": self.Vdot_proof_latex,
                               "gap_terms": self.gap_terms},
                "constants_source": self.constants_source, "options": self.options, "lemmas": self.lemmas,
                "seconds": round(self.seconds, 3),
                "obligations": [ob.as_dict() for ob in self.obligations]}


def _verdict_text(setting, obligations, gap_terms, eta_drive):
    """The conclusion in words, with the scenario's numbers."""
    model_62 = next((ob for ob in obligations if ob.id == "step.62"), None)
    repaired = next((ob for ob in obligations if ob.id == "step.62.actual.repaired"), None)
    actual = next((ob for ob in obligations if ob.id == "step.62.actual"), None)
    invariance = next((ob for ob in obligations if ob.id == "gap.eta_invariance"), None)
    failing = [ob for ob in obligations if ob.kind in ("step", "chain", "identity") and ob.verdict != "proved"
               and ob.id not in ("step.62",)]
    if failing or model_62 is None or model_62.verdict != "proved":
        names = ", ".join(f"{ob.equation} [{ob.id}]: {ob.verdict}" for ob in failing) or "(62)"
        return f"The proof of Theorem 1 does not go through: {names}."
    extra = sorted({t["extra_assumption"] for t in gap_terms})
    if repaired is None or repaired.verdict != "proved":
        return "Every step of the proof's model holds, but the repair of the gaps was not established."
    assumption = " and ".join("unit input gain (b = 1)" if a == "b = 1" else "η ≡ 0" for a in extra)
    text = (f"Theorem 1 is proved for plants with {assumption}: every step (43)–(62) holds for all states"
            + (" and all parameters satisfying the hypotheses" if setting.mode == "general" else "")
            + ", given the reconstructed law and the listed assumptions.")
    if invariance is not None and invariance.verdict == "proved":
        if eta_drive == "g":
            text += (" With the paper's drive g(τ) − τ, η stays 0 only while τ = 0, so η ≡ 0 excludes every "
                     "interval in which the controller applies torque (not only the saturated ones).")
        else:
            text += " With the sat drive, η ≡ 0 means the actuator is never saturated."
    if setting.b_range:
        lo, hi = setting.b_range
        where = setting.b_sampling or "over sampled poses"
        uncovered = "every interval with τ ≠ 0" if eta_drive == "g" else "saturated intervals"
        if not lo <= 1 <= hi:
            text += (f" For this arm the proof does not cover b ∈ [{lo:.3g}, {hi:.3g}] (b = M_ii⁻¹ {where}; b ≠ 1 "
                     f"at every one) and {uncovered}.")
        else:
            text += (f" For this arm b = M_ii⁻¹ ranges over [{lo:.3g}, {hi:.3g}] ({where}): the proof covers "
                     f"none of it but the poses where b = 1 exactly, and not {uncovered}.")
    if actual is not None and actual.verdict == "refuted":
        values = ", ".join(f"{k} = {v}" for k, v in list(actual.counterexample["values"].items())
                           if v != "0") if actual.counterexample else ""
        text += f" (62) itself fails for the actual closed loop, e.g. at {values} (replayed exactly)."
    return text


_MODELS = {}


def _default_model(eta_drive, nonsingular):
    """The paper's law's closed-loop model, built once per variant (its derivation is symbolic)."""
    key = (eta_drive, bool(nonsingular))
    if key not in _MODELS:
        _MODELS[key] = ClosedLoopModel(eta_drive=eta_drive, nonsingular=nonsingular)
    return _MODELS[key]


def verify_lemmas():
    """Run the verification of every lemma the steps cite (once per process) and time it.

    Returns
    -------
    dict
        ``{"seconds", "lemmas": {key: {"name", "verified", "obligations"}}}``.
    """
    from pptnc_proof.theory.proof.lemma_use import lemma_status

    start = time.perf_counter()
    out = {}
    for key in ("LEMMA3", "LEMMA4", "LEMMA5", "POWER_BOUND", "SIGMA_HAT_BOUND", "CUBIC_SPLIT_BOUND"):
        ok, name, ids = lemma_status(key)
        out[key] = {"name": name, "verified": ok, "obligations": list(ids)}
    return {"seconds": round(time.perf_counter() - start, 3), "lemmas": out}


def _verdict_text_1p(setting, obligations):
    """Theorem 1′'s conclusion in words, with the scenario's numbers."""
    by_id = {ob.id: ob for ob in obligations}
    main, lemma2 = by_id.get("1p.62"), by_id.get("1p.lemma2")
    family = by_id.get("1p.e1*eta.family")
    teeth = [ob for ob in obligations if ob.kind == "teeth"]
    weak = [ob.id for ob in teeth if ob.verdict != "proved"]
    if main is None or main.verdict != "proved" or lemma2 is None or lemma2.verdict != "proved":
        failing = [f"{ob.equation} [{ob.id}]: {ob.verdict}" for ob in obligations
                   if ob.kind in ("step", "chain", "identity", "conclusion") and ob.verdict != "proved"]
        return "Theorem 1′ is not established: " + (", ".join(failing) or "(62′)") + "."
    where = (" for every parameter satisfying its hypotheses" if setting.mode == "general"
             else f" for {setting.label}")
    numbers = setting.numbers
    gain = "b ≥ b_lo"
    if "b_lo" in numbers:
        gain = f"b ≥ b_lo = {float(numbers['b_lo']):.4g} (D̄ = {float(numbers.get('D_bar', 0.0)):.4g} N·m)"
    text = (f"Theorem 1′ is proved{where}: for the actual closed loop — input gain {gain}, the e1·η term kept, "
            "|η| ≤ η̄ for any η̄ ≥ 0 — V̇ ≤ −(γ/T_c)(αV^{3/4} + (β′/3)V²) + Λ2′ (62′) holds for every state, given "
            "the reconstructed law and the listed assumptions; by Lemma 2 the residual set (7) with Λ2′ is reached "
            "within T_c·γ′_req/γ")
    if "guaranteed_settling_time_1p" in numbers:
        text += f" = {float(numbers['guaranteed_settling_time_1p']):.4g} s (T_c = {float(numbers['Tc']):g} s)"
    text += "."
    if setting.b_range:
        lo, hi = setting.b_range
        text += (f" This arm's b = M_ii⁻¹ ∈ [{lo:.3g}, {hi:.3g}] ({setting.b_sampling or 'over sampled poses'}) "
                 "is covered (b_hi does not enter the bound).")
    if family is not None and family.verdict == "proved":
        text += (" The bound η̄ cannot be dropped: without it no inequality of the form (62) holds with V (38) "
                 "(counterexample family proved); with the paper's drive η ≠ 0 whenever τ ≠ 0, and η̄ = 0 needs "
                 "the sat drive, η(0) = 0 and an actuator that never saturates.")
    if weak:
        text += f" Teeth not shown for: {', '.join(weak)}."
    return text


def _prove_1p(setting, law, constants, options, say, lemma_check, start):
    """Theorem 1′: Obligation 0 and the assumptions as for Theorem 1, then :mod:`.theorem1p`."""
    from pptnc_proof.theory.proof.theorem1p import theorem1p_obligations

    if law is None:
        model = _default_model(setting.eta_drive, setting.nonsingular)
    else:
        model = ClosedLoopModel(law=law, symbols=ProofSymbols.make(law.symbols), eta_drive=setting.eta_drive,
                                nonsingular=setting.nonsingular)
    obligations = []
    for ob in [derivative_obligation(model, setting)] + assumed_obligations(model, setting):
        obligations.append(ob)
        say(ob)
    model_1p, setting_1p, more = theorem1p_obligations(setting, options, law=law, constants=constants)
    for ob in more:
        obligations.append(ob)
        say(ob)
    gap_terms = [{"name": t.name, "latex": t.latex, "extra_assumption": t.assumption_text}
                 for t in model.gap_terms]
    conclusion = {
        "statement": ("V̇ ≤ −(γ/T_c)(αV^{3/4} + (β′/3)V²) + Λ2′ (62′) for the actual loop, hence by Lemma 2 "
                      "(ᾱ = α, β̄ = β′/3, p = 3/4, q = 2, η = Λ2′) the residual set (7) is reached within "
                      "T_c·γ′_req/γ"),
        "holds_for": "the actual loop with input gain b ≥ b_lo and |η| ≤ η̄ (any η̄ ≥ 0)",
        "assumptions": ["|F − W*ᵀΨ| ≤ δ on Ω_Z (assumed)", "|d| ≤ d̄ (assumed)"]
        + (["|sat(τ) − g(τ)| ≤ Δ̄ (assumed)"] if model.eta_drive == "g" else [])
        + ["b ≥ b_lo (the arm's input gain over reachable poses)", "|η(t)| ≤ η̄ along the trajectory",
           "the reconstructed law (25)–(37), V (38), plant (24)"],
        "numbers": {k: v for k, v in setting.numbers.items()
                    if k in ("Tc", "gamma", "b_lo", "D_bar", "guaranteed_settling_time_1p")},
    }
    return ProofReport(setting=setting_1p, obligations=obligations, gap_terms=gap_terms,
                       Vdot_latex=sp.latex(model.Vdot_proof + model.gap), Vdot_proof_latex=sp.latex(model.Vdot_proof),
                       constants_source=model_1p.constants.source, seconds=time.perf_counter() - start,
                       verdict=_verdict_text_1p(setting_1p, obligations), conclusion=conclusion, lemmas=lemma_check,
                       options={"timeout": options.timeout, "cross_check": options.cross_check}, theorem="1'")


def prove(setting, law=None, constants=None, options=None, progress=None, gaps=True, theorem="1"):
    """Check the proof of Theorem 1 step by step (see the module docstring).

    Parameters
    ----------
    setting : ProofSetting
        General mode or a scenario's numbers (one joint's gains).
    law : pptnc_proof.theory.law.PPTNCLaw, optional
        The law to reason about (default the paper's, with the setting's
        drive and variant); a subclass makes a mutant.
    constants : pptnc_proof.theory.proof.model.ProofConstants, optional
        α, β, Λ1, Λ2 (default the theory module's); replace one to make a mutant.
    options : Options, optional
    progress : callable, optional
        ``progress(obligation)`` after each obligation.
    gaps : bool, optional
        Also check the gaps and the actual loop (False: the steps, the chain
        and (62) for the proof's model only — what a mutation test needs).
    theorem : {"1", "1'"}, optional
        The paper's Theorem 1, or the project's Theorem 1′ (input gain b ≥ b_lo,
        |η| ≤ η̄; :mod:`.theorem1p`). For Theorem 1′, ``constants`` are Theorem 1′'s.

    Returns
    -------
    ProofReport
    """
    if theorem not in THEOREMS:
        raise ValueError(f"theorem must be one of {THEOREMS}, got {theorem!r}")
    start = time.perf_counter()
    lemma_check = verify_lemmas()  # first, so that no step's time includes it
    options = options or Options()
    say = progress or (lambda ob: None)
    if theorem == "1'":
        return _prove_1p(setting, law, constants, options, say, lemma_check, start)
    if law is None and constants is None:
        model = _default_model(setting.eta_drive, setting.nonsingular)
    else:
        symbols = ProofSymbols.make(law.symbols if law is not None else None)
        model = ClosedLoopModel(law=law, constants=constants, symbols=symbols, eta_drive=setting.eta_drive,
                                nonsingular=setting.nonsingular)
    obligations = []

    def add(ob):
        obligations.append(ob)
        say(ob)
        return ob

    add(derivative_obligation(model, setting))
    for ob in assumed_obligations(model, setting):
        add(ob)
    steps = proof_steps(model)
    step_obs = [add(discharge(step, setting, model, options)) for step in steps]
    chain = add(chain_obligation(model, steps, setting, options))
    model_62 = add(conclusion_62(model, step_obs, chain, setting))
    if gaps:
        for ob in gap_obligations(model, setting, options):
            add(ob)
        for ob in actual_loop_obligations(model, setting, options, model_62.verdict):
            add(ob)
        add(eta_invariance(model, setting, options))
    add(lemma2_obligation(model, setting, options))
    gap_terms = [{"name": t.name, "latex": t.latex, "extra_assumption": t.assumption_text}
                 for t in model.gap_terms]
    verdict = _verdict_text(setting, obligations, gap_terms, model.eta_drive)
    conclusion = {
        "statement": ("V̇ ≤ −(γ/T_c)(αV^{3/4} + (β/3)V²) + Λ2 (62), hence by Lemma 2 (ᾱ = α, β̄ = β/3, "
                      "p = 3/4, q = 2, η = Λ2) the residual set (7) is reached within T_c·γ_required/γ"),
        "holds_for": "the proof's model of the loop; the actual loop under " + " and ".join(
            sorted({t['extra_assumption'] for t in gap_terms})),
        "assumptions": ["|F − W*ᵀΨ| ≤ δ on Ω_Z (assumed)", "|d| ≤ d̄ (assumed)"]
        + (["|sat(τ) − g(τ)| ≤ Δ̄ (assumed)"] if model.eta_drive == "g" else []) + [
                        "the reconstructed law (25)–(37), V (38), plant (24)"],
        "numbers": {k: v for k, v in setting.numbers.items()
                    if k in ("Tc", "gamma", "gamma_required", "guaranteed_settling_time")},
    }
    return ProofReport(setting=setting, obligations=obligations, gap_terms=gap_terms,
                       Vdot_latex=sp.latex(model.Vdot_proof + model.gap), Vdot_proof_latex=sp.latex(model.Vdot_proof),
                       constants_source=model.constants.source, seconds=time.perf_counter() - start,
                       verdict=verdict, conclusion=conclusion, lemmas=lemma_check,
                       options={"timeout": options.timeout, "cross_check": options.cross_check})
