"""Closed-loop simulation of an arm under the PPTNC law (or any controller of the same protocol).

Plant (Sai, Xu & Zhang 2023, eq. (20) [text]; docs/reconstruction.md, "Plant")::

    M(q) q̈ + C(q, q̇) q̇ + G(q) + τ_d = sat(τ),   sat(τ_i) = clip(τ_i, ±τ_max,i)

Two implementations, selected by ``[simulation] mode``:

- ``continuous`` — fixed-step classical RK4 with step ``dt``; the controller
  states (σ̂, η) are part of the ODE state and the controller is evaluated in
  every RK4 stage.
- ``digital`` — the controller runs once per control period ``dt`` with
  zero-order hold on τ; σ̂ and η are updated by backward Euler (exact solves,
  :meth:`pptnc_proof.dynamics.controller.PPTNCController.digital_step`); the arm is
  integrated by RK4 with ``substeps`` steps per period (τ_d is evaluated at
  the RK4 stage times).

Both record every control step ``t_k = k·dt``, ``k = 0..N`` with
``N = round(duration/dt)``: the state at ``t_k``, the torque computed from it
and the true ``q̈(t_k)`` (for the audit). Arm events (``[[arm.events]]``)
switch to ``arm.with_parameters(...)`` for steps whose midpoint lies after
the event time. Divergence (NaN/inf, or ``|q̇| > dq_max``) stops the run with
:class:`~pptnc_proof.errors.DivergenceError` naming the time, the joint and
the batch member, carrying the partial record.

A batch of trajectories (``batch_initial``) advances as one set of
``(B, n)`` arrays.

Hot path: the initial state is validated once; every step then runs with
the arm's unchecked forward dynamics
(:func:`pptnc_proof.dynamics.arms.base.unchecked_forward_dynamics`) and, for the inner
RK4 stages, the controller's ``stage_derivative`` when it has one (τ and the
state derivative without diagnostics). The step's outputs are checked for
NaN/inf and ``dq_max`` once; a step that fails is recomputed with every
stage checked — the same arithmetic, so the same numbers — which raises the
divergence naming the first bad value, exactly as a fully checked run. A
controller that also offers ``digital_update`` and ``diagnostics`` (the PPTNC
law) computes no diagnostics in the loop: the record's diagnostics are
evaluated afterwards from the stored ``q``, ``q̇`` and controller state, bit
for bit the per-step values.
"""

import math
from dataclasses import dataclass, fields, replace
from typing import NamedTuple

import numpy as np

from pptnc_proof.dynamics.arms.base import unchecked_forward_dynamics
from pptnc_proof.dynamics.controller import PPTNCController
from pptnc_proof.errors import DivergenceError, InputError
from pptnc_proof.input.reference import Reference, ReferenceSample

__all__ = [
    "SIGNALS",
    "DIAGNOSTIC_SIGNALS",
    "SimulationRecord",
    "build_plant",
    "initial_conditions",
    "simulate",
]

#: Controller diagnostics stored in the record (NaN when a controller does not provide one).
DIAGNOSTIC_SIGNALS = ("sigma_hat", "eta", "e1", "s2", "xi1", "xi1_bar", "xi1_dot", "xi2_bar",
                      "psi_norm2", "g_tau", "kappa_eta", "network_term")
#: Every ``(T, B, n)`` signal of a :class:`SimulationRecord`.
SIGNALS = ("q", "dq", "ddq", "q_d", "dq_d", "ddq_d", "tau", "tau_sat", "tau_d") + DIAGNOSTIC_SIGNALS


