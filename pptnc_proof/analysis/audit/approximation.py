"""The network's ideal weights, estimated: Chebyshev fit and the σ–δ trade-off.

The proof assumes ``F(Z) = W*ᵀΨ(Z) + Δ(Z)`` with ``|Δ| ≤ δ`` on the compact
set Ω_Z, ``σ = ‖W*‖²`` and ``W* = argmin_W sup_{Z∈Ω_Z} |F(Z) − WᵀΨ(Z)|``
(Sai, Xu & Zhang 2023, eq. (29) [recon], Sect. 2.3 [text]). On sampled Ω_Z
that is a linear programme (the Chebyshev / minimax fit)::

    min t   s.t.   −t ≤ F − ΨW ≤ t

With the paper's diagonal centres the basis is numerically rank-deficient,
so ``‖W*‖²`` of the minimax fit is ill-posed (docs/reconstruction.md, "Gaps and
weaknesses"). The audit therefore also traces the trade-off ``δ(σ_max)``::

    min t   s.t.   −t ≤ F − ΨW ≤ t,   ‖W‖₂ ≤ sqrt(σ_max)

a second-order cone programme, over a log-spaced range of ``σ_max``. Every
programme is solved with CLARABEL and its status checked. When the sample set
is large the programmes are solved on an evenly thinned subset, and δ is then
re-evaluated on *all* samples (``delta`` below is always the full-set value,
``delta_subset`` the value the solver saw).
"""

from dataclasses import dataclass

import numpy as np

from pptnc_proof.errors import InputError, PPTNCError

__all__ = [
    "FitError",
    "MinimaxFit",
    "TradeoffCurve",
    "thin_indices",
    "basis_condition_number",
    "zero_weight_point",
    "minimax_fit",
    "tradeoff",
    "sigma_max_grid",
]

#: Statuses accepted from the solver (anything else raises :class:`FitError`).
ACCEPTED_STATUSES = ("optimal", "optimal_inaccurate")


class FitError(PPTNCError):
    """The conic solver did not return an optimal point (exit 1: no certificate)."""

    exit_code = 1
    default_code = "solver"


@dataclass(frozen=True)
class MinimaxFit:
    """One approximation point ``F ≈ WᵀΨ`` with its uniform error.

    Attributes
    ----------
    W : numpy.ndarray
        ``(b,)`` weights.
    delta : float
        ``max |F − ΨW|`` over all samples given (eq. (29) [recon]).
    delta_subset : float
        The same over the subset the solver saw.
    sigma : float
        ``‖W‖²`` (the proof's σ when W = W*).
    status : str
        Solver status (``"optimal"``, ``"optimal_inaccurate"`` or ``"exact"``
        for the closed-form W = 0 point).
    n_samples : int
        Samples the solver saw.
    """

    W: np.ndarray
    delta: float
    delta_subset: float
    sigma: float
    status: str
    n_samples: int

    def __iter__(self):
        """Unpack as ``W, delta``."""
        return iter((self.W, self.delta))


@dataclass(frozen=True)
class TradeoffCurve:
    """``δ`` as a function of the weight budget ``σ_max`` (an SOCP per point).

    Attributes
    ----------
    sigma_max : numpy.ndarray
        ``(K,)`` budgets on ``‖W‖²``.
    fits : tuple of MinimaxFit
        One fit per budget (``fits[k].sigma ≤ sigma_max[k]`` up to solver tolerance).
    """

    sigma_max: np.ndarray
    fits: tuple

    @property
    def delta(self):
        """``(K,)`` full-set uniform errors."""
        return np.array([fit.delta for fit in self.fits])

    @property
    def sigma(self):
        """``(K,)`` achieved ``‖W‖²``."""
        return np.array([fit.sigma for fit in self.fits])


