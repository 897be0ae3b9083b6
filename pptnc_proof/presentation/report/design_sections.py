"""The report's sections on the design: hypotheses, parameters, Theorem 1's constants, the summary, the
checker's findings and the provenance of the numbers.

Part of the report context (:mod:`pptnc_proof.presentation.report.context`).
"""

from pptnc_proof.presentation.report.latex import LatexSafe, escape_latex, format_number, format_plain, prose_latex
from pptnc_proof.presentation.report.cells import (_audit_get, _constant_cell, _covered, _first, _ladder_cell,
                                                   _max_metric, _row, _value_text, _yes_no, mark)
from pptnc_proof.presentation.report.study_sections import fidelity_block
from pptnc_proof.theory.theorem import rho_max

__all__ = ["HYPOTHESES", "hypothesis_rows", "parameter_rows", "constant_rows", "gamma_finding", "summary_rows", "findings", "audit_verdict", "provenance_rows", "provenance_note"]

#: The hypotheses of Theorem 1 (the checker's codes), with the condition in words.
HYPOTHESES = (
    ("p-range", "p", "0 < p < 1"),
    ("q-range", "q", "q > 1"),
    ("phi-range", "phi", "0 < φ < 1"),
    ("rho-range", "rho", f"0 < ρ < (2/3)^(3/2) ≈ {rho_max():.4f}"),
    ("gain-nonpositive", "k1 k2 c1 c2 a l1 l2 r1 r2 lam Tc", "all gains > 0"),
    ("beta-nonpositive", "c1, c2, r2, rho", "β = min{2 c_min, 2 r2 − 4.5 ρ^(4/3) r2} > 0"),
    ("gamma-not-finite", "p, q, phi", "γ (28) and γ_required finite and > 0"),
    ("settling-bound-exceeds-Tc", "p, q, Tc", "Theorem 1's own settling bound T_c·γ_required/γ ≤ T_c"),
)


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
        source = arm.model if arm.model else "urdf: " + _base_name(arm.urdf)
        if arm.robot:
            source = f"robot: {arm.robot} (example-robot-data, {_base_name(arm.urdf)})"
        rows.append(("arm", "model", source))
        no_limits = arm.tau_max is None and arm.urdf is not None
        rows.append(("arm", "tau_max", "the URDF effort limits" if no_limits else arm.tau_max))
        if arm.joints is not None:
            rows.append(("arm", "joints", arm.joints))
        if arm.locked:
            rows.append(("arm", "locked", LatexSafe("; ".join(r"\texttt{" + escape_latex(k) + "} = " + format_plain(v)
                                                          for k, v in arm.locked.items()))))
        for key, value in arm.parameters.items():
            rows.append(("arm", key, value))
        for i, event in enumerate(arm.events):
            changes = "; ".join(f"{k} = {_value_text(v)}" for k, v in event.parameters.items())
            rows.append(("arm", f"event {i + 1}", LatexSafe(f"t > {format_plain(event.time)} s: ")
                         + prose_latex(changes)))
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
        row("mode, step", [prose_latex(f"{v.scenario.simulation.mode}, ") + format_number(v.scenario.simulation.dt)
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
        head = LatexSafe(r"\textbf{" + prose_latex(v.label) + ".} ")
        ladder = prose_latex("Verdict ladder: " + v.check.get("summary", "") + ".")
        if v.check["violations"]:
            listed = "; ".join(f"{f['code']}: {f['message']}" for f in v.check["violations"])
            out.append(LatexSafe(head + ladder + " The checker finds " + format_number(len(v.check["violations"]))
                                 + " violation(s): " + prose_latex(listed) + "."))
        else:
            out.append(LatexSafe(head + ladder))
        if v.failure:
            out.append(LatexSafe(prose_latex(v.failure)))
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
    return LatexSafe("The audit does not certify this design: " + prose_latex("; ".join(parts)) + ".")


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
        if key == "sha256" and any(v.scenario.arm is not None and v.scenario.arm.urdf for v in variants):
            rows.extend(_urdf_rows(variants))
    return rows


def _urdf_source(arm):
    """The URDF an arm is read from, by base name, with the package version for a registry arm."""
    if arm.robot:
        from importlib import metadata

        try:
            version = " " + metadata.version("example-robot-data")
        except metadata.PackageNotFoundError:
            version = ""
        return f"{_base_name(arm.urdf)} (example-robot-data{version}, robot {arm.robot})"
    return _base_name(arm.urdf)


def _urdf_rows(variants):
    """The provenance rows of the URDF each variant reads and its SHA-256 (the digest the cache is keyed by)."""
    from pptnc_proof.presentation.report.cache import input_digests

    names, digests = [], []
    for v in variants:
        arm = v.scenario.arm
        if arm is None or not arm.urdf:
            names.append(LatexSafe("--"))
            digests.append(LatexSafe("--"))
            continue
        value = input_digests(v.scenario).get("urdf", "unreadable")
        names.append(_urdf_source(arm))
        digests.append(LatexSafe(r"\texttt{\footnotesize " + escape_latex(value[:32]) + r"\newline "
                                 + escape_latex(value[32:]) + "}"))
    return [{"label": "URDF", "cells": names}, {"label": "SHA-256 of the URDF", "cells": digests}]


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
    return LatexSafe("Where the numbers come from --- " + prose_latex("; ".join(parts)) + ". They are computed "
                     "from the parameter files named above (their SHA-256 identifies the exact bytes); the step "
                     "size, integration mode and seeds are those listed. Numbers are printed with four "
                     "significant digits unless stated.")
