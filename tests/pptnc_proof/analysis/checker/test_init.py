"""The checker package's public API: every name of __all__ imports, and check is the ladder's."""

import pptnc_proof.analysis.checker as checker
from pptnc_proof.analysis.checker import ladder


def test_public_names_import():
    """Every name in __all__ is an attribute of the package."""
    missing = [name for name in checker.__all__ if not hasattr(checker, name)]
    assert not missing


def test_check_is_the_ladder():
    """check() is the ladder module's; the levels are the four of the report."""
    assert checker.check is ladder.check
    assert checker.LEVELS == ("hypotheses", "coverage", "practical", "empirical")