def _check_data(Psi, F):
    """Validate a basis matrix ``(N, b)`` and targets ``(N,)``; return float arrays."""
    Psi = np.asarray(Psi, dtype=float)
    F = np.asarray(F, dtype=float)
    if Psi.ndim != 2 or F.ndim != 1 or Psi.shape[0] != F.shape[0]:
        raise InputError(f"fit data: need Psi (N, b) and F (N,), got {Psi.shape} and {F.shape}",
                         code="shape")
    if Psi.shape[0] == 0:
        raise InputError("fit data: no samples", code="shape")
    if not (np.all(np.isfinite(Psi)) and np.all(np.isfinite(F))):
        raise InputError("fit data: Psi and F must be finite", code="not-finite")
    return Psi, F


def thin_indices(n_samples, max_samples):
    """Evenly spaced sample indices (all of them when ``n_samples ≤ max_samples``).

    Parameters
    ----------
    n_samples : int
        Size of the full sample set.
    max_samples : int or None
        Largest subset handed to the solver; ``None`` keeps everything.

    Returns
    -------
    numpy.ndarray
        Sorted unique integer indices.
    """
    if max_samples is None or n_samples <= max_samples:
        return np.arange(n_samples)
    if max_samples < 2:
        raise InputError(f"max_samples must be >= 2, got {max_samples}", code="out-of-range")
    return np.unique(np.linspace(0, n_samples - 1, int(max_samples)).round().astype(int))


def basis_condition_number(Psi):
    """2-norm condition number of the sampled basis matrix Ψ (N, b).

    Parameters
    ----------
    Psi : array_like
        ``(N, b)`` basis values ``Ψ_j(Z_k)`` (Sect. 2.3 [text]).

    Returns
    -------
    float
        ``σ_max(Ψ)/σ_min(Ψ)`` by SVD (``numpy.linalg.cond``); ``inf`` when singular.
        The Gram matrix ΨᵀΨ has the square of this value.
    """
    Psi = np.asarray(Psi, dtype=float)
    singular = np.linalg.svd(Psi, compute_uv=False)
    if singular[-1] <= 0.0:
        return float("inf")
    return float(singular[0] / singular[-1])


def zero_weight_point(F):
    """The trivial approximation ``W = 0``: ``δ = max|F|``, ``σ = 0``.

    Parameters
    ----------
    F : array_like
        ``(N,)`` values of F(Z) (eq. (29) [recon]).

    Returns
    -------
    float
        ``max |F|``.
    """
    F = np.asarray(F, dtype=float)
    return float(np.max(np.abs(F)))


def _solve(problem, what):
    """Solve a cvxpy problem with CLARABEL; raise :class:`FitError` unless optimal."""
    import cvxpy as cp

    try:
        problem.solve(solver=cp.CLARABEL)
    except cp.error.SolverError as error:
        raise FitError(f"{what}: CLARABEL failed ({error})") from None
    if problem.status not in ACCEPTED_STATUSES:
        raise FitError(f"{what}: CLARABEL returned status {problem.status!r}")
    return problem.status


def _scaled_residual(Psi, F, max_samples):
    """The Chebyshev programme's pieces shared by :func:`minimax_fit` and :func:`tradeoff`.

    Returns ``(scale, rows, W, t, residual)``: targets scaled by ``max|F|``,
    the (thinned) sample rows, the variables ``W`` and ``t`` and the scaled
    residual ``F/scale − ΨW`` on those rows (eq. (29) [recon]).
    """
    import cvxpy as cp

    scale = max(zero_weight_point(F), 1e-300)
    rows = thin_indices(F.shape[0], max_samples)
    W = cp.Variable(Psi.shape[1])
    t = cp.Variable()
    return scale, rows, W, t, F[rows] / scale - Psi[rows] @ W


def _fit_from(W, Psi_full, F_full, delta_subset, status, n_samples):
    """Assemble a :class:`MinimaxFit`, re-evaluating δ on the full sample set."""
    W = np.asarray(W, dtype=float).ravel()
    delta = float(np.max(np.abs(F_full - Psi_full @ W)))  # (29): δ on all samples
    return MinimaxFit(W=W, delta=delta, delta_subset=float(delta_subset),
                      sigma=float(W @ W), status=status, n_samples=int(n_samples))


