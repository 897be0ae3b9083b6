"""``pptnc sweep FILE --grid NAME=SPEC ...``: parameter grids × initial-state Monte Carlo on Dask.

Every grid point gets the checker's verdict and constants (γ (28), the
Theorem 1's bound ``T_c·γ_required/γ`` of (62) [recon], the sampling floor)
and, when Theorem 1's hypotheses hold (or with ``--include-invalid``), a batch
simulation of ``--samples`` initial states from the ``[initial]`` box, in
tasks of ``--batch-size`` states run on a dask.distributed LocalCluster
(``--workers`` processes) or on ``--scheduler ADDRESS``; and (unless
``--no-audit``) one ``pptnc audit`` of the point's nominal run for the σ–δ
fit and the residual bound on |e1| (Lemma 2 (7) with (62) [recon]).

Writes to ``--out DIR`` (default ``pptnc-runs/sweep/<scenario>``), locked
against a second sweep while it runs (``DIR/sweep.lock``): ``points.parquet``/``.csv`` (one row per grid
point), ``samples.parquet``/``.csv`` (one row per initial state), with the
provenance (version, file hash, seed, grid, conventions) in the Parquet
metadata under ``pptnc``; ``fragments/`` (one Parquet file per finished task:
re-running with the same ``--out`` recomputes only missing tasks and those
whose fragment fails verification, saying which); heatmaps
and line plots (PNG). Ctrl-C cancels the pending tasks, writes the
tables of what finished and exits 130.

``--json`` prints::

    {"scenario", "out", "grid": [specs], "samples", "seed", "tol", "dt", "mode", "duration",
     "points": {"total", "simulated", "hypotheses_violated", "incomplete"},
     "tasks": {"total", "computed", "reused", "rejected": [{"fragment", "reason", "recomputed"}]},
     "interrupted": bool,
     "files": [...], "plots_skipped": [...],
     "table": [{"point_id", "grid": {name: value}, "status", "hypotheses", "coverage", "practical", "hypotheses_hold", "codes",
                "messages", "gamma", "theorem1_settling_bound", "sampling_floor_e1", "samples",
                "diverged", "never_settled", "observed_max_settling_time",
                "fraction_meeting_Tc", "observed_max_abs_error_after_Tc", "settling_over_Tc",
                "theorem1_bound_over_Tc", "residual_over_observed", "residual_bound_source",
                "audit_holds", "audit_vacuous", "audit_residual_bound_e1",
                "audit_empirical_residual_bound_e1", "empirical_residual_over_observed", ...}]}

non-finite numbers as null (``never_settled`` counts the ``inf`` settling times).
Exit codes: 0 done, 2 bad input (before anything runs) or a locked
directory, 130 interrupted.
"""

import json
import math
from pathlib import Path

import typer

from pptnc_proof.cli.common import angle, seconds

__all__ = ["register", "sweep_command", "json_safe"]

_HELP = ("Sweep a parameter grid × initial states on Dask (LocalCluster or --scheduler); write points/samples "
         "tables (Parquet + CSV, provenance in the metadata) and heatmaps. Re-running with the same --out resumes.")

_EXITS = {0: "done (fragments that failed verification were recomputed, and the output says which)",
          2: "bad input, or the output directory is in use by another sweep (the lock names its pid and host)",
          130: "interrupted (finished tasks are kept as fragments; the tables show what finished)"}

#: Columns of the human table: points-table key -> header.
_VERDICT_KEYS = ("status", "hypotheses", "coverage", "practical")
_SHOWN = {"status": "status", "hypotheses": "hyp.", "coverage": "proof covers", "practical": "pract.",
          "theorem1_bound_over_Tc": "bound/Tc", "settling_over_Tc": "settle/Tc",
          "fraction_meeting_Tc": "meet", "observed_max_abs_error_after_Tc": "max|e1| t≥Tc"}


