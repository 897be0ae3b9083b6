"""The design space: keep floors, log variables, per-joint and profile gains."""

import math

import numpy as np
import pytest

from pptnc_proof.analysis.tune.space import SPAN, design_space, parse_names
from pptnc_proof.errors import InputError
from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.theory.theorem import alpha, alpha_keeping_k_min, beta, beta_keeping_c_min


def test_keep_floors_bound_every_gain_and_keep_alpha_beta():
    """With alpha, beta kept, every k and c of every point is above its floor, so alpha and beta do not move."""
    scenario = resolve_scenario("paper-2dof-tuned")
    space = design_space(scenario)
    c = scenario.controller
    assert space.floors["k"] > alpha_keeping_k_min(c) and space.floors["c"] > beta_keeping_c_min(c)
    lo, hi = space.bounds
    rng = np.random.default_rng(0)
    X = lo + (hi - lo) * rng.random((200, space.dimension))
    X[0] = lo  # the corner on the floors
    values = space.values(X)
    assert (values["k1"] >= alpha_keeping_k_min(c)).all() and (values["c2"] >= beta_keeping_c_min(c)).all()
    for x in X[:20]:
        changed = scenario.with_controller(**space.design(x)).controller
        assert alpha(changed) == alpha(c) and beta(changed) == beta(c)
    assert space.start == pytest.approx([math.log10(getattr(c, k)[0] if k in ("k1", "k2", "c1", "c2")
                                                    else getattr(c, k)) for k in space.names])


def test_without_keep_the_bounds_are_the_span_around_the_file():
    """keep=(): gains may go below the floors (alpha, beta then change)."""
    scenario = resolve_scenario("paper-2dof-tuned")
    space = design_space(scenario, keep=())
    lo, hi = space.bounds
    assert hi - lo == pytest.approx([2 * math.log10(SPAN)] * space.dimension)
    low = scenario.with_controller(**space.design(lo)).controller
    assert alpha(low) < alpha(scenario.controller)


def test_profile_factor_and_per_joint_variables():
    """A shared per-joint gain scales the file's profile; per_joint gives one variable per joint."""
    scenario = resolve_scenario("paper-9dof-tuned")
    shared = design_space(scenario, free=("k2", "l2"))
    assert shared.names == ("k2", "l2") and shared.start[0] == 0.0
    design = shared.design([math.log10(2.0), math.log10(0.05)])
    assert design["k2"] == pytest.approx([2 * v for v in scenario.controller.k2]) and design["l2"] == pytest.approx(0.05)
    assert shared.point(design) == pytest.approx([math.log10(2.0), math.log10(0.05)])
    per = design_space(scenario, free=("k2",), per_joint_gains=True)
    assert per.names == tuple(f"k2[{i}]" for i in range(1, 10))
    x = per.start.copy()
    x[3] = math.log10(7.0)
    d = per.design(x)["k2"]
    assert d[3] == pytest.approx(7.0) and d[0] == pytest.approx(scenario.controller.k2[0])
    # the c2 profile reaches the beta floor on some joints: the factor may not go below 1 there
    c2 = design_space(scenario, free=("c2",))
    assert c2.bounds[0][0] == pytest.approx(math.log10(c2.floors["c"] / min(scenario.controller.c2)))


def test_keep_rules_and_names():
    """gamma needs alpha and beta; a file on the k_min branch cannot keep alpha; names are checked."""
    scenario = resolve_scenario("paper-2dof-tuned")
    with pytest.raises(InputError, match="gamma"):
        design_space(scenario, keep=("gamma",))
    low_k = scenario.with_controller(k1=0.01)
    with pytest.raises(InputError, match="k_min"):
        design_space(low_k)
    assert design_space(low_k, keep=("beta",)).floors == {"k": None, "c": design_space(low_k, keep=("beta",)).floors["c"]}
    with pytest.raises(InputError, match="nothing to tune"):
        design_space(scenario, free=())
    assert parse_names("none", ("alpha",), "--keep") == ()
    assert parse_names("k1, l2", ("k1", "l2"), "--free") == ("k1", "l2")
    with pytest.raises(InputError, match="did you mean 'lam'"):
        parse_names("k1,lamda", ("k1", "lam"), "--free")
    with pytest.raises(InputError, match="repeated"):
        parse_names("k1,k1", ("k1",), "--free")
