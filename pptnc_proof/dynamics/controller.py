"""The PPTNC controller: its state, its stepping in both simulation modes, its diagnostics.

Sai, Xu & Zhang 2023, eqs. (25)–(37) [recon] and (64) when ``s0 > 0``. The
arithmetic is the compiled kernel's (:mod:`pptnc_proof.dynamics.kernel`), whose
law functions are printed from the sympy expressions of
:mod:`pptnc_proof.theory.law` (:mod:`pptnc_proof.dynamics.lawgen`): this class
holds the parameters, the state layout and the protocol the simulator and the
comparators share, and evaluates nothing of the law itself.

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
bracketed and solved to rounding, :func:`~pptnc_proof.dynamics.kernel.eta_implicit`);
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
same, evaluated with row b's parameters.
"""

import numpy as np

from pptnc_proof.dynamics.network import RBFNetwork, diagonal_coefficients
from pptnc_proof.dynamics.protocol import ControlOutput
from pptnc_proof.errors import InputError
from pptnc_proof.input.params import DEFAULT_ETA_UPDATE, UPDATE_SCHEMES, per_joint

__all__ = ["PPTNCController", "DIAGNOSTICS", "MEMBER_PARAMETERS"]

#: Names of the ``(B, n)`` diagnostics every PPTNC output carries.
DIAGNOSTICS = ("e1", "xi1_bar", "xi1", "xi1_dot", "s2", "xi2_bar", "psi_norm2", "g_tau",
               "kappa_eta", "eta", "sigma_hat", "network_term")
#: Parameters a controller may take per batch member (``members=``): ``(B, n)`` gains, ``(B,)`` scalars.
MEMBER_PARAMETERS = ("k1", "k2", "c1", "c2", "l1", "l2", "a", "lam", "s")
_MEMBER_GAINS = ("k1", "k2", "c1", "c2")


