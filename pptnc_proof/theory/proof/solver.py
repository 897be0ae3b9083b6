"""Run one obligation through an SMT solver and replay any model it returns.

:func:`check_implication` asks whether ``hypotheses ⇒ goal`` holds for all
reals (the encoding of :mod:`.encode`):

* ``unsat`` of the negation — ``"proved"``;
* a model — a *candidate* counterexample. It is simplified (each variable
  in turn pinned to a small number such as 0, ±1, ½ while the solver still
  finds a model), then **replayed** on the original sympy expressions: in
  exact arithmetic (rationals; arb ball arithmetic, rigorous, where the
  expressions are irrational at the point, e.g. ``tanh``) and in floating
  point. Only a replay that confirms ``hypotheses ∧ ¬goal`` makes the verdict
  ``"refuted"``; otherwise (a model of a tanh relaxation that the true tanh
  does not realise) the verdict is ``"unknown"``;
* a timeout or the solver's own ``unknown`` — ``"unknown"``.

cvc5 runs in a forked child process with a hard wall-clock limit (its own
resource limits are not always honoured on nonlinear problems); z3 runs in
process with its ``timeout`` option.
"""

import math
import multiprocessing
import time
from dataclasses import dataclass, field
from fractions import Fraction

import sympy as sp

from pptnc_proof.theory.proof.encode import Encoder, EncodingError
from pptnc_proof.theory.proof.symbolic import plain_name

__all__ = ["SolverResult", "check_implication", "replay", "solver_version", "arb_value"]

#: Values tried, in order, when simplifying a counterexample.
_NICE = (0, 1, -1, 2, -2, sp.Rational(1, 2), -sp.Rational(1, 2), 10, -10, 100, 1000, 10 ** 4, 10 ** 6)


@dataclass
class SolverResult:
    """The outcome of one solver query.

    Attributes
    ----------
    verdict : {"proved", "refuted", "unknown"}
    solver : str
        Solver and version, e.g. ``"z3 4.13.0"``.
    seconds : float
        Wall time of the query (encoding, solving, simplification, replay).
    counterexample : dict or None
        ``{"values": {name: str}, "exact_margin": str, "float_margin": float,
        "replayed": bool}``: the state where the goal fails, and by how much
        (``lhs − rhs`` for a goal ``lhs ≤ rhs``).
    detail : str
        One line: what happened (timeout, spurious model, encoding error).
    relaxed : bool
        A tanh relaxation was used.
    auxiliaries : list of str
        The auxiliary variables of the encoding, in words.
    point : dict or None
        The counterexample as sympy symbol → exact value (for a cross-check).
    """

    verdict: str
    solver: str
    seconds: float
    counterexample: dict | None = None
    detail: str = ""
    relaxed: bool = False
    auxiliaries: list = field(default_factory=list)
    point: dict | None = None


def solver_version(name):
    """``"z3 X.Y.Z"`` or ``"cvc5 X.Y.Z"``.

    Parameters
    ----------
    name : {"z3", "cvc5"}

    Returns
    -------
    str
    """
    if name == "z3":
        import z3

        return f"z3 {z3.get_version_string()}"
    import cvc5

    return f"cvc5 {getattr(cvc5, '__version__', '?')}"


#: z3 resource units per second of the nominal time limit (measured: about 8 million per second here).
RLIMIT_PER_SECOND = 8_000_000


def _make_solver(encoder, timeout):
    """A fresh NRA solver of the encoder's backend with its time limit set."""
    b = encoder.b
    if encoder.solver == "z3":
        s = b.SolverFor("QF_NRA")
        # The limit is z3's resource count (deterministic: a loaded machine gets the same answers as an
        # idle one, only later); the wall-clock timeout, four times longer, is only a safety net.
        s.set("rlimit", int(timeout * RLIMIT_PER_SECOND))
        s.set("timeout", int(4 * timeout * 1000))
        return s
    s = b.SolverFor("QF_NRA")
    s.set("tlimit-per", int(timeout * 1000))
    s.set("nl-ext", "none")  # cylindrical algebraic coverings: complete and fast here
    s.set("nl-cov", True)
    return s


