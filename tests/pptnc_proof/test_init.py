"""The package's version is the one the distribution declares."""

import tomllib
from pathlib import Path

import pptnc_proof


def test_version_matches_pyproject():
    """``pptnc_proof.__version__`` equals ``[project] version`` of pyproject.toml."""
    data = tomllib.loads((Path(__file__).resolve().parents[2] / "pyproject.toml").read_text())
    assert pptnc_proof.__version__ == data["project"]["version"]
    assert "__version__" in pptnc_proof.__all__


def test_version_is_read_from_the_package_metadata():
    """``__version__`` is the installed distribution's version; no version literal is typed in the package."""
    import re
    from importlib.metadata import version

    assert pptnc_proof.__version__ == version("pptnc-proof")
    root = Path(__file__).resolve().parents[2] / "pptnc_proof"
    literal = re.compile(r"""__version__\s*=\s*["']\d+\.\d+""")
    assert not [p for p in root.rglob("*.py") if literal.search(p.read_text(encoding="utf-8"))]


def test_the_package_exports_the_whole_api():
    """Every command's function is a name of the package (lazily imported)."""
    for name in ("prove", "fidelity", "compare", "tune", "sweep", "report", "check", "simulate", "audit"):
        assert name in pptnc_proof.__all__ and callable(getattr(pptnc_proof, name))
