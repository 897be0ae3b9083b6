"""V (38) and its derivative along the closed loop: derived by sympy, and the gap terms are what the law makes them."""

import sympy as sp

from pptnc_proof.theory.law import PPTNCLaw
from pptnc_proof.theory.lyapunov import Lyapunov, lie_derivative, vdot_closed_loop
from pptnc_proof.theory.proof.model import ProofSymbols


def test_lyapunov_terms_and_numeric():
    """V = e1²/2 + s2²/2 + σ̃²/(2λ), and its numeric form evaluates it (λ ≠ 1 so the weight shows)."""
    e1, s2, st = sp.symbols("e1 s2 st", real=True)
    lam = sp.Symbol("lam", positive=True)
    V = Lyapunov(e1, s2, st, lam)
    assert V.terms == (e1 ** 2 / 2, s2 ** 2 / 2, st ** 2 / (2 * lam))
    assert abs(V.numeric()(0.3, -0.7, 2.0, 0.25) - (0.045 + 0.245 + 8.0)) < 1e-12
    assert "V = " in V.latex() and "(38)" in V.explain()


def test_lie_derivative():
    """d/dt (x²/2 + xy) along ẋ = −x, ẏ = x is −x² − xy + x²."""
    x, y = sp.symbols("x y", real=True)
    assert sp.expand(lie_derivative(x ** 2 / 2 + x * y, {x: -x, y: x}) - (-x * y)) == 0


def _gap(law, sym):
    d = vdot_closed_loop(law, sym)
    S, L = sym, law
    proof = (S.e1 * (S.s2 + L.xi1(S.e1)) + S.s2 * (S.F - S.e1 + S.varsigma + S.d + L.kappa_eta(S.eta) + S.tau)
             - S.sigma_tilde * L.sigma_hat_dot(S.sigma - S.sigma_tilde, S.s2, S.psi2) / S.lam)
    return sp.expand(d.Vdot - proof)


def test_derived_vdot_differs_from_the_proofs_by_the_known_gaps():
    """sympy finds exactly e1·η + s2(b − 1)(g(τ) + ς): the ξ̇1 of F (29) cancels, nothing else is left."""
    sym = ProofSymbols.make()
    law = PPTNCLaw(symbols=sym.law)
    gap = _gap(law, sym)
    expected = sym.e1 * sym.eta + sym.s2 * (sym.b - 1) * (law.g(sym.tau) + sym.varsigma)
    assert sp.expand(gap - expected) == 0
    assert not gap.has(sp.DiracDelta) and not gap.has(sym.ddy_d)


def test_the_e1_eta_gap_comes_from_eta_in_35():
    """Teeth: a law whose s2 (35) omits η has no e1·η term (and then its η̇ drive shows up instead)."""
    sym = ProofSymbols.make()

    class NoEtaInS2(PPTNCLaw):
        def s2(self, e1, x2, dy_d, eta):
            return x2 - dy_d - self.xi1(e1)

    gap = _gap(NoEtaInS2(symbols=sym.law), sym)
    assert sp.expand(gap.coeff(sym.e1 * sym.eta)) == 0
    assert gap.has(sym.tau)
