"""The law and its implementation: a converged reference of the continuous law, and the digital schemes against it.

Theorem 1 (Sai, Xu & Zhang 2023) is a statement about the continuous-time
closed loop (20), (25)–(37). A simulation is a discretization of it, and a
finding about settling must say which system it is about:

- **the law** — the continuous closed loop, integrated at a step the toolkit
  chooses and certifies (:func:`converged_reference`) by an IMEX scheme that
  treats the stiff adaptive states implicitly: η (34) and σ̂ (30) by backward
  Euler with the torque of the new state (the ``implicit`` updates, each a
  scalar equation solved to rounding), the arm by classical RK4 with τ held
  over the step. It is a consistent first-order discretization of the
  continuous law, so it converges to it as ``h → 0``; unlike RK4 with η in the
  ODE it stays stable where η's cubic decay is stiff (the published gains:
  linearised rate ``1.5 s c2 η²`` of 1e7 1/s, which fixed-step RK4 cannot
  integrate above ``h ≈ 2e-7 s``);
- **an implementation** — the digital controller at a control period ``T_s``
  with a named update scheme of η (34) and σ̂ (30) (``held``, ``implicit``,
  ``explicit``: :mod:`pptnc_proof.dynamics.controller`).

:func:`converged_reference` halves the step, ``h_j = T_s/2^j``, until two
successive resolutions agree, member by member, on the reported metrics
(:class:`Agreement`): whether the start settles within ``tol`` by T_c, the
worst error after T_c, the settling time and the saturated fraction — all
evaluated on the control-period grid ``t_k = k·T_s`` (every ``2^j``-th
step), the grid the digital records are sampled on. The finer of the two is
the reference; a member that never agrees down to ``h_min`` (or within the
time budget) is reported as not converged — "cannot tell", never a verdict.

:func:`fidelity_study` runs the nominal start and a sample of the scenario's
``[initial]`` box under the reference and under each digital scheme at the
scenario's control period, and a control-period study (5, 2, 1, 0.5 ms by
default): the fraction of starts settling and the worst error after T_c of
each system, and which schemes agree with the reference on which starts
settle.
"""

import math
import time
from dataclasses import dataclass, field

import numpy as np

from pptnc_proof.errors import DivergenceError, InputError

__all__ = [
    "Agreement",
    "Outcome",
    "ConvergedRun",
    "SchemeRun",
    "FidelityStudy",
    "outcome",
    "converged_reference",
    "run_scheme",
    "fidelity_starts",
    "fidelity_study",
    "Attribution",
    "attribute",
    "DEFAULT_PERIODS",
    "FIDELITY_SIGNALS",
    "REFERENCE_INTEGRATOR",
]

#: Control periods of the period study (s): the paper's 5 ms and three finer ones.
DEFAULT_PERIODS = (0.005, 0.002, 0.001, 0.0005)
#: How the law's reference is integrated, in words (the JSON's ``integrator``).
REFERENCE_INTEGRATOR = ("IMEX: eta (34) and sigma_hat (30) by backward Euler with the torque of the new state "
                        "(scalar equations solved to rounding), the arm by classical RK4 with tau held over the step")
#: Signals a fidelity run keeps (memory: rows × B × n floats each).
FIDELITY_SIGNALS = ("e1", "tau", "tau_sat")


@dataclass(frozen=True)
class Agreement:
    """When two runs agree on a start's reported metrics (all on the control-period grid).

    Attributes
    ----------
    error_rtol, error_atol : float
        ``|a − b| ≤ error_atol + error_rtol·max(|a|, |b|)`` for the worst
        ``|e1|`` after T_c (rad).
    settling_atol : float
        Settling times into ``tol`` within this many seconds (both "never"
        counts as agreeing).
    saturation_atol : float
        Saturated fractions (of the samples with some joint at its limit)
        within this absolute amount.
    """

    error_rtol: float = 0.05
    error_atol: float = 1.0e-5
    settling_atol: float = 0.02
    saturation_atol: float = 0.01

    def as_dict(self):
        """The tolerances as a plain dict (for JSON).

        Returns
        -------
        dict
        """
        return {"error_rtol": self.error_rtol, "error_atol": self.error_atol,
                "settling_atol_s": self.settling_atol, "saturation_atol": self.saturation_atol}


