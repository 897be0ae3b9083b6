"""``pptnc fidelity``: the law against its digital implementations, on the scenario's ``[initial]`` box.

Runs :func:`pptnc_proof.analysis.fidelity.fidelity_study`: the nominal start
and ``--samples`` draws from the ``[initial]`` box under the law's converged
reference (RK4, step halved until two resolutions agree on every reported
metric) and under each digital update scheme at the scenario's control
period, then the control-period study. Prints which system settles from
how many starts and the worst error after T_c of each, and which schemes
agree with the law; writes ``fidelity.json`` into the output directory.
"""

import json
import math
from pathlib import Path

import typer

from pptnc_proof.cli.common import angle, seconds

__all__ = ["register", "fidelity_command", "parse_periods", "summary_lines", "DEFAULT_MAX_SECONDS"]

#: Default wall-time budget of the law's converged reference (s); ``--max-seconds 0`` lifts it.
DEFAULT_MAX_SECONDS = 600.0


def parse_periods(text):
    """``--periods 5,2,1,0.5`` (milliseconds) as seconds; ``""`` or ``none`` for no period study.

    Parameters
    ----------
    text : str

    Returns
    -------
    tuple of float

    Raises
    ------
    InputError
        A value that is not a positive number.
    """
    from pptnc_proof.errors import InputError

    if text.strip().lower() in ("", "none"):
        return ()
    out = []
    for part in text.split(","):
        try:
            value = float(part)
        except ValueError:
            raise InputError(f"--periods: {part.strip()!r} is not a number of milliseconds", code="wrong-type") \
                from None
        if not (math.isfinite(value) and value > 0):
            raise InputError(f"--periods: {value!r} ms must be a finite number > 0", code="out-of-range")
        out.append(value * 1e-3)
    return tuple(out)


def _error(value):
    """A worst error in rad, or ``"a start diverged"`` for None (no finite worst error)."""
    return "a start diverged" if value is None else f"{value:.3g} rad"


def summary_lines(data):
    """The human-readable account of a study's JSON.

    Parameters
    ----------
    data : dict
        :meth:`pptnc_proof.analysis.fidelity.FidelityStudy.to_json`.

    Returns
    -------
    list of str
    """
    ref = data["reference"]
    out = ref["outcome"]
    lines = [f"{data['scenario']}: {data['samples']} starts (the nominal one, then draws from the [initial] box), "
             f"tol = {data['tol']:g} rad",
             f"  {ref['system']}: {out['settling']}/{out['samples']} settle by T_c, worst error after T_c "
             f"{_error(out['worst_error_after_Tc'])}; {ref['converged']}/{ref['samples']} starts converged "
             f"({ref['reason']}, {ref['seconds']:.0f} s)"]
    for run in data["schemes"]:
        failures = run["discretization_failures"]
        ratio = run.get("error_ratio_to_reference")
        lines.append(f"  {run['system']}: {run['settling']}/{run['samples']} settle, worst "
                     f"{_error(run['worst_error_after_Tc'])}, {run['diverged']} diverged; agrees with the "
                     f"law on {run['agrees_with_reference']}/{run['samples']}"
                     + (f" (error up to {ratio:.3g}x the law's)" if ratio is not None else "")
                     + (f"; fails on {len(failures)} starts where the law settles" if failures else ""))
    if data["periods"]:
        lines.append("  control-period study (starts settling / worst error after T_c):")
        for run in data["periods"]:
            lines.append(f"    {run['period'] * 1e3:g} ms, {run['scheme']}: {run['settling']}/{run['samples']}, "
                         f"{_error(run['worst_error_after_Tc'])}")
    agreeing = data["agreeing_schemes"]
    lines.append("  schemes that agree with the law on every start at the scenario's period (same settling "
                 "verdict, no divergence the law does not have, errors within tol): "
                 + (", ".join(agreeing) if agreeing else "none"))
    lines.append(f"  the scenario's scheme: {data['default_scheme']}")
    return lines


