"""The compiled closed loop against a previous revision, side by side in one run.

Usage::

    python benchmarks/bench_kernel.py                 # this checkout only
    python benchmarks/bench_kernel.py --baseline REV  # and REV (a git worktree is made in a temporary folder)

Each figure is measured in a fresh process per revision, the two revisions interleaved round by round, warm
(one untimed run first: numba's on-disk cache and Python's imports are loaded). Reported: the median over the
rounds of wall and CPU seconds, and "x real time" = simulated seconds / CPU seconds (CPU time, because the
machine is shared: wall time counts the other processes' load too).

Figures:

- ``2dof``: ``paper-2dof-tuned``, 10 s at 5 ms, its implicit η scheme, one trajectory;
- ``9dof``: ``paper-9dof-tuned``, 10 s at 5 ms, its held scheme, one trajectory;
- ``batch``: ``paper-2dof-tuned`` with the held scheme, 1000 starts of its box, 10 s each (only q kept);
- ``reference``: the law's converged reference of the nominal ``paper-2dof-tuned`` start;
- ``reference9``: the same for ``paper-9dof-tuned`` (slow on the old revision: give ``--skip reference9``);
- ``check``: ``pptnc check paper-2dof-tuned --json`` as a whole process (the law replay included where the
  revision does it by default).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_PROBE = r"""
import json, sys, time
import numpy as np
import pptnc_proof as pp
from pptnc_proof.dynamics.simulate import simulate
what = sys.argv[1]

def timed(fn):
    fn()
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - w, time.process_time() - c, out

if what in ("2dof", "9dof"):
    plant = pp.resolve_scenario("paper-2dof-tuned" if what == "2dof" else "paper-9dof-tuned")
    wall, cpu, rec = timed(lambda: simulate(plant))
    print(json.dumps({"wall": wall, "cpu": cpu, "simulated": float(rec.t[-1]),
                      "final_abs_e1": float(np.abs(rec.e1[-1]).max())}))
elif what == "batch":
    plant = pp.resolve_scenario("paper-2dof-tuned").with_simulation(eta_update="held")
    rng = np.random.default_rng(0)
    q0 = np.asarray(plant.scenario.initial.q) + rng.uniform(-1, 1, (1000, 2))
    dq0 = rng.uniform(-1, 1, (1000, 2))
    wall, cpu, rec = timed(lambda: simulate(plant, batch_initial=(q0, dq0), keep=("q",), on_divergence="drop"))
    print(json.dumps({"wall": wall, "cpu": cpu, "simulated": 1000 * float(rec.t[-1])}))
elif what in ("reference", "reference9"):
    from pptnc_proof.analysis.fidelity import converged_reference
    plant = pp.resolve_scenario("paper-2dof-tuned" if what == "reference" else "paper-9dof-tuned")
    wall, cpu, ref = timed(lambda: converged_reference(plant, max_seconds=3000))
    print(json.dumps({"wall": wall, "cpu": cpu, "h": ref.h, "converged": bool(ref.all_converged),
                      "system": ref.system}))
"""


def _measure(source, what):
    """One fresh-process measurement of ``what`` on the checkout ``source``."""
    env = dict(os.environ, PYTHONPATH=str(source))
    if what == "check":
        import time

        command = [sys.executable, "-m", "pptnc_proof", "check", "paper-2dof-tuned", "--json"]
        subprocess.run(command, cwd=source, env=env, capture_output=True, timeout=3000)  # warm
        start = os.times()
        wall = time.perf_counter()
        done = subprocess.run(command, cwd=source, env=env, capture_output=True, text=True, timeout=3000)
        wall = time.perf_counter() - wall
        end = os.times()
        return {"wall": wall, "cpu": (end.children_user - start.children_user)
                + (end.children_system - start.children_system), "exit_code": done.returncode}
    done = subprocess.run([sys.executable, "-c", _PROBE, what], cwd=source, env=env, capture_output=True, text=True,
                          timeout=3000)
    if done.returncode:
        raise RuntimeError(f"{what} on {source}: {done.stderr[-1500:]}")
    return json.loads(done.stdout.splitlines()[-1])


def _worktree(revision):
    """A detached worktree of ``revision`` in a temporary folder."""
    folder = Path(tempfile.mkdtemp(prefix="pptnc-bench-")) / "base"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(folder), revision], check=True,
                   capture_output=True)
    return folder


def main(argv=None):
    """Run the figures and print one line each (and ``--json`` the raw numbers)."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--baseline", help="a git revision to compare with (worktree in a temporary folder)")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--only", nargs="*", default=["2dof", "9dof", "batch", "reference", "reference9", "check"])
    parser.add_argument("--skip", nargs="*", default=[])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    sides = {"this": ROOT}
    if args.baseline:
        sides["baseline"] = _worktree(args.baseline)
    results = {}
    for what in [w for w in args.only if w not in args.skip]:
        for _ in range(args.rounds):
            for side, source in sides.items():
                results.setdefault(what, {}).setdefault(side, []).append(_measure(source, what))
        line = [f"{what:>10}:"]
        for side, runs in results[what].items():
            wall = statistics.median(r["wall"] for r in runs)
            cpu = statistics.median(r["cpu"] for r in runs)
            extra = ""
            if "simulated" in runs[0]:
                extra = f", {runs[0]['simulated'] / cpu:,.0f}x real time (CPU)"
            if "h" in runs[0]:
                extra = f", {runs[0]['system']}"
            line.append(f"{side} {wall:.3f} s wall / {cpu:.3f} s CPU{extra};")
        if len(results[what]) == 2:
            ratio = (statistics.median(r["cpu"] for r in results[what]["baseline"])
                     / statistics.median(r["cpu"] for r in results[what]["this"]))
            line.append(f"CPU ratio baseline/this {ratio:.1f}")
        print(" ".join(line), flush=True)
    if args.json:
        print(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