@dataclass(frozen=True)
class Outcome:
    """Per-start results of one run, on the control-period grid.

    Attributes
    ----------
    settles : numpy.ndarray
        ``(B,)`` bool: every joint within ``tol`` from some time ≤ T_c to the
        end of the run (False for a diverged start).
    error_after_Tc : numpy.ndarray
        ``(B,)`` worst ``|e1|`` over joints and samples ``t ≥ T_c`` (rad; NaN: diverged).
    settling_time : numpy.ndarray
        ``(B,)`` the slowest joint's settling time into ``tol`` (inf: never; NaN: diverged).
    saturated_fraction : numpy.ndarray
        ``(B,)`` fraction of samples with some joint at its torque limit (NaN: diverged).
    divergence_time : numpy.ndarray
        ``(B,)`` time the start diverged (NaN: it did not).
    tol, Tc : float
        Settling tolerance (rad) and T_c (s).
    """

    settles: np.ndarray
    error_after_Tc: np.ndarray
    settling_time: np.ndarray
    saturated_fraction: np.ndarray
    divergence_time: np.ndarray
    tol: float
    Tc: float

    @property
    def diverged(self):
        """``(B,)`` bool: the start diverged."""
        return ~np.isnan(self.divergence_time)

    @property
    def samples(self):
        """Number of starts B."""
        return int(self.settles.size)

    def fraction_settling(self):
        """Fraction of starts that settle within ``tol`` by T_c.

        Returns
        -------
        float
        """
        return float(np.mean(self.settles))

    def worst_error(self):
        """The worst error after T_c over the starts that did not diverge (inf when one diverged).

        Returns
        -------
        float
        """
        if self.diverged.any():
            return math.inf
        return float(np.max(self.error_after_Tc))

    def per_start(self):
        """The per-start verdicts and errors as plain lists (for JSON; None where a start diverged).

        Returns
        -------
        dict
        """
        return {"settles": [bool(v) for v in self.settles],
                "error_after_Tc": [_finite_or_none(float(v)) for v in self.error_after_Tc],
                "divergence_time": [_finite_or_none(float(v)) for v in self.divergence_time]}

    def summary(self):
        """Counts and extremes as a plain dict (for JSON).

        Returns
        -------
        dict
        """
        return {"samples": self.samples, "settling": int(self.settles.sum()),
                "fraction_settling": self.fraction_settling(), "diverged": int(self.diverged.sum()),
                "worst_error_after_Tc": _finite_or_none(self.worst_error()),
                "max_saturated_fraction": _finite_or_none(float(np.nanmax(self.saturated_fraction))
                                                          if (~self.diverged).any() else math.nan)}

    def agrees_with(self, other, agreement):
        """``(B,)`` bool: the two runs agree on each start (see :class:`Agreement`).

        Parameters
        ----------
        other : Outcome
        agreement : Agreement

        Returns
        -------
        numpy.ndarray
        """
        both = ~self.diverged & ~other.diverged
        a, b = self.error_after_Tc, other.error_after_Tc
        error_ok = np.abs(a - b) <= agreement.error_atol + agreement.error_rtol * np.maximum(np.abs(a), np.abs(b))
        ta, tb = self.settling_time, other.settling_time
        with np.errstate(invalid="ignore"):
            settle_ok = (np.isinf(ta) & np.isinf(tb)) | (np.abs(ta - tb) <= agreement.settling_atol)
        saturation_ok = np.abs(self.saturated_fraction - other.saturated_fraction) <= agreement.saturation_atol
        return both & (self.settles == other.settles) & error_ok & settle_ok & saturation_ok

    def differences(self, other):
        """The largest differences between two runs over the starts neither diverged in.

        Parameters
        ----------
        other : Outcome

        Returns
        -------
        dict
            ``error_after_Tc`` (absolute and relative), ``settling_time`` (s,
            finite pairs), ``saturated_fraction``, ``settles_disagree`` (count).
        """
        both = ~self.diverged & ~other.diverged
        out = {"starts_compared": int(both.sum()), "settles_disagree": int(np.sum(self.settles != other.settles))}
        if both.any():
            a, b = self.error_after_Tc[both], other.error_after_Tc[both]
            scale = np.maximum(np.abs(a), np.abs(b))
            out["error_after_Tc_abs"] = float(np.max(np.abs(a - b)))
            out["error_after_Tc_rel"] = float(np.max(np.where(scale > 0, np.abs(a - b) / np.where(scale > 0, scale, 1),
                                                              0.0)))
            ta, tb = self.settling_time[both], other.settling_time[both]
            finite = np.isfinite(ta) & np.isfinite(tb)
            out["settling_time_s"] = float(np.max(np.abs(ta[finite] - tb[finite]))) if finite.any() else None
            out["saturated_fraction"] = float(np.max(np.abs(self.saturated_fraction[both]
                                                            - other.saturated_fraction[both])))
        return out


