"""Tests of pptnc_proof.theory.constants: one symbolic definition per constant, generated evaluators, teeth.

Independent transcriptions of the paper's formulas (typed here from Theorem 1,
not imported) are compared with the generated evaluators and with the theorem's
assembly on asymmetric parameters (k1 ≠ k2, c1 ≠ c2, l1 ≠ l2, r1 ≠ r2 ≠ λ),
with each branch of α = min{2^{3/4}k_min, r1} and β = min{2c_min, 2r2 − (9/2)ρ^{4/3}r2}
active somewhere, so a mutated coefficient, a swapped gain or a min that
ignores one loop fails a test.
"""

import dataclasses
import importlib.util
import math
import re
from fractions import Fraction
from pathlib import Path

import mpmath
import numpy as np
import pytest

from pptnc_proof.errors import ConditionViolation, InputError
from pptnc_proof.input.params import ControllerParams
from pptnc_proof.theory import constants as C
from pptnc_proof.theory import constants_numeric as N
from pptnc_proof.theory import theorem as T

GENERATED = Path(C.__file__).with_name("constants_numeric.py")


def controller(**changes):
    """An asymmetric controller: every pair of gains differs; α on its r1 branch, β on its r2 branch."""
    base = dict(p=0.7, q=1.2, phi=0.95, rho=0.5, k1=(20.0, 18.0), k2=(15.0, 16.0), c1=(1.7, 1.9), c2=(1.8, 2.1),
                a=2.0, l1=0.01, l2=0.03, r1=0.1, r2=0.13, lam=0.11, Tc=4.0, eta0=0.0, sigma_hat0=0.0)
    base.update(changes)
    return ControllerParams(**base)


# ---------------------------------------------------------------- independent transcriptions (Theorem 1)


def paper_alpha(c):
    """α = min{2^{3/4} min(k1, k2), r1}, typed from the paper."""
    return min(2 ** 0.75 * min(c.k1 + c.k2), c.r1)


def paper_beta(c):
    """β = min{2 min(c1, c2), 2r2 − (9/2)ρ^{4/3}r2}, typed from the paper."""
    return min(2 * min(c.c1 + c.c2), 2 * c.r2 - 4.5 * c.rho ** (4 / 3) * c.r2)


def paper_gamma_bar(a, b, p, q, phi):
    """(6): Γ(m_p)Γ(m_q)/(φa(q−p)) (a/b)^{m_p}."""
    mp, mq = (1 - p) / (q - p), (q - 1) / (q - p)
    return math.gamma(mp) * math.gamma(mq) / (phi * a * (q - p)) * (a / b) ** mp


def paper_lambda2(c, gamma, sigma, lam1):
    """Λ2, typed from Theorem 1."""
    return (gamma / (2 * c.Tc) * (c.r1 / c.lam) * sigma ** 2 + gamma / (4 * c.Tc) * c.r1 * 0.75 ** 3
            + gamma / (12 * c.Tc) * (c.r2 / c.lam ** 2) * sigma ** 4
            + 3 * gamma / (4 * c.Tc) * c.r2 / (c.lam ** 2 * c.rho ** 4) * sigma ** 4 + lam1)


# ---------------------------------------------------------------- the generated module


def test_generated_module_is_current():
    """The checked-in evaluators are what the definitions generate (text with the same sympy, else numbers)."""
    import sympy

    current = GENERATED.read_text(encoding="utf-8")
    fresh = C.generate_source()
    recorded = re.search(r"Generated with sympy (\S+)\.", current).group(1)
    if recorded == sympy.__version__:
        assert current == fresh, "run `python -m pptnc_proof.theory.constants` to regenerate"
        return
    spec = importlib.util.spec_from_loader("fresh_constants", loader=None)
    module = importlib.util.module_from_spec(spec)
    exec(compile(fresh, "fresh_constants", "exec"), module.__dict__)  # noqa: S102 - our own generated source
    rng = np.random.default_rng(5)
    for c in C.CONSTANTS:
        args = C.arguments(c.name)
        for _ in range(20):
            values = _draw(rng, args)
            assert getattr(module, c.name)(**values) == pytest.approx(getattr(N, c.name)(**values), rel=1e-13)


def test_every_constant_has_both_evaluators_and_its_arguments():
    """Each constant has a float and an arb evaluator whose parameters are its definition's free symbols."""
    import inspect

    for c in C.CONSTANTS:
        for fn in (getattr(N, c.name), getattr(N, c.name + "_arb")):
            assert tuple(inspect.signature(fn).parameters) == C.arguments(c.name), c.name
        assert c.tag in ("text", "derived", "recon", "project")
        assert C.explain(c.name).startswith(f"{c.name} = ")
        assert C.latex(c.name)


