"""The search of ``pptnc tune``: CMA-ES over the design space, one vectorised run per generation, resumable.

The optimiser is Hansen's CMA-ES (the ``cma`` package, pycma): a
well-kept, derivative-free method for continuous, non-separable problems
of 5–50 variables, whose ask/tell interface hands out a whole population
at a time — exactly what one vectorised run scores. Optuna's CMA-ES sampler
needs the ``cmaes`` package (not a dependency here) and asks one trial at a
time; its TPE sampler models each variable separately, while the gains of
this law interact strongly (the sampled loop's gain is ``h·s·k`` against
the tanh width ``l``).

One generation:

1. ``ask`` P points (log10 of the free parameters, within the space's
   bounds; random numbers from a seeded generator of our own, so the
   sequence depends on the seed and the tells only); the first generation
   starts with the file's own design (injected), so the result is never
   worse than the start;
2. screen every point against the hard constraints
   (:class:`~pptnc_proof.analysis.tune.screen.Screener`: hypotheses,
   kept constants, sampled loops) — rejected points are not simulated;
3. score the admissible points in one vectorised run (or one per Dask
   worker) from the common start set
   (:mod:`~pptnc_proof.analysis.tune.evaluate`);
4. ``tell`` the objective of every point (rejected ones get ``REJECTED +
   measure``, so the search is pulled back toward admissible designs).

``budget`` counts simulated candidates. When CMA-ES stops early (its own
convergence tests) it restarts with twice the population from the best
point so far (IPOP-CMA-ES, Auger & Hansen 2005). Each generation's results
are saved as a verified fragment
(:class:`~pptnc_proof.analysis.sweep.store.FragmentStore`) keyed by a hash of
everything that determines it (scenario, space, target, starts, seed,
population, generation and the asked points); a rerun with the same options
replays the stored generations without simulating and continues from there,
to the same numbers as an uninterrupted run.
"""

import hashlib
import json
import math
import time
from dataclasses import dataclass, field

import numpy as np

from pptnc_proof.analysis.tune.evaluate import REJECTED, SATURATION_WEIGHT, SCORE_COLUMNS, objective
from pptnc_proof.errors import InputError

__all__ = ["TuneSpec", "TuneProgress", "TuneRun", "run_search", "merge_runs", "default_popsize", "run_fingerprint",
           "HISTORY_COLUMNS"]

#: Columns of the history besides the design variables (``x_<name>`` log10, ``<name>`` value).
HISTORY_COLUMNS = ("round", "generation", "member", "restart", "admissible", "rejected_by", "codes", "measure", "objective",
                   "simulated") + SCORE_COLUMNS + ("s", "alpha", "beta", "gamma", "theorem1_settling_bound")
#: Extra generations allowed, beyond ``budget/popsize``, for populations that are all rejected.
_SPARE_GENERATIONS = 40


