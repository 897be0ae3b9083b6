"""The shipped [recon] formulas and their selection (pptnc_proof.presentation.report.recon)."""

from dataclasses import replace

from pptnc_proof.presentation.report.recon import APPLIES, load_recon_formulas, recon_formulas_used
from pptnc_proof.input.scenarios import resolve_scenario


def test_every_entry_is_complete():
    """Every entry has an equation, the spec's line and a sentence; ids are unique; conditions are known."""
    formulas = load_recon_formulas()
    assert len(formulas) >= 15
    assert len({f.id for f in formulas}) == len(formulas)
    for f in formulas:
        assert f.equation and f.spec and f.sentence.endswith(".") and f.applies in APPLIES
    assert {"(26)", "(27)", "(28)", "(30)", "(34)", "(35)", "(36)", "(37)", "(38)", "(62)"} <= \
        {f.equation for f in formulas}


def test_selection_follows_the_scenario():
    """The two-joint report lists the two-link model, not the nine-link one; variants add their entries."""
    two = resolve_scenario("paper-2dof")
    ids = {f.id for f in recon_formulas_used([two])}
    assert "two_link_model" in ids and "nine_link_model" not in ids and "nonsingular" not in ids
    variant = replace(two, controller=replace(two.controller, s0=0.01, eta_drive="sat"))
    ids = {f.id for f in recon_formulas_used([two, variant])}
    assert {"nonsingular", "eta_dot_sat"} <= ids
    nine = {f.id for f in recon_formulas_used([resolve_scenario("paper-9dof")])}
    assert "nine_link_model" in nine and "two_link_model" not in nine
