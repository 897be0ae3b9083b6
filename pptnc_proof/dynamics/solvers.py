"""Exact backward-Euler updates of the PPTNC law's internal states σ̂ (30) and η (34).

Sai, Xu & Zhang 2023, eqs. (30), (34) [recon], in the digital form: the law
runs once per control period ``h`` with zero-order hold on τ, and σ̂, η are
advanced by backward Euler; each update is a scalar equation per joint,
solved exactly, vectorised over ``(B, n)``:

- the cubic of (30) in closed form (hyperbolic Cardano) with a Newton polish
  (:func:`solve_sigma_hat_backward_euler`);
- the *held* update of (34), with the forcing ``g(τ_k) − τ_k`` frozen at the
  sampled torque: a monotone equation, solved by Newton from a tight upper
  bound with a per-entry certificate (:func:`solve_eta_backward_euler`);
- the *implicit* update of (34), with the torque evaluated at the new state
  ``τ(η_{k+1})`` (``s2 = A − η_{k+1}``): a scalar equation with a provable
  bracket ``[A, η_L]``, solved by safeguarded regula falsi down to adjacent
  floating-point numbers (:func:`solve_eta_implicit`).
"""

import math

import numpy as np

__all__ = [
    "solve_sigma_hat_backward_euler",
    "solve_eta_backward_euler",
    "sigma_hat_constants",
    "solve_sigma_hat",
    "eta_constants",
    "solve_eta",
    "solve_eta_implicit",
    "brent",
]

_NEWTON_ITERATIONS = 100
_ETA_EXTRA_ITERATIONS = 6


def _ndim(x):
    """``np.ndim`` for the hot path (a Python float has no ``ndim``: 0, without numpy's conversion)."""
    return getattr(x, "ndim", 0)


def _monotone_newton(phi, dphi, start):
    """Newton iterations from an upper bound of the root of a convex increasing function.

    From ``start ≥ root`` Newton's iterates decrease monotonically to the root
    (convexity), so no step overshoots. An entry stops (is frozen) once its
    step is below 4 ulp, so each entry's result does not depend on the other
    entries of the batch; at most 100 iterations. The fallback of the fast
    solves below for the rare entries they do not certify.
    """
    x = start
    tol = 4 * np.finfo(float).eps
    active = np.ones(np.shape(x), dtype=bool)
    for _ in range(_NEWTON_ITERATIONS):
        step = phi(x) / dphi(x)
        step = np.where(np.isfinite(step) & active, step, 0.0)
        new = np.maximum(x - step, 0.0)
        active &= np.abs(new - x) > tol * np.abs(x)
        x = new
        if not active.any():
            break
    return x


def solve_sigma_hat_backward_euler(sigma_hat, drive, h, s, r1, r2, lam):
    """Backward-Euler update of the adaptive law (30) [recon], solved exactly.

    Solves ``x = σ̂_k + h (drive − s (r1 x + (r2/λ) x³))`` with
    ``drive = λ/(2a²) s2² ‖Ψ‖²``, i.e. the monotone cubic
    ``A x³ + B x = C`` with ``A = h s r2/λ ≥ 0``, ``B = 1 + h s r1 > 0``,
    ``C = σ̂_k + h·drive``. Its one real root in closed form (hyperbolic form
    of Cardano's formula for a depressed cubic with positive linear
    coefficient)::

        x = 2 √(B/(3A)) · sinh( asinh( (3C/(2B)) √(3A/B) ) / 3 )

    followed by one Newton polish; the result is certified by its Newton
    step (``|Δ| ≤ 1e-8 |x|`` ⇒ relative error ``≲ 1e-16`` after the polish,
    quadratic convergence) and any entry that fails (or is not finite) is
    re-solved by monotone Newton from the upper bound
    ``min(|C|/B, (|C|/A)^{1/3})``. Vectorised, no Python loop per joint
    (Sai, Xu & Zhang 2023, eq. (30) [recon]; docs/reconstruction.md, "Digital form").

    Parameters
    ----------
    sigma_hat, drive : numpy.ndarray
        ``(B, n)`` ``σ̂_k`` and ``λ/(2a²) s2² ‖Ψ‖²`` at the period start.
    h : float
        Control period.
    s, r1, r2, lam : float

    Returns
    -------
    numpy.ndarray
        ``(B, n)`` ``σ̂_{k+1}``.
    """
    C = sigma_hat + h * drive  # (30), backward Euler
    return solve_sigma_hat(C, *sigma_hat_constants(h, s, r1, r2, lam))


