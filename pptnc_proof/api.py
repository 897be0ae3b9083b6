"""The flat public API (``import pptnc_proof as pp``), after python-control's: plain functions, documented returns.

::

    import pptnc_proof as pp
    scenario = pp.load_scenario("paper-2dof-tuned")      # a validated file (name or path)
    k = pp.theorem_constants(scenario)                   # Theorem 1's constants: γ, γ_required, ...
    report = pp.check(scenario)                          # the checker's verdict ladder
    record = pp.simulate(scenario, duration=5.0)         # a SimulationRecord, (T, B, n) signals

Every function accepts a scenario name (``"paper-2dof"``), a path to a TOML
file, a :class:`~pptnc_proof.input.params.Scenario` or a
:class:`~pptnc_proof.dynamics.plant.ResolvedScenario`. Errors are the
exceptions of :mod:`pptnc_proof.errors` (``InputError``,
``ConditionViolation``, ``DivergenceError``). What each result establishes
differs: Theorem 1's constants are computed from their formulas (floating
point; ``certified_constants`` in :mod:`pptnc_proof.theory.theorem` gives
arb enclosures), ``check`` tests the theorem's hypotheses and sampled
practical conditions, ``simulate`` and ``audit`` are simulation evidence
(one discretization, a finite set of trajectories) — never a proof.
"""

__all__ = ["load_scenario", "resolve_scenario", "theorem_constants", "check", "simulate", "audit",
           "scenario_bounds", "certified_constants", "theorem_formulas", "metrics", "end_effector_errors", "suggest",
           "prove", "error_figure", "end_effector_figure", "simulation_figures", "audit_figures"]


def _scenario(scenario):
    """A :class:`~pptnc_proof.input.params.Scenario` from a name, a path, a Scenario or a ResolvedScenario."""
    from pptnc_proof.dynamics.plant import ResolvedScenario
    from pptnc_proof.input.params import Scenario

    if isinstance(scenario, ResolvedScenario):
        return scenario.scenario
    if isinstance(scenario, Scenario):
        return scenario
    return load_scenario(scenario)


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
    """
    from pptnc_proof.input.scenarios import resolve_scenario as load

    return load(name_or_path)


def resolve_scenario(scenario):
    """Resolve a scenario once: its arm, events, torque limits, ``s = γ/T_c``, reference and start.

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
    """
    from pptnc_proof.dynamics.plant import ResolvedScenario, resolve

    return scenario if isinstance(scenario, ResolvedScenario) else resolve(_scenario(scenario))


def theorem_constants(scenario, **bounds):
    """Theorem 1's constants (α, β, γ (28), γ_required, the guaranteed time, Δ̄, Λ1, Λ2, the residual set).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario, ResolvedScenario or ControllerParams
        With a scenario its ``[arm]`` limits and ``[bounds]`` are used; with
        bare controller parameters only what ``bounds`` gives.
    **bounds
        ``tau_max``, ``d_bar``, ``sigma``, ``delta``, ``a``: override the scenario's.

    Returns
    -------
    pptnc_proof.theory.theorem.TheoremConstants
        Computed from the formulas in floating point; ``Lambda2`` and the
        residual bound are None unless σ and δ are known.

    Raises
    ------
    pptnc_proof.errors.ConditionViolation
        A hypothesis needed for γ fails.
    """
    from pptnc_proof.input.params import ControllerParams
    from pptnc_proof.theory.theorem import theorem_constants as constants

    if isinstance(scenario, ControllerParams):
        return constants(scenario, **bounds)
    from pptnc_proof.dynamics.plant import scenario_bounds

    file = _scenario(scenario)
    return constants(file.controller, **{**scenario_bounds(file), **bounds})


def check(scenario, **options):
    """Check Theorem 1's hypotheses and the practical conditions of a scenario (``pptnc check``).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
    **options
        Keyword options of :func:`pptnc_proof.analysis.checker.check` (``tol``, ``samples``, ``seed``,
        ``simulate=False`` to skip the empirical level, ...).

    Returns
    -------
    pptnc_proof.analysis.checker.CheckReport
        The verdict ladder (hypotheses, coverage, practical, empirical), each
        level with its evidence; ``passed`` only when every level that ran
        holds — and an empirical pass is "no counterexample found", not a proof.
    """
    from pptnc_proof.analysis.checker import check as run

    return run(_scenario(scenario), **options)


def _resolved_type():
    """The ResolvedScenario class (imported on first use)."""
    from pptnc_proof.dynamics.plant import ResolvedScenario

    return ResolvedScenario


def simulate(scenario, controller=None, batch_initial=None, *, keep=None, progress=None, **simulation):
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
    **simulation
        ``[simulation]`` overrides: ``dt``, ``duration``, ``mode``, ``substeps``, ``dq_max``.

    Returns
    -------
    pptnc_proof.dynamics.record.SimulationRecord
        Signals ``(T, B, n)`` at every control step: one run of one
        discretization (simulation evidence).

    Raises
    ------
    pptnc_proof.errors.DivergenceError
        The run diverged (``.partial`` holds the record so far).
    """
    from pptnc_proof.dynamics.simulate import simulate as run

    if simulation:
        scenario = _scenario(scenario).with_simulation(**simulation)
    elif not isinstance(scenario, _resolved_type()):
        scenario = _scenario(scenario)
    return run(scenario, controller=controller, batch_initial=batch_initial, progress=progress, keep=keep)


