"""Parameter files: TOML in, validated frozen dataclasses out.

This is the first stage of the data flow (file -> validated parameters ->
lemmas/theorem -> simulation -> audit -> report). Every way a file can be
wrong raises :class:`~pptnc_proof.errors.InputError` with one line naming the
section, the key and what was expected: missing or unknown keys (with the
nearest valid key), wrong types, NaN/inf, empty or unreadable files, lists of
the wrong length.

Only the *types* and the *physics* are checked here (finite numbers, positive
step sizes and torque limits, consistent joint counts). The hypotheses of the
theorem (``0 < p < 1``, positive gains, ...) are deliberately **not** checked
here: a file that breaks them is a valid file describing an invalid design,
and :mod:`pptnc_proof.analysis.checker` reports it as a violation (exit 1, not 2).

Sections (see ``examples/paper_2dof.toml``)::

    name, description                    top level, optional strings
    [controller]  p q phi rho k1 k2 c1 c2 a l1 l2 r1 r2 lam Tc eta0 sigma_hat0
                  (all required; k1 k2 c1 c2 may be a number or a list of n
                  numbers), optional s0 (0: singular form (37); > 0: (64)),
                  optional eta_drive = "g" (the paper's (34)) | "sat" (variant)
    [network]     nodes, center_range = [lo, hi], width
    [arm]         model = "two_link" | "two_link_pinocchio" | "nine_link"
                  or urdf = "path" or robot = "panda" (an arm of
                  example-robot-data, see `pptnc robots`); tau_max (a URDF's
                  effort limits by default); joints = [names] (the
                  controlled chain) or locked = {name = value} (joints held);
                  lengths, masses, inertias, gravity, armature;
                  [[arm.events]] time + changed parameters
    [initial]     q, dq, box_q, box_dq (Monte Carlo box half-widths)
    [reference]   q_d: one expression in t for every joint, or a list
    [disturbance] tau_d: expression(s) in t; d_bar: bound(s) on |tau_d|
    [simulation]  mode = "continuous" | "digital", dt, duration, substeps,
                  dq_max (divergence bound on |q_dot|, rad/s),
                  eta_update, sigma_update = "held" | "implicit" | "explicit"
                  (the digital scheme of (34) and (30); sigma_update
                  defaults to eta_update)
    [bounds]      optional known sigma, delta, d_bar; eta_bar (an assumed bound of |eta|, Theorem 1′)
"""

import difflib
import enum
import hashlib
import math
import tomllib
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

from pptnc_proof.errors import InputError

__all__ = [
    "ControllerParams",
    "NetworkParams",
    "ArmEvent",
    "ArmSpec",
    "InitialState",
    "ReferenceSpec",
    "DisturbanceSpec",
    "SimulationSpec",
    "BoundsSpec",
    "Scenario",
    "CONTROLLER_KEYS",
    "MODEL_JOINTS",
    "MAX_FILE_BYTES",
    "NUMERIC_RANGE",
    "TC_RANGE",
    "TAU_MAX_LIMIT",
    "ResourceEstimate",
    "estimate_resources",
    "check_resources",
    "load_scenario",
    "parse_scenario",
    "per_joint",
    "UPDATE_SCHEMES",
    "DEFAULT_ETA_UPDATE",
    "Update",
    "Mode",
    "EtaDrive",
    "DigitalScheme",
]

#: Required keys of ``[controller]``, in the paper's order.
CONTROLLER_KEYS = ("p", "q", "phi", "rho", "k1", "k2", "c1", "c2", "a", "l1", "l2",
                   "r1", "r2", "lam", "Tc", "eta0", "sigma_hat0")
_PER_JOINT_GAINS = ("k1", "k2", "c1", "c2")
#: Joint counts of the built-in arm models.
MODEL_JOINTS = {"two_link": 2, "two_link_pinocchio": 2, "nine_link": 9}
_ARM_PARAMETER_KEYS = ("lengths", "masses", "inertias", "gravity", "armature")


class Update(enum.StrEnum):
    """How the digital implementation updates η (34) or σ̂ (30) over one control period
    (see :mod:`pptnc_proof.dynamics.controller`)."""

    HELD = "held"
    IMPLICIT = "implicit"
    EXPLICIT = "explicit"


class Mode(enum.StrEnum):
    """``[simulation] mode``: the continuous-time law (RK4 at ``dt``) or the digital implementation at ``dt``."""

    CONTINUOUS = "continuous"
    DIGITAL = "digital"


class EtaDrive(enum.StrEnum):
    """``[controller] eta_drive``: the drive of (34), ``g`` (the paper's) or ``sat`` (the variant)."""

    G = "g"
    SAT = "sat"


_MODES = tuple(m.value for m in Mode)
_ETA_DRIVES = tuple(d.value for d in EtaDrive)
#: The digital update schemes of η (34) and σ̂ (30), as the strings the files and the simulator use.
UPDATE_SCHEMES = tuple(u.value for u in Update)
#: The digital scheme of a ``[simulation]`` table without ``eta_update``: the one whose results agree
#: with the law's converged reference at the paper's 5 ms (``pptnc fidelity``; README, "The law and its
#: implementation").
DEFAULT_ETA_UPDATE = Update.IMPLICIT.value