def _draw(rng, names):
    """Random inputs inside Theorem 1's hypotheses for the named arguments."""
    ranges = {"p": (0.1, 0.9), "q": (1.1, 3.0), "phi": (0.05, 0.95), "rho": (0.05, 0.54)}
    values = {}
    for name in names:
        lo, hi = ranges.get(name, (0.01, 5.0))
        values[name] = float(rng.uniform(lo, hi))
    return values


@pytest.mark.parametrize("name", [c.name for c in C.CONSTANTS])
def test_float_and_arb_evaluators_equal_the_definition(name):
    """At random inputs (both min branches drawn): float = sympy at 50 digits to 1e-13; the arb ball overlaps it."""
    import sympy as sp
    from flint import arb

    from lemmas.base import arb_precision

    S = C.symbols()
    args = C.arguments(name)
    exact = sp.lambdify([S[a] for a in args], C.expression(name), "mpmath")
    rng = np.random.default_rng(len(name))
    for _ in range(40):
        values = _draw(rng, args)
        with mpmath.workdps(50):
            truth = exact(*(mpmath.mpf(values[a]) for a in args))
            got = C.evaluate(name, **values)
            assert abs(got - truth) <= 1e-13 * abs(truth) + 1e-300, (name, values)
            with arb_precision(128):
                ball = C.evaluate_arb(name, **values)
                assert float(ball.rad()) <= 1e-25 * abs(float(truth)) + 1e-300, (name, ball)
                assert ball.overlaps(arb(mpmath.nstr(truth, 45))), (name, values, ball)


# ---------------------------------------------------------------- the lemmas' constants inside the definitions


def test_constants_come_from_the_lemma_objects():
    """β's 9/2, Λ2's ½, ¼(¾)³, 1/12, (3/4)ρ⁻⁴ and (62)'s 3/4, 2, 1/3 are the lemma modules' numbers."""
    from lemmas.bounds import (CUBIC_SPLIT_CONSTANT, POWER_BOUND_CONSTANT, SIGMA_HAT_WEIGHT,
                               sigma_hat_cubed_coefficients)
    from lemmas.lemma5 import PROOF_INSTANCE

    k = sigma_hat_cubed_coefficients()
    assert (PROOF_INSTANCE.x_coefficient, PROOF_INSTANCE.x_rho_power) == (Fraction(9, 4), Fraction(4, 3))
    assert (PROOF_INSTANCE.y_coefficient, PROOF_INSTANCE.y_rho_power) == (Fraction(3, 4), Fraction(-4))
    assert k["sigma4_constant"] == CUBIC_SPLIT_CONSTANT == Fraction(1, 12)
    assert POWER_BOUND_CONSTANT == Fraction(1, 4) * Fraction(3, 4) ** 3 and SIGMA_HAT_WEIGHT == Fraction(1, 2)
    assert (C.P62, C.Q62, C.BETA_SHARE_62) == (Fraction(3, 4), 2, Fraction(1, 3))


def test_a_changed_lemma_constant_changes_the_theory_and_fails_its_proof(monkeypatch):
    """Teeth: with B3's constant 1/13 the symbolic B3 obligation fails and Λ2's σ⁴ term changes."""
    import sympy as sp

    from lemmas import bounds

    S = C.symbols()
    original = C.expression("Lambda2")
    monkeypatch.setattr(bounds, "CUBIC_SPLIT_CONSTANT", Fraction(1, 13))
    ok, detail = bounds._b3_symbolic()
    assert not ok and "FAIL" in detail
    monkeypatch.setattr(C, "sigma_hat_cubed_coefficients", lambda: {**bounds.sigma_hat_cubed_coefficients(),
                                                                     "sigma4_constant": Fraction(1, 13)})
    changed = C._lambda2(S, {})
    assert sp.simplify(changed - original) != 0


def test_b4_and_lemma5_obligations_fail_for_a_wrong_weight(monkeypatch):
    """Teeth: a Lemma 5 instance with weight 2 (instead of 9/4) is refuted by the symbolic proof of B4."""
    from lemmas import bounds, lemma5

    wrong = dataclasses.replace(lemma5.PROOF_INSTANCE, scale=Fraction(8, 3))  # 2 instead of 9/4
    monkeypatch.setattr(lemma5, "PROOF_INSTANCE", wrong)
    assert not lemma5._symbolic_instance()[0]
    monkeypatch.setattr(bounds, "PROOF_INSTANCE", wrong)
    assert not bounds._b4_symbolic()[0]


