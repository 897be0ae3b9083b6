"""The Lyapunov function along the closed loop, the gaps of the proof, and the residual set.

Per joint (Sai, Xu & Zhang 2023, eq. (38) [recon])::

    V = V1 + V2 + V3 = e1²/2 + s2²/2 + σ̃²/(2λ),   σ̃ = σ − σ̂

Its derivative along the *actual* closed loop is computed analytically from
the closed-loop right-hand side (no differencing of recorded V)::

    V̇ = e1 ė1 + s2 ṡ2 − σ̃ σ̂̇ / λ,   ė1 = q̇ − ẏ_d,   ṡ2 = q̈ − ÿ_d − ξ̇1 − η̇

with the true q̈ (24), ξ̇1 by the chain rule, σ̂̇ from (30) and η̇ from (34).
The proof instead works with a model of the loop in which ``ė1 = s2 + ξ1``
and ``ṡ2 = F − e1 + ς + d + κ_η + τ`` (input gain taken as 1). The difference::

    V̇_actual − V̇_assumed = e1 η + s2 (b − 1) g(τ) + s2 (b − 1) ς

is where the known gaps of the reconstructed proof live (docs/reconstruction.md, "Gaps and weaknesses";
``ς = sat(τ) − g(τ)``, or 0 for the ``eta_drive = "sat"`` variant, whose
drive is ``sat(τ)``; then the gap is ``s2 (b − 1) sat(τ)``).

The residual set is Lemma 2's (7) applied to (62) (ᾱ = α, β̄ = β/3, p = 3/4,
q = 2, φ, η = Λ) — computed by :func:`pptnc_proof.theory.theorem.residual_bounds`.
"""

import numpy as np

from pptnc_proof.theory.constants import BETA_SHARE_62, P62, Q62

__all__ = [
    "lyapunov_terms",
    "vdot_actual",
    "vdot_assumed",
    "proof_gaps",
    "decay_62",
    "rhs_62",
    "empirical_Lambda",
    "secant_vdot",
    "residual_bound",
    "Lambda_constants",
]


def lyapunov_terms(e1, s2, sigma_tilde, lam):
    """The three terms of ``V`` (Sai, Xu & Zhang 2023, eq. (38) [recon]).

    Parameters
    ----------
    e1, s2, sigma_tilde : numpy.ndarray
        ``(T, n)``.
    lam : float
        λ of the adaptive law (30).

    Returns
    -------
    tuple of numpy.ndarray
        ``(V1, V2, V3) = (e1²/2, s2²/2, σ̃²/(2λ))``.
    """
    return e1**2 / 2, s2**2 / 2, sigma_tilde**2 / (2 * lam)  # (38)


def vdot_actual(loop, sigma, lam):
    """``V̇ = e1ė1 + s2ṡ2 − σ̃σ̂̇/λ`` along the actual closed loop (eq. (38) [recon]).

    Parameters
    ----------
    loop : ClosedLoop
    sigma : float or numpy.ndarray
        σ per joint.
    lam : float

    Returns
    -------
    numpy.ndarray
        ``(T, n)``.
    """
    sigma_tilde = sigma - loop.sigma_hat
    return loop.e1 * loop.de1 + loop.s2 * loop.ds2 - sigma_tilde * loop.sigma_hat_dot / lam  # (38)


def vdot_assumed(loop, sigma, lam):
    """V̇ of the proof's model of the loop: ``ė1 = s2 + ξ1``, ``ṡ2 = F − e1 + ς + d + κ_η + τ``.

    Sai, Xu & Zhang 2023, eqs. (35), (38)–(42) [recon] with the input gain b
    taken as 1 and the ``e1 η`` cross term dropped (docs/reconstruction.md, "Gaps and weaknesses").

    Parameters
    ----------
    loop : ClosedLoop
    sigma : float or numpy.ndarray
        σ per joint.
    lam : float

    Returns
    -------
    numpy.ndarray
        ``(T, n)``.
    """
    sigma_tilde = sigma - loop.sigma_hat
    e1, s2 = loop.e1, loop.s2
    ds2 = loop.F - e1 + loop.varsigma + loop.d + loop.kappa_eta + loop.tau  # proof's ṡ2
    return e1 * (s2 + loop.xi1) + s2 * ds2 - sigma_tilde * loop.sigma_hat_dot / lam


def proof_gaps(loop):
    """The terms by which the actual V̇ exceeds the proof's (the proof's known gaps).

    Parameters
    ----------
    loop : ClosedLoop

    Returns
    -------
    dict of str to numpy.ndarray
        ``"e1*eta"``, ``"s2*(b-1)*g(tau)"``, ``"s2*(b-1)*varsigma"`` (their sum
        is ``V̇_actual − V̇_assumed``) and, for comparison with an earlier
        prototype, ``"s2*(b-1)*sat(tau)"`` (the sum of the last two when the
        drive is g).
    """
    drive = loop.tau_sat - loop.varsigma  # g(τ) for the paper's drive, sat(τ) for the variant
    return {
        "e1*eta": loop.e1 * loop.eta,
        "s2*(b-1)*g(tau)": loop.s2 * (loop.b - 1) * drive,
        "s2*(b-1)*varsigma": loop.s2 * (loop.b - 1) * loop.varsigma,
        "s2*(b-1)*sat(tau)": loop.s2 * (loop.b - 1) * loop.tau_sat,
    }


