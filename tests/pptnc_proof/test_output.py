"""pptnc_proof.output: safe names, outputs under the root, atomic files and runs, one kind of error."""

import json
import os
import re
import signal
import threading
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pptnc_proof.errors import EXIT_INPUT, InputError
from pptnc_proof import output
from pptnc_proof.output import (MAX_STEM, OutputError, RunOutputs, atomic_write, atomic_write_text, check_writable,
                                holding_interrupts, is_safe_name, output_dir, safe_stem)

SAFE = re.compile(r"[A-Za-z0-9_][A-Za-z0-9._-]*")


def _leftovers(directory):
    """Temporary files left in a directory tree."""
    return [p for p in directory.rglob("*") if p.name.endswith(".tmp")]


@pytest.mark.parametrize("name, expected", [
    ("paper-2dof", "paper-2dof"),
    ("..", "run"), (".", "run"), ("", "run"), ("/", "run"), ("../..", "run"),
    (".hidden", "hidden"), ("-rf", "rf"),
    ("x/../../../../elsewhere", "x_.._.._.._.._elsewhere"),
    ("café", "cafe"), ("a\x00b\nc", "a_b_c"), (r"\input{/etc/passwd}", "input_etc_passwd_"),
])
def test_safe_stem_examples(name, expected):
    """Traversal, hidden, empty and option-like names become harmless stems; ordinary names are kept."""
    assert safe_stem(name) == expected


def test_safe_stem_long_names_are_bounded_and_distinct():
    """Names longer than MAX_STEM are cut, keep a hash suffix, and two such names stay distinct."""
    a, b = safe_stem("x" * 500 + "a"), safe_stem("x" * 500 + "b")
    assert len(a) <= MAX_STEM and len(b) <= MAX_STEM and a != b
    assert safe_stem("y" * MAX_STEM) == "y" * MAX_STEM  # exactly at the bound: unchanged


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(text=st.text(max_size=300))
def test_safe_stem_property(text, tmp_path_factory):
    """Any text gives a safe, bounded stem that stays directly inside its folder."""
    stem = safe_stem(text)
    assert SAFE.fullmatch(stem) and is_safe_name(stem)
    assert stem not in (".", "..") and 0 < len(stem) <= MAX_STEM
    root = tmp_path_factory.getbasetemp()
    assert (root / stem).resolve().parent == root.resolve()


@settings(max_examples=40, deadline=None)
@given(text=st.text(max_size=60))
def test_default_output_dir_stays_under_the_root(text, tmp_path_factory):
    """The default directory of any scenario name is inside root/<command>."""
    root = tmp_path_factory.mktemp("root")
    directory = output_dir(None, "sweep", safe_stem(text), root=root)
    assert directory.resolve().parent == (root / "sweep").resolve() and directory.is_dir()


def test_output_dir_refuses_an_unsafe_stem(tmp_path):
    """output_dir re-checks the stem it is given (no traversal even when a caller forgets safe_stem)."""
    with pytest.raises(OutputError):
        output_dir(None, "simulate", "../../elsewhere", root=tmp_path)
    assert not (tmp_path.parent / "elsewhere").exists()


def test_output_dir_refuses_a_symlink_out_of_the_root(tmp_path):
    """A symlink inside the root pointing elsewhere is refused for the default layout."""
    root, elsewhere = tmp_path / "root", tmp_path / "elsewhere"
    (root / "simulate").mkdir(parents=True)
    elsewhere.mkdir()
    (root / "simulate" / "x").symlink_to(elsewhere)
    with pytest.raises(OutputError, match="outside"):
        output_dir(None, "simulate", "x", root=root)


@pytest.mark.parametrize("make, expected", [
    (lambda p: p.write_text("x"), "exists and is a file"),
    (lambda p: p.symlink_to(p), "a symlink loop"),
    (lambda p: p.symlink_to(p.parent / "nowhere"), "a dangling symlink"),
])
def test_out_naming_something_else_is_an_input_error(tmp_path, make, expected):
    """--out naming a file, a symlink loop or a dangling link: OutputError (exit 2) saying what is there."""
    target = tmp_path / "out"
    make(target)
    with pytest.raises(OutputError, match=expected) as caught:
        check_writable(target)
    assert isinstance(caught.value, InputError) and caught.value.exit_code == EXIT_INPUT


def test_dev_full_and_special_files_are_refused():
    """/dev/full and /dev/null are not directories."""
    for special in ("/dev/full", "/dev/null"):
        if os.path.exists(special):
            with pytest.raises(OutputError, match="special file"):
                check_writable(special)


def test_unwritable_directory_is_an_output_error(tmp_path, monkeypatch):
    """A directory where no file can be created fails at once with the OS's reason (root ignores modes,
    so the refusal is simulated at the system call)."""
    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(output.tempfile, "mkstemp", refuse)
    with pytest.raises(OutputError, match="cannot write there .Permission denied."):
        check_writable(tmp_path)


