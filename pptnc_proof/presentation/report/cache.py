"""A report's cached results and figure files.

The results of one variant (check, audit JSON, metrics, figure names,
provenance) are stored as ``<stem>.results.json`` next to the report, under
a key (:func:`cache_key`) made of the content of **every input**: the
SHA-256 of the parameter file, of every other file it makes the toolkit read
(a user's URDF), of the toolkit's own sources
(:func:`pptnc_proof.output.source_fingerprint`),
and the options (Monte Carlo samples, seed) and version. A second
``pptnc report`` with the same inputs reuses them instead of re-running the
simulation and the audit; any change recomputes. A study that spans
several parameter files (the paper's experiment in the nine-joint report) is
cached the same way under :func:`study_cache_key`, keyed by every file's
digests.

What is reused is verified, not trusted: the cache file stores the SHA-256
of its results and of every figure file, and :func:`load_cached` recomputes
them, so an edited or corrupted cache (or figure) is recomputed, and
:func:`cache_status` says why. This is a check of integrity against
accidents and edits, not a signature.

Files are written through :mod:`pptnc_proof.output` (atomic: a temporary
name, then a rename).
"""

import hashlib
import json
import math
from pathlib import Path

from pptnc_proof.output import (atomic_write, atomic_write_text, figure_writer, is_safe_name, safe_stem,
                                source_fingerprint)

__all__ = ["RASTER_ABOVE_BYTES", "RASTER_DPI", "cache_key", "study_cache_key", "input_digests", "source_fingerprint",
           "save_figures", "write_text", "load_cached", "cache_status", "store_cached", "results_digest"]


def input_digests(scenario):
    """SHA-256 of every file the scenario makes the toolkit read, by role.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    dict of str to str
        ``{"parameter file": sha256, "urdf": sha256}`` (only the files that
        exist); a URDF that cannot be read is recorded as ``"unreadable"``,
        so a later readable one does not match.
    """
    digests = {"parameter file": scenario.sha256}
    urdf = scenario.arm.urdf if scenario.arm is not None else None
    if urdf:
        try:
            digests["urdf"] = hashlib.sha256(Path(urdf).read_bytes()).hexdigest()
        except OSError:
            digests["urdf"] = "unreadable"
    return digests


def cache_key(scenario, samples, seed):
    """The key under which a variant's results are cached.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    samples, seed : int
        Monte Carlo options.

    Returns
    -------
    dict
        ``{"sha256", "inputs", "samples", "seed", "version", "code"}``;
        ``inputs`` is :func:`input_digests`, ``code`` is
        :func:`pptnc_proof.output.source_fingerprint`, so results computed from another URDF or
        by other code are never reused.
    """
    from pptnc_proof import __version__

    return {"sha256": scenario.sha256, "inputs": input_digests(scenario), "samples": int(samples),
            "seed": int(seed), "version": __version__, "code": source_fingerprint()}


def study_cache_key(study, scenarios, **options):
    """The key under which a study over several parameter files is cached.

    Parameters
    ----------
    study : str
        The study's name (results of another study are never reused).
    scenarios : sequence of pptnc_proof.input.params.Scenario
        The files the study reads.
    **options
        The study's settings (control periods, times, targets), JSON-ready.

    Returns
    -------
    dict
        ``{"study", "inputs", "options", "version", "code"}``; ``inputs``
        maps each scenario's name to its :func:`input_digests`, ``code`` is
        :func:`pptnc_proof.output.source_fingerprint`.
    """
    from pptnc_proof import __version__

    return {"study": str(study), "inputs": {s.name: input_digests(s) for s in scenarios},
            "options": json.loads(json.dumps(options)), "version": __version__, "code": source_fingerprint()}


#: A figure PDF larger than this (bytes) is saved again with its data layers rasterised.
RASTER_ABOVE_BYTES = 80_000
#: Resolution of the rasterised data layers.
RASTER_DPI = 130


def _rasterize_data(figure):
    """Rasterise the lines and collections of every axes (axes, labels and text stay vector)."""
    for axes in figure.axes:
        for artist in list(axes.lines) + list(axes.collections):
            artist.set_rasterized(True)


def _save_pdf(figure, path):
    """One atomic PDF save without time stamps (reproducible bytes)."""
    atomic_write(path, figure_writer(figure, "pdf", bbox_inches="tight", dpi=RASTER_DPI,
                                     metadata={"CreationDate": None, "ModDate": None}))


