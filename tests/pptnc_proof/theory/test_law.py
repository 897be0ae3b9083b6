"""The symbolic law (theory.law) is the single source: the compiled law the controller runs and the generated
array functions equal it on 10^4 random states, both signs of every signal, to 1e-12 relative."""

from dataclasses import replace

import numpy as np
import pytest
import sympy as sp

from pptnc_proof.dynamics import law_generated as numeric_law
from pptnc_proof.dynamics.controller import PPTNCController
from pptnc_proof.input.reference import ReferenceSample
from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.theory.law import TERMS, PPTNCLaw, law

S = 43.8258  # gamma/Tc of Sect. 4.1 (any positive value would do)
# Asymmetric on purpose: a swapped index or gain survives no comparison below.
GAINS = dict(k1=(0.3, 0.47), k2=(5.0, 3.1), c1=(0.2, 0.37), c2=(0.23, 0.11), l1=0.013, l2=0.021,
             r1=0.1, r2=0.17, lam=0.07, a=2.3)
TAU_MAX = np.array([300.0, 210.0])


def _controller(s0=0.0, drive="g"):
    scenario = resolve_scenario("paper-2dof-tuned")
    params = replace(scenario.controller, s0=s0, eta_drive=drive, **GAINS)
    return params, PPTNCController(params, scenario.network, TAU_MAX, 2, s=S)


def _states(n=5000, seed=3):
    """(B, 2) states covering both signs of e1, s2, eta and magnitudes from 1e-6 to 3."""
    rng = np.random.default_rng(seed)
    mag = lambda size: 10.0 ** rng.uniform(-6, 0.5, size) * rng.choice((-1.0, 1.0), size)  # noqa: E731
    q, dq = mag((n, 2)), mag((n, 2))
    state = np.column_stack([rng.uniform(0, 3, (n, 2)), mag((n, 2))])
    ref = ReferenceSample(mag((n, 2)) * 0.1, mag((n, 2)), mag((n, 2)))
    return q, dq, ref, state


def _symbolic(terms, params, ctrl, q, dq, ref, state, s0):
    """Every term of the symbolic law at the states, joint by joint (``(B, 2)`` arrays)."""
    L = law(params.eta_drive, s0 > 0)
    psi2 = ctrl.diagnostics(q, dq, ref, state)["psi_norm2"]
    out = {name: np.empty_like(q) for name in terms}
    for i in range(2):
        values = dict(e1=q[:, i] - ref.q_d[:, i], x2=dq[:, i], dy_d=ref.dq_d[:, i], eta=state[:, 2 + i],
                      sigma_hat=state[:, i], psi2=psi2[:, i], s=S, k1=params.k1[i], k2=params.k2[i],
                      c1=params.c1[i], c2=params.c2[i], l1=params.l1, l2=params.l2, a=params.a, lam=params.lam,
                      r1=params.r1, r2=params.r2, tau_max=TAU_MAX[i], s0=s0)
        tau = L.numeric("tau")(**values)
        values["tau"] = tau
        for name in terms:
            out[name][:, i] = L.numeric(name)(**values)
    return out


def _close(a, b, rtol=1e-12):
    """Elementwise ``|a − b| ≤ rtol·max(|a|, |b|)`` plus 1e-12 of the signal's scale (for exact zeros)."""
    scale = max(np.max(np.abs(b)), 1e-300)
    np.testing.assert_allclose(a, b, rtol=rtol, atol=rtol * scale)


@pytest.mark.parametrize("s0, drive", [(0.0, "g"), (0.05, "g"), (0.0, "sat")])
def test_controller_hot_path_equals_the_symbolic_law(s0, drive):
    """PPTNCController's folded arithmetic (tau, sigma_hat_dot, eta_dot and every diagnostic) equals the
    lambdified symbolic expressions on 10^4 joint-states to 1e-12 relative."""
    params, ctrl = _controller(s0, drive)
    q, dq, ref, state = _states()
    sym = _symbolic(["xi1_bar", "xi1", "s2", "kappa_eta", "xi2_bar", "tau", "g_tau", "eta_dot",
                     "sigma_hat_dot"], params, ctrl, q, dq, ref, state, s0)
    out = ctrl.derivative(0.0, q, dq, ref, state)
    diag = out.diagnostics
    for key in ("xi1_bar", "xi1", "s2", "kappa_eta", "xi2_bar", "g_tau"):
        _close(diag[key if key != "g_tau" else "g_tau"], sym[key])
    _close(out.tau, sym["tau"])
    _close(out.state_dot[:, :2], sym["sigma_hat_dot"])
    _close(out.state_dot[:, 2:], sym["eta_dot"])


