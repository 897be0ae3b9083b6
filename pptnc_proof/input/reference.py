"""Desired trajectories ``y_d = q_d(t)`` and the external disturbance ``τ_d(t)``.

Expressions come from the parameter file (``[reference] q_d``,
``[disturbance] tau_d``), are parsed safely and bounded by
:func:`pptnc_proof.input.expressions.parse_expression`, differentiated twice by
sympy (exactly; Dirac impulses of sign/Heaviside set to 0, and said) and
lambdified with numpy. (The parameter checker evaluates the same expressions
and derivatives on the parsed tree, without sympy, for speed; a test holds
the two to 1e-12.) When ``[reference]`` is absent the paper's
references are used:

- two-joint arm, Sect. 4.1 [text]: ``q_d = 1.25 − (7/5) e^{−t} + (7/20) e^{−4t}``;
- nine-joint arm, Sect. 4.2 [text]: ``q_d = −4/5 + e^{−t} − ¼ e^{−4t}``.

When ``[disturbance]`` is absent, ``τ_d = 0``.
"""

from dataclasses import dataclass

import numpy as np

from pptnc_proof.errors import InputError
from pptnc_proof.input.expressions import parse_expression

__all__ = [
    "PAPER_REFERENCES",
    "ReferenceSample",
    "Reference",
    "reference_expressions",
    "reference_notes",
    "LARGE_ANGLE",
    "sanity_notes",
]

#: The paper's desired trajectories (one expression for every joint) by arm model.
PAPER_REFERENCES = {
    "two_link": "1.25 - 7/5*exp(-t) + 7/20*exp(-4*t)",            # Sect. 4.1 [text]
    "two_link_pinocchio": "1.25 - 7/5*exp(-t) + 7/20*exp(-4*t)",  # Sect. 4.1 [text]
    "nine_link": "-4/5 + exp(-t) - 1/4*exp(-4*t)",                # Sect. 4.2 [text]
}


@dataclass(frozen=True)
class ReferenceSample:
    """The reference and its derivatives at one time (or a grid of times).

    Attributes
    ----------
    q_d, dq_d, ddq_d : numpy.ndarray
        ``y_d``, ``ẏ_d``, ``ÿ_d``; shape ``(n,)``, ``(B, n)`` or ``(T, n)``.
    """

    q_d: np.ndarray
    dq_d: np.ndarray
    ddq_d: np.ndarray


def reference_expressions(texts, n, where):
    """Parse one expression for every joint, or one per joint, into n expressions.

    Parameters
    ----------
    texts : tuple of str
        One string (used for every joint) or ``n`` strings.
    n : int
        Number of joints.
    where : str
        Section and key for error messages, e.g. ``"[reference] q_d"``.

    Returns
    -------
    list of pptnc_proof.input.expressions.TimeExpression

    Raises
    ------
    InputError
        A bad expression, or a list whose length is neither 1 nor n.
    """
    texts = tuple(texts)
    if len(texts) not in (1, n):
        raise InputError(f"{where}: expected 1 or {n} expressions, got {len(texts)}", code="length")
    if len(texts) == 1:
        texts = texts * n
    return [parse_expression(text, f"{where}[{i}]") for i, text in enumerate(texts)]


def reference_notes(scenario):
    """What the toolkit approximates in a scenario's reference (without sympy).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    tuple of str
        One line per ``[reference] q_d`` expression whose derivatives pass
        through ``abs``, ``sign`` or ``Heaviside`` (their impulses are set to
        0; see :data:`pptnc_proof.input.expressions.PIECEWISE_NOTE`).
    """
    notes = []
    for i, text in enumerate(scenario.reference.q_d):
        parsed = parse_expression(text, f"[reference] q_d[{i}]")
        second = parsed.derivative().derivative()
        notes += [f"{parsed.where} = {parsed.text!r}: {note}" for note in second.notes]
    return tuple(notes)


#: Angles (rad) beyond which an initial box, start or reference is legal but likely a unit mistake.
LARGE_ANGLE = 2 * np.pi


