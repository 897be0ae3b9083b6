"""The record of a simulated run: :class:`SimulationRecord` and the :class:`Recorder` that fills it.

Signals are sampled at every control step ``t_k = k·dt`` as ``(T, B, n)``
arrays (time, batch member, joint). A controller that offers
``diagnostics(q, dq, ref, state, keys=...)`` (the PPTNC law) is not asked
for diagnostics in the loop: the recorder stores ``q``, ``q̇`` and the
controller state, and evaluates the diagnostics of every row at the end —
bit for bit the per-step values, since the law is a pure function of them.
"""

from dataclasses import dataclass, fields

import numpy as np

from pptnc_proof.input.reference import ReferenceSample
from pptnc_proof.evidence import System

__all__ = ["SIGNALS", "DIAGNOSTIC_SIGNALS", "SimulationRecord", "Recorder"]

#: Controller diagnostics stored in the record (NaN when a controller does not provide one).
DIAGNOSTIC_SIGNALS = ("sigma_hat", "eta", "e1", "s2", "xi1", "xi1_bar", "xi1_dot", "xi2_bar",
                      "psi_norm2", "g_tau", "kappa_eta", "network_term")
#: Every ``(T, B, n)`` signal of a :class:`SimulationRecord`.
SIGNALS = ("q", "dq", "ddq", "q_d", "dq_d", "ddq_d", "tau", "tau_sat", "tau_d") + DIAGNOSTIC_SIGNALS


@dataclass(frozen=True)
class SimulationRecord:
    """A simulated run, sampled at every control step.

    Signals are arrays ``(T, B, n)`` (time, batch member, joint); ``t`` is
    ``(T,)``. ``tau`` is the commanded torque, ``tau_sat = sat(tau)`` the
    applied one (20); ``ddq`` the true acceleration at ``t_k``. A signal not
    kept (``simulate(..., keep=...)``) is None.

    Attributes
    ----------
    scenario, mode, controller : str
    dt : float
        Step (continuous) or control period (digital), s.
    substeps : int
    duration : float
        Requested duration (s); ``t[-1]`` is shorter after a divergence.
    Tc : float
        The predefined time of the scenario's controller.
    tau_max : numpy.ndarray
        ``(n,)`` torque limits.
    diverged : dict or None
        ``{"time", "joint", "member", "reason"}`` after a divergence.
    eta_update, sigma_update : str or None
        The digital update scheme of η (34) and σ̂ (30) (``"held"``,
        ``"implicit"``, ``"explicit"``); None in continuous mode or for a
        controller without schemes.
    record_every : int
        Rows are every ``record_every``-th step (``t`` spacing ``record_every·dt``).
    divergence_time : numpy.ndarray or None
        ``(B,)`` time at which each member was dropped as diverged (NaN: it
        ran to the end), for runs with ``on_divergence="drop"``; its rows
        after that time are NaN.
    """

    t: np.ndarray
    q: np.ndarray = None
    dq: np.ndarray = None
    ddq: np.ndarray = None
    q_d: np.ndarray = None
    dq_d: np.ndarray = None
    ddq_d: np.ndarray = None
    tau: np.ndarray = None
    tau_sat: np.ndarray = None
    tau_d: np.ndarray = None
    sigma_hat: np.ndarray = None
    eta: np.ndarray = None
    e1: np.ndarray = None
    s2: np.ndarray = None
    xi1: np.ndarray = None
    xi1_bar: np.ndarray = None
    xi1_dot: np.ndarray = None
    xi2_bar: np.ndarray = None
    psi_norm2: np.ndarray = None
    g_tau: np.ndarray = None
    kappa_eta: np.ndarray = None
    network_term: np.ndarray = None
    scenario: str = ""
    mode: str = "continuous"
    controller: str = "pptnc"
    dt: float = 0.0
    substeps: int = 1
    duration: float = 0.0
    Tc: float = 0.0
    tau_max: np.ndarray = None
    diverged: dict = None
    eta_update: str = None
    sigma_update: str = None
    record_every: int = 1
    divergence_time: np.ndarray = None

    @property
    def scheme(self):
        """The digital scheme's name (``"held"``, ``"eta=implicit,sigma=held"``, …), None when not digital."""
        if self.mode != "digital" or self.eta_update is None:
            return None
        if self.sigma_update in (None, self.eta_update):
            return self.eta_update
        return f"eta={self.eta_update},sigma={self.sigma_update}"

    @property
    def system(self):
        """Which system this record is about, in words.

        ``"the law (continuous, RK4 at h = 0.0002 s)"`` or ``"the 5 ms
        implementation, scheme held"`` (a comparator: ``"<name>, digital at
        5 ms"``).
        """
        return str(self.system_value)

    @property
    def system_value(self):
        """Which system this record is about (:class:`pptnc_proof.evidence.System`)."""
        if self.mode == "continuous":
            return System.law(self.dt)
        return System.implementation(self.dt, self.scheme, controller=self.controller)

    @property
    def n(self):
        """Number of joints."""
        return int(np.size(self.tau_max))

    @property
    def batch(self):
        """Number of trajectories B."""
        first = next(getattr(self, k) for k in SIGNALS if getattr(self, k) is not None)
        return first.shape[1]

    def joint(self, i, b=0):
        """Every kept signal of joint ``i`` (0-based) of batch member ``b``, as ``(T,)`` arrays.

        Parameters
        ----------
        i : int
            Joint index.
        b : int, optional
            Batch member.

        Returns
        -------
        dict of str to numpy.ndarray
            Includes ``"t"``.
        """
        out = {"t": self.t}
        for key in SIGNALS:
            value = getattr(self, key)
            if value is not None:
                out[key] = value[:, b, i]
        return out

    def arrays(self):
        """Every array and metadata item, e.g. for ``numpy.savez``.

        Returns
        -------
        dict
        """
        out = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if value is None:
                continue
            out[f.name] = np.asarray(str(value) if isinstance(value, dict) else value)
        return out


