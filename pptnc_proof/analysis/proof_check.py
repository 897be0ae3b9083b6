"""``pptnc prove`` for a scenario: its numbers, its arm's input gain, and the proof checker of the theory stage.

The proof checker (:mod:`pptnc_proof.theory.proof`) knows no arms. This
module, one stage above the dynamics, supplies what a scenario adds:

* the controller's numbers per joint — the gains and ``τ_max`` (grouped:
  joints with the same ones share one proof), ``s = γ/T_c`` from
  :func:`pptnc_proof.theory.theorem.theorem_constants`, ``k_min``,
  ``c_min``, and the largest ``d̄_i`` and ``Δ̄_i`` over every joint (as Λ1
  takes them);
* the range of the input gain ``b = M_ii(q)⁻¹`` of (24) from
  :func:`pptnc_proof.dynamics.arms.analysis.input_gain_range` — the same
  poses and numbers ``pptnc check`` prints (every arm after a load event
  included); sampled evidence, exact for the closed-form two-link arm;
* Theorem 1's guaranteed settling time for the conclusion.

:func:`proof_verdicts` gives the audit the general-mode verdict of each
proof step (the proof from the result cache): a step proved for every parameter
satisfying Theorem 1's hypotheses holds for every scenario that satisfies them.
"""

import time
from dataclasses import dataclass, field, replace

import numpy as np

from pptnc_proof.output import cached_json

__all__ = ["ScenarioProof", "scenario_input_gain", "scenario_settings", "prove_scenario", "prove_general",
           "proof_verdicts", "prover_versions", "cached_scenario_proof", "label_verdicts"]



@dataclass
class ScenarioProof:
    """The proof reports of one scenario (one per group of joints with equal gains) or of the general mode.

    Attributes
    ----------
    name : str
    mode : {"scenario", "general"}
    reports : list of pptnc_proof.theory.proof.ProofReport
    seconds : float
    b_range : list or None
        Per joint ``[min, max]`` of ``M_ii⁻¹`` (:func:`scenario_input_gain`).
    b_sampling : str
        How ``b_range`` was obtained (:meth:`InputGainRange.sampling`), ``""`` without an arm.
    notes : list of str
    """

    name: str
    mode: str
    reports: list
    seconds: float
    b_range: list | None = None
    notes: list = field(default_factory=list)
    b_sampling: str = ""

    @property
    def obligations(self):
        """Every obligation of every group, in order."""
        return [ob for report in self.reports for ob in report.obligations]

    @property
    def exit_code(self):
        """0 when every obligation is proved or assumed, else 1."""
        return max((report.exit_code for report in self.reports), default=1)

    @property
    def verdict(self):
        """The conclusion in words (per group when the groups differ)."""
        texts = [report.verdict for report in self.reports]
        if len(set(texts)) == 1:
            return texts[0]
        return " ".join(f"[joints {', '.join(map(str, r.setting.joints))}] {r.verdict}" for r in self.reports)

    def counts(self):
        """Number of obligations per verdict, over all groups.

        Returns
        -------
        dict of str to int
        """
        out = {"proved": 0, "refuted": 0, "unknown": 0, "assumed": 0}
        for report in self.reports:
            for key, value in report.counts().items():
                out[key] += value
        return out

    def to_json(self):
        """The JSON object of ``pptnc prove --json``.

        Returns
        -------
        dict
        """
        from pptnc_proof.theory.proof import PROVED_MEANS

        first = self.reports[0]
        return {
            "scenario": self.name, "theorem": first.theorem, "mode": self.mode, "proved_means": PROVED_MEANS, "verdict": self.verdict,
            "exit_code": self.exit_code, "counts": self.counts(), "seconds": round(self.seconds, 3),
            "b_range": self.b_range, "b_sampling": self.b_sampling, "eta_drive": first.setting.eta_drive, "options": first.options,
            "constants_source": first.constants_source, "conclusion": first.conclusion, "lemmas": first.lemmas,
            "derivative": {"Vdot_latex": first.Vdot_latex, "Vdot_proof_latex": first.Vdot_proof_latex,
                           "gap_terms": first.gap_terms},
            "groups": [{"label": r.setting.label, "joints": list(r.setting.joints), "verdict": r.verdict,
                        "counts": r.counts(), "seconds": round(r.seconds, 3)} for r in self.reports],
            "notes": list(self.notes),
            "obligations": [ob.as_dict() for ob in self.obligations],
        }


