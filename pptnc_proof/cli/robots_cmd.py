"""``pptnc robots``: the arms of ``example-robot-data``, each loaded as published.

For each arm: the controlled joints (the default chain; ``[arm] joints`` or
``locked`` choose another), the mass, the position, velocity and effort limits
its URDF states, whether it states armature, the largest ``(M⁻¹)_ii``
without armature (the ``b̄`` of the sampled-loop formulas, at least the input
gain ``1/M_ii``), and whether it loads (or the one-line reason it is refused). Use the name as ``[arm] robot = "..."`` in a scenario.
"""

import json
import math

import typer

__all__ = ["register", "robots_command"]


def _range(values):
    """``"12-87"`` or ``"87"`` or ``"none"`` for a tuple of floats."""
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return "none"
    lo, hi = min(finite), max(finite)
    text = f"{lo:.3g}" if lo == hi else f"{lo:.3g}-{hi:.3g}"
    return text + ("" if len(finite) == len(values) else f" ({len(values) - len(finite)} none)")


def _positions(row):
    """How many controlled joints state a position range."""
    stated = sum(math.isfinite(lo) and math.isfinite(hi) for lo, hi in zip(row.lower, row.upper))
    return f"{stated}/{len(row.joints)} stated"


def robots_command(as_json: bool = typer.Option(False, "--json", help="Print a JSON list."),
                   samples: int = typer.Option(200, "--samples", help="Poses sampled for the largest (M⁻¹)_ii.")):
    """List the arms of example-robot-data: joints, mass, limits, armature, whether each loads."""
    from pptnc_proof.dynamics.arms.published import survey_robots
    from pptnc_proof.errors import InputError
    from pptnc_proof.input.robots import INSTALL_HINT, robots_dir

    if robots_dir() is None:
        raise InputError(f"no robot descriptions available; {INSTALL_HINT}", code="robots-missing")
    if samples < 1:
        raise InputError(f"--samples must be >= 1, got {samples}", code="out-of-range")
    rows = survey_robots(samples)
    if as_json:
        typer.echo(json.dumps([row.as_dict() for row in rows], ensure_ascii=False))
        return
    from rich.markup import escape
    from rich.table import Table

    from pptnc_proof.cli.common import make_console, print_table

    table = Table(title=escape("Arms of example-robot-data, loaded as published (use the name as [arm] robot = \"...\")"))
    for column in ("arm", "joints", "mass kg", "position limits", "velocity", "effort N m", "armature",
                   "max b (no armature)", "loads"):
        table.add_column(column, overflow="fold")
    for row in rows:
        if not row.loads:
            table.add_row(escape(row.name), "", "", "", "", "", "", "", escape("no: " + row.reason))
            continue
        held = f" (+{len(row.locked)} locked)" if row.locked else ""
        loads = "yes" + ("; " + "; ".join(row.warnings) if row.warnings else "")
        table.add_row(escape(row.name), f"{len(row.joints)}{held}", f"{row.mass:.3g}", _positions(row),
                      _range(row.velocity), _range(row.effort), row.armature, f"{row.b_max:.3g}", escape(loads))
    print_table(make_console(), table)


def register(app):
    """Add ``pptnc robots`` to the app.

    Parameters
    ----------
    app : typer.Typer
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "robots", robots_command, {0: "listed", 2: "example-robot-data not installed"})
