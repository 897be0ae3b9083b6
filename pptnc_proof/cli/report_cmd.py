"""``pptnc report SCENARIO|FILE``: the LaTeX/PDF certificate report.

Runs (or reuses from ``--out``) the check, the simulation and the audit of
the scenario — and of its bundled ``-tuned`` companion, side by side — and
writes ``DIR/<scenario>.tex`` with its figures (PDF) beside it, then builds
``DIR/<scenario>.pdf`` with latexmk (no shell escape). Without TeX the
``.tex`` is written, the command says how to install TeX, and exits 0.

Exit codes: 0 report written (and built, when TeX is there); 1 TeX is
installed but the PDF build failed; 2 bad input.
"""

from pathlib import Path

import typer

__all__ = ["register", "report_command", "report_stages", "VARIANT_SECONDS", "EXPERIMENT_SECONDS"]

#: Expected wall seconds of one variant (check, simulation, audit, fidelity) with no earlier computation on record.
VARIANT_SECONDS = 180.0
#: Expected wall seconds of the paper's experiment study with no earlier computation on record.
EXPERIMENT_SECONDS = 600.0


def report_stages(scenario, out_dir, pdf=True):
    """The report's stages in order, each weighted by the seconds it took last time (or a default).

    The variants and the experiment study weigh what their cached results
    record (:func:`pptnc_proof.presentation.report.previous_seconds`), else
    :data:`VARIANT_SECONDS` / :data:`EXPERIMENT_SECONDS`; the LaTeX 5 s and
    latexmk 30 s.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    out_dir : pathlib.Path
        The report's directory (where its caches are).
    pdf : bool, optional
        The PDF is built.

    Returns
    -------
    list of float
    """
    from pptnc_proof.output import safe_stem
    from pptnc_proof.presentation.report import (EXPERIMENT_CACHE, companions, has_experiment_section,
                                                 previous_seconds)

    items = [scenario] + [item for _, item in companions(scenario)]
    weights = [previous_seconds(Path(out_dir) / f"{safe_stem(item.name)}.results.json") or VARIANT_SECONDS
               for item in items]
    if has_experiment_section(scenario):
        weights.append(previous_seconds(Path(out_dir) / EXPERIMENT_CACHE) or EXPERIMENT_SECONDS)
    return weights + [5.0] + ([30.0] if pdf else [])


def report_command(
    scenario: str = typer.Argument(..., help="Bundled scenario name (e.g. paper-2dof) or path to a TOML file."),
    out: Path = typer.Option(None, "--out", help="Output directory (default pptnc-runs/report/<scenario>)."),
    samples: int = typer.Option(50, "--samples", help="Monte Carlo initial states of each audit (0: none)."),
    seed: int = typer.Option(0, "--seed", help="Seed of the Monte Carlo draw (an integer >= 0)."),
    no_pdf: bool = typer.Option(False, "--no-pdf", help="Write the .tex and figures only."),
    timeout: float = typer.Option(300.0, "--timeout", help="Seconds allowed for latexmk."),
    recompute: bool = typer.Option(False, "--recompute", help="Compute every result again even when the verified "
                                   "cache in the output directory could be reused."),
):
    """Write the LaTeX/PDF report: provenance, parameters, hypotheses, constants, lemmas, simulation, audit.

    Results are cached beside the report, keyed by the content of every input
    (the parameter file, a URDF it names, the toolkit's sources, the options)
    and verified before reuse; an unchanged report is rebuilt byte for byte.
    The command says when it reused a cache, how long the results took when
    they were computed, and that ``--recompute`` computes them again.
    """
    from pptnc_proof.errors import InputError
    from pptnc_proof.presentation.report import build_report
    from pptnc_proof.presentation.report.build import INSTALL_HINT

    from pptnc_proof.cli.common import check_seed

    check_seed(seed)
    if samples < 0:
        raise InputError(f"--samples must be >= 0, got {samples}", code="out-of-range")
    if not timeout > 0:
        raise InputError(f"--timeout must be > 0, got {timeout}", code="out-of-range")

    from pptnc_proof.cli.common import StageProgress, make_console, print_command, print_paragraph, print_written
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.output import commit_count, committed_files, output_dir, safe_stem

    resolved = resolve_scenario(scenario)
    stages = report_stages(resolved, output_dir(out, "report", safe_stem(resolved.name)), pdf=not no_pdf)
    before = commit_count()
    with StageProgress(f"report {resolved.name}", stages=stages, lines=True,
                       estimate=f"latexmk --timeout {timeout:g} s" if not no_pdf else None) as progress:
        result = build_report(resolved, out_dir=out, samples=samples, seed=seed, pdf=not no_pdf, timeout=timeout,
                              progress=progress, recompute=recompute)
    console = make_console()
    reused_seconds = []
    for variant, status in zip(result.variants, result.cache_status):
        if status == "reused":
            took = variant.compute_seconds
            reused_seconds.append(took)
            state = (f"reused cached results (computed at revision {variant.provenance.git_revision or 'unknown'} "
                     f"on {variant.provenance.date}" + (f", in {took:.0f} s wall" if took else "") + ")")
        else:
            state = f"computed ({status})"
        print_paragraph(console, f"{variant.scenario.name}: {state} (sha256 {variant.provenance.sha256[:12]})",
                        hanging=2)
    if result.experiment_status is not None:
        state = "reused cached results" if result.experiment_status == "reused" else \
            f"computed ({result.experiment_status})"
        print_paragraph(console, f"the paper's experiment (Sect. 5): {state}", hanging=2)
        if result.experiment_status == "reused":
            reused_seconds.append((result.experiment or {}).get("compute_seconds"))
    if reused_seconds:
        known = [t for t in reused_seconds if t]
        expected = (f"about {sum(known) / 60:.0f} min wall when they were computed" if known and
                    len(known) == len(reused_seconds) else "several minutes; the time was not recorded")
        command = "pptnc report " + " ".join(arg for arg in ([scenario] + (["--out", str(out)] if out else [])))
        print_command(console, f"these results were not recomputed by this run; to recompute them ({expected}):",
                      command + " --recompute")
    written = committed_files(before)
    if result.build is not None and result.build.ok:
        written.append(str(result.pdf))
    print_written(written, console)
    if no_pdf:
        return
    if result.build.tex_missing:
        print_paragraph(console, INSTALL_HINT)
        return
    if not result.build.ok:
        typer.echo(f"error: the PDF build failed; see {result.tex.with_suffix('.log')}\n{result.build.log_tail}",
                   err=True)
        raise typer.Exit(1)


def register(app):
    """Add ``pptnc report`` to the app.

    Parameters
    ----------
    app : typer.Typer
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "report", report_command, {
        0: "report written (and built, when TeX is there)", 1: "TeX is installed but the PDF build failed",
        2: "bad input or an output directory that cannot be written",
        130: "interrupted (completed figures and caches are kept, the previous PDF is unchanged)"})