def _value(model, var, b, solver_name):
    """A model value as an exact sympy Rational (algebraic values: a 30-digit rational approximation)."""
    v = model.eval(var, model_completion=True)
    if solver_name == "z3":
        import z3

        if z3.is_rational_value(v):
            return sp.Rational(v.numerator_as_long(), v.denominator_as_long()), True
        if z3.is_algebraic_value(v):
            text = v.approx(30).as_fraction()
            return sp.Rational(text.numerator, text.denominator), False
    else:
        if b.is_rational_value(v):
            frac = v.as_fraction()
            return sp.Rational(frac.numerator, frac.denominator), True
        text = v.sexpr()  # (_ real_algebraic_number <poly>, (lo, hi))
        lo, hi = text.rsplit("(", 1)[1].rstrip(")> ").split(",")
        mid = (Fraction(lo.strip()) + Fraction(hi.strip())) / 2
        return sp.Rational(mid.numerator, mid.denominator), False
    raise ValueError(f"unexpected model value {v}")


def arb_value(expr, prec=256):
    """A rigorous ball enclosure (python-flint arb) of a closed-form real number.

    Parameters
    ----------
    expr : sympy.Expr
        Built from rationals with ``+ × ÷``, rational powers, ``Abs``,
        ``sign``, ``tanh``, ``Min``, ``Max``.
    prec : int, optional
        Working precision in bits.

    Returns
    -------
    flint.arb

    Raises
    ------
    ValueError
        A construct it cannot enclose (or a sign/min it cannot decide).
    """
    from flint import arb

    from lemmas.base import arb_precision

    def ev(e):
        if isinstance(e, sp.Rational):
            return arb(int(e.p)) / arb(int(e.q))
        if isinstance(e, sp.Add):
            out = arb(0)
            for a in e.args:
                out += ev(a)
            return out
        if isinstance(e, sp.Mul):
            out = arb(1)
            for a in e.args:
                out *= ev(a)
            return out
        if isinstance(e, sp.Pow):
            base = ev(e.base)
            if e.exp.is_Integer:
                return base ** int(e.exp)
            if isinstance(e.exp, sp.Rational):
                return base ** (arb(int(e.exp.p)) / arb(int(e.exp.q)))
        if isinstance(e, sp.Abs):
            return abs(ev(e.args[0]))
        if isinstance(e, sp.sign):
            x = ev(e.args[0])
            if x > 0:
                return arb(1)
            if x < 0:
                return arb(-1)
            if x == 0:
                return arb(0)
            raise ValueError("undecided sign")
        if isinstance(e, sp.tanh):
            return ev(e.args[0]).tanh()
        if isinstance(e, (sp.Min, sp.Max)):
            values = [ev(a) for a in e.args]
            out = values[0]
            for v in values[1:]:
                if isinstance(e, sp.Min):
                    out = v if v < out else (out if out <= v else None)
                else:
                    out = v if v > out else (out if out >= v else None)
                if out is None:
                    raise ValueError("undecided min/max")
            return out
        if e is sp.S.Exp1:
            return arb(1).exp()
        raise ValueError(f"cannot enclose {type(e).__name__}")

    with arb_precision(prec):
        return ev(sp.sympify(expr))


def _exact_margin(expr):
    """``(text, sign)`` of a closed-form number: exact for rationals, an arb ball otherwise.

    ``sign`` is +1/−1/0 when certain, None when the ball contains 0.
    """
    if isinstance(expr, sp.Rational):
        return sp.sstr(expr), int(bool(expr > 0)) - int(bool(expr < 0))
    ball = arb_value(expr)
    sign = 1 if ball > 0 else (-1 if ball < 0 else None)
    return ball.str(12, radius=True), sign


def _holds_at(relation, values):
    """Whether a relation (or And/Or of relations) certainly holds at a point (exact or arb)."""
    if relation is sp.true or relation is True:
        return True
    if isinstance(relation, sp.And):
        return all(_holds_at(r, values) for r in relation.args)
    if isinstance(relation, sp.Or):
        return any(_holds_at(r, values) for r in relation.args)
    if not isinstance(relation, sp.core.relational.Relational):
        return False
    try:
        _, sign = _exact_margin(sp.sympify(relation.lhs - relation.rhs).subs(values))
    except ValueError:
        return False
    return {sp.LessThan: sign is not None and sign <= 0, sp.StrictLessThan: sign == -1,
            sp.GreaterThan: sign is not None and sign >= 0, sp.StrictGreaterThan: sign == 1,
            sp.Equality: sign == 0, sp.Unequality: sign in (1, -1)}[type(relation)]


