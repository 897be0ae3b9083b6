"""The compiled closed loop: arm, PPTNC law, network, digital schemes and RK4 in one numba kernel.

Sai, Xu & Zhang 2023: the plant (20) [text] closed with the law (25)–(37),
(64) [recon]. The law's arithmetic is :mod:`pptnc_proof.dynamics.law_generated`,
printed from the sympy expressions of :mod:`pptnc_proof.theory.law`
(:mod:`pptnc_proof.dynamics.lawgen`) and compiled here with numba
(``nopython``, cached on disk in a folder keyed by the law's hash, so an
edited law is never run from a stale cache). Nothing of the law is typed here.

What the kernel holds:

- **the arm** — the recursive Newton–Euler algorithm (Featherstone 2008,
  ch. 5; Luh, Walker & Paul 1980) on the arrays of a Pinocchio model
  (:class:`RigidBodyModel`): ``M(q)`` column by column, ``C(q, q̇) q̇ + G(q)``,
  armature on the diagonal, ``q̈ = M⁻¹(τ − bias)`` by Cholesky. Pinocchio is
  the loader and the reference (tests compare ``pin.crba``, ``pin.rnea``,
  ``pin.aba``);
- **the law per joint** and ``‖Ψ(Z)‖²`` of the RBF network (Sect. 2.3
  [text], centres on the diagonal);
- **the digital schemes** of η (34) and σ̂ (30) — ``held``, ``implicit``,
  ``explicit`` (docs/reconstruction.md, "Digital form") — with their exact
  scalar solves: the monotone sextic of the held η update by Newton from an
  upper bound, the cubic of σ̂ by Cardano and a Newton polish, the implicit η
  equation by Brent's method in ``v = sig^{1/2}(η)`` on the bracket
  ``[A, η_L]``, to rounding (:func:`eta_implicit`);
- **the loops** — digital (ZOH, ``m`` RK4 sub-steps per period) and
  continuous (classical RK4 with σ̂, η in the ODE), one trajectory per
  member, the batch split over threads (the loops release the GIL; a plain
  loop over members compiles in half the time of numba's ``prange``, which
  also compiled the member function twice, for a signed and an unsigned
  index); arm events switch model arrays at given steps.

Every caller reaches it through :func:`pptnc_proof.dynamics.simulate.simulate`
or the controller's batch functions (:func:`law_rows`, :func:`digital_rows`,
:func:`continuous_rows`).
"""

import math
import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

__all__ = ["LAW", "PARAMETERS", "SCHEMES", "DRIVES", "RigidBodyModel", "rigid_body_model", "law_rows",
           "digital_rows", "continuous_rows", "forward_dynamics", "mass_matrix", "bias", "run_digital",
           "run_continuous", "REASONS", "OUTPUTS", "numba_cache_dir", "two_link_closed_form"]

#: Columns of the per-member, per-joint parameter array ``P`` ``(B, n, len(PARAMETERS))``.
PARAMETERS = ("s", "k1", "k2", "c1", "c2", "l1", "l2", "a", "lam", "r1", "r2", "tau_max", "s0")
#: Scheme codes of η (34) and σ̂ (30).
SCHEMES = {"held": 0, "implicit": 1, "explicit": 2}
#: Drive codes of (34).
DRIVES = {"g": 0, "sat": 1}
#: Divergence reason codes of the loops (``reason`` output), as the simulator words them.
REASONS = ("q is not finite", "dq is not finite", "commanded tau is not finite", "controller state is not finite",
           "dq exceeds dq_max")

_P_S, _P_K1, _P_K2, _P_C1, _P_C2, _P_L1, _P_L2, _P_A, _P_LAM, _P_R1, _P_R2, _P_TMAX, _P_S0 = range(13)
_EPS = 2.220446049250313e-16
_TINY = 2.2250738585072014e-308
_ROUNDING = 8.0
_ITERATIONS = 300


def _law_module():
    """The generated law: the package's file, or — when the sympy law changed since — a fresh printing of it."""
    from pptnc_proof.dynamics import law_generated

    here = Path(__file__).resolve().parents[1] / "theory" / "law.py"
    import hashlib

    if hashlib.sha256(here.read_bytes()).hexdigest() == law_generated.LAW_SOURCE_SHA256:
        return law_generated, law_generated.LAW_SOURCE_SHA256
    import types

    from pptnc_proof.dynamics import lawgen

    source = lawgen.generate_source()
    module = types.ModuleType("pptnc_proof.dynamics._law_regenerated")
    exec(compile(source, "<regenerated law>", "exec"), module.__dict__)
    return module, module.LAW_SOURCE_SHA256


LAW, _LAW_HASH = _law_module()


def numba_cache_dir():
    """The folder of numba's on-disk cache: ``__pycache__/numba-<law hash>`` beside this file (or the user cache).

    Returns
    -------
    pathlib.Path
    """
    import numba

    tag = f"numba-{_LAW_HASH[:16]}-{numba.__version__}"
    local = Path(__file__).resolve().parent / "__pycache__" / tag
    try:
        local.mkdir(parents=True, exist_ok=True)
        probe = local / ".write-test"
        probe.write_text("")
        probe.unlink()
        return local
    except OSError:
        base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
        return base / "pptnc-proof" / tag


import numba  # noqa: E402  (heavy; this module is imported only where simulation happens)
from numba import njit  # noqa: E402

if LAW.__name__ == "pptnc_proof.dynamics.law_generated" and not os.environ.get("NUMBA_CACHE_DIR"):
    numba.config.CACHE_DIR = str(numba_cache_dir())
_CACHE = LAW.__name__ == "pptnc_proof.dynamics.law_generated"


def _jit_law():
    """Compile every generated function of the law (their globals resolve to the compiled ones)."""
    import types

    namespace = dict(vars(LAW))
    compiled = {}
    for name, value in vars(LAW).items():
        if isinstance(value, types.FunctionType):
            function = types.FunctionType(value.__code__, namespace, name, value.__defaults__)
            compiled[name] = njit(cache=_CACHE)(function)
    namespace.update(compiled)
    return compiled


_COMPILED = _jit_law()
virtual = _COMPILED["virtual"]
xi1_slope = _COMPILED["xi1_slope"]
eta_part_g = _COMPILED["eta_part_g"]
eta_part_sat = _COMPILED["eta_part_sat"]
eta_part_g_ns = _COMPILED["eta_part_g_ns"]
eta_part_sat_ns = _COMPILED["eta_part_sat_ns"]
sigma_drive = _COMPILED["sigma_drive"]
sigma_leak = _COMPILED["sigma_leak"]
kappa_coefficients = _COMPILED["kappa_coefficients"]

jit = njit(cache=_CACHE, error_model="numpy")

from pptnc_proof.dynamics.arms.two_link import two_link_acceleration as _two_link_acceleration  # noqa: E402

two_link_acceleration = jit(_two_link_acceleration)


@jit
def eta_part(variant, A, sigma_hat, psi2, eta, P, i):
    """(34)–(37) of joint ``i`` from ``A = x2 − ẏ_d − ξ1`` (generated law, variant 0..3 = g, sat, g (64), sat (64))."""
    s, k2, c2, l2, a, tmax, s0 = P[i, _P_S], P[i, _P_K2], P[i, _P_C2], P[i, _P_L2], P[i, _P_A], P[i, _P_TMAX], P[i, _P_S0]
    if variant == 0:
        return eta_part_g(A, sigma_hat, psi2, eta, s, k2, c2, l2, a, tmax, s0)
    if variant == 1:
        return eta_part_sat(A, sigma_hat, psi2, eta, s, k2, c2, l2, a, tmax, s0)
    if variant == 2:
        return eta_part_g_ns(A, sigma_hat, psi2, eta, s, k2, c2, l2, a, tmax, s0)
    return eta_part_sat_ns(A, sigma_hat, psi2, eta, s, k2, c2, l2, a, tmax, s0)


