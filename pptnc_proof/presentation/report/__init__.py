"""Generated LaTeX/PDF reports (``pptnc report``).

Pipeline of :func:`build_report`:

1. resolve the scenario and its *companions* (a bundled ``<name>-tuned``
   file: the flagship ``paper-2dof`` report shows the published and the
   tuned gains side by side);
2. for each variant, run — or reuse from the output directory's cache,
   keyed by the content of every input and verified on reuse
   (:mod:`pptnc_proof.presentation.report.cache`) — the checker, the
   certified constants, the nominal simulation (for more than two joints
   with the nine-joint study of Sect. 4.2 on its run: convergence,
   saturation time, end-effector error), the audit (the same
   computation as ``pptnc audit --json`` with the same samples and seed) and,
   when the checker finds a violation, ``pptnc check --suggest``
   (:mod:`pptnc_proof.presentation.report.collect`, :mod:`pptnc_proof.presentation.report.cache`);
3. for the nine-joint report (:data:`EXPERIMENT_REPORTS`), run — or reuse
   from the same cache, keyed by both files' digests — the study of the
   paper's experiment (Sect. 5) at 5, 2 and 1 ms
   (:func:`pptnc_proof.presentation.report.collect.run_experiment_study`);
4. discharge the lemma obligations and take the theorem's formulas from its
   sympy objects (:mod:`pptnc_proof.presentation.report.formulas`);
5. render ``report.tex.j2`` with every user string escaped
   (:mod:`pptnc_proof.presentation.report.context`, :mod:`pptnc_proof.presentation.report.render`,
   :mod:`pptnc_proof.presentation.report.latex`);
6. compile with latexmk, safely, when TeX is installed
   (:mod:`pptnc_proof.presentation.report.build`).

Files (default ``DIR = pptnc-runs/report/<stem>``): ``DIR/<stem>.tex``,
``DIR/<stem>.pdf``, the figures ``DIR/<stem>-<kind>.pdf`` and the cache
``DIR/<stem>.results.json`` per variant (and
``DIR/experiment-study.results.json`` for the study of the paper's
experiment), where ``<stem>`` is the scenario
name reduced by :func:`pptnc_proof.output.safe_stem`. Every file is written
atomically; the PDF is built in a scratch folder and renamed into place only
when complete, with ``SOURCE_DATE_EPOCH`` set to the date of the newest
results, so an unchanged report is rebuilt byte for byte.
"""

from dataclasses import dataclass
from pathlib import Path

__all__ = ["MAX_DESCRIPTION", "DEFAULT_SAMPLES", "LEMMA_SAMPLES", "LEMMA_SEED", "EXPERIMENT_REPORTS",
           "EXPERIMENT_CACHE", "ReportResult", "companions", "has_experiment_section", "experiment_study",
           "report_variants", "render_report", "build_report", "TEXT_WIDTH_IN", "figure_print_width", "previous_seconds"]

#: Default Monte Carlo initial states of a report's audits.
DEFAULT_SAMPLES = 50
#: Samples and seed of the lemmas' sampled counterexample searches in a report.
LEMMA_SAMPLES, LEMMA_SEED = 200, 0
#: The bundled scenarios whose report has the section on the paper's experiment (Sect. 5, nine joints).
EXPERIMENT_REPORTS = ("paper-9dof",)
#: The text width of the report's page in inches (A4, 2 cm margins): figures are drawn at the width they print at.
TEXT_WIDTH_IN = (210.0 - 40.0) / 25.4
#: The cache file of that study, in the report's directory.
EXPERIMENT_CACHE = "experiment-study.results.json"


@dataclass(frozen=True)
class ReportResult:
    """What :func:`build_report` produced.

    Attributes
    ----------
    tex : pathlib.Path
        The LaTeX source.
    pdf : pathlib.Path or None
        The PDF (None with ``pdf=False``, without TeX, or when the build failed).
    build : pptnc_proof.presentation.report.build.BuildResult or None
        The latexmk outcome (None with ``pdf=False``).
    variants : tuple of VariantResult
        The columns of the report.
    reused : tuple of bool
        Per variant, whether the verified cached results were reused.
    cache_status : tuple of str
        Per variant, ``"reused"``, or why the results were computed
        (``"no cache"``, ``"other inputs"``, ``"results edited or corrupted"``,
        ``"figure missing or changed"``, ...).
    experiment_status : str or None
        The same for the study of the paper's experiment (None: the report
        has no such section).
    experiment : dict or None
        That study's results (``compute_seconds``: its wall time when it was
        computed).
    """

    tex: Path
    pdf: Path | None
    build: object
    variants: tuple
    reused: tuple
    cache_status: tuple = ()
    experiment_status: str | None = None
    experiment: dict | None = None