def _finite_or_none(value):
    """``value`` as a float, None when it is not finite (JSON has no inf/NaN)."""
    return float(value) if value is not None and math.isfinite(value) else None


def outcome(record, tol, grid=1, divergence_time=None):
    """The :class:`Outcome` of a record, on every ``grid``-th row.

    Parameters
    ----------
    record : pptnc_proof.dynamics.record.SimulationRecord
        Needs ``e1`` and ``tau``; rows of dropped members are NaN.
    tol : float
        Settling tolerance on ``|e1|`` (rad).
    grid : int, optional
        Row stride of the control-period grid.
    divergence_time : numpy.ndarray, optional
        ``(B,)`` default ``record.divergence_time`` (all NaN when absent).

    Returns
    -------
    Outcome
    """
    from pptnc_proof.dynamics.metrics import settling_times

    t = record.t[::grid]
    e1 = record.e1[::grid]
    B = e1.shape[1]
    if divergence_time is None:
        divergence_time = record.divergence_time if record.divergence_time is not None else np.full(B, np.nan)
    diverged = ~np.isnan(divergence_time)
    abs_e1 = np.abs(e1)
    with np.errstate(invalid="ignore"):
        settle = np.max(settling_times(t, np.where(np.isnan(abs_e1), np.inf, abs_e1), tol), axis=1)
        after = t >= record.Tc
        worst = np.max(abs_e1[after], axis=(0, 2)) if after.any() else np.full(B, np.nan)
        at_limit = np.abs(record.tau[::grid]) >= np.asarray(record.tau_max)
        saturated = np.mean(np.any(at_limit, axis=2), axis=0)
    settle = np.where(diverged, np.nan, settle)
    return Outcome(settles=~diverged & (settle <= record.Tc), error_after_Tc=np.where(diverged, np.nan, worst),
                   settling_time=settle, saturated_fraction=np.where(diverged, np.nan, saturated),
                   divergence_time=np.asarray(divergence_time, dtype=float), tol=float(tol), Tc=float(record.Tc))


def _run(plant, batch_initial, keep, record_every=1, mode=None, dt=None, eta_update=None, sigma_update=None,
         substeps=None):
    """One batch run that drops diverging members; ``(record or None, divergence_time (B,))``."""
    from pptnc_proof.dynamics.simulate import simulate

    B = batch_initial[0].shape[0]
    changes = dict(mode=mode, dt=dt, eta_update=eta_update, sigma_update=sigma_update)
    if substeps is not None:
        changes["substeps"] = substeps
    sim = plant.with_simulation(**changes)
    try:
        record = simulate(sim, batch_initial=batch_initial, keep=keep, on_divergence="drop",
                          record_every=record_every)
    except DivergenceError as error:  # every member diverged
        partial = error.partial
        when = partial.divergence_time if partial.divergence_time is not None else np.full(B, error.time)
        return None, np.where(np.isnan(when), error.time, when)
    return record, record.divergence_time


def _all_diverged(divergence_time, tol, Tc):
    """The :class:`Outcome` of a batch in which every start diverged."""
    B = divergence_time.size
    nan = np.full(B, np.nan)
    return Outcome(settles=np.zeros(B, dtype=bool), error_after_Tc=nan, settling_time=nan, saturated_fraction=nan,
                   divergence_time=divergence_time, tol=float(tol), Tc=float(Tc))