@jit
def psi_norm2(q, dq, qd, dqd, ddqd, rbf_alpha, rbf_beta, rbf_gamma):
    """``‖Ψ(Z)‖² = Σ_j exp(α‖Z‖² + β_j ΣZ_k + γ_j)``, ``Z = [q, q̇, y_d, ẏ_d, ÿ_d]`` (Sect. 2.3 [text], diagonal centres)."""
    z_sum = 0.0
    z_norm2 = 0.0
    for i in range(q.shape[0]):
        z_sum += q[i] + dq[i] + qd[i] + dqd[i] + ddqd[i]
        z_norm2 += q[i] * q[i] + dq[i] * dq[i] + qd[i] * qd[i] + dqd[i] * dqd[i] + ddqd[i] * ddqd[i]
    total = 0.0
    for j in range(rbf_beta.shape[0]):
        total += math.exp(rbf_alpha * z_norm2 + rbf_beta[j] * z_sum + rbf_gamma[j])
    return total


# ---------------------------------------------------------------- exact scalar solves of the digital schemes


@jit
def eta_held(R, lin, six):
    """``x + lin sig^{1/2}(x) + six x³ = R`` (backward Euler of (34), forcing held; ``lin = h c_½``, ``six = h c3``).

    With ``x = sign(R) u²``: ``u² + lin u + six u⁶ = |R|``, convex increasing;
    Newton from the upper bound ``2|R|/(lin + √(lin² + 4|R|))`` (capped by
    ``(|R|/six)^{1/6}``) decreases monotonically to the root; stops when the
    step is below ``4 eps u`` (at most 100 steps).
    """
    size = abs(R)
    if size == 0.0 or not math.isfinite(R):
        return R if not math.isfinite(R) else 0.0
    if lin > 0.0:
        u = 2.0 * size / (lin + math.sqrt(lin * lin + 4.0 * size))
    else:
        u = math.sqrt(size)
    if six > 0.0:
        u = min(u, (size / six) ** (1.0 / 6.0))
    for _ in range(100):
        u2 = u * u
        t = six * (u2 * u2 * u)
        w = u + lin + t
        step = (u * w - size) / (w + u + 5.0 * t)
        new = u - step
        if new < 0.0:
            new = 0.0
        if abs(new - u) <= 4.0 * _EPS * u:
            u = new
            break
        u = new
    return math.copysign(u * u, R)


@jit
def sigma_backward(C, cubic, linear):
    """The real root of ``cubic x³ + linear x = C`` (backward Euler of (30); Cardano, hyperbolic form, Newton polish)."""
    if not math.isfinite(C):
        return C
    if cubic <= 0.0:
        return C / linear
    scale = 2.0 * math.sqrt(linear / (3.0 * cubic))
    inner = 1.5 / linear * math.sqrt(3.0 * cubic / linear)
    x = scale * math.sinh(math.asinh(C * inner) / 3.0)
    for _ in range(50):
        x2 = x * x
        step = ((cubic * x2 + linear) * x - C) / (3.0 * cubic * x2 + linear)
        x = x - step
        if abs(step) <= 4.0 * _EPS * abs(x):
            break
    return x


@jit
def _sig_half(x):
    return math.copysign(math.sqrt(abs(x)), x)


@jit
def _unsig_half(v):
    return math.copysign(v * v, v)


@jit
def _implicit_residual(variant, v, eta_k, A, sigma_hat, psi2, P, i, h):
    """``G(v) = x − η_k − h η̇(x)``, ``x = sign(v) v²``, with τ of (36) at ``η = x``; and its rounding level."""
    x = _unsig_half(v)
    s2, kappa, network, bar2, tau, drive, g_tau = eta_part(variant, A, sigma_hat, psi2, x, P, i)
    rate = -kappa + (drive - tau)  # (34)
    size = abs(kappa) + abs(tau) + abs(drive)
    return x - eta_k - h * rate, _ROUNDING * _EPS * (abs(x) + abs(eta_k) + h * size)


@jit
def eta_implicit(variant, eta_k, A, sigma_hat, psi2, P, i, h, guess):
    """The implicit update of (34): ``x = η_k + h (−κ_η(x) + D(τ(x)))`` with τ of (36) at ``η = x``.

    τ has the sign of ``−s2 = x − A`` and ``D(τ)`` that of ``−τ``, so a root
    lies between ``A`` and ``η_L``, the update with zero forcing
    (:func:`eta_held` with ``R = η_k``). Solved in ``v = sig^{1/2}(x)``:
    first ``guess`` (the held update) when inside the bracket, then Brent's
    method (Brent 1973, ch. 4: inverse quadratic interpolation, secant,
    bisection) until ``|G|`` is at its rounding level or the bracket is
    shorter than ``4 eps |v|`` (plus ``8 tiny``); at most 300 evaluations,
    after which the best end is returned (never reached from a finite
    bracket). Returns NaN when G is not finite on the bracket.
    """
    c_half, c3 = kappa_coefficients(P[i, _P_S], P[i, _P_K2], P[i, _P_C2])
    eta_L = eta_held(eta_k, h * c_half, h * c3)
    v_a, v_l = _sig_half(A), _sig_half(eta_L)
    lo, hi = min(v_a, v_l), max(v_a, v_l)
    g = _sig_half(guess)
    if g >= lo and g <= hi and math.isfinite(g):
        fg, tg = _implicit_residual(variant, g, eta_k, A, sigma_hat, psi2, P, i, h)
        if abs(fg) <= tg:
            return _unsig_half(g)
    else:
        fg = math.nan
    f_lo = _implicit_residual(variant, lo, eta_k, A, sigma_hat, psi2, P, i, h)[0]
    f_hi = _implicit_residual(variant, hi, eta_k, A, sigma_hat, psi2, P, i, h)[0]
    if not (math.isfinite(f_lo) and math.isfinite(f_hi)):
        return math.nan
    if f_lo == 0.0:
        return _unsig_half(lo)
    if f_hi == 0.0:
        return _unsig_half(hi)
    if (f_lo > 0.0) == (f_hi > 0.0):  # rounding at η_L: the end with the smaller residual
        return _unsig_half(lo if abs(f_lo) <= abs(f_hi) else hi)
    # narrow by the guess
    if math.isfinite(fg) and g > lo and g < hi:
        if (fg > 0.0) == (f_lo > 0.0):
            lo, f_lo = g, fg
        else:
            hi, f_hi = g, fg
    # Brent (zeroin): b best, c contrapoint
    b, fb, c, fc = lo, f_lo, hi, f_hi
    if abs(fc) < abs(fb):
        b, fb, c, fc = c, fc, b, fb
    a_, fa = c, fc
    d = e = b - a_
    ftol = 0.0
    for _ in range(_ITERATIONS):
        if (fb > 0.0) == (fc > 0.0):
            c, fc = a_, fa
            d = e = b - a_
        if abs(fc) < abs(fb):
            a_, fa = b, fb
            b, fb = c, fc
            c, fc = a_, fa
        tol = 2.0 * _EPS * abs(b) + 4.0 * _TINY
        m = 0.5 * (c - b)
        if abs(m) <= tol or fb == 0.0 or abs(fb) <= ftol:
            return _unsig_half(b)
        if abs(e) >= tol and abs(fa) > abs(fb):
            s_ = fb / fa
            if a_ == c:
                p = 2.0 * m * s_
                qq = 1.0 - s_
            else:
                qa = fa / fc
                r = fb / fc
                p = s_ * (2.0 * m * qa * (qa - r) - (b - a_) * (r - 1.0))
                qq = (qa - 1.0) * (r - 1.0) * (s_ - 1.0)
            if p > 0.0:
                qq = -qq
            else:
                p = -p
            if 2.0 * p < min(3.0 * m * qq - abs(tol * qq), abs(e * qq)) and qq != 0.0:
                e = d
                d = p / qq
            else:
                d = m
                e = m
        else:
            d = m
            e = m
        a_, fa = b, fb
        if abs(d) > tol:
            b = b + d
        else:
            b = b + math.copysign(tol, m)
        fb, ftol = _implicit_residual(variant, b, eta_k, A, sigma_hat, psi2, P, i, h)
        if not math.isfinite(fb):
            return math.nan
    return _unsig_half(b)


# ---------------------------------------------------------------- one control period of the law


