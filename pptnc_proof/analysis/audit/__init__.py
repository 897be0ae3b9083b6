"""Audit Theorem 1 on sampled trajectories: every proof step, the constants, the settling claims.

Pipeline (:func:`audit`): simulate the scenario's nominal run; rebuild F(Z)
(29) along it from the true arm; estimate ``W*, δ, σ`` by the Chebyshev fit
and the σ–δ trade-off; form Λ1, Λ2 and the residual set of (62) at the best
trade-off point, at ``W = 0`` and with the empirical Λ; check every step of
the proof pointwise; measure settling on the nominal run and on a Monte Carlo
batch of initial states. Everything the proof uses that the paper lost is a
reconstruction [recon] (docs/reconstruction.md); the audit checks it rather than trusting it.

Rule for "the residual bound is not vacuous": the bound on ``|e1|`` at the
best trade-off point is finite and below π rad (:data:`VACUOUS_E1`).
"""

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from pptnc_proof.analysis.audit import approximation, features, residual, settling, steps
from pptnc_proof.analysis.audit.features import closed_loop

__all__ = ["VACUOUS_E1", "DEFAULT_TOL", "DEFAULT_FIT_SAMPLES", "AuditResult", "audit", "is_vacuous", "first_failure",
           "with_settling_claims", "fit_status",
           "approximation", "residual", "settling", "steps", "features"]

#: A residual bound on |e1| at or above this (rad) says nothing about tracking.
VACUOUS_E1 = math.pi
#: Default settling tolerance on |e1| (rad).
DEFAULT_TOL = 0.01
#: Default largest sample subset handed to the LP/SOCP solver.
DEFAULT_FIT_SAMPLES = 1000


@dataclass(frozen=True)
class AuditResult:
    """Everything ``pptnc audit`` reports (``to_json()``) and plots (the arrays).

    Attributes
    ----------
    scenario : str
    holds : bool
        Every claim (proof step and settling) holds on the data.
    vacuous : bool
        The residual bound on |e1| is infinite or ≥ π rad.
    first_failure : str or None
        Label of the first failing claim (or ``"residual bound vacuous"``).
    constants : dict
        JSON ``constants`` object (headline = worst joint) plus per-joint lists.
    step_results : tuple of steps.StepResult
    gaps : dict
        Term -> ``max |term|``.
    settling : dict
        JSON ``settling`` object.
    observed_max_abs_error_after_Tc : float
    tradeoff : dict
        Per joint: ``sigma_max``, ``sigma``, ``delta``, ``residual_bound_e1`` arrays.
    monte_carlo : settling.MonteCarloResult or None
    series : dict
        Arrays for the figures (``t``, ``V``, ``rhs_62``, ``abs_e1``, ...).
    notes : tuple of str
        How numbers were obtained (step sizes, tolerances, subsets, choices).
    timing : dict
        Wall seconds per stage.
    fit_status : dict
        The solver status of every fit (:func:`fit_status`): CVXPY's
        "solution may be inaccurate" warnings are reported here.
    arm_warnings : tuple of str
        The arm's own findings (e.g. joints without armature).
    system : str
        Which system the nominal run and the Monte Carlo batch are (the law at
        a fixed RK4 step, or an implementation: control period and scheme).
    """

    scenario: str
    holds: bool
    vacuous: bool
    first_failure: str | None
    constants: dict
    step_results: tuple
    gaps: dict
    settling: dict
    observed_max_abs_error_after_Tc: float
    tradeoff: dict = field(repr=False)
    monte_carlo: object = field(repr=False, default=None)
    series: dict = field(repr=False, default_factory=dict)
    notes: tuple = ()
    timing: dict = field(default_factory=dict)
    fit_status: dict = field(default_factory=dict)
    arm_warnings: tuple = ()
    system: str = ""

    def to_json(self):
        """The audit's JSON object (NaN and inf become null).

        Returns
        -------
        dict
        """
        return _json_safe({
            "scenario": self.scenario, "system": self.system, "holds": self.holds, "vacuous": self.vacuous,
            "first_failure": self.first_failure, "constants": self.constants,
            "steps": [step.as_dict() for step in self.step_results],
            "gaps": [{"term": term, "max_abs": value} for term, value in self.gaps.items()],
            "settling": self.settling,
            "observed_max_abs_error_after_Tc": self.observed_max_abs_error_after_Tc,
            "notes": list(self.notes), "timing_s": self.timing, "arm_warnings": list(self.arm_warnings),
            "fit_status": self.fit_status,
        })


