"""The ``pptnc`` command-line tool: the only place with side effects.

Each sub-command lives in its own module of this package and exposes a
``register(app)`` function. Heavy libraries (sympy, pinocchio, cvxpy) are
imported inside the commands, so that ``pptnc --help`` stays fast. Errors of
the :mod:`pptnc_proof.errors` hierarchy are caught once, in :func:`main`,
and mapped to exit codes.
"""

import importlib
import json
import sys

import typer

from pptnc_proof import __version__
from pptnc_proof.errors import PPTNCError

__all__ = ["app", "main", "report_error", "report_interrupt", "COMMAND_MODULES"]

#: Sub-command modules, each with a ``register(app)`` function.
COMMAND_MODULES = (
    "pptnc_proof.cli.lemmas_cmd",
    "pptnc_proof.cli.check_cmd",
    "pptnc_proof.cli.scenarios_cmd",
    "pptnc_proof.cli.robots_cmd",
    "pptnc_proof.cli.audit_cmd",
    "pptnc_proof.cli.simulate_cmd",
    "pptnc_proof.cli.compare_cmd",
    "pptnc_proof.cli.fidelity_cmd",
    "pptnc_proof.cli.sweep_cmd",
    "pptnc_proof.cli.tune_cmd",
    "pptnc_proof.cli.report_cmd",
    "pptnc_proof.cli.prove_cmd",
    "pptnc_proof.cli.codegen_cmd",
)

app = typer.Typer(
    name="pptnc",
    help="Verify, stress-test and document the stability claims of the PPTNC "
    "controller (Sai, Xu & Zhang, Neural Comput. & Applic. 2023).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help texts are plain: brackets such as [simulation] are kept, flags shown as flags
)


def _version_callback(value: bool):
    """Print the version and exit (``--version``)."""
    if value:
        typer.echo(f"pptnc-proof {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version_callback, is_eager=True,
        help="Show the version and exit.",
    ),
):
    """pptnc: audit the PPTNC controller's Theorem 1 on simulated arms."""


def _keep_words_whole():
    """Help texts are wrapped at spaces only: a path such as ``pptnc-runs/check/<scenario>`` is never split at
    its hyphen, a long word never cut (click's wrapper breaks at hyphens and inside long words by default)."""
    import importlib

    for name in ("click._textwrap", "typer._click._textwrap"):  # typer may carry its own copy of click
        try:
            wrapper = importlib.import_module(name).TextWrapper
        except (ImportError, AttributeError):
            continue
        original = wrapper.__init__
        if getattr(original, "keeps_words_whole", False):
            continue

        def __init__(self, *args, _original=original, **kwargs):
            kwargs.setdefault("break_on_hyphens", False)
            kwargs.setdefault("break_long_words", False)
            _original(self, *args, **kwargs)

        __init__.keeps_words_whole = True
        wrapper.__init__ = __init__


def _register_all():
    """Import every command module and let it add its commands to ``app`` (once per process)."""
    _keep_words_whole()
    if app.registered_commands:
        return
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(app)


def report_error(error, as_json):
    """Print a :class:`PPTNCError` as one line (or a JSON object) on the right stream.

    Parameters
    ----------
    error : PPTNCError
        The error to report.
    as_json : bool
        Print ``{"error": {"code", "message"}}`` on stdout instead of a line on stderr.
    """
    if as_json:
        typer.echo(json.dumps({"error": {"code": error.code, "message": error.message}}))
    else:
        typer.echo(f"error [{error.code}]: {error.message}", err=True)


def report_interrupt(since=0):
    """After Ctrl-C: say what this run wrote (complete files only) and what was left alone.

    Parameters
    ----------
    since : int, optional
        Files written by this process before the run started (not listed).
    """
    from pptnc_proof.output import committed_files

    kept = committed_files(since)
    if kept:
        typer.echo(f"interrupted: kept {len(kept)} complete file(s) written before Ctrl-C: " + ", ".join(kept),
                   err=True)
    else:
        typer.echo("interrupted: nothing of this run was written; earlier outputs are unchanged", err=True)


_INTERRUPTED = []


def _on_sigint(signum, frame):
    """SIGINT handler: remember that Ctrl-C was pressed, then interrupt as Python does."""
    _INTERRUPTED.append(signum)
    raise KeyboardInterrupt


def main(argv=None):
    """Entry point of the ``pptnc`` console script.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The process exit code.
    """
    import signal

    from pptnc_proof.output import commit_count

    _register_all()
    args = list(sys.argv[1:] if argv is None else argv)
    _INTERRUPTED.clear()
    previous = signal.getsignal(signal.SIGINT)
    if previous is signal.default_int_handler:
        signal.signal(signal.SIGINT, _on_sigint)  # typer turns KeyboardInterrupt into a bare exit 130
    try:
        _run(args, commit_count())
    finally:
        if previous is signal.default_int_handler:
            signal.signal(signal.SIGINT, previous)


def _run(args, since):
    """Run the app on ``args`` and exit with the mapped code (see :func:`main`)."""
    try:
        exit_code = app(args, standalone_mode=False)
    except PPTNCError as error:
        report_error(error, "--json" in args)
        sys.exit(error.exit_code)
    except typer.Exit as done:
        if _INTERRUPTED or done.exit_code == 130:
            report_interrupt(since)
        sys.exit(done.exit_code)
    except (typer.Abort, KeyboardInterrupt):
        report_interrupt(since)
        sys.exit(130)
    except OSError as error:  # a write that did not go through pptnc_proof.output, a vanished file
        where = f"{error.filename}: " if error.filename else ""
        report_error(PPTNCError(f"{where}{error.strerror or error}", code="os-error"), "--json" in args)
        sys.exit(2)
    except Exception as click_error:  # click usage errors carry their own exit code
        exit_code = getattr(click_error, "exit_code", None)
        if exit_code is None:
            raise
        show = getattr(click_error, "show", None)
        if show is not None:
            show()
            if "--json" in args and exit_code == 2:
                message = click_error.format_message() if hasattr(click_error, "format_message") else str(click_error)
                typer.echo(json.dumps({"error": {"code": "usage", "message": message}}))
        sys.exit(exit_code)
    if _INTERRUPTED or exit_code == 130:  # typer turns a KeyboardInterrupt into a returned 130
        report_interrupt(since)
        sys.exit(130)
    sys.exit(exit_code if isinstance(exit_code, int) else 0)