@dataclass(frozen=True)
class ConvergedRun:
    """The converged reference of the continuous law for a batch of starts (:func:`converged_reference`).

    Attributes
    ----------
    record : pptnc_proof.dynamics.record.SimulationRecord or None
        The run at step ``h``, rows on the control-period grid
        (every ``T_s/h``-th step); None when every start diverged.
    h : float
        The step of ``record`` (the finest step tried).
    h_checked : float or None
        The step it was compared with (``2h``; None when only one step ran).
    converged : numpy.ndarray
        ``(B,)`` bool: the start's metrics agree between ``h`` and ``h_checked``.
    outcome, outcome_checked : Outcome
        The metrics at ``h`` and at ``h_checked`` (None when only one step ran).
    agreement : Agreement
        The tolerances.
    differences : dict
        The largest differences between the two resolutions (:meth:`Outcome.differences`).
    ladder : list of dict
        Each step tried: ``h``, wall seconds, starts diverged, starts agreeing
        with the previous step.
    grid_dt : float
        Spacing of the grid the metrics are evaluated on (the control period), s.
    reason : str
        Why the ladder stopped (``"converged"``, ``"h_min"``, ``"budget"``).
    seconds : float
        Wall time.
    """

    record: object
    h: float
    h_checked: float
    converged: np.ndarray
    outcome: Outcome
    outcome_checked: Outcome
    agreement: Agreement
    differences: dict
    ladder: list
    grid_dt: float
    reason: str
    seconds: float

    @property
    def all_converged(self):
        """True when every start's metrics agree between the two finest steps."""
        return bool(np.all(self.converged))

    @property
    def system(self):
        """Which system this reference is, in words (``"the law (continuous, converged at h = …)"``)."""
        if self.h_checked is None:
            return f"the law (continuous, IMEX at h = {self.h:g} s, not checked)"
        if self.all_converged:
            return f"the law (continuous, converged at h = {self.h:g} s, checked against {self.h_checked:g} s)"
        return (f"the law (continuous, IMEX at h = {self.h:g} s; {int((~self.converged).sum())} of "
                f"{self.converged.size} starts not converged against {self.h_checked:g} s)")

    def settles(self):
        """``(B,)`` the reference's verdict per start: True (settles), False (does not), None (cannot tell).

        Returns
        -------
        list
        """
        return [bool(s) if c else None for s, c in zip(self.outcome.settles, self.converged)]

    def to_json(self):
        """A plain-dict summary (JSON-ready).

        Returns
        -------
        dict
        """
        return {"system": self.system, "h": self.h, "h_checked": self.h_checked, "grid_dt": self.grid_dt,
                "integrator": REFERENCE_INTEGRATOR,
                "converged": int(np.sum(self.converged)), "samples": int(self.converged.size),
                "all_converged": self.all_converged, "reason": self.reason,
                "agreement": self.agreement.as_dict(), "differences": self.differences,
                "outcome": self.outcome.summary(), "ladder": self.ladder, "seconds": self.seconds}


def converged_reference(scenario, batch_initial=None, tol=0.01, *, agreement=None, h0=None, h_min=None,
                        max_seconds=None, keep=FIDELITY_SIGNALS, progress=None):
    """The continuous law, integrated at a step halved until two resolutions agree on the reported metrics.

    The integrator is the IMEX scheme of the module docstring
    (:data:`REFERENCE_INTEGRATOR`): implicit in the stiff states η and σ̂,
    RK4 on the arm. Steps ``h_j = T_s/2^j`` (``T_s`` the scenario's ``[simulation] dt``),
    from ``h0`` down to at most ``h_min``; each level runs the whole batch
    (diverging starts are dropped and counted as diverged at that step). The
    ladder stops when every start agrees (:meth:`Outcome.agrees_with`) between
    two successive steps, when the next step would be below ``h_min``, or when
    the next level would exceed ``max_seconds`` (estimated from the last one:
    each level costs about twice the previous). Metrics are evaluated on the
    control-period grid ``t_k = k·T_s``.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario or pptnc_proof.dynamics.plant.ResolvedScenario
        Its ``[simulation]`` dt (the grid), duration and dq_max are used; its
        mode and schemes are not (the reference is the law).
    batch_initial : tuple of numpy.ndarray, optional
        ``(q0, dq0)``, each ``(B, n)``; default the nominal start.
    tol : float, optional
        Settling tolerance on ``|e1|`` (rad).
    agreement : Agreement, optional
        Tolerances of "two resolutions agree" (default :class:`Agreement`).
    h0 : float, optional
        First step (default ``T_s/4``); must be ``T_s/2^j``.
    h_min : float, optional
        Smallest step (default ``T_s/128``).
    max_seconds : float, optional
        Wall-time budget; None for no limit.
    keep : tuple of str, optional
        Signals of the returned record (``e1``, ``tau`` are always kept).
    progress : callable, optional
        ``progress(message)`` after each level.

    Returns
    -------
    ConvergedRun

    Raises
    ------
    InputError
        ``h0`` or ``h_min`` not of the form ``T_s/2^j``, ``tol`` not > 0, or a
        duration that is not a whole number of control periods.
    """
    from pptnc_proof.dynamics.plant import resolve

    started = time.monotonic()
    plant = resolve(scenario)
    agreement = agreement or Agreement()
    if not (tol > 0):
        raise InputError(f"tol must be > 0, got {tol}", code="out-of-range")
    period = float(plant.simulation.dt)
    _check_duration(plant)
    steps = plant.simulation.duration / period
    if abs(steps - round(steps)) > 1e-9 * steps:
        raise InputError(f"[simulation] duration = {plant.simulation.duration} is not a whole number of "
                         f"control periods dt = {period}", code="out-of-range")
    j0, j_min = _level(h0, period, 2, "h0"), _level(h_min, period, 7, "h_min")
    if j_min < j0:
        raise InputError(f"h_min = {h_min} is larger than h0 = {h0}", code="out-of-range")
    keep = tuple(dict.fromkeys(tuple(keep) + ("e1", "tau")))
    starts = plant.initial(batch_initial)
    levels, ladder, reason = [], [], "h_min"  # levels: the last two (h, Outcome, record)
    for j in range(j0, j_min + 1):
        h = period / 2 ** j
        elapsed = time.monotonic() - started
        if max_seconds is not None and ladder and elapsed + 2 * ladder[-1]["seconds"] > max_seconds:
            reason = "budget"
            break
        level_start = time.monotonic()
        record, when = _run(plant, starts, keep, record_every=2 ** j, mode="digital", dt=h, eta_update="implicit",
                            sigma_update="implicit", substeps=1)
        result = _all_diverged(when, tol, plant.controller.Tc) if record is None else outcome(record, tol)
        entry = {"h": h, "seconds": round(time.monotonic() - level_start, 3), "diverged": int(result.diverged.sum()),
                 "settling": int(result.settles.sum())}
        levels = (levels + [(h, result, record)])[-2:]
        agree = None
        if len(levels) == 2:
            agree = result.agrees_with(levels[0][1], agreement)
            entry["agreeing_with_previous"] = int(agree.sum())
        ladder.append(entry)
        if progress is not None:
            progress(f"h = {h:g} s: {entry['diverged']} diverged, {entry['settling']} settle"
                     + (f", {entry['agreeing_with_previous']} agree with h = {2 * h:g} s" if agree is not None
                        else ""))
        if agree is not None and agree.all():
            reason = "converged"
            break
    h, result, record = levels[-1]
    if len(levels) == 2:
        h_checked, checked = levels[0][0], levels[0][1]
        converged = result.agrees_with(checked, agreement)
        differences = result.differences(checked)
    else:
        h_checked, checked, differences = None, None, {}
        converged = np.zeros(result.samples, dtype=bool)
    return ConvergedRun(record=record, h=h, h_checked=h_checked, converged=converged, outcome=result,
                        outcome_checked=checked, agreement=agreement, differences=differences, ladder=ladder,
                        grid_dt=period, reason=reason, seconds=round(time.monotonic() - started, 3))


