"""Turn computed :class:`~pptnc_proof.presentation.report.results.VariantResult` objects into
the template context of ``report.tex.j2``.

Pure functions from JSON-shaped data to rows of cells. Every number is
formatted with :func:`~pptnc_proof.presentation.report.latex.format_number` (four
significant digits), every user string is escaped when the template prints
it, and LaTeX made here is marked :class:`~pptnc_proof.presentation.report.latex.LatexSafe`.
"""

import re

from pptnc_proof.presentation.report.latex import LatexSafe, escape_latex, format_interval, format_number, format_plain

__all__ = [
    "HYPOTHESES",
    "SIMULATION_FIGURES",
    "AUDIT_FIGURES",
    "SETTLING_FIGURES",
    "mark",
    "hypothesis_rows",
    "parameter_rows",
    "constant_rows",
    "gamma_finding",
    "summary_rows",
    "findings",
    "provenance_rows",
    "provenance_note",
    "audit_block",
    "proof_block",
    "settling_rows",
    "figure_rows",
    "worst_member_rows",
    "lemma_rows",
    "formula_rows",
    "system_name",
    "fidelity_block",
    "experiment_block",
    "report_context",
]

#: The hypotheses of Theorem 1 (the checker's codes), with the condition in words.
HYPOTHESES = (
    ("p-range", "p", "0 < p < 1"),
    ("q-range", "q", "q > 1"),
    ("phi-range", "phi", "0 < φ < 1"),
    ("rho-range", "rho", "0 < ρ < (2/3)^(3/2) ≈ 0.5443"),
    ("gain-nonpositive", "k1 k2 c1 c2 a l1 l2 r1 r2 lam Tc", "all gains > 0"),
    ("beta-nonpositive", "c1, c2, r2, rho", "β = min{2 c_min, 2 r2 − 4.5 ρ^(4/3) r2} > 0"),
    ("gamma-not-finite", "p, q, phi", "γ (28) and γ_required finite and > 0"),
    ("settling-bound-exceeds-Tc", "p, q, Tc", "Theorem 1's own settling bound T_c·γ_required/γ ≤ T_c"),
)

#: Simulation figures: kind, caption.
SIMULATION_FIGURES = (
    ("tracking", "Joint positions q and references q_d (nominal initial state)."),
    ("errors", "Tracking errors e1 = q − q_d; the dashed line marks T_c."),
    ("torques", "Applied torques sat(τ) and the torque limits ±τ_max (20)."),
    ("sigma_hat", "The adaptive estimate σ̂ (30) [recon]."),
    ("network", "The network term of (37) next to the function F(Z) (29) [recon] it stands for."),
    ("end_effector", "End-effector position and attitude errors."),
)

#: Audit figures: kind, caption.
AUDIT_FIGURES = (
    ("lyapunov", "V(t) against the right-hand side of (62) [recon], log scale."),
    ("margins", "Margin of each proof step over time (negative: the step fails there)."),
    ("tradeoff", "The σ–δ trade-off of the network fit: δ against σ_max = ‖W‖²."),
    ("residual", "The residual bound on |e1| against the observed |e1|."),
)

#: Monte Carlo figures: kind, caption.
SETTLING_FIGURES = (
    ("settling", "Monte Carlo settling times, with T_c, Theorem 1's settling bound and the physical "
                           "lower bound marked."),
)

_SAFE_FILE = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]*\.pdf")
_MARKS = {True: r"\ok{}", False: r"\fail{}", "warning": r"\warn{}", "info": r"\textit{i}"}


def mark(state):
    """The table mark of a condition state.

    Parameters
    ----------
    state : bool or str
        True (holds), False (violated), ``"warning"`` or ``"info"``.

    Returns
    -------
    LatexSafe
        ``\\ok{}`` (a check mark), ``\\fail{}`` (×), ``\\warn{}`` (!) or an italic i.
    """
    return LatexSafe(_MARKS[state])


def _first(values):
    """The largest entry of a list of numbers (ignoring None), or the number itself."""
    if isinstance(values, (list, tuple)):
        present = [v for v in values if v is not None]
        return max(present) if present else None
    return values


def _hypothesis_values(code, controller, constants):
    """The values a hypothesis is about, as text (empty without a controller)."""
    if controller is None:
        return ""
    c = controller
    if code in ("p-range", "q-range", "phi-range", "rho-range"):
        name = code.split("-")[0]
        return f"{name} = {format_plain(getattr(c, name))}"
    if code == "gain-nonpositive":
        gains = [v for key in ("k1", "k2", "c1", "c2") for v in getattr(c, key)]
        gains += [getattr(c, key) for key in ("a", "l1", "l2", "r1", "r2", "lam", "Tc")]
        return f"smallest = {format_plain(min(gains))}"
    if code == "beta-nonpositive":
        return f"β = {format_plain(constants.get('beta'))}"
    if code == "gamma-not-finite":
        return f"γ = {format_plain(constants.get('gamma'))}, γ_required = {format_plain(constants.get('gamma_required'))}"
    return f"{format_plain(constants.get('guaranteed_settling_time'))} s vs T_c = {format_plain(constants.get('Tc'))} s"


def hypothesis_rows(check, controller=None):
    """Rows of the hypotheses table: every hypothesis, then every other finding.

    Parameters
    ----------
    check : dict
        ``pptnc check --json`` object.
    controller : pptnc_proof.input.params.ControllerParams, optional
        When given, each holding hypothesis shows the values it is about.

    Returns
    -------
    list of dict
        ``{"mark", "code", "parameter", "message", "suggestion"}``.
    """
    violated = {}
    for finding in check["violations"]:
        violated.setdefault(finding["code"], []).append(finding)
    rows = []
    for code, parameter, condition in HYPOTHESES:
        for finding in violated.pop(code, []) or [None]:
            if finding is None:
                values = _hypothesis_values(code, controller, check["constants"])
                rows.append({"mark": mark(True), "code": code, "parameter": parameter,
                             "message": f"holds: {condition}" + (f" ({values})" if values else ""),
                             "suggestion": ""})
            else:
                rows.append({"mark": mark(False), "code": code, "parameter": finding["parameter"],
                             "message": finding["message"], "suggestion": finding["suggestion"]})
    for findings_of_code in violated.values():
        for finding in findings_of_code:
            rows.append({"mark": mark(False), **_finding_cells(finding)})
    for finding in check["warnings"]:
        state = "info" if finding.get("severity") == "info" else "warning"
        rows.append({"mark": mark(state), **_finding_cells(finding)})
    return rows


