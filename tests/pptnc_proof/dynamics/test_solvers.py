"""The digital update schemes of (30), (34) [recon]: held, implicit, explicit.

The implicit η update is checked against an independent scalar transcription
of (34)–(37) written with the math module and solved by ``scipy.optimize.brentq``
(one joint, one number at a time), on states with both signs of s2 and η, deep
in saturation and near the origin, for asymmetric per-joint gains.
"""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import brentq

from pptnc_proof.dynamics.controller import PPTNCController
from pptnc_proof.dynamics.solvers import brent, solve_eta, solve_eta_implicit, eta_constants
from pptnc_proof.errors import InputError
from pptnc_proof.input.reference import ReferenceSample
from pptnc_proof.input.scenarios import resolve_scenario

S = 43.83  # about gamma/Tc of Sect. 4.1
H = 0.005
TAU_MAX = np.array([300.0, 250.0])


def _controller(eta_update="implicit", sigma_update=None, drive="g", s0=0.0, published=False):
    scenario = resolve_scenario("paper-2dof-tuned")
    gains = dict(k1=(20.0, 18.0), k2=(15.0, 12.0), c1=(1.7, 1.5), c2=(1.7, 1.9)) if published else \
        dict(k1=(0.3, 0.5), k2=(5.0, 3.0), c1=(0.2, 0.4), c2=(0.2, 0.7))
    params = replace(scenario.controller, **gains, s0=s0, eta_drive=drive, l2=0.02)
    return PPTNCController(params, scenario.network, TAU_MAX, 2, s=S, eta_update=eta_update,
                           sigma_update=sigma_update)


def _states(seed, batch=40, eta_decades=(-10, 1)):
    """Random samples: errors and velocities from 1e-6 to a few rad, η of both signs, σ̂ >= 0."""
    rng = np.random.default_rng(seed)
    scale = 10.0 ** rng.uniform(-6, 0.5, size=(batch, 2))
    q = rng.choice([-1, 1], size=(batch, 2)) * scale
    dq = rng.normal(size=(batch, 2)) * 10.0 ** rng.uniform(-5, 0.5, size=(batch, 2))
    eta = rng.choice([-1, 1], size=(batch, 2)) * 10.0 ** rng.uniform(*eta_decades, size=(batch, 2))
    sigma_hat = np.abs(rng.normal(size=(batch, 2)))
    ref = ReferenceSample(np.array([0.0, 0.0]), np.array([0.1, -0.2]), np.array([0.3, 0.0]))
    return q, dq, np.column_stack([sigma_hat, eta]), ref


def _sig(x, a=0.5):
    return math.copysign(abs(x) ** a, x)


def _scalar_eta_equation(ctrl, A, sigma_hat, psi2, eta_k, i):
    """``G(x) = x − η_k − h η̇(x)`` of joint i, from the formulas of (34)–(37) written out with math."""
    p, s = ctrl.params, ctrl.s
    k2, c2, tau_max = float(ctrl.k2[i]), float(ctrl.c2[i]), float(ctrl.tau_max[i])

    def G(x):
        s2 = A - x
        kappa = s * (k2 * _sig(x) + c2 / 2 * x ** 3)
        root = _sig(s2) if p.s0 == 0 else s2 * (s2 ** 2 + p.s0 ** 2) ** -0.25
        bar2 = s * (k2 * root + c2 / 2 * s2 ** 3) + sigma_hat * s2 * psi2 / (2 * p.a ** 2) + 1.5 * s2 + kappa
        tau = -bar2 * math.tanh(s2 * bar2 / p.l2)
        drive = tau_max * math.tanh(tau / tau_max) if p.eta_drive == "g" else max(-tau_max, min(tau_max, tau))
        return x - eta_k - H * (-kappa + drive - tau)

    def L(x):
        return x + H * s * (k2 * _sig(x) + c2 / 2 * x ** 3) - eta_k

    return G, L


@pytest.mark.parametrize("drive, s0, published", [("g", 0.0, False), ("sat", 0.0, False), ("g", 0.05, False),
                                                  ("g", 0.0, True)])
