"""Stage 4, analysis: the checker's verdict ladder, suggestions, the audit, comparisons and sweeps."""

__all__ = []
