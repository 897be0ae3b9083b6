"""What every comparison controller shares: the controller interface of the
PPTNC law, input broadcasting and the explicit-Euler digital step.

The interface is the one of :mod:`pptnc_proof.dynamics.controller` (attributes ``n``,
``n_states``, ``name``; ``initial_state(batch)``; ``derivative(t, q, dq, ref,
state)`` -> ``ControlOutput``; ``digital_step(t, q, dq, ref, state, h)`` ->
``(ControlOutput, new_state)``). A comparator implements one method,
:meth:`Comparator.law`, returning the commanded torque, the time derivative of
its internal states and its diagnostics; the base class turns it into both
simulation modes:

* continuous: the states are integrated with the arm by the simulator;
* digital: the law is evaluated once per control period ``h`` (zero-order
  hold on τ) and the internal states are advanced by one explicit Euler step
  ``x_{k+1} = x_k + h ẋ_k`` (the comparators' adaptive laws are not stiff at
  the gains chosen here; each module states its gains).

The simulator saturates the commanded torque (paper eq. (20)); comparators
that need the saturated value themselves (PID anti-windup) receive ``tau_max``.

Two further pieces serve several comparators: :func:`build_model_free` (the
factory of the model-free learning comparators, which need only the arm's
torque limits) and :class:`ComputedTorqueComparator` (the static
sliding-mode laws SOPSMC and SFSMC, which command an acceleration through the
nominal model's computed torque).
"""

from __future__ import annotations

import numpy as np

from pptnc_proof.dynamics.comparators.nominal import computed_torque, nominal_arm, scenario_tau_max
from pptnc_proof.dynamics.protocol import ControlOutput

__all__ = ["Comparator", "ComputedTorqueComparator", "broadcast_reference", "build_model_free"]


def broadcast_reference(ref, shape):
    """Bring a ``ReferenceSample``'s arrays (``(n,)`` or ``(B, n)``) to ``shape``.

    Parameters
    ----------
    ref : pptnc_proof.input.reference.ReferenceSample
        ``q_d``, ``dq_d``, ``ddq_d``.
    shape : tuple of int
        ``(B, n)``.

    Returns
    -------
    tuple of numpy.ndarray
        ``(q_d, dq_d, ddq_d)``, each of ``shape``.
    """
    return tuple(np.broadcast_to(np.asarray(a, dtype=float), shape)
                 for a in (ref.q_d, ref.dq_d, ref.ddq_d))


class Comparator:
    """Base class of the six comparison controllers of Sect. 4.1.

    Parameters
    ----------
    n : int
        Number of joints.
    n_states : int
        Number of internal states (adaptive weights, integrators).
    name : str
        Short name used in tables and figures (``"pid"``, ``"dafc"``, ...).
    tau_max : array_like
        ``(n,)`` torque limits in N·m (paper eq. (20)).
    """

    def __init__(self, n, n_states, name, tau_max):
        self.n = int(n)
        self.n_states = int(n_states)
        self.name = str(name)
        self.tau_max = np.asarray(tau_max, dtype=float).reshape(self.n)

    def initial_state(self, batch):
        """Initial internal states: zero weights / integrators.

        Parameters
        ----------
        batch : int
            Number of trajectories ``B``.

        Returns
        -------
        numpy.ndarray
            ``(B, n_states)`` zeros.
        """
        return np.zeros((int(batch), self.n_states))

    def law(self, t, q, dq, ref, state):
        """The control law: ``(tau, state_dot, diagnostics)`` (override).

        Parameters
        ----------
        t : float
            Time in s.
        q, dq : numpy.ndarray
            ``(B, n)`` joint positions and velocities.
        ref : ReferenceSample
            ``q_d``, ``dq_d``, ``ddq_d`` as ``(n,)`` or ``(B, n)``.
        state : numpy.ndarray
            ``(B, n_states)``.

        Returns
        -------
        tuple
            ``tau (B, n)``, ``state_dot (B, n_states)``, ``dict`` of ``(B, n)`` arrays.
        """
        raise NotImplementedError

    def derivative(self, t, q, dq, ref, state):
        """Continuous mode: commanded torque and the states' time derivative.

        Parameters
        ----------
        t : float
            Time in s.
        q, dq : numpy.ndarray
            ``(B, n)``.
        ref : ReferenceSample
            The reference at ``t``.
        state : numpy.ndarray
            ``(B, n_states)``.

        Returns
        -------
        ControlOutput
        """
        q = np.atleast_2d(np.asarray(q, dtype=float))
        dq = np.atleast_2d(np.asarray(dq, dtype=float))
        state = np.asarray(state, dtype=float).reshape(q.shape[0], self.n_states)
        tau, state_dot, diagnostics = self.law(t, q, dq, ref, state)
        diagnostics = dict(diagnostics)
        diagnostics.setdefault("e1", q - broadcast_reference(ref, q.shape)[0])
        return ControlOutput(tau=tau, state_dot=state_dot, diagnostics=diagnostics)

    def digital_step(self, t, q, dq, ref, state, h):
        """Digital mode: τ held over ``[t, t+h)``, states by one explicit Euler step.

        Parameters
        ----------
        t : float
            Sampling instant in s.
        q, dq : numpy.ndarray
            ``(B, n)`` sampled states.
        ref : ReferenceSample
            The reference at ``t``.
        state : numpy.ndarray
            ``(B, n_states)``.
        h : float
            Control period in s.

        Returns
        -------
        tuple
            ``(ControlOutput, new_state)``, ``new_state = state + h · state_dot``.
        """
        out = self.derivative(t, q, dq, ref, state)
        new_state = np.asarray(state, dtype=float).reshape(out.tau.shape[0], self.n_states) \
            + h * out.state_dot
        return out, new_state