def fit_status(joints):
    """The solver status of the audit's fits, per joint, for the JSON and the sweep.

    Parameters
    ----------
    joints : list of dict
        The approximation stage's per-joint results (``fit``: the minimax fit,
        ``curve``: the σ–δ trade-off, ``best``: its chosen point).

    Returns
    -------
    dict
        ``solver``, ``minimax`` and ``best`` (the status of the minimax fit
        and of the chosen trade-off point, per joint), ``tradeoff_inaccurate``
        (per joint, how many of the trade-off's fits are
        ``optimal_inaccurate``), ``all_optimal`` and ``note``.
    """
    minimax = [j["fit"].status for j in joints]
    best = [j["curve"].fits[j["best"]].status for j in joints]
    inaccurate = [sum(f.status == "optimal_inaccurate" for f in j["curve"].fits) for j in joints]
    return {
        "solver": "CLARABEL", "minimax": minimax, "best": best, "tradeoff_inaccurate": inaccurate,
        "tradeoff_fits": [len(j["curve"].fits) for j in joints],
        "all_optimal": all(x == "optimal" for x in minimax + best) and not any(inaccurate),
        "note": ("optimal_inaccurate: CLARABEL stopped at reduced accuracy, so a fit may not be the optimum; "
                 "its (sigma, delta) is still a true pair for the weights found (sigma = |W|^2, delta "
                 "re-evaluated on every sample), so the bounds computed from it stay valid"),
    }


def _json_safe(value):
    """Recursively replace NaN/inf by None and numpy scalars/arrays by Python values."""
    if isinstance(value, dict):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if isinstance(value, np.ndarray):
        return _json_safe(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer, int)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        return float(value) if math.isfinite(value) else None
    return value


# ---------------------------------------------------------------- stages


def _per_joint_bounds(scenario, record, loop, n):
    """Stated d̄ per joint (checked against τ_d), the |d| bound used, Δ̄ per joint, notes."""
    from pptnc_proof.input.params import per_joint
    from pptnc_proof.dynamics.plant import scenario_d_bar
    from pptnc_proof.theory.theorem import Delta_bar

    stated = scenario_d_bar(scenario)
    d_bar = np.zeros(n) if not stated else np.asarray(per_joint(stated, n))
    observed = np.max(np.abs(record.tau_d[:, 0, :]), axis=0)
    b_max = np.max(loop.b, axis=0)
    used = d_bar * np.maximum(1.0, b_max)  # |d| = b|τ_d| ≤ b̄ d̄; d̄ itself covers it when b̄ ≤ 1
    notes = [f"d_bar stated {d_bar.tolist()} N m, max |tau_d| recorded {observed.tolist()}"
             + (" (exceeds the stated bound)" if np.any(observed > d_bar * (1 + 1e-12)) else " (within)"),
             f"|d| = M_ii^-1 |tau_d| <= b_bar*d_bar with observed b_bar = {b_max.tolist()}; Lambda1 uses "
             f"max(1, b_bar)*d_bar = {used.tolist()} (the stated d_bar when b_bar <= 1, as in Lambda1)"]
    return used, np.asarray(Delta_bar(np.asarray(record.tau_max))), notes


def _fit_joint(Psi, F, grid, max_samples):
    """Minimax fit, trade-off curve and W = 0 point for one joint."""
    fit = approximation.minimax_fit(Psi, F, max_samples)
    curve = approximation.tradeoff(Psi, F, grid, max_samples)
    return fit, curve, approximation.zero_weight_point(F)


def _bounds_at(controller, consts, Delta_bar, d_bar, sigma, delta):
    """(Λ1, Λ2, V bound, |e1| bound) of one joint at one (σ, δ)."""
    lam1, lam2 = residual.Lambda_constants(controller, consts, Delta_bar, d_bar, sigma, delta)
    V, e1 = residual.residual_bound(consts, lam2)
    return lam1, lam2, V, e1


def _approximation_stage(scenario, consts, loop, Psi, Delta_bar, d_bar, max_samples, grid):
    """Per joint: fits, the trade-off with its residual bounds, the best point."""
    c = scenario.controller
    out = []
    for i in range(loop.F.shape[1]):
        fit, curve, zero_delta = _fit_joint(Psi, loop.F[:, i], grid, max_samples)
        along = [_bounds_at(c, consts, Delta_bar[i], d_bar[i], p.sigma, p.delta) for p in curve.fits]
        e1_curve = np.array([point[3] for point in along])
        best = int(np.argmin(e1_curve))
        out.append({
            "fit": fit, "curve": curve, "best": best, "along": along, "e1_curve": e1_curve,
            "minimax": _bounds_at(c, consts, Delta_bar[i], d_bar[i], fit.sigma, fit.delta),
            "zero": _bounds_at(c, consts, Delta_bar[i], d_bar[i], 0.0, zero_delta),
            "zero_delta": zero_delta,
        })
    return out


