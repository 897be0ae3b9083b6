"""The one module that writes files: safe names, one output layout, atomic writes.

Every file the toolkit writes goes through here (the lowest layer, beside
:mod:`pptnc_proof.errors` and :mod:`pptnc_proof.paths`), so the guarantees
below hold for every command:

- **Safe names.** A file or directory name derived from user text (a scenario
  name, a figure kind) is reduced by :func:`safe_stem` to ASCII letters,
  digits and ``-_.``: never a path, never hidden, never empty, never ``.`` or
  ``..``, at most :data:`MAX_STEM` characters.
- **One layout.** Without ``--out`` a command writes into
  ``pptnc-runs/<command>/<scenario-stem>/`` (:func:`output_dir`); the
  resolved directory is checked to stay under the output root.
- **Atomic files.** Each file is written under a temporary name in its own
  directory, flushed, ``fsync``-ed and renamed over the target
  (``os.replace``), so a reader sees the old file or the new one, never half
  of one. A failed or interrupted write removes its temporary file.
- **Atomic runs.** :class:`RunOutputs` stages every file of one run under
  temporary names and renames them as a set in :meth:`RunOutputs.commit`,
  with Ctrl-C held back for the few milliseconds of the renames. The run's
  manifest ``<run>.manifest.json`` lists the set; files a previous run of the
  same name wrote and this one does not are removed, so a directory never
  mixes the record of one run with the figures of another.
- **One kind of error.** Every failure to write (read-only directory,
  ``--out`` naming a file, a full disk, ``/dev/full``) is an
  :class:`OutputError`, an :class:`~pptnc_proof.errors.InputError` (exit 2,
  one line naming the path and the reason).

:func:`committed_files` lists what this process has written, so an
interrupted command can say what it kept.
"""

import contextlib
import datetime
import errno
import functools
import hashlib
import importlib.util
import json
import os
import re
import signal
import tempfile
import threading
import unicodedata
from pathlib import Path

from pptnc_proof.errors import InputError

__all__ = [
    "OutputError",
    "DEFAULT_ROOT",
    "MAX_STEM",
    "safe_stem",
    "is_safe_name",
    "output_dir",
    "check_writable",
    "atomic_write",
    "atomic_write_bytes",
    "atomic_write_text",
    "figure_writer",
    "freeze_layout",
    "npz_writer",
    "csv_writer",
    "parquet_writer",
    "RunOutputs",
    "holding_interrupts",
    "commit_count",
    "committed_files",
    "source_fingerprint",
    "cache_root",
    "cached_json",
]

#: Default output root of every command (``pptnc-runs/<command>/<stem>/``).
DEFAULT_ROOT = Path("pptnc-runs")
#: Longest stem :func:`safe_stem` returns.
MAX_STEM = 80

_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")
_SAFE_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9._-]{0,199}")
_COMMITTED = []
_TEMP_SUFFIX = ".tmp"
#: Environment variable naming the folder of the result cache (:func:`cached_json`); ``off`` disables it.
CACHE_ENV = "PPTNC_CACHE_DIR"


class OutputError(InputError):
    """A file or directory cannot be written (exit 2, one line naming the path)."""

    default_code = "output"


def safe_stem(text, default="run", max_length=MAX_STEM):
    """A file-name stem from user text: ``[A-Za-z0-9._-]`` only, never hidden, never a path.

    Accented letters lose their accents (``"café"`` -> ``"cafe"``); every
    other run of characters outside the set becomes ``_``; leading dots,
    dashes and underscores are dropped (no hidden files, no option-like
    names). A stem longer than ``max_length`` is cut and ends in 8 hex digits
    of the SHA-256 of the whole text, so long names stay distinct.

    Parameters
    ----------
    text : str
        Usually a scenario name.
    default : str, optional
        Returned when nothing safe is left (``".."``, ``"/"``, ``""``).
    max_length : int, optional
        Upper bound on the length (>= 16).

    Returns
    -------
    str
        E.g. ``"paper-2dof"`` unchanged, ``"x/../../elsewhere"`` ->
        ``"x_.._.._elsewhere"`` (no separator, so no traversal), ``".."`` -> ``"run"``.
    """
    text = str(text)
    ascii_text = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode("ascii")
    stem = _UNSAFE.sub("_", ascii_text).lstrip("._-").rstrip(".")
    if not stem or set(stem) <= {"."}:
        return default
    if len(stem) > max_length:
        digest = hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest()[:8]
        stem = stem[:max_length - 9].rstrip(".") + "-" + digest
    return stem


