"""Parameter-validity checker: every condition of Theorem 1, plus practical ones.

Source: Sai, Xu & Zhang 2023, Theorem 1, Remark 4, eqs. (26)-(37), (62); the
project's docs/reconstruction.md, sections "Theorem 1", "Sampled loops" and "Findings
of the implementation". :func:`check` is pure: it returns a
:class:`CheckReport`; printing and exit codes are in ``pptnc check``.

Each condition has a stable code. Severity ``violation`` makes the file
invalid (exit 1); ``warning`` and ``info`` do not.

=============================  =========  ==================================================
code                           severity   condition
=============================  =========  ==================================================
``p-range``                    violation  ``0 < p < 1`` (Theorem 1, Lemma 2)
``q-range``                    violation  ``q > 1``
``phi-range``                  violation  ``0 < phi < 1``
``rho-range``                  violation  ``0 < rho < (2/3)^{3/2} ≈ 0.5443``
``gain-nonpositive``           violation  each of ``k1 k2 c1 c2 a l1 l2 r1 r2 lam Tc > 0``
``beta-nonpositive``           violation  ``β = min{2c_min, 2r2 − 4.5ρ^{4/3}r2} > 0`` (reported when
                                          c, r2 > 0, i.e. when ρ ≥ (2/3)^{3/2} causes it)
``gamma-not-finite``           violation  γ (28) and γ_required are finite and > 0
``settling-bound-exceeds-Tc``  violation  ``T_c·γ_required/γ ≤ T_c`` (finding under (62))
``settling-bound-conservative`` info      the guaranteed time is below T_c: by how much
``alpha-branch``               info       which term sets α; smallest k_min keeping it
``beta-branch``                info       which term sets β; smallest c_min keeping it
``residual-bound``             info       Λ2 and the residual bound on V, |e1| ([bounds])
``residual-bound-unknown``     warning    σ or δ missing: Λ2 needs ``pptnc audit``
``sampling-floor``             violation  chattering floor of the sampled e1 loop ≤ tol
``discrete-loop-gain``         warning    e1-loop gain ``h·max u/x`` above the limit 2
``discrete-loop-gain-s2``      warning    s2-loop gain ``h·b̄·max u/x`` above 2
``remark4-saturation``         warning    the torque demanded at t = 0 exceeds τ_max
``torque-limit-settling-time`` violation  physical lower bound on settling time ≤ T_c
``torque-limit-settling-ok``   info       the same bound when it is below T_c
``reference-unholdable``       violation  ``|G_i(q_d(t))| < τ_max,i`` along the reference
``gravity-workspace``          warning    some sampled pose needs more than τ_max to hold
``arm-unavailable``            warning    the arm could not be built: arm checks skipped
=============================  =========  ==================================================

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
(M⁻¹)_ii`` (b̄ = 1 without an arm). The floor is a property of this idealised
scalar loop; the plant's inertia filters it, so simulated errors can be
below it (on one plausible nine-joint arm the published gains give a floor of
0.033 rad and simulated errors of 0.0014–0.011 rad).

Physical lower bound on the settling time (with ``[arm]`` and ``[initial]``).
For joint i, ``|q̈_i| ≤ A_i = max_q [Σ_j |(M⁻¹)_ij|(τ_max,j + d̄_j) + |(M⁻¹G)_i|]``
over sampled poses, at zero velocity (Coriolis/centripetal terms neglected),
and ``|ë_i| ≤ A_i + max_{t ≤ T_c} |q̈_d,i|``. The time-optimal (bang-bang)
double integrator then needs at least ``T_i`` to bring ``(e_i, ė_i)`` from
its initial value to ``|e_i| ≤ tol`` at rest; for a rest-to-rest move this
is ``2·sqrt((|e0| − tol)/A)``. No controller within the limits settles
faster. The maximum over sampled poses is an estimate, not certified.
"""

import math
from dataclasses import dataclass, field

from pptnc_proof.errors import ConditionViolation, InputError

