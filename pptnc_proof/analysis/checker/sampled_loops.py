"""The sampled-loop gain rule: which k keeps a sampled e1 or s2 loop below the period-2 limit (one home).

Project rule [project] (docs/reconstruction.md, "Sampled loops"), used by the checker's findings
(:mod:`~pptnc_proof.analysis.checker.practical`) and by ``pptnc check --suggest``
(:mod:`pptnc_proof.analysis.suggest`).

Where it comes from. With the inner loop ideal, the e1 loop sampled at the period ``h`` is the map
``e ← e − h·u(e)`` with ``u(e) = ξ̄1 tanh(e ξ̄1/l)``, ``ξ̄1 = s(k sig^{1/2}(e) + (c/2) e³)`` (26)–(27)
[recon]. The map is locally unstable where its slope ``h·u′(e)`` exceeds :data:`LOOP_GAIN_LIMIT` = 2
(the period-doubling onset ``1 − h u′ = −1``). Away from the cubic, ``u(e) = s k √e tanh(s k e^{3/2}/l)``;
substituting ``e = (l/(s k))^{2/3} y`` gives ``u′(e) = (s k)^{4/3} l^{−1/3} U′(y)`` with
``U(y) = √y tanh(y^{3/2})``, whose largest slope is ``max_y U′(y) = 1.0909…`` (at ``y ≈ 0.789``),
rounded down to :data:`PEAK_SLOPE` = 1.09. So the sampled loop's peak slope is::

    h · b · (1.09 (s k)^{4/3} / l^{1/3} + linear)

with ``b`` the input gain (1 for the e1 loop; ``b̄_i = max_q (M⁻¹)_ii`` for the s2 loop) and ``linear``
the slope of a term of ξ̄ linear in its error (0 for e1; :data:`S2_LINEAR_SLOPE` = 3/2 for the
``(3/2) s2`` of (37)). The rule puts this at a target below the limit: :data:`E1_GAIN_TARGET` = 1.4
for the e1 loop and :data:`S2_GAIN_TARGET` = 1.5 for the s2 loop, margins of 30 % and 25 % under 2
(the project's choice). :func:`gain_for_target` solves it for ``k``, :func:`smoothing_for_target`
for ``l``.

The cubic term: its slope ``(3/2) s c s2²`` (:data:`CUBIC_SLOPE` times ``s c s2²``) grows with the
error; keeping ``h b̄ (3/2) s c2 s2² ≤ 1.5`` up to the amplitude where the cubic alone reaches the
torque limit, ``(s c2/2) s2³ = τ_max``, gives :func:`c2_cap`.
"""

import numpy as np

__all__ = ["LOOP_GAIN_LIMIT", "PEAK_SLOPE", "E1_GAIN_TARGET", "S2_GAIN_TARGET", "S2_LINEAR_SLOPE", "CUBIC_SLOPE",
           "peak_loop_gain", "gain_for_target", "smoothing_for_target", "c2_cap"]

#: Stability limit of the sampled loop's slope ``h·u′`` (period-2 onset of ``e ← e − h u(e)``).
LOOP_GAIN_LIMIT = 2.0
#: ``max_y d/dy (√y tanh y^{3/2}) = 1.0909…``, rounded down: the peak slope of the tanh-smoothed
#: ``k sig^{1/2}`` term is ``PEAK_SLOPE (s k)^{4/3}/l^{1/3}``.
PEAK_SLOPE = 1.09
#: Target peak gain of the sampled e1 loop (below :data:`LOOP_GAIN_LIMIT`).
E1_GAIN_TARGET = 1.4
#: Target peak gain of the sampled s2 loop (below :data:`LOOP_GAIN_LIMIT`).
S2_GAIN_TARGET = 1.5
#: Slope of the ``(3/2) s2`` term of ξ̄2 (37) [recon].
S2_LINEAR_SLOPE = 1.5
#: ``d/dx ((1/2) x³) = (3/2) x²``: the slope factor of the cubic terms ``(c/2) x³`` of (27) and (37).
CUBIC_SLOPE = 1.5


def peak_loop_gain(h, s, k, l, b=1.0, linear=0.0):
    """``h·b·(PEAK_SLOPE (s k)^{4/3}/l^{1/3} + linear)``: the sampled loop's peak slope (module docstring).

    Parameters
    ----------
    h : float
        Control period, s.
    s : float
        ``γ/T_c``.
    k, l : float or array_like
        The gain of the ``sig^{1/2}`` term and the smoothing constant.
    b : float or array_like, optional
        Input gain (1 for the e1 loop).
    linear : float, optional
        Slope of a linear term of ξ̄ (0 for e1, :data:`S2_LINEAR_SLOPE` for s2).

    Returns
    -------
    float or numpy.ndarray
    """
    return h * b * (PEAK_SLOPE * (s * np.asarray(k, dtype=float)) ** (4 / 3) / np.asarray(l, dtype=float) ** (1 / 3)
                    + linear)


def gain_for_target(h, s, l, target=E1_GAIN_TARGET, b=1.0, linear=0.0):
    """The ``k`` with :func:`peak_loop_gain` equal to ``target``; 0 where no positive k reaches it.

    ``k = ((target/(h b) − linear) l^{1/3} / PEAK_SLOPE)^{3/4} / s``.

    Parameters
    ----------
    h, s, l : float
        Control period, ``γ/T_c``, smoothing constant.
    target : float, optional
        :data:`E1_GAIN_TARGET` (default) or :data:`S2_GAIN_TARGET`.
    b : float or array_like, optional
        Input gain (per joint for the s2 loop).
    linear : float, optional
        See :func:`peak_loop_gain`.

    Returns
    -------
    float or numpy.ndarray
        A float for scalar ``b``.
    """
    inner = (target / (h * np.asarray(b, dtype=float)) - linear) * l ** (1.0 / 3.0) / PEAK_SLOPE
    k = np.where(inner > 0, np.maximum(inner, 0.0) ** 0.75 / s, 0.0)
    return float(k) if k.ndim == 0 else k


def smoothing_for_target(h, s, k, target=E1_GAIN_TARGET):
    """The ``l`` with the e1 loop's :func:`peak_loop_gain` equal to ``target``: ``(PEAK_SLOPE h (s k)^{4/3}/target)³``.

    Parameters
    ----------
    h, s, k : float
        Control period, ``γ/T_c``, gain.
    target : float, optional

    Returns
    -------
    float
    """
    return (PEAK_SLOPE * h * (s * k) ** (4 / 3) / target) ** 3


def c2_cap(h, s, b, tau_max, target=S2_GAIN_TARGET):
    """Upper bound on c2 from the cubic of (37): its slope ``h b (3/2) s c2 s2²`` at most ``target`` up to the
    amplitude ``(s c2/2) s2³ = τ_max`` — ``c2 ≤ (target/(3/2))³ / (s (h b)³ (2 τ_max)²)``.

    Parameters
    ----------
    h, s : float
        Control period and ``γ/T_c``.
    b, tau_max : float or array_like
        Input gain bound and torque limit per joint.
    target : float, optional

    Returns
    -------
    numpy.ndarray
    """
    b, tau_max = np.asarray(b, dtype=float), np.asarray(tau_max, dtype=float)
    return (target / CUBIC_SLOPE) ** 3 / (s * (h * b) ** 3 * (2.0 * tau_max) ** 2)
