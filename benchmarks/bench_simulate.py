"""Speed of the closed-loop simulator (prints measurements; not a test).

Run: ``python benchmarks/bench_simulate.py [--quick] [--solve-ivp-samples 3] [--solve-ivp-cap 60]
[--solve-ivp-method LSODA]``

Prints, measured in one run:

1. wall AND CPU seconds per simulated second for paper-2dof-tuned and
   paper-9dof (and paper-9dof-tuned), each in its scenario's own mode
   (digital, 5 ms control period, RK4 arm substeps), best of two runs after a
   warm-up, plus the one-off set-up of a first run (sympy lambdify of the
   reference, arm build);
2. a batch of 1000 two-joint trajectories of 10 s (paper-2dof-tuned,
   digital 5 ms), initial states uniform in q(0) = (0, 0.4) ± 0.1 rad,
   q̇(0) = ± 0.1 rad/s (none diverges: one diverging member would stop the
   batch with an error), advanced together as (1000, 2) arrays, recording
   only e1;
3. the same closed loop integrated by ``scipy.integrate.solve_ivp`` one
   trajectory at a time, in a fair configuration: the controller in its
   continuous form with σ̂, η in the ODE state (the same law and the same
   unchecked arm call as the simulator's inner RK4 stages), LSODA (switches
   to BDF on stiffness), rtol 1e-6, atol 1e-9, the same 10 s. A few
   trajectories are timed, each with a wall-time cap; a capped one is
   extrapolated linearly from the simulated time it reached. The total for
   1000 is **extrapolated** from those N and printed as the ratio to the
   batch's wall time.

Targets (this 2-core machine): nine-joint ≥ 20× faster than real
time; the 1000-trajectory batch ≥ 50× faster than the solve_ivp loop.
``--quick`` shortens everything (2 s runs, 200 trajectories, 1 solve_ivp
sample capped at 10 s) for a smoke run.
"""

import argparse
import os
import time

import numpy as np

from pptnc_proof.dynamics.arms.base import unchecked_forward_dynamics
from pptnc_proof.dynamics.plant import resolve
from pptnc_proof.dynamics.simulate import simulate
from pptnc_proof.input.scenarios import resolve_scenario, scenario_path


class _TimeCap(Exception):
    """Raised inside the solve_ivp right-hand side when a trajectory exceeds its wall-time cap."""


def per_simulated_second(name, duration=None, repeats=2):
    """(scenario, set-up s, wall s per simulated s, CPU s per simulated s), best of ``repeats``."""
    scenario = resolve_scenario(name)
    if duration is not None:
        scenario = scenario.with_simulation(duration=duration)
    start = time.perf_counter()
    simulate(scenario.with_simulation(duration=scenario.simulation.dt))  # one step: first-run set-up
    setup = time.perf_counter() - start
    simulate(scenario.with_simulation(duration=0.05))  # warm-up
    wall, cpu = np.inf, np.inf
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        simulate(scenario)
        wall = min(wall, time.perf_counter() - start)
        cpu = min(cpu, time.process_time() - start_cpu)
    duration = scenario.simulation.duration
    return scenario, setup, wall / duration, cpu / duration


def batch_initial_states(batch, spread=0.1, seed=0):
    """Initial states uniform within ±spread of the paper's q(0) = (0, 0.4), q̇(0) = 0."""
    rng = np.random.default_rng(seed)
    q0 = np.array([0.0, 0.4]) + rng.uniform(-spread, spread, (batch, 2))
    dq0 = rng.uniform(-spread, spread, (batch, 2))
    return q0, dq0


def closed_loop_rhs(controller, arm, reference, deadline):
    """``ẏ = f(t, y)`` of the continuous closed loop, ``y = [q, q̇, σ̂, η]`` (raises _TimeCap past ``deadline``)."""
    n = arm.n
    accel = unchecked_forward_dynamics(arm)
    tau_max = np.asarray(arm.tau_max, dtype=float)

    def rhs(t, y):
        if time.perf_counter() > deadline:
            raise _TimeCap(t)
        q, dq, c = y[None, :n], y[None, n:2 * n], y[None, 2 * n:]
        tau, state_dot = controller.stage_derivative(t, q, dq, reference.sample(t), c)
        torque = np.minimum(np.maximum(tau, -tau_max), tau_max) - reference.disturbance(t)
        return np.concatenate((dq[0], accel(q, dq, torque)[0], state_dot[0]))

    return rhs


def solve_ivp_trajectory(scenario, controller, arm, reference, q0, dq0, cap, method="LSODA"):
    """One solve_ivp trajectory: (wall s, simulated s reached, rhs evaluations, status text)."""
    from scipy.integrate import solve_ivp

    duration = scenario.simulation.duration
    y0 = np.concatenate((q0, dq0, controller.initial_state(1)[0]))
    start = time.perf_counter()
    rhs = closed_loop_rhs(controller, arm, reference, start + cap)
    calls = [0]

    def counted(t, y):
        calls[0] += 1
        return rhs(t, y)

    try:
        solution = solve_ivp(counted, (0.0, duration), y0, method=method, rtol=1e-6, atol=1e-9)
        reached, status = (duration, "done") if solution.success else (float(solution.t[-1]), solution.message)
    except _TimeCap as cap_hit:
        reached, status = float(cap_hit.args[0]), f"capped at {cap:g} s wall"
    return time.perf_counter() - start, reached, calls[0], status


