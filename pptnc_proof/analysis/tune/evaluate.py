"""The empirical objective of ``pptnc tune``: a whole population of designs scored in one vectorised run.

Each candidate design is simulated from the same *start set*: the file's
nominal start and ``count`` points of a scrambled Sobol sequence in the
``[initial]`` box ``q_d(0) ± box_q``, ``q̇_d(0) ± box_dq`` (the box of
``pptnc audit`` and of the checker's empirical level), so that every
candidate meets the same starts (common random numbers). A population of P
candidates and S starts is one batch of P·S members: the PPTNC controller
takes one row of parameters per member
(:class:`~pptnc_proof.dynamics.controller.PPTNCController` ``members=``),
and one call of :func:`~pptnc_proof.dynamics.simulate.simulate` advances them
all (a diverging member is dropped, the others go on). The system simulated
is the file's: its ``[simulation]`` mode, control period and digital
scheme.

Per candidate (worst over its starts and joints, on the recorded samples
``t_k = k·dt``):

- ``error``: ``max |e1(t_k)|`` over ``t_k ≥ t_after`` (the target's time);
- ``error_Tc``: the same over ``t_k ≥ T_c``;
- ``saturated``: the largest fraction, over the starts, of samples at which
  some joint's commanded ``|τ|`` reaches ``τ_max`` (the audit's definition);
- ``diverged``: starts that diverged (NaN/inf or ``|q̇| > dq_max``);
- ``settled``: fraction of starts with ``error_Tc ≤ tol``.

The scalar the optimiser minimises is
``objective = log10(error) + SATURATION_WEIGHT · saturated`` (a diverged
start makes it ``DIVERGED + diverged/S``; a candidate rejected before
simulation, ``REJECTED + measure``). Evaluation is local
(:class:`LocalEvaluator`) or on the sweep's Dask layer
(:class:`DaskEvaluator`: the population is split into one chunk per worker,
each chunk one vectorised run).
"""

import hashlib
import math
from dataclasses import dataclass

import numpy as np

from pptnc_proof.errors import DivergenceError

__all__ = ["StartSet", "start_set", "score_population", "objective", "evaluate_chunk", "LocalEvaluator",
           "DaskEvaluator", "SCORE_COLUMNS", "SATURATION_WEIGHT", "DIVERGED", "REJECTED"]

#: Weight of the saturated fraction in the objective (0.1 saturated ≈ a 26 % larger error).
SATURATION_WEIGHT = 1.0
#: Objective of a candidate with a diverging start (above any finite log10 error of interest).
DIVERGED = 10.0
#: Objective of a candidate rejected by the hard constraints (plus its violation measure).
REJECTED = 20.0
#: Columns of :func:`score_population`, one value per candidate.
SCORE_COLUMNS = ("error", "error_Tc", "saturated", "diverged", "settled", "error_nominal")
_KEEP = ("e1", "tau")
_PLANTS = {}


@dataclass(frozen=True)
class StartSet:
    """The initial states every candidate is simulated from.

    Attributes
    ----------
    q0, dq0 : numpy.ndarray
        ``(S, n)``; row 0 is the file's nominal start.
    count : int
        Sobol points in the box (``S = count + 1``).
    seed : int
        Seed of the scrambled Sobol sequence.
    """

    q0: np.ndarray
    dq0: np.ndarray
    count: int
    seed: int

    @property
    def size(self):
        """Number of starts S."""
        return int(self.q0.shape[0])

    def digest(self):
        """A hash of the starts (part of every fragment key)."""
        return hashlib.sha256(np.ascontiguousarray(np.hstack([self.q0, self.dq0])).tobytes()).hexdigest()[:16]

    def as_dict(self):
        """JSON-ready description.

        Returns
        -------
        dict
        """
        return {"nominal": 1, "box_sobol": self.count, "seed": self.seed, "added": self.added,
                "q0": self.q0.tolist(), "dq0": self.dq0.tolist()}

    @property
    def added(self):
        """Starts added after the Sobol points (counterexamples of an earlier round)."""
        return self.size - 1 - self.count

    def extended(self, q0, dq0):
        """This set with more starts appended (for example the counterexamples of a verification).

        Parameters
        ----------
        q0, dq0 : numpy.ndarray
            ``(k, n)``.

        Returns
        -------
        StartSet
        """
        return StartSet(np.vstack([self.q0, np.atleast_2d(q0)]), np.vstack([self.dq0, np.atleast_2d(dq0)]),
                        self.count, self.seed)


