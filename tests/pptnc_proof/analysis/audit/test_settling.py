"""Tests of the settling-time measurement on synthetic error curves."""

import numpy as np

from pptnc_proof.analysis.audit.settling import settling_times


def test_settling_time_is_first_time_staying_inside():
    """A curve that leaves and re-enters the band settles at the last re-entry; one outside at the end never."""
    t = np.arange(6) * 1.0
    e = np.array([[5.0, 5.0, 0.0], [0.1, 5.0, 0.0], [2.0, 5.0, 0.0],
                  [0.1, 5.0, 0.0], [0.1, 5.0, 0.0], [0.1, 5.0, 0.0]])
    out = settling_times(t, e, 1.0)
    assert out[0] == 3.0
    assert np.isinf(out[1])
    assert out[2] == 0.0


def test_settling_time_per_joint_bounds():
    """A per-joint bound broadcasts against the joints."""
    t = np.linspace(0, 1, 11)
    e = np.exp(-5 * t)[:, None] * np.ones((1, 2))
    out = settling_times(t, e, np.array([0.5, 0.05]))
    assert out[0] < out[1]