def test_implicit_eta_equals_an_independent_scalar_brentq(drive, s0, published):
    """Each η_{k+1} of the vectorised implicit scheme is the root of the scalar equation, found by brentq;
    with the published gains and |η| up to 1e3 (wound up) the root sits on the torque's cliff at s2 ≈ 0."""
    ctrl = _controller(drive=drive, s0=s0, published=published)
    q, dq, state, ref = _states(5, eta_decades=(-1, 3) if published else (-10, 1))
    tau, new_state, used = ctrl.digital_sample(0.0, q, dq, ref, state, H)
    diag = ctrl.diagnostics(q, dq, ref, state)
    A = diag["s2"] + state[:, 2:]
    checked = differ = 0
    for b in range(q.shape[0]):
        for i in range(2):
            G, L = _scalar_eta_equation(ctrl, A[b, i], state[b, i], diag["psi_norm2"][b, i], state[b, 2 + i], i)
            width = 1.0 + abs(state[b, 2 + i])
            eta_L = brentq(L, -10 * width, 10 * width, xtol=1e-300, rtol=1e-15, maxiter=500)
            lo, hi = sorted((A[b, i], eta_L))
            got = new_state[b, 2 + i]
            assert lo - 1e-15 * abs(lo) <= got <= hi + 1e-15 * abs(hi)
            scale = abs(got) + abs(state[b, 2 + i]) + H * (abs(tau[b, i]) + 1.0)
            step = 8 * math.ulp(got)  # on the saturation cliff G jumps between adjacent floats: a sign change
            straddles = G(got - step) * G(got + step) <= 0
            assert abs(G(got)) <= 1e-12 * scale or straddles, (b, i, G(got))
            if G(lo) * G(hi) < 0:
                want = brentq(G, lo, hi, xtol=1e-300, rtol=1e-15, maxiter=500)
                grid = np.linspace(lo, hi, 201)
                values = np.array([G(x) for x in grid])
                if np.sum(np.diff(np.sign(values)) != 0) == 1:  # a single root in the bracket
                    assert got == pytest.approx(want, rel=1e-11, abs=1e-14 * scale), (b, i)
                    checked += 1
                else:
                    differ += 1
    assert checked >= 50 and differ <= 5  # sat: where |τ| < τ_max the root is an end of the bracket


def test_implicit_law_state_reproduces_the_applied_torque_and_differs_from_held_when_saturated():
    """The law state of the implicit scheme is [σ̂_k, η_{k+1}]; the torque held is the law at it (bitwise);
    deep in saturation held and implicit give different η (the held forcing winds η up)."""
    ctrl, held = _controller("implicit"), _controller("held")
    q, dq, state, ref = _states(6)
    q[0], dq[0] = [1.0, -0.6], [3.0, -2.0]  # a saturated sample
    tau, new_state, used = ctrl.digital_sample(0.0, q, dq, ref, state, H)
    np.testing.assert_array_equal(used[:, :2], state[:, :2])
    np.testing.assert_array_equal(used[:, 2:], new_state[:, 2:])
    np.testing.assert_array_equal(tau, ctrl.derivative(0.0, q, dq, ref, used).tau)
    tau_h, new_h, used_h = held.digital_sample(0.0, q, dq, ref, state, H)
    np.testing.assert_array_equal(used_h, state)
    assert np.max(np.abs(tau_h[0])) > 10 * TAU_MAX.max()
    assert np.max(np.abs(new_h[0, 2:] - new_state[0, 2:])) > 1.0
    # the held update solves the held equation, not the implicit one
    rate = ctrl._eta_rate(dq, ref, ctrl._core(q, dq, ref, state), state[:, :2])
    residual_held = new_h[:, 2:] - state[:, 2:] - H * rate(new_h[:, 2:])[0]
    residual_implicit = new_state[:, 2:] - state[:, 2:] - H * rate(new_state[:, 2:])[0]
    assert np.max(np.abs(residual_implicit)) < 1e-9 < np.max(np.abs(residual_held))


