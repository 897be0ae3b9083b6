"""Evaluators of Theorem 1's constants, GENERATED from :mod:`pptnc_proof.theory.constants` — do not edit.

Regenerate with ``python -m pptnc_proof.theory.constants``;
``tests/pptnc_proof/theory/test_constants.py`` fails when this file is stale.
Each constant has a float function (IEEE double precision: an evaluation,
not a certificate) and an ``*_arb`` function (flint arb ball arithmetic: an
enclosure of the exact value of the formula at the given inputs). The
sympy definitions, their sources and tags are in
:data:`pptnc_proof.theory.constants.CONSTANTS`.

Generated with sympy 1.14.0.
"""

import math

__all__ = [
    "arb_min",
    "arb_max",
    "alpha_k",
    "alpha",
    "alpha_keeping_k_min",
    "beta_c",
    "beta_r",
    "beta",
    "beta_keeping_c_min",
    "rho_max",
    "m_p",
    "m_q",
    "gamma",
    "gamma_required",
    "s",
    "guaranteed_settling_time",
    "Delta_bar",
    "Lambda1",
    "Lambda1_sat",
    "Lambda2",
    "residual_bound_V",
    "residual_bound_e1",
    "beta_c_1p",
    "beta_1p",
    "gamma_required_1p",
    "guaranteed_settling_time_1p",
    "input_gain_deficit",
    "Lambda_b",
    "Lambda_eta",
    "Lambda2_1p",
    "residual_bound_V_1p",
    "residual_bound_e1_1p",
    "alpha_k_arb",
    "alpha_arb",
    "alpha_keeping_k_min_arb",
    "beta_c_arb",
    "beta_r_arb",
    "beta_arb",
    "beta_keeping_c_min_arb",
    "rho_max_arb",
    "m_p_arb",
    "m_q_arb",
    "gamma_arb",
    "gamma_required_arb",
    "s_arb",
    "guaranteed_settling_time_arb",
    "Delta_bar_arb",
    "Lambda1_arb",
    "Lambda1_sat_arb",
    "Lambda2_arb",
    "residual_bound_V_arb",
    "residual_bound_e1_arb",
    "beta_c_1p_arb",
    "beta_1p_arb",
    "gamma_required_1p_arb",
    "guaranteed_settling_time_1p_arb",
    "input_gain_deficit_arb",
    "Lambda_b_arb",
    "Lambda_eta_arb",
    "Lambda2_1p_arb",
    "residual_bound_V_1p_arb",
    "residual_bound_e1_1p_arb",
]


def arb_min(*values):
    """The ball of the smallest midpoint (a ``min`` whose branches are told apart by their midpoints).

    Parameters
    ----------
    *values : flint.arb

    Returns
    -------
    flint.arb
    """
    return min(values, key=lambda v: float(v.mid()))


def arb_max(*values):
    """The ball of the largest midpoint (a ``max`` whose branches are told apart by their midpoints).

    Parameters
    ----------
    *values : flint.arb

    Returns
    -------
    flint.arb
    """
    return max(values, key=lambda v: float(v.mid()))


def alpha_k(k_min):
    """alpha_k [text] (Theorem 1), floating-point evaluation: α's gain branch: with V1 = e1²/2, s k1|e1|^{3/2} = 2^{3/4} s k1 V1^{3/4}.

    Parameters
    ----------
    k_min : float

    Returns
    -------
    float
    """
    return 2**(3/4)*k_min


def alpha(k_min, r1):
    """alpha [text] (Theorem 1), floating-point evaluation: the decay rate of the V^{3/4} term: min{2^{3/4} k_min, r1}.

    Parameters
    ----------
    k_min, r1 : float

    Returns
    -------
    float
    """
    return min(r1, 2**(3/4)*k_min)


def alpha_keeping_k_min(r1):
    """alpha_keeping_k_min [text] (Theorem 1), floating-point evaluation: the smallest k_min with α = r1 (where the two branches of α meet).

    Parameters
    ----------
    r1 : float

    Returns
    -------
    float
    """
    return (1/2)*2**(1/4)*r1


