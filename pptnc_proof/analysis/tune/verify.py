"""The tuned design, written and checked: rounding, the TOML file, every level of ``pptnc check``, re-simulation.

A design leaves the tuner only after:

1. **rounding** to 4 significant digits (a gain that would fall below its
   keep floor is rounded up), and re-screening the rounded design (more
   digits are kept when 4 break a hard constraint);
2. **writing** it into the file it came from: the ``[controller]`` values
   and the ``[simulation]`` control period and digital scheme it was tuned
   with are replaced in the original TOML text (other sections, comments
   and layout stay as they were), and the text is parsed back and compared
   with the design exactly (:func:`tuned_toml`);
3. **the checker** on the written file, every level that it has
   (:func:`ladder`: hypotheses, coverage, practical, empirical — the
   falsification run of the checker's own empirical level);
4. **re-simulation** from the tuning start set and from a held-out set of
   box starts (another Sobol seed), so the reported error is that of the
   rounded file, not of the searched point.

If the best candidate fails a level (for example the checker's
falsification finds a start in the box the tuning set missed), the next
candidates are tried in order of objective; the first that passes every
level that ran is the result.
"""

import math
import re
import tomllib

import numpy as np

from pptnc_proof.errors import InputError

__all__ = ["round_design", "tuned_toml", "ladder", "Verification", "verify_candidate", "LEVEL_NAMES"]

#: The checker's levels, in order.
LEVEL_NAMES = ("hypotheses", "coverage", "practical", "empirical")
_GAINS = ("k1", "k2", "c1", "c2")
_HYPOTHESIS_CODES = ("p-range", "q-range", "phi-range", "rho-range", "gain-nonpositive", "beta-nonpositive",
                     "gamma-not-finite", "settling-bound-exceeds-Tc")


def _round(value, digits, up=False):
    """``value`` to ``digits`` significant digits (rounded up with ``up``)."""
    if value == 0 or not math.isfinite(value):
        return value
    exponent = math.floor(math.log10(abs(value))) - digits + 1
    scale = 10.0 ** exponent
    q = math.ceil(value / scale) if up else round(value / scale)
    return float(f"{q * scale:.{digits}g}") if not up else float(f"{q * scale:.{digits + 1}g}")


def round_design(design, floors, digits=4):
    """A design with every value rounded to ``digits`` significant digits, never below its keep floor.

    Parameters
    ----------
    design : dict
        Controller key to a number or a list of numbers.
    floors : dict
        ``{"k": float or None, "c": float or None}``
        (:attr:`pptnc_proof.analysis.tune.space.DesignSpace.floors`).
    digits : int, optional

    Returns
    -------
    dict
    """
    out = {}
    for key, value in design.items():
        floor = floors.get("k") if key in ("k1", "k2") else floors.get("c") if key in ("c1", "c2") else None

        def one(v):
            r = _round(float(v), digits)
            if floor is not None and r < floor:
                r = _round(max(float(v), floor), digits, up=True)
                while r < floor:  # the decimal text of a rounded-up value can still sit a hair below
                    r = float(np.nextafter(r, math.inf))
            return r

        out[key] = [one(v) for v in value] if isinstance(value, (list, tuple)) else one(value)
    return out


def _toml_number(value):
    """A float as TOML text (shortest round-trip repr)."""
    return repr(float(value))


def _toml_value(value):
    """A number, list of numbers or string as TOML text."""
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_number(v) for v in value) + "]"
    return _toml_number(value)


_TABLE = re.compile(r"^\s*\[(?P<name>[A-Za-z0-9_.\- ]+)\]\s*(#.*)?$")
_KEY = re.compile(r"^\s*(?P<key>[A-Za-z0-9_\-]+)\s*=")


def _sections(lines):
    """``{table name: (first line, end line)}`` of the top-level tables (``""``: before the first table)."""
    bounds, name, first = {}, "", 0
    for i, line in enumerate(lines):
        match = _TABLE.match(line)
        if match and not line.lstrip().startswith("[["):
            bounds.setdefault(name, (first, i))
            name, first = match.group("name").strip(), i + 1
    bounds.setdefault(name, (first, len(lines)))
    return bounds


