"""``pptnc codegen``: the scenario's digital PPTNC controller as one C99 header and one source file.

Sai, Xu & Zhang 2023, eq. (20) [text] and eqs. (25)–(37), (64) [recon], in the digital form
the toolkit simulates and checks (control period ``[simulation] dt``, the η
and σ̂ schemes of :mod:`pptnc_proof.dynamics.controller`). The law's
formulas are printed from :mod:`pptnc_proof.theory.law` by
:mod:`pptnc_proof.analysis.codegen.printer`; the templates
(``templates/codegen/*.j2``) hold the algorithmic part: the network sum, the
bracketed scalar solves with fixed iteration caps, the period's sequence of
updates and the runtime monitor, step for step the compiled kernel's
(:mod:`pptnc_proof.dynamics.kernel`, which the simulator runs).

The parameters are fixed at generation (``static const`` arrays), so the
code has no dynamic memory and includes only ``<math.h>``. The header names
the scheme, the toolkit version and the scenario file's SHA-256, and states
the measured accuracy and cost (``data/codegen_accuracy.json``, written by
``benchmarks/bench_codegen.py``).

The runtime monitor's thresholds are the checker's: the sampled-loop gain
limit and the law's numerical range of the practical level
(:data:`~pptnc_proof.analysis.checker.practical.LOOP_GAIN_LIMIT`,
:data:`~pptnc_proof.analysis.checker.practical.LAW_RANGE`), the input-gain
bound ``b̄ = max_q (M⁻¹)_ii`` over the same sampled poses
(:data:`~pptnc_proof.analysis.checker.practical.DEFAULT_SAMPLES`, seed 0), and
the settling band ``tol`` with T_c of the empirical level (see :data:`FLAGS`).
"""

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from pptnc_proof.errors import InputError

__all__ = ["HELD_CAP", "HELD_STOP", "SIGMA_CAP", "SIGMA_STOP", "FLAGS", "GeneratedController", "generate", "write", "ACCURACY_FILE", "accuracy_lines", "c_number"]

#: Monitor flags: ``(name, meaning)``; bit k of the returned mask is the k-th entry.
FLAGS = (
    ("NONFINITE", "a sample, reference, torque or state value is NaN or infinite"),
    ("RANGE", "a torque, state or s2 beyond the law's float64 range LAW_RANGE of the practical level"),
    ("E1_LOOP_GAIN", "the sampled e1 loop's gain h u1(|e1|)/|e1| above the practical level's limit at |e1| > tol"),
    ("S2_LOOP_GAIN", "the sampled s2 loop's gain h b u2(|s2|)/|s2| above the limit with a ripple h |s2| > tol"),
    ("SATURATED_AFTER_TC", "a commanded torque at or beyond tau_max at a sample at or after T_c"),
    ("SATURATION_LONG", "a joint's torque saturated for more consecutive samples than T_c spans"),
    ("ETA_WINDUP", "|eta| above u1(tol), the value that holds e1 outside the settling band"),
    ("BAND_AFTER_TC", "|e1| outside the settling band at a sample at or after T_c"),
    ("SOLVER_CAP", "an iterative solve stopped at its iteration cap"),
)

#: Measured accuracy and cost of the generated step (package data, written by benchmarks/bench_codegen.py).
ACCURACY_FILE = "codegen_accuracy.json"

#: Literals inside functions of :mod:`pptnc_proof.dynamics.kernel` that the C solvers repeat (the kernel
#: states them in its code, not as module constants; tests compare the C solves with the kernel's):
#: ``kernel.eta_held`` — at most 100 Newton steps, stop when a step changes u by at most 4 eps u;
HELD_CAP, HELD_STOP = 100, 4.0
#: ``kernel.sigma_backward`` — at most 50 Newton polish steps, stop at a step of at most 4 eps |x|.
SIGMA_CAP, SIGMA_STOP = 50, 4.0


@dataclass(frozen=True)
class GeneratedController:
    """The generated files of one scenario and what they were generated from.

    Attributes
    ----------
    stem : str
        File stem (``<stem>.h``, ``<stem>.c``), a C identifier.
    prefix : str
        Prefix of the C functions and types.
    header, source : str
        The two files' text.
    n : int
        Joints.
    scheme : str
        ``eta_update`` (or ``eta=…,sigma=…``).
    details : dict
        The numbers fixed at generation (for tests and the SIL wrapper).
    """

    stem: str
    prefix: str
    header: str
    source: str
    n: int
    scheme: str
    details: dict = field(default_factory=dict)

    @property
    def files(self):
        """``{file name: text}`` of the two files.

        Returns
        -------
        dict of str to str
        """
        return {f"{self.stem}.h": self.header, f"{self.stem}.c": self.source}


