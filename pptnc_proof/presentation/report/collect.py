"""Run the toolkit's computations for one report variant (no files written).

For one scenario: the checker (exactly :func:`pptnc_proof.analysis.checker.check`, the
computation behind ``pptnc check --json``), the certified enclosures
(:func:`pptnc_proof.theory.theorem.certified_constants`), the nominal simulation
and its metrics and figures (:mod:`pptnc_proof.dynamics.simulate`,
:mod:`pptnc_proof.dynamics.metrics`, :mod:`pptnc_proof.presentation.figures`), the audit
(:func:`pptnc_proof.analysis.audit.audit`, the computation behind
``pptnc audit --json``, with the same samples and seed), the proof check
(:func:`pptnc_proof.analysis.proof_check.prove_scenario`, behind ``pptnc prove
--json``), and, when the checker finds a violation, the parameter set
``pptnc check --suggest`` proposes, and the fidelity study of the law against
its digital schemes (:func:`pptnc_proof.analysis.fidelity.fidelity_study`, the
computation behind ``pptnc fidelity --json``). Nothing is re-implemented here.
"""

from dataclasses import dataclass, field

from pptnc_proof.errors import DivergenceError, PPTNCError

__all__ = ["VariantComputation", "lemma_obligations", "run_check", "run_simulation", "run_audit",
           "run_suggest", "run_proof", "run_fidelity", "fidelity_samples", "compute_variant"]


@dataclass(frozen=True)
class VariantComputation:
    """JSON-ready results of one variant, and the figures (matplotlib) to save.

    Attributes
    ----------
    results : dict
        ``{"check", "certified", "metrics", "audit", "suggestion", "failure", "proof", "fidelity"}``.
    figures : dict
        Figure kind -> matplotlib figure.
    """

    results: dict
    figures: dict = field(default_factory=dict)


def lemma_obligations(samples=200, seed=0):
    """Discharge every obligation of Lemmas 1-5 and of the proof's elementary bounds.

    Parameters
    ----------
    samples : int, optional
        Samples of each sampled counterexample search.
    seed : int, optional
        Seed of those searches.

    Returns
    -------
    list of (str, lemmas.base.Obligation)
        Lemma name and obligation, in the lemmas' order.
    """
    import lemmas

    return [(lemma.name.split(":")[0], ob) for lemma in lemmas.ALL for ob in lemma.verify(samples=samples, seed=seed)]


def run_check(scenario):
    """The checker's report and the certified constants.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    tuple (dict, dict or None)
        The ``pptnc check --json`` object and the arb enclosures (None when a
        hypothesis makes γ undefined).
    """
    from pptnc_proof.analysis.checker import check
    from pptnc_proof.theory.theorem import certified_constants

    report = check(scenario).as_dict()
    try:
        certified = certified_constants(scenario.controller)
    except (PPTNCError, ValueError, ZeroDivisionError):
        certified = None
    return report, certified


def _divergence_text(error):
    """A sentence on a diverged simulation."""
    joint = getattr(error, "joint", None)
    where = f" on joint {joint + 1}" if isinstance(joint, int) else ""
    return f"The nominal simulation diverged at t = {getattr(error, 'time', float('nan')):.4g} s{where}: {error.message}"


def run_simulation(scenario):
    """Simulate the nominal initial state; metrics and figures of the run.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    tuple (list of dict or None, dict, str or None)
        Per-joint metrics, figure kind -> matplotlib figure, and the
        divergence sentence (None when the run finished).
    """
    from pptnc_proof.presentation.figures import simulation_figures
    from pptnc_proof.dynamics.metrics import end_effector_errors, metrics
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.dynamics.simulate import simulate

    plant = resolve(scenario)
    arm, events = plant.arm, plant.events
    failure = None
    try:
        record = simulate(plant)
    except DivergenceError as error:
        record, failure = error.partial, _divergence_text(error)
    if record is None or record.t.size < 2:
        return None, {}, failure
    ee = end_effector_errors(record, arm) if arm.n > 2 else None
    figures = simulation_figures(record, arm=arm, events=events, ee_errors=ee)
    figures.pop("psi_norm", None)
    return metrics(record), figures, failure


