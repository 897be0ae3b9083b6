"""pptnc_proof.analysis.codegen.sil: the generated C controller compiled by cc and run in the simulator.

Agreement with the Python implementation is measured on whole runs (short
durations in the quick tests, the scenario's own duration in the slow
ones), both controllers in the same stepped loop of the simulator
(:class:`SteppedPython`), and against the compiled closed loop the simulator
runs by default; the runtime monitor is judged on a failing and on passing
designs.
"""

import dataclasses
import shutil
from pathlib import Path

import numpy as np
import pytest

from pptnc_proof.analysis.codegen import sil
from pptnc_proof.analysis.codegen.sil import CController, SteppedPython, compile_library
from pptnc_proof.dynamics.simulate import simulate
from pptnc_proof.errors import DivergenceError, InputError
from pptnc_proof.input.reference import ReferenceSample
from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.theory.law import law

pytestmark = pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
CORPUS = Path(__file__).resolve().parents[3] / "corpus"
TOL = 0.01


def _run(scenario, controller=None):
    """The record of a run (the partial one when it diverges) and the divergence time (None)."""
    try:
        return simulate(scenario, controller=controller), None
    except DivergenceError as error:
        return error.partial, error.time


def _gap(a, b):
    """Largest |q_a − q_b| over the rows both records hold."""
    rows = min(len(a.t), len(b.t))
    return float(np.max(np.abs(a.q[:rows] - b.q[:rows])))


def _agreement(scenario):
    """Largest |q_C − q_Python| over the run (both in the stepped loop), both divergence times, the C record."""
    python, when_p = _run(scenario, SteppedPython(scenario))
    c, when_c = _run(scenario, CController(scenario))
    return _gap(python, c), when_p, when_c, c


@pytest.mark.parametrize("name, duration, eta, sigma", [
    ("paper-2dof-tuned", 0.4, None, None), ("paper-2dof-tuned", 0.3, "held", None),
    ("paper-2dof-tuned", 0.3, "implicit", "held"), ("paper-2dof-tuned", 0.3, "held", "explicit"),
    ("paper-9dof-tuned", 0.05, None, None), ("paper-experiment-tuned", 0.05, None, None),
    ("paper-9dof", 0.05, None, None), ("paper-experiment", 0.05, None, None), ("paper-2dof", 0.2, None, None),
    ("paper-2dof-load", 0.2, None, None)])
def test_the_c_controller_reproduces_the_python_one_over_the_run(name, duration, eta, sigma):
    """|q_C − q_Python| ≤ 1e-12 rad at every recorded step (same loop), for the bundled scenarios and schemes.

    Against the compiled loop the simulator runs by default (its own arm evaluation: the two-link closed form
    compiled, or its recursive Newton-Euler for Pinocchio arms) the runs stay within 1e-12 rad too.
    """
    scenario = resolve_scenario(name).with_simulation(duration=duration, eta_update=eta, sigma_update=sigma)
    error, when_p, when_c, record = _agreement(scenario)
    assert when_p is None and when_c is None
    assert error <= 1e-12
    assert record.controller == "pptnc-c"
    compiled, when_k = _run(scenario)
    assert when_k is None and _gap(compiled, record) <= 1e-12


def test_the_same_loop_gives_the_same_trajectory_bit_for_bit():
    """The C step is the kernel's arithmetic: in the same stepped loop the two runs are identical."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.3)
    error, _, _, record = _agreement(scenario)
    assert error == 0.0 and len(record.t) == 61


def test_a_diverging_scheme_diverges_at_the_same_step():
    """Forward Euler of eta (34) diverges at 5 ms; the C code diverges at the same time, on the same path."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.2, eta_update="explicit")
    error, when_p, when_c, _ = _agreement(scenario)
    assert when_p is not None and when_c == when_p
    assert error <= 1e-12


