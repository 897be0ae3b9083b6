"""``pptnc tune SCENARIO --target max-error-after-Tc=VALUE``: gains that pass the checker and meet a tracking target.

CMA-ES (pycma) searches the free controller parameters (log scale) while
the kept theorem constants (default α, β, γ) stay fixed; every candidate is
screened against the hypotheses and practical levels of ``pptnc check``
before it is simulated, and the admissible ones of each generation are
scored in one vectorised run (or one per Dask worker) from the file's
nominal start and Sobol starts of its ``[initial]`` box. The best designs
are then rounded, written into the original file, run through every level
of ``pptnc check`` and re-simulated from held-out starts.

Writes to ``--out DIR`` (default ``pptnc-runs/tune/<scenario>-tuned``), locked
while it runs (the fragment store's ``sweep.lock``): ``<name>.toml`` (the chosen design, the file's
other sections as they were), ``history.parquet``/``.csv`` (every asked
candidate: screen verdict, scores, theorem constants, variables),
``front.parquet``/``.csv`` and ``front.png`` (error vs saturated fraction vs
Theorem 1's settling bound), ``tune.json`` (the summary), and ``fragments/``
(one verified file per generation: a rerun with the same options replays
them and continues, to the same numbers). Ctrl-C keeps the finished
generations and exits 130.

``--json`` prints the summary: ``{"scenario", "system", "target", "space",
"search", "start", "result", "tried", "rounds", "front", "base_check", "standing",
"files", "ok"}``.
"""

import json
import math
from pathlib import Path

import typer

from pptnc_proof.cli.common import angle, seconds

__all__ = ["register", "tune_command"]

_EXITS = {0: "a design passes every level of `pptnc check` that ran and meets the target",
          1: "no design found that does both (the best one is written and the output says what it fails)",
          2: "bad input, or the output directory is in use by another run",
          130: "interrupted (finished generations are kept; rerun with the same options to resume)"}

_HELP = ("Tune the controller gains of SCENARIO (CMA-ES, population scored in one vectorised run) for a tracking "
         "target, keeping Theorem 1's constants; every candidate passes the hypotheses and practical levels before "
         "it is simulated, and the chosen design is run through every level of `pptnc check` (and re-simulated from "
         "held-out starts) before it is reported. Rerun with the same options and --out to resume.")