def save_figures(figures, directory, stem, width_in=None):
    """Save matplotlib figures as PDF files ``<stem>-<kind>.pdf`` (each atomically), drawn at their printed width.

    A figure whose vector PDF exceeds :data:`RASTER_ABOVE_BYTES` (dense,
    chattering signals) is saved again with its data layers rasterised at
    :data:`RASTER_DPI` dpi, axes and text remaining vector, to keep reports small.

    Parameters
    ----------
    figures : dict of str to matplotlib.figure.Figure
        Figure kind -> figure.
    directory : pathlib.Path
        Where to write.
    stem : str
        A :func:`pptnc_proof.output.safe_stem`.
    width_in : float, optional
        The width the report prints each figure at (inches): the figure is
        drawn at that width with no text under 7.5 pt
        (:func:`pptnc_proof.presentation.figures.print_ready`).

    Returns
    -------
    dict of str to str
        Figure kind -> file name (relative to ``directory``).
    """
    from pptnc_proof.presentation.figures import print_ready

    names = {}
    for kind, figure in figures.items():
        if width_in is not None:
            print_ready(figure, width_in)
        name = f"{stem}-{safe_stem(kind)}.pdf"
        path = Path(directory) / name
        _save_pdf(figure, path)
        if path.stat().st_size > RASTER_ABOVE_BYTES:
            _rasterize_data(figure)
            _save_pdf(figure, path)
        names[kind] = name
    return names


def write_text(path, text):
    """Write a UTF-8 text file atomically.

    Parameters
    ----------
    path : pathlib.Path
    text : str

    Returns
    -------
    pathlib.Path
    """
    return atomic_write_text(path, text)


def _json_ready(value):
    """Non-finite floats become None, tuples lists (recursively)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    return value


def results_digest(results):
    """SHA-256 of a results dict in canonical JSON (sorted keys, no spaces).

    Parameters
    ----------
    results : dict
        JSON-ready.

    Returns
    -------
    str
    """
    text = json.dumps(_json_ready(results), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _file_digest(path):
    """SHA-256 of a file's bytes, None when it cannot be read."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def cache_status(path, key):
    """Whether the cache at ``path`` can be reused for ``key``, and if not, why.

    Parameters
    ----------
    path : pathlib.Path
        The ``<stem>.results.json`` file.
    key : dict
        :func:`cache_key` of the current run.

    Returns
    -------
    tuple (dict or None, str)
        The verified results (None when they cannot be reused) and a reason:
        ``"reused"``, ``"no cache"``, ``"unreadable"``, ``"other inputs"``,
        ``"results edited or corrupted"``, ``"figure missing or changed"``.
    """
    path = Path(path)
    if not path.exists():
        return None, "no cache"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None, "unreadable"
    if not isinstance(data, dict) or data.get("key") != key:
        return None, "other inputs"
    results, stored = data.get("results"), data.get("sha256")
    if not isinstance(results, dict) or not isinstance(stored, str):
        return None, "results edited or corrupted"
    try:
        if results_digest(results) != stored:
            return None, "results edited or corrupted"
    except (TypeError, ValueError):
        return None, "results edited or corrupted"
    figures = results.get("figures", {})
    digests = data.get("figure_sha256", {})
    if not isinstance(figures, dict) or not isinstance(digests, dict):
        return None, "results edited or corrupted"
    for name in figures.values():
        if not is_safe_name(name) or _file_digest(path.parent / name) != digests.get(name):
            return None, "figure missing or changed"
    return results, "reused"


def load_cached(path, key):
    """The verified cached results at ``path`` for ``key``, or None (see :func:`cache_status`).

    Parameters
    ----------
    path : pathlib.Path
    key : dict

    Returns
    -------
    dict or None
    """
    return cache_status(path, key)[0]


def store_cached(path, key, results):
    """Store a variant's results with their key and the SHA-256 of the results and figures.

    Parameters
    ----------
    path : pathlib.Path
    key : dict
    results : dict
        JSON-ready results (check, audit, metrics, ``figures`` as kind ->
        file name beside ``path``, provenance, ...).

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    results = _json_ready(results)
    figures = {name: _file_digest(path.parent / name) for name in results.get("figures", {}).values()}
    document = {"key": key, "sha256": results_digest(results), "figure_sha256": figures, "results": results}
    return write_text(path, json.dumps(document, indent=1, sort_keys=True) + "\n")
