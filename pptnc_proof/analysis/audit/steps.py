"""Every inequality of the proof of Theorem 1, checked pointwise on recorded samples.

The inequalities are the prover's own :class:`~pptnc_proof.theory.proof.steps.Step` objects
(:func:`pptnc_proof.theory.proof.steps.proof_steps` and
:func:`~pptnc_proof.theory.proof.steps.conclusion_steps`): :func:`pointwise_checks` builds one
:class:`PointwiseCheck` per audited inequality from them, with the sides lambdified
(``sympy.lambdify`` with numpy, once per process) — no inequality is typed again here. A check
evaluates the step, divided by a positive parameter factor of the step where the step is a lemma
scaled by it (the factor is the step's own lemma multiplier; a negative one swaps the sides), as
``lhs ≤ variable + constant`` per joint at every recorded sample (arrays of shape ``(T, n)``):
``variable`` are the right side's terms that depend on the state, ``constant`` the rest (the
state-free terms of the left side moved across). Quantities the controller recorded — ξ1, ξ̄1 (26)–(27),
τ (36), ξ̄2 (37), σ̂ — are taken from the record rather than recomputed (:data:`RECORDED`), and
``F = W*ᵀΨ + Δ`` (29) is the F rebuilt along the run. The margin is ``variable + constant − lhs``.
A sample passes when the margin is ≥ −tol with
``tol = RTOL · max(|lhs|, |variable|, |constant|) + ATOL`` (round-off of the
evaluation, not a modelling allowance).

Beyond "does it hold", every step with an additive constant reports the
smallest constant the data needs, ``needed = max(lhs − variable)``, and the
ratio ``tightness = constant / needed``. A step whose constant exceeds what
the data needs by more than :data:`LOOSE_FACTOR` holds with ``loose`` set
(status ``"holds-loose"``) — it holds only because the constant is enormous.
Verdicts are :class:`pptnc_proof.evidence.Verdict` values (``holds`` or
``fails``, at the samples).

Methods (the kind of truth the step has on data): ``identity`` (an algebraic
identity: holds up to round-off), ``lemma`` (a proven inequality — Lemma 3, 4,
5 or an elementary bound — so a failure is an implementation error),
``sampled`` (true only if an estimated or stated bound — δ, d̄, Λ2 — covers the data).

Equation numbers are the paper's; the individual σ̃ bounds (49), (52)–(57) are
the project's reconstruction [recon] of lost displays (docs/reconstruction.md, "Proof of Theorem 1").

The constants of the ``lemma`` steps are the lemma objects' own numbers, read
by the prover (:mod:`pptnc_proof.theory.proof.lemma_use`): Lemma 3's κ, Lemma
5's proof instance (the 9/4 ρ^{4/3} and 3/4 ρ^{−4}), bounds B1–B4 (¼(¾)³, ½,
1/12) and Lemma 4's factor 1/3 — so ``pptnc lemmas`` passing says something about them.
"""

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from pptnc_proof.evidence import Verdict, step_verdict

__all__ = [
    "RTOL",
    "ATOL",
    "LOOSE_FACTOR",
    "StepResult",
    "check_inequality",
    "check_identity",
    "CHECKS",
    "RECORDED",
    "PointwiseCheck",
    "pointwise_checks",
    "proof_keys",
    "AUDIT_KEYS",
]

#: Relative round-off tolerance of a pointwise check.
RTOL = 1e-9
#: Absolute round-off tolerance of a pointwise check.
ATOL = 1e-12
#: A constant larger than this factor times what the data needs is "loose".
LOOSE_FACTOR = 1e3


