"""The design space of ``pptnc tune``: which controller parameters move, within which bounds, and what stays.

Sai, Xu & Zhang 2023, Theorem 1 [text]: ``α = min{2^{3/4} k_min, r1}``,
``β = min{2 c_min, 2 r2 − (9/2) ρ^{4/3} r2}``, γ (28) a function of α, β,
p, q, φ. With r1, r2, ρ fixed, α and β are set by the leakage terms as long
as ``k_min ≥ r1/2^{3/4}`` and ``c_min ≥ (2r2 − (9/2)ρ^{4/3}r2)/2``
(:func:`~pptnc_proof.theory.theorem.alpha_keeping_k_min`,
:func:`~pptnc_proof.theory.theorem.beta_keeping_c_min`); ``--keep
alpha,beta,gamma`` (the default) turns these floors into lower bounds of
every k and every c, so that every candidate has the file's α, β, γ, the same
``s = γ/T_c`` and the same certificate (Theorem 1's settling bound, residual
set).

The searched variables are base-10 logarithms (every parameter is positive
and acts multiplicatively): for a shared gain the variable scales the file's
per-joint profile by one factor (``k2 = m·k2_file``); with ``per_joint``
every joint's k1, k2, c1, c2 has its own variable; l1, l2, a, λ are
scalars. Bounds: ``[file/SPAN, file·SPAN]`` with ``SPAN = 100``, raised to
the keep floors (times ``1 + 1e-9``, so that rounding cannot cross them).
"""

import math
from dataclasses import dataclass

import numpy as np

from pptnc_proof.errors import InputError
from pptnc_proof.input.params import per_joint

__all__ = ["FREE_PARAMETERS", "KEEP_CONSTANTS", "SPAN", "Variable", "DesignSpace", "design_space",
           "parse_names"]

#: Controller parameters the tuner may move.
FREE_PARAMETERS = ("k1", "k2", "c1", "c2", "l1", "l2", "a", "lam")
#: Theorem constants ``--keep`` can hold.
KEEP_CONSTANTS = ("alpha", "beta", "gamma")
#: Each variable ranges over ``[file value / SPAN, file value · SPAN]`` (before the keep floors).
SPAN = 100.0
_GAINS = ("k1", "k2", "c1", "c2")
_FLOOR_MARGIN = 1.0 + 1e-9


@dataclass(frozen=True)
class Variable:
    """One searched variable: ``x = log10(value)`` (or of the profile factor of a shared gain).

    Attributes
    ----------
    name : str
        ``"k2"`` (shared) or ``"k2[3]"`` (joint 3, 1-based).
    key : str
        The controller key.
    joint : int or None
        0-based joint of a per-joint variable; None for a shared one.
    lo, hi : float
        Bounds of ``x``.
    start : float
        ``x`` of the file's value (clipped into the bounds).
    """

    name: str
    key: str
    joint: int | None
    lo: float
    hi: float
    start: float