def scenario_input_gain(scenario, samples=1000, seed=0):
    """The input gain ``b_i = M_ii(q)⁻¹`` of (24) of a scenario's arm and of its arm after each load event.

    Sai, Xu & Zhang 2023, eq. (24) [text]; the range of
    :func:`pptnc_proof.dynamics.arms.analysis.input_gain_range` (the one
    ``pptnc check`` prints too).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    samples : int, optional
    seed : int, optional

    Returns
    -------
    pptnc_proof.dynamics.arms.analysis.InputGainRange
    """
    from pptnc_proof.dynamics.arms.analysis import input_gain_range
    from pptnc_proof.dynamics.plant import build_plant

    arm, events = build_plant(scenario)
    return input_gain_range([arm] + [later for _, later in events], samples, seed)


def scenario_settings(scenario, samples=1000, seed=0):
    """One :class:`~pptnc_proof.theory.proof.ProofSetting` per group of joints with equal gains.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    samples, seed : int, optional
        Poses for :func:`scenario_input_gain`.

    Returns
    -------
    tuple
        ``(settings, b_range, notes, b_sampling)``.
    """
    from pptnc_proof.dynamics.plant import scenario_bounds
    from pptnc_proof.input.params import per_joint
    from pptnc_proof.theory.proof import ProofSetting, ProofSymbols
    from pptnc_proof.theory.theorem import input_gain_deficit, theorem_constants

    c = scenario.controller
    consts = theorem_constants(c)
    bounds = scenario_bounds(scenario)
    n = len(bounds["tau_max"]) if bounds["tau_max"] is not None else max(len(c.k1), len(c.k2))
    gains = {key: per_joint(getattr(c, key), n) for key in ("k1", "k2", "c1", "c2")}
    tau_max = list(bounds["tau_max"]) if bounds["tau_max"] is not None else [None] * n
    d_bar = per_joint(bounds["d_bar"], n) if bounds["d_bar"] else [0.0] * n
    notes = []
    sampling = ""
    try:
        gain = scenario_input_gain(scenario, samples, seed)
    except Exception as error:  # noqa: BLE001 - no arm: the verdict then names no range
        b_range = None
        notes.append(f"input gain range not computed ({type(error).__name__}: {error})")
    else:
        b_range, sampling = np.column_stack([gain.lower, gain.upper]), gain.sampling()
        notes.append(f"input gain b = M_ii^-1 ({gain.ranges()}) {sampling}")
    groups = {}
    for i in range(n):
        key = tuple(float(gains[g][i]) for g in ("k1", "k2", "c1", "c2")) + (tau_max[i],)
        groups.setdefault(key, []).append(i)
    # Λ1 takes the largest Δ̄_i and d̄_i over the joints (Theorem 1's multi-joint convention): so do the steps
    d_max = float(max(d_bar)) if len(d_bar) else 0.0
    tau_all = [t for t in tau_max if t is not None]
    sym = ProofSymbols.make()
    settings = []
    for key, joints in groups.items():
        k1, k2, c1, c2, tmax = key
        numbers = {"s": consts.s, "k1": k1, "k2": k2, "c1": c1, "c2": c2, "l1": c.l1, "l2": c.l2, "a": c.a,
                   "lam": c.lam, "r1": c.r1, "r2": c.r2, "rho": c.rho, "k_min": consts.k_min, "c_min": consts.c_min,
                   "nodes": scenario.network.nodes, "s0": c.s0, "d_bar": d_max,
                   "Tc": c.Tc, "gamma": consts.gamma, "gamma_required": consts.gamma_required,
                   "guaranteed_settling_time": consts.guaranteed_settling_time}
        if tmax is not None:
            numbers["tau_max"] = float(tmax)
            numbers["Delta_bar_tau_max"] = float(max(tau_all))
        rng = None
        if b_range is not None:
            rng = (float(b_range[joints, 0].min()), float(b_range[joints, 1].max()))
            numbers["b_lo"] = rng[0]  # Theorem 1′: the smallest input gain of these joints
            if tau_all and len(tau_all) == n:
                numbers["D_bar"] = input_gain_deficit(tau_all, b_range[:, 0])  # largest over every joint
                numbers["guaranteed_settling_time_1p"] = _settling_1p(c, consts, tau_all, b_range[:, 0])
        label = f"{scenario.name}, joint{'s' if len(joints) > 1 else ''} {', '.join(str(j + 1) for j in joints)}"
        settings.append(ProofSetting.scenario(sym, label, numbers, eta_drive=c.eta_drive, b_range=rng,
                                              joints=tuple(j + 1 for j in joints), b_sampling=sampling))
    return settings, (b_range.tolist() if b_range is not None else None), notes, sampling