@dataclass(frozen=True)
class SimulationRecord:
    """A simulated run, sampled at every control step.

    Signals are arrays ``(T, B, n)`` (time, batch member, joint); ``t`` is
    ``(T,)``. ``tau`` is the commanded torque, ``tau_sat = sat(tau)`` the
    applied one (20); ``ddq`` the true acceleration at ``t_k``. A signal not
    kept (``simulate(..., keep=...)``) is None.

    Attributes
    ----------
    scenario, mode, controller : str
    dt : float
        Step (continuous) or control period (digital), s.
    substeps : int
    duration : float
        Requested duration (s); ``t[-1]`` is shorter after a divergence.
    Tc : float
        The predefined time of the scenario's controller.
    tau_max : numpy.ndarray
        ``(n,)`` torque limits.
    diverged : dict or None
        ``{"time", "joint", "member", "reason"}`` after a divergence.
    """

    t: np.ndarray
    q: np.ndarray = None
    dq: np.ndarray = None
    ddq: np.ndarray = None
    q_d: np.ndarray = None
    dq_d: np.ndarray = None
    ddq_d: np.ndarray = None
    tau: np.ndarray = None
    tau_sat: np.ndarray = None
    tau_d: np.ndarray = None
    sigma_hat: np.ndarray = None
    eta: np.ndarray = None
    e1: np.ndarray = None
    s2: np.ndarray = None
    xi1: np.ndarray = None
    xi1_bar: np.ndarray = None
    xi1_dot: np.ndarray = None
    xi2_bar: np.ndarray = None
    psi_norm2: np.ndarray = None
    g_tau: np.ndarray = None
    kappa_eta: np.ndarray = None
    network_term: np.ndarray = None
    scenario: str = ""
    mode: str = "continuous"
    controller: str = "pptnc"
    dt: float = 0.0
    substeps: int = 1
    duration: float = 0.0
    Tc: float = 0.0
    tau_max: np.ndarray = None
    diverged: dict = None

    @property
    def n(self):
        """Number of joints."""
        return int(np.size(self.tau_max))

    @property
    def batch(self):
        """Number of trajectories B."""
        first = next(getattr(self, k) for k in SIGNALS if getattr(self, k) is not None)
        return first.shape[1]

    def joint(self, i, b=0):
        """Every kept signal of joint ``i`` (0-based) of batch member ``b``, as ``(T,)`` arrays.

        Parameters
        ----------
        i : int
            Joint index.
        b : int, optional
            Batch member.

        Returns
        -------
        dict of str to numpy.ndarray
            Includes ``"t"``.
        """
        out = {"t": self.t}
        for key in SIGNALS:
            value = getattr(self, key)
            if value is not None:
                out[key] = value[:, b, i]
        return out

    def arrays(self):
        """Every array and metadata item, e.g. for ``numpy.savez``.

        Returns
        -------
        dict
        """
        out = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if value is None:
                continue
            out[f.name] = np.asarray(str(value) if isinstance(value, dict) else value)
        return out


# ---------------------------------------------------------------- set-up


def build_plant(scenario):
    """The arm of a scenario, and the arms in force after each ``[[arm.events]]`` entry.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    arm : pptnc_proof.dynamics.arms.Arm
    events : list of (float, Arm)
        ``(time, arm for t > time)`` in time order; changes accumulate.

    Raises
    ------
    InputError
        No ``[arm]`` section, or an arm/event the arm builder rejects.
    """
    from pptnc_proof.dynamics.arms import build_arm

    spec = scenario.arm
    if spec is None:
        raise InputError("[arm] is required to simulate (model = \"two_link\"|\"nine_link\" or urdf)",
                         code="missing-key")
    arm = build_arm(model=spec.model, urdf=spec.urdf, tau_max=spec.tau_max, parameters=dict(spec.parameters))
    events, current = [], arm
    for event in sorted(spec.events, key=lambda e: e.time):
        current = current.with_parameters(**dict(event.parameters))
        events.append((float(event.time), current))
    return arm, events


