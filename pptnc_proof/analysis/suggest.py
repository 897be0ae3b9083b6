"""The nearest valid parameter set (``pptnc check --suggest``).

Source: Sai, Xu & Zhang 2023, Theorem 1 and Remark 4; the finding under
(62) and the sampled-loop gain bounds (docs/reconstruction.md, "Sampled loops").

The conditions are convexified in three stages, each a weighted least-squares
problem (weights ``1/x0²``: relative changes) solved with cvxpy/CLARABEL:

1. *Hypotheses*: ``p, φ ∈ [ε, 1−ε]``, ``q ≥ 1+ε``, ``ρ ∈ [ε, (2/3)^{3/2}−ε]``,
   every gain ``≥ ε`` (ε = 1e-3): a box, so the solution is the clipped point.
2. *The γ finding* (not convex in the parameters): when the guaranteed time
   ``T_c γ_required/γ`` exceeds ``T_c``, r2 is lowered by bisection until it
   is ``≤ T_c`` (with ``m_p > 1/5`` the ratio falls as β falls; otherwise
   no r2 helps and a note says so). This changes β and γ, necessarily.
3. *Sampling*, with p, q, φ, ρ, r1, r2 (hence α, β, γ, s) fixed from 1–2:
   linear bounds ``k ≥ r1/2^{3/4}`` and ``c ≥ (2r2 − 4.5ρ^{4/3}r2)/2`` (or
   the current minimum when lower; α and β then stay unchanged), and the
   per-joint upper bounds of the sampled loops: e1 loop gain ``1.09 h (s k1)^{4/3}/l1^{1/3}
   ≤ 1.4`` (no chattering orbit of the sampled loop, so the floor is 0 < tol),
   and with an arm ``h b̄_i (1.09 (s k2_i)^{4/3}/l2^{1/3} + 1.5) ≤ 1.5``.
   Without an arm the e1 bound is relaxed to the larger of the loop-gain
   bound and the floor bound ``s k1 h/2 ≤ sqrt(tol)``.

Every suggestion is then run through the whole verdict ladder of
:func:`pptnc_proof.analysis.checker.check` (hypotheses, coverage, practical,
empirical) before it is returned: :attr:`Suggestion.ladder` holds the result,
and a suggestion that fails any level is not offered as valid — its notes
say which levels still fail and why.
"""

import math
from dataclasses import dataclass

import numpy as np

from pptnc_proof.errors import InputError

__all__ = ["EPS", "Suggestion", "per_joint_gains", "project_hypotheses", "fix_settling_bound",
           "gain_bounds", "suggest_parameters", "suggested_scenario", "ladder_of", "controller_toml"]

#: Margin of the open hypothesis intervals.
EPS = 1e-3
_SCALARS = ("p", "q", "phi", "rho", "a", "l1", "l2", "r1", "r2", "lam", "Tc")


@dataclass(frozen=True)
class Suggestion:
    """Result of :func:`suggest_parameters`.

    Parameters
    ----------
    controller : dict
        The suggested ``[controller]`` values (gains as lists per joint).
    changes : dict
        Only the keys that changed: ``{key: (old, new)}``.
    toml : str
        The ``[controller]`` section as TOML.
    notes : tuple of str
        What each stage did, and what could not be fixed.
    ladder : dict or None
        The suggested file's verdict ladder (``CheckReport.as_dict()`` without
        the findings), or None when it was not run.
    """

    controller: dict
    changes: dict
    toml: str
    notes: tuple
    ladder: dict | None = None

    @property
    def passes(self):
        """True when the ladder ran and every level that ran holds (None when not run)."""
        return None if self.ladder is None else bool(self.ladder["passed"])

    def as_dict(self):
        """JSON-ready form.

        Returns
        -------
        dict
        """
        return {"controller": self.controller, "changes": {k: list(v) for k, v in self.changes.items()},
                "toml": self.toml, "notes": list(self.notes), "ladder": self.ladder, "passes": self.passes}