@jit
def law_period(variant, eta_scheme, sigma_scheme, q, dq, qd, dqd, ddqd, state, P, rbf_alpha, rbf_beta, rbf_gamma,
               h, tau_out, new_state, law_state):
    """One control period of the digital law for one member (module docstring; docs/reconstruction.md, "Digital form").

    Writes the torque to hold into ``tau_out``, ``[σ̂_{k+1}, η_{k+1}]`` into
    ``new_state`` and the state the law was evaluated with into ``law_state``
    (``[σ̂_k, η_{k+1}]`` for the implicit η scheme, ``[σ̂_k, η_k]`` otherwise).
    """
    n = q.shape[0]
    psi2 = psi_norm2(q, dq, qd, dqd, ddqd, rbf_alpha, rbf_beta, rbf_gamma)
    for i in range(n):
        sigma_hat, eta = state[i], state[n + i]
        e1 = q[i] - qd[i]  # (25)
        bar1, xi1 = virtual(e1, P[i, _P_S], P[i, _P_K1], P[i, _P_C1], P[i, _P_L1])
        A = dq[i] - dqd[i] - xi1  # s2 = A − η (35)
        s2, kappa, network, bar2, tau, drive, g_tau = eta_part(variant, A, sigma_hat, psi2, eta, P, i)
        c_half, c3 = kappa_coefficients(P[i, _P_S], P[i, _P_K2], P[i, _P_C2])
        law_eta = eta
        law_s2 = s2
        applied = tau
        if eta_scheme == 0:  # held: backward Euler, the sample's forcing
            new_eta = eta_held(eta + h * (drive - tau), h * c_half, h * c3)  # (34)
        elif eta_scheme == 2:  # explicit: forward Euler
            new_eta = eta + h * (-kappa + (drive - tau))  # (34)
        else:  # implicit: τ of the new state
            guess = eta_held(eta + h * (drive - tau), h * c_half, h * c3)
            new_eta = eta_implicit(variant, eta, A, sigma_hat, psi2, P, i, h, guess)  # (34)
            law_eta = new_eta
            law_s2, _, _, _, applied, _, _ = eta_part(variant, A, sigma_hat, psi2, new_eta, P, i)
        lin, cub = sigma_leak(P[i, _P_S], P[i, _P_R1], P[i, _P_R2], P[i, _P_LAM])
        if sigma_scheme == 2:  # explicit
            new_sigma = sigma_hat + h * (sigma_drive(s2, psi2, P[i, _P_A], P[i, _P_LAM])
                                         - (lin * sigma_hat + cub * sigma_hat ** 3))  # (30)
        else:
            s2_used = law_s2 if sigma_scheme == 1 else s2
            C = sigma_hat + h * sigma_drive(s2_used, psi2, P[i, _P_A], P[i, _P_LAM])  # (30), backward Euler
            new_sigma = sigma_backward(C, h * cub, 1.0 + h * lin)
        tau_out[i] = applied
        new_state[i], new_state[n + i] = new_sigma, new_eta
        law_state[i], law_state[n + i] = sigma_hat, law_eta


@jit
def law_rate(variant, q, dq, qd, dqd, ddqd, state, P, rbf_alpha, rbf_beta, rbf_gamma, tau_out, rate_out):
    """The continuous law: τ (36) and ``[σ̂̇, η̇]`` of (30), (34) at one state of one member."""
    n = q.shape[0]
    psi2 = psi_norm2(q, dq, qd, dqd, ddqd, rbf_alpha, rbf_beta, rbf_gamma)
    for i in range(n):
        sigma_hat, eta = state[i], state[n + i]
        bar1, xi1 = virtual(q[i] - qd[i], P[i, _P_S], P[i, _P_K1], P[i, _P_C1], P[i, _P_L1])
        s2, kappa, network, bar2, tau, drive, g_tau = eta_part(variant, dq[i] - dqd[i] - xi1, sigma_hat, psi2, eta,
                                                               P, i)
        lin, cub = sigma_leak(P[i, _P_S], P[i, _P_R1], P[i, _P_R2], P[i, _P_LAM])
        tau_out[i] = tau
        rate_out[i] = sigma_drive(s2, psi2, P[i, _P_A], P[i, _P_LAM]) - (lin * sigma_hat + cub * sigma_hat ** 3)  # (30)
        rate_out[n + i] = -kappa + (drive - tau)  # (34)


# ---------------------------------------------------------------- the arm: recursive Newton–Euler


class RigidBodyModel:
    """The arrays of a fixed-base serial or tree arm that the kernel's dynamics read (from a Pinocchio model).

    Attributes
    ----------
    parent : numpy.ndarray
        ``(n,)`` int, the parent body of each joint's body (−1: the base).
    kind : numpy.ndarray
        ``(n,)`` int, 0 revolute, 1 prismatic.
    axis : numpy.ndarray
        ``(n, 3)`` unit joint axis in the body's frame.
    rotation, translation : numpy.ndarray
        ``(n, 3, 3)``, ``(n, 3)``: the joint placement in the parent's frame.
    mass : numpy.ndarray
        ``(n,)``.
    com : numpy.ndarray
        ``(n, 3)`` centre of mass in the body frame.
    inertia : numpy.ndarray
        ``(n, 3, 3)`` rotational inertia about the centre of mass, body frame.
    armature : numpy.ndarray
        ``(n,)``.
    gravity : numpy.ndarray
        ``(3,)`` gravity in the base frame.
    closed_form : numpy.ndarray
        ``(8,)``: ``[1, l1, l2, m1, m2, I1, I2, g]`` when the arm is the two-link arm of Sect. 4.1, whose
        closed form (:func:`pptnc_proof.dynamics.arms.two_link.two_link_acceleration`) the kernel then
        evaluates instead of the recursive algorithm (the same plant, fewer operations); zeros otherwise.
    """

    __slots__ = ("parent", "kind", "axis", "rotation", "translation", "mass", "com", "inertia", "armature",
                 "gravity", "closed_form")

    def __init__(self, parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity,
                 closed_form=None):
        self.parent = np.ascontiguousarray(parent, dtype=np.int64)
        self.kind = np.ascontiguousarray(kind, dtype=np.int64)
        self.axis = np.ascontiguousarray(axis, dtype=float)
        self.rotation = np.ascontiguousarray(rotation, dtype=float)
        self.translation = np.ascontiguousarray(translation, dtype=float)
        self.mass = np.ascontiguousarray(mass, dtype=float)
        self.com = np.ascontiguousarray(com, dtype=float)
        self.inertia = np.ascontiguousarray(inertia, dtype=float)
        self.armature = np.ascontiguousarray(armature, dtype=float)
        self.gravity = np.ascontiguousarray(gravity, dtype=float)
        self.closed_form = np.zeros(8) if closed_form is None else np.ascontiguousarray(closed_form, dtype=float)

    @property
    def n(self):
        """Number of joints."""
        return int(self.parent.shape[0])

    def arrays(self):
        """The arrays in the kernel's argument order."""
        return (self.parent, self.kind, self.axis, self.rotation, self.translation, self.mass, self.com,
                self.inertia, self.armature, self.gravity, self.closed_form)


_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def two_link_closed_form(parameters):
    """The ``closed_form`` row of :class:`RigidBodyModel` for two-link parameters (Sect. 4.1).

    Parameters
    ----------
    parameters : pptnc_proof.dynamics.arms.two_link.TwoLinkParameters

    Returns
    -------
    numpy.ndarray
    """
    (l1, l2), (m1, m2), (i1, i2) = parameters.lengths, parameters.masses, parameters.inertias
    return np.array([1.0, l1, l2, m1, m2, i1, i2, parameters.gravity])


