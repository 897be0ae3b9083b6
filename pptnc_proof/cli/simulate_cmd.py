"""``pptnc simulate``: run a scenario, write the record, the main signals and the figures.

Writes into ``--out`` (default ``pptnc-runs/<scenario>``): ``<scenario>.npz``
(every recorded signal and the run's metadata), ``<scenario>.csv`` (t and,
per joint, q, q_d, e1, tau, tau_sat, sigma_hat, eta) and the figures of
:mod:`pptnc_proof.presentation.figures` as PDF and PNG. Prints a table of per-joint
metrics (:mod:`pptnc_proof.dynamics.metrics`), or the JSON contract with ``--json``.
A diverging run writes its partial record and exits 3 with one line naming
the time and the joint.
"""

import json
import re
import time
from pathlib import Path

import typer

__all__ = ["register", "simulate_command", "summary", "warnings_for", "csv_table", "DEFAULT_OUT"]

#: Parent directory of the default output directory.
DEFAULT_OUT = Path("pptnc-runs")
_CSV_SIGNALS = ("q", "q_d", "e1", "tau", "tau_sat", "sigma_hat", "eta")


def summary(scenario, record, joint_metrics, ee_errors, files, tol, arm_warnings=()):
    """The ``--json`` document of a run (``arm_warnings``: the arm's own findings, e.g. missing armature).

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
    arm_warnings : sequence of str, optional

    Returns
    -------
    dict
    """
    out = {
        "scenario": scenario.name, "dt": record.dt, "duration": record.duration, "Tc": record.Tc,
        "mode": record.mode, "substeps": record.substeps, "tol": tol,
        "joints": joint_metrics,
        "warnings": warnings_for(scenario, record, joint_metrics, tol),
        "arm_warnings": list(arm_warnings),
        "files": files,
    }
    if ee_errors is not None:
        out["end_effector"] = {"after": ee_errors["after"],
                               "max_position_error": ee_errors["max_position_error"],
                               "max_attitude_error_deg": ee_errors["max_attitude_error_deg"]}
    return out


def warnings_for(scenario, record, joint_metrics, tol):
    """Plain statements of what fails in a run (saturation, no tracking after T_c).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    record : pptnc_proof.dynamics.simulate.SimulationRecord
    joint_metrics : list of dict
    tol : float

    Returns
    -------
    list of str
    """
    messages = []
    for i, m in enumerate(joint_metrics):
        if m["saturated_fraction"] >= 0.5:
            messages.append(f"joint {i + 1} is saturated {100 * m['saturated_fraction']:.0f}% of the run "
                            f"(|tau| >= tau_max = {record.tau_max[i]:g} N m)")
        error = m["max_abs_error_after_Tc"]
        if error is not None and error > 10 * tol:
            messages.append(f"joint {i + 1} does not track: max |e1| after T_c = {error:.3g} rad "
                            f"(> 10 x tol = {10 * tol:g} rad)")
    if messages:
        s = _loop_gain_factor(scenario)
        if s is not None:
            k1 = max(scenario.controller.k1)
            messages.append(f"the loop gain s*k1 = {s * k1:.4g} (s = gamma/Tc = {s:.4g}) of the reconstructed "
                            f"law (27) [recon] is far beyond what dt = {record.dt:g} s and tau_max allow; "
                            "gains with the same alpha, beta, gamma exist (see paper-2dof-tuned)")
    return messages


def _loop_gain_factor(scenario):
    """``s = γ/T_c`` of the scenario, or None when γ is undefined."""
    from pptnc_proof.errors import PPTNCError
    from pptnc_proof.theory.theorem import theorem_constants

    try:
        return theorem_constants(scenario.controller).s
    except PPTNCError:
        return None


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


