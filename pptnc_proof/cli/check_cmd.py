"""``pptnc check FILE|SCENARIO``: are the parameters legal, and what does Theorem 1 promise?

Evaluates every condition of :mod:`pptnc_proof.analysis.checker` (Sai, Xu & Zhang
2023, Theorem 1, Remark 4, the finding under (62)) and prints a table,
or the JSON contract with ``--json``::

    {"valid": bool, "constants": {"alpha", "beta", "gamma", "m_p", "m_q",
     "gamma_required", "guaranteed_settling_time", ...},
     "violations": [{"code", "parameter", "message", "suggestion", "severity"}],
     "warnings": [...], "settings": {"tol", "samples", "seed", "dt"}}

``--suggest`` adds the nearest valid parameter set (:mod:`pptnc_proof.analysis.suggest`)
as a TOML snippet (key ``"suggest"`` in JSON). Exit codes: 0 all hypotheses
hold, 1 at least one violation, 2 the file could not be read or validated.
"""

import json

import typer

__all__ = ["register", "check_command", "render_table"]

_STYLE = {"violation": "red", "warning": "yellow", "info": "cyan"}
_SHOWN = ("alpha", "beta", "gamma", "s", "m_p", "m_q", "gamma_required", "guaranteed_settling_time", "Tc",
          "Lambda1", "Lambda2", "residual_bound_e1")


def _number(value):
    """A constant for the table."""
    if value is None:
        return "—"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def render_table(report, console):
    """Print a :class:`~pptnc_proof.analysis.checker.CheckReport` with rich.

    Parameters
    ----------
    report : pptnc_proof.analysis.checker.CheckReport
    console : rich.console.Console
    """
    from rich.markup import escape
    from rich.table import Table

    from pptnc_proof.cli.common import print_table

    consts = Table(title=escape("Theorem 1 constants ([recon]: (28), (62) and Δ̄ are reconstructions; "
                               "see docs/reconstruction.md)"))
    consts.add_column("constant")
    consts.add_column("value", justify="right")
    for key in _SHOWN:
        if key in report.constants:
            consts.add_row(key, _number(report.constants[key]))
    print_table(console, consts)
    table = Table(title="Conditions", show_lines=True, expand=True)
    table.add_column("condition", overflow="fold", ratio=1)
    table.add_column("finding and suggestion", overflow="fold", ratio=3)
    for f in report.violations + report.warnings:
        style = _STYLE.get(f.severity, "")
        label = f"[{style}]{f.severity}[/{style}]\n[bold]{escape(f.code)}[/bold]\n{escape(f.parameter)}"
        finding = escape(f.message) + (f"\n[{style}]→[/{style}] {escape(f.suggestion)}" if f.suggestion else "")
        table.add_row(label, finding)
    print_table(console, table)
    verdict = "[green]valid[/green]" if report.valid else f"[red]{len(report.violations)} violation(s)[/red]"
    console.print(f"{verdict}  (tol {report.settings['tol']:g} rad, control period "
                  f"{report.settings['dt']:g} s, {report.settings['samples']} sampled poses)")


def check_command(
    scenario: str = typer.Argument(..., help="A TOML parameter file or a bundled scenario name (`pptnc scenarios`)."),
    as_json: bool = typer.Option(False, "--json", help="Print the JSON contract instead of a table."),
    suggest: bool = typer.Option(False, "--suggest", help="Also propose the nearest valid parameter set (TOML)."),
    tol: float = typer.Option(0.01, "--tol", help="Tolerance (rad) on the chattering floor and settling band."),
    samples: int = typer.Option(1000, "--samples", min=1, help="Sampled poses for the arm checks."),
):
    """Check a parameter file against Theorem 1 and the practical conditions."""
    from pptnc_proof.analysis.checker import check
    from pptnc_proof.input.scenarios import resolve_scenario

    loaded = resolve_scenario(scenario)
    report = check(loaded, tol=tol, samples=samples)
    proposal = None
    if suggest:
        from pptnc_proof.analysis.suggest import suggest_parameters

        proposal = suggest_parameters(loaded, tol=tol, samples=samples)
    if as_json:
        out = report.as_dict()
        if proposal is not None:
            out["suggest"] = proposal.as_dict()
        typer.echo(json.dumps(out, ensure_ascii=False))
    else:
        _print_human(report, proposal)
    if not report.valid:
        raise typer.Exit(1)


def _print_human(report, proposal):
    """Table, then the suggestion as TOML, printed plain (never wrapped, so it parses as printed)."""
    from pptnc_proof.cli.common import make_console

    render_table(report, make_console())
    if proposal is not None:
        lines = ["", "# Suggested parameters (`pptnc check --suggest`):", proposal.toml.rstrip("\n")]
        lines += [f"# {line}" for note in proposal.notes for line in str(note).splitlines()]
        typer.echo("\n".join(lines))


def register(app):
    """Add ``pptnc check`` to the app.

    Parameters
    ----------
    app : typer.Typer
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "check", check_command, {0: "every hypothesis holds", 1: "at least one violation",
                                                   2: "the file could not be read or validated"})