def beta_c(c_min):
    """beta_c [text] (Theorem 1), floating-point evaluation: β's gain branch: with V1 = e1²/2, (s c1/2) e1⁴ = 2 s c1 V1².

    Parameters
    ----------
    c_min : float

    Returns
    -------
    float
    """
    return 2*c_min


def beta_r(rho, r2):
    """beta_r [text] (Theorem 1), floating-point evaluation: β's leakage branch: 2 r2 times B4's σ̃⁴ coefficient 1 − (9/4)ρ^{4/3} (Lemma 5 at ι = (3, 1, ρ^{4/3})).

    Parameters
    ----------
    rho, r2 : float

    Returns
    -------
    float
    """
    return -9/2*rho**(4/3)*r2 + 2*r2


def beta(rho, c_min, r2):
    """beta [text] (Theorem 1), floating-point evaluation: the decay rate of the V² term: min{2 c_min, 2 r2 − (9/2) ρ^{4/3} r2}.

    Parameters
    ----------
    rho, c_min, r2 : float

    Returns
    -------
    float
    """
    return min(2*c_min, -9/2*rho**(4/3)*r2 + 2*r2)


def beta_keeping_c_min(rho, r2):
    """beta_keeping_c_min [text] (Theorem 1), floating-point evaluation: the smallest c_min with β on its leakage branch (where the two branches of β meet).

    Parameters
    ----------
    rho, r2 : float

    Returns
    -------
    float
    """
    return (1/4)*r2*(4 - 9*rho**(4/3))


def rho_max():
    """rho_max [text] (Theorem 1), floating-point evaluation: the upper limit of ρ, (2/3)^{3/2}: β's leakage branch 2 r2 − (9/2) ρ^{4/3} r2 is positive iff ρ < ρ_max.

    Returns
    -------
    float
    """
    return (2/9)*math.sqrt(6)


def m_p(p, q):
    """m_p [derived] ((6)/(28)), floating-point evaluation: Lemma 2's exponent (1 − p)/(q − p) (Lemma 1's at k = 1).

    Parameters
    ----------
    p, q : float

    Returns
    -------
    float
    """
    return (1 - p)/(-p + q)


def m_q(p, q):
    """m_q [derived] ((6)/(28)), floating-point evaluation: Lemma 2's exponent (q − 1)/(q − p) (Lemma 1's at k = 1).

    Parameters
    ----------
    p, q : float

    Returns
    -------
    float
    """
    return (q - 1)/(-p + q)


def gamma(p, q, phi, alpha, beta):
    """gamma [recon] ((28)), floating-point evaluation: γ̄ of Lemma 2 (6) with ᾱ = α, β̄ = β and the user's p, q, φ.

    Parameters
    ----------
    p, q, phi, alpha, beta : float

    Returns
    -------
    float
    """
    return (alpha/beta)**((1 - p)/(-p + q))*math.gamma((1 - p)/(-p + q))*math.gamma((q - 1)/(-p + q))/(alpha*phi*(-p + q))


def gamma_required(phi, alpha, beta):
    """gamma_required [recon] ((62) with Lemma 2 (6)), floating-point evaluation: what Lemma 2 needs for (62): γ̄(α, β/3, 3/4, 2, φ) — (62)'s powers, not the user's p, q.

    Parameters
    ----------
    phi, alpha, beta : float

    Returns
    -------
    float
    """
    return (4/5)*3**(1/5)*math.gamma(1/5)*math.gamma(4/5)/(alpha**(4/5)*beta**(1/5)*phi)


def s(Tc, gamma):
    """s [recon] ((27), (30), (37)), floating-point evaluation: the loop-gain factor γ/T_c of the law.

    Parameters
    ----------
    Tc, gamma : float

    Returns
    -------
    float
    """
    return gamma/Tc