@dataclass(frozen=True)
class DesignSpace:
    """The variables, their bounds, and how a point becomes controller parameters.

    Attributes
    ----------
    variables : tuple of Variable
    n : int
        Joints.
    base : dict
        The file's values: gains as tuples of n floats, scalars as floats.
    keep : tuple of str
        The kept theorem constants.
    floors : dict
        Lower bounds the keep implies: ``{"k": float or None, "c": float or None}``.
    per_joint : bool
    """

    variables: tuple
    n: int
    base: dict
    keep: tuple
    floors: dict
    per_joint: bool

    @property
    def dimension(self):
        """Number of searched variables."""
        return len(self.variables)

    @property
    def names(self):
        """The variables' names."""
        return tuple(v.name for v in self.variables)

    @property
    def bounds(self):
        """``(lo, hi)`` arrays of the variables."""
        return (np.array([v.lo for v in self.variables]), np.array([v.hi for v in self.variables]))

    @property
    def start(self):
        """``x`` of the file's design (clipped into the bounds)."""
        return np.array([v.start for v in self.variables])

    @property
    def free(self):
        """The controller keys that move."""
        return tuple(dict.fromkeys(v.key for v in self.variables))

    def values(self, X):
        """The controller values of a population ``X`` ``(P, d)``.

        Parameters
        ----------
        X : array_like
            ``(P, d)`` points (or ``(d,)``).

        Returns
        -------
        dict
            Every free key: gains ``(P, n)``, scalars ``(P,)`` (linear values).
        """
        X = np.atleast_2d(np.asarray(X, dtype=float))
        P = X.shape[0]
        out = {}
        for key in self.free:
            if key in _GAINS:
                out[key] = np.tile(np.asarray(self.base[key], dtype=float), (P, 1))
            else:
                out[key] = np.full(P, float(self.base[key]))
        for j, v in enumerate(self.variables):
            factor = 10.0 ** X[:, j]
            if v.key not in _GAINS:
                out[v.key] = factor
            elif v.joint is None:
                out[v.key] = out[v.key] * factor[:, None] if self._profile(v.key) else np.tile(factor[:, None],
                                                                                                (1, self.n))
            else:
                out[v.key][:, v.joint] = factor
        return out

    def _profile(self, key):
        """True when a shared gain scales the file's per-joint profile (its variable is a factor)."""
        return not self.per_joint and len(set(self.base[key])) > 1

    def design(self, x):
        """The controller changes of one point, as ``Scenario.with_controller`` takes them.

        Parameters
        ----------
        x : array_like
            ``(d,)``.

        Returns
        -------
        dict
            Gains as one number (all joints equal) or a list of n numbers; scalars as floats.
        """
        values = self.values(np.asarray(x, dtype=float)[None, :])
        return {key: _compact(value[0]) for key, value in values.items()}

    def point(self, design):
        """``x`` of a design (the inverse of :meth:`design`, for the file's profile of shared gains).

        Parameters
        ----------
        design : dict
            Controller key to value (number or list).

        Returns
        -------
        numpy.ndarray
        """
        x = []
        for v in self.variables:
            values = per_joint(design[v.key], self.n) if v.key in _GAINS else [float(design[v.key])]
            if v.joint is not None:
                x.append(math.log10(values[v.joint]))
            elif v.key in _GAINS and self._profile(v.key):
                x.append(math.log10(values[0] / self.base[v.key][0]))
            else:
                x.append(math.log10(values[0]))
        return np.array(x)

    def as_dict(self):
        """The space as a JSON-ready dict (names, bounds as values, keep, floors).

        Returns
        -------
        dict
        """
        return {"variables": [{"name": v.name, "lo": 10.0 ** v.lo, "hi": 10.0 ** v.hi,
                               "start": 10.0 ** v.start, "scale": "log10",
                               "meaning": "factor of the file's per-joint profile"
                               if v.joint is None and v.key in _GAINS and self._profile(v.key) else "value"}
                              for v in self.variables],
                "keep": list(self.keep), "floors": dict(self.floors), "per_joint": self.per_joint,
                "span": SPAN}


def _compact(row):
    """One number when every entry is equal, else a list of floats."""
    values = np.atleast_1d(row).astype(float)
    return float(values[0]) if np.all(values == values[0]) else [float(v) for v in values]


def parse_names(text, valid, option):
    """A comma-separated list of names (``none`` for the empty list), each one of ``valid``.

    Parameters
    ----------
    text : str or sequence of str
    valid : sequence of str
    option : str
        The option to name in an error.

    Returns
    -------
    tuple of str

    Raises
    ------
    InputError
        An unknown or repeated name.
    """
    items = text if isinstance(text, (list, tuple)) else str(text).split(",")
    names = tuple(item.strip() for item in items if item.strip())
    if names in ((), ("none",)):
        return ()
    for name in names:
        if name not in valid:
            import difflib

            close = difflib.get_close_matches(name, valid, n=1, cutoff=0.0)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise InputError(f"{option}: unknown name {name!r} (valid: {', '.join(valid)}){hint}",
                             code="unknown-key")
    if len(set(names)) != len(names):
        raise InputError(f"{option}: a name is repeated in {text!r}", code="out-of-range")
    return names