def decay_62(V, s, alpha, beta):
    """The decay term of (62): ``(γ/T_c)(α V^{3/4} + (β/3) V²)`` (Sai, Xu & Zhang 2023, eq. (62) [recon]).

    Parameters
    ----------
    V : numpy.ndarray
    s : float
        ``γ/T_c``.
    alpha, beta : float

    Returns
    -------
    numpy.ndarray
    """
    share = BETA_SHARE_62  # Lemma 4's 1/3; powers 3/4 (bound B1) and 2 (Lemma 4)
    return s * (alpha * V ** float(P62) + beta * share.numerator / share.denominator * V ** int(Q62))  # (62)


def rhs_62(V, s, alpha, beta, Lambda2):
    """Right-hand side of (62): ``−(γ/T_c)(α V^{3/4} + (β/3) V²) + Λ2`` (eq. (62) [recon]).

    Parameters
    ----------
    V : numpy.ndarray
    s : float
        ``γ/T_c``.
    alpha, beta : float
    Lambda2 : float or numpy.ndarray

    Returns
    -------
    numpy.ndarray
    """
    return -decay_62(V, s, alpha, beta) + Lambda2  # (62)


def empirical_Lambda(Vdot, V, s, alpha, beta):
    """The smallest constant that makes (62) hold on the data, per joint.

    ``Λ_emp = max_t [V̇ + (γ/T_c)(α V^{3/4} + (β/3) V²)]`` (eq. (62) [recon]).

    Parameters
    ----------
    Vdot, V : numpy.ndarray
        ``(T, n)``.
    s, alpha, beta : float

    Returns
    -------
    numpy.ndarray
        ``(n,)``.
    """
    return np.max(Vdot + decay_62(V, s, alpha, beta), axis=0)  # (62)


def secant_vdot(t, V, s, alpha, beta):
    """Secant form of (62) between recorded samples: ``(V_{k+1} − V_k)/h`` and the trapezoidal decay term.

    In digital mode σ̂ and η jump between samples and τ is held, so V̇ at
    the sampling instants misses the growth of V between them; the secant
    sees it. Sai, Xu & Zhang 2023, eq. (62) [recon], integrated over one step.

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    V : numpy.ndarray
        ``(T, n)``.
    s, alpha, beta : float

    Returns
    -------
    tuple of numpy.ndarray
        ``(t_mid (T−1,), slope (T−1, n), decay (T−1, n))`` with
        ``decay = s·mean over the two ends of (α V^{3/4} + (β/3) V²)``.
    """
    h = np.diff(t)[:, None]
    term = decay_62(V, s, alpha, beta)  # (62)
    return 0.5 * (t[1:] + t[:-1]), np.diff(V, axis=0) / h, 0.5 * (term[1:] + term[:-1])


def residual_bound(constants, Lambda):
    """Residual set (7) of Lemma 2 applied to (62) with ``η = Λ``, on V and on ``|e1|``.

    Delegates to :func:`pptnc_proof.theory.theorem.residual_bounds` (Sai, Xu & Zhang
    2023, eq. (7) with ᾱ = α, β̄ = β/3, p = 3/4, q = 2 [recon]). A non-positive
    Λ gives the bound 0; an overflowing one gives ``inf``.

    Parameters
    ----------
    constants : pptnc_proof.theory.theorem.TheoremConstants
    Lambda : float

    Returns
    -------
    tuple of float
        ``(V_bound, e1_bound)``.
    """
    from pptnc_proof.theory.theorem import residual_bounds

    if not np.isfinite(Lambda):
        return float("inf"), float("inf")
    if Lambda <= 0:
        return 0.0, 0.0
    try:
        return residual_bounds(constants, float(Lambda))  # (7)
    except OverflowError:
        return float("inf"), float("inf")


def Lambda_constants(controller, constants, Delta_bar, d_bar, sigma, delta):
    """Λ1 and Λ2 for one joint (Sai, Xu & Zhang 2023, Theorem 1 [text]).

    Delegates to :func:`pptnc_proof.theory.theorem.Lambda1` and
    :func:`pptnc_proof.theory.theorem.Lambda2`; ``σ⁴`` overflow gives ``inf``.

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams
    constants : pptnc_proof.theory.theorem.TheoremConstants
    Delta_bar, d_bar, sigma, delta : float
        The joint's Δ̄, d̄, σ and δ.

    Returns
    -------
    tuple of float
        ``(Lambda1, Lambda2)``.
    """
    from pptnc_proof.theory.theorem import Lambda1, Lambda2

    lam1 = Lambda1(controller, Delta_bar, d_bar, delta)  # Λ1
    try:
        lam2 = Lambda2(controller, constants.gamma, sigma, lam1)  # Λ2
    except OverflowError:
        lam2 = float("inf")
    return float(lam1), float(lam2)