def _violated(goal, values):
    """Whether ``goal`` certainly fails at the point (exact or arb), for relations and And/Or/Not of them."""
    if goal is sp.true or goal is True:
        return False
    if goal is sp.false or goal is False:
        return True
    if isinstance(goal, sp.And):
        return any(_violated(g, values) for g in goal.args)
    if isinstance(goal, sp.Or):
        return all(_violated(g, values) for g in goal.args)
    if isinstance(goal, sp.Not):
        return _holds_at(goal.args[0], values)
    return _holds_at(goal.negated, values)


def _float_violated(goal, values):
    """The same question in floating point (None when it cannot be evaluated)."""
    if isinstance(goal, sp.And):
        parts = [_float_violated(g, values) for g in goal.args]
        return None if None in parts else any(parts)
    if isinstance(goal, sp.Or):
        parts = [_float_violated(g, values) for g in goal.args]
        return None if None in parts else all(parts)
    if not isinstance(goal, sp.core.relational.Relational):
        return None
    m = _float_margin(goal, values)
    if math.isnan(m):
        return None
    return {sp.LessThan: m > 0, sp.StrictLessThan: m >= 0, sp.GreaterThan: m < 0, sp.StrictGreaterThan: m <= 0,
            sp.Equality: m != 0, sp.Unequality: m == 0}[type(goal)]


def _float_margin(relation, values):
    """``lhs − rhs`` of a relation in floating point (nan when it cannot be evaluated)."""
    fvalues = {k: float(v) for k, v in values.items()}
    try:
        return float(sp.lambdify(list(fvalues), relation.lhs - relation.rhs, modules="math")(*fvalues.values()))
    except (OverflowError, ValueError, ZeroDivisionError, TypeError):
        return math.nan


def replay(goal, hypotheses, values):
    """Evaluate ``hypotheses`` and ``¬goal`` at a point, exactly and in floating point.

    Parameters
    ----------
    goal : sympy relation or And/Or of relations
    hypotheses : sequence of sympy relations
    values : dict of sympy.Symbol to sympy.Rational

    Returns
    -------
    dict
        ``{"replayed", "exact_margin", "float_margin", "hypotheses_hold", "float_agrees"}``;
        ``replayed`` is True when the hypotheses certainly hold and the goal
        certainly fails (exact rationals, or arb balls that exclude the
        boundary); the margin is ``lhs − rhs`` of the goal when it is one relation.
    """
    held = all(_holds_at(h, values) for h in hypotheses)
    violated = _violated(goal, values)
    if isinstance(goal, sp.core.relational.Relational):
        try:
            text, _ = _exact_margin(sp.sympify(goal.lhs - goal.rhs).subs(values))
        except ValueError as error:
            text = f"not evaluated exactly ({error})"
        fl = _float_margin(goal, values)
    else:
        text, fl = "compound goal", math.nan
    float_violated = _float_violated(goal, values)
    return {"replayed": bool(held and violated), "exact_margin": text, "float_margin": fl,
            "hypotheses_hold": held, "float_agrees": bool(float_violated) if float_violated is not None else False}


def _query(goal, hypotheses, solver_name, timeout, simplify, slices=(), slices_only=False):
    """Encode, solve, simplify and replay (runs in process for z3, in a child for cvc5).

    ``slices`` (dicts symbol → value) are tried first, each with a short time
    limit and the values substituted symbolically before encoding (a much
    smaller query): a replayed model inside a slice refutes the goal as well
    as one found anywhere else; an unsat slice proves nothing and is passed over.
    """
    start = time.perf_counter()
    for pins in slices:
        pins = {sp.sympify(k): sp.sympify(v) for k, v in pins.items()}
        sliced_goal = goal.xreplace(pins)
        if sliced_goal is sp.true:
            continue
        sliced = [h.xreplace(pins) for h in hypotheses]
        if any(h is sp.false for h in sliced):
            continue
        sliced = [h for h in sliced if h is not sp.true]
        found = _attempt(sliced_goal, sliced, goal, hypotheses, pins, solver_name, min(timeout / 3, 1.0),
                         simplify, start)
        if found["verdict"] == "refuted":
            found["detail"] += f"; found in the slice {_pins_text(pins)}"
            return found
        if found["detail"] != "no counterexample in the slice":
            probed = _probe(sliced_goal, sliced, goal, hypotheses, pins, min(timeout / 3, 2.0), start)
            if probed is not None:
                return probed
    if slices_only:
        return {"verdict": "unknown", "seconds": time.perf_counter() - start,
                "detail": "no counterexample confirmed in the given slices", "relaxed": False, "aux": []}
    return _attempt(goal, hypotheses, goal, hypotheses, {}, solver_name, timeout, simplify, start)


