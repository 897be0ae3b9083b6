"""The computed inputs of a report, one :class:`VariantResult` per scenario.

A report covers one or more *variants* of a design (the flagship
``paper-2dof`` report: the published gains and the tuned gains side by side).
Each variant carries the JSON-shaped outputs of the toolkit's own commands,
so that the numbers printed in the PDF are exactly those of
``pptnc check --json`` and ``pptnc audit --json`` for the same file and
options.
"""

from dataclasses import dataclass, field

__all__ = ["VariantResult"]


@dataclass(frozen=True)
class VariantResult:
    """Everything computed for one scenario of a report.

    Attributes
    ----------
    label : str
        Column heading, e.g. ``"published gains"``.
    scenario : pptnc_proof.input.params.Scenario
        The validated parameter file.
    provenance : pptnc_proof.presentation.report.provenance.Provenance
        Version, revision, SHA-256, date, seeds, step size, mode.
    check : dict
        ``pptnc check --json`` object (``valid``, ``constants``, ``violations``, ``warnings``).
    certified : dict or None
        :func:`pptnc_proof.theory.theorem.certified_constants` (arb enclosures), None if not computable.
    audit : dict or None
        ``pptnc audit --json`` object, None when the audit could not run (see ``failure``).
    metrics : list of dict or None
        Per-joint tracking metrics of the nominal run (:func:`pptnc_proof.dynamics.metrics.metrics`).
    arm_study : dict or None
        The paper's nine-joint study (Sect. 4.2) on the nominal run
        (:func:`pptnc_proof.presentation.report.collect.arm_study`; None for two
        joints, a diverged run, or caches written before it was computed).
    figures : dict
        Figure kind -> file name (relative to the report's directory).
    suggestion : str or None
        The TOML snippet of ``pptnc check --suggest`` (None when there is nothing to suggest).
    failure : str or None
        Why the simulation or audit is missing (e.g. the run diverged at t = ...).
    proof : dict or None
        ``pptnc prove --json`` object for the scenario's numbers (None when not computed).
    reused : bool
        The results were reused from the report's verified cache (computed
        earlier, at the revision and date of ``provenance``), not by this run.
    fidelity : dict or None
        ``pptnc fidelity --json`` object: the law's converged reference
        against each digital scheme on the ``[initial]`` box (None: not run).
    compute_seconds : float or None
        Wall seconds the results took when they were computed (None: not
        recorded, as in caches written before it was).
    """

    label: str
    scenario: object
    provenance: object
    check: dict
    certified: dict | None = None
    audit: dict | None = None
    metrics: list | None = None
    figures: dict = field(default_factory=dict)
    suggestion: str | None = None
    failure: str | None = None
    reused: bool = False
    proof: dict | None = None
    fidelity: dict | None = None
    compute_seconds: float | None = None
    arm_study: dict | None = None
