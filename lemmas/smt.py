"""z3 checks of the lemmas' polynomial statements, next to their sympy proofs (method ``smt``).

Each check takes the lemma's own sympy conclusion (its statement object, at
the instance the proof of Theorem 1 uses), translates it exactly into z3's
nonlinear real arithmetic and asks for a model of its negation under the
lemma's hypotheses: ``unsat`` is a proof for every real assignment; a model
or a timeout is a failed obligation (never silently a pass). Rational
powers become auxiliary variables (``x^{3/4}``: ``u ≥ 0, u⁴ = x``, then
``u³``), ``|x|`` an if-then-else.

Checked: Lemma 4 with p = 2 for n = 2, 3; Lemma 5 at ι = (3, 1, ρ^{4/3});
Bound B1 at p = 3/4; Bounds B2, B3 and B4 (for every ρ > 0).
z3 (``z3-solver``) is imported only when a check runs; nothing here needs
:mod:`pptnc_proof`.
"""

from fractions import Fraction

from lemmas.base import EXTRA_OBLIGATIONS, run_obligation

__all__ = ["TIMEOUT", "z3_proves", "smt_check", "smt_obligations"]

#: Seconds allowed to each check.
TIMEOUT = 10.0


def _to_z3(expr, z3, variables, constraints, roots):
    """An exact z3 term of a sympy expression (+, ×, integer and rational powers, Abs, numbers)."""
    import sympy as sp

    def ev(e):
        if isinstance(e, sp.Symbol):
            if e not in variables:
                v = z3.Real(str(e))
                variables[e] = v
                if e.is_positive:
                    constraints.append(v > 0)
                elif e.is_nonnegative:
                    constraints.append(v >= 0)
            return variables[e]
        if isinstance(e, sp.Rational):
            return z3.Q(int(e.p), int(e.q)) if e.q != 1 else z3.RealVal(int(e.p))
        if isinstance(e, sp.Add):
            out = ev(e.args[0])
            for a in e.args[1:]:
                out = out + ev(a)
            return out
        if isinstance(e, sp.Mul):
            out = ev(e.args[0])
            for a in e.args[1:]:
                out = out * ev(a)
            return out
        if isinstance(e, sp.Abs):
            x = ev(e.args[0])
            return z3.If(x >= 0, x, -x)
        if isinstance(e, sp.Pow):
            base, exponent = e.base, e.exp
            if exponent.is_Integer:
                n = int(exponent)
                x = ev(base)
                power = z3.RealVal(1)
                for _ in range(abs(n)):
                    power = power * x
                if n < 0:
                    constraints.append(x != 0)
                    return 1 / power
                return power
            if isinstance(exponent, sp.Rational):
                p, q = int(exponent.p), int(exponent.q)
                key = (base, q)
                if key not in roots:
                    r = z3.Real(f"root{q}_{len(roots)}")
                    B = ev(base)
                    power = r
                    for _ in range(q - 1):
                        power = power * r
                    constraints.extend([r >= 0, B >= 0, power == B])
                    roots[key] = r
                r = roots[key]
                out = z3.RealVal(1)
                for _ in range(abs(p)):
                    out = out * r
                if p < 0:
                    constraints.append(r > 0)
                    return 1 / out
                return out
        raise ValueError(f"no exact z3 encoding of {type(e).__name__}")

    return ev(expr)


def z3_proves(conclusion, hypotheses=(), timeout=TIMEOUT):
    """Whether z3 proves ``hypotheses ⇒ conclusion`` for all reals.

    Parameters
    ----------
    conclusion : sympy relation
        ``≤``, ``<``, ``≥``, ``>`` or ``=``.
    hypotheses : sequence of sympy relations, optional
    timeout : float, optional

    Returns
    -------
    tuple
        ``(ok, detail)``: ok only on ``unsat`` of the negation.
    """
    import z3

    variables, constraints, roots = {}, [], {}

    def rel(r):
        ops = {"<=": lambda a, b: a <= b, "<": lambda a, b: a < b, ">=": lambda a, b: a >= b,
               ">": lambda a, b: a > b, "==": lambda a, b: a == b}
        return ops[r.rel_op](_to_z3(r.lhs, z3, variables, constraints, roots),
                             _to_z3(r.rhs, z3, variables, constraints, roots))

    goal = rel(conclusion)
    hyps = [rel(h) for h in hypotheses]
    solver = z3.SolverFor("QF_NRA")
    solver.set("timeout", int(timeout * 1000))
    solver.add(*constraints, *hyps, z3.Not(goal))
    answer = solver.check()
    name = f"z3 {z3.get_version_string()}"
    if answer == z3.unsat:
        return True, (f"{name}: the negation of the statement is unsat over the reals ({len(variables)} variables, "
                      f"{len(roots)} root auxiliaries)")
    if answer == z3.sat:
        model = solver.model()
        point = ", ".join(f"{k} = {model.eval(v, model_completion=True)}" for k, v in sorted(variables.items(), key=lambda kv: str(kv[0])))
        return False, f"{name} found a counterexample: {point}"
    return False, f"{name} gave up ({solver.reason_unknown()}; limit {timeout:g} s): not proved"