@dataclass(frozen=True)
class DigitalScheme:
    """The digital scheme of the implementation: the η update and the σ̂ update, parsed and validated once.

    Parameters
    ----------
    eta : Update
    sigma : Update

    Examples
    --------
    >>> DigitalScheme.parse("implicit").name
    'implicit'
    >>> DigitalScheme.parse("implicit", "held").name
    'eta=implicit,sigma=held'
    >>> DigitalScheme.from_name("eta=implicit,sigma=held") == DigitalScheme.parse("implicit", "held")
    True
    """

    eta: Update
    sigma: Update

    @classmethod
    def parse(cls, eta_update=DEFAULT_ETA_UPDATE, sigma_update=None, where="[simulation]"):
        """Validate an η update and an optional σ̂ update (default: the η one).

        Parameters
        ----------
        eta_update : str
        sigma_update : str or None, optional
        where : str, optional
            The table or option named in an error (``"[simulation]"``, ``"--eta-update"``).

        Returns
        -------
        DigitalScheme

        Raises
        ------
        InputError
            A value that is not one of :data:`UPDATE_SCHEMES` (the nearest one suggested).
        """
        eta = Update(_choice(eta_update, UPDATE_SCHEMES, _where(where, "eta_update")))
        sigma = eta if sigma_update is None else Update(_choice(sigma_update, UPDATE_SCHEMES,
                                                                _where(where, "sigma_update")))
        return cls(eta, sigma)

    @classmethod
    def from_name(cls, name):
        """The scheme a :attr:`name` stands for (``"held"`` or ``"eta=implicit,sigma=held"``).

        Parameters
        ----------
        name : str

        Returns
        -------
        DigitalScheme

        Raises
        ------
        InputError
            A name of neither form, or an unknown update.
        """
        text = _string(name, "scheme")
        if "," not in text and "=" not in text:
            return cls.parse(text, where="scheme")
        parts = dict(part.split("=", 1) for part in text.split(",") if "=" in part)
        if set(parts) != {"eta", "sigma"} or text.count(",") != 1:
            raise InputError(f"scheme: {text!r} is neither an update ({', '.join(UPDATE_SCHEMES)}) nor "
                             "'eta=<update>,sigma=<update>'", code="out-of-range")
        return cls.parse(parts["eta"], parts["sigma"], where="scheme")

    @property
    def name(self):
        """``"<update>"`` when η and σ̂ share it, else ``"eta=<..>,sigma=<..>"`` (the words every output prints)."""
        return self.eta.value if self.sigma == self.eta else f"eta={self.eta.value},sigma={self.sigma.value}"

    def as_fields(self):
        """The ``[simulation]`` fields of this scheme (plain strings, what the simulator reads).

        Returns
        -------
        dict
            ``{"eta_update", "sigma_update"}``; ``sigma_update`` is None when it equals the η update.
        """
        return {"eta_update": self.eta.value, "sigma_update": None if self.sigma == self.eta else self.sigma.value}


def _where(where, key):
    """``"[simulation] eta_update"`` for a table, the option itself for a command-line option."""
    return where if where.startswith("-") else f"{where} {key}"


@dataclass(frozen=True)
class ControllerParams:
    """Gains of the PPTNC law (paper eqs. (25)-(37), Remark 4).

    Gains ``k1 k2 c1 c2`` are tuples: one value for every joint, or one value
    per joint (docs/reconstruction.md, "Sampled loops"). Everything else is a float.
    """

    p: float
    q: float
    phi: float
    rho: float
    k1: tuple
    k2: tuple
    c1: tuple
    c2: tuple
    a: float
    l1: float
    l2: float
    r1: float
    r2: float
    lam: float
    Tc: float
    eta0: float
    sigma_hat0: float
    s0: float = 0.0
    eta_drive: str = "g"

    @property
    def k_min(self):
        """``k_min = min{k1, k2}`` over all joints (paper, after (37))."""
        return min(self.k1 + self.k2)

    @property
    def c_min(self):
        """``c_min = min{c1, c2}`` over all joints (paper, after (37))."""
        return min(self.c1 + self.c2)


@dataclass(frozen=True)
class NetworkParams:
    """The RBF network of Sect. 2.3: ``nodes`` Gaussians, centres ``c_j * 1``
    evenly spaced in ``center_range``, common width ``width`` (Sect. 4.1)."""

    nodes: int = 11
    center_range: tuple = (-4.0, 4.0)
    width: float = 6.0


@dataclass(frozen=True)
class ArmEvent:
    """A change of the arm's physical parameters for ``t > time``
    (e.g. the load change m2: 1.5 -> 3 kg at 5 s, Sect. 4.1)."""

    time: float
    parameters: dict = field(default_factory=dict)


