"""Grid specifications of a sweep: ``NAME=SPEC`` axes and their points.

Three forms of ``SPEC`` (all validated before anything runs):

- a list: ``k1=0.1,0.3,1`` (also ``mode=continuous,digital``);
- a linear range ``lo:hi:n``: ``Tc=2:8:4`` is ``2, 4, 6, 8`` (``numpy.linspace``);
- a logarithmic range ``log:lo:hi:n``: ``rho=log:0.1:0.5:5`` is five values
  from 0.1 to 0.5 evenly spaced in ``log`` (``numpy.geomspace``; ``lo, hi > 0``).

Valid names (:data:`GRID_KEYS`): every ``[controller]`` key (a number replaces
the gain of every joint), ``tau_max`` (a *factor* multiplying every joint's
torque limit), and the ``[simulation]`` keys ``dt``, ``mode``, ``substeps``.
An unknown name is an :class:`~pptnc_proof.errors.InputError` naming the
nearest valid one. Values that break the theorem's hypotheses (``p = 1.5``,
``rho = 0.8``) are *not* input errors: such points are valid grid points of an
invalid design, and the checker records them as invalid.
"""

import difflib
import hashlib
import itertools
import json
import math
from dataclasses import dataclass, replace

import numpy as np

from pptnc_proof.errors import InputError
from pptnc_proof.input.params import CONTROLLER_KEYS

__all__ = [
    "GRID_KEYS",
    "GridAxis",
    "parse_axis",
    "parse_grid",
    "grid_points",
    "point_label",
    "point_hash",
    "apply_point",
]

_STRING_CHOICES = {"mode": ("continuous", "digital"), "eta_drive": ("g", "sat")}
_SIMULATION_KEYS = ("dt", "mode", "substeps")
#: Every name a grid axis may vary.
GRID_KEYS = CONTROLLER_KEYS + ("s0", "eta_drive", "tau_max") + _SIMULATION_KEYS
_MAX_AXIS_VALUES = 10_000


@dataclass(frozen=True)
class GridAxis:
    """One axis of a sweep grid.

    Attributes
    ----------
    name : str
        A key of :data:`GRID_KEYS`.
    values : tuple
        The values, in the order given (floats; ints for ``substeps``;
        strings for ``mode`` and ``eta_drive``).
    spec : str
        The text the axis was parsed from (``"Tc=2:8:4"``), for provenance.
    """

    name: str
    values: tuple
    spec: str


def parse_axis(text):
    """Parse one ``NAME=SPEC`` grid option.

    Parameters
    ----------
    text : str
        ``"k1=0.1,0.3,1"``, ``"Tc=2:8:4"`` or ``"rho=log:0.1:0.5:5"``.

    Returns
    -------
    GridAxis

    Raises
    ------
    InputError
        No ``=``, an unknown name (naming the nearest valid key), a malformed
        or empty spec, a non-finite number, a range with ``n < 1``, a log range
        with a bound ``<= 0``, duplicate values, or a value out of the key's
        physical range (``dt``, ``tau_max`` factor ``<= 0``, ``s0 < 0``,
        ``substeps`` not a positive integer, an unknown ``mode``).
    """
    if not isinstance(text, str) or "=" not in text:
        raise InputError(f"--grid {text!r}: expected NAME=SPEC (e.g. k1=0.1,0.3,1 or Tc=2:8:4)",
                         code="grid-syntax")
    name, spec = (part.strip() for part in text.split("=", 1))
    _check_name(name)
    where = f"--grid {name}"
    if not spec:
        raise InputError(f"{where}: empty spec (give a list a,b,c, a range lo:hi:n or log:lo:hi:n)",
                         code="grid-syntax")
    if name in _STRING_CHOICES:
        values = _string_values(spec, name, where)
    else:
        values = tuple(_check_value(name, v, where) for v in _number_values(spec, where))
    if len(set(values)) != len(values):
        raise InputError(f"{where}: duplicate values in {spec!r}", code="grid-range")
    return GridAxis(name=name, values=values, spec=f"{name}={spec}")


def parse_grid(texts):
    """Parse every ``--grid`` option; names must be distinct.

    Parameters
    ----------
    texts : sequence of str
        The ``NAME=SPEC`` options.

    Returns
    -------
    tuple of GridAxis

    Raises
    ------
    InputError
        No axis, a repeated name, or any error of :func:`parse_axis`.
    """
    axes = tuple(parse_axis(text) for text in texts or ())
    if not axes:
        raise InputError("a sweep needs at least one --grid NAME=SPEC", code="grid-syntax")
    names = [axis.name for axis in axes]
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise InputError(f"--grid {repeated[0]} is given more than once (one axis per name)",
                         code="grid-syntax")
    total = math.prod(len(axis.values) for axis in axes)
    if total > _MAX_AXIS_VALUES:
        raise InputError(f"the grid has {total} points (limit {_MAX_AXIS_VALUES})", code="grid-range")
    return axes


def grid_points(axes):
    """The Cartesian product of the axes, the first axis varying slowest.

    Parameters
    ----------
    axes : sequence of GridAxis

    Returns
    -------
    list of dict
        One ``{name: value}`` per grid point, keys in axis order.
    """
    names = [axis.name for axis in axes]
    return [dict(zip(names, combo)) for combo in itertools.product(*(axis.values for axis in axes))]


def point_label(point):
    """A canonical, order-independent text of a grid point (JSON, sorted keys).

    Parameters
    ----------
    point : dict
        ``{name: value}``.

    Returns
    -------
    str
    """
    return json.dumps({key: point[key] for key in sorted(point)}, sort_keys=True)


