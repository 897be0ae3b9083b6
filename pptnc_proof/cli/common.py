"""Plumbing shared by the commands: help texts, consoles, what was written, progress.

- :func:`register_command` adds a command whose ``--help`` is its
  docstring's prose (the numpydoc sections dropped, double backticks made
  single) followed by the command's exit codes, so every command lists them.
- The one rendering policy of the terminal: :func:`make_console` renders
  at :func:`terminal_width` (``COLUMNS``, else the terminal's width, else
  80 when piped); :func:`print_table` sizes columns so that no word, number,
  code or path is cut, and switches to a list layout when even that is too
  wide; :func:`print_paragraph` wraps prose at spaces only;
  :func:`print_command` prints a command to copy whole on its own line.
- :func:`print_written` prints the files a command wrote (every command that
  writes files says what it wrote).
- :class:`StageProgress` shows which stage a long command is in and the
  time left it extrapolates, on stderr only (a status line on a terminal;
  one line per stage with ``PPTNC_PROGRESS=lines``; none with ``off``).
- :func:`scheme_overrides` validates ``--eta-update`` / ``--sigma-update``;
  :func:`run_name` names a run's files (scenario, mode, digital scheme).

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
    "angle",
    "seconds",
    "scheme_overrides",
    "run_name",
    "register_command",
    "DEFAULT_WIDTH",
    "terminal_width",
    "make_console",
    "wrap_lines",
    "print_paragraph",
    "print_lines",
    "print_command",
    "fit_table",
    "print_table",
    "shown_path",
    "print_written",
    "StageProgress",
    "PROGRESS_ENV",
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

#: Width of piped output when ``COLUMNS`` is not set.
DEFAULT_WIDTH = 80
MIN_WIDTH = 40
SHORT_CELL = 24  # cells up to this many characters are kept on one line when the width allows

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


def terminal_width():
    """The width every command renders to: ``COLUMNS``, else the terminal's, else 80.

    Returns
    -------
    int
        ``COLUMNS`` when set to an integer (on a terminal or not), else the
        terminal's width when stdout is a terminal, else 80; never below 40.
    """
    import shutil

    width = shutil.get_terminal_size(fallback=(DEFAULT_WIDTH, 24)).columns
    return max(int(width or DEFAULT_WIDTH), MIN_WIDTH)


_QUANTITY = re.compile(r"^(?P<number>[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)\s*(?P<unit>[a-zµ°]*)$")
#: Units of time an option accepts (to seconds).
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "min": 60.0}


def _quantity(value, units, default, kind, option):
    """A number with an optional unit, in the base unit; a click error naming the option and the units otherwise."""
    import click

    if value is None or isinstance(value, (int, float)):
        return None if value is None else float(value)
    match = _QUANTITY.match(str(value).strip())
    unit = (match.group("unit") or default) if match else None
    if match is None or unit not in units:
        raise click.BadParameter(f"{option}: {value!r} is not {kind} (a number, or with a unit: "
                                 f"{', '.join(u for u in units if u != '°')})")
    return float(match.group("number")) * units[unit]


def angle(option):
    """The parser of an angle option, in radians: ``0.01``, ``0.5deg``, ``2mrad``, ``500mdeg`` (``--target``'s units).

    Parameters
    ----------
    option : str
        The option's name, for the message.

    Returns
    -------
    callable
        ``parse(value) -> float or None``; raises :class:`click.BadParameter`
        (exit 2, one line naming the option and the units) for anything else.
    """
    from pptnc_proof.analysis.tune.target import UNITS

    return lambda value: _quantity(value, UNITS, "rad", "an angle", option)


def seconds(option):
    """The parser of a time option, in seconds: ``0.005``, ``5ms``, ``200us``, ``10s``.

    Parameters
    ----------
    option : str
        The option's name, for the message.

    Returns
    -------
    callable
        ``parse(value) -> float or None``; raises :class:`click.BadParameter`
        (exit 2, one line naming the option and the units) for anything else.
    """
    return lambda value: _quantity(value, TIME_UNITS, "s", "a time", option)


def make_console(stderr=False):
    """A rich console at :func:`terminal_width` (also when piped), highlighting off.

    Parameters
    ----------
    stderr : bool, optional
        Write to stderr.

    Returns
    -------
    rich.console.Console
    """
    from rich.console import Console

    return Console(stderr=stderr, highlight=False, width=terminal_width())


def _as_text(console, value):
    """A cell or paragraph as :class:`rich.text.Text` (strings are rich markup)."""
    from rich.text import Text

    if isinstance(value, Text):
        return value.copy()
    return console.render_str(str(value), markup=True, highlight=False) if isinstance(value, str) else \
        Text(str(value))


def wrap_lines(text, width, indent=0, hanging=None):
    """Word-wrap ``text`` to ``width`` cells, never breaking a word.

    Breaks only at spaces (never at hyphens, slashes or inside a number, nor
    inside ``name = value``); a
    word longer than the line (a long path, a command) is kept whole on its
    own line, even if that line is longer than ``width``.

    Parameters
    ----------
    text : rich.text.Text
    width : int
    indent : int, optional
        Spaces before the first line.
    hanging : int, optional
        Spaces before the following lines (default ``indent``).

    Returns
    -------
    list of rich.text.Text
    """
    from rich.text import Text

    hanging = indent if hanging is None else hanging
    lines = []
    for part in text.split("\n", allow_blank=True):
        plain = part.plain
        if not plain.strip():
            lines.append(Text(""))
            continue
        breaks, start, end = [], None, None
        for word in re.finditer(r"\S+(?: [=<>≤≥] \S+)*", plain):  # "k1 = 0.3" is kept on one line
            pad = indent if not lines and not breaks else hanging
            if start is None:
                start, end = word.start(), word.end()
            elif word.end() - start > width - pad:
                breaks.append((start, end))
                start, end = word.start(), word.end()
            else:
                end = word.end()
        breaks.append((start, end))
        for lo, hi in breaks:
            pad = indent if not lines else hanging
            piece = part[lo:hi]
            lines.append(Text(" " * pad) + piece if pad else piece)
    return lines


def print_paragraph(console, text, indent=0, hanging=None, markup=False):
    """Print a paragraph word-wrapped to the console's width, no word broken.

    Parameters
    ----------
    console : rich.console.Console
    text : str or rich.text.Text
        Plain text (``markup=False``, the default: brackets are printed as
        they are) or rich markup.
    indent, hanging : int, optional
        See :func:`wrap_lines`.
    markup : bool, optional
        Interpret ``text`` as rich markup.
    """
    from rich.text import Text

    value = text if isinstance(text, Text) else (_as_text(console, text) if markup else Text(str(text)))
    for line in wrap_lines(value, console.width, indent, hanging):
        console.print(line, soft_wrap=True)


def print_lines(console, lines):
    """Print text lines as wrapped paragraphs, each keeping its leading spaces (continuations two further in).

    Parameters
    ----------
    console : rich.console.Console
    lines : iterable of str
        Plain text (printed without markup).
    """
    for line in lines:
        for part in str(line).split("\n"):
            indent = len(part) - len(part.lstrip(" "))
            print_paragraph(console, part.strip(), indent=indent, hanging=indent + 2)


def print_command(console, label, command):
    """Print a command a user may copy: ``label`` on its own line, the command whole on the next.

    Parameters
    ----------
    console : rich.console.Console
    label : str
        E.g. ``"replay a counterexample:"``.
    command : str
        Printed indented by two spaces and never wrapped.
    """
    print_paragraph(console, label)
    console.print("  " + command, markup=False, soft_wrap=True, highlight=False)


def _fit_widths(minima, maxima, room):
    """Column widths: each at least its minimum; short columns whole; the rest grow in proportion to what they lack."""
    widths = list(minima)
    for k in sorted(range(len(widths)), key=lambda j: maxima[j]):  # short cells (a status, a number) on one line
        if maxima[k] <= SHORT_CELL and sum(widths) - widths[k] + maxima[k] <= room:
            widths[k] = max(widths[k], maxima[k])
    spare = room - sum(widths)
    need = [max(hi - w, 0) for w, hi in zip(widths, maxima)]
    while spare > 0 and any(need):
        total = sum(need)
        step = [min(n, max(1, spare * n // total)) if n else 0 for n in need]
        while sum(step) > spare:
            k = max(range(len(step)), key=lambda j: step[j])
            step[k] -= 1
        if not any(step):
            break
        for k, s in enumerate(step):
            widths[k] += s
            need[k] -= s
        spare -= sum(step)
    return widths


def fit_table(console, table, width=None):
    """Size a rich table's columns so that no word of any cell is broken, or say it cannot be done.

    Parameters
    ----------
    console : rich.console.Console
    table : rich.table.Table
        Modified in place: every column gets a fixed width of at least its
        longest word (header included), folding off, ratios off.
    width : int, optional
        Default: the console's width.

    Returns
    -------
    bool
        False when even the longest words of the columns do not fit side by
        side (then the table is left unchanged: print it as a list).
    """
    from rich.measure import Measurement

    width = console.width if width is None else width
    options = console.options.update(width=10_000)
    minima, maxima = [], []
    for column in table.columns:
        cells = [column.header, *column._cells]
        measured = [Measurement.get(console, options, _as_text(console, c) if isinstance(c, str) else c)
                    for c in cells]
        minima.append(max(m.minimum for m in measured))
        maxima.append(max(m.maximum for m in measured))
    padding = [table._get_padding_width(k) for k in range(len(table.columns))]
    room = width - table._extra_width - sum(padding)
    if sum(minima) > room:
        return False
    for column, size in zip(table.columns, _fit_widths(minima, maxima, room)):
        column.width, column.min_width, column.max_width = size, None, None
        column.ratio, column.overflow, column.no_wrap = None, "fold", False
    table.expand = False
    return True


def _print_rows_as_list(console, table, heading):
    """The list layout of a table too wide for the console: per row a heading line, then ``header: value``."""
    from rich.text import Text

    columns = table.columns
    heading = max(1, min(heading, len(columns)))
    for index in range(table.row_count):
        cells = [_as_text(console, column._cells[index]) for column in columns]
        head = Text("  ").join([cell for cell in cells[:heading] if cell.plain.strip()])
        head.stylize("bold", 0, len(cells[0].plain))
        for line in wrap_lines(head, console.width, 0, 4):
            console.print(line, soft_wrap=True)
        for column, cell in zip(columns[heading:], cells[heading:]):
            if not cell.plain.strip():
                continue
            label = column.header if isinstance(column.header, str) else str(column.header)
            item = Text(f"{label}: ", style="dim") + cell
            for line in wrap_lines(item, console.width, 2, 4):
                console.print(line, soft_wrap=True)
        if index + 1 < table.row_count:
            console.print("")


def print_table(console, table, heading=1):
    """Print a table under the one rendering policy: fitted to the width, or as a list when too narrow.

    The title is printed first as a wrapped paragraph. Columns are sized so
    that no word is cut (never an ellipsis, never a number, code or path
    split); when that does not fit, the frame is dropped (columns two spaces
    apart); when even the longest words cannot stand side by side, every
    row is printed as a heading line (its first ``heading`` cells) followed
    by one wrapped ``header: value`` line per other cell.

    Parameters
    ----------
    console : rich.console.Console
    table : rich.table.Table
    heading : int, optional
        Cells of each row on the heading line of the list layout.
    """
    title = table.title
    if title:
        print_paragraph(console, _as_text(console, title) if isinstance(title, str) else title)
    table.title = None
    try:
        if fit_table(console, table):
            console.print(table, soft_wrap=False)
            return
        from rich import box

        saved = (table.box, table.show_edge, table.padding, table.pad_edge, table.show_lines)
        table.box, table.show_edge, table.padding, table.pad_edge = box.SIMPLE_HEAD, False, (0, 1, 0, 0), False
        if fit_table(console, table):  # compact: no frame, columns two spaces apart
            console.print(table, soft_wrap=False)
            return
        table.box, table.show_edge, table.padding, table.pad_edge, table.show_lines = saved
        _print_rows_as_list(console, table, heading)
    finally:
        table.title = title


def shown_path(path):
    """A path relative to the working directory when it lies below it, else absolute.

    Parameters
    ----------
    path : str or pathlib.Path

    Returns
    -------
    str
    """
    path = Path(path).absolute()
    try:
        return str(path.relative_to(Path.cwd().absolute())) or "."
    except ValueError:
        return str(path)


def print_written(files, console=None):
    """Print what a command wrote: the directory and every file name (wrapped, no name broken).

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
    folders = sorted({p.parent for p in paths})
    if len(folders) == 1:
        text = f"wrote {len(paths)} file(s) to {shown_path(folders[0])}: " + ", ".join(p.name for p in paths)
    else:
        text = f"wrote {len(paths)} file(s): " + ", ".join(shown_path(p) for p in paths)
    print_paragraph(console, text, hanging=2)


#: Environment variable selecting the progress display: ``off`` (none), ``lines`` (one line per stage on stderr,
#: also when stderr is not a terminal: logs, CI), unset or anything else: a status line on a terminal only.
PROGRESS_ENV = "PPTNC_PROGRESS"


def _duration(seconds):
    """``"12 s"``, ``"3.5 min"``, ``"1.2 h"``."""
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


class StageProgress:
    """Which stage a long command is in, with the time left estimated, on stderr (never on stdout).

    A status line on a terminal; one line per stage when ``lines`` (or
    ``PPTNC_PROGRESS=lines``); nothing when stderr is not a terminal, when
    disabled or with ``PPTNC_PROGRESS=off``. The time left is
    ``elapsed × (weight still to do) / (weight done)`` over the expected
    stages — an extrapolation from the stages done so far, printed as
    "about … left" only once one stage has finished.

    Parameters
    ----------
    label : str
        E.g. ``"audit paper-2dof"`` (user text: printed without markup).
    enabled : bool, optional
        False turns it off (``--quiet``).
    estimate : str, optional
        A stated limit beside the estimate (e.g. ``"the reference stops after
        600 s"``).
    stages : int, sequence of str, sequence of float or dict of str to float, optional
        The stages expected: their number, their names (equal weights), their
        weights in the order they come (the expected share of the time, for
        stages whose names are not known in advance) or their names with
        weights. A stage called that is not listed counts as an extra stage
        of weight 0.
    lines : bool, optional
        One plain line per stage instead of a status line, also when stderr
        is not a terminal (the default follows ``PPTNC_PROGRESS``).
    stream : file, optional
        Where the lines go (default ``sys.stderr``).

    Notes
    -----
    Call the object with a stage name (the ``progress`` callback of
    :func:`pptnc_proof.analysis.audit.audit`,
    :func:`pptnc_proof.analysis.compare.run_comparison` and the report
    builder); close it with :meth:`close` or use it as a context manager.
    """

    def __init__(self, label, enabled=True, estimate=None, stages=None, lines=None, stream=None):
        import os

        mode = os.environ.get(PROGRESS_ENV, "").strip().lower()
        self.label = label
        self.estimate = estimate
        self.start = time.monotonic()
        self.count = 0
        self.status = None
        self.stream = stream
        self.lines = (mode == "lines") if lines is None else bool(lines)
        self.enabled = bool(enabled) and mode != "off" and (self.lines or sys.stderr.isatty())
        if isinstance(stages, int):
            stages = {f"#{i}": 1.0 for i in range(stages)}
        elif stages is not None and not isinstance(stages, dict):
            stages = list(stages)
            if all(isinstance(w, (int, float)) for w in stages):
                stages = {f"#{i}": float(w) for i, w in enumerate(stages)}  # weights by position
            else:
                stages = {name: 1.0 for name in stages}
        self.weights = dict(stages or {})
        self.done_weight = 0.0
        self.current = None

    @property
    def total(self):
        """Number of stages expected (None when not stated)."""
        return len(self.weights) or None

    def remaining(self):
        """Seconds left by extrapolation from the stages done (None before one has finished or without stages).

        Returns
        -------
        float or None
        """
        total = sum(self.weights.values())
        if not total or self.done_weight <= 0:
            return None
        elapsed = time.monotonic() - self.start
        return max(elapsed * (total - self.done_weight) / self.done_weight, 0.0)

    def _weight(self, stage, index):
        """The weight of a stage: by name, else by position for a counted plan (``stages=N``), else 0."""
        if stage in self.weights:
            return self.weights[stage]
        return self.weights.get(f"#{index}", 0.0)

    def text(self, stage):
        """The progress text for ``stage`` (without the label).

        Parameters
        ----------
        stage : str

        Returns
        -------
        str
        """
        elapsed = time.monotonic() - self.start
        of = f" of {self.total}" if self.total and self.count <= self.total else ""
        left = self.remaining()
        parts = [f"stage {self.count}{of}", f"{_duration(elapsed)} elapsed"]
        if left is not None:
            parts.append(f"about {_duration(left)} left")
        if self.estimate:
            parts.append(self.estimate)
        return f"{stage} ({', '.join(parts)})"

    def __call__(self, stage):
        """Show that ``stage`` has started (the previous one has finished).

        Parameters
        ----------
        stage : str
        """
        if self.current is not None:
            self.done_weight += self._weight(*self.current)
        self.count += 1
        self.current = (stage, self.count - 1)
        if not self.enabled:
            return
        message = f"{self.label}: {self.text(stage)}"
        if self.lines:
            if self.stream is not None:
                print(message, file=self.stream, flush=True)
            else:
                print_paragraph(make_console(stderr=True), message, hanging=4)
            return
        from rich.markup import escape

        if self.status is None:
            from rich.console import Console

            self.status = Console(stderr=True).status(escape(message))
            self.status.start()
        else:
            self.status.update(escape(message))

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


def scheme_overrides(eta_update, sigma_update):
    """The ``[simulation]`` overrides of ``--eta-update`` / ``--sigma-update`` (validated).

    Parameters
    ----------
    eta_update, sigma_update : str or None

    Returns
    -------
    dict

    Raises
    ------
    InputError
        A value that is not a scheme (the message names the option and the choices).
    """
    from pptnc_proof.errors import InputError
    from pptnc_proof.input.params import UPDATE_SCHEMES

    out = {}
    for option, value in (("--eta-update", eta_update), ("--sigma-update", sigma_update)):
        if value is None:
            continue
        if value not in UPDATE_SCHEMES:
            raise InputError(f"{option}: {value!r} is not one of {', '.join(UPDATE_SCHEMES)}",
                             code="out-of-range")
        out[option[2:].replace("-", "_")] = value
    return out


def run_name(scenario):
    """The name of a run's files: the scenario's safe stem, the mode and, for a digital run, the scheme.

    Runs of one scenario in different modes or digital update schemes
    therefore never overwrite each other's record.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Returns
    -------
    str
        E.g. ``"paper-2dof-continuous"``, ``"paper-2dof-digital-implicit"``,
        ``"paper-2dof-digital-eta_implicit_sigma_held"``.
    """
    from pptnc_proof.output import safe_stem

    simulation = scenario.simulation
    name = f"{safe_stem(scenario.name)}-{simulation.mode}"
    if simulation.mode == "digital":
        name += "-" + safe_stem(simulation.scheme.replace("=", "_").replace(",", "_"))
    return name