@dataclass(frozen=True)
class ArmSpec:
    """Which arm to simulate and its torque limits (paper eq. (20))."""

    model: str | None = None
    urdf: str | None = None
    tau_max: tuple | None = None
    parameters: dict = field(default_factory=dict)
    events: tuple = ()
    robot: str | None = None
    joints: tuple | None = None
    locked: dict = field(default_factory=dict)


@dataclass(frozen=True)
class InitialState:
    """Initial joint positions and velocities, and the Monte Carlo box."""

    q: tuple | None = None
    dq: tuple | None = None
    box_q: float = 1.0
    box_dq: float = 1.0


@dataclass(frozen=True)
class ReferenceSpec:
    """Desired trajectories ``q_d,i(t)`` as expression strings (one per joint)."""

    q_d: tuple = ()


@dataclass(frozen=True)
class DisturbanceSpec:
    """External torque ``tau_d(t)`` (expression strings) and its stated bound."""

    tau_d: tuple = ()
    d_bar: tuple = ()


@dataclass(frozen=True)
class SimulationSpec:
    """How to integrate: mode, step (the control period in digital mode),
    duration, RK4 sub-steps per control period, divergence bound on |q_dot|."""

    mode: str = "continuous"
    dt: float = 0.005
    duration: float = 10.0
    substeps: int = 1
    dq_max: float = 1.0e3
    eta_update: str = DEFAULT_ETA_UPDATE
    sigma_update: str | None = None

    @property
    def sigma_scheme(self):
        """The σ̂ update in force: ``sigma_update``, or ``eta_update`` when not given."""
        return self.sigma_update if self.sigma_update is not None else self.eta_update

    @property
    def digital_scheme(self):
        """The typed :class:`DigitalScheme` of these fields (validated when the file was read)."""
        return DigitalScheme.parse(self.eta_update, self.sigma_update)

    @property
    def scheme(self):
        """The digital scheme's name, ``"<eta_update>"`` or ``"eta=<..>,sigma=<..>"`` when they differ."""
        return self.digital_scheme.name


@dataclass(frozen=True)
class BoundsSpec:
    """Optional known constants of the proof: sigma = ||W*||^2, delta, d_bar, and Theorem 1′'s eta_bar >= |eta|."""

    sigma: float | None = None
    delta: float | None = None
    d_bar: float | None = None
    eta_bar: float | None = None


