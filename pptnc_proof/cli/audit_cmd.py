"""``pptnc audit``: check every step of Theorem 1's proof on simulated trajectories.

Everything the audit says is sampled or simulated evidence about the file's
implementation (named in the output), never a proof: each step says at how
many sampled (time, joint) pairs it held, each settling claim over how many
runs (the nominal one and the Monte Carlo starts) it was met.

Exit codes: 0 every claim tested holds and the residual bound is not vacuous
(finite and < π rad on |e1|); 1 a claim fails or the bound is vacuous (the
message names the first failing step); 2 bad input (also a run no longer than
T_c); 3 the nominal run diverges.
"""

import json
import math
from pathlib import Path

import typer

from pptnc_proof.cli.common import angle, seconds

__all__ = ["register", "audit_command", "write_tables", "write_figures", "attribution_line", "audit_stages",
           "AUDIT_STAGE_SECONDS"]


def write_tables(result, run):
    """Stage ``steps.csv``, ``gaps.csv``, ``tradeoff.csv``, ``monte_carlo.csv`` and ``audit.json``.

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult
    run : pptnc_proof.output.RunOutputs
        The run's output set (committed by the caller).

    Returns
    -------
    list of pathlib.Path
        The final paths of the staged files.
    """
    from pptnc_proof.output import csv_writer

    data = result.to_json()
    keys = list(data["steps"][0])
    written = [run.add("steps.csv", csv_writer(keys, [[step[k] for k in keys] for step in data["steps"]])),
               run.add("gaps.csv", csv_writer(["term", "max_abs"], [[g["term"], g["max_abs"]] for g in data["gaps"]]))]
    rows = []
    for i, joint in enumerate(result.tradeoff["joints"]):
        for k in range(len(joint["sigma_max"])):
            rows.append([i, joint["sigma_max"][k], joint["sigma"][k], joint["delta"][k],
                         joint["residual_bound_e1"][k], k == joint["best"]])
    written.append(run.add("tradeoff.csv", csv_writer(["joint", "sigma_max", "sigma", "delta",
                                                        "residual_bound_e1", "best"], rows)))
    mc = result.monte_carlo
    if mc is not None:
        settle = mc.member_settling()
        n = mc.q0.shape[1]
        header = (["member"] + [f"q0_{i}" for i in range(n)] + [f"dq0_{i}" for i in range(n)]
                  + ["diverged", "divergence_time", "settling_time", "saturated_fraction", "max_abs_error_after_Tc"])
        written.append(run.add("monte_carlo.csv", csv_writer(header, [
            [m, *mc.q0[m], *mc.dq0[m], bool(mc.diverged[m]), mc.divergence_time[m], settle[m],
             mc.saturated_fraction[m], mc.max_abs_error_after_Tc[m]] for m in range(mc.samples)])))
    written.append(run.add_text("audit.json", json.dumps(data, indent=2)))
    return written


def write_figures(result, run):
    """Stage every figure of :func:`pptnc_proof.presentation.audit_figures.all_figures` as PNG.

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult
    run : pptnc_proof.output.RunOutputs

    Returns
    -------
    list of pathlib.Path
    """
    from pptnc_proof.output import figure_writer, safe_stem
    from pptnc_proof.presentation.audit_figures import all_figures

    return [run.add(f"{safe_stem(stem)}.png", figure_writer(figure, "png", dpi=110))
            for stem, figure in all_figures(result).items()]


def _number(value, spec=".4g"):
    """A number for the summary (``n/a`` when unknown)."""
    if value is None:
        return "n/a"
    try:
        return format(float(value), spec)
    except (TypeError, ValueError):
        return str(value)


_CLAIMS = ("settling within tol by Tc", "residual bound by Tc")


