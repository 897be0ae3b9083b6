"""Level 3 of the verdict ladder: can the design work at all, on this arm, at this control period?

Source: Sai, Xu & Zhang 2023, Remark 4, eqs. (20), (26)-(27), (36)-(37); the
project's docs/reconstruction.md, sections "Sampled loops", "Arms" and
"Findings of the implementation". Every check here is *sampled* (poses,
times on a grid, a scalar model of each loop); the messages say over what.

=============================  =========  ==================================================
code                           severity   condition
=============================  =========  ==================================================
``sampling-floor``             violation  chattering floor of the sampled e1 loop ≤ tol (no
                                          bounded orbit at all is a violation too)
``sampling-floor-s2``          violation  the sampled s2 loop has a bounded orbit, and its
                                          position ripple ``h·A`` is ≤ tol
``discrete-loop-gain``         warning    e1-loop gain ``h·max u/x`` above the limit 2
``discrete-loop-gain-s2``      warning    s2-loop gain ``h·b̄·max u/x`` above 2
``torque-limit-settling-time`` violation  physical lower bound on settling time ≤ T_c
``torque-limit-settling-ok``   info       the same bound when it is below T_c
``reference-unholdable``       violation  ``|G_i(q_d(t))| < τ_max,i`` along the reference
``reference-torque-infeasible`` violation following the reference exactly after T_c needs
                                          ``|M q̈_d + C q̇_d + G + τ_d| ≤ τ_max`` (events and
                                          the file's τ_d included)
``reference-torque-ok``        info       the largest fraction of τ_max that needs
``gravity-workspace``          warning    some sampled pose needs more than τ_max to hold
``armature-missing``           violation  a joint without armature where cond(M) ≥
                                          :data:`ARMATURE_COND_LIMIT` (warning below)
``tau-max-placeholder``        violation  τ_max taken from a URDF effort limit that looks like
                                          a placeholder (:mod:`~pptnc_proof.dynamics.arms.urdf`)
``reference-outside-limits``   violation  ``q_d(t)`` leaves a joint's URDF position limits
``reference-velocity-limit``   violation  ``|q̇_d(t)|`` exceeds a joint's URDF velocity limit
``initial-box-outside-limits`` violation  the ``[initial]`` box (start ± ``box_q``) leaves
                                          a joint's position limits
``joint-limits-ok``            info       the reference and the box are inside the limits
=============================  =========  ==================================================

Numerical range and usability are not findings but input errors (exit 2):
an ``s = γ/T_c`` whose law overflows float64 (:func:`check_numerical_range`),
an arm that cannot be built, a reference or disturbance that is not finite
over the run.

The sampled loops (docs/reconstruction.md, "Sampled loops"). With the
inner loop ideal, ``ė1 = ξ1(e1)``; sampled at the control period ``h`` it is
the map ``e ← e − h·u(e)``, ``u(e) = ξ̄1 tanh(e ξ̄1/l1)``,
``ξ̄1 = s(k1 sig^{1/2}(e) + (c1/2) e³)`` (26)-(27) [recon]. A symmetric
period-2 orbit ``e → −e`` exists where ``h·u(e) = 2e``; the attracting one is
the largest root below the cubic divergence, and it is the *chattering floor*.
Without the tanh smoothing the root is ``(s·k1·h/2)²`` (reported as the crude
estimate). If ``h·max_e u(e)/e < 2`` no such orbit exists and the ideal
sampled loop has no floor. The s2 loop is the same map with ``ξ̄2`` of (37)
(without the network and κ_η terms) times the input gain ``b̄ = max_q
(M⁻¹)_ii`` (b̄ = 1 without an arm); its orbit amplitude ``A`` (rad/s) moves
the position by about ``h·A`` per period. The floor is a property of this
idealised scalar loop; the plant's inertia filters it, so simulated errors
can be below it.

Physical lower bound on the settling time (with ``[arm]`` and ``[initial]``).
For joint i, ``|q̈_i| ≤ A_i = max_q [Σ_j |(M⁻¹)_ij|(τ_max,j + d̄_j) + |(M⁻¹G)_i|]``
over sampled poses, at zero velocity (Coriolis/centripetal terms neglected),
and ``|ë_i| ≤ A_i + max_{t ≤ T_c} |q̈_d,i|``. The time-optimal (bang-bang)
double integrator then needs at least ``T_i`` to bring ``(e_i, ė_i)`` from
its initial value to ``|e_i| ≤ tol`` at rest; for a rest-to-rest move this
is ``2·sqrt((|e0| − tol)/A)``. The maximum over sampled poses is an
estimate, not certified.

Torque along the reference (plant (20) inverted): to follow ``q_d`` exactly
the actuator must deliver ``τ_ref(t) = M(q_d) q̈_d + C(q_d, q̇_d) q̇_d + G(q_d)
+ τ_d(t)``, on a grid of the run's times (the control period, halved), with
the arm in force at each time (load events included). Where ``|τ_ref,i|`` exceeds
``τ_max,i`` after ``T_c`` the arm cannot stay on the reference there; how far it
falls behind is what the empirical level measures.
"""

