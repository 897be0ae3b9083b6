"""A scenario resolved once: the arm, its events, torque limits, ``s``, the reference and the start.

Every command needs the same handful of facts about a validated scenario
file, and each used to work them out on its own. :func:`resolve` works
them out once and returns a :class:`ResolvedScenario`:

- the arm at ``t = 0`` and the arm in force after each ``[[arm.events]]``
  entry (changes accumulate, in time order);
- the joint count and the torque limits ``τ_max`` of (20) — the file's, or
  the arm model's defaults (:func:`scenario_tau_max`, which needs no arm);
- the loop-gain factor ``s = γ/T_c`` of (27), (30), (37), with γ of (28)
  from :func:`pptnc_proof.theory.theorem.theorem_constants` (computed when
  first asked for: a comparator run does not need it);
- the reference ``y_d(t)`` and its derivatives, and the disturbance
  ``τ_d(t)`` (:class:`pptnc_proof.input.reference.Reference`);
- the stated disturbance bound d̄, the nominal initial state and the
  Monte Carlo box of ``[initial]``.

The module also holds the two plant facts that more than one stage needs,
once: the rule that decides which arm is in force at a control step
(:func:`event_steps`, :func:`arm_at_steps`; the simulator switches at the
first step whose midpoint ``(k + ½)·dt`` lies after the event time), and the
decoupled plant terms ``f``, ``b`` of (24) with the unknown function F(Z)
of (29) along a recorded run (:func:`plant_terms`, :func:`unknown_function`,
:func:`unknown_function_along`).
"""

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from pptnc_proof.errors import InputError
from pptnc_proof.input.reference import Reference

__all__ = [
    "ResolvedScenario",
    "resolve",
    "scenario_tau_max",
    "scenario_d_bar",
    "scenario_bounds",
    "constants_for_scenario",
    "loop_gain",
    "scenario_arm",
    "build_plant",
    "initial_conditions",
    "box_initial_states",
    "scenario_reference",
    "event_steps",
    "arm_at_steps",
    "plant_terms",
    "plant_terms_along",
    "unknown_function",
    "unknown_function_along",
]


# ---------------------------------------------------------------- numbers without an arm


def scenario_tau_max(scenario):
    """The torque limits ``τ_max`` of (20) a scenario's arm uses: the file's, or the model's defaults.

    No arm is built for the built-in models (their defaults are the paper's,
    Sect. 4.1: 300 N·m per joint; Sect. 4.2 for ``nine_link``); a URDF arm
    without ``tau_max`` is loaded for its effort limits.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    tuple of float or None
        None when the scenario has no ``[arm]`` (or no limits to take).
    """
    spec = scenario.arm
    if spec is None:
        return None
    if spec.tau_max is not None:
        return tuple(float(v) for v in spec.tau_max)
    if spec.model is None:
        return tuple(float(v) for v in scenario_arm(scenario).tau_max) if spec.urdf else None
    from pptnc_proof.dynamics.arms import NINE_LINK_TAU_MAX, PAPER_TAU_MAX

    limits = NINE_LINK_TAU_MAX if spec.model == "nine_link" else PAPER_TAU_MAX
    return tuple(float(v) for v in np.atleast_1d(limits))


def scenario_d_bar(scenario):
    """The stated disturbance bound d̄: ``[bounds] d_bar`` wins over ``[disturbance] d_bar``.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    float or tuple of float or None
        None when neither section states one (no disturbance: d̄ = 0).
    """
    if scenario.bounds.d_bar is not None:
        return scenario.bounds.d_bar
    return scenario.disturbance.d_bar or None


def scenario_bounds(scenario):
    """The bounds of a scenario that Λ1, Λ2 need: ``τ_max``, d̄, σ, δ.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    dict
        Keyword arguments ``tau_max, d_bar, sigma, delta`` of
        :func:`pptnc_proof.theory.theorem.theorem_constants`.
    """
    return {"tau_max": scenario_tau_max(scenario), "d_bar": scenario_d_bar(scenario),
            "sigma": scenario.bounds.sigma, "delta": scenario.bounds.delta}


def constants_for_scenario(scenario):
    """:func:`pptnc_proof.theory.theorem.theorem_constants` with a scenario's controller and bounds.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    pptnc_proof.theory.theorem.TheoremConstants

    Raises
    ------
    pptnc_proof.errors.ConditionViolation
        If a hypothesis needed for γ fails.
    """
    from pptnc_proof.theory.theorem import theorem_constants

    return theorem_constants(scenario.controller, **scenario_bounds(scenario))