def _print_summary(result, console):
    """What was tested, on which system, with which evidence: a table of the proof steps, then the claims.

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult
    console : rich.console.Console
    """
    from rich.markup import escape
    from rich.table import Table

    from pptnc_proof.analysis.checker.report import clean_text, number_text
    from pptnc_proof.cli.common import print_paragraph, print_table

    c, s = result.constants, result.settling
    ok = result.holds and not result.vacuous
    head = ("every claim tested holds on these runs (sampled and simulated evidence, not a proof)" if ok else
            "a claim fails on these runs")
    print_paragraph(console, f"audit of {result.scenario}: {head}")
    print_paragraph(console, f"system simulated: {s.get('system', 'n/a')}", indent=2, hanging=4)
    steps = [step for step in result.step_results if step.equation not in _CLAIMS]
    if steps:
        samples = sorted({step.samples for step in steps})
        table = Table(title=escape("each proof step checked pointwise along the nominal run, over "
                                   + " or ".join(str(n) for n in samples) + " sampled (t, joint) pairs; "
                                   "rhs/lhs: the step's tightness at the worst point; proof: the step's verdict for all "
                                   "states (`pptnc prove`)"))
        for col, kw in (("step", {}), ("verdict", {}), ("holds at", {"justify": "right"}),
                        ("worst margin", {"justify": "right"}), ("where", {}), ("rhs/lhs", {"justify": "right"}),
                        ("proof", {})):
            table.add_column(col, **kw)
        for step in steps:
            style = "red" if not step.holds else ("yellow" if step.verdict != "holds" else "green")
            table.add_row(escape(step.equation), f"[{style}]{escape(step.verdict)}[/{style}]",
                          f"{step.holds_fraction:.2%}", number_text(step.worst_margin, ".3g"),
                          f"t={step.worst_time:g}s j{step.worst_joint + 1}",
                          f"{step.tightness:.3g}" if step.tightness else "—",
                          escape(clean_text(str(step.proof)).replace(", for all states)", ")").replace("+", ", ")))
        print_table(console, table, heading=2)
    for step in result.step_results:
        if step.equation not in _CLAIMS:
            continue
        runs = step.margins.shape[0] if step.margins.ndim > 1 else step.samples
        style = "green" if step.holds else "red"
        print_paragraph(console, f"[bold]{escape(step.equation)}[/bold] [{style}]{escape(step.verdict)}[/{style}]: "
                        f"met by {step.holds_fraction:.1%} of {runs} run(s) (simulated); "
                        + escape(clean_text(step.description)), hanging=2, markup=True)
    lines = [f"sigma={c['sigma']:.4g} delta={c['delta']:.4g} cond(Psi)={c['basis_condition_number']:.3g} "
             f"Lambda1={c['Lambda1']:.4g} Lambda2={c['Lambda2']:.4g}",
             f"residual bound |e1| <= {number_text(c['residual_bound_e1'])} rad (empirical Lambda: "
             f"{number_text(c['empirical_residual_bound_e1'])}); observed after Tc "
             f"{number_text(result.observed_max_abs_error_after_Tc)}",
             "gaps: " + ", ".join(f"max|{k}|={v:.4g}" for k, v in result.gaps.items())]
    status = result.fit_status
    if status:
        lines.append("fits (CLARABEL): " + ("every fit optimal" if status["all_optimal"] else
                     "; ".join(f"joint {i + 1}: minimax {m}, chosen point {b}, {bad}/{n} trade-off fits inaccurate"
                               for i, (m, b, bad, n) in enumerate(zip(status["minimax"], status["best"],
                                                                      status["tradeoff_inaccurate"],
                                                                      status["tradeoff_fits"])))))
    lines.append(f"settling: Tc={s['Tc']:g}, Theorem 1's bound={s['guaranteed']:.4g} s, physical lower bound="
                 f"{_number(s['physical_lower_bound'], '.3g')} s, fraction of runs settling within "
                 f"tol by Tc={s['fraction_meeting_Tc']:.3g} ({s['samples']} Monte Carlo samples"
                 + (f", {s['never_settled']} never settled, {s['diverged']} diverged" if "never_settled" in s else "")
                 + ")")
    lines += [f"arm: {warning}" for warning in result.arm_warnings]
    if result.first_failure:
        lines.append(f"first failing claim: {result.first_failure}")
    for line in lines:
        print_paragraph(console, clean_text(line), indent=2, hanging=4)


