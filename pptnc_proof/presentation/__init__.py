"""Stage 5, presentation: figures and the LaTeX/PDF report."""

__all__ = []