def rigid_body_model(model):
    """The :class:`RigidBodyModel` of a Pinocchio model with one degree of freedom per joint.

    Revolute joints (``RX``, ``RY``, ``RZ``, unaligned, and the unbounded
    ``RUB*`` of continuous joints, by their angle), prismatic joints (``PX``,
    ``PY``, ``PZ``, unaligned).

    Parameters
    ----------
    model : pinocchio.Model

    Returns
    -------
    RigidBodyModel

    Raises
    ------
    InputError
        A joint of another type (named).
    """
    from pptnc_proof.errors import InputError

    n = model.njoints - 1
    parent, kind, axis = np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64), np.zeros((n, 3))
    rotation, translation = np.zeros((n, 3, 3)), np.zeros((n, 3))
    mass, com, inertia = np.zeros(n), np.zeros((n, 3)), np.zeros((n, 3, 3))
    for j in range(1, model.njoints):
        joint = model.joints[j]
        short = joint.shortname()
        name = model.names[j]
        if joint.nv != 1:
            raise InputError(f"joint {name!r} has {joint.nv} degrees of freedom ({short}); the simulator takes "
                             "one per joint", code="joint-type")
        core = short.replace("JointModel", "")
        if core in ("RX", "RY", "RZ", "RUBX", "RUBY", "RUBZ"):
            kind[j - 1], axis[j - 1] = 0, _AXES[core[-1]]
        elif core in ("PX", "PY", "PZ"):
            kind[j - 1], axis[j - 1] = 1, _AXES[core[-1]]
        elif core in ("RevoluteUnaligned", "RevoluteUnboundedUnaligned"):
            kind[j - 1], axis[j - 1] = 0, np.asarray(joint.extract().axis, dtype=float)
        elif core == "PrismaticUnaligned":
            kind[j - 1], axis[j - 1] = 1, np.asarray(joint.extract().axis, dtype=float)
        else:
            raise InputError(f"joint {name!r} has type {short}; the simulator takes revolute and prismatic joints",
                             code="joint-type")
        parent[j - 1] = model.parents[j] - 1
        placement = model.jointPlacements[j]
        rotation[j - 1], translation[j - 1] = placement.rotation, placement.translation
        body = model.inertias[j]
        mass[j - 1], com[j - 1], inertia[j - 1] = body.mass, body.lever, body.inertia
    return RigidBodyModel(parent, kind, axis, rotation, translation, mass, com, inertia,
                          np.asarray(model.armature, dtype=float), np.asarray(model.gravity.linear, dtype=float))


@jit
def rnea(parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, q, dq, ddq, with_gravity,
         with_velocity, out, work, root=-1):
    """Inverse dynamics ``τ = M(q) q̈ + C(q, q̇) q̇ + G(q)`` by the recursive Newton–Euler algorithm.

    Featherstone, *Rigid Body Dynamics Algorithms* (2008), Table 5.1, in
    classical (non-spatial) vectors: the base accelerates at ``−g``; each
    body's frame is ``X = placement · joint(q)``; forces are summed from the
    leaves. ``with_velocity = False`` drops ``q̇`` (for the columns of M),
    ``with_gravity = False`` the gravity. Armature adds ``armature_i q̈_i``.
    ``work`` is an ``(n, 10, 3)`` scratch array (velocities, accelerations,
    forces, each body's pose relative to its parent, and which bodies move).

    ``root = j ≥ 0`` is the column pass of M (q̇ = 0, no gravity, q̈ = e_j): the
    poses are those ``work`` holds from a pass at the same q, and only the
    subtree of body j moves — every other body's velocity, acceleration and
    own force are exactly zero, so they are set rather than computed (the
    same numbers, about half the work of a column).
    """
    n = q.shape[0]
    w = work  # per body rows: 0 ω, 1 dω, 2 a (origin), 3 f, 4 n (about the origin), 5–7 R (child → parent), 8 t,
    #           9 [moving, ·, ·]
    if root >= 0:
        _zero_motion_outside(parent, root, w)
        _forward_backward(parent, kind, axis, mass, com, inertia, armature, gravity, dq, ddq, with_gravity,
                          with_velocity, out, w, root)
        return
    for i in range(n):
        RT = rotation[i]
        if kind[i] == 0:
            ux, uy, uz = axis[i, 0], axis[i, 1], axis[i, 2]
            c, s = math.cos(q[i]), math.sin(q[i])
            v = 1.0 - c
            J00 = c + ux * ux * v
            J01 = ux * uy * v - uz * s
            J02 = ux * uz * v + uy * s
            J10 = uy * ux * v + uz * s
            J11 = c + uy * uy * v
            J12 = uy * uz * v - ux * s
            J20 = uz * ux * v - uy * s
            J21 = uz * uy * v + ux * s
            J22 = c + uz * uz * v
            for r in range(3):
                w[i, 5 + r, 0] = RT[r, 0] * J00 + RT[r, 1] * J10 + RT[r, 2] * J20
                w[i, 5 + r, 1] = RT[r, 0] * J01 + RT[r, 1] * J11 + RT[r, 2] * J21
                w[i, 5 + r, 2] = RT[r, 0] * J02 + RT[r, 1] * J12 + RT[r, 2] * J22
                w[i, 8, r] = translation[i, r]
        else:
            for r in range(3):
                for cc in range(3):
                    w[i, 5 + r, cc] = RT[r, cc]
                w[i, 8, r] = translation[i, r] + q[i] * (RT[r, 0] * axis[i, 0] + RT[r, 1] * axis[i, 1]
                                                         + RT[r, 2] * axis[i, 2])
        w[i, 9, 0] = 1.0
    _forward_backward(parent, kind, axis, mass, com, inertia, armature, gravity, dq, ddq, with_gravity, with_velocity,
                      out, w, 0)


@jit
def _zero_motion_outside(parent, root, w):
    """Mark the subtree of body ``root`` as moving (``w[i, 9, 0]``) and zero the motion and force of the rest."""
    n = parent.shape[0]
    for i in range(n):
        moving = i == root or (i > root and parent[i] >= 0 and w[parent[i], 9, 0] > 0.0)
        w[i, 9, 0] = 1.0 if moving else 0.0
        if not moving:
            for r in range(5):
                w[i, r, 0], w[i, r, 1], w[i, r, 2] = 0.0, 0.0, 0.0


