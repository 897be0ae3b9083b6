"""The study sections of the report: the fidelity study and the simulated systems (pptnc_proof.presentation.report.study_sections)."""

from pptnc_proof.input.scenarios import resolve_scenario


def test_fidelity_section_names_each_system(variant_factory, obligations):
    """The section on the law and its implementations: one row per system with its counts, the verdict
    naming the scheme that fails where the law settles; the rendered report carries it (and the Monte Carlo
    note names the system the batch ran)."""
    import json
    from dataclasses import replace
    from pathlib import Path

    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.presentation.report import render_report
    from pptnc_proof.presentation.report.study_sections import fidelity_block, system_name

    data = json.loads((Path(__file__).parent / "fidelity_fixture.json").read_text())
    scenario = resolve_scenario("paper-2dof-tuned")
    variant = replace(variant_factory(scenario, label="tuned gains"), fidelity=data)
    block = fidelity_block(variant)

    def plain(text):
        return str(text).replace(r"\allowbreak{}", "")

    assert [plain(row["settling"]) for row in block["rows"]] == ["21/21", "15/21", "21/21", "0/21"]
    assert plain(block["rows"][0]["system"]).startswith("the law (continuous, converged at $h = 0.00015625$ s")
    assert plain(block["rows"][3]["worst"]) == "a start diverged"
    assert "the 5 ms implementation, scheme held fails on 2 starts where the law settles" in plain(block["verdict"])
    assert "discretization failures, not counterexamples to Theorem 1" in plain(block["verdict"])
    assert system_name(scenario.simulation) == "the 5 ms implementation, scheme implicit"
    assert fidelity_block(variant_factory(scenario)) is None
    tex = render_report([variant], obligations)
    assert r"\section{The law and its implementations}" in tex
    assert "simulated as one batch by the 5 ms implementation, scheme implicit" in plain(tex)


def _joint(name, after, after_Tc, settling, saturated, first, last):
    """One joint of the Sect. 4.2 study's JSON."""
    return {"name": name, "tau_max": 87.0 if name.endswith("1") else 12.0, "max_abs_error_after_rad": after, "max_abs_error_after_Tc_rad": after_Tc,
            "settling_time": settling, "saturated_time_s": saturated, "first_saturated_s": first,
            "last_saturated_s": last}


def _arm_study(joints, frame="panda_hand_tcp"):
    """The Sect. 4.2 study's JSON (distinctive numbers)."""
    window = {"from_s": 4.0, "max_position_error_m": [1.234e-4, 5.678e-5, 9.1e-6], "max_position_norm_m": 1.357e-4,
              "max_attitude_error_deg": [0.0123, 0.0456, 0.0789]}
    return {"after_s": 4.0, "Tc": 8.0, "tol": 0.01, "duration": 10.0, "evidence": "simulated, nominal start, not a proof",
            "frame": frame, "joints": joints,
            "end_effector": {"after": window, "after_Tc": {**window, "from_s": 8.0, "max_position_norm_m": 2.468e-5}}}


def test_arm_study_section_states_convergence_saturation_and_the_end_effector(variant_factory, obligations):
    """The Sect. 4.2 section: one row per joint (settling, errors from 4 s and T_c, time at the limit, first-last
    saturated sample, 'never' and 'not settled' where so); the findings count the joints outside the band (or say
    every joint is inside) and the saturating joints, and give the end effector's errors in both windows; a
    variant without the study says why; no variant with it: no section."""
    from dataclasses import replace

    from pptnc_proof.presentation.report import render_report
    from pptnc_proof.presentation.report.study_sections import arm_study_block

    def plain(text):
        return str(text).replace(r"\allowbreak{}", "").replace("-{}", "-")

    scenario = resolve_scenario("paper-9dof-tuned")
    inside = _arm_study([_joint("panda_joint1", 2.5e-4, 1.5e-4, 0.75, 0.125, 0.0, 0.5),
                         _joint("panda_joint7", 3.25e-3, 1.25e-3, None, 0.0, None, None)])
    outside = _arm_study([_joint("j_a", 0.0375, 0.0125, 6.5, 2.0, 0.25, 7.5),
                          _joint("j_b", 0.0025, 0.002, 1.0, 0.0, None, None)], frame=None)
    base = variant_factory(scenario, label="this parameter file")
    first = replace(base, arm_study=inside)
    block = arm_study_block([first])
    (group,) = block["groups"]
    assert [plain(row["joint"]) for row in group["rows"]] == [r"\texttt{panda\_joint1}", r"\texttt{panda\_joint7}"]
    row1, row7 = group["rows"]
    assert (plain(row1["settling"]), plain(row1["after"]), plain(row1["after_Tc"]), plain(row1["saturated"])) == \
        ("0.75", r"\mbox{2.500e-04}", r"\mbox{1.500e-04}", "0.125")
    assert plain(row1["span"]) == "0--0.5"
    assert plain(row7["span"]) == "never" and plain(row7["settling"]) == "not settled"
    assert (plain(row1["tau_max"]), plain(row7["tau_max"])) == ("87", "12")
    findings = plain(group["findings"])
    assert r"Every joint is within 0.01 rad from $t = 4$ s on (largest: 0.00325 rad, \texttt{panda\_joint7})." in findings
    assert r"1 of 2 joints reach their torque limit (\texttt{panda\_joint1}); the last saturated sample is at $t = 0.5$ s" \
        in findings
    assert r"End effector (frame \texttt{panda\_hand\_tcp}), $t \ge  4$ s: largest position error \mbox{1.357e-04} m" \
        in findings
    assert r"$t \ge  8$ s: largest position error \mbox{2.468e-05} m (per axis x, y, z: \mbox{1.23e-04}" in findings
    second = replace(base, label="tuned gains", arm_study=outside)
    missing = replace(base, label="no run", failure="The nominal simulation diverged at t = 0.3 s.")
    block = arm_study_block([second, missing])
    findings = plain(block["groups"][0]["findings"])
    assert r"1 of 2 joints are not within 0.01 rad from $t = 4$ s on (largest: 0.0375 rad, \texttt{j\_a})" in findings
    assert "frame" not in findings and "$t = 7.5$ s" in findings
    assert block["groups"][1]["rows"] == [] and "diverged at $t = 0.3$ s" in plain(block["groups"][1]["missing"])
    assert arm_study_block([base]) is None
    tex = render_report([first], obligations)
    assert r"\section{Convergence, saturation time and end-effector error (the study of Sect.~4.2)}" in tex
    assert "Evidence: simulated, nominal start, not a proof." in plain(tex)
