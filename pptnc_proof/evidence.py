"""One vocabulary for how sure a result is: the :class:`Method` behind it, its :class:`Verdict`, its :class:`System`.

Every command says *what kind of evidence* backs a result and *which system*
it is about. The words are defined here, once, each with what it establishes
and what it does not (:attr:`Method.establishes`, :attr:`Method.does_not`,
likewise for :class:`Verdict`):

* a **method** is how a claim was examined — from ``identity`` (sympy reduces
  the difference to 0) down to ``sampled`` and ``simulated`` (finitely many
  points or trajectories) and ``assumed`` (not examined at all);
* a **verdict** is what came out — ``proved`` / ``refuted`` / ``unknown``
  for claims about every state, ``holds`` / ``fails`` for a claim evaluated
  on the numbers or the samples at hand, ``not-falsified`` for a search that
  found no counterexample (never a proof), ``cannot-tell`` when the evidence
  does not decide, ``assumed`` for a hypothesis taken as given;
* a **system** is the continuous-time law (integrated until converged at a
  step ``h``) or a named implementation at a control period ``T_s`` with its
  digital scheme.

The older words of each part of the package map onto these once, here:
:func:`step_verdict` (the audit's ``holds`` / ``holds-loose`` / ``fails``),
:func:`level_verdict` (the checker's level statuses), :func:`finding_verdict`
(the checker's finding severities), :func:`lemma_evidence` (the lemma
verifier's ``method`` and ``ok``) and :func:`attribution_verdict` (the
:class:`AttributionVerdict` of a run to the law or to its implementation). The values are plain strings
(:class:`enum.StrEnum`), so they are their own JSON.
"""

import enum
from dataclasses import dataclass

__all__ = [
    "Method",
    "Verdict",
    "System",
    "PASSING",
    "combine",
    "exit_code",
    "step_verdict",
    "level_verdict",
    "finding_verdict",
    "lemma_evidence",
    "AttributionVerdict",
    "attribution_verdict",
]


class Method(enum.StrEnum):
    """How a claim was examined, strongest first.

    Examples
    --------
    >>> Method("smt") is Method.SMT
    True
    >>> Method.SAMPLED.for_all_states
    False
    """

    IDENTITY = "identity"
    LEMMA = "lemma"
    SYMBOLIC = "symbolic"
    SMT = "smt"
    CERTIFIED = "certified"
    CHAIN = "chain"
    SAMPLED = "sampled"
    SIMULATED = "simulated"
    ASSUMED = "assumed"

    @property
    def establishes(self):
        """One sentence: what a positive result by this method establishes."""
        return _METHOD_TEXT[self][0]

    @property
    def does_not(self):
        """One sentence: what a positive result by this method does not establish."""
        return _METHOD_TEXT[self][1]

    @property
    def for_all_states(self):
        """True when a positive result covers every state (not only the points examined)."""
        return self in (Method.IDENTITY, Method.LEMMA, Method.SYMBOLIC, Method.SMT, Method.CERTIFIED, Method.CHAIN)


_METHOD_TEXT = {
    Method.IDENTITY: ("sympy reduces the difference of the two sides to 0, so the equality holds for every value of "
                      "its symbols.",
                      "It says nothing about the modelling assumptions the expressions encode."),
    Method.LEMMA: ("the inequality is an instance of a verified lemma, with the substitution stated and checked.",
                   "It is only as strong as the lemma's own verification and its hypotheses at the instance."),
    Method.SYMBOLIC: ("an exact symbolic computation (sympy, exact rationals) shows the claim for every value of its "
                      "symbols.",
                      "It does not cover what the symbols leave out (floating point, the plant beyond the model)."),
    Method.SMT: ("an SMT solver (z3, cvc5 as a cross-check) finds no counterexample to an exact polynomial encoding, "
                 "so the claim holds for every state satisfying the hypotheses.",
                 "A solver that gives up (timeout, its own unknown) establishes nothing: the verdict is unknown."),
    Method.CERTIFIED: ("rigorous numerics (interval or arb enclosures, an SOS certificate) bound the claim on the "
                       "stated parameters or box.",
                       "It covers only the parameters and box it was run on, not every parameter."),
    Method.CHAIN: ("the claim is the composition of steps each proved, and the composition is checked symbolically.",
                   "It inherits every assumption of its steps."),
    Method.SAMPLED: ("the claim was evaluated at finitely many points (poses, states, samples of trajectories); a "
                     "failure is a counterexample.",
                     "A pass at the samples is not a proof: points between or beyond them were not examined."),
    Method.SIMULATED: ("the claim was observed along simulated trajectories of one named system (the law at a "
                       "converged step, or an implementation at its control period and scheme).",
                       "It covers only those initial states, that horizon and that system; never a proof."),
    Method.ASSUMED: ("the claim is a hypothesis taken as given, listed with where it is measured.",
                     "Nothing: an assumption is never reported as proved."),
}


