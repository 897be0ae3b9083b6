"""pptnc_proof.analysis.codegen: the package names its three modules, and each imports."""

import importlib

import pptnc_proof.analysis.codegen as codegen


def test_the_package_lists_its_modules_and_each_imports():
    """``__all__`` names printer, generate and sil, and every one of them imports with its own ``__all__``."""
    assert set(codegen.__all__) == {"printer", "generate", "sil"}
    for name in codegen.__all__:
        module = importlib.import_module(f"pptnc_proof.analysis.codegen.{name}")
        assert module.__all__ and all(hasattr(module, item) for item in module.__all__)