@dataclass(frozen=True)
class Scenario:
    """A validated parameter file."""

    name: str
    description: str
    controller: ControllerParams
    network: NetworkParams
    arm: ArmSpec | None
    initial: InitialState
    reference: ReferenceSpec
    disturbance: DisturbanceSpec
    simulation: SimulationSpec
    bounds: BoundsSpec
    n_joints: int | None = None
    source: str | None = None
    sha256: str | None = None

    def with_simulation(self, **changes):
        """Return a copy with ``[simulation]`` fields replaced (CLI overrides).

        Parameters
        ----------
        **changes
            Fields of :class:`SimulationSpec` (``dt``, ``duration``, ``mode``, ...).

        Returns
        -------
        Scenario
        """
        valid = [f.name for f in fields(SimulationSpec)]
        for key in changes:
            if key not in valid:
                close = difflib.get_close_matches(key, valid, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise InputError(f"[simulation] has no key {key!r}{hint}", code="unknown-key")
        merged = {k: (v.value if isinstance(v, enum.Enum) else v) for k, v in changes.items() if v is not None}
        simulation = replace(self.simulation, **merged)
        _check_simulation(simulation)
        changed = replace(self, simulation=simulation)
        if (simulation.duration, simulation.dt) != (self.simulation.duration, self.simulation.dt):
            check_resources(changed)
            _check_expressions_over_run(changed)
        return changed

    def with_controller(self, **changes):
        """Return a copy with ``[controller]`` fields replaced.

        Parameters
        ----------
        **changes
            Fields of :class:`ControllerParams`; gains may be numbers or lists.

        Returns
        -------
        Scenario
        """
        fixed = {}
        for key, value in changes.items():
            if key in _PER_JOINT_GAINS:
                fixed[key] = _as_gain(value, f"[controller] {key}", self.n_joints)
            else:
                fixed[key] = value
        return replace(self, controller=replace(self.controller, **fixed))


def per_joint(value, n):
    """Broadcast a gain tuple of length 1 (or n) to a list of n floats.

    Parameters
    ----------
    value : tuple of float
        One value, or one per joint.
    n : int
        Number of joints.

    Returns
    -------
    list of float
    """
    values = tuple(value) if isinstance(value, (tuple, list)) else (value,)
    if len(values) == 1:
        return [float(values[0])] * n
    if len(values) != n:
        raise InputError(f"expected 1 or {n} values, got {len(values)}", code="length")
    return [float(v) for v in values]


# ---------------------------------------------------------------- reading


def load_scenario(path, name=None):
    """Read and validate a TOML parameter file.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    name : str, optional
        Scenario name; default the file's ``name`` key or its stem.

    Returns
    -------
    Scenario

    Raises
    ------
    InputError
        If the file is missing, unreadable, not TOML, or fails validation.
    """
    import errno
    import os
    import stat

    path = Path(path)
    try:
        info = os.stat(path)
    except OSError as error:
        if error.errno == errno.ELOOP:
            raise InputError(f"{path}: a symlink loop (too many levels of symbolic links)",
                             code="unreadable-file") from None
        if error.errno in (errno.ENOENT, errno.ENOTDIR):
            dangling = os.path.islink(path)
            raise InputError(f"{path}: {'a dangling symlink' if dangling else 'no such file'}",
                             code="missing-file") from None
        raise InputError(f"{path}: cannot read ({error.strerror})", code="unreadable-file") from None
    if not stat.S_ISREG(info.st_mode):
        raise InputError(f"{path}: not a regular file", code="unreadable-file")
    if info.st_size > MAX_FILE_BYTES:
        raise InputError(f"{path}: {info.st_size} bytes is too large for a parameter file (limit "
                         f"{MAX_FILE_BYTES} bytes)", code="unreadable-file")
    try:
        raw = path.read_bytes()
    except OSError as error:
        raise InputError(f"{path}: cannot read ({error.strerror})", code="unreadable-file") from None
    try:
        text = raw.decode("utf-8-sig")  # a UTF-8 byte-order mark is accepted
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text file (invalid UTF-8)", code="not-toml") from None
    if not text.strip():
        raise InputError(f"{path}: the file is empty", code="empty-file")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise InputError(f"{path}: not valid TOML ({error})", code="not-toml") from None
    scenario = parse_scenario(data, name=name or path.stem.replace("_", "-"), base_dir=path.parent)
    return replace(scenario, source=str(path), sha256=hashlib.sha256(raw).hexdigest())


def parse_scenario(data, name="scenario", base_dir=None):
    """Validate a parsed TOML document (a dict) into a :class:`Scenario`.

    Parameters
    ----------
    data : dict
        The TOML document.
    name : str
        Default scenario name.
    base_dir : pathlib.Path, optional
        Directory against which a relative ``[arm] urdf`` path is resolved.

    Returns
    -------
    Scenario
    """
    sections = ("name", "description", "controller", "network", "arm", "initial",
                "reference", "disturbance", "simulation", "bounds")
    _reject_unknown(data, sections, "top level")
    if "controller" not in data:
        raise InputError("missing section [controller]", code="missing-key")
    arm = _parse_arm(_section(data, "arm"), base_dir) if "arm" in data else None
    n_joints = _joint_count(data, arm)
    scenario = Scenario(
        name=_string(data.get("name", name), "name"),
        description=_string(data.get("description", ""), "description"),
        controller=_parse_controller(_section(data, "controller"), n_joints),
        network=_parse_network(_section(data, "network")),
        arm=arm,
        initial=_parse_initial(_section(data, "initial"), n_joints),
        reference=_parse_reference(_section(data, "reference"), n_joints),
        disturbance=_parse_disturbance(_section(data, "disturbance"), n_joints),
        simulation=_parse_simulation(_section(data, "simulation")),
        bounds=_parse_bounds(_section(data, "bounds")),
        n_joints=n_joints,
    )
    check_resources(scenario)
    _check_expressions_over_run(scenario)
    return scenario


def _check_expressions_over_run(scenario):
    """Every ``[reference]`` and ``[disturbance]`` expression (and the reference's two derivatives)
    evaluated over the run: no domain error, overflow or pole (one line naming key, expression, time)."""
    from pptnc_proof.input.expressions import check_over_run, parse_expression

    sim = scenario.simulation
    for key, texts, order in (("[reference] q_d", scenario.reference.q_d, 2),
                              ("[disturbance] tau_d", scenario.disturbance.tau_d, 0)):
        for i, text in enumerate(texts):
            check_over_run(parse_expression(text, f"{key}[{i}]"), sim.duration, sim.dt, derivatives=order)


# ---------------------------------------------------------------- sections


def _section(data, key):
    """Return ``data[key]`` as a table (empty when absent)."""
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise InputError(f"[{key}] must be a table, got {type(value).__name__}", code="wrong-type")
    return value


def _reject_unknown(table, valid, where):
    """Raise for the first key of ``table`` not in ``valid``, naming the nearest one."""
    for key in table:
        if key not in valid:
            close = difflib.get_close_matches(key, valid, n=1, cutoff=0.0)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"{where}: unknown key {key!r}{hint}", code="unknown-key")


def _parse_controller(table, n_joints):
    """Validate ``[controller]`` (paper Sect. 3.1, Remark 4)."""
    where = "[controller]"
    _reject_unknown(table, CONTROLLER_KEYS + ("s0", "eta_drive"), where)
    missing = [key for key in CONTROLLER_KEYS if key not in table]
    if missing:
        raise InputError(f"{where}: missing key(s) {', '.join(missing)}", code="missing-key")
    values = {}
    for key in CONTROLLER_KEYS:
        if key in _PER_JOINT_GAINS:
            values[key] = _as_gain(table[key], f"{where} {key}", n_joints)
        else:
            values[key] = _number(table[key], f"{where} {key}", TC_RANGE if key == "Tc" else NUMERIC_RANGE)
    values["s0"] = _number(table.get("s0", 0.0), f"{where} s0")
    if values["s0"] < 0:
        raise InputError(f"{where} s0: must be >= 0 (0 = singular form (37)), got {values['s0']}",
                         code="out-of-range")
    values["eta_drive"] = _choice(table.get("eta_drive", "g"), _ETA_DRIVES, f"{where} eta_drive")
    return ControllerParams(**values)


