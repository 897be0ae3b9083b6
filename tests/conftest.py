"""Suite-wide settings: one result cache per test run, shared by the xdist workers and their subprocesses."""

import os
import shutil
import tempfile

from pptnc_proof.output import CACHE_ENV

_MADE = []


def pytest_configure(config):
    """Point :func:`pptnc_proof.output.cache_root` at a fresh folder for this run (the controller sets it before
    the workers start, so they and every command they run share it); a value set by the caller is kept."""
    if hasattr(config, "workerinput") or os.environ.get(CACHE_ENV) is not None:
        return
    folder = tempfile.mkdtemp(prefix="pptnc-proof-test-cache-")
    os.environ[CACHE_ENV] = folder
    _MADE.append(folder)


def pytest_unconfigure(config):
    """Remove the run's cache folder."""
    for folder in _MADE:
        shutil.rmtree(folder, ignore_errors=True)
