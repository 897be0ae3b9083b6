"""Bundled scenarios: ``paper-2dof`` is the file ``examples/paper_2dof.toml``.

Wherever a scenario name is accepted, a path to any TOML file works too.
The loader names: :func:`find_scenario` gives the *file* behind a name,
:func:`load_scenario` reads and validates it into a
:class:`~pptnc_proof.input.params.Scenario`; *resolving* a scenario (its arm,
reference, torque limits: the plant) is :func:`pptnc_proof.dynamics.plant.resolve`
(``pp.resolve_scenario``). ``scenario_path`` and ``resolve_scenario`` are the
older names of the first two, kept for existing callers.
"""

import difflib
import os
import tomllib
from pathlib import Path

from pptnc_proof.errors import InputError
from pptnc_proof.input.params import load_scenario as _load_file
from pptnc_proof.paths import EXAMPLES_DIR as _EXAMPLES_DIR

__all__ = ["EXAMPLES_DIR", "list_scenarios", "find_scenario", "load_scenario", "scenario_path", "resolve_scenario",
           "unavailable_reason"]

#: Directory of the bundled example files (``examples/`` at the repository root links here).
EXAMPLES_DIR = _EXAMPLES_DIR


def list_scenarios():
    """Names and descriptions of the bundled scenarios.

    Returns
    -------
    list of tuple (str, str)
        ``(name, description)``, sorted by name; deliberately broken test
        files (``broken_*.toml``) are not listed.
    """
    rows = []
    for path in sorted(EXAMPLES_DIR.glob("*.toml")):
        if path.stem.startswith("broken"):
            continue
        with path.open("rb") as handle:
            description = tomllib.load(handle).get("description", "")
        rows.append((path.stem.replace("_", "-"), description))
    return rows


def unavailable_reason(name_or_path):
    """Why a scenario cannot load on this installation (its ``[arm] robot`` needs a missing package), or ``""``.

    Parameters
    ----------
    name_or_path : str or pathlib.Path

    Returns
    -------
    str
        The install hint, or ``""`` when nothing is missing.
    """
    from pptnc_proof.input.robots import INSTALL_HINT, robots_dir

    with scenario_path(name_or_path).open("rb") as handle:
        arm = tomllib.load(handle).get("arm", {})
    if isinstance(arm, dict) and "robot" in arm and robots_dir() is None:
        return f"[arm] robot = {arm['robot']!r}: {INSTALL_HINT}"
    return ""


def find_scenario(name_or_path):
    """The file behind a scenario name or path.

    Parameters
    ----------
    name_or_path : str or pathlib.Path
        ``"paper-2dof"`` or a path to a TOML file.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    InputError
        If it is neither an existing file nor a bundled scenario.
    """
    text = str(name_or_path)
    path = Path(text)
    if path.suffix == ".toml" or os.path.lexists(path) or "/" in text:  # lexists: a symlink loop is a file
        return path
    bundled = EXAMPLES_DIR / (text.replace("-", "_") + ".toml")
    if bundled.exists():
        return bundled
    names = [name for name, _ in list_scenarios()]
    close = difflib.get_close_matches(text, names, n=1, cutoff=0.0)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise InputError(f"unknown scenario {text!r} (not a file either){hint}; see `pptnc scenarios`",
                     code="unknown-scenario")


def load_scenario(name_or_path):
    """Load and validate a scenario by name or path.

    Parameters
    ----------
    name_or_path : str or pathlib.Path

    Returns
    -------
    pptnc_proof.input.params.Scenario

    Raises
    ------
    InputError
        Unknown name, unreadable or invalid file (one line naming the key or value).
    """
    path = find_scenario(name_or_path)
    text = str(name_or_path)
    name = text if path.parent == EXAMPLES_DIR and not text.endswith(".toml") else None
    return _load_file(path, name=name)


#: The older name of :func:`find_scenario`.
scenario_path = find_scenario
#: The older name of :func:`load_scenario` (it loads a file; resolving the plant is ``dynamics.plant.resolve``).
resolve_scenario = load_scenario
