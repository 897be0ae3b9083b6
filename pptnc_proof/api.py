"""The flat public API (``import pptnc_proof as pp``), after python-control's: plain functions, documented returns.

::

    import pptnc_proof as pp
    scenario = pp.load_scenario("paper-2dof-tuned")      # a validated file (name or path)
    k = pp.theorem_constants(scenario)                   # Theorem 1's constants: γ, γ_required, ...
    report = pp.check(scenario)                          # the checker's verdict ladder
    record = pp.simulate(scenario, duration=5.0)         # a SimulationRecord, (T, B, n) signals
    proof = pp.prove(scenario)                           # the proof of Theorem 1, step by step

One function per command: :func:`check`, :func:`simulate`, :func:`audit`,
:func:`prove`, :func:`fidelity`, :func:`compare`, :func:`tune`,
:func:`sweep`, :func:`report`, plus the loaders :func:`load_scenario` (read
and validate a file) and :func:`resolve_scenario` (resolve its plant: arm,
events, torque limits, reference). Every function accepts a scenario name
(``"paper-2dof"``), a path to a TOML file, a
:class:`~pptnc_proof.input.params.Scenario` or a
:class:`~pptnc_proof.dynamics.plant.ResolvedScenario`; its options are
written out in its signature, and an unknown keyword is an
:class:`~pptnc_proof.errors.InputError` naming the nearest valid one (never
a bare ``TypeError``). Errors are the exceptions of :mod:`pptnc_proof.errors`
(``InputError``, ``ConditionViolation``, ``DivergenceError``).

What each result establishes differs, and each says so in the words of
:mod:`pptnc_proof.evidence`: Theorem 1's constants are computed from their
formulas (floating point); ``prove`` proves or refutes each step for every
state (a solver give-up is ``unknown``); ``check`` tests the theorem's
hypotheses and sampled practical conditions; ``simulate``, ``audit``,
``fidelity``, ``compare``, ``tune`` and ``sweep`` are simulation evidence
about one named system — never a proof.
"""

import difflib
import functools
import inspect

from pptnc_proof.errors import InputError

__all__ = ["load_scenario", "resolve_scenario", "theorem_constants", "check", "simulate", "audit", "prove",
           "fidelity", "compare", "tune", "sweep", "report", "scenario_bounds", "certified_constants",
           "theorem_formulas", "metrics", "end_effector_errors", "suggest", "error_figure", "end_effector_figure",
           "simulation_figures", "audit_figures"]


