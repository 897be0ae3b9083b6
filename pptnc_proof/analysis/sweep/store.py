"""The on-disk layout of a sweep: result fragments (for resume) and the final tables.

Layout of ``--out DIR``::

    DIR/fragments/check-<key>.parquet     one row: a grid point's checker verdict
    DIR/fragments/simulate-<key>.parquet  one row per initial state of one task
    DIR/points.parquet, DIR/points.csv    one row per grid point (the main table)
    DIR/samples.parquet, DIR/samples.csv  one row per (grid point, initial state)
    DIR/*.png, DIR/*.pdf                  the plots

Each fragment's name is the hash of every input of its task
(:class:`pptnc_proof.analysis.sweep.tasks.SweepTask` ``key``), so a re-run with the
same ``--out`` skips the tasks whose fragment exists, and a run whose inputs
changed (another scenario, seed, tolerance, sample count) cannot pick up stale
results. Fragments are written to a temporary name and renamed, so an
interrupted write never leaves a truncated fragment. The provenance (version,
file hash, seed, grid, conventions) is stored in the Parquet schema metadata
under the key ``pptnc``.

This is the one module of :mod:`pptnc_proof.analysis.sweep` that touches files: the
campaign's resume contract needs its fragments written as tasks
finish, not only by the CLI at the end.
"""

import json
import os
from pathlib import Path

import numpy as np

from pptnc_proof.errors import InputError

__all__ = [
    "PROVENANCE_KEY",
    "FragmentStore",
    "columns_to_table",
    "table_to_columns",
    "write_table",
    "read_provenance",
]

#: Key of the provenance JSON in the Parquet schema metadata.
PROVENANCE_KEY = b"pptnc"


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
    """Write a table as ``<stem>.parquet`` and ``<stem>.csv``.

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
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    stem = Path(path_stem)
    parquet, csv = stem.with_suffix(".parquet"), stem.with_suffix(".csv")
    _atomic(parquet, lambda tmp: pq.write_table(table, tmp))
    _atomic(csv, lambda tmp: pacsv.write_csv(table, tmp))
    return [str(parquet), str(csv)]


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


class FragmentStore:
    """Result fragments of a sweep under ``DIR/fragments``, keyed by task hash.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        The sweep's ``--out`` directory (created when missing).

    Raises
    ------
    InputError
        If ``out_dir`` exists and is not a directory, or cannot be created.
    """

    def __init__(self, out_dir):
        self.out_dir = Path(out_dir)
        self.fragments = self.out_dir / "fragments"
        if self.out_dir.exists() and not self.out_dir.is_dir():
            raise InputError(f"--out {self.out_dir}: exists and is not a directory", code="bad-out")
        try:
            self.fragments.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise InputError(f"--out {self.out_dir}: cannot create ({error.strerror})", code="bad-out") from None

    def path(self, kind, key):
        """The fragment file of a task.

        Parameters
        ----------
        kind : str
            ``"check"`` or ``"simulate"``.
        key : str
            The task's hash.

        Returns
        -------
        pathlib.Path
        """
        return self.fragments / f"{kind}-{key}.parquet"

    def has(self, kind, key):
        """Whether the task's fragment exists (the task is finished).

        Parameters
        ----------
        kind : str
        key : str

        Returns
        -------
        bool
        """
        return self.path(kind, key).exists()

    def save(self, kind, key, columns):
        """Write a task's result columns as its fragment (atomically).

        Parameters
        ----------
        kind : str
        key : str
        columns : dict of array_like
        """
        import pyarrow.parquet as pq

        table = columns_to_table(columns)
        _atomic(self.path(kind, key), lambda tmp: pq.write_table(table, tmp))

    def load(self, kind, key):
        """A task's result columns.

        Parameters
        ----------
        kind : str
        key : str

        Returns
        -------
        dict of numpy.ndarray
        """
        import pyarrow.parquet as pq

        return table_to_columns(pq.read_table(self.path(kind, key)))


def _plain(values):
    """Values as a list pyarrow accepts (numpy scalars unwrapped, NaN kept)."""
    if isinstance(values, np.ndarray):
        return values.tolist()
    return [value.item() if isinstance(value, np.generic) else value for value in values]


def _atomic(path, write):
    """Call ``write(tmp)`` then rename ``tmp`` to ``path``."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    write(str(tmp))
    os.replace(tmp, path)
