"""Common vocabulary of the lemma modules: obligations and the lemma base class.

A lemma of Sai, Xu & Zhang (2023), Sect. 2.1, is represented by an object
that carries its statement as sympy relations (``hypotheses``,
``conclusion``, ``derived`` quantities) and a :meth:`Lemma.verify` method that
discharges a tuple of :class:`Obligation` results. Each obligation names its
method honestly:

``symbolic``
    an identity or inequality established by sympy (an identity checked with
    ``simplify(lhs - rhs) == 0``, an explicit sum-of-squares factorisation,
    a sign argument whose every step sympy confirms);
``certified``
    a computer-assisted proof for specific numbers with ball arithmetic
    (python-flint / arb); the precision is stated in the detail;
``smt``
    z3 proves the statement (its polynomial encoding, at the instance the
    proof uses) for every real assignment: the negation is unsat
    (:mod:`lemmas.smt`);
``sampled``
    a seeded random counterexample search. It is *never* a proof: its detail
    reads "no counterexample in N samples". Each sampled search is paired with
    a *teeth* check, a search on a deliberately weakened statement that must
    find a violation, which shows the search is able to fail.

sympy is imported lazily, so that importing :mod:`lemmas` stays cheap.
"""

from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import cached_property
from typing import Callable, Literal

__all__ = [
    "METHODS",
    "EXTRA_OBLIGATIONS",
    "Obligation",
    "Statement",
    "Lemma",
    "run_obligation",
    "no_counterexample",
    "teeth_detail",
    "arb_precision",
]

#: The admissible obligation methods.
METHODS = ("symbolic", "certified", "smt", "sampled")

#: Functions ``lemma -> list of Obligation`` run by :meth:`Lemma.verify` after a lemma's own
#: obligations (:mod:`lemmas.smt` registers its z3 checks here when the package is imported).
EXTRA_OBLIGATIONS = []


@dataclass(frozen=True)
class Obligation:
    """The result of one proof obligation.

    Parameters
    ----------
    id : str
        Stable identifier, e.g. ``"lemma1.symbolic.beta_substitution"``.
    method : {"symbolic", "certified", "smt", "sampled"}
        How the obligation was discharged.
    ok : bool
        Whether it holds.
    detail : str
        One or two plain sentences on what was shown (or the counterexample).
    """

    id: str
    method: Literal["symbolic", "certified", "smt", "sampled"]
    ok: bool
    detail: str

    def __post_init__(self):
        if self.method not in METHODS:
            raise ValueError(f"unknown obligation method {self.method!r}")

    def as_dict(self):
        """Return the JSON-ready form ``{"id", "method", "ok", "detail"}``.

        Returns
        -------
        dict
            The four fields, with ``ok`` a plain ``bool``.
        """
        return {"id": self.id, "method": self.method, "ok": bool(self.ok),
                "detail": self.detail}


@dataclass(frozen=True)
class Statement:
    """A lemma's statement in sympy form.

    Parameters
    ----------
    hypotheses : tuple of sympy relations
        The conditions on the constants and variables.
    conclusion : sympy relation
        What the lemma asserts.
    derived : dict of str to sympy expression
        Named derived quantities (e.g. ``m_p``, ``gamma``).
    parameters : dict of str to sympy Symbol
        Keyword name (as accepted by :meth:`Lemma.evaluate`) to symbol.
    """

    hypotheses: tuple
    conclusion: object
    derived: dict = field(default_factory=dict)
    parameters: dict = field(default_factory=dict)


def run_obligation(ob_id, method, check: Callable[[], tuple]):
    """Run one obligation check and wrap the outcome.

    Parameters
    ----------
    ob_id : str
        Obligation identifier.
    method : {"symbolic", "certified", "sampled"}
        Method of the check.
    check : callable
        Returns ``(ok, detail)``. An exception inside it is reported as a
        failed obligation (never silently as a pass).

    Returns
    -------
    Obligation
        The result.
    """
    try:
        ok, detail = check()
    except Exception as error:  # a crashing check is a failed obligation
        ok, detail = False, f"check raised {type(error).__name__}: {error}"
    return Obligation(ob_id, method, bool(ok), str(detail))


def no_counterexample(n_samples, what):
    """Detail text of a successful sampled search (never worded as a proof).

    Parameters
    ----------
    n_samples : int
        Number of samples drawn.
    what : str
        The statement searched.

    Returns
    -------
    str
        ``"no counterexample in N samples: <what>"``.
    """
    return f"no counterexample in {n_samples} samples: {what}"


