"""Shared fixtures of the sweep tests: a tiny two-joint scenario."""

import tomllib

import pytest

from pptnc_proof.input.params import parse_scenario
from pptnc_proof.input.scenarios import EXAMPLES_DIR


def tiny_scenario(box=0.2, duration=0.5, mode=None):
    """paper-2dof-tuned with a small initial-state box and a short run.

    Parameters
    ----------
    box : float
        Half-width of the [initial] box (rad and rad/s).
    duration : float
        Simulated time (s).
    mode : str, optional
        Override of [simulation] mode.

    Returns
    -------
    pptnc_proof.input.params.Scenario
    """
    text = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()
    data = tomllib.loads(text)
    data["initial"].update(box_q=box, box_dq=box)
    data["simulation"].update(duration=duration)
    if mode is not None:
        data["simulation"]["mode"] = mode
    return parse_scenario(data, name="tiny")


@pytest.fixture(scope="session")
def tiny():
    """The tiny scenario (box ±0.2, 0.5 s)."""
    return tiny_scenario()