def fidelity_command(
    scenario_name: str = typer.Argument(..., metavar="SCENARIO|FILE",
                                        help="A bundled scenario (see `pptnc scenarios`) or a TOML file."),
    samples: int = typer.Option(20, "--samples", help="Draws from the [initial] box (besides the nominal start)."),
    seed: int = typer.Option(0, "--seed", help="Seed of the draw (an integer >= 0)."),
    tol: float = typer.Option(0.01, "--tol", parser=angle("--tol"), metavar="ANGLE", help="Settling tolerance on |e1| in rad (or with a unit: 0.5deg, 2mrad)."),
    schemes: str = typer.Option("held,implicit,explicit", "--schemes",
                                help="Digital schemes of eta (and sigma_hat) to compare, comma-separated."),
    periods: str = typer.Option("5,2,1,0.5", "--periods",
                                help="Control periods of the period study in ms ('none': no study)."),
    duration: float = typer.Option(None, "--duration", parser=seconds("--duration"), metavar="TIME", help="Simulated time in s (or 500ms) (at least T_c)."),
    h_min: float = typer.Option(None, "--h-min", help="Smallest RK4 step of the reference in s "
                                "(default control period / 128)."),
    max_seconds: float = typer.Option(DEFAULT_MAX_SECONDS, "--max-seconds",
                                      help="Wall-time budget of the reference in s (0: no limit); starts whose "
                                           "reference has not converged within it are reported as not "
                                           "converged."),
    out: Path = typer.Option(None, "--out", help="Output directory (default pptnc-runs/fidelity/<scenario>)."),
    as_json: bool = typer.Option(False, "--json", help="Print the study as JSON."),
):
    """The law against its digital implementations on the scenario's [initial] box.

    The law is the continuous closed loop, integrated by RK4 at a step the
    toolkit halves until two resolutions agree on every start (settling by
    T_c, error after T_c, settling time, saturated fraction); a start where
    they never agree is reported as not converged. Each digital scheme runs at
    the scenario's control period and at each period of --periods. A scheme
    that fails where the law settles has a discretization failure, not a
    counterexample to Theorem 1.

    Parameters
    ----------
    scenario_name, samples, seed, tol, schemes, periods, duration, h_min, max_seconds, out, as_json
        The command-line arguments and options (see ``pptnc fidelity --help``).
    """
    from pptnc_proof.analysis.fidelity import fidelity_study
    from pptnc_proof.cli.common import StageProgress, check_seed, make_console, print_lines, print_written
    from pptnc_proof.errors import InputError
    from pptnc_proof.input.params import UPDATE_SCHEMES
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.output import RunOutputs, output_dir, safe_stem

    check_seed(seed)
    if isinstance(samples, bool) or samples < 0:
        raise InputError(f"--samples must be >= 0, got {samples}", code="out-of-range")
    if not (math.isfinite(tol) and tol > 0):
        raise InputError(f"--tol must be a finite number > 0, got {tol!r}", code="out-of-range")
    names = tuple(name.strip() for name in schemes.split(",") if name.strip())
    unknown = [name for name in names if name not in UPDATE_SCHEMES]
    if unknown or not names:
        raise InputError(f"--schemes: {', '.join(unknown) or 'nothing'} given; choose from "
                         f"{', '.join(UPDATE_SCHEMES)}", code="out-of-range")
    scenario = resolve_scenario(scenario_name).with_simulation(duration=duration)
    out_dir = output_dir(out, "fidelity", safe_stem(scenario.name))
    if not (math.isfinite(max_seconds) and max_seconds >= 0):
        raise InputError(f"--max-seconds must be a finite number >= 0, got {max_seconds!r}", code="out-of-range")
    budget = max_seconds or None
    estimate = f"the reference stops after {budget:g} s" if budget else "the reference has no time limit"
    with StageProgress(f"fidelity {scenario.name}", estimate=estimate) as progress:  # stderr only, also with --json
        study = fidelity_study(scenario, samples=samples, seed=seed, tol=tol, schemes=names,
                               periods=parse_periods(periods), h_min=h_min, max_seconds=budget,
                               progress=progress)
        data = study.to_json()
        with RunOutputs(out_dir, "fidelity", "fidelity") as run:
            run.add_text("fidelity.json", json.dumps(data, indent=1))
            files = run.commit()
    if as_json:
        typer.echo(json.dumps(dict(data, files=files)))
        return
    console = make_console()
    print_lines(console, summary_lines(data))
    print_written(files, console)


def register(app):
    """Add ``fidelity`` to the ``pptnc`` app.

    Parameters
    ----------
    app : typer.Typer
        The root application.
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "fidelity", fidelity_command, {
        0: "the study ran (its text says which systems settle)",
        2: "bad input or an output directory that cannot be written",
        130: "interrupted"})
