"""The exceptions the lemma modules raise (the package depends on nothing of pptnc_proof).

Two kinds, after what went wrong:

- :class:`DomainError` — a constant is not a number the lemma is stated for
  (non-finite, or not positive where it must be); a caller's input error;
- :class:`HypothesisViolation` — the constants are numbers, but a hypothesis
  of the lemma fails (``kp ≥ 1`` in Lemma 1, ``φ ∉ (0, 1)`` in Lemma 2, …):
  the conclusion does not follow.

Both carry a stable machine-readable ``code`` (``"lemma1-kp"``, …). A program
that uses the lemmas maps them to its own errors at its boundary.
"""

__all__ = ["LemmaError", "DomainError", "HypothesisViolation"]


class LemmaError(Exception):
    """Base class of the errors raised by the lemma modules.

    Parameters
    ----------
    message : str
        One line saying what is wrong.
    code : str, optional
        Stable machine-readable code (default :attr:`default_code`).
    """

    default_code = "lemma"

    def __init__(self, message, code=None):
        super().__init__(message)
        self.message = message
        self.code = code or self.default_code


class DomainError(LemmaError):
    """A constant outside the domain the lemma is stated on (non-finite, not positive, …)."""

    default_code = "lemma-domain"


class HypothesisViolation(LemmaError):
    """A hypothesis of the lemma fails for these constants, so its conclusion does not follow."""

    default_code = "lemma-hypothesis"
