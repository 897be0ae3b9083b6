"""The arm factory build_arm: one entry point, the right model, the file's limits and parameters."""

import numpy as np
import pytest

from pptnc_proof.dynamics.arms import (MODELS, NINE_LINK_TAU_MAX, PAPER_TAU_MAX, PinocchioArm, TwoLinkArm,
                                       build_arm)
from pptnc_proof.errors import InputError


def test_models_and_their_default_limits():
    """two_link → closed form, two_link_pinocchio and nine_link → Pinocchio; default limits are the paper's."""
    assert MODELS == ("two_link", "two_link_pinocchio", "nine_link")
    two, pin2, nine = (build_arm(model=m) for m in MODELS)
    assert isinstance(two, TwoLinkArm) and isinstance(pin2, PinocchioArm) and isinstance(nine, PinocchioArm)
    np.testing.assert_array_equal(two.tau_max, PAPER_TAU_MAX)
    np.testing.assert_array_equal(nine.tau_max, NINE_LINK_TAU_MAX)
    assert (two.n, pin2.n, nine.n) == (2, 2, 9)


def test_limits_scalar_or_per_joint():
    """A scalar limit applies to every joint; a list is kept joint by joint; a wrong length is refused."""
    np.testing.assert_array_equal(build_arm(model="nine_link", tau_max=55.0).tau_max, np.full(9, 55.0))
    np.testing.assert_array_equal(build_arm(model="two_link", tau_max=[300.0, 80.0]).tau_max, [300.0, 80.0])
    with pytest.raises(InputError):
        build_arm(model="two_link", tau_max=[300.0, 80.0, 1.0])


def test_parameters_reach_the_model():
    """Two-link masses and the nine-link gravity given to the factory change the dynamics as they should."""
    q = np.array([[0.4, -0.3]])
    light, heavy = build_arm(model="two_link"), build_arm(model="two_link", parameters={"masses": [0.5, 3.0]})
    assert heavy.gravity(q)[0, 1] == pytest.approx(2 * light.gravity(q)[0, 1])
    q9 = np.full((1, 9), 0.3)
    assert np.allclose(build_arm(model="nine_link", parameters={"gravity": 0.0}).gravity(q9), 0.0)
    assert not np.allclose(build_arm(model="nine_link").gravity(q9), 0.0)


@pytest.mark.parametrize("kwargs, code", [({}, "arm-choice"), ({"model": "two_link", "urdf": "x.urdf"}, "arm-choice"),
                                          ({"model": "nine_lnk"}, "unknown-model"),
                                          ({"model": "two_link", "parameters": {"armature": 1.0}}, "unknown-key"),
                                          ({"model": "nine_link", "parameters": {"lengths": [1.0]}}, "unknown-key")])
def test_factory_refusals_have_codes(kwargs, code):
    """Neither or both of model/URDF, an unknown model, a parameter the model does not have: InputError with its code."""
    with pytest.raises(InputError) as info:
        build_arm(**kwargs)
    assert info.value.code == code


def test_unknown_model_suggests_the_nearest():
    """A misspelt model name names the closest valid one."""
    with pytest.raises(InputError, match="did you mean 'nine_link'"):
        build_arm(model="nine_lnk")


def test_a_missing_urdf_is_the_first_error(tmp_path):
    """A URDF path that does not exist is reported before the parameter names (which are judged against the
    file): 'missing-file', not 'unknown-key' for the two-link model's 'lengths'."""
    from pptnc_proof.dynamics.arms import build_arm
    from pptnc_proof.errors import InputError

    with pytest.raises(InputError) as refused:
        build_arm(urdf=str(tmp_path / "missing.urdf"), parameters={"lengths": [1.0, 0.8]})
    assert refused.value.code == "missing-file" and "missing.urdf" in refused.value.message
