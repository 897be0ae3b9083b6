"""``pptnc tune`` as a library call: set a run up, search, pick and check the result.

:func:`prepare` validates everything before any simulation (the target,
the space, the options, the arm), runs the checker once on the file without
simulation to find the practical violations no free parameter can remove
(*standing*, :mod:`~pptnc_proof.analysis.tune.screen`), and builds the start
sets. :func:`tune` runs the search (:func:`~pptnc_proof.analysis.tune.search.run_search`)
and verifies the best candidates in order
(:func:`~pptnc_proof.analysis.tune.verify.verify_candidate`) until one
passes every level of ``pptnc check`` that ran and meets the target (at most
``candidates`` are tried; the best one is reported either way, with what it
fails).

Counterexample rounds (``rounds > 1``): when no verified candidate passes,
the held-out starts from which the best one does not settle (or misses the
target) are added to the start set — at most :data:`ADDED_STARTS`, worst
first — and the search runs again, ``budget`` more candidates, from the best
design so far. The falsification set thus grows where the tuned design
failed, as in counterexample-guided synthesis; each round's starts, and so
its fragments, are its own.
"""

import inspect
from dataclasses import dataclass, field

from pptnc_proof.analysis.tune.evaluate import SATURATION_WEIGHT

__all__ = ["TuneSetup", "TuneResult", "prepare", "tune", "HELD_OUT_STARTS", "VERIFY_CANDIDATES", "ADDED_STARTS"]

#: Box starts of the held-out set the result is re-simulated from (another Sobol seed).
HELD_OUT_STARTS = 32
#: Candidates verified at most, in order of objective.
VERIFY_CANDIDATES = 5
#: Counterexample starts added to the start set between rounds, at most.
ADDED_STARTS = 8


@dataclass
class TuneSetup:
    """A validated tuning run, before the search.

    Attributes
    ----------
    spec : pptnc_proof.analysis.tune.search.TuneSpec
    plant : pptnc_proof.dynamics.plant.ResolvedScenario
    screener : pptnc_proof.analysis.tune.screen.Screener
    starts, held_out : pptnc_proof.analysis.tune.evaluate.StartSet
    base_check : dict
        :func:`~pptnc_proof.analysis.tune.verify.ladder` of the file itself (no simulation).
    source_text : str
        The file's text (the tuned file is written into it).
    name : str
        The tuned file's scenario name.
    """

    spec: object
    plant: object
    screener: object
    starts: object
    held_out: object
    base_check: dict
    source_text: str
    name: str


@dataclass
class TuneResult:
    """The outcome of :func:`tune`.

    Attributes
    ----------
    setup : TuneSetup
    run : pptnc_proof.analysis.tune.search.TuneRun
        Every round's history merged (column ``round``).
    result : pptnc_proof.analysis.tune.verify.Verification or None
        The chosen design (the first verified one that passes every level and
        meets the target, else the best verified one); None when no
        candidate was admissible.
    tried : list of pptnc_proof.analysis.tune.verify.Verification
        Every verified candidate, in order.
    front : list of int
        History rows on the trade-off front (rows of the last round: its start set judges them alike).
    rounds : list of dict
        Per round: ``{"starts", "added", "simulated", "passed"}``.
    """

    setup: TuneSetup
    run: object
    result: object = None
    tried: list = field(default_factory=list)
    front: list = field(default_factory=list)
    rounds: list = field(default_factory=list)

    @property
    def ok(self):
        """A design passes every level that ran and meets the target."""
        return self.result is not None and self.result.ok

    def start_scores(self):
        """The file's own design as the search saw it (history row 0), or None.

        Returns
        -------
        dict or None
            ``admissible``, ``rejected_by``, and the scores when simulated.
        """
        h = self.run.history
        if not h.get("generation"):
            return None
        keys = ("admissible", "rejected_by", "simulated", "objective", "error", "error_Tc", "saturated",
                "diverged", "settled", "error_nominal")
        return {k: h[k][0] for k in keys}


def _check_without_simulation(scenario, tol):
    """The checker on the file, without its empirical level when it has one."""
    from pptnc_proof.analysis.checker import check

    if "simulate" in inspect.signature(check).parameters:
        return check(scenario, tol=tol, simulate=False)
    return check(scenario, tol=tol)