def _kernel():
    """The compiled kernel (imported on first use: numba is heavy)."""
    from pptnc_proof.dynamics import kernel

    return kernel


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
        alpha, beta, gamma = diagonal_coefficients(5 * self.n, self.network.centers, self.network.width)
        self.rbf = (float(alpha), np.ascontiguousarray(beta, dtype=float), np.ascontiguousarray(gamma, dtype=float))
        #: The law variant of the kernel: 0 g, 1 sat, 2 g with (64), 3 sat with (64).
        self.variant = (0 if controller_params.eta_drive == "g" else 1) + (2 if float(controller_params.s0) > 0 else 0)
        # the kernel's scheme codes are the positions in UPDATE_SCHEMES (pptnc_proof.dynamics.kernel.SCHEMES)
        self._codes = (UPDATE_SCHEMES.index(eta_update), UPDATE_SCHEMES.index(sigma_update))
        if members is not None:
            self._set_members(members)
        self._build_parameters()

    def _build_parameters(self):
        """The kernel's parameter array ``P`` ``(rows, n, 13)``: one row, or one per member."""
        rows = 1 if self.members is None else self.members
        p = self.params
        columns = {"s": self.s, "k1": self.k1, "k2": self.k2, "c1": self.c1, "c2": self.c2, "l1": self.l1,
                   "l2": self.l2, "a": self.a, "lam": self.lam, "r1": p.r1, "r2": p.r2, "tau_max": self.tau_max,
                   "s0": float(p.s0)}
        names = ("s", "k1", "k2", "c1", "c2", "l1", "l2", "a", "lam", "r1", "r2", "tau_max", "s0")
        P = np.empty((rows, self.n, len(names)))
        for column, name in enumerate(names):
            P[:, :, column] = np.broadcast_to(np.asarray(columns[name], dtype=float), (rows, self.n))
        self.P = P

    def _set_members(self, members):
        """Validate ``members`` and install them as ``(B, n)`` gains and ``(B, 1)`` scalars."""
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
        self._build_parameters()

    def _check_rows(self, rows):
        """Raise unless ``rows`` states can be evaluated (any number without per-member parameters)."""
        if self.members is not None and rows != self.members:
            raise InputError(f"this controller has per-member parameters for {self.members} batch members, "
                             f"not {rows} rows", code="length")

    def parameters_for(self, rows):
        """The kernel's parameter array for ``rows`` batch members ``(rows, n, 13)`` (or ``(1, n, 13)``, shared).

        Parameters
        ----------
        rows : int

        Returns
        -------
        numpy.ndarray
        """
        self._check_rows(int(rows))
        return self.P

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

    @staticmethod
    def _grid(ref, rows, n):
        """``(q_d, ẏ_d, ÿ_d)`` as ``(rows, n)`` arrays."""
        return tuple(np.broadcast_to(np.asarray(x, dtype=float), (rows, n)) for x in (ref.q_d, ref.dq_d, ref.ddq_d))

    def _law(self, q, dq, ref, state):
        """The kernel's law signals at the rows of ``q`` (:func:`pptnc_proof.dynamics.kernel.law_rows`)."""
        q, dq = np.atleast_2d(q), np.atleast_2d(dq)
        rows = q.shape[0]
        return _kernel().law_rows(self.variant, q, dq, self._grid(ref, rows, self.n), state,
                                  self.parameters_for(rows), self.rbf)

    @staticmethod
    def _diagnostics_of(law, state, n):
        """The :data:`DIAGNOSTICS` dict of one :meth:`_law` evaluation."""
        out = {key: law[key] for key in DIAGNOSTICS if key in law}
        out["eta"], out["sigma_hat"] = state[:, n:], state[:, :n]
        return out

    def stage_derivative(self, t, q, dq, ref, state):
        """``(τ, [σ̂̇, η̇])`` without diagnostics: the continuous form's RK4 stages.

        Parameters
        ----------
        t : float
            Time (unused).
        q, dq : numpy.ndarray
            ``(B, n)``.
        ref : pptnc_proof.input.reference.ReferenceSample
        state : numpy.ndarray
            ``(B, 2n)``.

        Returns
        -------
        tau, state_dot : numpy.ndarray
        """
        law = self._law(q, dq, ref, state)
        return law["tau"], np.concatenate((law["sigma_hat_dot"], law["eta_dot"]), axis=1)

    def derivative(self, t, q, dq, ref, state):
        """Torque and controller-state derivative for the continuous form (η̇ (34) with the τ of the same state).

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
        law = self._law(q, dq, ref, state)
        return ControlOutput(tau=law["tau"], state_dot=np.concatenate((law["sigma_hat_dot"], law["eta_dot"]), axis=1),
                             diagnostics=self._diagnostics_of(law, state, self.n))

    @property
    def scheme(self):
        """The digital scheme's name: ``eta_update``, or ``"eta=…,sigma=…"`` when the two differ."""
        if self.sigma_update == self.eta_update:
            return self.eta_update
        return f"eta={self.eta_update},sigma={self.sigma_update}"

    @property
    def scheme_codes(self):
        """``(η scheme, σ̂ scheme)`` as the kernel's codes (:data:`pptnc_proof.dynamics.kernel.SCHEMES`)."""
        return self._codes

    def digital_sample(self, t, q, dq, ref, state, h):
        """One control period: ``(τ held, [σ̂_{k+1}, η_{k+1}], law state)`` by the controller's scheme.

        The law state is the controller state the law was evaluated with:
        ``[σ̂_k, η_k]`` for the held and explicit η schemes, ``[σ̂_k, η_{k+1}]``
        for implicit (the state whose torque is applied), so
        ``diagnostics(q, dq, ref, law_state)`` reproduces the applied torque.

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
        q, dq = np.atleast_2d(q), np.atleast_2d(dq)
        rows = q.shape[0]
        return _kernel().digital_rows(self.variant, *self._codes, q, dq, self._grid(ref, rows, self.n), state,
                                      self.parameters_for(rows), self.rbf, h)

    def digital_update(self, t, q, dq, ref, state, h):
        """:meth:`digital_sample` without the law state: ``(τ held, [σ̂_{k+1}, η_{k+1}])``.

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
        tau, new_state : numpy.ndarray
        """
        tau, new_state, _ = self.digital_sample(t, q, dq, ref, state, h)
        return tau, new_state

    def digital_step(self, t, q, dq, ref, state, h):
        """One control period with diagnostics: ``(ControlOutput, [σ̂_{k+1}, η_{k+1}])``.

        ``tau`` is held over the period; ``state_dot`` is the explicit
        derivative at the law state (:meth:`digital_sample`), and the
        diagnostics are those of that state.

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
        new_state : numpy.ndarray
        """
        tau, new_state, used = self.digital_sample(t, q, dq, ref, state, h)
        law = self._law(q, dq, ref, used)
        return (ControlOutput(tau=tau, state_dot=np.concatenate((law["sigma_hat_dot"], law["eta_dot"]), axis=1),
                              diagnostics=self._diagnostics_of(law, used, self.n)), new_state)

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
        return self._diagnostics_of(self._law(q, dq, ref, state), state, self.n)