@jit
def _forward_backward(parent, kind, axis, mass, com, inertia, armature, gravity, dq, ddq, with_gravity,
                      with_velocity, out, w, first):
    """The forward and backward passes of :func:`rnea` on the poses in ``w``, the forward pass over the moving
    bodies from ``first`` on."""
    n = dq.shape[0]
    # forward pass
    for i in range(first, n):
        if w[i, 9, 0] == 0.0:
            continue
        p = parent[i]
        if p < 0:
            wp0, wp1, wp2 = 0.0, 0.0, 0.0
            dwp0, dwp1, dwp2 = 0.0, 0.0, 0.0
            if with_gravity:
                ap0, ap1, ap2 = -gravity[0], -gravity[1], -gravity[2]
            else:
                ap0, ap1, ap2 = 0.0, 0.0, 0.0
        else:
            wp0, wp1, wp2 = w[p, 0, 0], w[p, 0, 1], w[p, 0, 2]
            dwp0, dwp1, dwp2 = w[p, 1, 0], w[p, 1, 1], w[p, 1, 2]
            ap0, ap1, ap2 = w[p, 2, 0], w[p, 2, 1], w[p, 2, 2]
        # parent-frame origin acceleration of this body: a_p + dω_p × t + ω_p × (ω_p × t)
        t0, t1, t2 = w[i, 8, 0], w[i, 8, 1], w[i, 8, 2]
        cx0 = wp1 * t2 - wp2 * t1
        cx1 = wp2 * t0 - wp0 * t2
        cx2 = wp0 * t1 - wp1 * t0
        b0 = ap0 + (dwp1 * t2 - dwp2 * t1) + (wp1 * cx2 - wp2 * cx1)
        b1 = ap1 + (dwp2 * t0 - dwp0 * t2) + (wp2 * cx0 - wp0 * cx2)
        b2 = ap2 + (dwp0 * t1 - dwp1 * t0) + (wp0 * cx1 - wp1 * cx0)
        Ri = w[i, 5:8]
        # rotate into the body frame (Rᵀ)
        wi0 = Ri[0, 0] * wp0 + Ri[1, 0] * wp1 + Ri[2, 0] * wp2
        wi1 = Ri[0, 1] * wp0 + Ri[1, 1] * wp1 + Ri[2, 1] * wp2
        wi2 = Ri[0, 2] * wp0 + Ri[1, 2] * wp1 + Ri[2, 2] * wp2
        dwi0 = Ri[0, 0] * dwp0 + Ri[1, 0] * dwp1 + Ri[2, 0] * dwp2
        dwi1 = Ri[0, 1] * dwp0 + Ri[1, 1] * dwp1 + Ri[2, 1] * dwp2
        dwi2 = Ri[0, 2] * dwp0 + Ri[1, 2] * dwp1 + Ri[2, 2] * dwp2
        ai0 = Ri[0, 0] * b0 + Ri[1, 0] * b1 + Ri[2, 0] * b2
        ai1 = Ri[0, 1] * b0 + Ri[1, 1] * b1 + Ri[2, 1] * b2
        ai2 = Ri[0, 2] * b0 + Ri[1, 2] * b1 + Ri[2, 2] * b2
        z0, z1, z2 = axis[i, 0], axis[i, 1], axis[i, 2]
        qd = dq[i] if with_velocity else 0.0
        qdd = ddq[i]
        if kind[i] == 0:
            # ω = Rᵀω_p + z q̇;  dω = Rᵀdω_p + z q̈ + (Rᵀω_p) × z q̇
            dwi0 += qdd * z0 + (wi1 * z2 - wi2 * z1) * qd
            dwi1 += qdd * z1 + (wi2 * z0 - wi0 * z2) * qd
            dwi2 += qdd * z2 + (wi0 * z1 - wi1 * z0) * qd
            wi0 += z0 * qd
            wi1 += z1 * qd
            wi2 += z2 * qd
        else:
            # a = Rᵀ(...) + 2 ω × z q̇ + z q̈
            ai0 += 2.0 * (wi1 * z2 - wi2 * z1) * qd + z0 * qdd
            ai1 += 2.0 * (wi2 * z0 - wi0 * z2) * qd + z1 * qdd
            ai2 += 2.0 * (wi0 * z1 - wi1 * z0) * qd + z2 * qdd
        w[i, 0, 0], w[i, 0, 1], w[i, 0, 2] = wi0, wi1, wi2
        w[i, 1, 0], w[i, 1, 1], w[i, 1, 2] = dwi0, dwi1, dwi2
        w[i, 2, 0], w[i, 2, 1], w[i, 2, 2] = ai0, ai1, ai2
        # centre-of-mass acceleration and the body's force and moment about its com
        c0, c1, c2 = com[i, 0], com[i, 1], com[i, 2]
        wc0 = wi1 * c2 - wi2 * c1
        wc1 = wi2 * c0 - wi0 * c2
        wc2 = wi0 * c1 - wi1 * c0
        ac0 = ai0 + (dwi1 * c2 - dwi2 * c1) + (wi1 * wc2 - wi2 * wc1)
        ac1 = ai1 + (dwi2 * c0 - dwi0 * c2) + (wi2 * wc0 - wi0 * wc2)
        ac2 = ai2 + (dwi0 * c1 - dwi1 * c0) + (wi0 * wc1 - wi1 * wc0)
        m = mass[i]
        F0, F1, F2 = m * ac0, m * ac1, m * ac2
        I = inertia[i]
        Iw0 = I[0, 0] * wi0 + I[0, 1] * wi1 + I[0, 2] * wi2
        Iw1 = I[1, 0] * wi0 + I[1, 1] * wi1 + I[1, 2] * wi2
        Iw2 = I[2, 0] * wi0 + I[2, 1] * wi1 + I[2, 2] * wi2
        N0 = I[0, 0] * dwi0 + I[0, 1] * dwi1 + I[0, 2] * dwi2 + (wi1 * Iw2 - wi2 * Iw1)
        N1 = I[1, 0] * dwi0 + I[1, 1] * dwi1 + I[1, 2] * dwi2 + (wi2 * Iw0 - wi0 * Iw2)
        N2 = I[2, 0] * dwi0 + I[2, 1] * dwi1 + I[2, 2] * dwi2 + (wi0 * Iw1 - wi1 * Iw0)
        # moment about the body origin: N + c × F
        w[i, 3, 0], w[i, 3, 1], w[i, 3, 2] = F0, F1, F2
        w[i, 4, 0] = N0 + (c1 * F2 - c2 * F1)
        w[i, 4, 1] = N1 + (c2 * F0 - c0 * F2)
        w[i, 4, 2] = N2 + (c0 * F1 - c1 * F0)
    # backward pass: project, then pass to the parent (f_p += R f, n_p += R n + t × R f)
    for i in range(n - 1, -1, -1):
        z0, z1, z2 = axis[i, 0], axis[i, 1], axis[i, 2]
        if kind[i] == 0:
            out[i] = z0 * w[i, 4, 0] + z1 * w[i, 4, 1] + z2 * w[i, 4, 2] + armature[i] * ddq[i]
        else:
            out[i] = z0 * w[i, 3, 0] + z1 * w[i, 3, 1] + z2 * w[i, 3, 2] + armature[i] * ddq[i]
        p = parent[i]
        if p >= 0:
            Ri = w[i, 5:8]
            f0 = Ri[0, 0] * w[i, 3, 0] + Ri[0, 1] * w[i, 3, 1] + Ri[0, 2] * w[i, 3, 2]
            f1 = Ri[1, 0] * w[i, 3, 0] + Ri[1, 1] * w[i, 3, 1] + Ri[1, 2] * w[i, 3, 2]
            f2 = Ri[2, 0] * w[i, 3, 0] + Ri[2, 1] * w[i, 3, 1] + Ri[2, 2] * w[i, 3, 2]
            m0 = Ri[0, 0] * w[i, 4, 0] + Ri[0, 1] * w[i, 4, 1] + Ri[0, 2] * w[i, 4, 2]
            m1 = Ri[1, 0] * w[i, 4, 0] + Ri[1, 1] * w[i, 4, 1] + Ri[1, 2] * w[i, 4, 2]
            m2 = Ri[2, 0] * w[i, 4, 0] + Ri[2, 1] * w[i, 4, 1] + Ri[2, 2] * w[i, 4, 2]
            t0, t1, t2 = w[i, 8, 0], w[i, 8, 1], w[i, 8, 2]
            w[p, 3, 0] += f0
            w[p, 3, 1] += f1
            w[p, 3, 2] += f2
            w[p, 4, 0] += m0 + (t1 * f2 - t2 * f1)
            w[p, 4, 1] += m1 + (t2 * f0 - t0 * f2)
            w[p, 4, 2] += m2 + (t0 * f1 - t1 * f0)


@jit
def _mass_and_bias(parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, q, dq, M,
                   bias_out, work, unit, col):
    """``M(q)`` column by column (RNEA with q̇ = 0, no gravity, q̈ = e_j) and the bias (RNEA with q̈ = 0)."""
    n = q.shape[0]
    yes = n >= 0  # run-time flags: literal True/False would compile rnea once for each
    no = not yes
    for j in range(n):
        unit[j] = 0.0
    rnea(parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, q, dq, unit, yes, yes,
         bias_out, work)
    for j in range(n):
        unit[j] = 1.0
        rnea(parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, q, dq, unit, no, no,
             col, work, j)
        unit[j] = 0.0
        for r in range(n):
            M[r, j] = col[r]


@jit
def _solve_spd(M, rhs, out, L):
    """``M x = rhs`` for symmetric positive definite M by Cholesky (the lower triangle of M is used)."""
    n = rhs.shape[0]
    for j in range(n):
        total = M[j, j]
        for k in range(j):
            total -= L[j, k] * L[j, k]
        if not total > 0.0:
            for r in range(n):
                out[r] = math.nan
            return
        d = math.sqrt(total)
        L[j, j] = d
        for r in range(j + 1, n):
            total = M[r, j]
            for k in range(j):
                total -= L[r, k] * L[j, k]
            L[r, j] = total / d
    for r in range(n):
        total = rhs[r]
        for k in range(r):
            total -= L[r, k] * out[k]
        out[r] = total / L[r, r]
    for r in range(n - 1, -1, -1):
        total = out[r]
        for k in range(r + 1, n):
            total -= L[k, r] * out[k]
        out[r] = total / L[r, r]


@jit
def _accel(model, q, dq, torque, out, ws):
    """``q̈ = M(q)⁻¹ (torque − C q̇ − G)`` of the plant (20) for one member."""
    parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, closed = model
    if closed[0] > 0.0:  # the two-link arm in closed form
        out[0], out[1] = two_link_acceleration(closed[1], closed[2], closed[3], closed[4], closed[5], closed[6],
                                               closed[7], q[0], q[1], dq[0], dq[1], torque[0], torque[1])
        return
    M, L, work, bias_v, unit, col, rhs = ws
    _mass_and_bias(parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, q, dq, M, bias_v,
                   work, unit, col)
    for r in range(q.shape[0]):
        rhs[r] = torque[r] - bias_v[r]
    _solve_spd(M, rhs, out, L)


