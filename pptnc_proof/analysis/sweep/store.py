"""The on-disk layout of a sweep: result fragments (for resume) and the final tables.

Layout of ``--out DIR``::

    DIR/fragments/check-<key>.parquet     one row: a grid point's checker verdict
    DIR/fragments/simulate-<key>.parquet  one row per initial state of one task
    DIR/points.parquet, DIR/points.csv    one row per grid point (the main table)
    DIR/samples.parquet, DIR/samples.csv  one row per (grid point, initial state)
    DIR/*.png, DIR/*.pdf                  the plots

    DIR/sweep.lock                        held while a sweep runs (pid, host)

Each fragment's name is the hash of every input of its task
(:class:`pptnc_proof.analysis.sweep.tasks.SweepTask` ``key``), so a re-run with the
same ``--out`` skips the tasks whose fragment exists, and a run whose inputs
changed (another scenario, seed, tolerance, sample count) cannot pick up stale
results. A fragment is not trusted for its name: it carries its task key,
parameters, the code fingerprint and the SHA-256 of its content, and
:class:`FragmentStore` reuses it only when all of them check out (a
truncated, empty, foreign or edited fragment is recomputed, and the store
says which and why). Fragments are written through :mod:`pptnc_proof.output`
(temporary name, fsync, rename), so an interrupted write never leaves a
truncated fragment. The provenance of the final tables (version, file hash,
seed, grid, conventions) is stored in their Parquet schema metadata under
the key ``pptnc``. A :class:`DirectoryLock` keeps two sweeps out of one directory.

The campaign's resume contract needs fragments written as tasks finish, not
only by the CLI at the end, so the campaign saves them through this module.
"""

import hashlib
import json
import os
from pathlib import Path

import numpy as np

from pptnc_proof.version import __version__
from pptnc_proof.output import OutputError, atomic_write, check_writable, parquet_writer, source_fingerprint

__all__ = [
    "PROVENANCE_KEY",
    "FRAGMENT_KEY",
    "FragmentStore",
    "DirectoryLock",
    "columns_to_table",
    "table_to_columns",
    "content_digest",
    "write_table",
    "read_provenance",
]

#: Key of the provenance JSON in the Parquet schema metadata.
PROVENANCE_KEY = b"pptnc"
#: Key of a fragment's own metadata (kind, task key, parameters, code fingerprint, content SHA-256).
FRAGMENT_KEY = b"pptnc-fragment"


def columns_to_table(columns, provenance=None):
    """A pyarrow table from a dict of equal-length columns.

    Parameters
    ----------
    columns : dict of array_like
        Column name to values (numbers, booleans or strings).
    provenance : dict, optional
        JSON-serialisable metadata stored under :data:`PROVENANCE_KEY`.

    Returns
    -------
    pyarrow.Table
    """
    import pyarrow as pa

    arrays = {name: pa.array(_plain(values)) for name, values in columns.items()}
    table = pa.table(arrays)
    if provenance is not None:
        table = table.replace_schema_metadata({PROVENANCE_KEY: json.dumps(provenance, default=str)})
    return table


def table_to_columns(table):
    """The columns of a pyarrow table as numpy arrays (strings as object arrays).

    Parameters
    ----------
    table : pyarrow.Table

    Returns
    -------
    dict of numpy.ndarray
    """
    return {name: table.column(name).to_numpy(zero_copy_only=False) for name in table.column_names}


def write_table(table, path_stem):
    """Write a table as ``<stem>.parquet`` and ``<stem>.csv`` (each atomically).

    Parameters
    ----------
    table : pyarrow.Table
    path_stem : str or pathlib.Path
        Path without suffix.

    Returns
    -------
    list of str
        The two files written.
    """
    stem = Path(path_stem)
    parquet, csv = stem.with_suffix(".parquet"), stem.with_suffix(".csv")
    atomic_write(parquet, parquet_writer(table))
    atomic_write(csv, _csv_writer(table))
    return [str(parquet), str(csv)]


def _csv_writer(table):
    """A writer of a pyarrow table as CSV."""
    def write(handle):
        """Write the table into ``handle``."""
        import pyarrow.csv as pacsv

        pacsv.write_csv(table, handle)

    return write


def read_provenance(path):
    """The provenance dict stored in a Parquet file by this module.

    Parameters
    ----------
    path : str or pathlib.Path

    Returns
    -------
    dict
        Empty when the file carries none.
    """
    import pyarrow.parquet as pq

    metadata = pq.read_schema(path).metadata or {}
    raw = metadata.get(PROVENANCE_KEY)
    return json.loads(raw) if raw else {}


