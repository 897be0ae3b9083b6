"""Plumbing shared by the commands: help texts, consoles, what was written, progress.

- :func:`register_command` adds a command whose ``--help`` is its
  docstring's prose (the numpydoc sections dropped, double backticks made
  single) followed by the command's exit codes, so every command lists them.
- :func:`make_console` gives a rich console that never truncates piped
  output: on a terminal it uses the terminal's width; otherwise lines are
  never wrapped and :func:`print_table` prints tables at their natural width.
- :func:`print_written` prints the files a command wrote (every command that
  writes files says what it wrote).
- :class:`StageProgress` shows which stage a long command is in, on stderr,
  only when stderr is a terminal.

User and data text printed through rich must be escaped
(:func:`rich.markup.escape`) or printed with ``markup=False``; this module's
helpers do so.
"""

import inspect
import re
import sys
import time
from pathlib import Path

__all__ = [
    "EXIT_TEXT",
    "command_help",
    "check_seed",
    "register_command",
    "make_console",
    "print_table",
    "print_written",
    "StageProgress",
    "CONTROLLERS",
    "controller_option",
]

#: The meaning of each exit code, as the commands' ``--help`` states it.
EXIT_TEXT = {
    0: "success",
    1: "a condition or claim fails",
    2: "bad input (file, option, output directory)",
    3: "the simulation diverged",
    130: "interrupted (Ctrl-C); what was kept is printed",
}

_SECTION = re.compile(r"^\s*[A-Z][A-Za-z ]+\n\s*-{3,}\s*$", re.MULTILINE)


def command_help(function, exit_codes, text=None):
    """The ``--help`` text of a command: its docstring's prose and its exit codes.

    Parameters
    ----------
    function : callable
        The command function (its docstring is read).
    exit_codes : dict of int to str
        Exit code -> what it means for this command (one line each).
    text : str, optional
        Prose to use instead of the docstring's.

    Returns
    -------
    str
    """
    doc = text if text is not None else (inspect.getdoc(function) or "")
    match = _SECTION.search(doc)
    prose = doc[:match.start()] if match else doc
    paragraphs = [p.strip() for p in prose.split("\n\n") if p.strip()]
    paragraphs = [p for p in paragraphs if not p.lower().startswith("exit code")]
    text = "\n\n".join(paragraphs).replace("``", "`")
    codes = "; ".join(f"{code} {meaning}" for code, meaning in sorted(exit_codes.items()))
    return f"{text}\n\nExit codes: {codes}."


def register_command(app, name, function, exit_codes, text=None, **options):
    """Add ``function`` to ``app`` as ``name`` with the help of :func:`command_help`.

    Parameters
    ----------
    app : typer.Typer
    name : str
    function : callable
    exit_codes : dict of int to str
    text : str, optional
        Prose instead of the docstring's.
    **options
        Passed to ``app.command``.
    """
    app.command(name, help=command_help(function, exit_codes, text), **options)(function)


def check_seed(seed, option="--seed"):
    """Raise an InputError unless ``seed`` is an integer >= 0 (numpy's generators refuse negative seeds).

    Parameters
    ----------
    seed : int
    option : str, optional
        The option's name, for the message.

    Returns
    -------
    int
    """
    from pptnc_proof.errors import InputError

    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"{option} must be an integer >= 0, got {seed!r}", code="out-of-range")
    return seed


def make_console(stderr=False):
    """A rich console that never truncates or wraps piped output.

    Parameters
    ----------
    stderr : bool, optional
        Write to stderr.

    Returns
    -------
    rich.console.Console
        Highlighting off; when the stream is not a terminal, a width no line
        reaches (so nothing is wrapped).
    """
    from rich.console import Console

    probe = Console(stderr=stderr)
    if probe.is_terminal:
        return Console(stderr=stderr, highlight=False)
    return Console(stderr=stderr, highlight=False, width=100_000)


