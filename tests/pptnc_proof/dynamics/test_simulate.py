"""The closed-loop simulator: batches, divergence, events, and the tuned two-joint tracking."""

import numpy as np
import pytest

from pptnc_proof.errors import DivergenceError, InputError
from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.dynamics.plant import build_plant
from pptnc_proof.dynamics.simulate import SIGNALS, simulate


def test_record_shapes_and_contents():
    """Every signal is (T, B, n) with T = round(duration/dt) + 1; q_d, tau_sat, ddq are consistent."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.2)
    record = simulate(scenario)
    assert record.t.shape == (41,) and record.t[-1] == pytest.approx(0.2)
    for key in SIGNALS:
        assert getattr(record, key).shape == (41, 1, 2), key
    np.testing.assert_allclose(record.e1, record.q - record.q_d)
    np.testing.assert_array_equal(record.tau_sat, np.clip(record.tau, -300, 300))
    arm, _ = build_plant(scenario)
    k = 17
    expected = arm.forward_dynamics(record.q[k], record.dq[k], record.tau_sat[k] - record.tau_d[k])
    np.testing.assert_allclose(record.ddq[k], expected, rtol=1e-12)
    assert record.joint(1)["q"].shape == (41,)


@pytest.mark.parametrize("mode", ["continuous", "digital"])
def test_batch_equals_single_runs(mode):
    """A batch of three trajectories gives, member by member, bit-identical single-trajectory records."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.5, mode=mode)
    q0 = np.array([[0.0, 0.4], [0.1, 0.3], [0.25, 0.15]])
    dq0 = np.array([[0.0, 0.0], [0.1, 0.0], [0.0, -0.1]])
    batch = simulate(scenario, batch_initial=(q0, dq0))
    for b in range(3):
        single = simulate(scenario, batch_initial=(q0[b:b + 1], dq0[b:b + 1]))
        for key in ("q", "dq", "tau", "sigma_hat", "eta"):
            np.testing.assert_array_equal(getattr(batch, key)[:, b], getattr(single, key)[:, 0], err_msg=key)


def test_published_gains_overflow_with_partial_record():
    """Paper gains, continuous RK4 at 2e-5 s: DivergenceError naming time and joint, partial record kept."""
    scenario = resolve_scenario("paper-2dof").with_simulation(mode="continuous", dt=2e-5, duration=1e-3)
    with pytest.raises(DivergenceError) as info:
        simulate(scenario)
    error = info.value
    assert 0 < error.time < 1e-3 and error.joint in (0, 1)
    assert f"joint {error.joint + 1}" in error.message and "t = " in error.message
    partial = error.partial
    assert partial.diverged["time"] == error.time
    assert partial.t[-1] <= error.time and np.isfinite(partial.q).all()


def test_dq_max_divergence_names_batch_member():
    """|dq| beyond [simulation] dq_max stops the run and names the joint and trajectory."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.5, dq_max=0.5)
    q0 = np.array([[1.25 - 1.05, 0.2], [0.0, 0.4]])
    with pytest.raises(DivergenceError, match="dq_max") as info:
        simulate(scenario, batch_initial=(q0, np.zeros((2, 2))))
    assert "trajectory" in info.value.message
    assert info.value.partial.q.shape[1:] == (2, 2)


def test_load_change_event_switches_the_arm():
    """After t = 5 s the paper-2dof-load record follows the arm with m2 = 3 kg."""
    scenario = resolve_scenario("paper-2dof-load").with_simulation(duration=5.1)
    record = simulate(scenario, keep=("q", "dq", "ddq", "tau_sat", "tau_d"))
    _, events = build_plant(scenario)
    heavy = events[0][1]
    k = -2
    expected = heavy.forward_dynamics(record.q[k], record.dq[k], record.tau_sat[k] - record.tau_d[k])
    np.testing.assert_allclose(record.ddq[k], expected, rtol=1e-12)
    assert record.tau is None


@pytest.mark.parametrize("mode, bound", [("continuous", 3e-3), pytest.param("digital", 1e-3, marks=pytest.mark.slow)])
def test_tuned_two_joint_tracks(mode, bound):
    """paper-2dof-tuned at dt = 5 ms: |e1| stays below the bound for 4 <= t <= 6 s (measured 2.15e-3 rad
    continuous RK4, 6.5e-4 rad digital) and the torque saturates less than 5 % of the time."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=6.0, mode=mode)
    record = simulate(scenario, keep=("e1", "tau"))
    after = record.t >= 4.0
    assert np.abs(record.e1[after]).max() < bound
    assert np.mean(np.abs(record.tau) >= 300.0) < 0.05


