"""The exception hierarchy: every error a user can cause maps to its own exit code and keeps its code."""

import pytest

from pptnc_proof import errors
from pptnc_proof.errors import (EXIT_DIVERGENCE, EXIT_INPUT, EXIT_OK, EXIT_VIOLATION, ConditionViolation,
                                DivergenceError, InputError, PPTNCError)


def test_exit_codes_are_distinct_and_documented():
    """0 success, 1 a condition fails, 2 bad input, 3 divergence: four different numbers."""
    assert (EXIT_OK, EXIT_VIOLATION, EXIT_INPUT, EXIT_DIVERGENCE) == (0, 1, 2, 3)


@pytest.mark.parametrize("cls, exit_code, default", [(InputError, 2, "input"), (ConditionViolation, 1, "violation")])
def test_each_error_carries_its_exit_code_and_default_code(cls, exit_code, default):
    """An error without an explicit code gets its class's default; an explicit code is kept; both are PPTNCErrors."""
    plain, coded = cls("bad thing"), cls("bad thing", code="unknown-key")
    assert isinstance(plain, PPTNCError) and plain.exit_code == exit_code
    assert plain.code == default and coded.code == "unknown-key"
    assert plain.message == str(plain) == "bad thing"


def test_classes_do_not_share_exit_codes():
    """InputError, ConditionViolation and DivergenceError exit differently (a violation is never 'bad input')."""
    codes = {cls.exit_code for cls in (InputError, ConditionViolation, DivergenceError)}
    assert codes == {EXIT_INPUT, EXIT_VIOLATION, EXIT_DIVERGENCE}


def test_divergence_error_names_time_joint_and_keeps_the_partial_record():
    """A DivergenceError has code 'divergence', exit 3, the time as float, the joint as int and the partial record."""
    partial = object()
    err = DivergenceError("joint 2 diverged at t = 0.5 s", time="0.5", joint=2.0, partial=partial)
    assert (err.code, err.exit_code) == ("divergence", EXIT_DIVERGENCE)
    assert err.time == 0.5 and isinstance(err.time, float) and err.joint == 2 and isinstance(err.joint, int)
    assert err.partial is partial
    with pytest.raises(PPTNCError):
        raise err


def test_all_lists_every_public_name():
    """``__all__`` is exactly the public names of the module (nothing hidden, nothing stale)."""
    public = {name for name in vars(errors) if not name.startswith("_") and name.isidentifier()} - {"annotations"}
    assert set(errors.__all__) == public
