"""Arms backed by Pinocchio rigid-body algorithms (built in code, or from a URDF by :mod:`.urdf`).

:class:`PinocchioArm` wraps a ``pin.Model`` and evaluates the paper's plant
(eq. (20): ``M q̈ + C q̇ + G + τ_d = sat(τ)``) over a batch by looping over the
rows: ``pin.crba`` for ``M`` (upper triangle symmetrised),
``pin.nonLinearEffects`` for ``C q̇ + G``, ``pin.computeGeneralizedGravity``
for ``G``, ``pin.aba`` for the forward dynamics, ``pin.forwardKinematics`` +
``pin.updateFramePlacement`` for the tool pose. Shapes follow
:mod:`pptnc_proof.dynamics.arms.base` (``(n,)`` in → unbatched out).

The URDF loader (:func:`pptnc_proof.dynamics.arms.urdf.from_urdf`) validates
the file and builds a :class:`PinocchioArm`; the helpers it shares with
:meth:`PinocchioArm.with_parameters` (:func:`nonneg_vector`,
:func:`set_gravity`, :func:`refresh_warnings`) live here.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from pptnc_proof.dynamics.arms.base import as_batch, as_batches, check_tau_max, unbatch
from pptnc_proof.dynamics.arms.two_link import (PAPER_PARAMETERS, PAPER_TAU_MAX, TwoLinkParameters,
                                       _changed_two_link_parameters)
from pptnc_proof.errors import InputError

__all__ = [
    "PinocchioArm",
    "TwoLinkPinocchioArm",
    "two_link_pinocchio",
    "NO_ARMATURE_WARNING",
    "nonneg_vector",
    "set_gravity",
    "refresh_warnings",
]

#: Message attached to an arm loaded without joint armature.
NO_ARMATURE_WARNING = (
    "joint(s) {joints} have no armature (rotor inertia x gear ratio^2): it is unknown and taken as zero, "
    "which makes the input gain b = 1/M_ii largest (on the nine-joint arm cond(M) reaches ~5e4 and no gains "
    "work). Give it as [arm] armature = [...] (kg m^2), <dynamics armature=\"...\"/> in the URDF, or the "
    "armature= argument."
)


def _coriolis_times_dq(model, data, q, dq):
    """``C(q, q̇) q̇ = nonLinearEffects − G`` of one state (eq. (20))."""
    return pin.nonLinearEffects(model, data, q, dq) - pin.computeGeneralizedGravity(model, data, q)


class PinocchioArm:
    """An n-joint arm evaluated by Pinocchio (implements :class:`~pptnc_proof.dynamics.arms.base.Arm`).

    Parameters
    ----------
    model : pinocchio.Model
        Fixed-base model with ``nq == nv == n`` (revolute joints). It is copied.
    tau_max : array_like
        ``(n,)`` torque limits in N·m.
    end_effector_frame : str, optional
        Frame whose pose :meth:`end_effector` returns; defaults to the last frame.
    name : str, optional
        Defaults to ``model.name``.
    warnings : tuple of str, optional
        Messages found while loading (e.g. missing armature).

    Notes
    -----
    One ``pin.Data`` workspace per arm: an instance is not thread-safe; use
    one arm per thread/process.

    Raises
    ------
    InputError
        ``nq != nv``, a tau_max length mismatch or an unknown frame.
    """

    def __init__(self, model: "pin.Model", tau_max, end_effector_frame: str | None = None,
                 name: str | None = None, warnings: tuple[str, ...] = ()):
        if model.nq != model.nv:
            raise InputError(
                f"model has nq={model.nq} != nv={model.nv}; only revolute joints are supported",
                code="joint-type",
            )
        self.model = pin.Model(model)
        self.data = self.model.createData()
        self.n = int(self.model.nv)
        self.tau_max = check_tau_max(tau_max, self.n)
        self.name = name or self.model.name
        self.warnings = tuple(warnings)
        if end_effector_frame is None:
            end_effector_frame = self.model.frames[len(self.model.frames) - 1].name
        if not self.model.existFrame(end_effector_frame):
            names = [f.name for f in self.model.frames]
            raise InputError(f"no frame {end_effector_frame!r} in the model; frames: {names}",
                             code="unknown-frame")
        self.end_effector_frame = end_effector_frame
        self._frame_id = self.model.getFrameId(end_effector_frame)
        # What a URDF states about the joints (set by the URDF loader; unknown otherwise).
        self.joint_names = tuple(self.model.names[j] for j in range(1, self.model.njoints))
        self.position_limits = (np.full(self.n, -np.inf), np.full(self.n, np.inf))
        self.velocity_limits = np.full(self.n, np.inf)
        self.effort_limits = np.full(self.n, np.nan)
        self.tau_max_source = "given"
        self.armature_source = "given" if (self.model.armature > 0).all() else "unknown (zero)"
        self.locked = {}

    #: Attributes a copy keeps (what the URDF states about the joints).
    _INFO = ("joint_names", "position_limits", "velocity_limits", "effort_limits", "tau_max_source",
             "armature_source", "locked")

    def __repr__(self) -> str:
        return (f"{type(self).__name__}(name={self.name!r}, n={self.n}, "
                f"tau_max={self.tau_max.tolist()}, end_effector_frame={self.end_effector_frame!r})")

    # -- dynamics ---------------------------------------------------------
    def _per_state(self, algorithm, *batches):
        """``algorithm(model, data, *states)`` for each row of the ``(B, n)`` batches, as ``(B, n)``."""
        out = np.empty_like(batches[0])
        for k in range(out.shape[0]):
            out[k] = algorithm(self.model, self.data, *(b[k] for b in batches))
        return out

    def mass_matrix(self, q):
        """``M(q)`` by the composite rigid-body algorithm (``pin.crba``), armature included.

        Parameters
        ----------
        q : array_like
            ``(B, n)`` or ``(n,)``.

        Returns
        -------
        numpy.ndarray
            ``(B, n, n)`` or ``(n, n)``, symmetric.
        """
        qb, single = as_batch(q, self.n, "q")
        out = np.empty((qb.shape[0], self.n, self.n))
        for k, qk in enumerate(qb):
            out[k] = pin.crba(self.model, self.data, qk)
        out = np.triu(out) + np.swapaxes(np.triu(out, 1), 1, 2)  # crba fills the upper triangle; once per batch
        return unbatch(out, single)

    def bias(self, q, dq):
        """``C(q, q̇) q̇ + G(q)`` (``pin.nonLinearEffects``; eq. (20)).

        Parameters
        ----------
        q, dq : array_like
            ``(B, n)`` or ``(n,)``.

        Returns
        -------
        numpy.ndarray
            ``(B, n)`` or ``(n,)``.
        """
        (qb, dqb), single = as_batches(self.n, q=q, dq=dq)
        return unbatch(self._per_state(pin.nonLinearEffects, qb, dqb), single)

    def gravity(self, q):
        """``G(q)`` (``pin.computeGeneralizedGravity``; eq. (20)).

        Parameters
        ----------
        q : array_like
            ``(B, n)`` or ``(n,)``.

        Returns
        -------
        numpy.ndarray
            ``(B, n)`` or ``(n,)``.
        """
        qb, single = as_batch(q, self.n, "q")
        return unbatch(self._per_state(pin.computeGeneralizedGravity, qb), single)

    def coriolis_times_dq(self, q, dq):
        """``C(q, q̇) q̇`` = ``nonLinearEffects − G`` (eq. (20)).

        Parameters
        ----------
        q, dq : array_like
            ``(B, n)`` or ``(n,)``.

        Returns
        -------
        numpy.ndarray
            ``(B, n)`` or ``(n,)``.
        """
        (qb, dqb), single = as_batches(self.n, q=q, dq=dq)
        return unbatch(self._per_state(_coriolis_times_dq, qb, dqb), single)

    def forward_dynamics(self, q, dq, tau):
        """``q̈`` solving ``M q̈ + C q̇ + G = tau`` (``pin.aba``, armature included; eq. (20)).

        Parameters
        ----------
        q, dq, tau : array_like
            ``(B, n)`` or ``(n,)``; the simulator passes ``tau = sat(τ) − τ_d``.

        Returns
        -------
        numpy.ndarray
            ``(B, n)`` or ``(n,)``.
        """
        (qb, dqb, taub), single = as_batches(self.n, q=q, dq=dq, tau=tau)
        return unbatch(self._per_state(pin.aba, qb, dqb, taub), single)

    def forward_dynamics_unchecked(self, q, dq, tau):
        """:meth:`forward_dynamics` without input checks: the simulator's hot path.

        The caller guarantees ``(B, n)`` float64 arrays (the simulator validates
        its initial state once and checks every step's result for NaN/inf);
        non-finite inputs give non-finite outputs, no error.

        Parameters
        ----------
        q, dq, tau : numpy.ndarray
            ``(B, n)`` float64.

        Returns
        -------
        numpy.ndarray
            ``(B, n)`` accelerations (``pin.aba``; eq. (20)).
        """
        model, data = self.model, self.data
        if q.shape[0] == 1:
            return pin.aba(model, data, q[0], dq[0], tau[0])[None, :]
        out = np.empty_like(q)
        for k in range(q.shape[0]):
            out[k] = pin.aba(model, data, q[k], dq[k], tau[k])
        return out

    def end_effector(self, q):
        """World pose of :attr:`end_effector_frame` (forward kinematics).

        Parameters
        ----------
        q : array_like
            ``(B, n)`` or ``(n,)``.

        Returns
        -------
        positions : numpy.ndarray
            ``(B, 3)`` or ``(3,)``.
        rotations : numpy.ndarray
            ``(B, 3, 3)`` or ``(3, 3)``.
        """
        qb, single = as_batch(q, self.n, "q")
        pos = np.empty((qb.shape[0], 3))
        rot = np.empty((qb.shape[0], 3, 3))
        for k, qk in enumerate(qb):
            pin.forwardKinematics(self.model, self.data, qk)
            pose = pin.updateFramePlacement(self.model, self.data, self._frame_id)
            pos[k] = pose.translation
            rot[k] = pose.rotation
        return unbatch(pos, single), unbatch(rot, single)

    # -- parameters -------------------------------------------------------
    @property
    def masses(self) -> np.ndarray:
        """Mass (kg) carried by each moving joint's body, fixed children merged.

        Returns
        -------
        numpy.ndarray
            ``(n,)``.
        """
        return np.array([self.model.inertias[j].mass for j in range(1, self.n + 1)])

    @property
    def armature(self) -> np.ndarray:
        """Joint armature (kg·m²) per joint.

        Returns
        -------
        numpy.ndarray
            ``(n,)`` copy of ``model.armature``.
        """
        return np.array(self.model.armature, dtype=float)

    def with_parameters(self, **changes) -> "PinocchioArm":
        """A copy with changed physical parameters.

        Parameters
        ----------
        **changes
            ``masses`` : ``(n,)`` new body masses (each body's rotational inertia
            is scaled with its mass, its centre of mass kept; a massless body
            becomes a point mass at its old centre of mass);
            ``armature`` : ``(n,)`` kg·m², ``≥ 0``;
            ``gravity`` : magnitude ``g ≥ 0`` along the model's gravity direction;
            ``tau_max`` : ``(n,)`` limits.

        Returns
        -------
        PinocchioArm

        Raises
        ------
        InputError
            An unknown name or an invalid value.
        """
        allowed = {"masses", "armature", "gravity", "tau_max"}
        unknown = sorted(set(changes) - allowed)
        if unknown:
            raise InputError(f"unknown parameter(s) {unknown} for {self.name}; valid: {sorted(allowed)}",
                             code="unknown-key")
        model = pin.Model(self.model)
        if "masses" in changes:
            _set_masses(model, nonneg_vector(changes["masses"], self.n, "masses", strict=True))
        if "armature" in changes:
            model.armature = nonneg_vector(changes["armature"], self.n, "armature")
        if "gravity" in changes:
            set_gravity(model, changes["gravity"])
        tau_max = changes.get("tau_max", self.tau_max)
        kept = self.warnings if "tau_max" not in changes else tuple(w for w in self.warnings if "placeholder" not in w)
        arm = PinocchioArm(model, tau_max, self.end_effector_frame, self.name, refresh_warnings(kept, model))
        for key in self._INFO:
            setattr(arm, key, getattr(self, key))
        if "tau_max" in changes:
            arm.tau_max_source = "given"
        if "armature" in changes:
            arm.armature_source = "[arm] armature"
        return arm


class TwoLinkPinocchioArm(PinocchioArm):
    """The Sect. 4.1 two-link arm built in Pinocchio (see :func:`two_link_pinocchio`).

    Parameters
    ----------
    parameters : TwoLinkParameters
    tau_max : array_like
        ``(2,)`` limits in N·m.
    """

    def __init__(self, parameters: TwoLinkParameters = PAPER_PARAMETERS, tau_max=PAPER_TAU_MAX):
        if not isinstance(parameters, TwoLinkParameters):
            raise InputError(f"parameters must be TwoLinkParameters, got {type(parameters).__name__}",
                             code="bad-parameter")
        self.parameters = parameters
        super().__init__(_two_link_model(parameters), tau_max, "tip", "two_link_pinocchio")

    def with_parameters(self, **changes) -> "TwoLinkPinocchioArm":
        """A copy with changed two-link parameters (same names as :class:`TwoLinkParameters`).

        Parameters
        ----------
        **changes
            Any of ``lengths``, ``masses``, ``inertias``, ``gravity``, ``tau_max``.

        Returns
        -------
        TwoLinkPinocchioArm

        Raises
        ------
        InputError
            An unknown name or an invalid value.
        """
        params, tau_max = _changed_two_link_parameters(self.parameters, self.tau_max, changes)
        return TwoLinkPinocchioArm(params, tau_max)


def _two_link_model(p: TwoLinkParameters) -> "pin.Model":
    """Pinocchio model of the closed-form two-link arm (docs/reconstruction.md, "Arms").

    Two revolute-z joints in the x-y plane, point masses ``m_i`` at distance
    ``l_i`` along x of each link with zero rotational inertia, ``I_i`` as
    ``model.armature``, gravity ``(0, −g, 0)`` so that ``q = 0`` is horizontal
    and ``G`` matches the closed form.

    Parameters
    ----------
    p : TwoLinkParameters

    Returns
    -------
    pinocchio.Model
    """
    (l1, l2), (m1, m2) = p.lengths, p.masses
    model = pin.Model()
    model.name = "two_link_pinocchio"
    j1 = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "joint1")
    model.appendBodyToJoint(j1, pin.Inertia(m1, np.array([l1, 0.0, 0.0]), np.zeros((3, 3))),
                            pin.SE3.Identity())
    model.addBodyFrame("link1", j1, pin.SE3.Identity(), 0)
    j2 = model.addJoint(j1, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array([l1, 0.0, 0.0])), "joint2")
    model.appendBodyToJoint(j2, pin.Inertia(m2, np.array([l2, 0.0, 0.0]), np.zeros((3, 3))),
                            pin.SE3.Identity())
    model.addBodyFrame("link2", j2, pin.SE3.Identity(), 0)
    model.addFrame(pin.Frame("tip", j2, model.getFrameId("link2"),
                             pin.SE3(np.eye(3), np.array([l2, 0.0, 0.0])), pin.FrameType.OP_FRAME))
    model.armature = np.array(p.inertias, dtype=float)
    model.gravity.linear = np.array([0.0, -p.gravity, 0.0])
    return model


def two_link_pinocchio(params: TwoLinkParameters = PAPER_PARAMETERS,
                       tau_max=PAPER_TAU_MAX) -> TwoLinkPinocchioArm:
    """The Sect. 4.1 two-link arm built programmatically in Pinocchio.

    The same plant as :class:`~pptnc_proof.dynamics.arms.two_link.TwoLinkArm`
    (docs/reconstruction.md, "Arms"; model of ref. [15]), computed by rigid-body
    algorithms instead of the closed form — an independent check of it.

    Parameters
    ----------
    params : TwoLinkParameters, optional
    tau_max : array_like, optional
        ``(2,)`` limits in N·m.

    Returns
    -------
    TwoLinkPinocchioArm
        End-effector frame ``"tip"``.
    """
    return TwoLinkPinocchioArm(params, tau_max)


# -- helpers ------------------------------------------------------------
def nonneg_vector(values, n: int, field: str, strict: bool = False) -> np.ndarray:
    """Validate an ``(n,)`` vector of finite numbers ``≥ 0`` (``> 0`` if strict).

    Parameters
    ----------
    values : array_like
    n : int
    field : str
    strict : bool

    Returns
    -------
    numpy.ndarray
    """
    try:
        arr = np.array(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InputError(f"{field} must be {n} numbers, got {values!r}", code="bad-parameter") from None
    if arr.size != n:
        raise InputError(f"{field} has {arr.size} entries but the arm has {n} joints", code="joint-count")
    bad = ~np.isfinite(arr) | ((arr <= 0) if strict else (arr < 0))
    if bad.any():
        need = "> 0" if strict else ">= 0"
        raise InputError(f"{field} must be finite and {need}, got {arr.tolist()}", code="bad-parameter")
    return arr


def _set_masses(model: "pin.Model", masses: np.ndarray) -> None:
    """Scale each joint body's inertia to a new mass, keeping its centre of mass.

    Parameters
    ----------
    model : pinocchio.Model
        Modified in place.
    masses : numpy.ndarray
        ``(n,)`` kg.
    """
    for j, m_new in enumerate(masses, start=1):
        old = model.inertias[j]
        scale = m_new / old.mass if old.mass > 0 else 0.0
        model.inertias[j] = pin.Inertia(float(m_new), old.lever.copy(), old.inertia * scale)


def set_gravity(model: "pin.Model", g, direction: np.ndarray | None = None) -> None:
    """Set gravity magnitude ``g ≥ 0`` along ``direction`` (default: the current one, else −z).

    Parameters
    ----------
    model : pinocchio.Model
        Modified in place.
    g : float
    direction : numpy.ndarray, optional
    """
    try:
        g = float(g)
    except (TypeError, ValueError):
        raise InputError(f"gravity must be a number, got {g!r}", code="bad-parameter") from None
    if not math.isfinite(g) or g < 0:
        raise InputError(f"gravity must be finite and >= 0, got {g!r}", code="bad-parameter")
    if direction is None:
        current = np.array(model.gravity.linear)
        norm = np.linalg.norm(current)
        direction = current / norm if norm > 0 else np.array([0.0, 0.0, -1.0])
    model.gravity.linear = g * direction


def refresh_warnings(old: tuple[str, ...], model: "pin.Model") -> tuple[str, ...]:
    """Warnings of a model: keep non-armature ones, recompute the armature one.

    Parameters
    ----------
    old : tuple of str
    model : pinocchio.Model

    Returns
    -------
    tuple of str
    """
    kept = tuple(w for w in old if "armature" not in w)
    missing = [model.names[j] for j in range(1, model.njoints) if model.armature[j - 1] <= 0]
    if missing:
        kept += (NO_ARMATURE_WARNING.format(joints=", ".join(missing)),)
    return kept