def companions(scenario):
    """The bundled ``<name>-tuned`` scenario that goes beside a bundled scenario, if any.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    list of (str, Scenario)
        ``[("tuned gains", tuned)]`` or ``[]``.
    """
    from pptnc_proof.input.scenarios import EXAMPLES_DIR, resolve_scenario

    if not scenario.source or Path(scenario.source).resolve().parent != EXAMPLES_DIR:
        return []
    stem = Path(scenario.source).stem
    tuned = EXAMPLES_DIR / f"{stem}_tuned.toml"
    if stem.endswith("_tuned") or not tuned.exists():
        return []
    return [("tuned gains", resolve_scenario(tuned.stem.replace("_", "-")))]


def has_experiment_section(scenario):
    """Whether the report on ``scenario`` has the section on the paper's experiment (Sect. 5).

    Only the report of a bundled scenario named in :data:`EXPERIMENT_REPORTS`
    (the nine-joint arm of Sect. 4.2, whose experiment Sect. 5 reports) has
    it; a user's copy of that file elsewhere does not.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    bool
    """
    from pptnc_proof.input.scenarios import EXAMPLES_DIR

    if not scenario.source or Path(scenario.source).resolve().parent != EXAMPLES_DIR:
        return False
    return Path(scenario.source).stem.replace("_", "-") in EXPERIMENT_REPORTS


def experiment_study(scenario, out_dir, progress=None, recompute=False):
    """The study of the paper's experiment for the report on ``scenario``: computed, or reused from the cache.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The report's main scenario.
    out_dir : pathlib.Path
        The report's directory (the cache :data:`EXPERIMENT_CACHE` is there).
    progress : callable, optional
        ``progress(message)`` before a computation.
    recompute : bool, optional
        Compute again even when a verified cache is there.

    Returns
    -------
    tuple (dict or None, str or None)
        :func:`pptnc_proof.presentation.report.collect.run_experiment_study`'s
        result and the cache status (``"reused"``, or why it was computed);
        ``(None, None)`` when the report has no such section.
    """
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.presentation.report import cache
    from pptnc_proof.presentation.report import collect

    if not has_experiment_section(scenario):
        return None, None
    files = [resolve_scenario(name) for name in collect.EXPERIMENT_SCENARIOS]
    key = cache.study_cache_key("paper-experiment", files, periods=list(collect.EXPERIMENT_PERIODS),
                                after=collect.EXPERIMENT_AFTER, target_deg=collect.EXPERIMENT_TARGET_DEG)
    path = Path(out_dir) / EXPERIMENT_CACHE
    data, status = (None, "recompute requested") if recompute else cache.cache_status(path, key)
    if data is None:
        import time

        start = time.monotonic()
        if progress is not None:
            progress("the paper's experiment (Sect. 5): " + ", ".join(collect.EXPERIMENT_SCENARIOS) + " at "
                     + ", ".join(f"{dt * 1e3:g}" for dt in collect.EXPERIMENT_PERIODS) + " ms")
        computed = collect.run_experiment_study()
        computed["compute_seconds"] = round(time.monotonic() - start, 1)
        cache.store_cached(path, key, computed)
        data = cache.load_cached(path, key) or computed
    return data, status


def _main_label(scenario, has_companion):
    """Column heading of the report's main scenario."""
    return "published gains" if has_companion else "this parameter file"


def previous_seconds(path):
    """The wall seconds a cached result file records for its computation (any cache, even a stale one).

    Parameters
    ----------
    path : pathlib.Path
        A ``<stem>.results.json`` cache file.

    Returns
    -------
    float or None
        None without the file, without the record (caches written before it
        was recorded) or when the file cannot be read.
    """
    import json

    try:
        value = json.loads(Path(path).read_text()).get("results", {}).get("compute_seconds")
    except (OSError, ValueError, AttributeError):
        return None
    return float(value) if isinstance(value, (int, float)) and value > 0 else None


def figure_print_width(columns):
    """The printed width (inches) of a figure in a report with ``columns`` variants side by side.

    Parameters
    ----------
    columns : int

    Returns
    -------
    float
        The template's minipage, ``0.96 / columns`` of the text width.
    """
    return round(0.96 / max(int(columns), 1), 3) * TEXT_WIDTH_IN