class Verdict(enum.StrEnum):
    """What came out of examining a claim.

    Examples
    --------
    >>> Verdict("not-falsified").passing
    True
    >>> Verdict.UNKNOWN.passing
    False
    """

    PROVED = "proved"
    REFUTED = "refuted"
    UNKNOWN = "unknown"
    HOLDS = "holds"
    FAILS = "fails"
    NOT_FALSIFIED = "not-falsified"
    CANNOT_TELL = "cannot-tell"
    ASSUMED = "assumed"

    @property
    def establishes(self):
        """One sentence: what this verdict establishes."""
        return _VERDICT_TEXT[self][0]

    @property
    def does_not(self):
        """One sentence: what this verdict does not establish."""
        return _VERDICT_TEXT[self][1]

    @property
    def passing(self):
        """True for the verdicts that let a command exit 0 (see :data:`PASSING`)."""
        return self in PASSING

    @property
    def negative(self):
        """True for the verdicts that found the claim false (``refuted``, ``fails``)."""
        return self in (Verdict.REFUTED, Verdict.FAILS)


_VERDICT_TEXT = {
    Verdict.PROVED: ("the claim holds for every state (and, where stated, every admissible parameter), under the "
                     "hypotheses and assumptions listed with it.",
                     "It is a statement about the mathematics of the reconstructed law, not about a simulation or "
                     "an implementation."),
    Verdict.REFUTED: ("a counterexample was found and replayed (exact arithmetic and floating point) on the original "
                      "expressions.",
                      "It does not say how likely the counterexample is on a real trajectory."),
    Verdict.UNKNOWN: ("the examination did not decide: the solver timed out or gave up, or its model could not be "
                      "confirmed.",
                      "Neither that the claim holds nor that it fails; never counted as proved."),
    Verdict.HOLDS: ("the claim is true on the numbers or the samples it was evaluated on, within the stated "
                    "tolerance.",
                    "Unless the method covers every state, nothing about points that were not evaluated."),
    Verdict.FAILS: ("the claim is false on at least one of the numbers or samples it was evaluated on (beyond the "
                    "stated tolerance).",
                    "It does not say whether the failure matters outside the evaluated points."),
    Verdict.NOT_FALSIFIED: ("a search for counterexamples (simulations, sampled starts) found none within its "
                            "budget.",
                            "It is not a proof: a counterexample may lie outside the budget."),
    Verdict.CANNOT_TELL: ("the evidence at hand does not decide (a run too short, a reference not converged, a "
                          "proof that does not cover this plant).",
                          "Neither a pass nor a failure."),
    Verdict.ASSUMED: ("the claim is a hypothesis taken as given.",
                      "Nothing about whether it is true: it is listed with where it is measured."),
}

#: The verdicts under which a command may exit 0 (``unknown`` and ``cannot-tell`` do not).
PASSING = frozenset({Verdict.PROVED, Verdict.HOLDS, Verdict.NOT_FALSIFIED, Verdict.ASSUMED})