def content_digest(table):
    """SHA-256 of a table's column names, types and values (not its metadata).

    Parameters
    ----------
    table : pyarrow.Table

    Returns
    -------
    str
    """
    digest = hashlib.sha256()
    for name in table.column_names:
        column = table.column(name)
        digest.update(json.dumps([name, str(column.type)]).encode())
        digest.update(json.dumps(column.to_pylist(), default=repr).encode())
    return digest.hexdigest()


class FragmentStore:
    """Result fragments of a sweep under ``DIR/fragments``, keyed by task hash, verified on reuse.

    Every fragment carries, in its Parquet metadata under
    :data:`FRAGMENT_KEY`, its kind, its task key, the task's parameters, the
    toolkit's code fingerprint (:func:`pptnc_proof.output.source_fingerprint`)
    and the SHA-256 of its columns (:func:`content_digest`). A fragment is
    reused only when it can be read and all of these match; otherwise it is
    counted in :attr:`rejected` with the reason, and its task is computed
    again (its file is replaced when the new result is saved).

    Parameters
    ----------
    out_dir : str or pathlib.Path
        The sweep's ``--out`` directory (created when missing).
    fingerprint : str, optional
        Code fingerprint to require (default: this toolkit's).

    Attributes
    ----------
    rejected : dict of str to str
        File name -> why the fragment found there was not reused (in this
        run; the entry stays after the task is computed again and saved).
    recomputed : set of str
        The rejected fragments whose task was computed again and saved.

    Raises
    ------
    pptnc_proof.output.OutputError
        If ``out_dir`` exists and is not a directory, or cannot be written.
    """

    def __init__(self, out_dir, fingerprint=None):
        self.out_dir = check_writable(Path(out_dir))
        self.fragments = check_writable(self.out_dir / "fragments")
        self.fingerprint = fingerprint or source_fingerprint()
        self.rejected = {}
        self.recomputed = set()
        self._verified = {}

    def path(self, kind, key):
        """The fragment file of a task.

        Parameters
        ----------
        kind : str
            ``"check"``, ``"simulate"`` or ``"audit"``.
        key : str
            The task's hash.

        Returns
        -------
        pathlib.Path
        """
        return self.fragments / f"{kind}-{key}.parquet"

    def _read(self, kind, key):
        """The verified columns of a fragment, or None (recording why in :attr:`rejected`)."""
        import pyarrow.parquet as pq

        path = self.path(kind, key)
        if not path.exists():
            return None
        try:
            table = pq.read_table(path)
            meta = json.loads((table.schema.metadata or {})[FRAGMENT_KEY])
        except KeyError:
            return self._reject(path, "carries no fragment metadata (not written by this version)")
        except Exception as error:  # noqa: BLE001 -- pyarrow raises several types for damaged files
            return self._reject(path, f"unreadable ({type(error).__name__}: {str(error)[:80]})")
        if not isinstance(meta, dict):
            return self._reject(path, "damaged metadata")
        if meta.get("kind") != kind or meta.get("key") != key:
            return self._reject(path, f"belongs to another task ({meta.get('kind')}-{str(meta.get('key'))[:12]})")
        if meta.get("code") != self.fingerprint:
            return self._reject(path, "computed by other code (code fingerprint differs)")
        if meta.get("content_sha256") != content_digest(table):
            return self._reject(path, "content does not match its SHA-256 (edited or corrupted)")
        return table_to_columns(table.replace_schema_metadata(None))

    def _reject(self, path, reason):
        """Record a fragment that is not reused."""
        self.rejected[path.name] = reason
        return None

    def _lookup(self, kind, key):
        """Verified columns, read once per run."""
        if (kind, key) not in self._verified:
            self._verified[(kind, key)] = self._read(kind, key)
        return self._verified[(kind, key)]

    def has(self, kind, key):
        """Whether the task's fragment exists and passes verification.

        Parameters
        ----------
        kind : str
        key : str

        Returns
        -------
        bool
        """
        return self._lookup(kind, key) is not None

    def save(self, kind, key, columns, parameters=None):
        """Write a task's result columns as its fragment (atomically), with its metadata.

        Parameters
        ----------
        kind : str
        key : str
        columns : dict of array_like
        parameters : dict, optional
            The task's inputs (JSON-serialisable), stored for reference.
        """
        table = columns_to_table(columns)
        meta = {"kind": kind, "key": key, "parameters": parameters or {}, "code": self.fingerprint,
                "version": __version__, "content_sha256": content_digest(table)}
        table = table.replace_schema_metadata({FRAGMENT_KEY: json.dumps(meta, default=str)})
        atomic_write(self.path(kind, key), parquet_writer(table))
        if self.path(kind, key).name in self.rejected:
            self.recomputed.add(self.path(kind, key).name)
        self._verified[(kind, key)] = table_to_columns(table.replace_schema_metadata(None))

    def load(self, kind, key):
        """A task's verified result columns.

        Parameters
        ----------
        kind : str
        key : str

        Returns
        -------
        dict of numpy.ndarray

        Raises
        ------
        KeyError
            The fragment is missing or failed verification (check :meth:`has` first).
        """
        columns = self._lookup(kind, key)
        if columns is None:
            raise KeyError(f"{kind}-{key}")
        return dict(columns)

    def lock(self, command="pptnc sweep"):
        """A lock on the output directory for the duration of a run.

        Parameters
        ----------
        command : str, optional
            Recorded in the lock file.

        Returns
        -------
        DirectoryLock
        """
        return DirectoryLock(self.out_dir, command)