@pytest.mark.skipif(os.geteuid() == 0, reason="root ignores directory permissions")
def test_read_only_directory_for_real(tmp_path):
    """As a normal user, a mode-555 directory is refused by check_writable."""
    tmp_path.chmod(0o555)
    try:
        with pytest.raises(OutputError, match="cannot write there"):
            check_writable(tmp_path)
    finally:
        tmp_path.chmod(0o755)


def test_atomic_write_failure_keeps_the_old_file(tmp_path):
    """A writer that fails half-way leaves the previous content and no temporary file."""
    target = tmp_path / "a.txt"
    atomic_write_text(target, "old")

    def half(handle):
        handle.write(b"new, half")
        raise OSError(28, "No space left on device")

    with pytest.raises(OutputError, match="No space left on device"):
        atomic_write(target, half)
    assert target.read_text() == "old" and not _leftovers(tmp_path)
    with pytest.raises(KeyboardInterrupt):
        atomic_write(target, lambda handle: (_ for _ in ()).throw(KeyboardInterrupt()))
    assert target.read_text() == "old" and not _leftovers(tmp_path)


def test_atomic_write_refuses_unsafe_names(tmp_path):
    """Hidden or separator-carrying file names are refused (only safe stems are written)."""
    for name in (".bashrc", "..", "a b"):
        with pytest.raises(OutputError):
            atomic_write_text(tmp_path / name, "x")


def test_run_outputs_all_or_nothing(tmp_path):
    """An exception before commit leaves the directory exactly as it was; a commit renames the whole set."""
    with RunOutputs(tmp_path, "run") as run:
        run.add_text("run.csv", "1")
        run.add_text("run.json", "{}")
        run.commit()
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    assert set(before) == {"run.csv", "run.json", "run.manifest.json"}
    with pytest.raises(RuntimeError), RunOutputs(tmp_path, "run") as run:
        run.add_text("run.csv", "2")
        raise RuntimeError("interrupted half-way")
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before and not _leftovers(tmp_path)


def test_run_outputs_drop_files_of_the_previous_run(tmp_path):
    """Files the previous run of the same name wrote and this one does not are removed (no mixed sets);
    files of other runs are untouched."""
    with RunOutputs(tmp_path, "a") as run:
        run.add_text("a.npz", "x")
        run.add_text("a_fig.png", "x")
        run.commit()
    with RunOutputs(tmp_path, "b") as other:
        other.add_text("b.npz", "y")
        other.commit()
    with RunOutputs(tmp_path, "a") as run:
        run.add_text("a.npz", "partial")
        files = run.commit()
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["a.manifest.json", "a.npz", "b.manifest.json", "b.npz"]
    assert json.loads((tmp_path / "a.manifest.json").read_text())["files"] == ["a.npz"]
    assert files == [str(tmp_path / "a.npz"), str(tmp_path / "a.manifest.json")]


def test_run_outputs_manifest_cannot_delete_outside(tmp_path):
    """An edited manifest naming ../ or hidden files deletes nothing outside the run's safe names."""
    victim = tmp_path / "victim.txt"
    victim.write_text("keep")
    inner = tmp_path / "d"
    inner.mkdir()
    (inner / "a.manifest.json").write_text(json.dumps({"files": ["../victim.txt", ".x", "/etc/passwd"]}))
    with RunOutputs(inner, "a") as run:
        run.add_text("a.txt", "x")
        run.commit()
    assert victim.read_text() == "keep"


def test_sigint_is_held_back_during_the_renames(tmp_path, monkeypatch):
    """Ctrl-C arriving in the middle of a commit is delivered after the last rename: the set is complete."""
    real_replace, calls = os.replace, []

    def replace_and_interrupt(src, dst):
        real_replace(src, dst)
        calls.append(dst)
        if len(calls) == 1:
            os.kill(os.getpid(), signal.SIGINT)

    monkeypatch.setattr(output.os, "replace", replace_and_interrupt)
    other = threading.Thread(target=time.sleep, args=(2.0,), daemon=True)  # the kernel may pick this thread
    other.start()
    with pytest.raises(KeyboardInterrupt), RunOutputs(tmp_path, "r") as run:
        for i in range(4):
            run.add_text(f"r{i}.txt", str(i))
        run.commit()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.manifest.json"] + [f"r{i}.txt" for i in range(4)]
    assert not _leftovers(tmp_path)


def test_holding_interrupts_without_a_signal_changes_nothing():
    """The block runs normally when no signal arrives (and restores the handler)."""
    with holding_interrupts():
        value = 1 + 1
    assert value == 2 and signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_committed_files_since_a_mark_lists_each_file_once(tmp_path):
    """Writes after a commit_count() mark are listed in first-write order; a file rewritten is listed once,
    and a file written only before the mark is not listed."""
    atomic_write_text(tmp_path / "before.txt", "0")
    mark = output.commit_count()
    for name, text in (("a.pdf", "1"), ("b.tex", "2"), ("a.pdf", "3")):
        atomic_write_text(tmp_path / name, text)
    assert output.commit_count() == mark + 3
    assert output.committed_files(mark) == [str(tmp_path / "a.pdf"), str(tmp_path / "b.tex")]
    assert str(tmp_path / "before.txt") in output.committed_files()