def _parse_network(table):
    """Validate ``[network]`` (paper Sect. 2.3 and 4.1)."""
    where = "[network]"
    _reject_unknown(table, ("nodes", "center_range", "width"), where)
    nodes = table.get("nodes", 11)
    if isinstance(nodes, bool) or not isinstance(nodes, int) or nodes < 2:
        raise InputError(f"{where} nodes: expected an integer >= 2, got {nodes!r}", code="wrong-type")
    if nodes > 100_000:
        raise InputError(f"{where} nodes: at most 100000 Gaussians, got {nodes}", code="out-of-range")
    centre = _numbers(table.get("center_range", [-4.0, 4.0]), f"{where} center_range", length=2)
    if not centre[0] < centre[1]:
        raise InputError(f"{where} center_range: need lo < hi, got {list(centre)}", code="out-of-range")
    width = _positive(table.get("width", 6.0), f"{where} width")
    return NetworkParams(nodes=nodes, center_range=centre, width=width)


def _parse_arm(table, base_dir):
    """Validate ``[arm]`` (paper eq. (20); Sect. 4.1, 4.2; published URDFs: :mod:`pptnc_proof.input.robots`)."""
    where = "[arm]"
    _reject_unknown(table, ("model", "urdf", "robot", "tau_max", "events", "joints", "locked")
                    + _ARM_PARAMETER_KEYS, where)
    model, urdf, robot = table.get("model"), table.get("urdf"), table.get("robot")
    if sum(v is not None for v in (model, urdf, robot)) != 1:
        raise InputError(f"{where}: give exactly one of model = \"two_link\"|\"nine_link\", urdf = \"path\" or "
                         "robot = \"name\"", code="missing-key")
    if model is not None:
        model = _choice(model, tuple(MODEL_JOINTS), f"{where} model")
        for key in ("joints", "locked"):
            if key in table:
                raise InputError(f"{where} {key}: only for a urdf or robot arm", code="unknown-key")
    if urdf is not None:
        urdf = _string(urdf, f"{where} urdf")
        path = Path(urdf)
        if not path.is_absolute() and base_dir is not None:
            path = Path(base_dir) / path
        urdf = str(path)
    default_locked = ()
    if robot is not None:
        from pptnc_proof.input.robots import robot_entry, robot_urdf

        robot = _string(robot, f"{where} robot")
        default_locked = robot_entry(robot).locked
        urdf = str(robot_urdf(robot))
    tau_max = None
    if "tau_max" in table:
        tau_max = _numbers(table["tau_max"], f"{where} tau_max")
        if any(v <= 0 for v in tau_max):
            raise InputError(f"{where} tau_max: torque limits must be > 0, got {list(tau_max)}",
                             code="out-of-range")
        if any(v > TAU_MAX_LIMIT for v in tau_max):
            raise InputError(f"{where} tau_max: limits above {TAU_MAX_LIMIT:g} N m are not physical, got "
                             f"{max(tau_max):g}", code="out-of-range")
    joints, locked = None, {}
    if urdf is not None and (robot is not None or tau_max is None or "joints" in table or "locked" in table):
        joints, locked = _arm_chain(table, urdf, default_locked, where)
        if tau_max is not None and len(tau_max) not in (1, len(joints)):
            raise InputError(f"{where} tau_max: {len(tau_max)} limits for the {len(joints)} controlled joints "
                             f"({', '.join(joints)})", code="length")
        if tau_max is not None and len(tau_max) == 1:
            tau_max = tau_max * len(joints)
    parameters = _arm_parameters(table, where)
    events = tuple(_parse_event(event, f"{where} events[{i}]")
                   for i, event in enumerate(_list(table.get("events", []), f"{where} events")))
    return ArmSpec(model=model, urdf=urdf, tau_max=tau_max, parameters=parameters, events=events,
                   robot=robot, joints=joints, locked=locked)


def _arm_chain(table, urdf, default_locked, where):
    """``[arm] joints`` / ``locked`` applied to the URDF's moving joints: (controlled names, held values)."""
    from pptnc_proof.input.robots import select_joints, urdf_joints

    controlled = None
    if "joints" in table:
        controlled = _list(table["joints"], f"{where} joints")
        if not controlled or not all(isinstance(name, str) for name in controlled):
            raise InputError(f"{where} joints: expected a non-empty list of joint names", code="wrong-type")
    locked = {}
    if "locked" in table:
        raw = table["locked"]
        if not isinstance(raw, dict):
            raise InputError(f"{where} locked: expected a table {{joint = position}}, got {type(raw).__name__}",
                             code="wrong-type")
        locked = {name: _number(value, f"{where} locked.{name}") for name, value in raw.items()}
    return select_joints(urdf_joints(urdf), controlled, locked, default_locked)


