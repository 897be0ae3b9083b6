"""The package's version, read once from the installed distribution's metadata (written in ``pyproject.toml``).

It sits at the bottom of the stages so that every stage can name the version
it ran under (provenance of sweeps, tuning runs and reports) without importing
the package root, which re-exports it.
"""

from importlib.metadata import PackageNotFoundError, version

__all__ = ["__version__"]

try:
    __version__ = version("pptnc-proof")
except PackageNotFoundError:  # pragma: no cover - a source tree that was never installed
    __version__ = "0+unknown"