@dataclass(frozen=True)
class StepResult:
    """The outcome of one pointwise check.

    Attributes
    ----------
    equation, description, method : str
        What was checked and how (``identity`` | ``lemma`` | ``sampled``).
    holds_fraction : float
        Fraction of (sample, joint) pairs where it holds within tolerance.
    worst_margin, worst_relative_margin : float
        The smallest margin, absolute and relative to ``max(|lhs|, |rhs|)``.
    worst_time : float
        Time (s) of the worst margin.
    worst_joint : int
        Joint (0-based) of the worst margin.
    constant : float or None
        The largest additive constant of the bound over joints (None if none).
    needed_constant : float or None
        ``max(lhs − variable)`` over samples and joints: the constant the data needs.
    tightness : float or None
        ``constant / needed_constant`` (None when no constant or none needed).
    verdict : pptnc_proof.evidence.Verdict
        ``holds`` or ``fails`` at the samples (:class:`~pptnc_proof.evidence.Verdict`); given as
        ``"holds-loose"`` it is ``holds`` with :attr:`loose` set.
    margins : numpy.ndarray
        ``(T, n)`` margins, for the figures (not serialised).
    proof : str
        The step's verdict for *all* states from the proof checker (``pptnc prove``), e.g.
        ``"proved (lemma)"``, shown beside the sampled margin (from
        :func:`pptnc_proof.analysis.proof_check.proof_verdicts`); ``"not checked"`` until that verdict is
        supplied, ``"no step of the proof"`` for a check with no counterpart in the proof.
    loose : bool
        The step holds only because its constant is more than :data:`LOOSE_FACTOR` times what the
        data needs.
    key : str or None
        The key of the :class:`PointwiseCheck` behind the result (:data:`CHECKS`; it names the
        prover's obligations, :func:`proof_keys`); None for a check with no step of the proof
        behind it. Not serialised.
    """

    equation: str
    description: str
    method: str
    holds_fraction: float
    worst_margin: float
    worst_relative_margin: float
    worst_time: float
    worst_joint: int
    constant: float | None
    needed_constant: float | None
    tightness: float | None
    verdict: str
    margins: np.ndarray = field(repr=False, compare=False)
    proof: str = "not checked"
    loose: bool = False
    key: str | None = field(default=None, compare=False)

    def __post_init__(self):
        if self.verdict == "holds-loose":
            object.__setattr__(self, "loose", True)
        object.__setattr__(self, "verdict", step_verdict(self.verdict))

    @property
    def status(self):
        """The status in words: ``"holds"``, ``"holds-loose"`` (see :attr:`loose`) or ``"fails"``."""
        return "holds-loose" if self.loose and self.verdict == Verdict.HOLDS else str(self.verdict)

    @property
    def samples(self):
        """Number of (sample, joint) pairs the verdict rests on."""
        return int(np.size(self.margins))

    @property
    def holds(self):
        """True when the step holds at every sample (within round-off)."""
        return self.verdict != "fails"

    def as_dict(self):
        """The JSON fields of the step (no arrays).

        Returns
        -------
        dict
        """
        return {key: getattr(self, key) for key in (
            "equation", "description", "method", "holds_fraction", "worst_margin",
            "worst_relative_margin", "worst_time", "worst_joint", "constant",
            "needed_constant", "tightness", "verdict", "proof", "loose")} | {"samples": self.samples}


def _as2d(x, shape):
    """Broadcast a scalar, per-joint ``(n,)`` or ``(T, n)`` value to ``shape``."""
    return np.broadcast_to(np.asarray(x, dtype=float), shape)


def _verdict(holds_all, constant, needed):
    """``fails`` / ``holds-loose`` (constant > LOOSE_FACTOR × needed) / ``holds``."""
    if not holds_all:
        return "fails"
    if constant is not None and needed is not None and needed > 0 and constant > LOOSE_FACTOR * needed:
        return "holds-loose"
    return "holds"


def check_inequality(equation, description, method, t, lhs, variable, constant=0.0, key=None):
    """Check ``lhs ≤ variable + constant`` pointwise and summarise the margins.

    Parameters
    ----------
    equation, description, method : str
        Labels (method: ``identity``, ``lemma`` or ``sampled``).
    t : numpy.ndarray
        ``(T,)`` sample times.
    lhs, variable : array_like
        ``(T, n)`` left side and the state-dependent part of the right side.
    constant : float or array_like, optional
        The additive constant (scalar or per joint ``(n,)``); 0 for none.
    key : str, optional
        :attr:`StepResult.key`.

    Returns
    -------
    StepResult
    """
    lhs = np.asarray(lhs, dtype=float)
    shape = lhs.shape
    variable = _as2d(variable, shape)
    const = _as2d(constant, shape)
    margin = variable + const - lhs
    scale = np.maximum(np.maximum(np.abs(lhs), np.abs(variable)), np.abs(const))
    ok = margin >= -(RTOL * scale + ATOL)
    rel = margin / np.maximum(np.maximum(np.abs(lhs), np.abs(variable + const)), 1e-300)
    worst = np.unravel_index(int(np.argmin(margin)), shape)
    has_constant = bool(np.any(np.asarray(constant) != 0))
    needed = float(np.max(lhs - variable)) if has_constant else None
    const_max = float(np.max(np.asarray(constant, dtype=float))) if has_constant else None
    tight = const_max / needed if has_constant and needed > 0 else None
    return StepResult(
        equation=equation, description=description, method=method,
        holds_fraction=float(np.mean(ok)), worst_margin=float(margin[worst]),
        worst_relative_margin=float(np.min(rel)), worst_time=float(np.asarray(t)[worst[0]]),
        worst_joint=int(worst[1]), constant=const_max, needed_constant=needed,
        tightness=tight, verdict=_verdict(bool(np.all(ok)), const_max, needed),
        margins=margin, key=key)