def _arm_parameters(table, where):
    """Physical parameters of ``[arm]`` (or of an event), validated positive."""
    parameters = {}
    for key in _ARM_PARAMETER_KEYS:
        if key not in table:
            continue
        if key == "gravity":
            parameters[key] = _number(table[key], f"{where} gravity")
            if parameters[key] < 0:
                raise InputError(f"{where} gravity: must be >= 0", code="out-of-range")
            continue
        values = _numbers(table[key], f"{where} {key}")
        if any(v < 0 for v in values) or (key != "armature" and any(v == 0 for v in values)):
            raise InputError(f"{where} {key}: values must be positive, got {list(values)}", code="out-of-range")
        parameters[key] = values
    return parameters


def _parse_event(table, where):
    """Validate one ``[[arm.events]]`` entry."""
    if not isinstance(table, dict):
        raise InputError(f"{where}: must be a table", code="wrong-type")
    _reject_unknown(table, ("time",) + _ARM_PARAMETER_KEYS, where)
    if "time" not in table:
        raise InputError(f"{where}: missing key time", code="missing-key")
    time = _number(table["time"], f"{where} time")
    if time < 0:
        raise InputError(f"{where} time: must be >= 0", code="out-of-range")
    parameters = _arm_parameters(table, where)
    if not parameters:
        raise InputError(f"{where}: an event must change at least one of {', '.join(_ARM_PARAMETER_KEYS)}",
                         code="missing-key")
    return ArmEvent(time=time, parameters=parameters)


def _parse_initial(table, n_joints):
    """Validate ``[initial]`` (paper Sect. 4.1: q(0) = (0, 0.4), q_dot(0) = 0)."""
    where = "[initial]"
    _reject_unknown(table, ("q", "dq", "box_q", "box_dq"), where)
    q = _numbers(table["q"], f"{where} q", length=n_joints) if "q" in table else None
    dq = _numbers(table["dq"], f"{where} dq", length=n_joints) if "dq" in table else None
    return InitialState(q=q, dq=dq,
                        box_q=_non_negative(table.get("box_q", 1.0), f"{where} box_q"),
                        box_dq=_non_negative(table.get("box_dq", 1.0), f"{where} box_dq"))


def _parse_reference(table, n_joints):
    """Validate ``[reference]``: expressions are parsed now (safely) to fail early."""
    from pptnc_proof.input.expressions import parse_expression

    where = "[reference]"
    _reject_unknown(table, ("q_d",), where)
    if "q_d" not in table:
        return ReferenceSpec()
    texts = _expressions(table["q_d"], f"{where} q_d", n_joints)
    for i, text in enumerate(texts):
        parse_expression(text, f"{where} q_d[{i}]")
    return ReferenceSpec(q_d=texts)


def _parse_disturbance(table, n_joints):
    """Validate ``[disturbance]``: tau_d expressions and their bound d_bar."""
    from pptnc_proof.input.expressions import parse_expression

    where = "[disturbance]"
    _reject_unknown(table, ("tau_d", "d_bar"), where)
    if not table:
        return DisturbanceSpec()
    if "tau_d" not in table or "d_bar" not in table:
        raise InputError(f"{where}: needs both tau_d and its bound d_bar", code="missing-key")
    texts = _expressions(table["tau_d"], f"{where} tau_d", n_joints)
    for i, text in enumerate(texts):
        parse_expression(text, f"{where} tau_d[{i}]")
    d_bar = table["d_bar"]
    d_bar = (_number(d_bar, f"{where} d_bar"),) if not isinstance(d_bar, list) else \
        _numbers(d_bar, f"{where} d_bar", length=len(texts) if len(texts) > 1 else None)
    if any(v < 0 for v in d_bar):
        raise InputError(f"{where} d_bar: must be >= 0", code="out-of-range")
    return DisturbanceSpec(tau_d=texts, d_bar=d_bar)


def _parse_simulation(table):
    """Validate ``[simulation]`` (paper: fixed step 5e-3 s)."""
    where = "[simulation]"
    _reject_unknown(table, ("mode", "dt", "duration", "substeps", "dq_max", "eta_update", "sigma_update"), where)
    substeps = table.get("substeps", 1)
    if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
        raise InputError(f"{where} substeps: expected an integer >= 1, got {substeps!r}", code="wrong-type")
    if substeps > 10_000:
        raise InputError(f"{where} substeps: at most 10000 RK4 sub-steps per step, got {substeps}",
                         code="out-of-range")
    simulation = SimulationSpec(
        mode=_choice(table.get("mode", "continuous"), _MODES, f"{where} mode"),
        dt=_number(table.get("dt", 0.005), f"{where} dt"),
        duration=_number(table.get("duration", 10.0), f"{where} duration"),
        substeps=substeps,
        dq_max=_number(table.get("dq_max", 1.0e3), f"{where} dq_max"),
        **_scheme_fields(table.get("eta_update", DEFAULT_ETA_UPDATE), table.get("sigma_update"), where),
    )
    _check_simulation(simulation)
    return simulation