def initial_conditions(scenario, n, batch_initial=None):
    """``(q(0), q̇(0))`` as ``(B, n)`` arrays: ``batch_initial``, else ``[initial]``, else zeros.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    n : int
    batch_initial : tuple of array_like, optional
        ``(q0, dq0)``, each ``(B, n)`` (or ``(n,)``).

    Returns
    -------
    q0, dq0 : numpy.ndarray

    Raises
    ------
    InputError
        Wrong shapes or non-finite values.
    """
    if batch_initial is None:
        q0 = np.zeros(n) if scenario.initial.q is None else np.asarray(scenario.initial.q, dtype=float)
        dq0 = np.zeros(n) if scenario.initial.dq is None else np.asarray(scenario.initial.dq, dtype=float)
    else:
        try:
            q0, dq0 = (np.asarray(x, dtype=float) for x in batch_initial)
        except (TypeError, ValueError):
            raise InputError("batch_initial must be a pair (q0, dq0) of numeric arrays", code="bad-shape") from None
    q0, dq0 = np.atleast_2d(q0), np.atleast_2d(dq0)
    if q0.ndim != 2 or q0.shape[1] != n or q0.shape != dq0.shape:
        raise InputError(f"initial q and dq must both be (B, {n}); got {q0.shape} and {dq0.shape}",
                         code="bad-shape")
    if not (np.isfinite(q0).all() and np.isfinite(dq0).all()):
        raise InputError("initial q or dq contains NaN or inf", code="not-finite")
    return q0.copy(), dq0.copy()


class _Recorder:
    """Preallocated ``(T, B, n)`` buffers for the kept signals.

    With ``rebuild`` (a controller offering ``diagnostics(q, dq, ref, state)``,
    and the reference at the control steps) the loop stores no diagnostics:
    it stores ``q``, ``q̇`` and the controller state, and :meth:`record`
    evaluates the kept diagnostics for all rows at once, in chunks (the law
    is a pure function of them, so the numbers are those of the loop).
    """

    def __init__(self, steps, batch, n, keep, rebuild=None, n_states=0):
        self.t = np.full(steps, np.nan)
        self.rebuild = rebuild
        self.rebuilt = tuple(key for key in keep if key in DIAGNOSTIC_SIGNALS) if rebuild is not None else ()
        direct = tuple(key for key in keep if key not in self.rebuilt)
        self.buffers = {key: np.full((steps, batch, n), np.nan) for key in direct}
        self.items = tuple(self.buffers.items())
        self.inputs = None
        if self.rebuilt:
            self.inputs = (np.full((steps, batch, n), np.nan), np.full((steps, batch, n), np.nan),
                           np.full((steps, batch, n_states), np.nan))
        self.rows = 0

    def store(self, k, t, diagnostics, **values):
        """Write row ``k`` from the controller's diagnostics (or None) and the plant's ``(B, n)`` arrays.

        ``values`` holds ``state`` (the controller state at ``t_k``) besides the signals.
        """
        self.t[k] = t
        for key, buffer in self.items:
            value = values.get(key)
            if value is None and diagnostics is not None:
                value = diagnostics.get(key)
            if value is not None:
                buffer[k] = value
        if self.inputs is not None:
            self.inputs[0][k], self.inputs[1][k], self.inputs[2][k] = values["q"], values["dq"], values["state"]
        self.rows = k + 1

    def _rebuilt_signals(self, chunk=1 << 15):
        """The kept diagnostics of rows ``0..rows-1``, evaluated by the controller on flattened rows."""
        controller, grid = self.rebuild
        rows = self.rows
        q, dq, state = (x[:rows] for x in self.inputs)
        batch, n = q.shape[1], q.shape[2]
        flat = [x.reshape(rows * batch, -1) for x in (q, dq, state)]
        desired = [np.broadcast_to(x[:rows, None, :], (rows, batch, n)).reshape(rows * batch, n)
                   for x in (grid.q_d, grid.dq_d, grid.ddq_d)]
        out = {key: np.empty((rows * batch, n)) for key in self.rebuilt}
        for start in range(0, rows * batch, chunk):
            part = slice(start, start + chunk)
            ref = ReferenceSample(desired[0][part], desired[1][part], desired[2][part])
            values = controller.diagnostics(flat[0][part], flat[1][part], ref, flat[2][part], keys=self.rebuilt)
            for key in self.rebuilt:
                out[key][part] = values[key]
        return {key: value.reshape(rows, batch, n) for key, value in out.items()}

    def record(self, **metadata):
        """The :class:`SimulationRecord` of the rows written so far."""
        signals = {key: buffer[:self.rows] for key, buffer in self.buffers.items()}
        if self.rebuilt and self.rows:
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                signals.update(self._rebuilt_signals())
        elif self.rebuilt:
            signals.update({key: np.empty((0,) + self.inputs[0].shape[1:]) for key in self.rebuilt})
        return SimulationRecord(t=self.t[:self.rows], **signals, **metadata)


