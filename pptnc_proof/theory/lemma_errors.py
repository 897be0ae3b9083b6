"""The boundary between the :mod:`lemmas` package and pptnc_proof: lemma errors become pptnc_proof errors.

The lemma modules raise their own exceptions (:mod:`lemmas.errors`), so the
package stands alone. Where pptnc_proof calls a lemma function that can
raise, it does so inside :func:`translated`, which re-raises
:class:`lemmas.errors.DomainError` as :class:`pptnc_proof.errors.InputError`
(exit 2) and :class:`lemmas.errors.HypothesisViolation` as
:class:`pptnc_proof.errors.ConditionViolation` (exit 1), keeping the message
and the code.
"""

from contextlib import contextmanager

from lemmas.errors import DomainError, HypothesisViolation, LemmaError
from pptnc_proof.errors import ConditionViolation, InputError

__all__ = ["translate", "translated"]


def translate(error):
    """The pptnc_proof error for a lemma error.

    Parameters
    ----------
    error : lemmas.errors.LemmaError

    Returns
    -------
    pptnc_proof.errors.PPTNCError
        :class:`~pptnc_proof.errors.InputError` for a domain error,
        :class:`~pptnc_proof.errors.ConditionViolation` otherwise; same message and code.
    """
    if isinstance(error, DomainError):
        return InputError(error.message, code=error.code)
    if isinstance(error, HypothesisViolation):
        return ConditionViolation(error.message, code=error.code)
    return ConditionViolation(error.message, code=error.code)


@contextmanager
def translated():
    """Run a block that calls the lemmas; a lemma error leaves it as a pptnc_proof error.

    Yields
    ------
    None

    Raises
    ------
    pptnc_proof.errors.InputError, pptnc_proof.errors.ConditionViolation
        From :func:`translate`.
    """
    try:
        yield
    except LemmaError as error:
        raise translate(error) from error