def is_safe_name(name):
    """Whether ``name`` is a safe file name: ``[A-Za-z0-9._-]``, not hidden, at most 200 characters.

    Parameters
    ----------
    name : str

    Returns
    -------
    bool
    """
    return isinstance(name, str) and _SAFE_NAME.fullmatch(name) is not None


def _reason(error):
    """The one-line reason of an OSError (``strerror``, else the errno name)."""
    if error.strerror:
        return error.strerror
    return errno.errorcode.get(error.errno, str(error)) if error.errno else str(error)


def _describe(path):
    """What is at ``path``, without following a final symlink: ``None`` when nothing."""
    try:
        info = os.lstat(path)
    except FileNotFoundError:
        return None
    except OSError as error:
        raise OutputError(f"{path}: cannot inspect ({_reason(error)})") from None
    import stat

    if stat.S_ISLNK(info.st_mode):
        try:
            os.stat(path)
        except OSError as error:
            if error.errno == errno.ELOOP:
                return "a symlink loop"
            return "a dangling symlink"
        return "dir" if os.path.isdir(path) else "a symlink to a file"
    if stat.S_ISDIR(info.st_mode):
        return "dir"
    if stat.S_ISREG(info.st_mode):
        return "a file"
    return "a special file"


def check_writable(directory, option="--out"):
    """Create ``directory`` if needed and prove it writable; raise an OutputError otherwise.

    Called before a long computation, so that a read-only folder or an
    ``--out`` naming a file fails at once, not after the simulation.

    Parameters
    ----------
    directory : str or pathlib.Path
    option : str, optional
        How the user named it (for the message).

    Returns
    -------
    pathlib.Path
        The directory.

    Raises
    ------
    OutputError
        It exists and is not a directory, cannot be created, or a file cannot
        be created in it.
    """
    directory = Path(directory)
    kind = _describe(directory)
    if kind not in (None, "dir"):
        raise OutputError(f"{option} {directory}: exists and is {kind}, not a directory", code="bad-out")
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputError(f"{option} {directory}: cannot create the directory ({_reason(error)})",
                          code="bad-out") from None
    if not directory.is_dir():
        raise OutputError(f"{option} {directory}: not a directory", code="bad-out")
    try:
        fd, probe = tempfile.mkstemp(prefix=".pptnc-probe.", suffix=_TEMP_SUFFIX, dir=directory)
    except OSError as error:
        raise OutputError(f"{option} {directory}: cannot write there ({_reason(error)})", code="bad-out") from None
    os.close(fd)
    os.unlink(probe)
    return directory


def output_dir(out, command, stem, root=DEFAULT_ROOT):
    """The output directory of a command: ``out`` if given, else ``root/<command>/<stem>``.

    Parameters
    ----------
    out : str or pathlib.Path or None
        The user's ``--out`` (used as given).
    command : str
        The sub-command (``"simulate"``, ``"audit"``, ...).
    stem : str
        A :func:`safe_stem` (re-checked here).
    root : pathlib.Path, optional
        The default output root.

    Returns
    -------
    pathlib.Path
        An existing, writable directory.

    Raises
    ------
    OutputError
        Not writable (see :func:`check_writable`), or the default directory
        would resolve outside ``root`` (a symlink inside the root).
    """
    if out is not None:
        return check_writable(Path(out))
    if not (is_safe_name(stem) and is_safe_name(command)):
        raise OutputError(f"unsafe output name {stem!r}", code="bad-out")
    directory = Path(root) / command / stem
    check_writable(directory, option="output directory")
    resolved_root = Path(root).resolve()
    if not directory.resolve().is_relative_to(resolved_root):
        raise OutputError(f"output directory {directory} resolves to {directory.resolve()}, outside "
                          f"{resolved_root}", code="bad-out")
    return directory