def combine(verdicts):
    """The verdict of a conjunction of claims.

    Refuted if any part is refuted; else fails if any fails; else unknown if
    any is unknown; else cannot-tell if any is; else the weakest positive
    verdict present (not-falsified < holds < proved); assumed only when every
    part is assumed. An empty conjunction is ``unknown`` (nothing was shown).

    Parameters
    ----------
    verdicts : iterable of str or Verdict

    Returns
    -------
    Verdict

    Examples
    --------
    >>> str(combine(["proved", "unknown", "proved"]))
    'unknown'
    >>> str(combine(["proved", "assumed"]))
    'proved'
    >>> str(combine(["holds", "refuted"]))
    'refuted'
    """
    present = {Verdict(v) for v in verdicts}
    if not present:
        return Verdict.UNKNOWN
    for worst in (Verdict.REFUTED, Verdict.FAILS, Verdict.UNKNOWN, Verdict.CANNOT_TELL, Verdict.NOT_FALSIFIED,
                  Verdict.HOLDS, Verdict.PROVED):
        if worst in present:
            return worst
    return Verdict.ASSUMED


def exit_code(verdicts):
    """0 when every verdict is passing (:data:`PASSING`), else 1 (an ``unknown`` is never a pass).

    Parameters
    ----------
    verdicts : iterable of str or Verdict

    Returns
    -------
    int

    Examples
    --------
    >>> exit_code(["proved", "assumed"]), exit_code(["proved", "unknown"])
    (0, 1)
    """
    return 0 if all(Verdict(v).passing for v in verdicts) else 1


#: The audit's pointwise statuses.
_STEP = {"holds": Verdict.HOLDS, "holds-loose": Verdict.HOLDS, "fails": Verdict.FAILS}
#: The checker's level statuses (``not run`` / ``not simulated``: no verdict).
_LEVEL = {"hold": Verdict.HOLDS, "violated": Verdict.FAILS, "covered": Verdict.HOLDS,
          "not covered": Verdict.CANNOT_TELL, "no counterexample": Verdict.NOT_FALSIFIED,
          "counterexample": Verdict.FAILS, "not run": None, "not simulated": None}
#: The checker's finding severities (``warning`` / ``info``: no verdict).
_SEVERITY = {"violation": Verdict.FAILS, "gap": Verdict.CANNOT_TELL, "warning": None, "info": None}


def _lookup(table, word, what):
    """``table[word]``, or a ValueError naming the vocabulary."""
    try:
        return table[word]
    except KeyError:
        raise ValueError(f"unknown {what} {word!r} (one of {', '.join(map(repr, table))})") from None


def step_verdict(status):
    """The verdict of one of the audit's pointwise checks.

    Parameters
    ----------
    status : {"holds", "holds-loose", "fails"}
        ``holds-loose`` (the constant is more than the loose factor times what
        the data needs) still holds at the samples: :data:`Verdict.HOLDS`.

    Returns
    -------
    Verdict

    Examples
    --------
    >>> str(step_verdict("holds-loose"))
    'holds'
    """
    return _lookup(_STEP, status, "audit step status")


def level_verdict(status):
    """The verdict of one level of the checker's ladder (None when the level did not run).

    Parameters
    ----------
    status : str
        ``hold``, ``violated``, ``covered``, ``not covered``, ``no counterexample``,
        ``counterexample``, ``not run`` or ``not simulated``.

    Returns
    -------
    Verdict or None
        ``not covered`` is ``cannot-tell`` (the proof's argument does not
        reach this plant: neither a pass nor a failure of the design);
        ``no counterexample`` is ``not-falsified``.

    Examples
    --------
    >>> str(level_verdict("no counterexample"))
    'not-falsified'
    >>> level_verdict("not run") is None
    True
    """
    return _lookup(_LEVEL, status, "checker level status")


def finding_verdict(severity):
    """The verdict a checker finding carries (None for a warning or information).

    Parameters
    ----------
    severity : {"violation", "gap", "warning", "info"}

    Returns
    -------
    Verdict or None

    Examples
    --------
    >>> str(finding_verdict("gap"))
    'cannot-tell'
    """
    return _lookup(_SEVERITY, severity, "finding severity")