@dataclass(frozen=True)
class TuneSpec:
    """What to tune and how.

    Attributes
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The file, with any ``--dt`` applied.
    target : pptnc_proof.analysis.tune.target.Target
    space : pptnc_proof.analysis.tune.space.DesignSpace
    budget : int
        Candidates to simulate.
    seed : int
        Seed of CMA-ES and of the start set.
    starts : int
        Sobol points of the ``[initial]`` box besides the nominal start.
    popsize : int
        Candidates per generation.
    sigma0 : float
        Initial step size of CMA-ES in log10 units (0.3: a factor of 2).
    tol : float
        The checker's tolerance (chattering floor, settling band), rad.
    saturation_weight : float
        Weight of the saturated fraction in the objective.
    """

    scenario: object
    target: object
    space: object
    budget: int = 200
    seed: int = 0
    starts: int = 8
    popsize: int = 16
    sigma0: float = 0.3
    tol: float = 0.01
    saturation_weight: float = SATURATION_WEIGHT

    def validate(self):
        """Raise an :class:`~pptnc_proof.errors.InputError` for options that cannot run.

        Raises
        ------
        InputError
        """
        for name, low in (("budget", 1), ("popsize", 2), ("starts", 0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise InputError(f"--{name} must be an integer >= {low}, got {value!r}", code="out-of-range")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise InputError(f"--seed must be an integer >= 0, got {self.seed!r}", code="out-of-range")
        if not (math.isfinite(self.sigma0) and 0 < self.sigma0 <= 2):
            raise InputError(f"sigma0 must be in (0, 2] (log10 units), got {self.sigma0!r}", code="out-of-range")
        sim = self.scenario.simulation
        after = self.target.after_time(self.scenario.controller.Tc)
        if not after < sim.duration:
            raise InputError(f"--target {self.target.text}: the run ends at {sim.duration:g} s, not after "
                             f"{after:g} s (set [simulation] duration longer)", code="out-of-range")
        if not self.scenario.controller.Tc < sim.duration:
            raise InputError(f"[simulation] duration = {sim.duration:g} s must exceed Tc = "
                             f"{self.scenario.controller.Tc:g} s", code="out-of-range")


@dataclass(frozen=True)
class TuneProgress:
    """Progress of a search (the progress callback's argument).

    Attributes
    ----------
    simulated, budget : int
        Candidates simulated so far (reused ones included) and the budget.
    generation : int
    rejected : int
        Candidates rejected by the hard constraints so far.
    reused : int
        Generations replayed from stored fragments.
    best_error, best_objective : float
        Of the best admissible candidate so far (inf when none).
    """

    simulated: int
    budget: int
    generation: int
    rejected: int
    reused: int
    best_error: float
    best_objective: float


@dataclass
class TuneRun:
    """The outcome of :func:`run_search`.

    Attributes
    ----------
    spec : TuneSpec
    history : dict of list
        One row per asked point (:data:`HISTORY_COLUMNS` and the variables).
    generations, computed, reused : int
        Generations run, simulated now, replayed from fragments.
    interrupted : bool
        Ctrl-C stopped the search (the finished generations are stored).
    seconds : float
        Wall time of the search.
    simulate_seconds : float
        Wall time spent in simulation (this run only).
    fingerprint : str
        :func:`run_fingerprint`.
    restarts : int
        IPOP restarts.
    """

    spec: TuneSpec
    history: dict = field(default_factory=dict)
    generations: int = 0
    computed: int = 0
    reused: int = 0
    interrupted: bool = False
    seconds: float = 0.0
    simulate_seconds: float = 0.0
    fingerprint: str = ""
    restarts: int = 0

    @property
    def rows(self):
        """Number of history rows."""
        return len(self.history.get("generation", ()))

    def best_row(self, rank=0):
        """Index of the ``rank``-th best simulated admissible row (by objective), or None.

        Parameters
        ----------
        rank : int, optional

        Returns
        -------
        int or None
        """
        order = self.ranked()
        return order[rank] if rank < len(order) else None

    def ranked(self):
        """Simulated admissible rows, best objective first (ties: earlier first).

        Returns
        -------
        list of int
        """
        h = self.history
        rows = [i for i in range(self.rows) if h["admissible"][i] and h["simulated"][i]]
        return sorted(rows, key=lambda i: (h["objective"][i], i))

    def start_row(self):
        """The row of the file's own design (generation 0, member 0)."""
        return 0 if self.rows else None


def default_popsize(dimension, vectorised=True):
    """CMA-ES's default population ``4 + ⌊3 ln d⌋``, raised to 32 (16 for an arm evaluated member by member).

    A population is one vectorised run, whose cost per control step is a
    fixed overhead plus a part per member: with the closed-form two-joint
    arm 32 candidates × 9 starts cost about 1/11 of 32 runs of one candidate
    (``benchmarks/bench_tune.py``), 16 about 1/8. A Pinocchio arm computes
    the dynamics member by member, so a large batch amortises less; there
    more, smaller generations adapt the search faster.

    Parameters
    ----------
    dimension : int
    vectorised : bool, optional
        The arm's dynamics are vectorised over the batch.

    Returns
    -------
    int
    """
    return max(32 if vectorised else 16, 4 + int(3 * math.log(max(dimension, 1))))


def run_fingerprint(spec, starts, x0=None):
    """A hash of everything that determines the search's numbers.

    Parameters
    ----------
    spec : TuneSpec
    starts : pptnc_proof.analysis.tune.evaluate.StartSet
    x0 : array_like, optional
        The first point (default the file's design).

    Returns
    -------
    str
    """
    from pptnc_proof.version import __version__
    from pptnc_proof.analysis.sweep.tasks import scenario_fingerprint

    text = json.dumps({"version": __version__, "scenario": scenario_fingerprint(spec.scenario),
                       "space": spec.space.as_dict(), "target": spec.target.as_dict(), "starts": starts.digest(),
                       "seed": spec.seed, "popsize": spec.popsize, "sigma0": spec.sigma0, "tol": spec.tol,
                       "saturation_weight": spec.saturation_weight,
                       "x0": None if x0 is None else [float(v).hex() for v in x0]}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def _generation_key(fingerprint, generation, restart, X, cap):
    """The fragment key of one generation (``cap``: candidates it may simulate, None for all)."""
    digest = hashlib.sha256()
    digest.update(f"{fingerprint}:{restart}:{generation}:{'all' if cap is None else int(cap)}".encode())
    digest.update(np.ascontiguousarray(X, dtype=float).tobytes())
    return digest.hexdigest()[:32]


def _strategy(x0, sigma0, bounds, popsize, seed):
    """A pycma strategy with our own seeded normal generator (asks depend on the seed and tells only)."""
    import cma

    rng = np.random.default_rng(seed)
    options = {"bounds": [list(bounds[0]), list(bounds[1])], "popsize": int(popsize), "seed": int(seed) + 1,
               "verbose": -9, "randn": lambda *shape: rng.standard_normal(shape), "maxiter": 10 ** 6,
               "tolfun": 1e-9, "tolx": 1e-7}
    return cma.CMAEvolutionStrategy(list(x0), float(sigma0), options)


def run_search(spec, screener, evaluator, starts, store=None, on_progress=None, x0=None, round_index=0):
    """Search the design space (module docstring).

    Parameters
    ----------
    spec : TuneSpec
    screener : pptnc_proof.analysis.tune.screen.Screener
    evaluator : callable
        ``evaluator(values, starts, after, tol, s=None) -> scores``
        (:class:`~pptnc_proof.analysis.tune.evaluate.LocalEvaluator` or
        :class:`~pptnc_proof.analysis.tune.evaluate.DaskEvaluator`).
    starts : pptnc_proof.analysis.tune.evaluate.StartSet
    store : pptnc_proof.analysis.sweep.store.FragmentStore, optional
        Where generations are saved and replayed from (None: no resume).
    on_progress : callable, optional
        Called with a :class:`TuneProgress` after every generation.
    x0 : array_like, optional
        The first point (default the file's design, ``space.start``).
    round_index : int, optional
        Written in the history's ``round`` column.

    Returns
    -------
    TuneRun
    """
    spec.validate()
    space = spec.space
    after = spec.target.after_time(spec.scenario.controller.Tc)
    fingerprint = run_fingerprint(spec, starts, x0)
    x0 = space.start if x0 is None else np.asarray(x0, dtype=float)
    run = TuneRun(spec=spec, history={name: [] for name in _columns(space)}, fingerprint=fingerprint)
    began = time.perf_counter()
    lo, hi = space.bounds
    popsize, restart, seed = spec.popsize, 0, spec.seed
    es = _strategy(x0, spec.sigma0, (lo, hi), popsize, seed)
    es.inject([x0], force=True)
    simulated = rejected = 0
    best = (math.inf, math.inf)
    limit = math.ceil(spec.budget / 2) + _SPARE_GENERATIONS + spec.budget // max(popsize, 1)
    generation = 0
    try:
        while simulated < spec.budget and generation < limit:
            if es.stop():
                restart += 1
                popsize *= 2
                best_x = _best_x(run, x0, space)
                es = _strategy(best_x, spec.sigma0, (lo, hi), popsize, seed + 1000 * restart)
            X = np.clip(np.array(es.ask(), dtype=float), lo, hi)
            remaining = spec.budget - simulated
            key = _generation_key(fingerprint, generation, restart, X, None if remaining >= len(X) else remaining)
            columns = store.load("generation", key) if store is not None and store.has("generation", key) else None
            if columns is None:
                columns, seconds = _evaluate_generation(X, space, screener, evaluator, starts, after, spec,
                                                        remaining)
                run.simulate_seconds += seconds
                run.computed += 1
                if store is not None:
                    store.save("generation", key, columns, parameters={"generation": generation, "restart": restart,
                                                                       "fingerprint": fingerprint})
            else:
                run.reused += 1
            _append(run, columns, generation, restart, X, space, round_index)
            done = np.asarray(columns["simulated"], dtype=bool)
            simulated += int(done.sum())
            rejected += int((~np.asarray(columns["admissible"], dtype=bool)).sum())
            for i in np.flatnonzero(done & np.asarray(columns["admissible"], dtype=bool)):
                best = min(best, (float(columns["objective"][i]), float(columns["error"][i])))
            if np.isfinite(np.asarray(columns["objective"], dtype=float)).all():
                es.tell(list(X), [float(v) for v in columns["objective"]])
            generation += 1
            run.generations = generation
            if on_progress is not None:
                on_progress(TuneProgress(simulated, spec.budget, generation, rejected, run.reused, best[1], best[0]))
    except KeyboardInterrupt:
        run.interrupted = True
    run.restarts = restart
    run.seconds = time.perf_counter() - began
    return run


def _best_x(run, x0, space):
    """The log10 point of the best row so far (``x0`` when none)."""
    row = run.best_row()
    if row is None:
        return x0
    return np.array([run.history[f"x_{name}"][row] for name in space.names])


def _evaluate_generation(X, space, screener, evaluator, starts, after, spec, remaining):
    """Screen, then score the admissible points of one generation (at most ``remaining``); their columns."""
    P = X.shape[0]
    screens = [screener.screen(x) for x in X]
    admissible = np.array([s.admissible for s in screens])
    chosen = np.flatnonzero(admissible)[:max(remaining, 0)]
    simulated = np.zeros(P, dtype=bool)
    simulated[chosen] = True
    scores = {name: np.full(P, np.nan) for name in SCORE_COLUMNS}
    seconds = 0.0
    if chosen.size:
        values = space.values(X[chosen])
        s = np.array([screens[i].s for i in chosen])
        base_s = screener.base_constants.s
        began = time.perf_counter()
        result = evaluator(values, starts, after, spec.tol, None if np.all(s == base_s) else s)
        seconds = time.perf_counter() - began
        for name in SCORE_COLUMNS:
            scores[name][chosen] = result[name]
    values_obj = np.full(P, np.nan)
    if chosen.size:
        values_obj[chosen] = objective({k: scores[k][chosen] for k in SCORE_COLUMNS},
                                       saturation_weight=spec.saturation_weight, starts=starts.size)
    measure = np.array([s.measure for s in screens])
    values_obj = np.where(admissible, values_obj, REJECTED + measure)
    # admissible points beyond the budget are not simulated: they are never told (the search ends here)
    columns = {"admissible": admissible, "simulated": simulated, "measure": measure, "objective": values_obj,
               "rejected_by": np.array([",".join(s.rejected_by) for s in screens], dtype=object),
               "codes": np.array([",".join(s.codes) for s in screens], dtype=object)}
    columns.update(scores)
    for name in ("s", "alpha", "beta", "gamma"):
        columns[name] = np.array([getattr(s, name) for s in screens], dtype=float)
    # Theorem 1's bound T_c*gamma_required/gamma: unproved wherever the proof does not cover the plant
    columns["theorem1_settling_bound"] = np.array([s.guaranteed_settling_time for s in screens], dtype=float)
    return columns, seconds


def _columns(space):
    """Every history column: the fixed ones, then ``x_<variable>`` and ``<variable>`` for each variable."""
    return HISTORY_COLUMNS + tuple(f"x_{name}" for name in space.names) + space.names


def _append(run, columns, generation, restart, X, space, round_index=0):
    """Add one generation's rows to the history."""
    h = run.history
    P = X.shape[0]
    h["round"] += [round_index] * P
    h["generation"] += [generation] * P
    h["member"] += list(range(P))
    h["restart"] += [restart] * P
    for name in HISTORY_COLUMNS[4:]:
        values = columns[name]
        h[name] += [v.item() if hasattr(v, "item") else v for v in values]
    for j, name in enumerate(space.names):
        h[f"x_{name}"] += [float(v) for v in X[:, j]]
        h[name] += [float(10.0 ** v) for v in X[:, j]]


def merge_runs(runs):
    """One :class:`TuneRun` of several rounds: histories concatenated, counters added.

    Parameters
    ----------
    runs : sequence of TuneRun
        In order (the last round's spec is kept).

    Returns
    -------
    TuneRun
    """
    if len(runs) == 1:
        return runs[0]
    merged = TuneRun(spec=runs[-1].spec, history={key: [] for key in runs[0].history},
                     fingerprint=runs[-1].fingerprint)
    for run in runs:
        for key in merged.history:
            merged.history[key] += list(run.history[key])
        merged.generations += run.generations
        merged.computed += run.computed
        merged.reused += run.reused
        merged.seconds += run.seconds
        merged.simulate_seconds += run.simulate_seconds
        merged.restarts += run.restarts
        merged.interrupted = merged.interrupted or run.interrupted
    return merged