def _counting(value):
    """A compute function returning ``value`` and counting its calls."""
    calls = []

    def compute():
        calls.append(1)
        return value
    return compute, calls


def test_cached_json_reuses_only_an_entry_with_the_same_inputs_and_code(tmp_path, monkeypatch):
    """Computed once, then reused; other inputs or other code miss; an edited or truncated entry is
    recomputed and replaced; store=False keeps a value out; the cache is not listed among the outputs."""
    monkeypatch.setenv(output.CACHE_ENV, str(tmp_path))
    compute, calls = _counting({"verdict": "proved", "x": [1, 2.5]})
    mark = output.commit_count()
    assert output.cached_json("proof", {"a": 1}, compute) == ({"verdict": "proved", "x": [1, 2.5]}, False)
    assert output.cached_json("proof", {"a": 1}, compute) == ({"verdict": "proved", "x": [1, 2.5]}, True)
    assert len(calls) == 1 and output.committed_files(mark) == []
    assert output.cached_json("proof", {"a": 2}, compute)[1] is False and len(calls) == 2
    (entry,) = [p for p in (tmp_path / "proof").iterdir() if json.loads(p.read_text())["record"]["inputs"] == {"a": 1}]
    edited = json.loads(entry.read_text())
    edited["value"]["verdict"] = "refuted"
    entry.write_text(json.dumps(edited))
    assert output.cached_json("proof", {"a": 1}, compute) == ({"verdict": "proved", "x": [1, 2.5]}, False)
    entry.write_text(entry.read_text()[:20])
    assert output.cached_json("proof", {"a": 1}, compute)[1] is False and len(calls) == 4
    assert output.cached_json("proof", {"a": 1}, compute)[1] is True
    monkeypatch.setattr(output, "source_fingerprint", lambda: "other code")
    assert output.cached_json("proof", {"a": 1}, compute)[1] is False and len(calls) == 5
    unknown, _ = _counting({"verdict": "unknown"})
    assert output.cached_json("proof", {"b": 1}, unknown, store=lambda value: False)[1] is False
    assert output.cached_json("proof", {"b": 1}, unknown, store=lambda value: False)[1] is False


def test_cache_root_follows_the_environment_and_can_be_switched_off(tmp_path, monkeypatch):
    """PPTNC_CACHE_DIR names the folder, ``off`` disables (nothing is written, every call computes);
    without it the XDG cache folder is used."""
    monkeypatch.setenv(output.CACHE_ENV, "off")
    assert output.cache_root() is None
    compute, calls = _counting(3)
    assert output.cached_json("k", {}, compute) == (3, False) and output.cached_json("k", {}, compute) == (3, False)
    assert len(calls) == 2
    monkeypatch.delenv(output.CACHE_ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert output.cache_root() == tmp_path / "pptnc-proof"
    monkeypatch.setenv(output.CACHE_ENV, str(tmp_path / "mine"))
    assert output.cache_root() == tmp_path / "mine"


def test_an_unwritable_cache_is_not_an_error(tmp_path, monkeypatch):
    """A cache folder that cannot be created leaves the value computed and returned, nothing raised."""
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv(output.CACHE_ENV, str(blocker / "cache"))
    compute, calls = _counting([1])
    assert output.cached_json("k", {}, compute) == ([1], False) and output.cached_json("k", {}, compute)[1] is False


def test_figure_writer_keeps_the_layout_of_the_first_save_for_the_next_format(tmp_path):
    """The constrained layout is computed by the first save and reused: the axes do not move between the PDF
    and the PNG, and the second save no longer runs the layout engine."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(4, 3), layout="constrained")
    axes = figure.subplots(2, 1)
    axes[0].set_ylabel("a long label\nover two lines")
    output.atomic_write(tmp_path / "f.pdf", output.figure_writer(figure, "pdf"))
    placed = [ax.get_position().bounds for ax in axes]
    assert placed != [ax.get_position().bounds for ax in Figure(figsize=(4, 3)).subplots(2, 1)]  # it moved them
    assert type(figure.get_layout_engine()).__name__ == "PlaceHolderLayoutEngine"
    output.atomic_write(tmp_path / "f.png", output.figure_writer(figure, "png", dpi=50))
    assert [ax.get_position().bounds for ax in axes] == placed
    assert (tmp_path / "f.png").read_bytes()[:4] == b"\x89PNG"


def test_cached_json_returns_the_same_value_computed_or_reused(tmp_path, monkeypatch):
    """A computed value comes back as its JSON round trip (a tuple as a list), exactly as a reuse returns it."""
    monkeypatch.setenv(output.CACHE_ENV, str(tmp_path))
    computed = output.cached_json("k", {"x": 1}, lambda: {"pair": (1, 2.5), "n": None})
    reused = output.cached_json("k", {"x": 1}, lambda: {"pair": (9, 9)})
    assert computed == ({"pair": [1, 2.5], "n": None}, False) and reused == ({"pair": [1, 2.5], "n": None}, True)
