"""Exact backward-Euler updates of the PPTNC law's internal states σ̂ (30) and η (34).

Sai, Xu & Zhang 2023, eqs. (30), (34) [recon], in the digital form: the law
runs once per control period ``h`` with zero-order hold on τ, and σ̂, η are
advanced by backward Euler; each update is a scalar monotone equation per
joint, solved exactly — the cubic of (30) in closed form (hyperbolic Cardano)
with a Newton polish, the equation of (34) by Newton from a tight upper bound
with a per-entry convergence certificate. Vectorised over ``(B, n)``.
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
]

_NEWTON_ITERATIONS = 100
_ETA_EXTRA_ITERATIONS = 6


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

    Parameters
    ----------
    h : float
        Control period.
    s, r1, r2, lam : float
        ``γ/T_c`` and the leakage gains of (30).

    Returns
    -------
    tuple of float
    """
    A = h * s * r2 / lam
    B = 1.0 + h * s * r1
    if A > 0 and B > 0:
        return A, B, 2.0 * math.sqrt(B / (3.0 * A)), 1.5 / B * math.sqrt(3.0 * A / B)
    return A, B, 0.0, 0.0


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


def _sigma_hat_monotone(C, A, B):
    """``A x³ + B x = C`` by monotone Newton on ``|x|`` from ``min(|C|/B, (|C|/A)^{1/3})`` (eq. (30) [recon])."""
    size = np.abs(C)
    start = size / B
    if A > 0:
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
        ``(n,)``.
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
    h, s : float
        Control period and ``γ/T_c``.
    k2, c2 : numpy.ndarray
        ``(n,)`` gains.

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