def test_explicit_scheme_is_forward_euler_and_sigma_schemes_use_the_stated_s2():
    """explicit: [σ̂, η] + h·(their derivative at the sample); implicit σ̂: the cubic with s2(η_{k+1})."""
    from pptnc_proof.dynamics.solvers import solve_sigma_hat_backward_euler

    q, dq, state, ref = _states(7)
    explicit = _controller("explicit")
    _, new, used = explicit.digital_sample(0.0, q, dq, ref, state, H)
    np.testing.assert_array_equal(used, state)
    want = state + H * explicit.derivative(0.0, q, dq, ref, state).state_dot
    np.testing.assert_allclose(new, want, rtol=1e-14, atol=1e-300)
    p = explicit.params
    for sigma_update, law_state in (("implicit", "new"), ("held", "old")):
        ctrl = _controller("implicit", sigma_update)
        _, new, used = ctrl.digital_sample(0.0, q, dq, ref, state, H)
        d = ctrl.diagnostics(q, dq, ref, used if law_state == "new" else state)
        drive = p.lam / (2 * p.a ** 2) * d["s2"] ** 2 * d["psi_norm2"]
        np.testing.assert_allclose(new[:, :2], solve_sigma_hat_backward_euler(state[:, :2], drive, H, S, p.r1,
                                                                              p.r2, p.lam), rtol=1e-13)
    mixed = _controller("implicit", "held")
    assert mixed.scheme == "eta=implicit,sigma=held" and _controller("held").scheme == "held"


def test_implicit_solve_is_batch_independent_and_the_default_scheme_is_implicit():
    """Solving a batch equals solving each member alone (bitwise); implicit is what a plain controller runs."""
    ctrl = _controller("implicit")
    q, dq, state, ref = _states(8, batch=12)
    _, together, _ = ctrl.digital_sample(0.0, q, dq, ref, state, H)
    for b in range(12):
        _, alone, _ = ctrl.digital_sample(0.0, q[b:b + 1], dq[b:b + 1], ref, state[b:b + 1], H)
        np.testing.assert_array_equal(alone[0], together[b])
    scenario = resolve_scenario("paper-2dof-tuned")
    plain = PPTNCController(scenario.controller, scenario.network, TAU_MAX, 2, s=S)
    assert plain.eta_update == plain.sigma_update == "implicit"
    with pytest.raises(InputError, match="eta_update.*held, implicit, explicit"):
        PPTNCController(scenario.controller, scenario.network, TAU_MAX, 2, s=S, eta_update="backward")


def test_implicit_solve_bracket_and_non_finite_rate():
    """η = A when G(A) = 0 (τ = 0 at s2 = 0 and η_k solves L); a rate that is NaN gives NaN, not a hang."""
    k2, c2 = np.array([5.0]), np.array([0.2])
    eta = np.array([[0.3]])
    A = solve_eta(eta, *eta_constants(H, S, k2, c2))  # L(A) = 0: A is the root

    def rate(x):
        return -S * (k2 * np.sign(x) * np.sqrt(np.abs(x)) + c2 / 2 * x ** 3), np.abs(x)

    x, _ = solve_eta_implicit(eta, A, rate, H, S, k2, c2)
    assert x[0, 0] == pytest.approx(A[0, 0], rel=1e-15)
    x, _ = solve_eta_implicit(eta, A + 1.0, lambda x: (np.full_like(x, np.nan), x), H, S, k2, c2)
    assert np.isnan(x).all()


def test_brent_finds_roots_of_both_signs_to_rounding():
    """The vectorised Brent iteration: each entry's root of x³ − c (c of both signs, 1e-12 … 1e12)."""
    c = np.array([[-1e12, -3.0, -1e-12, 1e-12, 2.0, 7e11]])
    root = np.cbrt(c)

    def G(x):
        return x ** 3 - c

    lo, hi = -2 * np.abs(root) - 1, 2 * np.abs(root) + 1
    x, iterations = brent(G, lo, G(lo), lo, G(lo), hi, G(hi))
    np.testing.assert_allclose(x, root, rtol=1e-14)
    assert iterations < 200
