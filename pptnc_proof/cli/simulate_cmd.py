"""``pptnc simulate``: run a scenario, write the record, the main signals and the figures.

Writes into ``--out`` (default ``pptnc-runs/simulate/<scenario>``), under
the run name ``<scenario>-<mode>`` (:func:`run_name`, so a continuous and a
digital run never overwrite each other): ``<run>.npz`` (every recorded
signal and the run's metadata), ``<run>.csv`` (t and, per joint, q, q_d, e1,
tau, tau_sat, sigma_hat, eta), the figures of
:mod:`pptnc_proof.presentation.figures` as PDF and PNG, and
``<run>.manifest.json``. The files are renamed into place as a set
(:class:`pptnc_proof.output.RunOutputs`): an interrupted run leaves the
previous run's files as they were. Prints a table of per-joint
metrics (:mod:`pptnc_proof.dynamics.metrics`), or the JSON contract with ``--json``.
A diverging run writes its partial record and exits 3 with one line naming
the time and the joint; a run that completes but FAILS (a joint saturated
half the run or more, or not tracking after T_c) exits 1, so a script
checking ``$?`` does not take a failed design as fine.
"""

import json
import time
from pathlib import Path

import typer

from pptnc_proof.cli.common import angle, run_name, scheme_overrides, seconds

__all__ = ["register", "simulate_command", "summary", "csv_table"]

_CSV_SIGNALS = ("q", "q_d", "e1", "tau", "tau_sat", "sigma_hat", "eta")


def summary(scenario, record, joint_metrics, ee_errors, files, tol, arm=None):
    """The ``--json`` document of a run (with the arm's own findings, e.g. missing armature).

    What FAILS and whose outcome the run is are decided in :mod:`pptnc_proof.analysis.run_verdict`.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    joint_metrics : list of dict
        From :func:`pptnc_proof.dynamics.metrics.metrics`.
    ee_errors : dict or None
        From :func:`pptnc_proof.dynamics.metrics.end_effector_errors`.
    files : list of str
    tol : float
    arm : pptnc_proof.dynamics.arms.Arm, optional
        The simulated arm: its input-gain bound enters the loop-gain hint, its ``warnings`` the document.

    Returns
    -------
    dict
    """
    from pptnc_proof.analysis.run_verdict import attribution, run_failures
    from pptnc_proof.input.reference import reference_notes, sanity_notes

    warnings = run_failures(scenario, record, joint_metrics, tol, arm)
    out = {
        "scenario": scenario.name, "dt": record.dt, "duration": record.duration, "Tc": record.Tc,
        "mode": record.mode, "substeps": record.substeps, "tol": tol,
        "system": record.system, "eta_update": record.eta_update, "sigma_update": record.sigma_update,
        "joints": joint_metrics,
        "warnings": warnings,
        "notes": list(reference_notes(scenario)),
        "input_warnings": list(sanity_notes(scenario)),
        "arm_warnings": list(getattr(arm, "warnings", ())),
        "attribution": attribution(record, joint_metrics, tol),
        "files": files,
    }
    if ee_errors is not None:
        out["end_effector"] = {"after": ee_errors["after"],
                               "max_position_error": ee_errors["max_position_error"],
                               "max_attitude_error_deg": ee_errors["max_attitude_error_deg"]}
    return out


def _say(message):
    """Progress of ``--reference`` on stderr."""
    typer.echo(f"reference: {message}", err=True)


def csv_table(record, b=0):
    """The main signals as a header and rows (t, then q, q_d, e1, tau, tau_sat, sigma_hat, eta per joint).

    Parameters
    ----------
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    b : int, optional
        Batch member.

    Returns
    -------
    header : list of str
    rows : numpy.ndarray
        ``(T, 1 + 7n)``.
    """
    import numpy as np

    header, columns = ["t"], [record.t]
    for i in range(record.n):
        for key in _CSV_SIGNALS:
            header.append(f"{key}_{i + 1}")
            columns.append(getattr(record, key)[:, b, i])
    return header, np.column_stack(columns)


def _stage_record(run, record, name):
    """Stage the ``.npz`` record and the CSV of ``record`` in ``run`` (a RunOutputs)."""
    import numpy as np

    from pptnc_proof.output import npz_writer

    run.add(f"{name}.npz", npz_writer(record.arrays()))
    header, rows = csv_table(record)
    run.add(f"{name}.csv", lambda handle: np.savetxt(handle, rows, delimiter=",", header=",".join(header),
                                                      comments="", fmt="%.10g"))