def _step_data(consts, loop, c, sigma, delta, d_bar, Delta_bar, Lambda2, sigma_tilde, Vdot, Vdot_model):
    """The values the prover's steps are evaluated at, by data name (:class:`steps.PointwiseCheck`)."""
    return {
        "e1": loop.e1, "s2": loop.s2, "eta": loop.eta, "psi2": loop.psi_norm2, "d": loop.d,
        "varsigma": loop.varsigma, "xi1": loop.xi1, "xi1_bar": loop.xi1_bar, "tau": loop.tau,
        "xi2_bar": loop.xi2_bar, "sigma_hat": loop.sigma_hat, "F": loop.F, "sigma_tilde": sigma_tilde,
        "Vdot": Vdot, "Vdot_model": Vdot_model,
        "sigma": sigma, "delta": delta, "d_bar": d_bar, "Delta_bar": Delta_bar, "Lambda2": Lambda2,
        "s": consts.s, "alpha": consts.alpha, "beta": consts.beta,
        "a": c.a, "l1": c.l1, "l2": c.l2, "lam": c.lam, "r1": c.r1, "r2": c.r2, "rho": c.rho,
    }


def _step_stage(scenario, consts, loop, sigma, delta, d_bar, Delta_bar, Lambda2):
    """Every pointwise step (the prover's steps, :func:`steps.pointwise_checks`), the V̇ bookkeeping and the
    secant ``(slope, decay)`` of V."""
    c, t = scenario.controller, loop.t
    sigma_tilde = sigma - loop.sigma_hat
    V1, V2, V3 = residual.lyapunov_terms(loop.e1, loop.s2, sigma_tilde, c.lam)
    V = V1 + V2 + V3
    Vdot = residual.vdot_actual(loop, sigma, c.lam)
    Vdot_model = residual.vdot_assumed(loop, sigma, c.lam)
    gaps = residual.proof_gaps(loop)
    gap_sum = gaps["e1*eta"] + gaps["s2*(b-1)*g(tau)"] + gaps["s2*(b-1)*varsigma"]
    scale = (np.abs(loop.e1 * loop.de1) + np.abs(loop.s2 * loop.ds2)
             + np.abs(sigma_tilde * loop.sigma_hat_dot / c.lam) + np.abs(Vdot_model) + np.abs(gap_sum))
    data = _step_data(consts, loop, c, sigma, delta, d_bar, Delta_bar, Lambda2, sigma_tilde, Vdot, Vdot_model)
    checks = steps.pointwise_checks(c.eta_drive, c.s0 > 0)
    results = [check.check(t, data) for check in checks if not check.conclusion]
    results.append(steps.check_identity("(38)-(62) decomposition",
                                        "Vdot_actual = Vdot_proof_model + e1*eta + s2*(b-1)*g + s2*(b-1)*varsigma",
                                        t, Vdot, Vdot_model + gap_sum, scale))
    results += [check.check(t, data) for check in checks if check.conclusion]
    t_mid, slope, decay = residual.secant_vdot(t, V, consts.s, consts.alpha, consts.beta)
    results.append(steps.check_inequality(
        "(62) secant", "(V[k+1]-V[k])/h <= -(gamma/Tc)(alpha V^(3/4) + (beta/3) V^2)[trapezoid] + Lambda2 "
        "(sees inter-sample growth of the digital loop)", "sampled", t_mid, slope, -decay, Lambda2))
    series = {"V": V, "Vdot": Vdot, "Vdot_model": Vdot_model,
              "rhs_62": residual.rhs_62(V, consts.s, consts.alpha, consts.beta, Lambda2)}
    return results, gaps, series, (slope, decay)


def is_vacuous(bound_e1):
    """The vacuity rule: a residual bound on ``|e1|`` that is not finite, or not below :data:`VACUOUS_E1` (π) rad.

    Parameters
    ----------
    bound_e1 : array_like
        Per-joint residual bounds on ``|e1|`` (rad).

    Returns
    -------
    bool
    """
    bound = np.asarray(bound_e1, dtype=float)
    return not (np.all(np.isfinite(bound)) and float(np.max(bound)) < VACUOUS_E1)


