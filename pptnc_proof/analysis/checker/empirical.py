"""Level 4 of the verdict ladder: falsification by simulation — evidence, never a proof.

The level runs the file's own implementation (``[simulation]`` mode, control
period or step, scheme) with its events and disturbance over the file's
duration, from

1. the nominal start (``[initial] q, dq``),
2. a space-filling sample of the ``[initial]`` box — ``q_d(0) ± box_q``,
   ``q̇_d(0) ± box_dq`` per joint, the box of ``pptnc audit``'s Monte Carlo —
   drawn as a scrambled Sobol sequence (``scipy.stats.qmc.Sobol``), all in one
   batch,
3. when none of those fails, an adversarial refinement: scipy's
   ``differential_evolution(vectorized=True, updating="deferred")`` over the
   box, started from the worst sampled points, each generation one batch of
   the simulator, maximising ``max_{t ≥ T_c, i} |e1_i(t)|``.

A start whose run does not stay within ``tol`` from ``T_c`` to the end of the
run, or diverges (NaN/inf, ``|q̇| > dq_max``), is a **counterexample**. It is
reported with its initial state and a replayable TOML (the scenario with that
start as ``[initial]``). Counterexamples are about the *named discretization*
that was simulated; each is to be replayed against a converged continuous
reference of the law to tell a discretization failure from a failure of the
law (:func:`replay_status`).

The budget is a number of trajectories (deterministic for a seed), chosen so
that the two-joint arm takes about 2 s: :data:`DEFAULT_BUDGET`.
"""

import functools
import math
from dataclasses import dataclass, field, fields

import numpy as np

from pptnc_proof.analysis.checker.report import Level, number_text
from pptnc_proof.errors import DivergenceError, InputError
from pptnc_proof.evidence import System

__all__ = [
    "Budget",
    "DEFAULT_BUDGET",
    "Trial",
    "Falsification",
    "box_bounds",
    "system_description",
    "simulate_starts",
    "score",
    "falsify",
    "replay_status",
    "REPLAY_SECONDS",
    "empirical_level",
    "scenario_document",
    "to_toml",
    "counterexample_toml",
    "SOBOL_TABLE",
    "SOBOL_TABLE_JOINTS",
    "sobol_unit_points",
    "sobol_table",
    "write_sobol_table",
]

#: Signals the falsification runs keep.
_KEEP = ("e1", "tau", "eta")
#: Objective value standing for a diverged run (DE maximises the error after T_c).
_DIVERGED = 1.0e6


