"""The PPTNC controller: its state, its stepping in both simulation modes, its diagnostics.

Sai, Xu & Zhang 2023, eqs. (25)–(37) [recon] and (64) when ``s0 > 0``. The
formulas are those of :mod:`pptnc_proof.dynamics.law` (symbolic source
:mod:`pptnc_proof.theory.law`); :meth:`PPTNCController._core` evaluates them
with their constant factors folded (the simulator's hot path) and is tested
against both.

Digital form: the law runs once per control period ``h`` and its torque is
held (ZOH). Its internal states are advanced by one of three named schemes,
``eta_update`` for η (34) and ``sigma_update`` for σ̂ (30) (Sai, Xu & Zhang
2023 [recon]; docs/reconstruction.md, "Digital form"). With the sample
``x_k = (q_k, q̇_k)``, ``A = q̇_k − ẏ_d − ξ1(e1_k)`` so that ``s2 = A − η``
(35), ``D(τ) = g(τ) − τ`` (or ``sat(τ) − τ``) and ``τ(η)`` the law (36) at
``x_k`` with that η::

    held      η_{k+1} + h κ_η(η_{k+1}) = η_k + h D(τ_k),       τ_k = τ(η_k)  applied
    implicit  η_{k+1} + h κ_η(η_{k+1}) = η_k + h D(τ(η_{k+1})),  τ(η_{k+1}) applied
    explicit  η_{k+1} = η_k + h (−κ_η(η_k) + D(τ_k)),          τ_k = τ(η_k)  applied

    held      σ̂_{k+1} + h s (r1 σ̂_{k+1} + (r2/λ) σ̂³_{k+1}) = σ̂_k + h λ/(2a²) s2(η_k)² ‖Ψ‖²
    implicit  the same with s2 of the instant whose torque is applied
              (s2(η_{k+1}) when eta_update = "implicit", else s2(η_k))
    explicit  σ̂_{k+1} = σ̂_k + h σ̂̇(σ̂_k, s2(η_k))

``held`` (backward Euler in κ_η and the leakage, the forcing held from the
sample) is the toolkit's original digital form; ``implicit`` is backward
Euler with the torque of the new state (a scalar equation per joint,
bracketed and solved exactly, :func:`~pptnc_proof.dynamics.solvers.solve_eta_implicit`);
``explicit`` is forward Euler, what a naive implementation does. In the
implicit scheme the applied torque uses ``σ̂_k`` (σ̂ is updated after η), so
the torque in the η equation is the one the plant receives. The record
stores, at each sample, the controller state the law was evaluated with
(:meth:`PPTNCController.digital_sample`): ``[σ̂_k, η_{k+1}]`` for the
implicit scheme, ``[σ̂_k, η_k]`` otherwise.

Arrays are ``(B, n)`` (batch, joint); the controller state is
``[σ̂_1..σ̂_n, η_1..η_n]`` of shape ``(B, 2n)``. The controller never reads the
arm model (only ``τ_max`` for g and sat) and is given the loop-gain factor
``s = γ/T_c`` by its caller.

Per-member parameters (``members=``): one controller can run a different
design on every batch row — gains ``k1, k2, c1, c2`` of shape ``(B, n)``,
``l1, l2, a, lam, s`` of shape ``(B,)`` — so that one vectorised simulation
scores a whole population of designs (``pptnc tune``). The formulas are the
same; the folded factors of :class:`_LawCoefficients` and the backward-Euler
constants broadcast over the rows. Without ``members`` every number is
computed as before (bitwise).
"""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from pptnc_proof.dynamics.network import RBFNetwork, diagonal_coefficients, diagonal_norm2_from
from pptnc_proof.dynamics.protocol import ControlOutput
from pptnc_proof.dynamics.solvers import (eta_constants, sigma_hat_constants, solve_eta, solve_eta_implicit,
                                          solve_sigma_hat)
from pptnc_proof.input.params import DEFAULT_ETA_UPDATE, UPDATE_SCHEMES, per_joint

