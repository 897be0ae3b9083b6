"""PID with back-calculation anti-windup, tuned automatically on the scenario.

Source: the paper (Sect. 4.1) tunes its PID with Simulink's PID tuner; we
replace that tool (not available here) by minimising the integral squared
error on the scenario itself [recon: the tuning procedure is ours].

Law per joint, ``e_r = q_d − q`` (Åström & Hägglund, *Advanced PID
Control*, 2006, §3.5 back-calculation)::

    u  = Kp e_r + Ki I + Kd ė_r
    İ  = e_r + (sat(u) − u) / (Ki T_t),   T_t = √(T_i T_d) = √(Kd/Ki)   (anti-windup)

so ``(sat(u) − u)/(Ki T_t) = (sat(u) − u)/√(Ki Kd)``; ``sat`` is the actuator
limit (paper eq. (20)), which the simulator applies as well.

Tuning (:func:`tune_pid`): gains per joint are ``K_i = M̄_i · 10^x`` with
``M̄_i = M_ii(q(0))`` of the scenario's arm (as Simulink's tuner, which
linearises the plant, the tuner may look at the plant; the controller never
does) and one shared ``x = (x_p, x_i, x_d)``, searched by
``scipy.optimize.differential_evolution`` (vectorised: each generation is one
batch simulation of all candidates) over ``x_p ∈ [0, 3]``, ``x_i ∈ [−1, 3]``,
``x_d ∈ [−1, 2.3]`` (the upper Kd bound keeps ``h Kd/M̄ ≤ 1`` at 5 ms), minimising
``ISE = ∫_0^H Σ_i e_i² dt`` on the scenario's mode and step over a horizon
``H = min(duration, T_c)``. Nothing is cached on disk.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pptnc_proof.dynamics.comparators.base import Comparator, broadcast_reference
from pptnc_proof.dynamics.comparators.nominal import scenario_arm, scenario_tau_max
from pptnc_proof.dynamics.protocol import saturate

__all__ = [
    "PIDGains",
    "PIDTuning",
    "PIDController",
    "pid_output",
    "pid_integral_dot",
    "TUNING_BOUNDS",
    "tune_pid",
    "make_pid",
]

#: Search box of the shared log10 gain multipliers (x_p, x_i, x_d).
TUNING_BOUNDS = ((0.0, 3.0), (-1.0, 3.0), (-1.0, 2.3))


@dataclass(frozen=True)
class PIDGains:
    """Per-joint PID gains.

    Attributes
    ----------
    kp, ki, kd : tuple of float
        N·m/rad, N·m/(rad·s), N·m·s/rad; one per joint.
    """

    kp: tuple
    ki: tuple
    kd: tuple


@dataclass(frozen=True)
class PIDTuning:
    """Result of :func:`tune_pid`.

    Attributes
    ----------
    gains : PIDGains
    x : tuple of float
        The shared log10 multipliers found.
    ise : float
        ``∫ Σ e² dt`` of the tuned gains over the horizon, rad²·s.
    horizon : float
        Tuning horizon, s.
    evaluations : int
        Candidate simulations run.
    dt : float
        Step of the tuning simulations, s.
    """

    gains: PIDGains
    x: tuple
    ise: float
    horizon: float
    evaluations: int
    dt: float


def pid_output(e_r, de_r, integral, kp, ki, kd):
    """``u = Kp e_r + Ki I + Kd ė_r`` (Åström & Hägglund 2006, parallel form).

    Parameters
    ----------
    e_r, de_r : numpy.ndarray
        ``q_d − q`` and its rate.
    integral : numpy.ndarray
        Integrator state ``I``.
    kp, ki, kd : numpy.ndarray
        Gains, broadcastable to ``e_r``.

    Returns
    -------
    numpy.ndarray
    """
    return kp * e_r + ki * integral + kd * de_r


def pid_integral_dot(e_r, u, tau_max, ki, kd):
    """``İ = e_r + (sat(u) − u)/√(Ki Kd)`` (back-calculation, Åström & Hägglund 2006, §3.5).

    The usual fallback of the tracking time ``T_t`` to ``T_i = Kp/Ki`` when
    ``Kd = 0`` is not needed here: the tuner's box keeps ``Kd > 0``; a zero
    product gives no anti-windup term.

    Parameters
    ----------
    e_r : numpy.ndarray
        ``q_d − q``.
    u : numpy.ndarray
        Unsaturated output.
    tau_max : numpy.ndarray
        ``(n,)`` limits.
    ki, kd : numpy.ndarray
        Gains.

    Returns
    -------
    numpy.ndarray
    """
    product = np.asarray(ki * kd, dtype=float)
    weight = np.where(product > 0, 1.0 / np.sqrt(np.where(product > 0, product, 1.0)), 0.0)
    return e_r + (saturate(u, tau_max) - u) * weight


class PIDController(Comparator):
    """PID with anti-windup (state ``I`` per joint).

    Parameters
    ----------
    gains : PIDGains or tuple of numpy.ndarray
        Per-joint gains, or ``(kp, ki, kd)`` arrays ``(B, n)`` (one gain set per
        batch member, used by the tuner).
    tau_max : array_like
        ``(n,)`` limits.
    tuning : PIDTuning, optional
        The tuning result the gains come from (kept in ``.tuning``).
    """

    def __init__(self, gains, tau_max, tuning=None):
        if isinstance(gains, PIDGains):
            gains = (gains.kp, gains.ki, gains.kd)
        self.kp, self.ki, self.kd = (np.asarray(g, dtype=float) for g in gains)
        tau_max = np.asarray(tau_max, dtype=float)
        super().__init__(tau_max.size, tau_max.size, "pid", tau_max)
        self.tuning = tuning

    def law(self, t, q, dq, ref, state):
        """PID torque and ``İ``.

        Parameters
        ----------
        t : float
        q, dq : numpy.ndarray
        ref : ReferenceSample
        state : numpy.ndarray
            ``(B, n)`` integrators.

        Returns
        -------
        tuple
            ``tau``, ``İ``, diagnostics ``integral``.
        """
        q_d, dq_d, _ = broadcast_reference(ref, q.shape)
        e_r, de_r = q_d - q, dq_d - dq
        u = pid_output(e_r, de_r, state, self.kp, self.ki, self.kd)
        return u, pid_integral_dot(e_r, u, self.tau_max, self.ki, self.kd), {"integral": state}


def _inertia_scale(arm, scenario):
    """``M̄_i = M_ii(q(0))`` of the true arm (the tuner's plant knowledge)."""
    from pptnc_proof.dynamics.plant import initial_conditions

    q0, _ = initial_conditions(scenario, arm.n)
    return np.diagonal(np.asarray(arm.mass_matrix(q0[:1]))[0]).copy()


def _gains_from_x(x, scale):
    """Per-joint ``(kp, ki, kd)`` arrays ``(S, n)`` from multipliers ``x (3, S)``."""
    x = np.atleast_2d(np.asarray(x, dtype=float).reshape(3, -1))
    return tuple(scale[None, :] * 10.0 ** x[j][:, None] for j in range(3))


def _batch_ise(scenario, scale, tau_max, x):
    """ISE of every candidate column of ``x`` (one batch simulation; diverging members cost 1e6)."""
    from pptnc_proof.errors import DivergenceError
    from pptnc_proof.dynamics.plant import initial_conditions
    from pptnc_proof.dynamics.simulate import simulate

    x = np.asarray(x, dtype=float).reshape(3, -1)
    cost = np.full(x.shape[1], 1.0e6)
    alive = np.arange(x.shape[1])
    q0, dq0 = initial_conditions(scenario, scale.size)
    while alive.size:
        gains = _gains_from_x(x[:, alive], scale)
        batch = (np.repeat(q0[:1], alive.size, 0), np.repeat(dq0[:1], alive.size, 0))
        try:
            record = simulate(scenario, controller=PIDController(gains, tau_max),
                              batch_initial=batch, keep=("e1",))
        except DivergenceError as error:
            alive = np.delete(alive, int(getattr(error, "member", 0) or 0))
            continue
        e2 = np.sum(record.e1 ** 2, axis=2)                         # (T, B)
        cost[alive] = np.trapezoid(e2, record.t, axis=0)
        break
    return cost


def tune_pid(scenario, horizon=None, maxiter=6, popsize=6, seed=0):
    """Tune the PID on the scenario by minimising the ISE (module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    horizon : float, optional
        Tuning horizon in s; default ``min(duration, T_c)``.
    maxiter, popsize : int
        ``differential_evolution`` generations and population multiplier
        (each generation = one batch of ``3·popsize`` simulations).
    seed : int
        Random seed (the tuning is deterministic for a given seed).

    Returns
    -------
    PIDTuning
    """
    from scipy.optimize import differential_evolution

    arm = scenario_arm(scenario)
    horizon = float(min(scenario.simulation.duration, scenario.controller.Tc)
                    if horizon is None else horizon)
    short = scenario.with_simulation(duration=horizon)
    scale = _inertia_scale(arm, scenario)
    tau_max = np.asarray(arm.tau_max, dtype=float)
    counter = {"evaluations": 0}

    def objective(x):
        """Vectorised ISE: ``x`` is ``(3, S)``."""
        counter["evaluations"] += np.asarray(x).reshape(3, -1).shape[1]
        return _batch_ise(short, scale, tau_max, x)

    result = differential_evolution(objective, TUNING_BOUNDS, maxiter=maxiter, popsize=popsize,
                                    seed=seed, vectorized=True, updating="deferred", polish=False,
                                    tol=1e-3)
    kp, ki, kd = (g[0] for g in _gains_from_x(result.x, scale))
    gains = PIDGains(tuple(kp.tolist()), tuple(ki.tolist()), tuple(kd.tolist()))
    return PIDTuning(gains=gains, x=tuple(float(v) for v in result.x), ise=float(result.fun),
                     horizon=horizon, evaluations=counter["evaluations"], dt=float(scenario.simulation.dt))


def make_pid(scenario, arm_nominal=None):
    """Tune (:func:`tune_pid`) and build the PID for a scenario.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    arm_nominal : object, optional
        Unused (the PID is model-free).

    Returns
    -------
    PIDController
        With the tuning result in ``.tuning``.
    """
    tuning = tune_pid(scenario)
    return PIDController(tuning.gains, scenario_tau_max(scenario), tuning=tuning)