def test_bad_keep_and_initial_state():
    """Unknown signal names and mis-shaped initial states are InputErrors."""
    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.1)
    with pytest.raises(InputError, match="unknown signal"):
        simulate(scenario, keep=("q", "qq"))
    with pytest.raises(InputError, match="initial"):
        simulate(scenario, batch_initial=(np.zeros((2, 3)), np.zeros((2, 3))))


# ------------------------------------------------------------------ optimised path vs a plain transcription
#
# The simulator's hot path folds constants, expands the RBF distances, solves the backward-Euler
# equations in closed form / with certified Newton and skips per-stage input checks. The
# transcription below does none of that: the sympy law lambdified (numpy) as the oracle of each formula,
# RBFNetwork.norm2 on the full Z, scipy's brentq for the backward-Euler equations, the arm's
# checked forward_dynamics and RK4 written out. Both must agree to 1e-9 (relative to each signal's
# range). Horizons: the digital two-joint and Sect. 5 loops are contracting, so rounding differences
# stay ~1e-13 for seconds; the continuous two-joint loop (0.4 s) and the published nine-joint gains
# (0.15 s) chatter and amplify any rounding difference ~10x every few steps (a 1e-16 change of q(0)
# reaches 1e-3 within 3 s with either implementation), so they are compared before that takes over.

from scipy.optimize import brentq  # noqa: E402

from pptnc_proof.theory.law import law as symbolic_law  # noqa: E402
from pptnc_proof.input.params import per_joint  # noqa: E402
from pptnc_proof.dynamics.network import RBFNetwork, network_input  # noqa: E402
from pptnc_proof.input.reference import Reference, ReferenceSample  # noqa: E402
from pptnc_proof.theory.theorem import theorem_constants  # noqa: E402


def _brent_root(f, target):
    """The root of the increasing odd-signed equation f(x) = target by bracketing (brentq to ~1 ulp)."""
    if target == 0:
        return 0.0
    hi = abs(target) + 1.0
    lo, hi = (0.0, hi) if target > 0 else (-hi, 0.0)
    return brentq(lambda x: f(x) - target, lo, hi, xtol=1e-300, rtol=8.9e-16, maxiter=500)


def _transcribed_controls(scenario, n):
    """Per-step closures of the plain PPTNC transcription (25)-(37) with scalar backward Euler."""
    p = scenario.controller
    s = theorem_constants(p).s
    k1, k2, c1, c2 = (np.asarray(per_joint(getattr(p, key), n)) for key in ("k1", "k2", "c1", "c2"))
    network = RBFNetwork.from_params(scenario.network)

    L = symbolic_law(p.eta_drive, p.s0 > 0)
    term = {name: L.numeric(name) for name in ("s2", "kappa_eta", "tau", "g_tau", "sat_tau", "sigma_hat_dot",
                                               "eta_dot")}
    gains = dict(s=s, k1=k1, k2=k2, c1=c1, c2=c2, l1=p.l1, l2=p.l2, a=p.a, lam=p.lam, r1=p.r1, r2=p.r2, s0=p.s0)

    def evaluate(q, dq, ref, sigma_hat, eta, tau_max):
        psi2 = network.norm2(network_input(q, dq, ref.q_d, ref.dq_d, ref.ddq_d))[:, None]
        values = dict(gains, e1=q - ref.q_d, x2=dq, dy_d=ref.dq_d, eta=eta, sigma_hat=sigma_hat, psi2=psi2,
                      tau_max=tau_max)
        s2, kappa, tau = term["s2"](**values), term["kappa_eta"](**values), term["tau"](**values)
        values["tau"] = tau
        drive = term["g_tau"](**values) if p.eta_drive == "g" else term["sat_tau"](**values)
        return (tau, drive, kappa, psi2, s2, term["sigma_hat_dot"](**values),
                term["eta_dot"](**values))

    def implicit_eta(q, dq, ref, sigma_hat, eta, tau_max, h):
        """η_{k+1} of the implicit scheme, entry by entry: brentq on x − η_k − h η̇(x) over [A, η_L]."""
        new_eta = np.empty_like(eta)
        for (b, i), value in np.ndenumerate(eta):
            def G(x, b=b, i=i):
                trial = eta[b:b + 1].copy()
                trial[0, i] = x
                rate = evaluate(q[b:b + 1], dq[b:b + 1], ref, sigma_hat[b:b + 1], trial, tau_max)[6]
                return x - value - h * rate[0, i]

            eta_L = _brent_root(lambda x: x + h * s * (k2[i] * np.sign(x) * np.sqrt(abs(x)) + c2[i] / 2 * x ** 3),
                                value)
            A = evaluate(q[b:b + 1], dq[b:b + 1], ref, sigma_hat[b:b + 1], np.zeros_like(eta[b:b + 1]),
                         tau_max)[4][0, i]  # s2 at η = 0 is A
            lo, hi = sorted((A, eta_L))
            g_lo, g_hi = G(lo), G(hi)
            if g_lo == 0 or g_hi == 0 or g_lo * g_hi > 0:
                new_eta[b, i] = lo if abs(g_lo) <= abs(g_hi) else hi
            else:
                new_eta[b, i] = brentq(G, lo, hi, xtol=1e-300, rtol=8.9e-16, maxiter=500)
        return new_eta

    def backward_euler(sigma_hat, eta, s2, psi2, tau, drive, h):
        new_sigma, new_eta = np.empty_like(sigma_hat), np.empty_like(eta)
        for (b, i), value in np.ndenumerate(sigma_hat):
            target = value + h * p.lam / (2 * p.a ** 2) * s2[b, i] ** 2 * psi2[b, 0]
            new_sigma[b, i] = _brent_root(lambda x: x + h * s * (p.r1 * x + p.r2 / p.lam * x ** 3), target)
            target = eta[b, i] + h * (drive[b, i] - tau[b, i])
            new_eta[b, i] = _brent_root(
                lambda x: x + h * s * (k2[i] * np.sign(x) * np.sqrt(abs(x)) + c2[i] / 2 * x ** 3), target)
        return new_sigma, new_eta

    return evaluate, backward_euler, implicit_eta


