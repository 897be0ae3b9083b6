"""Tests of the pointwise step checks: they are the prover's steps, they pass true inequalities and catch broken
ones (teeth), and a change to a prover step reaches the audit's margin."""

import re
import tokenize
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from pptnc_proof.analysis.audit import steps
from pptnc_proof.theory.proof.steps import Step, conclusion_steps, proof_steps

T, N = 400, 2
AUDIT = Path(steps.__file__).resolve().parent


def _data(seed=0, **overrides):
    """Random asymmetric values for every data name a check may need, ``(T, N)`` or per joint."""
    rng = np.random.default_rng(seed)
    data = {name: rng.normal(size=(T, N)) for name in ("e1", "s2", "eta", "d", "varsigma", "F", "tau", "xi2_bar",
                                                       "Vdot", "Vdot_model")}
    data["psi2"] = rng.uniform(0.1, 3.0, size=(T, N))
    data["e1"] = rng.normal(scale=0.05, size=(T, N))
    bar = 40 * (0.3 * np.sign(data["e1"]) * np.sqrt(np.abs(data["e1"])) + 0.1 * data["e1"] ** 3)
    data["xi1_bar"], data["xi1"] = bar, -bar * np.tanh(data["e1"] * bar / 0.01)
    sigma = np.array([0.5, 3.0])
    data["sigma_hat"] = rng.normal(scale=4.0, size=(T, N))
    data.update(sigma=sigma, sigma_tilde=sigma - data["sigma_hat"], delta=np.array([0.3, 2.2]),
                d_bar=np.array([2.0, 2.5]), Delta_bar=np.array([3.0, 8.0]), Lambda2=np.array([5.0, 9.0]),
                s=43.8, alpha=0.1, beta=0.0214, a=2.3, l1=0.01, l2=0.021, lam=0.07, r1=0.1, r2=0.17, rho=0.45)
    data.update(overrides)
    return data


@pytest.fixture(scope="module")
def checks():
    """The audit's checks for the paper's law."""
    return {check.key: check for check in steps.pointwise_checks("g", False)}


def test_each_check_is_the_provers_step(checks):
    """Every check holds the prover's Step objects, and its margin ``variable + constant − lhs`` times its factor
    is the step's ``rhs − lhs`` (the chain's, summed) once the recorded values are written out again."""
    model = steps.audit_model("g", False)
    fresh = {st.id: st for st in proof_steps(model) + conclusion_steps(model)}
    S, L = model.sym, model.law
    back = {sp.Symbol("tau"): model.tau, sp.Symbol("xi1"): L.xi1(S.e1), sp.Symbol("xi1_bar"): L.xi1_bar(S.e1),
            sp.Symbol("xi2_bar"): L.xi2_bar(S.s2, model.sigma_hat, S.psi2, S.eta),
            sp.Symbol("sigma_hat"): model.sigma_hat, sp.Symbol("F"): S.w + S.Delta}
    names = {sp.Symbol(name): symbol for name, symbol in S.by_name().items() if name not in ("tau", "sigma_hat", "F")}
    names.update({sp.Symbol(n): getattr(model.constants, n) for n in ("alpha", "beta", "Lambda2")})
    assert [key for key, *_ in steps.CHECKS] == list(checks)
    for key, check in checks.items():
        assert all(isinstance(st, Step) for st in check.steps)
        assert [st.id for st in check.steps] == [i for k, _, _, ids, _, _ in steps.CHECKS if k == key for i in ids]
        for st in check.steps:
            assert st.lhs == fresh[st.id].lhs and st.rhs == fresh[st.id].rhs, (key, st.id)
        if len(check.steps) == 1:
            assert check.steps[0].audit == key
        if check.conclusion:
            continue  # its left side is the V̇ the audit computes; the right side is checked below
        scale = -check.factor if check.factor.could_extract_minus_sign() else check.factor  # swapped sides
        margin = (check.variable + check.constant - check.lhs).xreplace(names).xreplace(back) * scale
        proof_margin = sum(st.rhs - st.lhs for st in check.steps)
        assert sp.simplify(sp.expand(margin - proof_margin)) == 0, key
    for key in ("(62) proof model", "(62)"):
        rhs = (checks[key].variable + checks[key].constant).xreplace(names)
        assert sp.expand(rhs - checks[key].steps[0].rhs) == 0


