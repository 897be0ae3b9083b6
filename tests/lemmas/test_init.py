"""The lemmas package: the five lemmas in order, then the four bounds, each a Lemma object."""

import lemmas
from lemmas.base import Lemma


def test_lemmas_in_order_then_bounds():
    """LEMMAS is Lemmas 1–5 in order; ALL is LEMMAS followed by the bounds B1–B4."""
    assert lemmas.LEMMAS == (lemmas.LEMMA1, lemmas.LEMMA2, lemmas.LEMMA3, lemmas.LEMMA4, lemmas.LEMMA5)
    assert lemmas.ALL == lemmas.LEMMAS + lemmas.BOUNDS and len(lemmas.BOUNDS) == 4
    assert [lemma.name.split(":")[0].strip() for lemma in lemmas.LEMMAS] == [f"Lemma {k}" for k in range(1, 6)]
    assert all(isinstance(item, Lemma) for item in lemmas.ALL)
    assert lemmas.BOUNDS == (lemmas.POWER_BOUND, lemmas.SIGMA_HAT_BOUND, lemmas.CUBIC_SPLIT_BOUND,
                             lemmas.SIGMA_HAT_CUBED_BOUND)
