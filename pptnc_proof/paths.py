"""Where the package's own data lives (URDF models, bundled scenarios, report templates).

The lowest layer with :mod:`pptnc_proof.errors`: every module that reads
package data takes its directory from here, so moving a module never moves
the data it reads.
"""

from pathlib import Path

__all__ = ["PACKAGE_DIR", "DATA_DIR", "EXAMPLES_DIR", "TEMPLATE_DIR"]

#: The ``pptnc_proof`` package directory.
PACKAGE_DIR = Path(__file__).resolve().parent

#: URDF models and the reconstruction registry.
DATA_DIR = PACKAGE_DIR / "data"

#: The bundled scenario files (``pptnc scenarios``).
EXAMPLES_DIR = PACKAGE_DIR / "examples"

#: Jinja2 templates of the report.
TEMPLATE_DIR = PACKAGE_DIR / "templates"