def _transcribed_run(scenario, q0, dq0):
    """(e1, tau, sigma_hat, eta) per step, each (T, B, n), of the plain transcription of the simulator."""
    arm, events = build_plant(scenario)
    n, sim = arm.n, scenario.simulation
    steps, h = int(round(sim.duration / sim.dt)), sim.dt
    m = sim.substeps if sim.mode == "digital" else 1
    reference = Reference.from_scenario(scenario, n)
    evaluate, backward_euler, implicit_eta = _transcribed_controls(scenario, n)
    implicit = sim.mode == "digital" and sim.eta_update == "implicit"
    q, dq = np.array(q0, dtype=float), np.array(dq0, dtype=float)
    sigma_hat = np.full(q.shape, scenario.controller.sigma_hat0)
    eta = np.full(q.shape, scenario.controller.eta0)
    rows = []

    def ref_at(t):
        qd, dqd, ddqd = reference.sample(t).q_d, reference.sample(t).dq_d, reference.sample(t).ddq_d
        return ReferenceSample(qd, dqd, ddqd)

    for k in range(steps + 1):
        t = k * h
        current = arm
        for time, changed in events:
            if (k + 0.5) * h > time:
                current = changed
        if implicit:  # η of the instant whose torque is applied, then the law at it
            eta = implicit_eta(q, dq, ref_at(t), sigma_hat, eta, current.tau_max, h)
        tau, drive, kappa, psi2, s2, sigma_dot, eta_rate = evaluate(q, dq, ref_at(t), sigma_hat, eta,
                                                                    current.tau_max)
        rows.append((q - ref_at(t).q_d, tau, sigma_hat.copy(), eta.copy()))
        if k == steps:
            break
        if sim.mode == "digital":
            applied = np.clip(tau, -current.tau_max, current.tau_max)
            hs = h / m
            for i in range(m):
                t0 = t + i * hs
                f = [applied - reference.disturbance(t0 + c * hs) for c in (0.0, 0.5, 0.5, 1.0)]
                a1 = current.forward_dynamics(q, dq, f[0])
                a2 = current.forward_dynamics(q + hs / 2 * dq, dq + hs / 2 * a1, f[1])
                a3 = current.forward_dynamics(q + hs / 2 * (dq + hs / 2 * a1), dq + hs / 2 * a2, f[2])
                a4 = current.forward_dynamics(q + hs * (dq + hs / 2 * a2), dq + hs * a3, f[3])
                v2, v3, v4 = dq + hs / 2 * a1, dq + hs / 2 * a2, dq + hs * a3
                q, dq = q + hs / 6 * (dq + 2 * v2 + 2 * v3 + v4), dq + hs / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
            if implicit:  # σ̂ with the s2 of that instant; η already advanced
                sigma_hat = backward_euler(sigma_hat, eta, s2, psi2, tau, drive, h)[0]
            else:
                sigma_hat, eta = backward_euler(sigma_hat, eta, s2, psi2, tau, drive, h)
        else:
            def rate(tc, x):
                qs, dqs, sig, et = np.split(x, 4, axis=1)
                out = evaluate(qs, dqs, ref_at(tc), sig, et, current.tau_max)
                torque = np.clip(out[0], -current.tau_max, current.tau_max) - reference.disturbance(tc)
                return np.concatenate((dqs, current.forward_dynamics(qs, dqs, torque), out[5], out[6]), axis=1)

            x = np.concatenate((q, dq, sigma_hat, eta), axis=1)
            r1 = rate(t, x)
            r2 = rate(t + h / 2, x + h / 2 * r1)
            r3 = rate(t + h / 2, x + h / 2 * r2)
            r4 = rate(t + h, x + h * r3)
            q, dq, sigma_hat, eta = np.split(x + h / 6 * (r1 + 2 * r2 + 2 * r3 + r4), 4, axis=1)
    return tuple(np.array([row[i] for row in rows]) for i in range(4))


