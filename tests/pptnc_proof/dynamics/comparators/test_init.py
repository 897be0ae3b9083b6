"""The comparator registry: the six comparators of Sect. 4.1 in the paper's order, each built by its factory."""

import numpy as np

from pptnc_proof.dynamics.comparators import COMPARATORS, MODEL_BASED
from pptnc_proof.dynamics.comparators.base import Comparator
from pptnc_proof.input.scenarios import resolve_scenario


def test_registry_names_in_the_papers_order():
    """pid, arbfnn, afbtc, dafc, sopsmc, sfsmc; the model-based ones are SOPSMC and SFSMC."""
    assert list(COMPARATORS) == ["pid", "arbfnn", "afbtc", "dafc", "sopsmc", "sfsmc"]
    assert MODEL_BASED == ("sopsmc", "sfsmc") and set(MODEL_BASED) <= set(COMPARATORS)


def test_factories_build_a_named_comparator_for_the_scenarios_joints():
    """Each factory but the PID (tuned by simulation, tested in test_pid) returns a Comparator named after
    its key, for the scenario's 9 joints, with the file's limits."""
    scenario = resolve_scenario("paper-9dof")
    for name in ("arbfnn", "afbtc", "dafc", "sopsmc", "sfsmc"):
        ctrl = COMPARATORS[name](scenario)
        assert isinstance(ctrl, Comparator) and ctrl.name == name and ctrl.n == 9
        assert ctrl.tau_max.shape == (9,) and np.all(ctrl.tau_max > 0)