def _check_duration(plant):
    """The metrics need samples after T_c: a shorter run is an input error."""
    if plant.simulation.duration < plant.controller.Tc:
        raise InputError(f"[simulation] duration = {plant.simulation.duration:g} s is shorter than Tc = "
                         f"{plant.controller.Tc:g} s: settling by T_c cannot be judged", code="out-of-range")


def _level(step, period, default, name):
    """``j`` with ``step = period/2^j`` (``default`` when ``step`` is None)."""
    if step is None:
        return default
    ratio = period / float(step)
    j = int(round(math.log2(ratio))) if ratio > 0 else -1
    if j < 0 or not math.isclose(ratio, 2.0 ** j, rel_tol=1e-12):
        raise InputError(f"{name} = {step} must be the control period {period} divided by a power of 2",
                         code="out-of-range")
    return j


@dataclass(frozen=True)
class SchemeRun:
    """One digital implementation on a batch of starts: scheme, control period and its :class:`Outcome`.

    Attributes
    ----------
    eta_update, sigma_update : str
        The scheme (:mod:`pptnc_proof.dynamics.controller`).
    period : float
        Control period ``T_s`` (s).
    substeps : int
        RK4 sub-steps of the arm per period.
    outcome : Outcome
        On the run's own grid (every control period).
    seconds : float
        Wall time.
    """

    eta_update: str
    sigma_update: str
    period: float
    substeps: int
    outcome: Outcome
    seconds: float

    @property
    def scheme(self):
        """``eta_update``, or ``"eta=…,sigma=…"`` when the two differ."""
        return self.eta_update if self.sigma_update == self.eta_update else \
            f"eta={self.eta_update},sigma={self.sigma_update}"

    @property
    def system(self):
        """``"the 5 ms implementation, scheme held"``."""
        return f"the {self.period * 1e3:g} ms implementation, scheme {self.scheme}"

    def to_json(self):
        """A plain-dict summary (JSON-ready).

        Returns
        -------
        dict
        """
        return {"system": self.system, "scheme": self.scheme, "eta_update": self.eta_update,
                "sigma_update": self.sigma_update, "period": self.period, "substeps": self.substeps,
                **self.outcome.summary(), "seconds": self.seconds}