import math
from dataclasses import dataclass

import numpy as np

from pptnc_proof.analysis.checker.report import Finding, number_text
from pptnc_proof.analysis.checker.sampled_loops import (E1_GAIN_TARGET, LOOP_GAIN_LIMIT, S2_GAIN_TARGET,
                                                        S2_LINEAR_SLOPE, gain_for_target, smoothing_for_target)
from pptnc_proof.errors import InputError
from pptnc_proof.theory.theorem import alpha_keeping_k_min

__all__ = [
    "DEFAULT_SAMPLES",
    "LOOP_GAIN_LIMIT",
    "ARMATURE_COND_LIMIT",
    "LAW_RANGE",
    "LoopAnalysis",
    "ReferenceTorque",
    "build_scenario_arm",
    "check_numerical_range",
    "loop_analysis",
    "sampling_findings",
    "reference_samples",
    "reference_torque",
    "reference_torque_findings",
    "bang_bang_time",
    "settling_lower_bound",
    "arm_findings",
    "armature_findings",
    "limit_findings",
]

#: Default number of sampled poses for the arm checks.
DEFAULT_SAMPLES = 1000
#: cond(M) at or above which a joint without armature is a violation (with armature the
#: shipped arms stay below ~250; without, ~5e4: docs/reconstruction.md, "Arms").
ARMATURE_COND_LIMIT = 1.0e3
#: Largest magnitude the law's numbers may reach at the state scale of the run (float64 range with room
#: for the squares the adaptive law forms).
LAW_RANGE = 1.0e150


def _finding(code, parameter, message, suggestion="", severity="violation"):
    """A finding of this level."""
    return Finding(code, parameter, message, suggestion, severity, "practical")


# ---------------------------------------------------------------- usability and range


def build_scenario_arm(scenario):
    """The scenario's arm and events, or an input error naming ``[arm]``.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    tuple
        ``(arm, events)`` (``events``: list of ``(time, arm)``); ``(None, [])``
        without ``[arm]``.

    Raises
    ------
    InputError
        The arm cannot be built (missing, malformed or zero-joint URDF, bad
        masses, the arm module unavailable): exit 2, as in every command.
    """
    if scenario.arm is None:
        return None, []
    from pptnc_proof.dynamics.plant import build_plant

    try:
        return build_plant(scenario)
    except ImportError as error:
        raise InputError(f"[arm]: the arm cannot be built ({error})", code="arm-unavailable") from None


def check_numerical_range(scenario, consts):
    """Raise when ``s = γ/T_c`` puts the law's numbers outside float64.

    The law (26)-(27), (36)-(37) [recon] is evaluated at the state scale of
    the run, ``x = 10·(1 + box_q + box_dq)``: ``s·(k x^{1/2} + (c/2) x³)``
    and its square must stay below :data:`LAW_RANGE`, and ``s`` must be a
    positive normal float.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    consts : pptnc_proof.theory.theorem.TheoremConstants

    Raises
    ------
    InputError
        Naming ``[controller] Tc`` and the value of ``s``.
    """
    from pptnc_proof.input.params import per_joint

    c, s = scenario.controller, consts.s
    if not (math.isfinite(s) and s >= 2.2250738585072014e-308):
        raise InputError(f"[controller] Tc = {c.Tc:g}: s = gamma/Tc = {number_text(s, '.3g')} is outside the float64 "
                         "range the law needs; choose Tc between about 1e-3 and 1e6 s", code="out-of-range")
    n = scenario.n_joints or max(len(c.k1), len(c.k2), len(c.c1), len(c.c2))
    x = 10.0 * (1.0 + scenario.initial.box_q + scenario.initial.box_dq)
    for loop, k_name, c_name in ((1, "k1", "c1"), (2, "k2", "c2")):
        ks, cs = per_joint(getattr(c, k_name), n), per_joint(getattr(c, c_name), n)
        for i, (k, cc) in enumerate(zip(ks, cs)):
            with np.errstate(over="ignore", invalid="ignore"):
                xi_bar = s * (k * math.sqrt(x) + 0.5 * cc * x ** 3)  # (27) / (37) at the state scale
            if not (math.isfinite(xi_bar) and xi_bar < LAW_RANGE):
                culprit = max((("Tc", 1.0 / c.Tc), (f"{k_name}[{i}]", k), (f"{c_name}[{i}]", cc)),
                              key=lambda item: abs(item[1]))[0]
                raise InputError(f"[controller] {culprit}: with s = gamma/Tc = {s:.3g} the law's xi_bar{loop} reaches "
                                 f"{number_text(xi_bar, '.3g')} at |e| = {x:g} (k = {k:g}, c = {cc:g}): beyond the "
                                 "float64 range the simulation and the adaptive law need", code="out-of-range")


