"""Wall time of ``pptnc check`` with its empirical level on a two-joint file (prints measurements; not a test).

Run: ``python benchmarks/bench_check.py [--repeat 3] [--scenario paper-2dof-tuned]``

Measured in one run, each as a fresh ``python -m pptnc_proof`` process (what
a user waits for, imports included), median of ``--repeat`` runs after one
warm-up:

1. ``pptnc --help`` (the interpreter and CLI start-up floor);
2. ``pptnc check SCENARIO --no-simulate --json`` (hypotheses, coverage,
   practical);
3. ``pptnc check SCENARIO --json`` — the whole ladder with the default
   falsification budget (the nominal start, 64 scrambled Sobol points of the
   ``[initial]`` box, then 2 generations of 16 differential-evolution trials
   when the sample has no counterexample: about 97 trajectories of the
   file's 10 s, in the file's own digital scheme);

and the empirical level's own seconds and trajectory count from the JSON.
Each line gives the child's CPU seconds too, and the machine's 1-minute
load average is printed (the machine is shared: on a loaded one wall time
exceeds CPU time, and the refinement, bounded by a wall-time budget, may
not run).

Target: item 3 under 3 s wall on this machine (2 cores) for the two-joint arm.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["timed", "main"]

ROOT = Path(__file__).resolve().parents[1]


def timed(args):
    """Wall seconds, CPU seconds and stdout of ``python -m pptnc_proof ARGS`` in a scratch directory.

    Parameters
    ----------
    args : list of str

    Returns
    -------
    tuple
        ``(wall seconds, CPU seconds of the child, stdout)``.
    """
    import resource

    env = dict(os.environ, PYTHONPATH=str(ROOT))
    with tempfile.TemporaryDirectory() as tmp:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "pptnc_proof", *args], cwd=tmp, env=env,
                              capture_output=True, text=True)
        wall = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        return wall, cpu, done.stdout


def _median(args, repeat):
    """Median wall and CPU time of ``repeat`` runs (after one warm-up) and the last stdout."""
    timed(args)
    runs = [timed(args) for _ in range(repeat)]
    return statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs), runs[-1][2]


def main(argv=None):
    """Print the measurements (see the module docstring).

    Parameters
    ----------
    argv : list of str, optional

    Returns
    -------
    int
    """
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=3, help="Timed runs per command (median).")
    parser.add_argument("--scenario", default="paper-2dof-tuned", help="A two-joint scenario or file.")
    args = parser.parse_args(argv)
    print(f"load average (1 min) at start: {os.getloadavg()[0]:.2f}")
    help_s, help_c, _ = _median(["--help"], args.repeat)
    quick_s, quick_c, _ = _median(["check", args.scenario, "--no-simulate", "--json"], args.repeat)
    full_s, full_c, out = _median(["check", args.scenario, "--json"], args.repeat)
    data = json.loads(out)
    empirical = data["ladder"]["empirical"]
    details = empirical["details"]
    print(f"pptnc --help                          {help_s:6.2f} s wall, {help_c:5.2f} s CPU")
    print(f"pptnc check {args.scenario} --no-simulate   {quick_s:6.2f} s wall, {quick_c:5.2f} s CPU")
    print(f"pptnc check {args.scenario} (full ladder)   {full_s:6.2f} s wall, {full_c:5.2f} s CPU (target < 3 s wall)")
    print(f"  empirical level: {empirical['status']}, {details.get('trajectories')} trajectories of "
          f"{details.get('duration')} s in {details.get('seconds', float('nan')):.2f} s ({details.get('system')})")
    print(f"load average (1 min) at end: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