def _settling_1p(controller, consts, tau_max, b_lo):
    """Theorem 1′'s settling bound T_c″ (None when its constants cannot be computed)."""
    from pptnc_proof.errors import ConditionViolation
    from pptnc_proof.theory.theorem import theorem1p_constants

    try:
        return theorem1p_constants(consts, controller, tau_max, b_lo).guaranteed_settling_time
    except ConditionViolation:
        return None


def prove_scenario(scenario, options=None, progress=None, samples=1000, seed=0, theorem="1"):
    """Check the proof of Theorem 1 with a scenario's numbers.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    options : pptnc_proof.theory.proof.Options, optional
    progress : callable, optional
        ``progress(obligation)``.
    samples, seed : int, optional
        Poses for the input gain's range.
    theorem : {"1", "1'"}, optional
        The paper's Theorem 1 or the project's Theorem 1′.

    Returns
    -------
    ScenarioProof
    """
    from pptnc_proof.theory.proof import prove

    start = time.perf_counter()
    settings, b_range, notes, sampling = scenario_settings(scenario, samples, seed)
    if theorem == "1'":
        settings = [replace(s, numbers={k: v for k, v in s.numbers.items() if v is not None}) for s in settings]
    reports = [prove(setting, options=options, progress=progress, theorem=theorem) for setting in settings]
    return ScenarioProof(name=scenario.name, mode="scenario", reports=reports, seconds=time.perf_counter() - start,
                         b_range=b_range, notes=notes, b_sampling=sampling)


def prove_general(eta_drive="g", nonsingular=False, options=None, progress=None, theorem="1"):
    """Check the proof of Theorem 1 for every parameter satisfying its hypotheses.

    Parameters
    ----------
    eta_drive : {"g", "sat"}, optional
    nonsingular : bool, optional
    options : pptnc_proof.theory.proof.Options, optional
    progress : callable, optional
    theorem : {"1", "1'"}, optional

    Returns
    -------
    ScenarioProof
    """
    from pptnc_proof.theory.proof import ProofSetting, ProofSymbols, prove

    start = time.perf_counter()
    setting = ProofSetting.general(ProofSymbols.make(), eta_drive=eta_drive, nonsingular=nonsingular)
    report = prove(setting, options=options, progress=progress, theorem=theorem)
    return ScenarioProof(name="general", mode="general", reports=[report], seconds=time.perf_counter() - start)