def _solve_box_ls(x0, lower, upper):
    """``min Σ ((x − x0)/w)²`` subject to ``lower ≤ x ≤ upper`` (cvxpy, CLARABEL); w = |x0| or 1."""
    import cvxpy as cp

    x0, lower, upper = (np.asarray(v, dtype=float) for v in (x0, lower, upper))
    if np.any(lower > upper):
        return None
    w = np.where(np.abs(x0) > 0, np.abs(x0), 1.0)
    x = cp.Variable(x0.size)
    problem = cp.Problem(cp.Minimize(cp.sum_squares(cp.multiply(1 / w, x - x0))), [x >= lower, x <= upper])
    problem.solve(solver=cp.CLARABEL)
    if problem.status not in ("optimal", "optimal_inaccurate"):
        return None
    return np.clip(x.value, lower, upper)


def project_hypotheses(values):
    """Stage 1: the nearest point satisfying the hypotheses of Theorem 1.

    Parameters
    ----------
    values : dict
        Scalar controller values (``p q phi rho a l1 l2 r1 r2 lam Tc``).

    Returns
    -------
    dict
        Projected values.
    """
    from pptnc_proof.analysis.checker.hypotheses import RHO_MAX

    lo = {k: EPS for k in _SCALARS} | {"q": 1 + EPS}
    hi = {k: math.inf for k in _SCALARS} | {"p": 1 - EPS, "phi": 1 - EPS, "rho": RHO_MAX - EPS}
    x = _solve_box_ls([values[k] for k in _SCALARS], [lo[k] for k in _SCALARS], [hi[k] for k in _SCALARS])
    return dict(zip(_SCALARS, (float(v) for v in x)))


def fix_settling_bound(controller, margin=1e-3):
    """Stage 2: lower r2 until Theorem 1 guarantees ``T_c`` (the finding under (62)).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams
    margin : float, optional
        Target ``T_guaranteed ≤ (1 − margin) T_c``.

    Returns
    -------
    tuple
        ``(r2 or None, note)``: None when r2 need not change or cannot help.
    """
    from dataclasses import replace

    from pptnc_proof.theory.theorem import theorem_constants

    def excess(r2):
        k = theorem_constants(replace(controller, r2=r2))
        return k.guaranteed_settling_time - (1 - margin) * k.Tc

    if excess(controller.r2) <= 0:
        return None, ""
    lo, hi = controller.r2 * 1e-8, controller.r2
    if excess(lo) > 0:
        return None, ("the guaranteed time exceeds Tc and lowering r2 cannot fix it (m_p <= 1/5 or beta set by c): "
                      "change p, q or accept the longer guaranteed time")
    for _ in range(100):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if excess(mid) <= 0 else (lo, mid)  # keep lo admissible, hi not
    return lo, f"r2 lowered {controller.r2:g} -> {lo:.4g} so that T_c gamma_required/gamma <= T_c (beta and gamma change)"


def _k1_loop_gain_bound(l1, h, s):
    """The k1 putting the sampled e1 loop's peak gain at its target (:mod:`pptnc_proof.analysis.checker.sampled_loops`)."""
    from pptnc_proof.analysis.checker.sampled_loops import gain_for_target

    return gain_for_target(h, s, l1)  # e1 loop gain E1_GAIN_TARGET