def _lemma4(n):
    """Lemma 4's conclusion at p = 2 for n variables (Σξ² ≥ n^{−1}(Σξ)²), from its statement."""
    from lemmas.lemma4 import LEMMA4

    import sympy as sp

    st = LEMMA4.statement
    concl = st.conclusion.subs({st.parameters["n"]: n, st.parameters["p"]: 2}).doit()
    xi = sorted(concl.atoms(sp.Indexed), key=lambda e: int(e.indices[0]))
    return concl.xreplace({x: sp.Symbol(f"xi{int(x.indices[0])}", nonnegative=True) for x in xi}), ()


def _lemma5():
    """Lemma 5 at ι = (3, 1, ρ^{4/3}) for real x, y, ρ > 0, scaled by 3 (the proof's 3|σ̃|³|σ| bound)."""
    from lemmas.lemma5 import LEMMA5

    import sympy as sp

    st = LEMMA5.statement
    rho = sp.Symbol("rho", positive=True)
    P = st.parameters
    concl = st.conclusion.subs({P["iota1"]: 3, P["iota2"]: 1, P["iota3"]: rho ** sp.Rational(4, 3)})
    return concl, ()


def _bound(name, **values):
    """A bound's conclusion (from its statement) at some parameter values, with its own hypotheses."""
    import sympy as sp

    from lemmas import bounds

    lemma = getattr(bounds, name)
    st = lemma.statement
    subs = {st.parameters[k]: sp.sympify(v) for k, v in values.items()}
    hyps = tuple(h.subs(subs) for h in st.hypotheses if not isinstance(h.subs(subs), sp.logic.boolalg.BooleanAtom)
                 and isinstance(h, sp.core.relational.Relational) and not isinstance(h, sp.Equality))
    return st.conclusion.subs(subs), hyps


#: Lemma class name → ``[(obligation id, builder)]``.
_CHECKS = {
    "Lemma4": [("lemma4.smt.p2_n2", lambda: _lemma4(2)), ("lemma4.smt.p2_n3", lambda: _lemma4(3))],
    "Lemma5": [("lemma5.smt.instance_3_1_rho43", _lemma5)],
    "PowerBound": [("bounds.B1.smt.instance_p3/4", lambda: _bound("POWER_BOUND", p=Fraction(3, 4)))],
    "SigmaHatBound": [("bounds.B2.smt", lambda: _bound("SIGMA_HAT_BOUND"))],
    "CubicSplitBound": [("bounds.B3.smt", lambda: _bound("CUBIC_SPLIT_BOUND"))],
    "SigmaHatCubedBound": [("bounds.B4.smt", lambda: _bound("SIGMA_HAT_CUBED_BOUND"))],
}


def smt_check(ob_id, claim=None):
    """Run one z3 obligation by id; ``claim`` (a function of the lemma's relation) substitutes a claimed statement.

    Parameters
    ----------
    ob_id : str
        One of the ids in :data:`_CHECKS` (e.g. ``"bounds.B3.smt"``).
    claim : callable, optional
        Maps the lemma's own sympy relation to the statement to check instead
        (a test feeds a wrong claim this way and expects a failure).

    Returns
    -------
    tuple
        ``(ok, detail)`` of :func:`z3_proves`.
    """
    build = dict(check for checks in _CHECKS.values() for check in checks)[ob_id]
    conclusion, hyps = build()
    return z3_proves(claim(conclusion) if claim else conclusion, hyps)


def smt_obligations(lemma):
    """The z3 obligations of a lemma object (empty for the lemmas without a polynomial statement).

    Parameters
    ----------
    lemma : lemmas.base.Lemma

    Returns
    -------
    list of lemmas.base.Obligation
    """
    return [run_obligation(ob_id, "smt", lambda ob_id=ob_id: smt_check(ob_id))
            for ob_id, _ in _CHECKS.get(type(lemma).__name__, [])]


EXTRA_OBLIGATIONS.append(smt_obligations)