def proof_verdicts(keys, eta_drive="g", nonsingular=False):
    """The general-mode proof verdict behind each of the audit's step labels (the proof from the result cache).

    Parameters
    ----------
    keys : mapping of str to tuple of str
        Audit label → the ids of the prover's obligations behind it
        (:data:`pptnc_proof.analysis.audit.steps.AUDIT_KEYS`).
    eta_drive : {"g", "sat"}, optional
    nonsingular : bool, optional

    Returns
    -------
    dict
        Audit label → ``{"verdict", "method", "obligations", "mode"}`` (:func:`label_verdicts`).
    """
    return label_verdicts(keys, _cached_verdicts(eta_drive, nonsingular)[0])


def label_verdicts(keys, obligations):
    """The verdict behind each label: ``proved`` only when every obligation behind it is.

    Parameters
    ----------
    keys : mapping of str to tuple of str
        Label → obligation ids.
    obligations : mapping of str to dict
        Obligation id → ``{"verdict", "method"}`` (:func:`_general_verdicts`).

    Returns
    -------
    dict
        Label → ``{"verdict", "method", "obligations", "mode"}``; labels with no obligation of the proof
        are left out.
    """
    from pptnc_proof.theory.proof.obligation import combine_verdicts

    out = {}
    for label, ids in keys.items():
        obs = [obligations[i] for i in ids if i in obligations]
        if not obs:
            continue
        methods = sorted({ob["method"] for ob in obs})
        out[label] = {"verdict": combine_verdicts(ob["verdict"] for ob in obs), "method": "+".join(methods),
                      "obligations": list(ids), "mode": "general"}
    return out


def _general_verdicts(eta_drive, nonsingular):
    """Every obligation's verdict and method of the general proof run, and whether every one was decided."""
    proof = prove_general(eta_drive, nonsingular)
    verdicts = {ob.id: {"verdict": str(ob.verdict), "method": str(ob.method)} for ob in proof.obligations}
    return verdicts, all(ob.verdict != "unknown" for ob in proof.obligations)


def _cached_verdicts(eta_drive, nonsingular):
    """``(verdicts, reused)``: :func:`_general_verdicts` from the result cache (:func:`pptnc_proof.output.cached_json`).

    The key holds the toolkit's sources, the options and the versions of sympy, z3 and cvc5. Only a run that
    decided every obligation is stored: an ``unknown`` (a solver's time limit under load) is recomputed next
    time rather than reused.
    """
    inputs = {"eta_drive": eta_drive, "nonsingular": bool(nonsingular), **prover_versions()}
    decided = {}

    def compute():
        verdicts, decided["all"] = _general_verdicts(eta_drive, nonsingular)
        return verdicts

    verdicts, reused = cached_json("general-proof", inputs, compute, store=lambda value: decided.get("all", True))
    return verdicts, reused


def prover_versions():
    """The versions of the libraries a proof's verdicts depend on (part of every cached proof's key).

    Returns
    -------
    dict
        ``{"sympy": version, "solvers": ["z3 X.Y.Z", "cvc5 X.Y.Z"]}``.
    """
    import sympy

    from pptnc_proof.theory.proof.solver import solver_version

    return {"sympy": sympy.__version__, "solvers": [solver_version("z3"), solver_version("cvc5")]}


def cached_scenario_proof(scenario, key_inputs):
    """:meth:`ScenarioProof.to_json` of :func:`prove_scenario`, from the result cache when the scenario and the
    code are unchanged (:func:`pptnc_proof.output.cached_json`; a proof with an ``unknown`` is not stored).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    key_inputs : dict
        What identifies the scenario's content besides its parsed values (the digests of the files it reads).

    Returns
    -------
    dict
    """
    inputs = {"scenario": repr(replace(scenario, source=None)), "files": key_inputs, **prover_versions()}
    return cached_json("scenario-proof", inputs, lambda: prove_scenario(scenario).to_json(),
                       store=lambda value: value["counts"]["unknown"] == 0)[0]