class DirectoryLock:
    """An exclusive lock on a sweep's output directory: ``DIR/sweep.lock``.

    Taken with ``O_CREAT | O_EXCL`` (atomic on local file systems); the file
    holds the holder's pid, host name, start time and command. A lock left by
    a process that no longer runs on this host is stale: it is removed and
    :attr:`stale` says whose it was. A live holder, or one on another host
    (whose liveness cannot be checked), makes :meth:`acquire` raise an
    :class:`~pptnc_proof.output.OutputError` naming it (exit 2).

    Parameters
    ----------
    directory : pathlib.Path
    command : str
        What holds the lock (recorded for others to see).
    """

    def __init__(self, directory, command="pptnc sweep"):
        self.path = Path(directory) / "sweep.lock"
        self.command = command
        self.stale = None
        self._held = False

    def _holder(self):
        """The lock file's content, or None when unreadable."""
        try:
            data = json.loads(self.path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        return data if isinstance(data, dict) else None

    def acquire(self):
        """Take the lock.

        Returns
        -------
        DirectoryLock

        Raises
        ------
        pptnc_proof.output.OutputError
            Another live sweep holds it (or one on another host).
        """
        import datetime
        import socket

        record = {"pid": os.getpid(), "host": socket.gethostname(), "command": self.command,
                  "started": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")}
        for _ in range(3):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                holder = self._holder()
                if holder is not None and not self._is_stale(holder):
                    raise OutputError(
                        f"{self.path.parent} is in use by another sweep (pid {holder.get('pid')} on host "
                        f"{holder.get('host')}, started {holder.get('started')}); wait for it, or use another "
                        f"--out; if no such process runs, delete {self.path}", code="locked") from None
                self.stale = holder or {"pid": None, "host": None}
                self.path.unlink(missing_ok=True)
                continue
            except OSError as error:
                raise OutputError(f"cannot lock {self.path.parent} ({error.strerror})", code="bad-out") from None
            with os.fdopen(fd, "w", encoding="utf-8") as handle:
                json.dump(record, handle)
            self._held = True
            return self
        raise OutputError(f"cannot lock {self.path.parent}: the lock file keeps reappearing", code="locked")

    @staticmethod
    def _is_stale(holder):
        """A holder on this host whose process no longer runs (an unreadable lock is stale too)."""
        import socket

        pid = holder.get("pid")
        if holder.get("host") != socket.gethostname():
            return False
        if not isinstance(pid, int) or pid <= 0:
            return True
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        except PermissionError:
            return False
        return False

    def release(self):
        """Remove the lock file (only if this object holds it)."""
        if self._held:
            holder = self._holder()
            if holder is None or holder.get("pid") == os.getpid():
                self.path.unlink(missing_ok=True)
            self._held = False

    def __enter__(self):
        """Acquire the lock.

        Returns
        -------
        DirectoryLock
        """
        return self.acquire()

    def __exit__(self, kind, value, traceback):
        """Release the lock."""
        self.release()
        return False


def _plain(values):
    """Values as a list pyarrow accepts (numpy scalars unwrapped, NaN kept)."""
    if isinstance(values, np.ndarray):
        return values.tolist()
    return [value.item() if isinstance(value, np.generic) else value for value in values]