def _finding_cells(finding):
    """The code/parameter/message/suggestion cells of a checker finding."""
    return {key: finding.get(key, "") for key in ("code", "parameter", "message", "suggestion")}


def _value_text(value):
    """A parameter value (number, tuple of numbers, string) as LaTeX."""
    if isinstance(value, (list, tuple)):
        return LatexSafe(", ".join(_value_text(v) for v in value))
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return format_number(value, digits=6)
    return escape_latex(value)


def _parameter_table(scenario):
    """(section, key, value) of one scenario, in the parameter file's order."""
    from dataclasses import fields

    rows = []
    for section in ("controller", "network", "initial", "simulation", "bounds"):
        part = getattr(scenario, section)
        for f in fields(part):
            rows.append((section, f.name, getattr(part, f.name)))
    arm = scenario.arm
    if arm is not None:
        rows.append(("arm", "model", arm.model if arm.model else "urdf: " + _base_name(arm.urdf)))
        rows.append(("arm", "tau_max", arm.tau_max))
        for key, value in arm.parameters.items():
            rows.append(("arm", key, value))
        for i, event in enumerate(arm.events):
            changes = "; ".join(f"{k} = {_value_text(v)}" for k, v in event.parameters.items())
            rows.append(("arm", f"event {i + 1}", LatexSafe(f"t > {format_plain(event.time)} s: ")
                         + escape_latex(changes)))
    rows.append(("reference", "q_d", scenario.reference.q_d))
    rows.append(("disturbance", "tau_d", scenario.disturbance.tau_d))
    rows.append(("disturbance", "d_bar", scenario.disturbance.d_bar))
    return rows


def _base_name(path):
    """The base name of a path (reports never print machine paths)."""
    from pathlib import Path

    return Path(path).name if path else ""


def parameter_rows(variants):
    """Rows of the parameter table, one column per variant.

    Parameters
    ----------
    variants : list of VariantResult

    Returns
    -------
    list of dict
        Section headings ``{"section": name}`` and rows ``{"section": None, "label", "cells"}``.
    """
    tables = [_parameter_table(v.scenario) for v in variants]
    keys = []
    for table in tables:
        for section, key, _ in table:
            if (section, key) not in keys:
                keys.append((section, key))
    lookup = [{(s, k): val for s, k, val in table} for table in tables]
    rows, current = [], None
    for section, key in keys:
        if section != current:
            rows.append({"section": f"[{section}]", "label": "", "cells": []})
            current = section
        cells = [_value_text(table.get((section, key))) if (section, key) in table else LatexSafe("--")
                 for table in lookup]
        rows.append({"section": None, "label": key, "cells": cells})
    return rows


def _constant_cell(value, ball=None):
    """A constant's value, with its certified enclosure underneath when known."""
    text = format_number(value)
    if ball:
        text = LatexSafe(text + r"\newline{\footnotesize " + format_interval(ball["lower"], ball["upper"], 12) + "}")
    return text


_CONSTANTS = (
    ("alpha", r"$\alpha = \min\{2^{3/4}k_{min}, r_1\}$"),
    ("beta", r"$\beta$"),
    ("gamma", r"$\gamma$ (28) \recon"),
    ("s", r"$s = \gamma/T_c$ (loop-gain factor)"),
    ("gamma_required", r"$\gamma_{required} = \bar\gamma(\alpha, \beta/3, 3/4, 2, \varphi)$ for (62)"),
    ("guaranteed_settling_time", r"Theorem 1's settling bound $T_c\gamma_{required}/\gamma$ [s]"),
    ("Tc", r"$T_c$ [s]"),
    ("m_p", r"$m_p$"),
    ("m_q", r"$m_q$"),
)


def constant_rows(variants):
    """Rows of the constants table (check values, arb enclosures where certified).

    Parameters
    ----------
    variants : list of VariantResult

    Returns
    -------
    list of dict
        ``{"label", "cells"}``.
    """
    rows = []
    for key, label in _CONSTANTS:
        cells = []
        for v in variants:
            ball = (v.certified or {}).get(key)
            cells.append(_constant_cell(v.check["constants"].get(key), ball))
        rows.append(_row(label, cells))
    rows.append(_row(r"$\bar\Delta = \tau_{max}(1-\tanh 1)$ (largest joint) \recon",
                     [format_number(_first(v.check["constants"].get("Delta_bar"))) for v in variants]))
    rows.append(_loop_gain_row(variants))
    return rows


def _loop_gain(variant):
    """``s · max k1`` of a variant (the loop gain of the e1 loop)."""
    s = variant.check["constants"].get("s")
    return None if s is None else s * max(variant.scenario.controller.k1)


def _loop_gain_row(variants):
    """The ``s · max k1`` row of the constants and summary tables."""
    return _row(r"loop gain $s \cdot \max k_1$", [format_number(_loop_gain(v)) for v in variants])


def gamma_finding(constants):
    """The γ finding in one sentence (the finding under (62), docs/reconstruction.md).

    Parameters
    ----------
    constants : dict
        ``constants`` of ``pptnc check --json``.

    Returns
    -------
    LatexSafe
    """
    g, g_req = constants.get("gamma"), constants.get("gamma_required")
    t, tc = constants.get("guaranteed_settling_time"), constants.get("Tc")
    if None in (g, g_req, t, tc):
        return LatexSafe("γ or γ_required is not computable for these parameters (see the hypotheses).")
    head = (rf"$\gamma = {format_plain(g)}$ is computed with the user's $p, q$, but (62) has the powers 3/4 and 2, "
            rf"which need $\gamma_{{required}} = {format_plain(g_req)}$; the settling time the theorem's own argument gives is "
            rf"$T_c\gamma_{{required}}/\gamma = {format_plain(t)}$ s")
    if t > tc:
        return LatexSafe(head + rf", \textbf{{above}} $T_c = {format_plain(tc)}$ s: the claimed $T_c$ is not "
                                "reached even by the theorem's own bound (a violation).")
    return LatexSafe(head + rf" $\le T_c = {format_plain(tc)}$ s (conservative by a factor "
                            rf"{format_plain(tc / t, 3)}).")


def _audit_get(variant, *keys):
    """A nested value of a variant's audit JSON, or None."""
    value = variant.audit
    for key in keys:
        if not isinstance(value, dict):
            return None
        value = value.get(key)
    return value


