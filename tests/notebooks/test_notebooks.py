"""The derivation notebooks run top to bottom without errors, each within its time limit, show their figures,
use only the public API (``import pptnc_proof as pp``), and are committed without outputs."""

import json
import re
import sys
from pathlib import Path

import nbformat
import pytest

NOTEBOOK_DIR = Path(__file__).resolve().parents[2] / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("*.ipynb"))
#: Seconds allowed for any one cell (each notebook is designed to finish in well under two minutes).
CELL_TIMEOUT = 120


def _kernel_manager(tmp_path):
    """A kernel manager whose ``python3`` kernel is the interpreter running the tests."""
    from jupyter_client import KernelManager
    from jupyter_client.kernelspec import KernelSpecManager

    spec_dir = tmp_path / "kernels" / "python3"
    spec_dir.mkdir(parents=True)
    (spec_dir / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "Python 3 (tests)", "language": "python"}))
    specs = KernelSpecManager(kernel_dirs=[str(tmp_path / "kernels")])
    return KernelManager(kernel_name="python3", kernel_spec_manager=specs)


def test_the_notebooks_exist():
    """The five notebooks are present (05: the step-by-step proof check)."""
    assert [p.name for p in NOTEBOOKS] == ["01_lemmas.ipynb", "02_theorem1_constants.ipynb",
                                           "03_two_joint_audit.ipynb", "04_nine_joint.ipynb",
                                           "05_proof_check.ipynb"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_committed_without_outputs(path):
    """No code cell carries outputs or an execution count."""
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, path.name


#: A line importing the package other than ``import pptnc_proof as pp``, or the lemmas package directly.
_PRIVATE_IMPORT = re.compile(r"^\s*(from\s+(pptnc_proof|lemmas)\b|import\s+(lemmas\b|pptnc_proof(?!\s+as\s+pp\s*$)))",
                             re.MULTILINE)
#: A cell that shows a figure: pyplot's show, or the display of one of the package's figures.
_FIGURE_CELL = re.compile(r"plt\.show\(\)|display\((pp\.\w*figure|shown\[)")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_only_the_public_api(path):
    """Each notebook imports the package only as ``import pptnc_proof as pp`` (no submodule, no ``lemmas``)."""
    nb = nbformat.read(path, as_version=4)
    code = "\n".join(cell.source for cell in nb.cells if cell.cell_type == "code")
    assert "import pptnc_proof as pp" in code
    assert not _PRIVATE_IMPORT.search(code), _PRIVATE_IMPORT.search(code).group(0)


def test_private_import_pattern_has_teeth():
    """The import check refuses a submodule import and ``import lemmas``, accepts ``import pptnc_proof as pp``."""
    assert _PRIVATE_IMPORT.search("from pptnc_proof.analysis.checker import check")
    assert _PRIVATE_IMPORT.search("import lemmas") and _PRIVATE_IMPORT.search("import pptnc_proof")
    assert not _PRIVATE_IMPORT.search("import pptnc_proof as pp\nimport numpy as np")


def test_package_figures_display_as_png():
    """A figure of the package carries ``_repr_png_`` (Jupyter shows it without pyplot): a PNG of the figure."""
    from pptnc_proof.presentation.figures import new_figure

    fig = new_figure(figsize=(2, 1))
    fig.subplots().plot([0, 1], [1, 0])
    assert fig._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_executes(path, tmp_path, monkeypatch):
    """Every cell runs without an error on the test interpreter's kernel, within CELL_TIMEOUT seconds, with
    Jupyter's inline backend; every figure cell yields at least one image."""
    from nbclient import NotebookClient

    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=CELL_TIMEOUT, kernel_name="python3", km=_kernel_manager(tmp_path),
                            resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    errors = [out for cell in nb.cells if cell.cell_type == "code" for out in cell.outputs
              if out.get("output_type") == "error"]
    assert not errors
    assert any(cell.outputs for cell in nb.cells if cell.cell_type == "code")
    figure_cells = [cell for cell in nb.cells if cell.cell_type == "code" and _FIGURE_CELL.search(cell.source)]
    for cell in figure_cells:
        images = [out for out in cell.outputs if "image/png" in out.get("data", {})]
        assert images, cell.source[:200]
    bare = [out for cell in nb.cells if cell.cell_type == "code" for out in cell.outputs
            if str(out.get("data", {}).get("text/plain", "")).startswith("<Figure size")
            and "image/png" not in out.get("data", {})]
    assert not bare  # a figure shown as its text repr only
