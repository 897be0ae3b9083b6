"""The ``pptnc`` entry point: every command registered, errors mapped to exit codes once, one line each."""

import json

import pytest
import typer

from pptnc_proof import __version__
from pptnc_proof.cli import COMMAND_MODULES, app, main
from pptnc_proof.errors import ConditionViolation, DivergenceError, InputError


def _run(args, capsys):
    with pytest.raises(SystemExit) as done:
        main(args)
    out = capsys.readouterr()
    return done.value.code, out.out, out.err


def test_version(capsys):
    """--version prints the package version and exits 0."""
    code, out, _ = _run(["--version"], capsys)
    assert code == 0 and out.strip() == f"pptnc-proof {__version__}"


def test_every_command_module_registers_its_command(capsys):
    """Each of the command modules adds a command of its name to the app (lemmas, check, …, report)."""
    code, out, _ = _run(["--help"], capsys)
    assert code == 0
    names = [m.rsplit(".", 1)[1].removesuffix("_cmd") for m in COMMAND_MODULES]
    assert names == ["lemmas", "check", "scenarios", "robots", "audit", "simulate", "compare", "fidelity", "sweep",
                     "tune", "report", "prove", "codegen"]
    registered = {c.name or c.callback.__name__ for c in app.registered_commands}
    assert set(names) <= registered
    for name in names:
        assert name in out


def test_unknown_command_is_a_usage_error(capsys):
    """An unknown sub-command exits 2 (usage error), not 0 or a traceback."""
    code, _, err = _run(["no-such-command"], capsys)
    assert code == 2 and "No such command" in err


@pytest.mark.parametrize("error, exit_code", [(InputError("bad file", code="missing-file"), 2),
                                              (ConditionViolation("beta <= 0", code="beta-nonpositive"), 1),
                                              (DivergenceError("joint 1 diverged", time=0.1, joint=0), 3)])
def test_errors_map_to_their_exit_codes_with_one_line(error, exit_code, capsys, monkeypatch):
    """A PPTNCError from a command exits with its own code and prints ``error [code]: message`` on stderr,
    or a JSON error object on stdout with --json."""
    def failing(as_json: bool = typer.Option(False, "--json", help="JSON.")):
        """Fail."""
        raise error

    monkeypatch.setattr(app, "registered_commands", list(app.registered_commands))
    app.command("fail-for-test")(failing)
    code, out, err = _run(["fail-for-test"], capsys)
    assert code == exit_code and err.strip() == f"error [{error.code}]: {error.message}" and out == ""
    code, out, err = _run(["fail-for-test", "--json"], capsys)
    assert code == exit_code and json.loads(out) == {"error": {"code": error.code, "message": error.message}}


def test_interrupt_exits_130(capsys, monkeypatch):
    """Ctrl-C in a command exits 130 (the shell convention), without a traceback."""
    def interrupted():
        """Interrupt."""
        raise KeyboardInterrupt

    monkeypatch.setattr(app, "registered_commands", list(app.registered_commands))
    app.command("interrupt-for-test")(interrupted)
    code, _, err = _run(["interrupt-for-test"], capsys)
    assert code == 130 and "Traceback" not in err