def _public(func):
    """Make an unknown or misspelt keyword an InputError naming the nearest valid one (not a TypeError)."""
    signature = inspect.signature(func)
    names = [p.name for p in signature.parameters.values() if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        unknown = [key for key in kwargs if key not in names]
        if unknown:
            key = unknown[0]
            close = difflib.get_close_matches(key, names, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f"; valid: {', '.join(names)}"
            raise InputError(f"{func.__name__}() has no option {key!r}{hint}", code="unknown-option")
        try:
            signature.bind(*args, **kwargs)
        except TypeError as error:
            raise InputError(f"{func.__name__}(): {error}", code="bad-arguments") from None
        return func(*args, **kwargs)

    return wrapper


def _scenario(scenario):
    """A :class:`~pptnc_proof.input.params.Scenario` from a name, a path, a Scenario or a ResolvedScenario."""
    from pptnc_proof.dynamics.plant import ResolvedScenario
    from pptnc_proof.input.params import Scenario

    if isinstance(scenario, ResolvedScenario):
        return scenario.scenario
    if isinstance(scenario, Scenario):
        return scenario
    return load_scenario(scenario)


def _overridden(scenario, **simulation):
    """The scenario with the ``[simulation]`` fields that are not None replaced (validated once, in input/)."""
    scenario = _scenario(scenario)
    changes = {key: value for key, value in simulation.items() if value is not None}
    return scenario.with_simulation(**changes) if changes else scenario


@_public
def load_scenario(name_or_path):
    """Load and validate a scenario: a bundled name (``pptnc scenarios``) or a path to a TOML file.

    Parameters
    ----------
    name_or_path : str or pathlib.Path

    Returns
    -------
    pptnc_proof.input.params.Scenario
        The validated file (frozen dataclasses).

    Raises
    ------
    pptnc_proof.errors.InputError
        Unknown name, unreadable or invalid file.

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> scenario = pp.load_scenario("paper-2dof-tuned")
    >>> scenario.name, scenario.controller.Tc
    ('paper-2dof-tuned', 4.0)
    """
    from pptnc_proof.input.scenarios import load_scenario as load

    return load(name_or_path)


@_public
def resolve_scenario(scenario):
    """Resolve a scenario's plant once: its arm, events, torque limits, ``s = γ/T_c``, reference and start.

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario

    Returns
    -------
    pptnc_proof.dynamics.plant.ResolvedScenario

    Raises
    ------
    pptnc_proof.errors.InputError
        No ``[arm]``, or an arm the builder rejects.

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> resolved = pp.resolve_scenario("paper-2dof-tuned")
    >>> resolved.scenario.n_joints
    2
    """
    from pptnc_proof.dynamics.plant import ResolvedScenario, resolve

    return scenario if isinstance(scenario, ResolvedScenario) else resolve(_scenario(scenario))


@_public
def theorem_constants(scenario, *, tau_max=None, d_bar=None, sigma=None, delta=None, a=None):
    """Theorem 1's constants (α, β, γ (28), γ_required, the guaranteed time, Δ̄, Λ1, Λ2, the residual set).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario, ResolvedScenario or ControllerParams
        With a scenario its ``[arm]`` limits and ``[bounds]`` are used; with
        bare controller parameters only what the options give.
    tau_max, d_bar, sigma, delta, a : float or sequence of float, optional
        Override the scenario's torque limit, disturbance bound, network
        bounds σ and δ, and the bound ``a``.

    Returns
    -------
    pptnc_proof.theory.theorem.TheoremConstants
        Computed from the formulas in floating point; ``Lambda2`` and the
        residual bound are None unless σ and δ are known.

    Raises
    ------
    pptnc_proof.errors.ConditionViolation
        A hypothesis needed for γ fails.

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> k = pp.theorem_constants("paper-2dof-tuned")
    >>> round(k.gamma, 3), k.guaranteed_settling_time < 4.0
    (175.303, True)
    """
    from pptnc_proof.input.params import ControllerParams
    from pptnc_proof.theory.theorem import theorem_constants as constants

    bounds = {key: value for key, value in dict(tau_max=tau_max, d_bar=d_bar, sigma=sigma, delta=delta,
                                                a=a).items() if value is not None}
    if isinstance(scenario, ControllerParams):
        return constants(scenario, **bounds)
    from pptnc_proof.dynamics.plant import scenario_bounds

    file = _scenario(scenario)
    return constants(file.controller, **{**scenario_bounds(file), **bounds})


@_public
def check(scenario, *, arm=None, tol=0.01, samples=1000, seed=0, simulate=True, budget=None, strict=False,
          replay=False):
    """Check Theorem 1's hypotheses and the practical conditions of a scenario (``pptnc check``).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
    arm : pptnc_proof.dynamics.arms.base.Arm, optional
        Check against this arm instead of the scenario's.
    tol : float, optional
        Settling tolerance on ``|e1|`` (rad): the chattering floor and the empirical level's criterion.
    samples : int, optional
        Sampled poses of the practical and coverage checks.
    seed : int, optional
    simulate : bool, optional
        Run the empirical level (False: it is reported not simulated).
    budget : pptnc_proof.analysis.checker.empirical.Budget, optional
        The falsification budget of the empirical level (default: the checker's).
    strict : bool, optional
        ``not covered`` fails the report.
    replay : bool, optional
        Re-run each counterexample found.

    Returns
    -------
    pptnc_proof.analysis.checker.CheckReport
        The verdict ladder (hypotheses, coverage, practical, empirical), each
        level with its verdict; ``passed`` only when every level that ran
        holds — and an empirical pass is "not-falsified", never a proof.

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> report = pp.check("paper-2dof-tuned", simulate=False)
    >>> report.passed, str(report.level("practical").verdict), report.level("empirical").verdict
    (True, 'holds', None)
    """
    from pptnc_proof.analysis.checker import check as run

    extra = {} if budget is None else {"budget": budget}
    return run(_scenario(scenario), arm=arm, tol=tol, samples=samples, seed=seed, simulate=simulate,
               strict=strict, replay=replay, **extra)


@_public
def simulate(scenario, controller=None, batch_initial=None, *, keep=None, progress=None, dt=None, duration=None,
             mode=None, substeps=None, dq_max=None, eta_update=None, sigma_update=None):
    """Simulate a scenario (``pptnc simulate`` without the files).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
    controller : object, optional
        A controller of the protocol of :mod:`pptnc_proof.dynamics.protocol`;
        default the scenario's PPTNC law.
    batch_initial : tuple of array_like, optional
        ``(q0, dq0)`` of shape ``(B, n)``: B trajectories at once.
    keep : iterable of str, optional
        Signals to record (default all).
    progress : callable, optional
        ``progress(k, N)``.
    dt, duration, mode, substeps, dq_max, eta_update, sigma_update : optional
        ``[simulation]`` overrides (validated like the file's own values).

    Returns
    -------
    pptnc_proof.dynamics.record.SimulationRecord
        Signals ``(T, B, n)`` at every control step: one run of one named
        system (``record.system``; simulation evidence).

    Raises
    ------
    pptnc_proof.errors.DivergenceError
        The run diverged (``.partial`` holds the record so far).

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> record = pp.simulate("paper-2dof-tuned", duration=0.1)
    >>> record.system
    'the 5 ms implementation, scheme implicit'
    """
    from pptnc_proof.dynamics.plant import ResolvedScenario
    from pptnc_proof.dynamics.simulate import simulate as run

    overrides = dict(dt=dt, duration=duration, mode=mode, substeps=substeps, dq_max=dq_max, eta_update=eta_update,
                     sigma_update=sigma_update)
    if any(value is not None for value in overrides.values()) or not isinstance(scenario, ResolvedScenario):
        scenario = _overridden(scenario, **overrides)
    return run(scenario, controller=controller, batch_initial=batch_initial, progress=progress, keep=keep)


@_public
def audit(scenario, samples=200, seed=0, *, tol=0.01, max_fit_samples=1000, sigma_grid=None, subset_sizes=(),
          progress=None, settling_claims=True, proof=False):
    """Audit the proof of Theorem 1 on simulated trajectories (``pptnc audit``).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
    samples : int, optional
        Monte Carlo initial states.
    seed : int, optional
    tol : float, optional
        Settling tolerance (rad).
    max_fit_samples : int, optional
        Samples of each network fit.
    sigma_grid : array_like, optional
        The σ grid of the σ–δ trade-off.
    subset_sizes : sequence of int, optional
        Fit-subset sizes of the stability study.
    progress : callable, optional
    settling_claims : bool, optional
        Add the settling claims over the runs to the verdict.
    proof : bool, optional
        Fill each step's verdict for all states from the prover.

    Returns
    -------
    pptnc_proof.analysis.audit.AuditResult
        Each proof step evaluated at the recorded samples (sampled evidence:
        "holds" means not falsified on these runs, never "proved").

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> result = pp.audit("paper-2dof-tuned", samples=0, max_fit_samples=200)
    >>> str(result.step_results[0].verdict), result.system
    ('holds', 'the 5 ms implementation, scheme implicit')
    """
    from pptnc_proof.analysis.audit import audit as run

    return run(_scenario(scenario), samples=samples, seed=seed, tol=tol, max_fit_samples=max_fit_samples,
               sigma_grid=sigma_grid, subset_sizes=subset_sizes, progress=progress, settling_claims=settling_claims,
               proof=proof)


@_public
def prove(scenario=None, *, general=False, eta_drive="g", timeout=10.0, cross_check=False, progress=None,
          theorem="1"):
    """Prove or refute Theorem 1's proof step by step, for every state (``pptnc prove``).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario, optional
        The scenario whose numbers are used (omit with ``general=True``).
    general : bool, optional
        Prove for every parameter satisfying Theorem 1's hypotheses.
    eta_drive : {"g", "sat"}, optional
        With ``general``: the drive of (34).
    timeout : float, optional
        Seconds allowed to each solver query (> 0).
    cross_check : bool, optional
        Re-check every solver verdict with cvc5.
    progress : callable, optional
        ``progress(obligation)`` after each obligation.
    theorem : {"1", "1'"}, optional
        The paper's Theorem 1, or Theorem 1′ (input gain b ≥ b_lo > 0 and ``|η| ≤ η̄``).

    Returns
    -------
    pptnc_proof.analysis.proof_check.ScenarioProof
        Every obligation with its method and verdict (``proved``, ``refuted``
        with a replayed counterexample, ``unknown`` when the solver gave up —
        never counted as proved — or ``assumed``); ``exit_code`` 0 only when
        every obligation is proved or assumed.

    Raises
    ------
    pptnc_proof.errors.InputError
        Neither or both of a scenario and ``general``; a bad timeout or drive.

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> proof = pp.prove("paper-2dof-tuned", timeout=2.0)
    >>> proof.counts()                 # the refuted ones are the gaps of the actual loop (b != 1, e1*eta)
    {'proved': 28, 'refuted': 8, 'unknown': 0, 'assumed': 3}
    >>> proof.exit_code
    1
    """
    import math

    from pptnc_proof.analysis.proof_check import prove_general, prove_scenario
    from pptnc_proof.theory.proof import Options

    if general == (scenario is not None):
        raise InputError("give a scenario or general=True (not both)", code="bad-arguments")
    if not (isinstance(timeout, (int, float)) and math.isfinite(timeout) and timeout > 0):
        raise InputError(f"timeout must be a finite number of seconds > 0, got {timeout!r}", code="out-of-range")
    if eta_drive not in ("g", "sat"):
        raise InputError(f"eta_drive must be 'g' or 'sat', got {eta_drive!r}", code="out-of-range")
    theorem = {"1p": "1'", "1′": "1'"}.get(theorem, theorem)
    if theorem not in ("1", "1'"):
        raise InputError(f"theorem must be '1' or \"1'\", got {theorem!r}", code="out-of-range")
    options = Options(timeout=timeout, cross_check=cross_check)
    if general:
        return prove_general(eta_drive=eta_drive, options=options, progress=progress, theorem=theorem)
    return prove_scenario(_scenario(scenario), options=options, progress=progress, theorem=theorem)


@_public
def fidelity(scenario, *, samples=20, seed=0, tol=0.01, schemes=None, periods=(0.005, 0.002, 0.001, 0.0005),
             duration=None, h_min=None, max_seconds=600.0, progress=None):
    """Compare the digital implementations with the law's converged reference (``pptnc fidelity``).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
    samples : int, optional
        Draws from the ``[initial]`` box besides the nominal start.
    seed : int, optional
    tol : float, optional
        Settling tolerance on ``|e1|`` (rad).
    schemes : sequence of str, optional
        Digital schemes of η (and σ̂) to compare (default every scheme).
    periods : sequence of float, optional
        Control periods (s) of the period study (empty: none).
    duration : float, optional
        Simulated time (s, at least T_c).
    h_min : float, optional
        Smallest RK4 step of the reference (s).
    max_seconds : float or None, optional
        Wall-time budget of the reference (s; default 600, as ``pptnc fidelity --max-seconds``); starts
        not converged within it are reported so; None lifts it.
    progress : callable, optional

    Returns
    -------
    pptnc_proof.analysis.fidelity.FidelityStudy
        The reference (the law, converged at h, checked against h/2) and each
        scheme's agreement with it, start by start (simulation evidence).

    Examples
    --------
    >>> import pptnc_proof as pp

    The law's reference is integrated until two successive RK4 steps agree;
    stopped early (``h_min``), it says so, and no scheme can be said to agree
    with it (a scheme agrees only with a converged reference):

    >>> study = pp.fidelity("paper-2dof-tuned", samples=0, duration=4.2, periods=(), schemes=("implicit",),
    ...                     h_min=0.000625)
    >>> study.reference.system
    'the law (continuous, IMEX at h = 0.000625 s; 1 of 1 starts not converged against 0.00125 s)'
    >>> [int(study.agrees(run).sum()) for run in study.schemes]
    [0]

    Without ``h_min`` the reference of this scenario converges at h = 0.00015625 s (checked against
    0.0003125 s), and the implicit scheme at 5 ms agrees with it.
    """
    from pptnc_proof.analysis.fidelity import fidelity_study
    from pptnc_proof.input.params import UPDATE_SCHEMES

    names = tuple(schemes) if schemes is not None else None
    if names is not None:
        unknown = [name for name in names if name not in UPDATE_SCHEMES]
        if unknown or not names:
            raise InputError(f"schemes: {', '.join(unknown) or 'nothing'} given; choose from "
                             f"{', '.join(UPDATE_SCHEMES)}", code="out-of-range")
    return fidelity_study(_overridden(scenario, duration=duration), samples=samples, seed=seed, tol=tol,
                          schemes=names, periods=tuple(periods), h_min=h_min, max_seconds=max_seconds,
                          progress=progress)


@_public
def compare(scenario, controllers=None, *, tol=0.01, dt=None, duration=None, mode=None, eta_update=None,
            sigma_update=None, progress=None):
    """Run PPTNC and the comparator controllers on one scenario (``pptnc compare`` without the files).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
    controllers : str or sequence of str, optional
        Controller names (``"sopsmc,dafc"`` or a list; default all).
    tol : float, optional
        Settling tolerance (rad).
    dt, duration, mode, eta_update, sigma_update : optional
        ``[simulation]`` overrides.
    progress : callable, optional

    Returns
    -------
    pptnc_proof.analysis.compare.Comparison
        One run per controller on the same plant and reference (simulation evidence), with the guarantee each
        controller's paper claims.

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> comparison = pp.compare("paper-2dof-tuned", "sfsmc", duration=0.5)
    >>> [run.name for run in comparison.runs]
    ['pptnc', 'sfsmc']
    """
    from pptnc_proof.analysis.compare import resolve_controller_names, run_comparison

    text = controllers if controllers is None or isinstance(controllers, str) else ",".join(controllers)
    names = resolve_controller_names(text)
    file = _overridden(scenario, dt=dt, duration=duration, mode=mode, eta_update=eta_update,
                       sigma_update=sigma_update)
    return run_comparison(file, names, tol=tol, progress=progress)


@_public
def tune(scenario, target, *, free=None, keep=None, per_joint=False, dt=None, eta_update=None, sigma_update=None,
         budget=200, rounds=1, seed=0, starts=8, popsize=None, tol=0.01, saturation_weight=1.0, name=None,
         out=None, progress=None):
    """Search controller gains for a target and check the design found (``pptnc tune``, in process).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
    target : str
        ``"max-error-after-Tc=0.1deg"`` (see :func:`pptnc_proof.analysis.tune.parse_target`).
    free, keep : sequence of str, optional
        Controller parameters searched; Theorem constants held fixed.
    per_joint : bool, optional
        One variable per joint for each free gain.
    dt, eta_update, sigma_update : optional
        The implementation tuned for (control period, digital scheme).
    budget, rounds, seed, starts, popsize : optional
        Candidates simulated per round, search rounds, seed, Sobol starts, CMA-ES population.
    tol : float, optional
        The checker's tolerance (rad).
    saturation_weight : float, optional
        Weight of the saturated fraction in the objective.
    name : str, optional
        Scenario name of the tuned file.
    out : str or pathlib.Path, optional
        Directory of the resumable search store (default none: nothing written).
    progress : callable, optional

    Returns
    -------
    pptnc_proof.analysis.tune.TuneResult
        ``ok`` when a design meets the target and passes the checker — the
        empirical level of that check is "not-falsified", never a proof.

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> result = pp.tune("paper-2dof-tuned", "max-error-after-Tc=0.1deg", budget=4, popsize=4, starts=1)
    >>> result.ok, result.result.target_met
    (True, True)
    """
    from pptnc_proof.analysis.tune.driver import prepare, tune as run
    from pptnc_proof.analysis.tune.space import FREE_PARAMETERS, KEEP_CONSTANTS, parse_names
    from pptnc_proof.analysis.tune.target import parse_target

    join = lambda v: v if v is None or isinstance(v, str) else ",".join(v)  # noqa: E731
    file = _overridden(scenario, eta_update=eta_update, sigma_update=sigma_update)
    setup = prepare(file, parse_target(target),
                    free=None if free is None else parse_names(join(free), FREE_PARAMETERS, "free"),
                    keep=None if keep is None else parse_names(join(keep), KEEP_CONSTANTS, "keep"),
                    per_joint=per_joint, dt=dt,
                    budget=budget, seed=seed, starts=starts, popsize=popsize, tol=tol,
                    saturation_weight=saturation_weight, name=name)
    store = None
    if out is not None:
        from pptnc_proof.analysis.sweep.store import FragmentStore

        store = FragmentStore(out)
    return run(setup, store=store, on_progress=progress, rounds=rounds)


@_public
def sweep(scenario, grid, *, samples=8, seed=0, batch_size=64, tol=0.01, include_invalid=False, audit=True,
          duration=None, out=None, scheduler=None, workers=2, progress=None):
    """Run the checker and simulations over a parameter grid on Dask (``pptnc sweep`` without the plots).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
    grid : str or sequence of str
        ``NAME=SPEC`` entries: a list ``a,b,c``, a range ``lo:hi:n``, ...
    samples, seed, batch_size : optional
        Initial states per point, root seed, states per task.
    tol : float, optional
        Settling tolerance (rad).
    include_invalid : bool, optional
        Also simulate points whose hypotheses fail.
    audit : bool, optional
        One audit task per simulated point.
    duration : float, optional
        ``[simulation] duration`` override (s).
    out : str or pathlib.Path, optional
        Directory of the resumable task store (default ``pptnc-runs/sweep/<scenario>``).
    scheduler : str, optional
        Address of a running Dask scheduler (default a LocalCluster of ``workers``).
    workers : int, optional
    progress : callable, optional

    Returns
    -------
    tuple of (CampaignOutcome, tuple of dict)
        The task counts and the tables ``(points, samples)`` (column name to
        array) of :func:`pptnc_proof.analysis.sweep.campaign.gather_tables`.

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> outcome, (points, samples) = pp.sweep("paper-2dof-tuned", ["Tc=4", "rho=0.5,0.7"], samples=1,
    ...                                       batch_size=1, duration=0.5, audit=False, workers=1)
    >>> outcome.total, [str(status) for status in points["status"]]
    (1, ['simulated', 'not simulated (hypotheses violated)'])
    """
    from pptnc_proof.analysis.sweep.campaign import (CampaignSpec, check_scheduler_address, gather_tables,
                                                     local_client, plan_campaign, run_campaign)
    from pptnc_proof.analysis.sweep.grid import parse_grid
    from pptnc_proof.analysis.sweep.store import FragmentStore
    from pptnc_proof.output import output_dir, safe_stem

    if scheduler:
        check_scheduler_address(scheduler)
    file = _overridden(scenario, duration=duration)
    spec = CampaignSpec(scenario=file, axes=parse_grid([grid] if isinstance(grid, str) else list(grid)),
                        samples=samples, seed=seed, batch_size=batch_size, tol=tol, include_invalid=include_invalid,
                        audit=audit)
    plan = plan_campaign(spec)
    store = FragmentStore(output_dir(out, "sweep", safe_stem(file.name)))
    with store.lock(), local_client(scheduler, workers) as client:
        outcome = run_campaign(plan, client, store, progress)
    return outcome, gather_tables(plan, store)


@_public
def report(scenario, *, out=None, samples=50, seed=0, pdf=True, timeout=300.0, progress=None):
    """Build the LaTeX/PDF report of a scenario (``pptnc report``).

    Parameters
    ----------
    scenario : str or pathlib.Path
        A bundled name or a path to a TOML file.
    out : str or pathlib.Path, optional
        Output directory (default ``pptnc-runs/report/<scenario>``).
    samples : int, optional
        Monte Carlo initial states of each audit (0: none).
    seed : int, optional
    pdf : bool, optional
        Run latexmk (False: the .tex and the figures only).
    timeout : float, optional
        Seconds allowed for latexmk.
    progress : callable, optional

    Returns
    -------
    pptnc_proof.presentation.report.ReportResult

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> result = pp.report("paper-2dof", samples=0, pdf=False)
    >>> result.tex.name, result.pdf
    ('paper-2dof.tex', None)
    """
    from pptnc_proof.presentation.report import build_report

    return build_report(scenario, out_dir=out, samples=samples, seed=seed, pdf=pdf, timeout=timeout,
                        progress=progress)


@_public
def scenario_bounds(scenario):
    """The bounds of a scenario that Λ1 and Λ2 need: ``tau_max``, ``d_bar``, ``sigma``, ``delta``.

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario

    Returns
    -------
    dict
        Keyword arguments of :func:`theorem_constants` (None where the file gives none).

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> sorted(pp.scenario_bounds("paper-2dof-tuned"))
    ['d_bar', 'delta', 'sigma', 'tau_max']
    """
    from pptnc_proof.dynamics.plant import scenario_bounds as bounds

    return bounds(_scenario(scenario))


@_public
def certified_constants(scenario, prec=128):
    """Certified ball (arb) enclosures of α, β, γ, γ_required and Theorem 1's settling bound.

    Sai, Xu & Zhang 2023, eqs. (28), (62) [recon] (via
    :func:`pptnc_proof.theory.theorem.certified_constants`).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario, ResolvedScenario or ControllerParams
    prec : int, optional
        Working precision in bits.

    Returns
    -------
    dict
        ``{name: {"arb", "lower", "upper", "mid"}}``: certified enclosures of
        the formulas' values (a statement about the arithmetic, not about a
        plant); ``settling_bound`` is Theorem 1's bound ``T_c·γ_required/γ``.

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> balls = pp.certified_constants("paper-2dof-tuned", prec=64)
    >>> "gamma" in balls
    True
    """
    from pptnc_proof.input.params import ControllerParams
    from pptnc_proof.theory.theorem import certified_constants as certified

    controller = scenario if isinstance(scenario, ControllerParams) else _scenario(scenario).controller
    balls = certified(controller, prec=prec)
    if "guaranteed_settling_time" in balls:  # Theorem 1's settling bound, also under its plain name
        balls["settling_bound"] = balls["guaranteed_settling_time"]
    return balls


@_public
def theorem_formulas(eta_drive="g"):
    """Theorem 1's formulas for display: ``[(lhs_latex, note, sympy_expr)]`` (α, β, γ (28), γ_required, ...).

    Parameters
    ----------
    eta_drive : {"g", "sat"}, optional

    Returns
    -------
    list of tuple

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> len(pp.theorem_formulas()) > 0
    True
    """
    from pptnc_proof.presentation.report.formulas import theorem_formulas as formulas

    return formulas(eta_drive=eta_drive)


@_public
def metrics(record, tol=0.01, b=0):
    """Per-joint tracking metrics of one trajectory of a record (``pptnc simulate``'s table).

    Parameters
    ----------
    record : pptnc_proof.dynamics.record.SimulationRecord
    tol : float, optional
        Settling tolerance on ``|e1|`` (rad).
    b : int, optional
        Which trajectory of a batch.

    Returns
    -------
    list of dict
        Per joint: ``max_abs_error_after_Tc``, ``settling_time``, ``saturated_fraction``, ... (simulation evidence).

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> record = pp.simulate("paper-2dof-tuned", duration=4.5)
    >>> m = pp.metrics(record)
    >>> m is not None
    True
    """
    from pptnc_proof.dynamics.metrics import metrics as run

    return run(record, tol, b=b)


@_public
def end_effector_errors(record, scenario, after=None, b=0):
    """End-effector position and attitude errors of a run against the pose of the reference.

    Parameters
    ----------
    record : pptnc_proof.dynamics.record.SimulationRecord
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
        The simulated scenario (its arm's kinematics).
    after : float, optional
        Only samples with ``t >= after`` (default T_c).
    b : int, optional

    Returns
    -------
    dict
        ``max_position_error`` (m, x y z), ``max_attitude_error_deg``, ...

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> record = pp.simulate("paper-2dof-tuned", duration=4.5)
    >>> errors = pp.end_effector_errors(record, "paper-2dof-tuned")
    >>> errors is not None
    True
    """
    from pptnc_proof.dynamics.metrics import end_effector_errors as errors
    from pptnc_proof.dynamics.plant import build_plant

    arm, _ = build_plant(_scenario(scenario))
    return errors(record, arm, after=after, b=b)


@_public
def suggest(scenario, *, tol=0.01, samples=1000, seed=0, ladder=True, simulate=True, budget=None):
    """The nearest parameter set that satisfies the conditions of ``pptnc check`` (``pptnc check --suggest``).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
    tol, samples, seed, ladder, simulate, budget
        As :func:`pptnc_proof.analysis.suggest.suggest_parameters` (the ladder run on the proposal, and the
        empirical level with its budget, when ``ladder`` and ``simulate``).

    Returns
    -------
    pptnc_proof.analysis.suggest.Suggestion
        ``.toml`` (the proposed file), ``.notes``; checked by the whole ladder when ``ladder`` is True.

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> proposal = pp.suggest("paper-2dof", simulate=False, ladder=False)
    >>> "[controller]" in proposal.toml
    True
    """
    from pptnc_proof.analysis.suggest import suggest_parameters

    return suggest_parameters(_scenario(scenario), tol=tol, samples=samples, seed=seed, ladder=ladder,
                              simulate=simulate, budget=budget)


@_public
def error_figure(record, b=0):
    """The tracking error of each joint over time (a figure that displays itself in Jupyter).

    Parameters
    ----------
    record : pptnc_proof.dynamics.record.SimulationRecord
    b : int, optional

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> figure = pp.error_figure(pp.simulate("paper-2dof-tuned", duration=4.5))
    >>> hasattr(figure, "_repr_png_")   # it displays itself in Jupyter
    True
    """
    from pptnc_proof.presentation.figures import error_figure as figure

    return figure(record, b=b)


@_public
def end_effector_figure(record, errors):
    """The end-effector position and attitude errors of a nine-joint run (displays itself in Jupyter).

    Parameters
    ----------
    record : pptnc_proof.dynamics.record.SimulationRecord
    errors : dict
        From :func:`end_effector_errors`.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> record = pp.simulate("paper-2dof-tuned", duration=4.5)
    >>> figure = pp.end_effector_figure(record, pp.end_effector_errors(record, "paper-2dof-tuned"))
    >>> hasattr(figure, "_repr_png_")
    True
    """
    from pptnc_proof.presentation.figures import end_effector_figure as figure

    return figure(record, errors)


@_public
def simulation_figures(record, scenario, b=0):
    """Every figure ``pptnc simulate`` writes, by name (each displays itself in Jupyter).

    Parameters
    ----------
    record : pptnc_proof.dynamics.record.SimulationRecord
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
        The simulated scenario (its arm and events).
    b : int, optional

    Returns
    -------
    dict of str to matplotlib.figure.Figure

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> record = pp.simulate("paper-2dof-tuned", duration=4.5)
    >>> figures = pp.simulation_figures(record, "paper-2dof-tuned")
    >>> len(figures) > 0
    True
    """
    from pptnc_proof.dynamics.metrics import end_effector_errors as errors
    from pptnc_proof.dynamics.plant import build_plant
    from pptnc_proof.presentation.figures import simulation_figures as figures

    arm, events = build_plant(_scenario(scenario))
    return figures(record, arm, events, errors(record, arm, b=b) if arm.n > 2 else None, b=b)


@_public
def audit_figures(result):
    """The figures of an audit (``pptnc audit``'s PNGs), by name (each displays itself in Jupyter).

    Parameters
    ----------
    result : pptnc_proof.analysis.audit.AuditResult

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        ``tradeoff`` (the σ–δ trade-off of the network fit) and ``residual``
        (|e1| against Theorem 1's residual bound).

    Examples
    --------
    >>> import pptnc_proof as pp
    >>> result = pp.audit("paper-2dof-tuned", samples=0, max_fit_samples=200)
    >>> sorted(pp.audit_figures(result))
    ['residual', 'tradeoff']
    """
    from pptnc_proof.presentation import audit_figures as figures

    return {"tradeoff": figures.tradeoff_figure(result), "residual": figures.residual_figure(result)}
