"""The primitives every controller shares: sig^a, the saturation (20), ControlOutput and the protocol."""

import numpy as np
import pytest

from pptnc_proof.dynamics.comparators import COMPARATORS
from pptnc_proof.dynamics.comparators.pid import PIDController, PIDGains
from pptnc_proof.dynamics.controller import PPTNCController
from pptnc_proof.dynamics.protocol import ControlOutput, Controller, saturate, sig
from pptnc_proof.input.scenarios import resolve_scenario


@pytest.mark.parametrize("power", [0.5, 0.75, 1.0, 3.0])
def test_sig_is_odd_and_keeps_the_sign(power):
    """sig^a(x) = |x|^a sign(x): odd, sign of x, |x|^a in size, 0 at 0."""
    x = np.array([-2.5, -0.04, 0.0, 0.04, 2.5])
    y = sig(x, power)
    np.testing.assert_allclose(y, np.sign(x) * np.abs(x) ** power)
    np.testing.assert_array_equal(sig(-x, power), -y)
    assert y[2] == 0.0 and np.all(np.sign(y) == np.sign(x))


def test_sig_half_is_not_the_plain_power():
    """For negative x, sig^{1/2} is −|x|^{1/2} (finite), not NaN as x**0.5 would be."""
    assert sig(np.array([-4.0]), 0.5)[0] == -2.0


def test_saturate_clips_each_joint_at_its_own_limit():
    """sat(τ_i) = clip(τ_i, −τ_max,i, τ_max,i) with τ_max,0 ≠ τ_max,1; values inside pass unchanged."""
    tau_max = np.array([300.0, 40.0])
    tau = np.array([[500.0, 500.0], [-500.0, -500.0], [12.0, -12.0]])
    np.testing.assert_array_equal(saturate(tau, tau_max), [[300.0, 40.0], [-300.0, -40.0], [12.0, -12.0]])


def test_control_output_is_immutable_with_empty_default_diagnostics():
    """A ControlOutput is frozen; each instance gets its own diagnostics dict."""
    a = ControlOutput(tau=np.zeros((1, 2)), state_dot=np.zeros((1, 0)))
    b = ControlOutput(tau=np.zeros((1, 2)), state_dot=np.zeros((1, 0)))
    assert a.diagnostics == {} and a.diagnostics is not b.diagnostics
    with pytest.raises(AttributeError):
        a.tau = None


def test_pptnc_and_every_comparator_satisfy_the_protocol():
    """PPTNCController and each comparator are Controllers (n, n_states, name, the three methods); a plain object is not."""
    scenario = resolve_scenario("paper-2dof-tuned")
    pptnc = PPTNCController(scenario.controller, scenario.network, (300.0, 300.0), 2, s=43.8)
    assert isinstance(pptnc, Controller)
    for name, factory in COMPARATORS.items():
        # the PID's factory tunes it by simulation (seconds): its controller class is checked instead
        controller = (PIDController(PIDGains((50.0, 20.0), (5.0, 2.0), (4.0, 1.0)), (300.0, 300.0))
                      if name == "pid" else factory(scenario))
        assert isinstance(controller, Controller), name
        assert controller.initial_state(3).shape == (3, controller.n_states)
    assert not isinstance(object(), Controller)