def test_each_step_margin_equals_its_transcription(checks):
    """margin = rhs − lhs of each check, written out again by hand (asymmetric per-joint σ, δ, d̄, Δ̄; l1 ≠ l2)."""
    data = _data(3)
    g = data.get
    e1, s2, st, sh, sigma, rho, lam = g("e1"), g("s2"), g("sigma_tilde"), g("sigma_hat"), g("sigma"), g("rho"), g("lam")
    kappa = 0.2785
    V1, V2, V3 = e1 ** 2 / 2, s2 ** 2 / 2, st ** 2 / (2 * lam)
    V = V1 + V2 + V3
    decay = g("s") * (g("alpha") * V ** 0.75 + g("beta") / 3 * V ** 2)
    expected = {
        "(43)": -e1 * g("xi1_bar") + kappa * g("l1") - e1 * g("xi1"),
        "(44)": -s2 * g("xi2_bar") + kappa * g("l2") - s2 * g("tau"),
        "(45)": s2 ** 2 * sigma * g("psi2") / (2 * g("a") ** 2) + g("a") ** 2 / 2 + s2 ** 2 / 2 + g("delta") ** 2 / 2
        - s2 * g("F"),
        "(47)": s2 ** 2 / 2 + g("d_bar") ** 2 / 2 - s2 * g("d"),
        "(47) saturation gap": s2 ** 2 / 2 + g("Delta_bar") ** 2 / 2 - s2 * g("varsigma"),
        "(49)": -st ** 2 / 2 + sigma ** 2 / 2 - st * sh,
        "(52)-(57) AM-GM": sigma ** 4 / 12 - (st * sigma ** 3 - 3 * st ** 2 * sigma ** 2),
        "(52)-(57) Lemma 5": 9 / 4 * rho ** (4 / 3) * st ** 4 + 3 / 4 * rho ** -4 * sigma ** 4 - 3 * st ** 3 * sigma,
        "(52)-(57)": sigma ** 4 / 12 + 0.75 * rho ** -4 * sigma ** 4 - (1 - 2.25 * rho ** (4 / 3)) * st ** 4
        - st * sh ** 3,
        "(58)": V3 + 27 / 256 - V3 ** 0.75,
        "(60)": V1 ** 0.75 + V2 ** 0.75 + V3 ** 0.75 - V ** 0.75,
        "(61)": V1 ** 2 + V2 ** 2 + V3 ** 2 - V ** 2 / 3,
        "(62) proof model": -decay + g("Lambda2") - g("Vdot_model"),
        "(62)": -decay + g("Lambda2") - g("Vdot"),
    }
    assert set(expected) == set(checks)
    t = np.linspace(0.0, 1.0, T)
    for key, margin in expected.items():
        result = checks[key].check(t, data)
        assert result.key == key and result.equation == checks[key].equation
        np.testing.assert_allclose(result.margins, margin, rtol=1e-12, atol=1e-12, err_msg=key)


def test_lemma3_step_holds_and_a_broken_xi1_fails(checks):
    """(43) holds for the law's ξ1 at κ = 0.2785, tightly; with the recorded ξ1 halved (a controller pushing
    half as hard as the law) the data fails it."""
    t, data = np.linspace(0, 1, T), _data()
    good = checks["(43)"].check(t, data)
    assert good.verdict == "holds" and good.holds_fraction == 1.0
    assert good.tightness is not None and 1.0 <= good.tightness < 1.5
    bad = checks["(43)"].check(t, _data(xi1=0.5 * _data()["xi1"]))
    assert bad.verdict == "fails" and bad.holds_fraction < 1.0 and bad.worst_margin < 0


