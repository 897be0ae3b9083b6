"""Level 1 of the verdict ladder: Theorem 1's hypotheses and constants, as stated.

Source: Sai, Xu & Zhang 2023, Theorem 1, Remark 4, eqs. (28), (62); the
project's docs/reconstruction.md, section "Theorem 1". Every number here is
an exact evaluation of the stated conditions on the user's parameters (no
sampling, no simulation).

=============================  =========  ==================================================
code                           severity   condition
=============================  =========  ==================================================
``p-range``                    violation  ``0 < p < 1`` (Theorem 1, Lemma 2)
``q-range``                    violation  ``q > 1``
``phi-range``                  violation  ``0 < phi < 1``
``rho-range``                  violation  ``0 < rho < (2/3)^{3/2} ≈ 0.5443``
``gain-nonpositive``           violation  each of ``k1 k2 c1 c2 a l1 l2 r1 r2 lam Tc > 0``
``beta-nonpositive``           violation  ``β = min{2c_min, 2r2 − 4.5ρ^{4/3}r2} > 0`` (reported when
                                          c, r2 > 0, i.e. when ρ ≥ (2/3)^{3/2} causes it)
``gamma-not-finite``           violation  γ (28) and γ_required are finite and > 0
``settling-bound-exceeds-Tc``  violation  ``T_c·γ_required/γ ≤ T_c`` (finding under (62))
``settling-bound-conservative`` info      the theorem's bound is below T_c: by how much
``alpha-branch``               info       which term sets α; smallest k_min keeping it
``beta-branch``                info       which term sets β; smallest c_min keeping it
``residual-bound``             info       Λ2 and the residual bound on V, |e1| ([bounds])
``residual-bound-unknown``     warning    σ or δ missing: Λ2 needs ``pptnc audit``
``theorem-1p-settling-bound``  info/warn  Theorem 1′ (the project's, docs/reconstruction.md):
                                          ``β′ = min{c_min, 2r2 − 4.5ρ^{4/3}r2} > 0`` and its
                                          settling bound ``T_c·γ′_req/γ`` vs T_c (warning above)
=============================  =========  ==================================================
"""

import math

from pptnc_proof.analysis.checker.report import Finding, number_text
from pptnc_proof.errors import ConditionViolation, InputError
from pptnc_proof.theory.theorem import rho_max

__all__ = [
    "RHO_MAX",
    "POSITIVE_PARAMETERS",
    "HYPOTHESIS_CODES",
    "hypothesis_findings",
    "constants_findings",
    "safe_constants",
    "theorem1p_settling_finding",
]

#: Upper limit of ρ: ``2 − 4.5 ρ^{4/3} > 0`` iff ``ρ < (4/9)^{3/4} = (2/3)^{3/2}`` (:func:`pptnc_proof.theory.theorem.rho_max`).
RHO_MAX = rho_max()
#: Parameters Theorem 1 needs strictly positive.
POSITIVE_PARAMETERS = ("k1", "k2", "c1", "c2", "a", "l1", "l2", "r1", "r2", "lam", "Tc")
#: Codes of a failing hypothesis proper (the theorem has nothing to say then).
HYPOTHESIS_CODES = ("p-range", "q-range", "phi-range", "rho-range", "gain-nonpositive",
                    "beta-nonpositive", "gamma-not-finite")

_PAPER_VALUES = {"k1": "20", "k2": "15 or 5", "c1": "1.7", "c2": "1.7", "a": "2", "l1": "0.01", "l2": "0.01",
                 "r1": "0.1", "r2": "0.1 or 2", "lam": "0.1", "Tc": "4"}


def _finding(code, parameter, message, suggestion="", severity="violation"):
    """A finding of this level."""
    return Finding(code, parameter, message, suggestion, severity, "hypotheses")


def hypothesis_findings(controller):
    """The hypotheses of Theorem 1 on the user's parameters.

    Sai, Xu & Zhang 2023, Theorem 1 and Remark 4 [text]: ``0 < p < 1``,
    ``q > 1``, ``0 < φ < 1``, ``0 < ρ < (2/3)^{3/2}``, positive gains.

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams

    Returns
    -------
    list of Finding
    """
    c = controller
    out = []
    if not 0 < c.p < 1:
        out.append(_finding("p-range", "p", f"p = {c.p:g} must satisfy 0 < p < 1 (the power of the slow term)",
                            "use Remark 4's p = 0.7"))
    if not c.q > 1:
        out.append(_finding("q-range", "q", f"q = {c.q:g} must satisfy q > 1 (the power of the fast term)",
                            "use Remark 4's q = 1.2"))
    if not 0 < c.phi < 1:
        out.append(_finding("phi-range", "phi", f"phi = {c.phi:g} must satisfy 0 < phi < 1 (Lemma 2)",
                            "use Remark 4's phi = 0.95"))
    if not 0 < c.rho < RHO_MAX:
        out.append(_finding("rho-range", "rho", f"rho = {c.rho:g} must satisfy 0 < rho < (2/3)^(3/2) = "
                            f"{RHO_MAX:.4f}; otherwise the sigma-hat leakage term of beta is not positive",
                            "use Remark 4's rho = 0.5"))
    for name in POSITIVE_PARAMETERS:
        value = getattr(c, name)
        values = value if isinstance(value, tuple) else (value,)
        if not all(v > 0 for v in values):
            out.append(_finding("gain-nonpositive", name, f"{name} = {_fmt(value)} must be > 0 (Theorem 1)",
                                f"set {name} to a positive value (paper: {_PAPER_VALUES[name]})"))
    return out