def audit_command(
    scenario: str = typer.Argument(..., help="Bundled scenario name or path to a TOML file."),
    samples: int = typer.Option(200, "--samples", help="Monte Carlo initial states (0: none)."),
    seed: int = typer.Option(0, "--seed", help="Seed of the Monte Carlo draw (an integer >= 0)."),
    out: Path = typer.Option(None, "--out", help="Directory for the CSV tables, audit.json and the PNG figures "
                             "(default pptnc-runs/audit/<scenario>)."),
    tol: float = typer.Option(0.01, "--tol", parser=angle("--tol"), metavar="ANGLE", help="Settling tolerance on |e1| (rad; or 0.5deg, 2mrad)."),
    as_json: bool = typer.Option(False, "--json", help="Print the JSON object (with the files written)."),
    eta_update: str = typer.Option(None, "--eta-update",
                                   help="Digital scheme of eta: held | implicit | explicit (overrides the file)."),
    sigma_update: str = typer.Option(None, "--sigma-update",
                                     help="Digital scheme of sigma_hat (default: the eta scheme)."),
    attribute: bool = typer.Option(False, "--attribute",
                                   help="Replay the starts that do not settle (nominal and Monte Carlo) on the "
                                        "law's converged reference: discretization, law, or cannot tell."),
    attribute_budget: float = typer.Option(300.0, "--attribute-budget",
                                           help="Wall-time budget of the reference of --attribute in s."),
    figures: bool = typer.Option(True, "--figures/--no-figures", help="Write the PNG figures."),
):
    """Audit Theorem 1: every proof step pointwise, the constants, the settling claims.

    Writes the tables (steps, gaps, the sigma-delta trade-off, the Monte Carlo
    members), audit.json and the figures into the output directory, as one
    set: an interrupted audit leaves the previous audit's files as they were.
    """
    import warnings

    from pptnc_proof.analysis.audit import audit
    from pptnc_proof.analysis.run_verdict import audit_attribution
    from pptnc_proof.cli.common import StageProgress, check_seed, make_console, print_paragraph, print_written
    from pptnc_proof.errors import InputError
    from pptnc_proof.input.params import check_resources
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.output import RunOutputs, output_dir, safe_stem

    check_seed(seed)
    if isinstance(samples, bool) or samples < 0:
        raise InputError(f"--samples must be >= 0, got {samples}", code="out-of-range")
    if not (math.isfinite(tol) and tol > 0):
        raise InputError(f"--tol must be a finite number > 0, got {tol!r}", code="out-of-range")
    from pptnc_proof.cli.common import scheme_overrides

    resolved = resolve_scenario(scenario).with_simulation(**scheme_overrides(eta_update, sigma_update))
    check_resources(resolved, batch=max(samples, 1), what=f"the audit's Monte Carlo batch of {samples} states")
    stem = safe_stem(resolved.name)
    out_dir = output_dir(out, "audit", stem)
    stages = audit_stages(resolved.n_joints or 2, samples, attribute, attribute_budget, figures)
    budget = f"--attribute-budget {attribute_budget:g} s" if attribute else None
    with StageProgress(f"audit {resolved.name}", stages=stages, estimate=budget) as progress, \
            warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # solver accuracy is reported in the fit status
        result = audit(resolved, samples=samples, seed=seed, tol=tol, progress=progress, proof=True)
        document = result.to_json()
        if attribute:
            progress("replaying the starts that do not settle on the law's converged reference")
            document["attribution"] = audit_attribution(resolved, result, tol, attribute_budget)
        progress("writing tables and figures" if figures else "writing tables")
        with RunOutputs(out_dir, "audit", "audit") as run:
            write_tables(result, run)
            if figures:
                write_figures(result, run)
            files = run.commit()
    if as_json:
        typer.echo(json.dumps(dict(document, files=files)))
    else:
        console = make_console()
        _print_summary(result, console)
        if attribute:
            print_paragraph(console, attribution_line(document["attribution"]).strip(), indent=2, hanging=4)
        print_written(files, console)
    if not result.holds or result.vacuous:
        if not as_json:
            print_paragraph(make_console(stderr=True), f"claim fails: {result.first_failure}", hanging=2)
        raise typer.Exit(1)


#: Relative cost of the audit's stages, in seconds measured on this project's 2-core machine (``pptnc audit`` of
#: paper-2dof-tuned and paper-9dof-tuned, 20 and 60 samples): per joint for the network fits, per sample and joint
#: for the Monte Carlo settling, the proof check (the general-mode prover) about 20 s when its result cache is empty
#: (reused from the cache it takes a fraction of a second, and the estimate then ends early).
AUDIT_STAGE_SECONDS = {"nominal simulation": 2.0, "network fits per joint": 1.5, "proof steps": 0.2,
                       "settling per sample and joint": 0.01, "proof check": 20.0, "writing tables and figures": 3.0,
                       "writing tables": 0.3}


def audit_stages(n, samples, attribute=False, attribute_budget=300.0, figures=True):
    """The audit's stages and their expected share of the time, for :class:`~pptnc_proof.cli.common.StageProgress`.

    Parameters
    ----------
    n : int
        Joints.
    samples : int
        Monte Carlo starts.
    attribute : bool, optional
        With ``--attribute``: its replay, weighted by half its wall-time budget.
    attribute_budget : float, optional
    figures : bool, optional
        The figures are written (``--figures``): the last stage is "writing tables and figures", else
        "writing tables".

    Returns
    -------
    dict of str to float
    """
    w = AUDIT_STAGE_SECONDS
    stages = {"nominal simulation": w["nominal simulation"], "network fits": w["network fits per joint"] * n,
              "proof steps": w["proof steps"], "settling": w["settling per sample and joint"] * samples * n + 0.2,
              "proof check": w["proof check"]}
    if attribute:
        stages["replaying the starts that do not settle on the law's converged reference"] = attribute_budget / 2
    last = "writing tables and figures" if figures else "writing tables"
    stages[last] = w[last]
    return stages


def attribution_line(data):
    """One line: how many starts settle and whose failures the others are.

    Parameters
    ----------
    data : dict
        :func:`pptnc_proof.analysis.run_verdict.audit_attribution`.

    Returns
    -------
    str
    """
    counts = data["counts"]
    system = data["implementation"]["system"]
    return (f"  attribution ({system}): {counts['settles']} settle; of the others, {counts['discretization']} are "
            f"discretization failures (the law's converged reference settles), {counts['law']} fail under the law "
            f"too, {counts['cannot tell']} cannot be told (reference not converged)")


def register(app):
    """Add ``audit`` to the ``pptnc`` app.

    Parameters
    ----------
    app : typer.Typer
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "audit", audit_command, {
        0: "every claim holds and the residual bound is not vacuous (finite and < pi rad on |e1|)",
        1: "a claim fails or the bound is vacuous (the message names the first failing step)",
        2: "bad input or an output directory that cannot be written", 3: "the nominal run diverges",
        130: "interrupted (the previous audit's files are kept)"})
