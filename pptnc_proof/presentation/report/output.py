"""Files of a report: safe file names, figure files and the cached results.

This is the one module of the report package that writes files (the
``.tex``, the figure PDFs and the cache); it is called by
:func:`pptnc_proof.presentation.report.build_report`, whose only caller is ``pptnc report``.

Cache. The results of one variant (check, audit JSON, metrics, figure names,
provenance) are stored as ``<stem>.results.json`` next to the report, keyed by
the parameter file's SHA-256, the Monte Carlo samples and seed, and the
toolkit version. A second ``pptnc report`` with the same file and options
reuses them (when every figure file is still there) instead of re-running the
simulation and the audit; any change of the file or options recomputes.
"""

import functools
import hashlib
import json
import math
import re
from pathlib import Path

__all__ = ["RASTER_ABOVE_BYTES", "RASTER_DPI", "safe_stem", "cache_key", "source_fingerprint", "save_figures", "write_text", "load_cached", "store_cached"]

_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")


def safe_stem(name):
    """A file-name stem made of ``[A-Za-z0-9._-]`` only (never a path, never hidden).

    Parameters
    ----------
    name : str
        Usually a scenario name (user text).

    Returns
    -------
    str
        E.g. ``"paper-2dof"`` unchanged; ``"\\\\input{/etc/passwd}"`` becomes
        ``"input_etc_passwd"``; empty results become ``"report"``.
    """
    stem = _UNSAFE.sub("_", str(name)).strip("._-")
    return stem[:80] or "report"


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
        ``{"sha256", "samples", "seed", "version", "code"}``; ``code`` is
        :func:`source_fingerprint`, so results computed by other code (an
        edited simulator, say) are never reused under the same version.
    """
    from pptnc_proof import __version__

    return {"sha256": scenario.sha256, "samples": int(samples), "seed": int(seed), "version": __version__,
            "code": source_fingerprint()}


@functools.lru_cache(maxsize=1)
def source_fingerprint():
    """SHA-256 of the toolkit's own source and data files (``lemmas`` and ``pptnc_proof``).

    Returns
    -------
    str
        Hex digest over the relative paths and bytes of every ``.py`` file and
        of the arm models (``pptnc_proof/data/*.urdf``), in sorted order.
    """
    import lemmas
    import pptnc_proof

    digest = hashlib.sha256()
    for package in (lemmas, pptnc_proof):
        root = Path(package.__file__).resolve().parent
        files = sorted(list(root.rglob("*.py")) + list((root / "data").glob("*.urdf")))
        for path in files:
            if "__pycache__" in path.parts:
                continue
            digest.update(f"{package.__name__}/{path.relative_to(root).as_posix()}".encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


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
    """One PDF save without time stamps (reproducible bytes)."""
    figure.savefig(path, format="pdf", bbox_inches="tight", dpi=RASTER_DPI,
                   metadata={"CreationDate": None, "ModDate": None})


def save_figures(figures, directory, stem):
    """Save matplotlib figures as PDF files ``<stem>-<kind>.pdf``.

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
        A :func:`safe_stem`.

    Returns
    -------
    dict of str to str
        Figure kind -> file name (relative to ``directory``).
    """
    names = {}
    for kind, figure in figures.items():
        name = f"{stem}-{safe_stem(kind)}.pdf"
        path = Path(directory) / name
        _save_pdf(figure, path)
        if path.stat().st_size > RASTER_ABOVE_BYTES:
            _rasterize_data(figure)
            _save_pdf(figure, path)
        names[kind] = name
    return names


def write_text(path, text):
    """Write a text file (UTF-8).

    Parameters
    ----------
    path : pathlib.Path
    text : str

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    path.write_text(text, encoding="utf-8")
    return path


def _json_ready(value):
    """Non-finite floats become None, tuples lists (recursively)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    return value


def load_cached(path, key):
    """The cached results at ``path`` if their key is ``key`` and their figures exist.

    Parameters
    ----------
    path : pathlib.Path
        The ``<stem>.results.json`` file.
    key : dict
        :func:`cache_key` of the current run.

    Returns
    -------
    dict or None
        The stored results, or None (missing, unreadable, other key, figure missing).
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("key") != key:
        return None
    figures = data.get("figures", {})
    if not all((path.parent / name).exists() for name in figures.values()):
        return None
    return data


def store_cached(path, key, results):
    """Store a variant's results with their key.

    Parameters
    ----------
    path : pathlib.Path
    key : dict
    results : dict
        JSON-ready results (check, audit, metrics, figures, ...).

    Returns
    -------
    pathlib.Path
    """
    return write_text(path, json.dumps(_json_ready({"key": key, **results}), indent=1, sort_keys=True) + "\n")
