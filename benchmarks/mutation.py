"""Mutation testing of the verdict rules, by hand (not in CI): does the quick loop notice a wrong rule?

Each mutant is one *semantic* change to the theory (the sympy source of
Theorem 1's constants, its numeric module regenerated), the prover (a solver
give-up, the exit code, the gap split), the evidence vocabulary, the audit
(proof steps, residual bound, settling claims), the checker (the verdict
ladder's rules), fidelity's agreement tolerances, tune's target, or the
lemma verifier — a wrong constant, a flipped comparison, a tolerance made
10× or 10⁶× looser, a check hard-wired to pass — the kinds of mistakes a
reviewer worries about (mutmut-style operator mutants of every token would
be thousands of runs on a 2-core machine; these are the ones whose survival
would let a verdict lie). For each mutant the script copies the repository
to a scratch folder, applies the change (its text must occur exactly once),
runs the quick-loop tests (``-m "not slow"``) of the area that owns the
mutated module and, when they all pass, the whole quick loop, and records
*killed* (a test failed), *survived* (the quick loop passed) or *not
applicable* (the source no longer contains the text: the mutant must be
updated). ``tests/test_mutation_benchmark.py`` applies every mutant (no
test run) in the quick loop, so a stale mutant fails the suite.

Usage::

    python benchmarks/mutation.py [--only SUBSTRING] [--area AREA ...] [--jobs N] [--json OUT] [--check] [--strict]

The score is ``killed / (killed + survived)``; the run prints each survivor
and exits 1 when a mutant no longer applies (``--check`` only checks that).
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

__all__ = ["MUTANTS", "TESTS", "QUICK_LOOP", "REGENERATE", "apply_mutant", "stale_mutants", "run_mutant", "baseline", "main"]

ROOT = Path(__file__).resolve().parents[1]

#: Test files run for the mutants of each area (those that own the mutated modules), always with
#: ``-m "not slow"``: a subset of the quick loop, so a mutant killed here is killed by the quick loop.
TESTS = {
    "theory": ["tests/pptnc_proof/theory/test_theorem.py", "tests/pptnc_proof/theory/test_constants.py",
               "tests/pptnc_proof/analysis/checker/test_hypotheses.py", "tests/pptnc_proof/theory"],
    "prover": ["tests/pptnc_proof/theory/proof/test_give_up.py", "tests/pptnc_proof/theory/proof/test_broken_split.py",
               "tests/pptnc_proof/theory/proof/test_obligation.py", "tests/pptnc_proof/theory/proof",
               "tests/pptnc_proof/cli/test_prove_cmd.py"],
    "audit": ["tests/pptnc_proof/analysis/test_verdict_thresholds.py", "tests/pptnc_proof/analysis/audit"],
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
    "fidelity": ["tests/pptnc_proof/analysis/test_verdict_thresholds.py", "tests/pptnc_proof/analysis/test_fidelity.py"],
    "tune": ["tests/pptnc_proof/analysis/test_verdict_thresholds.py", "tests/pptnc_proof/analysis/tune"],
    "evidence": ["tests/pptnc_proof/test_evidence.py", "tests/test_json_schemas.py",
                 "tests/pptnc_proof/analysis/checker/test_report.py"],
}

#: The whole quick loop: what a survivor of its area's tests is run against before it is called a survivor.
QUICK_LOOP = ["tests"]

_P = "pptnc_proof/"
_C = _P + "theory/constants.py"
#: Files generated from another one: after a mutant of the key, the value is regenerated in the scratch copy
#: (a wrong formula in the sympy source reaches the printed numeric code, as an edit and a regeneration would).
REGENERATE = {_C: "from pptnc_proof.theory.constants import write_source; write_source()"}
#: ``(area, file, old text, new text, what the mutant does)``.
MUTANTS = [
    # ---------------------------------------------------------------- theory (the sympy source of the constants)
    ("theory", _C, 'return _r(2) ** _r(P62) * S["k_min"]', 'return _r(2) ** _r(Fraction(1, 2)) * S["k_min"]',
     "alpha with 2^(1/2) instead of 2^(3/4)"),
    ("theory", _C, 'return sp.expand(2 * S["r2"] * (1 - k["sigma_tilde4_rho_coefficient"] * S["rho"]',
     'return sp.expand(2 * S["r2"] * (1 - 2 * S["rho"]', "beta with 4 instead of 9/2"),
    ("theory", _C, 'lambda S, E: _sympy().Min(E["beta_c"], E["beta_r"])',
     'lambda S, E: _sympy().Min(E["beta_c"], 2 * E["beta_r"])', "beta's leakage branch doubled"),
    ("theory", _C, 'return gamma_bar_expr(S["alpha"], S["beta"] * _r(BETA_SHARE_62), _r(P62), _r(Q62), S["phi"])',
     'return gamma_bar_expr(S["alpha"], S["beta"], _r(P62), _r(Q62), S["phi"])', "gamma_required without beta/3"),
    ("theory", _C, 'lambda S, E: S["Tc"] * S["gamma_required"] / S["gamma"]',
     'lambda S, E: S["Tc"] * S["gamma"] / S["gamma_required"]', "guaranteed time ratio inverted"),
    ("theory", _C, '+ s * _r(POWER_BOUND_CONSTANT) * S["r1"]',
     '+ s * _r(POWER_BOUND_CONSTANT) * _r(Fraction(4, 3)) * S["r1"]', "Lambda2's (3/4)^3 term with (3/4)^2"),
    ("theory", _C, '+ s * k["sigma4_constant"] * (S["r2"] / S["lam"] ** 2)',
     '+ s * k["sigma4_constant"] * (S["r1"] / S["lam"] ** 2)', "Lambda2 uses r1 for r2"),
    ("theory", _C, '* S["rho"] ** k["sigma4_rho_power"] * S["sigma"] ** 4',
     '* S["rho"] ** (k["sigma4_rho_power"] + 1) * S["sigma"] ** 4', "Lambda2's rho^-4 as rho^-3"),
    ("theory", _C, 'lambda S, E: S["l1"] + S["l2"] + _r(Fraction(1, 2)) * (\n                 S["a"] ** 2 + S["Delta_bar"]',
     'lambda S, E: S["l1"] + S["l1"] + _r(Fraction(1, 2)) * (\n                 S["a"] ** 2 + S["Delta_bar"]',
     "Lambda1 with l1 for l2"),
    ("theory", _C, 'lambda S, E: S["tau_max"] * (1 - _sympy().tanh(1))',
     'lambda S, E: S["tau_max"] * (1 - _sympy().tanh(2))', "Delta_bar with tanh 2"),
    # ---------------------------------------------------------------- prover (give-ups, exit code, the gap split)
    ("prover", _P + "theory/proof/solver.py", 'return {"verdict": "unknown", "seconds": time.perf_counter() - start,\n'
     '                "detail": f"solver gave up', 'return {"verdict": "proved", "seconds": time.perf_counter() - start,\n'
     '                "detail": f"solver gave up', "a solver timeout (z3 unknown) reported proved"),
    ("prover", _P + "theory/proof/solver.py", 'out = {"verdict": "unknown", "seconds": time.perf_counter() - start,\n'
     '                   "detail": f"solver error', 'out = {"verdict": "proved", "seconds": time.perf_counter() - start,\n'
     '                   "detail": f"solver error', "a crashing solver reported proved"),
    ("prover", _P + "theory/proof/solver.py", 'return {"verdict": "unknown", "seconds": time.perf_counter() - start,\n'
     '                "detail": f"not encodable', 'return {"verdict": "proved", "seconds": time.perf_counter() - start,\n'
     '                "detail": f"not encodable', "an unencodable goal reported proved"),
    ("prover", _P + "theory/proof/prover.py", "return evidence.exit_code(ob.verdict for ob in obligations)",
     'return evidence.exit_code(ob.verdict for ob in obligations if ob.verdict != "unknown")',
     "pptnc prove's exit code treats unknown as proved"),
    ("prover", _P + "theory/proof/prover.py", 'verdict="proved" if ok else "unknown",', 'verdict="proved",',
     "the derivative obligation hard-wired to proved"),
    ("prover", _P + "theory/proof/model.py", "        for term in sp.Add.make_args(at_unit_gain):\n            if term == 0:",
     "        for term in sp.Add.make_args(at_unit_gain):\n            if term == 0 or term.has(S.eta):",
     "the e1*eta gap silently dropped from the split"),
    ("prover", _P + "theory/proof/gaps.py", '                      verdict=res["verdict"], counterexample=res["counterexample"], '
     'assumptions=assumptions,', '                      verdict="proved", counterexample=res["counterexample"], '
     'assumptions=assumptions,', "every gap obligation proved (refuted gaps hidden)"),
    ("prover", _P + "theory/proof/obligation.py", "    return Verdict.PROVED if not verdicts else combine(verdicts)",
     "    return Verdict.PROVED", "a conjunction of proof verdicts always proved"),
    # ---------------------------------------------------------------- evidence (the vocabulary's rules)
    ("evidence", _P + "evidence.py", "PASSING = frozenset({Verdict.PROVED, Verdict.HOLDS, Verdict.NOT_FALSIFIED, Verdict.ASSUMED})",
     "PASSING = frozenset({Verdict.PROVED, Verdict.HOLDS, Verdict.NOT_FALSIFIED, Verdict.ASSUMED, Verdict.UNKNOWN})",
     "unknown counted as passing"),
    ("evidence", _P + "evidence.py", "    for worst in (Verdict.REFUTED, Verdict.FAILS, Verdict.UNKNOWN, Verdict.CANNOT_TELL,",
     "    for worst in (Verdict.REFUTED, Verdict.FAILS, Verdict.CANNOT_TELL,", "a conjunction ignores unknown parts"),
    ("evidence", _P + "evidence.py", '_STEP = {"holds": Verdict.HOLDS, "holds-loose": Verdict.HOLDS, "fails": Verdict.FAILS}',
     '_STEP = {"holds": Verdict.HOLDS, "holds-loose": Verdict.HOLDS, "fails": Verdict.HOLDS}',
     "a failing audit step mapped to holds"),
    ("evidence", _P + "evidence.py", '"not covered": Verdict.CANNOT_TELL, "no counterexample": Verdict.NOT_FALSIFIED,',
     '"not covered": Verdict.HOLDS, "no counterexample": Verdict.PROVED,',
     "coverage gaps and falsification passes worded as holds/proved"),
    ("evidence", _P + "evidence.py", "    return m, (Verdict.PROVED if m.for_all_states else Verdict.HOLDS)",
     "    return m, Verdict.PROVED", "a sampled lemma check worded proved"),
    # ---------------------------------------------------------------- fidelity (agreement tolerances)
    ("fidelity", _P + "analysis/fidelity.py", "    settling_atol: float = 0.02", "    settling_atol: float = 2.0",
     "settling-time agreement loosened from 0.02 s to 2 s"),
    ("fidelity", _P + "analysis/fidelity.py", "    error_rtol: float = 0.05", "    error_rtol: float = 0.5",
     "error agreement rtol 10x looser"),
    ("fidelity", _P + "analysis/fidelity.py", "    saturation_atol: float = 0.01", "    saturation_atol: float = 0.1",
     "saturation agreement 10x looser"),
    ("fidelity", _P + "analysis/fidelity.py", "            close = np.abs(mine.error_after_Tc - ref.error_after_Tc) <= self.tol",
     "            close = np.abs(mine.error_after_Tc - ref.error_after_Tc) <= 10 * self.tol",
     "a scheme agrees with the law's reference within 10 tol"),
    # ---------------------------------------------------------------- tune (the target)
    ("tune", _P + "analysis/tune/verify.py", 'scores["error"] <= target.value)', 'scores["error"] <= 10 * target.value)',
     "tune counts a target met at 10x the target"),
    ("tune", _P + "analysis/tune/verify.py", "        return self.passed and self.target_met", "        return self.target_met",
     "a design the checker fails counted ok"),
    ("evidence", _P + "analysis/checker/report.py", "        return level_verdict(self.status) if self.ran else None",
     '        return level_verdict("hold") if self.ran else None', "every checker level that ran worded holds"),
    # ---------------------------------------------------------------- audit
    ("audit", _P + "analysis/audit/residual.py", "beta * share.numerator / share.denominator * V ** int(Q62)",
     "beta * V ** int(Q62)", "(62) decay with beta V^2 (no 1/3)"),
    ("audit", _P + "analysis/audit/residual.py", "alpha * V ** float(P62)", "alpha * V ** 0.5",
     "(62) decay with V^(1/2)"),
    ("audit", _P + "analysis/audit/residual.py", "return e1**2 / 2, s2**2 / 2, sigma_tilde**2 / (2 * lam)",
     "return e1**2 / 2, s2**2 / 2, sigma_tilde**2 / lam", "V with the weight of sigma_tilde^2 doubled"),
    ("audit", _P + "analysis/audit/steps.py", '("62.actual",), None, "Vdot"),', '("62.actual",), None, "Vdot_model"),',
     "the actual closed loop's (62) fed the proof model's V-dot"),
    ("audit", _P + "analysis/audit/steps.py", "RTOL = 1e-9", "RTOL = 1e-3", "pointwise tolerance 10^6 x looser"),
    ("audit", _P + "analysis/audit/steps.py", "ok = diff <= 1e-7 * np.asarray(scale, dtype=float) + ATOL",
     "ok = diff <= 1e-1 * np.asarray(scale, dtype=float) + ATOL", "identity tolerance 10^6 x looser"),
    # the audit evaluates the prover's steps: a loosened step is one edit of theory/proof/steps.py
    ("audit", _P + "theory/proof/steps.py", "S.a ** 2 / 2 + S.s2 ** 2 / 2 + S.delta ** 2 / 2",
     "S.a ** 2 + S.s2 ** 2 / 2 + S.delta ** 2", "Young constants of (45) loosened"),
    ("audit", _P + "theory/proof/steps.py", "S.s2 ** 2 / 2 + S.d_bar ** 2 / 2", "S.s2 ** 2 / 2 + S.d_bar ** 2",
     "Young constant of (47) loosened"),
    ("audit", _P + "theory/proof/steps.py", "m52 * b3_lhs.xreplace(b3), m52 * b3_rhs.xreplace(b3)",
     "m52 * b3_lhs.xreplace(b3), 2 * m52 * b3_rhs.xreplace(b3)", "AM-GM constant 1/12 loosened to 1/6"),
    ("audit", _P + "theory/proof/steps.py", 'l5.instance()[1], "lemma", lemma=l5',
     '2 * l5.instance()[1], "lemma", lemma=l5', "Lemma 5 coefficients doubled"),
    ("audit", _P + "analysis/audit/settling.py", "return float(np.mean(self.member_settling() <= self.Tc))",
     "return float(np.mean(self.member_settling() <= 2 * self.Tc))", "fraction_meeting_Tc counts members settled by 2 Tc"),
    ("audit", _P + "analysis/audit/steps.py", '            object.__setattr__(self, "loose", True)',
     '            object.__setattr__(self, "loose", False)', "a loose step no longer flagged"),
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
    ("audit", _P + "analysis/audit/__init__.py", "    return tuple(step_results) + (tuple(claims) if settling_claims "
     "else ())", "    return tuple(step_results)", "settling claims dropped from the verdict"),
    ("audit", _P + "analysis/audit/__init__.py", "    if settling_claims and not scenario.simulation.duration > "
     "scenario.controller.Tc:", "    if False:", "duration < Tc accepted"),
    # ---------------------------------------------------------------- checker
    ("checker", _P + "analysis/checker/hypotheses.py", "    if not 0 < c.p < 1:", "    if not 0 < c.p <= 1:",
     "p = 1 accepted"),
    ("checker", _P + "analysis/checker/hypotheses.py", "    if not c.q > 1:", "    if not c.q >= 1:",
     "q = 1 accepted"),
    ("checker", _P + "analysis/checker/hypotheses.py", "RHO_MAX = rho_max()", "RHO_MAX = rho_max() ** (2 / 3)",
     "rho limit (2/3)"),
    ("checker", _P + "analysis/checker/hypotheses.py", "        if not all(v > 0 for v in values):",
     "        if not any(v > 0 for v in values):", "one positive joint gain suffices"),
    ("checker", _P + "analysis/checker/hypotheses.py", "    if t > tc:", "    if t > 2 * tc:",
     "theorem's bound allowed up to 2 Tc"),
    ("checker", _P + "analysis/checker/sampled_loops.py", "LOOP_GAIN_LIMIT = 2.0", "LOOP_GAIN_LIMIT = 20.0",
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
    ("lemmas", "lemmas/lemma3.py", "KAPPA_RATIONAL = Fraction(2785, 10000)", "KAPPA_RATIONAL = Fraction(2700, 10000)",
     "kappa below W(1/e)"),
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
    for name in ("pptnc_proof", "lemmas", "tests", "pyproject.toml", "docs", "README.md", "examples", "benchmarks",
                 "notebooks", "reports"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dst / name, symlinks=True, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        elif src.exists():
            shutil.copy2(src, dst / name)


def apply_mutant(mutant, root=ROOT):
    """The mutated text of the mutant's file, or why the mutant no longer applies.

    Parameters
    ----------
    mutant : tuple
        An entry of :data:`MUTANTS`.
    root : pathlib.Path, optional
        The repository whose file is mutated (read only).

    Returns
    -------
    tuple of (str or None, str)
        ``(mutated text, "")``, or ``(None, reason)`` when the old text does not occur exactly once, the
        file is missing, or the mutant changes nothing.
    """
    area, rel, old, new, what = mutant
    path = Path(root) / rel
    if area not in TESTS:
        return None, f"unknown area {area!r}"
    if not path.exists():
        return None, "the file does not exist"
    if old == new:
        return None, "the mutant changes nothing"
    text = path.read_text()
    count = text.count(old)
    if count != 1:
        return None, f"the text occurs {count} times"
    return text.replace(old, new), ""


def stale_mutants(root=ROOT):
    """Every mutant that no longer applies to the sources, with the reason.

    Parameters
    ----------
    root : pathlib.Path, optional

    Returns
    -------
    list of tuple
        ``(mutant description, file, reason)``.
    """
    out = []
    for mutant in MUTANTS:
        text, why = apply_mutant(mutant, root)
        if text is None:
            out.append((mutant[4], mutant[1], why))
    return out


def _pytest(dst, paths, timeout):
    """Run the quick loop on ``paths`` in the scratch copy; ``(return code, stdout)``."""
    env = dict(os.environ, PYTHONPATH=str(dst), PYTHONDONTWRITEBYTECODE="1")
    args = [sys.executable, "-m", "pytest", "-x", "-q", "-m", "not slow", "-p", "no:cacheprovider", "-p", "no:xdist",
            "-o", "addopts=-ra --import-mode=importlib", *paths]
    try:
        done = subprocess.run(args, cwd=dst, env=env, capture_output=True, text=True, timeout=timeout)
        return done.returncode, done.stdout
    except subprocess.TimeoutExpired:
        return -1, "timeout"


def run_mutant(mutant, timeout=1800, confirm=True):
    """Apply one mutant in a scratch copy and run the quick loop's tests of its area (then, for a survivor,
    the whole quick loop).

    Parameters
    ----------
    mutant : tuple
        An entry of :data:`MUTANTS`.
    timeout : float, optional
        Seconds for each test run.
    confirm : bool, optional
        Run a survivor of its area's tests against the whole quick loop before calling it a survivor.

    Returns
    -------
    dict
        ``{"mutant", "area", "file", "status" ("killed"|"survived"|"not applicable"), "by", "seconds",
        "failed"}``; ``by`` is ``"area"`` or ``"quick loop"`` for a killed mutant.
    """
    area, rel, old, new, what = mutant
    start = time.perf_counter()
    text, why = apply_mutant(mutant)
    if text is None:
        return {"mutant": what, "area": area, "file": rel, "status": "not applicable", "by": None,
                "seconds": 0.0, "failed": why}
    with tempfile.TemporaryDirectory(prefix="pptnc-mutant-") as tmp:
        dst = Path(tmp)
        _copy(dst)
        (dst / rel).write_text(text)
        if rel in REGENERATE:
            env = dict(os.environ, PYTHONPATH=str(dst), PYTHONDONTWRITEBYTECODE="1")
            subprocess.run([sys.executable, "-c", REGENERATE[rel]], cwd=dst, env=env, capture_output=True,
                           timeout=timeout, check=False)
        code, out = _pytest(dst, TESTS[area], timeout)
        by = "area"
        if code == 0 and confirm:
            code, out = _pytest(dst, QUICK_LOOP, timeout)
            by = "quick loop"
    failed = [line for line in out.splitlines() if line.startswith(("FAILED", "ERROR"))][:1]
    status = "survived" if code == 0 else "killed"
    return {"mutant": what, "area": area, "file": rel, "status": status, "by": by if status == "killed" else None,
            "seconds": round(time.perf_counter() - start, 1), "failed": failed[0] if failed else out[-200:]}


def baseline(areas, jobs=1, timeout=1800):
    """Run each area's tests on an unmutated scratch copy; a failing area makes its kills meaningless.

    Parameters
    ----------
    areas : sequence of str
    jobs : int, optional
    timeout : float, optional

    Returns
    -------
    int
        0 when every area's tests pass, else 1.
    """
    def one(area):
        with tempfile.TemporaryDirectory(prefix="pptnc-mutant-") as tmp:
            _copy(Path(tmp))
            code, out = _pytest(Path(tmp), TESTS[area], timeout)
        return area, code, out

    failed = 0
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        for area, code, out in pool.map(one, areas):
            print(f"{'passes' if code == 0 else 'FAILS':>8}  [{area}] {out.strip().splitlines()[-1] if out.strip() else ''}",
                  flush=True)
            failed += code != 0
    return 1 if failed else 0


def main(argv=None):
    """Run the mutants (see the module docstring) and print the score.

    Parameters
    ----------
    argv : list of str, optional

    Returns
    -------
    int
        1 when a mutant no longer applies to the sources (the list must be updated) or, with ``--strict``,
        when one survives; else 0.
    """
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", default="", help="Run the mutants whose description or file contains this.")
    parser.add_argument("--area", action="append", default=[], help="Run only the mutants of this area (repeatable).")
    parser.add_argument("--jobs", type=int, default=1, help="Mutants run at once.")
    parser.add_argument("--json", default=None, help="Write the results to this file.")
    parser.add_argument("--check", action="store_true", help="Only check that every mutant applies (no tests run).")
    parser.add_argument("--no-confirm", action="store_true",
                        help="Do not run a survivor of its area's tests against the whole quick loop.")
    parser.add_argument("--strict", action="store_true", help="Exit 1 when a mutant survives.")
    parser.add_argument("--baseline", action="store_true",
                        help="Run each area's tests on the unmutated sources (they must pass for a kill to count).")
    args = parser.parse_args(argv)
    if args.baseline:
        return baseline(args.area or list(TESTS), args.jobs)
    stale = stale_mutants()
    if args.check:
        for what, rel, why in stale:
            print(f"  STALE: {what} ({rel}): {why}")
        print(f"{len(MUTANTS) - len(stale)}/{len(MUTANTS)} mutants apply")
        return 1 if stale else 0
    chosen = [m for m in MUTANTS if (args.only in m[4] or args.only in m[1]) and (not args.area or m[0] in args.area)]
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        results = []
        for result in pool.map(lambda m: run_mutant(m, confirm=not args.no_confirm), chosen):
            results.append(result)
            print(f"{result['status']:>14}  {result['seconds']:6.1f}s  [{result['area']}] {result['mutant']}"
                  + (f"  (by {result['by']})" if result["by"] else ""), flush=True)
    killed = sum(r["status"] == "killed" for r in results)
    survived = [r for r in results if r["status"] == "survived"]
    not_applicable = [r for r in results if r["status"] == "not applicable"]
    scored = killed + len(survived)
    print(f"\nscore: {killed}/{scored} killed by the quick loop ({100 * killed / max(1, scored):.0f} %); "
          f"{len(not_applicable)} not applicable")
    for r in survived:
        print(f"  SURVIVED: [{r['area']}] {r['mutant']} ({r['file']})")
    for r in not_applicable:
        print(f"  STALE: [{r['area']}] {r['mutant']} ({r['file']}): {r['failed']}")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2))
    return 1 if stale or (args.strict and survived) else 0


if __name__ == "__main__":
    sys.exit(main())