def c_number(value):
    """A float as a C99 ``double`` literal that reads back exactly (``repr``, with a decimal point).

    Parameters
    ----------
    value : float

    Returns
    -------
    str

    Raises
    ------
    InputError
        The value is not finite (nothing a controller could be generated with).
    """
    value = float(value)
    if not math.isfinite(value):
        raise InputError(f"cannot generate C for a non-finite parameter value {value!r}", code="out-of-range")
    text = repr(value)
    if not re.search(r"[.eE]", text):
        text += ".0"
    return text


def _numbers(values):
    """Comma-separated C literals."""
    return ", ".join(c_number(v) for v in values)


def accuracy_lines(path=None):
    """The header's lines on measured accuracy and cost (from :data:`ACCURACY_FILE`).

    Parameters
    ----------
    path : pathlib.Path, optional
        Default the package data file.

    Returns
    -------
    list of str
    """
    from pptnc_proof.paths import DATA_DIR

    path = Path(path) if path is not None else DATA_DIR / ACCURACY_FILE
    if not path.exists():
        return ["Accuracy and cost: not measured for this toolkit version (benchmarks/bench_codegen.py)."]
    data = json.loads(path.read_text())
    lines = [f"Measured by benchmarks/bench_codegen.py (pptnc-proof {data['version']}, {data['date']}, "
             f"{data['machine']}, cc -O2):"]
    for row in data["rows"]:
        lines.append(f"  {row['scenario']} ({row['n']} joints, scheme {row['scheme']}), the step's torque against the "
                     f"sympy law in 50-digit mpmath over {row['states']} random states ({row['states'] * row['n']} "
                     "joint torques, both signs of every branch):")
        lines.append(f"    largest error {row['max_ulp']:.3g} ulp, median {row['median_ulp']:.2g}, 99.9 % below "
                     f"{row.get('p999_ulp', float('nan')):.3g}; saturated torques at most "
                     f"{row.get('max_ulp_saturated', float('nan')):.3g} ulp;")
        lines.append("    the large errors sit where s2 cancels, within "
                     f"{row.get('max_conditioned', float('nan')):.2g} x the error the rounding of the inputs "
                     "themselves causes there;")
        lines.append(f"    {row['step_us']:.3g} us of CPU per {row['n']}-joint control step ({row['per_step_note']}).")
    return lines


def _scenario_numbers(scenario, tol):
    """Everything the templates need from a validated scenario (resolved arm, s, gains, monitor thresholds)."""
    from pptnc_proof.analysis.checker.practical import DEFAULT_SAMPLES, LAW_RANGE, LOOP_GAIN_LIMIT
    from pptnc_proof.dynamics.arms.analysis import inverse_inertia_diagonal_bounds
    from pptnc_proof.dynamics.network import RBFNetwork, diagonal_coefficients
    from pptnc_proof.dynamics.plant import resolve
    from pptnc_proof.input.params import per_joint

    sim, c = scenario.simulation, scenario.controller
    if sim.mode != "digital":
        raise InputError(f"[simulation] mode = {sim.mode!r}: the generated controller is the digital "
                         "implementation; set mode = \"digital\" (and dt, eta_update) in the file",
                         code="out-of-range")
    plant = resolve(scenario)
    n = plant.arm.n
    gains = {key: [float(v) for v in per_joint(getattr(c, key), n)] for key in ("k1", "k2", "c1", "c2")}
    gains["tau_max"] = [float(v) for v in plant.tau_max]
    scalars = {"s": float(plant.s), "l1": c.l1, "l2": c.l2, "a": c.a, "lam": c.lam, "r1": c.r1, "r2": c.r2,
               "s0": float(c.s0)}
    network = RBFNetwork.from_params(scenario.network)
    alpha, beta, gamma = diagonal_coefficients(5 * n, network.centers, network.width)
    b_bar = [float(b) for b in inverse_inertia_diagonal_bounds(plant.arm, DEFAULT_SAMPLES, 0)[1]]
    return dict(plant=plant, n=n, gains=gains, scalars=scalars, nodes=network.nodes, alpha=float(alpha),
                beta=[float(b) for b in beta], gamma=[float(g) for g in gamma], b_bar=b_bar,
                loop_gain_limit=LOOP_GAIN_LIMIT, law_range=LAW_RANGE, tol=float(tol))