def run_scheme(scenario, batch_initial=None, *, period=None, eta_update=None, sigma_update=None, tol=0.01,
               keep=FIDELITY_SIGNALS):
    """A digital implementation of the law on a batch of starts (diverging starts are dropped and counted).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario or pptnc_proof.dynamics.plant.ResolvedScenario
    batch_initial : tuple of numpy.ndarray, optional
        ``(q0, dq0)``, each ``(B, n)``; default the nominal start.
    period : float, optional
        Control period (default the scenario's ``dt``); the duration must be
        a whole number of periods.
    eta_update, sigma_update : str, optional
        The scheme (default the scenario's).
    tol : float, optional
        Settling tolerance (rad).
    keep : tuple of str, optional
        Signals of the run.

    Returns
    -------
    tuple
        ``(SchemeRun, record or None)``.

    Raises
    ------
    InputError
        A duration shorter than T_c, or a period that does not divide it.
    """
    from pptnc_proof.dynamics.plant import resolve

    started = time.monotonic()
    plant = resolve(scenario).with_simulation(mode="digital", dt=period, eta_update=eta_update,
                                              sigma_update=sigma_update)
    _check_duration(plant)
    sim = plant.simulation
    starts = plant.initial(batch_initial)
    record, when = _run(plant, starts, tuple(dict.fromkeys(tuple(keep) + ("e1", "tau"))))
    result = _all_diverged(when, tol, plant.controller.Tc) if record is None else outcome(record, tol)
    run = SchemeRun(eta_update=sim.eta_update, sigma_update=sim.sigma_scheme, period=float(sim.dt),
                    substeps=int(sim.substeps), outcome=result, seconds=round(time.monotonic() - started, 3))
    return run, record


def fidelity_starts(scenario, samples=20, seed=0):
    """The starts of a fidelity study: the nominal start, then ``samples`` uniform draws from the ``[initial]`` box.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario or pptnc_proof.dynamics.plant.ResolvedScenario
    samples : int, optional
        Box draws (``≥ 0``).
    seed : int, optional

    Returns
    -------
    tuple of numpy.ndarray
        ``(q0, dq0)``, each ``(1 + samples, n)``.
    """
    from pptnc_proof.dynamics.plant import box_initial_states, resolve

    plant = resolve(scenario)
    q0, dq0 = plant.initial()
    if samples:
        box_q, box_dq = box_initial_states(plant.scenario, plant.n, samples, seed)
        q0, dq0 = np.vstack([q0, box_q]), np.vstack([dq0, box_dq])
    return q0, dq0