def sigma_hat_constants(h, s, r1, r2, lam):
    """``(A, B, 2√(B/(3A)), (3/(2B))√(3A/B))`` of :func:`solve_sigma_hat_backward_euler` (0 factors when A ≤ 0).

    Sai, Xu & Zhang 2023, eq. (30) [recon], backward Euler: ``A = h s r2/λ``,
    ``B = 1 + h s r1``; computed once per control period and gains.

    With per-member parameters (``s`` or ``lam`` an array, e.g. ``(B, 1)``)
    the four constants are arrays of that shape (0 factors where ``A ≤ 0``).

    Parameters
    ----------
    h : float
        Control period.
    s, r1, r2, lam : float or numpy.ndarray
        ``γ/T_c`` and the leakage gains of (30).

    Returns
    -------
    tuple of float (or of numpy.ndarray)
    """
    if _ndim(s) or _ndim(r1) or _ndim(r2) or _ndim(lam):
        return _sigma_hat_constants_array(h, s, r1, r2, lam)
    A = h * s * r2 / lam
    B = 1.0 + h * s * r1
    if A > 0 and B > 0:
        return A, B, 2.0 * math.sqrt(B / (3.0 * A)), 1.5 / B * math.sqrt(3.0 * A / B)
    return A, B, 0.0, 0.0


def _sigma_hat_constants_array(h, s, r1, r2, lam):
    """:func:`sigma_hat_constants` elementwise, for per-member parameters (eq. (30) [recon], backward Euler)."""
    A, B = np.broadcast_arrays(h * np.asarray(s, dtype=float) * r2 / lam, 1.0 + h * np.asarray(s, dtype=float) * r1)
    A, B = A.astype(float), B.astype(float)
    ok = (A > 0) & (B > 0)
    safe_A, safe_B = np.where(ok, A, 1.0), np.where(ok, B, 1.0)
    scale = np.where(ok, 2.0 * np.sqrt(safe_B / (3.0 * safe_A)), 0.0)
    inner = np.where(ok, 1.5 / safe_B * np.sqrt(3.0 * safe_A / safe_B), 0.0)
    return A, B, scale, inner


def solve_sigma_hat(C, A, B, scale, inner):
    """The real root of ``A x³ + B x = C`` (see :func:`solve_sigma_hat_backward_euler`; eq. (30) [recon]).

    Parameters
    ----------
    C : numpy.ndarray
        ``σ̂_k + h·drive``.
    A, B, scale, inner : float
        :func:`sigma_hat_constants`.

    Returns
    -------
    numpy.ndarray
    """
    if _ndim(A) or _ndim(B):
        return _solve_sigma_hat_array(C, A, B, scale, inner)
    if not (A >= 0 and B > 0):  # gains outside the theorem: the cubic may not be monotone
        return _sigma_hat_monotone(C, A, B)
    if A == 0:
        return C / B
    x = scale * np.sinh(np.arcsinh(C * inner) / 3.0)  # Cardano, hyperbolic form
    x2 = x * x
    step = ((A * x2 + B) * x - C) / (3.0 * A * x2 + B)  # Newton polish of A x³ + B x − C
    x = x - step
    certified = np.abs(step) <= 1e-8 * np.abs(x)  # relative error after the polish ≲ 1e-16
    if certified.all():
        return x
    return np.where(certified, x, _sigma_hat_monotone(C, A, B))


