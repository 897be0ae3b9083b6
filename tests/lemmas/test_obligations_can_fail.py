"""Every lemma obligation can fail: fed a perturbed formula or constant, it must come out not ok.

The verifier behind ``pptnc lemmas`` would be worthless if an obligation
could not fail (a tolerance of 1e7, a comparison that always passes, a
symbolic check hard-wired to ok). For each of the obligations of Lemmas 1–5
and the bounds B1–B4 this module feeds the obligation's own check a wrong
claim — a closed form off by a factor, a constant nudged, a weight swapped,
a comparison bound shrunk — and asserts it reports a failure (through
:func:`lemmas.base.run_obligation`, as the verifier runs it), next to the
unperturbed call, which must hold. A teeth obligation (a search that must
find a violation of a weakened statement) is fed the *true* statement and
must report that it found nothing.
"""

import pytest

from lemmas import bounds, lemma1, lemma2, lemma3, lemma4, lemma5, smt
from lemmas.base import run_obligation


def smt_rational(p, q):
    """The exact rational p/q as sympy makes it (for the claimed statements of the z3 checks)."""
    import sympy as sp

    return sp.Rational(p, q)

SAMPLES, SEED = 60, 0


def _verdict(check):
    """``ok`` of an obligation check run as the verifier runs it."""
    return run_obligation("test", "symbolic", check).ok


def _times(f, factor):
    """``f`` with its value multiplied by ``factor``."""
    return lambda *args: factor * f(*args)