def _value_end(lines, i):
    """The line after the value that starts on line ``i`` (multi-line arrays included)."""
    depth, j = 0, i
    while j < len(lines):
        text = lines[j].split("#", 1)[0] if '"' not in lines[j] else lines[j]
        depth += text.count("[") - text.count("]")
        j += 1
        if depth <= 0:
            return j
    return j


def _set_keys(lines, table, values, comments=(), drop_comments=False):
    """Lines with ``values`` set in ``[table]`` (replaced in place or appended), comments added after the header."""
    bounds = _sections(lines)
    if table not in bounds:
        lines = lines + ["", f"[{table}]"]
        bounds = _sections(lines)
    first, end = bounds[table]
    body, done, i = [], set(), first
    while i < end:
        line = lines[i]
        match = _KEY.match(line)
        if match and match.group("key") in values:
            key = match.group("key")
            body.append(f"{key} = {_toml_value(values[key])}")
            done.add(key)
            i = _value_end(lines, i)
            continue
        if not (drop_comments and line.lstrip().startswith("#")):
            body.append(line)
        i += 1
    while body and not body[-1].strip():
        body.pop()
    body += [f"{key} = {_toml_value(v)}" for key, v in values.items() if key not in done]
    header = [f"# {c}" for c in comments]
    trailing = [""] if end < len(lines) else []
    return lines[:first] + header + body + trailing + lines[end:]


def tuned_toml(source_text, name, description, controller, simulation, comments=()):
    """The original TOML text with a tuned design in it (module docstring, step 2).

    Parameters
    ----------
    source_text : str
        The file the tuning started from.
    name, description : str
        The new file's ``name`` and ``description``.
    controller : dict
        ``[controller]`` keys to set.
    simulation : dict
        ``[simulation]`` keys to set (``dt``, ``eta_update``, ...).
    comments : sequence of str, optional
        ``#`` lines placed at the top of ``[controller]`` (the file's own
        comments there are dropped: they described the old values).

    Returns
    -------
    str

    Raises
    ------
    InputError
        The text cannot be rewritten so that it parses back to the design.
    """
    from pptnc_proof.input.params import parse_scenario

    lines = source_text.splitlines()
    lines = _set_keys(lines, "", {"name": name, "description": description})
    lines = _set_keys(lines, "controller", controller, comments, drop_comments=True)
    lines = _set_keys(lines, "simulation", simulation)
    text = "\n".join(lines).rstrip() + "\n"
    try:
        parsed = parse_scenario(tomllib.loads(text), name=name)
    except (tomllib.TOMLDecodeError, InputError) as error:
        raise InputError(f"the tuned file does not parse back ({error})", code="tune-write") from None
    for key, value in controller.items():
        got = getattr(parsed.controller, key)
        want = tuple(float(v) for v in value) if isinstance(value, (list, tuple)) else (
            (float(value),) if key in _GAINS else value)
        if key in _GAINS and len(want) == 1 and len(got) > 1:
            want = want * len(got)
        if got != want:
            raise InputError(f"the tuned file does not parse back to {key} = {value!r} (got {got!r})",
                             code="tune-write")
    for key, value in simulation.items():
        if getattr(parsed.simulation, key) != value:
            raise InputError(f"the tuned file does not parse back to [simulation] {key} = {value!r}",
                             code="tune-write")
    return text


