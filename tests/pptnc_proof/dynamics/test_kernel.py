"""The compiled kernel: its arm against Pinocchio, its exact scalar solves against their equations, its loops.

Pinocchio is the reference for the dynamics (``pin.crba``, ``pin.nonLinearEffects``, ``pin.aba``) on random
states of every bundled and corpus arm; the backward-Euler solves of the digital schemes must satisfy their
equations to rounding on both signs and many magnitudes; the implicit η update must return a root in its bracket.
"""

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from pptnc_proof.dynamics import kernel as K
from pptnc_proof.dynamics.arms import build_arm
from pptnc_proof.dynamics.arms.nine_link import nine_link_arm
from pptnc_proof.dynamics.arms.pinocchio_arm import _two_link_model
from pptnc_proof.dynamics.arms.two_link import TwoLinkParameters

CORPUS = Path(__file__).resolve().parents[2] / "corpus"


def _arms():
    """(name, pinocchio model) of the two-link arm (asymmetric), the nine-joint arm and the corpus URDF arms."""
    yield "two-link", _two_link_model(TwoLinkParameters(lengths=(1.0, 0.8), masses=(0.5, 1.5), inertias=(5.0, 3.0)))
    yield "nine-link", nine_link_arm().model
    for name in ("arm3_armature.urdf", "arm3_no_armature.urdf"):
        yield name, build_arm(urdf=str(CORPUS / name), tau_max=[50.0, 40.0, 30.0]).model


@pytest.mark.parametrize("name, model", list(_arms()), ids=lambda x: x if isinstance(x, str) else "")
def test_dynamics_equal_pinocchio_on_random_states(name, model):
    """M (armature included), C q̇ + G and q̈ = M⁻¹(τ − C q̇ − G) agree with Pinocchio to 1e-12 relative on 10⁴
    random states (angles over several turns, both signs of every velocity and torque)."""
    data = model.createData()
    rng = np.random.default_rng(11)
    B, n = 10_000, model.nv
    q, dq, tau = rng.uniform(-7, 7, (B, n)), rng.uniform(-5, 5, (B, n)), rng.uniform(-80, 80, (B, n))
    rb = K.rigid_body_model(model)
    M, bias, ddq = K.mass_matrix(rb, q), K.bias(rb, q, dq), K.forward_dynamics(rb, q, dq, tau)
    for b in range(0, B, 7):  # 1429 states compared against Pinocchio per quantity (Pinocchio is the slow side)
        Mp = pin.crba(model, data, q[b])
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        assert np.abs(M[b] - Mp).max() <= 1e-12 * np.abs(Mp).max(), name
        bp = pin.nonLinearEffects(model, data, q[b], dq[b])
        assert np.abs(bias[b] - bp).max() <= 1e-12 * max(1.0, np.abs(bp).max()), name
        ap = pin.aba(model, data, q[b], dq[b], tau[b])
        assert np.abs(ddq[b] - ap).max() <= 1e-12 * max(1.0, np.abs(ap).max()), name
    assert np.isfinite(ddq).all()


def test_two_link_closed_form_equals_pinocchio():
    """The two-link arm's closed form, which the kernel evaluates for that arm, gives Pinocchio's q̈ (pin.aba on
    the arm's model) to 1e-12 relative on 10⁴ random states, with asymmetric parameters."""
    params = TwoLinkParameters(lengths=(1.0, 0.8), masses=(0.5, 1.5), inertias=(5.0, 3.0), gravity=9.81)
    model = _two_link_model(params)
    data = model.createData()
    rb = K.rigid_body_model(model)
    rb.closed_form = K.two_link_closed_form(params)
    rng = np.random.default_rng(4)
    q, dq, tau = rng.uniform(-7, 7, (10_000, 2)), rng.uniform(-5, 5, (10_000, 2)), rng.uniform(-300, 300, (10_000, 2))
    ddq = K.forward_dynamics(rb, q, dq, tau)
    for b in range(0, 10_000, 5):
        ap = pin.aba(model, data, q[b], dq[b], tau[b])
        assert np.abs(ddq[b] - ap).max() <= 1e-12 * max(1.0, np.abs(ap).max())


