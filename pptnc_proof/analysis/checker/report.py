"""The checker's vocabulary: findings, the four verdict levels, the report and its words.

A verdict of ``pptnc check`` is a *ladder* of separately reported levels, each
naming the kind of evidence behind it (the project's rule: a weaker kind of
evidence never wears the name of a stronger one):

==============  ===========================================  ==================================
level           statuses                                     evidence
==============  ===========================================  ==================================
hypotheses      ``hold`` | ``violated``                      Theorem 1's conditions as stated,
                                                             evaluated exactly on the numbers
coverage        ``covered`` | ``covered by Theorem 1′`` |   whether the proof's argument
                ``not covered``                              (Theorem 1's, or Theorem 1′'s)
                                                             applies to this plant (sampled
                                                             witnesses of its gaps)
practical       ``hold`` | ``violated`` | ``not run``        the sampled loops at the control
                                                             period, torque sufficiency along
                                                             the reference, armature (sampled)
empirical       ``no counterexample`` | ``counterexample``   falsification by simulation of a
                | ``not simulated`` | ``not run``            named discretization (never a
                                                             proof)
==============  ===========================================  ==================================

Exit code 0 only when every level that ran holds. ``coverage`` is a statement
about the *proof*, not about the design: ``not covered`` does not fail the
exit code (``pptnc check --strict`` makes it), but it removes the word
"guaranteed" from everything the check prints.
"""

import math
from dataclasses import dataclass, field

from pptnc_proof.evidence import Method, finding_verdict, level_verdict

__all__ = [
    "LEVELS",
    "LEVEL_METHODS",
    "Finding",
    "Level",
    "CheckReport",
    "json_safe",
    "number_text",
    "clean_text",
    "ladder_summary",
]

#: The verdict levels, in order.
LEVELS = ("hypotheses", "coverage", "practical", "empirical")

#: The kind of evidence behind each level (:class:`pptnc_proof.evidence.Method`): coverage and the practical
#: checks at sampled points, the empirical level by simulating one named system. The hypotheses are Theorem 1's
#: conditions evaluated on the file's own numbers (complete for those numbers, a statement about no state):
#: no method of evidence about states, None.
LEVEL_METHODS = {"hypotheses": None, "coverage": Method.SAMPLED, "practical": Method.SAMPLED,
                 "empirical": Method.SIMULATED}


def number_text(value, spec=".4g"):
    """A number for a message: never ``inf`` or ``nan``.

    Parameters
    ----------
    value : float
    spec : str, optional
        Format specification for finite values.

    Returns
    -------
    str
        ``format(value, spec)``; ``"unbounded"`` / ``"-unbounded"`` for ±inf,
        ``"undefined"`` for NaN.
    """
    value = float(value)
    if math.isnan(value):
        return "undefined"
    if math.isinf(value):
        return "unbounded" if value > 0 else "-unbounded"
    return format(value, spec)


_NON_FINITE = None


def clean_text(text):
    """A message with any stray ``inf``/``nan`` token replaced by words (a safety net behind :func:`number_text`).

    Parameters
    ----------
    text : str

    Returns
    -------
    str
        ``inf`` → ``unbounded``, ``-inf`` → ``-unbounded``, ``nan`` → ``undefined``
        (whole tokens only: "info", "infeasible" are untouched).
    """
    import re

    global _NON_FINITE
    if _NON_FINITE is None:
        _NON_FINITE = re.compile(r"(?<![A-Za-z_])([-+]?)(inf|nan)(?![A-Za-z_])", re.IGNORECASE)
    return _NON_FINITE.sub(lambda m: m.group(1) + ("unbounded" if m.group(2).lower() == "inf" else "undefined"),
                           str(text))


@dataclass(frozen=True)
class Finding:
    """One evaluated condition.

    Parameters
    ----------
    code : str
        Stable code (see :mod:`pptnc_proof.analysis.checker`).
    parameter : str
        The parameter(s) involved, e.g. ``"rho"`` or ``"k1, s, dt"``.
    message : str
        What is wrong (or what holds), for a control engineer.
    suggestion : str
        A concrete change that fixes it (empty for pure information).
    severity : str
        ``"violation"`` (the level fails), ``"gap"`` (coverage: the proof
        does not cover this plant), ``"warning"`` or ``"info"``.
    level : str
        One of :data:`LEVELS`.
    """

    code: str
    parameter: str
    message: str
    suggestion: str = ""
    severity: str = "violation"
    level: str = "hypotheses"

    def cleaned(self):
        """This finding with :func:`clean_text` applied to its message and suggestion.

        Returns
        -------
        Finding
        """
        from dataclasses import replace

        return replace(self, message=clean_text(self.message), suggestion=clean_text(self.suggestion))

    @property
    def verdict(self):
        """The :class:`~pptnc_proof.evidence.Verdict` the finding carries: ``fails`` for a violation,
        ``cannot-tell`` for a gap of the proof's coverage, None for a warning or information."""
        return finding_verdict(self.severity)

    def as_dict(self):
        """The finding as a JSON-ready dict.

        Returns
        -------
        dict
            ``{"code", "parameter", "message", "suggestion", "severity", "level", "verdict"}``.
        """
        return {"code": self.code, "parameter": self.parameter, "message": self.message,
                "suggestion": self.suggestion, "severity": self.severity, "level": self.level,
                "verdict": self.verdict}


