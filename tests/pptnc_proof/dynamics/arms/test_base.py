"""Input checks every arm shares: batching of states, the torque limits (20), the unchecked fast path."""

import numpy as np
import pytest

from pptnc_proof.dynamics.arms import build_arm
from pptnc_proof.dynamics.arms.base import Arm, as_batch, as_batches, check_tau_max, unbatch, unchecked_forward_dynamics
from pptnc_proof.errors import InputError


def test_as_batch_accepts_one_state_or_a_batch():
    """(n,) becomes (1, n) with single = True; (B, n) is kept with single = False; unbatch undoes the first."""
    one, single = as_batch([0.1, 0.2, 0.3], 3, "q")
    assert one.shape == (1, 3) and single and one.dtype == np.float64
    many, single_many = as_batch(np.zeros((4, 3)), 3, "q")
    assert many.shape == (4, 3) and not single_many
    assert unbatch(one, single).shape == (3,) and unbatch(many, single_many).shape == (4, 3)


@pytest.mark.parametrize("x, code", [([0.1, 0.2], "bad-shape"), (np.zeros((2, 2, 3)), "bad-shape"),
                                     ([0.1, np.nan, 0.3], "not-finite"), ([0.1, np.inf, 0.3], "not-finite"),
                                     (["a", "b", "c"], "bad-shape")])
def test_as_batch_rejects_wrong_shapes_and_non_finite_values(x, code):
    """A wrong width or rank, NaN/inf or text is an InputError naming the argument, with a stable code."""
    with pytest.raises(InputError) as info:
        as_batch(x, 3, "dq")
    assert info.value.code == code and "dq" in info.value.message


def test_as_batches_requires_one_shape():
    """Several arguments: all single or all batched with the same batch size."""
    (q, dq), single = as_batches(2, q=[0.0, 1.0], dq=[2.0, 3.0])
    assert single and q.shape == dq.shape == (1, 2)
    with pytest.raises(InputError):
        as_batches(2, q=[0.0, 1.0], dq=np.zeros((1, 2)))
    with pytest.raises(InputError):
        as_batches(2, q=np.zeros((3, 2)), dq=np.zeros((2, 2)))


def test_check_tau_max_broadcasts_a_scalar_and_freezes_the_copy():
    """A scalar is broadcast to n joints; the result is a read-only float copy, in joint order."""
    assert check_tau_max(50, 3).tolist() == [50.0, 50.0, 50.0]
    limits = check_tau_max([300, 120.5])
    assert limits.tolist() == [300.0, 120.5] and not limits.flags.writeable


@pytest.mark.parametrize("tau_max, n, code", [([300.0], 2, "joint-count"), ([300.0, 0.0], 2, "bad-tau-max"),
                                              ([300.0, -1.0], 2, "bad-tau-max"), ([300.0, np.inf], 2, "bad-tau-max"),
                                              ([], None, "bad-tau-max"), ("abc", 2, "bad-tau-max")])
def test_check_tau_max_rejects_bad_limits(tau_max, n, code):
    """Wrong length, zero, negative or infinite limits, an empty list or text: InputError with its code."""
    with pytest.raises(InputError) as info:
        check_tau_max(tau_max, n)
    assert info.value.code == code


def test_unchecked_forward_dynamics_falls_back_to_the_checked_method():
    """An arm without ``forward_dynamics_unchecked`` gets its checked forward dynamics; one with it, the fast path."""

    class Slow:
        def forward_dynamics(self, q, dq, tau):
            return tau

    slow = Slow()
    assert unchecked_forward_dynamics(slow) == slow.forward_dynamics
    arm = build_arm(model="two_link")
    assert unchecked_forward_dynamics(arm) == arm.forward_dynamics_unchecked


def test_built_in_arms_satisfy_the_protocol():
    """The closed-form two-link arm is an Arm; an object without the methods is not."""
    assert isinstance(build_arm(model="two_link"), Arm)
    assert not isinstance(object(), Arm)