def point_hash(*parts):
    """SHA-256 (hex, 16 characters) of the canonical JSON of ``parts``.

    Parameters
    ----------
    *parts
        JSON-serialisable values (grid points, seeds, file hashes, ...).

    Returns
    -------
    str
    """
    text = json.dumps(parts, sort_keys=True, default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def apply_point(scenario, point):
    """The scenario with one grid point's values substituted.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The base scenario.
    point : dict
        ``{name: value}`` from :func:`grid_points`. Controller gains given as
        one number apply to every joint; ``tau_max`` multiplies every joint's
        limit (the file's, or the arm model's default).

    Returns
    -------
    pptnc_proof.input.params.Scenario

    Raises
    ------
    InputError
        ``tau_max`` without an ``[arm]`` section, or a simulation value the
        scenario rejects (e.g. ``dt`` larger than the duration).
    """
    controller = {k: v for k, v in point.items() if k in CONTROLLER_KEYS or k in ("s0", "eta_drive")}
    simulation = {k: v for k, v in point.items() if k in _SIMULATION_KEYS}
    result = scenario.with_controller(**controller) if controller else scenario
    if simulation:
        result = result.with_simulation(**simulation)
    if "tau_max" in point:
        result = _scale_tau_max(result, point["tau_max"])
    return result


def _scale_tau_max(scenario, factor):
    """Multiply every joint's torque limit by ``factor`` (grid key ``tau_max``)."""
    arm = scenario.arm
    if arm is None:
        raise InputError("--grid tau_max: the scenario has no [arm] section whose limits could be scaled",
                         code="grid-key")
    from pptnc_proof.dynamics.plant import scenario_tau_max

    scaled = tuple(float(factor) * float(v) for v in scenario_tau_max(scenario))
    return replace(scenario, arm=replace(arm, tau_max=scaled))


def _check_name(name):
    """InputError for a name outside :data:`GRID_KEYS`, naming the nearest key."""
    if name in GRID_KEYS:
        return
    lowered = {key.lower(): key for key in GRID_KEYS}
    close = difflib.get_close_matches(name.lower(), list(lowered), n=1, cutoff=0.0)
    hint = f"; did you mean {lowered[close[0]]!r}?" if close else ""
    raise InputError(f"--grid: unknown key {name!r}{hint} (valid: {', '.join(GRID_KEYS)})",
                     code="unknown-key")


def _string_values(spec, name, where):
    """The comma list of a string-valued key, each one of its choices."""
    choices = _STRING_CHOICES[name]
    values = tuple(item.strip() for item in spec.split(","))
    for value in values:
        if value not in choices:
            close = difflib.get_close_matches(value, choices, n=1, cutoff=0.0)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"{where}: {value!r} is not one of {', '.join(choices)}{hint}",
                             code="grid-range")
    return values


def _number_values(spec, where):
    """The numbers of a list, ``lo:hi:n`` or ``log:lo:hi:n`` spec."""
    if spec.startswith("log:"):
        lo, hi, count = _range_parts(spec[4:], where, "log:lo:hi:n")
        if lo <= 0 or hi <= 0:
            raise InputError(f"{where}: a log range needs lo, hi > 0, got {spec!r}", code="grid-range")
        return tuple(float(v) for v in np.geomspace(lo, hi, count))
    if ":" in spec:
        lo, hi, count = _range_parts(spec, where, "lo:hi:n")
        return tuple(float(v) for v in np.linspace(lo, hi, count))
    return tuple(_number(item, where) for item in spec.split(","))


def _range_parts(text, where, form):
    """``lo, hi, n`` of a range spec (``n`` an integer >= 1; ``n = 1`` needs ``lo == hi``)."""
    parts = text.split(":")
    if len(parts) != 3:
        raise InputError(f"{where}: expected {form}, got {text!r}", code="grid-syntax")
    lo, hi = _number(parts[0], where), _number(parts[1], where)
    try:
        count = int(parts[2])
    except ValueError:
        raise InputError(f"{where}: the count n of {form} must be an integer, got {parts[2]!r}",
                         code="grid-syntax") from None
    if count < 1 or count > _MAX_AXIS_VALUES:
        raise InputError(f"{where}: the count n of {form} must be in 1..{_MAX_AXIS_VALUES}, got {count}",
                         code="grid-range")
    if count == 1 and lo != hi:
        raise InputError(f"{where}: a range with n = 1 needs lo == hi, got {lo} and {hi}", code="grid-range")
    return lo, hi, count


def _number(text, where):
    """A finite float from one item of a spec."""
    item = text.strip()
    try:
        value = float(item)
    except ValueError:
        raise InputError(f"{where}: {item!r} is not a number", code="grid-syntax") from None
    if not math.isfinite(value):
        raise InputError(f"{where}: values must be finite, got {item!r}", code="grid-range")
    return value


def _check_value(name, value, where):
    """Range checks that are input errors (physics), not theorem hypotheses."""
    if name in ("dt", "tau_max") and value <= 0:
        raise InputError(f"{where}: values must be > 0, got {value}", code="grid-range")
    if name == "s0" and value < 0:
        raise InputError(f"{where}: s0 must be >= 0 (0 = singular form (37)), got {value}", code="grid-range")
    if name == "substeps":
        if value < 1 or value != int(value):
            raise InputError(f"{where}: substeps must be integers >= 1, got {value}", code="grid-range")
        return int(value)
    return float(value)