def build_model_free(controller_class, scenario):
    """Build a model-free comparator for the torque limits of the scenario's arm.

    Parameters
    ----------
    controller_class : type
        A :class:`Comparator` subclass constructed as ``controller_class(n, tau_max)``.
    scenario : pptnc_proof.input.params.Scenario
        Must have an ``[arm]`` section.

    Returns
    -------
    Comparator
        ``controller_class(n, tau_max)`` with the arm's ``(n,)`` limits.
    """
    tau_max = scenario_tau_max(scenario)
    return controller_class(len(tau_max), tau_max)


class ComputedTorqueComparator(Comparator):
    """A static law whose commanded acceleration goes through the nominal model.

    ``τ = M⁰(q) v + C⁰(q, q̇) q̇ + G⁰(q)`` with ``(v, s) = acceleration(e, ė,
    q̈_d, gains)``, ``e = q − q_d``; no internal state (``n_states = 0``). A
    subclass sets :attr:`acceleration` and :attr:`surface`, the diagnostic name
    of the sliding variable ``s``.

    Parameters
    ----------
    nominal : pptnc_proof.dynamics.arms.Arm
        Nominal model ``M⁰, C⁰, G⁰``.
    tau_max : array_like
        ``(n,)`` torque limits.
    gains : object
        The law's gains, passed to :attr:`acceleration`.
    name : str
        Short name (``"sopsmc"``, ``"sfsmc"``).
    """

    #: Diagnostic name of the sliding variable.
    surface = "s"

    def __init__(self, nominal, tau_max, gains, name):
        super().__init__(nominal.n, 0, name, tau_max)
        self.nominal = nominal
        self.gains = gains

    @staticmethod
    def acceleration(e, de, ddq_d, gains):
        """The commanded acceleration and the sliding variable ``(v, s)`` (override).

        Parameters
        ----------
        e, de : numpy.ndarray
            ``(B, n)`` tracking error ``q − q_d`` and its rate.
        ddq_d : numpy.ndarray
            ``(B, n)`` reference acceleration.
        gains : object
            The law's gains.

        Returns
        -------
        tuple of numpy.ndarray
            ``(v, s)``.
        """
        raise NotImplementedError

    def law(self, t, q, dq, ref, state):
        """Computed torque of :attr:`acceleration` with the nominal model.

        Parameters
        ----------
        t : float
        q, dq : numpy.ndarray
        ref : ReferenceSample
        state : numpy.ndarray
            ``(B, 0)``.

        Returns
        -------
        tuple
            ``tau``, empty ``state_dot``, diagnostics ``{surface: s}``.
        """
        q_d, dq_d, ddq_d = broadcast_reference(ref, q.shape)
        v, s = self.acceleration(q - q_d, dq - dq_d, ddq_d, self.gains)
        tau = computed_torque(self.nominal, q, dq, v)
        return tau, np.zeros((q.shape[0], 0)), {self.surface: s}

    @classmethod
    def for_scenario(cls, scenario, arm_nominal=None):
        """Build the controller with the nominal model of ``scenario`` and its limits.

        Parameters
        ----------
        scenario : pptnc_proof.input.params.Scenario
        arm_nominal : pptnc_proof.dynamics.arms.Arm, optional
            Override the nominal model (default
            :func:`~pptnc_proof.dynamics.comparators.nominal.nominal_arm`).

        Returns
        -------
        ComputedTorqueComparator
            ``cls(nominal, nominal.tau_max)``.
        """
        nominal = arm_nominal if arm_nominal is not None else nominal_arm(scenario)
        return cls(nominal, nominal.tau_max)
