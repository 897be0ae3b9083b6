"""Speed of ``pptnc sweep`` campaigns (prints measurements; not a test).

Run: ``python benchmarks/bench_sweep.py [--samples 1000] [--duration 0.5] [--batch-size 250]``

Prints, measured in one run:

1. throughput, in simulated trajectory-seconds per wall second, of a
   two-joint campaign (paper-2dof-tuned forced to continuous RK4, dt = 5 ms,
   a 2 × 5 grid k1 × Tc, ``--samples`` initial states per point: 10 000
   trajectories by default) run on a LocalCluster of 2 worker processes, and
   the same tasks run serially in this process (before and after the
   cluster, since other users' load drifts); their ratio (ideal: the core
   count), with the workers' wall/CPU ratio showing how much of the cores
   they actually got;
2. the per-task overhead of the cluster: the round trip of a no-op task, and
   ``(2 × cluster wall − Σ task compute) / tasks`` for the campaign;
3. the batch engine's cost per trajectory against the same closed loop
   integrated by ``scipy.integrate.solve_ivp`` (RK45, default tolerances,
   ``max_step = dt``) one trajectory at a time: a few trajectories are timed
   and the cost per trajectory is **extrapolated** to the campaign.

The initial-state box is narrowed to ±0.05 rad, ±0.05 rad/s around the
reference start (the file's ±1 box makes part of the continuous-form runs
diverge within 0.02 s; a diverging member costs a re-run of its batch).
The runs are short (``--duration``, default 0.5 s) to keep the benchmark to a
few minutes; throughput is quoted per simulated second.
"""

import argparse
import os
import tempfile
import time
import tomllib

import numpy as np

from pptnc_proof.input.params import parse_scenario
from pptnc_proof.input.scenarios import EXAMPLES_DIR
from pptnc_proof.analysis.sweep.campaign import CampaignSpec, local_client, plan_campaign, run_campaign
from pptnc_proof.analysis.sweep.grid import parse_grid
from pptnc_proof.analysis.sweep.store import FragmentStore
from pptnc_proof.analysis.sweep.tasks import simulate_task

GRID = ("k1=0.3,0.4", "Tc=4:8:5")