@jit
def _workspace(n):
    return (np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, 10, 3)), np.zeros(n), np.zeros(n), np.zeros(n),
            np.zeros(n))


@jit
def _dynamics_rows(model, q, dq, torque, what):
    """Rows of M (what 0, ``(B, n, n)``), the bias (1) or q̈ (2) for a batch of states."""
    B, n = q.shape
    ws = _workspace(n)
    out_m = np.empty((B, n, n)) if what == 0 else np.empty((0, n, n))
    out_v = np.empty((B, n))
    for b in range(B):
        parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, closed = model
        M, L, work, bias_v, unit, col, rhs = ws
        if what == 2:
            _accel(model, q[b], dq[b], torque[b], out_v[b], ws)
        else:
            _mass_and_bias(parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, q[b],
                           dq[b], M, bias_v, work, unit, col)
            if what == 0:
                for r in range(n):
                    for c in range(n):
                        out_m[b, r, c] = M[r, c] if r >= c else M[c, r]
            out_v[b] = bias_v
    return out_m, out_v


def mass_matrix(model, q):
    """``M(q)`` ``(B, n, n)`` of a :class:`RigidBodyModel` (armature included) by RNEA columns.

    Parameters
    ----------
    model : RigidBodyModel
    q : numpy.ndarray
        ``(B, n)``.

    Returns
    -------
    numpy.ndarray
    """
    q = np.ascontiguousarray(q, dtype=float)
    return _dynamics_rows(model.arrays(), q, q, q, 0)[0]


def bias(model, q, dq):
    """``C(q, q̇) q̇ + G(q)`` ``(B, n)`` of a :class:`RigidBodyModel` (RNEA with q̈ = 0).

    Parameters
    ----------
    model : RigidBodyModel
    q, dq : numpy.ndarray
        ``(B, n)``.

    Returns
    -------
    numpy.ndarray
    """
    q, dq = np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(dq, dtype=float)
    return _dynamics_rows(model.arrays(), q, dq, q, 1)[1]


def forward_dynamics(model, q, dq, torque):
    """``q̈ = M⁻¹(τ − C q̇ − G)`` ``(B, n)`` of a :class:`RigidBodyModel` (the plant (20), torque applied).

    Parameters
    ----------
    model : RigidBodyModel
    q, dq, torque : numpy.ndarray
        ``(B, n)``.

    Returns
    -------
    numpy.ndarray
    """
    q, dq = np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(dq, dtype=float)
    return _dynamics_rows(model.arrays(), q, dq, np.ascontiguousarray(torque, dtype=float), 2)[1]


# ---------------------------------------------------------------- the loops


@jit
def _bad(x, count):
    for i in range(count):
        if not math.isfinite(x[i]):
            return i
    return -1


@jit
def _member_digital(parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, closed, switch, q0, dq0, c0, P, variant, eta_scheme, sigma_scheme, rbf_alpha, rbf_beta,
                    rbf_gamma, qd, dqd, ddqd, tau_d, h, m, steps, every, dq_max, out_q, out_dq, out_ddq, out_tau,
                    out_tau_sat, out_state, b, fail):
    """One member of the digital loop (ZOH, ``m`` RK4 sub-steps); rows every ``every`` steps; ``fail`` gets the divergence."""
    n = q0.shape[0]
    ws = _workspace(n)
    q, dq, c = q0.copy(), dq0.copy(), c0.copy()
    tau, new_c, law_c = np.empty(n), np.empty(2 * n), np.empty(2 * n)
    tau_sat, torque, a1 = np.empty(n), np.empty(n), np.empty(n)
    x, xs, k1, k2, k3, k4 = (np.empty(2 * n), np.empty(2 * n), np.empty(2 * n), np.empty(2 * n), np.empty(2 * n),
                             np.empty(2 * n))
    acc = np.empty(n)
    active = 0
    hs = h / m
    half, sixth = 0.5 * hs, hs / 6.0
    for k in range(steps + 1):
        while active < switch.shape[0] and k >= switch[active]:
            active += 1
        model = (parent[active], kind[active], axis[active], rotation[active], translation[active], mass[active],
                 com[active], inertia[active], armature[active], gravity[active], closed[active])
        j0 = 2 * m * k
        law_period(variant, eta_scheme, sigma_scheme, q, dq, qd[j0], dqd[j0], ddqd[j0], c, P, rbf_alpha, rbf_beta,
                   rbf_gamma, h, tau, new_c, law_c)
        bad = _bad(tau, n)
        if bad >= 0:
            fail[0], fail[1], fail[2] = k * h, bad, 2
            return
        bad = _bad(new_c, 2 * n)
        if bad >= 0:
            fail[0], fail[1], fail[2] = k * h, bad % n, 3
            return
        for i in range(n):
            tau_sat[i] = min(max(tau[i], -P[i, _P_TMAX]), P[i, _P_TMAX])  # (20), held over the period
            torque[i] = tau_sat[i] - tau_d[j0, i]
        _accel(model, q, dq, torque, a1, ws)
        bad = _bad(a1, n)
        if bad >= 0:
            fail[0], fail[1], fail[2] = k * h, bad, 1
            return
        if k % every == 0:  # outputs are (B, rows, ·), member-contiguous; an empty one is not kept
            row = k // every
            for i in range(n):
                if out_q.shape[1] > 0:
                    out_q[b, row, i], out_dq[b, row, i] = q[i], dq[i]
                if out_ddq.shape[1] > 0:
                    out_ddq[b, row, i] = a1[i]
                if out_tau.shape[1] > 0:
                    out_tau[b, row, i], out_tau_sat[b, row, i] = tau[i], tau_sat[i]
            if out_state.shape[1] > 0:
                for i in range(2 * n):
                    out_state[b, row, i] = law_c[i]
            fail[3] = row + 1
        if k == steps:
            return
        for i in range(n):
            x[i], x[n + i] = q[i], dq[i]
        for sub in range(m):
            j = j0 + 2 * sub
            if sub > 0:
                for i in range(n):
                    torque[i] = tau_sat[i] - tau_d[j, i]
                _accel(model, x[:n], x[n:], torque, a1, ws)
            for i in range(n):
                k1[i], k1[n + i] = x[n + i], a1[i]
                xs[i], xs[n + i] = x[i] + half * k1[i], x[n + i] + half * k1[n + i]
                torque[i] = tau_sat[i] - tau_d[j + 1, i]
            _accel(model, xs[:n], xs[n:], torque, acc, ws)
            for i in range(n):
                k2[i], k2[n + i] = xs[n + i], acc[i]
                xs[i], xs[n + i] = x[i] + half * k2[i], x[n + i] + half * k2[n + i]
            _accel(model, xs[:n], xs[n:], torque, acc, ws)
            for i in range(n):
                k3[i], k3[n + i] = xs[n + i], acc[i]
                xs[i], xs[n + i] = x[i] + hs * k3[i], x[n + i] + hs * k3[n + i]
                torque[i] = tau_sat[i] - tau_d[j + 2, i]
            _accel(model, xs[:n], xs[n:], torque, acc, ws)
            for i in range(n):
                k4[i], k4[n + i] = xs[n + i], acc[i]
            for i in range(2 * n):
                x[i] = x[i] + sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        bad = _bad(x, 2 * n)
        if bad >= 0:
            fail[0], fail[1], fail[2] = (k + 1) * h, bad % n, 0 if bad < n else 1
            return
        for i in range(n):
            q[i], dq[i] = x[i], x[n + i]
            if dq_max > 0 and abs(dq[i]) > dq_max:
                fail[0], fail[1], fail[2] = (k + 1) * h, i, 4
                return
        for i in range(2 * n):
            c[i] = new_c[i]