def per_joint_gains(scenario, arm, samples=1000, seed=0):
    """The per-joint gains for the sampled loops (docs/reconstruction.md, "Sampled loops").

    ``k1 = (1.4 l1^{1/3}/(1.09 h))^{3/4}/s`` and ``k2_i = ((1.5/(h b̄_i) − 1.5)
    l2^{1/3}/1.09)^{3/4}/s`` with ``h`` the control period and ``b̄_i =
    max_q (M⁻¹)_ii`` over sampled poses, clipped to ``k ≥ r1/2^{3/4}`` so that
    α is unchanged; 1.09 (s k)^{4/3}/l^{1/3} is the peak slope of the tanh-smoothed
    ``k sig^{1/2}`` term of (26)-(27), (36)-(37) [recon].

    A further rule of the project: an upper bound on ``c2_i`` from the cubic term of (37).
    Its slope ``(3/2) s c2 s2²`` makes the sampled s2 loop's gain
    ``h b̄_i (3/2) s c2 s2²`` grow with ``s2``; keeping it ≤ 1.5 up to the
    amplitude where the cubic alone reaches the torque limit,
    ``(s c2/2) s2³ = τ_max,i``, gives ``c2_i ≤ 1/(s (h b̄_i)³ (2 τ_max,i)²)``.
    Without it the low-inertia wrist joints of the nine-joint arm sit in a
    torque-limit cycle (measured on ``paper-9dof-tuned`` with c2 = 1.7: joint 9
    saturated 99 % of the run). It is clipped at the β threshold so that β
    (and γ) are unchanged.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm : pptnc_proof.dynamics.arms.Arm
    samples : int, optional
        Poses sampled for b̄.
    seed : int, optional

    Returns
    -------
    dict
        ``{"k1": tuple (n), "k2": tuple (n), "c2_max": tuple (n), "b_bar": tuple (n), "s": float}``.
    """
    from pptnc_proof.analysis.checker.sampled_loops import S2_GAIN_TARGET, S2_LINEAR_SLOPE, c2_cap, gain_for_target
    from pptnc_proof.dynamics.arms.analysis import inverse_inertia_diagonal_bounds
    from pptnc_proof.dynamics.plant import loop_gain
    from pptnc_proof.theory.theorem import alpha_keeping_k_min, beta_keeping_c_min

    c, h = scenario.controller, scenario.simulation.dt
    s = loop_gain(c)
    b_bar = inverse_inertia_diagonal_bounds(arm, samples, seed)[1]
    k_floor = alpha_keeping_k_min(c)
    k1 = _k1_loop_gain_bound(c.l1, h, s)
    k2 = np.atleast_1d(gain_for_target(h, s, c.l2, S2_GAIN_TARGET, b_bar, S2_LINEAR_SLOPE))  # s2 loop gain
    c2_max = c2_cap(h, s, b_bar, arm.tau_max)  # the cubic of (37) at the s2 loop's target gain
    return {"k1": (max(k1, k_floor),) * arm.n, "k2": tuple(float(max(v, k_floor)) for v in k2),
            "c2_max": tuple(float(max(v, beta_keeping_c_min(c))) for v in c2_max),
            "b_bar": tuple(float(b) for b in b_bar), "s": s}


def gain_bounds(scenario, arm=None, tol=0.01, samples=1000, seed=0):
    """Stage 3 bounds on k1, k2, c1, c2 per joint (module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        With stage 1-2 values already in its controller.
    arm : pptnc_proof.dynamics.arms.Arm, optional
    tol : float, optional
        Chattering-floor tolerance, rad (used without an arm).
    samples, seed : int, optional

    Returns
    -------
    dict
        ``{name: (lower (n,), upper (n,))}`` for k1, k2, c1, c2.
    """
    from pptnc_proof.dynamics.plant import loop_gain
    from pptnc_proof.theory.theorem import alpha_keeping_k_min, beta_keeping_c_min

    c, n, h = scenario.controller, scenario.n_joints, scenario.simulation.dt
    k_lo = min(alpha_keeping_k_min(c), c.k_min)
    c_lo = min(beta_keeping_c_min(c), c.c_min)
    full = np.full(n, math.inf)
    if arm is not None:
        spec = per_joint_gains(scenario, arm, samples, seed)
        k1_hi, k2_hi, c2_hi = np.asarray(spec["k1"]), np.asarray(spec["k2"]), np.asarray(spec["c2_max"])
    else:
        s = loop_gain(c)
        k1_gain = _k1_loop_gain_bound(c.l1, h, s)
        k1_hi, k2_hi = np.full(n, max(k1_gain, 2 * math.sqrt(tol) / (s * h))), full  # s k1 h/2 <= sqrt(tol)
        c2_hi = full
    return {"k1": (np.full(n, k_lo), k1_hi), "k2": (np.full(n, k_lo), k2_hi),
            "c1": (np.full(n, c_lo), full), "c2": (np.full(n, c_lo), np.maximum(c2_hi, c_lo))}