def start_set(plant, count=8, seed=0):
    """The nominal start and ``count`` scrambled-Sobol points of the ``[initial]`` box.

    Parameters
    ----------
    plant : pptnc_proof.dynamics.plant.ResolvedScenario
    count : int, optional
        Box points (0: the nominal start only).
    seed : int, optional

    Returns
    -------
    StartSet
    """
    import warnings

    from scipy.stats import qmc

    n = plant.n
    q_nom, dq_nom = plant.initial()
    if count <= 0:
        return StartSet(q_nom, dq_nom, 0, int(seed))
    start = plant.reference.sample(np.zeros(1))
    centre = np.concatenate([np.asarray(start.q_d)[0], np.asarray(start.dq_d)[0]])
    half = np.concatenate([np.full(n, plant.box_q), np.full(n, plant.box_dq)])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # balance properties need 2^m points; any count is allowed
        unit = qmc.Sobol(d=2 * n, scramble=True, seed=int(seed)).random(int(count))
    points = centre - half + 2.0 * half * unit
    return StartSet(np.vstack([q_nom, points[:, :n]]), np.vstack([dq_nom, points[:, n:]]), int(count), int(seed))


def _plant(scenario):
    """The resolved scenario, cached per process (a Dask worker resolves each scenario once)."""
    from pptnc_proof.analysis.sweep.tasks import scenario_fingerprint
    from pptnc_proof.dynamics.plant import ResolvedScenario, resolve

    if isinstance(scenario, ResolvedScenario):
        return scenario
    key = scenario_fingerprint(scenario)
    if key not in _PLANTS:
        if len(_PLANTS) > 8:
            _PLANTS.clear()
        _PLANTS[key] = resolve(scenario)
    return _PLANTS[key]


def score_population(scenario, values, starts, after, tol, s=None):
    """Simulate P candidates × S starts in one batch and score each candidate (module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario or pptnc_proof.dynamics.plant.ResolvedScenario
    values : dict
        Per-candidate controller values: gains ``(P, n)``, scalars ``(P,)``
        (:meth:`pptnc_proof.analysis.tune.space.DesignSpace.values`).
    starts : StartSet
    after : float
        The target's time: the error counts for ``t_k ≥ after``.
    tol : float
        Settling band for ``settled``, rad.
    s : array_like, optional
        ``(P,)`` loop-gain factors; default the file's ``γ/T_c`` for all.

    Returns
    -------
    dict
        :data:`SCORE_COLUMNS`, each ``(P,)``, and ``per_start``: ``error``,
        ``error_Tc``, ``saturated``, ``diverged`` of every start, ``(P, S)``.
    """
    from pptnc_proof.dynamics.controller import PPTNCController
    from pptnc_proof.dynamics.simulate import simulate

    plant = _plant(scenario)
    sim = plant.simulation
    P = len(next(iter(values.values())))
    S = starts.size
    members = {key: np.repeat(np.asarray(v, dtype=float), S, axis=0) for key, v in values.items()}
    if s is not None:
        members["s"] = np.repeat(np.asarray(s, dtype=float), S)
    controller = PPTNCController(plant.controller, plant.scenario.network, plant.tau_max, plant.n, s=plant.s,
                                 eta_update=sim.eta_update, sigma_update=sim.sigma_update, members=members)
    q0, dq0 = np.tile(starts.q0, (P, 1)), np.tile(starts.dq0, (P, 1))
    try:
        record = simulate(plant, controller=controller, batch_initial=(q0, dq0), keep=_KEEP, on_divergence="drop")
    except DivergenceError:  # every member diverged
        inf = np.full(P, np.inf)
        every = np.full((P, S), np.inf)
        return {"error": inf, "error_Tc": inf.copy(), "saturated": np.ones(P), "diverged": np.full(P, float(S)),
                "settled": np.zeros(P), "error_nominal": inf.copy(),
                "per_start": {"error": every, "error_Tc": every.copy(), "saturated": np.ones((P, S)),
                              "diverged": np.ones((P, S), dtype=bool)}}
    return _scores(record, plant, P, S, after, tol)


def _scores(record, plant, P, S, after, tol):
    """The per-candidate scores of a population record (module docstring)."""
    B = P * S
    diverged = (np.zeros(B, dtype=bool) if record.divergence_time is None
                else np.isfinite(np.asarray(record.divergence_time, dtype=float)))
    t = record.t
    e = np.abs(record.e1)                                      # (T, B, n)
    with np.errstate(invalid="ignore"):
        err_after = _max_after(e, t >= after)
        err_Tc = _max_after(e, t >= plant.controller.Tc)
        saturated_rows = (np.abs(record.tau) >= plant.tau_max).any(axis=2)  # (T, B)
        saturated = saturated_rows.mean(axis=0)
    err_after[diverged], err_Tc[diverged], saturated[diverged] = np.inf, np.inf, 1.0
    shape = (P, S)
    err_after, err_Tc, saturated, diverged = (x.reshape(shape) for x in (err_after, err_Tc, saturated, diverged))
    return {"error": err_after.max(axis=1), "error_Tc": err_Tc.max(axis=1), "saturated": saturated.max(axis=1),
            "diverged": diverged.sum(axis=1).astype(float), "settled": (err_Tc <= tol).mean(axis=1),
            "error_nominal": err_after[:, 0].copy(),
            "per_start": {"error": err_after, "error_Tc": err_Tc, "saturated": saturated, "diverged": diverged}}