def ladder(report):
    """The checker's verdict as levels, whichever checker is installed.

    Parameters
    ----------
    report : pptnc_proof.analysis.checker.CheckReport

    Returns
    -------
    dict
        ``{"levels": [{"name", "status", "verdict", "ran", "fails", "words", "evidence"}], "passed": bool,
        "violations": [codes]}``. A report without levels (the checker before
        its ladder) is mapped onto the hypotheses and practical levels by its
        violation codes, and coverage and empirical are reported as not run by
        the checker.
    """
    codes = [f.code for f in report.violations]
    levels = getattr(report, "levels", None)
    if levels is not None:
        out = [{"name": lv.name, "status": lv.status, "verdict": getattr(lv, "verdict", None), "ran": bool(lv.ran),
                "fails": bool(lv.fails), "words": lv.words, "evidence": getattr(lv, "evidence", "")} for lv in levels]
        return {"levels": out, "passed": bool(report.passed), "violations": codes}
    hyp = [c for c in codes if c in _HYPOTHESIS_CODES]
    prac = [c for c in codes if c not in _HYPOTHESIS_CODES]
    out = [{"name": "hypotheses", "status": "violated" if hyp else "hold", "ran": True, "fails": bool(hyp),
            "words": "hypotheses violated (" + ", ".join(hyp) + ")" if hyp else "hypotheses hold",
            "evidence": "Theorem 1's conditions evaluated on the file's numbers"},
           {"name": "coverage", "status": "not run", "ran": False, "fails": False,
            "words": "coverage not assessed by this checker", "evidence": ""},
           {"name": "practical", "status": "violated" if prac else "hold", "ran": True, "fails": bool(prac),
            "words": "practical checks fail (" + ", ".join(prac) + ")" if prac else "practical checks hold",
            "evidence": "sampled loops at the control period, torque and arm checks over sampled poses"},
           {"name": "empirical", "status": "not run", "ran": False, "fails": False,
            "words": "the checker has no empirical level; see the tuner's re-simulation", "evidence": ""}]
    return {"levels": out, "passed": not codes, "violations": codes}


class Verification:
    """The checked result for one candidate (module docstring).

    Attributes
    ----------
    row : int
        History row of the candidate.
    design : dict
        The rounded design, as written.
    text : str
        The TOML file.
    scenario : pptnc_proof.input.params.Scenario
        The file parsed back.
    screen : pptnc_proof.analysis.tune.screen.Screen
        Hard constraints of the rounded design.
    check : dict
        :func:`ladder` of ``pptnc check`` on it.
    scores : dict
        Re-simulation from the tuning start set (one value per score column).
    held_out : dict
        Re-simulation from the held-out start set.
    target_met : bool
        ``scores["error"] ≤ target`` (worst over the nominal start and the box starts).
    passed : bool
        Every level that ran passes.
    failing_starts : tuple
        ``(q0, dq0, error)`` of the held-out starts that do not settle within
        tol by T_c, diverge or miss the target, worst first (set by
        :func:`verify_candidate`).
    """

    def __init__(self, row, design, text, scenario, screen, check, scores, held_out, target):
        self.row, self.design, self.text, self.scenario = row, design, text, scenario
        self.screen, self.check, self.scores, self.held_out = screen, check, scores, held_out
        self.target_met = bool(math.isfinite(scores["error"]) and scores["error"] <= target.value)
        self.passed = bool(check["passed"])
        self.failing_starts = (np.zeros((0, 0)), np.zeros((0, 0)), np.zeros(0))

    @property
    def ok(self):
        """Passes every level that ran and meets the target."""
        return self.passed and self.target_met

    def as_dict(self):
        """JSON-ready summary.

        Returns
        -------
        dict
        """
        return {"row": self.row, "design": self.design, "check": self.check, "scores": self.scores,
                "held_out": self.held_out, "target_met": self.target_met, "passed": self.passed,
                "screen": {"admissible": self.screen.admissible, "codes": list(self.screen.codes)}}