def _max_metric(variant, key):
    """The largest per-joint value of a metric of the nominal run, or None."""
    if not variant.metrics:
        return None
    values = [m.get(key) for m in variant.metrics if m.get(key) is not None]
    return max(values) if values else None


def _yes_no(value):
    """A mark for a boolean (None: not available)."""
    return LatexSafe("--") if value is None else mark(bool(value))


def _row(label, cells):
    """A table row: a LaTeX label made by the package and its cells."""
    return {"label": LatexSafe(label), "cells": cells}


def _ladder_cell(check, name):
    """One level of a variant's verdict ladder as a table cell: mark and status (and counts for empirical)."""
    level = (check.get("ladder") or {}).get(name)
    if level is None:
        return LatexSafe("--")
    status = level["status"]
    if not level["ran"]:
        return escape_latex(status)
    head = mark(False) if level["fails"] else (mark("warning") if status == "not covered" else mark(True))
    text = status
    if name == "empirical":
        details = level.get("details") or {}
        text = (f"{details.get('counterexample_count', 0)} counterexample(s) in {details.get('trajectories')} "
                "trajectories (simulated, not a proof)")
    return LatexSafe(head + " " + escape_latex(text))


def _covered(variant):
    """True when the proof covers the variant's plant (the word "guaranteed" is allowed then)."""
    return ((variant.check.get("ladder") or {}).get("coverage") or {}).get("status") == "covered"


def summary_rows(variants):
    """The side-by-side summary table: the verdict ladder of every variant, then the numbers.

    Parameters
    ----------
    variants : list of VariantResult

    Returns
    -------
    list of dict
        ``{"label", "cells"}``.
    """
    row = _row
    return [
        row("scenario", [LatexSafe(r"\texttt{" + escape_latex(v.scenario.name) + "}") for v in variants]),
        row("mode, step", [escape_latex(f"{v.scenario.simulation.mode}, ") + format_number(v.scenario.simulation.dt)
                           + LatexSafe(" s") for v in variants]),
        row("hypotheses (Theorem 1 as stated; exact)", [_ladder_cell(v.check, "hypotheses") for v in variants]),
        row("proof covers this plant", [_ladder_cell(v.check, "coverage") for v in variants]),
        row("practical checks (sampled loops at the control period, torque; sampled)",
            [_ladder_cell(v.check, "practical") for v in variants]),
        row("empirical falsification of the file's implementation", [_ladder_cell(v.check, "empirical")
                                                                     for v in variants]),
        _loop_gain_row(variants),
        row(r"crude chattering floor $(s k_1 h/2)^2$ [rad]",
            [format_number(_first(v.check["constants"].get("chattering_floor_e1_crude"))) for v in variants]),
        row("guaranteed settling time [s]" if all(_covered(v) for v in variants) else
            "Theorem 1's settling bound [s] (unproved where the proof does not cover the plant)",
            [format_number(v.check["constants"].get("guaranteed_settling_time")) for v in variants]),
        row("audit: every claim tested holds on the simulated runs (sampled)",
            [_yes_no(_audit_get(v, "holds")) for v in variants]),
        row(r"audit: residual bound not vacuous ($< \pi$ rad)",
            [_yes_no(None if v.audit is None else not v.audit.get("vacuous")) for v in variants]),
        row(r"observed $\max|e_1|$ after $T_c$ [rad]",
            [format_number(_audit_get(v, "observed_max_abs_error_after_Tc")) for v in variants]),
        row(r"certified residual bound on $|e_1|$ [rad]",
            [format_number(_audit_get(v, "constants", "residual_bound_e1")) for v in variants]),
        row("saturated fraction (worst joint)", [format_number(_max_metric(v, "saturated_fraction")) for v in variants]),
        row(r"Monte Carlo: fraction settling by $T_c$",
            [format_number(_audit_get(v, "settling", "fraction_meeting_Tc")) for v in variants]),
    ]


def _verbatim_lines(text):
    """Multi-line text (e.g. a TOML snippet) as escaped typewriter lines."""
    lines = [r"\texttt{" + (escape_latex(line) or "~") + "}" for line in text.strip().splitlines()]
    return LatexSafe(r"{\small " + r"\\ ".join(lines) + "}")


def findings(variants):
    """The paragraphs under the summary: what fails, why, and what to use instead.

    Parameters
    ----------
    variants : list of VariantResult

    Returns
    -------
    list of LatexSafe
    """
    out = []
    for v in variants:
        head = LatexSafe(r"\textbf{" + escape_latex(v.label) + ".} ")
        ladder = escape_latex("Verdict ladder: " + v.check.get("summary", "") + ".")
        if v.check["violations"]:
            listed = "; ".join(f"{f['code']}: {f['message']}" for f in v.check["violations"])
            out.append(LatexSafe(head + ladder + " The checker finds " + format_number(len(v.check["violations"]))
                                 + " violation(s): " + escape_latex(listed) + "."))
        else:
            out.append(LatexSafe(head + ladder))
        if v.failure:
            out.append(LatexSafe(escape_latex(v.failure)))
        elif v.audit is not None:
            out.append(audit_verdict(v))
        block = fidelity_block(v)
        if block is not None:
            out.append(LatexSafe(block["verdict"]))
        if v.suggestion:
            out.append(LatexSafe(r"\texttt{" + escape_latex("pptnc check --suggest") + r"} proposes for \texttt{"
                                 + escape_latex(v.scenario.name)
                                 + r"}:\\ " + _verbatim_lines(v.suggestion)))
    return out


def audit_verdict(variant):
    """One sentence: does the audit hold, is the bound vacuous, what fails first.

    Parameters
    ----------
    variant : VariantResult

    Returns
    -------
    LatexSafe
    """
    audit = variant.audit
    bound = _audit_get(variant, "constants", "residual_bound_e1")
    if audit.get("holds") and not audit.get("vacuous"):
        return LatexSafe("The audit finds every claim of the proof holding on the simulated trajectories, with a "
                         "residual bound on $|e_1|$ of " + format_plain(bound) + " rad.")
    parts = []
    if audit.get("holds"):
        parts.append("every proof step holds pointwise on the data")
    failing = [s for s in audit.get("steps", []) if s.get("holds_fraction") is not None and s["holds_fraction"] < 1]
    if failing:
        first = failing[0]
        parts.append(f"the first failing step is {first['equation']} ({first['description']}), holding on a "
                     f"fraction {format_plain(first['holds_fraction'])} of the samples")
    if audit.get("vacuous"):
        parts.append(f"the residual bound is vacuous (|e1| <= {format_plain(bound)} rad is not below pi rad)")
    if audit.get("first_failure"):
        parts.append(f"first failing claim: {audit['first_failure']}")
    return LatexSafe("The audit does not certify this design: " + escape_latex("; ".join(parts)) + ".")