@dataclass(frozen=True)
class FidelityStudy:
    """The converged reference and the digital schemes on the same starts (:func:`fidelity_study`).

    Attributes
    ----------
    scenario : str
    q0, dq0 : numpy.ndarray
        ``(B, n)`` the starts (the nominal one first).
    tol : float
        Settling tolerance (rad).
    reference : ConvergedRun
    schemes : list of SchemeRun
        Each scheme at the scenario's control period.
    periods : list of SchemeRun
        The control-period study (each scheme at each period).
    default_scheme : str
        The scenario's ``[simulation] eta_update``.
    seconds : float
    """

    scenario: str
    q0: np.ndarray
    dq0: np.ndarray
    tol: float
    reference: ConvergedRun
    schemes: list
    periods: list = field(default_factory=list)
    default_scheme: str = ""
    seconds: float = 0.0

    def agrees(self, run):
        """``(B,)`` bool: the run gives the reference's answer on each start (unconverged reference: False).

        The same answer means: the same verdict on settling within ``tol``
        by T_c, the same on divergence, and worst errors after T_c within
        ``tol`` of each other (the resolution the user asked about) — so a
        run that fails by 50 rad does not "agree" with a law that misses
        ``tol`` by a hair.

        Parameters
        ----------
        run : SchemeRun

        Returns
        -------
        numpy.ndarray
        """
        ref, mine = self.reference.outcome, run.outcome
        both = ~ref.diverged & ~mine.diverged
        with np.errstate(invalid="ignore"):
            close = np.abs(mine.error_after_Tc - ref.error_after_Tc) <= self.tol
        errors = np.where(both, close, ref.diverged == mine.diverged)
        return self.reference.converged & (mine.settles == ref.settles) & (mine.diverged == ref.diverged) & errors

    def error_ratio(self, run):
        """The largest ratio of the run's worst error after T_c to the reference's, over the starts (inf: diverged).

        Parameters
        ----------
        run : SchemeRun

        Returns
        -------
        float or None
            None when the reference has no finite positive error.
        """
        ref, mine = self.reference.outcome, run.outcome
        usable = ~ref.diverged & (ref.error_after_Tc > 0)
        if not usable.any():
            return None
        if (mine.diverged & usable).any():
            return math.inf
        return float(np.max(mine.error_after_Tc[usable] / ref.error_after_Tc[usable]))

    def discretization_failures(self, run):
        """Starts that the reference (converged) settles from and the run does not.

        Parameters
        ----------
        run : SchemeRun

        Returns
        -------
        numpy.ndarray
            Indices into the starts.
        """
        ref = self.reference
        return np.flatnonzero(ref.converged & ref.outcome.settles & ~run.outcome.settles)

    def agreeing_schemes(self):
        """The schemes at the scenario's period that agree with the reference on every start (:meth:`agrees`).

        Returns
        -------
        list of str
        """
        return [run.scheme for run in self.schemes if self.agrees(run).all()]

    def to_json(self):
        """A plain-dict account of the study (JSON-ready).

        Returns
        -------
        dict
        """
        def scheme_entry(run):
            entry = run.to_json()
            entry["agrees_with_reference"] = int(self.agrees(run).sum())
            entry["error_ratio_to_reference"] = _finite_or_none(self.error_ratio(run))
            entry["per_start"] = run.outcome.per_start()
            failures = self.discretization_failures(run)
            entry["discretization_failures"] = [self._start(i) for i in failures]
            return entry

        ref = self.reference
        return {
            "scenario": self.scenario, "tol": self.tol, "samples": int(self.q0.shape[0]),
            "starts": "the nominal start, then uniform draws from the [initial] box",
            "default_scheme": self.default_scheme,
            "reference": ref.to_json(),
            "reference_verdicts": ref.settles(),
            "reference_per_start": ref.outcome.per_start(),
            "schemes": [scheme_entry(run) for run in self.schemes],
            "agreeing_schemes": self.agreeing_schemes(),
            "periods": [scheme_entry(run) for run in self.periods],
            "seconds": self.seconds,
        }

    def _start(self, i):
        """Start ``i`` as a dict (for JSON)."""
        return {"index": int(i), "q0": self.q0[i].tolist(), "dq0": self.dq0[i].tolist()}


def fidelity_study(scenario, batch_initial=None, *, samples=20, seed=0, tol=0.01, schemes=None,
                   periods=DEFAULT_PERIODS, agreement=None, h0=None, h_min=None, max_seconds=None, progress=None):
    """The law's converged reference against each digital scheme, on the nominal start and a box sample.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario or pptnc_proof.dynamics.plant.ResolvedScenario
    batch_initial : tuple of numpy.ndarray, optional
        ``(q0, dq0)``; default :func:`fidelity_starts` (``samples``, ``seed``).
    samples, seed : int, optional
    tol : float, optional
        Settling tolerance (rad).
    schemes : sequence of str, optional
        ``eta_update`` values to compare (σ̂ follows each); default all of
        :data:`pptnc_proof.input.params.UPDATE_SCHEMES`.
    periods : sequence of float, optional
        Control periods of the period study (empty: none); each must divide
        the duration.
    agreement : Agreement, optional
    h0, h_min, max_seconds : optional
        Of :func:`converged_reference` (the budget is the reference's only).
    progress : callable, optional
        ``progress(message)``.

    Returns
    -------
    FidelityStudy
    """
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.input.params import UPDATE_SCHEMES

    started = time.monotonic()
    plant = resolve(scenario)
    starts = fidelity_starts(plant, samples, seed) if batch_initial is None else plant.initial(batch_initial)
    say = progress or (lambda message: None)
    say(f"converged reference of the law on {starts[0].shape[0]} starts")
    reference = converged_reference(plant, starts, tol, agreement=agreement, h0=h0, h_min=h_min,
                                    max_seconds=max_seconds, progress=say)
    names = tuple(UPDATE_SCHEMES if schemes is None else schemes)
    period = float(plant.simulation.dt)
    runs = []
    for name in names:
        say(f"scheme {name} at {period * 1e3:g} ms")
        runs.append(run_scheme(plant, starts, period=period, eta_update=name, sigma_update=name, tol=tol)[0])
    study = []
    for T in periods:
        for name in names:
            if math.isclose(T, period, rel_tol=1e-12):
                study.append(next(r for r in runs if r.eta_update == name))
                continue
            say(f"scheme {name} at {T * 1e3:g} ms")
            study.append(run_scheme(plant, starts, period=T, eta_update=name, sigma_update=name, tol=tol)[0])
    return FidelityStudy(scenario=plant.name, q0=starts[0], dq0=starts[1], tol=float(tol), reference=reference,
                         schemes=runs, periods=study, default_scheme=plant.simulation.eta_update,
                         seconds=round(time.monotonic() - started, 3))