def minimax_fit(Psi, F, max_samples=None):
    """Chebyshev (minimax) fit of F by the basis Ψ, a linear programme.

    ``min_W max_k |F_k − Ψ_k W|``, written ``min t s.t. −t ≤ F − ΨW ≤ t``
    (Sai, Xu & Zhang 2023, eq. (29) [recon]: ``W*`` is the argmin of the sup
    error over Ω_Z). Targets are scaled by ``max|F|`` before solving and the
    solution scaled back.

    Parameters
    ----------
    Psi : array_like
        ``(N, b)`` basis values.
    F : array_like
        ``(N,)`` targets.
    max_samples : int, optional
        Solve on at most this many evenly spaced samples (δ is re-evaluated on all).

    Returns
    -------
    MinimaxFit
        Unpacks as ``(W, delta)``.

    Raises
    ------
    InputError
        Bad shapes or non-finite data.
    FitError
        The solver does not report an optimal point.
    """
    import cvxpy as cp

    Psi, F = _check_data(Psi, F)
    scale, rows, W, t, residual = _scaled_residual(Psi, F, max_samples)
    problem = cp.Problem(cp.Minimize(t), [residual <= t, -residual <= t])  # (29)
    status = _solve(problem, "minimax fit (29)")
    return _fit_from(W.value * scale, Psi, F, t.value * scale, status, rows.size)


def sigma_max_grid(low=1e-2, high=1e14, points=33):
    """Log-spaced budgets ``σ_max`` for :func:`tradeoff`.

    Parameters
    ----------
    low, high : float
        Range of ``‖W‖²`` budgets, ``0 < low < high``.
    points : int
        Number of grid points (≥ 2).

    Returns
    -------
    numpy.ndarray
    """
    if not (0 < low < high) or points < 2:
        raise InputError(f"sigma_max grid: need 0 < low < high and points >= 2, "
                         f"got {low}, {high}, {points}", code="out-of-range")
    return np.logspace(np.log10(low), np.log10(high), int(points))


def tradeoff(Psi, F, sigma_max, max_samples=None):
    """The σ–δ trade-off: minimise δ subject to ``‖W‖² ≤ σ_max`` for each budget.

    One second-order cone programme per budget, sharing one parametrised
    problem (``min t s.t. |F − ΨW| ≤ t, ‖W‖₂ ≤ sqrt(σ_max)``; docs/reconstruction.md,
    "Gaps and weaknesses", on eq. (29) [recon]).

    Parameters
    ----------
    Psi : array_like
        ``(N, b)`` basis values.
    F : array_like
        ``(N,)`` targets.
    sigma_max : array_like
        ``(K,)`` positive budgets on ``‖W‖²``.
    max_samples : int, optional
        Solve on at most this many evenly spaced samples (δ is re-evaluated on all).

    Returns
    -------
    TradeoffCurve

    Raises
    ------
    InputError
        Bad shapes, non-finite data or non-positive budgets.
    FitError
        A programme does not solve to optimality.
    """
    import cvxpy as cp

    Psi, F = _check_data(Psi, F)
    budgets = np.asarray(sigma_max, dtype=float).ravel()
    if budgets.size == 0 or not np.all(np.isfinite(budgets)) or np.any(budgets <= 0):
        raise InputError("sigma_max: need finite positive budgets", code="out-of-range")
    scale, rows, W, t, residual = _scaled_residual(Psi, F, max_samples)
    radius = cp.Parameter(nonneg=True)
    problem = cp.Problem(cp.Minimize(t), [residual <= t, -residual <= t,
                                          cp.norm(W, 2) <= radius])
    fits = []
    for budget in budgets:
        radius.value = float(np.sqrt(budget)) / scale  # ‖W‖² ≤ σ_max, in scaled units
        status = _solve(problem, f"sigma-delta trade-off at sigma_max={budget:.3g}")
        fits.append(_fit_from(W.value * scale, Psi, F, t.value * scale, status, rows.size))
    return TradeoffCurve(sigma_max=budgets, fits=tuple(fits))
