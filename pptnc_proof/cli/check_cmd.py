"""``pptnc check FILE|SCENARIO``: the verdict ladder of a parameter file.

Runs :func:`pptnc_proof.analysis.checker.check` (Sai, Xu & Zhang 2023,
Theorem 1, Remark 4, the finding under (62)) and prints the ladder — the
hypotheses, the proof's coverage of the plant, the practical checks, the
empirical falsification — with the evidence behind each level, then every
finding, or the JSON contract with ``--json``::

    {"passed": bool, "exit_code": 0|1, "failing_levels": [...], "levels_run": [...],
     "summary": str,
     "ladder": {"hypotheses"|"coverage"|"practical"|"empirical":
                {"status", "ran", "fails", "words", "evidence", "reasons", "details"}},
     "constants": {"alpha", "beta", "gamma", "m_p", "m_q", "gamma_required",
                   "guaranteed_settling_time", ...},
     "violations": [{"code", "parameter", "message", "suggestion", "severity", "level"}],
     "warnings": [...], "settings": {"tol", "samples", "seed", "dt", ...},
     "counterexample_files": [...], "input_notes": [...], "input_warnings": [...]}

``input_warnings`` (printed as ``warning:``) names legal values that are
likely mistakes: an initial box, start or reference beyond a full turn
(degrees written where radians are meant).

The empirical level is on by default (about 2 s for a two-joint arm);
``--no-simulate`` skips it and the verdict then says "not simulated". Its
counterexamples are written as replayable TOML files into ``--out`` (default
``pptnc-runs/check/<scenario>/``). ``--suggest`` adds the nearest parameter
set (:mod:`pptnc_proof.analysis.suggest`), run through the whole ladder before
it is printed (key ``"suggest"`` in JSON).

Exit codes: 0 every level that ran holds; 1 a level fails (hypotheses,
practical, empirical; coverage too with ``--strict``); 2 the file could not
be read or validated, the arm cannot be built, or ``s = γ/T_c`` is out of range.
"""

import json
from pathlib import Path

import typer

from pptnc_proof.cli.common import angle, seconds

__all__ = ["register", "check_command", "render_table", "write_counterexamples"]

_STYLE = {"violation": "red", "gap": "magenta", "warning": "yellow", "info": "cyan"}
_LEVEL_STYLE = {True: "red", False: "green"}
_SHOWN = ("alpha", "beta", "gamma", "s", "m_p", "m_q", "gamma_required", "guaranteed_settling_time", "Tc",
          "Lambda1", "Lambda2", "residual_bound_e1")
_LABELS = {"guaranteed_settling_time": "Theorem 1's settling bound (s)"}
_COVERED_LABELS = {"guaranteed_settling_time": "guaranteed settling time (s)"}


def _number(value):
    """A constant for the table (never inf or nan)."""
    from pptnc_proof.analysis.checker import number_text

    if value is None:
        return "—"
    if isinstance(value, float):
        return number_text(value, ".6g")
    return str(value)