# ---------------------------------------------------------------- sampled loops


@dataclass(frozen=True)
class LoopAnalysis:
    """The sampled scalar loops of one scenario (see the module docstring).

    Parameters
    ----------
    h : float
        Control period (``[simulation] dt``), s.
    gain_e1, gain_s2 : tuple of float
        ``h·max u(x)/x`` per joint (stability limit 2).
    floor_e1, floor_s2 : tuple of float
        Chattering-floor amplitude per joint (0 when the loop has no period-2
        orbit; inf when the map diverges through the cubic term).
    crude_e1, crude_s2 : tuple of float
        ``(s·k·h/2)²`` (times b̄² for s2), the unsmoothed estimate.
    b_bar : tuple of float
        Input gain bound used for s2 (1.0 without an arm).
    """

    h: float
    gain_e1: tuple
    gain_s2: tuple
    floor_e1: tuple
    floor_s2: tuple
    crude_e1: tuple
    crude_s2: tuple
    b_bar: tuple


def _loop_u(x, s, k, c, l, loop="e1"):
    """``u(x)`` of the sampled e1 loop (``−ξ1``, (26)–(27)) or s2 loop (``−τ`` at σ̂ = η = 0, (36)–(37)), x > 0.

    Sai, Xu & Zhang 2023, eqs. (26)–(27) and (36)–(37) [recon]: the generated
    law's :func:`~pptnc_proof.dynamics.law_generated.loop_u_e1_array` and
    :func:`~pptnc_proof.dynamics.law_generated.loop_u_s2_array`, printed from
    the sympy law (the network term and κ_η dropped: σ̂ = η = 0).
    """
    from pptnc_proof.dynamics import law_generated as law

    return (law.loop_u_e1_array if loop == "e1" else law.loop_u_s2_array)(x, s, k, c, l)


def _loop_scalar(h, s, k, c, l, b=1.0, loop="e1"):
    """Loop gain ``h·b·max u/x`` and the chattering floor of one sampled scalar loop."""
    x = np.logspace(-14, 3, 6000)
    with np.errstate(over="ignore", invalid="ignore"):
        ratio = h * b * _loop_u(x, s, k, c, l, loop) / x
    i_peak = int(np.argmax(ratio[: _cubic_start(ratio)]))
    gain = float(ratio[i_peak])
    if gain < LOOP_GAIN_LIMIT:
        return gain, 0.0
    above = np.nonzero(ratio[i_peak:] < LOOP_GAIN_LIMIT)[0]
    if above.size == 0:
        return gain, math.inf
    j = i_peak + int(above[0])
    return gain, float(_bisect_root(lambda z: h * b * _loop_u(z, s, k, c, l, loop) / z - LOOP_GAIN_LIMIT,
                                    x[j - 1], x[j]))


def _cubic_start(ratio):
    """Index after which the ratio only rises (the cubic term's divergence branch)."""
    falling = np.nonzero(np.diff(ratio) < 0)[0]
    return int(falling[-1]) + 2 if falling.size else len(ratio)


def _bisect_root(f, lo, hi, iterations=80):
    """Bisection for a sign change of ``f`` on ``[lo, hi]`` (relative width ~1e-16)."""
    flo = f(lo)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        f_mid = f(mid)
        if (f_mid > 0) == (flo > 0):
            lo, flo = mid, f_mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def loop_analysis(scenario, s, b_bar=None):
    """Gains and chattering floors of the sampled e1 and s2 loops, per joint.

    Sai, Xu & Zhang 2023, eqs. (26)-(27), (36)-(37) [recon]; docs/reconstruction.md, "Sampled
    loops" (floor ``(s·k·dt/2)²`` and the loop gain limit).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    s : float
        ``γ/T_c``.
    b_bar : sequence of float, optional
        ``max_q (M⁻¹)_ii`` per joint; 1.0 when None.

    Returns
    -------
    LoopAnalysis
    """
    from pptnc_proof.input.params import per_joint

    c, h = scenario.controller, scenario.simulation.dt
    n = scenario.n_joints or max(len(c.k1), len(c.k2), len(c.c1), len(c.c2))
    k1, k2, c1, c2 = (per_joint(v, n) for v in (c.k1, c.k2, c.c1, c.c2))
    b = list(b_bar) if b_bar is not None else [1.0] * n
    e1 = [_loop_scalar(h, s, k1[i], c1[i], c.l1) for i in range(n)]
    s2 = [_loop_scalar(h, s, k2[i], c2[i], c.l2, b[i], "s2") for i in range(n)]
    return LoopAnalysis(
        h=h, gain_e1=tuple(g for g, _ in e1), gain_s2=tuple(g for g, _ in s2),
        floor_e1=tuple(f for _, f in e1), floor_s2=tuple(f for _, f in s2),
        crude_e1=tuple((s * k * h / 2) ** 2 for k in k1),                       # (s k h/2)^2
        crude_s2=tuple((b[i] * s * k2[i] * h / 2) ** 2 for i in range(n)), b_bar=tuple(b))