def json_safe(value):
    """A value with numpy scalars unwrapped and NaN/inf replaced by None.

    Parameters
    ----------
    value : object

    Returns
    -------
    object
    """
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def sweep_command(
    scenario: str = typer.Argument(..., metavar="SCENARIO|FILE",
                                   help="A TOML parameter file or a bundled scenario name."),
    grid: list[str] = typer.Option(..., "--grid", help="NAME=SPEC: a list a,b,c, a range lo:hi:n, or log:lo:hi:n "
                                   "(repeat for more axes). Names: controller keys, tau_max (factor), dt, mode, "
                                   "substeps."),
    samples: int = typer.Option(8, "--samples", help="Initial states per grid point."),
    seed: int = typer.Option(0, "--seed", help="Root seed of the initial states (an integer >= 0)."),
    scheduler: str = typer.Option(None, "--scheduler", help="Address of a running Dask scheduler."),
    workers: int = typer.Option(2, "--workers", help="Worker processes of the LocalCluster."),
    out: Path = typer.Option(None, "--out", help="Output directory (default pptnc-runs/sweep/<scenario>)."),
    include_invalid: bool = typer.Option(False, "--include-invalid",
                                         help="Also simulate points whose theorem hypotheses fail."),
    as_json: bool = typer.Option(False, "--json", help="Print the JSON contract; no progress bar."),
    batch_size: int = typer.Option(64, "--batch-size", help="Initial states per Dask task."),
    tol: float = typer.Option(0.01, "--tol", parser=angle("--tol"), metavar="ANGLE", help="Settling tolerance (rad; or 0.5deg, 2mrad)."),
    duration: float = typer.Option(None, "--duration", parser=seconds("--duration"), metavar="TIME", help="Override [simulation] duration (s, or 500ms)."),
    plots: bool = typer.Option(True, "--plots/--no-plots", help="Write heatmaps and line plots."),
    audit: bool = typer.Option(True, "--audit/--no-audit",
                               help="Also run `pptnc audit` (nominal run, σ–δ fit, residual bound) per point."),
):
    """Sweep a parameter grid × initial states on Dask; write tables and plots.

    Parameters
    ----------
    scenario : str
        Bundled scenario name or TOML file.
    grid : list of str
        ``NAME=SPEC`` axes (:mod:`pptnc_proof.analysis.sweep.grid`).
    samples, seed : int
        Initial states per point and their root seed.
    scheduler : str or None
        Dask scheduler address; None starts a LocalCluster of ``workers`` processes.
    workers : int
        LocalCluster worker processes.
    out : pathlib.Path or None
        Output directory.
    include_invalid : bool
        Simulate points breaking the theorem's hypotheses too.
    as_json : bool
        Print the JSON contract, no progress bar.
    batch_size : int
        Initial states per task.
    tol : float
        Settling tolerance (rad).
    duration : float or None
        Override of ``[simulation] duration``.
    plots : bool
        Write the figures.
    audit : bool
        One audit task per simulated point (its σ, δ and residual bound).
    """
    from pptnc_proof.analysis.sweep.campaign import CampaignSpec, check_scheduler_address, plan_campaign
    from pptnc_proof.cli.common import check_seed
    from pptnc_proof.analysis.sweep.grid import parse_grid
    from pptnc_proof.analysis.sweep.store import FragmentStore
    from pptnc_proof.input.params import check_resources
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.output import output_dir, safe_stem

    check_seed(seed)
    if scheduler:
        check_scheduler_address(scheduler)
    loaded = resolve_scenario(scenario)
    if duration is not None:
        loaded = loaded.with_simulation(duration=duration)
    if isinstance(batch_size, int) and batch_size >= 1:
        check_resources(loaded, batch=batch_size, what=f"a sweep task of {batch_size} states")
    spec = CampaignSpec(scenario=loaded, axes=parse_grid(grid), samples=samples, seed=seed,
                        batch_size=batch_size, tol=tol, include_invalid=include_invalid, audit=audit)
    plan = plan_campaign(spec)  # every input validated before anything is written
    store = FragmentStore(output_dir(out, "sweep", safe_stem(loaded.name)))
    with store.lock():
        outcome = _run(plan, store, scheduler, workers, as_json)
        files, skipped, points = _write_outputs(plan, store, outcome, plots)
    if as_json:
        typer.echo(json.dumps(json_safe(_summary(plan, store, outcome, files, skipped, points)), ensure_ascii=False))
    else:
        _print_human(plan, store, outcome, files, points)
    if outcome.interrupted:
        raise typer.Exit(130)


