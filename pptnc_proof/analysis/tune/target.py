"""The tracking target of ``pptnc tune``: ``max-error-after-Tc=VALUE`` (or after a stated time), with units.

A target is a bound on the worst tracking error ``max |e1(t_k)|`` over the
joints, over every simulated start, and over the recorded samples
``t_k ≥ t_after``, where ``t_after`` is the scenario's ``T_c`` or a stated
time (``max-error-after-6s=0.2deg``: the paper's Sect. 5 claim "steady error
below 0.2° within 6 s"). Values are radians unless a unit is given:
``rad``, ``mrad``, ``deg`` (or ``°``), ``mdeg``.
"""

import math
import re
from dataclasses import dataclass

from pptnc_proof.errors import InputError

__all__ = ["Target", "UNITS", "parse_target", "parse_angle"]

#: Units accepted for angles, in radians per unit.
UNITS = {"rad": 1.0, "mrad": 1e-3, "deg": math.pi / 180.0, "°": math.pi / 180.0, "mdeg": math.pi / 180e3}

_METRIC = re.compile(r"^max-error-after-(?P<after>Tc|[0-9]*\.?[0-9]+(?:e[+-]?[0-9]+)?s)$", re.IGNORECASE)
_ANGLE = re.compile(r"^(?P<number>[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)\s*(?P<unit>[a-z°]*)$")


@dataclass(frozen=True)
class Target:
    """A bound on the worst error after a time.

    Attributes
    ----------
    value : float
        The bound, rad.
    after : float or None
        Seconds after which the error counts; None means the scenario's ``T_c``.
    text : str
        The target as the user wrote it.
    """

    value: float
    after: float | None
    text: str

    def after_time(self, Tc):
        """The time after which the error counts.

        Parameters
        ----------
        Tc : float
            The scenario's predefined time.

        Returns
        -------
        float
        """
        return float(Tc) if self.after is None else self.after

    @property
    def label(self):
        """``"max |e1| after Tc"`` or ``"max |e1| after 6 s"``."""
        return "max |e1| after Tc" if self.after is None else f"max |e1| after {self.after:g} s"

    def as_dict(self):
        """The target as a JSON-ready dict.

        Returns
        -------
        dict
        """
        return {"text": self.text, "value_rad": self.value, "value_deg": math.degrees(self.value),
                "after": "Tc" if self.after is None else self.after}


def parse_angle(text, where="--target"):
    """An angle with an optional unit (``0.2deg``, ``3.5e-3``, ``2 mrad``) in radians.

    Parameters
    ----------
    text : str
    where : str, optional
        What to name in the error message.

    Returns
    -------
    float

    Raises
    ------
    InputError
        Not a number with a known unit, or not finite and > 0.
    """
    match = _ANGLE.match(str(text).strip())
    if not match:
        raise InputError(f"{where}: {text!r} is not a number with an optional unit ({', '.join(UNITS)})",
                         code="out-of-range")
    unit = match.group("unit").lower() or "rad"
    if unit not in UNITS:
        raise InputError(f"{where}: unknown unit {unit!r} in {text!r} (known: {', '.join(UNITS)})",
                         code="out-of-range")
    value = float(match.group("number")) * UNITS[unit]
    if not (math.isfinite(value) and value > 0):
        raise InputError(f"{where}: the bound must be a finite angle > 0, got {text!r}", code="out-of-range")
    return value


def parse_target(text):
    """Parse ``max-error-after-Tc=VALUE`` or ``max-error-after-<T>s=VALUE``.

    Parameters
    ----------
    text : str

    Returns
    -------
    Target

    Raises
    ------
    InputError
        An unknown metric, a bad time or a bad value.
    """
    raw = str(text).strip()
    metric, sep, value = raw.partition("=")
    if not sep:
        raise InputError(f"--target {raw!r}: expected max-error-after-Tc=VALUE (for example 0.2deg)",
                         code="out-of-range")
    match = _METRIC.match(metric.strip())
    if not match:
        raise InputError(f"--target {raw!r}: unknown metric {metric.strip()!r} (known: max-error-after-Tc, "
                         "max-error-after-<seconds>s)", code="out-of-range")
    after = match.group("after")
    seconds = None
    if after.lower() != "tc":
        seconds = float(after[:-1])
        if not (math.isfinite(seconds) and seconds >= 0):
            raise InputError(f"--target {raw!r}: the time must be >= 0 s", code="out-of-range")
    return Target(value=parse_angle(value, "--target"), after=seconds, text=raw)