class _Blowup(Exception):
    """Internal: a non-finite or out-of-bound state inside a step."""

    def __init__(self, member, joint, reason):
        super().__init__(reason)
        self.member, self.joint, self.reason = member, joint, reason


def _first_bad(arrays, names, dq_max=None):
    """Raise :class:`_Blowup` for the first non-finite entry (or ``|q̇| > dq_max``)."""
    n = arrays[0].shape[1]
    for array, name in zip(arrays, names):
        bad = ~np.isfinite(array)
        if bad.any():
            b, j = np.argwhere(bad)[0]
            raise _Blowup(int(b), int(j) % n, f"{name} is {array[b, j]}")
    if dq_max is not None:
        over = np.abs(arrays[1]) > dq_max
        if over.any():
            b, j = np.argwhere(over)[0]
            raise _Blowup(int(b), int(j), f"|dq| = {abs(arrays[1][b, j]):.4g} rad/s exceeds dq_max = {dq_max:g}")


def _accelerations(arm, q, dq, torque):
    """``q̈`` of the plant (20) for the applied torque ``sat(τ) − τ_d``, finite inputs only."""
    _first_bad((q, dq, torque), ("q", "dq", "applied torque"))
    return arm.forward_dynamics(q, dq, torque)


def _no_check(arrays, names, dq_max=None):
    """The fast path's stand-in for :func:`_first_bad` (the step's result is checked instead)."""


# ---------------------------------------------------------------- stepping


@dataclass(frozen=True)
class _Stepper:
    """Everything one control step needs, in a checked or a fast (unchecked) flavour.

    The checked flavour validates every RK4 stage (controller outputs and the
    arm's inputs) and names the first bad value; the fast one calls the arm's
    unchecked forward dynamics and leaves the check to the end of the step.
    Both do the same arithmetic, so a step redone checked gives the same
    numbers (and the precise divergence message).
    """

    controller: object
    stage: object  # (t, q, dq, ref, c) -> (tau, state_dot)
    accel: object  # (q, dq, torque) -> q̈
    check: object  # _first_bad or _no_check
    tau_max: np.ndarray
    tau_min: np.ndarray
    refs: tuple  # ReferenceSample per half-step grid index
    tau_d: np.ndarray
    h: float
    m: int
    lean: bool  # the controller offers digital_update/stage_derivative/diagnostics: no per-step diagnostics


class _Sampled(NamedTuple):
    """A lean step's controller output (the attributes of ``ControlOutput`` the loop reads)."""

    tau: np.ndarray
    state_dot: np.ndarray
    diagnostics: dict


def _lean(controller):
    """True when the controller can skip per-step diagnostics (they are rebuilt for the whole record).

    ``diagnostics(q, dq, ref, state, keys=...)`` must return the per-step values for flattened rows.
    """
    return all(callable(getattr(controller, name, None))
               for name in ("digital_update", "stage_derivative", "diagnostics"))


def _steppers(controller, arm, refs, tau_d, h, m):
    """The (checked, fast) :class:`_Stepper` pair for one arm."""
    stage = getattr(controller, "stage_derivative", None)
    if stage is None:
        def stage(t, q, dq, ref, c):
            """Inner RK4 stage through the protocol's ``derivative``."""
            out = controller.derivative(t, q, dq, ref, c)
            return out.tau, out.state_dot
    tau_max = np.asarray(arm.tau_max, dtype=float)
    common = dict(controller=controller, stage=stage, tau_max=tau_max, tau_min=-tau_max, refs=refs,
                  tau_d=tau_d, h=h, m=m, lean=_lean(controller))
    checked = _Stepper(accel=lambda q, dq, torque: _accelerations(arm, q, dq, torque), check=_first_bad, **common)
    return checked, replace(checked, accel=unchecked_forward_dynamics(arm), check=_no_check)


def _saturate(step, tau):
    """``sat(τ)`` of (20) with the stepper's limits (bitwise ``np.clip``)."""
    return np.minimum(np.maximum(tau, step.tau_min), step.tau_max)  # (20)


