"""``pptnc lemmas``: discharge and print the proof obligations of the lemmas.

Runs ``verify()`` of Lemmas 1-5 of Sai, Xu & Zhang 2023 (Sect. 2.1) and of
the proof's elementary bounds B1-B4, and prints a table (default), the JSON
contract (``--json``) or each statement in LaTeX (``--latex``). The exit code
is 0 only if every obligation holds, else 1. sympy and the lemma package are
imported inside the command, never when the CLI starts.
"""

import json

import typer

from pptnc_proof.evidence import lemma_evidence

__all__ = ["register", "lemmas_command", "collect", "DEFAULT_SAMPLES"]

#: Default number of samples of each sampled search (keeps the command to a few seconds).
DEFAULT_SAMPLES = 200


def collect(samples=DEFAULT_SAMPLES, seed=0):
    """Verify every lemma and bound and gather the results.

    Parameters
    ----------
    samples : int, optional
        Samples of each sampled counterexample search.
    seed : int, optional
        Seed of the numpy random generators.

    Returns
    -------
    list of dict
        ``[{"name", "source", "obligations": [{"id", "method", "ok", "detail", "verdict"}]}]``; the
        verdict is the lemma verifier's result in the package's vocabulary
        (:func:`pptnc_proof.evidence.lemma_evidence`).
    """
    from lemmas import ALL

    return [{"name": lemma.name, "source": lemma.source,
             "obligations": [{**ob.as_dict(), "verdict": lemma_evidence(ob.method, ob.ok)[1]}
                             for ob in lemma.verify(samples=samples, seed=seed)]}
            for lemma in ALL]


def _print_table(entries):
    """Print the results as a rich table."""
    from rich.markup import escape
    from rich.table import Table

    from pptnc_proof.cli.common import make_console, print_table

    table = Table(title="Lemmas of Sai, Xu & Zhang 2023 (Sect. 2.1) and elementary bounds",
                  show_lines=False)
    for col in ("lemma", "obligation", "method", "ok", "detail"):
        table.add_column(col)
    for entry in entries:
        for ob in entry["obligations"]:
            table.add_row(escape(entry["name"]), escape(ob["id"]), escape(ob["method"]),
                          "[green]✓[/green]" if ob["ok"] else "[red]✗[/red]", escape(ob["detail"]))
    print_table(make_console(), table, heading=4)


def lemmas_command(
    as_json: bool = typer.Option(False, "--json", help="Print the results as JSON."),
    latex: bool = typer.Option(False, "--latex", help="Print each lemma's statement in LaTeX."),
    samples: int = typer.Option(DEFAULT_SAMPLES, "--samples", min=1,
                                help="Samples of each sampled counterexample search."),
    seed: int = typer.Option(0, "--seed", help="Seed of the random counterexample searches (>= 0)."),
):
    """Verify Lemmas 1-5 and the proof's elementary bounds (symbolic, certified, smt by z3, sampled).

    ``--latex`` alone prints the statements without verifying; with
    ``--json`` it adds a ``"latex"`` field to each entry.

    Parameters
    ----------
    as_json : bool
        Print ``{"lemmas": [{"name", "source", "obligations": [...]}]}``.
    latex : bool
        Print the LaTeX statements.
    samples : int
        Samples of each sampled counterexample search.
    seed : int
        Seed of the random searches.

    Raises
    ------
    typer.Exit
        With code 1 if any obligation fails.
    """
    from lemmas import ALL

    from pptnc_proof.cli.common import check_seed

    check_seed(seed)

    if latex and not as_json:  # statements only, no verification
        for lemma in ALL:
            typer.echo(lemma.latex())
            typer.echo("")
        return
    entries = collect(samples=samples, seed=seed)
    if latex:  # --json --latex: the LaTeX goes into the JSON, keeping stdout valid JSON
        for entry, lemma in zip(entries, ALL):
            entry["latex"] = lemma.latex()
    all_ok = all(ob["ok"] for entry in entries for ob in entry["obligations"])
    if as_json:
        typer.echo(json.dumps({"lemmas": entries}, ensure_ascii=False))
    else:
        _print_table(entries)
        n = sum(len(e["obligations"]) for e in entries)
        bad = sum(not ob["ok"] for e in entries for ob in e["obligations"])
        typer.echo(f"{n - bad}/{n} obligations hold"
                   + ("" if all_ok else f"; {bad} FAIL"))
    if not all_ok:
        raise typer.Exit(1)


def register(app):
    """Add the ``lemmas`` command to the ``pptnc`` Typer app.

    Parameters
    ----------
    app : typer.Typer
        The root application.
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "lemmas", lemmas_command, {0: "every obligation holds", 1: "an obligation fails",
                                                     2: "bad option"})