def provenance_rows(variants):
    """Rows of the provenance table.

    Parameters
    ----------
    variants : list of VariantResult

    Returns
    -------
    list of dict
        ``{"label", "cells"}``.
    """
    fields_ = (("toolkit version", "toolkit_version"), ("git revision", "git_revision"),
               ("parameter file", "source"), ("SHA-256 of the file", "sha256"), ("date", "date"),
               ("Monte Carlo seed", "seed"), ("Monte Carlo samples", "samples"), ("mode", "mode"),
               ("step size dt [s]", "dt"), ("RK4 sub-steps", "substeps"), ("duration [s]", "duration"))
    rows = []
    for label, key in fields_:
        cells = []
        for v in variants:
            value = getattr(v.provenance, key)
            if key == "sha256":
                cells.append(LatexSafe(r"\texttt{\footnotesize " + escape_latex(value[:32]) + r"\newline "
                                       + escape_latex(value[32:]) + "}"))
            elif key == "git_revision" and value is None:
                cells.append(LatexSafe("(not a git checkout)"))
            else:
                cells.append(value)
        rows.append({"label": label, "cells": cells})
    return rows


def provenance_note(variants):
    """The sentence under the provenance table: which results this run computed and which it reused.

    Parameters
    ----------
    variants : list of VariantResult

    Returns
    -------
    LatexSafe
    """
    parts = []
    for v in variants:
        revision = v.provenance.git_revision or "(not a git checkout)"
        if v.reused:
            parts.append(f"{v.label}: reused results computed at revision {revision} on {v.provenance.date} "
                         "(from the cache of an earlier run; the SHA-256 of every input file, of the toolkit's "
                         "sources and of the cached results were checked)")
        else:
            parts.append(f"{v.label}: computed by this run (revision {revision}, {v.provenance.date})")
    return LatexSafe("Where the numbers come from --- " + escape_latex("; ".join(parts)) + ". They are computed "
                     "from the parameter files named above (their SHA-256 identifies the exact bytes); the step "
                     "size, integration mode and seeds are those listed. Numbers are printed with four "
                     "significant digits unless stated.")


_STEP_KEYS = ("holds_fraction", "worst_margin", "worst_time")
_RESIDUAL_ROWS = (
    ("sigma", r"$\sigma = \|W\|^2$ at the best point of the $\sigma$--$\delta$ trade-off"),
    ("delta", r"$\delta$ (sup-norm fit error over every sample) at that point"),
    ("basis_condition_number", "condition number of the RBF basis (11 Gaussians, diagonal centres)"),
    ("d_bar", r"$\bar d$"),
    ("Delta_bar", r"$\bar\Delta$ (largest joint)"),
    ("Lambda1", r"$\Lambda_1$ at that point"),
    ("Lambda2", r"$\Lambda_2$ at that point"),
    ("residual_bound_V", r"residual bound on $V$, (7) applied to (62)"),
    ("residual_bound_e1", r"residual bound on $|e_1| \le \sqrt{2V}$ [rad]"),
    ("empirical_Lambda", r"empirical $\Lambda$: smallest constant making (62) hold on the data"),
    ("empirical_residual_bound_e1", r"residual bound on $|e_1|$ with the empirical $\Lambda$ [rad]"),
)
_PER_JOINT_ROWS = (
    ("minimax_sigma", r"minimax fit $W^*$: $\sigma = \|W^*\|^2$"),
    ("minimax_delta", r"minimax fit $W^*$: $\delta$"),
    ("minimax_residual_bound_e1", r"minimax fit $W^*$: bound on $|e_1|$ [rad]"),
    ("sigma", r"best trade-off point: $\sigma$"),
    ("delta", r"best trade-off point: $\delta$"),
    ("residual_bound_e1", r"best trade-off point: bound on $|e_1|$ [rad]"),
    ("zero_W_delta", r"$W = 0$: $\delta = \max|F|$"),
    ("zero_W_residual_bound_e1", r"$W = 0$: bound on $|e_1|$ [rad]"),
    ("empirical_Lambda", r"empirical $\Lambda$"),
    ("empirical_residual_bound_e1", r"empirical $\Lambda$: bound on $|e_1|$ [rad]"),
    ("observed_max_abs_error_after_Tc", r"observed $\max|e_1|$ after $T_c$ [rad]"),
    ("tightness_best", "tightness ratio (best point bound / observed)"),
)
#: Joints per column group of the per-joint audit table.
JOINTS_PER_TABLE = 5


def _step_row(step):
    """One row of the proof-step table (joints printed 1-based), with the proof's verdict for all states."""
    joint = step.get("worst_joint")
    proof = step.get("proof")
    if isinstance(proof, dict):
        proof = proof.get("verdict")
    return {"equation": step["equation"], "description": step["description"], "method": step["method"],
            **{key: format_number(step.get(key)) for key in _STEP_KEYS},
            "worst_joint": format_number(None if joint is None else joint + 1),
            "verdict": step.get("verdict", "") + (" (loose)" if step.get("loose") else ""),
            "proof": (proof or "—").replace(", for all states", "")}


def _counterexample_text(ob):
    """``e1 = 1, eta = 1`` (zeros left out) for a refuted obligation, else an empty string."""
    cex = ob.get("counterexample") or {}
    if ob.get("verdict") != "refuted" or not cex.get("values"):
        return ""
    shown = [f"{k} = {v}" for k, v in cex["values"].items() if v != "0"]
    return ", ".join(shown) or "every variable 0"


