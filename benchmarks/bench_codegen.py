"""Accuracy and cost of the generated C controller (prints measurements; not a test).

Run: ``python benchmarks/bench_codegen.py [--states 100000] [--states-9dof 12000] [--write]``
(about 2 CPU minutes at the defaults, most of it the 50-digit evaluation; ``--states 20000
--states-9dof 2400`` takes about a third).

1. **Accuracy.** For paper-2dof-tuned and paper-9dof-tuned, random
   controller inputs (default 10⁵ states of the two-joint scenario, 2·10⁵
   joint torques, and 12 000 of the nine-joint one, 1.08·10⁵ joint
   torques): ``q, q̇, y_d, ẏ_d,
   ÿ_d, σ̂, η`` per joint, each of random sign, magnitudes log-uniform over
   ``[1e-3, 3]`` (``σ̂`` nonnegative), so that every branch of the law is
   taken with both signs (sig^{1/2} of e1, η and s2; the sign of the
   torque) and the torque is saturated (``|τ| ≥ τ_max``) in part of the
   states and not in the rest (the counts are printed). The generated step
   (the C ``update`` of the held η scheme, whose applied torque is the law
   (36) at the sample) is compared with the toolkit's sympy law
   (:mod:`pptnc_proof.theory.law`, the term ``tau`` with ``‖Ψ‖²`` of the
   network) evaluated in mpmath at 50 significant digits on the same
   inputs (the float64 inputs taken as exact). Printed: the largest error
   in ulps of the exact torque (``|τ_C − τ| / ulp(τ)``), the median and the
   99.9th percentile, per scenario and per class (saturated or not). The
   largest errors sit where ``s2 = x2 − ẏ_d − ξ1 − η`` cancels (the law is
   ill-conditioned there: its float64 inputs' own rounding moves τ that
   much); the error relative to that conditioning is printed too:
   ``|τ_C − τ| / (|∂τ/∂s2| · eps · (|x2| + |ẏ_d| + |ξ1| + |η|) + ulp(τ))``.
2. **Cost.** The time of one control step per scenario and scheme (held,
   implicit), along the scenario's own closed-loop run (every period's
   inputs logged from the run, then replayed): inside C, every period in
   one batch call (no Python per step), monitor included; side by side, the
   compiled kernel's period (``kernel.digital_rows`` through
   ``PPTNCController.digital_sample``) on the same inputs in one batch call
   (no monitor), and the Python controller's ``digital_update`` one period at
   a time (the stepped simulator's per-step call, a compiled call from
   Python), with the ratios. Best of 5 (C, kernel) and 3 (per-step) rounds of
   CPU time (the machine is shared; wall time would count waiting).

The generated step is the kernel's arithmetic bit for bit (tests compare
them at random states), so the accuracy printed is the kernel's too.

``--write`` stores the numbers in ``pptnc_proof/data/codegen_accuracy.json``,
which ``pptnc codegen`` quotes in every generated header.
"""

import argparse
import ctypes
import datetime
import json
import math
import platform
import statistics
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ("paper-2dof-tuned", "paper-9dof-tuned")


def random_inputs(rng, rows, n, tau_max):
    """Random controller inputs: random signs, log-uniform magnitudes in [1e-3, 3] (σ̂ ≥ 0)."""
    def signed(shape):
        return rng.choice((-1.0, 1.0), size=shape) * np.exp(rng.uniform(math.log(1e-3), math.log(3.0), size=shape))

    q, dq, q_d, dq_d, ddq_d, eta = (signed((rows, n)) for _ in range(6))
    sigma = np.abs(signed((rows, n)))
    return q, dq, q_d, dq_d, ddq_d, np.concatenate([sigma, eta], axis=1)


