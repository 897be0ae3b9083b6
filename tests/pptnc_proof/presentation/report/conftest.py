"""Fixtures of the report tests: small results shaped like the JSON contracts."""

import shutil
import subprocess

import pytest

from lemmas.base import Obligation

#: An audit result shaped like the ``pptnc audit --json`` contract, with
#: distinctive numbers so that their rendering can be found in the PDF text.
AUDIT_FIXTURE = {
    "scenario": "fixture", "holds": False, "vacuous": True, "first_failure": "(62)",
    "constants": {
        "alpha": 0.1, "beta": 0.02141738, "gamma": 175.3033, "gamma_required": 76.30773,
        "guaranteed_settling_time": 1.741159, "sigma": 3.16227, "delta": 340.8707, "d_bar": 2.0,
        "Delta_bar": 71.52175, "Lambda1": 60658.13, "Lambda2": 60713.74, "residual_bound_V": 1970.021,
        "residual_bound_e1": 62.76975, "empirical_Lambda": 396.8446, "empirical_residual_bound_e1": 17.84776,
        "basis_condition_number": 1.991711e16,
        "per_joint": {"sigma": [0.3162, 0.3163], "delta": [267.3821, 340.8707],
                      "residual_bound_e1": [55.96408, 62.76975], "observed_max_abs_error_after_Tc": [0.0021468, 0.0021978]},
    },
    "steps": [
        {"equation": "(43)", "description": "e1*xi1 <= -e1*xi1_bar + kappa*l1 (Lemma 3)", "method": "lemma",
         "holds_fraction": 1.0, "worst_margin": 1.744999e-06, "worst_time": 0.2, "worst_joint": 1, "verdict": "holds"},
        {"equation": "(62)", "description": "V_dot <= -(gamma/Tc)(alpha V^(3/4) + (beta/3) V^2) + Lambda2",
         "method": "sampled", "holds_fraction": 0.9731, "worst_margin": -12.34567, "worst_time": 0.015,
         "worst_joint": 0, "verdict": "fails"},
    ],
    "gaps": [{"term": "e1*eta", "max_abs": 0.7123}, {"term": "s2*(b-1)*g(tau)", "max_abs": 1612.5}],
    "settling": {"Tc": 4.0, "guaranteed": 1.741159, "physical_lower_bound": 0.1106699, "observed_max": 5.25,
                 "fraction_meeting_Tc": 0.75, "samples": 8},
    "observed_max_abs_error_after_Tc": 0.0021978,
}

METRICS_FIXTURE = [{"max_abs_error_after_Tc": 0.0021468, "saturated_fraction": 0.01999},
                   {"max_abs_error_after_Tc": 0.0021978, "saturated_fraction": 0.0123}]


def _experiment_run(dt, deg, joint, met, scheme, saturated=0.0125, gain=9.117, ripple=0.003219):
    """A run of the experiment study's JSON (distinctive numbers)."""
    per_joint = [deg / (j + 2) for j in range(9)]
    per_joint[joint - 1] = deg
    return {"dt": dt, "system": f"the {dt * 1e3:g} ms implementation, scheme {scheme}",
            "max_abs_error_after_rad": deg * 3.141592653589793 / 180, "max_abs_error_after_deg": deg,
            "per_joint_deg": per_joint, "worst_joint": joint, "saturated_fraction": saturated, "meets_target": met,
            "failure": None, "practical": "hold", "s2_loop_gain": gain, "s2_ripple_rad": ripple,
            "s2_orbit_bounded": True, "s2_findings": ["discrete-loop-gain-s2"]}


def _experiment_design(name, r2, beta, gamma, gamma_required, bound, scheme, runs):
    """A design of the experiment study's JSON."""
    return {"scenario": name, "description": "x_y & z", "sha256": "0" * 64, "scheme": scheme, "mode": "digital",
            "dt_file": 0.005, "duration": 12.0, "r1": 0.1, "r2": r2, "Tc": 10.0, "alpha": 0.1, "alpha_branch": "r1",
            "beta": beta, "beta_branch": "r2", "gamma": gamma, "gamma_required": gamma_required,
            "guaranteed_settling_time": bound, "bound_within_Tc": bound <= 10.0,
            "hypotheses": "hold" if bound <= 10.0 else "violated",
            "reference_torque_ratio": [0.01, 0.6871, 0.01, 0.1913, 0.01, 0.1079, 0.01, 0.0167, 0.0], "runs": runs}


#: A study of the paper's experiment shaped like ``run_experiment_study``'s result (numbers of a real build).
EXPERIMENT_FIXTURE = {
    "target_deg": 0.2, "after_s": 6.0, "periods_s": [0.005, 0.002, 0.001],
    "evidence": "simulated, nominal start, not a proof",
    "designs": [
        _experiment_design("paper-experiment", 2.0, 0.4283, 29.05, 41.91, 14.43, "implicit",
                           [_experiment_run(0.005, 3.9427, 8, False, "implicit", saturated=0.9167),
                            _experiment_run(0.002, 0.22875, 2, False, "implicit"),
                            _experiment_run(0.001, 0.21864, 2, False, "implicit")]),
        _experiment_design("paper-experiment-tuned", 0.79, 0.1692, 50.72, 50.47, 9.9501, "held",
                           [_experiment_run(0.005, 0.12192, 4, True, "held"),
                            _experiment_run(0.002, 0.11238, 4, True, "held", gain=3.646, ripple=1.818e-4),
                            _experiment_run(0.001, 0.112379, 4, True, "held", gain=1.823, ripple=0.0)]),
    ],
}


@pytest.fixture
def obligations():
    """Two lemma obligations, one with LaTeX special characters in its detail."""
    return [("Lemma 1", Obligation("lemma1.symbolic.beta_substitution", "symbolic", True,
                                   "the integral equals B(m_p, m_q)/(q - p); 100% of {cases} & $x^2$ ~ #1")),
            ("Lemma 3", Obligation("lemma3.sampled.teeth", "sampled", False, "no counterexample in 200 samples"))]


def make_variant(scenario, label="published gains", audit=AUDIT_FIXTURE, figures=None, failure=None):
    """A VariantResult with the real checker's report and fixture audit/metrics."""
    from pptnc_proof.analysis.checker import check
    from pptnc_proof.presentation.report.provenance import collect_provenance
    from pptnc_proof.presentation.report.results import VariantResult
    from pptnc_proof.theory.theorem import certified_constants

    return VariantResult(label=label, scenario=scenario, provenance=collect_provenance(scenario, 0, 8),
                         check=check(scenario, simulate=False).as_dict(), certified=certified_constants(scenario.controller),
                         audit=audit, metrics=METRICS_FIXTURE, figures=figures or {},
                         suggestion="[controller]\nk1 = 0.463  # from --suggest\n", failure=failure)


@pytest.fixture
def variant_factory():
    """The :func:`make_variant` helper."""
    return make_variant


def pdf_text(pdf):
    """The text of a PDF (pdftotext), whitespace removed."""
    done = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True, check=True)
    return "".join(done.stdout.split())


needs_tex = pytest.mark.skipif(shutil.which("latexmk") is None or shutil.which("pdftotext") is None,
                               reason="latexmk/pdftotext not installed")
