"""Software in the loop: the generated C controller, compiled by the system ``cc``, inside the simulator.

:class:`CController` has the digital half of the controller protocol of
:mod:`pptnc_proof.dynamics.protocol` (``n``, ``n_states``, ``name``,
``initial_state``, ``digital_sample``/``digital_update``/``digital_step``,
``diagnostics``, ``select_members``), so ``simulate(scenario,
controller=CController(scenario))`` runs the generated step function — one
instance of the C state struct per batch member, its runtime monitor
included — in place of the Python implementation. The record's diagnostics
(s2, ξ̄2, …) are the law's, evaluated by the Python controller at the state
the C code applied its torque with; τ, the states and the monitor flags are
the C code's.

The simulator runs :class:`~pptnc_proof.dynamics.controller.PPTNCController`
(exactly that class) in its compiled closed loop and any other controller in
the stepped loop (:mod:`pptnc_proof.dynamics.steppers`), whose arm is
numpy's (the two-link closed form) or Pinocchio's where the compiled loop has
its own compiled copy. :class:`SteppedPython` is the Python controller shown
to the simulator as another type, so that it runs in the same stepped loop as
the C code: the like-for-like comparison of the two controllers.

The shared library is built once per generated source: the cache key is the
SHA-256 of the generated header, source and harness, the compiler's
identification and the flags (:func:`compile_library`). Without a C
compiler the error says so (exit 2).
"""

import ctypes
import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from pptnc_proof.errors import InputError

__all__ = ["CFLAGS", "STRICT_FLAGS", "cache_dir", "compiler", "compile_library", "CController", "harness_source",
           "monitor_structure", "SteppedPython"]

#: Flags of the SIL build (the strict set of the tests, position-independent, shared).
STRICT_FLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic")
CFLAGS = STRICT_FLAGS + ("-fPIC", "-shared")


def compiler():
    """The system C compiler ``cc`` (``$CC`` when set).

    Returns
    -------
    str
        Its path.

    Raises
    ------
    InputError
        No compiler on ``PATH`` (exit 2).
    """
    name = os.environ.get("CC", "cc")
    found = shutil.which(name)
    if found is None:
        raise InputError(f"no C compiler: `{name}` is not on PATH (install a C99 compiler, e.g. gcc or clang, "
                         "or set CC)", code="no-compiler")
    return found


def cache_dir():
    """Where compiled libraries are kept: ``$PPTNC_CODEGEN_CACHE``, else ``~/.cache/pptnc-proof/codegen``.

    Returns
    -------
    pathlib.Path
    """
    env = os.environ.get("PPTNC_CODEGEN_CACHE")
    base = Path(env) if env else Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "pptnc-proof"
    return base / "codegen" if not env else base


def harness_source(generated):
    """The SIL harness (``templates/codegen/sil.c.j2``) of a generated controller.

    Parameters
    ----------
    generated : pptnc_proof.analysis.codegen.generate.GeneratedController

    Returns
    -------
    str
    """
    import jinja2

    from pptnc_proof import __version__
    from pptnc_proof.paths import TEMPLATE_DIR

    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR / "codegen")), trim_blocks=True,
                             lstrip_blocks=True, keep_trailing_newline=True, undefined=jinja2.StrictUndefined)
    return env.get_template("sil.c.j2").render(stem=generated.stem, prefix=generated.prefix,
                                               macro=generated.prefix.upper(), version=__version__)


def _compiler_identity(cc):
    """``cc --version``'s first line (part of the cache key)."""
    try:
        done = subprocess.run([cc, "--version"], capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError) as error:
        raise InputError(f"the C compiler {cc} cannot be run ({error})", code="no-compiler") from None
    return (done.stdout.splitlines() or [""])[0]


def compile_library(generated, directory=None):
    """Compile the generated controller and its harness into a shared library, reusing a cached build.

    Parameters
    ----------
    generated : pptnc_proof.analysis.codegen.generate.GeneratedController
    directory : pathlib.Path, optional
        Cache directory (default :func:`cache_dir`).

    Returns
    -------
    pathlib.Path
        The library (``<key>.so``).

    Raises
    ------
    InputError
        No compiler, or the compiler rejects the source (its first error line is quoted).
    """
    from pptnc_proof.output import atomic_write_bytes

    cc = compiler()
    harness = harness_source(generated)
    key_text = "\0".join([generated.header, generated.source, harness, _compiler_identity(cc), " ".join(CFLAGS)])
    key = hashlib.sha256(key_text.encode("utf-8")).hexdigest()[:32]
    directory = Path(directory) if directory is not None else cache_dir()
    target = directory / f"pptnc-{key}.so"
    if target.exists():
        return target
    directory.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for name, text in generated.files.items():
            (tmp / name).write_text(text)
        (tmp / "sil.c").write_text(harness)
        out = tmp / "lib.so"
        command = [cc, *CFLAGS, "-o", str(out), str(tmp / f"{generated.stem}.c"), str(tmp / "sil.c"), "-lm"]
        done = subprocess.run(command, capture_output=True, text=True, cwd=tmp)
        if done.returncode != 0:
            first = next((line for line in done.stderr.splitlines() if "error" in line), done.stderr.strip())
            raise InputError(f"the C compiler rejected the generated controller: {first}", code="compile-failed")
        atomic_write_bytes(target, out.read_bytes())
    return target