def test_young_step_fails_where_the_bound_is_not_covered(checks):
    """(47) holds while |d| ≤ d̄ and fails once the disturbance exceeds the stated d̄ (the sampled method)."""
    t = np.linspace(0, 1, T)
    d = np.random.default_rng(1).uniform(-2, 2, size=(T, N))
    assert checks["(47)"].check(t, _data(d=d)).holds
    broken = checks["(47)"].check(t, _data(d=d, d_bar=np.array([0.1, 0.1])))
    assert not broken.holds and broken.method == "sampled"
    assert broken.worst_time in t and broken.worst_joint in (0, 1)


def test_sigma_bounds_hold_for_any_estimate(checks):
    """(49), AM-GM, Lemma 5 and the combined σ̃σ̂³ bound hold for random σ̂ and σ (they are algebraic); the
    combined bound with ρ above Theorem 1's limit (the Lemma-5 weight 9/4 ρ^{4/3} > 1) still holds (the
    constant grows) — but a σ̂ inconsistent with σ̃ = σ − σ̂ breaks (49)."""
    t = np.linspace(0, 1, T)
    for key in ("(49)", "(52)-(57) AM-GM", "(52)-(57) Lemma 5", "(52)-(57)"):
        assert checks[key].check(t, _data()).holds, key
        assert checks[key].check(t, _data(rho=0.9)).holds, key
    data = _data()
    assert not checks["(49)"].check(t, _data(sigma_hat=data["sigma_hat"] + 3.0)).holds


def test_lemma4_steps_and_loose_verdict(checks):
    """(58), (60), (61) hold on any state; (62) with a constant 1e6× what the data needs is 'holds-loose'."""
    t = np.linspace(0, 1, T)
    for key in ("(58)", "(60)", "(61)"):
        assert checks[key].check(t, _data()).verdict == "holds", key
    calm = dict(Vdot=np.full((T, N), 1.0), sigma_tilde=np.zeros((T, N)))  # the constant needed is ~ 20
    loose = checks["(62)"].check(t, _data(Lambda2=np.array([1e6, 1e6]), **calm))
    assert loose.status == "holds-loose" and loose.verdict == "holds" and loose.loose and loose.tightness > 1e3
    tight = checks["(62)"].check(t, _data(Lambda2=np.array([1e3, 1e3]), **calm))
    assert tight.status == "holds" and not tight.loose


def test_a_mutated_prover_step_changes_the_audit_margin(monkeypatch):
    """Teeth: (45)'s Young constant a²/2 made a² in the prover's step moves the audit's margin by a²/2 — the
    audit evaluates the prover's expression, not a copy of it."""
    import pptnc_proof.theory.proof.steps as prover_steps

    real = prover_steps.proof_steps

    def mutant(model):
        out = real(model)
        S = model.sym
        return [prover_steps.Step(st.id, st.equation, st.title, st.lhs, st.rhs + S.a ** 2 / 2, st.method,
                                  st.hypotheses, st.lemma, st.audit) if st.id == "45" else st for st in out]

    t, data = np.linspace(0, 1, T), _data()
    before = {c.key: c.check(t, data) for c in steps.pointwise_checks(model=steps.audit_model())}
    monkeypatch.setattr(prover_steps, "proof_steps", mutant)
    after = {c.key: c.check(t, data) for c in steps.pointwise_checks(model=steps.audit_model())}
    np.testing.assert_allclose(after["(45)"].margins - before["(45)"].margins, data["a"] ** 2 / 2, rtol=1e-12)
    assert after["(45)"].constant == pytest.approx(before["(45)"].constant + data["a"] ** 2 / 2)
    assert all(np.array_equal(after[k].margins, before[k].margins) for k in before if k != "(45)")


