"""Speed of ``pptnc prove`` (prints measurements; not a test).

Run: ``python benchmarks/bench_prove.py [--cross-check] [--timeout S] [--scenario NAME]``

Prints, measured in one run, for the scenario (default ``paper-2dof``) and for
the general mode:

1. the wall time of the whole command in a fresh interpreter (imports,
   arm sampling, lemma verification, every obligation), as ``pptnc prove …
   --json`` runs it;
2. the solver, method, verdict and seconds of every obligation, and the
   time spent verifying the cited lemmas.

Target (this 2-core machine): each of ``pptnc prove paper-2dof --json`` and
``pptnc prove --general --json`` under 60 s wall.
"""

import argparse
import json
import subprocess
import sys
import time

__all__ = ["run", "main"]

TARGET_S = 60.0


def run(args):
    """Run ``pptnc prove`` in a fresh interpreter; return (wall seconds, JSON object).

    Parameters
    ----------
    args : list of str
        Arguments after ``prove``.

    Returns
    -------
    tuple (float, dict)
    """
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", "from pptnc_proof.cli import main; main()", "prove", *args,
                           "--json"], capture_output=True, text=True, check=False)
    wall = time.perf_counter() - start
    return wall, json.loads(done.stdout)


def _table(data):
    """Print one run's obligations."""
    print(f"  lemma verification: {data['lemmas']['seconds']:.2f} s")
    for ob in data["obligations"]:
        solver = ob["solver"] or "-"
        print(f"  {ob['equation']:<20} {ob['id']:<36} {ob['method']:<9} {ob['verdict']:<8} "
              f"{ob['seconds']:7.3f} s  {solver}")


def main(argv=None):
    """Time the scenario and the general mode.

    Parameters
    ----------
    argv : list of str, optional
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="paper-2dof")
    parser.add_argument("--timeout", default="10")
    parser.add_argument("--cross-check", action="store_true")
    opts = parser.parse_args(argv)
    extra = ["--timeout", opts.timeout] + (["--cross-check"] if opts.cross_check else [])
    for label, args in ((opts.scenario, [opts.scenario]), ("--general", ["--general"])):
        wall, data = run(args + extra)
        status = "ok" if wall < TARGET_S else "OVER TARGET"
        print(f"pptnc prove {label} --json{' --cross-check' if opts.cross_check else ''}: {wall:.1f} s wall "
              f"(target < {TARGET_S:g} s: {status}); proof {data['seconds']:.1f} s; {data['counts']}")
        _table(data)


if __name__ == "__main__":
    main()