def print_per_simulated_second(names, duration):
    """Section 1: wall and CPU seconds per simulated second of each scenario."""
    for name in names:
        scenario, setup, wall, cpu = per_simulated_second(name, duration)
        sim = scenario.simulation
        print(f"{name:18s} {sim.mode} dt = {sim.dt:g} s (substeps {sim.substeps}), {sim.duration:g} s simulated: "
              f"wall {wall:.4f} s and CPU {cpu:.4f} s per simulated s "
              f"({1 / wall:.1f}x real time by wall, {1 / cpu:.1f}x by CPU); first-run set-up {setup:.3f} s")


def run_batch(batch, duration):
    """Section 2: the batch; returns (scenario, wall s, initial states)."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=duration)
    q0, dq0 = batch_initial_states(batch)
    simulate(scenario.with_simulation(duration=0.05), batch_initial=(q0, dq0), keep=("e1",))
    start, start_cpu = time.perf_counter(), time.process_time()
    record = simulate(scenario, batch_initial=(q0, dq0), keep=("e1",))
    wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
    after = record.t >= min(scenario.controller.Tc, duration / 2)
    sim = scenario.simulation
    print(f"batch of {batch} two-joint trajectories x {duration:g} s ({sim.mode}, dt = {sim.dt:g} s, starts "
          f"q(0) = (0, 0.4) +- 0.1 rad, dq(0) = +- 0.1 rad/s; none diverged): wall {wall:.2f} s, CPU {cpu:.2f} s "
          f"({wall / batch * 1e3:.2f} ms wall per trajectory); worst |e1| for t >= {record.t[after][0]:g} s: "
          f"{np.abs(record.e1[after]).max():.3g} rad")
    return scenario, wall, (q0, dq0)


def run_solve_ivp(scenario, starts, samples, cap, batch, batch_wall, method="LSODA"):
    """Section 3: solve_ivp one trajectory at a time, extrapolated to the batch size; prints the ratio."""
    continuous = scenario.with_simulation(mode="continuous")
    plant = resolve(continuous)
    arm, controller, reference = plant.arm, plant.pptnc_controller(), plant.reference
    duration = continuous.simulation.duration
    per_trajectory, measured = [], []
    for b in range(samples):
        wall, reached, calls, status = solve_ivp_trajectory(continuous, controller, arm, reference,
                                                            starts[0][b], starts[1][b], cap, method)
        estimate = wall * duration / max(reached, 1e-12)
        per_trajectory.append(estimate)
        measured.append(wall)
        print(f"  solve_ivp trajectory {b}: {status}; reached t = {reached:.4g} s of {duration:g} s in "
              f"{wall:.2f} s wall ({calls} rhs evaluations); full-trajectory estimate {estimate:.2f} s"
              + ("" if reached >= duration else " (extrapolated linearly from the time reached)"))
    per = float(np.mean(per_trajectory))
    total = per * batch
    print(f"solve_ivp loop ({method}, rtol 1e-6, atol 1e-9, continuous form, states in the ODE), one trajectory "
          f"at a time: {per:.2f} s wall per trajectory (mean of {samples} measured); EXTRAPOLATED from "
          f"{samples} measured to {batch}: {total:.0f} s wall")
    print(f"batch speed-up over the solve_ivp loop (extrapolated): {total / batch_wall:.0f}x (target >= 50x)")
    floor = float(np.mean(measured)) * batch
    print(f"lower bound without extrapolating past the time reached (a capped trajectory costs at least its "
          f"measured wall time): {floor:.0f} s for {batch}, speed-up >= {floor / batch_wall:.0f}x")


def main():
    """Run the measurements and print them."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short smoke run (2 s, 200 trajectories, 1 sample)")
    parser.add_argument("--batch", type=int, default=None, help="trajectories in the batch (default 1000)")
    parser.add_argument("--solve-ivp-samples", type=int, default=None, help="solve_ivp trajectories timed")
    parser.add_argument("--solve-ivp-cap", type=float, default=None, help="wall-time cap per solve_ivp trajectory")
    parser.add_argument("--solve-ivp-method", default="LSODA", choices=("LSODA", "Radau", "BDF", "RK45"),
                        help="solve_ivp method (LSODA: the fastest of these on this loop in a 2 s probe)")
    args = parser.parse_args()
    duration = 2.0 if args.quick else None
    batch = args.batch or (200 if args.quick else 1000)
    samples = args.solve_ivp_samples or (1 if args.quick else 3)
    cap = args.solve_ivp_cap or (10.0 if args.quick else 60.0)

    print(f"load average at start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores "
          f"(wall times suffer when the cores are shared; CPU times less so)")
    names = ["paper-2dof-tuned", "paper-9dof"]
    try:
        scenario_path("paper-9dof-tuned").resolve(strict=True)
        names.append("paper-9dof-tuned")
    except Exception:  # noqa: BLE001 - the tuned file is optional
        pass
    print_per_simulated_second(names, duration)
    scenario, batch_wall, starts = run_batch(batch, duration or 10.0)
    run_solve_ivp(scenario, starts, samples, cap, batch, batch_wall, args.solve_ivp_method)


if __name__ == "__main__":
    main()