def render_table(report, console):
    """Print a :class:`~pptnc_proof.analysis.checker.CheckReport` with rich: the ladder, constants, findings.

    Parameters
    ----------
    report : pptnc_proof.analysis.checker.CheckReport
    console : rich.console.Console
    """
    from rich.markup import escape
    from rich.table import Table

    from pptnc_proof.cli.common import print_paragraph, print_table

    ladder = Table(title="Verdict ladder (each level with the evidence behind it)", show_lines=True, expand=True)
    ladder.add_column("level", ratio=1)
    ladder.add_column("status", ratio=1)
    ladder.add_column("verdict and evidence", overflow="fold", ratio=5)
    for level in report.levels:
        style = "dim" if not level.ran else ("red" if level.fails else
                                             ("magenta" if level.status == "not covered" else "green"))
        text = escape(level.words) + (f"\n[dim]{escape(level.evidence)}[/dim]" if level.evidence else "")
        ladder.add_row(level.name, f"[{style}]{escape(level.status)}[/{style}]", text)
    print_table(console, ladder)
    covered = report.level("coverage").status == "covered"  # Theorem 1's constants (Theorem 1′'s below)
    consts = Table(title=escape("Theorem 1 constants ([recon]: (28), (62) and Δ̄ are reconstructions; "
                               "see docs/reconstruction.md)" + ("" if covered else
                                                                "; bounds unproved for this plant: the proof does not "
                                                                "cover this plant")))
    consts.add_column("constant")
    consts.add_column("value", justify="right")
    for key in _SHOWN:
        if key in report.constants:
            label = (_COVERED_LABELS if covered else _LABELS).get(key, key)
            consts.add_row(label, _number(report.constants[key]))
    t1p = report.constants.get("theorem_1p")
    if t1p:
        by_1p = report.level("coverage").status == "covered by Theorem 1′"
        settling = "guaranteed settling time, Theorem 1′ (s)" if by_1p else "Theorem 1′'s settling bound (s)"
        for label, key in (("beta' (Theorem 1′)", "beta"), (settling, "guaranteed_settling_time"),
                           ("D_bar = max tau_max (1 - b_lo)+ (N m)", "input_gain_deficit"),
                           ("eta_bar (Theorem 1′)", "eta_bar"), ("Lambda2' (Theorem 1′)", "Lambda2"),
                           ("residual |e1| bound, Theorem 1′ (rad)", "residual_bound_e1")):
            consts.add_row(escape(label), _number(t1p.get(key)))
    print_table(console, consts)
    table = Table(title="Findings", show_lines=True, expand=True)
    table.add_column("condition", overflow="fold", ratio=1)
    table.add_column("finding and suggestion", overflow="fold", ratio=3)
    for f in report.violations + report.warnings:
        style = _STYLE.get(f.severity, "")
        label = (f"[{style}]{f.severity}[/{style}] ({escape(f.level)})\n[bold]{escape(f.code)}[/bold]\n"
                 f"{escape(f.parameter)}")
        finding = escape(f.message) + (f"\n[{style}]→[/{style}] {escape(f.suggestion)}" if f.suggestion else "")
        table.add_row(label, finding)
    print_table(console, table)
    verdict = ("[green]every level that ran holds[/green]" if report.passed else
               f"[red]fails at: {', '.join(report.failing_levels)}[/red]")
    print_paragraph(console, f"{verdict} — {escape(report.summary)}", markup=True)
    print_paragraph(console, f"(tol {report.settings['tol']:g} rad, control period {report.settings['dt']:g} s, "
                    f"{report.settings['samples']} sampled poses)")
    if report.settings.get("controller") == "pptnc-c":
        print_paragraph(console, "the empirical level simulated the generated C code (`pptnc codegen`), compiled "
                        "with cc")


def write_counterexamples(report, out, stem):
    """Write the empirical level's counterexamples as replayable TOML files (only when there are some).

    Parameters
    ----------
    report : pptnc_proof.analysis.checker.CheckReport
    out : pathlib.Path or None
        ``--out``; default ``pptnc-runs/check/<stem>/``.
    stem : str
        The scenario's safe file stem.

    Returns
    -------
    list of pathlib.Path
        The files written (none without counterexamples).

    Raises
    ------
    pptnc_proof.output.OutputError
        The directory cannot be written (exit 2).
    """
    from pptnc_proof.output import atomic_write_text, output_dir

    found = report.level("empirical").details.get("counterexamples") or []
    if not found:
        return []
    directory = output_dir(out, "check", stem)
    paths = []
    for k, item in enumerate(found, start=1):
        path = directory / f"counterexample-{k}.toml"
        atomic_write_text(path, item["toml"])
        paths.append(path)
    return paths