def guaranteed_settling_time(Tc, gamma, gamma_required):
    """guaranteed_settling_time [recon] ((62) with Lemma 2), floating-point evaluation: the settling time Theorem 1 guarantees: (62) is Lemma 2 with γ/T_c = γ_required/T_c'.

    Parameters
    ----------
    Tc, gamma, gamma_required : float

    Returns
    -------
    float
    """
    return Tc*gamma_required/gamma


def Delta_bar(tau_max):
    """Delta_bar [recon] ((31)-(33)), floating-point evaluation: the largest gap |sat(τ) − τ_max tanh(τ/τ_max)| = τ_max (1 − tanh 1).

    Parameters
    ----------
    tau_max : float

    Returns
    -------
    float
    """
    return tau_max*(1 - math.tanh(1))


def Lambda1(a, l1, l2, d_bar, delta, Delta_bar):
    """Lambda1 [text] (Theorem 1), floating-point evaluation: l1 + l2 (Lemma 3 in (43), (44), with κ ≤ 1) plus ½ of each squared bound (Young in (45)-(47)).

    Parameters
    ----------
    a, l1, l2, d_bar, delta, Delta_bar : float

    Returns
    -------
    float
    """
    return (1/2)*Delta_bar**2 + (1/2)*d_bar**2 + (1/2)*delta**2 + (1/2)*a**2 + l1 + l2


def Lambda1_sat(a, l1, l2, d_bar, delta):
    """Lambda1_sat [project] (Theorem 1, eta_drive = "sat"), floating-point evaluation: Λ1 without Δ̄²: driving η by sat(τ) − τ removes ς = sat − g from ṡ2.

    Parameters
    ----------
    a, l1, l2, d_bar, delta : float

    Returns
    -------
    float
    """
    return (1/2)*d_bar**2 + (1/2)*delta**2 + (1/2)*a**2 + l1 + l2


def Lambda2(rho, r1, r2, lam, Tc, sigma, gamma, Lambda1):
    """Lambda2 [text] (Theorem 1), floating-point evaluation: the constant η of (62): s(r1/2λ)σ² + s r1(¾)³/4 + s(r2/12λ²)σ⁴ + (3s/4) r2 σ⁴/(λ²ρ⁴) + Λ1.

    Parameters
    ----------
    rho, r1, r2, lam, Tc, sigma, gamma, Lambda1 : float

    Returns
    -------
    float
    """
    return Lambda1 + (27/256)*gamma*r1/Tc + (1/2)*gamma*sigma**2*r1/(Tc*lam) + (1/12)*gamma*sigma**4*r2/(Tc*lam**2) + (3/4)*gamma*sigma**4*r2/(Tc*lam**2*rho**4)


def residual_bound_V(phi, alpha, beta, gamma_required, guaranteed_settling_time, Lambda2):
    """residual_bound_V [recon] ((7) with (62)), floating-point evaluation: the residual set of Lemma 2 (7) for (62), with T_c' = T_c γ_required/γ.

    Parameters
    ----------
    phi, alpha, beta, gamma_required, guaranteed_settling_time, Lambda2 : float

    Returns
    -------
    float
    """
    return min(guaranteed_settling_time**(4/3)*Lambda2**(4/3)*(1/(1 - phi))**(4/3)/(alpha**(4/3)*gamma_required**(4/3)), math.sqrt(3)*math.sqrt(guaranteed_settling_time)*math.sqrt(Lambda2)*math.sqrt(1/(1 - phi))/(math.sqrt(beta)*math.sqrt(gamma_required)))


def residual_bound_e1(residual_bound_V):
    """residual_bound_e1 [recon] ((7), (38)), floating-point evaluation: |e1| ≤ sqrt(2V) because V ≥ e1²/2 (38).

    Parameters
    ----------
    residual_bound_V : float

    Returns
    -------
    float
    """
    return math.sqrt(2)*math.sqrt(residual_bound_V)