__all__ = ["PPTNCController", "DIAGNOSTICS", "MEMBER_PARAMETERS"]

#: Names of the ``(B, n)`` diagnostics every PPTNC output carries.
DIAGNOSTICS = ("e1", "xi1_bar", "xi1", "xi1_dot", "s2", "xi2_bar", "psi_norm2", "g_tau",
               "kappa_eta", "eta", "sigma_hat", "network_term")
#: Parameters a controller may take per batch member (``members=``): ``(B, n)`` gains, ``(B,)`` scalars.
MEMBER_PARAMETERS = ("k1", "k2", "c1", "c2", "l1", "l2", "a", "lam", "s")
_MEMBER_GAINS = ("k1", "k2", "c1", "c2")


@dataclass(frozen=True)
class _LawCoefficients:
    """Constant factors of (26)–(37) folded once per controller (``s k1``, ``s c1/2``, ``1/l1``, …)."""

    s: float
    s_k1: np.ndarray
    s_c1_half: np.ndarray
    s_k1_half: np.ndarray
    s_c1_3half: np.ndarray
    s_k2: np.ndarray
    s_c2_half: np.ndarray
    inv_l1: float
    inv_l2: float
    inv_2a2: float
    sigma_gain: float
    r1: float
    r2_lam: float
    s0: float
    tau_max: np.ndarray
    inv_tau_max: np.ndarray
    drive_g: bool
    ones: np.ndarray

    @classmethod
    def build(cls, p, s, k1, k2, c1, c2, tau_max, n, l1=None, l2=None, a=None, lam=None):
        """The coefficients of controller parameters ``p`` with loop gain ``s`` and per-joint gains.

        Parameters
        ----------
        p : pptnc_proof.input.params.ControllerParams
        s : float or numpy.ndarray
            ``(B, 1)`` with per-member parameters.
        k1, k2, c1, c2, tau_max : numpy.ndarray
            ``(n,)`` (gains ``(B, n)`` with per-member parameters).
        n : int
        l1, l2, a, lam : float or numpy.ndarray, optional
            ``(B, 1)`` per-member values; default those of ``p``.

        Returns
        -------
        _LawCoefficients
        """
        l1, l2 = (p.l1 if l1 is None else l1), (p.l2 if l2 is None else l2)
        a, lam = (p.a if a is None else a), (p.lam if lam is None else lam)
        return cls(s=s, s_k1=s * k1, s_c1_half=s * 0.5 * c1, s_k1_half=s * 0.5 * k1, s_c1_3half=s * 1.5 * c1,
                   s_k2=s * k2, s_c2_half=s * 0.5 * c2, inv_l1=1.0 / l1, inv_l2=1.0 / l2,
                   inv_2a2=1.0 / (2 * a * a), sigma_gain=lam / (2 * a * a), r1=p.r1,
                   r2_lam=p.r2 / lam, s0=float(p.s0), tau_max=np.asarray(tau_max, dtype=float),
                   inv_tau_max=1.0 / np.asarray(tau_max, dtype=float), drive_g=p.eta_drive == "g",
                   ones=np.ones(n))


class _Core(NamedTuple):
    """The intermediate signals of one evaluation of (25)–(37) (``psi2`` is ``(B, 1)``); immutable."""

    e1: np.ndarray
    root1: np.ndarray
    cube1: np.ndarray
    bar1: np.ndarray
    u1: np.ndarray
    tanh1: np.ndarray
    virtual: np.ndarray
    s2: np.ndarray
    psi2: np.ndarray
    kappa: np.ndarray
    network_term: np.ndarray
    bar2: np.ndarray
    tau: np.ndarray
    drive: np.ndarray
    g_tau: np.ndarray


