"""pptnc_proof.analysis.codegen.generate: the C99 files of a scenario's digital controller."""

import dataclasses
import json
import math
import re
import shutil
import subprocess

import numpy as np
import pytest

from pptnc_proof import __version__
from pptnc_proof.analysis.checker.practical import DEFAULT_SAMPLES, LAW_RANGE, LOOP_GAIN_LIMIT
from pptnc_proof.analysis.codegen.generate import FLAGS, accuracy_lines, c_number, generate, write
from pptnc_proof.analysis.codegen.sil import STRICT_FLAGS
from pptnc_proof.errors import InputError
from pptnc_proof.input.scenarios import list_scenarios, resolve_scenario

BUNDLED = [name for name, _ in list_scenarios()]
QUICK = ("paper-2dof-tuned", "paper-9dof-tuned")
needs_cc = pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")


def _compile(generated, tmp_path):
    """Compile the generated source with the strict flags; the compiler's result."""
    paths = write(generated, tmp_path)
    return subprocess.run(["cc", *STRICT_FLAGS, "-c", str(paths[1]), "-o", str(tmp_path / "x.o")],
                          capture_output=True, text=True)


@needs_cc
@pytest.mark.parametrize("name", [pytest.param(name, marks=() if name in QUICK else pytest.mark.slow)
                                  for name in BUNDLED])
def test_every_bundled_scenario_compiles_under_the_strict_flags(name, tmp_path):
    """cc -std=c99 -O2 -Wall -Wextra -Werror -pedantic accepts the controller of every bundled scenario."""
    done = _compile(generate(resolve_scenario(name)), tmp_path)
    assert done.returncode == 0, done.stderr


@needs_cc
@pytest.mark.slow
@pytest.mark.parametrize("eta, sigma", [("held", "explicit"), ("explicit", "held"), ("explicit", "explicit"),
                                        ("implicit", "held")])
def test_every_scheme_and_variant_compiles(eta, sigma, tmp_path):
    """Mixed schemes, the sat drive and the non-singular (64) variant compile without a warning.

    (The quick SIL tests build their libraries under the same strict flags, a few of these among them.)
    """
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(eta_update=eta, sigma_update=sigma)
    assert _compile(generate(scenario), tmp_path).returncode == 0
    controller = dataclasses.replace(scenario.controller, s0=0.05, eta_drive="sat")
    done = _compile(generate(dataclasses.replace(scenario, controller=controller)), tmp_path)
    assert done.returncode == 0, done.stderr


def test_the_header_names_scheme_version_hash_and_the_monitor():
    """The header states the scheme, the version, the file's SHA-256, N, DT, T_c and one macro per flag."""
    scenario = resolve_scenario("paper-9dof-tuned")
    generated = generate(scenario)
    header = generated.header
    assert scenario.sha256 and scenario.sha256 in header and scenario.sha256 in generated.source
    assert f'#define PPTNC_VERSION "{__version__}"' in header
    assert '#define PPTNC_SCHEME "held"' in header and "#define PPTNC_N 9" in header
    assert "#define PPTNC_DT 0.005" in header and "#define PPTNC_TC " in header
    for bit, (name, _) in enumerate(FLAGS):
        assert f"#define PPTNC_FLAG_{name} (1u << {bit})" in header
    assert generated.files.keys() == {"paper_9dof_tuned.h", "paper_9dof_tuned.c"}


def test_the_source_uses_only_math_h_and_no_dynamic_memory():
    """Only <math.h> and its own header are included; no malloc, free, printf or file I/O."""
    for scheme in ("implicit", "held"):
        source = generate(resolve_scenario("paper-2dof-tuned").with_simulation(eta_update=scheme)).source
        includes = re.findall(r"#include\s+(\S+)", source)
        assert includes == ["<math.h>", '"paper_2dof_tuned.h"']
        for word in ("malloc", "calloc", "realloc", "free(", "printf", "FILE", "static double state_"):
            assert word not in source
        assert "solve_eta_implicit" in source if scheme == "implicit" else "solve_eta_implicit" not in source