__all__ = [
    "RHO_MAX",
    "DEFAULT_TOL",
    "DEFAULT_SAMPLES",
    "LOOP_GAIN_LIMIT",
    "POSITIVE_PARAMETERS",
    "Finding",
    "CheckReport",
    "LoopAnalysis",
    "check",
    "hypothesis_findings",
    "constants_findings",
    "loop_analysis",
    "sampling_findings",
    "arm_findings",
    "bang_bang_time",
    "reference_samples",
]

#: Upper limit of ρ: ``2 − 4.5 ρ^{4/3} > 0`` iff ``ρ < (4/9)^{3/4} = (2/3)^{3/2}``.
RHO_MAX = (2.0 / 3.0) ** 1.5
#: Default tolerance on the chattering floor and the settling band, rad.
DEFAULT_TOL = 0.01
#: Default number of sampled poses for the arm checks.
DEFAULT_SAMPLES = 1000
#: Stability limit of the sampled loop's gain ``h·u(x)/x`` (period-2 onset).
LOOP_GAIN_LIMIT = 2.0
#: Parameters Theorem 1 needs strictly positive.
POSITIVE_PARAMETERS = ("k1", "k2", "c1", "c2", "a", "l1", "l2", "r1", "r2", "lam", "Tc")


@dataclass(frozen=True)
class Finding:
    """One evaluated condition.

    Parameters
    ----------
    code : str
        Stable code (see the module docstring).
    parameter : str
        The parameter(s) involved, e.g. ``"rho"`` or ``"k1, s, dt"``.
    message : str
        What is wrong (or what holds), for a control engineer.
    suggestion : str
        A concrete change that fixes it (empty for pure information).
    severity : str
        ``"violation"``, ``"warning"`` or ``"info"``.
    """

    code: str
    parameter: str
    message: str
    suggestion: str = ""
    severity: str = "violation"

    def as_dict(self):
        """The finding as a JSON-ready dict.

        Returns
        -------
        dict
        """
        return {"code": self.code, "parameter": self.parameter, "message": self.message,
                "suggestion": self.suggestion, "severity": self.severity}


@dataclass(frozen=True)
class CheckReport:
    """Result of :func:`check`.

    Parameters
    ----------
    valid : bool
        No violation.
    constants : dict
        Theorem constants and loop/arm numbers (None where not computable).
    violations : tuple of Finding
    warnings : tuple of Finding
        Warnings and information.
    settings : dict
        Tolerance, sample counts, step size used.
    """

    valid: bool
    constants: dict
    violations: tuple
    warnings: tuple
    settings: dict = field(default_factory=dict)

    def as_dict(self):
        """The report in the JSON contract of ``pptnc check --json``.

        Returns
        -------
        dict
            ``{"valid", "constants", "violations", "warnings", "settings"}``,
            non-finite numbers replaced by None.
        """
        return {"valid": self.valid, "constants": _json_safe(self.constants),
                "violations": [f.as_dict() for f in self.violations],
                "warnings": [f.as_dict() for f in self.warnings], "settings": _json_safe(self.settings)}


