"""Start-up and ``check`` speed of the ``pptnc`` command line (prints measurements; not a test).

Run: ``python benchmarks/bench_cli.py [--repeats 7] [--scenario paper-2dof-tuned]``

Measured side by side in one run, each as a fresh ``python -m pptnc_proof``
process (what a user waits for), interleaved so that a busy machine slows
both alike:

1. ``pptnc --help`` — the floor: the interpreter, typer, the command table;
2. ``pptnc check SCENARIO --no-simulate`` of a bundled two-joint scenario
   (the ladder without its empirical level: hypotheses, constants, coverage,
   sampled loops, the arm's 1000 sampled poses) — and which heavy libraries
   it imported (sympy, pinocchio, cvxpy, matplotlib, scipy must not be among
   them for a two-joint file).

Prints the median and best wall time and CPU time of each, the ratio of the
medians, and the heavy modules ``check`` loaded. Target: ``check`` of a
bundled two-joint scenario ≤ 1.0 s wall (median) on this 2-core machine.
The machine is shared: read the CPU time (user + system of the child) beside
the wall time; when the two differ a lot, other jobs were running.
"""

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time

HEAVY = ("sympy", "pinocchio", "cvxpy", "matplotlib", "scipy", "dask", "pyarrow", "flint", "mpmath")


def _run(args):
    """Wall and CPU seconds of one ``python -m pptnc_proof ARGS`` process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "pptnc_proof", *args], capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode not in (0, 1):
        raise SystemExit(f"pptnc {' '.join(args)} exited {done.returncode}: {done.stderr[-500:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def heavy_imports(scenario):
    """The heavy top-level modules a ``check`` process imports (from ``-X importtime``)."""
    done = subprocess.run([sys.executable, "-X", "importtime", "-m", "pptnc_proof", "check", scenario, "--no-simulate"],
                          capture_output=True, text=True)
    names = set()
    for line in done.stderr.splitlines():
        if "|" in line:
            name = line.rsplit("|", 1)[1].strip()
            names.add(name.split(".")[0])
    return sorted(names & set(HEAVY))


def main(argv=None):
    """Measure and print (see the module docstring).

    Parameters
    ----------
    argv : list of str, optional

    Returns
    -------
    int
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--scenario", default="paper-2dof-tuned")
    args = parser.parse_args(argv)
    _run(["--help"])  # warm the file cache
    check = ["check", args.scenario, "--no-simulate"]
    _run(check)
    results = {"--help": [], "check": []}
    for _ in range(args.repeats):
        results["--help"].append(_run(["--help"]))
        results["check"].append(_run(check))
    print(f"pptnc CLI start-up, {args.repeats} interleaved runs each, {os.cpu_count()} cores "
          f"(load average {os.getloadavg()[0]:.2f})")
    medians = {}
    for label, runs in results.items():
        walls, cpus = [w for w, _ in runs], [c for _, c in runs]
        medians[label] = statistics.median(walls)
        print(f"  pptnc {label:<8} {'' if label == '--help' else args.scenario:<18} wall median {medians[label]:.3f} s "
              f"(best {min(walls):.3f} s), CPU median {statistics.median(cpus):.3f} s")
    print(f"  check / --help (medians): {medians['check'] / medians['--help']:.2f}x; "
          f"target: check <= 1.0 s wall -> {'met' if medians['check'] <= 1.0 else 'NOT met'}")
    print(f"  heavy modules imported by check: {', '.join(heavy_imports(args.scenario)) or 'none'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