def audit(scenario, samples=200, seed=0, **options):
    """Audit the proof of Theorem 1 on simulated trajectories (``pptnc audit``).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
    samples : int, optional
        Monte Carlo initial states.
    seed : int, optional
    **options
        ``tol``, ``max_fit_samples``, ``sigma_grid``, ``subset_sizes``,
        ``progress`` of :func:`pptnc_proof.analysis.audit.audit`.

    Returns
    -------
    pptnc_proof.analysis.audit.AuditResult
        Each proof step evaluated at the recorded samples (sampled evidence:
        "not falsified on these runs", never "proved").
    """
    from pptnc_proof.analysis.audit import audit as run

    return run(_scenario(scenario), samples=samples, seed=seed, **options)


def scenario_bounds(scenario):
    """The bounds of a scenario that Λ1 and Λ2 need: ``tau_max``, ``d_bar``, ``sigma``, ``delta``.

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario

    Returns
    -------
    dict
        Keyword arguments of :func:`theorem_constants` (None where the file gives none).
    """
    from pptnc_proof.dynamics.plant import scenario_bounds as bounds

    return bounds(_scenario(scenario))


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
    """
    from pptnc_proof.input.params import ControllerParams
    from pptnc_proof.theory.theorem import certified_constants as certified

    controller = scenario if isinstance(scenario, ControllerParams) else _scenario(scenario).controller
    balls = certified(controller, prec=prec)
    if "guaranteed_settling_time" in balls:  # Theorem 1's settling bound, also under its plain name
        balls["settling_bound"] = balls["guaranteed_settling_time"]
    return balls


def theorem_formulas(eta_drive="g"):
    """Theorem 1's formulas for display: ``[(lhs_latex, note, sympy_expr)]`` (α, β, γ (28), γ_required, ...).

    Parameters
    ----------
    eta_drive : {"g", "sat"}, optional

    Returns
    -------
    list of tuple
    """
    from pptnc_proof.presentation.report.formulas import theorem_formulas as formulas

    return formulas(eta_drive=eta_drive)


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
    """
    from pptnc_proof.dynamics.metrics import metrics as run

    return run(record, tol, b=b)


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
    """
    from pptnc_proof.dynamics.metrics import end_effector_errors as errors
    from pptnc_proof.dynamics.plant import build_plant

    arm, _ = build_plant(_scenario(scenario))
    return errors(record, arm, after=after, b=b)


def suggest(scenario, **options):
    """The nearest parameter set that satisfies the conditions of ``pptnc check`` (``pptnc check --suggest``).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario
    **options
        ``tol``, ``samples``, ``seed``, ``ladder``, ``simulate``, ``budget`` of
        :func:`pptnc_proof.analysis.suggest.suggest_parameters`.

    Returns
    -------
    pptnc_proof.analysis.suggest.Suggestion
        ``.toml`` (the proposed file), ``.notes``; checked by the whole ladder when ``ladder`` is True.
    """
    from pptnc_proof.analysis.suggest import suggest_parameters

    return suggest_parameters(_scenario(scenario), **options)


def prove(scenario=None, general=False, **options):
    """Theorem 1's proof checked step by step for every state (``pptnc prove``).

    Parameters
    ----------
    scenario : str, pathlib.Path, Scenario or ResolvedScenario, optional
        The scenario's numbers (omit with ``general=True``).
    general : bool, optional
        Every parameter satisfying Theorem 1's hypotheses instead.
    **options
        ``options`` (a :class:`pptnc_proof.theory.proof.Options`), ``eta_drive`` (general mode).

    Returns
    -------
    pptnc_proof.analysis.proof_check.ScenarioProof
        Per obligation: proved (for all states, for the reconstructed law,
        under the listed assumptions), refuted (with a replayed
        counterexample), unknown or assumed.
    """
    from pptnc_proof.analysis.proof_check import prove_general, prove_scenario
    from pptnc_proof.errors import InputError

    if general == (scenario is not None):
        raise InputError("give a scenario or general=True (not both)", code="bad-arguments")
    if general:
        return prove_general(**options)
    return prove_scenario(_scenario(scenario), **options)


def error_figure(record, b=0):
    """The tracking error of each joint over time (a figure that displays itself in Jupyter).

    Parameters
    ----------
    record : pptnc_proof.dynamics.record.SimulationRecord
    b : int, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    from pptnc_proof.presentation.figures import error_figure as figure

    return figure(record, b=b)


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
    """
    from pptnc_proof.presentation.figures import end_effector_figure as figure

    return figure(record, errors)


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
    """
    from pptnc_proof.dynamics.metrics import end_effector_errors as errors
    from pptnc_proof.dynamics.plant import build_plant
    from pptnc_proof.presentation.figures import simulation_figures as figures

    arm, events = build_plant(_scenario(scenario))
    return figures(record, arm, events, errors(record, arm, b=b) if arm.n > 2 else None, b=b)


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
    """
    from pptnc_proof.presentation import audit_figures as figures

    return {"tradeoff": figures.tradeoff_figure(result), "residual": figures.residual_figure(result)}