def proof_block(variant):
    """The proof-check subsection of one variant (None when the proof check was not run).

    Parameters
    ----------
    variant : VariantResult

    Returns
    -------
    dict or None
        ``{"verdict", "rows", "gap_terms", "counts", "seconds", "proved_means"}``.
    """
    proof = getattr(variant, "proof", None)
    if not proof:
        return None
    rows = []
    first_group = proof["groups"][0]["joints"] if proof.get("groups") else []
    for ob in proof["obligations"]:
        if ob.get("joints") and list(ob["joints"]) != list(first_group):
            continue  # the first joint group stands for the table; the verdict names every group
        rows.append({"equation": ob["equation"], "id": ob["id"], "method": ob["method"], "verdict": ob["verdict"],
                     "counterexample": _counterexample_text(ob), "seconds": format_number(ob.get("seconds"))})
    counts = proof.get("counts", {})
    return {"verdict": proof["verdict"], "rows": rows, "proved_means": proof.get("proved_means", ""),
            "gap_terms": [{"name": g["name"], "assumption": g["extra_assumption"]}
                          for g in proof.get("derivative", {}).get("gap_terms", [])],
            "counts": ", ".join(f"{counts.get(k, 0)} {k}" for k in ("proved", "refuted", "unknown", "assumed")),
            "seconds": format_number(proof.get("seconds"))}


def _per_joint_tables(per_joint):
    """The per-joint σ–δ/residual table, split into groups of :data:`JOINTS_PER_TABLE` joints."""
    n = max((len(v) for v in per_joint.values() if isinstance(v, list)), default=0)
    tables = []
    for start in range(0, n, JOINTS_PER_TABLE):
        joints = list(range(start, min(start + JOINTS_PER_TABLE, n)))
        rows = []
        for key, label in _PER_JOINT_ROWS:
            values = per_joint.get(key)
            if not isinstance(values, list):
                continue
            rows.append(_row(label, [format_number(values[j] if j < len(values) else None) for j in joints]))
        tables.append({"joints": [j + 1 for j in joints], "rows": rows})
    return tables


def audit_block(variant):
    """The audit subsection of one variant (None when the audit is missing).

    Parameters
    ----------
    variant : VariantResult

    Returns
    -------
    dict or None
        ``{"verdict", "steps", "gaps", "residual_rows", "per_joint", "notes", "tightness"}``.
    """
    audit = variant.audit
    if audit is None:
        return None
    constants = audit["constants"]
    residual = [{"label": LatexSafe(label), "value": format_number(_first(constants.get(key)))}
                for key, label in _RESIDUAL_ROWS]
    observed = audit.get("observed_max_abs_error_after_Tc")
    residual.append({"label": LatexSafe(r"observed $\max|e_1|$ after $T_c$ [rad]"), "value": format_number(observed)})
    return {"verdict": audit_verdict(variant), "steps": [_step_row(s) for s in audit["steps"]],
            "gaps": [{"term": g["term"], "max_abs": format_number(g["max_abs"])} for g in audit["gaps"]],
            "residual_rows": residual, "per_joint": _per_joint_tables(constants.get("per_joint") or {}),
            "notes": list(audit.get("notes") or []),
            "tightness": _tightness(constants.get("residual_bound_e1"), constants.get("empirical_residual_bound_e1"),
                                    observed)}


def _tightness(bound, empirical, observed):
    """The sentence comparing the certificate's bound with the observed error."""
    if bound is None or observed is None:
        return LatexSafe("The residual bound or the observed error is not available for this run.")
    text = (r"The certificate bounds $|e_1|$ after the settling time by " + format_plain(bound)
            + r" rad; the simulation shows at most " + format_plain(observed) + " rad")
    if observed > 0:
        text += r" (tightness ratio " + format_plain(bound / observed, 3) + ")"
    if empirical is not None:
        text += r". With the smallest constant that makes (62) hold on the data the bound would be " + \
            format_plain(empirical) + " rad"
    return LatexSafe(text + ".")


def settling_rows(variants):
    """The Monte Carlo settling table, one column per variant.

    Parameters
    ----------
    variants : list of VariantResult

    Returns
    -------
    list of dict
        ``{"label", "cells"}``.
    """
    rows = (("Tc", r"$T_c$ [s]"), ("guaranteed", "Theorem 1's settling bound [s]"),
            ("physical_lower_bound", "physical lower bound from the torque limits [s]"),
            ("observed_max", "longest observed settling time [s] (finite ones)"),
            ("fraction_meeting_Tc", r"fraction settling within the tolerance by $T_c$"),
            ("never_settled", "starts that never settled (by the end of the run)"),
            ("diverged", "starts that diverged"), ("samples", "initial states"))
    def value(v, key):
        """A settling number; the longest *finite* settling time for ``observed_max`` (never-settled runs are
        counted in their own row)."""
        if key == "observed_max":
            finite = _audit_get(v, "settling", "settling_quantiles", "q100")
            return finite if finite is not None else _audit_get(v, "settling", key)
        return _first(_audit_get(v, "settling", key))

    out = [_row(label, [format_number(value(v, key)) for v in variants]) for key, label in rows]
    out.append(_row("worst start (diverged or never settled first, else the slowest)",
                    [_worst_start(v) for v in variants]))
    out.append(_row("system simulated", [escape_latex(_audit_get(v, "settling", "system") or "--")
                                         for v in variants]))
    return out


def _worst_start(variant):
    """The worst Monte Carlo start (diverged or never settled first, else the slowest): state and error, or "--"."""
    members = _audit_get(variant, "settling", "worst_members") or []
    if not members:
        return LatexSafe("--")
    m = members[0]
    what = ("diverged" if m.get("diverged") else
            "max |e1| after Tc " + format_plain(m.get("max_abs_error_after_Tc")) + " rad")
    return LatexSafe(r"$q(0)$ = " + _vector_text(m.get("q0")) + r", $\dot q(0)$ = " + _vector_text(m.get("dq0"))
                     + ": " + escape_latex(what))


def _figure_file(name):
    """A figure file name for ``\\includegraphics`` (only names made by ``output.safe_stem`` pass)."""
    if name and _SAFE_FILE.fullmatch(name):
        return LatexSafe(name)
    return None


def _vector_text(values):
    """A short list of numbers (an initial state) as text."""
    if not values:
        return "--"
    return LatexSafe("(" + ", ".join(format_plain(v, 3) for v in values) + ")")


def worst_member_rows(variant, count=5):
    """The Monte Carlo samples that settle last (or never), with their initial state.

    Parameters
    ----------
    variant : VariantResult
    count : int, optional
        How many rows at most.

    Returns
    -------
    list of dict
        ``{"member", "q0", "dq0", "settling_time", "max_error", "saturated", "diverged"}``.
    """
    members = _audit_get(variant, "settling", "worst_members") or []
    return [{"member": format_number(m.get("member")), "q0": _vector_text(m.get("q0")),
             "dq0": _vector_text(m.get("dq0")),
             "settling_time": LatexSafe("never") if m.get("settling_time") is None and not m.get("diverged")
             else format_number(m.get("settling_time")),
             "max_error": format_number(m.get("max_abs_error_after_Tc")),
             "saturated": format_number(m.get("saturated_fraction")),
             "diverged": mark(not m.get("diverged"))} for m in members[:count]]