def beta_c_1p(c_min):
    """beta_c_1p [project] (Theorem 1′), floating-point evaluation: β′'s gain branch: Lemma 5 at ι = (1, 3, s c_min) takes a quarter of s c_min x⁴ from the cubic decay of e1 and of s2, leaving 2c_min − c_min = c_min.

    Parameters
    ----------
    c_min : float

    Returns
    -------
    float
    """
    return c_min


def beta_1p(rho, c_min, r2):
    """beta_1p [project] (Theorem 1′), floating-point evaluation: Theorem 1′'s decay rate of the V² term: min{c_min, 2 r2 − (9/2) ρ^{4/3} r2}.

    Parameters
    ----------
    rho, c_min, r2 : float

    Returns
    -------
    float
    """
    return min(c_min, -9/2*rho**(4/3)*r2 + 2*r2)


def gamma_required_1p(phi, alpha, beta_1p):
    """gamma_required_1p [project] (Theorem 1′ with Lemma 2 (6)), floating-point evaluation: what Lemma 2 needs for (62′): γ̄(α, β′/3, 3/4, 2, φ).

    Parameters
    ----------
    phi, alpha, beta_1p : float

    Returns
    -------
    float
    """
    return (4/5)*3**(1/5)*math.gamma(1/5)*math.gamma(4/5)/(alpha**(4/5)*beta_1p**(1/5)*phi)


def guaranteed_settling_time_1p(Tc, gamma, gamma_required_1p):
    """guaranteed_settling_time_1p [project] (Theorem 1′ with Lemma 2), floating-point evaluation: Theorem 1′'s settling bound: (62′) is Lemma 2 with γ/T_c = γ′_req/T_c''.

    Parameters
    ----------
    Tc, gamma, gamma_required_1p : float

    Returns
    -------
    float
    """
    return Tc*gamma_required_1p/gamma


def input_gain_deficit(tau_max, b_lo):
    """input_gain_deficit [project] (Theorem 1′), floating-point evaluation: τ_max (1 − b_lo)⁺: the largest |(b − 1) sat(τ)| where it can be positive (b < 1, τ opposing s2).

    Parameters
    ----------
    tau_max, b_lo : float

    Returns
    -------
    float
    """
    return tau_max*max(0, 1 - b_lo)


def Lambda_b(c_min, Tc, gamma, input_gain_deficit):
    """Lambda_b [project] (Theorem 1′), floating-point evaluation: Lemma 5 at ι = (1, 3, s c_min) on D̄|s2|: the constant (3/4)(s c_min)^{−1/3} D̄^{4/3}.

    Parameters
    ----------
    c_min, Tc, gamma, input_gain_deficit : float

    Returns
    -------
    float
    """
    return (3/4)*Tc**(1/3)*input_gain_deficit**(4/3)/(gamma**(1/3)*c_min**(1/3))


def Lambda_eta(c_min, Tc, eta_bar, gamma):
    """Lambda_eta [project] (Theorem 1′), floating-point evaluation: Lemma 5 at ι = (1, 3, s c_min) on η̄|e1|: the constant (3/4)(s c_min)^{−1/3} η̄^{4/3}.

    Parameters
    ----------
    c_min, Tc, eta_bar, gamma : float

    Returns
    -------
    float
    """
    return (3/4)*Tc**(1/3)*eta_bar**(4/3)/(gamma**(1/3)*c_min**(1/3))


def Lambda2_1p(Lambda2, Lambda_b, Lambda_eta):
    """Lambda2_1p [project] (Theorem 1′), floating-point evaluation: the constant of (62′): Λ2 + Λ_b + Λ_η.

    Parameters
    ----------
    Lambda2, Lambda_b, Lambda_eta : float

    Returns
    -------
    float
    """
    return Lambda2 + Lambda_eta + Lambda_b


