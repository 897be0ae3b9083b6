"""Stage 1, input: parameter files, bundled scenarios, expressions in t and references.

Everything a user writes is validated here, once; later stages receive
frozen, checked objects."""

__all__ = []
