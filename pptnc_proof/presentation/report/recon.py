"""The reconstructed formulas a report relies on, read from the reconstruction registry.

The registry (``pptnc_proof/data/reconstruction.toml``, documented as
``docs/reconstruction.md``) marks the entries a report lists (``report =
true``: tagged ``recon`` or ``project``) and when each applies; a report lists
those its scenarios use, so that a reader knows which formulas are the
project's reconstruction or its own addition, and not the paper's text.
"""

from pptnc_proof.input.reconstruction import APPLIES, load_registry

__all__ = ["APPLIES", "recon_formulas", "recon_formulas_used"]


def recon_formulas():
    """Every registry entry a report may list, in the registry's order.

    Returns
    -------
    tuple of pptnc_proof.input.reconstruction.Entry
    """
    return tuple(entry for entry in load_registry().entries if entry.report)


def _conditions(scenario):
    """The ``applies`` conditions that hold for ``scenario``."""
    arm = scenario.arm
    model = arm.model if arm is not None else None
    held = {"all"}
    if model in ("two_link", "two_link_pinocchio"):
        held.add("two_link")
    if model == "nine_link":
        held.add("nine_link")
    if scenario.controller.s0 > 0:
        held.add("nonsingular")
    if scenario.controller.eta_drive == "sat":
        held.add("eta_sat")
    if scenario.disturbance.tau_d:
        held.add("disturbance")
    if scenario.simulation.mode == "digital":
        held.add("digital")
    return held


def recon_formulas_used(scenarios):
    """The reconstructed formulas (and project additions) that a report on ``scenarios`` relies on.

    Parameters
    ----------
    scenarios : sequence of pptnc_proof.input.params.Scenario
        The scenarios of the report (e.g. published and tuned gains).

    Returns
    -------
    tuple of pptnc_proof.input.reconstruction.Entry
        Every listed entry whose condition holds for at least one scenario,
        in the registry's order.
    """
    held = set()
    for scenario in scenarios:
        held |= _conditions(scenario)
    return tuple(entry for entry in recon_formulas() if entry.applies in held)