def _pins_text(pins):
    """``x = 0, y = 0`` for a slice."""
    return ", ".join(f"{plain_name(k)} = {sp.sstr(v)}" for k, v in pins.items()) or "(none)"


def _probe(goal, hypotheses, original_goal, original_hypotheses, pins, budget, start):
    """Replay the slice's goal at small numbers (0, ±1, ½, 10, …, 10⁶) for its free variables, within ``budget``.

    Used when the solver times out on a slice: a point where the replay
    confirms ``hypotheses ∧ ¬goal`` is a counterexample however it was found.
    Returns a ``refuted`` result or None.
    """
    free = sorted(goal.free_symbols.union(*[h.free_symbols for h in hypotheses]), key=str)
    if not free:
        return None
    per = max(2, int(400 ** (1.0 / len(free))))
    choices = []
    for sym in free:
        vals = [sp.sympify(v) for v in _NICE if not ((sym.is_positive and v <= 0) or (sym.is_nonnegative and v < 0))]
        choices.append(vals[:per] if len(free) > 1 else vals)
    deadline = time.perf_counter() + budget
    from itertools import product

    def margin_fn(rel):
        f = sp.lambdify(free, rel.lhs - rel.rhs, modules="math")
        return lambda vals: float(f(*[float(v) for v in vals]))

    try:
        goal_margin = margin_fn(goal)
        hyp_margins = [(type(h), margin_fn(h)) for h in hypotheses if isinstance(h, sp.core.relational.Relational)]
    except Exception:  # noqa: BLE001 - not lambdifiable: no probe
        return None
    ok_float = {sp.LessThan: lambda m: m <= 0, sp.StrictLessThan: lambda m: m < 0, sp.GreaterThan: lambda m: m >= 0,
                sp.StrictGreaterThan: lambda m: m > 0, sp.Equality: lambda m: m == 0, sp.Unequality: lambda m: m != 0}
    candidates = []
    for combo in product(*choices):
        if time.perf_counter() > deadline:
            break
        try:
            m = goal_margin(combo)
            if not (m > 0 and all(ok_float[kind](f(combo)) for kind, f in hyp_margins)):
                continue
        except (ValueError, OverflowError, ZeroDivisionError, TypeError):
            continue
        candidates.append((m, combo))
    for _, combo in candidates[:5]:  # in the order tried: smallest numbers first
        values = dict(pins)
        values.update(zip(free, combo))
        try:
            result = replay(original_goal, original_hypotheses, values)
        except (ValueError, TypeError, ZeroDivisionError):
            continue
        if result["replayed"]:
            cex = {"values": {plain_name(k): sp.sstr(v) for k, v in values.items()},
                   "exact_margin": result["exact_margin"], "float_margin": result["float_margin"],
                   "replayed": True, "float_agrees": result["float_agrees"], "model_exact": True}
            return {"verdict": "refuted", "seconds": time.perf_counter() - start, "counterexample": cex,
                    "point": values, "detail": ("the solver timed out on the slice " + _pins_text(pins) + "; probing it at small "
                               "numbers found a point where the replay confirms the hypotheses and the failure "
                               "of the goal (exact)"), "relaxed": False, "aux": []}
    return None