def lemma_evidence(method, ok):
    """The method and verdict of one obligation of the lemma verifier (``lemmas.base.Obligation``).

    Parameters
    ----------
    method : {"symbolic", "certified", "smt", "sampled"}
    ok : bool

    Returns
    -------
    tuple of (Method, Verdict)
        A symbolic, certified or smt obligation that holds is ``proved``; a
        sampled one ``holds`` (at its samples). One that does not hold is
        ``fails`` (the lemma verifier reports a failure, not a replayed
        counterexample).

    Examples
    --------
    >>> tuple(map(str, lemma_evidence("sampled", True)))
    ('sampled', 'holds')
    >>> tuple(map(str, lemma_evidence("smt", False)))
    ('smt', 'fails')
    """
    m = Method(method)
    if m not in (Method.SYMBOLIC, Method.CERTIFIED, Method.SMT, Method.SAMPLED):
        raise ValueError(f"unknown lemma obligation method {method!r}")
    if not ok:
        return m, Verdict.FAILS
    return m, (Verdict.PROVED if m.for_all_states else Verdict.HOLDS)


class AttributionVerdict(enum.StrEnum):
    """Whose outcome a run's is: the implementation's or the law's (the law's converged reference replays the start).

    The words of ``pptnc simulate --reference`` (one start), of ``pptnc audit --attribute`` and of
    :func:`pptnc_proof.analysis.fidelity.attribute` (per start). Each maps to the verdict of the claim
    *"this outcome is the law's"* (:func:`attribution_verdict`).

    Examples
    --------
    >>> str(AttributionVerdict.DISCRETIZATION), attribution_verdict("agree").value
    ('discretization', 'holds')
    """

    SETTLES = "settles"
    AGREE = "agree"
    DISCRETIZATION = "discretization"
    LAW = "law"
    IMPLEMENTATION_ONLY = "implementation settles, law does not"
    CANNOT_TELL = "cannot tell"

    @property
    def meaning(self):
        """One sentence: what the word says about the start."""
        return _ATTRIBUTION_TEXT[self]


_ATTRIBUTION_TEXT = {
    AttributionVerdict.SETTLES: "the implementation settles from this start (no failure to attribute; the law is not replayed).",
    AttributionVerdict.AGREE: "the implementation and the law's converged reference agree: both settle or both do not.",
    AttributionVerdict.DISCRETIZATION: "the implementation fails where the law's converged reference settles: the failure "
                                "belongs to the implementation (its control period and scheme), not to the law.",
    AttributionVerdict.LAW: "the law's converged reference fails too: a failure of the law itself.",
    AttributionVerdict.IMPLEMENTATION_ONLY: "the implementation settles although the law's converged reference does not.",
    AttributionVerdict.CANNOT_TELL: "the law's reference did not converge within its budget: whose outcome it is cannot be "
                             "told.",
}

#: The verdict of the claim "this outcome is the law's" for each :class:`AttributionVerdict` (None: nothing attributed).
_ATTRIBUTION = {AttributionVerdict.SETTLES: None, AttributionVerdict.AGREE: Verdict.HOLDS, AttributionVerdict.LAW: Verdict.HOLDS,
                AttributionVerdict.DISCRETIZATION: Verdict.FAILS, AttributionVerdict.IMPLEMENTATION_ONLY: Verdict.FAILS,
                AttributionVerdict.CANNOT_TELL: Verdict.CANNOT_TELL}


def attribution_verdict(word):
    """The verdict of the claim "this outcome is the law's" behind an :class:`AttributionVerdict` word.

    Parameters
    ----------
    word : str or AttributionVerdict

    Returns
    -------
    Verdict or None
        ``holds`` (``agree``, ``law``), ``fails`` (``discretization``, ``implementation settles, law does
        not``), ``cannot-tell`` (``cannot tell``); None for ``settles`` (the law was not replayed).

    Examples
    --------
    >>> str(attribution_verdict("discretization")), attribution_verdict("settles") is None
    ('fails', True)
    """
    try:
        return _ATTRIBUTION[AttributionVerdict(word)]
    except ValueError:
        raise ValueError(f"unknown attribution {word!r} (one of {', '.join(map(repr, map(str, AttributionVerdict)))})") \
            from None


