"""The controller protocol the simulator drives, and the primitives every controller shares.

``sig^a(x)`` (the paper's notation) and the actuator saturation (20) are
used by the PPTNC law and the comparators alike; they live here so that no
comparator depends on the PPTNC law module.

A controller has attributes ``n`` (joints), ``n_states`` (internal states)
and ``name``, and methods ``initial_state(batch)``,
``derivative(t, q, dq, ref, state) -> ControlOutput`` (continuous form) and
``digital_step(t, q, dq, ref, state, h) -> (ControlOutput, new_state)``
(digital form, zero-order hold on τ). Optional fast paths the simulator uses
when present: ``stage_derivative``, ``digital_update`` and ``diagnostics``
(see :class:`pptnc_proof.dynamics.controller.PPTNCController`).
"""

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

__all__ = ["ControlOutput", "Controller", "sig", "saturate"]


@dataclass(frozen=True)
class ControlOutput:
    """What a controller returns at one instant.

    Attributes
    ----------
    tau : numpy.ndarray
        ``(B, n)`` commanded torque (before the actuator saturation (20)).
    state_dot : numpy.ndarray
        ``(B, n_states)`` controller-state derivative (continuous mode).
    diagnostics : dict of str to numpy.ndarray
        ``(B, n)`` internal signals (see :data:`DIAGNOSTICS` for PPTNC).
    """

    tau: np.ndarray
    state_dot: np.ndarray
    diagnostics: dict = field(default_factory=dict)


@runtime_checkable
class Controller(Protocol):
    """What :func:`pptnc_proof.dynamics.simulate.simulate` needs of a controller.

    Attributes
    ----------
    n : int
        Number of joints.
    n_states : int
        Number of internal states per trajectory.
    name : str
        Short name for tables and figures.
    """

    n: int
    n_states: int
    name: str

    def initial_state(self, batch):
        """``(batch, n_states)`` initial internal states.

        Parameters
        ----------
        batch : int
        """

    def derivative(self, t, q, dq, ref, state):
        """Torque and internal-state derivative (continuous form).

        Parameters
        ----------
        t : float
        q, dq : numpy.ndarray
            ``(B, n)``.
        ref : pptnc_proof.input.reference.ReferenceSample
        state : numpy.ndarray
            ``(B, n_states)``.
        """

    def digital_step(self, t, q, dq, ref, state, h):
        """One control period: held torque and the next internal state.

        Parameters
        ----------
        t : float
        q, dq : numpy.ndarray
            ``(B, n)``.
        ref : pptnc_proof.input.reference.ReferenceSample
        state : numpy.ndarray
            ``(B, n_states)``.
        h : float
            Control period.
        """


def sig(x, power):
    """``sig^a(x) = |x|^a sign(x)`` (Sai, Xu & Zhang 2023, notation of Sect. 2).

    Parameters
    ----------
    x : numpy.ndarray
    power : float

    Returns
    -------
    numpy.ndarray
    """
    return np.sign(x) * np.abs(x) ** power


def saturate(tau, tau_max):
    """Actuator saturation ``sat(τ_i) = clip(τ_i, −τ_max,i, τ_max,i)`` (Sai, Xu & Zhang 2023, eq. (20) [text]).

    Parameters
    ----------
    tau : numpy.ndarray
        ``(B, n)``.
    tau_max : numpy.ndarray
        ``(n,)``.

    Returns
    -------
    numpy.ndarray
    """
    return np.clip(tau, -tau_max, tau_max)  # (20)