def _max_after(e, mask):
    """``max |e1|`` over the masked samples and the joints, per member (NaN when no sample is selected)."""
    import warnings

    if not mask.any():
        return np.full(e.shape[1], np.nan)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a dropped member's rows are NaN: its max is NaN
        return np.nanmax(e[mask], axis=(0, 2))


def objective(scores, measure=None, saturation_weight=SATURATION_WEIGHT, starts=1):
    """The scalar the optimiser minimises (module docstring).

    Parameters
    ----------
    scores : dict of numpy.ndarray
        :func:`score_population` (or None for rejected candidates only).
    measure : numpy.ndarray, optional
        Violation measures of rejected candidates (NaN for simulated ones).
    saturation_weight : float, optional
    starts : int, optional
        S, for the diverged fraction.

    Returns
    -------
    numpy.ndarray
    """
    error = np.asarray(scores["error"], dtype=float)
    value = np.log10(np.maximum(np.where(np.isfinite(error), error, 1.0), 1e-300)) + \
        saturation_weight * np.asarray(scores["saturated"], dtype=float)
    diverged = np.asarray(scores["diverged"], dtype=float)
    return np.where((diverged > 0) | ~np.isfinite(error), DIVERGED + diverged / max(starts, 1), value)


def evaluate_chunk(scenario, chunk):
    """A Dask task: :func:`score_population` of one chunk of a population.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    chunk : dict
        ``{"values", "s", "starts", "after", "tol"}``.

    Returns
    -------
    dict of numpy.ndarray
    """
    return score_population(scenario, chunk["values"], chunk["starts"], chunk["after"], chunk["tol"],
                            chunk.get("s"))


def _split(values, s, parts):
    """The population's rows in ``parts`` contiguous chunks ``(values, s)``."""
    P = len(next(iter(values.values())))
    bounds = np.linspace(0, P, min(parts, P) + 1).round().astype(int)
    out = []
    for lo, hi in zip(bounds[:-1], bounds[1:]):
        out.append(({k: np.asarray(v)[lo:hi] for k, v in values.items()},
                    None if s is None else np.asarray(s)[lo:hi]))
    return out


def _concat(results):
    """Concatenate per-chunk score dicts (``per_start`` too)."""
    out = {key: np.concatenate([r[key] for r in results]) for key in SCORE_COLUMNS}
    out["per_start"] = {key: np.concatenate([r["per_start"][key] for r in results]) for key in results[0]["per_start"]}
    return out


class LocalEvaluator:
    """Scores populations in this process.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
    chunk_size : int, optional
        Candidates per vectorised run (None: the whole population in one run;
        1: one candidate per simulation, the benchmark's reference).
    """

    def __init__(self, scenario, chunk_size=None):
        self.scenario, self.chunk_size = scenario, chunk_size
        self.workers = 1
        self.description = "in-process" if chunk_size is None else f"in-process, {chunk_size} per run"

    def __call__(self, values, starts, after, tol, s=None):
        """Score a population.

        Parameters
        ----------
        values : dict
        starts : StartSet
        after, tol : float
        s : array_like, optional

        Returns
        -------
        dict of numpy.ndarray
        """
        P = len(next(iter(values.values())))
        parts = 1 if self.chunk_size is None else math.ceil(P / self.chunk_size)
        return _concat([score_population(self.scenario, v, starts, after, tol, si) for v, si in
                        _split(values, s, parts)])


class DaskEvaluator:
    """Scores populations on a ``dask.distributed`` client, one vectorised run per worker thread.

    Parameters
    ----------
    client : distributed.Client
        From :func:`pptnc_proof.analysis.sweep.campaign.local_client` (a
        LocalCluster or ``--scheduler ADDRESS``).
    scenario : pptnc_proof.input.params.Scenario
    """

    def __init__(self, client, scenario):
        self.client, self.scenario = client, scenario
        self.workers = max(1, sum(client.nthreads().values()))
        self._scattered = client.scatter(scenario, broadcast=True, hash=False)
        self.description = f"dask, {self.workers} worker thread(s)"

    def __call__(self, values, starts, after, tol, s=None):
        """Score a population (see :meth:`LocalEvaluator.__call__`).

        Parameters
        ----------
        values : dict
        starts : StartSet
        after, tol : float
        s : array_like, optional

        Returns
        -------
        dict of numpy.ndarray
        """
        import uuid

        run = uuid.uuid4().hex[:8]
        futures = [self.client.submit(evaluate_chunk, self._scattered,
                                      {"values": v, "s": si, "starts": starts, "after": after, "tol": tol},
                                      key=f"pptnc-tune-{run}-{i}", pure=False)
                   for i, (v, si) in enumerate(_split(values, s, self.workers))]
        try:
            return _concat(self.client.gather(futures))
        except KeyboardInterrupt:
            self.client.cancel(futures)
            raise