def _run(plan, store, scheduler, workers, as_json):
    """Run the campaign with a progress bar (none with ``--json``); Ctrl-C returns what finished."""
    from pptnc_proof.analysis.sweep.campaign import CampaignOutcome, local_client, run_campaign

    bar = None if as_json else _ProgressBar()
    try:
        with local_client(scheduler, workers) as client:
            outcome = run_campaign(plan, client, store, None if bar is None else bar.update)
    except KeyboardInterrupt:
        done = sum(store.has("simulate", task.key) for task in plan.tasks)
        outcome = CampaignOutcome(total=len(plan.tasks), computed=0, reused=done, interrupted=True)
    finally:
        if bar is not None:
            bar.close()
    return outcome


class _ProgressBar:
    """A rich progress bar over the campaign's tasks, on stderr."""

    def __init__(self):
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

        self.progress = Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                                 TextColumn("{task.fields[note]}"), console=Console(stderr=True))
        self.task = None

    def update(self, event):
        """Progress callback of :func:`pptnc_proof.analysis.sweep.campaign.run_campaign`."""
        if self.task is None:
            self.progress.start()
            self.task = self.progress.add_task("sweep", total=event.total, note="")
        self.progress.update(self.task, completed=event.done, total=event.total,
                             note=f"{event.reused} reused" if event.reused else "")

    def close(self):
        """Stop the bar."""
        if self.task is not None:
            self.progress.stop()


def _write_outputs(plan, store, outcome, plots):
    """Points/samples tables (Parquet + CSV with provenance) and the figures."""
    from pptnc_proof.analysis.sweep.campaign import gather_tables, provenance
    from pptnc_proof.analysis.sweep.store import columns_to_table, write_table
    from pptnc_proof.output import atomic_write, figure_writer, safe_stem

    points, samples = gather_tables(plan, store)
    meta = provenance(plan, outcome)
    files = write_table(columns_to_table(points, meta), store.out_dir / "points")
    if samples:
        files += write_table(columns_to_table(samples, meta), store.out_dir / "samples")
    skipped = []
    if plots:
        from pptnc_proof.presentation.sweep_plots import sweep_figures

        figures, skipped = sweep_figures(points, [axis.name for axis in plan.spec.axes])
        for stem, figure in figures.items():
            path = atomic_write(store.out_dir / f"{safe_stem(stem)}.png", figure_writer(figure, "png", dpi=100))
            files.append(str(path))
    return files, skipped, points


def _rows(plan, points):
    """The points table as a list of JSON-ready dicts (grid values nested under ``grid``)."""
    names = [axis.name for axis in plan.spec.axes]
    rows = []
    for i in range(len(points["point_id"])):
        row = {"point_id": points["point_id"][i], "grid": {name: points[f"grid_{name}"][i] for name in names}}
        row.update({key: values[i] for key, values in points.items()
                    if key != "point_id" and not key.startswith("grid_")})
        rows.append(row)
    return rows


