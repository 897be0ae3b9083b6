"""The evidence sections of the report: proof check, audit, settling, figures (pptnc_proof.presentation.report.audit_sections)."""

from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.presentation.report import context
from pptnc_proof.presentation.report import audit_sections as section
from pptnc_proof.presentation.report.latex import format_number

from .conftest import AUDIT_FIXTURE


def test_audit_block_numbers_are_the_json_numbers(variant_factory):
    """Steps, gaps and residual rows print the audit JSON's values with format_plain; joints are 1-based."""
    block = section.audit_block(variant_factory(resolve_scenario("paper-2dof-tuned")))
    step = block["steps"][1]
    assert step["worst_margin"] == format_number(-12.34567)
    assert step["worst_joint"] == "1" and block["steps"][0]["worst_joint"] == "2"
    assert [g["max_abs"] for g in block["gaps"]] == ["0.7123", "1612"]
    values = [row["value"] for row in block["residual_rows"]]
    assert "62.77" in values and "17.85" in values and "1.992e+16" in values
    assert "62.77" in block["tightness"] and "0.002198" in block["tightness"]
    assert block["per_joint"][0]["joints"] == [1, 2]


def test_unsafe_figure_names_are_never_included(variant_factory):
    """Only figure files named by safe_stem reach \\includegraphics; others show the 'missing' box."""
    scenario = resolve_scenario("paper-2dof")
    good = variant_factory(scenario, figures={"tracking": "paper-2dof-tracking.pdf"})
    bad = variant_factory(scenario, figures={"tracking": "../x}\\input{y}.pdf"}, label="b")
    rows = section.figure_rows([good, bad], section.SIMULATION_FIGURES)
    assert rows[0]["cells"][0]["file"] == "paper-2dof-tracking.pdf"
    assert rows[0]["cells"][1]["file"] is None


def test_proof_block_rows_and_counterexamples(variant_factory):
    """The proof-check subsection lists every obligation of the first joint group, with refuted ones' points
    (zeros left out, variables sorted whatever the order they come in: a fresh result and the cache, which stores
    keys sorted, print the same), the verdict and what "proved" means; without a proof check it is None."""
    from dataclasses import replace

    variant = variant_factory(resolve_scenario("paper-2dof"))
    assert section.proof_block(variant) is None
    proof = {"verdict": "Theorem 1 is proved for plants with unit input gain (b = 1) and η ≡ 0.",
             "proved_means": "\"Proved\" means: for every state.", "seconds": 12.5,
             "counts": {"proved": 1, "refuted": 1, "unknown": 0, "assumed": 0},
             "groups": [{"joints": [1, 2]}],
             "derivative": {"gap_terms": [{"name": "e1*eta", "extra_assumption": "eta = 0"}]},
             "obligations": [
                 {"id": "step.43", "equation": "(43)", "method": "lemma", "verdict": "proved", "kind": "step",
                  "joints": [1, 2], "seconds": 0.3, "counterexample": None},
                 {"id": "gap.e1*eta", "equation": "(38)-(42)", "method": "smt", "verdict": "refuted", "kind": "gap",
                  "joints": [1, 2], "seconds": 0.1,
                  "counterexample": {"values": {"eta": "1", "s2": "0", "e1": "1"}}},
                 {"id": "step.43", "equation": "(43)", "method": "lemma", "verdict": "proved", "kind": "step",
                  "joints": [3], "seconds": 0.3, "counterexample": None}]}
    block = section.proof_block(replace(variant, proof=proof))
    assert [r["id"] for r in block["rows"]] == ["step.43", "gap.e1*eta"]
    assert block["rows"][1]["counterexample"] == "e1 = 1, eta = 1" and block["rows"][0]["counterexample"] == ""
    assert block["counts"] == "1 proved, 1 refuted, 0 unknown, 0 assumed"
    assert block["gap_terms"] == [{"name": "e1*eta", "assumption": "eta = 0"}] and "η ≡ 0" in block["verdict"]


def test_monte_carlo_rows_count_never_settled_and_name_the_worst(variant_factory):
    """The Monte Carlo table has a never-settled count, the finite longest settling time and the worst start."""
    import copy

    audit = copy.deepcopy(AUDIT_FIXTURE)
    audit["settling"].update(never_settled=3, diverged=0, settling_quantiles={"q100": 2.5}, observed_max=None,
                             system="the 5 ms implementation, scheme held",
                             worst_members=[{"member": 7, "q0": [1.0, -0.6], "dq0": [0.0, 0.0], "diverged": False,
                                             "settling_time": None, "max_abs_error_after_Tc": 6.3}])
    variant = variant_factory(resolve_scenario("paper-2dof-tuned"), audit=audit)
    rows = {str(row["label"]): [str(c) for c in row["cells"]] for row in section.settling_rows([variant])}
    assert rows["starts that never settled (by the end of the run)"] == ["3"]
    assert rows["longest observed settling time [s] (finite ones)"] == ["2.5"]
    worst = rows["worst start (diverged or never settled first, else the slowest)"][0]
    assert "(1, -0.6)" in worst.replace("-{}", "-") and "6.3" in worst
    assert rows["system simulated"] == ["the 5 ms implementation, scheme held"]


def test_missing_audit_is_stated(variant_factory):
    """A variant whose audit could not run says why instead of printing numbers."""
    variant = variant_factory(resolve_scenario("paper-2dof"), audit=None, failure="The nominal simulation diverged")
    assert section.audit_block(variant) is None
    assert "diverged" in context.findings([variant])[1]
    assert AUDIT_FIXTURE["holds"] is False