def bench_scenario(duration, box=0.05):
    """paper-2dof-tuned with a narrow initial box and a short run."""
    data = tomllib.loads((EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text())
    data["initial"].update(box_q=box, box_dq=box)
    data["simulation"].update(duration=duration, mode="continuous")
    return parse_scenario(data, name="bench-2dof")


def timed_task(scenario, task):
    """simulate_task with its wall and CPU time inside the worker, and its diverged count."""
    start, start_cpu = time.perf_counter(), time.process_time()
    columns = simulate_task(scenario, task)
    return time.perf_counter() - start, time.process_time() - start_cpu, int(np.sum(columns["diverged"]))


def noop(x):
    """A task that does nothing (scheduler round-trip)."""
    return x


def serial(plan):
    """Every task of the plan in this process; returns (wall, CPU, diverged)."""
    start, start_cpu = time.perf_counter(), time.process_time()
    diverged = 0
    for task in plan.tasks:
        diverged += timed_task(plan.spec.scenario, task)[2]
    return time.perf_counter() - start, time.process_time() - start_cpu, diverged


def on_cluster(plan, client):
    """The campaign through run_campaign (fragments in a temp dir); then Σ compute measured per task."""
    with tempfile.TemporaryDirectory() as out:
        start, start_cpu = time.perf_counter(), time.process_time()
        outcome = run_campaign(plan, client, FragmentStore(out))
        wall, client_cpu = time.perf_counter() - start, time.process_time() - start_cpu
    assert outcome.computed == len(plan.tasks)
    scenario = client.scatter(plan.spec.scenario, broadcast=True, hash=False)
    start = time.perf_counter()
    results = client.gather(client.map(timed_task, [scenario] * len(plan.tasks), list(plan.tasks), pure=False))
    timed_wall = time.perf_counter() - start
    return wall, client_cpu, timed_wall, float(sum(r[0] for r in results)), float(sum(r[1] for r in results))


def noop_round_trip(client, count=200):
    """Mean wall time per no-op task, submitted together."""
    start = time.perf_counter()
    client.gather(client.map(noop, range(count), pure=False))
    return (time.perf_counter() - start) / count


def solve_ivp_cost(scenario, samples):
    """Mean wall time of one solve_ivp trajectory (RK45, max_step = dt) of the same closed loop."""
    from scipy.integrate import solve_ivp

    from pptnc_proof.analysis.sweep.tasks import initial_states
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.dynamics.protocol import saturate

    plant = resolve(scenario)
    arm, controller, reference = plant.arm, plant.pptnc_controller(), plant.reference
    q0, dq0 = initial_states(scenario, 0, samples)
    n = arm.n

    def rhs(t, y):
        q, dq, c = y[None, :n], y[None, n:2 * n], y[None, 2 * n:]
        out = controller.derivative(t, q, dq, reference.sample(t), c)
        ddq = arm.forward_dynamics(q, dq, saturate(out.tau, arm.tau_max) - reference.disturbance(t))
        return np.concatenate((dq[0], ddq[0], out.state_dot[0]))

    times, evaluations = [], []
    for b in range(samples):
        y0 = np.concatenate((q0[b], dq0[b], controller.initial_state(1)[0]))
        start = time.perf_counter()
        solution = solve_ivp(rhs, (0.0, scenario.simulation.duration), y0, method="RK45",
                             max_step=scenario.simulation.dt)
        times.append(time.perf_counter() - start)
        evaluations.append(solution.nfev)
    return float(np.mean(times)), float(np.mean(evaluations))


def main():
    """Run the measurements and print them."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1000, help="initial states per grid point")
    parser.add_argument("--duration", type=float, default=0.5, help="simulated seconds per trajectory")
    parser.add_argument("--batch-size", type=int, default=250)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--solve-ivp-samples", type=int, default=2)
    args = parser.parse_args()

    print(f"cores: {os.cpu_count()}, load average at start: {os.getloadavg()[0]:.2f} "
          "(wall times suffer when the cores are shared)")
    scenario = bench_scenario(args.duration)
    spec = CampaignSpec(scenario=scenario, axes=parse_grid(GRID), samples=args.samples,
                        batch_size=args.batch_size, seed=0, audit=False)
    start = time.perf_counter()
    plan = plan_campaign(spec)
    planning = time.perf_counter() - start
    trajectories = sum(task.count for task in plan.tasks)
    traj_seconds = trajectories * args.duration
    sim = scenario.simulation
    print(f"campaign: grid {' × '.join(GRID)} = {len(plan.points)} points × {args.samples} states = "
          f"{trajectories} trajectories of {args.duration:g} s ({sim.mode} RK4, dt = {sim.dt:g} s), "
          f"{len(plan.tasks)} tasks of {args.batch_size}; planning (checker on every point) {planning:.2f} s")

    timed_task(scenario, plan.tasks[0])  # warm-up of this process (imports, lambdify)
    serial_wall, serial_cpu, diverged = serial(plan)
    print(f"serial, one process: {serial_wall:.1f} s wall (CPU {serial_cpu:.1f} s) -> "
          f"{traj_seconds / serial_wall:.0f} trajectory-s per wall s "
          f"({serial_wall / trajectories * 1e3:.3f} ms per trajectory; {diverged} diverged)")

    start = time.perf_counter()
    with local_client(workers=args.workers) as client:
        startup = time.perf_counter() - start
        start = time.perf_counter()
        client.run(timed_task, scenario, plan.tasks[0])  # warm-up on every worker: imports, lambdify
        warm_up = time.perf_counter() - start
        round_trip = noop_round_trip(client)
        cluster_wall, client_cpu, timed_wall, compute, compute_cpu = on_cluster(plan, client)
    print(f"LocalCluster of {args.workers} worker processes (startup {startup:.1f} s and first-task warm-up "
          f"{warm_up:.1f} s on every worker, not counted): "
          f"run_campaign {cluster_wall:.1f} s wall -> {traj_seconds / cluster_wall:.0f} trajectory-s per wall s; "
          f"speed-up over serial {serial_wall / cluster_wall:.2f}x (ideal {args.workers}x); the same tasks "
          f"again by client.map: {timed_wall:.1f} s wall ({serial_wall / timed_wall:.2f}x)")
    print(f"in the workers: Σ task wall {compute:.1f} s, Σ task CPU {compute_cpu:.1f} s (serial CPU "
          f"{serial_cpu:.1f} s): task wall/CPU = {compute / compute_cpu:.2f} (> 1: cores shared with other "
          f"processes); this process (client, scheduler, nannies, fragment writes) used {client_cpu:.1f} s "
          f"CPU during run_campaign")
    overhead = (args.workers * timed_wall - compute) / len(plan.tasks)
    print(f"per-task overhead: no-op round trip {round_trip * 1e3:.1f} ms; campaign "
          f"(workers × wall − Σ task wall)/tasks = {overhead * 1e3:.0f} ms per task "
          f"({len(plan.tasks)} tasks; includes idle workers at the tail)")

    again_wall, again_cpu, _ = serial(plan)
    print(f"serial again after the cluster (load drifts on a shared machine): {again_wall:.1f} s wall "
          f"(CPU {again_cpu:.1f} s); speed-up of run_campaign over the mean serial wall: "
          f"{(serial_wall + again_wall) / 2 / cluster_wall:.2f}x")

    per_ivp, nfev = solve_ivp_cost(scenario, args.solve_ivp_samples)
    per_batch = serial_wall / trajectories
    print(f"solve_ivp (RK45, default rtol/atol, max_step = {sim.dt:g} s), one trajectory at a time: "
          f"{per_ivp * 1e3:.0f} ms per trajectory (mean of {args.solve_ivp_samples} timed, {nfev:.0f} rhs "
          f"evaluations each); extrapolated to {trajectories}: {per_ivp * trajectories:.0f} s serial")
    print(f"batch engine per trajectory (serial campaign): {per_batch * 1e3:.3f} ms -> "
          f"{per_ivp / per_batch:.0f}x cheaper than the solve_ivp loop")
    print(f"load average at end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
