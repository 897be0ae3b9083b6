"""``pptnc prove [SCENARIO|--general]``: Theorem 1's proof checked step by step, for all states.

Every step of the reconstructed proof — (43), (44), (45), (47), (49),
(52)–(61), the chain to (62) — is an obligation "hypotheses ⇒ lhs ≤ rhs for
every state", discharged by sympy (identity), by an instance of a verified
lemma, or by z3 after an exact polynomial encoding; a step that fails is
refuted with a counterexample replayed in exact and floating-point
arithmetic; a timeout is reported as unknown. The proof's gaps (the e1·η
term, the input gain b ≠ 1) are refuted and re-proved under the weakest
extra assumption. ``--general`` quantifies over every parameter satisfying
Theorem 1's hypotheses instead of a scenario's numbers. ``--theorem 1'``
checks Theorem 1′ instead (the project's: input gain ``b ≥ b_lo > 0`` and
``|η| ≤ η̄``, the gaps kept in the chain; :mod:`pptnc_proof.theory.proof.theorem1p`).

JSON per obligation: ``{equation, statement, latex, method, verdict,
counterexample, assumptions, solver, seconds, ...}``. Exit codes: 0 every
obligation proved (or a listed assumption), 1 one is refuted or unknown,
2 bad input.
"""

import json

import typer

from pptnc_proof.errors import InputError

__all__ = ["register", "prove_command", "render_text"]

_STYLE = {"proved": "green", "refuted": "red", "unknown": "yellow", "assumed": "cyan"}


def _counterexample_text(ob):
    """``"counterexample: k=v, ..."`` of a refuted obligation (each pair one word, never split), else ``""``."""
    if ob.counterexample and ob.verdict == "refuted":
        return "counterexample: " + ", ".join(f"{k}={v}" for k, v in ob.counterexample["values"].items())
    return ""


def render_text(proof, console, details=False):
    """Print a :class:`~pptnc_proof.analysis.proof_check.ScenarioProof`: a summary table per group, then the verdict.

    The summary has one line per obligation (equation, obligation, method,
    verdict, seconds); the refuted and unknown ones follow with their
    counterexample or reason; ``details`` adds every obligation's statement,
    assumptions and detail.

    Parameters
    ----------
    proof : pptnc_proof.analysis.proof_check.ScenarioProof
    console : rich.console.Console
    details : bool, optional
        Print every obligation in full after the summary (``--details``).
    """
    from rich.markup import escape
    from rich.table import Table

    from pptnc_proof.cli.common import print_paragraph, print_table
    from pptnc_proof.theory.proof import PROVED_MEANS

    first = proof.reports[0]
    print_paragraph(console, "Gap terms found by sympy in V̇ − V̇_proof: "
                    + ", ".join(f"{t['name']} (vanishes if {t['extra_assumption']})" for t in first.gap_terms))
    for report in proof.reports:
        name = "1′" if report.theorem == "1'" else report.theorem
        table = Table(title=escape(f"Proof of Theorem {name} — {report.setting.label}"), show_lines=False)
        for col, kw in (("equation", {}), ("obligation", {}), ("method", {}), ("verdict", {}),
                        ("s", {"justify": "right"})):
            table.add_column(col, **kw)
        for ob in report.obligations:
            style = _STYLE.get(ob.verdict, "")
            table.add_row(escape(ob.equation), escape(ob.id), ob.method, f"[{style}]{ob.verdict}[/{style}]",
                          f"{ob.seconds:.2f}")
        print_table(console, table, heading=2)
        for ob in report.obligations:
            if ob.verdict in ("refuted", "unknown") and not details:
                style = _STYLE.get(ob.verdict, "")
                why = _counterexample_text(ob) or ob.detail
                print_paragraph(console, f"[{style}]{ob.verdict}[/{style}] {escape(ob.id)} {escape(ob.equation)}: "
                                + escape(why), hanging=2, markup=True)
        if details:
            for ob in report.obligations:
                console.print("")
                style = _STYLE.get(ob.verdict, "")
                print_paragraph(console, f"[bold]{escape(ob.id)}[/bold]  {escape(ob.equation)}  "
                                f"[{style}]{ob.verdict}[/{style}]  ({ob.method}"
                                + (f", {escape(ob.solver)}" if ob.solver else "") + f", {ob.seconds:.2f} s)",
                                hanging=4, markup=True)
                print_paragraph(console, "statement: " + ob.statement, indent=2, hanging=4)
                if ob.assumptions:
                    print_paragraph(console, "assumptions: " + "; ".join(map(str, ob.assumptions)), indent=2,
                                    hanging=4)
                if ob.detail:
                    print_paragraph(console, "detail: " + ob.detail, indent=2, hanging=4)
                if _counterexample_text(ob):
                    print_paragraph(console, _counterexample_text(ob), indent=2, hanging=4)
    counts = proof.counts()
    console.print("")
    print_paragraph(console, f"{counts['proved']} proved, {counts['refuted']} refuted, {counts['unknown']} unknown, "
                    f"{counts['assumed']} assumed; {proof.seconds:.1f} s")
    for note in proof.notes:
        print_paragraph(console, note[:1].upper() + note[1:], hanging=2)
    print_paragraph(console, "Verdict: " + proof.verdict)
    print_paragraph(console, PROVED_MEANS)
    if not details:
        print_paragraph(console, "Every obligation's statement, assumptions and detail: --details (or --json).")