def tune_command(
    scenario: str = typer.Argument(..., metavar="SCENARIO|FILE", help="A TOML parameter file or a bundled scenario."),
    target: str = typer.Option(..., "--target", help="max-error-after-Tc=VALUE or max-error-after-<T>s=VALUE; "
                               "VALUE in rad or with a unit (0.2deg, 2mrad)."),
    keep: str = typer.Option("alpha,beta,gamma", "--keep", help="Theorem constants held fixed: a subset of "
                             "alpha,beta,gamma, or none."),
    free: str = typer.Option("k1,k2,c1,c2,l1,l2,a,lam", "--free", help="Controller parameters to search."),
    per_joint: bool = typer.Option(False, "--per-joint", help="One variable per joint for each free gain "
                                   "(k1, k2, c1, c2); otherwise one factor scales the file's per-joint profile."),
    dt: float = typer.Option(None, "--dt", parser=seconds("--dt"), metavar="TIME", help="Control period in s (or 5ms) (replaces [simulation] dt)."),
    eta_update: str = typer.Option(None, "--eta-update",
                                   help="Digital scheme of eta the design is tuned for: held | implicit | explicit "
                                        "(overrides the file; written into the tuned file)."),
    sigma_update: str = typer.Option(None, "--sigma-update",
                                     help="Digital scheme of sigma_hat (default: the eta scheme)."),
    budget: int = typer.Option(200, "--budget", help="Candidates to simulate (per round)."),
    rounds: int = typer.Option(2, "--rounds", help="Search rounds at most: when the chosen design fails from "
                               "held-out starts, they join the start set and the search goes on (counterexample "
                               "rounds)."),
    seed: int = typer.Option(0, "--seed", help="Seed of CMA-ES and of the Sobol start set (an integer >= 0)."),
    starts: int = typer.Option(8, "--starts", help="Sobol starts in the [initial] box besides the nominal one."),
    popsize: int = typer.Option(None, "--popsize", help="Candidates per generation (default max(32, CMA-ES's 4 + 3 ln d); 16 for Pinocchio arms)."),
    saturation_weight: float = typer.Option(1.0, "--saturation-weight", help="Weight of the worst saturated "
                                            "fraction in the objective log10(error) + weight*saturated (>= 0)."),
    tol: float = typer.Option(0.01, "--tol", parser=angle("--tol"), metavar="ANGLE", help="The checker's tolerance: chattering floor and settling band (rad; or 0.5deg, 2mrad)."),
    workers: int = typer.Option(None, "--workers", help="Worker processes of a Dask LocalCluster (default: "
                                "evaluate in this process)."),
    scheduler: str = typer.Option(None, "--scheduler", help="Address of a running Dask scheduler."),
    out: Path = typer.Option(None, "--out", help="Output directory (default pptnc-runs/tune/<scenario>-tuned)."),
    name: str = typer.Option(None, "--name", help="Scenario name of the tuned file (default <scenario>-tuned)."),
    as_json: bool = typer.Option(False, "--json", help="Print the JSON summary; no progress bar."),
):
    """Tune the gains of a scenario for a tracking target (module docstring of :mod:`pptnc_proof.cli.tune_cmd`).

    Parameters
    ----------
    scenario : str
    target : str
    keep, free : str
        Comma-separated names.
    per_joint : bool
    dt : float or None
    eta_update, sigma_update : str or None
    budget, seed, starts : int
    rounds : int
    popsize : int or None
    saturation_weight : float
    tol : float
    workers : int or None
    scheduler : str or None
    out : pathlib.Path or None
    name : str or None
    as_json : bool
    """
    from pptnc_proof.analysis.sweep.campaign import check_scheduler_address
    from pptnc_proof.analysis.sweep.store import FragmentStore
    from pptnc_proof.analysis.tune.driver import prepare
    from pptnc_proof.analysis.tune.space import FREE_PARAMETERS, KEEP_CONSTANTS, parse_names
    from pptnc_proof.analysis.tune.target import parse_target
    from pptnc_proof.cli.common import check_seed
    from pptnc_proof.errors import InputError
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.output import output_dir, safe_stem

    check_seed(seed)
    if workers is not None and scheduler:
        raise InputError("give --workers or --scheduler, not both", code="out-of-range")
    if workers is not None and workers < 1:
        raise InputError(f"--workers must be >= 1, got {workers}", code="out-of-range")
    if scheduler:
        check_scheduler_address(scheduler)
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise InputError(f"--tol must be a finite number > 0, got {tol!r}", code="out-of-range")
    if dt is not None and not (math.isfinite(dt) and dt > 0):
        raise InputError(f"--dt must be a finite number > 0, got {dt!r}", code="out-of-range")
    if not (math.isfinite(saturation_weight) and saturation_weight >= 0):
        raise InputError(f"--saturation-weight must be a finite number >= 0, got {saturation_weight!r}",
                         code="out-of-range")
    from pptnc_proof.cli.common import scheme_overrides

    schemes = scheme_overrides(eta_update, sigma_update)
    goal = parse_target(target)
    loaded = resolve_scenario(scenario)
    if schemes:
        loaded = loaded.with_simulation(**schemes)
    if name is not None and not name.strip():
        raise InputError("--name must not be empty", code="out-of-range")
    setup = prepare(loaded, goal, free=parse_names(free, FREE_PARAMETERS, "--free"),
                    keep=parse_names(keep, KEEP_CONSTANTS, "--keep"), per_joint=per_joint, dt=dt, budget=budget,
                    seed=seed, starts=starts, popsize=popsize, tol=tol, saturation_weight=saturation_weight,
                    name=name)
    store = FragmentStore(output_dir(out, "tune", safe_stem(setup.name)))
    with store.lock("pptnc tune"):
        result = _search(setup, store, workers, scheduler, as_json, rounds)
        files = [] if result.run.interrupted and not result.run.rows else _write(result, store.out_dir)
    summary = _summary(result, store, files, workers, scheduler)
    if as_json:
        typer.echo(json.dumps(_json_safe(summary), ensure_ascii=False))
    else:
        _print_human(result, summary, files)
    if result.run.interrupted:
        raise typer.Exit(130)
    raise typer.Exit(0 if result.ok else 1)