#: ``id -> (the obligation as the verifier calls it, the same check fed a wrong claim)``.
CASES = {
    # Lemma 1
    "lemma1.symbolic.beta_substitution": (
        lambda: lemma1._symbolic_derivation(),
        lambda: lemma1._symbolic_derivation(closed_form=_times(lemma1.gamma_lemma1_expr, 2))),
    "lemma1.symbolic.kp_lt_1_necessary": (
        lambda: lemma1._symbolic_necessity("zero"), lambda: lemma1._symbolic_necessity("zero", limit_scale=2)),
    "lemma1.symbolic.kq_gt_1_necessary": (
        lambda: lemma1._symbolic_necessity("infinity"),
        lambda: lemma1._symbolic_necessity("infinity", limit_scale=2)),
    "lemma1.certified.closed_form_vs_arb_quadrature": (
        lambda: lemma1._certified_closed_form(SEED, n=2),
        lambda: lemma1._certified_closed_form(SEED, n=2, closed_of=_times(lemma1.gamma_lemma1_arb, 1.0001))),
    "lemma1.sampled.closed_form_vs_quad": (
        lambda: lemma1._sampled_closed_form(SAMPLES, SEED),
        lambda: lemma1._sampled_closed_form(SAMPLES, SEED, closed_of=_times(lemma1.gamma_lemma1, 1 + 1e-5))),
    "lemma1.sampled.teeth_kp_ge_1_diverges": (
        lambda: lemma1._teeth_divergence(SEED), lambda: lemma1._teeth_divergence(SEED, p=0.5)),
    # Lemma 2
    "lemma2.symbolic.gamma_bar_is_lemma1_phi_share": (
        lambda: lemma2._symbolic_phi_share(),
        lambda: lemma2._symbolic_phi_share(gamma_of=lambda ab, bb, p, q, phi: lemma2.gamma_bar_expr(
            ab, bb, p, q, phi) * phi)),
    "lemma2.symbolic.case1_threshold": (
        lambda: lemma2._case_reduction(1), lambda: lemma2._case_reduction(1, threshold_scale=2)),
    "lemma2.symbolic.case2_threshold": (
        lambda: lemma2._case_reduction(2), lambda: lemma2._case_reduction(2, threshold_scale=2)),
    "lemma2.certified.gamma_bar_vs_arb_quadrature": (
        lambda: lemma2._certified_phi_share(SEED, n=1),
        lambda: lemma2._certified_phi_share(SEED, n=1, gamma_of=_times(lemma2.gamma_bar_arb, 1.0001))),
    "lemma2.sampled.case_inequalities": (
        lambda: lemma2._sampled_cases(SAMPLES, SEED),
        lambda: lemma2._sampled_cases(SAMPLES, SEED, bound_of=_times(lemma2.residual_bound_V, 1e-6))),
    "lemma2.sampled.reaching_time_le_Tc": (
        lambda: lemma2._sampled_settling(10, SEED),
        lambda: lemma2._sampled_settling(10, SEED, reach_of=lambda *a: 1.001 * a[6])),
    "lemma2.sampled.teeth_below_threshold": (
        lambda: lemma2._teeth_below_threshold(SAMPLES, SEED),
        lambda: lemma2._teeth_below_threshold(SAMPLES, SEED, below=False)),
    # Lemma 3
    "lemma3.symbolic.lower_bound_0": (
        lambda: lemma3._symbolic_lower_bound(),
        lambda: lemma3._symbolic_lower_bound(closed=lambda x: 2 * x / (lemma3_exp(2 * x) + 2))),
    "lemma3.symbolic.max_is_lambertw": (
        lambda: lemma3._symbolic_stationary_point(),
        lambda: lemma3._symbolic_stationary_point(derivative=lambda x: 2 * lemma3_exp(-2 * x)
                                                  * (1 + lemma3_exp(-2 * x) - x) / (1 + lemma3_exp(-2 * x)) ** 2)),
    "lemma3.certified.kappa_star_le_0.2785": (
        lambda: lemma3._certified_kappa(), lambda: lemma3._certified_kappa(bound="0.2784")),
    "lemma3.certified.global_sup_le_0.2785": (
        lambda: lemma3._certified_global_sup(), lambda: lemma3._certified_global_sup(bound="0.2784")),
    "lemma3.sampled.bounds": (
        lambda: lemma3._sampled_bounds(SAMPLES, SEED),
        lambda: lemma3._sampled_bounds(SAMPLES, SEED, gap_of=_times(lemma3.tanh_gap, 1.01))),
    "lemma3.sampled.teeth_kappa_0.27": (
        lambda: lemma3._teeth_kappa(SAMPLES, SEED), lambda: lemma3._teeth_kappa(SAMPLES, SEED, kappa=0.2785)),
    # Lemma 4
    "lemma4.symbolic.p2_n2_n3_sum_of_squares": (
        lambda: lemma4._symbolic_p2(),
        lambda: lemma4._symbolic_p2(sos_of=lambda xi: sum((a - b) ** 2 for a, b in zip(xi, xi[1:])))),
    "lemma4.symbolic.p3/4_n2_n3_homogeneity": (
        lambda: lemma4._symbolic_p34(), lambda: lemma4._symbolic_p34(p="5/4")),
    "lemma4.sampled.general_n_p": (
        lambda: lemma4._sampled_general(SAMPLES, SEED),
        lambda: lemma4._sampled_general(SAMPLES, SEED, bound=_times(lemma4.zuo_lower_bound, 1.001))),
    "lemma4.sampled.teeth_drop_n_factor": (
        lambda: lemma4._teeth_drop_factor(SAMPLES, SEED),
        lambda: lemma4._teeth_drop_factor(SAMPLES, SEED, keep_factor=True)),
    # Lemma 5
    "lemma5.symbolic.weighted_am_gm": (
        lambda: lemma5._symbolic_general(), lambda: lemma5._symbolic_general(weight=lambda i1, i2: i2 / (i1 + i2))),
    "lemma5.symbolic.instance_3_1_rho43": (
        lambda: lemma5._symbolic_instance(), lambda: lemma5._symbolic_instance(coefficient="2")),
    "lemma5.sampled.general": (
        lambda: lemma5._sampled_general(SAMPLES, SEED),
        lambda: lemma5._sampled_general(SAMPLES, SEED, rhs_of=_times(lemma5.young_qian_lin_rhs, 0.999))),
    "lemma5.sampled.teeth_swapped_weights": (
        lambda: lemma5._teeth_swapped_weights(SAMPLES, SEED),
        lambda: lemma5._teeth_swapped_weights(SAMPLES, SEED, swapped=False)),
    # Bounds
    "bounds.B1.symbolic.general_max": (
        lambda: bounds._b1_symbolic_general(),
        lambda: bounds._b1_symbolic_general(constant_of=lambda p: (1 - p) * p ** (p / (1 - p)) * 2)),
    "bounds.B1.symbolic.instance_p3/4": (
        lambda: bounds._b1_symbolic_instance(), lambda: bounds._b1_symbolic_instance(const="27/320")),
    "bounds.B1.sampled.general": (
        lambda: bounds._b1_sampled(SAMPLES, SEED), lambda: bounds._b1_sampled(SAMPLES, SEED, scale=0.99)),
    "bounds.B1.sampled.teeth_constant_0.9": (
        lambda: bounds._b1_teeth(SEED), lambda: bounds._b1_teeth(SEED, factor=1.01)),
    "bounds.B2.symbolic.square": (
        lambda: bounds._b2_symbolic(), lambda: bounds._b2_symbolic(rhs_of=lambda st, s: -st ** 2 / 2 + s ** 2 / 4)),
    "bounds.B2.sampled.general": (
        lambda: bounds._b2_sampled(SAMPLES, SEED),
        lambda: bounds._b2_sampled(SAMPLES, SEED, rhs_of=lambda st, s: -st ** 2 / 2 + s ** 2 / 4)),
    "bounds.B2.sampled.teeth_drop_sigma2": (
        lambda: bounds._b2_teeth(SAMPLES, SEED), lambda: bounds._b2_teeth(SAMPLES, SEED, drop=False)),
    "bounds.B3.symbolic.square_and_sharpness": (
        lambda: bounds._b3_symbolic(), lambda: bounds._b3_symbolic(constant="1/13")),
    "bounds.B3.sampled.max_over_sigma_tilde": (
        lambda: bounds._b3_sampled(20, SEED), lambda: bounds._b3_sampled(20, SEED, constant=1 / 12.01)),
    "bounds.B3.sampled.teeth_constant_1/13": (
        lambda: bounds._b3_teeth(SEED), lambda: bounds._b3_teeth(SEED, constant=1 / 11)),
    "bounds.B4.symbolic.split_B3_lemma5": (
        lambda: bounds._b4_symbolic(), lambda: bounds._b4_symbolic(coefficient="2")),
    "bounds.B4.sampled.general": (
        lambda: bounds._b4_sampled(SAMPLES, SEED),
        lambda: bounds._b4_sampled(SAMPLES, SEED, rhs_of=lambda st, s, rho: bounds.sigma_hat_cubed_bound_rhs(
            st, s, rho) - 0.01 * st ** 4)),
    "bounds.B4.sampled.teeth_drop_young_term": (
        lambda: bounds._b4_teeth(SAMPLES, SEED), lambda: bounds._b4_teeth(SAMPLES, SEED, drop=False)),
    # z3 checks of the polynomial statements (lemmas.smt): the lemma's relation, and a claimed one that is false
    "lemma4.smt.p2_n2": (lambda: smt.smt_check("lemma4.smt.p2_n2"),
                         lambda: smt.smt_check("lemma4.smt.p2_n2", claim=lambda c: c.func(c.lhs, 2 * c.rhs))),
    "lemma4.smt.p2_n3": (lambda: smt.smt_check("lemma4.smt.p2_n3"),
                         lambda: smt.smt_check("lemma4.smt.p2_n3", claim=lambda c: c.func(c.lhs, 2 * c.rhs))),
    "lemma5.smt.instance_3_1_rho43": (
        lambda: smt.smt_check("lemma5.smt.instance_3_1_rho43"),
        lambda: smt.smt_check("lemma5.smt.instance_3_1_rho43", claim=lambda c: c.func(c.lhs, c.rhs / 2))),
    "bounds.B1.smt.instance_p3/4": (
        lambda: smt.smt_check("bounds.B1.smt.instance_p3/4"),
        lambda: smt.smt_check("bounds.B1.smt.instance_p3/4",
                              claim=lambda c: c.func(c.lhs, c.rhs - smt_rational(1, 1000)))),
    "bounds.B2.smt": (lambda: smt.smt_check("bounds.B2.smt"),
                      lambda: smt.smt_check("bounds.B2.smt", claim=lambda c: c.func(c.lhs, smt_rational(9, 10) * c.rhs))),
    "bounds.B3.smt": (lambda: smt.smt_check("bounds.B3.smt"),
                      lambda: smt.smt_check("bounds.B3.smt", claim=lambda c: c.func(c.lhs, smt_rational(9, 10) * c.rhs))),
    "bounds.B4.smt": (lambda: smt.smt_check("bounds.B4.smt"),
                      lambda: smt.smt_check("bounds.B4.smt", claim=lambda c: c.func(
                          c.lhs, c.rhs - sorted(c.free_symbols, key=str)[1] ** 4 / 100))),
}