def _variant(label, scenario, out_dir, samples, seed, recompute=False, columns=1):
    """Compute (or reuse) one variant and save its figures; returns (VariantResult, reuse status).

    The status is :func:`pptnc_proof.presentation.report.cache.cache_status`'s
    reason (``"reused"`` when the cached results were verified and reused).
    """
    from pptnc_proof.output import safe_stem
    from pptnc_proof.presentation.report import cache
    from pptnc_proof.presentation.report.collect import compute_variant
    from pptnc_proof.presentation.report.provenance import Provenance, collect_provenance
    from pptnc_proof.presentation.report.results import VariantResult

    stem = safe_stem(scenario.name)
    path = out_dir / f"{stem}.results.json"
    key = cache.cache_key(scenario, samples, seed)
    data, status = cache.cache_status(path, key) if scenario.sha256 else (None, "not read from a file")
    if recompute and data is not None:
        data, status = None, "recompute requested"
    if data is None:
        import time

        start = time.monotonic()
        computed = compute_variant(scenario, samples, seed)
        figures = cache.save_figures(computed.figures, out_dir, stem, width_in=figure_print_width(columns))
        provenance = collect_provenance(scenario, seed, samples)
        data = {**computed.results, "figures": figures, "provenance": provenance.as_dict(),
                "compute_seconds": round(time.monotonic() - start, 1)}
        cache.store_cached(path, key, data)
    variant = VariantResult(label=label, scenario=scenario, provenance=Provenance(**data["provenance"]),
                            check=data["check"], certified=data["certified"], audit=data["audit"],
                            metrics=data["metrics"], figures=data["figures"], suggestion=data["suggestion"],
                            failure=data["failure"], reused=status == "reused", proof=data.get("proof"),
                            fidelity=data.get("fidelity"), compute_seconds=data.get("compute_seconds"),
                            arm_study=data.get("arm_study"))
    return variant, status


def report_variants(scenario, out_dir, samples=DEFAULT_SAMPLES, seed=0, progress=None, recompute=False):
    """Every variant of the report on ``scenario`` (computed or reused).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    out_dir : pathlib.Path
        Output directory (figures and caches are written there).
    samples, seed : int
        Monte Carlo options of the audits.
    progress : callable, optional
        ``progress(message)`` before each variant.
    recompute : bool, optional
        Compute every variant again, even when a verified cache is there.

    Returns
    -------
    tuple (list of VariantResult, list of str)
        Variants and, per variant, the cache status (``"reused"``, or why
        the results were computed: ``"no cache"``, ``"other inputs"``, ...).
    """
    from pptnc_proof.output import safe_stem

    extra = companions(scenario)
    pairs = [(_main_label(scenario, bool(extra)), scenario)] + extra
    variants, reused = [], []
    for label, item in pairs:
        if progress is not None:
            took = previous_seconds(Path(out_dir) / f"{safe_stem(item.name)}.results.json")
            progress(f"{item.name}: check, simulation, audit ({samples} Monte Carlo samples), fidelity study"
                     + (f" (a verified cache is reused if the inputs are unchanged; computing took {took:.0f} s "
                        "wall last time)" if took else ""))
        variant, was_reused = _variant(label, item, out_dir, samples, seed, recompute, columns=len(pairs))
        variants.append(variant)
        reused.append(was_reused)
    return variants, reused


#: Longest description printed in a report (characters); longer ones are cut, saying so.
MAX_DESCRIPTION = 2000


def _shortened(text):
    """A description cut to :data:`MAX_DESCRIPTION` characters, saying how long it was."""
    text = " ".join(str(text).split())
    if len(text) <= MAX_DESCRIPTION:
        return text
    return f"{text[:MAX_DESCRIPTION]}... (description shortened: {len(text)} characters)"


def _intro(variants):
    """The opening paragraph (descriptions are user text: escaped)."""
    from pptnc_proof.presentation.report.latex import LatexSafe, escape_latex

    described = "; ".join(f"{v.label}: {_shortened(v.scenario.description or v.scenario.name)}" for v in variants)
    return LatexSafe(
        r"This report checks the stability claims of the adaptive practical predefined-time neural controller "
        r"(PPTNC) of Sai, Xu \& Zhang, \emph{Neural Computing and Applications} 35:20423--20440 (2023), for "
        + escape_latex(described) + r". The paper's displayed equations were lost; formulas marked \recon{} are "
        r"the project's reconstructions (listed at the end), which the audit checks on simulated trajectories "
        r"instead of trusting them.")