def _search(setup, store, workers, scheduler, as_json, rounds):
    """Run the search with a progress bar (none with ``--json``), locally or on Dask."""
    from pptnc_proof.analysis.tune.driver import tune

    bar = None if as_json else _ProgressBar(setup)
    try:
        if workers is None and not scheduler:
            return tune(setup, store=store, on_progress=None if bar is None else bar.update, rounds=rounds)
        from pptnc_proof.analysis.sweep.campaign import local_client
        from pptnc_proof.analysis.tune.evaluate import DaskEvaluator

        with local_client(scheduler, workers or 2) as client:
            evaluator = DaskEvaluator(client, setup.spec.scenario)
            return tune(setup, evaluator=evaluator, store=store, on_progress=None if bar is None else bar.update,
                        rounds=rounds)
    finally:
        if bar is not None:
            bar.close()


class _ProgressBar:
    """A rich progress bar over the simulated candidates, with the best error so far, on stderr."""

    def __init__(self, setup):
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

        self.target = setup.spec.target
        self.progress = Progress(TextColumn("tune"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                                 TextColumn("{task.fields[note]}"), console=Console(stderr=True))
        self.task = None
        self.budget = setup.spec.budget

    def update(self, event):
        """Progress callback of :func:`pptnc_proof.analysis.tune.search.run_search`."""
        if self.task is None:
            self.progress.start()
            self.task = self.progress.add_task("tune", total=self.budget, note="")
        best = "none admissible yet" if not math.isfinite(event.best_error) else \
            f"best {event.best_error:.3g} rad (target {self.target.value:.3g})"
        note = f"gen {event.generation}, {best}, {event.rejected} rejected" + \
            (f", {event.reused} gen. reused" if event.reused else "")
        self.progress.update(self.task, completed=min(event.simulated, self.budget), note=note)

    def close(self):
        """Stop the bar."""
        if self.task is not None:
            self.progress.stop()


def _history_table(result):
    """The history as a pyarrow table with the run's provenance."""
    from pptnc_proof.analysis.sweep.store import columns_to_table

    return columns_to_table(result.run.history, _provenance(result))


def _provenance(result):
    """What the tables' numbers mean and where they came from."""
    from pptnc_proof import __version__

    spec, sim = result.setup.spec, result.setup.spec.scenario.simulation
    return {"version": __version__, "scenario": spec.scenario.name, "file_sha256": spec.scenario.sha256,
            "system": _system(spec.scenario), "target": spec.target.as_dict(), "space": spec.space.as_dict(),
            "seed": spec.seed, "popsize": spec.popsize, "starts": result.setup.starts.as_dict(),
            "tol": spec.tol, "saturation_weight": spec.saturation_weight, "dt": sim.dt, "mode": sim.mode,
            "scheme": sim.scheme if sim.mode == "digital" else None, "fingerprint": result.run.fingerprint,
            "conventions": ("error: worst max|e1| over joints, starts and samples t_k >= the target's time; error_Tc: "
                            "the same after Tc; saturated: worst over the starts of the fraction of samples with "
                            "some joint's commanded |tau| >= tau_max; diverged: starts that diverged; settled: "
                            "fraction of starts with error_Tc <= tol; objective = log10(error) + "
                            "saturation_weight*saturated (10 + diverged fraction if a start diverged; 20 + "
                            "violation measure if rejected before simulation); theorem1_settling_bound = "
                            "Tc*gamma_required/gamma, eqs. (28), (62) [recon]; x_<name> = log10 of the variable "
                            "(of the factor of the file's profile for a shared per-joint gain); simulated evidence "
                            "of the named implementation, not a proof")}


def _system(scenario):
    """The simulated system, in words."""
    sim = scenario.simulation
    if sim.mode == "digital":
        return f"the {sim.dt * 1000:g} ms implementation (digital, zero-order hold), scheme {sim.scheme}"
    return f"the law integrated by RK4 at h = {sim.dt:g} s (continuous form; step not checked for convergence)"


def _write(result, directory):
    """Every output file, staged and renamed as one set."""
    from pptnc_proof.analysis.sweep.store import columns_to_table
    from pptnc_proof.output import RunOutputs, csv_writer, figure_writer, parquet_writer, safe_stem
    from pptnc_proof.presentation.tune_figures import front_figure

    run, setup = result.run, result.setup
    history = _history_table(result)
    front_columns = {key: [run.history[key][i] for i in result.front] for key in run.history}
    front_columns = {"row": list(result.front), **front_columns}
    front = columns_to_table(front_columns, _provenance(result))
    chosen = result.result.row if result.result is not None else None
    with RunOutputs(directory, "tune", command="pptnc tune") as out:
        if result.result is not None:
            out.add_text(f"{safe_stem(setup.name)}.toml", result.result.text)
        out.add("history.parquet", parquet_writer(history))
        out.add("history.csv", csv_writer(history.column_names, _rows(history)))
        out.add("front.parquet", parquet_writer(front))
        out.add("front.csv", csv_writer(front.column_names, _rows(front)))
        figure = front_figure(run.history, result.front, setup.spec.target, chosen,
                              title=f"pptnc tune {setup.spec.scenario.name}: {_system(setup.spec.scenario)}")
        out.add("front.png", figure_writer(figure, "png", dpi=110))
        out.add_text("tune.json", json.dumps(_json_safe(_summary(result, None, [], None, None)), indent=1,
                                             ensure_ascii=False) + "\n")
        return out.commit()


def _rows(table):
    """A table's rows as lists (for the CSV writer)."""
    columns = [table.column(name).to_pylist() for name in table.column_names]
    return [list(row) for row in zip(*columns)]


def _summary(result, store, files, workers, scheduler):
    """The ``--json`` summary (module docstring)."""
    run, setup = result.run, result.setup
    spec = setup.spec
    h = run.history
    simulated = sum(bool(v) for v in h.get("simulated", ()))
    rejected = sum(not bool(v) for v in h.get("admissible", ()))
    front = [{"row": i, "error": h["error"][i], "saturated": h["saturated"][i],
              "theorem1_settling_bound": h["theorem1_settling_bound"][i],
              "design": spec.space.design([h[f"x_{n}"][i] for n in spec.space.names])} for i in result.front]
    return {
        "scenario": spec.scenario.name, "system": _system(spec.scenario), "dt": spec.scenario.simulation.dt,
        "scheme": spec.scenario.simulation.scheme if spec.scenario.simulation.mode == "digital" else None,
        "target": spec.target.as_dict(), "space": spec.space.as_dict(), "tol": spec.tol,
        "search": {"optimiser": "CMA-ES (pycma), IPOP restarts", "seed": spec.seed, "popsize": spec.popsize,
                   "sigma0_log10": spec.sigma0, "budget": spec.budget, "simulated": simulated, "rejected": rejected,
                   "generations": run.generations, "computed": run.computed, "reused": run.reused,
                   "restarts": run.restarts, "seconds": run.seconds, "simulate_seconds": run.simulate_seconds,
                   "interrupted": run.interrupted, "starts": setup.starts.size,
                   "held_out_starts": setup.held_out.size, "saturation_weight": spec.saturation_weight,
                   "evaluation": ("dask " + (scheduler or f"LocalCluster({workers or 2})"))
                   if (workers is not None or scheduler) else "in-process"},
        "start": result.start_scores(),
        "result": None if result.result is None else result.result.as_dict(),
        "tried": [v.as_dict() for v in result.tried[:-1]] if result.result is not None and result.tried and
        result.tried[-1] is result.result else [v.as_dict() for v in result.tried],
        "rounds": result.rounds, "front": front, "base_check": setup.base_check, "standing": list(setup.screener.standing),
        "out": None if store is None else str(store.out_dir),
        "rejected_fragments": {} if store is None else dict(store.rejected),
        "files": files, "ok": result.ok,
    }


def _json_safe(value):
    """Numpy scalars unwrapped, NaN/inf as None."""
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _fmt(value, spec=".3g"):
    """A number for the text output ('—' for None/NaN, 'inf' for infinity)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    if isinstance(value, float) and math.isinf(value):
        return "inf"
    return format(value, spec) if isinstance(value, (int, float)) else str(value)


def _print_human(result, summary, files):
    """The result in words: system, search, start vs chosen design, the checker's ladder, the front."""
    from rich.markup import escape
    from rich.table import Table

    from pptnc_proof.cli.common import make_console, print_lines, print_table, print_written

    console = make_console()
    setup, run = result.setup, result.run
    spec = setup.spec
    s = summary["search"]
    say = lambda text: print_lines(console, [text])  # noqa: E731
    say(f"pptnc tune {spec.scenario.name}: {summary['system']}; target {spec.target.label} <= "
        f"{spec.target.value:.4g} rad ({math.degrees(spec.target.value):.4g} deg)")
    say(f"space: {', '.join(spec.space.names)} (log10, x{1 / 100:g}..x100 of the file); kept: "
        f"{', '.join(spec.space.keep) or 'nothing'}" + (f" (k >= {spec.space.floors['k']:.4g}" if
                                                        spec.space.floors["k"] else "")
        + (f", c >= {spec.space.floors['c']:.4g})" if spec.space.floors["c"] else (")" if spec.space.floors["k"]
                                                                                     else "")))
    say(f"search: CMA-ES, seed {s['seed']}, population {s['popsize']}, {s['generations']} generations, "
        f"{s['simulated']} candidates simulated, {s['rejected']} rejected before simulation, "
        f"{s['reused']} generation(s) reused, {s['seconds']:.1f} s ({s['evaluation']}); starts: nominal + "
        f"{spec.starts} Sobol in [initial]")
    if len(result.rounds) > 1:
        say("rounds: " + "; ".join(f"{i + 1}: {r['starts']} starts ({r['added']} counterexamples added), "
                                   f"{r['simulated']} simulated, {'passed' if r['passed'] else 'not passed'}"
                                   for i, r in enumerate(result.rounds)))
    if setup.screener.standing:
        say("standing violations (no design of this space can remove them): " + ", ".join(setup.screener.standing))
    table = Table(title=escape("the file's design and the chosen one (worst over the start set)"))
    both = spec.target.after is not None  # the target's time differs from Tc: show both errors
    columns = ["design", f"{spec.target.label} (target)"] + (["max |e1| after Tc"] if both else []) + [
        "saturated", "settled by Tc", "diverged", "held-out worst"]
    for column in columns:
        table.add_column(escape(column))

    def cells(scores):
        """The error columns of one row."""
        return [_fmt(scores["error"])] + ([_fmt(scores["error_Tc"])] if both else [])

    start = summary["start"]
    if start is not None:
        if start["simulated"]:
            table.add_row("file", *cells(start), _fmt(start["saturated"]), _fmt(start["settled"]),
                          _fmt(start["diverged"], "g"), "—")
        else:
            table.add_row("file", escape(f"rejected ({start['rejected_by']})"), *([""] * (len(columns) - 2)))
    chosen = result.result
    if chosen is not None:
        sc, ho = chosen.scores, chosen.held_out
        table.add_row("chosen", *cells(sc), _fmt(sc["saturated"]), _fmt(sc["settled"]), _fmt(sc["diverged"], "g"),
                      _fmt(ho["error"]))
    print_table(console, table)
    if chosen is None and run.interrupted:
        say("interrupted before a design was chosen and checked: nothing to write (the progress bar's best is "
            "a candidate's score, not a checked design); rerun with the same options to resume")
    elif chosen is None:
        say("no candidate passed the hard constraints: nothing to write")
    else:
        say("design: " + ", ".join(f"{k} = {v}" for k, v in chosen.design.items()))
        for level in chosen.check["levels"]:
            say(f"  {level['name']:<11} {level['words']}")
        verdict = "meets" if chosen.target_met else "does NOT meet"
        say(f"the chosen design {verdict} the target ({_fmt(chosen.scores['error'], '.4g')} rad vs "
            f"{spec.target.value:.4g} rad) and {'passes' if chosen.passed else 'does NOT pass'} every level of "
            "`pptnc check` that ran (simulated evidence, not a proof)")
    if result.front:
        front = Table(title=escape(f"trade-off front ({len(result.front)} designs)"))
        label = spec.target.label
        for column in (label, "saturated", "Theorem 1's bound (s)"):
            front.add_column(escape(column))
        for row in summary["front"][:12]:
            front.add_row(_fmt(row["error"]), _fmt(row["saturated"]), _fmt(row["theorem1_settling_bound"], ".4g"))
        print_table(console, front)
    if run.interrupted:
        say("interrupted: the finished generations are stored; rerun with the same options to resume")
    print_written(files, console)


def register(app):
    """Add ``pptnc tune`` to the app.

    Parameters
    ----------
    app : typer.Typer
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "tune", tune_command, _EXITS, text=_HELP)
