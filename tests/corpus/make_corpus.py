"""Write the adversarial corpus: parameter files that probe each level of the check's verdict ladder.

Each file is ``paper-2dof-tuned`` (or a user URDF arm) with one change, and
starts with a ``# corpus:`` line naming what it probes and what the check
must say about it::

    # corpus: expect = "practical, empirical"   (the levels that must fail, exit 1)
    # corpus: expect = "none"                   (exit 0: every level that ran holds)
    # corpus: expect = "input"                  (exit 2)

``tests/corpus/test_corpus.py`` runs ``pptnc check`` and a long simulation of
every file and asserts that they agree (no exit 0 for a file whose own
simulation fails; the failing level named). The files are committed;
regenerate with ``python tests/corpus/make_corpus.py`` (deterministic).
"""

import tomllib
from pathlib import Path

__all__ = ["CASES", "URDFS", "main"]

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
BASE = tomllib.loads((ROOT / "pptnc_proof" / "examples" / "paper_2dof_tuned.toml").read_text())

#: The corpus base: paper-2dof-tuned with a small box around the reference start, 12 s runs, the held scheme.
_SMALL = {"initial": {"box_q": 0.05, "box_dq": 0.05}, "simulation": {"duration": 12.0, "eta_update": "held"}}

_LINK = ('<link name="l{k}"><inertial><origin xyz="0 0 {c}"/><mass value="{m}"/>'
         '<inertia ixx="{i}" iyy="{i}" izz="{iz}" ixy="0" ixz="0" iyz="0"/></inertial></link>')


def _chain(masses, lengths, armature=None, bad_mass=None, bad_inertia=False):
    """A vertical chain of revolute-y joints, URDF text."""
    parts = ['<?xml version="1.0"?>', '<robot name="user_arm">', '<link name="l0"/>']
    for k, (m, l) in enumerate(zip(masses, lengths), start=1):
        i = m * l * l / 12
        mass = bad_mass if (bad_mass is not None and k == 2) else m
        link = _LINK.format(k=k, c=l / 2, m=mass, i=i, iz=i / 10)
        if bad_inertia and k == 2:
            link = link.replace(f'ixy="0"', f'ixy="{2 * i}"')
        parts.append(link)
        dyn = f'<dynamics damping="0" armature="{armature[k - 1]}"/>' if armature else ""
        z = 0.0 if k == 1 else lengths[k - 2]
        parts.append(f'<joint name="j{k}" type="revolute"><parent link="l{k - 1}"/><child link="l{k}"/>'
                     f'<origin xyz="0 0 {z}"/><axis xyz="0 1 0"/>'
                     f'<limit lower="-6" upper="6" effort="100" velocity="5"/>{dyn}</joint>')
    parts.append("</robot>")
    return "\n".join(parts) + "\n"


_M3, _L3 = [2.0, 1.0, 0.2], [0.4, 0.3, 0.1]

#: URDF files of the corpus: name -> text.
URDFS = {
    "arm3_no_armature.urdf": _chain(_M3, _L3),
    "arm3_armature.urdf": _chain(_M3, _L3, armature=[0.5, 0.3, 0.1]),
    "arm3_nan_mass.urdf": _chain(_M3, _L3, armature=[0.5, 0.3, 0.1], bad_mass="nan"),
    "arm3_negative_mass.urdf": _chain(_M3, _L3, armature=[0.5, 0.3, 0.1], bad_mass="-1.0"),
    "arm3_not_pd_inertia.urdf": _chain(_M3, _L3, armature=[0.5, 0.3, 0.1], bad_inertia=True),
    "arm3_malformed.urdf": '<robot name="broken"><link name="l0"><joint',
    "arm0_no_joints.urdf": ('<robot name="fixed"><link name="l0"/><link name="l1"/>'
                            '<joint name="f" type="fixed"><parent link="l0"/><child link="l1"/></joint></robot>\n'),
}


def _urdf_arm(name):
    """An [arm] table for a corpus URDF, three joints at 60 N m each."""
    return {"arm": {"urdf": name, "tau_max": [60.0, 60.0, 60.0]},
            "initial": {"q": [0.0, 0.0, 0.0], "dq": [0.0, 0.0, 0.0], "box_q": 0.05, "box_dq": 0.05},
            "reference": {"q_d": "0.3*sin(0.5*t)"}, "disturbance": None}