_REFERENCE_CACHE = {}


def _reference(scenario, n):
    """``Reference.from_scenario`` memoised on the expressions it reads (sympy set-up costs ~30 ms a run)."""
    arm_model = scenario.arm.model if scenario.arm is not None else None
    key = (tuple(scenario.reference.q_d or ()), arm_model, tuple(scenario.disturbance.tau_d or ()), int(n))
    reference = _REFERENCE_CACHE.get(key)
    if reference is None:
        reference = Reference.from_scenario(scenario, n)
        if len(_REFERENCE_CACHE) >= 64:
            _REFERENCE_CACHE.clear()
        _REFERENCE_CACHE[key] = reference
    return reference


def _reference_samples(grid):
    """One ``ReferenceSample`` per half-step grid index (built once, not per RK4 stage)."""
    return tuple(ReferenceSample(a, b, c) for a, b, c in zip(grid.q_d, grid.dq_d, grid.ddq_d))


def _continuous_stage(step, t, q, dq, c, j):
    """One inner RK4 stage of the continuous form: controller and arm together; returns (q̈, ċ)."""
    tau, state_dot = step.stage(t, q, dq, step.refs[j], c)
    step.check((tau, state_dot), ("commanded tau", "controller state derivative"))
    return step.accel(q, dq, _saturate(step, tau) - step.tau_d[j]), state_dot


def _continuous_sample(step, k, q, dq, c):
    """The controller and the plant at ``t_k`` (the first RK4 stage); returns (out, sat τ, q̈, None)."""
    j = 2 * k
    if step.lean:
        out = _Sampled(*step.stage(k * step.h, q, dq, step.refs[j], c), None)
    else:
        out = step.controller.derivative(k * step.h, q, dq, step.refs[j], c)
    step.check((out.tau, out.state_dot), ("commanded tau", "controller state derivative"))
    tau_sat = _saturate(step, out.tau)  # (20)
    return out, tau_sat, step.accel(q, dq, tau_sat - step.tau_d[j]), None


def _continuous_advance(step, k, q, dq, c, sample):
    """Classical RK4 over ``[t_k, t_k + h]`` from the stage-1 ``sample``; returns (q, q̇, state)."""
    h = step.h
    t, j = k * h, 2 * k
    out, _, ddq1, _ = sample
    q2, dq2, c2 = q + 0.5 * h * dq, dq + 0.5 * h * ddq1, c + 0.5 * h * out.state_dot
    a2, d2 = _continuous_stage(step, t + 0.5 * h, q2, dq2, c2, j + 1)
    q3, dq3, c3 = q + 0.5 * h * dq2, dq + 0.5 * h * a2, c + 0.5 * h * d2
    a3, d3 = _continuous_stage(step, t + 0.5 * h, q3, dq3, c3, j + 1)
    q4, dq4, c4 = q + h * dq3, dq + h * a3, c + h * d3
    a4, d4 = _continuous_stage(step, t + h, q4, dq4, c4, j + 2)
    new_q = q + h / 6 * (dq + 2 * dq2 + 2 * dq3 + dq4)
    new_dq = dq + h / 6 * (ddq1 + 2 * a2 + 2 * a3 + a4)
    new_c = c + h / 6 * (out.state_dot + 2 * d2 + 2 * d3 + d4)
    return new_q, new_dq, new_c


def _digital_sample(step, k, q, dq, c):
    """The controller at ``t_k`` (τ to hold, backward-Euler states) and the plant's ``q̈(t_k)``."""
    j = 2 * step.m * k
    if step.lean:
        tau, new_c = step.controller.digital_update(k * step.h, q, dq, step.refs[j], c, step.h)
        out = _Sampled(tau, None, None)
    else:
        out, new_c = step.controller.digital_step(k * step.h, q, dq, step.refs[j], c, step.h)
    step.check((out.tau, new_c), ("commanded tau", "controller state"))
    tau_sat = _saturate(step, out.tau)  # (20), held over the period
    return out, tau_sat, step.accel(q, dq, tau_sat - step.tau_d[j]), new_c