class Recorder:
    """Preallocated ``(T, B, n)`` buffers for the kept signals.

    With ``rebuild`` (a controller offering ``diagnostics(q, dq, ref, state)``,
    and the reference at the control steps) the loop stores no diagnostics:
    it stores ``q``, ``q̇`` and the controller state, and :meth:`record`
    evaluates the kept diagnostics for all rows at once, in chunks (the law
    is a pure function of them, so the numbers are those of the loop).

    Parameters
    ----------
    steps : int
        Rows to allocate (control steps ``0..N``).
    batch, n : int
        Trajectories and joints.
    keep : tuple of str
        Signals to record (of :data:`SIGNALS`).
    rebuild : tuple, optional
        ``(controller, ReferenceSample at the control steps)``.
    n_states : int, optional
        Width of the controller state (stored when rebuilding).
    """

    def __init__(self, steps, batch, n, keep, rebuild=None, n_states=0):
        self.t = np.full(steps, np.nan)
        self.rebuild = rebuild
        self.rebuilt = tuple(key for key in keep if key in DIAGNOSTIC_SIGNALS) if rebuild is not None else ()
        direct = tuple(key for key in keep if key not in self.rebuilt)
        self.buffers = {key: np.full((steps, batch, n), np.nan) for key in direct}
        self.items = tuple(self.buffers.items())
        self.inputs = None
        if self.rebuilt:
            self.inputs = (np.full((steps, batch, n), np.nan), np.full((steps, batch, n), np.nan),
                           np.full((steps, batch, n_states), np.nan))
        self.rows = 0

    def store(self, k, t, diagnostics, members=None, **values):
        """Write row ``k`` from the controller's diagnostics (or None) and the plant's ``(B, n)`` arrays.

        Parameters
        ----------
        k : int
            Row.
        t : float
            Time ``t_k``.
        diagnostics : dict or None
            The controller's diagnostics at ``t_k``.
        members : numpy.ndarray, optional
            The batch members the arrays belong to (default all); the other
            members' rows stay NaN.
        **values : numpy.ndarray
            The signals, and ``state`` (the controller state at ``t_k``).
        """
        self.t[k] = t
        row = k if members is None else (k, members)
        for key, buffer in self.items:
            value = values.get(key)
            if value is None and diagnostics is not None:
                value = diagnostics.get(key)
            if value is not None:
                buffer[row] = value
        if self.inputs is not None:
            self.inputs[0][row], self.inputs[1][row], self.inputs[2][row] = (values["q"], values["dq"],
                                                                              values["state"])
        self.rows = k + 1

    def _rebuilt_signals(self, chunk=1 << 15):
        """The kept diagnostics of rows ``0..rows-1``, evaluated by the controller on flattened rows."""
        controller, grid = self.rebuild
        rows = self.rows
        q, dq, state = (x[:rows] for x in self.inputs)
        batch, n = q.shape[1], q.shape[2]
        flat = [x.reshape(rows * batch, -1) for x in (q, dq, state)]
        desired = [np.broadcast_to(x[:rows, None, :], (rows, batch, n)).reshape(rows * batch, n)
                   for x in (grid.q_d, grid.dq_d, grid.ddq_d)]
        out = {key: np.empty((rows * batch, n)) for key in self.rebuilt}
        for start in range(0, rows * batch, chunk):
            part = slice(start, start + chunk)
            ref = ReferenceSample(desired[0][part], desired[1][part], desired[2][part])
            values = controller.diagnostics(flat[0][part], flat[1][part], ref, flat[2][part], keys=self.rebuilt)
            for key in self.rebuilt:
                out[key][part] = values[key]
        return {key: value.reshape(rows, batch, n) for key, value in out.items()}

    def record(self, **metadata):
        """The :class:`SimulationRecord` of the rows written so far.

        Parameters
        ----------
        **metadata
            The record's metadata fields (scenario, mode, dt, ...).

        Returns
        -------
        SimulationRecord
        """
        signals = {key: buffer[:self.rows] for key, buffer in self.buffers.items()}
        if self.rebuilt and self.rows:
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                signals.update(self._rebuilt_signals())
        elif self.rebuilt:
            signals.update({key: np.empty((0,) + self.inputs[0].shape[1:]) for key in self.rebuilt})
        return SimulationRecord(t=self.t[:self.rows], **signals, **metadata)
