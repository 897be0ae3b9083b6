"""Level 2 of the verdict ladder: does the proof's argument apply to this plant?

Theorem 1's proof (Sai, Xu & Zhang 2023, (38) to (62); the project's
docs/reconstruction.md, "Theorem 1" and "Gaps and weaknesses") bounds V̇ for a model
of the closed loop that differs from the plant (20) in known places. Where
such a difference is active, the hypotheses can hold and the theorem's bound
still not apply: the proof does not *cover* the plant. Each item below is an
``open`` gap (a witness is given: a pose, a time, a sample), ``closed`` (shown
absent, with the kind of evidence) or ``unknown`` (it could not be excluded).
The level is ``covered`` only when every item is closed; "guaranteed" is
printed only then.

====================  ===========================================================================
code                  gap
====================  ===========================================================================
``input-gain``        the per-joint input gain ``b = M_ii⁻¹`` of (24) differs from 1 at some
                      reachable pose (the terms ``s2(b−1)g(τ)`` and ``s2(b−1)ς`` are outside the
                      proof); poses: :func:`~pptnc_proof.dynamics.arms.analysis.input_gain_range`
                      (the joint box ``[−π, π]^n``, every configuration; the range ``pptnc prove`` uses)
``cross-term``        the term ``e1·η`` of ``V̇1`` is outside the proof; it vanishes only when
                      η ≡ 0, i.e. η driven by ``sat(τ) − τ`` (not ``g(τ) − τ``, nonzero for every
                      τ ≠ 0), η(0) = 0 and an actuator that never saturates
``disturbance-bound`` ``|τ_d,i(t)| ≤ d̄_i`` of (20) fails for the file's own τ_d over the run
``reference-limits``  following the reference needs more than τ_max somewhere in the run: the
                      actuator must saturate there (η ≠ 0, ς ≠ 0)
``theorem-1p``        Theorem 1′ (the project's, docs/reconstruction.md, "Theorem 1"): the input
                      gain is covered for every b ≥ b_lo > 0 (b_lo over the poses of ``input-gain``), and
                      e1·η under ``|η| ≤ η̄`` — η ≡ 0 as above, or ``[bounds] eta_bar`` declared
                      (an assumption, like d̄); closed when, besides, ``disturbance-bound`` is
====================  ===========================================================================

The level is ``covered`` when every item of Theorem 1 is closed, ``covered by
Theorem 1′`` when ``theorem-1p`` is, and ``not covered`` otherwise.
"""

import numpy as np

from pptnc_proof.analysis.checker.report import Finding, Level, number_text
from pptnc_proof.dynamics.arms.analysis import input_gain_range

__all__ = [
    "GAIN_TOLERANCE",
    "COVERED",
    "theorem1p_finding",
    "coverage_findings",
    "coverage_level",
    "initial_torque_ratio",
]

#: ``|b − 1|`` below this counts as unit input gain.
GAIN_TOLERANCE = 1e-9

#: The statuses of a covered plant (where "guaranteed" may be printed), by theorem.
COVERED = ("covered", "covered by Theorem 1′")


def _gap(code, parameter, message, suggestion=""):
    """An open or undecided gap (severity ``gap``)."""
    return Finding(code, parameter, message, suggestion, "gap", "coverage")


def _closed(code, parameter, message):
    """A gap shown absent (severity ``info``)."""
    return Finding(code, parameter, message, "", "info", "coverage")


def initial_torque_ratio(scenario, controller, n, samples=256, seed=0):
    """``max |τ(0)|/τ_max`` of the law over the nominal start and a sample of the ``[initial]`` box.

    The law (25)-(37) [recon] evaluated at t = 0 with the controller's
    initial state; the box is ``q_d(0) ± box_q``, ``q̇_d(0) ± box_dq``.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    controller : pptnc_proof.dynamics.controller.PPTNCController
    n : int
    samples : int, optional
    seed : int, optional

    Returns
    -------
    tuple
        ``(ratio, q0 (n,), dq0 (n,))`` of the worst sampled start.
    """
    from pptnc_proof.analysis.checker.empirical import box_bounds
    from pptnc_proof.input.reference import Reference, ReferenceSample

    lo, hi = box_bounds(scenario, n)
    rng = np.random.default_rng(seed)
    x = lo + (hi - lo) * rng.random((int(samples), 2 * n))
    if scenario.initial.q is not None:
        nominal = np.concatenate([scenario.initial.q, scenario.initial.dq or np.zeros(n)])
        x = np.vstack([nominal[None, :], x])
    start = Reference.from_scenario(scenario, n, exact=False).sample(np.zeros(1))  # no sympy on the check path
    ref = ReferenceSample(*(np.broadcast_to(v, (x.shape[0], n)) for v in (start.q_d, start.dq_d, start.ddq_d)))
    with np.errstate(over="ignore", invalid="ignore"):
        tau, _ = controller.stage_derivative(0.0, x[:, :n], x[:, n:], ref, controller.initial_state(x.shape[0]))
    ratio = np.abs(tau) / controller.tau_max
    ratio = np.where(np.isfinite(ratio), ratio, np.inf)
    k = int(np.argmax(np.max(ratio, axis=1)))
    return float(np.max(ratio[k])), x[k, :n], x[k, n:]