def _scheme_fields(eta_update, sigma_update, where):
    """``eta_update`` and ``sigma_update`` validated by :meth:`DigitalScheme.parse`, as the plain strings stored
    (``sigma_update`` stays None when not given)."""
    scheme = DigitalScheme.parse(eta_update, sigma_update, where)
    return {"eta_update": scheme.eta.value, "sigma_update": None if sigma_update is None else scheme.sigma.value}


def _check_simulation(simulation):
    """Range checks of a :class:`SimulationSpec`."""
    where = "[simulation]"
    if simulation.mode not in _MODES:
        raise InputError(f"{where} mode: expected one of {', '.join(_MODES)}, got {simulation.mode!r}",
                         code="out-of-range")
    DigitalScheme.parse(simulation.eta_update, simulation.sigma_update, where)
    for key in ("dt", "duration", "dq_max"):
        value = getattr(simulation, key)
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise InputError(f"{where} {key}: must be a finite number > 0, got {value!r}", code="out-of-range")
    if simulation.dt > simulation.duration:
        raise InputError(f"{where}: dt = {simulation.dt} exceeds duration = {simulation.duration}",
                         code="out-of-range")
    for key in ("dt", "duration", "dq_max"):
        _number(getattr(simulation, key), f"{where} {key}")
    if simulation.duration / simulation.dt > 5.0e7:
        raise InputError(f"{where}: duration/dt = {simulation.duration / simulation.dt:.3g} steps is too many "
                         "(limit 5e7)", code="out-of-range")
    if isinstance(simulation.substeps, bool) or not isinstance(simulation.substeps, int) or \
            not 1 <= simulation.substeps <= 10_000:
        raise InputError(f"{where} substeps: expected an integer from 1 to 10000, got {simulation.substeps!r}",
                         code="out-of-range")


#: Most memory a run may need (bytes): half the machine's memory, at most 16 GB.
def _memory_limit():
    """Half the physical memory (16 GB when it cannot be read), at most 16 GB."""
    import os

    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        total = 32e9
    return min(16e9, 0.5 * total)


#: Longest run (s of wall time) a command starts without being asked to do less.
TIME_LIMIT = 12 * 3600.0


@dataclass(frozen=True)
class ResourceEstimate:
    """What a simulation of a scenario will need, estimated before anything is allocated.

    Attributes
    ----------
    rows : int
        Recorded instants ``duration/dt + 1``.
    memory_bytes : float
        Record, reference grid, network temporaries and the audit's basis matrix.
    seconds : float
        Wall time on one core (about 0.2 ms per control step plus the network's
        work per step; measured on the bundled scenarios).
    """

    rows: int
    memory_bytes: float
    seconds: float

    def describe(self):
        """``"about 3.2 GB of memory and 2.5 h"``.

        Returns
        -------
        str
        """
        hours = self.seconds / 3600.0
        when = f"{hours:.3g} h" if hours >= 1 else f"{self.seconds:.3g} s"
        return f"about {self.memory_bytes / 1e9:.3g} GB of memory and {when}"


def estimate_resources(scenario, batch=1):
    """Memory and time a simulation of ``scenario`` needs, from its sizes alone.

    Parameters
    ----------
    scenario : Scenario
    batch : int, optional
        Trajectories simulated together (Monte Carlo members).

    Returns
    -------
    ResourceEstimate
    """
    sim = scenario.simulation
    n = float(scenario.n_joints or 2)
    rows = math.floor(sim.duration / sim.dt) + 1
    nodes, members = float(scenario.network.nodes), float(max(int(batch), 1))
    memory = 8.0 * (rows * members * n * 27 + 2 * rows * n * 3 + members * n * nodes * 4 + rows * n * nodes)
    seconds = rows * float(sim.substeps) * (2e-4 + 7e-8 * members * n * nodes)
    return ResourceEstimate(rows=int(rows), memory_bytes=memory, seconds=seconds)


def check_resources(scenario, batch=1, what="this run"):
    """Refuse (InputError, exit 2) a run whose estimate exceeds the memory or time limit, with the estimate.

    Parameters
    ----------
    scenario : Scenario
    batch : int, optional
        Trajectories simulated together.
    what : str, optional
        How the message names the run.

    Returns
    -------
    ResourceEstimate

    Raises
    ------
    InputError
        Memory above half the machine's (at most 16 GB) or more than :data:`TIME_LIMIT`.
    """
    estimate = estimate_resources(scenario, batch)
    memory_limit = _memory_limit()
    if estimate.memory_bytes > memory_limit or estimate.seconds > TIME_LIMIT:
        sim = scenario.simulation
        raise InputError(
            f"{what} would need {estimate.describe()} (limits {memory_limit / 1e9:.3g} GB, "
            f"{TIME_LIMIT / 3600:g} h): {estimate.rows} steps x {sim.substeps} substeps, "
            f"{scenario.n_joints or 2} joints, {scenario.network.nodes} nodes, {max(int(batch), 1)} trajectories; "
            "shorten [simulation] duration, raise dt, or lower substeps or [network] nodes", code="too-large")
    return estimate