def verify_candidate(run, row, screener, starts, held_out, source_text, name, description, tol, check=None):
    """Round, write, check and re-simulate one history row (module docstring).

    Parameters
    ----------
    run : pptnc_proof.analysis.tune.search.TuneRun
    row : int
    screener : pptnc_proof.analysis.tune.screen.Screener
    starts, held_out : pptnc_proof.analysis.tune.evaluate.StartSet
    source_text : str
        The original file's text.
    name, description : str
    tol : float
    check : callable, optional
        ``check(scenario) -> CheckReport`` (default :func:`pptnc_proof.analysis.checker.check` with ``tol``).

    Returns
    -------
    Verification
    """
    from pptnc_proof.analysis.tune.evaluate import score_population

    spec, space = run.spec, run.spec.space
    x = np.array([run.history[f"x_{n}"][row] for n in space.names])
    exact = space.design(x)
    for digits in (4, 6, 17):
        design = round_design(exact, space.floors, digits) if digits < 17 else exact
        screen = screener.screen_design(design)
        if screen.admissible:
            break
    sim = spec.scenario.simulation
    simulation = {"dt": float(sim.dt), "mode": sim.mode, "eta_update": sim.eta_update}
    if sim.sigma_update is not None:
        simulation["sigma_update"] = sim.sigma_update
    comments = _comments(run, row, design, starts)
    text = tuned_toml(source_text, name, description, design, simulation, comments)
    from pptnc_proof.input.params import parse_scenario

    scenario = parse_scenario(tomllib.loads(text), name=name)
    if check is None:
        from pptnc_proof.analysis.checker import check as checker

        def check(candidate):
            return checker(candidate, tol=tol)

    verdict = ladder(check(scenario))
    values = {k: np.atleast_2d(np.asarray(v if isinstance(v, list) else [v], dtype=float))
              if k in _GAINS else np.array([float(v)]) for k, v in design.items()}
    values = {k: (np.broadcast_to(v, (1, space.n)).copy() if k in _GAINS else v) for k, v in values.items()}
    after = spec.target.after_time(scenario.controller.Tc)
    s = None if screen.s == screener.base_constants.s else np.array([screen.s])
    from pptnc_proof.analysis.tune.evaluate import SCORE_COLUMNS

    on_starts = score_population(scenario, values, starts, after, tol, s)
    on_held = score_population(scenario, values, held_out, after, tol, s)
    scores = {k: float(on_starts[k][0]) for k in SCORE_COLUMNS}
    held = {k: float(on_held[k][0]) for k in SCORE_COLUMNS}
    verified = Verification(row, design, text, scenario, screen, verdict, scores, held, spec.target)
    verified.failing_starts = _failing(held_out, on_held["per_start"], tol, spec.target.value)
    return verified


def _failing(starts, per_start, tol, target):
    """``(q0, dq0, error)`` of the starts that did not settle within ``tol`` by T_c, diverged, or miss the target.

    Worst first.
    """
    error, error_Tc, diverged = (np.asarray(per_start[k])[0] for k in ("error", "error_Tc", "diverged"))
    bad = np.flatnonzero(diverged | ~(error_Tc <= tol) | ~(error <= target))
    order = bad[np.argsort(-np.nan_to_num(error[bad], nan=np.inf, posinf=np.finfo(float).max))]
    return starts.q0[order], starts.dq0[order], error[order]


def _comments(run, row, design, starts):
    """The provenance lines written at the top of ``[controller]``."""
    spec = run.spec
    sim = spec.scenario.simulation
    h = run.history
    free = ", ".join(spec.space.free)
    keep = ", ".join(spec.space.keep) or "nothing"
    return (f"Tuned by `pptnc tune` (CMA-ES, seed {spec.seed}, population {spec.popsize}, "
            f"{sum(bool(v) for v in h['simulated'])} candidates simulated): {free} free, {keep} kept.",
            f"Objective over the nominal start, {starts.count} Sobol starts of [initial]"
            + (f" and {starts.added} counterexample starts of an earlier round" if starts.added else "")
            + ", simulated by the "
            f"{sim.mode} {'implementation' if sim.mode == 'digital' else 'form'} at dt = {sim.dt:g} s"
            + (f", scheme {sim.scheme}" if sim.mode == "digital" else "") + ": "
            f"{spec.target.label} = {h['error'][row]:.4g} rad (target {spec.target.value:.4g} rad), "
            f"saturated {h['saturated'][row]:.3g} (simulated evidence, not a proof).")
