"""Settling claims: observed settling times against T_c, the guaranteed bound and physics.

Theorem 1 claims that every trajectory enters the residual set within T_c,
independently of the initial state (Sai, Xu & Zhang 2023, Theorem 1 [text]).
The audit measures the observed settling time (the first recorded time after
which ``|e1|`` stays within a bound until the end of the run) on the nominal
run and on a Monte Carlo batch of initial states drawn uniformly from the
``[initial]`` box around the reference start. With torque limits the claim
cannot hold for every state; the batch shows where it breaks (diverged
members, members that settle late, and how that correlates with the initial
error and the time spent saturated).
"""

from dataclasses import dataclass

import numpy as np

from pptnc_proof.dynamics.metrics import settling_times  # noqa: F401  (part of this module's API)
from pptnc_proof.dynamics.plant import box_initial_states  # noqa: F401  (part of this module's API)
from pptnc_proof.errors import DivergenceError, InputError

__all__ = [
    "MonteCarloResult",
    "settling_times",
    "box_initial_states",
    "simulate_batch_dropping_diverged",
    "monte_carlo",
    "physical_lower_bound",
]

#: Signals the Monte Carlo batch keeps (memory: T × B × n floats each).
MC_SIGNALS = ("e1", "tau", "tau_sat")


@dataclass(frozen=True)
class MonteCarloResult:
    """Settling statistics of a batch of initial states.

    Attributes
    ----------
    q0, dq0 : numpy.ndarray
        ``(B, n)`` initial states (all members, diverged ones included).
    diverged : numpy.ndarray
        ``(B,)`` bool: the member made the simulator stop (NaN/inf or ``|q̇| > dq_max``).
    divergence_time : numpy.ndarray
        ``(B,)`` time of divergence (NaN for members that did not diverge).
    settling_tol : numpy.ndarray
        ``(B, n)`` settling time into ``|e1| ≤ tol`` (inf: never; NaN: diverged).
    settling_residual : numpy.ndarray
        ``(B, n)`` settling time into the residual bound on ``|e1|``.
    saturated_fraction : numpy.ndarray
        ``(B,)`` fraction of samples with some joint at its torque limit.
    max_abs_error_after_Tc : numpy.ndarray
        ``(B,)`` ``max |e1|`` over ``t ≥ T_c`` and joints (NaN: diverged).
    tol, residual_e1, Tc : float
        The two bounds and T_c.
    """

    q0: np.ndarray
    dq0: np.ndarray
    diverged: np.ndarray
    divergence_time: np.ndarray
    settling_tol: np.ndarray
    settling_residual: np.ndarray
    saturated_fraction: np.ndarray
    max_abs_error_after_Tc: np.ndarray
    tol: float
    residual_e1: float
    Tc: float

    @property
    def samples(self):
        """Number of initial states B."""
        return int(self.q0.shape[0])

    def member_settling(self):
        """``(B,)`` the slowest joint's settling time into the tolerance (inf for diverged)."""
        worst = np.max(self.settling_tol, axis=1)
        return np.where(self.diverged, np.inf, worst)

    def fraction_meeting_Tc(self):
        """Fraction of all members (diverged count as failures) settled within T_c."""
        return float(np.mean(self.member_settling() <= self.Tc))

    def worst_members(self, count=5):
        """Indices of the ``count`` slowest members (diverged first).

        Parameters
        ----------
        count : int

        Returns
        -------
        numpy.ndarray
        """
        order = np.argsort(-np.nan_to_num(self.member_settling(), posinf=np.finfo(float).max), kind="stable")
        return order[:count]


def simulate_batch_dropping_diverged(scenario, q0, dq0, keep=MC_SIGNALS):
    """Simulate a batch as one run; a diverging member is dropped and the rest re-run.

    The simulator stops the whole batch at the first diverging member; this
    loop records it and restarts without it (cheap: divergence comes early).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    q0, dq0 : numpy.ndarray
        ``(B, n)`` initial states.
    keep : tuple of str
        Signals to record.

    Returns
    -------
    tuple
        ``(record or None, alive (B,) bool, divergence_time (B,))``.
    """
    from pptnc_proof.dynamics.simulate import simulate

    alive = np.ones(q0.shape[0], dtype=bool)
    when = np.full(q0.shape[0], np.nan)
    while alive.any():
        members = np.flatnonzero(alive)
        try:
            return simulate(scenario, batch_initial=(q0[members], dq0[members]), keep=keep), alive, when
        except DivergenceError as error:
            culprit = members[getattr(error, "member", 0)]
            alive[culprit] = False
            when[culprit] = error.time
    return None, alive, when


def monte_carlo(scenario, q0, dq0, tol, residual_e1):
    """Settling statistics over a batch of initial states (Theorem 1's state-independence claim).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    q0, dq0 : numpy.ndarray
        ``(B, n)`` initial states.
    tol : float
        User tolerance on ``|e1|`` (rad).
    residual_e1 : float
        Residual bound on ``|e1|`` (rad).

    Returns
    -------
    MonteCarloResult
    """
    B, n = q0.shape
    record, alive, when = simulate_batch_dropping_diverged(scenario, q0, dq0)
    Tc = float(scenario.controller.Tc)
    settle_tol = np.full((B, n), np.nan)
    settle_res = np.full((B, n), np.nan)
    saturated = np.full(B, np.nan)
    after = np.full(B, np.nan)
    if record is not None:
        members = np.flatnonzero(alive)
        abs_e1 = np.abs(record.e1)
        settle_tol[members] = settling_times(record.t, abs_e1, tol)
        settle_res[members] = settling_times(record.t, abs_e1, residual_e1)
        at_limit = np.abs(record.tau) >= np.asarray(record.tau_max)
        saturated[members] = np.mean(np.any(at_limit, axis=2), axis=0)
        late = record.t >= Tc
        after[members] = np.max(abs_e1[late], axis=(0, 2)) if late.any() else np.nan
    return MonteCarloResult(q0=q0, dq0=dq0, diverged=~alive, divergence_time=when,
                            settling_tol=settle_tol, settling_residual=settle_res,
                            saturated_fraction=saturated, max_abs_error_after_Tc=after,
                            tol=float(tol), residual_e1=float(residual_e1), Tc=Tc)


def physical_lower_bound(scenario, arm, tol):
    """The torque-limited lower bound on the nominal settling time, from :mod:`pptnc_proof.analysis.checker`.

    Uses :func:`pptnc_proof.analysis.checker.arm_findings` (bang-bang time of each
    joint at the largest sampled acceleration; the slowest joint is returned).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm : pptnc_proof.dynamics.arms.Arm
    tol : float
        Settling band (rad).

    Returns
    -------
    tuple
        ``(value or None, note)``: None with the reason when the checker (or
        its bound) is not available.
    """
    try:
        from pptnc_proof.analysis.checker import arm_findings
    except ImportError:
        return None, "pptnc_proof.analysis.checker not available: no physical lower bound computed"
    _, bound = arm_findings(scenario, arm, tol)
    if bound is None:
        return None, "the checker computed no physical lower bound"
    return float(np.max(bound)), "pptnc_proof.analysis.checker.arm_findings (bang-bang, torque limits)"