def _nearest_gains(scenario, bounds):
    """Weighted least-squares gains within ``bounds`` (None when infeasible)."""
    from pptnc_proof.input.params import per_joint

    c, n = scenario.controller, scenario.n_joints
    out = {}
    for name in ("k1", "k2", "c1", "c2"):
        lower, upper = bounds[name]
        x = _solve_box_ls(per_joint(getattr(c, name), n), lower, upper)
        if x is None:
            return None
        out[name] = [float(v) for v in x]
    return out


def _compact(values):
    """One number when all joints agree, else the list, rounded to 4 significant digits."""
    rounded = [float(f"{v:.4g}") for v in values]
    return rounded[0] if len(set(rounded)) == 1 else rounded


def controller_toml(values):
    """A ``[controller]`` section as TOML text.

    Parameters
    ----------
    values : dict
        Controller keys to values (numbers or lists of numbers; strings for eta_drive).

    Returns
    -------
    str
    """
    def fmt(v):
        if isinstance(v, list):
            return "[" + ", ".join(fmt(x) for x in v) + "]"
        if isinstance(v, str):
            return f'"{v}"'
        return repr(float(v))

    lines = ["[controller]", "# from `pptnc check --suggest` (nearest parameter set, weighted least squares)"]
    return "\n".join(lines + [f"{k} = {fmt(v)}" for k, v in values.items()])


def _scenario_arm(scenario):
    """The scenario's arm (None without ``[arm]``; an unusable arm is an input error)."""
    from pptnc_proof.analysis.checker.practical import build_scenario_arm

    return build_scenario_arm(scenario)[0]


def suggested_scenario(scenario, suggestion):
    """The scenario with a suggestion's ``[controller]`` values in place.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    suggestion : Suggestion

    Returns
    -------
    pptnc_proof.input.params.Scenario
    """
    return scenario.with_controller(**dict(suggestion.controller))


def ladder_of(scenario, suggestion, tol=0.01, samples=1000, seed=0, simulate=True, budget=None):
    """Run the whole verdict ladder on a suggestion; return it with the ladder and notes on what still fails.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The original scenario (arm, reference, simulation kept).
    suggestion : Suggestion
    tol, samples, seed : optional
        As :func:`pptnc_proof.analysis.checker.check`.
    simulate : bool, optional
        Run the empirical level on the suggestion.
    budget : pptnc_proof.analysis.checker.Budget, optional

    Returns
    -------
    Suggestion
        With :attr:`Suggestion.ladder` set.
    """
    from dataclasses import replace

    from pptnc_proof.analysis.checker import DEFAULT_BUDGET, check

    report = check(suggested_scenario(scenario, suggestion), tol=tol, samples=samples, seed=seed,
                   simulate=simulate, budget=budget or DEFAULT_BUDGET)
    data = report.as_dict()
    ladder = {key: data[key] for key in ("passed", "exit_code", "failing_levels", "levels_run", "summary")}
    ladder["levels"] = {name: {k: level[k] for k in ("status", "ran", "fails", "words")}
                        for name, level in data["ladder"].items()}
    ladder["violations"] = [f["code"] for f in data["violations"]]
    if report.passed:
        note = f"the suggestion passes every level that ran: {report.summary}"
    else:
        still = "; ".join(f"{name}: {report.level(name).words}" for name in report.failing_levels)
        note = f"NOT offered as valid: the suggested parameters still fail ({still})"
    return replace(suggestion, ladder=ladder, notes=suggestion.notes + (note,))


