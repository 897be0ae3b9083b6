"""The Lyapunov function (38) and its derivative along the closed loop of one joint, symbolically.

Sai, Xu & Zhang 2023, eq. (38) [recon] (docs/reconstruction.md, "Theorem 1")::

    V = V1 + V2 + V3 = e1²/2 + s2²/2 + σ̃²/(2λ),   σ̃ = σ − σ̂

The closed loop of joint i (plant (24) [text] with the law of
:mod:`pptnc_proof.theory.law`)::

    ė1 = x2 − ẏ_d,   ẋ2 = f + b·sat(τ) + d,   (ẏ_d)˙ = ÿ_d,
    η̇ = (34) of the law,   σ̂̇ = (30) of the law,   σ̇ = 0,

with ``b = M_ii⁻¹ > 0`` the input gain, ``d`` the disturbance and ``f`` the
rest of the joint's dynamics. :func:`vdot_closed_loop` *derives* V̇: it writes
V in the loop's states (``s2`` through (35), so ξ1 of (26)–(27) is inside),
differentiates it along the vector field with sympy (chain rule, the law's
own expressions), and then expresses the result in the proof's variables:
``x2 = s2 + ẏ_d + ξ1 + η`` (35), ``σ̂ = σ − σ̃``, ``f = F + ÿ_d + ξ̇1 − e1``
(the definition (29) of the unknown function F, with the very ξ̇1 the
derivation produced) and, for the paper's drive, ``sat(τ) = g(τ) + ς``
(the definition of ς). Nothing of V̇ is typed in.
"""

from dataclasses import dataclass

import sympy as sp

__all__ = ["Lyapunov", "lie_derivative", "VdotDerivation", "vdot_closed_loop"]


class Lyapunov:
    """``V = e1²/2 + s2²/2 + σ̃²/(2λ)`` (eq. (38) [recon]) with its terms, LaTeX and numeric form.

    Parameters
    ----------
    e1, s2, sigma_tilde, lam : sympy.Expr
        The tracking error (25), the second error (35), ``σ̃ = σ − σ̂`` and λ of (30).

    Examples
    --------
    >>> import sympy as sp
    >>> e1, s2, st = sp.symbols("e1 s2 st", real=True)
    >>> Lyapunov(e1, s2, st, sp.Symbol("lam", positive=True)).V
    e1**2/2 + s2**2/2 + st**2/(2*lam)
    """

    def __init__(self, e1, s2, sigma_tilde, lam):
        self.e1, self.s2, self.sigma_tilde, self.lam = e1, s2, sigma_tilde, lam

    @property
    def terms(self):
        """``(V1, V2, V3) = (e1²/2, s2²/2, σ̃²/(2λ))`` (eq. (38)).

        Returns
        -------
        tuple of sympy.Expr
        """
        return self.e1 ** 2 / 2, self.s2 ** 2 / 2, self.sigma_tilde ** 2 / (2 * self.lam)  # (38)

    @property
    def V(self):
        """``V1 + V2 + V3`` (eq. (38))."""
        return sum(self.terms)

    def latex(self):
        """``V = …`` in LaTeX.

        Returns
        -------
        str
        """
        return "V = " + sp.latex(self.V)

    def explain(self):
        """One line on what V is.

        Returns
        -------
        str
        """
        return ("V (38) [recon] = e1²/2 (tracking) + s2²/2 (second error, shifted by η) + σ̃²/(2λ) "
                "(weight-norm estimation error)")

    def numeric(self):
        """A numpy function ``V(e1, s2, sigma_tilde, lam)``.

        Returns
        -------
        callable
        """
        args = [self.e1, self.s2, self.sigma_tilde, self.lam]
        return sp.lambdify(args, self.V, modules="numpy")


def lie_derivative(expr, flow):
    """``Σ_v ∂expr/∂v · v̇``: the time derivative of ``expr`` along a vector field.

    Parameters
    ----------
    expr : sympy.Expr
    flow : dict of sympy.Symbol to sympy.Expr
        The rate of each state.

    Returns
    -------
    sympy.Expr
    """
    return sp.Add(*[sp.diff(expr, v) * rate for v, rate in flow.items()])


@dataclass(frozen=True)
class VdotDerivation:
    """The outcome of :func:`vdot_closed_loop`.

    Attributes
    ----------
    V : sympy.Expr
        V in the proof's variables (e1, s2, σ̃).
    Vdot : sympy.Expr
        V̇ along the closed loop, in the proof's variables (see the module docstring).
    xi1_dot : sympy.Expr
        The ξ̇1 the derivation produced (the one inside F (29)).
    flow : dict
        The vector field used, in the loop's states.
    """

    V: sp.Expr
    Vdot: sp.Expr
    xi1_dot: sp.Expr
    flow: dict


def vdot_closed_loop(law, sym):
    """Derive V̇ (38) along the closed loop of one joint (see the module docstring).

    Sai, Xu & Zhang 2023, eqs. (24) [text], (29), (30), (34), (35), (38) [recon].

    Parameters
    ----------
    law : pptnc_proof.theory.law.PPTNCLaw
        The law (possibly a mutant) whose expressions are differentiated.
    sym : object
        Symbols: the law's (``e1, x2, dy_d, eta, sigma_hat, tau, psi2, lam``)
        and ``sigma, sigma_tilde, s2, f, b, d, F, ddy_d, varsigma``.

    Returns
    -------
    VdotDerivation
    """
    L = law
    s2_state = L.s2(sym.e1, sym.x2, sym.dy_d, sym.eta)  # (35)
    sigma_tilde_state = sym.sigma - sym.sigma_hat
    V_state = Lyapunov(sym.e1, s2_state, sigma_tilde_state, sym.lam).V  # (38)
    flow = {
        sym.e1: sym.x2 - sym.dy_d,                                   # ė1 = q̇ − ẏ_d
        sym.x2: sym.f + sym.b * L.sat(sym.tau) + sym.d,              # (24)
        sym.dy_d: sym.ddy_d,
        sym.eta: L.eta_dot(sym.eta, sym.tau),                        # (34)
        sym.sigma_hat: L.sigma_hat_dot(sym.sigma_hat, s2_state, sym.psi2),  # (30)
    }
    Vdot = lie_derivative(V_state, flow)
    xi1_dot = lie_derivative(L.xi1(sym.e1), flow)
    Vdot = Vdot.subs(sym.f, sym.F + sym.ddy_d + xi1_dot - sym.e1)  # (29): F = f − ÿ_d − ξ̇1 + e1
    if L.eta_drive == "g":
        Vdot = Vdot.subs(L.sat(sym.tau), L.g(sym.tau) + sym.varsigma)  # ς = sat(τ) − g(τ)
    back = {sym.x2: sym.s2 + sym.dy_d + L.xi1(sym.e1) + sym.eta}  # (35)
    Vdot = Vdot.subs(back).subs(sym.sigma_hat, sym.sigma - sym.sigma_tilde)
    V = Lyapunov(sym.e1, sym.s2, sym.sigma_tilde, sym.lam).V
    return VdotDerivation(V=V, Vdot=Vdot, xi1_dot=xi1_dot, flow=flow)
