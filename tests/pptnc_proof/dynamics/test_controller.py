"""The PPTNC controller (25)-(37)/(64) [recon]: the compiled law against a direct scalar transcription."""

import math
from dataclasses import replace

import numpy as np
import pytest

from pptnc_proof.dynamics.controller import PPTNCController
from pptnc_proof.dynamics.law_generated import xi1_slope_array
from pptnc_proof.input.reference import ReferenceSample
from pptnc_proof.input.scenarios import resolve_scenario

S = 43.83  # about gamma/Tc of Sect. 4.1 (value irrelevant to the identities checked)


def _sig(x, a):
    return math.copysign(abs(x) ** a, x)


def _scalar_law(p, centers, width, tau_max, k1, k2, c1, c2, q, dq, qd, dqd, ddqd, sigma_hat, eta, i, s):
    """Joint i of the reconstructed law (25)-(37) / (64) (docs/reconstruction.md), written out with the math module, one number at a time."""
    Z = list(q) + list(dq) + list(qd) + list(dqd) + list(ddqd)
    psi2 = sum(math.exp(-sum((z - c) ** 2 for z in Z) / width ** 2) ** 2 for c in centers)
    e1 = q[i] - qd[i]
    bar1 = s * (k1 * _sig(e1, 0.5) + c1 / 2 * e1 ** 3)
    xi1 = -bar1 * math.tanh(e1 * bar1 / p.l1)
    s2 = dq[i] - dqd[i] - xi1 - eta
    kappa = s * (k2 * _sig(eta, 0.5) + c2 / 2 * eta ** 3)
    root = _sig(s2, 0.5) if p.s0 == 0 else s2 * (s2 ** 2 + p.s0 ** 2) ** -0.25
    bar2 = s * (k2 * root + c2 / 2 * s2 ** 3) + sigma_hat * s2 * psi2 / (2 * p.a ** 2) + 1.5 * s2 + kappa
    tau = -bar2 * math.tanh(s2 * bar2 / p.l2)
    sig_dot = p.lam / (2 * p.a ** 2) * s2 ** 2 * psi2 - s * (p.r1 * sigma_hat + p.r2 / p.lam * sigma_hat ** 3)
    drive = tau_max * math.tanh(tau / tau_max) if p.eta_drive == "g" else max(-tau_max, min(tau_max, tau))
    return tau, sig_dot, -kappa + drive - tau


@pytest.mark.parametrize("s0, drive", [(0.0, "g"), (0.05, "g"), (0.0, "sat")])
def test_law_matches_scalar_transcription(s0, drive):
    """tau, dsigma_hat/dt, deta/dt agree with the scalar formulas for random states and per-joint gains, every
    pair of gains different (k1 ≠ k2, c1 ≠ c2, l1 ≠ l2, r1 ≠ r2 ≠ λ, per joint too), so a swap shows."""
    scenario = resolve_scenario("paper-2dof-tuned")
    params = replace(scenario.controller, k1=(0.3, 0.5), k2=(5.0, 3.0), c1=(0.2, 0.4), c2=(0.23, 0.11), l1=0.013,
                     l2=0.021, r1=0.1, r2=0.17, lam=0.07, a=2.3, s0=s0, eta_drive=drive)
    tau_max = np.array([300.0, 250.0])
    ctrl = PPTNCController(params, scenario.network, tau_max, 2, s=S)
    rng = np.random.default_rng(7)
    ref = ReferenceSample(np.array([0.2, -0.1]), np.array([0.5, 0.0]), np.array([-1.0, 0.3]))
    # far from the reference (tanh saturated) and near it (errors 1e-6..1e-2 rad, where the smoothing widths
    # l1, l2 decide the numbers), both signs
    near = lambda size: 10.0 ** rng.uniform(-6, -2, size) * rng.choice((-1.0, 1.0), size)  # noqa: E731
    q = np.vstack([rng.normal(size=(6, 2)), ref.q_d + near((10, 2))])
    dq = np.vstack([rng.normal(size=(6, 2)), ref.dq_d + near((10, 2))])
    eta = np.vstack([rng.normal(scale=0.5, size=(6, 2)), near((10, 2))])
    B = q.shape[0]
    state = np.column_stack([rng.uniform(0, 3, (B, 2)), eta])
    out = ctrl.derivative(0.0, q, dq, ref, state)
    for b in range(B):
        for i in range(2):
            tau, sig_dot, eta_dot = _scalar_law(
                params, ctrl.network.centers, 6.0, tau_max[i], params.k1[i], params.k2[i], params.c1[i],
                params.c2[i], q[b], dq[b], ref.q_d, ref.dq_d, ref.ddq_d, state[b, i], state[b, 2 + i], i, S)
            assert out.tau[b, i] == pytest.approx(tau, rel=1e-11, abs=1e-9)
            assert out.state_dot[b, i] == pytest.approx(sig_dot, rel=1e-11, abs=1e-9)
            assert out.state_dot[b, 2 + i] == pytest.approx(eta_dot, rel=1e-11, abs=1e-9)


