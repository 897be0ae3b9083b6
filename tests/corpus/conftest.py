"""Make ``make_corpus`` importable by the corpus tests (pytest runs with ``--import-mode=importlib``)."""

import sys
from pathlib import Path

__all__ = []

sys.path.insert(0, str(Path(__file__).resolve().parent))