@dataclass(frozen=True)
class Attribution:
    """Which system a failure to settle belongs to, per start (:func:`attribute`).

    Attributes
    ----------
    verdicts : list of str
        Per start: ``"settles"`` (the implementation settles), ``"discretization"``
        (the implementation does not settle, the converged law does),
        ``"law"`` (neither does: the converged law itself fails — a
        counterexample to the claim for the law), ``"cannot tell"`` (the
        implementation fails and the reference did not converge there).
    implementation : SchemeRun
        The run that was judged.
    reference : ConvergedRun or None
        The law's reference on the starts that failed (None when none failed).
    failed : numpy.ndarray
        Indices of the starts the implementation does not settle from.
    fixed_at : dict
        ``start index -> the largest period of the period ladder at which the
        scheme settles from it`` (None: at none of them), for the
        discretization failures.
    """

    verdicts: list
    implementation: SchemeRun
    reference: object
    failed: np.ndarray
    fixed_at: dict

    def to_json(self):
        """A plain-dict account (JSON-ready).

        Returns
        -------
        dict
        """
        return {"implementation": self.implementation.to_json(), "verdicts": self.verdicts,
                "reference": None if self.reference is None else self.reference.to_json(),
                "failed": [int(i) for i in self.failed],
                "fixed_at_period": {str(k): v for k, v in self.fixed_at.items()}}


def attribute(scenario, batch_initial=None, *, tol=0.01, periods=DEFAULT_PERIODS, agreement=None, h0=None,
              h_min=None, max_seconds=None, progress=None):
    """Run the scenario's digital implementation on the starts and attribute each failure to a system.

    The starts the implementation does not settle from (within ``tol`` by
    T_c, or diverged) are replayed on the law's converged reference
    (:func:`converged_reference`): if the reference settles, the failure is
    the discretization's (and the finer periods of ``periods`` say where it
    disappears); if the converged reference does not settle either, it is the
    law's; if the reference did not converge there, the verdict is
    ``"cannot tell"``.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario or pptnc_proof.dynamics.plant.ResolvedScenario
        Its ``[simulation]`` (mode digital assumed: the scheme and period
        of the implementation).
    batch_initial : tuple of numpy.ndarray, optional
        ``(q0, dq0)``, each ``(B, n)``; default the nominal start.
    tol : float, optional
    periods : sequence of float, optional
        Finer control periods to try on discretization failures.
    agreement, h0, h_min, max_seconds, progress : optional
        Of :func:`converged_reference`.

    Returns
    -------
    Attribution
    """
    from pptnc_proof.dynamics.plant import resolve

    plant = resolve(scenario)
    starts = plant.initial(batch_initial)
    run, _ = run_scheme(plant, starts, tol=tol)
    failed = np.flatnonzero(~run.outcome.settles)
    verdicts = ["settles"] * run.outcome.samples
    reference, fixed_at = None, {}
    if failed.size:
        replay = (starts[0][failed], starts[1][failed])
        reference = converged_reference(plant, replay, tol, agreement=agreement, h0=h0, h_min=h_min,
                                        max_seconds=max_seconds, progress=progress)
        for k, i in enumerate(failed):
            if not reference.converged[k]:
                verdicts[i] = "cannot tell"
            elif reference.outcome.settles[k]:
                verdicts[i] = "discretization"
            else:
                verdicts[i] = "law"
        blamed = [i for i in failed if verdicts[i] == "discretization"]
        for T in sorted((T for T in periods if T < run.period), reverse=True):
            pending = [i for i in blamed if i not in fixed_at]
            if not pending:
                break
            finer, _ = run_scheme(plant, (starts[0][pending], starts[1][pending]), period=T, tol=tol)
            for k, i in enumerate(pending):
                if finer.outcome.settles[k]:
                    fixed_at[i] = T
        fixed_at = {int(i): fixed_at.get(i) for i in blamed}
    return Attribution(verdicts=verdicts, implementation=run, reference=reference, failed=failed,
                       fixed_at=fixed_at)
