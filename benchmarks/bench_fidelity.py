"""Cost of the digital update schemes and of the law's converged reference (prints measurements; not a test).

Run: ``python benchmarks/bench_fidelity.py [--quick] [--samples 20]``

Prints, measured in one run on paper-2dof-tuned (the nominal start and
``--samples`` draws from its ``[initial]`` box, seed 0, 10 s simulated):

1. wall and CPU seconds of one batch run at the 5 ms control period for each
   digital scheme (``held``, ``implicit``, ``explicit``), with the mean
   number of evaluations of the implicit η equation per control period
   (``solve_eta_implicit``'s count, max over the batch);
2. the law's converged reference (:func:`pptnc_proof.analysis.fidelity.converged_reference`):
   wall and CPU seconds of each RK4 step it tried and of the whole ladder,
   with the step it certified;
3. the same for the nine-joint ``paper-9dof-tuned`` on its nominal start
   only (``--nine-joint``; the nine-joint arm costs about nine times more per
   step, so its reference is minutes, not seconds).

Targets (this 2-core machine): the implicit scheme at most 4× the held
scheme's wall time; the two-joint reference on 21 starts within 3 minutes.
``--quick`` runs 4 s with 4 draws for a smoke run.
"""

import argparse
import time

import numpy as np

from pptnc_proof.analysis.fidelity import converged_reference, fidelity_starts, run_scheme
from pptnc_proof.input.scenarios import resolve_scenario

__all__ = ["time_schemes", "time_reference", "main"]


def _clock(function):
    """``(result, wall seconds, CPU seconds)`` of ``function()``."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = function()
    return result, time.perf_counter() - wall, time.process_time() - cpu


def time_schemes(scenario, starts):
    """Wall and CPU seconds of each digital scheme on the starts, and the implicit solve's evaluations.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    starts : tuple of numpy.ndarray

    Returns
    -------
    list of dict
    """
    import pptnc_proof.dynamics.controller as controller

    counts = []
    original = controller.solve_eta_implicit

    def counted(*args, **kwargs):
        root, iterations = original(*args, **kwargs)
        counts.append(iterations)
        return root, iterations

    rows = []
    controller.solve_eta_implicit = counted
    try:
        for scheme in ("held", "implicit", "explicit"):
            counts.clear()
            (run, _), wall, cpu = _clock(lambda: run_scheme(scenario, starts, eta_update=scheme, sigma_update=scheme))
            rows.append({"scheme": scheme, "wall": wall, "cpu": cpu, "settling": int(run.outcome.settles.sum()),
                         "evaluations": float(np.mean(counts)) if counts else None})
    finally:
        controller.solve_eta_implicit = original
    return rows


def time_reference(scenario, starts):
    """The converged reference of the law on the starts, with its wall and CPU seconds.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    starts : tuple of numpy.ndarray

    Returns
    -------
    tuple (ConvergedRun, float, float)
    """
    return _clock(lambda: converged_reference(scenario, starts))


def main(argv=None):
    """Command-line entry point (see the module docstring).

    Parameters
    ----------
    argv : list of str, optional
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--samples", type=int, default=20)
    parser.add_argument("--nine-joint", action="store_true")
    args = parser.parse_args(argv)
    duration, samples = (4.0, 4) if args.quick else (10.0, args.samples)
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=duration)
    starts = fidelity_starts(scenario, samples, 0)
    print(f"paper-2dof-tuned, {starts[0].shape[0]} starts, {duration:g} s, 5 ms control period")
    for row in time_schemes(scenario, starts):
        extra = "" if row["evaluations"] is None else f", {row['evaluations']:.2f} evaluations of G per period"
        print(f"  scheme {row['scheme']:8s}: {row['wall']:7.2f} s wall, {row['cpu']:7.2f} s CPU, "
              f"{row['settling']} settle{extra}")
    ref, wall, cpu = time_reference(scenario, starts)
    print(f"  {ref.system}: {wall:.1f} s wall, {cpu:.1f} s CPU ({ref.reason})")
    for level in ref.ladder:
        print(f"    h = {level['h']:g} s: {level['seconds']:.1f} s wall, {level['diverged']} diverged")
    if args.nine_joint:
        nine = resolve_scenario("paper-9dof-tuned").with_simulation(duration=duration)
        ref, wall, cpu = time_reference(nine, None)
        print(f"paper-9dof-tuned, nominal start: {ref.system}: {wall:.1f} s wall, {cpu:.1f} s CPU ({ref.reason})")
        for level in ref.ladder:
            print(f"    h = {level['h']:g} s: {level['seconds']:.1f} s wall, {level['diverged']} diverged")


if __name__ == "__main__":
    main()