def exact_tau(scenario, controller, rows, tau_c, digits=50):
    """The sympy law's τ (36) at each row in mpmath at ``digits`` digits, with ‖Ψ‖² of the network.

    Also the conditioning ``|∂τ/∂s2| · eps · (|x2| + |ẏ_d| + |ξ1| + |η|)`` where the C torque ``tau_c`` is
    more than 4 ulp away (0 elsewhere).
    """
    import mpmath
    import sympy as sp

    from pptnc_proof.dynamics.network import RBFNetwork
    from pptnc_proof.input.params import per_joint
    from pptnc_proof.theory.law import law

    c = scenario.controller
    L = law(c.eta_drive, float(c.s0) > 0)
    S = L.symbols
    n = controller.n
    net = RBFNetwork.from_params(scenario.network)
    mpmath.mp.dps = digits
    args = [S.e1, S.x2, S.dy_d, S.eta, S.sigma_hat, S.psi2, S.s, S.k1, S.k2, S.c1, S.c2, S.l1, S.l2, S.a,
            S.tau_max, S.s0]
    tau_f = sp.lambdify(args, L["tau"].expr, modules="mpmath", cse=True)
    xi1_f = sp.lambdify(args, L["xi1"].expr, modules="mpmath", cse=True)
    s2s = sp.Symbol("s2s", real=True)
    slope = sp.diff(L.tau(s2s, S.sigma_hat, S.psi2, S.eta), s2s)  # dτ/ds2 of (36)-(37)
    slope = slope.replace(sp.DiracDelta, lambda *a: 0).replace(
        lambda e: isinstance(e, sp.Derivative), lambda e: 0)
    dtau = sp.lambdify(args, slope.subs(s2s, L["s2"].expr), modules="mpmath", cse=True)
    gains = {key: per_joint(getattr(c, key), n) for key in ("k1", "k2", "c1", "c2")}
    tau_max = controller.python.tau_max
    mp = mpmath.mpf
    q, dq, q_d, dq_d, ddq_d, state = rows
    out = np.empty(q.shape)
    cond = np.zeros(q.shape)
    width2 = mp(net.width) ** 2
    for r in range(q.shape[0]):
        Z = [mp(float(v)) for v in np.concatenate([q[r], dq[r], q_d[r], dq_d[r], ddq_d[r]])]
        z_sum, z_norm2, m = mpmath.fsum(Z), mpmath.fsum(z * z for z in Z), len(Z)
        # ||Z - c 1||^2 = ||Z||^2 - 2 c sum Z + m c^2 (exact algebra; at 50 digits)
        psi2 = mpmath.fsum(mpmath.exp(-2 * (z_norm2 - 2 * cj * z_sum + m * cj * cj) / width2)
                           for cj in (mp(c) for c in net.centers))
        for i in range(n):
            values = [mp(float(q[r, i] - 0.0)) - mp(float(q_d[r, i])), mp(float(dq[r, i])), mp(float(dq_d[r, i])),
                      mp(float(state[r, n + i])), mp(float(state[r, i])), psi2, mp(controller.generated.details["s"]),
                      mp(gains["k1"][i]), mp(gains["k2"][i]), mp(gains["c1"][i]), mp(gains["c2"][i]), mp(c.l1),
                      mp(c.l2), mp(c.a), mp(float(tau_max[i])), mp(float(c.s0))]
            t = tau_f(*values)
            out[r, i] = float(t)
            if abs(float(t) - tau_c[r, i]) > 4 * math.ulp(abs(float(t))):  # the conditioning, where it matters
                scale = abs(values[1]) + abs(values[2]) + abs(xi1_f(*values)) + abs(values[3])
                cond[r, i] = float(abs(dtau(*values)) * scale * mp(2) ** -52)
    return out, cond


def accuracy(name, states, seed=0):
    """Largest / median / 99.9 % error in ulps of the C torque against the 50-digit sympy law."""
    from pptnc_proof.analysis.codegen.sil import CController
    from pptnc_proof.input.reference import ReferenceSample
    from pptnc_proof.input.scenarios import resolve_scenario

    scenario = resolve_scenario(name).with_simulation(eta_update="held")
    controller = CController(scenario)
    rng = np.random.default_rng(seed)
    rows = random_inputs(rng, states, controller.n, controller.python.tau_max)
    q, dq, q_d, dq_d, ddq_d, state = rows
    tau_c, _, _ = controller.update(q, dq, ReferenceSample(q_d, dq_d, ddq_d), state)
    exact, cond = exact_tau(scenario, controller, rows, tau_c)
    ulp = np.vectorize(math.ulp)(np.abs(exact))
    errors = np.abs(tau_c - exact) / ulp
    relative = np.abs(tau_c - exact) / (cond + ulp)
    saturated = np.abs(exact) >= controller.python.tau_max
    report = {"scenario": name, "n": controller.n, "states": int(states), "scheme": "held",
              "max_ulp": float(errors.max()), "median_ulp": float(np.median(errors)),
              "p999_ulp": float(np.quantile(errors, 0.999)), "max_conditioned": float(relative.max()),
              "saturated": int(saturated.sum()), "unsaturated": int((~saturated).sum()),
              "max_ulp_saturated": float(errors[saturated].max()) if saturated.any() else None,
              "max_ulp_unsaturated": float(errors[~saturated].max()) if (~saturated).any() else None,
              "signs": {"e1<0": int((q - q_d < 0).sum()), "e1>0": int((q - q_d > 0).sum()),
                        "eta<0": int((state[:, controller.n:] < 0).sum()), "eta>0": int((state[:, controller.n:] > 0).sum()),
                        "tau<0": int((exact < 0).sum()), "tau>0": int((exact > 0).sum())}}
    return report, controller