@jit
def _member_continuous(parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, closed, switch, q0, dq0, c0, P, variant, rbf_alpha, rbf_beta, rbf_gamma, qd, dqd, ddqd, tau_d,
                       h, steps, every, dq_max, out_q, out_dq, out_ddq, out_tau, out_tau_sat, out_state, b, fail):
    """One member of the continuous loop: classical RK4 with σ̂, η in the ODE and the law in every stage."""
    n = q0.shape[0]
    ws = _workspace(n)
    N = 4 * n
    y, ys = np.empty(N), np.empty(N)
    kk = np.empty((4, N))
    tau, rate, torque, acc = np.empty(n), np.empty(2 * n), np.empty(n), np.empty(n)
    for i in range(n):
        y[i], y[n + i] = q0[i], dq0[i]
    for i in range(2 * n):
        y[2 * n + i] = c0[i]
    active = 0
    for k in range(steps + 1):
        while active < switch.shape[0] and k >= switch[active]:
            active += 1
        model = (parent[active], kind[active], axis[active], rotation[active], translation[active], mass[active],
                 com[active], inertia[active], armature[active], gravity[active], closed[active])
        for stage in range(4):
            if stage == 0:
                for i in range(N):
                    ys[i] = y[i]
                j = 2 * k
            elif stage == 3:
                for i in range(N):
                    ys[i] = y[i] + h * kk[2, i]
                j = 2 * k + 2
            else:
                for i in range(N):
                    ys[i] = y[i] + 0.5 * h * kk[stage - 1, i]
                j = 2 * k + 1
            law_rate(variant, ys[:n], ys[n:2 * n], qd[j], dqd[j], ddqd[j], ys[2 * n:], P, rbf_alpha, rbf_beta,
                     rbf_gamma, tau, rate)
            bad = _bad(tau, n)
            if bad >= 0:
                fail[0], fail[1], fail[2] = (k * h if stage == 0 else (k + 1) * h), bad, 2
                return
            bad = _bad(rate, 2 * n)
            if bad >= 0:
                fail[0], fail[1], fail[2] = (k * h if stage == 0 else (k + 1) * h), bad % n, 3
                return
            for i in range(n):
                torque[i] = min(max(tau[i], -P[i, _P_TMAX]), P[i, _P_TMAX]) - tau_d[j, i]  # (20)
            _accel(model, ys[:n], ys[n:2 * n], torque, acc, ws)
            bad = _bad(acc, n)
            if bad >= 0:
                fail[0], fail[1], fail[2] = (k * h if stage == 0 else (k + 1) * h), bad, 1
                return
            for i in range(n):
                kk[stage, i], kk[stage, n + i] = ys[n + i], acc[i]
            for i in range(2 * n):
                kk[stage, 2 * n + i] = rate[i]
            if stage == 0:
                if k % every == 0:
                    row = k // every
                    for i in range(n):
                        if out_q.shape[1] > 0:
                            out_q[b, row, i], out_dq[b, row, i] = y[i], y[n + i]
                        if out_ddq.shape[1] > 0:
                            out_ddq[b, row, i] = acc[i]
                        if out_tau.shape[1] > 0:
                            out_tau[b, row, i] = tau[i]
                            out_tau_sat[b, row, i] = min(max(tau[i], -P[i, _P_TMAX]), P[i, _P_TMAX])
                    if out_state.shape[1] > 0:
                        for i in range(2 * n):
                            out_state[b, row, i] = y[2 * n + i]
                    fail[3] = row + 1
                if k == steps:
                    return
        for i in range(N):
            y[i] = y[i] + h / 6.0 * (kk[0, i] + 2.0 * kk[1, i] + 2.0 * kk[2, i] + kk[3, i])
        bad = _bad(y, N)
        if bad >= 0:
            fail[0], fail[1] = (k + 1) * h, bad % n
            fail[2] = 0 if bad < n else (1 if bad < 2 * n else 3)
            return
        for i in range(n):
            if dq_max > 0 and abs(y[n + i]) > dq_max:
                fail[0], fail[1], fail[2] = (k + 1) * h, i, 4
                return


@njit(cache=_CACHE, error_model="numpy", nogil=True)
def _run_digital(parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, closed, switch, q0, dq0, c0, P, variant, eta_scheme, sigma_scheme, rbf_alpha, rbf_beta, rbf_gamma,
                 qd, dqd, ddqd, tau_d, h, m, steps, every, dq_max, out_q, out_dq, out_ddq, out_tau, out_tau_sat,
                 out_state, fail, first, stride):
    for b in range(first, q0.shape[0], stride):
        _member_digital(parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, closed,
                        switch, q0[b], dq0[b], c0[b], P[b], variant, eta_scheme, sigma_scheme, rbf_alpha,
                        rbf_beta, rbf_gamma, qd, dqd, ddqd, tau_d, h, m, steps, every, dq_max, out_q, out_dq, out_ddq,
                        out_tau, out_tau_sat, out_state, b, fail[b])


@njit(cache=_CACHE, error_model="numpy", nogil=True)
def _run_continuous(parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, closed, switch, q0, dq0, c0, P, variant, rbf_alpha, rbf_beta, rbf_gamma, qd, dqd, ddqd, tau_d, h,
                    steps, every, dq_max, out_q, out_dq, out_ddq, out_tau, out_tau_sat, out_state, fail, first, stride):
    for b in range(first, q0.shape[0], stride):
        _member_continuous(parent, kind, axis, rotation, translation, mass, com, inertia, armature, gravity, closed,
                           switch, q0[b], dq0[b], c0[b], P[b], variant, rbf_alpha, rbf_beta, rbf_gamma, qd,
                           dqd, ddqd, tau_d, h, steps, every, dq_max, out_q, out_dq, out_ddq, out_tau, out_tau_sat,
                           out_state, b, fail[b])


#: The loops' outputs, in order: the ``(q, q̇)`` pair, q̈, the ``(τ, sat τ)`` pair and the law state.
OUTPUTS = ("q", "ddq", "tau", "state")


def _outputs(rows, B, n, keep=OUTPUTS):
    """Preallocated NaN outputs ``(B, rows, ·)`` (empty ``(B, 0, ·)`` for a group not in ``keep``) and the
    per-member failure array ``(B, 4)``: time, joint, reason (NaN: none), rows written."""
    def make(group, width):
        return np.full((B, rows if group in keep else 0, width), np.nan)

    outs = (make("q", n), make("q", n), make("ddq", n), make("tau", n), make("tau", n), make("state", 2 * n))
    fail = np.full((B, 4), np.nan)
    fail[:, 3] = 0
    return outs, fail


def run_digital(models, switch, q0, dq0, c0, P, variant, eta_scheme, sigma_scheme, rbf, grid, tau_d, h, m, steps,
                every, dq_max, keep=OUTPUTS):
    """The digital closed loop for a batch (module docstring): ``(q, dq, ddq, tau, tau_sat, law_state), fail``.

    Parameters
    ----------
    models : tuple of tuple
        :meth:`RigidBodyModel.arrays` of the arm and of each event's arm.
    switch : numpy.ndarray
        ``(E,)`` int, the first step of each event's arm.
    q0, dq0 : numpy.ndarray
        ``(B, n)``.
    c0 : numpy.ndarray
        ``(B, 2n)`` ``[σ̂(0), η(0)]``.
    P : numpy.ndarray
        ``(B, n, len(PARAMETERS))``.
    variant : int
        0..3: drive g / sat, without / with (64).
    eta_scheme, sigma_scheme : int
        :data:`SCHEMES` codes.
    rbf : tuple
        ``(α, β, γ)`` of :func:`pptnc_proof.dynamics.network.diagonal_coefficients`.
    grid : tuple of numpy.ndarray
        ``(q_d, ẏ_d, ÿ_d)`` ``(2mN + 1, n)`` on the half-sub-step grid.
    tau_d : numpy.ndarray
        ``(2mN + 1, n)`` disturbance on the same grid.
    h : float
        Control period.
    m, steps, every : int
        Sub-steps, control steps N, record stride.
    dq_max : float
        Divergence bound on ``|q̇|`` (0: none).
    keep : tuple of str, optional
        The output groups to store (:data:`OUTPUTS`); the others come back empty.

    Returns
    -------
    outputs : tuple of numpy.ndarray
        ``(q, q̇, q̈, τ, sat τ, law state)`` as ``(B, N/every + 1, ·)`` arrays (the state ``2n`` wide), NaN
        after a member's divergence.
    fail : numpy.ndarray
        ``(B, 4)`` ``(time, joint, reason code, rows written)`` per member; the first three NaN when it ran
        to the end.
    """
    B, n = q0.shape
    outs, fail = _outputs(steps // every + 1, B, n, keep)
    _in_threads(_run_digital, B, (*_stack(models), np.asarray(switch, dtype=np.int64), _c(q0), _c(dq0), _c(c0),
                                  _c(P), int(variant), int(eta_scheme), int(sigma_scheme), float(rbf[0]), _c(rbf[1]),
                                  _c(rbf[2]), _c(grid[0]), _c(grid[1]), _c(grid[2]), _c(tau_d), float(h), int(m),
                                  int(steps), int(every), float(dq_max or 0.0), *outs, fail))
    return outs, fail


def run_continuous(models, switch, q0, dq0, c0, P, variant, rbf, grid, tau_d, h, steps, every, dq_max, keep=OUTPUTS):
    """The continuous closed loop (classical RK4, law in every stage) for a batch; as :func:`run_digital`.

    Parameters
    ----------
    models, switch, q0, dq0, c0, P, variant, rbf, grid, tau_d, h, steps, every, dq_max, keep
        As :func:`run_digital` (``grid`` and ``tau_d`` on the half-step grid, ``2N + 1`` rows).

    Returns
    -------
    outputs : tuple of numpy.ndarray
    fail : numpy.ndarray
    """
    B, n = q0.shape
    outs, fail = _outputs(steps // every + 1, B, n, keep)
    _in_threads(_run_continuous, B, (*_stack(models), np.asarray(switch, dtype=np.int64), _c(q0), _c(dq0), _c(c0),
                                     _c(P), int(variant), float(rbf[0]), _c(rbf[1]), _c(rbf[2]), _c(grid[0]),
                                     _c(grid[1]), _c(grid[2]), _c(tau_d), float(h), int(steps), int(every),
                                     float(dq_max or 0.0), *outs, fail))
    return outs, fail


def threads():
    """How many threads a batch is split over: ``NUMBA_NUM_THREADS`` if set, else the usable cores.

    Returns
    -------
    int
    """
    if os.environ.get("NUMBA_NUM_THREADS"):
        return max(1, numba.config.NUMBA_NUM_THREADS)
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1))


