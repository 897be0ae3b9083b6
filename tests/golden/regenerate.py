"""Regenerate the ``--json`` outputs of the bundled scenarios (the redesign's regression baseline).

Runs ``check``, ``simulate``, ``audit --samples 20`` and ``compare`` (without figures: the JSON does not
depend on them) on every
bundled scenario through ``python -m pptnc_proof`` and writes one JSON file
per command and scenario. ``tests/golden/test_golden.py`` compares a fresh
run with the copies in ``tests/golden/before/`` (saved from the revision
before the layout redesign) to 1e-12 relative, timings and dates aside.

Usage::

    python tests/golden/regenerate.py OUT_DIR [--source REPO_ROOT] [--only CMD ...]

``--source`` runs the package of another checkout (for example a
``git worktree`` of an older revision) instead of this one.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

__all__ = ["SCENARIOS", "COMMANDS", "PINNED", "run_command", "main"]

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]

#: Bundled scenarios whose outputs are pinned.
SCENARIOS = ("paper-2dof", "paper-2dof-load", "paper-2dof-tuned", "paper-9dof", "paper-9dof-tuned",
             "paper-experiment", "paper-experiment-tuned")

#: Command name -> extra arguments (``{out}`` is a scratch directory).
COMMANDS = {
    "check": ["check", "{scenario}", "--json"],
    "simulate": ["simulate", "{scenario}", "--json", "--out", "{out}", "--no-figures"],
    "audit": ["audit", "{scenario}", "--json", "--samples", "20", "--out", "{out}", "--no-figures"],
    "compare": ["compare", "{scenario}", "--json", "--out", "{out}", "--no-figures"],
}


#: ``variant -> (golden command, scenarios, extra arguments)``: a default changed on purpose still
#: reproduces the golden numbers when the old behaviour is selected explicitly. The default digital
#: scheme moved from ``eta_update = "held"`` to ``"implicit"`` (the two-joint tuned files state it);
#: with ``--eta-update held`` every scenario's numbers are as before.
PINNED = {
    f"{command}-held": (command, SCENARIOS, ["--eta-update", "held"])
    for command in ("simulate", "audit", "compare")
}


def run_command(command, scenario, source=ROOT, extra=(), in_process=False):
    """Run one command on one scenario and return ``(exit_code, parsed JSON or None, stderr)``.

    Parameters
    ----------
    command : str
        A key of :data:`COMMANDS` or of :data:`PINNED`.
    scenario : str
        A bundled scenario name.
    source : pathlib.Path
        Repository root whose ``pptnc_proof`` is imported.
    extra : sequence of str
        Extra command-line arguments.
    in_process : bool, optional
        Run ``pptnc_proof.cli.main`` in this process (``source`` must be this checkout) instead of
        ``python -m pptnc_proof`` in a child: the same command on the same code, without the interpreter's
        start and the imports each time (the test suite's way; regenerating another revision needs a child).

    Returns
    -------
    tuple
    """
    if command in PINNED:
        command, _, pinned = PINNED[command]
        extra = list(pinned) + list(extra)
    with tempfile.TemporaryDirectory() as out:
        args = [a.format(scenario=scenario, out=out) for a in COMMANDS[command]] + list(extra)
        if in_process:
            if Path(source).resolve() != ROOT:
                raise ValueError("in_process runs this checkout only")
            code, stdout, stderr = _in_process(args, out)
        else:
            env = dict(os.environ, PYTHONPATH=str(source), COLUMNS="200")
            proc = subprocess.run([sys.executable, "-m", "pptnc_proof", *args], capture_output=True, text=True,
                                  env=env, cwd=out, timeout=1800)
            code, stdout, stderr = proc.returncode, proc.stdout, proc.stderr
    try:
        data = json.loads(stdout)
    except json.JSONDecodeError:
        data = None
    return code, data, stderr


def _in_process(args, cwd):
    """``pptnc ARGS`` through ``pptnc_proof.cli.main`` in this process, in ``cwd`` at 200 columns:
    ``(exit code, stdout, stderr)``."""
    import contextlib
    import io

    from pptnc_proof.cli import main as cli_main

    stdout, stderr = io.StringIO(), io.StringIO()
    here, columns = os.getcwd(), os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "200"
    code = 0
    try:
        os.chdir(cwd)
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            try:
                cli_main(args)
            except SystemExit as done:
                code = done.code if isinstance(done.code, int) else (0 if done.code is None else 1)
    finally:
        os.chdir(here)
        if columns is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = columns
    return code, stdout.getvalue(), stderr.getvalue()


def main(argv=None):
    """Command-line entry point (see the module docstring).

    Parameters
    ----------
    argv : list of str, optional

    Returns
    -------
    int
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--source", type=Path, default=ROOT)
    parser.add_argument("--only", nargs="*", default=list(COMMANDS))
    parser.add_argument("--scenarios", nargs="*", default=list(SCENARIOS))
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    for command in args.only:
        for scenario in args.scenarios:
            code, data, err = run_command(command, scenario, args.source.resolve())
            path = args.out / f"{command}--{scenario}.json"
            path.write_text(json.dumps({"exit_code": code, "output": data}, indent=1, sort_keys=True) + "\n")
            print(f"{command:9s} {scenario:24s} exit {code}" + ("" if data is not None else "  (no JSON: "
                                                                 + err.strip().splitlines()[-1][:80] + ")"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
