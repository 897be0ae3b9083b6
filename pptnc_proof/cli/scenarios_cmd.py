"""``pptnc scenarios``: list the bundled scenarios (``examples/*.toml``).

Any command that takes a scenario accepts one of these names or a path.
"""

import json

import typer

__all__ = ["register", "scenarios_command"]


def scenarios_command(as_json: bool = typer.Option(False, "--json", help="Print a JSON list.")):
    """List the bundled scenarios and their descriptions."""
    from pptnc_proof.input.scenarios import list_scenarios

    rows = list_scenarios()
    if as_json:
        typer.echo(json.dumps([{"name": n, "description": d} for n, d in rows], ensure_ascii=False))
        return
    from rich.markup import escape
    from rich.table import Table

    from pptnc_proof.cli.common import make_console, print_table

    table = Table(title="Bundled scenarios (use the name or a path to any TOML file)")
    table.add_column("name")
    table.add_column("description", overflow="fold")
    for name, description in rows:
        table.add_row(escape(name), escape(description))
    print_table(make_console(), table)


def register(app):
    """Add ``pptnc scenarios`` to the app.

    Parameters
    ----------
    app : typer.Typer
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "scenarios", scenarios_command, {0: "listed"})
