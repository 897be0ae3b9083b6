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

import csv
import json
from pathlib import Path

import typer

__all__ = ["register", "audit_command", "write_tables", "write_figures"]


def _write_csv(path, header, rows):
    """Write one CSV table."""
    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)


def write_tables(result, out):
    """Write ``steps.csv``, ``gaps.csv``, ``tradeoff.csv``, ``monte_carlo.csv`` and ``audit.json``.

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult
    out : pathlib.Path
        Output directory (created).

    Returns
    -------
    list of pathlib.Path
    """
    out.mkdir(parents=True, exist_ok=True)
    data = result.to_json()
    keys = list(data["steps"][0])
    _write_csv(out / "steps.csv", keys, [[step[k] for k in keys] for step in data["steps"]])
    _write_csv(out / "gaps.csv", ["term", "max_abs"], [[g["term"], g["max_abs"]] for g in data["gaps"]])
    rows = []
    for i, joint in enumerate(result.tradeoff["joints"]):
        for k in range(len(joint["sigma_max"])):
            rows.append([i, joint["sigma_max"][k], joint["sigma"][k], joint["delta"][k],
                         joint["residual_bound_e1"][k], k == joint["best"]])
    _write_csv(out / "tradeoff.csv", ["joint", "sigma_max", "sigma", "delta", "residual_bound_e1", "best"], rows)
    written = [out / name for name in ("steps.csv", "gaps.csv", "tradeoff.csv")]
    mc = result.monte_carlo
    if mc is not None:
        settle = mc.member_settling()
        n = mc.q0.shape[1]
        header = (["member"] + [f"q0_{i}" for i in range(n)] + [f"dq0_{i}" for i in range(n)]
                  + ["diverged", "divergence_time", "settling_time", "saturated_fraction", "max_abs_error_after_Tc"])
        _write_csv(out / "monte_carlo.csv", header,
                   [[m, *mc.q0[m], *mc.dq0[m], bool(mc.diverged[m]), mc.divergence_time[m], settle[m],
                     mc.saturated_fraction[m], mc.max_abs_error_after_Tc[m]] for m in range(mc.samples)])
        written.append(out / "monte_carlo.csv")
    (out / "audit.json").write_text(json.dumps(data, indent=2), encoding="utf-8")
    return written + [out / "audit.json"]


def write_figures(result, out):
    """Save every figure of :func:`pptnc_proof.presentation.audit_figures.all_figures` as PNG.

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult
    out : pathlib.Path

    Returns
    -------
    list of pathlib.Path
    """
    from pptnc_proof.presentation.audit_figures import all_figures

    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for stem, figure in all_figures(result).items():
        path = out / f"{stem}.png"
        figure.savefig(path, dpi=110)
        paths.append(path)
    return paths


def _step_line(step):
    """One proof step or claim: what was tested, over how many samples or runs, and the proof's verdict."""
    from pptnc_proof.analysis.checker.report import number_text

    if step.equation in ("settling within tol by Tc", "residual bound by Tc"):
        runs = step.samples // max(1, step.margins.shape[-1]) if step.margins.ndim > 1 else step.samples
        count = step.margins.shape[0] if step.margins.ndim > 1 else runs
        return (f"  {step.equation:<26} {step.verdict:<12} met by {step.holds_fraction:.1%} of {count} run(s) "
                f"(simulated): {step.description}")
    return (f"  {step.equation:<26} {step.verdict:<12} at {step.holds_fraction:7.2%} of {step.samples} sampled "
            f"(t, joint) pairs, worst margin {number_text(step.worst_margin, '.3g')} at t={step.worst_time:g}s "
            f"joint {step.worst_joint + 1}" + (f", tightness {step.tightness:.3g}" if step.tightness else "")
            + f"; proof: {step.proof}")


def _summary(result):
    """A few human-readable lines: what was tested, on which system, with which evidence."""
    from pptnc_proof.analysis.checker.report import clean_text, number_text

    c, s = result.constants, result.settling
    ok = result.holds and not result.vacuous
    head = ("every claim tested holds on these runs (sampled and simulated evidence, not a proof)" if ok else
            "a claim fails on these runs")
    lines = [f"audit of {result.scenario}: {head}", f"  system simulated: {s.get('system', 'n/a')}"]
    lines += [_step_line(step) for step in result.step_results]
    lines.append(f"  sigma={c['sigma']:.4g} delta={c['delta']:.4g} cond(Psi)={c['basis_condition_number']:.3g} "
                 f"Lambda1={c['Lambda1']:.4g} Lambda2={c['Lambda2']:.4g}")
    lines.append(f"  residual bound |e1| <= {number_text(c['residual_bound_e1'])} rad (empirical Lambda: "
                 f"{number_text(c['empirical_residual_bound_e1'])}); observed after Tc "
                 f"{number_text(result.observed_max_abs_error_after_Tc)}")
    lines.append("  gaps: " + ", ".join(f"max|{k}|={v:.4g}" for k, v in result.gaps.items()))
    physical = s["physical_lower_bound"]
    lines.append(f"  settling: Tc={s['Tc']:g}, Theorem 1's bound={s['guaranteed']:.4g} s, physical lower bound="
                 f"{'n/a' if physical is None else format(physical, '.3g')} s, fraction of runs settling within "
                 f"tol by Tc={s['fraction_meeting_Tc']:.3g} ({s['samples']} Monte Carlo samples"
                 + (f", {s['never_settled']} never settled, {s['diverged']} diverged" if "never_settled" in s else "")
                 + ")")
    for warning in result.arm_warnings:
        lines.append(f"  arm: {warning}")
    if result.first_failure:
        lines.append(f"  first failing claim: {result.first_failure}")
    return clean_text("\n".join(lines))


def audit_command(
    scenario: str = typer.Argument(..., help="Bundled scenario name or path to a TOML file."),
    samples: int = typer.Option(200, "--samples", help="Monte Carlo initial states (0: none)."),
    seed: int = typer.Option(0, "--seed", help="Seed of the Monte Carlo draw."),
    out: Path = typer.Option(None, "--out", help="Directory for CSV tables and PNG figures."),
    tol: float = typer.Option(0.01, "--tol", help="Settling tolerance on |e1| (rad)."),
    as_json: bool = typer.Option(False, "--json", help="Print the JSON object."),
):
    """Audit Theorem 1: every proof step pointwise, the constants, the settling claims."""
    import warnings

    from pptnc_proof.analysis.audit import audit
    from pptnc_proof.input.scenarios import resolve_scenario

    resolved = resolve_scenario(scenario)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # solver accuracy is reported in the fit status
        result = audit(resolved, samples=samples, seed=seed, tol=tol)
    if out is not None:
        write_tables(result, out)
        write_figures(result, out)
    if as_json:
        typer.echo(json.dumps(result.to_json()))
    else:
        typer.echo(_summary(result))
    if not result.holds or result.vacuous:
        if not as_json:
            typer.echo(f"claim fails: {result.first_failure}", err=True)
        raise typer.Exit(1)


def register(app):
    """Add ``audit`` to the ``pptnc`` app.

    Parameters
    ----------
    app : typer.Typer
    """
    app.command("audit")(audit_command)