def _summary(plan, store, outcome, files, skipped, points):
    """The ``--json`` object."""
    status = list(points["status"])
    simulation = plan.spec.scenario.simulation
    return {
        "scenario": plan.spec.scenario.name, "out": str(store.out_dir),
        "grid": [axis.spec for axis in plan.spec.axes], "samples": plan.spec.samples, "seed": plan.spec.seed,
        "tol": plan.spec.tol, "dt": simulation.dt, "mode": simulation.mode, "duration": simulation.duration,
        "points": {"total": len(status), "simulated": status.count("simulated"),
                   "hypotheses_violated": status.count("not simulated (hypotheses violated)"),
                   "incomplete": status.count("incomplete")},
        "tasks": {"total": outcome.total, "computed": outcome.computed, "reused": outcome.reused,
                  "rejected": [{"fragment": name, "reason": reason, "recomputed": name in store.recomputed}
                               for name, reason in sorted(store.rejected.items())]},
        "interrupted": outcome.interrupted, "files": files, "plots_skipped": skipped,
        "table": _rows(plan, points),
    }


def _print_human(plan, store, outcome, files, points):
    """A rich table of the grid points, their violations, and where the files went."""
    from rich.markup import escape
    from rich.table import Table

    from pptnc_proof.cli.common import make_console, print_paragraph, print_table, print_written

    console = make_console()
    names = [axis.name for axis in plan.spec.axes]
    rows = _rows(plan, points)
    print_paragraph(console, f"pptnc sweep {plan.spec.scenario.name}: {plan.spec.samples} states/point, "
                    f"tol {plan.spec.tol:g} rad, dt {plan.spec.scenario.simulation.dt:g} s")
    verdicts = [key for key in _SHOWN if key in _VERDICT_KEYS]
    numbers = [key for key in _SHOWN if key not in _VERDICT_KEYS]
    # two tables on the same point numbers, so that each fits 80 columns: the verdicts, then the numbers
    table = Table(title="grid points and the check's verdicts")
    for column in ["#"] + names + [_SHOWN[key] for key in verdicts]:
        table.add_column(column)
    for row in rows:
        table.add_row(str(row["point_id"]), *[_cell(row["grid"][name]) for name in names],
                      *[_cell(row[key]) for key in verdicts])
    print_table(console, table, heading=1 + len(names))
    table = Table(title="what the simulations gave")
    for column in ["#"] + [_SHOWN[key] for key in numbers] + ["diverged"]:
        table.add_column(column, justify="right")
    for row in rows:
        table.add_row(str(row["point_id"]), *[_cell(row[key]) for key in numbers],
                      f"{row['diverged']}/{row['samples']}")
    print_table(console, table)
    print_paragraph(console, "hyp., proof covers, pract. = the check's verdict ladder (without its empirical "
                    "level: the sweep's simulations are the evidence); bound = Theorem 1's settling bound "
                    "T_c·γ_required/γ (28), (62) [recon], unproved where the proof does not cover the plant; "
                    "settle = max settling time over the finite trajectories; meet = fraction of states settled "
                    "by T_c")
    for message in dict.fromkeys(row.get("arm_warnings") for row in rows if row.get("arm_warnings")):
        print_paragraph(console, f"arm: {message}", hanging=2)
    for row in rows:
        if row["codes"]:
            print_paragraph(console, f"#{row['point_id']} violations: {row['codes']}", hanging=2)
    for name, reason in sorted(store.rejected.items()):
        again = "its task was computed again" if name in store.recomputed else "its task is still to be computed"
        print_paragraph(console, f"fragment {name} not reused: {reason}; {again}", hanging=2)
    state = "[red]interrupted[/red]" if outcome.interrupted else "done"
    print_paragraph(console, f"{state}: {outcome.computed} task(s) computed, {outcome.reused} reused, of "
                    f"{outcome.total}", markup=True)
    print_written(files, console)


def _cell(value):
    """One table cell."""
    if hasattr(value, "item"):
        value = value.item()
    if isinstance(value, float):
        return "—" if math.isnan(value) else f"{value:.4g}"
    from rich.markup import escape

    return escape(str(value))


def register(app):
    """Add ``pptnc sweep`` to the app.

    Parameters
    ----------
    app : typer.Typer
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "sweep", sweep_command, _EXITS, text=_HELP)