def _digital_advance(step, k, q, dq, c, sample):
    """``m`` RK4 sub-steps of the arm over one control period with τ held (ZOH).

    The state ``x = [q, q̇]`` is advanced as one ``(B, 2n)`` array (the same
    operations, element by element, as separate q and q̇ updates).
    """
    _, tau_sat, a1, new_c = sample
    m, accel, tau_d, n = step.m, step.accel, step.tau_d, q.shape[1]
    hs = step.h / m
    half, sixth = 0.5 * hs, hs / 6
    x = np.concatenate((q, dq), axis=1)
    for i in range(m):
        j = 2 * m * k + 2 * i
        torque_mid = tau_sat - tau_d[j + 1]
        if i > 0:
            a1 = accel(x[:, :n], x[:, n:], tau_sat - tau_d[j])
        k1 = np.concatenate((x[:, n:], a1), axis=1)
        x2 = x + half * k1
        k2 = np.concatenate((x2[:, n:], accel(x2[:, :n], x2[:, n:], torque_mid)), axis=1)
        x3 = x + half * k2
        k3 = np.concatenate((x3[:, n:], accel(x3[:, :n], x3[:, n:], torque_mid)), axis=1)
        x4 = x + hs * k3
        k4 = np.concatenate((x4[:, n:], accel(x4[:, :n], x4[:, n:], tau_sat - tau_d[j + 2])), axis=1)
        x = x + sixth * (k1 + 2 * k2 + 2 * k3 + k4)
    return x[:, :n], x[:, n:], new_c


_STEPPERS = {"continuous": (_continuous_sample, _continuous_advance),
             "digital": (_digital_sample, _digital_advance)}


def _all_finite(*arrays):
    """True when no array holds NaN/inf (a sum is non-finite otherwise; an overflowing sum only costs a re-check)."""
    total = 0.0
    for array in arrays:
        total += float(array.sum())
    return math.isfinite(total)


def _fast_step(pair, sample_at, advance, k, q, dq, c, dq_max, last):
    """Sample and advance one control step on the fast path; None when anything is not finite or too fast.

    The caller then redoes the step on the checked path (same numbers),
    which names the first bad value exactly as a fully checked run would.
    """
    fast = pair[1]
    sample = sample_at(fast, k, q, dq, c)
    out, _, ddq, new_c = sample
    controller_part = out.state_dot if new_c is None else new_c
    if last:
        return (sample, None) if _all_finite(out.tau, ddq, controller_part) else None
    new_q, new_dq, new_c = new_state = advance(fast, k, q, dq, c, sample)
    speed = float(np.abs(new_dq).max())
    if not _all_finite(out.tau, ddq, controller_part, new_q, new_c) or not math.isfinite(speed):
        return None
    if dq_max is not None and speed > dq_max:
        return None
    return sample, new_state


def _step_count(simulation):
    """``N = round(duration/dt)`` control steps (at least 1)."""
    return max(1, int(round(simulation.duration / simulation.dt)))


def _divergence(recorder, metadata, blowup, t, mode, dt):
    """The :class:`DivergenceError` of a run stopped at time ``t``."""
    where = f"joint {blowup.joint + 1}" + (f" of trajectory {blowup.member}" if recorder.buffers and
                                             next(iter(recorder.buffers.values())).shape[1] > 1 else "")
    info = {"time": t, "joint": blowup.joint, "member": blowup.member, "reason": blowup.reason}
    partial = recorder.record(**metadata, diverged=info)
    message = (f"simulation diverged at t = {t:.6g} s ({mode}, dt = {dt:g} s): {where}: {blowup.reason}")
    error = DivergenceError(message, time=t, joint=blowup.joint, partial=partial)
    error.member = blowup.member
    return error


