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

__all__ = ["load_scenario", "resolve_scenario", "theorem_constants", "check", "simulate", "audit"]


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
