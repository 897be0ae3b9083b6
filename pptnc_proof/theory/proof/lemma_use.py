"""Steps as instances of verified lemmas: the substitution stated, the match checked symbolically.

A step ``L ≤ R`` is an instance of a lemma ``λ_L ≤ λ_R`` (proved in
:mod:`lemmas`) under a substitution σ and a multiplier ``m ≥ 0`` when::

    (R − L) − m·(λ_R − λ_L)[σ]  ≥ 0                                   (*)

because then ``R − L ≥ m·(λ_R − λ_L)[σ] ≥ 0``. (*) is checked as an identity
(the residual is 0 — the step *is* the lemma, scaled) or, failing that, by the
solver (the residual is a nonnegative slack such as ``|ϑ| − ϑ``); the
multiplier's sign and the lemma's hypotheses at the substitution are checked
the same way. The lemma counts as verified when every one of its
non-sampled obligations of ``verify()`` holds.

Every constant of a lemma used here is read from the lemma object: Lemma 3's
κ from its hypothesis ``κ = 0.2785``, Bound B1's constant from its
statement at ``p = 3/4``, Lemma 4's ``n^{1−p}``, Lemma 5's weights from its
conclusion at ``ι = (3, 1, ρ^{4/3})``, B2's and B3's right-hand sides.
"""

from dataclasses import dataclass, field
from functools import lru_cache

import sympy as sp

__all__ = ["LemmaUse", "lemma_status", "kappa", "lemma_relation"]


@lru_cache(maxsize=None)
def lemma_status(key):
    """Whether a lemma's non-sampled obligations all hold, and their ids.

    Parameters
    ----------
    key : str
        An attribute of :mod:`lemmas` (``"LEMMA3"``, ``"POWER_BOUND"``, …).

    Returns
    -------
    tuple
        ``(ok, name, ids)``.
    """
    import lemmas

    lemma = getattr(lemmas, key)
    obligations = [ob for ob in lemma.verify(samples=1, seed=0) if ob.method != "sampled"]
    return all(ob.ok for ob in obligations), lemma.name, tuple(ob.id for ob in obligations)


def kappa():
    """Lemma 3's constant κ, read from the lemma's hypothesis ``κ = 0.2785``.

    Returns
    -------
    sympy.Rational
    """
    from lemmas import LEMMA3

    k = LEMMA3.statement.parameters["kappa"]
    for hyp in LEMMA3.hypotheses:
        if isinstance(hyp, sp.Equality) and hyp.lhs == k:
            return sp.Rational(hyp.rhs)
    raise LookupError("Lemma 3 states no value of kappa")


def lemma_relation(key, **values):
    """A lemma's conclusion as ``(λ_L, λ_R)`` of ``λ_L ≤ λ_R`` at some of its parameters.

    Parameters
    ----------
    key : str
        ``"LEMMA3"`` (the upper bound ``−ϑ tanh(ϑ/ς) ≤ κς − |ϑ|``), ``"LEMMA4"``
        (needs ``n`` and ``p``; the ``ξ_k`` are returned as ``xi1..xin``),
        ``"LEMMA5"``, ``"POWER_BOUND"``, ``"SIGMA_HAT_BOUND"``, ``"CUBIC_SPLIT_BOUND"``.
    **values
        Values of the lemma's own parameters (by their keyword names).

    Returns
    -------
    tuple of sympy.Expr
        ``(λ_L, λ_R)`` in the lemma's own symbols (``statement.parameters``).
    """
    import lemmas

    lemma = getattr(lemmas, key)
    st = lemma.statement
    subs = {st.parameters[name]: sp.sympify(v) for name, v in values.items() if name in st.parameters}
    if key == "LEMMA3":
        upper = st.conclusion.args[1]  # |ϑ| − ϑ tanh(ϑ/ς) ≤ κς
        theta = st.parameters["theta"]
        lhs = (upper.lhs - sp.Abs(theta)).xreplace(subs)
        rhs = (upper.rhs - sp.Abs(theta)).xreplace(subs)
        return lhs, rhs
    concl = st.conclusion.xreplace(subs)
    if key == "LEMMA4":
        concl = concl.doit()
        xi = sorted(concl.atoms(sp.Indexed), key=lambda e: int(e.indices[0]))
        concl = concl.xreplace({x: sp.Symbol(f"xi{int(x.indices[0])}", nonnegative=True) for x in xi})
    if isinstance(concl, (sp.GreaterThan, sp.StrictGreaterThan)):
        return concl.rhs, concl.lhs
    return concl.lhs, concl.rhs


@dataclass(frozen=True)
class LemmaUse:
    """A step as an instance of a lemma (see the module docstring).

    Attributes
    ----------
    key : str
        The lemma object's name in :mod:`lemmas`.
    values : dict
        Values of the lemma's parameters (``{"n": 3, "p": 3/4}``).
    substitution : dict
        The lemma's symbols (by name) → expressions of the step.
    multiplier : sympy.Expr
        ``m ≥ 0``.
    hypotheses : tuple of sympy relations
        The lemma's hypotheses at the substitution (checked).
    text : str
        The substitution in words, e.g. ``"Lemma 3 at ϑ = e1 ξ̄1, ς = l1, scaled by 1"``.
    """

    key: str
    values: dict = field(default_factory=dict)
    substitution: dict = field(default_factory=dict)
    multiplier: object = sp.Integer(1)
    hypotheses: tuple = ()
    text: str = ""

    def instance(self):
        """``(m·λ_L[σ], m·λ_R[σ])``: the lemma scaled and substituted.

        Returns
        -------
        tuple of sympy.Expr
        """
        lhs, rhs = lemma_relation(self.key, **self.values)
        names = {str(x): x for x in (lhs.free_symbols | rhs.free_symbols)}
        mapping = {names[name]: sp.sympify(expr) for name, expr in self.substitution.items() if name in names}
        return self.multiplier * lhs.xreplace(mapping), self.multiplier * rhs.xreplace(mapping)

    def residual(self, L, R):
        """``(R − L) − m·(λ_R − λ_L)[σ]``, which must be ≥ 0 for the step to be the lemma's instance.

        Parameters
        ----------
        L, R : sympy.Expr
            The step's two sides.

        Returns
        -------
        sympy.Expr
        """
        lam_l, lam_r = self.instance()
        return (R - L) - (lam_r - lam_l)
