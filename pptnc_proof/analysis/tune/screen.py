"""Hard constraints of ``pptnc tune``, checked before any simulation: the hypotheses and practical levels.

Every candidate design is put through the checker's own rules
(:mod:`pptnc_proof.analysis.checker`): Theorem 1's hypotheses and
constants (:func:`~pptnc_proof.analysis.checker.hypothesis_findings`,
:func:`~pptnc_proof.analysis.checker.constants_findings`, exact evaluation of
the file's numbers), the kept theorem constants (α, β, γ equal to the file's
to 1e-12 relative), and the sampled loops at the control period
(:func:`~pptnc_proof.analysis.checker.loop_analysis`,
:func:`~pptnc_proof.analysis.checker.sampling_findings` with the arm's
``b̄ = max (M⁻¹)_ii`` over sampled poses, computed once). The practical
checks that no free parameter moves (torque sufficiency along the
reference, gravity, armature, the torque-limit bound on settling) are run
once on the file (:meth:`Screener.standing`): a violation there is reported
as *standing* — no design of the space can remove it — and does not reject
candidates. Likewise a hypothesis finding fixed by the kept constants
(``settling-bound-exceeds-Tc`` when α, β, γ are kept: Theorem 1's bound on the time
``T_c·γ_required/γ`` depends on nothing else).

A rejected candidate gets a finite *violation measure* (how far it is from
admissible: log-ratios of the sampled loops' chattering floors and gains
over their limits, plus one per other violated rule) that the optimiser
minimises until it is admissible.
"""

import math
from dataclasses import dataclass

__all__ = ["Screen", "Screener", "GAIN_CODES", "KEPT_CODES"]

#: Practical findings whose outcome depends on the gains (the sampled loops, Remark 4's torque at t = 0).
GAIN_CODES = ("sampling-floor", "sampling-floor-s2", "discrete-loop-gain", "discrete-loop-gain-s2",
              "remark4-saturation")
#: Hypothesis-level findings that only the theorem constants decide (fixed when α, β, γ are kept).
KEPT_CODES = ("settling-bound-exceeds-Tc", "gamma-not-finite", "beta-nonpositive")
#: Measure of a violated rule without a continuous distance.
_UNIT = 10.0
#: Cap of one log-ratio term (an unbounded orbit).
_CAP = 30.0


@dataclass(frozen=True)
class Screen:
    """The hard-constraint verdict of one candidate.

    Attributes
    ----------
    admissible : bool
        Every rule that the free parameters can move holds.
    codes : tuple of str
        The violated rules (standing ones included).
    rejected_by : tuple of str
        The violated rules that reject it (not standing).
    measure : float
        0 when admissible, else how far from admissible (module docstring).
    s : float
        ``γ/T_c`` of the candidate (NaN when γ is not defined).
    alpha, beta, gamma, guaranteed_settling_time : float
        Theorem 1's constants of the candidate (NaN when not defined).
    """

    admissible: bool
    codes: tuple
    rejected_by: tuple
    measure: float
    s: float
    alpha: float
    beta: float
    gamma: float
    guaranteed_settling_time: float