def monitor_structure(n, flags):
    """ctypes mirrors of the generated ``<prefix>_monitor`` and ``<prefix>_state`` structs.

    Parameters
    ----------
    n : int
        Joints.
    flags : int
        Number of monitor flags.

    Returns
    -------
    tuple of type
        ``(Monitor, State)``.
    """

    class Monitor(ctypes.Structure):
        _fields_ = [("step", ctypes.c_long), ("raised", ctypes.c_uint), ("latched", ctypes.c_uint),
                    ("first_step", ctypes.c_long * flags), ("saturated_run", ctypes.c_long * n),
                    ("saturated_longest", ctypes.c_long * n), ("e1_loop_gain", ctypes.c_double * n),
                    ("s2_loop_gain", ctypes.c_double * n), ("solver_capped", ctypes.c_int)]

    class State(ctypes.Structure):
        _fields_ = [("sigma_hat", ctypes.c_double * n), ("eta", ctypes.c_double * n),
                    ("eta_applied", ctypes.c_double * n), ("monitor", Monitor)]

    return Monitor, State


_DOUBLE_P = ctypes.POINTER(ctypes.c_double)


def _pointer(array):
    """A ``double *`` to a C-contiguous float64 array."""
    return array.ctypes.data_as(_DOUBLE_P)


def _rows(x, n):
    """``x`` as a C-contiguous ``(B, n)`` float64 array."""
    return np.ascontiguousarray(np.asarray(x, dtype=float).reshape(-1, n))


