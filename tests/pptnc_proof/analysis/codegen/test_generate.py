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
from pptnc_proof.input.scenarios import list_scenarios, resolve_scenario, unavailable_reason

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
    """cc -std=c99 -O2 -Wall -Wextra -Werror -pedantic accepts the controller of every bundled scenario (a robot
    scenario where the optional extra [robots] is installed)."""
    if unavailable_reason(name):
        pytest.skip(unavailable_reason(name))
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
        assert "eta_implicit(" in source if scheme == "implicit" else "eta_implicit(" not in source


def test_the_monitor_thresholds_are_the_checkers():
    """Loop-gain limit and law range are the practical level's; b-bar the checker's sampled bound; eta limit u1(tol)."""
    from pptnc_proof.dynamics.arms.analysis import inverse_inertia_diagonal_bounds
    from pptnc_proof.dynamics.law_generated import loop_u_e1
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
    k1, c1 = (np.broadcast_to(np.array(getattr(c, key), dtype=float), (2,)) for key in ("k1", "c1"))
    expected = [loop_u_e1(0.003, plant.s, k1[i], c1[i], c.l1) for i in range(2)]  # u1(tol) = -xi1(tol)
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


def _solver_library(tmp_path, scenario):
    """The generated source with its static solvers exposed (the file included by a test harness), loaded."""
    import ctypes

    generated = generate(scenario)
    write(generated, tmp_path)
    (tmp_path / "expose.c").write_text(f"""#include "{generated.stem}.c"
double t_eta_held(double R, double lin, double six, int *capped) {{ return eta_held(R, lin, six, capped); }}
double t_sigma_backward(double C, double cubic, double linear, int *capped)
{{ return sigma_backward(C, cubic, linear, capped); }}
""")
    done = subprocess.run(["cc", "-std=c99", "-O2", "-fPIC", "-shared", "-o", str(tmp_path / "expose.so"),
                           str(tmp_path / "expose.c"), "-lm"], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    lib = ctypes.CDLL(str(tmp_path / "expose.so"))
    for name in ("t_eta_held", "t_sigma_backward"):
        getattr(lib, name).restype = ctypes.c_double
        getattr(lib, name).argtypes = [ctypes.c_double] * 3 + [ctypes.POINTER(ctypes.c_int)]
    return lib


@needs_cc
def test_the_c_solves_are_the_kernels_bit_for_bit_over_many_magnitudes(tmp_path):
    """eta_held and sigma_backward of the C file equal kernel.eta_held / kernel.sigma_backward exactly.

    2000 right sides over 1e-200..1e200 of both signs, coefficients over eight decades: a start point, a stopping
    rule or a cap that differed from the kernel's would show here (and the caps are never reached).
    """
    import ctypes

    from pptnc_proof.dynamics import kernel

    lib = _solver_library(tmp_path, resolve_scenario("paper-2dof-tuned").with_simulation(eta_update="held"))
    rng = np.random.default_rng(11)
    rows = 2000
    R = rng.choice([-1.0, 1.0], rows) * 10.0 ** rng.uniform(-200, 200, rows)
    lin, six = 10.0 ** rng.uniform(-6, 2, rows), 10.0 ** rng.uniform(-6, 2, rows)
    six[::7] = 0.0
    linear = 1.0 + 10.0 ** rng.uniform(-8, 1, rows)

    def both(c_function, kernel_function, *columns):
        got, expected, caps = [], [], []
        for args in zip(*columns):
            capped = ctypes.c_int(0)
            got.append(c_function(*args, ctypes.byref(capped)))
            expected.append(kernel_function(*args))
            caps.append(capped.value)
        return np.array(got), np.array(expected), np.array(caps, dtype=bool)

    got, expected, caps = both(lib.t_eta_held, kernel.eta_held, R, lin, six)
    np.testing.assert_array_equal(got, expected)  # NaN where both are: six = 0 with u^5 beyond float64
    np.testing.assert_array_equal(caps, np.isnan(got))  # the cap only where the iteration is NaN
    assert np.isfinite(got[six > 0]).all()
    got, expected, caps = both(lib.t_sigma_backward, kernel.sigma_backward, R, lin, linear)
    np.testing.assert_array_equal(got, expected)
    assert np.isfinite(got).all() and not caps.any()
    for special in (0.0, -0.0, math.inf, -math.inf):
        capped = ctypes.c_int(0)
        assert lib.t_eta_held(special, 0.1, 0.2, ctypes.byref(capped)) == kernel.eta_held(special, 0.1, 0.2)


def test_the_literals_repeated_from_the_kernel_are_still_the_kernels():
    """The caps and stopping factors the C solvers take from inside kernel functions match their source."""
    import inspect

    from pptnc_proof.analysis.codegen import generate as module
    from pptnc_proof.dynamics import kernel

    held = inspect.getsource(kernel.eta_held.py_func)
    assert f"range({module.HELD_CAP})" in held and f"<= {module.HELD_STOP} * _EPS * u" in held
    sigma = inspect.getsource(kernel.sigma_backward.py_func)
    assert f"range({module.SIGMA_CAP})" in sigma and f"<= {module.SIGMA_STOP} * _EPS * abs(x)" in sigma
    brent = inspect.getsource(kernel.eta_implicit.py_func)
    assert "range(_ITERATIONS)" in brent and "2.0 * _EPS * abs(b) + 4.0 * _TINY" in brent
    source = generate(resolve_scenario("paper-2dof-tuned")).source
    assert f"k < {kernel._ITERATIONS}; k++" in source and "2.0 * EPS * fabs(b) + 4.0 * TINY" in source
    assert f"#define EPS {kernel._EPS!r}" in source and f"{kernel._ROUNDING!r} * EPS * (" in source


@needs_cc
@pytest.mark.parametrize("eta, sigma, variant", [("implicit", None, None), ("held", "explicit", None),
                                                 ("explicit", "held", None), ("implicit", "held", "ns-sat")])
def test_the_c_period_is_the_kernels_bit_for_bit_at_random_states(eta, sigma, variant):
    """One period of the C update equals kernel.digital_rows (torque, new and law state) at 4000 random states.

    States over six decades, both signs, the implicit eta solve (Brent) included; the sat drive with the
    non-singular (64) too.
    """
    from pptnc_proof.analysis.codegen.sil import CController
    from pptnc_proof.input.reference import ReferenceSample

    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(eta_update=eta, sigma_update=sigma)
    if variant:
        scenario = dataclasses.replace(scenario, controller=dataclasses.replace(scenario.controller, s0=0.05,
                                                                                eta_drive="sat"))
    controller = CController(scenario)
    rng = np.random.default_rng(5)
    rows, n = 4000, controller.n
    scale = rng.choice([1e-6, 1e-3, 0.1, 1.0, 3.0], size=(rows, 1))
    q, dq, q_d, dq_d, ddq_d = (rng.standard_normal((rows, n)) * scale for _ in range(5))
    state = np.concatenate([np.abs(rng.standard_normal((rows, n))), rng.standard_normal((rows, n))], axis=1) * scale
    ref = ReferenceSample(q_d, dq_d, ddq_d)
    c = controller.update(q, dq, ref, state)
    python = controller.python.digital_sample(0.0, q, dq, ref, state, controller.h)
    for got, expected in zip(c, python):
        np.testing.assert_array_equal(got, expected)
    assert (c[0] > 0).any() and (c[0] < 0).any()