def _stage_figures(run, figures, name):
    """Stage every figure as PDF and PNG in ``run``."""
    from pptnc_proof.output import figure_writer, safe_stem

    for kind, figure in figures.items():
        for suffix in ("pdf", "png"):
            run.add(f"{name}_{safe_stem(kind)}.{suffix}", figure_writer(figure, suffix, dpi=150))


class _LazyProgress:
    """A rich progress bar on stderr that appears only once a run has taken more than a second."""

    def __init__(self, label):
        self.label, self.start, self.bar, self.task = label, time.monotonic(), None, None

    def __call__(self, k, steps):
        """Progress callback of :func:`pptnc_proof.dynamics.simulate.simulate`."""
        if self.bar is None:
            if time.monotonic() - self.start < 1.0:
                return
            from rich.console import Console
            from rich.progress import Progress

            self.bar = Progress(console=Console(stderr=True), transient=True)
            self.bar.start()
            self.task = self.bar.add_task(self.label, total=steps)
        self.bar.update(self.task, completed=k)

    def close(self):
        """Remove the bar."""
        if self.bar is not None:
            self.bar.stop()


def _print_table(result):
    """Human-readable output: a metrics table, warnings and files."""
    from rich.markup import escape
    from rich.table import Table

    from pptnc_proof.cli.common import make_console, print_paragraph, print_table, print_written

    console = make_console()
    table = Table(title=escape(f"{result['scenario']}: {result['system']}, "
                               f"duration {result['duration']:g} s, T_c = {result['Tc']:g} s, "
                               f"tol = {result['tol']:g} rad"))
    for col in ("joint", "max|e1| t>=Tc", "rms e1 t>=Tc", "settling", "saturated", "max|tau| cmd",
                "max|tau| applied", "IAE"):
        table.add_column(col, justify="right")

    def fmt(value, spec=".3g"):
        return "never" if value is None else format(value, spec)

    for i, m in enumerate(result["joints"]):
        table.add_row(str(i + 1), fmt(m["max_abs_error_after_Tc"]), fmt(m["rms_error_after_Tc"]),
                      fmt(m["settling_time"], ".3f"), f"{100 * m['saturated_fraction']:.1f}%",
                      fmt(m["max_abs_torque"]), fmt(m["max_abs_applied_torque"]), fmt(m["iae"]))
    print_table(console, table)
    ee = result.get("end_effector")
    if ee is not None and ee["max_position_error"] is not None:
        print_paragraph(console, f"end effector, t >= {ee['after']:g} s: max |position error| (x, y, z) = "
                        + ", ".join(f"{v:.4g}" for v in ee["max_position_error"]) + " m; max |attitude error| "
                        "(roll, pitch, yaw) = " + ", ".join(f"{v:.3g}" for v in ee["max_attitude_error_deg"])
                        + " deg", hanging=2)
    for message in result.get("arm_warnings", ()):
        print_paragraph(console, f"[bold yellow]arm:[/bold yellow] {escape(message)}", hanging=2, markup=True)
    for message in result["warnings"]:
        print_paragraph(console, f"[bold red]FAILS:[/bold red] {escape(message)}", hanging=2, markup=True)
    for note in result.get("notes", []):
        print_paragraph(console, f"note: {note}", hanging=2)
    for warning in result.get("input_warnings", []):
        print_paragraph(console, f"[bold yellow]warning:[/bold yellow] {escape(warning)}", hanging=2, markup=True)
    print_paragraph(console, result["attribution"])
    generated = result.get("controller")
    if generated is not None:
        for member in generated["monitor"]:
            raised = ", ".join(f"{name} (first at t = {member['first_time'][name]:g} s)" for name in member["latched"])
            print_paragraph(console, f"generated C controller ({generated['library']}): monitor flags "
                            + (raised if raised else "none"))
    reference = result.get("reference")
    if reference is not None:
        print_paragraph(console, reference["statement"])
    print_written(result["files"], console)