def loop_gain(controller):
    """The loop-gain factor ``s = γ/T_c`` of the PPTNC law (27), (30), (37); γ of (28).

    Sai, Xu & Zhang 2023, Theorem 1 and eq. (28) [recon], through
    :func:`pptnc_proof.theory.theorem.theorem_constants`.

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    float

    Raises
    ------
    pptnc_proof.errors.ConditionViolation
        If a hypothesis needed for γ fails.
    """
    from pptnc_proof.theory.theorem import theorem_constants

    return float(theorem_constants(controller).s)


# ---------------------------------------------------------------- the arm and the start


def scenario_arm(scenario):
    """The arm of a scenario's ``[arm]`` at ``t = 0`` (the one place a scenario's arm is built).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    pptnc_proof.dynamics.arms.Arm

    Raises
    ------
    InputError
        No ``[arm]`` section, or an arm the arm builder rejects.
    """
    from pptnc_proof.dynamics.arms import build_arm

    spec = scenario.arm
    if spec is None:
        raise InputError("[arm] is required to simulate (model = \"two_link\"|\"nine_link\" or urdf)",
                         code="missing-key")
    return build_arm(model=spec.model, urdf=spec.urdf, tau_max=spec.tau_max, parameters=dict(spec.parameters),
                     joints=spec.joints, locked=dict(spec.locked) or None)


def build_plant(scenario):
    """The arm of a scenario, and the arms in force after each ``[[arm.events]]`` entry.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    arm : pptnc_proof.dynamics.arms.Arm
    events : list of (float, Arm)
        ``(time, arm for t > time)`` in time order; changes accumulate.

    Raises
    ------
    InputError
        No ``[arm]`` section, or an arm/event the arm builder rejects.
    """
    arm = scenario_arm(scenario)
    events, current = [], arm
    for event in sorted(scenario.arm.events, key=lambda e: e.time):
        current = current.with_parameters(**dict(event.parameters))
        events.append((float(event.time), current))
    return arm, events


def initial_conditions(scenario, n, batch_initial=None):
    """``(q(0), q̇(0))`` as ``(B, n)`` arrays: ``batch_initial``, else ``[initial]``, else zeros.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    n : int
    batch_initial : tuple of array_like, optional
        ``(q0, dq0)``, each ``(B, n)`` (or ``(n,)``).

    Returns
    -------
    q0, dq0 : numpy.ndarray

    Raises
    ------
    InputError
        Wrong shapes or non-finite values.
    """
    if batch_initial is None:
        q0 = np.zeros(n) if scenario.initial.q is None else np.asarray(scenario.initial.q, dtype=float)
        dq0 = np.zeros(n) if scenario.initial.dq is None else np.asarray(scenario.initial.dq, dtype=float)
    else:
        try:
            q0, dq0 = (np.asarray(x, dtype=float) for x in batch_initial)
        except (TypeError, ValueError):
            raise InputError("batch_initial must be a pair (q0, dq0) of numeric arrays", code="bad-shape") from None
    q0, dq0 = np.atleast_2d(q0), np.atleast_2d(dq0)
    if q0.ndim != 2 or q0.shape[1] != n or q0.shape != dq0.shape:
        raise InputError(f"initial q and dq must both be (B, {n}); got {q0.shape} and {dq0.shape}",
                         code="bad-shape")
    if not (np.isfinite(q0).all() and np.isfinite(dq0).all()):
        raise InputError("initial q or dq contains NaN or inf", code="not-finite")
    return q0.copy(), dq0.copy()


_REFERENCE_CACHE = {}