@contextlib.contextmanager
def holding_interrupts():
    """Hold SIGINT back for the duration of the block (acted on when it ends).

    Used around the renames of :meth:`RunOutputs.commit`, so that Ctrl-C
    lands before or after the set of renames, never in the middle. While the
    block runs, SIGINT's Python handler only records the signal (Python runs
    handlers in the main thread, whichever thread the signal reached); when
    the block ends the previous handler is restored and called with it.
    Outside the main thread it does nothing.

    Yields
    ------
    None
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: caught.append((signum, frame)))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if caught:
            if callable(previous):
                previous(*caught[0])
            elif previous == signal.SIG_DFL:
                raise KeyboardInterrupt


def _fsync_dir(directory):
    """fsync a directory (its entries), ignoring file systems that refuse it."""
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _stage(path, write):
    """Write ``path``'s content under a temporary name beside it; return the temporary path.

    ``write(handle)`` receives a binary file handle. On any failure the
    temporary file is removed; an OSError becomes an :class:`OutputError`.
    """
    path = Path(path)
    if not is_safe_name(path.name):
        raise OutputError(f"refusing to write an unsafe file name {path.name!r}", code="bad-out")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=_TEMP_SUFFIX, dir=path.parent)
    except OSError as error:
        raise OutputError(f"cannot write {path} ({_reason(error)})", code="write-failed") from None
    try:
        with os.fdopen(fd, "wb") as handle:
            write(handle)
            handle.flush()
            os.fsync(handle.fileno())
    except BaseException as error:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(error, OSError):
            raise OutputError(f"cannot write {path} ({_reason(error)})", code="write-failed") from None
        raise
    return Path(tmp)


def atomic_write(path, write):
    """Write one file atomically: temporary name in the same directory, fsync, ``os.replace``.

    Parameters
    ----------
    path : str or pathlib.Path
        The target; its name must be a :func:`safe_stem` (with suffix).
    write : callable
        ``write(handle)`` writes the content to a binary file handle (see
        :func:`figure_writer`, :func:`npz_writer`, :func:`csv_writer`,
        :func:`parquet_writer`).

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    OutputError
        The file cannot be written (the target is left as it was).
    """
    path = Path(path)
    tmp = _stage(path, write)
    try:
        os.replace(tmp, path)
    except OSError as error:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise OutputError(f"cannot write {path} ({_reason(error)})", code="write-failed") from None
    _fsync_dir(path.parent)
    _COMMITTED.append(str(path))
    return path


def atomic_write_bytes(path, data):
    """Write bytes atomically (see :func:`atomic_write`).

    Parameters
    ----------
    path : str or pathlib.Path
    data : bytes

    Returns
    -------
    pathlib.Path
    """
    return atomic_write(path, lambda handle: handle.write(data))


def atomic_write_text(path, text):
    """Write UTF-8 text atomically (see :func:`atomic_write`).

    Parameters
    ----------
    path : str or pathlib.Path
    text : str

    Returns
    -------
    pathlib.Path
    """
    return atomic_write_bytes(path, text.encode("utf-8"))


def figure_writer(figure, fmt, **options):
    """A writer that saves a matplotlib figure in format ``fmt`` (``"pdf"``, ``"png"``).

    Parameters
    ----------
    figure : matplotlib.figure.Figure
    fmt : str
    **options
        Passed to ``savefig`` (``dpi``, ``metadata``, ``bbox_inches``).

    Returns
    -------
    callable
    """
    def write(handle):
        """Save the figure into ``handle``; its layout, now computed, is kept for the next format."""
        figure.savefig(handle, format=fmt, **options)
        freeze_layout(figure)

    return write


def freeze_layout(figure):
    """Keep a drawn figure's layout (constrained or tight) instead of recomputing it at every save.

    The layout engine places the axes from the extents of every tick label, which is most of the cost of a
    save; once one save has placed them, the next format (PNG after PDF) reuses the positions.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
    """
    engine = figure.get_layout_engine()
    if engine is not None and type(engine).__name__ != "PlaceHolderLayoutEngine":
        figure.set_layout_engine("none")


def npz_writer(arrays):
    """A writer of a compressed ``.npz`` archive.

    Parameters
    ----------
    arrays : dict of str to array_like

    Returns
    -------
    callable
    """
    def write(handle):
        """Save the archive into ``handle``."""
        import numpy as np

        np.savez_compressed(handle, **arrays)

    return write


def csv_writer(header, rows):
    """A writer of a CSV table (UTF-8, RFC 4180 quoting; floats as ``repr``).

    Parameters
    ----------
    header : sequence of str
    rows : iterable of sequence

    Returns
    -------
    callable
    """
    def write(handle):
        """Write the table into ``handle``."""
        import csv
        import io

        text = io.TextIOWrapper(handle, encoding="utf-8", newline="")
        writer = csv.writer(text)
        writer.writerow(header)
        writer.writerows(rows)
        text.flush()
        text.detach()

    return write


def parquet_writer(table):
    """A writer of a pyarrow table as Parquet.

    Parameters
    ----------
    table : pyarrow.Table

    Returns
    -------
    callable
    """
    def write(handle):
        """Write the table into ``handle``."""
        import pyarrow.parquet as pq

        pq.write_table(table, handle)

    return write


class RunOutputs:
    """The files of one run, staged under temporary names and renamed as a set.

    Use as a context manager: leaving the block by an exception (including
    Ctrl-C) before :meth:`commit` removes every staged file and leaves the
    directory as it was.

    Parameters
    ----------
    directory : pathlib.Path
        An existing writable directory (:func:`output_dir`).
    run : str
        Name of the run (a :func:`safe_stem`): the manifest is
        ``<run>.manifest.json``.
    command : str, optional
        Recorded in the manifest.

    Examples
    --------
    >>> with RunOutputs(directory, "paper-2dof-digital") as run:   # doctest: +SKIP
    ...     run.add("paper-2dof-digital.npz", npz_writer(arrays))
    ...     files = run.commit()
    """

    def __init__(self, directory, run, command=None):
        self.directory = Path(directory)
        self.run = safe_stem(run)
        self.command = command
        self._staged = {}
        self.committed = []

    @property
    def manifest(self):
        """The manifest file of this run.

        Returns
        -------
        pathlib.Path
        """
        return self.directory / f"{self.run}.manifest.json"

    def add(self, name, write):
        """Stage one file.

        Parameters
        ----------
        name : str
            File name inside the directory (must pass :func:`is_safe_name`).
        write : callable
            ``write(handle)``, see :func:`atomic_write`.

        Returns
        -------
        pathlib.Path
            The final path the file will have.
        """
        final = self.directory / name
        if final in self._staged:
            self._discard_one(final)
        self._staged[final] = _stage(final, write)
        return final

    def add_text(self, name, text):
        """Stage a UTF-8 text file.

        Parameters
        ----------
        name : str
        text : str

        Returns
        -------
        pathlib.Path
        """
        data = text.encode("utf-8")
        return self.add(name, lambda handle: handle.write(data))

    def staged(self):
        """The final paths of the files staged so far.

        Returns
        -------
        list of pathlib.Path
        """
        return list(self._staged)

    def commit(self):
        """Rename every staged file into place, write the manifest, drop stale files.

        Returns
        -------
        list of str
            The files of the run (the manifest last).

        Raises
        ------
        OutputError
            A rename failed (the files already renamed stay; the manifest is not written).
        """
        previous = self._previous_files()
        finals = [str(path) for path in self._staged]
        manifest = {"run": self.run, "command": self.command, "files": [Path(p).name for p in finals],
                    "written": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")}
        self._staged[self.manifest] = _stage(self.manifest,
                                             lambda handle: handle.write(json.dumps(manifest, indent=1).encode()))
        with holding_interrupts():
            for final, tmp in list(self._staged.items()):
                try:
                    os.replace(tmp, final)
                except OSError as error:
                    self.discard()
                    raise OutputError(f"cannot write {final} ({_reason(error)})", code="write-failed") from None
                del self._staged[final]
                self.committed.append(str(final))
                _COMMITTED.append(str(final))
            for name in previous - {Path(p).name for p in self.committed}:
                with contextlib.suppress(OSError):
                    (self.directory / name).unlink()
            _fsync_dir(self.directory)
        return list(self.committed)

    def _previous_files(self):
        """Names listed by the manifest of the previous run of this name (safe names only)."""
        try:
            data = json.loads(self.manifest.read_text(encoding="utf-8"))
            names = data["files"]
        except (OSError, ValueError, KeyError, TypeError):
            return set()
        return {name for name in names if is_safe_name(name)}

    def _discard_one(self, final):
        """Remove one staged temporary file."""
        tmp = self._staged.pop(final)
        with contextlib.suppress(OSError):
            os.unlink(tmp)

    def discard(self):
        """Remove every staged (not yet committed) file."""
        for final in list(self._staged):
            self._discard_one(final)

    def __enter__(self):
        """Enter the block.

        Returns
        -------
        RunOutputs
        """
        return self

    def __exit__(self, kind, value, traceback):
        """Discard what was staged but not committed."""
        self.discard()
        return False


def commit_count():
    """How many writes this process has committed through this module (a mark for :func:`committed_files`).

    Returns
    -------
    int
    """
    return len(_COMMITTED)


def committed_files(since=0):
    """The files this process has written through this module, each once, in the order of their first write.

    Parameters
    ----------
    since : int, optional
        A :func:`commit_count` taken earlier: only the writes after it (a file rewritten after the mark,
        e.g. a figure saved again rasterised, is listed once).

    Returns
    -------
    list of str
    """
    return list(dict.fromkeys(_COMMITTED[since:]))


@functools.lru_cache(maxsize=1)
def source_fingerprint():
    """SHA-256 of the toolkit's own code and data (``lemmas`` and ``pptnc_proof``).

    Caches (the report's results, a sweep's fragments) record it, so results
    computed by other code are recomputed rather than reused.

    Returns
    -------
    str
        Hex digest over the relative paths and bytes of every ``.py`` file
        and of the arm models (``data/*.urdf``) of both packages, in sorted
        order (documentation and templates do not change results).
    """
    digest = hashlib.sha256()
    for package in ("lemmas", "pptnc_proof"):
        spec = importlib.util.find_spec(package)
        if spec is None or spec.origin is None:
            continue
        root = Path(spec.origin).resolve().parent
        files = sorted(list(root.rglob("*.py")) + list((root / "data").glob("*.urdf")))
        for path in files:
            if "__pycache__" in path.parts:
                continue
            digest.update(f"{package}/{path.relative_to(root).as_posix()}".encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


def cache_root():
    """The folder of the toolkit's result cache, or None when it is switched off.

    ``$PPTNC_CACHE_DIR`` if set (``off``: no cache), else ``$XDG_CACHE_HOME/pptnc-proof``, else
    ``~/.cache/pptnc-proof``.

    Returns
    -------
    pathlib.Path or None
    """
    chosen = os.environ.get(CACHE_ENV)
    if chosen is not None:
        return None if chosen.strip().lower() in ("", "off", "0", "no") else Path(chosen)
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "pptnc-proof"


def _digest(value):
    return hashlib.sha256(json.dumps(value, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def cached_json(kind, inputs, compute, store=None):
    """A JSON-serialisable result, reused from the cache when every input and the code are unchanged.

    The key is the SHA-256 of ``kind``, ``inputs`` and :func:`source_fingerprint` (the bytes of every source
    file of the toolkit); the entry stores that whole record and the digest of the value, and is reused only
    when both match what is asked now (a truncated, edited or colliding entry is recomputed and replaced).
    Entries are written atomically; a cache that cannot be written is not an error (the value is returned,
    nothing is stored), and cache files are not listed among a command's outputs.

    Parameters
    ----------
    kind : str
        A safe stem naming the kind of result (its subfolder).
    inputs : dict
        JSON-serialisable: everything besides the code that the result depends on (options, library versions).
    compute : callable
        ``compute()`` returns the JSON-serialisable value when it is not cached.
    store : callable, optional
        ``store(value)`` False keeps a computed value out of the cache (a result that is not final, such
        as one a time limit left undecided).

    Returns
    -------
    value : object
        ``compute()``'s value after a JSON round trip (lists for tuples), computed or reused alike.
    reused : bool
        True when it came from the cache.
    """
    record = {"kind": kind, "inputs": inputs, "code": source_fingerprint()}
    key = _digest(record)
    root = cache_root()
    path = None if root is None else root / safe_stem(kind) / f"{key}.json"
    if path is not None:
        try:
            entry = json.loads(path.read_text(encoding="utf-8"))
            if entry["record"] == json.loads(json.dumps(record)) and entry["digest"] == _digest(entry["value"]):
                return entry["value"], True
        except (OSError, ValueError, KeyError, TypeError):
            pass
    value = json.loads(json.dumps(compute()))  # the value a later reuse returns, so both runs see the same
    if path is not None and (store is None or store(value)):
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            text = json.dumps({"record": record, "digest": _digest(value), "value": value}, sort_keys=True)
            os.replace(_stage(path, lambda handle: handle.write(text.encode("utf-8"))), path)
        except (OSError, OutputError):
            pass
    return value, False