def check_identity(equation, description, t, lhs, rhs, scale):
    """Check ``lhs = rhs`` pointwise up to round-off relative to ``scale``.

    The margin is ``−|lhs − rhs|``; a sample passes when
    ``|lhs − rhs| ≤ RTOL_ID · scale + ATOL`` with ``RTOL_ID = 1e-7`` (the terms
    summed are up to 1e7 times larger than their sum in saturated runs).

    Parameters
    ----------
    equation, description : str
        Labels.
    t : numpy.ndarray
        ``(T,)`` sample times.
    lhs, rhs, scale : array_like
        ``(T, n)``; ``scale`` is the magnitude of the largest summed term.

    Returns
    -------
    StepResult
    """
    lhs = np.asarray(lhs, dtype=float)
    diff = np.abs(lhs - np.asarray(rhs, dtype=float))
    ok = diff <= 1e-7 * np.asarray(scale, dtype=float) + ATOL
    worst = np.unravel_index(int(np.argmax(diff)), lhs.shape)
    rel = diff / np.maximum(np.asarray(scale, dtype=float), 1e-300)
    return StepResult(
        equation=equation, description=description, method="identity",
        holds_fraction=float(np.mean(ok)), worst_margin=float(-diff[worst]),
        worst_relative_margin=float(-np.max(rel)), worst_time=float(np.asarray(t)[worst[0]]),
        worst_joint=int(worst[1]), constant=None, needed_constant=None, tightness=None,
        verdict="holds" if bool(np.all(ok)) else "fails", margins=-diff)




# ---------------------------------------------------------------- the prover's steps, evaluated on data

#: The audited inequalities, in the audit's order: ``(key, equation, method, step ids, factor, lhs data)``.
#: ``step ids`` are the prover's (:func:`~pptnc_proof.theory.proof.steps.proof_steps`,
#: :func:`~pptnc_proof.theory.proof.steps.conclusion_steps`); several ids are a chain ``L1 ≤ R1``,
#: ``L2 ≤ R2``, … whose right sides telescope: checked as ``L1 ≤ ΣR − Σ_{k>1} L_k``. ``factor`` is
#: ``(id, sign)``: the chain is divided by ``sign`` times that step's lemma multiplier (the parameter factor
#: the lemma was scaled by; −1 swaps the sides), None for none. ``lhs data`` names the recorded value that
#: stands for the left side (the V̇ the audit computes from the run), None to evaluate the step's own.
#: ``equation`` is the label shown; ``key`` is unique (the step's :attr:`Step.audit`).
CHECKS = (
    ("(43)", "(43)", "lemma", ("43",), None, None),
    ("(44)", "(44)", "lemma", ("44",), None, None),
    ("(45)", "(45)", "sampled", ("45",), None, None),
    ("(47)", "(47)", "sampled", ("47d",), None, None),
    ("(47) saturation gap", "(47)", "lemma", ("47s",), None, None),
    ("(49)", "(49)", "identity", ("49",), ("49", 1), None),
    ("(52)-(57) AM-GM", "(52)-(57)", "lemma", ("53-56",), ("53-56", 1), None),
    ("(52)-(57) Lemma 5", "(52)-(57)", "lemma", ("57",), ("53-56", 1), None),
    ("(52)-(57)", "(52)-(57)", "lemma", ("52", "53-56", "57"), ("53-56", 1), None),
    ("(58)", "(58)", "lemma", ("58",), ("58", -1), None),
    ("(60)", "(60)", "lemma", ("60",), ("60", -1), None),
    ("(61)", "(61)", "lemma", ("61",), ("61", -1), None),
    ("(62) proof model", "(62) proof model", "sampled", ("62",), None, "Vdot_model"),
    ("(62)", "(62)", "sampled", ("62.actual",), None, "Vdot"),
)

#: Names of the recorded (or audit-computed) values that replace parts of the prover's expressions: the
#: law's ξ1, ξ̄1 (26)–(27), commanded τ (36), ξ̄2 (37) and σ̂ = σ − σ̃ as the controller recorded them,
#: F = W*ᵀΨ + Δ (29) as rebuilt along the run, and the two V̇ of (62).
RECORDED = ("tau", "xi1", "xi1_bar", "xi2_bar", "sigma_hat", "F", "Vdot", "Vdot_model")