def _input_gain_finding(gain):
    """``input-gain``: b = 1/M_ii against 1 over the poses of :func:`input_gain_range` (computed once)."""
    lo, hi = gain.lower, gain.upper
    off = np.maximum(np.abs(lo - 1), np.abs(hi - 1))
    where = f"b = 1/M_ii {gain.sampling()}"
    if np.all(off <= GAIN_TOLERANCE):
        return _closed("input-gain", "[arm]", f"b = 1 within {GAIN_TOLERANCE:g}: {where}")
    return _gap("input-gain", "[arm]", f"the input gain b = 1/M_ii of (24) is not 1 ({gain.ranges()}; {where}): "
                "the terms s2(b-1)g(tau) and s2(b-1)varsigma of V-dot are outside the proof")


def _cross_term_finding(scenario, controller, n, reference_over):
    """``cross-term``: e1·η in V̇1 (η ≡ 0 needs the sat drive, η(0) = 0 and no saturation)."""
    c = scenario.controller
    if c.eta_drive == "g":
        return _gap("cross-term", "[controller] eta_drive",
                    "eta is driven by g(tau) - tau (34), which is nonzero for every tau != 0, so eta != 0 and the "
                    "cross term e1*eta of V1-dot is outside the proof",
                    "eta_drive = \"sat\" keeps eta = 0 while the actuator is not saturated")
    if c.eta0 != 0:
        return _gap("cross-term", "[controller] eta0", f"eta(0) = {c.eta0:g} != 0, so the cross term e1*eta of "
                    "V1-dot is outside the proof from the start", "eta0 = 0")
    ratio, q0, dq0 = initial_torque_ratio(scenario, controller, n)
    if ratio > 1:
        return _gap("cross-term", "[initial], tau_max",
                    f"the law demands {number_text(ratio, '.3g')} x tau_max at t = 0 from q0 = {_vec(q0)}, dq0 = {_vec(dq0)} "
                    "(sampled in the [initial] box): the actuator saturates, eta != 0, and the cross term e1*eta "
                    "is outside the proof")
    if reference_over is not None:
        return _gap("cross-term", "tau_max, [reference]", "following the reference saturates the actuator "
                    f"({reference_over}), so eta != 0 there and the cross term e1*eta is outside the proof")
    return _gap("cross-term", "tau_max",
                f"no sampled start saturates at t = 0 (largest |tau(0)| = {ratio:.3g} x tau_max), but nothing "
                "bounds tau below tau_max along the run: saturation, hence e1*eta != 0, cannot be excluded")


def _vec(values):
    """A short vector as text."""
    return "(" + ", ".join(f"{v:.3g}" for v in values) + ")"


def _disturbance_finding(scenario, torque):
    """``disturbance-bound``: the file's τ_d against its declared d̄ over the run."""
    from pptnc_proof.analysis.checker.practical import _disturbance_vector

    if not scenario.disturbance.tau_d:
        return _closed("disturbance-bound", "[disturbance]", "no disturbance (tau_d = 0, d_bar = 0)")
    d_bar = _disturbance_vector(scenario, torque.tau_d.shape[1])
    peak = np.max(np.abs(torque.tau_d), axis=0)
    over = peak > d_bar * (1 + 1e-12)
    grid = f"on a grid of {torque.t.size} times at {torque.step:g} s"
    if over.any():
        i = int(np.argmax(peak - d_bar))
        k = int(np.argmax(np.abs(torque.tau_d[:, i])))
        return _gap("disturbance-bound", f"[disturbance] tau_d[{i}], d_bar",
                    f"|tau_d,{i + 1}(t)| reaches {peak[i]:.4g} N m at t = {torque.t[k]:.4g} s > d_bar = "
                    f"{d_bar[i]:g} N m declared by the file ({grid}): the hypothesis |tau_d| <= d_bar of (20) fails",
                    f"declare d_bar >= {peak[i]:.4g} (it enters Lambda1) or reduce tau_d")
    return _closed("disturbance-bound", "[disturbance]", f"|tau_d| <= d_bar = {_vec(d_bar)} N m holds {grid} "
                   "(sampled in time)")