def _solver_numbers(numbers, h, eta_drive, nonsingular):
    """Per-joint constants of the exact solves, formed as the compiled kernel forms them, and the wind-up limit.

    ``lin = h c_½``, ``six = h c3`` of κ_η (34) and ``cubic = h c3``,
    ``linear = 1 + h c1`` of the leakage of (30), with the coefficients of the
    printed law (:func:`pptnc_proof.dynamics.law_generated.kappa_coefficients`,
    :func:`~pptnc_proof.dynamics.law_generated.sigma_leak`) in the kernel's
    float64 arithmetic (``kernel.law_period``, ``kernel.eta_implicit``);
    :func:`~pptnc_proof.analysis.codegen.printer.solve_constants` checks that
    the sympy law has the form these solves assume.
    """
    import sympy as sp

    from pptnc_proof.analysis.codegen.printer import solve_constants
    from pptnc_proof.dynamics.law_generated import kappa_coefficients, sigma_leak
    from pptnc_proof.theory.law import law

    L = law(eta_drive, nonsingular)
    S = L.symbols
    scalars, gains = numbers["scalars"], numbers["gains"]
    solve_constants(dict(scalars, **{key: gains[key][0] for key in gains}), h, eta_drive, nonsingular)  # form
    out = {"lin": [], "six": [], "eta_limit": []}
    for i in range(numbers["n"]):
        c_half, c3 = kappa_coefficients(scalars["s"], gains["k2"][i], gains["c2"][i])  # (34)
        out["lin"].append(h * c_half)
        out["six"].append(h * c3)
        values = dict(scalars, **{key: gains[key][i] for key in gains})
        subs = {getattr(S, key): sp.Float(value, 17) for key, value in values.items()}
        subs[S.e1] = sp.Float(numbers["tol"], 17)
        out["eta_limit"].append(float(sp.N(-L["xi1"].expr.xreplace(subs), 17)))  # u1(tol) = -xi1(tol) (26)
    leak_lin, leak_cub = sigma_leak(scalars["s"], scalars["r1"], scalars["r2"], scalars["lam"])  # (30)
    out.update(sigma_leak_lin=leak_lin, sigma_leak_cub=leak_cub, sigma_cubic=h * leak_cub,
               sigma_linear=1.0 + h * leak_lin)
    return out


def _identifier(text):
    """A C identifier from a safe stem (``paper-2dof-tuned`` → ``paper_2dof_tuned``)."""
    ident = re.sub(r"[^A-Za-z0-9_]", "_", text)
    return ident if re.match(r"[A-Za-z_]", ident) else "c_" + ident


