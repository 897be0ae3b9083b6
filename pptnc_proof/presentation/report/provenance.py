"""Provenance of a report: what was run, on what, with which numerics.

The first section of every report states the toolkit version, the git
revision of the toolkit (when it runs from a git checkout), the SHA-256 of the
parameter file (:attr:`pptnc_proof.input.params.Scenario.sha256`), the date, the
seeds, the step size, the integration mode and the Monte Carlo sample count,
so that a reader can reproduce every number.
"""

import datetime
import subprocess
from dataclasses import dataclass
from pathlib import Path

from pptnc_proof import __version__
from pptnc_proof.paths import PACKAGE_DIR

__all__ = ["Provenance", "git_revision", "collect_provenance"]

_PACKAGE_DIR = PACKAGE_DIR


@dataclass(frozen=True)
class Provenance:
    """Where the numbers of a report come from.

    Attributes
    ----------
    toolkit_version : str
        ``pptnc_proof.__version__``.
    git_revision : str or None
        ``git rev-parse --short HEAD`` of the toolkit's checkout (``+dirty``
        appended when tracked files differ), None outside a git checkout.
    scenario : str
        Scenario name.
    source : str
        File name of the parameter file (its base name only).
    sha256 : str
        SHA-256 of the parameter file's bytes.
    date : str
        UTC date and time of the run (ISO 8601).
    seed : int
        Seed of the Monte Carlo initial states.
    samples : int
        Number of Monte Carlo initial states.
    mode : str
        ``"continuous"`` or ``"digital"``.
    dt : float
        Step size (the control period in digital mode), seconds.
    substeps : int
        RK4 sub-steps per step.
    duration : float
        Simulated time, seconds.
    """

    toolkit_version: str
    git_revision: str | None
    scenario: str
    source: str
    sha256: str
    date: str
    seed: int
    samples: int
    mode: str
    dt: float
    substeps: int
    duration: float

    def as_dict(self):
        """Return the fields as a JSON-ready dict.

        Returns
        -------
        dict
        """
        return dict(self.__dict__)


def _git(args, cwd):
    """Run ``git`` read-only in ``cwd``; the stripped stdout, or None on any failure."""
    try:
        done = subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True,
                              timeout=5, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def git_revision(path=_PACKAGE_DIR):
    """The short git revision of the checkout holding ``path``, if any.

    Parameters
    ----------
    path : pathlib.Path, optional
        A directory inside the checkout (default: the installed package).

    Returns
    -------
    str or None
        e.g. ``"1a2b3c4"`` or ``"1a2b3c4+dirty"``; None when git is missing,
        the package is not in a git checkout, or git fails.
    """
    revision = _git(["rev-parse", "--short", "HEAD"], path)
    if not revision:
        return None
    status = _git(["status", "--porcelain", "--untracked-files=no", "--", "."], path)
    return revision + "+dirty" if status else revision


def collect_provenance(scenario, seed, samples, now=None):
    """Provenance of a report on ``scenario``.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The validated parameter file (with ``source`` and ``sha256``).
    seed : int
        Monte Carlo seed.
    samples : int
        Monte Carlo sample count.
    now : datetime.datetime, optional
        The time stamp (default: now, UTC).

    Returns
    -------
    Provenance
    """
    now = now or datetime.datetime.now(datetime.timezone.utc)
    sim = scenario.simulation
    return Provenance(
        toolkit_version=__version__,
        git_revision=git_revision(),
        scenario=scenario.name,
        source=Path(scenario.source).name if scenario.source else "(in memory)",
        sha256=scenario.sha256 or "(not read from a file)",
        date=now.strftime("%Y-%m-%d %H:%M UTC"),
        seed=int(seed),
        samples=int(samples),
        mode=sim.mode,
        dt=float(sim.dt),
        substeps=int(sim.substeps),
        duration=float(sim.duration),
    )