def residual_bound_V_1p(phi, alpha, beta_1p, gamma_required_1p, guaranteed_settling_time_1p, Lambda2_1p):
    """residual_bound_V_1p [project] ((7) with (62′)), floating-point evaluation: Theorem 1′'s residual set: Lemma 2 (7) for (62′), with T_c'' = T_c γ′_req/γ.

    Parameters
    ----------
    phi, alpha, beta_1p, gamma_required_1p, guaranteed_settling_time_1p, Lambda2_1p : float

    Returns
    -------
    float
    """
    return min(guaranteed_settling_time_1p**(4/3)*Lambda2_1p**(4/3)*(1/(1 - phi))**(4/3)/(alpha**(4/3)*gamma_required_1p**(4/3)), math.sqrt(3)*math.sqrt(guaranteed_settling_time_1p)*math.sqrt(Lambda2_1p)*math.sqrt(1/(1 - phi))/(math.sqrt(beta_1p)*math.sqrt(gamma_required_1p)))


def residual_bound_e1_1p(residual_bound_V_1p):
    """residual_bound_e1_1p [project] ((7), (38)), floating-point evaluation: |e1| ≤ sqrt(2V) because V ≥ e1²/2 (38).

    Parameters
    ----------
    residual_bound_V_1p : float

    Returns
    -------
    float
    """
    return math.sqrt(2)*math.sqrt(residual_bound_V_1p)


def alpha_k_arb(k_min):
    """alpha_k [text] (Theorem 1), certified arb enclosure: α's gain branch: with V1 = e1²/2, s k1|e1|^{3/2} = 2^{3/4} s k1 V1^{3/4}.

    Parameters
    ----------
    k_min : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return (arb(2)) ** ((arb(3) / 4))*k_min


def alpha_arb(k_min, r1):
    """alpha [text] (Theorem 1), certified arb enclosure: the decay rate of the V^{3/4} term: min{2^{3/4} k_min, r1}.

    Parameters
    ----------
    k_min, r1 : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return arb_min(r1, (arb(2)) ** ((arb(3) / 4))*k_min)


def alpha_keeping_k_min_arb(r1):
    """alpha_keeping_k_min [text] (Theorem 1), certified arb enclosure: the smallest k_min with α = r1 (where the two branches of α meet).

    Parameters
    ----------
    r1 : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return ((arb(1) / 2))*(arb(2)) ** ((arb(1) / 4))*r1


def beta_c_arb(c_min):
    """beta_c [text] (Theorem 1), certified arb enclosure: β's gain branch: with V1 = e1²/2, (s c1/2) e1⁴ = 2 s c1 V1².

    Parameters
    ----------
    c_min : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return arb(2)*c_min


def beta_r_arb(rho, r2):
    """beta_r [text] (Theorem 1), certified arb enclosure: β's leakage branch: 2 r2 times B4's σ̃⁴ coefficient 1 − (9/4)ρ^{4/3} (Lemma 5 at ι = (3, 1, ρ^{4/3})).

    Parameters
    ----------
    rho, r2 : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return -(arb(9) / 2)*(rho) ** ((arb(4) / 3))*r2 + arb(2)*r2


def beta_arb(rho, c_min, r2):
    """beta [text] (Theorem 1), certified arb enclosure: the decay rate of the V² term: min{2 c_min, 2 r2 − (9/2) ρ^{4/3} r2}.

    Parameters
    ----------
    rho, c_min, r2 : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return arb_min(arb(2)*c_min, -(arb(9) / 2)*(rho) ** ((arb(4) / 3))*r2 + arb(2)*r2)


def beta_keeping_c_min_arb(rho, r2):
    """beta_keeping_c_min [text] (Theorem 1), certified arb enclosure: the smallest c_min with β on its leakage branch (where the two branches of β meet).

    Parameters
    ----------
    rho, r2 : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return ((arb(1) / 4))*r2*(arb(4) - arb(9)*(rho) ** ((arb(4) / 3)))


def rho_max_arb():
    """rho_max [text] (Theorem 1), certified arb enclosure: the upper limit of ρ, (2/3)^{3/2}: β's leakage branch 2 r2 − (9/2) ρ^{4/3} r2 is positive iff ρ < ρ_max.

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return ((arb(2) / 9))*(arb(6)).sqrt()