def _closed_loop_rows(scenario, controller):
    """The controller inputs ``(q, q̇, reference, state)`` of every period of the scenario's own run."""
    from pptnc_proof.dynamics.simulate import simulate
    from pptnc_proof.input.reference import ReferenceSample

    logged = []
    sample = controller.digital_sample

    def logging_sample(t, q, dq, ref, state, h):
        logged.append((np.array(q[0]), np.array(dq[0]), np.array(ref.q_d), np.array(ref.dq_d), np.array(ref.ddq_d),
                       np.array(state[0])))
        return sample(t, q, dq, ref, state, h)

    controller.digital_sample = logging_sample
    try:
        simulate(scenario, controller=controller, keep=("e1",))
    finally:
        del controller.digital_sample
    q, dq, q_d, dq_d, ddq_d, state = (np.array([row[k] for row in logged]) for k in range(6))
    return q, dq, ReferenceSample(q_d, dq_d, ddq_d), state


def _best(function, rounds=5):
    """Best CPU time (``time.process_time``: the machine is shared) of ``rounds`` calls."""
    best = math.inf
    for _ in range(rounds):
        start = time.process_time()
        function()
        best = min(best, time.process_time() - start)
    return best


def step_cost(name, scheme):
    """µs per control step along the scenario's own closed-loop run: C (one batch call) and Python side by side.

    Every period's inputs are logged from the scenario's run (its own duration) with the C controller in the
    loop, then replayed: through the C step with its monitor (all periods in one call, so no Python per
    step), and through the Python controller's ``digital_update`` period by period (the simulator's call).
    """
    from pptnc_proof.analysis.codegen.sil import CController
    from pptnc_proof.input.reference import ReferenceSample
    from pptnc_proof.input.scenarios import resolve_scenario

    scenario = resolve_scenario(name).with_simulation(eta_update=scheme, sigma_update=scheme)
    controller = CController(scenario)
    q, dq, ref, state = _closed_loop_rows(scenario, controller)
    steps = q.shape[0]

    controller.initial_state(steps)

    def c_steps():
        controller._last = None
        controller.digital_sample(-1.0, q, dq, ref, state, controller.h)

    c_us = _best(c_steps) / steps * 1e6
    python = controller.python
    take = range(0, steps, max(1, steps // 400))

    def python_steps():
        for k in take:
            row = ReferenceSample(ref.q_d[k], ref.dq_d[k], ref.ddq_d[k])
            python.digital_update(0.0, q[k:k + 1], dq[k:k + 1], row, state[k:k + 1], controller.h)

    py_us = _best(python_steps, 3) / len(take) * 1e6

    def kernel_steps():
        python.digital_sample(0.0, q, dq, ref, state, controller.h)

    kernel_steps()  # compiled (or loaded from numba's cache) outside the timing
    kernel_us = _best(kernel_steps) / steps * 1e6
    return {"scenario": name, "scheme": scheme, "n": controller.n, "steps": int(steps), "c_us": c_us,
            "kernel_us": kernel_us, "python_us": py_us, "ratio": py_us / c_us, "kernel_ratio": kernel_us / c_us}


def main(argv=None):
    """Measure and print; with ``--write`` store the accuracy file."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states", type=int, default=100_000, help="random states of the two-joint scenario")
    parser.add_argument("--states-9dof", type=int, default=12_000,
                        help="random states of the nine-joint scenario (12 000 x 9 = 108 000 joint torques)")
    parser.add_argument("--write", action="store_true")
    args = parser.parse_args(argv)
    rows = []
    for name in SCENARIOS:
        start = time.perf_counter()
        report, _ = accuracy(name, args.states if name == SCENARIOS[0] else args.states_9dof)
        costs = [step_cost(name, scheme) for scheme in ("held", "implicit")]
        report["step_us"] = max(c["c_us"] for c in costs)
        report["costs"] = costs
        report["per_step_note"] = ("the slower of the held and implicit schemes, monitor included, averaged "
                                   "along the scenario's own run; " + ", ".join(
                                       f"{c['scheme']} {c['c_us']:.3g} us, compiled kernel in one batch "
                                       f"{c['kernel_us']:.3g} us, per-step call from Python {c['python_us']:.3g} us"
                                       for c in costs))
        rows.append(report)
        print(json.dumps(report, indent=1), f"({time.perf_counter() - start:.0f} s)", flush=True)
    if args.write:
        from pptnc_proof import __version__
        from pptnc_proof.analysis.codegen.generate import ACCURACY_FILE
        from pptnc_proof.output import atomic_write_text
        from pptnc_proof.paths import DATA_DIR

        data = {"version": __version__, "date": datetime.date.today().isoformat(),
                "machine": f"{platform.machine()}, {platform.processor() or platform.system()}", "rows": rows}
        print("wrote", atomic_write_text(DATA_DIR / ACCURACY_FILE, json.dumps(data, indent=1) + "\n"))


if __name__ == "__main__":
    main()