def _solve_sigma_hat_array(C, A, B, scale, inner):
    """:func:`solve_sigma_hat` with per-member constants (arrays broadcasting with ``C``; eq. (30) [recon]).

    The same arithmetic entry by entry: Cardano and its certified polish where
    ``A > 0``, ``C/B`` where ``A = 0``, monotone Newton elsewhere or where the
    polish is not certified. When every ``A, B > 0`` (gains inside the
    theorem) the constants broadcast as they are, without masks.
    """
    if (A > 0).all() and (B > 0).all():
        x = scale * np.sinh(np.arcsinh(C * inner) / 3.0)  # Cardano, hyperbolic form
        x2 = x * x
        step = ((A * x2 + B) * x - C) / (3.0 * A * x2 + B)  # Newton polish of A x³ + B x − C
        x = x - step
        certified = np.abs(step) <= 1e-8 * np.abs(x)
        if certified.all():
            return x
        return np.where(certified, x, _sigma_hat_monotone(C, A, B))
    A, B, scale, inner = (np.broadcast_to(x, np.shape(C)) for x in (A, B, scale, inner))
    cardano = (A > 0) & (B > 0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        x = scale * np.sinh(np.arcsinh(C * inner) / 3.0)  # Cardano, hyperbolic form
        x2 = x * x
        step = ((A * x2 + B) * x - C) / (3.0 * A * x2 + B)  # Newton polish of A x³ + B x − C
        x = x - step
        certified = cardano & (np.abs(step) <= 1e-8 * np.abs(x))
        x = np.where((A == 0) & (B > 0), C / np.where(B > 0, B, 1.0), x)
    certified |= (A == 0) & (B > 0)
    if certified.all():
        return x
    return np.where(certified, x, _sigma_hat_monotone(C, A, B))


def _sigma_hat_monotone(C, A, B):
    """``A x³ + B x = C`` by monotone Newton on ``|x|`` from ``min(|C|/B, (|C|/A)^{1/3})`` (eq. (30) [recon])."""
    size = np.abs(C)
    start = size / B
    if _ndim(A):
        start = np.where(A > 0, np.minimum(start, np.cbrt(size / np.where(A > 0, A, 1.0))), start)
    elif A > 0:
        start = np.minimum(start, np.cbrt(size / A))
    root = _monotone_newton(lambda x: A * x ** 3 + B * x - size, lambda x: 3 * A * x * x + B, start)
    return np.sign(C) * root


def _eta_upper_bound(size, lin, six, lin2):
    """``u_q = 2|R|/(lin + √(lin² + 4|R|))`` (root of the quadratic part), capped by ``(|R|/six)^{1/6}``.

    ``u² + lin u + six u⁶ = |R|``: dropping ``six u⁶ ≥ 0`` (or the other terms)
    can only raise the root, so both are upper bounds.
    """
    bound = 2.0 * size / (lin + np.sqrt(lin2 + 4.0 * size))
    if (six > 0).all():
        return np.minimum(bound, (size / six) ** (1 / 6))
    positive = six > 0
    return np.where(positive, np.minimum(bound, (size / np.where(positive, six, 1.0)) ** (1 / 6)), bound)


def solve_eta_backward_euler(eta, forcing, h, s, k2, c2, iterations=2):
    """Backward-Euler update of the auxiliary system (34) [recon], solved exactly.

    Solves ``x + h s (k2 sig^{1/2}(x) + (c2/2) x³) = R`` with
    ``R = η_k + h·forcing`` (``forcing = g(τ) − τ`` or ``sat(τ) − τ``, τ held
    over the period). With ``x = sign(R) u²``, ``u ≥ 0`` solves
    ``φ(u) = u² + lin u + six u⁶ − |R| = 0`` (``lin = h s k2``,
    ``six = h s c2/2``) — convex and increasing in u, so Newton from an upper
    bound converges monotonically. The start is the root of the quadratic
    part, ``2|R|/(lin + √(lin² + 4|R|))``, capped by ``(|R|/six)^{1/6}`` —
    exact when the sextic term is negligible (|η| small, the usual case).
    Every entry gets ``iterations`` (default 2) Newton steps, then up to 6
    more until its last step is below ``1e-8 u`` (relative error then
    ``≲ 2.5e-16``, quadratic convergence with ``φ'' u/φ' ≤ 5``); certified
    entries are frozen, so each entry's result depends on that entry only
    (batch independence). On the bundled scenarios no entry needed more
    than 5 steps; one that is not certified after 8 is re-solved by monotone
    Newton to 4 ulp. Vectorised over batch and
    joints (Sai, Xu & Zhang 2023, eq. (34) [recon]; docs/reconstruction.md, "Digital form").

    Parameters
    ----------
    eta, forcing : numpy.ndarray
        ``(B, n)``.
    h, s : float
    k2, c2 : numpy.ndarray
        ``(n,)`` (or ``(B, n)`` per batch member).
    iterations : int, optional
        Fixed Newton steps before the certificate.

    Returns
    -------
    numpy.ndarray
        ``(B, n)`` ``η_{k+1}``.
    """
    R = eta + h * forcing  # (34), backward Euler
    return solve_eta(R, *eta_constants(h, s, k2, c2), iterations=iterations)


def eta_constants(h, s, k2, c2):
    """``(lin, six, lin², monotone)`` of :func:`solve_eta_backward_euler` for one period and gains.

    Sai, Xu & Zhang 2023, eq. (34) [recon], backward Euler: ``lin = h s k2``,
    ``six = h s c2/2``; ``monotone`` is False for gains outside the theorem.

    Parameters
    ----------
    h : float
        Control period.
    s : float or numpy.ndarray
        ``γ/T_c`` (``(B, 1)`` with per-member parameters).
    k2, c2 : numpy.ndarray
        ``(n,)`` gains, or ``(B, n)`` per batch member (the constants are
        then ``(B, n)`` and broadcast over the rows).

    Returns
    -------
    tuple
    """
    lin = h * s * np.asarray(k2, dtype=float)
    six = h * s * 0.5 * np.asarray(c2, dtype=float)
    return lin, six, lin * lin, bool((lin > 0).all() and (six >= 0).all())


def solve_eta(R, lin, six, lin2, monotone, iterations=2):
    """``x + h s (k2 sig^{1/2}(x) + (c2/2) x³) = R`` (see :func:`solve_eta_backward_euler`; eq. (34) [recon]).

    Parameters
    ----------
    R : numpy.ndarray
        ``(B, n)`` right-hand side ``η_k + h·forcing``.
    lin, six, lin2 : numpy.ndarray
        :func:`eta_constants`.
    monotone : bool
        :func:`eta_constants`.
    iterations : int, optional
        Fixed Newton steps before the certificate.

    Returns
    -------
    numpy.ndarray
    """
    size = np.abs(R)
    if not monotone:  # gains outside the theorem
        return _eta_monotone(R, size, lin, six)
    start = _eta_upper_bound(size, lin, six, lin2)
    u, step = start, None
    for _ in range(iterations):
        step = _eta_newton_step(u, size, lin, six)
        u = u - step
    done = np.abs(step) <= 1e-8 * u if step is not None else size == 0
    for _ in range(_ETA_EXTRA_ITERATIONS):
        if done.all():
            break
        step = _eta_newton_step(u, size, lin, six)
        np.subtract(u, step, out=u, where=~done)  # certified entries are left alone (batch independence)
        done |= np.abs(step) <= 1e-8 * u
    x = np.sign(R) * u * u
    if not done.all():
        x = np.where(done, x, _eta_monotone(R, size, lin, six))
    return x


def _eta_newton_step(u, size, lin, six):
    """Newton step ``φ(u)/φ'(u)`` for ``φ(u) = u² + lin u + six u⁶ − |R|`` (eq. (34) [recon], backward Euler).

    With ``t = six u⁵`` and ``w = u + lin + t``: ``φ = u w − |R|``, ``φ' = w + u + 5t``.
    """
    u2 = u * u
    t = six * (u2 * u2 * u)
    w = u + lin + t
    return (u * w - size) / (w + u + 5.0 * t)


def _eta_monotone(R, size, lin, six):
    """``u² + lin u + six u⁶ = |R|`` by monotone Newton from ``min(√|R|, |R|/lin, (|R|/six)^{1/6})`` (eq. (34) [recon])."""
    lin = np.broadcast_to(lin, size.shape)
    six = np.broadcast_to(six, size.shape)
    start = np.sqrt(size)
    start = np.where(lin > 0, np.minimum(start, size / np.where(lin > 0, lin, 1.0)), start)
    start = np.where(six > 0, np.minimum(start, (size / np.where(six > 0, six, 1.0)) ** (1 / 6)), start)
    u = _monotone_newton(lambda u: u * u + lin * u + six * u ** 6 - size,
                         lambda u: 2 * u + lin + 6 * six * u ** 5, start)
    return np.sign(R) * u * u


# ---------------------------------------------------------------- the implicit update of (34)

#: Iteration cap of :func:`solve_eta_implicit` (never reached for a finite ``rate``: the bracket
#: halves at least every other iteration, and 4 ulp of a root are reached from any finite bracket).
_IMPLICIT_ITERATIONS = 300
_EPS = np.finfo(float).eps
#: ``|G|`` below this many eps times the sum of the magnitudes of its terms is at rounding level.
_ROUNDING = 8.0
#: Secant steps after the chord step in the local phase of solve_eta_implicit.
_LOCAL_STEPS = 5
#: A secant step ``d_n`` is taken without evaluating G at its end when the secant's predicted error there,
#: ``C e_n e_{n-1} ≈ d_n² / d_{n-2}`` (``e_{n+1} ≈ C e_n e_{n-1}``, step sizes for errors), is at most
#: ``2 eps |v|`` — and only in the asymptotic regime: ``d_n ≤ 1e-6 |v|`` after a residual that fell by at
#: least ``_SETTLED_DECREASE``.
_SETTLED_STEP = 1e-6
_SETTLED_DECREASE = 1e-3
#: A cliff narrower than this fraction of the bracket is probed first (solve_eta_implicit).
_CLIFF = 1e-6
#: Probes at these multiples of the cliff's width l2/|κ_η(A)| from A (tanh of 1 and of 40).
_CLIFF_PROBES = (1.0, 40.0)
_TINY = np.finfo(float).tiny


def _sig_half(x):
    """``sig^{1/2}(x)``: the variable in which κ_η of (34) is smooth at 0."""
    return np.copysign(np.sqrt(np.abs(x)), x)


def _unsig_half(v):
    """The inverse of :func:`_sig_half`, ``sign(v) v²``."""
    return np.copysign(v * v, v)


def brent(G, a, fa, b, fb, c, fc, done=None, ftol=None, xrtol=2 * _EPS, xatol=4 * _TINY,
          max_iterations=_IMPLICIT_ITERATIONS):
    """Vectorised Brent root bracketing (zeroin: secant and inverse quadratic interpolation, bisection fallback).

    R. P. Brent, *Algorithms for Minimization without Derivatives* (1973),
    ch. 4 (the algorithm of ``scipy.optimize.brentq``), run on arrays: ``b``
    is the best point so far, ``a`` the previous one, ``c`` the contrapoint
    (``fb`` and ``fc`` of opposite signs). An interpolation step is taken
    only when it stays well inside the bracket and shrinks faster than the
    step before last, otherwise a bisection; a step is never shorter than
    ``tol = 2 xrtol |b| + xatol`` toward ``c``, so once ``b`` is within
    ``tol`` of the root the next point lands on the other side and closes the
    bracket. An entry stops when the bracket ``[b, c]`` is shorter than
    ``2 tol``, or ``|G(b)|`` is within ``ftol(b)`` (the rounding level of
    ``G``'s terms: no float does measurably better); stopped entries are
    frozen (each entry's result depends on that entry only).

    Parameters
    ----------
    G : callable
        ``(B, n) -> (B, n)`` or, with ``ftol``, ``-> (value, tolerance)``; elementwise.
    a, fa, b, fb, c, fc : numpy.ndarray
        Start points and their values.
    done : numpy.ndarray, optional
        Entries not to iterate (their result is ``b``).
    ftol : numpy.ndarray, optional
        The tolerance of ``fb`` at the start; given, ``G`` returns pairs.
    xrtol, xatol : float, optional
        Relative and absolute tolerance.
    max_iterations : int, optional

    Returns
    -------
    x : numpy.ndarray
        ``b`` at the stop (NaN where ``G`` was not finite, or where the entry
        was not certified within ``max_iterations``).
    iterations : int
        Evaluations of ``G``.
    """
    done = np.zeros(np.shape(b), dtype=bool) if done is None else np.array(done, dtype=bool)
    d = e = c - b
    paired = ftol is not None
    ftol = np.zeros(np.shape(b)) if ftol is None else ftol
    iterations = 0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        while True:
            swap = (np.abs(fc) < np.abs(fb)) & ~done  # keep b the best end
            a, fa = np.where(swap, b, a), np.where(swap, fb, fa)
            b, fb, c, fc = np.where(swap, c, b), np.where(swap, fc, fb), np.where(swap, b, c), np.where(swap, fb, fc)
            tol = xrtol * np.abs(b) + 0.5 * xatol
            m = 0.5 * (c - b)
            broken = ~(np.isfinite(fb) & np.isfinite(b)) & ~done
            done = done | (np.abs(m) <= tol) | (np.abs(fb) <= np.where(swap, 0.0, ftol)) | broken
            if done.all() or iterations >= max_iterations:
                return np.where(done & ~broken, b, np.nan), iterations
            r_s = fb / fa
            secant = a == c
            q_a, r_b = fa / fc, fb / fc
            p = np.where(secant, 2 * m * r_s,
                         r_s * (2 * m * q_a * (q_a - r_b) - (b - a) * (r_b - 1)))
            q = np.where(secant, 1 - r_s, (q_a - 1) * (r_b - 1) * (r_s - 1))
            q = np.where(p > 0, -q, q)
            p = np.abs(p)
            interpolate = ((np.abs(e) >= tol) & (np.abs(fa) > np.abs(fb))
                           & (2 * p < np.minimum(3 * m * q - np.abs(tol * q), np.abs(e * q))))
            interpolate &= np.isfinite(p / q)
            e = np.where(interpolate, d, m)
            d = np.where(interpolate, p / q, m)
            a, fa = b, fb
            b = np.where(done, b, b + np.where(np.abs(d) > tol, d, np.copysign(tol, m)))
            if paired:
                value, tolerance = G(b)
                ftol = np.where(done, ftol, tolerance)
            else:
                value = G(b)
            fb = np.where(done, fb, value)
            iterations += 1
            flip = (np.sign(fb) == np.sign(fc)) & ~done  # the bracket is now [a, b]: c takes the old b
            c, fc = np.where(flip, a, c), np.where(flip, fa, fc)
            d, e = np.where(flip, b - a, d), np.where(flip, b - a, e)


def solve_eta_implicit(eta, A, rate, h, s, k2, c2, guess=None, l2=None, max_iterations=_IMPLICIT_ITERATIONS):
    """Implicit backward-Euler update of the auxiliary system (34) [recon]: τ at the new state, solved exactly.

    Solves, per joint, ``x = η_k + h·η̇(x)`` where ``η̇(x) = −κ_η(x) + D(τ(x))``
    is (34) with the torque (36) of the same instant: ``τ(x)`` is the law
    evaluated with ``η = x`` (so ``s2 = A − x`` (35), ``A = x2 − ẏ_d − ξ1``
    from the sample) and ``D(τ) = g(τ) − τ`` (or ``sat(τ) − τ``). Written as
    ``G(x) = L(x) + N(x) = 0`` with ``L(x) = x + h κ_η(x) − η_k`` (increasing)
    and ``N(x) = −h D(τ(x))``: τ has the sign of ``−s2`` (36) and ``D(τ)`` the
    sign of ``−τ``, so ``N`` has the sign of ``x − A``. Hence, with ``η_L``
    the root of ``L`` (the update with zero forcing, :func:`solve_eta`), a
    root lies between ``A`` and ``η_L``: if ``G(A) > 0`` then ``η_L < A`` and
    ``G(η_L) ≤ L(η_L) = 0``; if ``G(A) < 0`` the mirror image.

    The equation is solved in ``v = sig^{1/2}(x)`` (where ``κ_η`` is smooth
    at 0), in two phases. Local: ``guess`` (for example the held scheme's
    update) when it lies in the bracket, one chord step (Newton with the
    slope of ``L`` alone), then up to two secant steps, each kept in the
    bracket; an entry is done when ``|G| ≤ 8 eps (|x| + |η_k| + h·size)``,
    the rounding level of its terms, or when the secant's predicted error
    at the end of its next step, ``d_n²/d_{n−2}`` (the error of a secant
    iterate is about ``C e_n e_{n−1}``, with the step sizes ``d`` standing
    for the errors ``e``), is at most ``2 eps |v|`` (that step is then taken
    without evaluating it; only once ``d_n ≤ 1e-6 |v|`` and ``|G|`` fell a
    thousandfold on the step before). Bracketing, for the entries still open:
    the two ends are evaluated, the bracket narrowed by the local points,
    and :func:`brent` run until the bracket is shorter than ``4 eps |v|``
    (plus ``8·tiny``) or ``|G|`` is at rounding level. Deep in saturation
    (given ``l2``), ``κ_η`` in ξ̄2 makes the torque near ``s2 = 0`` a cliff
    ``τ ≈ −κ_η(A) tanh(s2 κ_η(A)/l2)`` of width ``w = l2/|κ_η(A)|`` with
    the root on it: where ``w`` is below ``1e-6`` of the bracket the entry
    skips the local phase, and two probes at ``s2 = w`` and ``40 w`` narrow
    the bracket to the cliff before Brent. Either way the result is a root
    of the floating-point ``G`` in the bracket, to rounding. Vectorised;
    finished entries are frozen, so each entry's result depends on that entry
    only (Sai, Xu & Zhang 2023, eq. (34) [recon]; docs/reconstruction.md,
    "Digital form").

    ``G`` need not be monotone between ``A`` and ``η_L`` (``κ_η`` also enters
    ξ̄2 (37)); if it has several roots there, the one returned is a root in
    the bracket, not necessarily the one nearest ``η_k``.

    Parameters
    ----------
    eta : numpy.ndarray
        ``(B, n)`` ``η_k``.
    A : numpy.ndarray
        ``(B, n)`` ``x2 − ẏ_d − ξ1`` at the sample, so that ``s2 = A − η``.
    rate : callable
        ``rate(x) -> (η̇, size)``: (34) at ``η = x`` with the torque evaluated
        at ``η = x``, and the sum of the magnitudes of its terms
        (``|κ_η| + |τ| + |g(τ)|``, the scale of its rounding error); ``(B, n)``
        in and out, elementwise. The iteration also stops when
        ``|G| ≤ 8 eps (|x| + |η_k| + h·size)``.
    h, s : float
        Control period and ``γ/T_c``.
    k2, c2 : numpy.ndarray
        ``(n,)`` gains (of ``κ_η``).
    guess : numpy.ndarray, optional
        ``(B, n)`` a first point to try (ignored where outside the bracket).
    l2 : float, optional
        The smoothing width of (36); enables the probes of the saturation cliff.
    max_iterations : int, optional
        Safety cap (not reached when ``rate`` is finite).

    Returns
    -------
    x : numpy.ndarray
        ``(B, n)`` ``η_{k+1}``; NaN where ``rate`` is not finite in the
        bracket (the simulator then reports a divergence of the controller
        state, naming the joint and the member).
    iterations : int
        Evaluations of ``rate`` (over the whole batch: the largest count any entry needed).
    """
    eta = np.asarray(eta, dtype=float)
    A = np.broadcast_to(np.asarray(A, dtype=float), eta.shape)
    constants = eta_constants(h, s, k2, c2)
    lin, six = constants[:2]
    eta_L = solve_eta(eta, *constants)  # root of L: x + h κ_η(x) = η_k

    def G_and_tol(v):
        x = _unsig_half(v)
        value, size = rate(x)
        return x - eta - h * value, _ROUNDING * _EPS * (np.abs(x) + np.abs(eta) + h * size)  # (34), τ(x)

    def G(v):
        return G_and_tol(v)[0]

    v_a, v_l = _sig_half(A), _sig_half(eta_L)
    lo, hi = np.minimum(v_a, v_l), np.maximum(v_a, v_l)  # the bracket (its end values are computed if needed)
    cliff = np.zeros(eta.shape, dtype=bool)
    if l2 is not None:  # deep in saturation: the root is on the cliff of τ next to s2 = 0
        kappa_A = s * (np.asarray(k2) * _sig_half(A) + 0.5 * np.asarray(c2) * A * A * A)  # κ_η(A) of (34)
        width = l2 / np.maximum(np.abs(kappa_A), _TINY)  # τ ≈ −κ_η(A) tanh(s2 κ_η(A)/l2) (36)-(37) there
        cliff = width < _CLIFF * np.abs(eta_L - A)
    # local phase: the guess, a chord step (Newton with dL/dv = 2|v| + lin + 6 six |v|⁵, the slope of N left
    # out), then secant steps, each kept inside the bracket; an entry is done when |G| is at rounding level
    x = 0.5 * (lo + hi) if guess is None else _sig_half(np.asarray(guess, dtype=float))
    x = np.where((x >= lo) & (x <= hi), x, 0.5 * (lo + hi))
    f, tol = G_and_tol(x)
    done = (np.abs(f) <= tol) & ~cliff
    points = [(x, f)]
    evaluations = 1
    for step in range(_LOCAL_STEPS):
        if (done | cliff).all():
            break
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            if step == 0:
                u = np.abs(x)
                new = x - f / (2.0 * u + lin + 6.0 * six * (u * u) * (u * u) * u)
            else:
                (x_prev, f_prev) = points[-2]
                new = x - f * (x - x_prev) / (f - f_prev)
        new = np.where(np.isfinite(new) & (new >= lo) & (new <= hi), new, 0.5 * (lo + hi))
        new = np.where(done | cliff, x, new)
        if step > 1:  # the secant's predicted error is below rounding: take the step without evaluating it
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                d_n, d_before = np.abs(new - x), np.abs(points[-2][0] - points[-3][0])
                settled = ((d_n <= _SETTLED_STEP * np.abs(new)) & (d_n * d_n <= 2 * _EPS * np.abs(new) * d_before)
                           & (np.abs(f) <= _SETTLED_DECREASE * np.abs(points[-2][1])) & ~(done | cliff))
            x, done = np.where(settled, new, x), done | settled
            if (done | cliff).all():
                break
            new = np.where(done, x, new)
        f_new, tol_new = G_and_tol(new)
        evaluations += 1
        x, f = new, np.where(done | cliff, f, f_new)
        tol = np.where(done | cliff, tol, tol_new)
        points.append((x, f))
        done = done | ((np.abs(f) <= tol) & ~cliff)
    if done.all():
        return _unsig_half(np.where(np.isfinite(f), x, np.nan)), evaluations
    # bracket phase for the rest: the ends, the local points, the cliff probes, then Brent
    g_a, g_l = G(v_a), G(v_l)
    evaluations += 2
    left = v_a < v_l
    g_lo, g_hi = np.where(left, g_a, g_l), np.where(left, g_l, g_a)
    finite = np.isfinite(g_lo) & np.isfinite(g_hi)
    end = np.where(np.abs(g_lo) <= np.abs(g_hi), lo, hi)  # the root when the bracket has no sign change
    open_ = ~done & finite & (np.sign(g_lo) * np.sign(g_hi) < 0)  # rounding: G(η_L) may be off by a few ulp
    for px, pf in points:
        lo, g_lo, hi, g_hi = _narrow(px, np.where(open_, pf, np.nan), lo, g_lo, hi, g_hi)
    probing = cliff & open_
    if probing.any():
        toward = np.sign(eta_L - A)
        for factor in _CLIFF_PROBES:
            probe = np.where(probing, _sig_half(A + toward * factor * width), v_a)
            lo, g_lo, hi, g_hi = _narrow(probe, np.where(probing, G(probe), np.nan), lo, g_lo, hi, g_hi)
            evaluations += 1
    # Brent from the best point inside the bracket: the last local point (or the bracket end nearer the root)
    inside = (x > lo) & (x < hi) & np.isfinite(f) & ~cliff
    b = np.where(inside, x, np.where(np.abs(g_lo) <= np.abs(g_hi), lo, hi))
    fb = np.where(inside, f, np.where(np.abs(g_lo) <= np.abs(g_hi), g_lo, g_hi))
    on_low = np.sign(fb) == np.sign(g_lo)
    c, fc = np.where(on_low, hi, lo), np.where(on_low, g_hi, g_lo)  # the contrapoint of b
    a, fa = np.where(on_low, lo, hi), np.where(on_low, g_lo, g_hi)
    ftol = np.where(inside, tol, 0.0)
    v, iterations = brent(G_and_tol, a, fa, b, fb, c, fc, done=~open_, ftol=ftol, max_iterations=max_iterations)
    result = np.where(done, x, np.where(open_, v, end))
    result = np.where(done | finite, result, np.nan)
    return _unsig_half(result), evaluations + iterations


def _narrow(x, fx, lo, g_lo, hi, g_hi):
    """The bracket ``[lo, hi]`` narrowed by the point ``x`` (``x`` replaces the end of its sign)."""
    inside = (x > lo) & (x < hi) & np.isfinite(fx)
    on_low = inside & (np.sign(fx) == np.sign(g_lo))
    on_high = inside & ~on_low
    return (np.where(on_low, x, lo), np.where(on_low, fx, g_lo), np.where(on_high, x, hi),
            np.where(on_high, fx, g_hi))