class PPTNCController:
    """The reconstructed PPTNC law of Sai, Xu & Zhang 2023, eqs. (25)–(37) [recon], (64) when ``s0 > 0``.

    Parameters
    ----------
    controller_params : pptnc_proof.input.params.ControllerParams
        Gains (k1, k2, c1, c2 may be per joint).
    network_params : pptnc_proof.input.params.NetworkParams
        The RBF network.
    tau_max : array_like
        ``(n,)`` torque limits (used only by g (32) and sat (20)).
    n : int
        Number of joints.
    s : float
        The loop-gain factor ``γ/T_c`` (γ of (28)); a resolved scenario
        carries it (:attr:`pptnc_proof.dynamics.plant.ResolvedScenario.s`).
    eta_update : {"held", "implicit", "explicit"}, optional
        The digital scheme of η (34) (module docstring); default
        :data:`pptnc_proof.input.params.DEFAULT_ETA_UPDATE` (``"implicit"``).
    sigma_update : {"held", "implicit", "explicit"}, optional
        The digital scheme of σ̂ (30); default ``eta_update``.
    members : dict, optional
        Per-batch-member parameters (module docstring): any of
        :data:`MEMBER_PARAMETERS`, gains ``(B, n)`` (or ``(B,)``, one value
        for every joint), ``l1, l2, a, lam, s`` ``(B,)``; the others come from
        ``controller_params`` and ``s``. The controller then runs batches of
        exactly B rows, row b with the parameters of row b; its
        :meth:`diagnostics` rebuild only ``e1``, ``sigma_hat`` and ``eta``
        for other row counts.
    """

    name = "pptnc"

    def __init__(self, controller_params, network_params, tau_max, n, s, eta_update=DEFAULT_ETA_UPDATE,
                 sigma_update=None, members=None):
        sigma_update = eta_update if sigma_update is None else sigma_update
        for key, value in (("eta_update", eta_update), ("sigma_update", sigma_update)):
            if value not in UPDATE_SCHEMES:
                from pptnc_proof.errors import InputError

                raise InputError(f"{key}: {value!r} is not one of {', '.join(UPDATE_SCHEMES)}",
                                 code="out-of-range")
        self.eta_update, self.sigma_update = eta_update, sigma_update
        self.params = controller_params
        self.n = int(n)
        self.n_states = 2 * self.n
        self.network = RBFNetwork.from_params(network_params)
        self.tau_max = np.asarray(per_joint(tuple(np.atleast_1d(tau_max)), self.n))
        self.k1, self.k2, self.c1, self.c2 = (np.asarray(per_joint(getattr(controller_params, key), self.n))
                                              for key in ("k1", "k2", "c1", "c2"))
        self.s = float(s)
        self.l1, self.l2, self.a, self.lam = (controller_params.l1, controller_params.l2, controller_params.a,
                                              controller_params.lam)
        self.members = None
        self._rbf = diagonal_coefficients(5 * self.n, self.network.centers, self.network.width)
        self._tau_min = -self.tau_max
        if members is not None:
            self._set_members(members)
        self._build_coefficients()

    def _build_coefficients(self):
        """Fold the constant factors (:class:`_LawCoefficients`) and forget the cached period constants."""
        self.eta_constants = self._sigma_constants = None  # per control period h, see digital_step
        scalars = {} if self.members is None else dict(l1=self.l1, l2=self.l2, a=self.a, lam=self.lam)
        self._coefficients = _LawCoefficients.build(self.params, self.s, self.k1, self.k2, self.c1,
                                                    self.c2, self.tau_max, self.n, **scalars)

    def _set_members(self, members):
        """Validate ``members`` and install them as ``(B, n)`` gains and ``(B, 1)`` scalars."""
        from pptnc_proof.errors import InputError

        unknown = sorted(set(members) - set(MEMBER_PARAMETERS))
        if unknown:
            raise InputError(f"members: unknown parameter(s) {unknown} (valid: {', '.join(MEMBER_PARAMETERS)})",
                             code="unknown-key")
        arrays = {key: np.asarray(value, dtype=float) for key, value in members.items()}
        rows = {value.shape[0] for value in arrays.values() if value.ndim >= 1}
        if len(rows) != 1 or any(value.ndim == 0 for value in arrays.values()):
            raise InputError("members: every per-member parameter needs one row per batch member (same B)",
                             code="length")
        batch = rows.pop()
        for key, value in arrays.items():
            if key in _MEMBER_GAINS:
                shaped = value.reshape(batch, -1)
                if shaped.shape[1] not in (1, self.n):
                    raise InputError(f"members: {key} must be (B, {self.n}) or (B,), got {value.shape}",
                                     code="length")
                setattr(self, key, np.ascontiguousarray(np.broadcast_to(shaped, (batch, self.n))))
            else:
                if value.size != batch:
                    raise InputError(f"members: {key} must be (B,), got {value.shape}", code="length")
                setattr(self, key, value.reshape(batch, 1).copy())
        for key in _MEMBER_GAINS:
            if getattr(self, key).ndim == 1:
                setattr(self, key, np.ascontiguousarray(np.broadcast_to(getattr(self, key), (batch, self.n))))
        for key in ("l1", "l2", "a", "lam", "s"):
            if np.ndim(getattr(self, key)) == 0:
                setattr(self, key, np.full((batch, 1), float(getattr(self, key))))
        self.members = batch

    def select_members(self, rows):
        """Keep only the batch members ``rows`` (the simulator drops a diverged member this way).

        A no-op for a controller without per-member parameters.

        Parameters
        ----------
        rows : numpy.ndarray
            Boolean mask or indices into the current members.
        """
        if self.members is None:
            return
        for key in MEMBER_PARAMETERS:
            setattr(self, key, getattr(self, key)[rows])
        self.members = int(self.k1.shape[0])
        self._build_coefficients()

    def _check_rows(self, rows):
        """Raise unless ``rows`` states can be evaluated (any number without per-member parameters)."""
        if self.members is not None and rows != self.members:
            from pptnc_proof.errors import InputError

            raise InputError(f"this controller has per-member parameters for {self.members} batch members, "
                             f"not {rows} rows", code="length")

    def initial_state(self, batch):
        """``[σ̂(0), η(0)]`` for every joint and trajectory.

        Parameters
        ----------
        batch : int

        Returns
        -------
        numpy.ndarray
            ``(batch, 2n)``.
        """
        self._check_rows(int(batch))
        state = np.empty((int(batch), self.n_states))
        state[:, :self.n] = self.params.sigma_hat0
        state[:, self.n:] = self.params.eta0
        return state

    def _core(self, q, dq, ref, state, same_sample=None):
        """(25)–(37) at one state, the quantities every caller needs (Sai, Xu & Zhang 2023 [recon]).

        ``same_sample``, a :class:`_Core` of the same ``(q, q̇, reference)`` at another controller state,
        supplies the parts that do not depend on ``[σ̂, η]`` (e1, ξ̄1, ξ1 (25)–(27) and ‖Ψ‖²): the
        result is bitwise that of a fresh evaluation.

        The formulas of :func:`xi1_bar`, :func:`xi1`, :func:`s2_error`,
        :func:`kappa_eta`, :func:`xi2_bar`, :func:`tau_law`, :func:`g_smooth`
        with their constant factors folded (:class:`_LawCoefficients`) — equal
        to those functions up to rounding. Returns a :class:`_Core`. The same
        arithmetic serves :meth:`derivative`, :meth:`stage_derivative` and
        :meth:`digital_step`, so all three agree bitwise.
        """
        k, n = self._coefficients, self.n
        sigma_hat, eta = state[:, :n], state[:, n:]
        if same_sample is None:
            e1 = q - ref.q_d  # (25)
            root1 = np.copysign(np.sqrt(np.abs(e1)), e1)  # sig^{1/2}(e1)
            cube1 = e1 * e1 * e1
            bar1 = k.s_k1 * root1 + k.s_c1_half * cube1  # (27)
            u1 = e1 * bar1 * k.inv_l1
            tanh1 = np.tanh(u1)
            virtual = -bar1 * tanh1  # (26)
            psi2 = self._psi_norm2(q, dq, ref)
        else:  # the same (q, q̇, reference): the η-free part is the one already computed, bit for bit
            e1, root1, cube1, bar1, u1, tanh1, virtual = same_sample[:7]
            psi2 = same_sample.psi2
        s2, kappa, network_term, bar2, tau, drive, g_tau = self._eta_part(dq - ref.dq_d - virtual, sigma_hat,
                                                                          psi2, eta)
        return _Core(e1, root1, cube1, bar1, u1, tanh1, virtual, s2, psi2, kappa, network_term, bar2, tau,
                     drive, g_tau)

    def _eta_part(self, A, sigma_hat, psi2, eta):
        """(34)–(37) from ``A = x2 − ẏ_d − ξ1`` on: ``(s2, κ_η, network term, ξ̄2, τ, drive, g(τ))``.

        The part of :meth:`_core` that depends on ``[σ̂, η]``; the implicit η update
        (:meth:`_eta_rate`) evaluates the same arithmetic at trial values of η, so the η it solves for
        and the torque then applied agree bitwise (Sai, Xu & Zhang 2023, eqs. (34)–(37), (64) [recon]).
        """
        k = self._coefficients
        s2 = A - eta  # (35)
        kappa = k.s_k2 * np.copysign(np.sqrt(np.abs(eta)), eta) + k.s_c2_half * (eta * eta * eta)  # (34)
        if k.s0 == 0:
            root2 = np.copysign(np.sqrt(np.abs(s2)), s2)  # (37)
        else:
            root2 = s2 * (s2 * s2 + k.s0 * k.s0) ** -0.25  # (64)
        network_term = sigma_hat * s2 * psi2 * k.inv_2a2
        bar2 = k.s_k2 * root2 + k.s_c2_half * (s2 * s2 * s2) + network_term + 1.5 * s2 + kappa  # (37)
        tau = -bar2 * np.tanh(s2 * bar2 * k.inv_l2)  # (36)
        g_tau = k.tau_max * np.tanh(tau * k.inv_tau_max)  # (32)
        drive = g_tau if k.drive_g else np.minimum(np.maximum(tau, self._tau_min), k.tau_max)  # (34): g or sat (20)
        return s2, kappa, network_term, bar2, tau, drive, g_tau

    def _psi_norm2(self, q, dq, ref):
        """``‖Ψ(Z)‖²`` ``(B, 1)`` of ``Z = [q, q̇, y_d, ẏ_d, ÿ_d]`` from ``ΣZ_k`` and ``‖Z‖²`` (Sect. 2.3 [text]).

        Exact algebra for centres on the diagonal (:func:`pptnc_proof.dynamics.network.diagonal_norm2_from`).
        """
        state = np.concatenate((q, dq), axis=-1)
        desired = np.concatenate((ref.q_d, ref.dq_d, ref.ddq_d), axis=-1)
        z_sum = state.sum(axis=-1) + desired.sum(axis=-1)
        z_norm2 = (state * state).sum(axis=-1) + (desired * desired).sum(axis=-1)
        return diagonal_norm2_from(z_sum, z_norm2, self._rbf)[:, None]

    def _diagnostics(self, q, dq, ref, state, core):
        """The :data:`DIAGNOSTICS` dict of one :meth:`_core` evaluation.

        ``xi1_dot`` is :func:`xi1_derivative` reusing the core's ``sig^{1/2}(e1)``,
        ``e1³`` and ``tanh(e1 ξ̄1/l1)``.
        """
        k, n = self._coefficients, self.n
        e1, bar1, tanh1 = core.e1, core.bar1, core.tanh1
        e1_dbar = k.s_k1_half * core.root1 + k.s_c1_3half * core.cube1  # e1 · dξ̄1/de1 of (27)
        if (e1 != 0).all():
            ratio = tanh1 / e1
        else:
            nonzero = e1 != 0
            ratio = np.where(nonzero, tanh1 / np.where(nonzero, e1, 1.0), bar1 * k.inv_l1)
        decay = np.exp(-2 * np.abs(core.u1))
        sech2 = 4 * decay / ((1 + decay) * (1 + decay))  # sech²(u) without overflow
        slope = -(e1_dbar * ratio + bar1 * (bar1 + e1_dbar) * sech2 * k.inv_l1)  # d(26)/de1
        return {
            "e1": e1, "xi1_bar": bar1, "xi1": core.virtual, "xi1_dot": slope * (dq - ref.dq_d),
            "s2": core.s2, "xi2_bar": core.bar2, "psi_norm2": core.psi2 * k.ones,
            "g_tau": core.g_tau, "kappa_eta": core.kappa, "eta": state[:, n:], "sigma_hat": state[:, :n],
            "network_term": core.network_term,
        }

    def _state_dot(self, state, core, sigma_drive=None, forcing=None):
        """``[σ̂̇, η̇]`` of (30), (34) at one :meth:`_core` evaluation.

        ``sigma_drive = λ/(2a²) s2² ‖Ψ‖²`` and ``forcing = drive − τ`` are
        reused when the caller has them (the same expressions).
        """
        k, n = self._coefficients, self.n
        sigma_hat = state[:, :n]
        if sigma_drive is None:
            sigma_drive = k.sigma_gain * (core.s2 * core.s2 * core.psi2)
        if forcing is None:
            forcing = core.drive - core.tau
        out = np.empty((sigma_hat.shape[0], self.n_states))
        out[:, :n] = sigma_drive - k.s * (k.r1 * sigma_hat + k.r2_lam * (sigma_hat * sigma_hat * sigma_hat))  # (30)
        out[:, n:] = -core.kappa + forcing  # (34)
        return out

    def stage_derivative(self, t, q, dq, ref, state):
        """``(τ, [σ̂̇, η̇])`` without diagnostics: the inner RK4 stages of the continuous form.

        Bitwise the ``tau`` and ``state_dot`` of :meth:`derivative`.

        Parameters
        ----------
        t : float
            Time (unused).
        q, dq : numpy.ndarray
            ``(B, n)`` float arrays (not checked).
        ref : pptnc_proof.input.reference.ReferenceSample
        state : numpy.ndarray
            ``(B, 2n)``.

        Returns
        -------
        tau, state_dot : numpy.ndarray
        """
        core = self._core(q, dq, ref, state)
        return core.tau, self._state_dot(state, core)

    def derivative(self, t, q, dq, ref, state):
        """Torque and controller-state derivative for the continuous form.

        η̇ (34) uses the τ of the same state (no algebraic loop).

        Parameters
        ----------
        t : float
            Time (unused: the law is time-invariant given the reference).
        q, dq : numpy.ndarray
            ``(B, n)``.
        ref : pptnc_proof.input.reference.ReferenceSample
            ``(n,)`` or ``(B, n)`` arrays.
        state : numpy.ndarray
            ``(B, 2n)`` ``[σ̂, η]``.

        Returns
        -------
        ControlOutput
        """
        q, dq = np.atleast_2d(q), np.atleast_2d(dq)
        if self.members is not None:
            self._check_rows(q.shape[0])
        core = self._core(q, dq, ref, state)
        return ControlOutput(tau=core.tau, state_dot=self._state_dot(state, core),
                             diagnostics=self._diagnostics(q, dq, ref, state, core))

    @property
    def scheme(self):
        """The digital scheme's name: ``eta_update``, or ``"eta=…,sigma=…"`` when the two differ."""
        if self.sigma_update == self.eta_update:
            return self.eta_update
        return f"eta={self.eta_update},sigma={self.sigma_update}"

    def digital_step(self, t, q, dq, ref, state, h):
        """One control period: τ to hold (ZOH) and ``[σ̂_{k+1}, η_{k+1}]`` by the controller's scheme.

        Parameters
        ----------
        t : float
            Period start.
        q, dq : numpy.ndarray
            ``(B, n)`` sampled state.
        ref : pptnc_proof.input.reference.ReferenceSample
        state : numpy.ndarray
            ``(B, 2n)`` ``[σ̂_k, η_k]``.
        h : float
            Control period ``T_s``.

        Returns
        -------
        output : ControlOutput
            ``tau`` is held over the period; ``state_dot`` is the explicit
            derivative at the controller state the law was evaluated with,
            and the diagnostics are those of that state (see
            :meth:`digital_sample`).
        new_state : numpy.ndarray
            ``(B, 2n)`` ``[σ̂_{k+1}, η_{k+1}]``.
        """
        if getattr(q, "ndim", 0) != 2 or getattr(dq, "ndim", 0) != 2:
            q, dq = np.atleast_2d(q), np.atleast_2d(dq)
        if self.members is not None:
            self._check_rows(q.shape[0])
        core, used, new_state = self._period(q, dq, ref, state, h)
        return (ControlOutput(tau=core.tau, state_dot=self._state_dot(used, core),
                              diagnostics=self._diagnostics(q, dq, ref, used, core)),
                new_state)

    def digital_update(self, t, q, dq, ref, state, h):
        """:meth:`digital_step` without diagnostics: ``(τ held, [σ̂_{k+1}, η_{k+1}])``, bitwise the same.

        The simulator's hot path; it rebuilds the diagnostics of the whole
        record afterwards with :meth:`diagnostics` (the law is a pure function
        of ``(q, q̇, reference, state)``) from the states of :meth:`digital_sample`.

        Parameters
        ----------
        t : float
            Period start (unused).
        q, dq : numpy.ndarray
            ``(B, n)`` float arrays (not checked).
        ref : pptnc_proof.input.reference.ReferenceSample
        state : numpy.ndarray
            ``(B, 2n)``.
        h : float
            Control period.

        Returns
        -------
        tau, new_state : numpy.ndarray
        """
        core, _, new_state = self._period(q, dq, ref, state, h)
        return core.tau, new_state

    def digital_sample(self, t, q, dq, ref, state, h):
        """:meth:`digital_update` and the controller state the law was evaluated with at the sample.

        For the ``held`` and ``explicit`` η schemes that is ``state``
        (``[σ̂_k, η_k]``); for ``implicit`` it is ``[σ̂_k, η_{k+1}]``, the
        state whose torque is applied. ``diagnostics(q, dq, ref, law_state)``
        reproduces the applied torque bitwise, so a record that stores
        ``law_state`` is self-consistent (s2, η and τ of one row belong together).

        Parameters
        ----------
        t : float
            Period start (unused).
        q, dq : numpy.ndarray
            ``(B, n)``.
        ref : pptnc_proof.input.reference.ReferenceSample
        state : numpy.ndarray
            ``(B, 2n)``.
        h : float
            Control period.

        Returns
        -------
        tau, new_state, law_state : numpy.ndarray
        """
        core, used, new_state = self._period(q, dq, ref, state, h)
        return core.tau, new_state, used

    def diagnostics(self, q, dq, ref, state, keys=None):
        """The :data:`DIAGNOSTICS` of (25)–(37) at any number of states, as :meth:`derivative` reports them.

        Parameters
        ----------
        q, dq : numpy.ndarray
            ``(M, n)`` (e.g. every step of a record, flattened over time and batch).
        ref : pptnc_proof.input.reference.ReferenceSample
            ``(M, n)`` or ``(n,)`` arrays.
        state : numpy.ndarray
            ``(M, 2n)`` ``[σ̂, η]``.
        keys : iterable of str, optional
            The diagnostics wanted; when they are only ``e1``, ``sigma_hat``,
            ``eta`` the law itself is not evaluated (they are ``q − y_d`` (25)
            and the state).

        Returns
        -------
        dict of str to numpy.ndarray
            ``(M, n)`` arrays (at least ``keys``).

        Raises
        ------
        InputError
            With per-member parameters, law diagnostics of ``M`` rows other
            than the B members.
        """
        if keys is not None and set(keys) <= {"e1", "sigma_hat", "eta"}:
            return {"e1": q - ref.q_d, "sigma_hat": state[:, :self.n], "eta": state[:, self.n:]}  # (25)
        if self.members is not None:
            self._check_rows(np.shape(q)[0])
        return self._diagnostics(q, dq, ref, state, self._core(q, dq, ref, state))

    def _constants_for(self, h):
        """The backward-Euler constants of (30), (34) for period ``h`` (cached for the last ``h``)."""
        if self.eta_constants is None or self.eta_constants[0] != h:
            p = self.params
            self.eta_constants = (h,) + eta_constants(h, self.s, self.k2, self.c2)
            self._sigma_constants = sigma_hat_constants(h, self.s, p.r1, p.r2, self.lam)
        return self.eta_constants[1:], self._sigma_constants

    def _eta_rate(self, dq, ref, core, sigma_hat):
        """``x ↦ (η̇(x), size)`` of (34) with the torque (36) at ``η = x`` and the sample's ξ1, σ̂, ‖Ψ‖².

        ``size = |κ_η| + |τ| + |drive|`` is the scale of the rounding error of η̇
        (:func:`~pptnc_proof.dynamics.solvers.solve_eta_implicit`). The arithmetic is
        :meth:`_eta_part`'s, the one :meth:`_core` applies (tested against the symbolic law,
        :mod:`pptnc_proof.theory.law`); Sai, Xu & Zhang 2023, eqs. (34)–(37) [recon].
        """
        A = dq - ref.dq_d - core.virtual  # s2 = A − η (35)
        psi2 = core.psi2

        def rate(x):
            """η̇ of (34) at η = x."""
            _, kappa, _, _, tau, drive, _ = self._eta_part(A, sigma_hat, psi2, x)
            return -kappa + (drive - tau), np.abs(kappa) + np.abs(tau) + np.abs(drive)  # (34)

        return rate

    def _period(self, q, dq, ref, state, h):
        """One control period by the controller's scheme (module docstring): ``(core, law state, new state)``.

        ``core`` is the law at the state it was evaluated with (its ``tau``
        is the torque to hold); Sai, Xu & Zhang 2023, eqs. (30), (34) [recon].
        """
        n, k = self.n, self._coefficients
        eta_c, sigma_c = self._constants_for(h)
        core = self._core(q, dq, ref, state)
        sigma_hat, eta = state[:, :n], state[:, n:]
        new_state = np.empty_like(state)
        used, law_core = state, core
        if self.eta_update == "held":
            forcing = core.drive - core.tau  # (34), held over the period
            new_state[:, n:] = solve_eta(eta + h * forcing, *eta_c)  # (34)
        elif self.eta_update == "explicit":
            new_state[:, n:] = eta + h * self._state_dot(state, core)[:, n:]  # (34), forward Euler
        else:
            A = dq - ref.dq_d - core.virtual  # s2 = A − η (35)
            held = solve_eta(eta + h * (core.drive - core.tau), *eta_c)  # the held update: a first guess
            new_eta, _ = solve_eta_implicit(eta, A, self._eta_rate(dq, ref, core, sigma_hat), h, self.s,
                                            self.k2, self.c2, guess=held, l2=self.l2)  # (34), τ(η_{k+1})
            new_state[:, n:] = new_eta
            used = np.concatenate((sigma_hat, new_eta), axis=1)
            law_core = self._core(q, dq, ref, used, same_sample=core)
        if self.sigma_update == "explicit":
            new_state[:, :n] = sigma_hat + h * self._state_dot(state, core)[:, :n]  # (30), forward Euler
        else:
            s2 = law_core.s2 if self.sigma_update == "implicit" else core.s2
            sigma_drive = k.sigma_gain * (s2 * s2 * core.psi2)  # (30), first term
            new_state[:, :n] = solve_sigma_hat(sigma_hat + h * sigma_drive, *sigma_c)  # (30), backward Euler
        return law_core, used, new_state
