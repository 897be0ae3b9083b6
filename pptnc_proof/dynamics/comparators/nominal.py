"""The nominal model of the model-based comparators (SOPSMC, SFSMC).

Two-joint arm, Sect. 4.1 [text]: ``l⁰ = (0.9, 0.9) m``, ``m⁰ = (0.6, 1.8) kg``,
``I⁰ = (5, 5) kg·m²`` (:data:`pptnc_proof.dynamics.arms.two_link.NOMINAL_PARAMETERS`),
gravity as the scenario's arm. Any other arm (the nine-joint arm, a URDF): the
paper gives no nominal model; we use the same arm with every body mass scaled
by :data:`NOMINAL_MASS_FACTOR` = 1.2 (our choice: the two-joint nominal model
overstates the moving masses by 20 %, m⁰/m = 0.6/0.5 = 1.8/1.5 = 1.2).
Armature and geometry are taken as known.

Computed torque with the nominal model: ``τ = M⁰(q) v + C⁰(q, q̇) q̇ + G⁰(q)``.
"""

from __future__ import annotations

import numpy as np

from pptnc_proof.dynamics.arms import NOMINAL_PARAMETERS, build_arm

__all__ = ["NOMINAL_MASS_FACTOR", "scenario_arm", "scenario_tau_max", "nominal_arm", "computed_torque"]

#: Mass scaling of the nominal model for arms other than the two-joint one.
NOMINAL_MASS_FACTOR = 1.2


def scenario_arm(scenario):
    """The scenario's arm before any ``[[arm.events]]`` entry.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        Must have an ``[arm]`` section.

    Returns
    -------
    pptnc_proof.dynamics.arms.Arm
    """
    from pptnc_proof.dynamics.plant import scenario_arm as resolved_arm

    return resolved_arm(scenario)


def scenario_tau_max(scenario):
    """The torque limits of the scenario's arm (paper eq. (20)).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    numpy.ndarray
        ``(n,)`` N·m.
    """
    from pptnc_proof.dynamics.plant import scenario_tau_max as resolved_tau_max

    limits = resolved_tau_max(scenario)
    if limits is None:  # no [arm]: the arm builder says what is missing
        limits = scenario_arm(scenario).tau_max
    return np.asarray(limits, dtype=float)


def nominal_arm(scenario):
    """The nominal model the model-based comparators use for ``scenario``.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        Must have an ``[arm]`` section.

    Returns
    -------
    pptnc_proof.dynamics.arms.Arm
        Two-link models: the paper's nominal parameters (Sect. 4.1 [text]);
        otherwise the scenario's arm with masses × :data:`NOMINAL_MASS_FACTOR`.
    """
    spec = scenario.arm
    if spec.model in ("two_link", "two_link_pinocchio"):
        gravity = spec.parameters.get("gravity", NOMINAL_PARAMETERS.gravity)
        params = {"lengths": NOMINAL_PARAMETERS.lengths, "masses": NOMINAL_PARAMETERS.masses,
                  "inertias": NOMINAL_PARAMETERS.inertias, "gravity": gravity}
        return build_arm(model=spec.model, tau_max=spec.tau_max, parameters=params)
    arm = scenario_arm(scenario)
    return arm.with_parameters(masses=NOMINAL_MASS_FACTOR * np.asarray(arm.masses))


def computed_torque(arm, q, dq, v):
    """``τ = M⁰(q) v + C⁰(q, q̇) q̇ + G⁰(q)`` with the nominal model ``arm``.

    Parameters
    ----------
    arm : pptnc_proof.dynamics.arms.Arm
        The nominal model.
    q, dq, v : numpy.ndarray
        ``(B, n)`` angles, velocities and the commanded acceleration.

    Returns
    -------
    numpy.ndarray
        ``(B, n)`` torques.
    """
    mass = arm.mass_matrix(q)
    return np.einsum("bij,bj->bi", mass, v) + arm.bias(q, dq)
