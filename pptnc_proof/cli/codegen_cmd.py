"""``pptnc codegen``: write the scenario's digital controller as C99 (one header, one source file).

The files are :mod:`pptnc_proof.analysis.codegen.generate`'s; each is written
atomically into ``--out`` (default ``pptnc-runs/codegen/<scenario>``). With
``--compile`` the source is also compiled with the system ``cc`` under the
strict flags (``-std=c99 -O2 -Wall -Wextra -Werror -pedantic``), the build
the tests run; ``pptnc simulate --controller c`` runs the same code in the
loop (:func:`pptnc_proof.cli.common.controller_option`).
"""

import json
from pathlib import Path

import typer

__all__ = ["register", "codegen_command"]

def _compile_check(paths):
    """Compile the source with the strict flags (no output kept); an InputError on failure."""
    import subprocess
    import tempfile

    from pptnc_proof.analysis.codegen.sil import STRICT_FLAGS, compiler
    from pptnc_proof.errors import InputError

    cc = compiler()
    with tempfile.TemporaryDirectory() as tmp:
        done = subprocess.run([cc, *STRICT_FLAGS, "-c", str(paths[1]), "-o", str(Path(tmp) / "controller.o")],
                              capture_output=True, text=True)
    if done.returncode != 0:
        first = next((line for line in done.stderr.splitlines() if "error" in line), done.stderr.strip())
        raise InputError(f"the C compiler rejected the generated controller: {first}", code="compile-failed")
    return f"{cc} {' '.join(STRICT_FLAGS)}"


def codegen_command(
    scenario_name: str = typer.Argument(..., metavar="SCENARIO|FILE",
                                        help="A bundled scenario (see `pptnc scenarios`) or a TOML file."),
    out: Path = typer.Option(None, "--out", help="Output directory (default pptnc-runs/codegen/<scenario>)."),
    dt: float = typer.Option(None, "--dt", help="Control period in s (overrides [simulation] dt)."),
    eta_update: str = typer.Option(None, "--eta-update",
                                   help="Digital scheme of eta: held | implicit | explicit (overrides the file)."),
    sigma_update: str = typer.Option(None, "--sigma-update",
                                     help="Digital scheme of sigma_hat (default: the eta scheme)."),
    tol: float = typer.Option(None, "--tol", help="The monitor's settling band on |e1| in rad (default 0.01)."),
    prefix: str = typer.Option("pptnc", "--prefix", help="Prefix of the C functions and types."),
    compile_: bool = typer.Option(False, "--compile", help="Also compile the source with cc under the strict "
                                  "flags (-std=c99 -O2 -Wall -Wextra -Werror -pedantic)."),
    as_json: bool = typer.Option(False, "--json", help="Print the result as JSON."),
):
    """Generate the scenario's digital controller as C99: a header and a source file, with a runtime monitor.

    The law is printed from the toolkit's sympy expressions; the solvers and
    the order of the period's updates are those of the implementation the
    toolkit simulates and checks (the file's control period and η/σ̂ scheme).
    """
    from pptnc_proof.analysis.codegen.generate import generate, write
    from pptnc_proof.cli.common import scheme_overrides
    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.output import check_writable, output_dir, safe_stem

    scenario = resolve_scenario(scenario_name).with_simulation(dt=dt, **scheme_overrides(eta_update, sigma_update))
    generated = generate(scenario, tol=tol, prefix=prefix)
    directory = output_dir(out, "codegen", safe_stem(scenario.name))
    check_writable(directory)
    paths = write(generated, directory)
    compiled = _compile_check(paths) if compile_ else None
    result = {"scenario": scenario.name, "sha256": scenario.sha256, "scheme": generated.scheme, "n": generated.n,
              "dt": generated.details["h"], "prefix": generated.prefix, "files": [str(p) for p in paths],
              "compiled_with": compiled, "monitor_flags": generated.details["flags"]}
    if as_json:
        typer.echo(json.dumps(result))
        return
    from pptnc_proof.cli.common import make_console, print_written

    console = make_console()
    console.print(f"{scenario.name}: the digital controller at dt = {generated.details['h']:g} s, scheme "
                  f"{generated.scheme}, {generated.n} joints, as C99 (prefix {generated.prefix}_)", markup=False)
    if compiled:
        console.print(f"compiles with {compiled}", markup=False)
    print_written(paths, console)


def register(app):
    """Add ``pptnc codegen`` to the app.

    Parameters
    ----------
    app : typer.Typer
    """
    from pptnc_proof.cli.common import register_command

    register_command(app, "codegen", codegen_command, {
        0: "the files were written",
        2: "bad input (a continuous-mode file, an unknown scheme), no C compiler for --compile, or an output "
           "directory that cannot be written"})