def suggest_parameters(scenario, arm=None, tol=0.01, samples=1000, seed=0, ladder=True, simulate=True,
                       budget=None):
    """The nearest parameter set that satisfies the conditions of ``pptnc check``.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm : pptnc_proof.dynamics.arms.Arm, optional
        Default: built from ``[arm]``.
    tol : float, optional
        Chattering-floor tolerance, rad.
    samples, seed : int, optional
        Poses sampled for b̄ = max (M⁻¹)_ii.
    ladder : bool, optional
        Run the suggestion through the whole verdict ladder (:func:`ladder_of`).
    simulate : bool, optional
        Include the empirical level in that run.
    budget : pptnc_proof.analysis.checker.Budget, optional
        Its falsification budget.

    Returns
    -------
    Suggestion

    Raises
    ------
    InputError
        If no joint count is known (no ``[arm]``, no per-joint lists).
    """
    from dataclasses import replace

    c = scenario.controller
    n = scenario.n_joints or max(len(c.k1), len(c.k2), len(c.c1), len(c.c2))
    if n is None:
        raise InputError("cannot suggest gains without a joint count", code="missing-key")
    scenario = original = replace(scenario, n_joints=n)
    notes = []
    scalars = project_hypotheses({k: getattr(c, k) for k in _SCALARS})
    scalars = {k: getattr(c, k) if math.isclose(v, getattr(c, k), rel_tol=1e-7) else v for k, v in scalars.items()}
    moved = [k for k in _SCALARS if scalars[k] != getattr(c, k)]
    if moved:
        notes.append(f"hypotheses: moved {', '.join(moved)} to the nearest admissible values"
                     + (" (rho near (2/3)^(3/2) makes beta tiny; Remark 4's rho = 0.5 is the usual choice)"
                        if "rho" in moved else ""))
    scenario = scenario.with_controller(**scalars, **_positive_gains(c))
    r2, note = fix_settling_bound(scenario.controller)
    if note:
        notes.append(note)
    if r2 is not None:
        scenario = scenario.with_controller(r2=r2)
    arm = arm if arm is not None else _scenario_arm(scenario)
    gains = _nearest_gains(scenario, gain_bounds(scenario, arm, tol, samples, seed))
    if gains is None:
        notes.append("no gains satisfy the sampling bounds while keeping alpha and beta: shorten dt")
        gains = {k: [float(v) for v in getattr(scenario.controller, k)] for k in ("k1", "k2", "c1", "c2")}
    notes.append("gains: nearest k1, k2, c1, c2 (relative least squares) with k >= r1/2^(3/4), c >= the beta "
                 "threshold, and the sampled-loop gain bounds" + (" with b_bar = max (M^-1)_ii" if arm else ""))
    proposal = _assemble(c, scenario.controller, gains, notes)
    if not ladder:
        return proposal
    return ladder_of(original, proposal, tol, samples, seed, simulate, budget)


def _positive_gains(c):
    """Gain tuples with non-positive entries raised to EPS (stage 1 for k, c)."""
    return {k: [max(v, EPS) for v in getattr(c, k)] for k in ("k1", "k2", "c1", "c2")}


def _assemble(old, new, gains, notes):
    """Build the :class:`Suggestion` from the old and new controllers."""
    values = {}
    for key in ("p", "q", "phi", "rho", "k1", "k2", "c1", "c2", "a", "l1", "l2", "r1", "r2", "lam", "Tc",
                "eta0", "sigma_hat0", "s0"):
        values[key] = _compact(gains[key]) if key in gains else float(f"{getattr(new, key):.6g}")
    if old.eta_drive != "g":
        values["eta_drive"] = old.eta_drive
    changes = {}
    for key, value in values.items():
        before = getattr(old, key)
        before = _compact(before) if isinstance(before, tuple) else before
        if before != value:
            changes[key] = (before, value)
    return Suggestion(controller=values, changes=changes, toml=controller_toml(values), notes=tuple(notes))