def _attempt(goal, hypotheses, original_goal, original_hypotheses, pins, solver_name, timeout, simplify, start):
    """One solver run on ``goal`` (a slice of the original when ``pins`` is not empty)."""
    enc = Encoder(solver_name)
    try:
        # Solver variables declared in name order (not in the hash-dependent order sympy's sets give):
        # the same query, hence the same model, in every process.
        for sym in sorted(goal.free_symbols.union(*[h.free_symbols for h in hypotheses]), key=str):
            enc.var(sym)
        hyps = [enc.rel(h) for h in hypotheses]
        negated = enc.b.Not(enc.rel(goal))
    except EncodingError as error:
        return {"verdict": "unknown", "seconds": time.perf_counter() - start,
                "detail": f"not encodable: {error}", "relaxed": False, "aux": []}
    s = _make_solver(enc, timeout)
    s.add(*enc.encoding.constraints)
    s.add(*hyps)
    s.add(negated)
    answer = s.check()
    aux = list(enc.encoding.auxiliaries)
    relaxed = enc.encoding.relaxed
    if answer == enc.b.unsat:
        if pins:
            return {"verdict": "unknown", "seconds": time.perf_counter() - start,
                    "detail": "no counterexample in the slice", "relaxed": relaxed, "aux": aux}
        return {"verdict": "proved", "seconds": time.perf_counter() - start,
                "detail": "unsat: no assignment satisfies the hypotheses and violates the goal",
                "relaxed": relaxed, "aux": aux}
    if answer != enc.b.sat:
        reason = ""
        try:
            reason = str(s.reason_unknown())
        except Exception:  # noqa: BLE001 - cvc5 has no reason_unknown
            reason = "unknown"
        return {"verdict": "unknown", "seconds": time.perf_counter() - start,
                "detail": f"solver gave up ({reason}; limit {timeout:g} s)", "relaxed": relaxed, "aux": aux}
    return _finish(s, enc, original_goal, original_hypotheses, solver_name, timeout, simplify, start, pins)


def _finish(s, enc, goal, hypotheses, solver_name, timeout, simplify, start, pins=None):
    """Simplify the solver's model, replay it (with the slice's ``pins``), and say whether it refutes the goal."""
    aux = list(enc.encoding.auxiliaries)
    relaxed = enc.encoding.relaxed
    symbols = sorted(enc.encoding.variables, key=str)  # a fixed order: same model, same text, every run
    kept = _simplify_model(s, enc, symbols, min(3.0, max(0.5, timeout / 4))) if simplify else 0
    try:
        model = s.model()
    except Exception:  # noqa: BLE001 - the last check was not sat: no model to replay
        return {"verdict": "unknown", "seconds": time.perf_counter() - start,
                "detail": "the solver's model was lost while simplifying it", "relaxed": relaxed, "aux": aux}
    values, exact = {}, True
    for sym in symbols:
        val, is_exact = _value(model, enc.encoding.variables[sym], enc.b, solver_name)
        values[sym] = val
        exact &= is_exact
    for _ in range(kept):
        s.pop()
    for sym, value in (pins or {}).items():
        if sym.free_symbols & (goal.free_symbols | set().union(*[h.free_symbols for h in hypotheses])):
            values[sym] = value
    result = replay(goal, hypotheses, values)
    point = dict(values)
    cex = {"values": {plain_name(k): sp.sstr(v) for k, v in values.items()},
           "exact_margin": result["exact_margin"], "float_margin": result["float_margin"],
           "replayed": result["replayed"], "float_agrees": result["float_agrees"],
           "model_exact": exact}
    if result["replayed"]:
        return {"verdict": "refuted", "seconds": time.perf_counter() - start, "counterexample": cex,
                "point": point,
                "detail": "model replayed: the hypotheses hold and the goal fails (exact"
                          + ("" if result["float_agrees"] else "; floating point disagrees: round-off") + ")",
                "relaxed": relaxed, "aux": aux}
    why = ("the hypotheses fail at the replayed point" if not result["hypotheses_hold"]
           else "the goal holds at the replayed point")
    return {"verdict": "unknown", "seconds": time.perf_counter() - start, "counterexample": cex,
            "detail": f"solver model not confirmed ({why}; "
                      + ("tanh relaxation" if relaxed else "algebraic values rounded") + ")",
            "relaxed": relaxed, "aux": aux}


#: z3's resource limit for one pin query while simplifying a model (about 50 ms of solver work).
PIN_RLIMIT = 400_000


