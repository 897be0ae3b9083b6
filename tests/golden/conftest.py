"""Make ``regenerate`` importable by the golden tests (pytest runs with ``--import-mode=importlib``)."""

import sys
from pathlib import Path

__all__ = []

sys.path.insert(0, str(Path(__file__).resolve().parent))