def m_p_arb(p, q):
    """m_p [derived] ((6)/(28)), certified arb enclosure: Lemma 2's exponent (1 − p)/(q − p) (Lemma 1's at k = 1).

    Parameters
    ----------
    p, q : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return (arb(1) - p)/(-p + q)


def m_q_arb(p, q):
    """m_q [derived] ((6)/(28)), certified arb enclosure: Lemma 2's exponent (q − 1)/(q − p) (Lemma 1's at k = 1).

    Parameters
    ----------
    p, q : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return (q + arb(-1))/(-p + q)


def gamma_arb(p, q, phi, alpha, beta):
    """gamma [recon] ((28)), certified arb enclosure: γ̄ of Lemma 2 (6) with ᾱ = α, β̄ = β and the user's p, q, φ.

    Parameters
    ----------
    p, q, phi, alpha, beta : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return (alpha/beta) ** ((arb(1) - p)/(-p + q))*((arb(1) - p)/(-p + q)).gamma()*((q + arb(-1))/(-p + q)).gamma()/(alpha*phi*(-p + q))


def gamma_required_arb(phi, alpha, beta):
    """gamma_required [recon] ((62) with Lemma 2 (6)), certified arb enclosure: what Lemma 2 needs for (62): γ̄(α, β/3, 3/4, 2, φ) — (62)'s powers, not the user's p, q.

    Parameters
    ----------
    phi, alpha, beta : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return ((arb(4) / 5))*(arb(3)) ** ((arb(1) / 5))*((arb(1) / 5)).gamma()*((arb(4) / 5)).gamma()/((alpha) ** ((arb(4) / 5))*(beta) ** ((arb(1) / 5))*phi)


def s_arb(Tc, gamma):
    """s [recon] ((27), (30), (37)), certified arb enclosure: the loop-gain factor γ/T_c of the law.

    Parameters
    ----------
    Tc, gamma : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return gamma/Tc


def guaranteed_settling_time_arb(Tc, gamma, gamma_required):
    """guaranteed_settling_time [recon] ((62) with Lemma 2), certified arb enclosure: the settling time Theorem 1 guarantees: (62) is Lemma 2 with γ/T_c = γ_required/T_c'.

    Parameters
    ----------
    Tc, gamma, gamma_required : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return Tc*gamma_required/gamma


def Delta_bar_arb(tau_max):
    """Delta_bar [recon] ((31)-(33)), certified arb enclosure: the largest gap |sat(τ) − τ_max tanh(τ/τ_max)| = τ_max (1 − tanh 1).

    Parameters
    ----------
    tau_max : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return tau_max*(arb(1) - (arb(1)).tanh())


def Lambda1_arb(a, l1, l2, d_bar, delta, Delta_bar):
    """Lambda1 [text] (Theorem 1), certified arb enclosure: l1 + l2 (Lemma 3 in (43), (44), with κ ≤ 1) plus ½ of each squared bound (Young in (45)-(47)).

    Parameters
    ----------
    a, l1, l2, d_bar, delta, Delta_bar : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return ((arb(1) / 2))*(Delta_bar) ** (arb(2)) + ((arb(1) / 2))*(d_bar) ** (arb(2)) + ((arb(1) / 2))*(delta) ** (arb(2)) + ((arb(1) / 2))*(a) ** (arb(2)) + l1 + l2