def test_the_non_singular_sat_drive_variant_agrees_too():
    """(64) with s0 > 0 and the sat(tau) - tau drive of (34): the same agreement."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.3)
    controller = dataclasses.replace(scenario.controller, s0=0.05, eta_drive="sat")
    error, when_p, when_c, _ = _agreement(dataclasses.replace(scenario, controller=controller))
    assert when_p is None and when_c is None and error <= 1e-12


def test_the_c_torque_is_the_sympy_laws_at_random_states():
    """The held scheme's applied torque is the law (36) at the sample: equal to the lambdified sympy term."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(eta_update="held")
    controller = CController(scenario)
    rng = np.random.default_rng(7)
    rows, n = 400, controller.n
    q, dq, q_d, dq_d, ddq_d = (rng.standard_normal((rows, n)) for _ in range(5))
    state = np.concatenate([np.abs(rng.standard_normal((rows, n))), rng.standard_normal((rows, n))], axis=1)
    tau, _, law_state = controller.update(q, dq, ReferenceSample(q_d, dq_d, ddq_d), state)
    np.testing.assert_array_equal(law_state, state)
    psi2 = controller.python.diagnostics(q, dq, ReferenceSample(q_d, dq_d, ddq_d), state)["psi_norm2"]
    c = scenario.controller
    exact = law("g")._numeric["tau"](e1=q - q_d, x2=dq, dy_d=dq_d, eta=state[:, n:], sigma_hat=state[:, :n],
                                     psi2=psi2, s=controller.generated.details["s"], k1=np.array(c.k1),
                                     k2=np.array(c.k2), c1=np.array(c.c1), c2=np.array(c.c2), l1=c.l1, l2=c.l2,
                                     a=c.a, tau_max=controller.python.tau_max)
    np.testing.assert_allclose(tau, exact, rtol=1e-11, atol=1e-11)
    assert (np.sign(tau) > 0).any() and (np.sign(tau) < 0).any()


def test_a_step_redone_at_the_same_time_starts_from_the_same_monitor():
    """The simulator redoes a failing step checked: the monitor must not count it twice."""
    scenario = resolve_scenario("paper-2dof-tuned")
    controller = CController(scenario)
    state = controller.initial_state(3)
    q, dq = np.array([[0.0, 0.4]] * 3), np.zeros((3, 2))
    ref = ReferenceSample(np.array([-0.15, 0.5]), np.zeros(2), np.zeros(2))
    first = controller.digital_sample(0.0, q, dq, ref, state, controller.h)
    again = controller.digital_sample(0.0, q, dq, ref, state, controller.h)
    for a, b in zip(first, again):
        np.testing.assert_array_equal(a, b)
    assert [m["steps"] for m in controller.monitor()] == [1, 1, 1]
    controller.digital_sample(0.005, q, dq, ref, first[1], controller.h)
    assert [m["steps"] for m in controller.monitor()] == [2, 2, 2]
    controller.select_members(np.array([True, False, True]))
    assert len(controller.monitor()) == 2
    with pytest.raises(InputError, match="dt = 0.005"):
        controller.digital_sample(0.01, q[:2], dq[:2], ref, first[1][:2], 0.001)


def test_no_compiler_is_a_clear_input_error(monkeypatch):
    """Without cc on PATH the error names the missing compiler (exit 2)."""
    monkeypatch.setenv("CC", "no-such-compiler-here")
    with pytest.raises(InputError, match="no C compiler") as error:
        CController(resolve_scenario("paper-2dof-tuned"))
    assert error.value.code == "no-compiler" and error.value.exit_code == 2


@pytest.mark.slow
def test_the_library_is_cached_on_the_generated_source(monkeypatch, tmp_path):
    """A second build of the same source reuses the library; another source (another scheme) builds anew."""
    from pptnc_proof.analysis.codegen.generate import generate

    generated = generate(resolve_scenario("paper-2dof-tuned"))
    first = compile_library(generated, tmp_path)
    builds = []
    real = sil.subprocess.run

    def counting(command, *args, **kwargs):
        if "-shared" in command:
            builds.append(command)
        return real(command, *args, **kwargs)

    monkeypatch.setattr(sil.subprocess, "run", counting)
    assert compile_library(generated, tmp_path) == first and not builds
    other = compile_library(generate(resolve_scenario("paper-2dof-tuned").with_simulation(eta_update="held")),
                            tmp_path)
    assert other != first and len(builds) == 1


def _flags_by_time(controller):
    """``{t: set of flag names raised at the sample at t}`` of a single-trajectory run."""
    names = controller.flag_names
    return {t: {name for k, name in enumerate(names) if int(f[0]) & (1 << k)} for t, f in controller.flag_log.items()
            if len(f)}


def _exit_for_good(record):
    """The first sample after the last one within the band (|e1| ≤ tol on every joint): None if never out."""
    inside = np.all(np.abs(record.e1[:, 0, :]) <= TOL, axis=1)
    if inside.all():
        return None
    last_in = np.nonzero(inside)[0]
    return record.t[last_in[-1] + 1] if last_in.size else record.t[0]


@pytest.mark.slow
@pytest.mark.parametrize("name, flag", [("c08_disturbance_above_tau_max", "S2_LOOP_GAIN"),
                                        ("c06_load_event_heavy", "SATURATED_AFTER_TC")])
