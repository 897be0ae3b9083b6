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
    from rich.console import Console
    from rich.table import Table

    table = Table(title="Bundled scenarios (use the name or a path to any TOML file)")
    table.add_column("name")
    table.add_column("description", overflow="fold")
    for name, description in rows:
        table.add_row(name, description)
    Console().print(table)


def register(app):
    """Add ``pptnc scenarios`` to the app.

    Parameters
    ----------
    app : typer.Typer
    """
    app.command("scenarios")(scenarios_command)
