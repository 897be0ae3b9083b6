"""The report's sections on the evidence: the proof check, the audit, the settling claims, the Monte Carlo
members, the figures, the lemmas and the formulas.

Part of the report context (:mod:`pptnc_proof.presentation.report.context`).
"""

from pptnc_proof.presentation.report.latex import LatexSafe, format_number, format_plain, prose_latex
from pptnc_proof.presentation.report.cells import _audit_get, _figure_file, _first, _row, _vector_text, mark
from pptnc_proof.presentation.report.design_sections import audit_verdict

__all__ = ["SIMULATION_FIGURES", "AUDIT_FIGURES", "SETTLING_FIGURES", "JOINTS_PER_TABLE", "proof_block", "audit_block", "settling_rows", "worst_member_rows", "figure_rows", "lemma_rows", "formula_rows"]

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
            "verdict": step.get("verdict", ""), "proof": (proof or "—").replace(", for all states", "")}


def _counterexample_text(ob):
    """``e1 = 1, eta = 1`` (zeros left out, variables in sorted order: the same text from a fresh result and from
    the cache, which stores keys sorted) for a refuted obligation, else an empty string."""
    cex = ob.get("counterexample") or {}
    if ob.get("verdict") != "refuted" or not cex.get("values"):
        return ""
    shown = [f"{k} = {v}" for k, v in sorted(cex["values"].items()) if v != "0"]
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
    out.append(_row("system simulated", [prose_latex(_audit_get(v, "settling", "system") or "--")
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
                     + ": " + prose_latex(what))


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