# ---------------------------------------------------------------- theorem assembly against the paper


@pytest.mark.parametrize("changes, branches", [
    ({}, ("r1", "r2")),
    ({"k1": (0.03, 0.04), "k2": (0.05, 0.06)}, ("k_min", "r2")),
    ({"c1": (0.009, 0.01), "c2": (0.012, 0.011)}, ("r1", "c_min")),
    ({"k1": (0.05, 0.04), "k2": (0.03, 0.045), "c1": (0.011, 0.01), "c2": (0.009, 0.012)}, ("k_min", "c_min")),
])
def test_alpha_beta_gamma_against_the_paper_on_both_branches(changes, branches):
    """α, β, γ, γ_required, T_guaranteed equal the transcription, on every combination of branches."""
    c = controller(**changes)
    k = T.theorem_constants(c)
    assert (k.alpha_branch, k.beta_branch) == branches
    assert k.alpha == pytest.approx(paper_alpha(c), rel=1e-15)
    assert k.beta == pytest.approx(paper_beta(c), rel=1e-14)
    g = paper_gamma_bar(paper_alpha(c), paper_beta(c), c.p, c.q, c.phi)
    g_req = paper_gamma_bar(paper_alpha(c), paper_beta(c) / 3, 0.75, 2.0, c.phi)
    assert k.gamma == pytest.approx(g, rel=1e-13) and k.gamma_required == pytest.approx(g_req, rel=1e-13)
    assert k.guaranteed_settling_time == pytest.approx(c.Tc * g_req / g, rel=1e-13)
    assert k.s == pytest.approx(g / c.Tc, rel=1e-13)


def test_k_min_and_c_min_see_the_second_loop():
    """k2 = 0.01 below every k1 sets α (γ ≈ 358 rather than 175 for the paper's set); c2 below c1 sets β."""
    paper = controller(k1=(20.0, 20.0), k2=(15.0, 15.0), c1=(1.7, 1.7), c2=(1.7, 1.7), r2=0.1, lam=0.1, l2=0.01)
    assert T.theorem_constants(paper).gamma == pytest.approx(175.30, abs=0.01)
    low_k2 = dataclasses.replace(paper, k2=(15.0, 0.01))
    k = T.theorem_constants(low_k2)
    assert k.k_min == 0.01 and k.alpha_branch == "k_min" and k.alpha == pytest.approx(2 ** 0.75 * 0.01)
    assert k.gamma == pytest.approx(paper_gamma_bar(2 ** 0.75 * 0.01, k.beta, 0.7, 1.2, 0.95), rel=1e-13)
    assert abs(k.gamma - 175.30) > 100
    low_c2 = dataclasses.replace(paper, c2=(1.7, 0.004))
    k = T.theorem_constants(low_c2)
    assert k.c_min == 0.004 and k.beta_branch == "c_min" and k.beta == pytest.approx(0.008)


def test_lambda1_lambda2_residual_against_the_paper():
    """Λ1, Λ2 (l1 ≠ l2, r1 ≠ r2 ≠ λ) and the residual set (7) with T_c' equal the transcriptions."""
    c = controller()
    k = T.theorem_constants(c, tau_max=(300.0, 250.0), d_bar=(2.0, 3.0), sigma=0.7, delta=0.2)
    gap = 300.0 * (1 - math.tanh(1))
    lam1 = c.l1 + c.l2 + 0.5 * (c.a ** 2 + gap ** 2 + 3.0 ** 2 + 0.2 ** 2)
    assert k.Delta_bar == pytest.approx((gap, 250.0 * (1 - math.tanh(1))), rel=1e-15)
    assert k.Lambda1 == pytest.approx(lam1, rel=1e-14)
    assert k.Lambda2 == pytest.approx(paper_lambda2(c, k.gamma, 0.7, lam1), rel=1e-13)
    T_eff = c.Tc * k.gamma_required / k.gamma
    V = min((k.Lambda2 * T_eff / ((1 - c.phi) * k.alpha * k.gamma_required)) ** (4 / 3),
            (k.Lambda2 * T_eff / ((1 - c.phi) * (k.beta / 3) * k.gamma_required)) ** 0.5)
    assert k.residual_bound_V == pytest.approx(V, rel=1e-13)
    assert k.residual_bound_e1 == pytest.approx(math.sqrt(2 * V), rel=1e-13)
    sat = T.theorem_constants(dataclasses.replace(c, eta_drive="sat"), tau_max=(300.0, 250.0), d_bar=3.0,
                              sigma=0.7, delta=0.2)
    assert sat.Lambda1 == pytest.approx(lam1 - 0.5 * gap ** 2, rel=1e-14)