def figure_rows(variants, kinds):
    """Side-by-side figures: one figure per kind, one panel per variant.

    Parameters
    ----------
    variants : list of VariantResult
    kinds : tuple of (str, str)
        Figure kind and caption.

    Returns
    -------
    list of dict
        ``{"caption", "cells": [{"file", "label", "missing"}]}``; kinds no variant has are left out.
    """
    out = []
    for kind, caption in kinds:
        if not any(kind in v.figures for v in variants):
            continue
        cells = [{"file": _figure_file(v.figures.get(kind)), "label": v.label,
                  "missing": v.failure or "not produced for this run"} for v in variants]
        out.append({"caption": caption, "cells": cells})
    return out


def lemma_rows(obligations):
    """Rows of the lemma table.

    Parameters
    ----------
    obligations : list of (str, lemmas.base.Obligation)
        Lemma name and obligation.

    Returns
    -------
    list of dict
        ``{"lemma", "id", "method", "mark", "detail"}``.
    """
    return [{"lemma": name, "id": ob.id, "method": ob.method, "mark": mark(bool(ob.ok)), "detail": ob.detail}
            for name, ob in obligations]


def formula_rows(expressions):
    """The displayed formulas of Theorem 1, from the sympy objects.

    Parameters
    ----------
    expressions : list of (str, str, sympy.Expr)
        Left-hand side (LaTeX), note, and the expression.

    Returns
    -------
    list of dict
        ``{"latex", "note"}``.
    """
    import sympy

    return [{"latex": LatexSafe(lhs + " = " + sympy.latex(expr)), "note": note} for lhs, note, expr in expressions]


def system_name(simulation):
    """Which system a run of these ``[simulation]`` settings is: the law at a fixed step, or an implementation.

    Parameters
    ----------
    simulation : pptnc_proof.input.params.SimulationSpec

    Returns
    -------
    str
        ``"the 5 ms implementation, scheme implicit"`` or ``"the law (continuous, RK4 at h = 0.005 s)"``.
    """
    if simulation.mode == "digital":
        return f"the {format_plain(simulation.dt * 1e3)} ms implementation, scheme {simulation.scheme}"
    return f"the law (continuous, RK4 at h = {format_plain(simulation.dt)} s)"


def _simulation_note(variant):
    """One sentence on the nominal run of a variant."""
    sim = variant.scenario.simulation
    head = (f"{system_name(sim)}"
            + (f" ({sim.substeps} RK4 sub-steps of the arm per period)" if sim.mode == "digital" else "")
            + f", {format_plain(sim.duration)} s simulated")
    if variant.failure:
        return escape_latex(head + ". " + variant.failure)
    worst = _max_metric(variant, "max_abs_error_after_Tc")
    saturated = _max_metric(variant, "saturated_fraction")
    return escape_latex(head + f"; max |e1| after T_c over the joints: {format_plain(worst)} rad; "
                        f"saturated {format_plain(saturated)} of the time (worst joint).")


def _settling_note(variant):
    """One sentence on the Monte Carlo run of a variant."""
    settling = _audit_get(variant, "settling")
    if not settling:
        return escape_latex(variant.failure or "no Monte Carlo run.")
    return escape_latex(f"{format_plain(settling.get('samples'))} initial states drawn (seed "
                        f"{variant.provenance.seed}) from the box of [initial] around the reference start, "
                        f"simulated as one batch by {system_name(variant.scenario.simulation)}. A start that "
                        "does not settle here is a finding about that system; whether the law itself settles "
                        "from such starts is the subject of the section on the law and its implementations.")


def _fidelity_count(entry):
    """``"settling/samples"`` of a fidelity JSON entry."""
    return f"{entry['settling']}/{entry['samples']}"


def _fidelity_error(value):
    """The worst error after T_c, or "a start diverged"."""
    return "a start diverged" if value is None else format_plain(value) + " rad"


def fidelity_block(variant):
    """The section on the law and its implementations for one variant, or None without a study.

    Parameters
    ----------
    variant : VariantResult

    Returns
    -------
    dict or None
        ``{"label", "name", "intro", "rows", "period_rows", "verdict"}``; rows
        are ``{"system", "settling", "worst", "agrees"}`` (escaped text).
    """
    data = variant.fidelity
    if not data:
        return None
    ref = data["reference"]
    rows = [{"system": escape_latex(ref["system"]), "settling": escape_latex(_fidelity_count(ref["outcome"])),
             "worst": escape_latex(_fidelity_error(ref["outcome"]["worst_error_after_Tc"])),
             "agrees": escape_latex(f"{ref['converged']}/{ref['samples']} converged")}]
    for run in data["schemes"]:
        rows.append({"system": escape_latex(run["system"]), "settling": escape_latex(_fidelity_count(run)),
                     "worst": escape_latex(_fidelity_error(run["worst_error_after_Tc"])),
                     "agrees": escape_latex(f"{run['agrees_with_reference']}/{run['samples']}")})
    period_rows = [{"system": escape_latex(run["system"]), "settling": escape_latex(_fidelity_count(run)),
                    "worst": escape_latex(_fidelity_error(run["worst_error_after_Tc"])),
                    "agrees": escape_latex(f"{run['agrees_with_reference']}/{run['samples']}")}
                   for run in data["periods"]]
    agreement = ref["agreement"]
    intro = (f"{data['samples']} starts: the nominal one, then draws (seed {variant.provenance.seed}) from the box "
             f"of [initial]. The law is the continuous closed loop integrated by classical RK4 (controller states "
             f"in the ODE) at steps halved from T_s/4 until two resolutions agree on every start: settling within "
             f"{format_plain(data['tol'])} rad by T_c, the worst error after T_c (within "
             f"{format_plain(agreement['error_rtol'] * 100)} % + {format_plain(agreement['error_atol'])} rad), "
             f"the settling time (within {format_plain(agreement['settling_atol_s'])} s) and the saturated "
             f"fraction (within {format_plain(agreement['saturation_atol'])}); metrics on the control-period grid. "
             f"Reference: {ref['reason']} after {format_plain(ref['seconds'])} s.")
    failing = [run for run in data["schemes"] if run["discretization_failures"]]
    verdict = (f"Schemes that agree with the law on every start at the scenario's period: "
               f"{', '.join(data['agreeing_schemes']) or 'none'}; the scenario runs {data['default_scheme']}.")
    if failing:
        verdict += " " + "; ".join(f"{run['system']} fails on {len(run['discretization_failures'])} starts where "
                                   "the law settles" for run in failing) + (
            ": those are discretization failures, not counterexamples to Theorem 1.")
    return {"label": variant.label, "name": variant.scenario.name, "intro": escape_latex(intro), "rows": rows,
            "period_rows": period_rows, "verdict": escape_latex(verdict)}


