"""``pptnc compare``: the PPTNC law against the paper's six comparators on one scenario.

Simulates the scenario's own PPTNC controller and every selected comparator
(:mod:`pptnc_proof.dynamics.comparators`) on the same arm, reference, disturbance,
mode, step and torque limits, and prints one row per controller and joint:
max |e| and RMS e after T_c, settling time to ``--tol``, IAE, max |τ|
commanded, saturated fraction, the guaranteed settling bound where the
controller's theory gives one, and with ``[[arm.events]]`` (the load change)
the peak |e| after the change and the recovery time to ``--tol``. Writes
``<run>.csv``, ``<run>.json`` and the figures ``<run>_<kind>.pdf/.png``
(tracking, errors, end-effector path, torques, load change), with the run
name of :func:`pptnc_proof.cli.common.run_name` (scenario, mode, digital scheme), into ``--out`` (default
``pptnc-runs/compare/<scenario>``), renamed into place as one set. ``--json`` prints the JSON
contract instead of the table.
"""

import json
import math
from pathlib import Path

import typer

from pptnc_proof.cli.common import angle, seconds

__all__ = ["register", "compare_command", "write_outputs"]

_COLUMNS = ("controller", "joint", "max_abs_error_after_Tc", "rms_error_after_Tc", "settling_time", "iae",
            "max_abs_torque", "saturated_fraction", "peak_error_after_event", "recovery_time",
            "settling_bound", "diverged_at")


def write_outputs(comparison, document, arm, run, figures=True):
    """Stage ``<run>.csv``, ``<run>.json`` and the figures in ``run`` and commit them as a set.

    Parameters
    ----------
    comparison : pptnc_proof.analysis.compare.Comparison
    document : dict
        The JSON contract (:func:`~pptnc_proof.analysis.compare.comparison_json`).
    arm : pptnc_proof.dynamics.arms.Arm
        The scenario's arm (end-effector path).
    run : pptnc_proof.output.RunOutputs
        The run's output set; its name prefixes every file.
    figures : bool
        Also write the figures (PDF and PNG).

    Returns
    -------
    list of str
        The files written (the manifest last).
    """
    from pptnc_proof.analysis.compare import comparison_rows
    from pptnc_proof.output import csv_writer, figure_writer, safe_stem

    rows = comparison_rows(comparison)
    run.add(f"{run.run}.csv", csv_writer(_COLUMNS, [[row.get(key) for key in _COLUMNS] for row in rows]))
    names = [run.directory / f"{run.run}.csv"]
    if figures:
        from pptnc_proof.presentation.compare_figures import comparison_figures

        for name, figure in comparison_figures(comparison, arm).items():
            for suffix in ("pdf", "png"):
                names.append(run.add(f"{run.run}_{safe_stem(name)}.{suffix}", figure_writer(figure, suffix, dpi=150)))
    files = [str(path) for path in names] + [str(run.directory / f"{run.run}.json"), str(run.manifest)]
    run.add_text(f"{run.run}.json", json.dumps(dict(document, files=files), indent=2))
    return run.commit()


def _fmt(value, spec=".3g"):
    """A table cell: ``never`` for None."""
    return "never" if value is None else format(value, spec)


def _print_table(comparison, document):
    """Human-readable output: one row per controller and joint."""
    from rich.markup import escape
    from rich.table import Table

    from pptnc_proof.analysis.compare import comparison_rows
    from pptnc_proof.cli.common import make_console, print_paragraph, print_table, print_written

    console = make_console()
    event = comparison.event_time
    title = (f"{comparison.scenario}: {comparison.mode}, dt = {comparison.dt:g} s, "
             f"'after T_c' = t >= {comparison.Tc:g} s, tol = {comparison.tol:g} rad"
             + (f", load change at t = {event:g} s" if event is not None else ""))
    table = Table(title=escape(title))
    columns = ["controller", "joint", "max|e| t>=Tc", "rms e t>=Tc", "settling", "IAE", "max|tau|",
               "saturated", "bound"]
    if event is not None:
        columns[7:7] = ["peak|e| after", "recovery"]
    for col in columns:
        table.add_column(col, justify="right")
    for row in comparison_rows(comparison):
        cells = [row["controller"], str(row["joint"]), _fmt(row["max_abs_error_after_Tc"]),
                 _fmt(row["rms_error_after_Tc"]), _fmt(row["settling_time"], ".3f"), _fmt(row["iae"]),
                 _fmt(row["max_abs_torque"]), f"{100 * row['saturated_fraction']:.1f}%",
                 "-" if row["settling_bound"] is None else f"{row['settling_bound']:.3g} s"]
        if event is not None:
            cells[7:7] = [_fmt(row["peak_error_after_event"]), _fmt(row["recovery_time"], ".3f")]
        table.add_row(*(escape(cell) for cell in cells))
    print_table(console, table)
    for message in document.get("arm_warnings", ()):
        print_paragraph(console, f"[bold yellow]arm:[/bold yellow] {escape(message)}", hanging=2, markup=True)
    for entry in document["controllers"]:
        if entry["diverged"] is not None:
            print_paragraph(console, f"[bold red]{escape(entry['name'])} diverged:[/bold red] "
                            f"{escape(entry['diverged']['message'])}", hanging=2, markup=True)
        tuning = entry["info"].get("pid_tuning")
        if tuning is not None:
            print_paragraph(console, f"pid tuned on the scenario (ISE over {tuning['horizon']:g} s, dt = "
                            f"{tuning['dt']:g} s, {tuning['evaluations']} candidate runs): Kp = "
                            f"{_gains(tuning['kp'])}, Ki = {_gains(tuning['ki'])}, Kd = {_gains(tuning['kd'])}",
                            hanging=2)
    print_paragraph(console, "SOPSMC, SFSMC, ARBFNN, AFBTC, DAFC laws and gains are reconstructions [recon] "
                    "(see each module's docstring); bounds hold only under their papers' conditions; the "
                    "'bound' column is each law's own settling bound, unproved where its hypotheses do not "
                    "cover the plant.")
    print_written(document.get("files", []), console)