def box_initial_states(scenario, n, samples, seed):
    """Initial states drawn uniformly from the ``[initial]`` box around the reference start.

    ``q0 ~ U(q_d(0) ± box_q)``, ``q̇0 ~ U(q̇_d(0) ± box_dq)`` per joint.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    n : int
        Joints.
    samples : int
        Number of states (≥ 1).
    seed : int
        Seed of ``numpy.random.default_rng``.

    Returns
    -------
    tuple of numpy.ndarray
        ``(q0, dq0)``, each ``(samples, n)``.
    """
    from pptnc_proof.input.reference import Reference

    if isinstance(samples, bool) or int(samples) < 1:
        raise InputError(f"--samples must be >= 1, got {samples}", code="out-of-range")
    start = Reference.from_scenario(scenario, n).sample(np.zeros(1))
    q_ref, dq_ref = np.asarray(start.q_d)[0], np.asarray(start.dq_d)[0]
    rng = np.random.default_rng(int(seed))
    box_q, box_dq = scenario.initial.box_q, scenario.initial.box_dq
    q0 = q_ref + rng.uniform(-box_q, box_q, size=(int(samples), n))
    dq0 = dq_ref + rng.uniform(-box_dq, box_dq, size=(int(samples), n))
    return q0, dq0


def scenario_reference(scenario, n):
    """``Reference.from_scenario`` memoised on the expressions it reads (sympy set-up costs ~30 ms).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    n : int
        Number of joints.

    Returns
    -------
    pptnc_proof.input.reference.Reference
        ``y_d`` with its derivatives, and ``τ_d``.
    """
    arm_model = scenario.arm.model if scenario.arm is not None else None
    key = (tuple(scenario.reference.q_d or ()), arm_model, tuple(scenario.disturbance.tau_d or ()), int(n))
    reference = _REFERENCE_CACHE.get(key)
    if reference is None:
        reference = Reference.from_scenario(scenario, n)
        if len(_REFERENCE_CACHE) >= 64:
            _REFERENCE_CACHE.clear()
        _REFERENCE_CACHE[key] = reference
    return reference


# ---------------------------------------------------------------- which arm, when


def _first_step_after(time, dt):
    """The smallest step ``k ≥ 0`` whose midpoint ``(k + ½)·dt`` lies after ``time``."""
    guess = (time / dt - 0.5) if math.isfinite(time / dt) else 0.0
    k = max(0, int(math.floor(guess)))
    while (k + 0.5) * dt <= time:
        k += 1
    while k > 0 and (k - 0.5) * dt > time:
        k -= 1
    return k


def event_steps(events, dt):
    """The first control step at which each event's arm is in force.

    The simulator's rule: the arm of an event at time ``t_e`` is used for the
    steps ``k`` whose midpoint ``(k + ½)·dt`` lies after ``t_e`` (so a step
    is integrated with one arm throughout).

    Parameters
    ----------
    events : sequence of (float, Arm)
        In time order, as from :func:`build_plant`.
    dt : float
        Control period (or fixed step), s.

    Returns
    -------
    tuple of int
        One step index per event, non-decreasing.
    """
    return tuple(_first_step_after(float(time), float(dt)) for time, _ in events)


def arm_at_steps(arm, events, t, dt):
    """The arm in force at each recorded step, by the simulator's rule (:func:`event_steps`).

    Parameters
    ----------
    arm : pptnc_proof.dynamics.arms.Arm
        The arm at t = 0.
    events : sequence of (float, Arm)
        From :func:`build_plant`.
    t : numpy.ndarray
        ``(T,)`` recorded times ``k·dt``.
    dt : float
        Control period.

    Returns
    -------
    list of tuple
        ``(mask (T,) bool, arm)``, the masks partitioning the steps.
    """
    steps = np.rint(np.asarray(t, dtype=float) / dt)
    starts = (-np.inf,) + tuple(float(k) for k in event_steps(events, dt)) + (np.inf,)
    arms = [arm] + [later for _, later in events]
    return [((steps >= starts[i]) & (steps < starts[i + 1]), segment) for i, segment in enumerate(arms)]


# ---------------------------------------------------------------- F(Z) along a run


def plant_terms(arm, q, dq, ddq):
    """Per-joint ``f`` and ``b`` of the decoupled plant (Sai, Xu & Zhang 2023, eq. (24) [text]).

    ``f_i = −M_ii⁻¹ (Σ_{j≠i} M_ij q̈_j + (C q̇)_i + G_i)``, ``b_i = M_ii⁻¹``.

    Parameters
    ----------
    arm : pptnc_proof.dynamics.arms.Arm
        The true arm.
    q, dq, ddq : numpy.ndarray
        ``(N, n)`` states and recorded accelerations.

    Returns
    -------
    tuple of numpy.ndarray
        ``(f, b)``, each ``(N, n)``.
    """
    M = np.asarray(arm.mass_matrix(q))
    diag = np.diagonal(M, axis1=-2, axis2=-1)
    coupling = np.einsum("kij,kj->ki", M, ddq) - diag * ddq  # Σ_{j≠i} M_ij q̈_j
    bias = np.asarray(arm.bias(q, dq))  # C q̇ + G
    b = 1.0 / diag  # (24): b = M_ii⁻¹
    return -b * (coupling + bias), b  # (24): f