def prove_command(
    scenario: str = typer.Argument(None, help="Bundled scenario name or path to a TOML file (omit with --general)."),
    general: bool = typer.Option(False, "--general", help="Prove for every parameter satisfying Theorem 1's "
                                 "hypotheses instead of a scenario's numbers."),
    eta_drive: str = typer.Option("g", "--eta-drive", help="With --general: the drive of (34), g (the paper's) "
                                  "or sat."),
    as_json: bool = typer.Option(False, "--json", help="Print the JSON object."),
    cross_check: bool = typer.Option(False, "--cross-check", help="Re-check every solver verdict with cvc5."),
    timeout: float = typer.Option(10.0, "--timeout", help="Seconds allowed to each solver query."),
    details: bool = typer.Option(False, "--details", help="After the summary, print every obligation in full "
                                 "(statement, assumptions, detail, counterexample)."),
    theorem: str = typer.Option("1", "--theorem", help="1 (the paper's Theorem 1) or 1' (Theorem 1′: input gain "
                                "b ≥ b_lo > 0 and |η| ≤ η̄, the gaps of Theorem 1's proof closed)."),
):
    """Check Theorem 1's proof step by step, for every state.

    Each step of the reconstructed proof is discharged by sympy, by an
    instance of a verified lemma, or by z3; a failing step is refuted with a
    replayed counterexample, a timeout is reported as unknown. "Proved"
    means: for every state (with --general, every parameter satisfying
    Theorem 1's hypotheses), for the reconstructed law and under the listed
    assumptions.
    """
    import math

    from pptnc_proof.analysis.proof_check import prove_general, prove_scenario
    from pptnc_proof.theory.proof import Options

    if general == (scenario is not None):
        raise InputError("give a SCENARIO or --general (not both)", code="bad-arguments")
    if not (math.isfinite(timeout) and timeout > 0):
        raise InputError(f"--timeout must be a finite number of seconds > 0, got {timeout!r}", code="out-of-range")
    if eta_drive not in ("g", "sat"):
        raise InputError(f"--eta-drive must be 'g' or 'sat', got {eta_drive!r}", code="out-of-range")
    theorem = {"1p": "1'", "1′": "1'"}.get(theorem, theorem)
    if theorem not in ("1", "1'"):
        raise InputError(f"--theorem must be 1 or 1', got {theorem!r}", code="out-of-range")
    options = Options(timeout=timeout, cross_check=cross_check)
    if general:
        proof = prove_general(eta_drive=eta_drive, options=options, theorem=theorem)
    else:
        from pptnc_proof.input.scenarios import resolve_scenario

        proof = prove_scenario(resolve_scenario(scenario), options=options, theorem=theorem)
    if as_json:
        typer.echo(json.dumps(proof.to_json(), ensure_ascii=False))
    else:
        from pptnc_proof.cli.common import make_console

        render_text(proof, make_console(), details=details)
    if proof.exit_code:
        raise typer.Exit(proof.exit_code)


def register(app):
    """Add ``prove`` to the ``pptnc`` app.

    Parameters
    ----------
    app : typer.Typer
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "prove", prove_command, {
        0: "every obligation proved (or a listed modelling assumption)",
        1: "an obligation is refuted (with a replayed counterexample) or unknown (solver timeout)",
        2: "bad input (no scenario and no --general, both, an unknown scenario, a bad option)"})