def _reference_limits_finding(torque):
    """``reference-limits``: the torque the reference takes against τ_max over the whole run."""
    k, i = np.unravel_index(int(np.argmax(torque.ratio)), torque.ratio.shape)
    worst = float(torque.ratio[k, i])
    grid = f"on a grid of {torque.t.size} times at {torque.step:g} s"
    if worst > 1:
        return _gap("reference-limits", f"tau_max[{i}], [reference]",
                    f"following the reference takes {number_text(worst, '.3g')} x tau_max on joint {i + 1} at t = "
                    f"{torque.t[k]:.4g} s ({grid}): the actuator must saturate there, outside the proof",
                    "raise tau_max or slow the reference down")
    return _closed("reference-limits", "tau_max, [reference]",
                   f"following the reference takes at most {worst:.3g} x tau_max ({grid}, load events included)")


def theorem1p_finding(scenario, consts, tau_max, gain, cross, disturbance):
    """``theorem-1p``: does Theorem 1′ cover the plant, and its constants (docs/reconstruction.md, "Theorem 1").

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    consts : pptnc_proof.theory.theorem.TheoremConstants
        Theorem 1's constants (Λ2 when σ, δ are known).
    tau_max : sequence of float
        Torque limits per joint.
    gain : pptnc_proof.dynamics.arms.analysis.InputGainRange
        The input gain's range (``b_lo = gain.lower``), with its sampling.
    cross, disturbance : Finding
        The ``cross-term`` and ``disturbance-bound`` items.

    Returns
    -------
    tuple
        ``(Finding, Theorem1pConstants or None)``.
    """
    from pptnc_proof.errors import ConditionViolation
    from pptnc_proof.theory.theorem import theorem1p_constants

    declared = scenario.bounds.eta_bar
    if cross.severity == "info":
        eta_bar, eta_text = 0.0, "eta = 0 along the run (shown above)"
    elif declared is not None:
        eta_bar, eta_text = float(declared), f"|eta| <= eta_bar = {declared:g} as declared in [bounds] (assumed)"
    else:
        eta_bar, eta_text = 0.0, None
    try:
        t1p = theorem1p_constants(consts, scenario.controller, tau_max, gain.lower, eta_bar)
    except ConditionViolation as error:
        return _gap("theorem-1p", "[arm], c1, c2, r2", f"Theorem 1′ does not apply: {error}"), None
    numbers = (f"D_bar = {t1p.input_gain_deficit:.4g} N m, Lambda_b = {number_text(t1p.Lambda_b)}, settling bound "
               f"Tc*gamma'_req/gamma = {t1p.guaranteed_settling_time:.4g} s")
    if t1p.residual_bound_e1 is not None:
        numbers += f", residual set |e1| <= {number_text(t1p.residual_bound_e1)} rad"
    where = f"b = 1/M_ii {gain.ranges()} {gain.sampling()}; b_lo = the smallest, b_hi does not enter"
    if disturbance.severity != "info":
        return _gap("theorem-1p", "[disturbance]", f"Theorem 1′ covers the input gain ({where}) but |tau_d| <= "
                    "d_bar fails (disturbance-bound)"), t1p
    if eta_text is None:
        return _gap("theorem-1p", "[bounds] eta_bar",
                    f"Theorem 1′ covers the input gain ({where}; {numbers}) but the cross term e1*eta only under "
                    "|eta| <= eta_bar, which the law does not bound a priori (the prover shows that no bound of "
                    "the form (62) holds without it)",
                    "declare [bounds] eta_bar (an assumption, adding Lambda_eta = 0.75*(s*c_min)^(-1/3)*"
                    "eta_bar^(4/3) to Λ2′), or use eta_drive = \"sat\" with eta0 = 0 and no saturation"), t1p
    return _closed("theorem-1p", "[arm], [bounds]",
                   f"covered by Theorem 1′, which guarantees for the continuous-time law, under its assumptions, that "
                   f"V reaches its residual set within {t1p.guaranteed_settling_time:.4g} s: {where}; {eta_text}; "
                   f"{numbers}"), t1p