def sanity_notes(scenario):
    """Warnings for legal inputs that are likely mistakes: angles of more than a full turn.

    ``box_q = 30`` meant as degrees is 30 rad, almost five turns; such a
    value passes validation (an arm may turn), so it is said, not refused.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    tuple of str
        One line per ``[initial] box_q``, ``[initial] q`` or ``[reference]
        q_d`` whose magnitude exceeds :data:`LARGE_ANGLE` (for the reference:
        on 2001 times over the run), with its value in degrees if radians
        were not meant.
    """
    def said(key, value, verb="="):
        return (f"{key} {verb} {value:.4g} rad, more than a full turn ({np.degrees(value):.4g} deg); angles are in "
                f"radians: if {value:.4g} deg was meant, write {np.radians(value):.4g}")

    notes = []
    initial = scenario.initial
    box = np.max(np.abs(np.atleast_1d(np.asarray(initial.box_q, dtype=float))))
    if box > LARGE_ANGLE:
        notes.append(said("[initial] box_q", float(box)))
    if initial.q is not None:
        q0 = np.asarray(initial.q, dtype=float)
        if np.max(np.abs(q0)) > LARGE_ANGLE:
            joint = int(np.argmax(np.abs(q0)))
            notes.append(said(f"[initial] q[{joint}]", float(q0[joint])))
    times = np.linspace(0.0, float(scenario.simulation.duration), 2001)
    for i, text in enumerate(scenario.reference.q_d):
        parsed = parse_expression(text, f"[reference] q_d[{i}]")
        values = np.broadcast_to(np.asarray(parsed(times), dtype=float), times.shape)
        finite = values[np.isfinite(values)]
        if finite.size and np.max(np.abs(finite)) > LARGE_ANGLE:
            peak = float(finite[np.argmax(np.abs(finite))])
            notes.append(said(f"{parsed.where} over the run", peak, "reaches"))
    return tuple(notes)


def _tree_rows(expressions):
    """A numpy function of t evaluating parsed trees, ``(len(expressions),) + shape(t)`` (no sympy)."""
    def evaluate(times):
        """Evaluate every tree on ``times`` (constants broadcast)."""
        times = np.asarray(times, dtype=float)
        return np.stack([expression(times) for expression in expressions])

    return evaluate


def _lambdify_rows(expressions):
    """A numpy function of t returning an array ``(len(expressions),) + shape(t)``."""
    import sympy

    from pptnc_proof.input.expressions import time_symbol

    function = sympy.lambdify(time_symbol(), list(expressions), modules="numpy")

    def evaluate(times):
        """Evaluate every expression, broadcasting constants to the shape of ``times``."""
        times = np.asarray(times, dtype=float)
        return np.stack([np.broadcast_to(np.asarray(v, dtype=float), times.shape)
                         for v in function(times)])

    return evaluate


def _derivative(expression, order):
    """sympy's ``d^order/dt^order`` with Dirac impulses (from sign, Heaviside, the kink of abs) set to 0.

    Returns the derivative and whether an impulse was dropped. (``sympy.diff(e, t, 2)`` in one call, as
    before: differentiating twice in two calls can give another, numerically different, form.)
    """
    import sympy

    from pptnc_proof.input.expressions import time_symbol

    derivative = sympy.diff(expression, time_symbol(), order)
    if derivative.has(sympy.DiracDelta):
        return derivative.replace(sympy.DiracDelta, lambda *args: sympy.Integer(0)), True
    return derivative, False


