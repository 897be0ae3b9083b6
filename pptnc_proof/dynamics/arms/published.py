"""The arms of ``example-robot-data``, each loaded as published: what they state and whether they load.

:func:`survey_robot` loads one arm of :data:`~pptnc_proof.input.robots.ROBOTS`
(its URDF unedited, its default chain) through
:func:`~pptnc_proof.dynamics.arms.urdf.from_urdf` and summarises what a user
needs before writing a scenario: the controlled joints, the mass, the
position/velocity/effort limits the file states, the armature status and the
largest ``(M⁻¹)_ii`` over sampled poses without armature (``b̄`` of the
sampled-loop formulas, at least the input gain ``1/M_ii`` of
:func:`~pptnc_proof.dynamics.arms.analysis.input_gain_range`; the number
that decides whether any gains can work), or the one-line reason the
arm is refused. ``pptnc robots`` prints it.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from pptnc_proof.errors import InputError

__all__ = ["RobotSummary", "survey_robot", "survey_robots"]


@dataclass(frozen=True)
class RobotSummary:
    """One arm as published.

    Attributes
    ----------
    name, description : str
    loads : bool
        The URDF loads unedited with the default chain and its own effort limits.
    reason : str
        Why it does not load (one line), or ``""``.
    joints : tuple of str
        Controlled joints (default chain).
    locked : tuple of str
        Moving joints held by default.
    mass : float
        kg carried by the controlled joints (fixed children merged, locked ones included).
    lower, upper, velocity, effort : tuple of float
        The URDF's limits per controlled joint (``inf`` where none is stated).
    armature : str
        ``"urdf"`` when the file states one for every joint, else ``"none (zero)"``.
    b_max : float
        Largest ``(M⁻¹)_ii`` over the sampled poses, without armature (``nan`` when not loaded).
    warnings : tuple of str
        The loader's notes other than the armature one (placeholder limits, prismatic joints).
    """

    name: str
    description: str
    loads: bool
    reason: str = ""
    joints: tuple = ()
    locked: tuple = ()
    mass: float = float("nan")
    lower: tuple = ()
    upper: tuple = ()
    velocity: tuple = ()
    effort: tuple = ()
    armature: str = ""
    b_max: float = float("nan")
    warnings: tuple = field(default_factory=tuple)

    def as_dict(self):
        """JSON-ready fields (``inf``/``nan`` as None).

        Returns
        -------
        dict
        """
        def clean(value):
            if isinstance(value, float):
                return value if np.isfinite(value) else None
            if isinstance(value, tuple):
                return [clean(v) for v in value]
            return value

        return {key: clean(value) for key, value in asdict(self).items()}


def survey_robot(name: str, samples: int = 200, seed: int = 0) -> RobotSummary:
    """Load one ``example-robot-data`` arm as published and summarise it.

    Parameters
    ----------
    name : str
        A key of :data:`pptnc_proof.input.robots.ROBOTS`.
    samples : int, optional
        Poses (uniform within the position limits, ``[-π, π]`` where none) for ``b_max``.
    seed : int, optional

    Returns
    -------
    RobotSummary
        ``loads=False`` with the loader's one-line message when it is refused.

    Raises
    ------
    InputError
        An unknown name, or ``example-robot-data`` not installed.
    """
    from pptnc_proof.dynamics.arms.urdf import from_urdf
    from pptnc_proof.input.robots import robot_entry, robot_urdf, select_joints, urdf_joints

    entry = robot_entry(name)
    path = robot_urdf(name)
    try:
        controlled, held = select_joints(urdf_joints(path), None, None, entry.locked)
        arm = from_urdf(path, joints=controlled, locked=held)
    except InputError as error:
        return RobotSummary(name, entry.description, False, error.message.replace(f"{path}: ", ""))
    lower, upper = arm.position_limits
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(lower), lower, -np.pi)
    hi = np.where(np.isfinite(upper), upper, np.pi)
    q = lo + (hi - lo) * rng.random((samples, arm.n))
    b = np.linalg.inv(arm.with_parameters(armature=np.zeros(arm.n)).mass_matrix(q))
    b_max = float(np.max(np.diagonal(b, axis1=1, axis2=2)))
    notes = tuple(w for w in arm.warnings if "armature" not in w)
    armature = "urdf" if arm.armature_source == "urdf" else "none (zero)"
    return RobotSummary(name, entry.description, True, "", tuple(arm.joint_names), tuple(held),
                        float(arm.masses.sum()), tuple(float(v) for v in lower), tuple(float(v) for v in upper),
                        tuple(float(v) for v in arm.velocity_limits), tuple(float(v) for v in arm.effort_limits),
                        armature, b_max, notes)


def survey_robots(samples: int = 200, seed: int = 0) -> list[RobotSummary]:
    """:func:`survey_robot` for every arm of the registry, in its order.

    Parameters
    ----------
    samples, seed : int, optional

    Returns
    -------
    list of RobotSummary
    """
    from pptnc_proof.input.robots import ROBOTS

    return [survey_robot(name, samples, seed) for name in ROBOTS]