def _simplify_model(s, enc, symbols, budget):
    """Pin variables to small numbers while the solver still finds a model, within ``budget`` seconds.

    Returns the number of scopes pushed (the kept pins); the solver is left
    satisfiable with its model current (the caller pops the scopes after reading it).
    """
    b = enc.b
    # z3's pins are bounded by a resource limit (deterministic: the same model, hence the same printed
    # counterexample, on a loaded machine and an idle one); the wall-clock deadline is only a safety net.
    deadline = time.perf_counter() + (4 * budget if enc.solver == "z3" else budget)
    kept = 0
    if enc.solver == "z3":
        s.set("rlimit", PIN_RLIMIT)
    for sym in symbols:
        var = enc.encoding.variables[sym]
        for nice in _NICE:
            if time.perf_counter() > deadline:
                break
            if (sym.is_positive and nice <= 0) or (sym.is_nonnegative and nice < 0):
                continue
            s.push()
            s.add(var == enc.expr(sp.sympify(nice)))
            if s.check() == b.sat:
                kept += 1
                break
            s.pop()
    if enc.solver == "z3":
        s.set("rlimit", int(max(1.0, 4 * budget) * RLIMIT_PER_SECOND))
        s.set("timeout", max(4000, int(budget * 16000)))
    while s.check() != b.sat and kept:  # never leave an unsat or unknown state behind: undo pins
        s.pop()
        kept -= 1
    return kept


def _child(conn, goal, hypotheses, solver_name, timeout, simplify, slices, slices_only):
    """Run a query in a forked child and send the result back."""
    try:
        conn.send(_query(goal, hypotheses, solver_name, timeout, simplify, slices, slices_only))
    except Exception as error:  # noqa: BLE001 - reported as unknown, never as proved
        conn.send({"verdict": "unknown", "seconds": 0.0, "detail": f"solver error: {error}",
                   "relaxed": False, "aux": []})
    finally:
        conn.close()


def check_implication(goal, hypotheses=(), solver="z3", timeout=10.0, simplify=True, slices=(), slices_only=False):
    """Prove or refute ``∧ hypotheses ⇒ goal`` over the reals.

    Parameters
    ----------
    goal : sympy relation
    hypotheses : sequence of sympy relations, optional
    solver : {"z3", "cvc5"}, optional
    timeout : float, optional
        Seconds allowed to the solver (cvc5: also a hard wall-clock limit on
        its child process, plus one second).
    simplify : bool, optional
        Simplify a model before replaying it.
    slices : sequence of dict, optional
        Sub-spaces (symbol → value) searched first for a counterexample.
    slices_only : bool, optional
        Search only the slices (used to confirm a known counterexample with
        another solver: the slice is the point itself).

    Returns
    -------
    SolverResult
    """
    hypotheses = tuple(hypotheses)
    name = solver_version(solver)
    start = time.perf_counter()
    if solver == "z3":
        try:
            out = _query(goal, hypotheses, solver, timeout, simplify, slices, slices_only)
        except Exception as error:  # noqa: BLE001 - a crashing solver is "unknown", never "proved"
            out = {"verdict": "unknown", "seconds": time.perf_counter() - start,
                   "detail": f"solver error: {type(error).__name__}: {error}", "relaxed": False, "aux": []}
    else:
        ctx = multiprocessing.get_context("fork")
        parent, child = ctx.Pipe(duplex=False)
        proc = ctx.Process(target=_child, args=(child, goal, hypotheses, solver, timeout, simplify, slices, slices_only))
        proc.start()
        child.close()
        out = None
        if parent.poll(timeout + 1.0):
            try:
                out = parent.recv()
            except EOFError:
                out = None
        if proc.is_alive():
            proc.kill()
        proc.join()
        if out is None:
            out = {"verdict": "unknown", "seconds": time.perf_counter() - start,
                   "detail": f"timeout after {timeout:g} s (hard limit)", "relaxed": False, "aux": []}
    return SolverResult(verdict=out["verdict"], solver=name, seconds=time.perf_counter() - start,
                        counterexample=out.get("counterexample"), detail=out["detail"],
                        relaxed=out.get("relaxed", False), auxiliaries=out.get("aux", []),
                        point=out.get("point"))