#: Data names that vary along a run (the rest are parameters: gains, σ, δ, d̄, Δ̄, α, β, Λ).
_STATE = frozenset({"e1", "s2", "sigma_tilde", "eta", "psi2", "w", "Delta", "d", "varsigma", "x2", "dy_d", "f",
                    "ddy_d", "b"}) | frozenset(RECORDED)


@dataclass(frozen=True, eq=False)
class PointwiseCheck:
    """One inequality of the proof — the prover's step(s) — as a check on recorded samples.

    Attributes
    ----------
    key, equation, method : str
        See :data:`CHECKS`.
    steps : tuple of pptnc_proof.theory.proof.steps.Step
        The prover's steps the check is built from (the objects themselves).
    factor : sympy.Expr
        The parameter factor divided out (negative: the sides were swapped).
    lhs, variable, constant : sympy.Expr
        ``lhs ≤ variable + constant`` in data names (:attr:`arguments`).
    arguments : tuple of str
        The data names the three parts need, in the order of their lambdified functions.
    description : str
        The step's title and the inequality in plain text.
    """

    key: str
    equation: str
    method: str
    steps: tuple
    factor: object
    lhs: object
    variable: object
    constant: object
    arguments: tuple
    description: str
    functions: tuple = field(repr=False)

    @property
    def conclusion(self):
        """True for the conclusion (62) (the prover's chain), False for a step of the proof."""
        return self.steps[0].method == "chain"

    def values(self, data):
        """``(lhs, variable, constant)`` evaluated on ``data``.

        Parameters
        ----------
        data : mapping of str to array_like
            Every name of :attr:`arguments`: ``(T, n)`` recorded values, per-joint ``(n,)`` or scalar parameters.

        Returns
        -------
        tuple
            Arrays (or scalars) broadcastable to ``(T, n)``.
        """
        missing = [name for name in self.arguments if name not in data]
        if missing:
            raise KeyError(f"check {self.key}: no data for {', '.join(missing)}")
        args = [np.asarray(data[name], dtype=float) for name in self.arguments]
        return tuple(f(*args) for f in self.functions)

    def check(self, t, data):
        """The check on recorded samples.

        Parameters
        ----------
        t : numpy.ndarray
            ``(T,)`` times.
        data : mapping of str to array_like
            See :meth:`values`.

        Returns
        -------
        StepResult
        """
        lhs, variable, constant = self.values(data)
        return check_inequality(self.equation, self.description, self.method, t, lhs, variable, constant,
                                key=self.key)


def _symbols(model):
    """The recorded-value symbols, the substitutions that bring them in, and a symbol → data-name map."""
    import sympy as sp

    S, L = model.sym, model.law
    made = {name: sp.Symbol(name, real=True) for name in ("xi1", "xi1_bar", "xi2_bar", "Vdot", "Vdot_model")}
    bindings = (  # outermost first: τ contains ξ̄2 and σ̂, ξ1 contains ξ̄1
        (model.tau, S.tau),  # (36)
        (L.xi1(S.e1), made["xi1"]),  # (26)
        (L.xi1_bar(S.e1), made["xi1_bar"]),  # (27)
        (L.xi2_bar(S.s2, model.sigma_hat, S.psi2, S.eta), made["xi2_bar"]),  # (37)
        (model.sigma_hat, S.sigma_hat),  # σ̂ = σ − σ̃
        (S.w + S.Delta, S.F),  # (29)
    )
    names = {symbol: name for name, symbol in S.by_name().items()}
    names.update({symbol: name for name, symbol in made.items()})
    C = model.constants
    names.update({C.alpha: "alpha", C.beta: "beta", C.Lambda1: "Lambda1", C.Lambda2: "Lambda2"})
    return bindings, made, names


def _bind(expr, bindings):
    """``expr`` with the recorded values substituted, checked to be the same expression."""
    import sympy as sp

    from pptnc_proof.errors import PPTNCError

    out = expr
    for old, new in bindings:
        atoms = old.atoms(sp.Symbol, sp.Function)
        if atoms <= out.atoms(sp.Symbol, sp.Function):  # else it cannot occur (and subs is slow)
            out = out.subs(old, new)
    back = out
    for old, new in reversed(bindings):
        back = back.xreplace({new: old})
    if back != expr and sp.expand(back - expr) != 0:
        raise PPTNCError(f"substituting the recorded values changed the expression {expr}")
    return out


def _split(expr, names):
    """``(state part, constant part)`` of an expression: its terms with and without a state variable."""
    import sympy as sp

    state, constant = sp.Integer(0), sp.Integer(0)
    for term in sp.Add.make_args(sp.expand_mul(expr)):
        if any(names.get(x) in _STATE for x in term.free_symbols):
            state += term
        else:
            constant += term
    return state, constant


