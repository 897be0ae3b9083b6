"""The package's version is the one the distribution declares."""

import tomllib
from pathlib import Path

import pptnc_proof


def test_version_matches_pyproject():
    """``pptnc_proof.__version__`` equals ``[project] version`` of pyproject.toml."""
    data = tomllib.loads((Path(__file__).resolve().parents[2] / "pyproject.toml").read_text())
    assert pptnc_proof.__version__ == data["project"]["version"]
    assert "__version__" in pptnc_proof.__all__