class Reference:
    """Lambdified ``q_d(t)``, ``q̇_d(t)``, ``q̈_d(t)`` and ``τ_d(t)`` of one scenario.

    The expressions (parsed and bounded by
    :func:`pptnc_proof.input.expressions.parse_expression`) are
    differentiated by sympy, exactly, and lambdified with numpy. A
    derivative through ``abs``, ``sign`` or ``Heaviside`` is taken away from
    their kinks and jumps: sympy's Dirac impulses are set to 0, and
    :attr:`notes` says so.

    Parameters
    ----------
    q_d : list of pptnc_proof.input.expressions.TimeExpression
        One expression in ``t`` per joint.
    tau_d : list of pptnc_proof.input.expressions.TimeExpression or None
        One expression per joint, or None for no disturbance.
    exact : bool, optional
        False: evaluate the parsed trees and their own derivatives instead of
        sympy's (no sympy import; see :meth:`from_scenario`).

    Attributes
    ----------
    q_d_expressions, dq_d_expressions, ddq_d_expressions : tuple of sympy.Expr
        The reference and its derivatives (parsed trees with ``exact=False``).
    tau_d_expressions : tuple of sympy.Expr or None
    notes : tuple of str
        The keys whose derivatives dropped an impulse, with :data:`~pptnc_proof.input.expressions.PIECEWISE_NOTE`.
    """

    def __init__(self, q_d, tau_d=None, exact=True):
        from pptnc_proof.input.expressions import PIECEWISE_NOTE

        self.n = len(q_d)
        self.exact = bool(exact)
        if not self.exact:
            self._init_fast(q_d, tau_d)
            return
        self.q_d_expressions = tuple(e.to_sympy() for e in q_d)
        notes = set()
        first, second = [], []
        for parsed, expression in zip(q_d, self.q_d_expressions):
            d1, dropped1 = _derivative(expression, 1)
            d2, dropped2 = _derivative(expression, 2)
            first.append(d1)
            second.append(d2)
            if dropped1 or dropped2 or parsed.derivative().notes:
                notes.add(f"{parsed.where} = {parsed.text!r}: {PIECEWISE_NOTE}")
        self.dq_d_expressions, self.ddq_d_expressions = tuple(first), tuple(second)
        self.tau_d_expressions = None if tau_d is None else tuple(e.to_sympy() for e in tau_d)
        self.notes = tuple(sorted(notes))
        self._all = _lambdify_rows(self.q_d_expressions + self.dq_d_expressions + self.ddq_d_expressions)
        self._tau_d = None if tau_d is None else _lambdify_rows(self.tau_d_expressions)

    def _init_fast(self, q_d, tau_d):
        """The tree-evaluated form (``exact=False``): derivatives on the parsed trees, no sympy."""
        self.q_d_expressions = tuple(q_d)
        self.dq_d_expressions = tuple(e.derivative() for e in q_d)
        self.ddq_d_expressions = tuple(e.derivative() for e in self.dq_d_expressions)
        self.tau_d_expressions = None if tau_d is None else tuple(tau_d)
        self.notes = tuple(sorted({f"{e.where} = {e.text!r}: {note}" for e in self.ddq_d_expressions
                                   for note in e.notes}))
        self._all = _tree_rows(self.q_d_expressions + self.dq_d_expressions + self.ddq_d_expressions)
        self._tau_d = None if tau_d is None else _tree_rows(self.tau_d_expressions)

    @classmethod
    def from_scenario(cls, scenario, n=None, exact=True):
        """Build the reference of a scenario (the paper's default when ``[reference]`` is absent).

        Parameters
        ----------
        scenario : pptnc_proof.input.params.Scenario
        n : int, optional
            Number of joints; default ``scenario.n_joints``.
        exact : bool, optional
            True (default, what the simulator uses): sympy's exact
            derivatives, lambdified. False: the parsed trees' own derivatives
            and evaluation, without importing sympy (the checker's path; the
            two agree to 1e-12, see the tests).

        Returns
        -------
        Reference

        Raises
        ------
        InputError
            Unknown joint count, or no ``[reference]`` for an arm without a paper default.
        """
        n = scenario.n_joints if n is None else int(n)
        if n is None:
            raise InputError("cannot tell the number of joints: give [arm] tau_max or [initial] q",
                             code="missing-key")
        texts = scenario.reference.q_d
        if not texts:
            model = scenario.arm.model if scenario.arm is not None else None
            if model not in PAPER_REFERENCES:
                raise InputError("[reference] q_d is required for this arm (the paper's defaults cover "
                                 "only the two- and nine-joint models)", code="missing-key")
            texts = (PAPER_REFERENCES[model],)
        q_d = reference_expressions(texts, n, "[reference] q_d")
        tau_d = None
        if scenario.disturbance.tau_d:
            tau_d = reference_expressions(scenario.disturbance.tau_d, n, "[disturbance] tau_d")
        return cls(q_d, tau_d, exact=exact)

    def sample(self, t):
        """``(q_d, q̇_d, q̈_d)`` at time(s) ``t``.

        Parameters
        ----------
        t : float or array_like
            A time, or a 1-D grid of ``T`` times.

        Returns
        -------
        ReferenceSample
            Arrays ``(n,)`` for a scalar ``t``, ``(T, n)`` for a grid.
        """
        rows = np.moveaxis(self._all(t), 0, -1)
        n = self.n
        return ReferenceSample(q_d=np.ascontiguousarray(rows[..., :n]),
                               dq_d=np.ascontiguousarray(rows[..., n:2 * n]),
                               ddq_d=np.ascontiguousarray(rows[..., 2 * n:]))

    def disturbance(self, t):
        """External torque ``τ_d(t)`` (zeros when the scenario has none).

        Parameters
        ----------
        t : float or array_like
            A time, or a 1-D grid of ``T`` times.

        Returns
        -------
        numpy.ndarray
            ``(n,)`` or ``(T, n)``.
        """
        times = np.asarray(t, dtype=float)
        if self._tau_d is None:
            return np.zeros(times.shape + (self.n,))
        return np.ascontiguousarray(np.moveaxis(self._tau_d(times), 0, -1))
