"""Speed of the closed-loop simulator (prints measurements; not a test).

Run: ``python benchmarks/bench_simulate.py [--quick] [--solve-ivp-samples 3] [--solve-ivp-cap 60]
[--solve-ivp-method LSODA]``, or, against another revision side by side,
``python benchmarks/bench_simulate.py --baseline /path/to/checkout [--rounds 3]``.

With ``--baseline PATH`` (a checkout of an earlier revision, e.g. a ``git
worktree``) it measures only the two cases the layout redesign must not slow
down — the 1000-trajectory two-joint batch (section 2 below) and the nine-joint
run (paper-9dof, its own mode and duration) — each in a fresh subprocess with
``PYTHONPATH`` pointing at this checkout or at PATH, the two revisions
interleaved round by round (the order alternating, so drift in the machine's
load hits both alike), and prints best and median wall and CPU seconds side
by side with the ratio this/baseline (target ≤ 1.10). Both sides run the
same digital scheme (``eta_update = "held"``, the only one before the
redesign); this revision's default scheme is timed once more, for
information. Timings exclude imports and set-up (a short warm-up run
precedes each measured run); the final ``|e1|`` of both sides is compared.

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
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

#: The checkout this script belongs to (``PYTHONPATH`` of the "this" side with ``--baseline``).
ROOT = Path(__file__).resolve().parent.parent



def _only_pythonpath():
    """Drop editable-install finders from ``sys.meta_path``: a worker imports the revision on PYTHONPATH only.

    (An editable install maps ``pptnc_proof.*`` to its own checkout, even for
    submodules a different checkout on ``PYTHONPATH`` lacks.)
    """
    sys.meta_path[:] = [f for f in sys.meta_path if "editable" not in type(f).__module__.lower()
                        and "editable" not in getattr(f, "__name__", "").lower()]


def _api():
    """``(resolve_scenario, scenario_path, simulate)`` of whichever revision is on the path (old or new layout)."""
    import pptnc_proof

    if (Path(pptnc_proof.__file__).parent / "dynamics").is_dir():
        from pptnc_proof.dynamics.simulate import simulate
        from pptnc_proof.input.scenarios import resolve_scenario, scenario_path
    else:  # the flat layout before the redesign
        from pptnc_proof.scenarios import resolve_scenario, scenario_path
        from pptnc_proof.simulate import simulate
    return resolve_scenario, scenario_path, simulate


class _TimeCap(Exception):
    """Raised inside the solve_ivp right-hand side when a trajectory exceeds its wall-time cap."""


def per_simulated_second(name, duration=None, repeats=2):
    """(scenario, set-up s, wall s per simulated s, CPU s per simulated s), best of ``repeats``."""
    resolve_scenario, _, simulate = _api()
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
    from pptnc_proof.dynamics.arms.base import unchecked_forward_dynamics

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
    resolve_scenario, _, simulate = _api()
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
    from pptnc_proof.dynamics.plant import resolve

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


# ---------------------------------------------------------------- side by side with another revision


def _scheme(scenario, scheme):
    """The scenario with ``[simulation] eta_update = scheme`` where the revision has digital schemes."""
    if scheme == "default" or not hasattr(scenario.simulation, "eta_update"):
        return scenario
    return scenario.with_simulation(eta_update=scheme)


def worker(case, batch, duration, scheme="held"):
    """Time one case in this process (the revision on ``PYTHONPATH``); print one JSON line."""
    _only_pythonpath()
    resolve_scenario, _, simulate = _api()
    import pptnc_proof

    if case == "batch":
        scenario = _scheme(resolve_scenario("paper-2dof-tuned").with_simulation(duration=duration or 10.0), scheme)
        starts = batch_initial_states(batch)
        kwargs = {"batch_initial": starts, "keep": ("e1",)}
    else:
        scenario = _scheme(resolve_scenario("paper-9dof"), scheme)
        if duration:
            scenario = scenario.with_simulation(duration=duration)
        kwargs = {}
    simulate(scenario.with_simulation(duration=0.05), **kwargs)  # warm-up: imports, lambdify, arm build
    start, start_cpu = time.perf_counter(), time.process_time()
    record = simulate(scenario, **kwargs)
    wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
    e1 = np.asarray(record.e1)
    print(json.dumps({"case": case, "wall": wall, "cpu": cpu, "steps": int(record.t.size),
                      "simulated": float(record.t[-1]), "checksum": float(np.abs(e1[-1]).sum()),
                      "mode": scenario.simulation.mode, "dt": float(scenario.simulation.dt),
                      "scheme": getattr(scenario.simulation, "eta_update", "held"),
                      "package": str(Path(pptnc_proof.__file__).parent)}))


def _run_worker(path, case, batch, duration, scheme="held"):
    """One measurement in a subprocess with ``PYTHONPATH=path``; the worker's JSON."""
    env = {**os.environ, "PYTHONPATH": str(path)}
    args = [sys.executable, str(Path(__file__).resolve()), "--worker", case, "--batch", str(batch),
            "--scheme", scheme]
    if duration:
        args += ["--duration", str(duration)]
    done = subprocess.run(args, env=env, capture_output=True, text=True, cwd=str(path), timeout=3600)
    if done.returncode != 0:
        raise SystemExit(f"worker {case} at {path} failed:\n{done.stderr[-3000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def side_by_side(baseline, rounds, batch, duration):
    """Interleave this checkout and ``baseline`` round by round; print best/median and the ratios."""
    revisions = {"this": ROOT, "baseline": Path(baseline).resolve()}
    results = {(rev, case): [] for rev in revisions for case in ("batch", "ninejoint")}
    for r in range(rounds):
        order = list(revisions) if r % 2 == 0 else list(reversed(list(revisions)))
        for case in ("batch", "ninejoint"):
            for rev in order:
                out = _run_worker(revisions[rev], case, batch, duration)
                results[(rev, case)].append(out)
                print(f"  round {r + 1} {case:9s} {rev:8s} wall {out['wall']:7.3f} s, CPU {out['cpu']:7.3f} s "
                      f"({out['package']})", flush=True)
    print(f"\nside by side, {rounds} rounds interleaved, load average now {os.getloadavg()[0]:.2f} "
          f"on {os.cpu_count()} cores")
    verdicts = []
    for case, label in (("batch", f"{batch} two-joint trajectories x {duration or 10:g} s"),
                        ("ninejoint", "nine-joint paper-9dof")):
        this, base = results[("this", case)], results[("baseline", case)]
        same = all(a["checksum"] == b["checksum"] and a["steps"] == b["steps"] for a, b in zip(this, base))
        row = {}
        for rev, runs in (("this", this), ("baseline", base)):
            walls, cpus = [x["wall"] for x in runs], [x["cpu"] for x in runs]
            row[rev] = (min(walls), statistics.median(walls), min(cpus), statistics.median(cpus))
        t, b = row["this"], row["baseline"]
        ratio_best, ratio_median, ratio_cpu = t[0] / b[0], t[1] / b[1], t[2] / b[2]
        print(f"{label} ({this[0]['mode']}, dt = {this[0]['dt']:g} s, {this[0]['steps']} steps): "
              f"wall best/median this {t[0]:.3f}/{t[1]:.3f} s vs baseline {b[0]:.3f}/{b[1]:.3f} s; "
              f"CPU best this {t[2]:.3f} vs {b[2]:.3f} s; ratio this/baseline: wall best {ratio_best:.3f}, "
              f"wall median {ratio_median:.3f}, CPU best {ratio_cpu:.3f}; same final |e1|: {same}")
        verdicts.append(ratio_best <= 1.10)
    print("within 10 % of the baseline (best wall): " + ("yes" if all(verdicts) else "NO"))
    for case in ("batch", "ninejoint"):  # for information: this revision's default digital scheme
        out = _run_worker(revisions["this"], case, batch, duration, scheme="default")
        print(f"for information, {case} with this revision's default scheme ({out['scheme']}): wall "
              f"{out['wall']:.3f} s, CPU {out['cpu']:.3f} s")


def main():
    """Run the measurements and print them."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short smoke run (2 s, 200 trajectories, 1 sample)")
    parser.add_argument("--batch", type=int, default=None, help="trajectories in the batch (default 1000)")
    parser.add_argument("--solve-ivp-samples", type=int, default=None, help="solve_ivp trajectories timed")
    parser.add_argument("--solve-ivp-cap", type=float, default=None, help="wall-time cap per solve_ivp trajectory")
    parser.add_argument("--solve-ivp-method", default="LSODA", choices=("LSODA", "Radau", "BDF", "RK45"),
                        help="solve_ivp method (LSODA: the fastest of these on this loop in a 2 s probe)")
    parser.add_argument("--baseline", default=None,
                        help="a checkout of another revision: time the batch and nine-joint cases side by side")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds with --baseline")
    parser.add_argument("--duration", type=float, default=None, help="simulated seconds (worker, --baseline)")
    parser.add_argument("--worker", default=None, choices=("batch", "ninejoint"), help=argparse.SUPPRESS)
    parser.add_argument("--scheme", default="held", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        worker(args.worker, args.batch or 1000, args.duration, args.scheme)
        return
    if args.baseline:
        side_by_side(args.baseline, args.rounds, args.batch or (200 if args.quick else 1000),
                     args.duration or (2.0 if args.quick else None))
        return
    duration = 2.0 if args.quick else None
    batch = args.batch or (200 if args.quick else 1000)
    samples = args.solve_ivp_samples or (1 if args.quick else 3)
    cap = args.solve_ivp_cap or (10.0 if args.quick else 60.0)

    print(f"load average at start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores "
          f"(wall times suffer when the cores are shared; CPU times less so)")
    names = ["paper-2dof-tuned", "paper-9dof"]
    _, scenario_path, _ = _api()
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