def _fmt(value):
    """A number or a tuple of numbers, compactly."""
    if isinstance(value, tuple):
        return _fmt(value[0]) if len(value) == 1 else "[" + ", ".join(f"{v:g}" for v in value) + "]"
    return f"{value:g}"


def safe_constants(scenario):
    """Theorem constants, or the error that stopped them.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    tuple
        ``(TheoremConstants or None, exception or None)``.
    """
    from pptnc_proof.dynamics.plant import constants_for_scenario

    try:
        return constants_for_scenario(scenario), None
    except (ConditionViolation, InputError, OverflowError, ValueError, ZeroDivisionError) as error:
        return None, error


def _beta_finding(controller):
    """``beta-nonpositive`` when β ≤ 0 (Theorem 1 [text]), evaluated only for ρ > 0."""
    from pptnc_proof.theory.theorem import beta

    c = controller
    if not (c.rho > 0 and c.r2 > 0 and c.c_min > 0):
        return []  # beta <= 0 then follows from a reported rho or gain violation
    value = beta(c)
    if value > 0:
        return []
    return [_finding("beta-nonpositive", "rho, r2, c1, c2",
                     f"beta = min(2 c_min, 2 r2 - 4.5 rho^(4/3) r2) = {value:g} is not positive, so (62) gives "
                     "no convergence of the fast term",
                     f"lower rho below {RHO_MAX:.4f} (Remark 4: 0.5) and keep r2, c1, c2 > 0")]


def _gamma_finding(consts, error):
    """``gamma-not-finite`` when γ or γ_required cannot be computed or is not finite."""
    if consts is not None and all(math.isfinite(v) and v > 0 for v in (consts.gamma, consts.gamma_required)):
        return []
    why = str(error) if error is not None else (f"gamma = {number_text(consts.gamma)}, gamma_required = "
                                                f"{number_text(consts.gamma_required)}")
    return [_finding("gamma-not-finite", "alpha, beta, p, q, phi",
                     f"gamma (28) is not a finite positive number: {why}",
                     "bring alpha/beta to a moderate ratio (r1, r2 around 0.1-2, k and c above the thresholds)")]


def _settling_finding(consts):
    """The γ finding under (62): the theorem's settling bound vs T_c (Sai, Xu & Zhang 2023, (62) [recon]).

    The bound is what Theorem 1 would guarantee where its proof applies; the
    coverage level says whether it does for this plant, so the words here are
    "the theorem's bound", never "guaranteed".
    """
    t, tc = consts.guaranteed_settling_time, consts.Tc
    ratio = f"gamma_required = {consts.gamma_required:.4g} (Lemma 2 for (62), powers 3/4 and 2) vs " \
            f"gamma = {consts.gamma:.4g} (28) with p, q as given"
    if t > tc:
        return _finding("settling-bound-exceeds-Tc", "p, q, Tc",
                        f"Theorem 1's own bound on the settling time is {t:.4g} s > Tc = {tc:g} s: {ratio} [recon]",
                        f"ask for Tc = {tc * tc / t:.4g} s to have the theorem's bound at {tc:g} s, or accept "
                        f"{t:.4g} s")
    return _finding("settling-bound-conservative", "p, q, Tc",
                    f"Theorem 1's bound on the settling time is {t:.4g} s <= Tc = {tc:g} s ({tc / t:.3g}x margin); "
                    f"{ratio} [recon]", "", "info")