def test_lambda2_uses_r1_and_r2_where_the_paper_does():
    """Each leakage gain enters only its own terms: Λ2's derivatives in r1 and r2 are the paper's."""
    c = controller()
    lam2 = lambda cc: T.Lambda2(cc, 175.0, 0.7, 1.0)  # noqa: E731
    d_r1 = (lam2(dataclasses.replace(c, r1=c.r1 + 1e-3)) - lam2(c)) / 1e-3
    d_r2 = (lam2(dataclasses.replace(c, r2=c.r2 + 1e-3)) - lam2(c)) / 1e-3
    s = 175.0 / c.Tc
    assert d_r1 == pytest.approx(s * (0.7 ** 2 / (2 * c.lam) + 0.75 ** 3 / 4), rel=1e-6)
    assert d_r2 == pytest.approx(s * 0.7 ** 4 / c.lam ** 2 * (1 / 12 + 0.75 / c.rho ** 4), rel=1e-6)


def test_gamma_fast_path_equals_the_generated_evaluator_on_random_parameters():
    """The lemma's float γ̄ (kept for bitwise-stable s) equals the symbolic source's evaluator, 10⁴ sets, both branches."""
    rng = np.random.default_rng(11)
    branches = set()
    for _ in range(10_000):
        c = controller(p=rng.uniform(0.1, 0.9), q=rng.uniform(1.1, 3.0), phi=rng.uniform(0.05, 0.95),
                       rho=rng.uniform(0.05, 0.54), k1=(rng.uniform(0.01, 3),), k2=(rng.uniform(0.01, 3),),
                       c1=(rng.uniform(0.001, 3),), c2=(rng.uniform(0.001, 3),), r1=rng.uniform(0.01, 3),
                       r2=rng.uniform(0.01, 3))
        al, be = T.alpha(c), T.beta(c)
        branches.add((T.alpha_branch(c), T.beta_branch(c)))
        assert al == pytest.approx(N.alpha(c.k_min, c.r1), rel=0) and be == N.beta(c.rho, c.c_min, c.r2)
        g = T.gamma(c)
        assert g == pytest.approx(N.gamma(c.p, c.q, c.phi, al, be), rel=1e-12)
        assert T.gamma_required(c) == pytest.approx(N.gamma_required(c.phi, al, be), rel=1e-12)
    assert branches == {("r1", "r2"), ("r1", "c_min"), ("k_min", "r2"), ("k_min", "c_min")}


def test_lemma_hypotheses_become_pptnc_errors():
    """φ outside (0, 1) is a ConditionViolation with Lemma 2's code; a negative Λ2 an InputError."""
    with pytest.raises(ConditionViolation) as info:
        T.theorem_constants(controller(phi=1.2))
    assert info.value.code == "lemma2-phi"
    k = T.theorem_constants(controller())
    with pytest.raises(InputError) as info:
        T.residual_bounds(k, -1.0)
    assert info.value.code == "lemma2-domain"


def test_constants_expr_is_the_definitions_expanded():
    """The report's expressions equal the definitions: at a random point every one evaluates to the float."""
    import sympy as sp

    ex = T.constants_expr()
    S = ex["symbols"]
    c = controller(k1=(0.05,), k2=(0.04,), c1=(0.01,), c2=(0.02,))
    point = {S["p"]: c.p, S["q"]: c.q, S["phi"]: c.phi, S["rho"]: c.rho, S["k_min"]: c.k_min,
             S["c_min"]: c.c_min, S["a"]: c.a, S["l1"]: c.l1, S["l2"]: c.l2, S["r1"]: c.r1, S["r2"]: c.r2,
             S["lam"]: c.lam, S["Tc"]: c.Tc, S["Delta_bar"]: 80.0, S["d_bar"]: 2.0, S["delta"]: 0.3,
             S["sigma"]: 0.6}
    k = T.theorem_constants(c, tau_max=(80.0 / (1 - math.tanh(1)),), d_bar=2.0, sigma=0.6, delta=0.3)
    for key in ("alpha", "beta", "gamma", "gamma_required", "guaranteed_settling_time", "Lambda1", "Lambda2"):
        assert float(sp.N(ex[key].subs(point), 30)) == pytest.approx(getattr(k, key), rel=1e-12), key
