"""The version is the distribution's, read from its metadata, and the package root re-exports the same object."""

from importlib.metadata import version

import pptnc_proof
from pptnc_proof.version import __version__


def test_version_is_the_distributions():
    """One source: pyproject.toml's version as installed; the root's __version__ is this one."""
    assert __version__ == version("pptnc-proof") == pptnc_proof.__version__
    assert __version__ is pptnc_proof.__version__