def coverage_findings(scenario, arm, events, controller, torque, samples=1000, seed=0, consts=None, out=None,
                      gain=None):
    """Every coverage item for a scenario with an arm (module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm : pptnc_proof.dynamics.arms.Arm
    events : sequence of (float, Arm)
    controller : pptnc_proof.dynamics.controller.PPTNCController
    torque : pptnc_proof.analysis.checker.practical.ReferenceTorque
    samples : int, optional
        Poses sampled for b (:func:`input_gain_range`).
    seed : int, optional
    consts : pptnc_proof.theory.theorem.TheoremConstants, optional
        Theorem 1's constants: with them, the ``theorem-1p`` item is added.
    out : dict, optional
        Receives ``"input_gain"`` (:meth:`InputGainRange.as_dict`) and ``"theorem_1p"``: Theorem 1′'s
        constants (:meth:`Theorem1pConstants.as_dict`).
    gain : pptnc_proof.dynamics.arms.analysis.InputGainRange, optional
        The input gain's range when already computed; else computed here, once.

    Returns
    -------
    list of Finding
    """
    limits = _reference_limits_finding(torque)
    worst = float(np.max(torque.ratio))
    over = f"up to {number_text(worst, '.3g')} x tau_max" if worst > 1 else None
    cross = _cross_term_finding(scenario, controller, arm.n, over)
    disturbance = _disturbance_finding(scenario, torque)
    if gain is None:
        gain = input_gain_range([arm] + [later for _, later in events], samples, seed)
    if out is not None:
        out["input_gain"] = gain.as_dict()
    items = [_input_gain_finding(gain), cross, disturbance, limits]
    if consts is not None:
        tau_max = [float(v) for v in np.broadcast_to(controller.tau_max, (arm.n,))]
        found, t1p = theorem1p_finding(scenario, consts, tau_max, gain, cross, disturbance)
        items.append(found)
        if out is not None and t1p is not None:
            out["theorem_1p"] = t1p.as_dict()
    return items


def coverage_level(findings, ran=True, why_not=""):
    """The coverage :class:`~pptnc_proof.analysis.checker.report.Level` from its findings.

    Parameters
    ----------
    findings : sequence of Finding
        Coverage findings (severity ``gap`` or ``info``).
    ran : bool, optional
        False when the level could not be evaluated (no arm, no constants).
    why_not : str, optional
        The reason it did not run.

    Returns
    -------
    Level
    """
    if not ran:
        return Level("coverage", "not covered", False, False,
                     f"the proof's coverage of this plant was not assessed ({why_not})",
                     "", (why_not,))
    t1p = next((f for f in findings if f.code == "theorem-1p"), None)
    gaps = [f for f in findings if f.severity == "gap" and f.code != "theorem-1p"]
    evidence = ("input gain over the poses of the joint box (sampled; exact for the closed-form two-link arm); "
                "the file's tau_d and the torque the reference takes on a time "
                "grid of the run; the law's torque at t = 0 over a sample of the [initial] box; the eta drive "
                "from the law's form")
    if not gaps:
        return Level("coverage", "covered", True, False, "proof covers this plant", evidence)
    names = {"input-gain": "input gain b != 1", "cross-term": "e1*eta cross term",
             "disturbance-bound": "|tau_d| > d_bar", "reference-limits": "reference needs more than tau_max"}
    listed = ", ".join(names.get(f.code, f.code) for f in gaps)
    if t1p is not None and t1p.severity == "info":
        return Level("coverage", COVERED[1], True, False,
                     f"Theorem 1's proof does not cover this plant ({listed}); {t1p.message}",
                     evidence + "; Theorem 1′'s hypotheses as stated with it", (t1p.message,))
    reasons = tuple(f.message for f in gaps) + ((t1p.message,) if t1p is not None else ())
    also = "" if t1p is None else "; nor does Theorem 1′ (see its item)"
    return Level("coverage", "not covered", True, False,
                 f"the proof does not cover this plant ({listed}){also}: Theorem 1's bounds are unproved for it",
                 evidence, reasons)
