"""Stage 2, theory: the mathematics of Theorem 1, with no arms and no simulation.

The constants (28), (62), Λ1, Λ2, the symbolic law and Lyapunov function, and
the step-by-step proof checker. Imports only :mod:`lemmas`, :mod:`pptnc_proof.errors`
and :mod:`pptnc_proof.input`."""

__all__ = []