@dataclass(frozen=True)
class Level:
    """One rung of the verdict ladder.

    Parameters
    ----------
    name : str
        One of :data:`LEVELS`.
    status : str
        See the module docstring (e.g. ``"hold"``, ``"not covered"``).
    ran : bool
        The level was evaluated (False: ``not run`` / ``not simulated``).
    fails : bool
        The level ran and does not hold (counts against exit 0).
    words : str
        The sentence the check prints for it ("hypotheses hold", ...).
    evidence : str
        The kind of evidence behind it, with its sample counts, step sizes
        and tolerances.
    reasons : tuple of str
        Why it fails, why the proof does not cover the plant, or why it did
        not run.
    details : dict
        Level-specific JSON (counterexamples, trajectories, system simulated).
    """

    name: str
    status: str
    ran: bool
    fails: bool
    words: str
    evidence: str = ""
    reasons: tuple = ()
    details: dict = field(default_factory=dict)

    @property
    def verdict(self):
        """The level's :class:`~pptnc_proof.evidence.Verdict` (None when it did not run); see
        :func:`pptnc_proof.evidence.level_verdict`."""
        return level_verdict(self.status) if self.ran else None

    @property
    def method(self):
        """The kind of evidence behind the level (:data:`LEVEL_METHODS`)."""
        return LEVEL_METHODS[self.name]

    def as_dict(self):
        """JSON-ready form.

        Returns
        -------
        dict
            ``{"status", "verdict", "method", "ran", "fails", "words", "evidence", "reasons", "details"}``.
        """
        return {"status": self.status, "verdict": self.verdict, "method": self.method if self.ran else None,
                "ran": self.ran, "fails": self.fails, "words": self.words,
                "evidence": self.evidence, "reasons": list(self.reasons), "details": json_safe(self.details)}


@dataclass(frozen=True)
class CheckReport:
    """Result of :func:`pptnc_proof.analysis.checker.check`.

    Parameters
    ----------
    levels : tuple of Level
        The ladder, in the order of :data:`LEVELS`.
    constants : dict
        Theorem constants and loop/arm numbers (None where not computable).
    violations : tuple of Finding
        Findings of severity ``violation`` (of any level).
    warnings : tuple of Finding
        Every other finding (gaps, warnings, information).
    settings : dict
        Tolerance, sample counts, step size, falsification budget used.
    strict : bool
        ``not covered`` counts against exit 0.
    """

    levels: tuple
    constants: dict
    violations: tuple
    warnings: tuple
    settings: dict = field(default_factory=dict)
    strict: bool = False

    def level(self, name):
        """The :class:`Level` called ``name``.

        Parameters
        ----------
        name : str

        Returns
        -------
        Level
        """
        return next(level for level in self.levels if level.name == name)

    @property
    def levels_run(self):
        """Names of the levels that ran."""
        return tuple(level.name for level in self.levels if level.ran)

    @property
    def failing_levels(self):
        """Names of the levels that ran and do not hold (coverage only with ``strict``)."""
        return tuple(level.name for level in self.levels
                     if level.fails or (self.strict and level.name == "coverage"
                                        and level.status not in ("covered", "covered by Theorem 1′")))

    @property
    def passed(self):
        """True when every level that ran holds (the exit-0 condition)."""
        return not self.failing_levels

    @property
    def exit_code(self):
        """0 when :attr:`passed`, else 1."""
        return 0 if self.passed else 1

    @property
    def summary(self):
        """The ladder in one line (see :func:`ladder_summary`)."""
        return ladder_summary(self.levels)

    def findings(self, level=None):
        """Every finding, or those of one level, in report order.

        Parameters
        ----------
        level : str, optional

        Returns
        -------
        tuple of Finding
        """
        pool = self.violations + self.warnings
        return tuple(f for f in pool if level is None or f.level == level)

    def as_dict(self):
        """The report in the JSON contract of ``pptnc check --json``.

        Returns
        -------
        dict
            ``{"passed", "exit_code", "failing_levels", "levels_run", "summary",
            "ladder": {level: Level.as_dict()}, "constants", "violations",
            "warnings", "settings"}``, non-finite numbers replaced by None.
        """
        return {"passed": self.passed, "exit_code": self.exit_code, "failing_levels": list(self.failing_levels),
                "levels_run": list(self.levels_run), "summary": self.summary,
                "ladder": {level.name: level.as_dict() for level in self.levels},
                "constants": json_safe(self.constants),
                "violations": [f.as_dict() for f in self.violations],
                "warnings": [f.as_dict() for f in self.warnings], "settings": json_safe(self.settings)}


def ladder_summary(levels):
    """One line with each level's words, and which levels ran.

    Parameters
    ----------
    levels : sequence of Level

    Returns
    -------
    str
        E.g. ``"hypotheses hold; the proof does not cover this plant (...);
        practical checks hold; no counterexample in 97 trajectories (not a
        proof) [levels run: hypotheses, coverage, practical, empirical]"``.
    """
    ran = [level.name for level in levels if level.ran]
    return "; ".join(level.words for level in levels) + f" [levels run: {', '.join(ran) or 'none'}]"


def json_safe(value):
    """Replace non-finite floats by None, tuples by lists, numpy scalars by Python numbers, recursively.

    Parameters
    ----------
    value : object

    Returns
    -------
    object
    """
    try:
        import numpy as np
    except ImportError:  # pragma: no cover - numpy is a dependency
        np = None
    if np is not None:
        if isinstance(value, np.ndarray):
            return json_safe(value.tolist())
        if isinstance(value, np.bool_):
            return bool(value)
        if isinstance(value, np.integer):
            return int(value)
        if isinstance(value, np.floating):
            value = float(value)
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value
