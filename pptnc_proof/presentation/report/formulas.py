"""The displayed formulas of Theorem 1, taken from :func:`pptnc_proof.theory.theorem.constants_expr`.

Nothing is retyped: each displayed right-hand side is the theorem module's
sympy expression, with the sub-expressions α and β (and γ, Λ1 inside the
longer ones) replaced by their symbols for readability. Where sympy's
automatic simplification prevents a plain substitution (γ inside Λ2 and the
guaranteed time), the display is factored from the expression. Every
display, with the symbols put back, is compared with the theorem's
expression at seeded random points of the parameter space (30 digits,
relative tolerance 1e-20), so a display can never drift from the code.
"""

from pptnc_proof.errors import PPTNCError

__all__ = ["FormulaMismatch", "theorem_formulas"]


class FormulaMismatch(PPTNCError):
    """A displayed formula differs from the theorem module's expression (a bug)."""

    exit_code = 1
    default_code = "formula-mismatch"


def _checked(display, back, original, name, points=5):
    """Return ``display`` after checking ``display.subs(back) == original`` at random points."""
    import random

    import mpmath
    import sympy as sp

    rng = random.Random(0)
    restored = display.subs(back)
    symbols = sorted(restored.free_symbols | original.free_symbols, key=str)
    shown = sp.lambdify(symbols, restored, "mpmath")
    truth = sp.lambdify(symbols, original, "mpmath")
    with mpmath.workdps(30):
        for _ in range(points):
            values = [mpmath.mpf(_sample(str(sym), rng)) for sym in symbols]
            a, b = shown(*values), truth(*values)
            if not abs(a - b) <= mpmath.mpf("1e-20") * max(abs(a), abs(b), mpmath.mpf("1e-300")):
                raise FormulaMismatch(f"the displayed {name} differs from pptnc_proof.theory.theorem.constants_expr")
    return display


def _sample(name, rng):
    """A random value of a theorem symbol inside the theorem's hypotheses."""
    if name == "p":
        return rng.uniform(0.1, 0.9)
    if name == "q":
        return rng.uniform(1.1, 3.0)
    if name in (r"\varphi", r"\rho"):
        return rng.uniform(0.1, 0.5)
    return rng.uniform(0.1, 2.0)


def theorem_formulas(eta_drive="g"):
    """α, β, γ (28), γ_required, the guaranteed settling time, Λ1, Λ2 for display.

    Sai, Xu & Zhang 2023, Theorem 1 [text], eqs. (28), (62) [recon], via
    :func:`pptnc_proof.theory.theorem.constants_expr`.

    Parameters
    ----------
    eta_drive : {"g", "sat"}, optional
        Which Λ1 (``"sat"``: without Δ̄², the variant).

    Returns
    -------
    list of (str, str, sympy.Expr)
        Left-hand side in LaTeX, a note (equation number and tag, from the
        reconstruction registry), and the right-hand side.
    """
    import sympy as sp

    from pptnc_proof.input.reconstruction import load_registry
    from pptnc_proof.theory.theorem import constants_expr

    ex = constants_expr(eta_drive)
    S = ex["symbols"]
    A, B, G, GR, L1 = sp.symbols(r"\alpha \beta \gamma \gamma_{required} \Lambda_1", positive=True)
    to_ab = {ex["alpha"]: A, ex["beta"]: B}
    back_ab = {A: ex["alpha"], B: ex["beta"]}
    gamma = ex["gamma"].subs(to_ab)
    gamma_req = ex["gamma_required"].subs(to_ab)
    time = S["Tc"] * GR / G
    time = _checked(time, {GR: ex["gamma_required"], G: ex["gamma"]}, ex["guaranteed_settling_time"],
                    "Theorem 1's settling bound")
    bracket = sp.expand(sp.cancel((ex["Lambda2"] - ex["Lambda1"]) * S["Tc"] / ex["gamma"]))
    lam2 = _checked(L1 + G / S["Tc"] * bracket, {L1: ex["Lambda1"], G: ex["gamma"]}, ex["Lambda2"], "Lambda2")
    note = {key: load_registry().entry(key).tag_note
            for key in ("alpha", "beta", "gamma_28", "gamma_required", "Lambda1", "Lambda2")}
    return [
        (r"\alpha", note["alpha"], ex["alpha"]),
        (r"\beta", note["beta"], ex["beta"]),
        (r"\gamma", note["gamma_28"], _checked(gamma, back_ab, ex["gamma"], "gamma")),
        (r"\gamma_{required}", "for (62) " + note["gamma_required"],
         _checked(gamma_req, back_ab, ex["gamma_required"], "gamma_required")),
        (r"T_{bound}", "Theorem 1's settling bound, finding under (62) " + note["gamma_required"], time),
        (r"\Lambda_1", note["Lambda1"], ex["Lambda1"]),
        (r"\Lambda_2", note["Lambda2"], lam2),
    ]
