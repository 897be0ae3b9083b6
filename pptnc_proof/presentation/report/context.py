"""Turn computed :class:`~pptnc_proof.presentation.report.results.VariantResult` objects into
the template context of ``report.tex.j2``.

Pure functions from JSON-shaped data to rows of cells. Every number is
formatted with :func:`~pptnc_proof.presentation.report.latex.format_number` (four
significant digits), every user string is escaped when the template prints
it, and LaTeX made here is marked :class:`~pptnc_proof.presentation.report.latex.LatexSafe`.

The sections are built in :mod:`~pptnc_proof.presentation.report.cells`,
:mod:`~pptnc_proof.presentation.report.design_sections`,
:mod:`~pptnc_proof.presentation.report.audit_sections` and
:mod:`~pptnc_proof.presentation.report.study_sections`; this module assembles
them (and re-exports their public functions).
"""

from pptnc_proof.presentation.report.cells import mark
from pptnc_proof.presentation.report.study_sections import (_settling_note, _simulation_note, arm_study_block,
                                                            experiment_block, fidelity_block, system_name)
from pptnc_proof.presentation.report.design_sections import (HYPOTHESES, constant_rows, findings, gamma_finding,
                                                             hypothesis_rows, parameter_rows, provenance_note,
                                                             provenance_rows, summary_rows)
from pptnc_proof.presentation.report.audit_sections import (AUDIT_FIGURES, SETTLING_FIGURES, SIMULATION_FIGURES,
                                                            audit_block, figure_rows, formula_rows, lemma_rows,
                                                            proof_block, settling_rows, worst_member_rows)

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
    "arm_study_block",
    "fidelity_block",
    "experiment_block",
    "report_context",
]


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
        "arm_study": arm_study_block(variants),
        "audit_figures": figure_rows(variants, AUDIT_FIGURES), "audit_intro": audit_intro,
        "settling_rows": settling_rows(variants), "settling_figures": figure_rows(variants, SETTLING_FIGURES),
        "recon": recon,
        "fidelity": [block for block in (fidelity_block(v) for v in variants) if block is not None],
        "experiment": experiment_block(experiment),
    }
