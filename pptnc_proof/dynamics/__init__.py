"""Stage 3, dynamics: arms, the RBF network, the PPTNC law and the comparators, the simulators.

Numbers only: the law's numeric evaluators implement (are tested against)
the symbolic source in :mod:`pptnc_proof.theory`."""

__all__ = []