def with_settling_claims(step_results, claims, settling_claims=True):
    """The steps the audit's verdict rests on: the proof's steps, then the settling claims (unless left out).

    Parameters
    ----------
    step_results : sequence of steps.StepResult
    claims : sequence of steps.StepResult
        The residual-bound and settling-within-tol claims over the runs.
    settling_claims : bool, optional
        False leaves the claims out (short runs audited for the proof steps only).

    Returns
    -------
    tuple of steps.StepResult
    """
    return tuple(step_results) + (tuple(claims) if settling_claims else ())


def first_failure(step_results, bound_e1):
    """The audit's first failing claim: the first step or claim that fails, else the vacuity note, else None.

    Parameters
    ----------
    step_results : sequence of steps.StepResult
    bound_e1 : array_like
        Per-joint residual bounds on ``|e1|`` (rad).

    Returns
    -------
    str or None
    """
    first = next((f"{s.equation}: {s.description}" for s in step_results if not s.holds), None)
    if first is None and is_vacuous(bound_e1):
        first = f"residual bound vacuous: |e1| <= {float(np.max(bound_e1)):.3g} rad is not < pi"
    return first


def _settling_claim(t_settle, Tc, equation, description):
    """A settling claim as a :class:`steps.StepResult` over runs (margin in seconds: T_c − settling time).

    ``t_settle`` is ``(runs, n)``; NaN (diverged) and inf (never settled) fail. A run meets the claim
    when every joint settles by T_c; ``holds_fraction`` is the fraction of runs that do.
    """
    margin = Tc - np.where(np.isnan(t_settle), np.inf, t_settle)
    flat = np.atleast_2d(margin)
    worst = np.unravel_index(int(np.argmin(flat)), flat.shape)
    ok = np.all(flat >= 0, axis=1)
    return steps.StepResult(
        equation=equation, description=description,
        method="sampled", holds_fraction=float(np.mean(ok)), worst_margin=float(flat[worst]),
        worst_relative_margin=float(flat[worst] / Tc), worst_time=float(Tc), worst_joint=int(worst[-1]),
        constant=None, needed_constant=None, tightness=None,
        verdict="holds" if bool(np.all(ok)) else "fails", margins=flat)


def _member_text(q0, dq0, settle, after, saturated):
    """One Monte Carlo member in words (never inf or nan)."""
    from pptnc_proof.analysis.checker.report import number_text

    state = "q0 = (" + ", ".join(f"{v:.3g}" for v in q0) + "), dq0 = (" + ", ".join(f"{v:.3g}" for v in dq0) + ")"
    if np.isnan(after):
        return f"{state}: diverged"
    when = "never settles" if not np.isfinite(settle) else f"settles at {settle:.3g} s"
    return (f"{state}: {when}, max |e1| after Tc {number_text(after, '.3g')} rad"
            + ("" if np.isnan(saturated) else f", saturated {saturated:.0%} of the run"))


def _simulate_nominal(scenario):
    """The nominal run (DivergenceError propagates: exit 3)."""
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.dynamics.simulate import simulate

    plant = resolve(scenario)
    return plant.arm, plant.events, simulate(plant)


def _basis(scenario, record):
    """Ψ(Z) along the nominal run (the controller's network, reused)."""
    from pptnc_proof.dynamics.network import RBFNetwork, network_input

    Z = network_input(record.q[:, 0], record.dq[:, 0], record.q_d[:, 0], record.dq_d[:, 0], record.ddq_d[:, 0])
    return RBFNetwork.from_params(scenario.network).activations(Z)


def _subset_sensitivity(Psi, F, sizes):
    """δ of the minimax fit (full-set value) for several subset sizes, worst joint."""
    return {int(size): float(max(approximation.minimax_fit(Psi, F[:, i], size).delta for i in range(F.shape[1])))
            for size in sizes}


def _proof_label(step):
    """The proof checker's label of an audit step (:data:`steps.AUDIT_KEYS`): the key of the prover's steps
    behind it, else its equation."""
    return step.key or step.equation


