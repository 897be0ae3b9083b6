"""Each bundled scenario's trajectory on this checkout against a previous revision, beside its own sensitivity.

Usage::

    python benchmarks/agreement.py --baseline REV [--scenarios NAME ...]

For every scenario, from its nominal start over its whole duration (its own ``[simulation]``):

- **agreement**: ``max |q_this − q_baseline|`` (rad) — the two revisions' trajectories;
- **sensitivity**: ``max |q(q0) − q(q0 + 1e-12)|`` (rad) on the baseline — how far a 1e-12 rad change of the
  start moves the same code's trajectory (a chattering or saturated run amplifies rounding-level differences;
  two implementations cannot agree more closely than this).

A scenario agrees when its agreement is ≤ 1e-9 rad, or ≤ its sensitivity where that is larger. The table is
what the README's "One law, compiled" section states.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ("paper-2dof", "paper-2dof-load", "paper-2dof-tuned", "paper-9dof", "paper-9dof-tuned",
             "paper-experiment", "paper-experiment-tuned")

_PROBE = r"""
import sys
import numpy as np
import pptnc_proof as pp
from pptnc_proof.dynamics.simulate import simulate
name, shift, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
plant = pp.resolve_scenario(name)
n = plant.n
q0 = np.zeros(n) if plant.scenario.initial.q is None else np.asarray(plant.scenario.initial.q, dtype=float)
dq0 = np.zeros(n) if plant.scenario.initial.dq is None else np.asarray(plant.scenario.initial.dq, dtype=float)
record = simulate(plant, batch_initial=((q0 + shift)[None], dq0[None]), keep=("q",))
np.save(out, record.q[:, 0, :])
"""


def _run(source, name, shift, folder):
    """The nominal trajectory ``(T, n)`` of ``name`` on the checkout ``source`` (start shifted by ``shift``)."""
    import numpy as np

    out = Path(folder) / f"{abs(hash((str(source), name, shift)))}.npy"
    env = dict(os.environ, PYTHONPATH=str(source))
    done = subprocess.run([sys.executable, "-c", _PROBE, name, repr(shift), str(out)], cwd=source, env=env,
                          capture_output=True, text=True, timeout=3000)
    if done.returncode:
        raise RuntimeError(done.stderr[-2000:])
    return np.load(out)


def main(argv=None):
    """Print the agreement table (and ``--json``)."""
    import numpy as np

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--baseline", required=True, help="git revision to compare with")
    parser.add_argument("--scenarios", nargs="*", default=list(SCENARIOS))
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory(prefix="pptnc-agreement-") as folder:
        base = Path(folder) / "base"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(base), args.baseline], check=True,
                       capture_output=True)
        try:
            for name in args.scenarios:
                this, before = _run(ROOT, name, 0.0, folder), _run(base, name, 0.0, folder)
                shifted = _run(base, name, 1e-12, folder)
                agreement = float(np.nanmax(np.abs(this - before)))
                sensitivity = float(np.nanmax(np.abs(shifted - before)))
                verdict = "agrees" if agreement <= max(1e-9, sensitivity) else "DIFFERS"
                rows.append({"scenario": name, "agreement": agreement, "sensitivity": sensitivity,
                             "verdict": verdict})
                print(f"{name:>24}: |q_this - q_baseline| = {agreement:.3g} rad; sensitivity to 1e-12 in q0 = "
                      f"{sensitivity:.3g} rad: {verdict}", flush=True)
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(base)], capture_output=True)
    if args.json:
        print(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