def _parse_bounds(table):
    """Validate ``[bounds]``: optional known sigma, delta, d_bar, eta_bar (all >= 0)."""
    where = "[bounds]"
    _reject_unknown(table, ("sigma", "delta", "d_bar", "eta_bar"), where)
    values = {key: _non_negative(table[key], f"{where} {key}", magnitude=(1e-300, 1e300)) for key in table}
    return BoundsSpec(**values)


def _joint_count(data, arm):
    """The number of joints implied by the arm model or by the per-joint lists."""
    if arm is not None and arm.model is not None:
        n = MODEL_JOINTS[arm.model]
        if arm.tau_max is not None and len(arm.tau_max) != n:
            raise InputError(f"[arm] tau_max: model {arm.model} has {n} joints, got {len(arm.tau_max)} limits",
                             code="length")
        return n
    if arm is not None and arm.joints is not None:
        return len(arm.joints)
    if arm is not None and arm.tau_max is not None:
        return len(arm.tau_max)
    lengths = [len(v) for v in (_section(data, "initial").get("q"),) if isinstance(v, list)]
    return lengths[0] if lengths else None


# ---------------------------------------------------------------- scalars


#: Largest parameter file read (bytes).
MAX_FILE_BYTES = 10_000_000

#: Magnitudes a number of a parameter file may have (0 aside): beyond them the floating-point
#: computations of the theorem, the simulator and the figures overflow or lose every digit.
NUMERIC_RANGE = (1e-12, 1e12)
#: The range of T_c (s): γ/T_c must stay a representable loop gain.
TC_RANGE = (1e-6, 1e9)
#: Largest torque limit (N·m).
TAU_MAX_LIMIT = 1e9


def _number(value, where, magnitude=NUMERIC_RANGE):
    """A finite float (ints accepted; booleans and strings are not) of a meaningful magnitude.

    ``magnitude = (low, high)``: a nonzero value must have ``low <= |value| <= high``
    (None: no bound).
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{where}: expected a number, got {type(value).__name__} {value!r}", code="wrong-type")
    try:
        value = float(value)
    except OverflowError:
        raise InputError(f"{where}: the integer is too large for a number", code="out-of-range") from None
    if not math.isfinite(value):
        raise InputError(f"{where}: must be finite, got {value}", code="not-finite")
    if magnitude is not None and value != 0 and not (magnitude[0] <= abs(value) <= magnitude[1]):
        raise InputError(f"{where}: {value:g} is outside the numerically meaningful range "
                         f"{magnitude[0]:g} <= |x| <= {magnitude[1]:g} (0 allowed)", code="out-of-range")
    return value


def _positive(value, where):
    """A finite float > 0."""
    value = _number(value, where)
    if value <= 0:
        raise InputError(f"{where}: must be > 0, got {value}", code="out-of-range")
    return value


def _non_negative(value, where, magnitude=NUMERIC_RANGE):
    """A finite float >= 0."""
    value = _number(value, where, magnitude)
    if value < 0:
        raise InputError(f"{where}: must be >= 0, got {value}", code="out-of-range")
    return value


def _list(value, where):
    """A TOML array."""
    if not isinstance(value, list):
        raise InputError(f"{where}: expected a list, got {type(value).__name__}", code="wrong-type")
    return value


def _numbers(value, where, length=None):
    """A tuple of finite floats, of the given length when given."""
    values = tuple(_number(v, f"{where}[{i}]") for i, v in enumerate(_list(value, where)))
    if not values:
        raise InputError(f"{where}: empty list", code="length")
    if length is not None and len(values) != length:
        raise InputError(f"{where}: expected {length} values (one per joint), got {len(values)}", code="length")
    return values


def _as_gain(value, where, n_joints):
    """A gain: one number, or a list of one number per joint."""
    if isinstance(value, list):
        values = _numbers(value, where)
        if n_joints is not None and len(values) not in (1, n_joints):
            raise InputError(f"{where}: expected 1 or {n_joints} values, got {len(values)}", code="length")
        return values
    return (_number(value, where),)


def _string(value, where):
    """A string."""
    if not isinstance(value, str):
        raise InputError(f"{where}: expected a string, got {type(value).__name__}", code="wrong-type")
    return value


def _choice(value, choices, where):
    """One of ``choices`` (with the nearest one suggested)."""
    value = _string(value, where)
    if value not in choices:
        close = difflib.get_close_matches(value, choices, n=1, cutoff=0.0)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise InputError(f"{where}: {value!r} is not one of {', '.join(choices)}{hint}", code="out-of-range")
    return value


def _expressions(value, where, n_joints):
    """One expression string for every joint, or a list of them."""
    if isinstance(value, list):
        if not value:
            raise InputError(f"{where}: empty list", code="length")
        if n_joints is not None and len(value) != n_joints:
            raise InputError(f"{where}: expected {n_joints} expressions (one per joint), got {len(value)}",
                             code="length")
        return tuple(value)
    return (value,)