def _with_proof(step_results, controller):
    """Each step with the proof checker's verdict for all states next to its sampled one (general mode, cached).

    The verdict reads ``"proved (lemma)"``, ``"refuted (smt)"``, …; a check
    with no counterpart among the proof's steps (the secant form of (62),
    the settling claims) reads ``"no step of the proof"``.
    """
    from dataclasses import replace

    from pptnc_proof.analysis.proof_check import proof_verdicts

    verdicts = proof_verdicts(steps.AUDIT_KEYS, controller.eta_drive, controller.s0 > 0)
    out = []
    for step in step_results:
        found = verdicts.get(_proof_label(step))
        text = f"{found['verdict']} ({found['method']}, for all states)" if found else "no step of the proof"
        out.append(replace(step, proof=text))
    return out


def audit(scenario, samples=200, seed=0, tol=DEFAULT_TOL, max_fit_samples=DEFAULT_FIT_SAMPLES,
          sigma_grid=None, subset_sizes=(), progress=None, settling_claims=True, proof=False):
    """Audit Theorem 1 for one scenario (see the module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    samples : int
        Monte Carlo initial states (0: none).
    seed : int
        Seed of the Monte Carlo draw.
    tol : float
        Settling tolerance on |e1| (rad).
    max_fit_samples : int or None
        Largest evenly thinned subset handed to the LP/SOCPs (δ is always
        re-evaluated on every sample).
    sigma_grid : array_like, optional
        ``σ_max`` budgets of the trade-off (default
        :func:`approximation.sigma_max_grid`).
    subset_sizes : sequence of int, optional
        Extra minimax fits at these subset sizes, to show how δ depends on thinning.
    progress : callable, optional
        ``progress(stage_name)`` before each stage.
    settling_claims : bool, optional
        Judge the settling claims (needs a run longer than T_c). False leaves
        them out (the sweep, whose own simulations measure settling, audits
        short runs for the proof steps and the residual bound only).
    proof : bool, optional
        Attach to each step the proof checker's verdict for all states
        (``pptnc prove --general``, computed once per process, some 15 s the
        first time); ``pptnc audit`` and the report ask for it, sweeps do not.

    Returns
    -------
    AuditResult

    Raises
    ------
    InputError
        Bad options or scenario; a run not longer than T_c when ``settling_claims``.
    DivergenceError
        The nominal run diverges.
    pptnc_proof.errors.ConditionViolation
        The theorem's constants are undefined (α ≤ 0, β ≤ 0, ...).
    """
    from pptnc_proof.errors import InputError
    from pptnc_proof.theory.theorem import theorem_constants

    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise InputError(f"--tol must be a finite number > 0, got {tol!r}", code="out-of-range")
    if settling_claims and not scenario.simulation.duration > scenario.controller.Tc:
        raise InputError(f"[simulation] duration = {scenario.simulation.duration:g} s does not exceed Tc = "
                         f"{scenario.controller.Tc:g} s: settling by Tc cannot be audited; lengthen the run",
                         code="out-of-range")
    if isinstance(samples, bool) or int(samples) < 0:
        raise InputError(f"--samples must be >= 0, got {samples}", code="out-of-range")
    say = progress or (lambda stage: None)
    clock = {}
    start = time.perf_counter()
    consts = theorem_constants(scenario.controller)
    say("nominal simulation")
    arm, events, record = _simulate_nominal(scenario)
    clock["nominal_simulation"] = time.perf_counter() - start
    loop = closed_loop(record, scenario, consts.s, arm, events)
    n = loop.e1.shape[1]
    d_bar, Delta_bar, notes = _per_joint_bounds(scenario, record, loop, n)
    say("network fits")
    mark = time.perf_counter()
    Psi = _basis(scenario, record)
    grid = approximation.sigma_max_grid() if sigma_grid is None else np.asarray(sigma_grid, dtype=float)
    joints = _approximation_stage(scenario, consts, loop, Psi, Delta_bar, d_bar, max_fit_samples, grid)
    sensitivity = _subset_sensitivity(Psi, loop.F, subset_sizes)
    clock["fits"] = time.perf_counter() - mark
    best = [j["curve"].fits[j["best"]] for j in joints]
    sigma = np.array([p.sigma for p in best])
    delta = np.array([p.delta for p in best])
    Lambda1, Lambda2, bound_V, bound_e1 = (np.array(column) for column in zip(*(j["along"][j["best"]]
                                                                               for j in joints)))
    say("proof steps")
    mark = time.perf_counter()
    step_results, gaps, series, (slope, decay) = _step_stage(scenario, consts, loop, sigma, delta, d_bar,
                                                             Delta_bar, Lambda2)
    clock["steps"] = time.perf_counter() - mark
    emp_pointwise, emp_secant, emp, emp_e1 = _empirical_stage(series, consts, slope, decay)
    zero_e1 = [j["zero"][3] for j in joints]
    late = loop.t >= scenario.controller.Tc
    observed = np.max(np.abs(loop.e1[late]), axis=0) if late.any() else np.full(n, np.nan)
    say("settling")
    mark = time.perf_counter()
    nominal_res, nominal_tol, physical, mc, claims, system = _settling_stage(scenario, loop, arm, bound_e1, tol,
                                                                            samples, seed, notes)
    clock["monte_carlo"] = time.perf_counter() - mark
    step_results = with_settling_claims(step_results, claims, settling_claims)
    if proof:
        say("proof check")
        mark = time.perf_counter()
        step_results = tuple(_with_proof(step_results, scenario.controller))
        clock["proof_check"] = time.perf_counter() - mark
    holds = all(step.holds for step in step_results)
    vacuous = is_vacuous(bound_e1)
    first = first_failure(step_results, bound_e1)
    joint_best = [{"sigma_max": j["curve"].sigma_max, "sigma": j["curve"].sigma, "delta": j["curve"].delta,
                   "residual_bound_e1": j["e1_curve"], "best": j["best"]} for j in joints]
    per_joint = {
        "sigma": sigma, "delta": delta, "d_bar_used": d_bar, "Delta_bar": Delta_bar,
        "Lambda1": Lambda1, "Lambda2": Lambda2, "residual_bound_V": bound_V, "residual_bound_e1": bound_e1,
        "empirical_Lambda": emp, "empirical_Lambda_pointwise": emp_pointwise,
        "empirical_Lambda_secant": emp_secant, "empirical_residual_bound_e1": emp_e1,
        "minimax_sigma": [j["fit"].sigma for j in joints], "minimax_delta": [j["fit"].delta for j in joints],
        "minimax_residual_bound_e1": [j["minimax"][3] for j in joints],
        "minimax_Lambda2": [j["minimax"][1] for j in joints],
        "zero_W_delta": [j["zero_delta"] for j in joints], "zero_W_Lambda2": [j["zero"][1] for j in joints],
        "zero_W_residual_bound_e1": zero_e1,
        "observed_max_abs_error_after_Tc": observed,
        "tightness_best": bound_e1 / observed, "tightness_zero_W": np.array(zero_e1) / observed,
        "tightness_empirical": np.array(emp_e1) / observed,
        "b_min": np.min(loop.b, axis=0), "b_max": np.max(loop.b, axis=0),
    }
    constants = _constants_json(consts, per_joint, approximation.basis_condition_number(Psi), sensitivity)
    settle = _settling_json(scenario, consts, physical, nominal_tol, nominal_res, mc, samples, seed, tol)
    settle["system"] = system
    settle["claim_tol"] = claims[1].as_dict()
    notes += _audit_notes(record, loop, max_fit_samples, grid)
    clock["total"] = time.perf_counter() - start
    series.update({"t": loop.t, "abs_e1": np.abs(loop.e1), "bound_e1": bound_e1,
                   "empirical_bound_e1": np.array(emp_e1), "zero_W_bound_e1": np.array(zero_e1)})
    return AuditResult(
        scenario=scenario.name, holds=holds, vacuous=vacuous, first_failure=first, constants=constants,
        step_results=step_results, gaps={k: float(np.max(np.abs(v))) for k, v in gaps.items()},
        settling=settle, observed_max_abs_error_after_Tc=float(np.max(observed)), tradeoff={"joints": joint_best},
        monte_carlo=mc, series=series, notes=tuple(notes), timing=clock,
        arm_warnings=tuple(getattr(arm, "warnings", ())), system=record.system, fit_status=fit_status(joints))