def test_a_law_mutant_reaches_the_audit():
    """Teeth through the law: (30)'s leakage with its sign flipped flips the left side of the (49) check."""
    from pptnc_proof.theory.law import PPTNCLaw
    from pptnc_proof.theory.proof.model import ClosedLoopModel

    class Flip(PPTNCLaw):
        def sigma_hat_dot(self, sigma_hat, s2, psi2):
            S = self.symbols
            return S.lam / (2 * S.a ** 2) * s2 ** 2 * psi2 + S.s * (S.r1 * sigma_hat + S.r2 / S.lam * sigma_hat ** 3)

    base = steps.audit_model()
    flipped = ClosedLoopModel(law=Flip(symbols=base.sym.law), symbols=base.sym, constants=base.constants)
    good = {c.key: c for c in steps.pointwise_checks(model=base)}["(49)"]
    bad = {c.key: c for c in steps.pointwise_checks(model=flipped)}["(49)"]
    assert sp.expand(good.lhs + bad.lhs) == 0
    t, data = np.linspace(0, 1, T), _data()
    assert not np.allclose(good.check(t, data).margins, bad.check(t, data).margins)


def test_the_variants_of_the_law_have_their_steps():
    """The saturation-gap step exists for the paper's drive only; the nonsingular law has every step."""
    keys = lambda *a: [c.key for c in steps.pointwise_checks(*a)]  # noqa: E731
    assert "(47) saturation gap" in keys("g", False) and "(47) saturation gap" not in keys("sat", False)
    assert keys("g", True) == keys("g", False)


def test_missing_data_is_named(checks):
    """A check asked to evaluate without one of its inputs says which."""
    data = _data()
    del data["xi1_bar"]
    with pytest.raises(KeyError, match="xi1_bar"):
        checks["(43)"].check(np.linspace(0, 1, T), data)


def test_no_inequality_is_typed_again_in_the_audit():
    """The audit's modules hold no copy of a step's formula or of a lemma constant: no Young halves of a², d̄²,
    Δ̄², no κ·l, no 1/12, 9/4, 3/4 ρ^{−4}, 27/256, and no import of the lemma objects' numbers."""
    forbidden = [r"kappa\s*\*\s*l[12]", r"a\s*\*\*\s*2\s*/\s*2", r"d_bar\s*\)?\s*\*\*\s*2\s*/\s*2",
                 r"Delta_bar\s*\)?\s*\*\*\s*2\s*/\s*2", r"/\s*12\b", r"9\s*/\s*4", r"27\s*/\s*256",
                 r"PROOF_INSTANCE", r"cubic_split_bound_rhs", r"zuo_factor", r"POWER_BOUND_CONSTANT",
                 r"SIGMA_HAT_WEIGHT", r"from lemmas"]
    for path in sorted(AUDIT.glob("*.py")):
        with path.open("rb") as handle:  # the code without its comments and strings (docstrings cite formulas)
            code = " ".join(tok.string for tok in tokenize.tokenize(handle.readline)
                            if tok.type not in (tokenize.COMMENT, tokenize.STRING))
        for pattern in forbidden:
            assert not re.search(pattern, code), (path.name, pattern)


def test_identity_check_catches_a_missing_term():
    """The decomposition check passes an exact sum and fails when one gap term is left out."""
    t = np.linspace(0, 1, T)
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(T, N)), rng.normal(size=(T, N))
    scale = np.abs(a) + np.abs(b)
    assert steps.check_identity("id", "a+b", t, a + b, a + b, scale).holds
    assert not steps.check_identity("id", "a+b vs a", t, a + b, a, scale).holds


def test_every_labelled_prover_step_is_audited():
    """Each prover step carrying an audit key has its check, and the keys the proof checker is asked about are
    exactly the checks' plus the V̇ decomposition."""
    model = steps.audit_model("g", False)
    keys = {key for key, *_ in steps.CHECKS}
    labelled = {st.audit for st in proof_steps(model) + conclusion_steps(model) if st.audit}
    assert labelled <= keys and len(labelled) == len(keys) - 1  # the combined (52)-(57) chain has no single step
    assert set(steps.AUDIT_KEYS) == keys | {"(38)-(62) decomposition"}
    assert steps.AUDIT_KEYS["(52)-(57)"] == ("step.52", "step.53-56", "step.57")