def _stem(name):
    """A file-name-safe version of a scenario name."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name) or "run"


def _write_record(record, out_dir, stem):
    """Write the ``.npz`` record and the CSV; return their paths."""
    import numpy as np

    out_dir.mkdir(parents=True, exist_ok=True)
    npz, csv = out_dir / f"{stem}.npz", out_dir / f"{stem}.csv"
    np.savez_compressed(npz, **record.arrays())
    header, rows = csv_table(record)
    np.savetxt(csv, rows, delimiter=",", header=",".join(header), comments="", fmt="%.10g")
    return [str(npz), str(csv)]


def _write_figures(figures, out_dir, stem):
    """Save every figure as PDF and PNG; return the paths."""
    import matplotlib

    matplotlib.use("Agg")
    paths = []
    for name, figure in figures.items():
        for suffix in ("pdf", "png"):
            path = out_dir / f"{stem}_{name}.{suffix}"
            figure.savefig(path, dpi=150)
            paths.append(str(path))
    return paths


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
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    console = Console()
    table = Table(title=f"{result['scenario']}: {result['mode']}, dt = {result['dt']:g} s, "
                        f"duration {result['duration']:g} s, T_c = {result['Tc']:g} s, tol = {result['tol']:g} rad")
    for col in ("joint", "max|e1| t>=Tc", "rms e1 t>=Tc", "settling", "saturated", "max|tau| cmd",
                "max|tau| applied", "IAE"):
        table.add_column(col, justify="right")

    def fmt(value, spec=".3g"):
        return "never" if value is None else format(value, spec)

    for i, m in enumerate(result["joints"]):
        table.add_row(str(i + 1), fmt(m["max_abs_error_after_Tc"]), fmt(m["rms_error_after_Tc"]),
                      fmt(m["settling_time"], ".3f"), f"{100 * m['saturated_fraction']:.1f}%",
                      fmt(m["max_abs_torque"]), fmt(m["max_abs_applied_torque"]), fmt(m["iae"]))
    console.print(table)
    ee = result.get("end_effector")
    if ee is not None and ee["max_position_error"] is not None:
        console.print(f"end effector, t >= {ee['after']:g} s: max |position error| (x, y, z) = "
                      + ", ".join(f"{v:.4g}" for v in ee["max_position_error"]) + " m; max |attitude error| "
                      "(roll, pitch, yaw) = " + ", ".join(f"{v:.3g}" for v in ee["max_attitude_error_deg"])
                      + " deg")
    for message in result.get("arm_warnings", ()):
        console.print(f"[bold yellow]arm:[/bold yellow] {escape(message)}")
    for message in result["warnings"]:
        console.print(f"[bold red]FAILS:[/bold red] {escape(message)}")
    console.print(f"wrote {len(result['files'])} files to {Path(result['files'][0]).parent}")


def simulate_command(
    scenario_name: str = typer.Argument(..., metavar="SCENARIO|FILE",
                                        help="A bundled scenario (see `pptnc scenarios`) or a TOML file."),
    out: Path = typer.Option(None, "--out", help="Output directory (default pptnc-runs/<scenario>)."),
    dt: float = typer.Option(None, "--dt", help="Step / control period in s (overrides [simulation] dt)."),
    duration: float = typer.Option(None, "--duration", help="Simulated time in s."),
    mode: str = typer.Option(None, "--mode", help="continuous | digital (overrides [simulation] mode)."),
    tol: float = typer.Option(0.01, "--tol", help="Settling tolerance on |e1| in rad."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress bar."),
    as_json: bool = typer.Option(False, "--json", help="Print the results as JSON (implies --quiet)."),
):
    """Simulate a scenario: write the record (.npz, .csv) and figures, print per-joint metrics.

    Exit code 0 when the run completes (its warnings say what fails), 2 for
    bad input, 3 when the simulation diverges (the partial record is written).
    """
    from pptnc_proof.errors import DivergenceError, InputError
    from pptnc_proof.presentation.figures import simulation_figures
    from pptnc_proof.dynamics.metrics import end_effector_errors, metrics
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.dynamics.simulate import build_plant, simulate

    if not (tol > 0):
        raise InputError(f"--tol must be > 0, got {tol}", code="out-of-range")
    scenario = resolve_scenario(scenario_name).with_simulation(dt=dt, duration=duration, mode=mode)
    arm, events = build_plant(scenario)
    stem = _stem(scenario.name)
    out_dir = Path(out) if out is not None else DEFAULT_OUT / stem
    progress = None if (quiet or as_json) else _LazyProgress(f"simulating {scenario.name}")
    try:
        record = simulate(scenario, progress=progress)
    except DivergenceError as error:
        files = _write_record(error.partial, out_dir, stem)
        raise DivergenceError(f"{error.message}; partial record in {files[0]}", error.time, error.joint,
                              error.partial) from None
    finally:
        if progress is not None:
            progress.close()
    joint_metrics = metrics(record, tol)
    ee_errors = end_effector_errors(record, arm) if arm.n > 2 else None
    files = _write_record(record, out_dir, stem)
    files += _write_figures(simulation_figures(record, arm, events, ee_errors), out_dir, stem)
    result = summary(scenario, record, joint_metrics, ee_errors, files, tol, getattr(arm, "warnings", ()))
    if as_json:
        typer.echo(json.dumps(result))
    else:
        _print_table(result)


def register(app):
    """Add the ``simulate`` command to the ``pptnc`` Typer app.

    Parameters
    ----------
    app : typer.Typer
        The root application.
    """
    app.command("simulate")(simulate_command)
