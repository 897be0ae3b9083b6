"""The unknown function F(Z) of the proof, evaluated along recorded trajectories.

Per joint i (Sai, Xu & Zhang 2023, eqs. (24) [text], (29) [recon]; computed by
:func:`pptnc_proof.dynamics.plant.unknown_function_along`, with the arm in
force at each step)::

    F(Z) = f(x) − ÿ_d − ξ̇1 + e1
    f    = −M_ii⁻¹ (Σ_{j≠i} M_ij q̈_j + Σ_j C_ij q̇_j + G_i)        (24) [text]
    b    = M_ii⁻¹

evaluated with the *true* arm and the *recorded* accelerations q̈. The virtual
control ξ1 (26)–(27) [recon] depends on time only through e1, so
``ξ̇1 = (∂ξ1/∂e1) · ė1`` with ``ė1 = q̇ − ẏ_d``; the derivative is derived
symbolically (sympy) and printed into the generated law
(:mod:`pptnc_proof.dynamics.law_generated`) — not a finite difference. Its
limit at ``e1 = 0`` is 0 (the ``1/sqrt|e1|`` of ∂ξ̄1/∂e1 is cancelled by
``tanh(e1ξ̄1/l1) = O(|e1|^{3/2})``), taken by ``sympy.limit`` when the file is
generated and checked symbolically in the tests. κ_η, η̇ and σ̂̇ along the run
are the generated law's too.
"""

from dataclasses import dataclass

import numpy as np


__all__ = [
    "ClosedLoop",
    "closed_loop",
    "xi1_symbolic",
    "xi1_derivative",
    "xi1_dot",
]


def xi1_symbolic():
    """Symbolic ξ̄1 and ξ1 on ``e1 = x > 0`` (eqs. (26)–(27) [recon]), from the law's single source.

    The expressions are :meth:`pptnc_proof.theory.law.PPTNCLaw.xi1_bar` and
    :meth:`~pptnc_proof.theory.law.PPTNCLaw.xi1` at a positive ``e1 = x``
    (where ``sig^{1/2}(x) = sqrt(x)``), in plain-named symbols.

    Returns
    -------
    tuple
        ``(symbols, xi1_bar, xi1)`` with ``symbols = (x, s, k1, c1, l1)``, all
        positive sympy symbols; ``xi1_bar = s (k1 sqrt(x) + (c1/2) x³)`` and
        ``xi1 = −xi1_bar tanh(x xi1_bar / l1)``.
    """
    import sympy as sp

    from pptnc_proof.theory.law import law

    L = law()
    x, s, k1, c1, l1 = sp.symbols("x s k1 c1 l1", positive=True)
    rename = {L.symbols.s: s, L.symbols.k1: k1, L.symbols.c1: c1, L.symbols.l1: l1}
    xi1_bar = L.xi1_bar(x).xreplace(rename)  # (27), sig^{1/2}(x) = sqrt(x) on x > 0
    xi1 = L.xi1(x).xreplace(rename)  # (26)
    return (x, s, k1, c1, l1), xi1_bar, xi1


def xi1_derivative(e1, s, k1, c1, l1):
    """``∂ξ1/∂e1`` of (26)–(27) [recon]: the law's generated derivative (``sympy.diff``), elementwise.

    :func:`pptnc_proof.dynamics.law_generated.xi1_slope_array`, printed from
    the sympy law by :mod:`pptnc_proof.dynamics.lawgen` — the one numeric
    form of the derivative, the same the simulator's diagnostics use.

    Parameters
    ----------
    e1 : array_like
        Tracking errors.
    s : float
        ``γ/T_c``.
    k1, c1 : array_like
        Gains (per joint), broadcast against ``e1``.
    l1 : float
        Smoothing constant of (26).

    Returns
    -------
    numpy.ndarray
        Same shape as ``e1``; exactly its limit 0 at ``e1 = 0``.
    """
    from pptnc_proof.dynamics.law_generated import xi1_slope_array

    e1 = np.asarray(e1, dtype=float)
    return np.broadcast_to(xi1_slope_array(e1, s, np.asarray(k1, dtype=float), np.asarray(c1, dtype=float), l1),
                           e1.shape).copy()


def xi1_dot(e1, de1, s, k1, c1, l1):
    """``ξ̇1 = (∂ξ1/∂e1) ė1`` by the chain rule (eqs. (26)–(27) [recon]).

    Parameters
    ----------
    e1, de1 : array_like
        Tracking error and its derivative ``ė1 = q̇ − ẏ_d`` (same shape).
    s : float
        ``γ/T_c``.
    k1, c1 : array_like
        Gains (per joint).
    l1 : float
        Smoothing constant of (26).

    Returns
    -------
    numpy.ndarray
    """
    return xi1_derivative(e1, s, k1, c1, l1) * np.asarray(de1, dtype=float)