def test_the_monitor_thresholds_are_the_checkers():
    """Loop-gain limit and law range are the practical level's; b-bar the checker's sampled bound; eta limit u1(tol)."""
    from pptnc_proof.dynamics.arms.analysis import inverse_inertia_diagonal_bounds
    from pptnc_proof.dynamics.law import xi1, xi1_bar
    from pptnc_proof.dynamics.plant import resolve

    scenario = resolve_scenario("paper-2dof-load")
    generated = generate(scenario, tol=0.003)
    assert f"MON_LOOP_GAIN_LIMIT = {c_number(LOOP_GAIN_LIMIT)};" in generated.source
    assert f"MON_LAW_RANGE = {c_number(LAW_RANGE)};" in generated.source
    assert "MON_TOL = 0.003;" in generated.source
    plant = resolve(scenario)
    bound = inverse_inertia_diagonal_bounds(plant.arm, DEFAULT_SAMPLES, 0)[1]
    np.testing.assert_array_equal(generated.details["b_bar"], bound)
    c = scenario.controller
    e = np.full((1, 2), 0.003)
    expected = -xi1(e, xi1_bar(e, plant.s, np.array(c.k1 * 2)[:2], np.array(c.c1 * 2)[:2]), c.l1)[0]
    np.testing.assert_allclose(generated.details["eta_limit"], expected, rtol=1e-14)
    h, Tc, k = generated.details["h"], c.Tc, generated.details["tc_step"]
    assert k * h >= Tc - 1e-12 > (k - 1) * h


def test_c_numbers_read_back_exactly_and_refuse_non_finite_values():
    """repr-based literals round-trip every double (with a decimal point); inf and nan are input errors."""
    rng = np.random.default_rng(3)
    for value in list(rng.standard_normal(50) * 10.0 ** rng.integers(-300, 300, 50)) + [1.0, 0.0, 3e-308]:
        text = c_number(value)
        assert float(text) == value and re.search(r"[.eE]", text)
    for bad in (math.inf, -math.inf, math.nan):
        with pytest.raises(InputError):
            c_number(bad)


def test_bad_input_is_refused_with_one_clear_error():
    """A continuous-mode file, a prefix that is no C identifier, a non-positive tol: InputError naming them."""
    scenario = resolve_scenario("paper-2dof-tuned")
    with pytest.raises(InputError, match="mode = 'continuous'"):
        generate(scenario.with_simulation(mode="continuous"))
    with pytest.raises(InputError, match="--prefix"):
        generate(scenario, prefix="9lives")
    with pytest.raises(InputError, match="--tol"):
        generate(scenario, tol=-1.0)
    header = generate(scenario, prefix="arm_ctl").header
    assert "unsigned int arm_ctl_step(arm_ctl_state *st" in header and "pptnc_" not in header


def test_the_accuracy_lines_state_the_measurement_or_its_absence(tmp_path):
    """Without the benchmark's file the header says 'not measured'; with it, each scenario's ulp and time."""
    assert "not measured" in accuracy_lines(tmp_path / "missing.json")[0]
    path = tmp_path / "acc.json"
    row = {"scenario": "paper-2dof-tuned", "n": 2, "scheme": "held", "states": 100000, "max_ulp": 179.0,
           "median_ulp": 1.0, "p999_ulp": 86.0, "max_ulp_saturated": 11.0, "max_conditioned": 1.9, "step_us": 1.5,
           "per_step_note": "note"}
    path.write_text(json.dumps({"version": "9.9", "date": "2026-12-22", "machine": "x86_64", "rows": [row]}))
    text = "\n".join(accuracy_lines(path))
    assert "179 ulp" in text and "100000 random states" in text and "1.5 us" in text and "9.9" in text
    assert "200000 joint torques" in text and "86" in text and "1.9 x" in text
    assert "179 ulp" in generate(resolve_scenario("paper-2dof-tuned"), accuracy=path).header


def test_write_puts_both_files_in_place(tmp_path):
    """write() writes the header and the source, each with the generated text."""
    generated = generate(resolve_scenario("paper-2dof-tuned"))
    paths = write(generated, tmp_path / "out")
    assert [p.name for p in paths] == ["paper_2dof_tuned.h", "paper_2dof_tuned.c"]
    assert paths[0].read_text() == generated.header and paths[1].read_text() == generated.source