def sampling_findings(scenario, loops, s, tol):
    """Findings of the sampled loops: e1 and s2 floors vs tol, loop gains (Remark 4).

    Sai, Xu & Zhang 2023, Remark 4 [text]; docs/reconstruction.md,
    "Sampled loops".

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    loops : LoopAnalysis
    s : float
        ``γ/T_c``.
    tol : float
        Tolerance on the e1 floor and on the s2 loop's position ripple, rad.

    Returns
    -------
    list of Finding
    """
    c, h = scenario.controller, loops.h
    out = []
    worst = max(range(len(loops.floor_e1)), key=lambda i: loops.floor_e1[i])
    floor, crude = loops.floor_e1[worst], loops.crude_e1[worst]
    k_ok = gain_for_target(h, s, c.l1)
    if floor > tol:
        what = (f"chatters at about {floor:.3g} rad" if math.isfinite(floor) else
                "has no bounded chattering orbit: the overshoot grows into the cubic c1 e^3 term and diverges")
        out.append(_finding("sampling-floor", f"k1[{worst}], l1, dt",
                            f"the e1 loop sampled at dt = {h:g} s {what} on joint "
                            f"{worst + 1} (loop gain s*k1 = {s * _pj(c.k1, worst):.4g} 1/s^0.5, crude estimate "
                            f"(s k1 dt/2)^2 = {number_text(crude, '.3g')} rad) > tol = {tol:g} rad",
                            f"lower k1 to about {k_ok:.3g} (loop gain {E1_GAIN_TARGET:g} < {LOOP_GAIN_LIMIT:g}; "
                            f"alpha unchanged while k_min >= {alpha_keeping_k_min(c):.4g}) or shorten dt"))
    out += _s2_floor_findings(c, loops, s, h, tol)
    out += _gain_findings(c, loops, s, h)
    return out


def _s2_floor_findings(c, loops, s, h, tol):
    """``sampling-floor-s2``: no bounded orbit, or a position ripple ``h·A`` above tol."""
    ripple = [h * a for a in loops.floor_s2]
    bad = [i for i, r in enumerate(ripple) if r > tol]
    if not bad:
        return []
    i = max(bad, key=lambda j: ripple[j])
    k_ok = _k2_for_target(h, s, c.l2, loops.b_bar[i])
    if math.isfinite(loops.floor_s2[i]):
        what = (f"chatters at about {loops.floor_s2[i]:.3g} rad/s, a position ripple h*A = {ripple[i]:.3g} rad "
                f"> tol = {tol:g} rad")
    else:
        what = "has no bounded orbit: the overshoot grows into the cubic c2 s2^3 term and diverges"
    return [_finding("sampling-floor-s2", f"k2[{i}], c2[{i}], l2, dt",
                     f"the s2 loop sampled at dt = {h:g} s with input gain b = max (M^-1)_ii = "
                     f"{loops.b_bar[i]:.3g} {what} on joint {i + 1} (joints {_joints(bad)}; loop gain "
                     f"{number_text(loops.gain_s2[i], '.3g')})",
                     f"k2[{i}] <= {k_ok:.3g}, lower c2[{i}], shorten dt, or add armature to joint {i + 1} "
                     "(`pptnc check --suggest` gives per-joint values)")]


def _pj(gain, i):
    """Joint i's value of a gain tuple (1 or n values)."""
    return gain[i] if len(gain) > 1 else gain[0]


def _gain_findings(c, loops, s, h):
    """Remark 4 hints: loop gains above the sampled-loop limit 2, e1 and s2."""
    out = []
    bad1 = [i for i, g in enumerate(loops.gain_e1) if g > LOOP_GAIN_LIMIT]
    if bad1:
        i = max(bad1, key=lambda j: loops.gain_e1[j])
        out.append(_finding("discrete-loop-gain", "k1, l1, dt",
                            f"Remark 4 (large k, small l): the e1 loop's gain h*max u/e is "
                            f"{number_text(loops.gain_e1[i], '.3g')} on joint {i + 1} (> 2, joints {_joints(bad1)}): "
                            "chattering and saturation", _gain_suggestion(h, s, c.l1, _pj(c.k1, i)), "warning"))
    bad2 = [i for i, g in enumerate(loops.gain_s2) if g > LOOP_GAIN_LIMIT]
    if bad2:
        i = max(bad2, key=lambda j: loops.gain_s2[j])
        amp = loops.floor_s2[i]
        orbit = (f"s2 chatters at about {amp:.3g} rad/s, a position ripple of about {h * amp:.2g} rad"
                 if math.isfinite(amp) else "the s2 loop has no bounded orbit")
        out.append(_finding("discrete-loop-gain-s2", "k2, l2, dt",
                            f"the s2 loop's gain h*b*max u/s2 is {number_text(loops.gain_s2[i], '.3g')} on joint "
                            f"{i + 1} (> 2, joints {_joints(bad2)}; b = {loops.b_bar[i]:.3g}): {orbit}",
                            f"k2[{i}] <= {_k2_for_target(h, s, c.l2, loops.b_bar[i]):.3g} "
                            "(`pptnc check --suggest` gives per-joint values)", "warning"))
    return out


