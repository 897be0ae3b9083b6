"""Tests of pptnc_proof.analysis.sweep.grid: NAME=SPEC parsing, validation, points, substitution."""

import numpy as np
import pytest

from pptnc_proof.errors import InputError
from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.analysis.sweep.grid import GRID_KEYS, apply_point, grid_points, parse_axis, parse_grid, point_label


def test_list_linspace_logspace_values():
    """The three spec forms give the listed values, numpy.linspace and numpy.geomspace."""
    assert parse_axis("k1=0.1,0.3,1").values == (0.1, 0.3, 1.0)
    assert parse_axis("Tc=2:8:4").values == (2.0, 4.0, 6.0, 8.0)
    rho = parse_axis("rho=log:0.1:0.5:5").values
    assert len(rho) == 5 and rho[0] == pytest.approx(0.1) and rho[-1] == pytest.approx(0.5)
    ratios = np.diff(np.log(rho))
    assert np.allclose(ratios, ratios[0])
    assert parse_axis("Tc=3:3:1").values == (3.0,)


def test_string_and_integer_keys():
    """mode takes its names, substeps integers, tau_max a positive factor."""
    assert parse_axis("mode=continuous,digital").values == ("continuous", "digital")
    assert parse_axis("substeps=1,2,4").values == (1, 2, 4)
    assert all(isinstance(v, int) for v in parse_axis("substeps=1:3:3").values)
    assert parse_axis("tau_max=0.5,1").values == (0.5, 1.0)


@pytest.mark.parametrize("text,nearest", [("k3=1,2", "'k2'"), ("tc=2,4", "'Tc'"), ("Tcc=2,4", "'Tc'"),
                                          ("rhoo=0.5", "'rho'"), ("taumax=1", "'tau_max'")])
def test_unknown_key_names_nearest(text, nearest):
    """An unknown name is an InputError (code unknown-key) naming the nearest valid key."""
    with pytest.raises(InputError) as error:
        parse_axis(text)
    assert error.value.code == "unknown-key"
    assert f"did you mean {nearest}" in error.value.message


@pytest.mark.parametrize("text,code", [
    ("k1", "grid-syntax"), ("k1=", "grid-syntax"), ("Tc=2:8", "grid-syntax"), ("Tc=2:8:x", "grid-syntax"),
    ("Tc=2:8:0", "grid-range"), ("Tc=2:8:1", "grid-range"), ("rho=log:0:0.5:3", "grid-range"),
    ("rho=log:-1:0.5:3", "grid-range"), ("k1=a,b", "grid-syntax"), ("k1=nan", "grid-range"),
    ("k1=1,inf", "grid-range"), ("k1=1,,2", "grid-syntax"), ("dt=-0.001", "grid-range"), ("dt=0", "grid-range"),
    ("tau_max=0,1", "grid-range"), ("substeps=1.5", "grid-range"), ("substeps=0", "grid-range"),
    ("s0=-1", "grid-range"), ("mode=analog", "grid-range"), ("k1=1,1", "grid-range"),
])
def test_invalid_specs_rejected(text, code):
    """Malformed specs and values out of their physical range are InputErrors with a stable code."""
    with pytest.raises(InputError) as error:
        parse_axis(text)
    assert error.value.code == code


def test_mode_typo_names_nearest_choice():
    """A misspelt mode names the nearest valid mode."""
    with pytest.raises(InputError, match="did you mean 'digital'"):
        parse_axis("mode=digitl")


def test_theorem_hypotheses_are_not_input_errors():
    """Values breaking the theorem (p > 1, rho too large, negative gains) parse: the checker judges them."""
    assert parse_axis("p=0.5,1.5").values == (0.5, 1.5)
    assert parse_axis("rho=0.5,0.8").values == (0.5, 0.8)
    assert parse_axis("k1=-1,1").values == (-1.0, 1.0)


def test_parse_grid_rejects_empty_and_repeated_axes():
    """A grid needs an axis, and each name at most once."""
    with pytest.raises(InputError, match="at least one"):
        parse_grid([])
    with pytest.raises(InputError, match="more than once"):
        parse_grid(["k1=1,2", "k1=3"])


def test_grid_points_product_first_axis_slowest():
    """Points are the Cartesian product, first axis varying slowest."""
    axes = parse_grid(["k1=1,2", "Tc=3:5:3"])
    points = grid_points(axes)
    assert len(points) == 6
    assert points[0] == {"k1": 1.0, "Tc": 3.0} and points[1] == {"k1": 1.0, "Tc": 4.0}
    assert points[3] == {"k1": 2.0, "Tc": 3.0}


def test_point_label_is_order_independent():
    """The canonical label of a point does not depend on the key order."""
    assert point_label({"k1": 1.0, "Tc": 2.0}) == point_label({"Tc": 2.0, "k1": 1.0})


def test_apply_point_substitutes_every_kind_of_key():
    """Controller gains (every joint), tau_max (a factor), dt and mode reach the scenario."""
    base = resolve_scenario("paper-2dof-tuned")
    changed = apply_point(base, {"k1": 0.5, "Tc": 6.0, "tau_max": 0.5, "dt": 0.002, "mode": "digital"})
    assert changed.controller.k1 == (0.5,) and changed.controller.Tc == 6.0
    assert changed.arm.tau_max == tuple(0.5 * v for v in base.arm.tau_max)
    assert changed.simulation.dt == 0.002 and changed.simulation.mode == "digital"
    assert base.controller.k1 == (0.3,)  # the base is untouched (frozen)


def test_apply_point_rejects_dt_above_duration():
    """A dt larger than the duration is an InputError from the scenario's own validation."""
    base = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.5)
    with pytest.raises(InputError):
        apply_point(base, {"dt": 1.0})


def test_every_grid_key_has_a_home():
    """Every advertised key is a controller, arm or simulation field a point can set."""
    base = resolve_scenario("paper-2dof-tuned")
    for key in GRID_KEYS:
        other_mode = "digital" if base.simulation.mode == "continuous" else "continuous"
        value = {"mode": other_mode, "eta_drive": "sat", "substeps": 2}.get(key, 0.37)
        assert apply_point(base, {key: value}) != base, key
