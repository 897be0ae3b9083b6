"""Simulated arms behind one interface (:class:`~pptnc_proof.dynamics.arms.base.Arm`).

Models: ``"two_link"`` (closed form, paper Sect. 4.1), ``"two_link_pinocchio"``
(the same arm through Pinocchio), ``"nine_link"`` (the shipped modular arm of
Sect. 4.2/5), or any fixed-base revolute URDF. :func:`build_arm` is the one
entry point the CLI and the scenarios use.
"""

from __future__ import annotations

import difflib

from pptnc_proof.dynamics.arms.analysis import (
    GravityRatio,
    inverse_inertia_diagonal_bounds,
    mass_matrix_condition,
    static_gravity_ratio,
)
from pptnc_proof.dynamics.arms.base import Arm, check_tau_max
from pptnc_proof.dynamics.arms.two_link import (
    LOAD_CHANGE,
    NOMINAL_PARAMETERS,
    PAPER_PARAMETERS,
    PAPER_TAU_MAX,
    TwoLinkArm,
    TwoLinkParameters,
)
from pptnc_proof.errors import InputError

__all__ = [
    "Arm",
    "TwoLinkArm",
    "TwoLinkParameters",
    "PinocchioArm",
    "TwoLinkPinocchioArm",
    "PAPER_PARAMETERS",
    "NOMINAL_PARAMETERS",
    "PAPER_TAU_MAX",
    "LOAD_CHANGE",
    "NINE_LINK_TAU_MAX",
    "MODELS",
    "build_arm",
    "from_urdf",
    "two_link_pinocchio",
    "nine_link_arm",
    "GravityRatio",
    "static_gravity_ratio",
    "inverse_inertia_diagonal_bounds",
    "mass_matrix_condition",
]

#: Names served lazily by :func:`__getattr__`: Pinocchio (~0.2 s to import) loads only when an arm needs it.
_LAZY = {
    "NINE_LINK_GRAVITY": "nine_link", "NINE_LINK_TAU_MAX": "nine_link", "nine_link_arm": "nine_link",
    "PinocchioArm": "pinocchio_arm", "TwoLinkPinocchioArm": "pinocchio_arm", "from_urdf": "urdf",
    "two_link_pinocchio": "pinocchio_arm",
}


def __getattr__(name):
    """The Pinocchio-based names, imported on first use (so a two-link check never loads Pinocchio)."""
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


#: Built-in model names accepted by :func:`build_arm`.
MODELS = ("two_link", "two_link_pinocchio", "nine_link")

_TWO_LINK_KEYS = ("lengths", "masses", "inertias", "gravity")
_PINOCCHIO_KEYS = ("masses", "armature", "gravity")
_URDF_KEYS = _PINOCCHIO_KEYS + ("end_effector_frame",)


def _suggest(name: str, valid) -> str:
    """``"; did you mean 'x'?"`` for the nearest valid name, or ``""``.

    Parameters
    ----------
    name : str
    valid : iterable of str

    Returns
    -------
    str
    """
    close = difflib.get_close_matches(str(name), list(valid), n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


def _check_keys(parameters: dict, valid: tuple[str, ...], what: str) -> None:
    """InputError for a parameter name not in ``valid``, naming the nearest one.

    Parameters
    ----------
    parameters : dict
    valid : tuple of str
    what : str
        The model, for the message.
    """
    for key in parameters:
        if key not in valid:
            raise InputError(f"unknown arm parameter {key!r} for {what}{_suggest(key, valid)} "
                             f"(valid: {', '.join(valid)})", code="unknown-key")


def build_arm(model: str | None = None, urdf: str | None = None, tau_max=None,
              parameters: dict | None = None, joints=None, locked=None) -> Arm:
    """Build an arm from a model name or a URDF path.

    Parameters
    ----------
    model : str, optional
        One of :data:`MODELS`.
    urdf : str or path, optional
        A URDF file (exclusive with ``model``).
    tau_max : float or array_like, optional
        Limits in N·m (a scalar applies to every joint). Default: the paper's
        (300, 300) for the two-link models, Sect. 4.2's for ``nine_link``, the
        URDF effort limits for a URDF.
    parameters : dict, optional
        Two-link models: ``lengths``, ``masses``, ``inertias``, ``gravity``
        (:class:`TwoLinkParameters`, paper values by default). ``nine_link``:
        ``masses``, ``armature``, ``gravity`` (default 9.8). URDF: those plus
        ``end_effector_frame``.
    joints, locked : optional
        URDF only: the controlled joints and the held ones (name → position);
        see :func:`pptnc_proof.input.robots.select_joints`.

    Returns
    -------
    Arm

    Raises
    ------
    InputError
        Neither or both of ``model``/``urdf``, an unknown model or parameter
        name (with the nearest valid one), a ``tau_max`` of the wrong length,
        non-positive or non-finite, and every loader error.
    """
    parameters = dict(parameters or {})
    if (model is None) == (urdf is None):
        raise InputError("give exactly one of an arm model name or a URDF path", code="arm-choice")
    if model is not None and model not in MODELS:
        raise InputError(f"unknown arm model {model!r}{_suggest(model, MODELS)} "
                         f"(valid: {', '.join(MODELS)})", code="unknown-model")
    if model in ("two_link", "two_link_pinocchio"):
        _check_keys(parameters, _TWO_LINK_KEYS, model)
        params = TwoLinkParameters(**{**PAPER_PARAMETERS.__dict__, **parameters})
        limits = check_tau_max(PAPER_TAU_MAX if tau_max is None else tau_max, 2)
        if model == "two_link":
            return TwoLinkArm(params, limits)
        from pptnc_proof.dynamics.arms.pinocchio_arm import two_link_pinocchio

        return two_link_pinocchio(params, limits)
    if model == "nine_link":
        from pptnc_proof.dynamics.arms.nine_link import NINE_LINK_GRAVITY, NINE_LINK_TAU_MAX, nine_link_arm

        _check_keys(parameters, _PINOCCHIO_KEYS, model)
        limits = check_tau_max(NINE_LINK_TAU_MAX if tau_max is None else tau_max, 9)
        arm = nine_link_arm(limits, parameters.pop("gravity", NINE_LINK_GRAVITY))
        return arm.with_parameters(**parameters) if parameters else arm
    from pathlib import Path

    from pptnc_proof.dynamics.arms.urdf import from_urdf

    if not Path(urdf).is_file():  # the missing file first: the keys are judged against what it would hold
        raise InputError(f"URDF file not found: {urdf}", code="missing-file")
    _check_keys(parameters, _URDF_KEYS, f"URDF {urdf}")
    arm = from_urdf(urdf, tau_max, parameters.pop("end_effector_frame", None),
                    parameters.pop("armature", None), parameters.pop("gravity", None), joints=joints, locked=locked)
    return arm.with_parameters(**parameters) if parameters else arm