def generate(scenario, tol=None, prefix="pptnc", accuracy=None):
    """Generate the C99 controller of a validated scenario's digital implementation.

    Parameters
    ----------
    scenario : pptnc_proof.input.params.Scenario
        ``[simulation] mode = "digital"`` (its ``dt`` and schemes are the implementation).
    tol : float, optional
        The monitor's settling band on ``|e1|`` (rad); default the checker's ``DEFAULT_TOL``.
    prefix : str, optional
        Prefix of the C functions and types (a C identifier).
    accuracy : pathlib.Path, optional
        The accuracy file whose numbers the header states (default the package's).

    Returns
    -------
    GeneratedController

    Raises
    ------
    InputError
        A continuous-mode scenario, a non-finite parameter, a bad prefix or tol.
    """
    import jinja2

    from pptnc_proof import __version__
    from pptnc_proof.analysis.checker.ladder import DEFAULT_TOL
    from pptnc_proof.analysis.codegen.printer import law_functions, monitor_functions
    from pptnc_proof.dynamics.kernel import _EPS, _ITERATIONS, _ROUNDING, _TINY
    from pptnc_proof.output import safe_stem
    from pptnc_proof.paths import TEMPLATE_DIR

    tol = DEFAULT_TOL if tol is None else float(tol)
    if not (math.isfinite(tol) and tol > 0):
        raise InputError(f"--tol must be > 0, got {tol}", code="out-of-range")
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]{0,30}", prefix):
        raise InputError(f"--prefix {prefix!r} is not a C identifier (letters, digits, _; at most 31)",
                         code="out-of-range")
    numbers = _scenario_numbers(scenario, tol)
    sim, c = scenario.simulation, scenario.controller
    h, n = float(sim.dt), numbers["n"]
    nonsingular = float(c.s0) > 0
    solver = _solver_numbers(numbers, h, c.eta_drive, nonsingular)
    stem = _identifier(safe_stem(scenario.name))
    macro = prefix.upper()
    steps_tc = int(math.ceil(float(c.Tc) / h - 1e-9))
    tc_step = next(k for k in range(max(0, steps_tc - 2), steps_tc + 3) if k * h >= float(c.Tc) - 1e-12)
    sigma_update = sim.sigma_update or sim.eta_update
    functions = [f.text for f in law_functions(c.eta_drive, nonsingular) + monitor_functions(nonsingular)]
    printed = "\n".join(functions)
    context = dict(
        stem=stem, prefix=prefix, macro=macro, guard=f"{macro}_{stem.upper()}_H", scenario=scenario.name,
        version=__version__, sha256=scenario.sha256 or "(not read from a file)", n=n, nodes=numbers["nodes"],
        dt=c_number(h), dt_text=f"{h:g}", tc=c_number(c.Tc), scheme=sim.scheme, eta_update=sim.eta_update,
        sigma_update=sigma_update,
        eta_drive_text="g(tau) - tau (32)" if c.eta_drive == "g" else "sat(tau) - tau (20)",
        nonsingular_text=f", non-singular (64) with s0 = {c.s0:g}" if nonsingular else "",
        nonsingular_eq=", (64)" if nonsingular else "",
        sigma_hat0=c_number(c.sigma_hat0), eta0=c_number(c.eta0),
        gains=[(key, _numbers(values)) for key, values in numbers["gains"].items()],
        scalars=[(key, c_number(value)) for key, value in numbers["scalars"].items()
                 if f"P_{key.upper()}" in printed or (key == "l2" and sim.eta_update == "implicit")],
        rbf_alpha=c_number(numbers["alpha"]), rbf_beta=_numbers(numbers["beta"]),
        rbf_gamma=_numbers(numbers["gamma"]), eta_lin=_numbers(solver["lin"]), eta_six=_numbers(solver["six"]),
        sigma_cubic=c_number(solver["sigma_cubic"]), sigma_linear=c_number(solver["sigma_linear"]),
        sigma_leak_lin=c_number(solver["sigma_leak_lin"]), sigma_leak_cub=c_number(solver["sigma_leak_cub"]),
        loop_gain_limit=c_number(numbers["loop_gain_limit"]), law_range=c_number(numbers["law_range"]),
        tol=c_number(tol), b_bar=_numbers(numbers["b_bar"]), eta_limit=_numbers(solver["eta_limit"]),
        saturation_steps=steps_tc, tc_step=tc_step,
        held_cap=HELD_CAP, held_stop=c_number(HELD_STOP), sigma_cap=SIGMA_CAP, sigma_stop=c_number(SIGMA_STOP),
        brent_cap=_ITERATIONS, rounding=c_number(_ROUNDING), eps=c_number(_EPS), tiny=c_number(_TINY),
        law_functions=functions,
        flags=[dict(name=name, bit=bit, doc=doc) for bit, (name, doc) in enumerate(FLAGS)],
        bits={name: bit for bit, (name, _) in enumerate(FLAGS)},
        accuracy_lines=accuracy_lines(accuracy),
    )
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR / "codegen")), trim_blocks=True,
                             lstrip_blocks=True, keep_trailing_newline=True, undefined=jinja2.StrictUndefined)
    header = env.get_template("controller.h.j2").render(**context)
    source = env.get_template("controller.c.j2").render(**context)
    details = dict(h=h, tol=tol, tc_step=tc_step, saturation_steps=steps_tc, b_bar=numbers["b_bar"],
                   eta_limit=solver["eta_limit"], eta_update=sim.eta_update, sigma_update=sigma_update,
                   s=numbers["scalars"]["s"], flags=[name for name, _ in FLAGS])
    return GeneratedController(stem=stem, prefix=prefix, header=header, source=source, n=n, scheme=sim.scheme,
                               details=details)


def write(generated, directory):
    """Write the two files into ``directory``, each atomically (:func:`pptnc_proof.output.atomic_write_text`).

    Parameters
    ----------
    generated : GeneratedController
    directory : pathlib.Path
        Created when missing.

    Returns
    -------
    list of pathlib.Path
        The files written (header first).
    """
    from pptnc_proof.output import atomic_write_text

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    return [atomic_write_text(directory / name, text) for name, text in generated.files.items()]