def lemma3_exp(x):
    """sympy's exp (the perturbed closed forms of Lemma 3 are sympy expressions)."""
    import sympy

    return sympy.exp(x)


@pytest.mark.slow
def test_every_obligation_has_a_negative_case():
    """The table covers every obligation the verifier discharges (40), by id."""
    import lemmas

    ids = {ob.id for lemma in lemmas.ALL for ob in lemma.verify(samples=5, seed=0)}
    assert ids == set(CASES), sorted(ids ^ set(CASES))


@pytest.mark.slow
@pytest.mark.parametrize("ob_id", sorted(CASES))
def test_obligation_holds_and_fails_when_its_claim_is_wrong(ob_id):
    """The obligation holds as stated and fails when fed the wrong claim (both sides of each verdict)."""
    holds, perturbed = CASES[ob_id]
    assert _verdict(holds) is True, ob_id
    assert _verdict(perturbed) is False, ob_id


#: Negative cases whose wrong claim takes over a second and a half to refute (sympy simplification of a general
#: statement): the slow table runs them; every other one runs in the quick loop too.
SLOW_NEGATIVES = {"lemma5.symbolic.weighted_am_gm", "lemma2.symbolic.gamma_bar_is_lemma1_phi_share",
                  "bounds.B1.symbolic.general_max"}


@pytest.mark.parametrize("ob_id", sorted(set(CASES) - SLOW_NEGATIVES))
def test_the_negative_cases_in_the_quick_loop(ob_id):
    """Every obligation but the three slowest fails when fed the wrong claim, in the quick loop: a check
    hard-wired to pass, or a tolerance made a million times looser, is caught without the slow suite."""
    assert _verdict(CASES[ob_id][1]) is False
