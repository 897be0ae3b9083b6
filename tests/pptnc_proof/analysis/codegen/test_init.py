"""pptnc_proof.analysis.codegen: the package's three modules each import and declare what they export."""

import importlib

import pptnc_proof.analysis.codegen as codegen


def test_the_package_documents_its_modules_and_each_imports():
    """The docstring names printer, generate and sil; each imports and every name of its ``__all__`` exists."""
    assert codegen.__all__ == []
    for name in ("printer", "generate", "sil"):
        assert f"codegen.{name}" in codegen.__doc__
        module = importlib.import_module(f"pptnc_proof.analysis.codegen.{name}")
        assert module.__all__ and all(hasattr(module, item) for item in module.__all__)
