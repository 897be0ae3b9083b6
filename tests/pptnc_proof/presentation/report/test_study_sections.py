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