def _empirical_stage(series, consts, slope, decay):
    """The empirical Λ per joint: the smallest constant making (62) hold on the data.

    Pointwise (analytic V̇ at the samples) and secant ((V[k+1]−V[k])/h against
    the decay integrated over each step); the larger of the two is used, with
    its residual bound on |e1| (Lemma 2, (7), with the arguments of (62)).
    """
    emp_pointwise = residual.empirical_Lambda(series["Vdot"], series["V"], consts.s, consts.alpha, consts.beta)
    emp_secant = np.max(slope + decay, axis=0)  # (62) integrated over each recorded step
    emp = np.maximum(emp_pointwise, emp_secant)
    emp_e1 = [residual.residual_bound(consts, value)[1] for value in emp]
    return emp_pointwise, emp_secant, emp, emp_e1


def _settling_stage(scenario, loop, arm, bound_e1, tol, samples, seed, notes):
    """Settling on the nominal run (to the residual bound and to ``tol``), the physical lower bound, the
    Monte Carlo batch and the two settling claims (appends a note).

    The claims are judged on the runs themselves, nominal and Monte Carlo members alike: *settling within
    tol by T_c* (the fraction of runs meeting it must be 1; the worst run is named) and *|e1| within the
    residual bound by T_c*. Both are about the simulated implementation (:func:`system_description`).
    """
    from pptnc_proof.analysis.checker.empirical import system_description

    nominal_res = settling.settling_times(loop.t, np.abs(loop.e1), bound_e1)
    nominal_tol = settling.settling_times(loop.t, np.abs(loop.e1), tol)
    physical, physical_note = settling.physical_lower_bound(scenario, arm, tol)
    notes.append(f"physical lower bound: {physical_note}")
    system = system_description(scenario)
    notes.append(f"settling claims judged on {system}, over the nominal run and the Monte Carlo members")
    mc = None
    if int(samples) > 0:
        q0, dq0 = settling.box_initial_states(scenario, loop.e1.shape[1], int(samples), seed)
        mc = settling.monte_carlo(scenario, q0, dq0, tol, float(np.max(bound_e1)))
    Tc = scenario.controller.Tc
    res_times, tol_times = nominal_res[None, :], nominal_tol[None, :]
    late = loop.t >= Tc
    runs = [(np.asarray(scenario.initial.q if scenario.initial.q is not None else np.zeros(loop.e1.shape[1])),
             np.asarray(scenario.initial.dq if scenario.initial.dq is not None else np.zeros(loop.e1.shape[1])),
             float(np.max(nominal_tol)), float(np.max(np.abs(loop.e1[late]))) if late.any() else np.nan, np.nan)]
    if mc is not None:
        res_times = np.vstack([res_times, np.where(mc.diverged[:, None], np.nan, mc.settling_residual)])
        tol_times = np.vstack([tol_times, np.where(mc.diverged[:, None], np.nan, mc.settling_tol)])
        settle = mc.member_settling()
        runs += [(mc.q0[m], mc.dq0[m], settle[m], mc.max_abs_error_after_Tc[m], mc.saturated_fraction[m])
                 for m in range(mc.samples)]
    count = tol_times.shape[0]
    what = f"the nominal run and {count - 1} Monte Carlo starts" if count > 1 else "the nominal run"
    tol_claim = _settling_claim(
        tol_times, Tc, f"settling within tol by Tc",
        f"every run settles within tol = {tol:g} rad by Tc = {Tc:g} s ({what}; {system})")
    if not tol_claim.holds:
        member_settle = np.where(np.isnan(tol_times).any(axis=1), np.inf, np.max(tol_times, axis=1))
        worst = int(np.argmax(np.nan_to_num(member_settle, posinf=np.finfo(float).max)))
        label = "nominal run" if worst == 0 else f"Monte Carlo member {worst - 1}"
        failing = int(np.sum(~(member_settle <= Tc)))
        tol_claim = replace(tol_claim, description=(
            f"observed: {failing} of {count} runs do not settle within tol = {tol:g} rad by Tc = {Tc:g} s "
            f"({what}; {system}); worst: {label}, {_member_text(*runs[worst])}"))
    res_claim = _settling_claim(
        res_times, Tc, "residual bound by Tc",
        f"|e1| enters Theorem 1's residual bound ({float(np.max(bound_e1)):.3g} rad) by Tc ({what})")
    if not res_claim.holds:
        entered = np.all(np.where(np.isnan(res_times), np.inf, res_times) <= Tc, axis=1)
        res_claim = replace(res_claim, description=(
            f"observed: {int(np.sum(~entered))} of {count} runs do not bring |e1| within Theorem 1's residual "
            f"bound ({float(np.max(bound_e1)):.3g} rad) by Tc = {Tc:g} s ({what})"))
    return nominal_res, nominal_tol, physical, mc, (res_claim, tol_claim), system