def _k2_for_target(h, s, l2, b):
    """The k2 putting the sampled s2 loop's peak gain at its target (:mod:`.sampled_loops`)."""
    return gain_for_target(h, s, l2, S2_GAIN_TARGET, b, S2_LINEAR_SLOPE)


def _gain_suggestion(h, s, l, k):
    """Lower k1 to the per-joint loop-gain value, or raise l1 when that stays below 1 (Remark 4)."""
    l_needed = smoothing_for_target(h, s, k)  # the sampled-loop rule solved for l1
    text = f"k1 <= {gain_for_target(h, s, l):.3g}"
    return text + (f" or l1 >= {l_needed:.3g}" if l_needed <= 1.0 else "")


def _joints(indices):
    """1-based joint list as text."""
    return ", ".join(str(i + 1) for i in indices)


# ---------------------------------------------------------------- the reference


def _reference(scenario, n):
    """The scenario's :class:`~pptnc_proof.input.reference.Reference`, evaluated on its parsed trees
    (``exact=False``: no sympy on the check path; equal to the simulator's to 1e-12)."""
    from pptnc_proof.input.reference import Reference

    return Reference.from_scenario(scenario, n, exact=False)


def reference_samples(scenario, times, n=None):
    """``q_d``, ``q̇_d``, ``q̈_d`` of the scenario's reference at the given times.

    The same :class:`~pptnc_proof.input.reference.Reference` the simulator
    uses (the paper's reference when ``[reference]`` is absent).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    times : numpy.ndarray
        ``(T,)`` times, s.
    n : int, optional
        Joints (default ``scenario.n_joints``).

    Returns
    -------
    tuple of numpy.ndarray
        Three ``(T, n)`` arrays.

    Raises
    ------
    InputError
        The reference is not finite at some time of the grid (a pole),
        naming ``[reference] q_d``, the joint and the first such time.
    """
    with np.errstate(all="ignore"):  # a pole is reported below, by name
        sample = _reference(scenario, n or scenario.n_joints).sample(np.asarray(times, dtype=float))
    out = (sample.q_d, sample.dq_d, sample.ddq_d)
    for order, values in enumerate(out):
        bad = ~np.isfinite(values)
        if bad.any():
            k, i = np.argwhere(bad)[0]
            what = ("q_d", "its first derivative", "its second derivative")[order]
            raise InputError(f"[reference] q_d[{i}]: {what} is not finite at t = {times[k]:.6g} s (a pole or a "
                             "domain error within the run)", code="not-finite")
    return out


def bang_bang_time(x, v, A):
    """Minimum time to bring a double integrator ``ẍ = u``, ``|u| ≤ A`` from ``(x, v)`` to rest at 0.

    Time-optimal (bang-bang) control, one switch.

    Parameters
    ----------
    x, v : float
        Initial position and velocity.
    A : float
        Acceleration bound (> 0).

    Returns
    -------
    float
        ``(v + 2 sqrt(A x + v²/2))/A`` above the switching curve
        ``x = −v|v|/(2A)``, the mirror formula below it.
    """
    if x + v * abs(v) / (2 * A) > 0:
        return (v + 2 * math.sqrt(A * x + v * v / 2)) / A
    return (-v + 2 * math.sqrt(max(-A * x + v * v / 2, 0.0))) / A


def _acceleration_bound(arm, d_bar, samples, seed):
    """``A_i = max_q Σ_j |(M⁻¹)_ij|(τ_max,j + d̄_j) + |(M⁻¹G)_i|`` over sampled poses (q̇ = 0)."""
    from pptnc_proof.dynamics.arms.analysis import sample_poses

    q = sample_poses(arm.n, samples, seed)
    minv = np.linalg.inv(arm.mass_matrix(q))
    push = np.abs(minv) @ (arm.tau_max + d_bar)
    grav = np.abs(np.einsum("bij,bj->bi", minv, arm.gravity(q)))
    return (push + grav).max(axis=0)