def _json_safe(value):
    """Replace non-finite floats by None, tuples by lists, recursively."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    return value


# ---------------------------------------------------------------- hypotheses


def hypothesis_findings(controller):
    """The hypotheses of Theorem 1 on the user's parameters.

    Sai, Xu & Zhang 2023, Theorem 1 and Remark 4 [text]: ``0 < p < 1``,
    ``q > 1``, ``0 < φ < 1``, ``0 < ρ < (2/3)^{3/2}``, positive gains.

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    list of Finding
    """
    c = controller
    out = []
    if not 0 < c.p < 1:
        out.append(Finding("p-range", "p", f"p = {c.p:g} must satisfy 0 < p < 1 (the power of the slow term)",
                           "use Remark 4's p = 0.7"))
    if not c.q > 1:
        out.append(Finding("q-range", "q", f"q = {c.q:g} must satisfy q > 1 (the power of the fast term)",
                           "use Remark 4's q = 1.2"))
    if not 0 < c.phi < 1:
        out.append(Finding("phi-range", "phi", f"phi = {c.phi:g} must satisfy 0 < phi < 1 (Lemma 2)",
                           "use Remark 4's phi = 0.95"))
    if not 0 < c.rho < RHO_MAX:
        out.append(Finding("rho-range", "rho", f"rho = {c.rho:g} must satisfy 0 < rho < (2/3)^(3/2) = "
                           f"{RHO_MAX:.4f}; otherwise the sigma-hat leakage term of beta is not positive",
                           "use Remark 4's rho = 0.5"))
    for name in POSITIVE_PARAMETERS:
        value = getattr(c, name)
        values = value if isinstance(value, tuple) else (value,)
        if not all(v > 0 for v in values):
            out.append(Finding("gain-nonpositive", name, f"{name} = {_fmt(value)} must be > 0 (Theorem 1)",
                               f"set {name} to a positive value (paper: {_PAPER_VALUES[name]})"))
    return out


_PAPER_VALUES = {"k1": "20", "k2": "15 or 5", "c1": "1.7", "c2": "1.7", "a": "2", "l1": "0.01", "l2": "0.01",
                 "r1": "0.1", "r2": "0.1 or 2", "lam": "0.1", "Tc": "4"}


def _fmt(value):
    """A number or a tuple of numbers, compactly."""
    if isinstance(value, tuple):
        return _fmt(value[0]) if len(value) == 1 else "[" + ", ".join(f"{v:g}" for v in value) + "]"
    return f"{value:g}"


# ---------------------------------------------------------------- constants


def _safe_constants(scenario):
    """Theorem constants, or the ConditionViolation/arith error that stopped them."""
    from pptnc_proof.dynamics.plant import constants_for_scenario

    try:
        return constants_for_scenario(scenario), None
    except (ConditionViolation, InputError, OverflowError, ValueError, ZeroDivisionError) as error:
        return None, error


def _beta_finding(controller):
    """``beta-nonpositive`` when β ≤ 0 (Theorem 1 [text]), evaluated only for ρ > 0."""
    from pptnc_proof.theory.theorem import beta

    c = controller
    if not (c.rho > 0 and c.r2 > 0 and c.c_min > 0):
        return []  # beta <= 0 then follows from a reported rho or gain violation
    value = beta(c)
    if value > 0:
        return []
    return [Finding("beta-nonpositive", "rho, r2, c1, c2",
                    f"beta = min(2 c_min, 2 r2 - 4.5 rho^(4/3) r2) = {value:g} is not positive, so (62) gives "
                    "no convergence of the fast term",
                    f"lower rho below {RHO_MAX:.4f} (Remark 4: 0.5) and keep r2, c1, c2 > 0")]


def _gamma_finding(consts, error):
    """``gamma-not-finite`` when γ or γ_required cannot be computed or is not finite."""
    if consts is not None and all(math.isfinite(v) and v > 0 for v in (consts.gamma, consts.gamma_required)):
        return []
    why = str(error) if error is not None else f"gamma = {consts.gamma!r}, gamma_required = {consts.gamma_required!r}"
    return [Finding("gamma-not-finite", "alpha, beta, p, q, phi", f"gamma (28) is not a finite positive number: {why}",
                    "bring alpha/beta to a moderate ratio (r1, r2 around 0.1-2, k and c above the thresholds)")]


def _settling_finding(consts):
    """The γ finding under (62): guaranteed time vs T_c (Sai, Xu & Zhang 2023, (62) [recon])."""
    t, tc = consts.guaranteed_settling_time, consts.Tc
    ratio = f"gamma_required = {consts.gamma_required:.4g} (Lemma 2 for (62), powers 3/4 and 2) vs " \
            f"gamma = {consts.gamma:.4g} (28) with p, q as given"
    if t > tc:
        return Finding("settling-bound-exceeds-Tc", "p, q, Tc",
                       f"Theorem 1 guarantees settling only within {t:.4g} s > Tc = {tc:g} s: {ratio} [recon]",
                       f"ask for Tc = {tc * tc / t:.4g} s to be guaranteed {tc:g} s, or accept {t:.4g} s")
    return Finding("settling-bound-conservative", "p, q, Tc",
                   f"Theorem 1 guarantees settling within {t:.4g} s <= Tc = {tc:g} s ({tc / t:.3g}x margin); "
                   f"{ratio} [recon]", "", "info")


def _branch_findings(controller, consts):
    """Which min-branch sets α and β, and the smallest k_min, c_min that keep them."""
    from pptnc_proof.theory.theorem import alpha_keeping_k_min, beta_keeping_c_min

    c = controller
    k_floor, c_floor = alpha_keeping_k_min(c), beta_keeping_c_min(c)
    if consts.alpha_branch == "r1":
        a_msg = (f"alpha = r1 = {c.r1:g}: set by the leakage r1, so k1, k2 can be lowered to "
                 f"k_min >= r1/2^(3/4) = {k_floor:.4g} without changing alpha, beta or gamma")
    else:
        a_msg = f"alpha = 2^(3/4) k_min = {consts.alpha:.4g} < r1: raising k_min to {k_floor:.4g} raises alpha to r1"
    if consts.beta_branch == "r2":
        b_msg = (f"beta = 2 r2 - 4.5 rho^(4/3) r2 = {consts.beta:.4g}: set by r2 and rho, so c1, c2 can be lowered "
                 f"to c_min >= {c_floor:.4g} without changing alpha, beta or gamma")
    else:
        b_msg = f"beta = 2 c_min = {consts.beta:.4g}: raising c_min to {c_floor:.4g} raises beta to its r2 branch"
    return [Finding("alpha-branch", "k1, k2, r1", a_msg, "", "info"),
            Finding("beta-branch", "c1, c2, r2, rho", b_msg, "", "info")]


def _residual_finding(consts):
    """Λ2 and the residual set (7) applied to (62), or why they are unknown."""
    if consts.residual_bound_V is None:
        missing = [n for n in ("sigma", "delta") if getattr(consts, n) is None]
        return Finding("residual-bound-unknown", "[bounds] sigma, delta",
                       f"Lambda2 and the residual bound need {' and '.join(missing) or 'the torque limits'} "
                       "(sigma = ||W*||^2 and delta of the network fit)",
                       "run `pptnc audit` to estimate them, or give [bounds] sigma and delta", "warning")
    return Finding("residual-bound", "[bounds] sigma, delta",
                   f"Lambda1 = {consts.Lambda1:.4g}, Lambda2 = {consts.Lambda2:.4g}: Theorem 1 bounds V <= "
                   f"{consts.residual_bound_V:.4g}, i.e. |e1| <= {consts.residual_bound_e1:.4g} rad after "
                   f"{consts.guaranteed_settling_time:.4g} s [recon]", "", "info")


def constants_findings(scenario):
    """Constants, β, γ and the γ finding of Theorem 1 for a scenario.

    Sai, Xu & Zhang 2023, Theorem 1, eqs. (28), (62) [recon].

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    tuple
        ``(TheoremConstants or None, list of Finding)``.
    """
    c = scenario.controller
    out = _beta_finding(c)
    consts, error = _safe_constants(scenario)
    if _blocked_by_hypotheses(c):
        return consts, out
    out += _gamma_finding(consts, error)
    if out or consts is None:
        return consts, out
    out.append(_settling_finding(consts))
    out += _branch_findings(c, consts)
    out.append(_residual_finding(consts))
    return consts, out


def _blocked_by_hypotheses(controller):
    """True when a hypothesis fails: the γ-based findings are then meaningless and skipped."""
    return bool(hypothesis_findings(controller))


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


def _loop_u(x, s, k, c, l, linear=0.0):
    """``u(x) = ξ̄ tanh(x ξ̄/l)``, ``ξ̄ = s(k sig^{1/2}(x) + (c/2) x³) + linear·x`` for x ≥ 0.

    Sai, Xu & Zhang 2023, eqs. (26)-(27) (``linear = 0``) and (36)-(37)
    (``linear = 3/2``, network and κ_η terms dropped) [recon].
    """
    import numpy as np

    xi_bar = s * (k * np.sqrt(x) + 0.5 * c * x ** 3) + linear * x  # (27) / (37)
    return xi_bar * np.tanh(x * xi_bar / l)  # (26) / (36)


def _loop_scalar(h, s, k, c, l, b=1.0, linear=0.0):
    """Loop gain ``h·b·max u/x`` and the chattering floor of one sampled scalar loop."""
    import numpy as np

    x = np.logspace(-14, 3, 6000)
    ratio = h * b * _loop_u(x, s, k, c, l, linear) / x
    i_peak = int(np.argmax(ratio[: _cubic_start(ratio)]))
    gain = float(ratio[i_peak])
    if gain < LOOP_GAIN_LIMIT:
        return gain, 0.0
    above = np.nonzero(ratio[i_peak:] < LOOP_GAIN_LIMIT)[0]
    if above.size == 0:
        return gain, math.inf
    j = i_peak + int(above[0])
    return gain, float(_bisect_root(lambda z: h * b * _loop_u(z, s, k, c, l, linear) / z - LOOP_GAIN_LIMIT,
                                    x[j - 1], x[j]))


def _cubic_start(ratio):
    """Index after which the ratio only rises (the cubic term's divergence branch)."""
    import numpy as np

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
    s2 = [_loop_scalar(h, s, k2[i], c2[i], c.l2, b[i], 1.5) for i in range(n)]
    return LoopAnalysis(
        h=h, gain_e1=tuple(g for g, _ in e1), gain_s2=tuple(g for g, _ in s2),
        floor_e1=tuple(f for _, f in e1), floor_s2=tuple(f for _, f in s2),
        crude_e1=tuple((s * k * h / 2) ** 2 for k in k1),                       # (s k h/2)^2
        crude_s2=tuple((b[i] * s * k2[i] * h / 2) ** 2 for i in range(n)), b_bar=tuple(b))


def _k_for_gain(h, s, l, target=1.4, b=1.0, linear=0.0):
    """k with ``h·b·(1.09 (s k)^{4/3}/l^{1/3} + linear) = target`` (docs/reconstruction.md, "Sampled loops")."""
    inner = (target / (h * b) - linear) * l ** (1.0 / 3.0) / 1.09
    return inner ** 0.75 / s if inner > 0 else 0.0


def sampling_findings(scenario, loops, s, tol):
    """Findings of the sampled loops: floor vs tol, loop gains, Remark 4.

    Sai, Xu & Zhang 2023, Remark 4 [text]; docs/reconstruction.md,
    "Sampled loops".

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    loops : LoopAnalysis
    s : float
        ``γ/T_c``.
    tol : float
        Tolerance on the e1 floor, rad.

    Returns
    -------
    list of Finding
    """
    c, h = scenario.controller, loops.h
    out = []
    worst = max(range(len(loops.floor_e1)), key=lambda i: loops.floor_e1[i])
    floor, crude = loops.floor_e1[worst], loops.crude_e1[worst]
    k_ok = _k_for_gain(h, s, c.l1)
    if floor > tol:
        what = (f"chatters at about {floor:.3g} rad" if math.isfinite(floor) else
                "has no bounded chattering orbit: the overshoot grows into the cubic c1 e^3 term and diverges")
        out.append(Finding("sampling-floor", f"k1[{worst}], l1, dt",
                           f"the e1 loop sampled at dt = {h:g} s {what} on joint "
                           f"{worst + 1} (loop gain s*k1 = {s * _pj(c.k1, worst):.4g} 1/s^0.5, crude estimate "
                           f"(s k1 dt/2)^2 = {crude:.3g} rad) > tol = {tol:g} rad",
                           f"lower k1 to about {k_ok:.3g} (loop gain 1.4 < 2; alpha unchanged while k_min >= "
                           f"{c.r1 / 2 ** 0.75:.4g}) or shorten dt"))
    out += _gain_findings(c, loops, s, h)
    return out


def _pj(gain, i):
    """Joint i's value of a gain tuple (1 or n values)."""
    return gain[i] if len(gain) > 1 else gain[0]


def _gain_findings(c, loops, s, h):
    """Remark 4 hints: loop gains above the sampled-loop limit 2, e1 and s2."""
    out = []
    bad1 = [i for i, g in enumerate(loops.gain_e1) if g > LOOP_GAIN_LIMIT]
    if bad1:
        i = max(bad1, key=lambda j: loops.gain_e1[j])
        out.append(Finding("discrete-loop-gain", "k1, l1, dt",
                           f"Remark 4 (large k, small l): the e1 loop's gain h*max u/e is {loops.gain_e1[i]:.3g} on "
                           f"joint {i + 1} (> 2, joints {_joints(bad1)}): chattering and saturation",
                           _gain_suggestion(h, s, c.l1, _pj(c.k1, i)), "warning"))
    bad2 = [i for i, g in enumerate(loops.gain_s2) if g > LOOP_GAIN_LIMIT]
    if bad2:
        i = max(bad2, key=lambda j: loops.gain_s2[j])
        amp = loops.floor_s2[i]
        out.append(Finding("discrete-loop-gain-s2", "k2, l2, dt",
                           f"the s2 loop's gain h*b*max u/s2 is {loops.gain_s2[i]:.3g} on joint {i + 1} "
                           f"(> 2, joints {_joints(bad2)}; b = {loops.b_bar[i]:.3g}): s2 chatters at about "
                           f"{amp:.3g} rad/s, a position ripple of about {h * amp:.2g} rad",
                           f"k2[{i}] <= {_k_for_gain(h, s, c.l2, 1.5, loops.b_bar[i], 1.5):.3g} "
                           "(`pptnc check --suggest` gives per-joint values)", "warning"))
    return out


def _gain_suggestion(h, s, l, k):
    """Lower k1 to the per-joint loop-gain value, or raise l1 when that stays below 1 (Remark 4)."""
    l_needed = (1.09 * h * (s * k) ** (4 / 3) / 1.4) ** 3  # peak slope 1.09 (s k)^{4/3} / l^{1/3}
    text = f"k1 <= {_k_for_gain(h, s, l):.3g}"
    return text + (f" or l1 >= {l_needed:.3g}" if l_needed <= 1.0 else "")


def _joints(indices):
    """1-based joint list as text."""
    return ", ".join(str(i + 1) for i in indices)


# ---------------------------------------------------------------- arm


def reference_samples(scenario, times):
    """``q_d``, ``q̇_d``, ``q̈_d`` of ``[reference]`` at the given times.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    times : numpy.ndarray
        ``(T,)`` times, s.

    Returns
    -------
    tuple of numpy.ndarray
        Three ``(T, n)`` arrays (zeros when the scenario has no reference).
    """
    import numpy as np
    import sympy as sp

    from pptnc_proof.input.expressions import parse_time_expression, time_symbol

    n, t = scenario.n_joints, time_symbol()
    texts = scenario.reference.q_d or ("0",)
    texts = texts * n if len(texts) == 1 else texts
    out = np.zeros((3, len(times), n))
    for i, text in enumerate(texts):
        expr = parse_time_expression(text, f"[reference] q_d[{i}]")
        for order in range(3):
            f = sp.lambdify(t, sp.diff(expr, t, order), "numpy")
            out[order, :, i] = np.broadcast_to(f(times), times.shape)
    return out[0], out[1], out[2]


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
    import numpy as np

    from pptnc_proof.dynamics.arms.analysis import sample_poses

    q = sample_poses(arm.n, samples, seed)
    minv = np.linalg.inv(arm.mass_matrix(q))
    push = np.abs(minv) @ (arm.tau_max + d_bar)
    grav = np.abs(np.einsum("bij,bj->bi", minv, arm.gravity(q)))
    return (push + grav).max(axis=0)


def _settling_lower_bound(scenario, arm, tol, samples, seed):
    """Per-joint physical lower bound on the settling time (module docstring)."""
    import numpy as np

    tc = scenario.controller.Tc
    times = np.linspace(0.0, tc, 401)
    q_d, dq_d, ddq_d = reference_samples(scenario, times)
    d_bar = _disturbance_vector(scenario, arm.n)
    A = _acceleration_bound(arm, d_bar, samples, seed) + np.abs(ddq_d).max(axis=0)
    e0 = np.asarray(scenario.initial.q) - q_d[0]
    de0 = (np.asarray(scenario.initial.dq) if scenario.initial.dq is not None else np.zeros(arm.n)) - dq_d[0]
    x = np.sign(e0) * np.maximum(np.abs(e0) - tol, 0.0)
    return np.array([bang_bang_time(x[i], de0[i], A[i]) for i in range(arm.n)]), A


def _disturbance_vector(scenario, n):
    """d̄ per joint (0 without a disturbance)."""
    import numpy as np

    d = scenario.bounds.d_bar if scenario.bounds.d_bar is not None else scenario.disturbance.d_bar
    if not d:
        return np.zeros(n)
    d = d if isinstance(d, tuple) else (d,)
    return np.broadcast_to(np.asarray(d, dtype=float), (n,)).copy()


def _settling_time_finding(scenario, arm, tol, samples, seed):
    """``torque-limit-settling-time`` (violation) or ``-ok`` (info)."""
    T, A = _settling_lower_bound(scenario, arm, tol, samples, seed)
    i, tc = int(T.argmax()), scenario.controller.Tc
    text = (f"with |tau_i| <= tau_max, joint {i + 1} cannot remove its initial error (to within {tol:g} rad, at rest) "
            f"in less than {T[i]:.3g} s (bang-bang at |acc| <= {A[i]:.3g} rad/s^2, the largest over {samples} "
            "sampled poses, velocity terms neglected)")
    if T[i] > tc:
        return Finding("torque-limit-settling-time", f"Tc, tau_max[{i}]", text + f" > Tc = {tc:g} s: no controller "
                       "can meet Tc", f"raise Tc above {T[i]:.3g} s or start closer to the reference"), T
    return Finding("torque-limit-settling-ok", "Tc, tau_max", text + f" <= Tc = {tc:g} s", "", "info"), T


def _gravity_findings(scenario, arm, samples, seed):
    """``reference-unholdable`` along q_d(t) and ``gravity-workspace`` over sampled poses."""
    import numpy as np

    from pptnc_proof.dynamics.arms.analysis import static_gravity_ratio

    out = []
    times = np.linspace(0.0, scenario.simulation.duration, 201)
    q_d = reference_samples(scenario, times)[0]
    ratio = np.abs(arm.gravity(q_d)) / arm.tau_max
    if ratio.max() >= 1:
        k, i = np.unravel_index(int(ratio.argmax()), ratio.shape)
        out.append(Finding("reference-unholdable", f"tau_max[{i}], [reference]",
                           f"holding joint {i + 1} on the reference at t = {times[k]:.3g} s needs "
                           f"{ratio[k, i] * arm.tau_max[i]:.4g} N m of gravity torque > tau_max = {arm.tau_max[i]:g}",
                           "raise the torque limit or change the reference"))
    worst = static_gravity_ratio(arm, samples, seed)
    if worst.worst >= 1:
        out.append(Finding("gravity-workspace", f"tau_max[{worst.joint}]",
                           f"somewhere in the workspace joint {worst.joint + 1} needs {worst.worst:.3g} x its torque "
                           f"limit just to hold the arm ({samples} sampled poses)",
                           "keep the motion away from those poses or raise the limit", "warning"))
    return out


def _build_arm(scenario):
    """The scenario's arm (lazy import), or the error that prevented it."""
    from pptnc_proof.dynamics.plant import arm_or_error

    return arm_or_error(scenario)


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


# ---------------------------------------------------------------- check


def check(scenario, arm=None, tol=DEFAULT_TOL, samples=DEFAULT_SAMPLES, seed=0):
    """Evaluate every condition of the module docstring's table.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm : pptnc_proof.dynamics.arms.Arm, optional
        Prebuilt arm; default built from ``[arm]`` when present.
    tol : float, optional
        Tolerance on the chattering floor and settling band, rad.
    samples : int, optional
        Sampled poses for the arm checks.
    seed : int, optional

    Returns
    -------
    CheckReport
        The practical (sampling, arm) checks run only when every hypothesis
        holds and γ is finite.
    """
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise InputError(f"tol must be a finite number > 0, got {tol!r}", code="out-of-range")
    findings = hypothesis_findings(scenario.controller)
    hypotheses_ok = not findings
    consts, more = constants_findings(scenario)
    findings += more
    extra = {}
    if consts is not None and math.isfinite(consts.s) and hypotheses_ok:
        arm, arm_error = (arm, None) if arm is not None or scenario.arm is None else _build_arm(scenario)
        findings += _practical(scenario, consts, arm, arm_error, tol, samples, seed, extra)
    return _report(findings, consts, extra, {"tol": tol, "samples": samples, "seed": seed,
                                             "dt": scenario.simulation.dt}, scenario.controller)


def _practical(scenario, consts, arm, arm_error, tol, samples, seed, extra):
    """Sampling and arm findings; fills ``extra`` with their numbers."""
    out = []
    b_bar = None
    if arm_error is not None:
        out.append(Finding("arm-unavailable", "[arm]", f"the arm could not be built ({arm_error}); arm checks skipped",
                           "fix [arm] or install the arm module", "warning"))
    if arm is not None:
        from pptnc_proof.dynamics.arms.analysis import inverse_inertia_diagonal_bounds

        b_bar = [float(b) for b in inverse_inertia_diagonal_bounds(arm, samples, seed)[1]]
        arm_out, bound = arm_findings(scenario, arm, tol, samples, seed)
        out += arm_out
        extra["physical_settling_lower_bound"] = None if bound is None else [float(v) for v in bound]
    loops = loop_analysis(scenario, consts.s, b_bar)
    extra.update({"control_period": loops.h, "loop_gain_e1": list(loops.gain_e1), "loop_gain_s2": list(loops.gain_s2),
                  "chattering_floor_e1": list(loops.floor_e1), "chattering_floor_s2": list(loops.floor_s2),
                  "chattering_floor_e1_crude": list(loops.crude_e1), "b_bar": list(loops.b_bar)})
    return out + sampling_findings(scenario, loops, consts.s, tol)


#: Keys every report's ``constants`` carries (None when not computable).
_CONSTANT_KEYS = ("k_min", "c_min", "alpha", "beta", "m_p", "m_q", "gamma", "s", "Tc", "gamma_required",
                  "guaranteed_settling_time")


def _partial_constants(controller):
    """α, β, k_min, c_min, m_p, m_q when γ cannot be computed (None where undefined)."""
    from pptnc_proof.theory.theorem import alpha, beta, exponents

    c = controller
    out = dict.fromkeys(_CONSTANT_KEYS)
    out.update(k_min=c.k_min, c_min=c.c_min, alpha=alpha(c), Tc=c.Tc)
    out["beta"] = beta(c) if c.rho > 0 else None
    if c.q != c.p:
        out["m_p"], out["m_q"] = exponents(c.p, c.q)  # (6)
    return out


def _report(findings, consts, extra, settings, controller):
    """Assemble the :class:`CheckReport`."""
    constants = consts.as_dict() if consts is not None else _partial_constants(controller)
    constants.update(extra)
    violations = tuple(f for f in findings if f.severity == "violation")
    warnings = tuple(f for f in findings if f.severity != "violation")
    return CheckReport(valid=not violations, constants=constants, violations=violations, warnings=warnings,
                       settings=settings)