def _degrees(value):
    """An angle in degrees as text, or "--" when not available."""
    return "--" if value is None else format_plain(value) + "°"


def _period_text(dt):
    """A control period in milliseconds (``"5 ms"``)."""
    return format_plain(dt * 1e3) + " ms"


def _experiment_run_row(run):
    """One table row of the experiment study: one design at one control period."""
    if run["max_abs_error_after_deg"] is None:
        target = LatexSafe("--")
    else:
        target = LatexSafe(mark(bool(run["meets_target"])) + " " + ("met" if run["meets_target"] else "not met"))
    if run["s2_orbit_bounded"]:
        ripple = format_number(run["s2_ripple_rad"])
    else:
        ripple = escape_latex("no bounded orbit")
    return {"system": escape_latex(run["system"]),
            "error": format_number(run["max_abs_error_after_deg"]) if run["failure"] is None
            else escape_latex(run["failure"]),
            "target": target, "joint": format_number(run["worst_joint"]),
            "saturated": format_number(run["saturated_fraction"]),
            "practical": escape_latex(run["practical"] or "--"),
            "s2_gain": format_number(run["s2_loop_gain"]), "s2_ripple": ripple}


def _experiment_bound_row(design):
    """The Theorem 1 row of one design: r2, α, β, γ, γ_required, the settling bound against T_c."""
    within = design["bound_within_Tc"]
    hypotheses = escape_latex(f"hypotheses {design['hypotheses'] or 'not evaluated'}")
    if within is None:
        verdict = hypotheses
    else:
        verdict = LatexSafe(mark(bool(within)) + (r" $\le T_c$; " if within else r" $> T_c$; ") + hypotheses)
    return {"design": LatexSafe(r"\texttt{" + escape_latex(design["scenario"]) + "}"),
            "r2": format_number(design["r2"]),
            "alpha": LatexSafe(format_number(design["alpha"]) + " (" + escape_latex(design["alpha_branch"] or "--")
                               + ")"),
            "beta": LatexSafe(format_number(design["beta"]) + " (" + escape_latex(design["beta_branch"] or "--")
                              + ")"),
            "gamma": format_number(design["gamma"]), "gamma_required": format_number(design["gamma_required"]),
            "bound": format_number(design["guaranteed_settling_time"]), "Tc": format_number(design["Tc"]),
            "verdict": verdict}


def _bound_sentence(design):
    """Theorem 1's settling bound of one design against T_c, in one sentence."""
    bound, Tc = design["guaranteed_settling_time"], design["Tc"]
    head = f"{design['scenario']} (r2 = {format_plain(design['r2'])}): "
    if bound is None or Tc is None:
        return head + "Theorem 1's settling bound is not computable (see the checker's hypotheses)."
    branches = (f"α = {format_plain(design['alpha'])} is set by {design['alpha_branch']} and "
                f"β = {format_plain(design['beta'])} by {design['beta_branch']}")
    if bound > Tc:
        return (head + f"Theorem 1's own settling bound T_c·γ_required/γ = {format_plain(bound)} s exceeds "
                f"T_c = {format_plain(Tc)} s (hypotheses level: {design['hypotheses']}); {branches}, and the "
                "bound depends on the gains only through α and β, so a retuning that keeps them (as pptnc tune "
                "does by default, --keep alpha,beta,gamma) keeps the bound.")
    return (head + f"the bound is {format_plain(bound)} s ≤ T_c = {format_plain(Tc)} s ({branches}); the "
            f"hypotheses level: {design['hypotheses']}.")


def _worst_joints_text(design, run, count=3):
    """The joints with the largest errors of a run, with their errors and the share of τ_max their reference needs."""
    per_joint = run["per_joint_deg"] or []
    ratio = design.get("reference_torque_ratio") or []
    order = sorted(range(len(per_joint)), key=lambda j: -per_joint[j])[:count]
    parts = []
    for j in order:
        share = f", reference torque {format_plain(ratio[j] * 100, 3)} % of τ_max" if j < len(ratio) and \
            ratio[j] is not None else ""
        parts.append(f"joint {j + 1}: {_degrees(per_joint[j])}{share}")
    return "; ".join(parts)


def _s2_text(run):
    """The checker's s2-loop numbers of one run in words: gain, and the ripple of its orbit (if any)."""
    gain = format_plain(run["s2_loop_gain"])
    if not run["s2_orbit_bounded"]:
        return gain + " with no bounded orbit"
    if not run["s2_ripple_rad"]:
        return gain + " (below 2: no chattering orbit)"
    return f"{gain} with a position ripple h·A of {format_plain(run['s2_ripple_rad'])} rad"