def prepare(scenario, target, free=None, keep=None, per_joint=False, dt=None, budget=200, seed=0, starts=8,
            popsize=None, tol=0.01, saturation_weight=SATURATION_WEIGHT, source_text=None, name=None,
            held_out=HELD_OUT_STARTS):
    """Validate a tuning run and build what the search needs (module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    target : pptnc_proof.analysis.tune.target.Target
    free, keep : sequence of str, optional
        Default :data:`~pptnc_proof.analysis.tune.space.FREE_PARAMETERS` and
        :data:`~pptnc_proof.analysis.tune.space.KEEP_CONSTANTS`.
    per_joint : bool, optional
    dt : float, optional
        Control period (replaces ``[simulation] dt``).
    budget, seed, starts : int, optional
    popsize : int, optional
        Default :func:`~pptnc_proof.analysis.tune.search.default_popsize` (vectorised unless the arm is a
        Pinocchio model).
    tol : float, optional
    saturation_weight : float, optional
    source_text : str, optional
        The file's text (default read from ``scenario.source``).
    name : str, optional
        The tuned file's name (default ``<scenario>-tuned``, or the name itself
        when it already ends in ``-tuned``).
    held_out : int, optional
        Box starts of the held-out set the result is re-simulated from.

    Returns
    -------
    TuneSetup

    Raises
    ------
    InputError
        Any option or the file cannot be tuned as asked.
    """
    from pathlib import Path

    from pptnc_proof.analysis.tune.evaluate import start_set
    from pptnc_proof.analysis.tune.screen import Screener
    from pptnc_proof.analysis.tune.search import TuneSpec, default_popsize
    from pptnc_proof.analysis.tune.space import FREE_PARAMETERS, KEEP_CONSTANTS, design_space
    from pptnc_proof.analysis.tune.verify import ladder
    from pptnc_proof.dynamics.arms.analysis import inverse_inertia_diagonal_bounds
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.errors import InputError

    if dt is not None:
        scenario = scenario.with_simulation(dt=float(dt))
    if scenario.arm is None:
        raise InputError("tune needs an [arm] to simulate", code="missing-key")
    if source_text is None:
        if not scenario.source:
            raise InputError("tune needs the scenario's file (its text is rewritten into the tuned file)",
                             code="missing-file")
        source_text = Path(scenario.source).read_text(encoding="utf-8")
    space = design_space(scenario, FREE_PARAMETERS if free is None else free,
                         KEEP_CONSTANTS if keep is None else keep, per_joint)
    plant = resolve(scenario)
    if popsize is None:
        from pptnc_proof.dynamics.arms.pinocchio_arm import PinocchioArm

        popsize = default_popsize(space.dimension, vectorised=not isinstance(plant.arm, PinocchioArm))
    spec = TuneSpec(scenario=scenario, target=target, space=space, budget=budget, seed=seed, starts=starts,
                    popsize=int(popsize), tol=tol, saturation_weight=saturation_weight)
    spec.validate()
    report = _check_without_simulation(scenario, tol)
    b_bar = [float(b) for b in inverse_inertia_diagonal_bounds(plant.arm, 1000, 0)[1]]  # the checker's poses
    screener = Screener(scenario, space, b_bar, tol, Screener.standing_codes(report))
    base = scenario.name
    name = name or (base if base.endswith("-tuned") else f"{base}-tuned")
    return TuneSetup(spec=spec, plant=plant, screener=screener, starts=start_set(plant, starts, seed),
                     held_out=start_set(plant, held_out, seed + 1), base_check=ladder(report),
                     source_text=source_text, name=name)


def tune(setup, evaluator=None, store=None, on_progress=None, candidates=VERIFY_CANDIDATES, check=None, rounds=1):
    """Search, then verify the best candidates; with ``rounds > 1``, learn from counterexamples (module docstring).

    Parameters
    ----------
    setup : TuneSetup
    evaluator : callable, optional
        Default :class:`~pptnc_proof.analysis.tune.evaluate.LocalEvaluator` of the scenario.
    store : pptnc_proof.analysis.sweep.store.FragmentStore, optional
        Resume store (None: no resume).
    on_progress : callable, optional
        :class:`~pptnc_proof.analysis.tune.search.TuneProgress` callback.
    candidates : int, optional
        Candidates verified at most per round.
    check : callable, optional
        ``check(scenario) -> CheckReport`` (default the checker with the run's tol).
    rounds : int, optional
        Search rounds at most (each with ``budget`` candidates).

    Returns
    -------
    TuneResult
    """
    from pptnc_proof.analysis.tune.evaluate import LocalEvaluator
    from pptnc_proof.analysis.tune.front import front_rows
    from pptnc_proof.analysis.tune.search import merge_runs, run_search
    from pptnc_proof.errors import InputError

    if isinstance(rounds, bool) or not isinstance(rounds, int) or rounds < 1:
        raise InputError(f"--rounds must be an integer >= 1, got {rounds!r}", code="out-of-range")
    spec = setup.spec
    evaluator = evaluator or LocalEvaluator(spec.scenario)
    starts, x0, runs, offset = setup.starts, None, [], 0
    result = TuneResult(setup=setup, run=None)
    for index in range(rounds):
        run = run_search(spec, setup.screener, evaluator, starts, store, on_progress, x0=x0, round_index=index)
        runs.append(run)
        result.run = merge_runs(runs)
        if run.interrupted:
            break
        tried = _verify(setup, run, starts, candidates, check)
        for verified in tried:
            verified.row += offset
        result.tried += tried
        chosen = next((v for v in tried if v.ok), tried[0] if tried else None)
        result.rounds.append({"starts": starts.size, "added": starts.added, "simulated": sum(run.history["simulated"]),
                              "passed": bool(chosen is not None and chosen.ok)})
        result.front = [offset + i for i in front_rows(run.history)]
        if chosen is not None:
            result.result = chosen
        if chosen is None or chosen.ok or index == rounds - 1:
            break
        q0, dq0, _ = chosen.failing_starts
        if len(q0) == 0:
            break  # it fails the checker, not a start of the held-out set: nothing to learn from
        starts = starts.extended(q0[:ADDED_STARTS], dq0[:ADDED_STARTS])
        best = run.best_row()
        x0 = [run.history[f"x_{name}"][best] for name in spec.space.names]
        offset += run.rows
    return result


def _verify(setup, run, starts, candidates, check):
    """Verify the best rows of one round in order until one is ok (module docstring)."""
    from pptnc_proof.analysis.tune.verify import verify_candidate

    spec = setup.spec
    description = (f"{spec.scenario.description} -- tuned by pptnc tune for {spec.target.text} at dt = "
                   f"{spec.scenario.simulation.dt:g} s").strip(" -")
    tried = []
    for rank in range(candidates):
        row = run.best_row(rank)
        if row is None:
            break
        verified = verify_candidate(run, row, setup.screener, starts, setup.held_out, setup.source_text,
                                    setup.name, description, spec.tol, check)
        tried.append(verified)
        if verified.ok:
            break
    return tried