def teeth_detail(found, n_samples, what, witness):
    """Detail text of a teeth check (a search that must find a violation).

    Parameters
    ----------
    found : bool
        Whether a violation of the weakened statement was found.
    n_samples : int
        Number of samples drawn.
    what : str
        The weakened statement.
    witness : str
        Description of the violating sample (empty if none).

    Returns
    -------
    str
        The detail text.
    """
    if found:
        return (f"teeth: the search found a violation of the weakened statement "
                f"({what}) at {witness}, as it must")
    return (f"teeth FAILED: no violation of the weakened statement ({what}) "
            f"in {n_samples} samples; the search cannot detect errors")


class Lemma:
    """Base class of the lemma objects.

    Subclasses set the class attributes ``name``, ``source`` and ``summary``
    and implement :meth:`_statement` (building the sympy form, importing
    sympy inside) and :meth:`_obligations`.

    Attributes
    ----------
    name : str
        Display name, e.g. ``"Lemma 1"``.
    source : str
        Where the lemma comes from, e.g. ``"Aldana-López et al. 2019, ref. [29]"``.
    summary : str
        One-paragraph plain-text explanation returned by :meth:`explain`.
    """

    name = ""
    source = ""
    summary = ""

    # -- statement -----------------------------------------------------------
    def _statement(self):  # pragma: no cover - abstract
        raise NotImplementedError

    @cached_property
    def statement(self):
        """The :class:`Statement` (built on first use; imports sympy)."""
        return self._statement()

    @property
    def hypotheses(self):
        """Tuple of sympy relations: the lemma's hypotheses."""
        return self.statement.hypotheses

    @property
    def conclusion(self):
        """Sympy relation: the lemma's conclusion."""
        return self.statement.conclusion

    @property
    def derived(self):
        """Dict name -> sympy expression of the derived quantities."""
        return self.statement.derived

    def latex(self):
        """Render hypotheses, conclusion and derived quantities in LaTeX.

        Returns
        -------
        str
            A small LaTeX block (one line per item).
        """
        import sympy

        lines = [f"% {self.name} ({self.source})"]
        hyps = r",\quad ".join(sympy.latex(h) for h in self.hypotheses)
        lines.append(r"\text{If } " + hyps + r":")
        lines.append(r"\quad " + sympy.latex(self.conclusion))
        for key, expr in self.derived.items():
            label = key.replace("_", "\\_")
            lines.append(r"\quad \mathrm{" + label + "} = " + sympy.latex(expr))
        return "\n".join(lines)

    def evaluate(self, **values):
        """Evaluate the derived quantities numerically.

        Parameters
        ----------
        **values : float
            Values of the parameters, by the keyword names of
            ``statement.parameters`` (e.g. ``alpha_bar=0.1``).

        Returns
        -------
        dict of str to float
            Each derived quantity evaluated at ``values``.
        """
        params = self.statement.parameters
        unknown = set(values) - set(params)
        if unknown:
            raise KeyError(f"unknown parameter(s) {sorted(unknown)} for {self.name}; "
                           f"expected {sorted(params)}")
        subs = {params[key]: val for key, val in values.items()}
        return {key: float(expr.subs(subs).evalf(30)) for key, expr in self.derived.items()}

    def explain(self):
        """A short plain-text explanation of the lemma and its role.

        Returns
        -------
        str
            ``"<name> (<source>): <summary>"``.
        """
        return f"{self.name} ({self.source}): {self.summary}"

    # -- verification ----------------------------------------------------------
    def _obligations(self, samples, seed):  # pragma: no cover - abstract
        raise NotImplementedError

    def verify(self, samples=200, seed=0):
        """Discharge every proof obligation of the lemma.

        Parameters
        ----------
        samples : int, optional
            Number of random samples of each sampled search.
        seed : int, optional
            Seed of the numpy random generator of the sampled searches.

        Returns
        -------
        tuple of Obligation
            The results, symbolic first, then certified, then sampled, then the
            z3 checks of :mod:`lemmas.smt` (for the lemmas with a polynomial statement).
        """
        extra = tuple(ob for hook in EXTRA_OBLIGATIONS for ob in hook(self))
        return tuple(self._obligations(int(samples), int(seed))) + extra

    def __repr__(self):
        return f"<{type(self).__name__} {self.name!r}>"


@contextmanager
def arb_precision(prec):
    """Run a block at ``prec`` bits of arb working precision, then restore the old one.

    Parameters
    ----------
    prec : int
        Working precision of ``flint.ctx`` in bits inside the block.

    Yields
    ------
    None
        The precision is restored however the block ends (return or exception).
    """
    from flint import ctx

    old = ctx.prec
    ctx.prec = prec
    try:
        yield
    finally:
        ctx.prec = old