class Screener:
    """The hard constraints of one tuning run (module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        The file (with any ``--dt`` applied).
    space : pptnc_proof.analysis.tune.space.DesignSpace
    b_bar : sequence of float or None
        ``max_q (M⁻¹)_ii`` per joint (None: 1, no arm).
    tol : float
        Tolerance on the chattering floor, rad (the checker's ``--tol``).
    standing : tuple of str, optional
        Practical violations of the file that no free parameter moves
        (:meth:`standing`).
    """

    def __init__(self, scenario, space, b_bar, tol, standing=()):
        from pptnc_proof.dynamics.plant import constants_for_scenario

        self.scenario, self.space, self.tol = scenario, space, float(tol)
        self.b_bar = None if b_bar is None else [float(b) for b in b_bar]
        self.base_constants = constants_for_scenario(scenario)
        kept = set(space.keep) >= {"alpha", "beta", "gamma"}
        self.standing = tuple(standing) + (tuple(c for c in self._base_codes() if c in KEPT_CODES) if kept else ())

    def _base_codes(self):
        """Violated hypothesis-level codes of the file itself."""
        from pptnc_proof.analysis.checker import constants_findings, hypothesis_findings

        findings = hypothesis_findings(self.scenario.controller) + constants_findings(self.scenario)[1]
        return tuple(dict.fromkeys(f.code for f in findings if f.severity == "violation"))

    @staticmethod
    def standing_codes(report):
        """The practical violations of a checker report that no free parameter can change.

        Parameters
        ----------
        report : pptnc_proof.analysis.checker.CheckReport
            The checker's report on the file (without simulation).

        Returns
        -------
        tuple of str
        """
        hypothesis = {"p-range", "q-range", "phi-range", "rho-range", "gain-nonpositive"} | set(KEPT_CODES)
        return tuple(dict.fromkeys(f.code for f in report.violations
                                   if f.code not in GAIN_CODES and f.code not in hypothesis))

    def scenario_of(self, design):
        """The file with one candidate's controller values.

        Parameters
        ----------
        design : dict
            :meth:`pptnc_proof.analysis.tune.space.DesignSpace.design`.

        Returns
        -------
        pptnc_proof.input.params.Scenario
        """
        return self.scenario.with_controller(**design)

    def screen(self, x):
        """The verdict of one point of the space.

        Parameters
        ----------
        x : array_like
            ``(d,)``.

        Returns
        -------
        Screen
        """
        return self.screen_design(self.space.design(x))

    def screen_design(self, design):
        """The verdict of one design (controller changes).

        Parameters
        ----------
        design : dict

        Returns
        -------
        Screen
        """
        from pptnc_proof.analysis.checker import (constants_findings, hypothesis_findings, loop_analysis,
                                                  sampling_findings)

        scenario = self.scenario_of(design)
        findings = hypothesis_findings(scenario.controller)
        consts, more = constants_findings(scenario)
        findings = findings + more
        measure = 0.0
        nan = math.nan
        values = dict(s=nan, alpha=nan, beta=nan, gamma=nan, guaranteed_settling_time=nan)
        if consts is not None:
            values = dict(s=consts.s, alpha=consts.alpha, beta=consts.beta, gamma=consts.gamma,
                          guaranteed_settling_time=consts.guaranteed_settling_time)
        codes = [f.code for f in findings if f.severity == "violation"]
        codes += self._kept_codes(values)
        if consts is not None and not any(c in codes for c in ("gamma-not-finite",)) and math.isfinite(consts.s):
            loops = loop_analysis(scenario, consts.s, self.b_bar)
            loop_codes = [f.code for f in sampling_findings(scenario, loops, consts.s, self.tol)
                          if f.severity == "violation"]
            codes += loop_codes
            measure += self._loop_measure(loops) if loop_codes else 0.0
        codes = tuple(dict.fromkeys(codes))
        rejected = tuple(c for c in codes if c not in self.standing)
        measure += _UNIT * sum(1 for c in rejected if c not in GAIN_CODES)
        if rejected and measure <= 0:
            measure = _UNIT
        return Screen(admissible=not rejected, codes=codes, rejected_by=rejected,
                      measure=float(measure) if rejected else 0.0, **values)

    def _kept_codes(self, values):
        """``keep-alpha``, ``keep-beta``, ``keep-gamma`` when a kept constant moved (1e-12 relative)."""
        out = []
        base = self.base_constants
        for name in self.space.keep:
            value, reference = values[name], getattr(base, name)
            if not (math.isfinite(value) and abs(value - reference) <= 1e-12 * abs(reference)):
                out.append(f"keep-{name}")
        return out

    def _loop_measure(self, loops):
        """Σ over the e1 and s2 loops of ``ln(gain/2)`` where the sampled loop's gain exceeds 2.

        A sampled-loop violation needs a gain above 2 (below it the ideal
        sampled loop has no period-2 orbit), so the measure is positive for
        every such violation, and it falls monotonically as the gains come
        down (a chattering floor's amplitude does not: it can grow before the
        orbit disappears).
        """
        return float(sum(_log_excess(gain, 2.0) for gain in tuple(loops.gain_e1) + tuple(loops.gain_s2)))

    def with_scenario(self, scenario):
        """The same screener for another version of the file (for example another ``--dt``).

        Parameters
        ----------
        scenario : pptnc_proof.input.params.Scenario

        Returns
        -------
        Screener
        """
        clone = Screener.__new__(Screener)
        clone.__dict__.update(self.__dict__)
        clone.scenario = scenario
        return clone


def _log_excess(value, limit):
    """``max(0, ln(value/limit))``, capped (an infinite value counts as the cap)."""
    if not math.isfinite(value):
        return _CAP
    if value <= limit:
        return 0.0
    return min(_CAP, math.log(value / limit))