@pytest.mark.parametrize("drive", ["g", "sat"])
def test_generated_array_functions_equal_the_symbolic_law(drive):
    """The generated array flavours (κ_η, η̇, σ̂̇, ∂ξ1/∂e1) the audit evaluates equal the symbolic terms."""
    params, ctrl = _controller(drive=drive)
    q, dq, ref, state = _states(2000, seed=5)
    sym = _symbolic(["kappa_eta", "tau", "eta_dot", "sigma_hat_dot"], params, ctrl, q, dq, ref, state, 0.0)
    k1, k2, c1, c2 = (np.asarray(getattr(params, k)) for k in ("k1", "k2", "c1", "c2"))
    eta, sigma_hat = state[:, 2:], state[:, :2]
    diag = ctrl.diagnostics(q, dq, ref, state)
    _close(numeric_law.kappa_eta_array(eta, S, k2, c2), sym["kappa_eta"])
    eta_dot = numeric_law.eta_dot_g_array if drive == "g" else numeric_law.eta_dot_sat_array
    _close(eta_dot(eta, sym["tau"], S, k2, c2, TAU_MAX), sym["eta_dot"])
    _close(numeric_law.sigma_hat_dot_array(sigma_hat, diag["s2"], diag["psi_norm2"], S, params.a, params.lam,
                                           params.r1, params.r2), sym["sigma_hat_dot"])
    e1 = q - ref.q_d
    x = sp.Symbol("x", real=True)
    L = law()
    slope = sp.lambdify(x, sp.diff(L.xi1(x), x).replace(sp.DiracDelta, lambda *a: 0).xreplace(
        {L.symbols.s: S, L.symbols.k1: float(k1[0]), L.symbols.c1: float(c1[0]), L.symbols.l1: params.l1}), "numpy")
    _close(numeric_law.xi1_slope_array(e1[:, 0], S, k1[0], c1[0], params.l1), slope(e1[:, 0]))
    assert numeric_law.xi1_slope_array(np.array([0.0]), S, k1[0], c1[0], params.l1)[0] == 0.0


def test_comparison_has_teeth_against_a_swapped_gain():
    """The comparison above notices l1 used for l2 in (36): the tolerance is not loose."""
    params, ctrl = _controller()
    q, dq, ref, state = _states(500, seed=9)
    sym = _symbolic(["tau"], replace(params, l2=params.l1), ctrl, q, dq, ref, state, 0.0)
    with pytest.raises(AssertionError):
        _close(ctrl.derivative(0.0, q, dq, ref, state).tau, sym["tau"])


def test_terms_carry_equation_numbers_and_tags():
    """Every term is documented: an equation number, a tag in {text, derived, recon}, a LaTeX form."""
    L = PPTNCLaw()
    assert set(L.terms) == set(TERMS)
    for term in L.terms.values():
        assert term.equation.startswith("(") and term.tag in ("text", "derived", "recon")
        assert term.latex()
    assert "(36)" in L.explain() and "tanh" in L.latex()


def test_variants_change_the_right_terms():
    """eta_drive = "sat" changes only eta_dot; (64) changes xi2_bar (and tau), not xi1_bar."""
    base, sat, ns = PPTNCLaw(), PPTNCLaw("sat"), PPTNCLaw(nonsingular=True, symbols=PPTNCLaw().symbols)
    assert sp.simplify(base["xi1_bar"].expr - ns["xi1_bar"].expr) == 0
    assert base["xi2_bar"].expr != ns["xi2_bar"].expr
    assert base["eta_dot"].expr != sat["eta_dot"].expr
    assert base["tau"].expr == sat["tau"].expr
    with pytest.raises(ValueError):
        PPTNCLaw("explicit")
