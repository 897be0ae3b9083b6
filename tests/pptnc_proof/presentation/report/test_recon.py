"""The report's list of reconstructed formulas, read from the registry (pptnc_proof.presentation.report.recon)."""

from dataclasses import replace

from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.presentation.report.latex import escape_latex
from pptnc_proof.presentation.report.recon import APPLIES, recon_formulas, recon_formulas_used


def test_listed_entries_are_reconstructions_or_project_additions():
    """Only [recon]/[project] entries are listed, each with a formula and a reason; the law is among them."""
    formulas = recon_formulas()
    assert len(formulas) >= 15
    for f in formulas:
        assert f.tag in ("recon", "project") and f.formula and f.why.endswith(".") and f.applies in APPLIES
    assert {"(26)", "(27)", "(28)", "(30)", "(34)", "(35)", "(36)", "(37)", "(38)", "(62)"} <= \
        {f.equation for f in formulas}
    assert not {"(25)", "(20)", "(24)"} & {f.equation for f in formulas}   # [text]: not reconstructions


def test_listed_text_prints_in_latex():
    """Every character of a listed entry has a LaTeX form (no [U+XXXX] fallback in the PDF)."""
    for f in recon_formulas():
        for text in (f.label, f.formula, f.why):
            assert "[U+" not in escape_latex(text), (f.id, text)


def test_selection_follows_the_scenario():
    """The two-joint report lists the two-link model, not the nine-link one; variants add their entries."""
    two = resolve_scenario("paper-2dof")
    ids = {f.id for f in recon_formulas_used([two])}
    assert "two_link_model" in ids and "nine_link_model" not in ids and "nonsingular" not in ids
    assert "eta_update_held" in ids                  # paper-2dof runs in digital mode
    variant = replace(two, controller=replace(two.controller, s0=0.01, eta_drive="sat"))
    ids = {f.id for f in recon_formulas_used([two, variant])}
    assert {"nonsingular", "eta_dot_sat"} <= ids
    nine = {f.id for f in recon_formulas_used([resolve_scenario("paper-9dof")])}
    assert "nine_link_model" in nine and "two_link_model" not in nine
    continuous = replace(two, simulation=replace(two.simulation, mode="continuous"))
    assert "eta_update_held" not in {f.id for f in recon_formulas_used([continuous])}
