"""The tuning target: metric, time and value with units."""

import math

import pytest

from pptnc_proof.analysis.tune.target import parse_angle, parse_target
from pptnc_proof.errors import InputError


@pytest.mark.parametrize("text, value, after", [
    ("max-error-after-Tc=0.2deg", math.radians(0.2), None),
    ("max-error-after-tc=0.002", 0.002, None),
    ("max-error-after-6s=0.2 deg", math.radians(0.2), 6.0),
    ("max-error-after-4.5s=2mrad", 0.002, 4.5),
    ("max-error-after-Tc=1.5e-3rad", 1.5e-3, None),
    ("max-error-after-Tc=200mdeg", math.radians(0.2), None),
])
def test_targets_parse_with_units(text, value, after):
    """Values are radians unless a unit is given; the time is Tc (None) or the stated seconds."""
    target = parse_target(text)
    assert target.value == pytest.approx(value, rel=1e-15) and target.after == after
    assert target.after_time(10.0) == (10.0 if after is None else after)
    assert target.as_dict()["value_rad"] == target.value


@pytest.mark.parametrize("text", ["max-error-after-Tc", "rms-error=0.1", "max-error-after-Tc=0",
                                  "max-error-after-Tc=-1deg", "max-error-after-Tc=1parsec",
                                  "max-error-after-Tc=nan", "max-error-after-xs=1", "max-error-after-Tc=inf"])
def test_bad_targets_are_input_errors(text):
    """A missing value, an unknown metric or unit, or a non-positive bound is one input error."""
    with pytest.raises(InputError):
        parse_target(text)


def test_parse_angle_names_the_option():
    """The message names where the angle came from."""
    with pytest.raises(InputError, match="--budget-angle"):
        parse_angle("abc", "--budget-angle")