def _build(spec, by_id, bindings, made, names):
    """One :class:`PointwiseCheck` from its :data:`CHECKS` row."""
    import sympy as sp

    from pptnc_proof.theory.proof.symbolic import plain

    key, equation, method, ids, scale, lhs_data = spec
    chain = tuple(by_id[i] for i in ids)
    first = made[lhs_data] if lhs_data else _bind(chain[0].lhs, bindings)
    left = first
    right = sp.Add(*[_bind(st.rhs, bindings) for st in chain]) - sp.Add(*[_bind(st.lhs, bindings) for st in chain[1:]])
    factor = sp.Integer(1) if scale is None else scale[1] * by_id[scale[0]].lemma.multiplier
    left, right = left / factor, right / factor
    if scale is not None and scale[1] < 0:
        left, right = right, left
    lhs, lhs_constant = _split(left, names)
    variable, rhs_constant = _split(right, names)
    constant = sp.expand(rhs_constant - lhs_constant)
    plain_names = {x: sp.Symbol(names[x]) for part in (lhs, variable, constant) for x in part.free_symbols}
    parts = tuple(part.xreplace(plain_names) for part in (lhs, variable, constant))
    arguments = tuple(sorted({str(x) for part in parts for x in part.free_symbols}))
    symbols = [sp.Symbol(name) for name in arguments]
    functions = tuple(sp.lambdify(symbols, part, modules="numpy") for part in parts)
    title = chain[0].title if len(chain) == 1 else "the chain " + ", ".join(st.equation for st in chain) + " combined"
    scaled = "" if scale is None else f", divided by {plain(factor)}"
    text = f"{title}{scaled}: {sp.sstr(parts[0])} <= {sp.sstr(parts[1] + parts[2])}"
    return PointwiseCheck(key=key, equation=equation, method=method, steps=chain, factor=factor, lhs=parts[0],
                          variable=parts[1], constant=parts[2], arguments=arguments, description=text,
                          functions=functions)


def audit_model(eta_drive="g", nonsingular=False):
    """The prover's model of the loop with α, β, Λ1, Λ2 as symbols (the audit supplies their numbers).

    Parameters
    ----------
    eta_drive : {"g", "sat"}, optional
    nonsingular : bool, optional

    Returns
    -------
    pptnc_proof.theory.proof.model.ClosedLoopModel
    """
    import sympy as sp

    from pptnc_proof.theory.proof.model import ClosedLoopModel, ProofConstants

    constants = ProofConstants(*(sp.Symbol(name, positive=True) for name in ("alpha", "beta", "Lambda1", "Lambda2")),
                               source="the audit's numbers")
    return ClosedLoopModel(constants=constants, eta_drive=eta_drive, nonsingular=nonsingular)


@lru_cache(maxsize=None)
def pointwise_checks(eta_drive="g", nonsingular=False, model=None):
    """Every audited inequality, built from the prover's steps for this variant of the law (once per process).

    Parameters
    ----------
    eta_drive : {"g", "sat"}, optional
        The drive of (34); the saturation-gap step (47) exists only for ``"g"``.
    nonsingular : bool, optional
        The nonsingular variant of (26) (``s0 > 0``).
    model : pptnc_proof.theory.proof.model.ClosedLoopModel, optional
        The model the steps are built from (default :func:`audit_model`); a mutant law or constants go here.

    Returns
    -------
    tuple of PointwiseCheck
        In :data:`CHECKS` order, those whose steps the model has.
    """
    from pptnc_proof.theory.proof.steps import conclusion_steps, proof_steps

    model = model or audit_model(eta_drive, nonsingular)
    by_id = {st.id: st for st in proof_steps(model) + conclusion_steps(model)}
    bindings, made, names = _symbols(model)
    return tuple(_build(spec, by_id, bindings, made, names) for spec in CHECKS if all(i in by_id for i in spec[3]))


def proof_keys():
    """The prover's obligations behind each check key (``"step." + id`` of its steps).

    Returns
    -------
    dict of str to tuple of str
    """
    return {key: tuple(f"step.{i}" for i in ids) for key, _, _, ids, _, _ in CHECKS}


#: The audit's step labels and the prover obligations behind each (all must be proved): the checks'
#: steps (:func:`proof_keys`) and the decomposition of V̇ (the prover's derivative identity).
AUDIT_KEYS = {**proof_keys(), "(38)-(62) decomposition": ("derivative",)}
