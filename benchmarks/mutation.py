"""Mutation testing of the verdict rules, by hand (not in CI): do the tests notice a wrong rule?

Each mutant is one *semantic* change to the theory (Theorem 1's constants),
the audit (proof steps, residual bound, claims), the checker (the verdict
ladder's rules) or the lemma verifier — a wrong constant, a flipped
comparison, a tolerance made 10⁶× looser, a check hard-wired to pass — the
kinds of mistakes a reviewer worries about (mutmut-style operator mutants of
every token would be thousands of runs on a 2-core machine; these are the
ones whose survival would let a verdict lie). For each mutant the script
copies the repository to a scratch folder, applies the change (it must match
exactly once), runs the test files that own the mutated module, and records
*killed* (a test failed), *survived* (every test passed) or *not applicable*
(the source no longer contains the text: the mutant must be updated).

Usage::

    python benchmarks/mutation.py [--only SUBSTRING] [--jobs N] [--json OUT]

The score is ``killed / (killed + survived)``; the run prints each survivor.
Survivors are either killed by a new test or argued equivalent in the
project's notes. Time: about 20-40 s per mutant on a quiet 2-core machine.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

__all__ = ["MUTANTS", "TESTS", "run_mutant", "main"]

ROOT = Path(__file__).resolve().parents[1]

#: Test files run for the mutants of each area (those that own the mutated modules).
TESTS = {
    "theory": ["tests/pptnc_proof/theory", "tests/pptnc_proof/analysis/checker/test_hypotheses.py"],
    "audit": ["tests/pptnc_proof/analysis/audit"],
    "checker": ["tests/pptnc_proof/analysis/checker", "tests/pptnc_proof/cli/test_check_cmd.py"],
    "lemmas": ["tests/lemmas"],
    "theorem1p": ["tests/pptnc_proof/theory/proof/test_theorem1p.py", "tests/pptnc_proof/theory/test_constants.py",
                  "tests/pptnc_proof/theory/test_constants_numeric.py",
                  "tests/pptnc_proof/theory/test_theorem.py::test_theorem_1p_constants_term_by_term",
                  "tests/pptnc_proof/theory/test_theorem.py::test_theorem_1p_constants_both_sides",
                  "tests/pptnc_proof/analysis/checker/test_coverage.py",
                  "tests/pptnc_proof/analysis/checker/test_hypotheses.py::test_theorem_1p_settling_bound_both_sides",
                  "tests/pptnc_proof/analysis/checker/test_ladder.py::"
                  "test_declared_eta_bar_is_compared_with_the_simulated_eta"],
}

_P = "pptnc_proof/"
#: ``(area, file, old text, new text, what the mutant does)``.
MUTANTS = [
    # ---------------------------------------------------------------- theory
    ("theory", _P + "theory/theorem.py", "return min(2.0 ** 0.75 * k_min(controller), controller.r1)",
     "return min(2.0 ** 0.5 * k_min(controller), controller.r1)", "alpha with 2^(1/2) instead of 2^(3/4)"),
    ("theory", _P + "theory/theorem.py", "return 2.0 * r2 - 4.5 * rho ** (4.0 / 3.0) * r2",
     "return 2.0 * r2 - 4.0 * rho ** (4.0 / 3.0) * r2", "beta with 4 instead of 9/2"),
    ("theory", _P + "theory/theorem.py", "return min(2.0 * c_min(controller), beta_leakage_term(controller.r2, "
     "controller.rho))", "return min(2.0 * c_min(controller), 2.0 * beta_leakage_term(controller.r2, "
     "controller.rho))", "beta's leakage branch doubled"),
    ("theory", _P + "theory/theorem.py", "return gamma_bar(alpha(c), beta(c) / 3.0, P62, Q62, c.phi)",
     "return gamma_bar(alpha(c), beta(c), P62, Q62, c.phi)", "gamma_required without beta/3"),
    ("theory", _P + "theory/theorem.py", "return Tc * gamma_required_value / gamma_value",
     "return Tc * gamma_value / gamma_required_value", "guaranteed time ratio inverted"),
    ("theory", _P + "theory/theorem.py", "+ s / 4.0 * c.r1 * 0.75 ** 3", "+ s / 4.0 * c.r1 * 0.75 ** 2",
     "Lambda2's (3/4)^3 term with (3/4)^2"),
    ("theory", _P + "theory/theorem.py", "+ s / 12.0 * (c.r2 / c.lam ** 2) * sigma ** 4",
     "+ s / 12.0 * (c.r1 / c.lam ** 2) * sigma ** 4", "Lambda2 uses r1 for r2"),
    ("theory", _P + "theory/theorem.py", "+ 3.0 * s / 4.0 * c.r2 / (c.lam ** 2 * c.rho ** 4) * sigma ** 4",
     "+ 3.0 * s / 4.0 * c.r2 / (c.lam ** 2 * c.rho ** 3) * sigma ** 4", "Lambda2's rho^-4 as rho^-3"),
    ("theory", _P + "theory/theorem.py", "return controller.l1 + controller.l2 + 0.5 * (a ** 2 + gap2 + d_bar ** 2 "
     "+ delta ** 2)", "return controller.l1 + controller.l1 + 0.5 * (a ** 2 + gap2 + d_bar ** 2 + delta ** 2)",
     "Lambda1 with l1 for l2"),
    ("theory", _P + "theory/theorem.py", "TANH_GAP = 1.0 - math.tanh(1.0)", "TANH_GAP = 1.0 - math.tanh(2.0)",
     "Delta_bar with tanh 2"),
    # ---------------------------------------------------------------- audit
    ("audit", _P + "analysis/audit/residual.py", "return s * (alpha * V**0.75 + beta / 3 * V**2)",
     "return s * (alpha * V**0.75 + beta * V**2)", "(62) decay with beta V^2 (no 1/3)"),
    ("audit", _P + "analysis/audit/residual.py", "return s * (alpha * V**0.75 + beta / 3 * V**2)",
     "return s * (alpha * V**0.5 + beta / 3 * V**2)", "(62) decay with V^(1/2)"),
    ("audit", _P + "analysis/audit/residual.py", "return e1**2 / 2, s2**2 / 2, sigma_tilde**2 / (2 * lam)",
     "return e1**2 / 2, s2**2 / 2, sigma_tilde**2 / lam", "V with the weight of sigma_tilde^2 doubled"),
    ("audit", _P + "analysis/audit/__init__.py", "steps.step_62(t, Vdot, V, consts.s, consts.alpha, consts.beta, "
     "Lambda2),", "steps.step_62(t, Vdot_model, V, consts.s, consts.alpha, consts.beta, Lambda2),",
     "the actual closed loop's (62) fed the proof model's V-dot"),
    ("audit", _P + "analysis/audit/steps.py", "RTOL = 1e-9", "RTOL = 1e-3", "pointwise tolerance 10^6 x looser"),
    ("audit", _P + "analysis/audit/steps.py", "ok = diff <= 1e-7 * np.asarray(scale, dtype=float) + ATOL",
     "ok = diff <= 1e-1 * np.asarray(scale, dtype=float) + ATOL", "identity tolerance 10^6 x looser"),
    ("audit", _P + "analysis/audit/steps.py", "constant = a**2 / 2 + np.asarray(delta, dtype=float) ** 2 / 2",
     "constant = a**2 + np.asarray(delta, dtype=float) ** 2", "Young constants of (45) loosened"),
    ("audit", _P + "analysis/audit/steps.py", "constant = np.asarray(d_bar, dtype=float) ** 2 / 2",
     "constant = np.asarray(d_bar, dtype=float) ** 2", "Young constant of (47) loosened"),
    ("audit", _P + "analysis/audit/steps.py", "lhs, np.zeros_like(lhs), sigma**4 / 12)",
     "lhs, np.zeros_like(lhs), sigma**4 / 6)", "AM-GM constant 1/12 loosened to 1/6"),
    ("audit", _P + "analysis/audit/steps.py", "variable = 2.25 * rho ** (4 / 3) * sigma_tilde**4",
     "variable = 4.5 * rho ** (4 / 3) * sigma_tilde**4", "Lemma 5 coefficient doubled"),
    ("audit", _P + "analysis/audit/steps.py", "LOOSE_FACTOR = 1e3", "LOOSE_FACTOR = 1e30",
     "holds-loose never reported"),
    ("audit", _P + "analysis/audit/steps.py", "    if not holds_all:\n        return \"fails\"",
     "    if False:\n        return \"fails\"", "a step that cannot fail"),
    ("audit", _P + "analysis/audit/__init__.py", "VACUOUS_E1 = math.pi", "VACUOUS_E1 = 100 * math.pi",
     "vacuity threshold 100 pi"),
    ("audit", _P + "analysis/audit/__init__.py", "return not (np.all(np.isfinite(bound)) and float(np.max(bound)) "
     "< VACUOUS_E1)", "return False", "a residual bound that is never vacuous"),
    ("audit", _P + "analysis/audit/__init__.py", "    ok = np.all(flat >= 0, axis=1)",
     "    ok = np.ones(flat.shape[0], dtype=bool)", "a settling claim that cannot fail"),
    ("audit", _P + "analysis/audit/__init__.py", "    step_results = tuple(step_results) + (claims if settling_claims "
     "else ())", "    step_results = tuple(step_results)", "settling claims dropped from the verdict"),
    ("audit", _P + "analysis/audit/__init__.py", "    if settling_claims and not scenario.simulation.duration > "
     "scenario.controller.Tc:", "    if False:", "duration < Tc accepted"),
    # ---------------------------------------------------------------- checker
    ("checker", _P + "analysis/checker/hypotheses.py", "    if not 0 < c.p < 1:", "    if not 0 < c.p <= 1:",
     "p = 1 accepted"),
    ("checker", _P + "analysis/checker/hypotheses.py", "    if not c.q > 1:", "    if not c.q >= 1:",
     "q = 1 accepted"),
    ("checker", _P + "analysis/checker/hypotheses.py", "RHO_MAX = (2.0 / 3.0) ** 1.5", "RHO_MAX = (2.0 / 3.0) ** 1.0",
     "rho limit (2/3)"),
    ("checker", _P + "analysis/checker/hypotheses.py", "        if not all(v > 0 for v in values):",
     "        if not any(v > 0 for v in values):", "one positive joint gain suffices"),
    ("checker", _P + "analysis/checker/hypotheses.py", "    if t > tc:", "    if t > 2 * tc:",
     "theorem's bound allowed up to 2 Tc"),
    ("checker", _P + "analysis/checker/practical.py", "LOOP_GAIN_LIMIT = 2.0", "LOOP_GAIN_LIMIT = 20.0",
     "sampled-loop limit 20"),
    ("checker", _P + "analysis/checker/practical.py", "    if floor > tol:", "    if floor > 10 * tol:",
     "e1 floor against 10 tol"),
    ("checker", _P + "analysis/checker/practical.py", "    ripple = [h * a for a in loops.floor_s2]",
     "    ripple = [0.0 for a in loops.floor_s2]", "s2 loop can never fail"),
    ("checker", _P + "analysis/checker/practical.py", "    if T[i] > tc:", "    if T[i] > 10 * tc:",
     "torque-limited settling bound against 10 Tc"),
    ("checker", _P + "analysis/checker/practical.py", "    if worst > 1.0:", "    if worst > 2.0:",
     "reference torque allowed up to 2 tau_max"),
    ("checker", _P + "analysis/checker/practical.py", "ARMATURE_COND_LIMIT = 1.0e3", "ARMATURE_COND_LIMIT = 1.0e9",
     "missing armature never a violation"),
    ("checker", _P + "analysis/checker/practical.py", "    if not (math.isfinite(s) and s >= 2.2250738585072014e-308):",
     "    if False:", "overflowing s accepted"),
    ("checker", _P + "analysis/checker/practical.py", "                         + current.gravity(q_d[rows]) + "
     "tau_d[rows])", "                         + current.gravity(q_d[rows]))", "reference torque ignores tau_d"),
    ("checker", _P + "analysis/checker/coverage.py", "    if np.all(off <= GAIN_TOLERANCE):",
     "    if True:", "input gain always covered"),
    ("checker", _P + "analysis/checker/coverage.py", "    over = peak > d_bar * (1 + 1e-12)",
     "    over = peak > 10 * d_bar", "tau_d up to 10 d_bar accepted"),
    ("checker", _P + "analysis/checker/coverage.py", "    if c.eta_drive == \"g\":", "    if False:",
     "g drive not a gap"),
    ("checker", _P + "analysis/checker/empirical.py", "        return self.evaluated and (self.diverged or not "
     "self.error_after_Tc <= tol)", "        return self.evaluated and self.diverged",
     "only divergence is a counterexample"),
    ("checker", _P + "analysis/checker/empirical.py", "    late = t >= Tc - 1e-12", "    late = t >= Tc + 1.0",
     "errors judged 1 s after Tc"),
    ("checker", _P + "analysis/checker/empirical.py", "    outside = np.any(abs_e1 > tol, axis=2)  # (T, B)",
     "    outside = np.all(abs_e1 > tol, axis=2)  # (T, B)", "settling judged on the best joint"),
    ("checker", _P + "analysis/checker/empirical.py", "    if not sim.duration > c.Tc:", "    if False:",
     "runs shorter than Tc accepted"),
    ("checker", _P + "analysis/checker/report.py", "        return not self.failing_levels", "        return True",
     "every report passes"),
    ("checker", _P + "analysis/checker/report.py", "        return tuple(level.name for level in self.levels\n"
     "                     if level.fails or", "        return tuple(level.name for level in self.levels\n"
     "                     if False or", "failing levels ignored"),
    ("checker", _P + "analysis/checker/ladder.py", "    bad = [f for f in findings if f.severity == \"violation\"]\n"
     "    evidence = \"Theorem", "    bad = []\n    evidence = \"Theorem", "hypotheses level cannot fail"),
    # ---------------------------------------------------------------- lemmas
    ("lemmas", "lemmas/lemma3.py", "    bad = (gap < 0) | (gap > kappa * vs)", "    bad = (gap < 0) & (gap > kappa * vs)",
     "Lemma 3 sampled comparison always passes"),
    ("lemmas", "lemmas/lemma3.py", "KAPPA = 0.2785", "KAPPA = 0.27", "kappa below W(1/e)"),
    ("lemmas", "lemmas/lemma3.py", "    ok = all((derivative_ok, decreasing, ends, h_form, value_ok, fixed, lambert, "
     "check_w))", "    ok = True", "Lemma 3 symbolic obligation hard-wired ok"),
    ("lemmas", "lemmas/lemma1.py", "        if err > 1e-7:", "        if err > 1e7:", "Lemma 1 sampled tolerance 1e7"),
    ("lemmas", "lemmas/lemma1.py", "    ok = all((step1, step2, sum_ok, step3, beta_gamma, step5))", "    ok = True",
     "Lemma 1 derivation hard-wired ok"),
    ("lemmas", "lemmas/lemma1.py", "        if not integral.overlaps(closed):", "        if False:",
     "Lemma 1 certified comparison always passes"),
    ("lemmas", "lemmas/lemma2.py", "        if gap < -1e-12 * scale:", "        if gap < -1e12 * scale:",
     "Lemma 2 case tolerance 1e12"),
    ("lemmas", "lemmas/lemma2.py", "        if t > consts[-1] * (1 + 1e-9):", "        if t > consts[-1] * 1e9:",
     "Lemma 2 reaching time against 1e9 Tc"),
    ("lemmas", "lemmas/lemma2.py", "    ok = split and scaled and positive", "    ok = True",
     "Lemma 2 case reduction hard-wired ok"),
    ("lemmas", "lemmas/lemma4.py", "        if lhs < rhs * (1 - 1e-12) - 1e-300:", "        if lhs < rhs * 1e-7:",
     "Lemma 4 sampled comparison 1e7 looser"),
    ("lemmas", "lemmas/lemma4.py", "    ok = all(results)", "    ok = True", "Lemma 4 SOS hard-wired ok"),
    ("lemmas", "lemmas/lemma5.py", "    bad = lhs > rhs * (1 + 1e-12)", "    bad = lhs > rhs * 1e7",
     "Lemma 5 sampled tolerance 1e7"),
    ("lemmas", "lemmas/lemma5.py", "    ok = const_ok and sos_ok", "    ok = True", "Lemma 5 instance hard-wired ok"),
    ("lemmas", "lemmas/bounds.py", "    bad = x ** p > (x + c) * (1 + 1e-13)", "    bad = x ** p > (x + c) * 1e7",
     "B1 sampled tolerance 1e7"),
    ("lemmas", "lemmas/bounds.py", "    ok = sp.expand(slack - (st - s) ** 2 / 2) == 0", "    ok = True",
     "B2 symbolic hard-wired ok"),
    ("lemmas", "lemmas/bounds.py", "        if ratio > constant * (1 + 1e-9):", "        if ratio > constant * 1e9:",
     "B3 sampled tolerance 1e9"),
    ("lemmas", "lemmas/bounds.py", "    ok = all((expansion, split, b3_ok, l5_ok, rho_ok))", "    ok = True",
     "B4 symbolic hard-wired ok"),
    ("lemmas", "lemmas/base.py", "        ok, detail = False, f\"check raised {type(error).__name__}: {error}\"",
     "        ok, detail = True, f\"check raised {type(error).__name__}: {error}\"", "a crashing check passes"),
    ("lemmas", "lemmas/lemma1.py", "    grows = parts[0] < parts[1] < parts[2] and parts[2] > 10 * abs(formula)",
     "    grows = True", "Lemma 1 teeth always find a violation"),
    # ---------------------------------------------------------------- Theorem 1′ (constants, steps, verdicts)
    ("theorem1p", _P + "theory/constants_numeric.py", "    return min(c_min, -9/2*rho**(4/3)*r2 + 2*r2)",
     "    return min(2*c_min, -9/2*rho**(4/3)*r2 + 2*r2)", "Theorem 1′: beta' with Theorem 1's 2 c_min"),
    ("theorem1p", _P + "theory/constants_numeric.py", "    return tau_max*max(0, 1 - b_lo)",
     "    return tau_max*abs(1 - b_lo)", "Theorem 1′: D_bar counts b > 1 too"),
    ("theorem1p", _P + "theory/constants_numeric.py",
     "    return (3/4)*Tc**(1/3)*input_gain_deficit**(4/3)/(gamma**(1/3)*c_min**(1/3))",
     "    return (1/2)*Tc**(1/3)*input_gain_deficit**(4/3)/(gamma**(1/3)*c_min**(1/3))",
     "Theorem 1′: Lambda_b with 1/2 for Lemma 5's 3/4"),
    ("theorem1p", _P + "theory/theorem.py", "    lam2 = numeric.Lambda2_1p(base.Lambda2, lam_b, lam_eta)  # Λ2′",
     "    lam2 = numeric.Lambda2_1p(base.Lambda2, lam_b, 0.0)  # Λ2′", "Theorem 1′: Lambda_eta left out of Lambda2'"),
    ("theorem1p", _P + "theory/constants.py",
     "    return w_y * (s * S[\"c_min\"]) ** power * bound ** _r(Fraction(4, 3))",
     "    return w_y * (s * S[\"c_min\"]) ** power * bound ** _r(Fraction(3, 4))",
     "Theorem 1′: Lemma 5's constant with bound^(3/4) (definition)"),
    ("theorem1p", _P + "theory/constants.py", "    return 2 * S[\"c_min\"] - 4 * w_x * S[\"c_min\"]",
     "    return 2 * S[\"c_min\"] - 2 * w_x * S[\"c_min\"]", "Theorem 1′: beta' takes an eighth, not a quarter"),
    ("theorem1p", _P + "theory/proof/theorem1p.py", "    b_hyps = ((sp.Ge(S.b, X.b_lo), \"assumed\",",
     "    b_hyps = ((sp.Ge(S.b, X.b_lo / 2), \"assumed\",", "Theorem 1′ step 1p.b: hypothesis b >= b_lo/2"),
    ("theorem1p", _P + "theory/proof/theorem1p.py",
     "             model.fix_tau((S.b - 1) * S.s2 * model.law.sat(S.tau)), X.D * sp.Abs(S.s2), \"smt\", hypotheses=b_hyps),",
     "             model.fix_tau((S.b - 1) * S.s2 * model.law.sat(S.tau)), X.D * sp.Abs(S.s2) / 2, \"smt\", "
     "hypotheses=b_hyps),", "Theorem 1′ step 1p.b: rhs D_bar|s2|/2"),
    ("theorem1p", _P + "theory/proof/theorem1p.py",
     "             -s * S.c1 / 2 * S.e1 ** 4 + quarter * s * S.c_min * S.e1 ** 4, -s * C.beta * V1 ** 2, \"smt\"),",
     "             -s * S.c1 / 2 * S.e1 ** 4 + 2 * quarter * s * S.c_min * S.e1 ** 4, -s * C.beta * V1 ** 2, \"smt\"),",
     "Theorem 1′ step 59b': Lemma 5's share doubled"),
    ("theorem1p", _P + "theory/proof/theorem1p.py",
     "    use = LemmaUse(\"LEMMA5\", {\"iota1\": 1, \"iota2\": 3, \"iota3\": S.s * S.c_min},",
     "    use = LemmaUse(\"LEMMA5\", {\"iota1\": 1, \"iota2\": 3, \"iota3\": 2 * S.s * S.c_min},",
     "Theorem 1′ Young steps at iota3 = 2 s c_min"),
    ("theorem1p", _P + "theory/proof/theorem1p.py",
     "    hyps = [sp.Gt(S.e1, 0), sp.Gt(S.e1 * S.eta, lam_ + S.e1 * sp.Abs(L.xi1_bar(S.e1)))]",
     "    hyps = [sp.Gt(S.e1, 0), sp.Gt(S.e1 * S.eta, lam_)]", "Theorem 1′ e1*eta family without the |xi1_bar| margin"),
    ("theorem1p", _P + "analysis/checker/coverage.py", "    if disturbance.severity != \"info\":",
     "    if False:", "Theorem 1′ coverage ignores the disturbance bound"),
    ("theorem1p", _P + "analysis/checker/coverage.py", "    if t1p is not None and t1p.severity == \"info\":",
     "    if t1p is not None:", "Theorem 1′ coverage from an open item"),
    ("theorem1p", _P + "analysis/checker/hypotheses.py", "    if t > consts.Tc:\n        return _finding(\"theorem-1p",
     "    if t > 2 * consts.Tc:\n        return _finding(\"theorem-1p", "Theorem 1′ settling bound compared with 2 Tc"),
    ("theorem1p", _P + "analysis/checker/ladder.py", "    if seen > declared:", "    if seen > 10 * declared:",
     "Theorem 1′ declared eta_bar compared with 10x the simulated eta"),
]


def _copy(dst):
    """A scratch copy of what the tests import and read (the package, the lemmas, the tests, the data)."""
    for name in ("pptnc_proof", "lemmas", "tests", "pyproject.toml", "docs", "README.md", "examples", "benchmarks"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dst / name, symlinks=True, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        elif src.exists():
            shutil.copy2(src, dst / name)


def run_mutant(mutant, timeout=1800):
    """Apply one mutant in a scratch copy and run its area's tests.

    Parameters
    ----------
    mutant : tuple
        An entry of :data:`MUTANTS`.
    timeout : float, optional
        Seconds for the test run.

    Returns
    -------
    dict
        ``{"mutant", "area", "file", "status" ("killed"|"survived"|"not applicable"), "seconds", "failed"}``.
    """
    area, rel, old, new, what = mutant
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="pptnc-mutant-") as tmp:
        dst = Path(tmp)
        _copy(dst)
        path = dst / rel
        text = path.read_text()
        if text.count(old) != 1:
            return {"mutant": what, "area": area, "file": rel, "status": "not applicable",
                    "seconds": 0.0, "failed": f"the text occurs {text.count(old)} times"}
        path.write_text(text.replace(old, new))
        env = dict(os.environ, PYTHONPATH=str(dst), PYTHONDONTWRITEBYTECODE="1")
        args = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *TESTS[area]]
        try:
            done = subprocess.run(args, cwd=dst, env=env, capture_output=True, text=True, timeout=timeout)
            code, out = done.returncode, done.stdout
        except subprocess.TimeoutExpired:
            code, out = -1, "timeout"
    failed = [line for line in out.splitlines() if line.startswith("FAILED")][:1]
    status = "survived" if code == 0 else "killed"
    return {"mutant": what, "area": area, "file": rel, "status": status,
            "seconds": round(time.perf_counter() - start, 1), "failed": failed[0] if failed else out[-200:]}


def main(argv=None):
    """Run the mutants (see the module docstring) and print the score.

    Parameters
    ----------
    argv : list of str, optional

    Returns
    -------
    int
        0 (the score is a measurement, not a pass/fail).
    """
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", default="", help="Run the mutants whose description or file contains this.")
    parser.add_argument("--jobs", type=int, default=1, help="Mutants run at once.")
    parser.add_argument("--json", default=None, help="Write the results to this file.")
    args = parser.parse_args(argv)
    chosen = [m for m in MUTANTS if args.only in m[4] or args.only in m[1]]
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        results = []
        for result in pool.map(run_mutant, chosen):
            results.append(result)
            print(f"{result['status']:>14}  {result['seconds']:6.1f}s  [{result['area']}] {result['mutant']}",
                  flush=True)
    killed = sum(r["status"] == "killed" for r in results)
    survived = [r for r in results if r["status"] == "survived"]
    stale = [r for r in results if r["status"] == "not applicable"]
    scored = killed + len(survived)
    print(f"\nscore: {killed}/{scored} killed ({100 * killed / max(1, scored):.0f} %); "
          f"{len(stale)} not applicable")
    for r in survived:
        print(f"  SURVIVED: [{r['area']}] {r['mutant']} ({r['file']})")
    for r in stale:
        print(f"  STALE: [{r['area']}] {r['mutant']} ({r['file']}): {r['failed']}")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