def test_the_monitor_warns_before_a_failing_design_leaves_the_band_for_good(name, flag):
    """On failing corpus designs a flag is raised at or before the sample after which |e1| stays above tol."""
    from pptnc_proof.input.params import load_scenario

    scenario = load_scenario(CORPUS / f"{name}.toml")
    controller = CController(scenario, tol=TOL)
    record, _ = _run(scenario, controller)
    leaves = _exit_for_good(record)
    assert leaves is not None and leaves > 0.5
    flags = _flags_by_time(controller)
    warned = [t for t, raised in flags.items() if raised - {"BAND_AFTER_TC", "ETA_WINDUP"} and t <= leaves]
    assert warned, f"no flag before {leaves} s"
    assert any(flag in flags[t] for t in warned)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["paper-2dof-tuned", "paper-2dof-load", "paper-experiment-tuned",
                                  "paper-9dof-tuned"])
def test_the_monitor_is_quiet_after_tc_on_passing_bundled_designs(name):
    """Passing bundled designs raise no flag at any sample at or after T_c (their own whole run)."""
    scenario = resolve_scenario(name)
    controller = CController(scenario, tol=TOL)
    record, when = _run(scenario, controller)
    Tc = scenario.controller.Tc
    assert when is None and np.max(np.abs(record.e1[record.t >= Tc])) <= TOL
    late = {t: raised for t, raised in _flags_by_time(controller).items() if t >= Tc - 1e-12 and raised}
    assert not late
    assert len(controller.flag_log) == len(record.t)


def test_the_monitor_flags_a_saturated_run_after_tc_quickly():
    """A torque limit far below gravity's need: saturated after T_c, flagged at the first sample there."""
    scenario = resolve_scenario("paper-2dof-tuned")
    controller = dataclasses.replace(scenario.controller, Tc=0.1)
    arm = dataclasses.replace(scenario.arm, tau_max=(0.5, 0.5))
    short = dataclasses.replace(scenario, controller=controller, arm=arm).with_simulation(duration=0.25)
    c = CController(short, tol=TOL)
    _run(short, c)
    flags = _flags_by_time(c)
    first = min(t for t, raised in flags.items() if "SATURATED_AFTER_TC" in raised)
    assert abs(first - 0.1) < 1e-9
    assert not any("SATURATED_AFTER_TC" in raised for t, raised in flags.items() if t < 0.1 - 1e-12)
    assert c.monitor()[0]["saturated_longest"][0] >= 40


@pytest.mark.slow
@pytest.mark.parametrize("name", ["paper-2dof-tuned", "paper-2dof-load"])
def test_a_whole_run_agrees_to_1e_12_rad(name):
    """Whole 10 s runs (2000 periods of the implicit scheme): |q_C − q_Python| ≤ 1e-12 rad, in either loop.

    paper-2dof-load amplifies a one-ulp torque difference to about 5e-9 rad over its run: the agreement
    is the C step's equality with the kernel's, not the loop's insensitivity.
    """
    scenario = resolve_scenario(name)
    error, when_p, when_c, record = _agreement(scenario)
    assert when_p is None and when_c is None and error <= 1e-12
    assert _gap(simulate(scenario), record) <= 1e-12


class _Nudged(SteppedPython):
    """The Python controller (stepped loop) with its torque scaled by 1 + 2^-52 each period: one ulp."""

    name = "nudged"

    def digital_sample(self, t, q, dq, ref, state, h):
        tau, new_state, law_state = self.inner.digital_sample(t, q, dq, ref, state, h)
        return tau * (1 + 2.0 ** -52), new_state, law_state

    def digital_update(self, t, q, dq, ref, state, h):
        return self.digital_sample(t, q, dq, ref, state, h)[:2]


@pytest.mark.slow
def test_over_a_whole_sensitive_run_c_and_the_compiled_loop_differ_by_the_loops_rounding_floor():
    """paper-9dof-tuned: in the same loop C equals Python; against the compiled loop, the one-ulp floor.

    The compiled loop evaluates the arm by its own recursive Newton-Euler, the stepped loop by Pinocchio
    (equal to ~1e-15); this loop amplifies a one-ulp torque difference to about 1e-3 rad over 10 s, and
    the difference between the loops stays within three times that floor.
    """
    scenario = resolve_scenario("paper-9dof-tuned")
    error, when_p, when_c, record = _agreement(scenario)
    assert when_p is None and when_c is None and error <= 1e-12
    stepped = simulate(scenario, controller=SteppedPython(scenario))
    floor = _gap(stepped, simulate(scenario, controller=_Nudged(scenario)))
    assert floor > 1e-6  # the loop amplifies one ulp far beyond 1e-12 rad
    assert _gap(simulate(scenario), record) <= 3 * floor
