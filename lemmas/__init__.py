"""The lemmas of Sai, Xu & Zhang 2023, Sect. 2.1, and the proof's elementary bounds.

Each lemma is an object (:class:`lemmas.base.Lemma`) with its statement in
sympy form (built lazily: importing this package does not import sympy), a
LaTeX rendering, a numeric evaluator of its derived quantities and a
``verify()`` method returning proof obligations, each marked ``symbolic``,
``certified`` (arb ball arithmetic) or ``sampled`` (a counterexample search,
never a proof).

Lemma 1 (Aldana-López et al.): the settling constant γ(ρ).
Lemma 2 (the paper's): γ̄, the case thresholds and the residual set (7).
Lemma 3 (Polycarpou): ``0 ≤ |ϑ| − ϑtanh(ϑ/ς) ≤ 0.2785ς``, sharp W(1/e).
Lemma 4 (Zuo): power-sum inequalities.
Lemma 5 (Qian & Lin): weighted Young inequality.
Bounds B1-B4: the elementary inequalities of eqs. (52)-(57).
"""

from lemmas.base import Lemma, Obligation
from lemmas.bounds import (BOUNDS, CUBIC_SPLIT_BOUND, POWER_BOUND, SIGMA_HAT_BOUND,
                           SIGMA_HAT_CUBED_BOUND)
from lemmas.lemma1 import LEMMA1
from lemmas.lemma2 import LEMMA2
from lemmas.lemma3 import LEMMA3
from lemmas.lemma4 import LEMMA4
from lemmas.lemma5 import LEMMA5
from lemmas import smt  # noqa: F401  (registers the z3 checks of the polynomial statements with verify())

__all__ = [
    "Lemma",
    "Obligation",
    "LEMMA1",
    "LEMMA2",
    "LEMMA3",
    "LEMMA4",
    "LEMMA5",
    "LEMMAS",
    "POWER_BOUND",
    "SIGMA_HAT_BOUND",
    "CUBIC_SPLIT_BOUND",
    "SIGMA_HAT_CUBED_BOUND",
    "BOUNDS",
    "ALL",
]

#: The five lemmas of Sect. 2.1, in order.
LEMMAS = (LEMMA1, LEMMA2, LEMMA3, LEMMA4, LEMMA5)

#: Lemmas followed by the elementary bounds.
ALL = LEMMAS + BOUNDS
