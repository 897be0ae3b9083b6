"""``pptnc scenarios``: list the bundled scenarios (``examples/*.toml``).

Any command that takes a scenario accepts one of these names or a path.
"""

import json

import typer

__all__ = ["register", "scenarios_command"]


def scenarios_command(as_json: bool = typer.Option(False, "--json", help="Print a JSON list.")):
    """List the bundled scenarios: name, file (and the folder it is in), description."""
    from pptnc_proof.input.scenarios import list_scenarios, scenario_path

    rows = [(name, description, scenario_path(name)) for name, description in list_scenarios()]
    if as_json:
        typer.echo(json.dumps([{"name": n, "description": d, "path": str(p)} for n, d, p in rows],
                              ensure_ascii=False))
        return
    from rich.markup import escape
    from rich.table import Table

    from pptnc_proof.cli.common import make_console, print_command, print_table

    console = make_console()
    folders = sorted({str(p.parent) for _, _, p in rows})
    table = Table(title="Bundled scenarios (use the name or a path to any TOML file)")
    table.add_column("name / file")
    table.add_column("description")
    for name, description, path in rows:
        table.add_row(f"{escape(name)}\n[dim]{escape(path.name)}[/dim]", escape(description))
    print_table(console, table)
    for folder in folders:  # the folder on a line of its own, never broken (copy a file from it to start)
        print_command(console, "the files are in (copy one to start your own):", folder)


def register(app):
    """Add ``pptnc scenarios`` to the app.

    Parameters
    ----------
    app : typer.Typer
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "scenarios", scenarios_command, {0: "listed"})