def simulate_command(
    scenario_name: str = typer.Argument(..., metavar="SCENARIO|FILE",
                                        help="A bundled scenario (see `pptnc scenarios`) or a TOML file."),
    out: Path = typer.Option(None, "--out", help="Output directory (default pptnc-runs/simulate/<scenario>)."),
    dt: float = typer.Option(None, "--dt", parser=seconds("--dt"), metavar="TIME", help="Step / control period in s (or 5ms) (overrides [simulation] dt)."),
    duration: float = typer.Option(None, "--duration", parser=seconds("--duration"), metavar="TIME", help="Simulated time in s (or 500ms)."),
    mode: str = typer.Option(None, "--mode", help="continuous | digital (overrides [simulation] mode)."),
    tol: float = typer.Option(0.01, "--tol", parser=angle("--tol"), metavar="ANGLE", help="Settling tolerance on |e1| in rad (or with a unit: 0.5deg, 2mrad)."),
    eta_update: str = typer.Option(None, "--eta-update",
                                   help="Digital scheme of eta: held | implicit | explicit (overrides the file)."),
    sigma_update: str = typer.Option(None, "--sigma-update",
                                     help="Digital scheme of sigma_hat (default: the eta scheme)."),
    reference: bool = typer.Option(False, "--reference",
                                   help="Also run the law's converged reference from the same start and say "
                                        "which system a failure belongs to."),
    reference_budget: float = typer.Option(300.0, "--reference-budget",
                                           help="Wall-time budget of --reference in s."),
    controller: str = typer.Option("python", "--controller",
                                   help="python | c: the Python implementation, or the generated C code "
                                        "(`pptnc codegen`) compiled with cc and run in the loop."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress bar."),
    as_json: bool = typer.Option(False, "--json", help="Print the results as JSON (implies --quiet)."),
    figures: bool = typer.Option(True, "--figures/--no-figures", help="Write the figures (PDF and PNG)."),
):
    """Simulate a scenario: write the record (.npz, .csv) and figures, print per-joint metrics.

    The output names the system it is about: the law (continuous, at the
    step used) or the implementation (control period and update scheme).
    With ``--reference`` the same start is also run on the law's converged
    reference (RK4, step halved until two resolutions agree), which says
    whether a failure belongs to the implementation or to the law. The files
    are named after the scenario and the mode (a continuous run never
    overwrites a digital one) and renamed into place as one set.
    """
    from pptnc_proof.errors import DivergenceError, InputError
    from pptnc_proof.presentation.figures import simulation_figures
    from pptnc_proof.dynamics.metrics import end_effector_errors, metrics
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.dynamics.simulate import simulate
    from pptnc_proof.output import RunOutputs, output_dir, safe_stem

    if not (tol > 0):
        raise InputError(f"--tol must be > 0, got {tol}", code="out-of-range")
    scenario = resolve_scenario(scenario_name).with_simulation(dt=dt, duration=duration, mode=mode,
                                                               **scheme_overrides(eta_update, sigma_update))
    plant = resolve(scenario)
    arm, events = plant.arm, plant.events
    from pptnc_proof.cli.common import controller_option

    law = controller_option(controller, scenario, tol)
    out_dir = output_dir(out, "simulate", safe_stem(scenario.name))
    name = run_name(scenario) + ("-c" if law is not None else "")
    progress = None if (quiet or as_json) else _LazyProgress(f"simulating {scenario.name}")
    with RunOutputs(out_dir, name, "simulate") as run:
        try:
            record = simulate(plant, controller=law, progress=progress)
        except DivergenceError as error:
            _stage_record(run, error.partial, name)
            files = run.commit()
            raise DivergenceError(f"{error.message}; partial record in {files[0]}", error.time, error.joint,
                                  error.partial) from None
        finally:
            if progress is not None:
                progress.close()
        joint_metrics = metrics(record, tol)
        ee_errors = end_effector_errors(record, arm) if arm.n > 2 else None
        _stage_record(run, record, name)
        if figures:
            _stage_figures(run, simulation_figures(record, arm, events, ee_errors), name)
        files = run.commit()
    result = summary(scenario, record, joint_metrics, ee_errors, files, tol, arm)
    if law is not None:
        result["controller"] = {"kind": "c", "library": str(law.library), "monitor": law.monitor()}
    if reference:
        from pptnc_proof.analysis.run_verdict import reference_verdict

        result["reference"] = reference_verdict(plant, record, joint_metrics, tol, reference_budget,
                                                progress=None if (quiet or as_json) else _say)
    if as_json:
        typer.echo(json.dumps(result))
    else:
        _print_table(result)
    if result["warnings"]:
        raise typer.Exit(1)


def register(app):
    """Add the ``simulate`` command to the ``pptnc`` Typer app.

    Parameters
    ----------
    app : typer.Typer
        The root application.
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "simulate", simulate_command, {
        0: "the run completed and nothing fails",
        1: "the run completed and its own verdict FAILS (saturation or no tracking after T_c, as printed)",
        2: "bad input or an output directory that cannot be written",
        3: "the simulation diverged (the partial record is written)",
        130: "interrupted (the previous run's files are kept)"})
