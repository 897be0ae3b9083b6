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

__all__ = ["app", "main", "COMMAND_MODULES"]

#: Sub-command modules, each with a ``register(app)`` function.
COMMAND_MODULES = (
    "pptnc_proof.cli.lemmas_cmd",
    "pptnc_proof.cli.check_cmd",
    "pptnc_proof.cli.scenarios_cmd",
    "pptnc_proof.cli.audit_cmd",
    "pptnc_proof.cli.simulate_cmd",
    "pptnc_proof.cli.compare_cmd",
    "pptnc_proof.cli.sweep_cmd",
    "pptnc_proof.cli.report_cmd",
    "pptnc_proof.cli.prove_cmd",
)

app = typer.Typer(
    name="pptnc",
    help="Verify, stress-test and document the stability claims of the PPTNC "
    "controller (Sai, Xu & Zhang, Neural Comput. & Applic. 2023).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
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


def _register_all():
    """Import every command module and let it add its commands to ``app``."""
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
    _register_all()
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        exit_code = app(args, standalone_mode=False)
    except PPTNCError as error:
        report_error(error, "--json" in args)
        sys.exit(error.exit_code)
    except typer.Exit as done:
        sys.exit(done.exit_code)
    except (typer.Abort, KeyboardInterrupt):
        typer.echo("aborted", err=True)
        sys.exit(130)
    except Exception as click_error:  # click usage errors carry their own exit code
        exit_code = getattr(click_error, "exit_code", None)
        if exit_code is None:
            raise
        show = getattr(click_error, "show", None)
        if show is not None:
            show()
        sys.exit(exit_code)
    sys.exit(exit_code if isinstance(exit_code, int) else 0)