def _branch_findings(controller, consts):
    """Which min-branch sets α and β, and the smallest k_min, c_min that keep them."""
    from pptnc_proof.theory.theorem import alpha_keeping_k_min, beta_keeping_c_min

    c = controller
    k_floor, c_floor = alpha_keeping_k_min(c), beta_keeping_c_min(c)
    if consts.alpha_branch == "r1":
        a_msg = (f"alpha = r1 = {c.r1:g}: set by the leakage r1, so k1, k2 can be lowered to "
                 f"k_min >= r1/2^(3/4) = {k_floor:.4g} without changing alpha, beta or gamma")
    else:
        a_msg = f"alpha = 2^(3/4) k_min = {consts.alpha:.4g} < r1: raising k_min to {k_floor:.4g} raises alpha to r1"
    if consts.beta_branch == "r2":
        b_msg = (f"beta = 2 r2 - 4.5 rho^(4/3) r2 = {consts.beta:.4g}: set by r2 and rho, so c1, c2 can be lowered "
                 f"to c_min >= {c_floor:.4g} without changing alpha, beta or gamma")
    else:
        b_msg = f"beta = 2 c_min = {consts.beta:.4g}: raising c_min to {c_floor:.4g} raises beta to its r2 branch"
    return [_finding("alpha-branch", "k1, k2, r1", a_msg, "", "info"),
            _finding("beta-branch", "c1, c2, r2, rho", b_msg, "", "info")]


def _residual_finding(consts):
    """Λ2 and the residual set (7) applied to (62), or why they are unknown."""
    if consts.residual_bound_V is None:
        missing = [n for n in ("sigma", "delta") if getattr(consts, n) is None]
        return _finding("residual-bound-unknown", "[bounds] sigma, delta",
                        f"Lambda2 and the residual bound need {' and '.join(missing) or 'the torque limits'} "
                        "(sigma = ||W*||^2 and delta of the network fit)",
                        "run `pptnc audit` to estimate them, or give [bounds] sigma and delta", "warning")
    return _finding("residual-bound", "[bounds] sigma, delta",
                    f"Lambda1 = {number_text(consts.Lambda1)}, Lambda2 = {number_text(consts.Lambda2)}: Theorem 1's "
                    f"residual set is V <= {number_text(consts.residual_bound_V)}, i.e. |e1| <= "
                    f"{number_text(consts.residual_bound_e1)} rad after {consts.guaranteed_settling_time:.4g} s "
                    "[recon]", "", "info")


def constants_findings(scenario):
    """Constants, β, γ and the γ finding of Theorem 1 for a scenario.

    Sai, Xu & Zhang 2023, Theorem 1, eqs. (28), (62) [recon].

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    tuple
        ``(TheoremConstants or None, list of Finding)``.
    """
    c = scenario.controller
    out = _beta_finding(c)
    consts, error = safe_constants(scenario)
    if hypothesis_findings(c):
        return consts, out  # a hypothesis fails: the γ-based findings are meaningless and skipped
    out += _gamma_finding(consts, error)
    if out or consts is None:
        return consts, out
    out.append(_settling_finding(consts))
    out += _branch_findings(c, consts)
    out.append(_residual_finding(consts))
    return consts, out


def theorem1p_settling_finding(controller, consts):
    """Theorem 1′'s β′ and settling bound ``T_c″ = T_c γ′_req/γ`` against T_c (Theorem 1′ [project]).

    The input-gain and η parts of Theorem 1′ (D̄, Λ_b, Λ_η) need the arm and are the coverage level's.
    :func:`pptnc_proof.analysis.checker.check` appends this finding after the coverage items (the
    hypotheses level's earlier findings keep their order).

    Parameters
    ----------
    controller : pptnc_proof.input.params.ControllerParams
    consts : pptnc_proof.theory.theorem.TheoremConstants

    Returns
    -------
    Finding
    """
    from pptnc_proof.theory import constants_numeric as numeric
    from pptnc_proof.theory.theorem import beta_1p

    c = controller
    be = beta_1p(c)  # β′
    if not be > 0:
        return _finding("theorem-1p-settling-bound", "c1, c2, r2, rho",
                        f"Theorem 1′'s beta' = min{{c_min, 2 r2 - 4.5 rho^(4/3) r2}} = {be:.4g} <= 0: Theorem 1′ "
                        "does not apply", "raise c_min or lower rho", "warning")
    g_req = numeric.gamma_required_1p(c.phi, consts.alpha, be)
    t = numeric.guaranteed_settling_time_1p(consts.Tc, consts.gamma, g_req)
    text = (f"Theorem 1′ (input gain b >= b_lo > 0, |eta| <= eta_bar): beta' = {be:.4g} "
            f"({'= beta' if be == consts.beta else 'beta = ' + format(consts.beta, '.4g')}), settling bound "
            f"Tc*gamma'_req/gamma = {t:.4g} s")
    if t > consts.Tc:
        return _finding("theorem-1p-settling-bound", "c1, c2, Tc", text + f" > Tc = {consts.Tc:g} s",
                        "raise c_min: beta' = min{c_min, 2 r2 - 4.5 rho^(4/3) r2}", "warning")
    return _finding("theorem-1p-settling-bound", "c1, c2, Tc", text + f" <= Tc = {consts.Tc:g} s", "", "info")