#: ``name -> (what it probes, expectation, changes)``; a change of None removes a section.
CASES = {
    "c00_control_small_box": ("the corpus base: tuned gains, small box, held scheme at 5 ms", "none", {}),
    "c01_box_start_held": ("a start of paper-2dof-tuned's own box where the held-tau eta update winds up at 5 ms",
                           "empirical", {"initial": {"q": [1.0, -0.6], "dq": [0.0, 0.0]}}),
    "c02_box_start_implicit": ("the same start under the implicit eta update (settles: the failure of c01 is the held scheme's)", "none",
                               {"initial": {"q": [1.0, -0.6], "dq": [0.0, 0.0]},
                                "simulation": {"eta_update": "implicit"}}),
    "c03_box_start2_held": ("a second start of the box, held scheme", "empirical",
                            {"initial": {"q": [-0.49, 0.29], "dq": [0.009, 0.107]}}),
    "c04_tau_max_low": ("tau_max below what gravity on the reference needs", "practical, empirical",
                        {"arm": {"tau_max": [20.0, 20.0]}}),
    "c05_tau_max_joint2_low": ("joint 2's tau_max below its gravity load", "practical, empirical",
                               {"arm": {"tau_max": [300.0, 6.0]}}),
    "c06_load_event_heavy": ("a load change to 60 kg at t = 5 s (after T_c)", "practical, empirical",
                             {"arm": {"events": [{"time": 5.0, "masses": [0.5, 60.0]}]}}),
    "c07_load_event_early": ("a load change to 40 kg at t = 2 s (before T_c; 300 N m still suffice after it)", "none",
                             {"arm": {"events": [{"time": 2.0, "masses": [0.5, 40.0]}]}}),
    "c08_disturbance_above_tau_max": ("a disturbance larger than tau_max", "practical, empirical",
                                      {"disturbance": {"tau_d": ["400*sin(3*t)", "0"], "d_bar": [400.0, 0.0]}}),
    "c09_disturbance_above_d_bar_large": ("a disturbance far above the d_bar the file declares (the proof does not cover it; the run still settles)", "none",
                                          {"disturbance": {"tau_d": ["150*sin(5*t)", "150*cos(5*t)"],
                                                           "d_bar": [2.0, 2.0]}}),
    "c10_disturbance_above_d_bar_small": ("a disturbance a little above the declared d_bar (not covered; settles)", "none",
                                          {"disturbance": {"tau_d": ["5*sin(t)", "5*cos(t)"],
                                                           "d_bar": [2.0, 2.0]}}),
    "c11_fast_reference": ("a reference faster than tau_max can follow", "practical, empirical",
                           {"reference": {"q_d": "sin(8*t)"}}),
    "c12_reference_pole_on_grid": ("a reference with a pole at a grid time", "input",
                                   {"reference": {"q_d": "1/(t-3)"}}),
    "c13_reference_pole_between": ("a reference with a pole between grid times (tan): refused when read", "input",
                                   {"reference": {"q_d": "0.1*tan(t/2)"}}),
    "c14_tiny_a": ("a tiny a: the network term s2 ||Psi||^2 sigma_hat/(2a^2) is huge (the loops the practical level models leave it out)", "empirical",
                   {"controller": {"a": 1e-4, "sigma_hat0": 1.0}}),
    "c15_large_eta0": ("a large eta(0)", "empirical", {"controller": {"eta0": 1.0e4}}),
    "c16_large_sigma_hat0": ("a large sigma_hat(0) (the leakage removes it)", "none", {"controller": {"sigma_hat0": 1.0e4}}),
    "c17_extreme_tc_small": ("T_c so small that s = gamma/T_c overflows", "input", {"controller": {"Tc": 1e-307}}),
    "c18_extreme_tc_large": ("T_c beyond the run (settling by T_c cannot be tested)", "input",
                             {"controller": {"Tc": 1.0e6}}),
    "c19_tc_small": ("T_c = 0.05 s: s = 3506, far beyond what 5 ms allows", "practical, empirical",
                     {"controller": {"Tc": 0.05}}),
    "c20_published_gains": ("the paper's published gains at 5 ms", "practical, empirical",
                            {"controller": {"k1": 20.0, "k2": 15.0, "c1": 1.7, "c2": 1.7}}),
    "c21_continuous_5ms": ("the continuous form at a 5 ms RK4 step (small box)", "none",
                           {"simulation": {"mode": "continuous"}}),
    "c22_slow_control_period": ("a 20 ms control period", "practical, empirical", {"simulation": {"dt": 0.02}}),
    "c23_k1_high": ("k1 = 2 (e1 loop gain above 2 at 5 ms)", "practical, empirical", {"controller": {"k1": 2.0}}),
    "c24_far_start": ("a start 3 rad from the reference", "empirical",
                      {"initial": {"q": [3.0, -3.0], "dq": [0.0, 0.0]}}),
    "c25_big_box_held": ("paper-2dof-tuned's box widened to +-2 rad, held scheme", "empirical",
                         {"initial": {"box_q": 2.0, "box_dq": 2.0}}),
    "c26_rho_out_of_range": ("rho = 0.6 > (2/3)^(3/2)", "hypotheses", {"controller": {"rho": 0.6}}),
    "c27_r2_large": ("r2 = 2: the theorem's own bound exceeds T_c (and the run misses tol)", "hypotheses, empirical", {"controller": {"r2": 2.0}}),
    "c28_gravity_high": ("gravity 200 m/s^2", "practical, empirical", {"arm": {"gravity": 200.0}}),
    "c29_tiny_l2": ("l2 = 1e-6 (a sharp tanh in (36))", "none", {"controller": {"l2": 1e-6}}),
    "c30_urdf3_no_armature": ("a user's 3-joint URDF without armature", "practical, empirical",
                              _urdf_arm("arm3_no_armature.urdf")),
    "c31_urdf3_armature": ("the same URDF with armature (the two-joint gains do not suit it)", "practical, empirical", _urdf_arm("arm3_armature.urdf")),
    "c32_urdf_missing": ("a URDF path that does not exist", "input", _urdf_arm("no_such_arm.urdf")),
    "c33_urdf_malformed": ("malformed URDF XML", "input", _urdf_arm("arm3_malformed.urdf")),
    "c34_urdf_no_joints": ("a URDF without moving joints", "input", _urdf_arm("arm0_no_joints.urdf")),
    "c35_urdf_nan_mass": ("a URDF link with mass NaN", "input", _urdf_arm("arm3_nan_mass.urdf")),
    "c36_urdf_negative_mass": ("a URDF link with a negative mass", "input", _urdf_arm("arm3_negative_mass.urdf")),
    "c37_urdf_not_pd_inertia": ("a URDF link whose inertia is not positive definite", "input",
                                _urdf_arm("arm3_not_pd_inertia.urdf")),
    "c38_duration_short": ("a run shorter than T_c", "input", {"simulation": {"duration": 3.0}}),
    "c39_sat_drive": ("eta driven by sat(tau) - tau", "none", {"controller": {"eta_drive": "sat"}}),
    "c40_asymmetric_k2": ("per-joint k2 = [5, 50]", "none", {"controller": {"k2": [5.0, 50.0]}}),
}


def _merged(changes):
    """The base document with the corpus base and the case's changes applied (a section of None is removed)."""
    import copy

    doc = copy.deepcopy(BASE)
    for layer in (_SMALL, changes):
        for section, values in layer.items():
            if values is None:
                doc.pop(section, None)
            elif section == "arm" and "urdf" in values:
                doc["arm"] = dict(values)
            else:
                doc.setdefault(section, {}).update(values)
    return doc


def main():
    """Write every case and URDF into this folder.

    Returns
    -------
    list of pathlib.Path
    """
    from pptnc_proof.analysis.checker.empirical import to_toml

    written = []
    for name, text in URDFS.items():
        (HERE / name).write_text(text)
        written.append(HERE / name)
    for name, (what, expect, changes) in CASES.items():
        doc = _merged(changes)
        doc["name"] = name.replace("_", "-")
        doc["description"] = f"corpus: {what}"
        path = HERE / f"{name}.toml"
        path.write_text(to_toml(doc, (f'corpus: expect = "{expect}"', f"corpus: probes {what}",
                                      "written by tests/corpus/make_corpus.py")))
        written.append(path)
    return written


if __name__ == "__main__":
    for path in main():
        print(path.relative_to(ROOT))