def run_audit(scenario, samples, seed):
    """The audit's JSON (the ``pptnc audit --json`` object) and its figures.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    samples, seed : int
        Monte Carlo initial states and their seed (as ``pptnc audit --samples --seed``).

    Returns
    -------
    tuple (dict or None, dict, str or None)
        The JSON object, figure kind -> matplotlib figure, and why the audit
        could not run (None when it ran).
    """
    import warnings

    from pptnc_proof.analysis.audit import audit
    from pptnc_proof.presentation.audit_figures import all_figures

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # solver accuracy notes; the audit reports its own
            result = audit(scenario, samples=samples, seed=seed, proof=True)
    except DivergenceError as error:
        return None, {}, "The audit's simulation diverged: " + _divergence_text(error)
    return result.to_json(), all_figures(result), None


def fidelity_samples(scenario, samples):
    """Box draws of a report's fidelity study: at most 20 (two- and three-joint arms) or 4 (more joints).

    The law's converged reference needs RK4 steps down to about T_s/32, so
    each start costs hundreds of times a digital run; the nine-joint arm
    (per-state dynamics) costs about nine times more per step again.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    samples : int
        The report's Monte Carlo samples.

    Returns
    -------
    int
    """
    from pptnc_proof.dynamics.plant import resolve

    cap = 20 if resolve(scenario).n <= 3 else 4
    return min(int(samples), cap)


def run_fidelity(scenario, samples, seed):
    """The fidelity study's JSON (the ``pptnc fidelity --json`` object), or None without samples.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    samples, seed : int
        The report's Monte Carlo options (the box draws are capped by
        :func:`fidelity_samples`; 0 runs no study).

    Returns
    -------
    tuple (dict or None, str or None)
        The JSON object and why it is missing (None when it ran or was not asked for).
    """
    from pptnc_proof.analysis.fidelity import fidelity_study

    draws = fidelity_samples(scenario, samples)
    if draws <= 0:
        return None, None
    try:
        return fidelity_study(scenario, samples=draws, seed=seed).to_json(), None
    except PPTNCError as error:
        return None, f"The fidelity study could not run: {error.message}"


def run_suggest(scenario, check_json):
    """What ``pptnc check --suggest`` proposes: its notes and the changed ``[controller]`` keys, as TOML.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    check_json : dict
        The checker's report (nothing is suggested when every level that ran holds).

    Returns
    -------
    str or None
    """
    if check_json["passed"]:
        return None
    from pptnc_proof.analysis.suggest import suggest_parameters

    try:
        suggestion = suggest_parameters(scenario)
    except PPTNCError as error:
        return f"# no suggestion: {error.message}"
    lines = [f"# {note}" for note in suggestion.notes] + ["[controller]  # only the changed keys"]
    lines += [f"{key} = {_toml_value(new)}  # was {_toml_value(old)}" for key, (old, new) in suggestion.changes.items()]
    return "\n".join(lines) + "\n" if suggestion.changes else None


def _toml_value(value):
    """A number or list of numbers as TOML (4 significant digits)."""
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def run_proof(scenario):
    """The proof check's JSON (the ``pptnc prove --json`` object) for the scenario's numbers.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    dict or None
        None when the scenario's constants are undefined (the checker says why).
    """
    from pptnc_proof.analysis.proof_check import prove_scenario

    try:
        return prove_scenario(scenario).to_json()
    except PPTNCError:
        return None


def compute_variant(scenario, samples, seed):
    """Every computation of one variant.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    samples, seed : int
        Monte Carlo options of the audit.

    Returns
    -------
    VariantComputation
    """
    check_json, certified = run_check(scenario)
    metrics_, sim_figures, sim_failure = run_simulation(scenario)
    audit_json, audit_figs, audit_failure = run_audit(scenario, samples, seed)
    fidelity_json, fidelity_failure = run_fidelity(scenario, samples, seed)
    failures = [text for text in (sim_failure, audit_failure, fidelity_failure) if text]
    results = {"check": check_json, "certified": certified, "metrics": metrics_, "audit": audit_json,
               "suggestion": run_suggest(scenario, check_json), "failure": " ".join(failures) or None,
               "proof": run_proof(scenario), "fidelity": fidelity_json}
    return VariantComputation(results=results, figures={**sim_figures, **audit_figs})
