"""The printer of the numeric law: the generated file is current, and an edit of the sympy law reaches both the
prover and the simulator (one law, by construction)."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import sympy as sp

from pptnc_proof.dynamics import law_generated, lawgen

ROOT = Path(__file__).resolve().parents[3]


def test_generated_law_is_current():
    """law_generated.py is exactly what the printer writes from today's sympy law (regenerate when this fails:
    python -m pptnc_proof.dynamics.lawgen)."""
    assert lawgen.generate_source() == lawgen.TARGET.read_text(encoding="utf-8")
    assert law_generated.LAW_SOURCE_SHA256 == lawgen.law_source_hash()


def test_coefficients_are_read_off_and_a_nonlinear_expression_is_refused():
    """_coefficients splits c_a·atom + c_p·atom³ exactly (here 2x + 5x³, asymmetric), and refuses x² + x."""
    x, y = sp.symbols("x y", real=True)
    assert lawgen._coefficients(2 * x + 5 * x ** 3, x, x ** 3, {}) == (2, 5)
    assert lawgen._coefficients(y * x + 3 * y * x ** 3, x, x ** 3, {}) == (y, 3 * y)
    with pytest.raises(ValueError):
        lawgen._coefficients(x ** 2 + x, x, x ** 3, {})


def test_printed_variants_differ_where_the_law_does():
    """The sat drive changes only the drive; (64) changes the torque, not κ_η (read from the printed source)."""
    source = lawgen.generate_source()
    g = source[source.index("def _drive_g("):source.index("def eta_part_g(")]
    sat = source[source.index("def _drive_sat("):source.index("def eta_part_sat(")]
    assert "tanh" in g and "min(" in sat
    torque = source[source.index("def _torque_g("):source.index("def _drive_g(")]
    torque_ns = source[source.index("def _torque_g_ns("):source.index("def _drive_g_ns(")]
    assert "s0" in torque_ns.split('"""')[2] and "s0" not in torque.split('"""')[2]


_PROBE = r"""
import json, sys
import numpy as np
import pptnc_proof as pp
from pptnc_proof.dynamics.simulate import simulate
from pptnc_proof.dynamics import kernel
scenario = pp.load_scenario("paper-2dof-tuned").with_simulation(duration=0.3)
record = simulate(scenario)
print(json.dumps({"tau": float(np.abs(record.tau).sum()), "law": kernel.LAW.__name__}))
"""


def _copy_package(tmp_path, edit=None):
    """A copy of the two packages in ``tmp_path`` (the sympy law edited by ``edit``), without caches."""
    for package in ("pptnc_proof", "lemmas"):
        shutil.copytree(ROOT / package, tmp_path / package, ignore=shutil.ignore_patterns("__pycache__"))
    if edit is not None:
        law = tmp_path / "pptnc_proof" / "theory" / "law.py"
        text = law.read_text(encoding="utf-8")
        old, new = edit
        assert text.count(old) == 1
        law.write_text(text.replace(old, new), encoding="utf-8")
    return tmp_path


def _run(root, code=None, args=None):
    """Run ``code`` or the CLI on the packages in ``root`` (a copy gets its own numba cache; this checkout uses
    its usual one)."""
    env = dict(os.environ, PYTHONPATH=str(root))
    if root != ROOT:
        env["NUMBA_CACHE_DIR"] = str(root / "numba-cache")
    command = [sys.executable, "-c", code] if code else [sys.executable, "-m", "pptnc_proof", *args]
    return subprocess.run(command, cwd=root, env=env, capture_output=True, text=True, timeout=1500)


@pytest.mark.slow
def test_an_edit_of_the_sympy_law_changes_both_prove_and_simulate(tmp_path):
    """(3/2) s2 → (1/2) s2 in ξ̄2 (37), edited in a copy of the package: the simulation's torque changes (the
    kernel prints the edited law, its generated file being stale) and so does the prover's account of (62).
    The unedited side is this checkout itself."""
    edit = ("+ sp.Rational(3, 2) * s2 + self.kappa_eta(eta))  # (37)",
            "+ sp.Rational(1, 2) * s2 + self.kappa_eta(eta))  # (37)")
    original = ROOT
    mutated = _copy_package(tmp_path / "mutated", edit)
    base, changed = _run(original, _PROBE), _run(mutated, _PROBE)
    assert base.returncode == 0 and changed.returncode == 0, base.stderr[-2000:] + changed.stderr[-2000:]
    base, changed = json.loads(base.stdout.splitlines()[-1]), json.loads(changed.stdout.splitlines()[-1])
    assert base["law"] == "pptnc_proof.dynamics.law_generated"  # the committed file, current
    assert changed["law"] != base["law"]  # stale: printed again from the edited law
    assert abs(changed["tau"] - base["tau"]) > 1e-6 * base["tau"]
    proofs = [_run(root, args=["prove", "paper-2dof", "--json"]) for root in (original, mutated)]
    first, second = (json.loads(p.stdout) for p in proofs)
    verdicts = lambda report: {o["id"]: o["verdict"] for o in report["obligations"]}  # noqa: E731
    assert verdicts(first) != verdicts(second)
