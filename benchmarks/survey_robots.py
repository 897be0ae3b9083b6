"""Survey of the example-robot-data arms under ``pptnc check`` (prints a markdown table; not a test).

Run: ``python benchmarks/survey_robots.py [--simulate] [--arms panda,ur5]``

For every arm of :data:`pptnc_proof.input.robots.ROBOTS` (its URDF unedited,
its default chain, its own effort limits, no armature: as published) a
scenario is written with **untuned** gains: the Sect. 4.2 design of
``paper-9dof-tuned`` with one ``k2 = 5``, ``c2 = 0.5`` for every joint (the
starting point the bundled ``panda`` and ``ur5`` were tuned from), a 1 ms
period, the held scheme, a start inside the limits (0 moved to leave room
for the ±0.1 rad box and the move) and the reference ``q0 + 0.3 (1 - exp(-t))``
on every joint. ``pptnc check`` runs on it (``--no-simulate`` unless
``--simulate``); the row gives what the arm states, the largest input gain
``b = 1/M_ii`` (from the check), and the verdict: exit code, failing levels
and the violation codes. Needs the ``[robots]`` extra.
"""

import argparse
import io
import json
import math
import sys
import tempfile
import time
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

CONTROLLER = """[controller]
p = 0.7
q = 1.2
phi = 0.95
rho = 0.5
k1 = 1.641
k2 = 5.0
c1 = 0.2871
c2 = 0.5
a = 0.177
l1 = 0.0002245
l2 = 1.508
r1 = 0.1
r2 = 0.79
lam = 0.1147
Tc = 8.0
eta0 = 0.0
sigma_hat0 = 10.0
"""


def _start(lower, upper):
    """0 moved into [lower + 0.11, upper - 0.31] (room for the box and the 0.3 rad move) where the range allows."""
    value = 0.0
    if math.isfinite(lower):
        value = max(value, lower + 0.11)
    if math.isfinite(upper):
        value = min(value, upper - 0.31)
    return value


def scenario_text(row, tau_max=None):
    """The untuned scenario of one surveyed arm."""
    q0 = [_start(lo, hi) for lo, hi in zip(row.lower, row.upper)]
    n = len(q0)
    arm = f'robot = "{row.name}"\n' + (f"tau_max = {list(tau_max)}\n" if tau_max else "")
    q_d = ", ".join(f'"{v:.4g} + 0.3*(1 - exp(-t))"' for v in q0)
    return (f'name = "survey-{row.name}"\n\n{CONTROLLER}\n[arm]\n{arm}\n[initial]\nq = {q0}\ndq = {[0.0] * n}\n'
            f"box_q = 0.1\nbox_dq = 0.1\n\n[reference]\nq_d = [{q_d}]\n\n[simulation]\nmode = \"digital\"\n"
            "dt = 0.001\nduration = 10.0\neta_update = \"held\"\n")


def run_check(path, simulate):
    """Exit code and JSON of ``pptnc check``."""
    from pptnc_proof.cli import main

    args = ["check", str(path), "--json"] + ([] if simulate else ["--no-simulate"])
    out = io.StringIO()
    with redirect_stdout(out), redirect_stderr(io.StringIO()):
        try:
            main(args)
            code = 0
        except SystemExit as done:
            code = done.code
    return code, json.loads(out.getvalue())


def verdict(code, data):
    """``exit 1: practical (sampling-floor-s2, armature-missing)``."""
    if code == 2:
        return f"exit 2: {data['error']['message']}"
    codes = sorted({f["code"] for f in data["violations"]})
    failing = ", ".join(data["failing_levels"]) or "none"
    return f"exit {code}: fails {failing}" + (f" ({', '.join(codes)})" if codes else "")


def main(argv=None):
    """Print the survey table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--simulate", action="store_true", help="run the empirical level too")
    parser.add_argument("--arms", default="", help="comma-separated subset of the registry")
    options = parser.parse_args(argv)
    from pptnc_proof.dynamics.arms.published import survey_robot
    from pptnc_proof.input.robots import ROBOTS

    names = [n for n in options.arms.split(",") if n] or list(ROBOTS)
    print("| arm | joints (locked) | position / velocity / effort limits | armature | max b | untuned check |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as folder:
        for name in names:
            row = survey_robot(name)
            if not row.loads:
                print(f"| {name} | | | | | refused: {row.reason} |")
                continue
            path = Path(folder) / f"{name}.toml"
            path.write_text(scenario_text(row))
            start = time.perf_counter()
            code, data = run_check(path, options.simulate)
            seconds = time.perf_counter() - start
            b = data.get("constants", {}).get("b_bar") if code != 2 else None
            stated = sum(math.isfinite(lo) and math.isfinite(hi) for lo, hi in zip(row.lower, row.upper))
            effort = f"{min(row.effort):g}-{max(row.effort):g} N m"
            velocity = f"{min(row.velocity):.3g}-{max(row.velocity):.3g}"
            locked = f" ({len(row.locked)})" if row.locked else ""
            b_text = f"{max(b):.3g}" if b else f"{row.b_max:.3g} (sampled)"
            print(f"| {name} | {len(row.joints)}{locked} | {stated}/{len(row.joints)} ranges; {velocity} /s; "
                  f"{effort} | {row.armature} | {b_text} | {verdict(code, data)} [{seconds:.0f} s] |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