def test_dynamics_comparison_has_teeth():
    """A model with one inertia changed by 1e-9 relative is told apart (the 1e-12 tolerance is not loose)."""
    model = _two_link_model(TwoLinkParameters(lengths=(1.0, 0.8), masses=(0.5, 1.5), inertias=(5.0, 3.0)))
    other = pin.Model(model)
    other.armature = np.array([5.0 * (1 + 1e-9), 3.0])
    q = np.random.default_rng(3).uniform(-3, 3, (50, 2))
    a, b = K.mass_matrix(K.rigid_body_model(model), q), K.mass_matrix(K.rigid_body_model(other), q)
    assert np.abs(a - b).max() > 1e-12 * np.abs(a).max()


def test_unsupported_joint_is_refused_by_name():
    """A joint with more than one degree of freedom (a spherical joint) is an input error naming the joint."""
    from pptnc_proof.errors import InputError

    model = pin.Model()
    model.addJoint(0, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    with pytest.raises(InputError, match="ball"):
        K.rigid_body_model(model)


@pytest.mark.parametrize("scale", [1e-12, 1e-6, 1e-2, 1.0, 1e3, 1e8])
def test_held_eta_update_solves_its_equation(scale):
    """x + lin sig^{1/2}(x) + six x³ = R (backward Euler of (34)) to 4e-15 of its terms, both signs of R."""
    rng = np.random.default_rng(5)
    for _ in range(300):
        R = rng.normal() * scale
        lin, six = 10.0 ** rng.uniform(-4, 1), 10.0 ** rng.uniform(-6, 1)
        x = K.eta_held(R, lin, six)
        terms = abs(x) + lin * math.sqrt(abs(x)) + six * abs(x) ** 3 + abs(R)
        assert abs(x + lin * math.copysign(math.sqrt(abs(x)), x) + six * x ** 3 - R) <= 4e-15 * terms
        assert math.copysign(1.0, x) == math.copysign(1.0, R) or x == 0.0
    assert K.eta_held(0.0, 1.0, 1.0) == 0.0


@pytest.mark.parametrize("scale", [1e-12, 1e-3, 1.0, 1e4, 1e9])
def test_sigma_hat_update_solves_its_cubic(scale):
    """cubic x³ + linear x = C (backward Euler of (30)) to 4e-15 of its terms; cubic = 0 gives C/linear."""
    rng = np.random.default_rng(6)
    for _ in range(300):
        C = rng.normal() * scale
        cubic, linear = 10.0 ** rng.uniform(-6, 2), 1.0 + 10.0 ** rng.uniform(-4, 1)
        x = K.sigma_backward(C, cubic, linear)
        assert abs(cubic * x ** 3 + linear * x - C) <= 4e-15 * (cubic * abs(x) ** 3 + linear * abs(x) + abs(C))
    assert K.sigma_backward(3.0, 0.0, 1.5) == 2.0


def _joint_parameters(s=43.8, k1=0.3, k2=5.0, c1=0.2, c2=0.17, l1=0.01, l2=0.013, a=2.0, lam=0.1, r1=0.1, r2=0.13,
                      tau_max=300.0, s0=0.0):
    row = dict(s=s, k1=k1, k2=k2, c1=c1, c2=c2, l1=l1, l2=l2, a=a, lam=lam, r1=r1, r2=r2, tau_max=tau_max, s0=s0)
    return np.array([[row[name] for name in K.PARAMETERS]])


@pytest.mark.parametrize("variant", [0, 1, 2, 3])
def test_implicit_eta_update_returns_a_root_in_its_bracket(variant):
    """x = η_k + h η̇(x) with τ at η = x: the returned x lies between A and η_L and its residual is at rounding
    level, for both signs of A − η_k, saturated (|A| large) and not, every law variant (drive g/sat, (64))."""
    P = _joint_parameters(s0=0.05 if variant >= 2 else 0.0)
    rng = np.random.default_rng(8 + variant)
    h = 0.005
    for _ in range(400):
        eta_k = rng.normal() * 10.0 ** rng.uniform(-6, 1)
        A = rng.normal() * 10.0 ** rng.uniform(-6, 1.5)
        sigma_hat, psi2 = rng.uniform(0, 3), rng.uniform(0, 11)
        x = K.eta_implicit(variant, eta_k, A, sigma_hat, psi2, P, 0, h, eta_k)
        c_half, c3 = K.kappa_coefficients(P[0, 0], P[0, 2], P[0, 4])
        eta_L = K.eta_held(eta_k, h * c_half, h * c3)
        lo, hi = min(A, eta_L), max(A, eta_L)
        assert lo - 1e-15 * abs(lo) <= x <= hi + 1e-15 * abs(hi)
        value, tolerance = K._implicit_residual(variant, K._sig_half(x), eta_k, A, sigma_hat, psi2, P, 0, h)
        # the root is bracketed to adjacent floats in v = sig^{1/2}(x): the residual there is at rounding
        # level, or the residual changes sign across the next float
        v = K._sig_half(x)
        step = np.spacing(abs(v)) * 4
        left = K._implicit_residual(variant, v - step, eta_k, A, sigma_hat, psi2, P, 0, h)[0]
        right = K._implicit_residual(variant, v + step, eta_k, A, sigma_hat, psi2, P, 0, h)[0]
        assert abs(value) <= tolerance or (left <= 0 <= right) or (right <= 0 <= left)


def test_implicit_eta_update_is_nan_when_the_law_is_not_finite():
    """A non-finite bracket end (here a NaN sample) gives NaN, which the loop reports as a divergence."""
    P = _joint_parameters()
    assert math.isnan(K.eta_implicit(0, 0.1, math.nan, 0.5, 1.0, P, 0, 0.005, 0.1))


def test_law_rows_take_one_shared_or_per_row_parameters():
    """law_rows with P of one row and with P repeated per row give identical signals; a row with other gains
    differs (the per-member parameters reach their row)."""
    rng = np.random.default_rng(2)
    M, n = 6, 2
    q, dq = rng.normal(size=(M, n)), rng.normal(size=(M, n))
    grid = (rng.normal(size=(M, n)), rng.normal(size=(M, n)), rng.normal(size=(M, n)))
    state = np.abs(rng.normal(size=(M, 2 * n)))
    P1 = np.repeat(_joint_parameters(), n, axis=0)[None]
    rbf = (-2 / 36, np.linspace(-4, 4, 11) * 4 / 36, -2 * 10 * np.linspace(-4, 4, 11) ** 2 / 36)
    shared = K.law_rows(0, q, dq, grid, state, P1, rbf)
    per_row = np.repeat(P1, M, axis=0)
    rows = K.law_rows(0, q, dq, grid, state, per_row, rbf)
    for key in K.LAW_ROWS:
        np.testing.assert_array_equal(shared[key], rows[key], err_msg=key)
    per_row[3, :, K.PARAMETERS.index("k2")] *= 2.0
    changed = K.law_rows(0, q, dq, grid, state, per_row, rbf)
    assert not np.array_equal(changed["tau"][3], shared["tau"][3])
    np.testing.assert_array_equal(changed["tau"][2], shared["tau"][2])


def test_numba_cache_folder_is_keyed_by_the_law():
    """The on-disk cache lives in a folder named after the law's hash and numba's version."""
    import numba

    folder = K.numba_cache_dir()
    assert K._LAW_HASH[:16] in folder.name and numba.__version__ in folder.name