class CController:
    """The scenario's generated C controller as a controller of the simulator (module docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        ``[simulation] mode = "digital"``; its ``dt`` and schemes are generated.
    tol : float, optional
        The monitor's settling band (default the checker's).
    cache : pathlib.Path, optional
        Directory of compiled libraries (default :func:`cache_dir`).

    Attributes
    ----------
    generated : pptnc_proof.analysis.codegen.generate.GeneratedController
    library : pathlib.Path
    """

    name = "pptnc-c"

    def __init__(self, scenario, tol=None, cache=None):
        from pptnc_proof.analysis.codegen.generate import FLAGS, generate
        from pptnc_proof.dynamics.controller import PPTNCController

        self.generated = generate(scenario, tol=tol)
        self.library = compile_library(self.generated, cache)
        self._lib = ctypes.CDLL(str(self.library))
        self.n = self.generated.n
        self.n_states = 2 * self.n
        self.h = self.generated.details["h"]
        self.eta_update = self.generated.details["eta_update"]
        self.sigma_update = self.generated.details["sigma_update"]
        self.flag_names = tuple(name for name, _ in FLAGS)
        _, self._State = monitor_structure(self.n, len(FLAGS))
        prefix = self.generated.prefix
        size = getattr(self._lib, f"{prefix}_sil_state_size")
        size.restype = ctypes.c_long
        if size() != ctypes.sizeof(self._State):
            raise InputError(f"the compiled controller's state struct has {size()} bytes, the wrapper expects "
                             f"{ctypes.sizeof(self._State)}", code="compile-failed")
        self._reset = getattr(self._lib, f"{prefix}_sil_reset")
        self._step = getattr(self._lib, f"{prefix}_sil_step")
        self._update = getattr(self._lib, f"{prefix}_sil_update")
        self._reset.restype = self._step.restype = self._update.restype = None
        from pptnc_proof.dynamics.plant import resolve

        plant = resolve(scenario)
        self.python = PPTNCController(scenario.controller, scenario.network, plant.tau_max, self.n, s=plant.s,
                                      eta_update=self.eta_update, sigma_update=self.sigma_update)
        self._states = None
        self._last = None  # (t, the states before the call at t): a step redone at the same t starts again
        self.flags = None
        self.flag_log = {}

    @property
    def scheme(self):
        """The digital scheme's name (as :attr:`PPTNCController.scheme`)."""
        return self.python.scheme

    # ------------------------------------------------------------ the protocol

    def initial_state(self, batch):
        """``[σ̂(0), η(0)]`` per member, from the C ``init``; the monitors start afresh.

        Parameters
        ----------
        batch : int

        Returns
        -------
        numpy.ndarray
            ``(batch, 2n)``.
        """
        batch = int(batch)
        self._states = (self._State * batch)()
        self._reset(self._states, ctypes.c_long(batch))
        self._last = None
        self.flags = np.zeros(batch, dtype=np.uint32)
        self.flag_log = {}
        out = np.empty((batch, self.n_states))
        for b, st in enumerate(self._states):
            out[b, :self.n], out[b, self.n:] = st.sigma_hat[:], st.eta[:]
        return out

    def _check_period(self, h):
        """Refuse a control period other than the generated one."""
        if abs(float(h) - self.h) > 1e-15 * max(1.0, self.h):
            raise InputError(f"the generated controller runs at dt = {self.h:g} s, not {float(h):g} s "
                             "(regenerate for another period)", code="out-of-range")

    def digital_sample(self, t, q, dq, ref, state, h):
        """One period of every member through the C ``step`` (monitor included).

        Parameters
        ----------
        t : float
            Period start (a second call at the same ``t`` redoes the step from the same monitor state).
        q, dq : numpy.ndarray
            ``(B, n)``.
        ref : pptnc_proof.input.reference.ReferenceSample
            ``(n,)`` or ``(B, n)`` arrays.
        state : numpy.ndarray
            ``(B, 2n)``.
        h : float
            Control period (must be the generated one).

        Returns
        -------
        tau, new_state, law_state : numpy.ndarray
        """
        self._check_period(h)
        q, dq = _rows(q, self.n), _rows(dq, self.n)
        batch = q.shape[0]
        if self._states is None or len(self._states) != batch:
            self.initial_state(batch)
        if self._last is not None and self._last[0] == t:
            ctypes.memmove(self._states, self._last[1], ctypes.sizeof(self._states))
        else:
            self._last = (t, ctypes.create_string_buffer(bytes(self._states), ctypes.sizeof(self._states)))
        refs, stride = self._reference(ref, batch)
        state = np.ascontiguousarray(state, dtype=float)
        tau, new_state, law_state = np.empty((batch, self.n)), np.empty_like(state), np.empty_like(state)
        flags = np.zeros(batch, dtype=np.uint32)
        self._step(ctypes.c_long(batch), self._states, _pointer(state), _pointer(q), _pointer(dq),
                   *(_pointer(r) for r in refs), ctypes.c_long(stride), _pointer(tau), _pointer(new_state),
                   _pointer(law_state), flags.ctypes.data_as(ctypes.POINTER(ctypes.c_uint)))
        self.flags = flags
        self.flag_log[float(t)] = flags  # a step redone at the same t replaces its entry
        return tau, new_state, law_state

    def _reference(self, ref, rows):
        """The reference as three contiguous arrays and their row stride (0: one row for all)."""
        arrays = [np.asarray(x, dtype=float) for x in (ref.q_d, ref.dq_d, ref.ddq_d)]
        if all(a.ndim == 1 for a in arrays):
            return [np.ascontiguousarray(a) for a in arrays], 0
        return [np.ascontiguousarray(np.broadcast_to(a, (rows, self.n))) for a in arrays], self.n

    def digital_update(self, t, q, dq, ref, state, h):
        """:meth:`digital_sample` without the law state: ``(τ held, [σ̂_{k+1}, η_{k+1}])``.

        Parameters
        ----------
        t, q, dq, ref, state, h
            As :meth:`digital_sample`.

        Returns
        -------
        tau, new_state : numpy.ndarray
        """
        tau, new_state, _ = self.digital_sample(t, q, dq, ref, state, h)
        return tau, new_state

    def digital_step(self, t, q, dq, ref, state, h):
        """:meth:`digital_sample` with the law's diagnostics at the applied state (protocol form).

        Parameters
        ----------
        t, q, dq, ref, state, h
            As :meth:`digital_sample`.

        Returns
        -------
        output : pptnc_proof.dynamics.protocol.ControlOutput
        new_state : numpy.ndarray
        """
        from pptnc_proof.dynamics.protocol import ControlOutput

        tau, new_state, law_state = self.digital_sample(t, q, dq, ref, state, h)
        q, dq = _rows(q, self.n), _rows(dq, self.n)
        diagnostics = self.python.diagnostics(q, dq, ref, law_state)
        return ControlOutput(tau=tau, state_dot=np.zeros_like(state), diagnostics=diagnostics), new_state

    def update(self, q, dq, ref, state):
        """The C ``update`` (no monitor) on any number of rows: ``(τ, new state, law state)``.

        Parameters
        ----------
        q, dq : numpy.ndarray
            ``(M, n)``.
        ref : pptnc_proof.input.reference.ReferenceSample
        state : numpy.ndarray
            ``(M, 2n)``.

        Returns
        -------
        tau, new_state, law_state : numpy.ndarray
        """
        q, dq = _rows(q, self.n), _rows(dq, self.n)
        rows = q.shape[0]
        refs, stride = self._reference(ref, rows)
        state = np.ascontiguousarray(np.asarray(state, dtype=float).reshape(rows, self.n_states))
        tau, new_state, law_state = np.empty((rows, self.n)), np.empty_like(state), np.empty_like(state)
        self._update(ctypes.c_long(rows), _pointer(state), _pointer(q), _pointer(dq), *(_pointer(r) for r in refs),
                     ctypes.c_long(stride), _pointer(tau), _pointer(new_state), _pointer(law_state))
        return tau, new_state, law_state

    def stage_derivative(self, t, q, dq, ref, state):
        """Not available: the generated controller is the digital implementation only.

        Parameters
        ----------
        t, q, dq, ref, state
            As the protocol's.

        Raises
        ------
        InputError
            Always.
        """
        raise InputError("the generated C controller is the digital implementation: [simulation] mode must be "
                         "\"digital\"", code="out-of-range")

    derivative = stage_derivative

    def diagnostics(self, q, dq, ref, state, keys=None):
        """The law's diagnostics at the given states (the Python evaluation of the same law).

        Parameters
        ----------
        q, dq, ref, state, keys
            As :meth:`pptnc_proof.dynamics.controller.PPTNCController.diagnostics`.

        Returns
        -------
        dict of str to numpy.ndarray
        """
        return self.python.diagnostics(q, dq, ref, state, keys=keys)

    def select_members(self, rows):
        """Keep only the batch members ``rows`` (the simulator drops a diverged member): their C states.

        Parameters
        ----------
        rows : numpy.ndarray
            Boolean mask or indices.
        """
        if self._states is None:
            return
        keep = np.arange(len(self._states))[rows]
        old = self._states
        self._states = (self._State * len(keep))()
        for j, b in enumerate(keep):
            ctypes.memmove(ctypes.byref(self._states[j]), ctypes.byref(old[b]), ctypes.sizeof(self._State))
        if self._last is not None:
            size = ctypes.sizeof(self._State)
            before = bytes(self._last[1])
            kept = b"".join(before[b * size:(b + 1) * size] for b in keep)
            self._last = (self._last[0], ctypes.create_string_buffer(kept, len(kept)))
        self.flags = self.flags[keep] if self.flags is not None else None

    # ------------------------------------------------------------ the monitor

    def monitor(self):
        """The monitor of every member: flags raised so far and when, saturation runs, the loop gains.

        Returns
        -------
        list of dict
            Per member: ``latched`` (flag names), ``first_time`` (flag name → time of the sample, s),
            ``steps``, ``saturated_longest`` (samples, per joint), ``e1_loop_gain``, ``s2_loop_gain``.
        """
        out = []
        for st in self._states or ():
            mon = st.monitor
            latched = [name for k, name in enumerate(self.flag_names) if mon.latched & (1 << k)]
            out.append({"latched": latched,
                        "first_time": {name: mon.first_step[k] * self.h for k, name in enumerate(self.flag_names)
                                       if mon.first_step[k] >= 0},
                        "steps": int(mon.step), "saturated_longest": list(mon.saturated_longest),
                        "e1_loop_gain": list(mon.e1_loop_gain), "s2_loop_gain": list(mon.s2_loop_gain)})
        return out


class SteppedPython:
    """The scenario's :class:`~pptnc_proof.dynamics.controller.PPTNCController` run in the stepped loop.

    Every attribute is the wrapped controller's; only the type differs, so
    :func:`~pptnc_proof.dynamics.simulate.simulate` takes the stepped loop
    with the same arm evaluation as for :class:`CController` (module
    docstring).

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario

    Attributes
    ----------
    inner : pptnc_proof.dynamics.controller.PPTNCController
    """

    def __init__(self, scenario):
        from pptnc_proof.dynamics.controller import PPTNCController
        from pptnc_proof.dynamics.plant import resolve

        plant = resolve(scenario)
        sim = scenario.simulation
        self.inner = PPTNCController(scenario.controller, scenario.network, plant.tau_max, plant.arm.n, s=plant.s,
                                     eta_update=sim.eta_update, sigma_update=sim.sigma_update)

    def __getattr__(self, name):
        return getattr(self.inner, name)
