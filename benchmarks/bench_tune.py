"""Speed of ``pptnc tune``'s evaluation: a population in one vectorised run vs one candidate per simulation.

Run: ``python benchmarks/bench_tune.py [--scenario paper-2dof] [--population 16] [--starts 8] [--repeats 2]``

Prints, measured in one run, side by side (the machine's load drifts, so
the two ways alternate, ``--repeats`` times each):

- candidates scored per wall second (and per CPU second) with the whole
  population of ``--population`` admissible designs — drawn around the
  file's design the way CMA-ES's first generation is, and screened by the
  tuner's hard constraints — in **one** vectorised simulation of
  ``population × (starts + 1)`` members
  (:class:`~pptnc_proof.analysis.tune.evaluate.LocalEvaluator` without
  chunks);
- the same designs scored **one candidate per simulation** (each candidate
  with its ``starts + 1`` starts as one batch; ``chunk_size=1``), the way an
  optimiser that evaluates one design at a time would;
- their ratio (target ≥ 10 on the two-joint arm), and a check that both
  give the same scores bit for bit.

The system is the file's (``[simulation]`` mode, control period, digital
scheme); the default file is ``paper-2dof`` (the issue's case), whose design
is itself rejected, so the population is drawn around its nearest
admissible scaling of k1 (as the search finds it).
"""

import argparse
import time

import numpy as np

from pptnc_proof.analysis.tune.evaluate import LocalEvaluator, start_set
from pptnc_proof.analysis.tune.screen import Screener
from pptnc_proof.analysis.tune.space import design_space
from pptnc_proof.dynamics.plant import resolve
from pptnc_proof.input.scenarios import resolve_scenario


def admissible_population(scenario, size, seed=0):
    """``size`` admissible points of the default design space, drawn around an admissible centre."""
    space = design_space(scenario)
    screener = Screener(scenario, space, None, 0.01)
    centre = space.start.copy()
    k1 = space.names.index("k1")
    while not screener.screen(centre).admissible and centre[k1] > space.bounds[0][k1]:
        centre[k1] -= 0.1  # lower k1 until the sampled e1 loop is admissible (what the search does)
    rng = np.random.default_rng(seed)
    lo, hi = space.bounds
    points = []
    while len(points) < size:
        x = np.clip(centre + 0.3 * rng.standard_normal(space.dimension), lo, hi)
        if screener.screen(x).admissible:
            points.append(x)
    return space, np.array(points)


def timed(evaluator, values, starts, after, tol):
    """``(scores, wall seconds, CPU seconds)`` of one evaluation."""
    wall, cpu = time.perf_counter(), time.process_time()
    scores = evaluator(values, starts, after, tol)
    return scores, time.perf_counter() - wall, time.process_time() - cpu


def main():
    """Measure and print (module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="paper-2dof")
    parser.add_argument("--population", type=int, default=16)
    parser.add_argument("--starts", type=int, default=8)
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    scenario = resolve_scenario(args.scenario)
    plant = resolve(scenario)
    sim = scenario.simulation
    space, X = admissible_population(scenario, args.population)
    values = space.values(X)
    starts = start_set(plant, args.starts, 0)
    after, tol = scenario.controller.Tc, 0.01
    batched, single = LocalEvaluator(plant), LocalEvaluator(plant, chunk_size=1)
    print(f"{scenario.name}: {sim.mode}, dt = {sim.dt:g} s, scheme {sim.scheme}, {sim.duration:g} s per run; "
          f"{args.population} admissible candidates x {starts.size} starts (nominal + {args.starts} Sobol)")
    timed(batched, {k: v[:1] for k, v in values.items()}, starts, after, tol)  # warm-up (imports, caches)
    rows = {"population in one run": [], "one candidate per run": []}
    reference = None
    for _ in range(args.repeats):
        for label, evaluator in (("population in one run", batched), ("one candidate per run", single)):
            scores, wall, cpu = timed(evaluator, values, starts, after, tol)
            rows[label].append((wall, cpu))
            if reference is None:
                reference = scores
            same = all(np.array_equal(scores[k], reference[k], equal_nan=True) for k in reference)
            print(f"  {label:<24} {wall:7.2f} s wall {cpu:7.2f} s CPU  {args.population / wall:7.2f} candidates/s "
                  f"wall  {args.population / cpu:7.2f} /s CPU  scores identical: {same}")
    best = {label: min(w for w, _ in runs) for label, runs in rows.items()}
    cpu = {label: min(c for _, c in runs) for label, runs in rows.items()}
    print(f"candidates per second (best of {args.repeats}): population {args.population / best['population in one run']:.2f}"
          f", one by one {args.population / best['one candidate per run']:.2f}; ratio "
          f"{best['one candidate per run'] / best['population in one run']:.1f}x wall, "
          f"{cpu['one candidate per run'] / cpu['population in one run']:.1f}x CPU (target >= 10x)")


if __name__ == "__main__":
    main()