def test_digital_step_holds_the_same_torque():
    """digital_step of the held scheme commands the tau of derivative() at the same state (ZOH at the period
    start); the implicit scheme holds the tau of derivative() at its law state [sigma_hat_k, eta_{k+1}]."""
    scenario = resolve_scenario("paper-2dof")
    implicit = PPTNCController(scenario.controller, scenario.network, [300.0, 300.0], 2, s=S, eta_update="implicit")
    rng = np.random.default_rng(3)
    q, dq = rng.normal(size=(4, 2)), rng.normal(size=(4, 2))
    state = np.abs(rng.normal(size=(4, 4)))
    ref = ReferenceSample(np.zeros(2), np.zeros(2), np.zeros(2))
    tau, _, used = implicit.digital_sample(0.0, q, dq, ref, state, 0.005)
    np.testing.assert_array_equal(tau, implicit.derivative(0.0, q, dq, ref, used).tau)
    ctrl = PPTNCController(scenario.controller, scenario.network, [300.0, 300.0], 2, s=S, eta_update="held")
    rng = np.random.default_rng(3)
    q, dq = rng.normal(size=(4, 2)), rng.normal(size=(4, 2))
    state = np.abs(rng.normal(size=(4, 4)))
    ref = ReferenceSample(np.zeros(2), np.zeros(2), np.zeros(2))
    out, new = ctrl.digital_step(0.0, q, dq, ref, state, 0.005)
    np.testing.assert_array_equal(out.tau, ctrl.derivative(0.0, q, dq, ref, state).tau)
    assert new.shape == (4, 4) and np.isfinite(new).all()


def test_xi1_derivative_matches_finite_difference():
    """d(xi1)/dt of (26)-(27) equals a central difference along e1(t) = e0 + v t, and is 0 at e1 = 0."""
    k1, c1, l1 = np.array([0.3]), np.array([0.2]), 0.01
    e0 = np.array([[0.37], [-0.02], [1e-5]])
    v = np.array([[0.8], [-1.3], [2.0]])

    def xi1(e):
        bar = S * (k1 * np.sign(e) * np.sqrt(np.abs(e)) + c1 / 2 * e ** 3)
        return -bar * np.tanh(e * bar / l1)

    step = 1e-7
    numeric = (xi1(e0 + v * step) - xi1(e0 - v * step)) / (2 * step)
    np.testing.assert_allclose(xi1_slope_array(e0, S, k1, c1, l1) * v, numeric, rtol=1e-5)
    assert xi1_slope_array(np.zeros((1, 1)), S, k1, c1, l1)[0, 0] == 0.0


# ---------------------------------------------------------------- per-member parameters


_DESIGNS = [dict(k1=(0.3, 0.4), k2=(5.0, 4.0), c1=(0.2, 0.3), c2=(0.2, 0.25), l1=0.01, l2=0.02, a=2.0, lam=0.1),
            dict(k1=(0.2, 0.2), k2=(3.0, 6.0), c1=(0.5, 0.3), c2=(0.1, 0.25), l1=0.05, l2=0.01, a=1.0, lam=0.5),
            dict(k1=(0.5, 0.1), k2=(2.0, 2.0), c1=(0.2, 0.2), c2=(0.2, 0.2), l1=0.01, l2=0.01, a=3.0, lam=0.05)]


@pytest.mark.parametrize("scheme", ["held", "implicit"])
def test_per_member_parameters_equal_one_run_per_design_bitwise(scheme):
    """A population run (members=) gives each row exactly the numbers of that design simulated alone."""
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.dynamics.simulate import simulate

    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.5, eta_update=scheme)
    plant = resolve(scenario)
    starts_q, starts_dq = np.array([[0.0, 0.4], [0.5, -0.3]]), np.array([[0.0, 0.0], [0.2, -0.1]])
    P, S = len(_DESIGNS), len(starts_q)
    members = {k: np.repeat(np.array([d[k] for d in _DESIGNS], dtype=float), S, axis=0) for k in _DESIGNS[0]}
    ctrl = PPTNCController(scenario.controller, scenario.network, plant.arm.tau_max, 2, s=plant.s,
                           eta_update=scheme, members=members)
    rec = simulate(plant, controller=ctrl, batch_initial=(np.tile(starts_q, (P, 1)), np.tile(starts_dq, (P, 1))),
                   keep=("e1", "tau", "eta", "sigma_hat"))
    for p, design in enumerate(_DESIGNS):
        alone = scenario.with_controller(**{k: list(v) if isinstance(v, tuple) else v for k, v in design.items()})
        ref = simulate(alone, batch_initial=(starts_q, starts_dq), keep=("e1", "tau", "eta", "sigma_hat"))
        for key in ("e1", "tau", "eta", "sigma_hat"):
            np.testing.assert_array_equal(getattr(rec, key)[:, p * S:(p + 1) * S], getattr(ref, key))


