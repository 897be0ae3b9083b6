"""The Gaussian RBF network of the PPTNC law (Sai, Xu & Zhang 2023, Sect. 2.3).

``Ψ_j(Z) = exp(−‖Z − θ_j‖² / ϖ_j²)``, ``j = 1..b`` [text], with input
``Z = [q, q̇, y_d, ẏ_d, ÿ_d] ∈ ℝ^{5n}`` (the same Z for every joint) and
centres ``θ_j = c_j·𝟙`` with ``c_j`` evenly spaced in ``center_range``
(Sect. 4.1: b = 11 nodes in [−4, 4], ϖ = 6).

The controller uses the network only through ``‖Ψ(Z)‖²`` (the adaptive
law (30) estimates ``σ = ‖W*‖²``, not the weights).
"""

from dataclasses import dataclass

import numpy as np

__all__ = ["RBFNetwork", "network_input", "diagonal_norm2", "diagonal_coefficients", "diagonal_norm2_from"]


def network_input(q, dq, q_d, dq_d, ddq_d):
    """The network input ``Z = [q, q̇, y_d, ẏ_d, ÿ_d]`` (Sai, Xu & Zhang 2023, Sect. 3.1 [text]).

    Parameters
    ----------
    q, dq : numpy.ndarray
        ``(B, n)`` joint positions and velocities.
    q_d, dq_d, ddq_d : numpy.ndarray
        ``(B, n)`` or ``(n,)`` reference and derivatives.

    Returns
    -------
    numpy.ndarray
        ``(B, 5n)``.
    """
    q = np.asarray(q, dtype=float)
    shape = q.shape
    parts = [q, dq] + [np.broadcast_to(x, shape) for x in (q_d, dq_d, ddq_d)]
    return np.concatenate(parts, axis=-1)


def diagonal_coefficients(m, centers, width):
    """Per-node constants of :func:`diagonal_norm2_from` (Sai, Xu & Zhang 2023, Sect. 2.3 [text]).

    ``log Ψ_j² = −2 ‖Z − c_j 𝟙‖²/ϖ² = α ‖Z‖² + β_j ΣZ_k + γ_j`` with
    ``α = −2/ϖ²``, ``β_j = 4 c_j/ϖ²``, ``γ_j = −2 m c_j²/ϖ²``.

    Parameters
    ----------
    m : int
        Length of Z (5n).
    centers : array_like
        ``(b,)`` the scalars ``c_j``.
    width : float
        ``ϖ``.

    Returns
    -------
    alpha : float
    beta, gamma : numpy.ndarray
        ``(b,)``.
    """
    c = np.asarray(centers, dtype=float)
    w2 = float(width) ** 2
    return -2.0 / w2, 4.0 * c / w2, -2.0 * m * c * c / w2


def diagonal_norm2_from(z_sum, z_norm2, coefficients):
    """``‖Ψ(Z)‖² = Σ_j exp(α ‖Z‖² + β_j ΣZ_k + γ_j)`` (Sect. 2.3 [text], centres on the diagonal).

    Parameters
    ----------
    z_sum, z_norm2 : numpy.ndarray
        ``(B,)`` ``Σ_k Z_k`` and ``Σ_k Z_k²``.
    coefficients : tuple
        :func:`diagonal_coefficients`.

    Returns
    -------
    numpy.ndarray
        ``(B,)``.
    """
    alpha, beta, gamma = coefficients
    return np.exp((alpha * z_norm2)[..., None] + z_sum[..., None] * beta + gamma).sum(axis=-1)  # Σ_j Ψ_j²


def diagonal_norm2(z_sum, z_norm2, m, centers, width):
    """``‖Ψ(Z)‖²`` from ``Σ_k Z_k`` and ``‖Z‖²`` alone (centres ``c_j·𝟙``; Sai, Xu & Zhang 2023, Sect. 2.3 [text]).

    With every centre on the diagonal, ``‖Z − c_j 𝟙‖² = ‖Z‖² − 2 c_j Σ_k Z_k + m c_j²``
    (exact algebra), so ``‖Ψ‖² = Σ_j exp(−2 ‖Z − c_j 𝟙‖²/ϖ²)`` needs two
    reductions of Z instead of a ``(B, b, m)`` array. Agrees with
    :meth:`RBFNetwork.norm2` to rounding (``~1e-15`` relative for ``|Z_k| ≲ 10``).

    Parameters
    ----------
    z_sum, z_norm2 : numpy.ndarray
        ``(B,)`` ``Σ_k Z_k`` and ``Σ_k Z_k²``.
    m : int
        Length of Z (5n).
    centers : array_like
        ``(b,)`` the scalars ``c_j``.
    width : float
        ``ϖ``.

    Returns
    -------
    numpy.ndarray
        ``(B,)``.
    """
    return diagonal_norm2_from(z_sum, z_norm2, diagonal_coefficients(m, centers, width))


@dataclass(frozen=True)
class RBFNetwork:
    """Gaussian basis with centres on the diagonal ``c_j·𝟙`` and a common width.

    Attributes
    ----------
    centers : tuple of float
        The ``b`` scalars ``c_j``.
    width : float
        ``ϖ`` (all nodes share it).
    """

    centers: tuple
    width: float

    @classmethod
    def from_params(cls, network_params):
        """The network of a ``[network]`` section (Sect. 4.1 defaults: 11 nodes, [−4, 4], ϖ = 6).

        Parameters
        ----------
        network_params : pptnc_proof.input.params.NetworkParams

        Returns
        -------
        RBFNetwork
        """
        lo, hi = network_params.center_range
        centers = tuple(float(c) for c in np.linspace(lo, hi, network_params.nodes))
        return cls(centers=centers, width=float(network_params.width))

    @property
    def nodes(self):
        """Number of basis functions ``b``."""
        return len(self.centers)

    def activations(self, Z):
        """``Ψ_j(Z) = exp(−‖Z − c_j 𝟙‖²/ϖ²)`` (Sai, Xu & Zhang 2023, Sect. 2.3 [text]).

        Parameters
        ----------
        Z : numpy.ndarray
            ``(B, m)`` inputs.

        Returns
        -------
        numpy.ndarray
            ``(B, b)``.
        """
        Z = np.asarray(Z, dtype=float)
        c = np.asarray(self.centers)
        distance2 = ((Z[..., None, :] - c[:, None]) ** 2).sum(axis=-1)
        return np.exp(-distance2 / self.width ** 2)  # Sect. 2.3

    def norm2(self, Z):
        """``‖Ψ(Z)‖² = Σ_j Ψ_j(Z)²``, the only network quantity the law (30), (37) uses.

        Parameters
        ----------
        Z : numpy.ndarray
            ``(B, m)`` inputs.

        Returns
        -------
        numpy.ndarray
            ``(B,)``.
        """
        psi = self.activations(Z)
        return (psi * psi).sum(axis=-1)
