"""Every comparator tracks the tuned two-joint reference (paper-2dof-tuned, 3 s, dt = 5 ms) in both modes.

Bounds: measured max |e| over t ∈ [2.5, 3] s (continuous RK4 / digital ZOH +
explicit Euler, 5 ms) times about 1.5–2: pid 1.5e-3/2.9e-3, arbfnn 9.4e-3/4.9e-3,
afbtc 3.9e-3/3.8e-2, dafc 1.4e-3/1.2e-2, sopsmc 2.1e-5/4e-7, sfsmc 7.7e-5/6.6e-6 rad.
"""

import numpy as np
import pytest

from pptnc_proof.dynamics.comparators import COMPARATORS
from pptnc_proof.dynamics.comparators.pid import PIDController, tune_pid
from pptnc_proof.dynamics.comparators.sfsmc import SFSMCController
from pptnc_proof.dynamics.comparators.nominal import nominal_arm
from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.dynamics.simulate import simulate

BOUNDS = {"pid": 5e-3, "arbfnn": 1.5e-2, "afbtc": 6e-2, "dafc": 2e-2, "sopsmc": 1e-4, "sfsmc": 3e-4}


@pytest.fixture(scope="module")
def scenarios():
    """The tuned two-joint scenario, 3 s, in both modes."""
    base = resolve_scenario("paper-2dof-tuned")
    return {mode: base.with_simulation(duration=3.0, mode=mode) for mode in ("continuous", "digital")}


@pytest.fixture(scope="module")
def pid_gains(scenarios):
    """A quick ISE tuning (1.5 s horizon, 3 generations of 12 candidates)."""
    return tune_pid(scenarios["continuous"], horizon=1.5, maxiter=2, popsize=4).gains


@pytest.mark.parametrize("mode", ["continuous", "digital"])
@pytest.mark.parametrize("name", list(COMPARATORS))
def test_comparator_tracks_tuned_reference(scenarios, pid_gains, name, mode):
    """max |q − q_d| over t ∈ [2.5, 3] s stays below the measured bound, with finite torques."""
    scenario = scenarios[mode]
    controller = PIDController(pid_gains, [300.0, 300.0]) if name == "pid" else COMPARATORS[name](scenario)
    record = simulate(scenario, controller=controller, keep=("e1", "tau"))
    late = record.t >= 2.5
    assert np.all(np.isfinite(record.tau))
    assert np.abs(record.e1[late, 0, :]).max() < BOUNDS[name]


def test_pid_tuning_improves_on_the_box_centre(scenarios, pid_gains):
    """The tuned PID has a lower ISE than the centre of the search box (the optimiser did something)."""
    from pptnc_proof.dynamics.comparators.pid import TUNING_BOUNDS, _batch_ise, _inertia_scale
    from pptnc_proof.dynamics.comparators.nominal import scenario_arm

    short = scenarios["continuous"].with_simulation(duration=1.5)
    arm = scenario_arm(short)
    scale = _inertia_scale(arm, short)
    centre = np.array([[(lo + hi) / 2] for lo, hi in TUNING_BOUNDS])
    tuned = np.log10(np.array([[pid_gains.kp[0]], [pid_gains.ki[0]], [pid_gains.kd[0]]]) / scale[0])
    cost = _batch_ise(short, scale, arm.tau_max, np.hstack([centre, tuned]))
    assert cost[1] < cost[0]


def test_nominal_model_is_the_papers_and_wrong(scenarios):
    """SFSMC's nominal two-joint model is Sect. 4.1's l⁰, m⁰, I⁰ — not the simulated arm."""
    nominal = nominal_arm(scenarios["continuous"])
    assert nominal.parameters.lengths == (0.9, 0.9)
    assert nominal.parameters.masses == (0.6, 1.8)
    assert isinstance(COMPARATORS["sfsmc"](scenarios["continuous"]), SFSMCController)