@pytest.mark.parametrize("key", ["k1", "k2", "c1", "c2", "l1", "l2", "a", "lam", "s"])
def test_each_per_member_parameter_reaches_its_row(key):
    """Varying one parameter over the rows gives, row by row, the law of that value (and not of another)."""
    scenario = resolve_scenario("paper-2dof-tuned")
    params = replace(scenario.controller, k1=(0.3, 0.5), k2=(5.0, 3.0), c1=(0.2, 0.4), c2=(0.3, 0.2), l1=0.5,
                     l2=2.0)  # wide tanh: every parameter shows in tau or the new state
    tau_max = np.array([300.0, 250.0])
    base = {"s": S, "k1": 0.3, "k2": 5.0, "c1": 0.2, "c2": 0.3, "l1": params.l1, "l2": params.l2, "a": params.a,
            "lam": params.lam}
    values = np.array([0.5, 1.0, 2.0]) * base[key]
    rng = np.random.default_rng(5)
    q, dq = rng.normal(scale=1e-3, size=(3, 2)), rng.normal(scale=1e-3, size=(3, 2))  # tanh not saturated
    state = np.column_stack([rng.uniform(0, 3, (3, 2)), rng.normal(scale=1e-4, size=(3, 2))])
    ref = ReferenceSample(np.array([2e-4, -1e-4]), np.array([5e-4, 0.0]), np.array([-0.1, 0.3]))
    ctrl = PPTNCController(params, scenario.network, tau_max, 2, s=S, members={key: values})
    out, new = ctrl.digital_step(0.0, q, dq, ref, state, 0.005)
    for row, value in enumerate(values):
        if key == "s":
            alone = PPTNCController(params, scenario.network, tau_max, 2, s=value)
        else:
            gain = (value, value) if key in ("k1", "k2", "c1", "c2") else value
            alone = PPTNCController(replace(params, **{key: gain}), scenario.network, tau_max, 2, s=S)
        one, one_new = alone.digital_step(0.0, q[row:row + 1], dq[row:row + 1], ref, state[row:row + 1], 0.005)
        np.testing.assert_array_equal(out.tau[row:row + 1], one.tau)
        np.testing.assert_array_equal(new[row:row + 1], one_new)
        j = [(row + 1) % 3]
        other, other_new = alone.digital_step(0.0, q[j], dq[j], ref, state[j], 0.005)
        assert not (np.array_equal(out.tau[j], other.tau) and np.array_equal(new[j], other_new))  # teeth


def test_per_member_rows_follow_dropped_members_and_shapes_are_checked():
    """A diverging design is dropped and the others keep their own gains; wrong row counts are refused."""
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.dynamics.simulate import simulate
    from pptnc_proof.errors import InputError

    scenario = resolve_scenario("paper-2dof-tuned").with_simulation(duration=0.3)
    plant = resolve(scenario)
    members = {"k1": np.array([0.25, 20.0, 0.2]), "k2": np.array([1.5, 15.0, 1.0])}
    ctrl = PPTNCController(scenario.controller, scenario.network, plant.arm.tau_max, 2, s=plant.s,
                           eta_update="explicit", members=members)
    q0, dq0 = np.array([[0.0, 0.4]] * 3), np.zeros((3, 2))
    rec = simulate(plant, controller=ctrl, batch_initial=(q0, dq0), keep=("e1", "tau"), on_divergence="drop")
    assert np.isfinite(rec.divergence_time[1]) and np.isnan(rec.divergence_time[[0, 2]]).all()
    for row, (k1, k2) in ((0, (0.25, 1.5)), (2, (0.2, 1.0))):
        alone = simulate(scenario.with_simulation(eta_update="explicit").with_controller(k1=k1, k2=k2),
                         keep=("e1",))
        np.testing.assert_array_equal(rec.e1[:, row:row + 1], alone.e1)
    with pytest.raises(InputError):
        PPTNCController(scenario.controller, scenario.network, plant.arm.tau_max, 2, s=plant.s,
                        members={"k1": np.ones(3), "l1": np.ones(2)})
    with pytest.raises(InputError):
        PPTNCController(scenario.controller, scenario.network, plant.arm.tau_max, 2, s=plant.s,
                        members={"k1": np.ones(3)}).initial_state(4)


def test_scheme_codes_are_the_kernels():
    """The controller hands the kernel the codes of its own SCHEMES table, for η and σ̂ separately."""
    from pptnc_proof.dynamics.kernel import SCHEMES

    scenario = resolve_scenario("paper-2dof-tuned")
    for eta, sigma in (("held", "explicit"), ("implicit", "held"), ("explicit", "implicit")):
        ctrl = PPTNCController(scenario.controller, scenario.network, [300.0, 250.0], 2, s=S, eta_update=eta,
                               sigma_update=sigma)
        assert ctrl.scheme_codes == (SCHEMES[eta], SCHEMES[sigma])