def design_space(scenario, free=FREE_PARAMETERS, keep=KEEP_CONSTANTS, per_joint_gains=False, n=None):
    """The design space of a scenario (module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    free : sequence of str, optional
        Controller keys to search (of :data:`FREE_PARAMETERS`).
    keep : sequence of str, optional
        Theorem constants to hold (of :data:`KEEP_CONSTANTS`); ``gamma``
        needs ``alpha`` and ``beta`` (γ (28) is a function of them).
    per_joint_gains : bool, optional
        One variable per joint for each free gain.
    n : int, optional
        Joints (default the scenario's).

    Returns
    -------
    DesignSpace

    Raises
    ------
    InputError
        Nothing free; ``gamma`` kept without α and β; α (β) kept while the
        file's α (β) is set by k_min (c_min), which keeping would pin to one value.
    """
    from pptnc_proof.theory.theorem import alpha, alpha_keeping_k_min, beta_keeping_c_min, beta_leakage_term

    c = scenario.controller
    free, keep = tuple(free), tuple(keep)
    if not free:
        raise InputError("--free: nothing to tune (give at least one of " + ", ".join(FREE_PARAMETERS) + ")",
                         code="out-of-range")
    if "gamma" in keep and not {"alpha", "beta"} <= set(keep):
        raise InputError("--keep gamma needs alpha and beta too: gamma (28) is a function of alpha and beta",
                         code="out-of-range")
    n = int(n or scenario.n_joints or max(len(c.k1), len(c.k2), len(c.c1), len(c.c2)))
    base = {key: tuple(per_joint(getattr(c, key), n)) for key in _GAINS}
    base.update({key: float(getattr(c, key)) for key in ("l1", "l2", "a", "lam")})
    floors = {"k": None, "c": None}
    if "alpha" in keep:
        k_floor = alpha_keeping_k_min(c)
        if c.k_min < k_floor:
            raise InputError(f"--keep alpha: this file's alpha = 2^(3/4) k_min = {alpha(c):.4g} is set "
                             f"by k_min = {c.k_min:.4g} < r1/2^(3/4) = {k_floor:.4g}, so keeping it pins k_min to "
                             f"one value; raise every k to >= {k_floor:.4g} first (alpha becomes r1 = {c.r1:g}) "
                             "or leave alpha out of --keep", code="out-of-range")
        floors["k"] = k_floor * _FLOOR_MARGIN
    if "beta" in keep:
        c_floor = beta_keeping_c_min(c)
        if 2.0 * c.c_min < beta_leakage_term(c.r2, c.rho):
            raise InputError(f"--keep beta: this file's beta = 2 c_min = {2 * c.c_min:.4g} is set by c_min = "
                             f"{c.c_min:.4g} < {c_floor:.4g}, so keeping it pins c_min to one value; raise every "
                             f"c to >= {c_floor:.4g} first or leave beta out of --keep", code="out-of-range")
        floors["c"] = c_floor * _FLOOR_MARGIN
    variables = []
    span = math.log10(SPAN)
    for key in free:
        floor = floors["k"] if key in ("k1", "k2") else floors["c"] if key in ("c1", "c2") else None
        if key in _GAINS and per_joint_gains:
            for i, value in enumerate(base[key]):
                variables.append(_variable(f"{key}[{i + 1}]", key, i, math.log10(value), span, floor))
        elif key in _GAINS and len(set(base[key])) > 1:
            # the factor m of the file's profile: every joint's value m·base_i must stay above the floor
            lowest = min(base[key])
            shifted = None if floor is None else floor / lowest
            variables.append(_variable(key, key, None, 0.0, span, shifted))
        else:
            value = base[key][0] if key in _GAINS else base[key]
            variables.append(_variable(key, key, None, math.log10(value), span, floor))
    return DesignSpace(variables=tuple(variables), n=n, base=base, keep=keep, floors=floors,
                       per_joint=bool(per_joint_gains))


def _variable(name, key, joint, centre, span, floor):
    """A :class:`Variable` ``centre ± span`` (log10), raised to ``log10(floor)``."""
    lo, hi = centre - span, centre + span
    if floor is not None:
        lo = max(lo, math.log10(floor))
        hi = max(hi, lo + span)  # a file value below the floor still leaves a range above it
    return Variable(name=name, key=key, joint=joint, lo=lo, hi=hi, start=min(max(centre, lo), hi))