def unknown_function(f, ddq_d, xi1_dot_values, e1):
    """``F(Z) = f(x) − ÿ_d − ξ̇1 + e1`` (Sai, Xu & Zhang 2023, eq. (29) [recon]).

    Parameters
    ----------
    f, ddq_d, xi1_dot_values, e1 : numpy.ndarray
        Arrays of equal shape (per joint).

    Returns
    -------
    numpy.ndarray
    """
    return f - ddq_d - xi1_dot_values + e1  # (29)


def plant_terms_along(arm, events, t, dt, q, dq, ddq):
    """``f``, ``b`` of (24) along recorded steps, each step with the arm in force (:func:`arm_at_steps`).

    Parameters
    ----------
    arm : pptnc_proof.dynamics.arms.Arm
    events : sequence of (float, Arm)
    t : numpy.ndarray
        ``(T,)`` recorded times.
    dt : float
        Control period.
    q, dq, ddq : numpy.ndarray
        ``(T, n)``.

    Returns
    -------
    tuple of numpy.ndarray
        ``(f, b)``, each ``(T, n)``.
    """
    f, b = np.empty_like(q), np.empty_like(q)
    for mask, segment_arm in arm_at_steps(arm, events, t, dt):
        if mask.any():
            f[mask], b[mask] = plant_terms(segment_arm, q[mask], dq[mask], ddq[mask])
    return f, b


def unknown_function_along(record, arm, events=(), member=0, xi1_dot_values=None):
    """F(Z) of (29) along one member of a record, with the true arm and the recorded ``q̈``.

    Sai, Xu & Zhang 2023, eqs. (24) [text] and (29) [recon].

    Parameters
    ----------
    record : pptnc_proof.dynamics.record.SimulationRecord
        Needs ``q``, ``dq``, ``ddq``, ``ddq_d``, ``e1`` and (unless given)
        ``xi1_dot``.
    arm : pptnc_proof.dynamics.arms.Arm
        The arm at ``t = 0``.
    events : sequence of (float, Arm), optional
        Arms in force after each event time (:func:`build_plant`).
    member : int, optional
        Batch member.
    xi1_dot_values : numpy.ndarray, optional
        ``(T, n)`` ξ̇1 to use instead of the record's.

    Returns
    -------
    tuple of numpy.ndarray
        ``(F, f, b)``, each ``(T, n)``.
    """
    q, dq, ddq = (getattr(record, key)[:, member, :] for key in ("q", "dq", "ddq"))
    f, b = plant_terms_along(arm, events, record.t, record.dt, q, dq, ddq)
    dxi1 = record.xi1_dot[:, member, :] if xi1_dot_values is None else xi1_dot_values
    return unknown_function(f, record.ddq_d[:, member, :], dxi1, record.e1[:, member, :]), f, b


# ---------------------------------------------------------------- the resolved scenario