_WORST_JOINT_KEYS = ("sigma", "delta", "Lambda1", "Lambda2", "residual_bound_V", "residual_bound_e1")


def _constants_json(consts, per_joint, condition_number, sensitivity):
    """The JSON ``constants`` object: headline values (worst joint) and the per-joint lists."""
    worst = {key: float(np.max(per_joint[key])) for key in _WORST_JOINT_KEYS}
    return {
        "alpha": consts.alpha, "beta": consts.beta, "gamma": consts.gamma, "s": consts.s,
        "gamma_required": consts.gamma_required, "guaranteed_settling_time": consts.guaranteed_settling_time,
        "sigma": worst["sigma"], "delta": worst["delta"], "d_bar": float(np.max(per_joint["d_bar_used"])),
        "Delta_bar": float(np.max(per_joint["Delta_bar"])), "Lambda1": worst["Lambda1"],
        "Lambda2": worst["Lambda2"], "residual_bound_V": worst["residual_bound_V"],
        "residual_bound_e1": worst["residual_bound_e1"],
        "empirical_Lambda": float(np.max(per_joint["empirical_Lambda"])),
        "empirical_residual_bound_e1": float(max(per_joint["empirical_residual_bound_e1"])),
        "basis_condition_number": condition_number,
        "per_joint": per_joint,
        "fit_subset_delta": sensitivity,
    }