def settling_lower_bound(scenario, arm, tol, samples=DEFAULT_SAMPLES, seed=0):
    """Per-joint physical lower bound on the settling time of the nominal start (module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        With ``[initial] q``.
    arm : pptnc_proof.dynamics.arms.Arm
    tol : float
        Settling band, rad.
    samples : int, optional
        Sampled poses.
    seed : int, optional

    Returns
    -------
    tuple of numpy.ndarray
        ``(T, A)``: bang-bang times and acceleration bounds per joint.
    """
    tc = scenario.controller.Tc
    times = np.linspace(0.0, tc, 401)
    q_d, dq_d, ddq_d = reference_samples(scenario, times, arm.n)
    d_bar = _disturbance_vector(scenario, arm.n)
    A = _acceleration_bound(arm, d_bar, samples, seed) + np.abs(ddq_d).max(axis=0)
    e0 = np.asarray(scenario.initial.q) - q_d[0]
    de0 = (np.asarray(scenario.initial.dq) if scenario.initial.dq is not None else np.zeros(arm.n)) - dq_d[0]
    x = np.sign(e0) * np.maximum(np.abs(e0) - tol, 0.0)
    return np.array([bang_bang_time(x[i], de0[i], A[i]) for i in range(arm.n)]), A


def _disturbance_vector(scenario, n):
    """d̄ per joint (0 without a disturbance)."""
    d = scenario.bounds.d_bar if scenario.bounds.d_bar is not None else scenario.disturbance.d_bar
    if not d:
        return np.zeros(n)
    d = d if isinstance(d, tuple) else (d,)
    return np.broadcast_to(np.asarray(d, dtype=float), (n,)).copy()


def _settling_time_finding(scenario, arm, tol, samples, seed):
    """``torque-limit-settling-time`` (violation) or ``-ok`` (info)."""
    T, A = settling_lower_bound(scenario, arm, tol, samples, seed)
    i, tc = int(T.argmax()), scenario.controller.Tc
    text = (f"with |tau_i| <= tau_max, joint {i + 1} cannot remove its initial error (to within {tol:g} rad, at rest) "
            f"in less than {T[i]:.3g} s (bang-bang at |acc| <= {A[i]:.3g} rad/s^2, the largest over {samples} "
            "sampled poses, velocity terms neglected)")
    if T[i] > tc:
        return _finding("torque-limit-settling-time", f"Tc, tau_max[{i}]", text + f" > Tc = {tc:g} s: no controller "
                        "can meet Tc", f"raise Tc above {T[i]:.3g} s or start closer to the reference"), T
    return _finding("torque-limit-settling-ok", "Tc, tau_max", text + f" <= Tc = {tc:g} s", "", "info"), T


def _gravity_findings(scenario, arm, samples, seed):
    """``reference-unholdable`` along q_d(t) and ``gravity-workspace`` over sampled poses."""
    from pptnc_proof.dynamics.arms.analysis import static_gravity_ratio

    out = []
    times = np.linspace(0.0, scenario.simulation.duration, 201)
    q_d = reference_samples(scenario, times, arm.n)[0]
    ratio = np.abs(arm.gravity(q_d)) / arm.tau_max
    if ratio.max() >= 1:
        k, i = np.unravel_index(int(ratio.argmax()), ratio.shape)
        out.append(_finding("reference-unholdable", f"tau_max[{i}], [reference]",
                            f"holding joint {i + 1} on the reference at t = {times[k]:.3g} s needs "
                            f"{ratio[k, i] * arm.tau_max[i]:.4g} N m of gravity torque > tau_max = "
                            f"{arm.tau_max[i]:g}", "raise the torque limit or change the reference"))
    worst = static_gravity_ratio(arm, samples, seed)
    if worst.worst >= 1:
        out.append(_finding("gravity-workspace", f"tau_max[{worst.joint}]",
                            f"somewhere in the workspace joint {worst.joint + 1} needs {worst.worst:.3g} x its torque "
                            f"limit just to hold the arm ({samples} sampled poses)",
                            "keep the motion away from those poses or raise the limit", "warning"))
    return out


@dataclass(frozen=True)
class ReferenceTorque:
    """The torque that following the reference exactly takes (plant (20) inverted).

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times of the grid (control period halved, over the run).
    tau : numpy.ndarray
        ``(T, n)`` ``M(q_d) q̈_d + C(q_d, q̇_d) q̇_d + G(q_d) + τ_d(t)``, with
        the arm in force at each time.
    tau_d : numpy.ndarray
        ``(T, n)`` the file's disturbance on the grid.
    ratio : numpy.ndarray
        ``(T, n)`` ``|tau| / τ_max``.
    tau_max : numpy.ndarray
        ``(T, n)`` the limits in force.
    step : float
        Grid spacing, s.
    """

    t: np.ndarray
    tau: np.ndarray
    tau_d: np.ndarray
    ratio: np.ndarray
    tau_max: np.ndarray
    step: float