@dataclass(frozen=True)
class ResolvedScenario:
    """A validated scenario with everything a simulation needs worked out once (module docstring).

    Build it with :func:`resolve`. ``s``, ``constants`` and ``reference``
    are computed when first read (γ needs the theorem's hypotheses; a
    comparator run never reads ``s``).

    Attributes
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The file as validated.
    arm : pptnc_proof.dynamics.arms.Arm
        The arm at ``t = 0``.
    events : tuple of (float, Arm)
        ``(time, arm for t > time)`` in time order.
    tau_max : numpy.ndarray
        ``(n,)`` torque limits (20), N·m.
    d_bar : float or tuple of float or None
        The stated disturbance bound (:func:`scenario_d_bar`).
    q0, dq0 : numpy.ndarray
        ``(1, n)`` nominal initial state (``[initial]``, zeros by default).
    box_q, box_dq : float
        Half-widths of the Monte Carlo box of ``[initial]``.
    """

    scenario: object
    arm: object
    events: tuple
    tau_max: np.ndarray
    d_bar: object
    q0: np.ndarray
    dq0: np.ndarray
    box_q: float
    box_dq: float

    @property
    def n(self):
        """Number of joints."""
        return int(self.arm.n)

    @property
    def name(self):
        """The scenario's name."""
        return self.scenario.name

    @property
    def controller(self):
        """The scenario's ``[controller]`` (:class:`pptnc_proof.input.params.ControllerParams`)."""
        return self.scenario.controller

    @property
    def simulation(self):
        """The scenario's ``[simulation]`` (:class:`pptnc_proof.input.params.SimulationSpec`)."""
        return self.scenario.simulation

    @cached_property
    def s(self):
        """The loop-gain factor ``s = γ/T_c`` of the PPTNC law, γ of (28) (:func:`loop_gain`)."""
        return loop_gain(self.scenario.controller)

    @cached_property
    def constants(self):
        """Theorem 1's constants with the scenario's bounds (:func:`constants_for_scenario`)."""
        return constants_for_scenario(self.scenario)

    @cached_property
    def reference(self):
        """``y_d(t)``, its derivatives and ``τ_d(t)`` (:class:`pptnc_proof.input.reference.Reference`)."""
        return scenario_reference(self.scenario, self.n)

    def switch_steps(self, dt):
        """The first control step of each event's arm (:func:`event_steps`).

        Parameters
        ----------
        dt : float
            Control period (or fixed step), s.

        Returns
        -------
        tuple of int
        """
        return event_steps(self.events, dt)

    def arms(self):
        """The arm at ``t = 0`` followed by each event's arm.

        Returns
        -------
        list of pptnc_proof.dynamics.arms.Arm
        """
        return [self.arm] + [later for _, later in self.events]

    def initial(self, batch_initial=None):
        """``(q(0), q̇(0))`` as ``(B, n)`` arrays (:func:`initial_conditions`).

        Parameters
        ----------
        batch_initial : tuple of array_like, optional
            ``(q0, dq0)`` of shape ``(B, n)``; default the nominal start.

        Returns
        -------
        q0, dq0 : numpy.ndarray
        """
        if batch_initial is None:
            return self.q0.copy(), self.dq0.copy()
        return initial_conditions(self.scenario, self.n, batch_initial)

    def pptnc_controller(self, s=None):
        """The PPTNC law of the scenario's ``[controller]`` and ``[network]`` for this arm.

        Its digital update scheme is the scenario's ``[simulation]``
        ``eta_update`` / ``sigma_update``.

        Parameters
        ----------
        s : float, optional
            Loop-gain factor; default :attr:`s`.

        Returns
        -------
        pptnc_proof.dynamics.controller.PPTNCController
        """
        from pptnc_proof.dynamics.controller import PPTNCController

        sim = self.scenario.simulation
        return PPTNCController(self.scenario.controller, self.scenario.network, self.tau_max, self.n,
                               s=self.s if s is None else s, eta_update=sim.eta_update,
                               sigma_update=sim.sigma_update)

    def with_simulation(self, **changes):
        """The same resolved plant with ``[simulation]`` fields replaced (no arm is rebuilt).

        Parameters
        ----------
        **changes
            Fields of :class:`pptnc_proof.input.params.SimulationSpec`
            (``dt``, ``mode``, ``eta_update``, ...); None leaves a field as it is.

        Returns
        -------
        ResolvedScenario
        """
        from dataclasses import replace

        return replace(self, scenario=self.scenario.with_simulation(**changes))


def resolve(scenario):
    """Resolve a validated scenario once (see :class:`ResolvedScenario`).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario or ResolvedScenario
        A resolved scenario is returned as it is.

    Returns
    -------
    ResolvedScenario

    Raises
    ------
    InputError
        No ``[arm]``, an arm or event the arm builder rejects, or a bad
        ``[initial]`` state.
    """
    if isinstance(scenario, ResolvedScenario):
        return scenario
    arm, events = build_plant(scenario)
    q0, dq0 = initial_conditions(scenario, arm.n)
    return ResolvedScenario(scenario=scenario, arm=arm, events=tuple(events),
                            tau_max=np.asarray(arm.tau_max, dtype=float), d_bar=scenario_d_bar(scenario),
                            q0=q0, dq0=dq0, box_q=float(scenario.initial.box_q),
                            box_dq=float(scenario.initial.box_dq))