def _settling_json(scenario, consts, physical, nominal_tol, nominal_res, mc, samples, seed, tol):
    """The JSON ``settling`` object (nominal run, bounds, and the Monte Carlo summary when run)."""
    Tc = scenario.controller.Tc
    settle = {
        "Tc": Tc, "guaranteed": consts.guaranteed_settling_time,
        "physical_lower_bound": physical,
        "observed_nominal_tol": nominal_tol, "observed_nominal_residual": nominal_res,
        "observed_max": float(np.max(nominal_tol)) if mc is None else float(np.max(mc.member_settling())),
        "fraction_meeting_Tc": float(np.all(nominal_tol <= Tc)) if mc is None else mc.fraction_meeting_Tc(),
        "samples": int(samples), "seed": int(seed), "tol": float(tol),
    }
    if mc is not None:
        settle.update(_mc_summary(mc))
    return settle


def _audit_notes(record, loop, max_fit_samples, grid):
    """How the numbers were obtained: step size, solver, thinning, tolerances, rules."""
    return [
        f"simulation: {record.system}; {record.mode}, dt = {record.dt:g} s, substeps = {record.substeps}, "
        f"duration = {record.duration:g} s (the Monte Carlo batch runs the same system)",
        f"fits: CLARABEL, evenly thinned subsets of <= {max_fit_samples} of {loop.t.size} samples; "
        "delta re-evaluated on every sample; sigma_max grid "
        f"{grid[0]:.3g}..{grid[-1]:.3g} ({grid.size} log-spaced points)",
        f"pointwise steps: tolerance {steps.RTOL:g}*scale + {steps.ATOL:g}; 'holds' with loose = true when the constant "
        f"exceeds {steps.LOOSE_FACTOR:g}x the constant the data needs",
        "Vdot: analytic closed-loop right-hand side at the recorded samples (continuous-time laws (30), (34) "
        "evaluated at the sampling instants in digital mode); xi1_dot by the sympy chain rule",
        f"vacuous rule: residual_bound_e1 finite and < pi rad ({VACUOUS_E1:.6g})",
        "empirical Lambda = max of the pointwise (analytic Vdot at the samples) and the secant "
        "((V[k+1]-V[k])/h) values; the secant is the honest one in digital mode",
        "(28), (30)-(38), (43)-(62), Lambda1, Lambda2 are reconstructions [recon] of formulas lost from the paper",
    ]


def _mc_summary(mc):
    """Distribution of Monte Carlo settling times and the worst members with their initial states."""
    settle = mc.member_settling()
    finite = settle[np.isfinite(settle)]
    worst = [{"member": int(m), "q0": mc.q0[m], "dq0": mc.dq0[m], "diverged": bool(mc.diverged[m]),
              "divergence_time": mc.divergence_time[m], "settling_time": settle[m],
              "saturated_fraction": mc.saturated_fraction[m],
              "max_abs_error_after_Tc": mc.max_abs_error_after_Tc[m]} for m in mc.worst_members(5)]
    quantiles = {f"q{int(p)}": float(np.percentile(finite, p)) for p in (0, 50, 90, 100)} if finite.size else {}
    return {"diverged": int(np.sum(mc.diverged)), "never_settled": int(np.sum(~mc.diverged & ~np.isfinite(settle))),
            "settling_quantiles": quantiles, "worst_members": worst,
            "saturated_fraction_mean": float(np.nanmean(mc.saturated_fraction)) if np.any(~mc.diverged) else None}