def _in_threads(loop, B, args):
    """Run ``loop(*args, first, stride)`` over members ``first, first + stride, …`` in ``stride`` threads.

    The members are interleaved (member b on thread ``b mod stride``), so a thread whose members diverge early
    does not leave the other with the rest; each member writes only its own rows, so the result does not depend
    on the split.
    """
    workers = min(B, threads())
    if workers <= 1:
        loop(*args, 0, 1)
        return
    with ThreadPoolExecutor(workers) as pool:
        for done in [pool.submit(loop, *args, first, workers) for first in range(workers)]:
            done.result()


def _c(x):
    return np.ascontiguousarray(x, dtype=float)


def _stack(models):
    """The arm arrays of every model stacked on a leading axis (one row per arm: the arm, then each event's)."""
    return tuple(np.ascontiguousarray(np.stack([model[i] for model in models])) for i in range(11))


# ---------------------------------------------------------------- the law on rows (the controller's batch functions)


@njit(cache=_CACHE, error_model="numpy")
def _law_rows(variant, q, dq, qd, dqd, ddqd, state, P, rbf_alpha, rbf_beta, rbf_gamma, out):
    M, n = q.shape
    for r in range(M):
        psi2 = psi_norm2(q[r], dq[r], qd[r], dqd[r], ddqd[r], rbf_alpha, rbf_beta, rbf_gamma)
        for i in range(n):
            p = P[r if P.shape[0] > 1 else 0]
            sigma_hat, eta = state[r, i], state[r, n + i]
            e1 = q[r, i] - qd[r, i]  # (25)
            bar1, xi1 = virtual(e1, p[i, _P_S], p[i, _P_K1], p[i, _P_C1], p[i, _P_L1])
            slope = xi1_slope(e1, p[i, _P_S], p[i, _P_K1], p[i, _P_C1], p[i, _P_L1])
            s2, kappa, network, bar2, tau, drive, g_tau = eta_part(variant, dq[r, i] - dqd[r, i] - xi1, sigma_hat,
                                                                   psi2, eta, p, i)
            lin, cub = sigma_leak(p[i, _P_S], p[i, _P_R1], p[i, _P_R2], p[i, _P_LAM])
            out[0, r, i] = e1
            out[1, r, i] = bar1
            out[2, r, i] = xi1
            out[3, r, i] = slope * (dq[r, i] - dqd[r, i])
            out[4, r, i] = s2
            out[5, r, i] = bar2
            out[6, r, i] = psi2
            out[7, r, i] = g_tau
            out[8, r, i] = kappa
            out[9, r, i] = tau
            out[10, r, i] = drive
            out[11, r, i] = network
            out[12, r, i] = sigma_drive(s2, psi2, p[i, _P_A], p[i, _P_LAM]) - (lin * sigma_hat + cub * sigma_hat ** 3)
            out[13, r, i] = -kappa + (drive - tau)


#: Rows of :func:`law_rows`'s output, in order.
LAW_ROWS = ("e1", "xi1_bar", "xi1", "xi1_dot", "s2", "xi2_bar", "psi_norm2", "g_tau", "kappa_eta", "tau", "drive",
            "network_term", "sigma_hat_dot", "eta_dot")


def law_rows(variant, q, dq, grid, state, P, rbf):
    """The law's signals at ``M`` states: a dict of :data:`LAW_ROWS` ``(M, n)`` arrays.

    Parameters
    ----------
    variant : int
    q, dq : numpy.ndarray
        ``(M, n)``.
    grid : tuple of numpy.ndarray
        ``(q_d, ẏ_d, ÿ_d)`` ``(M, n)``.
    state : numpy.ndarray
        ``(M, 2n)``.
    P : numpy.ndarray
        ``(M, n, len(PARAMETERS))``.
    rbf : tuple

    Returns
    -------
    dict of str to numpy.ndarray
    """
    q = _c(q)
    out = np.empty((len(LAW_ROWS),) + q.shape)
    _law_rows(int(variant), q, _c(dq), _c(grid[0]), _c(grid[1]), _c(grid[2]), _c(state), _c(P), float(rbf[0]),
              _c(rbf[1]), _c(rbf[2]), out)
    return dict(zip(LAW_ROWS, out))


@njit(cache=_CACHE, error_model="numpy")
def _digital_rows(variant, eta_scheme, sigma_scheme, q, dq, qd, dqd, ddqd, state, P, rbf_alpha, rbf_beta, rbf_gamma, h,
                  tau, new_state, law_state):
    for r in range(q.shape[0]):
        law_period(variant, eta_scheme, sigma_scheme, q[r], dq[r], qd[r], dqd[r], ddqd[r], state[r], P[r if P.shape[0] > 1 else 0], rbf_alpha,
                   rbf_beta, rbf_gamma, h, tau[r], new_state[r], law_state[r])


def digital_rows(variant, eta_scheme, sigma_scheme, q, dq, grid, state, P, rbf, h):
    """One control period of the law at ``M`` samples: ``(τ held, new state, law state)``.

    Parameters
    ----------
    variant, eta_scheme, sigma_scheme : int
    q, dq : numpy.ndarray
        ``(M, n)``.
    grid : tuple of numpy.ndarray
        ``(M, n)`` each.
    state : numpy.ndarray
        ``(M, 2n)``.
    P : numpy.ndarray
        ``(M, n, len(PARAMETERS))``.
    rbf : tuple
    h : float

    Returns
    -------
    tuple of numpy.ndarray
    """
    q = _c(q)
    tau, new_state, law_state = np.empty(q.shape), np.empty(np.shape(state)), np.empty(np.shape(state))
    _digital_rows(int(variant), int(eta_scheme), int(sigma_scheme), q, _c(dq), _c(grid[0]), _c(grid[1]), _c(grid[2]),
                  _c(state), _c(P), float(rbf[0]), _c(rbf[1]), _c(rbf[2]), float(h), tau, new_state, law_state)
    return tau, new_state, law_state


def continuous_rows(variant, q, dq, grid, state, P, rbf):
    """τ and ``[σ̂̇, η̇]`` of the continuous law at ``M`` states (from :func:`law_rows`).

    Parameters
    ----------
    variant : int
    q, dq, grid, state, P, rbf
        As :func:`law_rows`.

    Returns
    -------
    tau, state_dot : numpy.ndarray
    """
    rows = law_rows(variant, q, dq, grid, state, P, rbf)
    return rows["tau"], np.concatenate((rows["sigma_hat_dot"], rows["eta_dot"]), axis=1)