def print_table(console, table):
    """Print a rich table, at its natural width when the console is not a terminal.

    Parameters
    ----------
    console : rich.console.Console
    table : rich.table.Table
    """
    if console.is_terminal:
        console.print(table)
        return
    from rich.measure import Measurement

    measured = Measurement.get(console, console.options.update(width=100_000), table)
    width = max(int(measured.maximum), 20)
    title = table.title
    if isinstance(title, str) and len(title) > width:  # a long title would be wrapped to the table's width
        console.print(title, soft_wrap=True)
        table.title = None
        try:
            console.print(table, width=width)
        finally:
            table.title = title
        return
    console.print(table, width=width)


def print_written(files, console=None):
    """Print what a command wrote: the directory and every file name.

    Parameters
    ----------
    files : sequence of str or pathlib.Path
    console : rich.console.Console, optional
        Default: :func:`make_console` on stdout.
    """
    console = console or make_console()
    paths = list(dict.fromkeys(Path(f).absolute() for f in files))  # each file once, however it was named
    if not paths:
        console.print("wrote no files", markup=False)
        return
    folders = sorted({str(p.parent) for p in paths})
    if len(folders) == 1:
        console.print(f"wrote {len(paths)} file(s) to {folders[0]}: " + ", ".join(p.name for p in paths),
                      markup=False, soft_wrap=True)
    else:
        console.print(f"wrote {len(paths)} file(s): " + ", ".join(str(p) for p in paths),
                      markup=False, soft_wrap=True)


class StageProgress:
    """Which stage a long command is in, on stderr, only when stderr is a terminal.

    Parameters
    ----------
    label : str
        E.g. ``"audit paper-2dof"`` (user text: printed without markup).
    enabled : bool, optional
        False turns it off (``--json``, ``--quiet``).

    Notes
    -----
    Call the object with a stage name (the ``progress`` callback of
    :func:`pptnc_proof.analysis.audit.audit` and
    :func:`pptnc_proof.analysis.compare.run_comparison`); close it with
    :meth:`close` or use it as a context manager.
    """

    def __init__(self, label, enabled=True):
        self.label = label
        self.start = time.monotonic()
        self.count = 0
        self.status = None
        self.enabled = bool(enabled) and sys.stderr.isatty()

    def __call__(self, stage):
        """Show that ``stage`` has started.

        Parameters
        ----------
        stage : str
        """
        if not self.enabled:
            return
        from rich.markup import escape

        self.count += 1
        message = escape(f"{self.label}: {stage} (stage {self.count}, {time.monotonic() - self.start:.0f} s)")
        if self.status is None:
            from rich.console import Console

            self.status = Console(stderr=True).status(message)
            self.status.start()
        else:
            self.status.update(message)

    def close(self):
        """Remove the status line."""
        if self.status is not None:
            self.status.stop()
            self.status = None

    def __enter__(self):
        """Enter the block.

        Returns
        -------
        StageProgress
        """
        return self

    def __exit__(self, kind, value, traceback):
        """Remove the status line."""
        self.close()
        return False


#: Values of ``--controller`` in ``pptnc simulate`` and ``pptnc check``.
CONTROLLERS = ("python", "c")


def controller_option(value, scenario, tol=None):
    """The controller a ``--controller`` value names: None for the Python implementation, or the compiled C one.

    Parameters
    ----------
    value : str
        ``"python"`` or ``"c"``.
    scenario : pptnc_proof.input.params.Scenario
    tol : float, optional
        The C monitor's settling band.

    Returns
    -------
    pptnc_proof.analysis.codegen.sil.CController or None

    Raises
    ------
    InputError
        An unknown value, no C compiler, or a scenario that is not digital.
    """
    from pptnc_proof.errors import InputError

    if value not in CONTROLLERS:
        raise InputError(f"--controller must be one of {', '.join(CONTROLLERS)}, got {value!r}", code="out-of-range")
    if value == "python":
        return None
    from pptnc_proof.analysis.codegen.sil import CController

    return CController(scenario, tol=tol)
