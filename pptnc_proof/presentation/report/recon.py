"""The [recon] formulas a report relies on, with a sentence each.

The spec's [recon] lines (reconstructions of the paper's lost equations) are
shipped as data in ``pptnc_proof/data/recon_formulas.toml``; a report lists
those its scenario uses, so that a reader knows which formulas are the
project's reconstruction and not the paper's printed text.
"""

import tomllib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from pptnc_proof.errors import InputError
from pptnc_proof.paths import DATA_DIR

__all__ = ["RECON_FILE", "APPLIES", "ReconFormula", "load_recon_formulas", "recon_formulas_used"]

#: The data file (a copy of the spec's [recon] entries).
RECON_FILE = DATA_DIR / "recon_formulas.toml"

#: Admissible ``applies`` conditions.
APPLIES = ("all", "two_link", "nine_link", "nonsingular", "eta_sat", "disturbance")


@dataclass(frozen=True)
class ReconFormula:
    """One [recon] entry of the spec.

    Attributes
    ----------
    id : str
        Stable identifier.
    equation : str
        The paper's equation number (or a label such as ``"Sect. 4.1 model"``).
    spec : str
        The spec's line, verbatim.
    sentence : str
        What the formula is and why it has this shape.
    applies : str
        One of :data:`APPLIES`.
    """

    id: str
    equation: str
    spec: str
    sentence: str
    applies: str


def _parse_entry(entry, index):
    """Validate one ``[[formula]]`` table into a :class:`ReconFormula`."""
    keys = ("id", "equation", "spec", "sentence", "applies")
    missing = [key for key in keys if not isinstance(entry.get(key), str)]
    if missing:
        raise InputError(f"recon formula {index}: missing or non-string key(s) {', '.join(missing)}",
                         code="missing-key")
    if entry["applies"] not in APPLIES:
        raise InputError(f"recon formula {entry['id']}: applies = {entry['applies']!r} is not one of "
                         f"{', '.join(APPLIES)}", code="out-of-range")
    return ReconFormula(**{key: entry[key] for key in keys})


@lru_cache(maxsize=4)
def load_recon_formulas(path=RECON_FILE):
    """Read the shipped [recon] formulas.

    Parameters
    ----------
    path : pathlib.Path, optional
        The TOML file (default :data:`RECON_FILE`).

    Returns
    -------
    tuple of ReconFormula
        In the file's order.
    """
    with Path(path).open("rb") as handle:
        data = tomllib.load(handle)
    return tuple(_parse_entry(entry, i) for i, entry in enumerate(data.get("formula", [])))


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
    return held


def recon_formulas_used(scenarios):
    """The [recon] formulas that a report on ``scenarios`` relies on.

    Parameters
    ----------
    scenarios : sequence of pptnc_proof.input.params.Scenario
        The scenarios of the report (e.g. published and tuned gains).

    Returns
    -------
    tuple of ReconFormula
        Every formula whose condition holds for at least one scenario, in the
        file's order.
    """
    held = set()
    for scenario in scenarios:
        held |= _conditions(scenario)
    return tuple(formula for formula in load_recon_formulas() if formula.applies in held)