_AUDIT_INTRO = ("Every inequality of the proof of Theorem 1 is evaluated pointwise on the recorded samples of the "
                "nominal run, per joint, with the full controller; the unknown constants (σ, δ of the network fit) "
                "are estimated by a minimax fit and the σ–δ trade-off (second-order cone programmes, CLARABEL). The "
                "numbers are those of `pptnc audit --json` for the same file, samples and seed.")


def render_report(variants, obligations, title=None, experiment=None):
    """The LaTeX source of a report.

    Parameters
    ----------
    variants : list of VariantResult
    obligations : list of (str, lemmas.base.Obligation)
        From :func:`pptnc_proof.presentation.report.collect.lemma_obligations`.
    title : str, optional
        Default: the main scenario's name.
    experiment : dict, optional
        The study of the paper's experiment (:func:`experiment_study`); the
        report has that section only when it is given.

    Returns
    -------
    str
    """
    from pptnc_proof.presentation.report.context import report_context
    from pptnc_proof.presentation.report.formulas import theorem_formulas
    from pptnc_proof.presentation.report.recon import recon_formulas_used
    from pptnc_proof.presentation.report.render import render_template

    eta_drive = variants[0].scenario.controller.eta_drive
    context = report_context(title or variants[0].scenario.name, _intro(variants), variants, obligations,
                             theorem_formulas(eta_drive), recon_formulas_used([v.scenario for v in variants]),
                             _AUDIT_INTRO, experiment=experiment)
    context["lemma_note"] = (f"Sampled searches: {LEMMA_SAMPLES} samples each, seed {LEMMA_SEED}; "
                             "certified obligations state their precision in the detail.")
    return render_template("report.tex.j2", context)


def build_report(target, out_dir=None, samples=DEFAULT_SAMPLES, seed=0, pdf=True, timeout=300.0, progress=None,
                 recompute=False):
    """Run the whole pipeline (see the module docstring).

    Parameters
    ----------
    target : str or pathlib.Path or pptnc_proof.input.params.Scenario
        A bundled scenario name, a TOML file, or a loaded scenario.
    out_dir : str or pathlib.Path, optional
        Output directory (created); default ``pptnc-runs/report/<stem>`` in the current directory.
    samples : int, optional
        Monte Carlo initial states of each audit.
    seed : int, optional
        Their seed.
    pdf : bool, optional
        Compile the PDF (when TeX is installed).
    timeout : float, optional
        Seconds allowed for latexmk.
    progress : callable, optional
        ``progress(message)`` at each stage.
    recompute : bool, optional
        Compute every result again even when a verified cache could be reused.

    Returns
    -------
    ReportResult
    """
    from pptnc_proof.errors import InputError
    from pptnc_proof.input.params import Scenario
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.output import output_dir, safe_stem
    from pptnc_proof.presentation.report.build import build_pdf, source_date_epoch
    from pptnc_proof.presentation.report.cache import write_text
    from pptnc_proof.presentation.report.collect import lemma_obligations

    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 0:
        raise InputError(f"--samples must be an integer >= 0, got {samples!r}", code="out-of-range")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"--seed must be an integer >= 0, got {seed!r}", code="out-of-range")
    scenario = target if isinstance(target, Scenario) else resolve_scenario(target)
    stem = safe_stem(scenario.name)
    out_dir = output_dir(out_dir, "report", stem)
    variants, reused = report_variants(scenario, out_dir, samples, seed, progress, recompute)
    experiment, experiment_status = experiment_study(scenario, out_dir, progress, recompute)
    if progress is not None:
        progress("lemma obligations, formulas, LaTeX")
    tex = write_text(out_dir / f"{stem}.tex", render_report(variants, lemma_obligations(LEMMA_SAMPLES, LEMMA_SEED),
                                                            experiment=experiment))
    build = None
    if pdf:
        if progress is not None:
            progress("latexmk")
        build = build_pdf(tex, timeout=timeout, epoch=source_date_epoch(v.provenance.date for v in variants))
    return ReportResult(tex=tex, pdf=build.pdf if build is not None and build.ok else None, build=build,
                        variants=tuple(variants), reused=tuple(status == "reused" for status in reused),
                        cache_status=tuple(reused), experiment_status=experiment_status, experiment=experiment)