def reference_torque(scenario, arm, events=()):
    """The torque along the reference, on the run's grid (module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm : pptnc_proof.dynamics.arms.Arm
    events : sequence of (float, Arm), optional
        Arm changes (``(time, arm for t > time)``).

    Returns
    -------
    ReferenceTorque

    Raises
    ------
    InputError
        The reference or the disturbance is not finite somewhere on the grid.
    """
    sim = scenario.simulation
    step = sim.dt / 2
    t = np.arange(int(math.floor(sim.duration / step + 1e-9)) + 1) * step
    q_d, dq_d, ddq_d = reference_samples(scenario, t, arm.n)
    with np.errstate(all="ignore"):
        tau_d = _reference(scenario, arm.n).disturbance(t)
    bad = ~np.isfinite(tau_d)
    if bad.any():
        k, i = np.argwhere(bad)[0]
        raise InputError(f"[disturbance] tau_d[{i}]: not finite at t = {t[k]:.6g} s", code="not-finite")
    tau = np.empty_like(q_d)
    limits = np.empty_like(q_d)
    phases = [(-math.inf, arm)] + sorted(events, key=lambda e: e[0])
    for j, (start, current) in enumerate(phases):
        end = phases[j + 1][0] if j + 1 < len(phases) else math.inf
        rows = (t > start) & (t <= end) if j > 0 else (t <= end)
        if not rows.any():
            continue
        M = current.mass_matrix(q_d[rows])
        with np.errstate(over="ignore", invalid="ignore"):
            tau[rows] = (np.einsum("bij,bj->bi", M, ddq_d[rows]) + current.coriolis_times_dq(q_d[rows], dq_d[rows])
                         + current.gravity(q_d[rows]) + tau_d[rows])  # (20) with q = q_d
        limits[rows] = np.asarray(current.tau_max, dtype=float)
    return ReferenceTorque(t=t, tau=tau, tau_d=tau_d, ratio=np.abs(tau) / limits, tau_max=limits, step=step)


def reference_torque_findings(scenario, torque):
    """``reference-torque-infeasible`` after T_c (violation) or ``reference-torque-ok`` (info).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    torque : ReferenceTorque

    Returns
    -------
    list of Finding
    """
    tc = scenario.controller.Tc
    late = torque.t >= tc
    grid = f"on a grid of {torque.t.size} times at {torque.step:g} s"
    if not late.any():
        return []
    ratio = np.where(late[:, None], torque.ratio, 0.0)
    k, i = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    worst = float(ratio[k, i])
    if worst > 1.0:
        over = late[:, None] & (torque.ratio > 1.0)
        span = float(np.sum(over[:, i]) * torque.step)
        d_part = float(torque.tau_d[k, i])
        return [_finding("reference-torque-infeasible", f"tau_max[{i}], [reference], [disturbance]",
                         f"following the reference exactly after Tc = {tc:g} s needs |tau_{i + 1}| = "
                         f"{number_text(abs(torque.tau[k, i]))} N m at t = {torque.t[k]:.4g} s (tau_d = {number_text(d_part, '.3g')} N m "
                         f"included) > tau_max = {torque.tau_max[k, i]:g} N m, for about {span:.3g} s after Tc "
                         f"({grid}): the arm cannot stay on the reference there",
                         "raise tau_max, slow the reference down, or lower the disturbance")]
    return [_finding("reference-torque-ok", "tau_max, [reference]",
                     f"following the reference exactly after Tc takes at most {worst:.3g} x tau_max (joint {i + 1}, "
                     f"t = {torque.t[k]:.4g} s; {grid}, load events and tau_d included)", "", "info")]


def armature_findings(arm, samples=DEFAULT_SAMPLES, seed=0):
    """``armature-missing``: the arm's own warning, a violation where cond(M) ≥ :data:`ARMATURE_COND_LIMIT`.

    Parameters
    ----------
    arm : pptnc_proof.dynamics.arms.Arm
    samples : int, optional
        Poses sampled for cond(M).
    seed : int, optional

    Returns
    -------
    list of Finding
    """
    messages = [w for w in getattr(arm, "warnings", ()) if "armature" in w]
    if not messages:
        return []
    from pptnc_proof.dynamics.arms.analysis import mass_matrix_condition

    cond = mass_matrix_condition(arm, samples, seed)
    bad = cond >= ARMATURE_COND_LIMIT
    text = (f"{messages[0]} (here cond(M) reaches {cond:.3g} over {samples} sampled poses"
            + (f", >= {ARMATURE_COND_LIMIT:g})" if bad else f", below {ARMATURE_COND_LIMIT:g})"))
    return [_finding("armature-missing", "[arm] armature", text,
                     "give each joint's rotor inertia x gear ratio^2 as [arm] armature = [...] (kg m^2) or "
                     "<dynamics armature=\"...\"/> in the URDF", "violation" if bad else "warning")]