def _number(value):
    """A step or period in the shortest form (``0.005``, ``2e-05``)."""
    return f"{value:g}"


@dataclass(frozen=True)
class System:
    """Which system a result is about: the continuous-time law, or an implementation at ``T_s`` with its scheme.

    Use :meth:`law` and :meth:`implementation` to build one; ``str()`` gives
    the words every output prints.

    Parameters
    ----------
    kind : {"law", "implementation"}
    step : float
        The law's integration step ``h`` (s), or the implementation's control period ``T_s`` (s).
    checked_against : float or None
        The law only: the finer step the result was checked against (None: not checked).
    not_converged : int
        The law only: how many of ``starts`` did not agree with ``checked_against``.
    starts : int
        The law only: how many starts were checked (0 when not counted).
    scheme : str or None
        The implementation only: its digital scheme (``"implicit"``, ``"eta=implicit,sigma=held"``);
        None for a controller without one (a comparator).
    controller : str or None
        The implementation only: the controller's name when it is not the PPTNC law (a comparator).

    Examples
    --------
    >>> str(System.law(2e-5, checked_against=1e-5))
    'the law (continuous, converged at h = 2e-05 s, checked against 1e-05 s)'
    >>> str(System.implementation(0.005, "implicit"))
    'the 5 ms implementation, scheme implicit'
    """

    kind: str
    step: float
    checked_against: float | None = None
    not_converged: int = 0
    starts: int = 0
    scheme: str | None = None
    controller: str | None = None

    def __post_init__(self):
        if self.kind not in ("law", "implementation"):
            raise ValueError(f"unknown system kind {self.kind!r} (one of 'law', 'implementation')")
        if not self.step > 0:
            raise ValueError(f"the system's step must be > 0, got {self.step!r}")

    @classmethod
    def law(cls, h, checked_against=None, not_converged=0, starts=0):
        """The continuous-time law integrated at step ``h`` (RK4).

        Parameters
        ----------
        h : float
        checked_against : float, optional
            The finer step the result was compared with (None: a plain RK4 run).
        not_converged : int, optional
            Starts whose result differs between ``h`` and ``checked_against``.
        starts : int, optional
            Starts compared.

        Returns
        -------
        System
        """
        return cls("law", float(h), None if checked_against is None else float(checked_against),
                   int(not_converged), int(starts))

    @classmethod
    def implementation(cls, period, scheme=None, controller=None):
        """An implementation at control period ``period`` (s) with its digital ``scheme``.

        Parameters
        ----------
        period : float
        scheme : str, optional
        controller : str, optional
            A comparator's name (then ``scheme`` is usually None).

        Returns
        -------
        System
        """
        return cls("implementation", float(period), scheme=scheme, controller=controller)

    def __str__(self):
        if self.kind == "law":
            if self.checked_against is None:
                return f"the law (continuous, RK4 at h = {_number(self.step)} s)"
            if self.not_converged:
                return (f"the law (continuous, RK4 at h = {_number(self.step)} s; {self.not_converged} of "
                        f"{self.starts} starts not converged against {_number(self.checked_against)} s)")
            return (f"the law (continuous, converged at h = {_number(self.step)} s, checked against "
                    f"{_number(self.checked_against)} s)")
        period = f"{_number(self.step * 1e3)} ms"
        if self.scheme is None:
            return f"{self.controller or 'the controller'}, digital at {period}"
        return f"the {period} implementation, scheme {self.scheme}"

    def as_dict(self):
        """The JSON object of the system.

        Returns
        -------
        dict
            ``{"kind", "step", "checked_against", "scheme", "text"}``.
        """
        return {"kind": self.kind, "step": self.step, "checked_against": self.checked_against,
                "scheme": self.scheme, "text": str(self)}
