"""Tests of pptnc_proof.dynamics.steppers: checked and fast flavours agree; the first bad value is named."""

import numpy as np
import pytest

from pptnc_proof.dynamics.plant import resolve
from pptnc_proof.dynamics.steppers import (STEPPERS, Blowup, all_finite, fast_step, first_bad, is_lean,
                                           reference_samples, stepper_pair)
from pptnc_proof.input.scenarios import resolve_scenario


def test_first_bad_names_member_joint_and_dq_max():
    """NaN in member 1, joint 2 is named; so is |q̇| over dq_max; clean arrays pass."""
    q = np.zeros((2, 3))
    first_bad((q, q), ("q", "dq"), dq_max=1.0)
    bad = q.copy()
    bad[1, 2] = np.nan
    with pytest.raises(Blowup) as info:
        first_bad((q, bad), ("q", "dq"))
    assert (info.value.member, info.value.joint) == (1, 2) and "dq is nan" in info.value.reason
    fast = q.copy()
    fast[0, 1] = 2.0
    with pytest.raises(Blowup, match="dq_max"):
        first_bad((q, fast), ("q", "dq"), dq_max=1.0)
    assert all_finite(q, fast) and not all_finite(q, bad)


@pytest.mark.parametrize("mode", ["continuous", "digital"])
def test_checked_and_fast_steps_agree_bitwise(mode):
    """One step through the checked flavour equals the fast one; a NaN state sends the fast path back."""
    plant = resolve(resolve_scenario("paper-2dof-tuned").with_simulation(mode=mode))
    controller = plant.pptnc_controller()
    assert is_lean(controller) and not is_lean(object())
    h, m = plant.simulation.dt, plant.simulation.substeps if mode == "digital" else 1
    grid_t = np.arange(2 * m * 3 + 1) * (h / (2 * m))
    refs = reference_samples(plant.reference.sample(grid_t))
    pair = stepper_pair(controller, plant.arm, refs, plant.reference.disturbance(grid_t), h, m)
    sample_at, advance = STEPPERS[mode]
    q, dq = plant.initial()
    c = controller.initial_state(1)
    checked = advance(pair[0], 0, q, dq, c, sample_at(pair[0], 0, q, dq, c))
    sample, fast = fast_step(pair, sample_at, advance, 0, q, dq, c, 1e3, False)
    for a, b in zip(checked, fast):
        np.testing.assert_array_equal(a, b)
    assert fast_step(pair, sample_at, advance, 0, q * np.nan, dq, c, 1e3, False) is None
    with pytest.raises(Blowup):
        sample_at(pair[0], 0, q * np.nan, dq, c)