def Lambda1_sat_arb(a, l1, l2, d_bar, delta):
    """Lambda1_sat [project] (Theorem 1, eta_drive = "sat"), certified arb enclosure: Λ1 without Δ̄²: driving η by sat(τ) − τ removes ς = sat − g from ṡ2.

    Parameters
    ----------
    a, l1, l2, d_bar, delta : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return ((arb(1) / 2))*(d_bar) ** (arb(2)) + ((arb(1) / 2))*(delta) ** (arb(2)) + ((arb(1) / 2))*(a) ** (arb(2)) + l1 + l2


def Lambda2_arb(rho, r1, r2, lam, Tc, sigma, gamma, Lambda1):
    """Lambda2 [text] (Theorem 1), certified arb enclosure: the constant η of (62): s(r1/2λ)σ² + s r1(¾)³/4 + s(r2/12λ²)σ⁴ + (3s/4) r2 σ⁴/(λ²ρ⁴) + Λ1.

    Parameters
    ----------
    rho, r1, r2, lam, Tc, sigma, gamma, Lambda1 : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return Lambda1 + ((arb(27) / 256))*gamma*r1/Tc + ((arb(1) / 2))*gamma*(sigma) ** (arb(2))*r1/(Tc*lam) + ((arb(1) / 12))*gamma*(sigma) ** (arb(4))*r2/(Tc*(lam) ** (arb(2))) + ((arb(3) / 4))*gamma*(sigma) ** (arb(4))*r2/(Tc*(lam) ** (arb(2))*(rho) ** (arb(4)))


def residual_bound_V_arb(phi, alpha, beta, gamma_required, guaranteed_settling_time, Lambda2):
    """residual_bound_V [recon] ((7) with (62)), certified arb enclosure: the residual set of Lemma 2 (7) for (62), with T_c' = T_c γ_required/γ.

    Parameters
    ----------
    phi, alpha, beta, gamma_required, guaranteed_settling_time, Lambda2 : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return arb_min((guaranteed_settling_time) ** ((arb(4) / 3))*(Lambda2) ** ((arb(4) / 3))*((arb(1) - phi) ** (arb(-1))) ** ((arb(4) / 3))/((alpha) ** ((arb(4) / 3))*(gamma_required) ** ((arb(4) / 3))), (arb(3)).sqrt()*(guaranteed_settling_time).sqrt()*(Lambda2).sqrt()*((arb(1) - phi) ** (arb(-1))).sqrt()/((beta).sqrt()*(gamma_required).sqrt()))


def residual_bound_e1_arb(residual_bound_V):
    """residual_bound_e1 [recon] ((7), (38)), certified arb enclosure: |e1| ≤ sqrt(2V) because V ≥ e1²/2 (38).

    Parameters
    ----------
    residual_bound_V : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return (arb(2)).sqrt()*(residual_bound_V).sqrt()


def beta_c_1p_arb(c_min):
    """beta_c_1p [project] (Theorem 1′), certified arb enclosure: β′'s gain branch: Lemma 5 at ι = (1, 3, s c_min) takes a quarter of s c_min x⁴ from the cubic decay of e1 and of s2, leaving 2c_min − c_min = c_min.

    Parameters
    ----------
    c_min : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return c_min


def beta_1p_arb(rho, c_min, r2):
    """beta_1p [project] (Theorem 1′), certified arb enclosure: Theorem 1′'s decay rate of the V² term: min{c_min, 2 r2 − (9/2) ρ^{4/3} r2}.

    Parameters
    ----------
    rho, c_min, r2 : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return arb_min(c_min, -(arb(9) / 2)*(rho) ** ((arb(4) / 3))*r2 + arb(2)*r2)


def gamma_required_1p_arb(phi, alpha, beta_1p):
    """gamma_required_1p [project] (Theorem 1′ with Lemma 2 (6)), certified arb enclosure: what Lemma 2 needs for (62′): γ̄(α, β′/3, 3/4, 2, φ).

    Parameters
    ----------
    phi, alpha, beta_1p : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return ((arb(4) / 5))*(arb(3)) ** ((arb(1) / 5))*((arb(1) / 5)).gamma()*((arb(4) / 5)).gamma()/((alpha) ** ((arb(4) / 5))*(beta_1p) ** ((arb(1) / 5))*phi)


def guaranteed_settling_time_1p_arb(Tc, gamma, gamma_required_1p):
    """guaranteed_settling_time_1p [project] (Theorem 1′ with Lemma 2), certified arb enclosure: Theorem 1′'s settling bound: (62′) is Lemma 2 with γ/T_c = γ′_req/T_c''.

    Parameters
    ----------
    Tc, gamma, gamma_required_1p : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return Tc*gamma_required_1p/gamma