def _outside(values, lower, upper):
    """Boolean ``(T, n)``: values below ``lower`` or above ``upper`` (1e-12 rad of slack)."""
    return (values < lower - 1e-12) | (values > upper + 1e-12)


def limit_findings(scenario, arm):
    """A published arm's stated limits against the scenario: position, velocity, placeholder effort limits.

    The reference is sampled on 2001 instants of the run; the ``[initial]`` box
    is ``q_d(0) ± box_q`` on every joint (the box the empirical level samples),
    and ``[initial] q`` (the nominal start) must be inside the limits too.
    An arm without stated limits (the built-in models) gives no finding.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm : pptnc_proof.dynamics.arms.Arm

    Returns
    -------
    list of Finding
    """
    out = [_finding("tau-max-placeholder", "[arm] tau_max", w, "state each joint's real torque limit as "
                    "[arm] tau_max = [...] (N m)") for w in getattr(arm, "warnings", ()) if "placeholder" in w]
    limits = getattr(arm, "position_limits", None)
    if limits is None:
        return out
    lower, upper = (np.asarray(v, dtype=float) for v in limits)
    velocity = np.asarray(getattr(arm, "velocity_limits", np.full(arm.n, np.inf)), dtype=float)
    if not (np.isfinite(lower).any() or np.isfinite(upper).any() or np.isfinite(velocity).any()):
        return out
    names = getattr(arm, "joint_names", tuple(f"joint {i + 1}" for i in range(arm.n)))
    times = np.linspace(0.0, scenario.simulation.duration, 2001)
    q_d, dq_d, _ = reference_samples(scenario, times, arm.n)
    bad = _outside(q_d, lower, upper)
    quiet = True
    if bad.any():
        k, i = np.argwhere(bad)[0]
        quiet = False
        out.append(_finding("reference-outside-limits", f"[reference] q_d[{i}]",
                            f"the reference of joint {i + 1} ({names[i]}) is {q_d[k, i]:.4g} at t = {times[k]:.4g} s, "
                            f"outside its position limits [{lower[i]:.4g}, {upper[i]:.4g}] (2001 sampled instants)",
                            "keep q_d inside the joint limits"))
    fast = np.abs(dq_d) > velocity + 1e-12
    if fast.any():
        k, i = np.argwhere(fast)[0]
        quiet = False
        out.append(_finding("reference-velocity-limit", f"[reference] q_d[{i}]",
                            f"the reference of joint {i + 1} ({names[i]}) moves at {abs(dq_d[k, i]):.4g} /s at "
                            f"t = {times[k]:.4g} s, above its velocity limit {velocity[i]:.4g} /s", "slow the reference down"))
    box = float(scenario.initial.box_q)
    starts = [("box", q_d[0] - box, q_d[0] + box)]
    if scenario.initial.q is not None:
        starts.append(("start", np.asarray(scenario.initial.q, dtype=float), np.asarray(scenario.initial.q, dtype=float)))
    for kind, low, high in starts:
        bad_start = (low < lower - 1e-12) | (high > upper + 1e-12)
        if not bad_start.any():
            continue
        i = int(np.argmax(bad_start))
        quiet = False
        what = (f"the [initial] box of joint {i + 1} ({names[i]}), q_d(0) +- box_q = {low[i]:.4g} to {high[i]:.4g},"
                if kind == "box" else f"the start [initial] q[{i}] = {low[i]:.4g} of joint {i + 1} ({names[i]})")
        out.append(_finding("initial-box-outside-limits", f"[initial] {'box_q' if kind == 'box' else f'q[{i}]'}",
                            f"{what} leaves its position limits [{lower[i]:.4g}, {upper[i]:.4g}]: the simulations "
                            "would start the arm where it cannot be",
                            "shrink [initial] box_q or move the start inside the limits"))
    if quiet:
        out.append(_finding("joint-limits-ok", "[reference], [initial]",
                            "the reference (2001 sampled instants) and the [initial] box are inside the stated "
                            "position and velocity limits", "", "info"))
    return out


def arm_findings(scenario, arm, tol, samples=DEFAULT_SAMPLES, seed=0):
    """Checks that need the arm: physical settling bound and gravity holding.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm : pptnc_proof.dynamics.arms.Arm
    tol : float
        Settling band, rad.
    samples : int, optional
        Sampled poses.
    seed : int, optional

    Returns
    -------
    tuple
        ``(list of Finding, per-joint lower bounds or None)``.
    """
    out, bound = [], None
    if scenario.initial.q is not None:
        finding, bound = _settling_time_finding(scenario, arm, tol, samples, seed)
        out.append(finding)
    out += _gravity_findings(scenario, arm, samples, seed)
    return out, bound
