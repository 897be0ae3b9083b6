"""Proof obligations and their verdicts: what was claimed, how it was discharged, with what evidence.

A verdict is one of:

``proved``
    for every state (and, in the general mode, every parameter satisfying
    Theorem 1's hypotheses), given the stated hypotheses and assumptions;
``refuted``
    a counterexample was found *and replayed* (exact arithmetic and floating
    point) on the original expressions;
``unknown``
    the solver timed out or gave up, or its model could not be confirmed —
    never reported as proved;
``assumed``
    a modelling assumption no algebra can prove; listed with where the
    audit measures it.

A method is one of ``identity`` (sympy reduces lhs − rhs to 0), ``lemma``
(an instance of a verified lemma, the substitution stated and checked),
``smt`` (z3 after an exact polynomial encoding), ``chain`` (the composition
of proved steps, checked symbolically), ``assumed``.
"""

from dataclasses import dataclass, field

from pptnc_proof.evidence import Method, Verdict, combine

__all__ = ["VERDICTS", "METHODS", "Obligation", "combine_verdicts"]

#: The four verdicts, weakest claim last.
VERDICTS = (Verdict.PROVED, Verdict.REFUTED, Verdict.UNKNOWN, Verdict.ASSUMED)

#: How an obligation is discharged.
METHODS = (Method.IDENTITY, Method.LEMMA, Method.SMT, Method.CHAIN, Method.ASSUMED)


@dataclass
class Obligation:
    """One checked claim of the proof.

    Attributes
    ----------
    id : str
        Stable identifier, e.g. ``"step.43"``, ``"gap.e1*eta"``.
    equation : str
        The paper's equation label, e.g. ``"(43)"``.
    statement : str
        Plain-text ``hypotheses ⇒ lhs ≤ rhs``.
    latex : str
        The inequality in LaTeX.
    method : str
        One of :data:`METHODS`.
    verdict : str
        One of :data:`VERDICTS`.
    kind : str
        ``"step"``, ``"identity"``, ``"chain"``, ``"gap"``, ``"repair"``,
        ``"assumed"``, ``"conclusion"``.
    counterexample : dict or None
        The replayed state (values as exact rationals in text) and margins.
    assumptions : list of str
        Hypotheses and assumptions the verdict depends on.
    solver : str or None
        ``"z3 X.Y"`` for smt (and lemma sub-checks), else None.
    seconds : float
    detail : str
        What was shown, in one or two sentences.
    cross_check : dict or None
        cvc5's verdict on the same query (``--cross-check``).
    joints : list of int
        The joints (1-based) whose gains were used; empty in the general mode.
    audit_step : str or None
        The label of the audit's pointwise check of the same inequality.
    """

    id: str
    equation: str
    statement: str
    latex: str
    method: str
    verdict: str
    kind: str = "step"
    counterexample: dict | None = None
    assumptions: list = field(default_factory=list)
    solver: str | None = None
    seconds: float = 0.0
    detail: str = ""
    cross_check: dict | None = None
    joints: list = field(default_factory=list)
    audit_step: str | None = None

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"unknown verdict {self.verdict!r}")
        if self.method not in METHODS:
            raise ValueError(f"unknown method {self.method!r}")
        self.verdict, self.method = Verdict(self.verdict), Method(self.method)

    @property
    def proved(self):
        """True only for the verdict ``proved``."""
        return self.verdict == "proved"

    def as_dict(self):
        """The JSON object of the obligation.

        Returns
        -------
        dict
            ``{id, equation, statement, latex, method, verdict, kind, counterexample,
            assumptions, solver, seconds, detail, cross_check, joints, audit_step}``.
        """
        return {"id": self.id, "equation": self.equation, "statement": self.statement, "latex": self.latex,
                "method": self.method, "verdict": self.verdict, "kind": self.kind,
                "counterexample": self.counterexample, "assumptions": list(self.assumptions),
                "solver": self.solver, "seconds": round(float(self.seconds), 4), "detail": self.detail,
                "cross_check": self.cross_check, "joints": list(self.joints), "audit_step": self.audit_step}


def combine_verdicts(verdicts):
    """The verdict of a conjunction: refuted if any part is, else unknown if any is, else proved.

    Parameters
    ----------
    verdicts : iterable of str

    Returns
    -------
    str
    """
    verdicts = [Verdict(v) for v in verdicts]
    return Verdict.PROVED if not verdicts else combine(verdicts)