@dataclass(frozen=True)
class Budget:
    """How many trajectories the falsification may simulate.

    Parameters
    ----------
    samples : int
        Sobol points of the box (rounded up to a power of 2).
    population : int
        Differential-evolution members per generation (≥ 5): the worst sampled starts, padded with a
        Latin hypercube of the box when the sample is smaller.
    generations : int
        Differential-evolution generations (0: no refinement).
    seconds : float or None
        Wall-time budget of the level: the refinement starts only when the
        sample took less, and stops after the first generation that ends
        beyond it (None: no time limit, the counts alone decide — what the
        tests use, for reproducibility). The evidence says where it stopped.
    seed : int
        Seed of the Sobol scrambling and of the evolution.
    """

    samples: int = 64
    population: int = 16
    generations: int = 2
    seconds: float | None = 2.0
    seed: int = 0

    def for_joints(self, n):
        """The budget scaled to an ``n``-joint arm (fewer samples above three joints).

        Parameters
        ----------
        n : int

        Returns
        -------
        Budget
        """
        if n <= 3:
            return self
        from dataclasses import replace

        return replace(self, samples=max(8, self.samples // 2), population=max(8, (3 * self.population) // 4))

    def as_dict(self):
        """JSON-ready form.

        Returns
        -------
        dict
        """
        return {f.name: getattr(self, f.name) for f in fields(self)}


#: The default budget: ~2 s wall for the two-joint arm on a 2-core machine.
DEFAULT_BUDGET = Budget()


@dataclass(frozen=True)
class Trial:
    """One simulated start.

    Parameters
    ----------
    q0, dq0 : numpy.ndarray
        ``(n,)`` initial state.
    stage : str
        ``"nominal"``, ``"sobol"`` or ``"evolution"``.
    error_after_Tc : float
        ``max_{t ≥ T_c, i} |e1_i|`` (inf when diverged, NaN when not evaluated).
    settling_time : float
        First recorded time after which every ``|e1_i| ≤ tol`` to the end (inf: never).
    saturated_fraction : float
        Fraction of control steps with some joint at its torque limit.
    diverged : bool
        The run diverged (NaN/inf or ``|q̇| > dq_max``) and left its batch.
    divergence_time : float
        NaN unless diverged.
    evaluated : bool
        The start was simulated (False only for a synthetic placeholder).
    max_abs_eta : float
        ``max_{t, i} |η_i|`` over the run (NaN when not recorded or diverged): the simulated value
        Theorem 1′'s assumed bound ``|η| ≤ η̄`` is compared with.
    """

    q0: np.ndarray
    dq0: np.ndarray
    stage: str
    error_after_Tc: float
    settling_time: float
    saturated_fraction: float
    diverged: bool = False
    divergence_time: float = math.nan
    evaluated: bool = True
    max_abs_eta: float = math.nan

    def fails(self, tol):
        """True when this start is a counterexample at ``tol``.

        Parameters
        ----------
        tol : float

        Returns
        -------
        bool
        """
        return self.evaluated and (self.diverged or not self.error_after_Tc <= tol)

    def as_dict(self):
        """JSON-ready form.

        Returns
        -------
        dict
        """
        return {"q0": self.q0.tolist(), "dq0": self.dq0.tolist(), "stage": self.stage,
                "error_after_Tc": self.error_after_Tc, "settling_time": self.settling_time,
                "saturated_fraction": self.saturated_fraction, "diverged": self.diverged,
                "divergence_time": self.divergence_time}


@dataclass(frozen=True)
class Falsification:
    """Result of :func:`falsify`.

    Parameters
    ----------
    trials : tuple of Trial
        Every evaluated start, in the order simulated.
    tol, Tc, duration : float
    system : str
        The implementation simulated, in words (:func:`system_description`).
    budget : Budget
    refined : bool
        The evolution stage ran.
    refinement : str
        Why it did not run, when it did not.
    generations : int
        Differential-evolution generations that ran.
    replay : dict
        :func:`replay_status` of the counterexamples.
    counterexample_tomls : tuple of str
        Replayable TOML of the worst counterexamples (at most 5).
    seconds : float
        Wall time of the level.
    """

    trials: tuple
    tol: float
    Tc: float
    duration: float
    system: str
    budget: Budget
    refined: bool
    refinement: str = ""
    generations: int = 0
    replay: dict = field(default_factory=dict)
    counterexample_tomls: tuple = ()
    seconds: float = 0.0

    @property
    def count(self):
        """Number of evaluated trajectories."""
        return sum(1 for t in self.trials if t.evaluated)

    def counterexamples(self, limit=None):
        """Failing trials, worst first (diverged, then by error after T_c).

        Parameters
        ----------
        limit : int, optional

        Returns
        -------
        list of Trial
        """
        bad = [t for t in self.trials if t.fails(self.tol)]
        bad.sort(key=lambda t: (not t.diverged, -np.nan_to_num(t.error_after_Tc, posinf=np.finfo(float).max)))
        return bad if limit is None else bad[:limit]

    @property
    def max_abs_eta(self):
        """``max |η|`` over every evaluated, not diverged trial (NaN when none recorded it)."""
        values = [t.max_abs_eta for t in self.trials if t.evaluated and not math.isnan(t.max_abs_eta)]
        return max(values) if values else math.nan

    @property
    def worst(self):
        """The evaluated trial with the largest error after T_c (None when nothing ran)."""
        pool = [t for t in self.trials if t.evaluated]
        if not pool:
            return None
        return max(pool, key=lambda t: (t.diverged, np.nan_to_num(t.error_after_Tc, posinf=np.finfo(float).max)))


def box_bounds(scenario, n):
    """Lower and upper corners of the ``[initial]`` box, ``(q, q̇)`` stacked.

    ``q_d(0) ± box_q``, ``q̇_d(0) ± box_dq`` (the box of ``pptnc audit``).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    n : int

    Returns
    -------
    tuple of numpy.ndarray
        ``(lo, hi)``, each ``(2n,)``.
    """
    from pptnc_proof.input.reference import Reference

    start = Reference.from_scenario(scenario, n).sample(np.zeros(1))
    centre = np.concatenate([np.asarray(start.q_d)[0], np.asarray(start.dq_d)[0]])
    half = np.concatenate([np.full(n, scenario.initial.box_q), np.full(n, scenario.initial.box_dq)])
    return centre - half, centre + half


def system_description(scenario):
    """The implementation a simulation runs, in words (the vocabulary of the simulation records).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    str
        ``"the 5 ms implementation, scheme held"`` in digital mode (zero-order
        hold, the named update scheme of η and σ̂); in continuous mode ``"the
        law integrated by RK4 at h = 0.0002 s (step not checked for
        convergence)"``.
    """
    sim = scenario.simulation
    if sim.mode == "digital":
        return str(System.implementation(sim.dt, sim.scheme))
    return f"the law integrated by RK4 at h = {sim.dt:g} s (step not checked for convergence)"


def _run(scenario, q0, dq0, controller=None):
    """Simulate a batch; a diverging member leaves the batch (its divergence time kept) and the others go on."""
    from pptnc_proof.dynamics.simulate import simulate

    B = q0.shape[0]
    try:
        record = simulate(scenario, controller=controller, batch_initial=(q0, dq0), keep=_KEEP,
                          on_divergence="drop")
    except DivergenceError as error:  # every member diverged
        partial = error.partial
        when = getattr(partial, "divergence_time", None)
        when = np.full(B, error.time) if when is None else np.where(np.isnan(when), error.time, when)
        return None, np.zeros(0, dtype=int), when
    when = record.divergence_time if record.divergence_time is not None else np.full(B, np.nan)
    return record, np.arange(B), np.asarray(when, dtype=float)


def simulate_starts(scenario, q0, dq0, tol, stage, controller=None):
    """Simulate starts as one batch and score each (see :class:`Trial`).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    q0, dq0 : numpy.ndarray
        ``(B, n)``.
    tol : float
        Settling band on ``|e1|`` (rad).
    stage : str
        Label stored in each trial.
    controller : object, optional
        The controller to simulate (default the scenario's Python implementation), e.g. the generated
        C code (:class:`pptnc_proof.analysis.codegen.sil.CController`).

    Returns
    -------
    list of Trial
    """
    B = q0.shape[0]
    record, members, when = _run(scenario, q0, dq0, controller)
    after = np.full(B, np.inf)
    settle = np.full(B, np.inf)
    saturated = np.full(B, np.nan)
    eta = np.full(B, np.nan)
    if record is not None:
        alive = np.isnan(when)
        members = members[alive[members]]
        after[members], settle[members], saturated[members] = score(
            record.t, record.e1[:, members], record.tau[:, members], record.tau_max, scenario.controller.Tc, tol)
        recorded = getattr(record, "eta", None)
        if recorded is not None and len(members):
            eta[members] = np.max(np.abs(np.asarray(recorded)[:, members]), axis=(0, 2))
    trials = []
    for b in range(B):
        diverged = not math.isnan(when[b])
        trials.append(Trial(q0=q0[b].copy(), dq0=dq0[b].copy(), stage=stage,
                            error_after_Tc=math.inf if diverged else float(after[b]),
                            settling_time=math.inf if diverged else float(settle[b]),
                            saturated_fraction=float(saturated[b]), diverged=diverged,
                            divergence_time=float(when[b]), max_abs_eta=float(eta[b])))
    return trials


def score(t, e1, tau, tau_max, Tc, tol):
    """Per member: the largest ``|e1|`` from T_c to the end, the settling time into ``tol``, the saturated fraction.

    Parameters
    ----------
    t : numpy.ndarray
        ``(T,)`` times.
    e1, tau : numpy.ndarray
        ``(T, B, n)`` tracking errors and commanded torques.
    tau_max : array_like
        ``(n,)`` limits.
    Tc : float
    tol : float
        Settling band (rad).

    Returns
    -------
    tuple of numpy.ndarray
        ``(error_after_Tc, settling_time, saturated_fraction)``, each ``(B,)``; the settling time is the first
        recorded time after which every joint stays within ``tol`` (inf: never).
    """
    abs_e1 = np.abs(e1)
    late = t >= Tc - 1e-12
    after = np.max(abs_e1[late], axis=(0, 2)) if late.any() else np.full(abs_e1.shape[1], np.inf)
    outside = np.any(abs_e1 > tol, axis=2)  # (T, B)
    T = outside.shape[0]
    last = T - 1 - np.argmax(outside[::-1], axis=0)
    index = np.where(outside.any(axis=0), last + 1, 0)
    settle = np.where(index < T, t[np.minimum(index, T - 1)], np.inf)
    saturated = np.mean(np.any(np.abs(tau) >= np.asarray(tau_max), axis=2), axis=0)
    return after, settle, saturated


#: Package data: the unit-cube points :func:`sobol_unit_points` gives for the default budget of an arm of
#: 1 to 12 joints (scipy's scrambled Sobol sequence, stored so that ``pptnc check`` need not import
#: ``scipy.stats``, about 0.4 s; ``tests/pptnc_proof/analysis/checker/test_empirical.py`` checks that every
#: stored point equals scipy's bit for bit; :func:`write_sobol_table` regenerates the file).
SOBOL_TABLE = "sobol_points.json"
#: Joint counts whose default-budget points are stored.
SOBOL_TABLE_JOINTS = tuple(range(1, 13))


def _sobol_key(d, m, seed):
    """The table key of ``2**m`` points in ``d`` dimensions scrambled with ``seed``."""
    return f"d={d},m={m},seed={seed}"


def _scipy_sobol(d, m, seed):
    """``2**m`` scrambled Sobol points of the unit cube ``[0, 1)^d``, from ``scipy.stats.qmc.Sobol``."""
    from scipy.stats import qmc

    return qmc.Sobol(d=d, scramble=True, rng=np.random.default_rng(seed)).random_base2(m)


@functools.lru_cache(maxsize=1)
def _stored_sobol():
    """The stored table (key → list of points), or an empty one when the file is absent."""
    import json

    from pptnc_proof.paths import DATA_DIR

    path = DATA_DIR / SOBOL_TABLE
    return json.loads(path.read_text()) if path.exists() else {}


def sobol_unit_points(d, m, seed):
    """``2**m`` points of scipy's scrambled Sobol sequence in ``[0, 1)^d`` with ``seed`` (stored or computed).

    Parameters
    ----------
    d, m, seed : int

    Returns
    -------
    numpy.ndarray
        ``(2**m, d)``; the stored table's values when it holds this key (equal to scipy's bit for bit,
        tested), else ``scipy.stats.qmc.Sobol(d, scramble=True, rng=default_rng(seed)).random_base2(m)``.
    """
    stored = _stored_sobol().get(_sobol_key(d, m, seed))
    return np.array(stored, dtype=float).reshape(-1, d) if stored is not None else _scipy_sobol(d, m, seed)


def sobol_table(joints=SOBOL_TABLE_JOINTS, budget=None):
    """The table of :data:`SOBOL_TABLE`: scipy's points for the default budget of each joint count.

    Parameters
    ----------
    joints : iterable of int, optional
    budget : Budget, optional
        Default :data:`DEFAULT_BUDGET`.

    Returns
    -------
    dict
        Key ``"d=…,m=…,seed=…"`` → list of points (lists of floats, exact in JSON).
    """
    budget = budget or DEFAULT_BUDGET
    table = {}
    for n in joints:
        b = budget.for_joints(n)
        m = _sobol_exponent(b.samples)
        table[_sobol_key(2 * n, m, b.seed)] = _scipy_sobol(2 * n, m, b.seed).tolist()
    return table


def write_sobol_table(path=None):
    """Write :func:`sobol_table` to the package's :data:`SOBOL_TABLE` (atomically) and return the path.

    Parameters
    ----------
    path : pathlib.Path, optional
        Default: ``pptnc_proof/data/sobol_points.json``.

    Returns
    -------
    pathlib.Path
    """
    import json

    from pptnc_proof.output import atomic_write_text
    from pptnc_proof.paths import DATA_DIR

    text = json.dumps(sobol_table(), separators=(",", ":"), sort_keys=True) + "\n"
    return atomic_write_text(path or DATA_DIR / SOBOL_TABLE, text)


def _sobol_exponent(samples):
    """``m`` with ``2**m`` the smallest power of 2 ≥ ``samples``."""
    return max(0, int(math.ceil(math.log2(max(1, samples)))))


def _sobol(lo, hi, samples, seed):
    """``samples`` scrambled Sobol points of the box (a power of 2)."""
    return lo + (hi - lo) * sobol_unit_points(lo.size, _sobol_exponent(samples), seed)


def _objective(trial):
    """The value DE maximises: the error after T_c (a large constant for a diverged run)."""
    if trial.diverged:
        return _DIVERGED
    return trial.error_after_Tc if math.isfinite(trial.error_after_Tc) else _DIVERGED


def _evolve(scenario, lo, hi, seeds, tol, budget, n, deadline=None, controller=None):
    """Differential evolution over the box, one simulator batch per generation (module docstring)."""
    from scipy.optimize import differential_evolution

    known = {tuple(np.round(np.concatenate([t.q0, t.dq0]), 15)): t for t in seeds}
    trials, generations = [], [0]

    def negative_error(x):
        """``−error after T_c`` of each column of ``x`` (D, S), simulating only new points."""
        points = np.atleast_2d(x.T)
        values = np.empty(points.shape[0])
        new = [k for k in range(points.shape[0]) if tuple(np.round(points[k], 15)) not in known]
        if new:
            batch = simulate_starts(scenario, points[new, :n], points[new, n:], tol, "evolution", controller)
            for k, trial in zip(new, batch):
                known[tuple(np.round(points[k], 15))] = trial
                trials.append(trial)
        for k in range(points.shape[0]):
            values[k] = -_objective(known[tuple(np.round(points[k], 15))])
        return values

    def stop(intermediate_result=None):
        """Stop as soon as a counterexample is found, or when the time budget is spent."""
        import time

        generations[0] += 1
        return any(t.fails(tol) for t in trials) or (deadline is not None and time.perf_counter() > deadline)

    init = np.array([np.concatenate([t.q0, t.dq0]) for t in seeds]).reshape(-1, lo.size)
    init = init[np.all((init >= lo) & (init <= hi), axis=1)][:budget.population]
    missing = max(5, budget.population) - init.shape[0]
    if missing > 0:  # pad with a Latin hypercube of the box (simulated in DE's first call, one batch)
        from scipy.stats import qmc

        unit = qmc.LatinHypercube(d=lo.size, rng=np.random.default_rng(budget.seed + 2)).random(missing)
        init = np.vstack([init, lo + (hi - lo) * unit])
    differential_evolution(negative_error, list(zip(lo, hi)), maxiter=budget.generations, init=init,
                           vectorized=True, updating="deferred", polish=False, tol=0.0, atol=0.0,
                           rng=np.random.default_rng(budget.seed + 1), callback=stop)
    return trials, generations[0]


def falsify(scenario, tol, budget=DEFAULT_BUDGET, n=None, replay=True, replay_count=3, controller=None):
    """Search the ``[initial]`` box for counterexamples of the file's implementation (module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    tol : float
        Settling band on ``|e1|`` after T_c (rad).
    budget : Budget, optional
    n : int, optional
        Joints (default ``scenario.n_joints``).
    replay : bool, optional
        Replay the worst counterexamples on the law's converged reference (:func:`replay_status`; default yes).
    replay_count : int, optional
        How many of them.
    controller : object, optional
        The controller to falsify (default the scenario's Python implementation of the law).

    Returns
    -------
    Falsification

    Raises
    ------
    InputError
        The run is not longer than T_c (settling by T_c cannot be tested).
    """
    import time

    start = time.perf_counter()
    c, sim = scenario.controller, scenario.simulation
    if not sim.duration > c.Tc:
        raise InputError(f"[simulation] duration = {sim.duration:g} s does not exceed Tc = {c.Tc:g} s: the empirical "
                         "level cannot test settling by Tc (lengthen the run, or use --no-simulate)",
                         code="out-of-range")
    n = n or scenario.n_joints
    budget = budget.for_joints(n)
    lo, hi = box_bounds(scenario, n)
    q_nom = np.zeros(n) if scenario.initial.q is None else np.asarray(scenario.initial.q, dtype=float)
    dq_nom = np.zeros(n) if scenario.initial.dq is None else np.asarray(scenario.initial.dq, dtype=float)
    points = _sobol(lo, hi, budget.samples, budget.seed) if budget.samples > 0 else np.zeros((0, 2 * n))
    starts = np.vstack([np.concatenate([q_nom, dq_nom])[None, :], points])
    trials = simulate_starts(scenario, starts[:, :n], starts[:, n:], tol, "sobol", controller)
    trials[0] = Trial(**{**trials[0].__dict__, "stage": "nominal"})
    refined, why, generations = False, "", 0
    found = any(t.fails(tol) for t in trials)
    deadline = None if budget.seconds is None else start + budget.seconds
    if found:
        why = "no refinement: the sample already fails"
    elif budget.generations == 0:
        why = "no refinement (0 generations)"
    elif not np.all(hi > lo):
        why = "no refinement: the [initial] box has no width"
    elif deadline is not None and time.perf_counter() > deadline:
        why = f"no refinement: the sample alone took more than the {budget.seconds:g} s budget"
    else:
        pool = sorted((t for t in trials if t.evaluated), key=_objective, reverse=True)
        evolved, generations = _evolve(scenario, lo, hi, pool[:budget.population], tol, budget, n, deadline,
                                       controller)
        trials += evolved
        refined = True
    result = Falsification(trials=tuple(trials), tol=float(tol), Tc=float(c.Tc), duration=float(sim.duration),
                           system=system_description(scenario), budget=budget, refined=refined,
                           refinement=why, generations=generations)
    bad = result.counterexamples(5)
    tomls = tuple(counterexample_toml(scenario, t, k + 1, result.system, tol) for k, t in enumerate(bad))
    from dataclasses import replace

    return replace(result, replay=replay_status(scenario, bad[:replay_count], tol, replay), counterexample_tomls=tomls,
                   seconds=time.perf_counter() - start)


#: Wall-time budget (s) of the replay against the converged reference.
REPLAY_SECONDS = 240.0


def replay_status(scenario, counterexamples, tol=0.01, run=True, max_seconds=REPLAY_SECONDS):
    """Which system a counterexample belongs to: its replay on the law's converged continuous reference.

    Theorem 1 is a statement about the continuous law; a counterexample of the
    empirical level is one of the *simulated implementation*. Replayed on the
    law's converged reference (:func:`pptnc_proof.analysis.fidelity.attribute`:
    the IMEX reference with its step halved until two resolutions agree), a counterexample is
    a **discretization** counterexample when the reference settles from the
    same start (with the control period at which the failure disappears), a
    **law** counterexample when it does not, and "cannot tell" when the
    reference did not converge. It runs by default (``pptnc check``; ``--no-replay``
    skips it, and the output then says the question is left open).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    counterexamples : sequence of Trial
        The starts to replay (the worst few).
    tol : float, optional
    run : bool, optional
        Run the replay (else report it as not run).
    max_seconds : float, optional
        Wall-time budget of the converged reference.

    Returns
    -------
    dict
        ``{"status": "not needed" | "not run" | "replayed", "message", "verdicts", "fixed_at",
        "reference"}``.
    """
    if not counterexamples:
        return {"status": "not needed", "message": "no counterexample to replay"}
    if not run:
        return {"status": "not run",
                "message": "replay against the law's converged reference: not run (--no-replay), so whether the "
                           "law itself fails from these starts is not established"}
    q0 = np.array([t.q0 for t in counterexamples])
    dq0 = np.array([t.dq0 for t in counterexamples])
    if scenario.simulation.mode != "digital":
        from pptnc_proof.analysis.fidelity import converged_reference

        reference = converged_reference(scenario, (q0, dq0), tol, max_seconds=max_seconds)
        verdicts = [("cannot tell" if settles is None else ("discretization" if settles else "law"))
                    for settles in reference.settles()]
        fixed = {}
    else:
        from pptnc_proof.analysis.fidelity import attribute

        result = attribute(scenario, (q0, dq0), tol=tol, max_seconds=max_seconds)
        reference, verdicts, fixed = result.reference, list(result.verdicts), dict(result.fixed_at)
    system = system_description(scenario)
    counts = {v: verdicts.count(v) for v in ("discretization", "law", "cannot tell", "settles")}
    parts = []
    if counts["discretization"]:
        periods = sorted({f"{1000 * T:g} ms" for T in fixed.values() if T is not None})
        parts.append(f"{counts['discretization']} discretization counterexample(s): {system} fails where "
                     f"{reference.system} settles" + (f" (the failure disappears at {', '.join(periods)})"
                                                      if periods else "")
                     + "; not counterexamples to Theorem 1")
    if counts["law"]:
        parts.append(f"{counts['law']} counterexample(s) of the law itself: {reference.system} does not settle "
                     "either")
    if counts["cannot tell"]:
        parts.append(f"{counts['cannot tell']} cannot tell (the reference did not converge there)")
    if counts["settles"]:
        parts.append(f"{counts['settles']} settle(s) when rerun (not reproduced)")
    return {"status": "replayed", "message": "replayed on the law's converged reference: " + "; ".join(parts),
            "verdicts": verdicts, "fixed_at": {str(k): v for k, v in fixed.items()},
            "reference": None if reference is None else reference.system}


def _trial_words(trial, tol):
    """One start's failure in words (never ``inf``)."""
    state = f"q0 = {_vec(trial.q0)}, dq0 = {_vec(trial.dq0)}"
    if trial.diverged:
        return f"{state}: diverges at t = {trial.divergence_time:.4g} s"
    return (f"{state}: max |e1| after Tc = {number_text(trial.error_after_Tc, '.3g')} rad > tol = {tol:g} rad "
            f"(saturated {trial.saturated_fraction:.0%} of the run)")


def _vec(values):
    """A short vector as text."""
    return "(" + ", ".join(f"{v:.4g}" for v in values) + ")"


def empirical_level(result=None, ran=True, why_not=""):
    """The empirical :class:`~pptnc_proof.analysis.checker.report.Level` of a falsification.

    Parameters
    ----------
    result : Falsification, optional
    ran : bool, optional
        False for ``--no-simulate`` or when the level cannot run.
    why_not : str, optional
        ``"--no-simulate"`` gives the status ``not simulated``; any other
        reason ``not run``.

    Returns
    -------
    Level
    """
    if not ran:
        if why_not == "--no-simulate":
            return Level("empirical", "not simulated", False, False, "not simulated (--no-simulate)", "",
                         ("--no-simulate",))
        return Level("empirical", "not run", False, False, f"empirical level not run ({why_not})", "", (why_not,))
    r = result
    b = r.budget
    sobol = sum(1 for t in r.trials if t.stage == "sobol")
    evo = sum(1 for t in r.trials if t.stage == "evolution")
    if r.refined:
        refine = (f" and {evo} differential-evolution trials maximising the error after Tc ({r.generations} of "
                  f"up to {b.generations} generation(s) of {b.population}"
                  + (f", within a {b.seconds:g} s budget" if b.seconds is not None else "") + ")")
    else:
        refine = f" ({r.refinement})" if r.refinement else ""
    evidence = (f"simulated, not proved: {r.system}, {r.duration:g} s per run with the file's events and "
                f"disturbance; a start fails when it diverges or leaves |e1| <= {r.tol:g} rad after Tc = "
                f"{r.Tc:g} s; the nominal start, {sobol} scrambled Sobol points of the [initial] box (seed {b.seed})"
                + refine + f"; {r.seconds:.2g} s wall")
    worst = r.worst
    details = {"trajectories": r.count, "system": r.system, "budget": b.as_dict(), "refined": r.refined,
               "refinement": r.refinement, "generations": r.generations,
               "tol": r.tol, "Tc": r.Tc, "duration": r.duration, "seconds": r.seconds, "replay": r.replay,
               "worst": None if worst is None else worst.as_dict(),
               "counterexamples": [dict(t.as_dict(), toml=toml)
                                   for t, toml in zip(r.counterexamples(5), r.counterexample_tomls)],
               "counterexample_count": len(r.counterexamples())}
    bad = r.counterexamples()
    if not bad:
        worst_text = "" if worst is None else f"; worst max |e1| after Tc {number_text(worst.error_after_Tc, '.3g')} rad"
        return Level("empirical", "no counterexample", True, False,
                     f"no counterexample in {r.count} trajectories (not a proof){worst_text}", evidence, (), details)
    words = (f"{len(bad)} counterexample(s) in {r.count} trajectories: {r.system} does not settle within "
             f"{r.tol:g} rad by Tc from {_trial_words(bad[0], r.tol)}; {r.replay.get('message', '')}")
    verdicts = r.replay.get("verdicts") or []
    if verdicts and all(v == "discretization" for v in verdicts):
        words = (f"{len(bad)} counterexample(s) of {r.system} in {r.count} trajectories, not of the law: "
                 f"{r.replay['message']}; worst start {_trial_words(bad[0], r.tol)}")
    return Level("empirical", "counterexample", True, True, words, evidence,
                 tuple(_trial_words(t, r.tol) for t in bad[:5]), details)


# ---------------------------------------------------------------- replayable TOML


def scenario_document(scenario):
    """A scenario as a TOML-ready dict, in the parameter-file layout (``load_scenario`` reads it back).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    dict
    """
    def value(v):
        """Tuples of one gain become a number, tuples lists."""
        if isinstance(v, tuple):
            return [value(x) for x in v]
        return v

    def section(obj, skip=()):
        """A dataclass as a table, None values left out."""
        return {f.name: value(getattr(obj, f.name)) for f in fields(obj)
                if f.name not in skip and getattr(obj, f.name) is not None}

    doc = {"name": scenario.name, "description": scenario.description}
    controller = section(scenario.controller)
    for key in ("k1", "k2", "c1", "c2"):
        if len(controller[key]) == 1:
            controller[key] = controller[key][0]
    doc["controller"] = controller
    doc["network"] = section(scenario.network)
    if scenario.arm is not None:
        arm = scenario.arm
        table = {k: v for k, v in (("model", arm.model), ("urdf", arm.urdf)) if v is not None}
        if arm.robot is not None:
            table = {"robot": arm.robot}
        if arm.joints is not None:
            table["joints"] = list(arm.joints)
            if arm.locked:
                table["locked"] = {name: float(v) for name, v in arm.locked.items()}
        if arm.tau_max is not None:
            table["tau_max"] = list(arm.tau_max)
        table.update({k: value(v) for k, v in arm.parameters.items()})
        if arm.events:
            table["events"] = [{"time": e.time, **{k: value(v) for k, v in e.parameters.items()}}
                               for e in arm.events]
        doc["arm"] = table
    doc["initial"] = section(scenario.initial)
    def one_or_list(values):
        """A single value stands for every joint; several are a list."""
        return values[0] if len(values) == 1 else list(values)

    if scenario.reference.q_d:
        doc["reference"] = {"q_d": one_or_list(scenario.reference.q_d)}
    if scenario.disturbance.tau_d:
        doc["disturbance"] = {"tau_d": one_or_list(scenario.disturbance.tau_d),
                              "d_bar": one_or_list(scenario.disturbance.d_bar)}
    doc["simulation"] = section(scenario.simulation)
    bounds = section(scenario.bounds)
    if bounds:
        doc["bounds"] = bounds
    return doc


def _toml_value(v):
    """One TOML value (strings, booleans, numbers, lists, inline tables)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        escaped = v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n").replace("\t", "\\t")
        return '"' + "".join(ch if ch.isprintable() or ch in "\\" else f"\\u{ord(ch):04x}" for ch in escaped) + '"'
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"TOML cannot hold {v!r}")
        return repr(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):  # an inline table ([arm] locked), keys quoted
        return "{" + ", ".join(f"{_toml_value(str(k))} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


def to_toml(document, comments=()):
    """A dict of scalars, lists, tables and lists of tables as TOML text.

    Parameters
    ----------
    document : dict
        As :func:`scenario_document` returns.
    comments : sequence of str, optional
        ``#`` lines at the top.

    Returns
    -------
    str
    """
    lines = [f"# {c}" for c in comments]
    scalars = {k: v for k, v in document.items() if not isinstance(v, dict)}
    lines += [f"{k} = {_toml_value(v)}" for k, v in scalars.items()]
    for name, table in document.items():
        if not isinstance(table, dict):
            continue
        lines += ["", f"[{name}]"]
        nested = {}
        for key, v in table.items():
            if isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
                nested[key] = v
            else:
                lines.append(f"{key} = {_toml_value(v)}")
        for key, rows in nested.items():
            for row in rows:
                lines += ["", f"[[{name}.{key}]]"] + [f"{k} = {_toml_value(x)}" for k, x in row.items()]
    return "\n".join(lines) + "\n"


def counterexample_toml(scenario, trial, index, system, tol):
    """The scenario with a counterexample's start as ``[initial]``, as replayable TOML.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    trial : Trial
    index : int
        1-based number of the counterexample.
    system : str
        The implementation it was found in.
    tol : float

    Returns
    -------
    str
        ``pptnc simulate`` on it reproduces the failure.
    """
    doc = scenario_document(scenario)
    doc["name"] = f"{scenario.name}-counterexample-{index}"
    doc["initial"] = {**doc["initial"], "q": [float(v) for v in trial.q0], "dq": [float(v) for v in trial.dq0]}
    note = ("diverges at t = " + f"{trial.divergence_time:.6g} s" if trial.diverged else
            f"max |e1| after Tc = {number_text(trial.error_after_Tc, '.6g')} rad > tol = {tol:g} rad")
    comments = (f"Counterexample {index} of `pptnc check` (empirical level, simulated, not proved) for "
                f"{scenario.name}:",
                f"{system}: {note}.",
                "Replay: pptnc simulate THIS_FILE")
    doc["description"] = f"counterexample {index} of {scenario.name}: {note}"
    return to_toml(doc, comments)