def input_gain_deficit_arb(tau_max, b_lo):
    """input_gain_deficit [project] (Theorem 1′), certified arb enclosure: τ_max (1 − b_lo)⁺: the largest |(b − 1) sat(τ)| where it can be positive (b < 1, τ opposing s2).

    Parameters
    ----------
    tau_max, b_lo : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return tau_max*arb_max(arb(0), arb(1) - b_lo)


def Lambda_b_arb(c_min, Tc, gamma, input_gain_deficit):
    """Lambda_b [project] (Theorem 1′), certified arb enclosure: Lemma 5 at ι = (1, 3, s c_min) on D̄|s2|: the constant (3/4)(s c_min)^{−1/3} D̄^{4/3}.

    Parameters
    ----------
    c_min, Tc, gamma, input_gain_deficit : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return ((arb(3) / 4))*(Tc) ** ((arb(1) / 3))*(input_gain_deficit) ** ((arb(4) / 3))/((gamma) ** ((arb(1) / 3))*(c_min) ** ((arb(1) / 3)))


def Lambda_eta_arb(c_min, Tc, eta_bar, gamma):
    """Lambda_eta [project] (Theorem 1′), certified arb enclosure: Lemma 5 at ι = (1, 3, s c_min) on η̄|e1|: the constant (3/4)(s c_min)^{−1/3} η̄^{4/3}.

    Parameters
    ----------
    c_min, Tc, eta_bar, gamma : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return ((arb(3) / 4))*(Tc) ** ((arb(1) / 3))*(eta_bar) ** ((arb(4) / 3))/((gamma) ** ((arb(1) / 3))*(c_min) ** ((arb(1) / 3)))


def Lambda2_1p_arb(Lambda2, Lambda_b, Lambda_eta):
    """Lambda2_1p [project] (Theorem 1′), certified arb enclosure: the constant of (62′): Λ2 + Λ_b + Λ_η.

    Parameters
    ----------
    Lambda2, Lambda_b, Lambda_eta : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return Lambda2 + Lambda_eta + Lambda_b


def residual_bound_V_1p_arb(phi, alpha, beta_1p, gamma_required_1p, guaranteed_settling_time_1p, Lambda2_1p):
    """residual_bound_V_1p [project] ((7) with (62′)), certified arb enclosure: Theorem 1′'s residual set: Lemma 2 (7) for (62′), with T_c'' = T_c γ′_req/γ.

    Parameters
    ----------
    phi, alpha, beta_1p, gamma_required_1p, guaranteed_settling_time_1p, Lambda2_1p : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return arb_min((guaranteed_settling_time_1p) ** ((arb(4) / 3))*(Lambda2_1p) ** ((arb(4) / 3))*((arb(1) - phi) ** (arb(-1))) ** ((arb(4) / 3))/((alpha) ** ((arb(4) / 3))*(gamma_required_1p) ** ((arb(4) / 3))), (arb(3)).sqrt()*(guaranteed_settling_time_1p).sqrt()*(Lambda2_1p).sqrt()*((arb(1) - phi) ** (arb(-1))).sqrt()/((beta_1p).sqrt()*(gamma_required_1p).sqrt()))


def residual_bound_e1_1p_arb(residual_bound_V_1p):
    """residual_bound_e1_1p [project] ((7), (38)), certified arb enclosure: |e1| ≤ sqrt(2V) because V ≥ e1²/2 (38).

    Parameters
    ----------
    residual_bound_V_1p : flint.arb

    Returns
    -------
    flint.arb
    """
    from flint import arb

    return (arb(2)).sqrt()*(residual_bound_V_1p).sqrt()