def check_command(
    scenario: str = typer.Argument(..., help="A TOML parameter file or a bundled scenario name (`pptnc scenarios`)."),
    as_json: bool = typer.Option(False, "--json", help="Print the JSON contract instead of a table."),
    suggest: bool = typer.Option(False, "--suggest", help="Also propose the nearest parameter set (TOML), "
                                 "run through the whole ladder."),
    tol: float = typer.Option(0.01, "--tol", parser=angle("--tol"), metavar="ANGLE", help="Tolerance (rad; or 0.5deg, 2mrad) on the chattering floor and settling band."),
    samples: int = typer.Option(1000, "--samples", min=1, help="Sampled poses for the arm checks."),
    no_simulate: bool = typer.Option(False, "--no-simulate", help="Skip the empirical level (falsification by "
                                     "simulation); the verdict then says 'not simulated'."),
    strict: bool = typer.Option(False, "--strict", help="Also fail (exit 1) when the proof does not cover the plant."),
    falsify_samples: int = typer.Option(64, "--falsify-samples", min=0, help="Sobol points of the [initial] box "
                                        "the empirical level simulates (rounded up to a power of 2)."),
    falsify_generations: int = typer.Option(2, "--falsify-generations", min=0, help="Differential-evolution "
                                            "generations refining the search (0: none)."),
    falsify_seconds: float = typer.Option(2.0, "--falsify-seconds", min=0.0, help="Wall-time budget of the "
                                          "refinement (0: no limit; the counts alone decide, reproducibly)."),
    replay: bool = typer.Option(True, "--replay/--no-replay", help="Replay the worst counterexamples on the law's "
                                "converged continuous reference (default; a few seconds): a discretization "
                                "counterexample or one of the law."),
    seed: int = typer.Option(0, "--seed", min=0, help="Seed of the sampled poses and of the falsification."),
    out: Path = typer.Option(None, "--out", help="Directory for counterexample TOML files "
                             "(default pptnc-runs/check/<scenario>)."),
    controller: str = typer.Option("python", "--controller",
                                   help="python | c: the empirical level simulates the Python implementation, "
                                        "or the generated C code (`pptnc codegen`) compiled with cc."),
):
    """Check a parameter file: hypotheses, the proof's coverage, practical checks, empirical falsification."""
    from dataclasses import replace

    from pptnc_proof.analysis.checker import DEFAULT_BUDGET, check
    from pptnc_proof.input.reference import reference_notes, sanity_notes
    from pptnc_proof.input.scenarios import resolve_scenario

    loaded = resolve_scenario(scenario)
    from pptnc_proof.cli.common import controller_option

    law = controller_option(controller, loaded, tol) if not no_simulate else None
    budget = replace(DEFAULT_BUDGET, samples=falsify_samples, generations=falsify_generations, seed=seed,
                     seconds=falsify_seconds or None)
    report = check(loaded, tol=tol, samples=samples, seed=seed, simulate=not no_simulate, budget=budget,
                   strict=strict, replay=replay, controller=law)
    proposal = None
    if suggest:
        from pptnc_proof.analysis.suggest import suggest_parameters

        proposal = suggest_parameters(loaded, tol=tol, samples=samples, ladder=True, simulate=not no_simulate,
                                      budget=budget)
    from pptnc_proof.output import safe_stem

    written = write_counterexamples(report, out, safe_stem(loaded.name))
    notes = reference_notes(loaded)
    warnings = sanity_notes(loaded)
    if as_json:
        data = report.as_dict()
        data["counterexample_files"] = [str(p) for p in written]
        data["input_notes"] = list(notes)
        data["input_warnings"] = list(warnings)
        if proposal is not None:
            data["suggest"] = proposal.as_dict()
        typer.echo(json.dumps(data, ensure_ascii=False))
    else:
        _print_human(report, proposal, written, notes, warnings)
    if not report.passed:
        raise typer.Exit(1)


def _print_human(report, proposal, written, notes=(), warnings=()):
    """Ladder and tables, the counterexample files, the input notes, then the suggestion as TOML (values never
    wrapped; its comments wrapped as comment lines)."""
    from rich.markup import escape

    from pptnc_proof.cli.common import make_console, print_command, print_paragraph, print_written, shown_path

    console = make_console()
    render_table(report, console)
    if written:
        print_written(written, console)
        print_command(console, "replay a counterexample:", f"pptnc simulate {shown_path(written[0])}")
    for note in notes:
        print_paragraph(console, f"note: {note}", hanging=2)
    for warning in warnings:
        print_paragraph(console, f"[bold yellow]warning:[/bold yellow] {escape(warning)}", hanging=2, markup=True)
    if proposal is not None:
        from rich.text import Text

        from pptnc_proof.cli.common import wrap_lines

        lines = ["", "# Suggested parameters (`pptnc check --suggest`):", proposal.toml.rstrip("\n")]
        for note in proposal.notes:
            for line in str(note).splitlines():
                lines += ["# " + piece.plain for piece in wrap_lines(Text(line), console.width - 2)]
        typer.echo("\n".join(lines))


def register(app):
    """Add ``pptnc check`` to the app.

    Parameters
    ----------
    app : typer.Typer
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "check", check_command,
                     {0: "every level of the verdict ladder that ran holds",
                      1: "a level fails (hypotheses, practical, empirical; coverage with --strict)",
                      2: "the file could not be read or validated, the arm cannot be built, or s = gamma/Tc "
                         "is out of range"})