def _experiment_explanation(study):
    """The sentences under the experiment table: what meets the target, where the error sits, what limits it."""
    designs = study["designs"]
    target = _degrees(study["target_deg"])
    after = format_plain(study["after_s"])
    out = []
    first_period = study["periods_s"][0]
    met = [d for d in designs if d["runs"] and d["runs"][0]["meets_target"]]
    missed = [d for d in designs if d["runs"] and not d["runs"][0]["meets_target"]]
    verdict = f"At {_period_text(first_period)} the target (below {target} after {after} s) is "
    if met:
        verdict += "met by " + ", ".join(f"{d['scenario']} ({_degrees(d['runs'][0]['max_abs_error_after_deg'])}, "
                                         f"{d['runs'][0]['system']})" for d in met)
    else:
        verdict += "met by none of the designs"
    if missed:
        verdict += "; it is not met by " + ", ".join(
            f"{d['scenario']} ({_degrees(d['runs'][0]['max_abs_error_after_deg'])}, worst joint "
            f"{format_plain(d['runs'][0]['worst_joint'])} saturated "
            f"{format_plain(d['runs'][0]['saturated_fraction'])} of the run, practical level "
            f"{d['runs'][0]['practical']})" for d in missed)
    out.append(escape_latex(verdict + "."))
    design = (met or designs)[-1]
    runs = [r for r in design["runs"] if r["per_joint_deg"]]
    if runs:
        first, last = runs[0], runs[-1]
        text = (f"Where the error sits ({design['scenario']}, {first['system']}): {_worst_joints_text(design, first)}. "
                "The residual error sits in the gravity-loaded pitch joints, and the law has no integral action to "
                "remove it. At the paper's period the stiffness that would remove it is capped by the sampled s2 "
                "loop, which the checker's practical level bounds: there its largest loop gain h·b̄·max u/s2 is "
                f"{_s2_text(first)}")
        if last is not first:
            text += (f", against {_s2_text(last)} at {_period_text(last['dt'])}. A shorter period lifts the cap; "
                     f"with these gains unchanged the error goes from {_degrees(first['max_abs_error_after_deg'])} at "
                     f"{_period_text(first['dt'])} to {_degrees(last['max_abs_error_after_deg'])} at "
                     f"{_period_text(last['dt'])}")
        out.append(escape_latex(text + "."))
    return out


def experiment_block(study):
    """The section on the paper's experiment (Sect. 5) from the study's JSON, or None without a study.

    Parameters
    ----------
    study : dict or None
        :func:`pptnc_proof.presentation.report.collect.run_experiment_study`'s result.

    Returns
    -------
    dict or None
        ``{"period", "after", "target", "intro", "groups", "bound_rows", "bounds", "explanation",
        "evidence"}``: the table, one group per design (``{"design",
        "scheme", "rows"}``) with one row per control period (``{"system",
        "error", "target", "joint", "saturated", "practical", "s2_gain",
        "s2_ripple"}``), Theorem 1's rows and sentences per design, the
        explanation paragraphs; every string escaped, every number computed
        from the study.
    """
    if not study:
        return None
    designs = study["designs"]
    files = "; ".join(f"{d['scenario']}: {d['mode']}, scheme {d['scheme']}, {format_plain(d['duration'])} s"
                      for d in designs)
    periods = ", ".join(_period_text(dt) for dt in study["periods_s"])
    paper_period = _period_text(designs[0]["dt_file"]) if designs else "--"
    intro = (f"Sect. 5 claims a steady joint error below {_degrees(study['target_deg'])} within "
             f"{format_plain(study['after_s'])} s on the nine-joint arm at a {paper_period} control period. Each "
             f"bundled file of the experiment is simulated from its nominal start with its own [simulation] settings "
             f"({files}), only the control period changed ({periods}). The error is max |e1| over the joints and the "
             f"recorded samples t ≥ {format_plain(study['after_s'])} s, in degrees; the saturated fraction is that "
             "of the joint with the largest error, over the whole run; the practical level and the sampled s2 loop's "
             "largest gain and position ripple h·A are the checker's at each period.")
    groups = [{"design": LatexSafe(r"\texttt{" + escape_latex(d["scenario"]) + "}"),
               "scheme": escape_latex(f"scheme {d['scheme']} (the file's)"),
               "rows": [_experiment_run_row(run) for run in d["runs"]]} for d in designs]
    return {"period": escape_latex(paper_period), "after": format_number(study["after_s"]),
            "target": escape_latex(_degrees(study["target_deg"])), "intro": escape_latex(intro), "groups": groups,
            "bound_rows": [_experiment_bound_row(d) for d in designs],
            "bounds": [escape_latex(_bound_sentence(d)) for d in designs],
            "explanation": _experiment_explanation(study),
            "evidence": escape_latex(f"Evidence: {study['evidence']}.")}


def report_context(title, intro, variants, obligations, expressions, recon, audit_intro, experiment=None):
    """The complete template context of ``report.tex.j2``.

    Parameters
    ----------
    title : str
        Report title (escaped).
    intro : LatexSafe or str
        Opening paragraph.
    variants : list of VariantResult
        Columns of the report (published and tuned gains for the flagship).
    obligations : list of (str, lemmas.base.Obligation)
        The lemma obligations and their lemma's name.
    expressions : list of (str, str, sympy.Expr)
        Formulas to display (left-hand side, note, expression).
    recon : tuple of pptnc_proof.presentation.report.recon.ReconFormula
        The [recon] formulas used.
    audit_intro : LatexSafe or str
        Paragraph opening the audit section.
    experiment : dict, optional
        The study of the paper's experiment
        (:func:`pptnc_proof.presentation.report.collect.run_experiment_study`);
        the section is rendered only when given.

    Returns
    -------
    dict
    """
    from pptnc_proof import __version__

    width = round(0.6 / max(len(variants), 1), 3)
    blocks = []
    for v in variants:
        blocks.append({"label": v.label, "name": v.scenario.name, "hypotheses": hypothesis_rows(v.check, v.scenario.controller),
                       "gamma_finding": gamma_finding(v.check["constants"]), "audit": audit_block(v),
                       "proof": proof_block(v),
                       "audit_missing": v.failure or "The audit was not run.",
                       "simulation_note": _simulation_note(v), "settling_note": _settling_note(v),
                       "worst_members": worst_member_rows(v)})
    return {
        "toolkit_version": __version__, "title": title, "intro": intro,
        "date": variants[0].provenance.date if variants else "", "variants": blocks,
        "column_width": width, "figure_width": round(0.96 / max(len(variants), 1), 3),
        "summary_rows": summary_rows(variants), "findings": findings(variants),
        "provenance_rows": provenance_rows(variants), "provenance_note": provenance_note(variants),
        "parameter_rows": parameter_rows(variants),
        "constant_rows": constant_rows(variants), "formulas": formula_rows(expressions),
        "lemma_rows": lemma_rows(obligations),
        "simulation_figures": figure_rows(variants, SIMULATION_FIGURES),
        "audit_figures": figure_rows(variants, AUDIT_FIGURES), "audit_intro": audit_intro,
        "settling_rows": settling_rows(variants), "settling_figures": figure_rows(variants, SETTLING_FIGURES),
        "recon": recon,
        "fidelity": [block for block in (fidelity_block(v) for v in variants) if block is not None],
        "experiment": experiment_block(experiment),
    }