@dataclass(frozen=True)
class ClosedLoop:
    """The closed-loop quantities of one run, per joint, shape ``(T, n)``.

    Attributes
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    e1, de1, s2, ds2 : numpy.ndarray
        Errors (25), (35) and their derivatives along the actual loop.
    xi1, xi1_bar, xi1_dot, xi2_bar : numpy.ndarray
        Virtual control (26)–(27), its chain-rule derivative, and (37).
    tau, tau_sat, g_tau, varsigma : numpy.ndarray
        Commanded, applied, smoothed torque (32) and the drive gap ``ς``
        that enters ``ṡ2`` (``sat − g``; 0 for the ``"sat"`` drive).
    eta, eta_dot, kappa_eta : numpy.ndarray
        The auxiliary state of (34), its derivative and decay term.
    sigma_hat, sigma_hat_dot : numpy.ndarray
        The adaptive estimate (30) and its derivative.
    psi_norm2 : numpy.ndarray
        ``‖Ψ(Z)‖²`` broadcast to ``(T, n)``.
    F, f, b, d : numpy.ndarray
        F(Z) (29), f and b of (24), ``d = −b τ_d``.
    """

    t: np.ndarray
    e1: np.ndarray
    de1: np.ndarray
    s2: np.ndarray
    ds2: np.ndarray
    xi1: np.ndarray
    xi1_bar: np.ndarray
    xi1_dot: np.ndarray
    xi2_bar: np.ndarray
    tau: np.ndarray
    tau_sat: np.ndarray
    g_tau: np.ndarray
    varsigma: np.ndarray
    eta: np.ndarray
    eta_dot: np.ndarray
    kappa_eta: np.ndarray
    sigma_hat: np.ndarray
    sigma_hat_dot: np.ndarray
    psi_norm2: np.ndarray
    F: np.ndarray
    f: np.ndarray
    b: np.ndarray
    d: np.ndarray



def closed_loop(record, scenario, s, arm, events, member=0):
    """Every closed-loop quantity the audit needs, for one recorded trajectory.

    Recomputes ξ̇1 by the sympy chain rule, κ_η (34), η̇ (34), σ̂̇ (30), f, b
    (24), ``d = −b τ_d`` (docs/reconstruction.md, "Plant" [recon]) and F (29) from the record;
    ``ṡ2 = q̈ − ÿ_d − ξ̇1 − η̇`` (35). In digital mode the continuous-time
    right-hand sides are evaluated at the sampling instants (τ is held, σ̂, η
    jump by backward Euler between them).

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    scenario : pptnc_proof.input.params.Scenario
    s : float
        ``γ/T_c``.
    arm : pptnc_proof.dynamics.arms.Arm
    events : list of (float, Arm)
    member : int, optional
        Batch member.

    Returns
    -------
    ClosedLoop
    """
    from pptnc_proof.dynamics import law_generated as law
    from pptnc_proof.dynamics.plant import unknown_function_along
    from pptnc_proof.input.params import per_joint

    c, n = scenario.controller, record.n
    k1, c1, k2, c2 = (np.asarray(per_joint(getattr(c, key), n)) for key in ("k1", "c1", "k2", "c2"))
    get = {key: getattr(record, key)[:, member, :] for key in (
        "dq", "q_d", "dq_d", "ddq", "ddq_d", "tau", "tau_sat", "tau_d", "sigma_hat", "eta", "e1",
        "s2", "xi1", "xi1_bar", "xi2_bar", "psi_norm2", "g_tau")}
    de1 = get["dq"] - get["dq_d"]  # ė1 = q̇ − ẏ_d
    dxi1 = xi1_dot(get["e1"], de1, s, k1, c1, c.l1)  # chain rule on (26)-(27)
    kappa = law.kappa_eta_array(get["eta"], s, k2, c2)  # (34)
    drive = get["g_tau"] if c.eta_drive == "g" else get["tau_sat"]
    eta_dot = law.eta_dot_g_array if c.eta_drive == "g" else law.eta_dot_sat_array
    deta = eta_dot(get["eta"], get["tau"], s, k2, c2, np.asarray(record.tau_max, dtype=float))  # (34)
    dsigma = law.sigma_hat_dot_array(get["sigma_hat"], get["s2"], get["psi_norm2"], s, c.a, c.lam, c.r1,
                                     c.r2)  # (30)
    F, f, b = unknown_function_along(record, arm, events, member, xi1_dot_values=dxi1)  # (24), (29)
    return ClosedLoop(
        t=np.asarray(record.t), e1=get["e1"], de1=de1, s2=get["s2"],
        ds2=get["ddq"] - get["ddq_d"] - dxi1 - deta,  # (35) differentiated
        xi1=get["xi1"], xi1_bar=get["xi1_bar"], xi1_dot=dxi1, xi2_bar=get["xi2_bar"],
        tau=get["tau"], tau_sat=get["tau_sat"], g_tau=get["g_tau"],
        varsigma=get["tau_sat"] - drive, eta=get["eta"], eta_dot=deta, kappa_eta=kappa,
        sigma_hat=get["sigma_hat"], sigma_hat_dot=dsigma, psi_norm2=get["psi_norm2"],
        F=F, f=f, b=b, d=-b * get["tau_d"])  # d = −M_ii⁻¹ τ_d