@pytest.mark.parametrize("name, changes, batch", [
    pytest.param("paper-2dof-tuned", dict(duration=3.0, eta_update="held"), 1, marks=pytest.mark.slow),
    ("paper-2dof-tuned", dict(duration=1.0, eta_update="held"), 5),
    pytest.param("paper-2dof-tuned", dict(duration=1.0, eta_update="implicit"), 1, marks=pytest.mark.slow),
    ("paper-2dof-tuned", dict(duration=0.3, eta_update="implicit"), 5),
    ("paper-2dof-tuned", dict(duration=0.4, mode="continuous"), 1),
    pytest.param("paper-2dof-load", dict(duration=5.5, eta_update="held"), 1, marks=pytest.mark.slow),
    ("paper-9dof", dict(duration=0.15), 1),
    ("paper-experiment-tuned", dict(duration=1.0), 1),
])
def test_optimised_simulator_equals_plain_transcription(name, changes, batch):
    """simulate() (fast path) gives the e1, tau, sigma_hat, eta of a plain transcription of the
    scenario's loop (formula functions, full-Z RBF norm, brentq backward Euler, checked arm calls)
    to 1e-9 of each signal's range, single runs and a batch of 5 starts, digital and continuous."""
    scenario = resolve_scenario(name).with_simulation(**changes)
    n = build_plant(scenario)[0].n
    spread = 0.1 if batch > 1 else 0.0  # a batch: starts within +-0.1 of the scenario's
    rng = np.random.default_rng(5)
    q0 = np.asarray(scenario.initial.q, dtype=float) + rng.uniform(-spread, spread, (batch, n))
    dq0 = np.asarray(scenario.initial.dq, dtype=float) + rng.uniform(-spread, spread, (batch, n))
    record = simulate(scenario, batch_initial=(q0, dq0), keep=("e1", "tau", "sigma_hat", "eta"))
    expected = _transcribed_run(scenario, q0, dq0)
    for key, want in zip(("e1", "tau", "sigma_hat", "eta"), expected):
        got = getattr(record, key)
        assert got.shape == want.shape, key
        scale = max(np.abs(want).max(), 1e-300)
        assert np.abs(got - want).max() <= 1e-9 * scale, (key, np.abs(got - want).max() / scale)


class _ProtocolOnly:
    """The PPTNC law behind the bare controller protocol (no digital_update / stage_derivative / diagnostics)."""

    def __init__(self, inner):
        self.inner, self.n, self.n_states, self.name = inner, inner.n, inner.n_states, inner.name

    def initial_state(self, batch):
        return self.inner.initial_state(batch)

    def derivative(self, t, q, dq, ref, state):
        return self.inner.derivative(t, q, dq, ref, state)

    def digital_step(self, t, q, dq, ref, state, h):
        return self.inner.digital_step(t, q, dq, ref, state, h)


@pytest.mark.parametrize("mode, scheme", [("digital", "held"), ("digital", "implicit"), ("digital", "explicit"),
                                          ("continuous", "held")])
def test_rebuilt_diagnostics_equal_per_step_ones(mode, scheme):
    """The compiled loop's record (diagnostics rebuilt after the run) equals what the stepped loop of the bare
    protocol reports at every step with the same law, for every signal, batch of 3, for each digital scheme (the
    implicit one stores the state its torque comes from): to 1e-9 of each signal's range — the two loops
    differ only in the arm's arithmetic (recursive Newton-Euler in the kernel, the closed form in numpy)."""
    from pptnc_proof.dynamics.controller import PPTNCController

    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.5 if scheme != "explicit" else 0.02,
                                                                    mode=mode, eta_update=scheme)
    arm, _ = build_plant(scenario)
    q0 = np.array([[0.0, 0.4], [0.1, 0.3], [0.25, 0.15]])
    dq0 = np.array([[0.0, 0.0], [0.1, 0.0], [0.0, -0.1]])
    lean = simulate(scenario, batch_initial=(q0, dq0))
    bare = simulate(scenario, batch_initial=(q0, dq0), controller=_ProtocolOnly(
        PPTNCController(scenario.controller, scenario.network, arm.tau_max, arm.n,
                        s=theorem_constants(scenario.controller).s, eta_update=scheme)))
    for key in SIGNALS:
        got, want = getattr(lean, key), getattr(bare, key)
        assert got.shape == want.shape, key
        scale = max(np.nanmax(np.abs(want)), 1e-300)
        assert np.nanmax(np.abs(got - want)) <= 1e-9 * scale, (key, np.nanmax(np.abs(got - want)) / scale)
