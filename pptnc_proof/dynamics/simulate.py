"""Closed-loop simulation of an arm under the PPTNC law (or any controller of the same protocol).

Plant (Sai, Xu & Zhang 2023, eq. (20) [text]; docs/reconstruction.md, "Plant")::

    M(q) q̈ + C(q, q̇) q̇ + G(q) + τ_d = sat(τ),   sat(τ_i) = clip(τ_i, ±τ_max,i)

Two implementations, selected by ``[simulation] mode``:

- ``continuous`` — fixed-step classical RK4 with step ``dt``; the controller
  states (σ̂, η) are part of the ODE state and the controller is evaluated in
  every RK4 stage.
- ``digital`` — the controller runs once per control period ``dt`` with
  zero-order hold on τ; σ̂ and η are updated by the named scheme of
  ``[simulation] eta_update`` / ``sigma_update`` (``held``, ``implicit``,
  ``explicit``: :mod:`pptnc_proof.dynamics.controller`); the arm is
  integrated by RK4 with ``substeps`` steps per period (τ_d is evaluated at
  the RK4 stage times).

Both record every control step ``t_k = k·dt``, ``k = 0..N`` with
``N = round(duration/dt)``: the state at ``t_k``, the torque computed from it
and the true ``q̈(t_k)`` (for the audit), in a
:class:`~pptnc_proof.dynamics.record.SimulationRecord`. The scenario is
resolved once (:func:`pptnc_proof.dynamics.plant.resolve`: arm, events,
torque limits, ``s``, reference); arm events (``[[arm.events]]``) switch to
the event's arm for steps whose midpoint lies after the event time
(:func:`pptnc_proof.dynamics.plant.event_steps`). One step of either mode is
:mod:`pptnc_proof.dynamics.steppers`. Divergence (NaN/inf, or ``|q̇| > dq_max``) stops the run with
:class:`~pptnc_proof.errors.DivergenceError` naming the time, the joint and
the batch member, carrying the partial record.

A batch of trajectories (``batch_initial``) advances as one set of
``(B, n)`` arrays. With ``on_divergence="drop"`` a diverging member is
removed from the batch (its time is in ``record.divergence_time``, its later
rows are NaN) and the others go on; ``record_every`` keeps every k-th row
only (long fine-step runs).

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

import numpy as np

from pptnc_proof.dynamics.plant import (ResolvedScenario, event_steps, initial_conditions, loop_gain, resolve,
                                        scenario_reference)
from pptnc_proof.dynamics.record import DIAGNOSTIC_SIGNALS, SIGNALS, Recorder, SimulationRecord
from pptnc_proof.dynamics.steppers import (STEPPERS, Blowup, fast_step, first_bad, is_lean, reference_samples,
                                           stepper_pair)
from pptnc_proof.errors import DivergenceError, InputError
from pptnc_proof.input.reference import ReferenceSample

__all__ = [
    "SIGNALS",
    "DIAGNOSTIC_SIGNALS",
    "SimulationRecord",
    "simulate",
]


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


def _kernel_models(controller, arm, events):
    """The kernel's arm arrays (the arm and each event's), or None when the loop is not the compiled one.

    The compiled loop (:mod:`pptnc_proof.dynamics.kernel`) runs the PPTNC law
    (:class:`~pptnc_proof.dynamics.controller.PPTNCController`, exactly that
    class) on an arm with a rigid-body model (Pinocchio, or the two-link
    arm's); any other controller (the comparators) runs in the stepped loop
    of :mod:`pptnc_proof.dynamics.steppers`.
    """
    from pptnc_proof.dynamics.controller import PPTNCController

    if type(controller) is not PPTNCController:
        return None
    arms = [arm] + [event[1] for event in events]
    models = [rigid_body_arrays(a) for a in arms]
    if any(model is None for model in models):
        return None
    return models


def rigid_body_arrays(arm):
    """The kernel's arrays of an arm's rigid-body model (cached on the arm), or None without one.

    Parameters
    ----------
    arm : pptnc_proof.dynamics.arms.Arm

    Returns
    -------
    tuple of numpy.ndarray or None
    """
    cached = getattr(arm, "_kernel_arrays", None)
    if cached is not None:
        return cached
    from pptnc_proof.dynamics import kernel
    from pptnc_proof.dynamics.arms.two_link import TwoLinkArm

    if isinstance(arm, TwoLinkArm):  # the closed form, with its Pinocchio model's arrays beside it
        from pptnc_proof.dynamics.arms.pinocchio_arm import _two_link_model

        rb = kernel.rigid_body_model(_two_link_model(arm.parameters))
        rb.closed_form = kernel.two_link_closed_form(arm.parameters)
    elif getattr(arm, "model", None) is not None:
        rb = kernel.rigid_body_model(arm.model)
    else:
        return None
    arrays = rb.arrays()
    try:
        arm._kernel_arrays = arrays
    except AttributeError:
        pass
    return arrays


def _simulate_compiled(models, controller, scenario, arm, events, q, dq, c, grid, tau_d, control_grid, steps, h, m,
                       every, keep, on_divergence, progress):
    """:func:`simulate` through the compiled closed loop (same record, same divergence rules)."""
    from pptnc_proof.dynamics import kernel

    sim = scenario.simulation
    n, batch = arm.n, q.shape[0]
    digital = sim.mode == "digital"
    switch = np.asarray(event_steps(events, h), dtype=np.int64)
    P = np.ascontiguousarray(np.broadcast_to(controller.parameters_for(batch), (batch, n, len(kernel.PARAMETERS))))
    rebuilt = any(key in DIAGNOSTIC_SIGNALS for key in keep)
    groups = tuple(group for group, needed in (("q", rebuilt or "q" in keep or "dq" in keep),
                                               ("ddq", "ddq" in keep), ("tau", "tau" in keep or "tau_sat" in keep),
                                               ("state", rebuilt)) if needed)
    if progress is not None:
        progress(0, steps)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        grids = (grid.q_d, grid.dq_d, grid.ddq_d)
        if digital:
            outs, fail = kernel.run_digital(models, switch, q, dq, c, P, controller.variant, *controller.scheme_codes,
                                            controller.rbf, grids, tau_d, h, m, steps, every, sim.dq_max, groups)
        else:
            outs, fail = kernel.run_continuous(models, switch, q, dq, c, P, controller.variant, controller.rbf, grids,
                                               tau_d, h, steps, every, sim.dq_max, groups)
    if progress is not None:
        progress(steps, steps)
    outs = tuple(out.transpose(1, 0, 2) for out in outs)  # (rows, B, ·), the record's layout
    rows_total = steps // every + 1
    failed = np.isfinite(fail[:, 0])
    rows = rows_total
    error_member = None
    drop = on_divergence == "drop"
    if failed.any() and (not drop or failed.all()):
        times = np.where(failed, fail[:, 0], np.inf)
        error_member = int(np.argmin(times) if not drop else np.argmax(np.where(failed, fail[:, 0], -np.inf)))
        rows = int(fail[error_member, 3])
    recorder = Recorder(rows, batch, n, keep, rebuild=(controller, control_grid), n_states=controller.n_states)
    recorder.t[:] = np.arange(rows) * (every * h)
    values = dict(q=outs[0], dq=outs[1], ddq=outs[2], tau=outs[3], tau_sat=outs[4],
                  q_d=control_grid.q_d[:rows, None, :], dq_d=control_grid.dq_d[:rows, None, :],
                  ddq_d=control_grid.ddq_d[:rows, None, :], tau_d=tau_d[::2 * m * every][:rows, None, :])
    for key, buffer in recorder.buffers.items():
        if key in values:
            buffer[:] = values[key][:rows]
    if recorder.inputs is not None:
        recorder.inputs = (outs[0][:rows], outs[1][:rows], outs[5][:rows])
    recorder.rows = rows
    metadata = dict(scenario=scenario.name, mode=sim.mode, controller=getattr(controller, "name", "controller"),
                    dt=h, substeps=m, duration=float(sim.duration), Tc=float(scenario.controller.Tc),
                    tau_max=np.asarray(arm.tau_max, dtype=float),
                    eta_update=controller.eta_update if digital else None,
                    sigma_update=controller.sigma_update if digital else None, record_every=every)
    if drop:
        metadata["divergence_time"] = np.where(failed, fail[:, 0], np.nan)
    if error_member is not None:
        when, joint, reason = fail[error_member, :3]
        blowup = Blowup(error_member, int(joint), _reason(int(reason), sim.dq_max))
        raise _divergence(recorder, metadata, blowup, float(when), sim.mode, h) from None
    return recorder.record(**metadata)


def _reason(code, dq_max):
    """The divergence message of a kernel reason code (:data:`pptnc_proof.dynamics.kernel.REASONS`)."""
    from pptnc_proof.dynamics.kernel import REASONS

    if code == 4:
        return f"|dq| exceeds dq_max = {dq_max:g} rad/s"
    return REASONS[code]


def simulate(scenario, controller=None, batch_initial=None, progress=None, *, arm=None, keep=None,
             on_divergence="raise", record_every=1):
    """Simulate a scenario in its ``[simulation]`` mode (see the module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario or pptnc_proof.dynamics.plant.ResolvedScenario
        A scenario is resolved here (:func:`pptnc_proof.dynamics.plant.resolve`);
        pass a resolved one to reuse its arm and reference.
    controller : object, optional
        Anything with the controller protocol (``n``, ``n_states``, ``name``,
        ``initial_state``, ``derivative``, ``digital_step``); default the PPTNC
        law of the scenario's ``[controller]`` and ``[network]`` with the
        resolved ``s = γ/T_c``.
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
    on_divergence : {"raise", "drop"}, optional
        ``"raise"`` (default): the first diverging member stops the run.
        ``"drop"``: it is removed from the batch and the run goes on; the
        record's ``divergence_time`` says when (the run still raises when
        every member has diverged). A controller offering
        ``select_members(rows)`` (per-member parameters) is told which rows remain.
    record_every : int, optional
        Record every k-th step only (``N`` must be a multiple of it).

    Returns
    -------
    SimulationRecord

    Raises
    ------
    DivergenceError
        NaN/inf or ``|q̇| > dq_max``; ``.partial`` holds the record so far,
        ``.time`` and ``.joint`` (0-based) say where, ``.member`` which trajectory.
    InputError
        Bad scenario, initial state, ``keep`` names or ``record_every``.
    """
    if arm is None:
        plant = resolve(scenario)
        scenario, arm, events, reference = plant.scenario, plant.arm, plant.events, plant.reference
    else:
        plant = None
        scenario = scenario.scenario if isinstance(scenario, ResolvedScenario) else scenario
        events, reference = (), scenario_reference(scenario, arm.n)
    n = arm.n
    sim = scenario.simulation
    q, dq = initial_conditions(scenario, n, batch_initial)
    if controller is None:
        from pptnc_proof.dynamics.controller import PPTNCController

        s = plant.s if plant is not None else loop_gain(scenario.controller)
        controller = PPTNCController(scenario.controller, scenario.network, arm.tau_max, n, s=s,
                                     eta_update=sim.eta_update, sigma_update=sim.sigma_update)
    if on_divergence not in ("raise", "drop"):
        raise InputError(f"on_divergence must be 'raise' or 'drop', got {on_divergence!r}", code="out-of-range")
    keep = SIGNALS if keep is None else tuple(keep)
    unknown = sorted(set(keep) - set(SIGNALS))
    if unknown:
        raise InputError(f"unknown signal(s) {unknown} (valid: {', '.join(SIGNALS)})", code="unknown-key")
    steps, h = _step_count(sim), float(sim.dt)
    every = int(record_every)
    if every < 1 or steps % every:
        raise InputError(f"record_every = {record_every} must be >= 1 and divide the {steps} steps",
                         code="out-of-range")
    m = int(sim.substeps) if sim.mode == "digital" else 1
    half_grid = np.arange(2 * m * (steps + 1) + 1) * (h / (2 * m))
    grid, tau_d = reference.sample(half_grid), reference.disturbance(half_grid)
    batch = q.shape[0]
    c = controller.initial_state(batch)
    stride = 2 * m * every
    control_grid = ReferenceSample(grid.q_d[::stride], grid.dq_d[::stride], grid.ddq_d[::stride])
    models = _kernel_models(controller, arm, events)
    if models is not None:  # the PPTNC law on a rigid-body arm: the compiled closed loop
        return _simulate_compiled(models, controller, scenario, arm, events, q, dq, c, grid, tau_d, control_grid,
                                  steps, h, m, every, keep, on_divergence, progress)
    recorder = Recorder(steps // every + 1, batch, n, keep,
                        rebuild=(controller, control_grid) if is_lean(controller) else None,
                        n_states=controller.n_states)
    digital = sim.mode == "digital"
    metadata = dict(scenario=scenario.name, mode=sim.mode, controller=getattr(controller, "name", "controller"),
                    dt=h, substeps=m, duration=float(sim.duration), Tc=float(scenario.controller.Tc),
                    tau_max=np.asarray(arm.tau_max, dtype=float),
                    eta_update=getattr(controller, "eta_update", None) if digital else None,
                    sigma_update=getattr(controller, "sigma_update", None) if digital else None,
                    record_every=every)
    drop = on_divergence == "drop"
    members = np.arange(batch)  # the members still simulated (all of them unless some were dropped)
    dropped = np.full(batch, np.nan)
    sample_at, advance = STEPPERS[sim.mode]
    refs = reference_samples(grid)
    pairs = [stepper_pair(controller, a, refs, tau_d, h, m) for a in [arm] + [e[1] for e in events]]
    switch = event_steps(events, h)
    report = max(1, steps // 200)
    active, next_event = pairs[0], 0
    store = recorder.store

    def finish():
        if drop:
            metadata["divergence_time"] = dropped
        return recorder.record(**metadata)

    def store_row(k, sample):
        if k % every:
            return
        out, tau_sat, ddq, _ = sample
        j = 2 * m * k
        law_state = getattr(out, "law_state", None)
        store(k // every, k * h, out.diagnostics, members=None if members.size == batch else members,
              q=q, dq=dq, ddq=ddq, q_d=grid.q_d[j], dq_d=grid.dq_d[j], ddq_d=grid.ddq_d[j], tau=out.tau,
              tau_sat=tau_sat, tau_d=tau_d[j], state=c if law_state is None else law_state)

    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        for k in range(steps + 1):
            while next_event < len(switch) and k >= switch[next_event]:
                next_event += 1
                active = pairs[next_event]
            while True:  # one step; with on_divergence="drop", retried without each diverging member
                fast = fast_step(active, sample_at, advance, k, q, dq, c, sim.dq_max, k == steps)
                if fast is not None:
                    sample, new_state = fast
                    break
                when = k * h  # redo the step checked: the same numbers, or the precise divergence
                try:
                    sample = sample_at(active[0], k, q, dq, c)
                    if k < steps:
                        when = (k + 1) * h
                        new_state = advance(active[0], k, q, dq, c, sample)
                        first_bad(new_state, ("q", "dq", "controller state"), sim.dq_max)
                    break
                except Blowup as blowup:
                    if not drop or members.size == 1:
                        if when > k * h:  # the sample at t_k is fine: it is part of the partial record
                            store_row(k, sample)
                        blowup.member = int(members[blowup.member])
                        if drop:
                            dropped[blowup.member] = when
                            metadata["divergence_time"] = dropped
                        raise _divergence(recorder, metadata, blowup, when, sim.mode, h) from None
                    dropped[members[blowup.member]] = when
                    keep_rows = np.arange(members.size) != blowup.member
                    members, q, dq, c = members[keep_rows], q[keep_rows], dq[keep_rows], c[keep_rows]
                    select = getattr(controller, "select_members", None)
                    if select is not None:  # a controller with per-member parameters follows the batch
                        select(keep_rows)
            store_row(k, sample)
            if k == steps:
                break
            q, dq, c = new_state
            if progress is not None and k % report == 0:
                progress(k, steps)
    if progress is not None:
        progress(steps, steps)
    return finish()