def simulate(scenario, controller=None, batch_initial=None, progress=None, *, arm=None, keep=None):
    """Simulate a scenario in its ``[simulation]`` mode (see the module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    controller : object, optional
        Anything with the controller protocol (``n``, ``n_states``, ``name``,
        ``initial_state``, ``derivative``, ``digital_step``); default the PPTNC
        law of the scenario's ``[controller]`` and ``[network]``.
    batch_initial : tuple of array_like, optional
        ``(q0, dq0)`` of shape ``(B, n)``: B trajectories advanced together.
    progress : callable, optional
        Called as ``progress(k, N)`` after some of the N steps and at the end.
    arm : pptnc_proof.dynamics.arms.Arm, optional
        Use this arm instead of building the scenario's (events still apply
        only when the arm is built from the scenario).
    keep : iterable of str, optional
        Signals to record (default all of :data:`SIGNALS`); a big batch may
        keep only a few.

    Returns
    -------
    SimulationRecord

    Raises
    ------
    DivergenceError
        NaN/inf or ``|q̇| > dq_max``; ``.partial`` holds the record so far,
        ``.time`` and ``.joint`` (0-based) say where, ``.member`` which trajectory.
    InputError
        Bad scenario, initial state or ``keep`` names.
    """
    events = []
    if arm is None:
        arm, events = build_plant(scenario)
    n = arm.n
    sim = scenario.simulation
    q, dq = initial_conditions(scenario, n, batch_initial)
    if controller is None:
        controller = PPTNCController(scenario.controller, scenario.network, arm.tau_max, n)
    keep = SIGNALS if keep is None else tuple(keep)
    unknown = sorted(set(keep) - set(SIGNALS))
    if unknown:
        raise InputError(f"unknown signal(s) {unknown} (valid: {', '.join(SIGNALS)})", code="unknown-key")
    steps, h = _step_count(sim), float(sim.dt)
    m = int(sim.substeps) if sim.mode == "digital" else 1
    reference = _reference(scenario, n)
    half_grid = np.arange(2 * m * (steps + 1) + 1) * (h / (2 * m))
    grid, tau_d = reference.sample(half_grid), reference.disturbance(half_grid)
    c = controller.initial_state(q.shape[0])
    control_grid = ReferenceSample(grid.q_d[::2 * m], grid.dq_d[::2 * m], grid.ddq_d[::2 * m])
    recorder = _Recorder(steps + 1, q.shape[0], n, keep,
                         rebuild=(controller, control_grid) if _lean(controller) else None,
                         n_states=controller.n_states)
    metadata = dict(scenario=scenario.name, mode=sim.mode, controller=getattr(controller, "name", "controller"),
                    dt=h, substeps=m, duration=float(sim.duration), Tc=float(scenario.controller.Tc),
                    tau_max=np.asarray(arm.tau_max, dtype=float))
    sample_at, advance = _STEPPERS[sim.mode]
    refs = _reference_samples(grid)
    pairs = [_steppers(controller, a, refs, tau_d, h, m) for a in [arm] + [e[1] for e in events]]
    every = max(1, steps // 200)
    active, next_event = pairs[0], 0
    store = recorder.store
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        for k in range(steps + 1):
            while next_event < len(events) and (k + 0.5) * h > events[next_event][0]:
                next_event += 1
                active = pairs[next_event]
            fast = _fast_step(active, sample_at, advance, k, q, dq, c, sim.dq_max, k == steps)
            if fast is None:  # redo the step checked: the same numbers, or the precise divergence
                try:
                    sample = sample_at(active[0], k, q, dq, c)
                except _Blowup as blowup:
                    raise _divergence(recorder, metadata, blowup, k * h, sim.mode, h) from None
            else:
                sample, new_state = fast
            out, tau_sat, ddq, _ = sample
            j = 2 * m * k
            store(k, k * h, out.diagnostics, q=q, dq=dq, ddq=ddq, q_d=grid.q_d[j], dq_d=grid.dq_d[j],
                  ddq_d=grid.ddq_d[j], tau=out.tau, tau_sat=tau_sat, tau_d=tau_d[j], state=c)
            if k == steps:
                break
            if fast is None:
                try:
                    new_state = advance(active[0], k, q, dq, c, sample)
                    _first_bad(new_state, ("q", "dq", "controller state"), sim.dq_max)
                except _Blowup as blowup:
                    raise _divergence(recorder, metadata, blowup, (k + 1) * h, sim.mode, h) from None
            q, dq, c = new_state
            if progress is not None and k % every == 0:
                progress(k, steps)
    if progress is not None:
        progress(steps, steps)
    return recorder.record(**metadata)
