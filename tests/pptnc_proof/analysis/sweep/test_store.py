"""pptnc_proof.analysis.sweep.store: fragments are verified before reuse; the directory is locked."""

import json
import os
import shutil
import socket
import subprocess
import sys

import numpy as np
import pytest

from pptnc_proof.analysis.sweep.store import DirectoryLock, FragmentStore
from pptnc_proof.output import OutputError

COLUMNS = {"sample": np.arange(4), "settling_time": np.array([0.5, 1.25, np.inf, np.nan]),
           "label": np.array(["a", "b", "c", "d"], dtype=object), "met": np.array([True, False, True, False])}


def _equal(a, b):
    """Two column dicts hold the same values (NaN equal to NaN)."""
    if set(a) != set(b):
        return False
    for key in a:
        x, y = np.asarray(a[key]), np.asarray(b[key])
        if x.dtype.kind == "f":
            if not np.array_equal(x, y.astype(float), equal_nan=True):
                return False
        elif list(x) != list(y):
            return False
    return True


@pytest.fixture
def store(tmp_path):
    """A store with one saved fragment ``simulate-k1``."""
    store = FragmentStore(tmp_path)
    store.save("simulate", "k1", COLUMNS, parameters={"point": {"k1": 0.3}, "start": 0, "count": 4})
    return store


def _fresh(store):
    """A new store on the same directory (nothing verified yet), as a resumed run sees it."""
    return FragmentStore(store.out_dir, fingerprint=store.fingerprint)


def test_round_trip_and_metadata(store):
    """A saved fragment is reused by a new run, with its task key, parameters, code and content hash."""
    again = _fresh(store)
    assert again.has("simulate", "k1") and _equal(again.load("simulate", "k1"), COLUMNS)
    import pyarrow.parquet as pq

    meta = json.loads(pq.read_schema(store.path("simulate", "k1")).metadata[b"pptnc-fragment"])
    assert meta["key"] == "k1" and meta["kind"] == "simulate" and meta["parameters"]["point"] == {"k1": 0.3}
    assert meta["code"] == store.fingerprint and len(meta["content_sha256"]) == 64
    assert again.rejected == {}


@pytest.mark.parametrize("damage, reason", [
    (lambda p: p.write_bytes(p.read_bytes()[: len(p.read_bytes()) // 2]), "unreadable"),
    (lambda p: p.write_bytes(b""), "unreadable"),
    (lambda p: p.write_bytes(b"PAR1 not really parquet PAR1"), "unreadable"),
])
def test_truncated_or_empty_fragments_are_recomputed_not_a_traceback(store, damage, reason):
    """A truncated, empty or garbage fragment is not reused; the store says why."""
    damage(store.path("simulate", "k1"))
    again = _fresh(store)
    assert not again.has("simulate", "k1")
    assert reason in again.rejected["simulate-k1.parquet"]
    with pytest.raises(KeyError):
        again.load("simulate", "k1")


def test_fragment_of_another_task_is_not_reused(store):
    """A fragment copied over another task's name is recognised by the key it carries."""
    shutil.copy(store.path("simulate", "k1"), store.path("simulate", "k2"))
    again = _fresh(store)
    assert not again.has("simulate", "k2") and "another task" in again.rejected["simulate-k2.parquet"]
    assert again.has("simulate", "k1")


def test_other_code_and_legacy_fragments_are_not_reused(store, tmp_path):
    """A fragment computed by other code, or without the metadata (an older version), is recomputed."""
    other = FragmentStore(store.out_dir, fingerprint="0" * 64)
    assert not other.has("simulate", "k1") and "other code" in other.rejected["simulate-k1.parquet"]
    import pyarrow as pa
    import pyarrow.parquet as pq

    pq.write_table(pa.table({"sample": [0, 1]}), store.path("simulate", "old"))
    assert not _fresh(store).has("simulate", "old")


def test_edited_content_is_caught_by_its_hash(store):
    """Changing a value while keeping the metadata (as a careful forger would) fails the content hash."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = store.path("simulate", "k1")
    table = pq.read_table(path)
    edited = table.set_column(1, "settling_time", pa.array([0.5, 1.0, np.inf, np.nan]))
    pq.write_table(edited.replace_schema_metadata(table.schema.metadata), path)
    again = _fresh(store)
    assert not again.has("simulate", "k1") and "SHA-256" in again.rejected["simulate-k1.parquet"]


def test_no_single_bit_flip_is_silently_reused(store):
    """Flipping any one byte of the fragment either makes it rejected or leaves the data it yields unchanged."""
    path = store.path("simulate", "k1")
    original = path.read_bytes()
    reused_unchanged = rejected = 0
    for position in range(0, len(original), max(1, len(original) // 300)):
        flipped = bytearray(original)
        flipped[position] ^= 0x10
        path.write_bytes(bytes(flipped))
        again = _fresh(store)
        if again.has("simulate", "k1"):
            assert _equal(again.load("simulate", "k1"), COLUMNS), position
            reused_unchanged += 1
        else:
            rejected += 1
    assert rejected > 100  # the test itself has teeth: most flips are caught


def test_saving_replaces_a_rejected_fragment(store):
    """After a rejected fragment is recomputed and saved, it is reused again and no longer listed."""
    store.path("simulate", "k1").write_bytes(b"")
    again = _fresh(store)
    assert not again.has("simulate", "k1")
    again.save("simulate", "k1", COLUMNS)
    assert again.has("simulate", "k1") and list(again.rejected) == ["simulate-k1.parquet"]  # what happened
    fresh = _fresh(store)
    assert fresh.has("simulate", "k1") and fresh.rejected == {}


def test_lock_refuses_a_live_holder_naming_it(tmp_path):
    """A second lock on a directory held by a live process fails with exit 2 naming pid and host."""
    with DirectoryLock(tmp_path):
        with pytest.raises(OutputError, match=rf"pid {os.getpid()} on host {socket.gethostname()}") as caught:
            DirectoryLock(tmp_path).acquire()
        assert caught.value.exit_code == 2 and caught.value.code == "locked"
    assert not (tmp_path / "sweep.lock").exists()
    with DirectoryLock(tmp_path):  # released: it can be taken again
        pass


def test_stale_lock_of_a_dead_process_is_taken_over(tmp_path):
    """A lock whose process has exited (on this host) is stale: taken over, and whose it was is kept."""
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    pid = int(dead.stdout)
    (tmp_path / "sweep.lock").write_text(json.dumps({"pid": pid, "host": socket.gethostname()}))
    lock = DirectoryLock(tmp_path).acquire()
    assert lock.stale["pid"] == pid
    lock.release()


def test_lock_of_another_host_is_respected(tmp_path):
    """A lock from another host cannot be checked for liveness, so it is respected."""
    (tmp_path / "sweep.lock").write_text(json.dumps({"pid": 1, "host": "elsewhere.example", "started": "x"}))
    with pytest.raises(OutputError, match="host elsewhere.example"):
        DirectoryLock(tmp_path).acquire()


def test_sweep_command_refuses_a_locked_directory(tmp_path, capsys):
    """`pptnc sweep --out DIR` while DIR is locked: exit 2, one line naming the holder, nothing computed."""
    from pptnc_proof.cli import main

    with DirectoryLock(tmp_path):
        with pytest.raises(SystemExit) as done:
            main(["sweep", "paper-2dof-tuned", "--grid", "k1=0.3", "--samples", "1", "--no-audit", "--no-plots",
                  "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert done.value.code == 2 and "in use by another sweep" in err and len(err.strip().splitlines()) == 1
    assert not any(tmp_path.joinpath("fragments").iterdir())