def _gains(values):
    """Per-joint gains as a short string."""
    return "(" + ", ".join(f"{v:.3g}" for v in values) + ")"


def compare_command(
    scenario_name: str = typer.Argument(..., metavar="SCENARIO|FILE",
                                        help="A bundled scenario (see `pptnc scenarios`) or a TOML file."),
    controllers: str = typer.Option("all", "--controllers",
                                    help="Comma-separated comparators: pid, arbfnn, afbtc, dafc, sopsmc, sfsmc."),
    out: Path = typer.Option(None, "--out", help="Output directory (default pptnc-runs/compare/<scenario>)."),
    as_json: bool = typer.Option(False, "--json", help="Print the JSON contract instead of the table."),
    tol: float = typer.Option(0.01, "--tol", parser=angle("--tol"), metavar="ANGLE", help="Tolerance on |e| (rad; or 0.5deg, 2mrad) for settling and recovery."),
    dt: float = typer.Option(None, "--dt", parser=seconds("--dt"), metavar="TIME", help="Step / control period in s (or 5ms) (overrides [simulation] dt)."),
    duration: float = typer.Option(None, "--duration", parser=seconds("--duration"), metavar="TIME", help="Simulated time in s (or 500ms)."),
    mode: str = typer.Option(None, "--mode", help="continuous | digital (overrides [simulation] mode)."),
    figures: bool = typer.Option(True, "--figures/--no-figures", help="Write the figures (PDF and PNG)."),
    eta_update: str = typer.Option(None, "--eta-update",
                                   help="Digital scheme of PPTNC's eta: held | implicit | explicit."),
    sigma_update: str = typer.Option(None, "--sigma-update",
                                     help="Digital scheme of PPTNC's sigma_hat (default: the eta scheme)."),
):
    """Compare the PPTNC law with PID, ARBFNN, AFBTC, DAFC, SOPSMC and SFSMC on one scenario.

    Exit code 0 when every run completes or diverges (a divergence is
    reported in its row), 2 for bad input (an unknown controller name names
    the nearest valid one).

    Parameters
    ----------
    scenario_name, controllers, out, as_json, tol, dt, duration, mode, figures, eta_update, sigma_update
        The command-line arguments and options (see ``pptnc compare --help``).
    """
    from pptnc_proof.analysis.compare import comparison_json, resolve_controller_names, run_comparison
    from pptnc_proof.cli.common import StageProgress
    from pptnc_proof.cli.common import run_name
    from pptnc_proof.errors import InputError
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.output import RunOutputs, output_dir, safe_stem

    if not (math.isfinite(tol) and tol > 0):
        raise InputError(f"--tol must be a finite number > 0, got {tol!r}", code="out-of-range")
    names = resolve_controller_names(controllers)
    from pptnc_proof.cli.common import scheme_overrides

    scenario = resolve_scenario(scenario_name).with_simulation(dt=dt, duration=duration, mode=mode,
                                                               **scheme_overrides(eta_update, sigma_update))
    out_dir = output_dir(out, "compare", safe_stem(scenario.name))
    stages = dict.fromkeys(["pptnc", *names], 1.0)  # one simulation each, about the same time
    stages["writing tables and figures"] = 4.0 if figures else 0.1  # the figures: about 4 simulations
    with StageProgress(f"compare {scenario.name}", stages=stages) as progress:
        comparison = run_comparison(scenario, names, tol=tol, progress=progress)
        document = comparison_json(comparison)
        arm = resolve(scenario).arm
        document["arm_warnings"] = list(getattr(arm, "warnings", ()))
        progress("writing tables and figures")
        with RunOutputs(out_dir, run_name(scenario), "compare") as run:
            document["files"] = write_outputs(comparison, document, arm, run, figures)
    if as_json:
        typer.echo(json.dumps(document))
    else:
        _print_table(comparison, document)


def register(app):
    """Add ``pptnc compare`` to the CLI.

    Parameters
    ----------
    app : typer.Typer
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "compare", compare_command, {
        0: "every run completed or diverged (a divergence is reported in its row)",
        2: "bad input (an unknown controller name names the nearest valid one) or an output directory that "
           "cannot be written", 130: "interrupted (the previous comparison's files are kept)"})
