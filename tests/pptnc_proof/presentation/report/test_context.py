"""From computed results to template rows (pptnc_proof.presentation.report.context)."""

import re

from pptnc_proof.presentation.report import context
from pptnc_proof.presentation.report.latex import format_number
from pptnc_proof.input.scenarios import resolve_scenario

import pytest

from .conftest import AUDIT_FIXTURE, EXPERIMENT_FIXTURE, needs_tex, pdf_text


def test_hypotheses_show_holds_and_violations(variant_factory):
    """Each hypothesis gets a check mark unless the checker reports it; violations carry their message."""
    published = variant_factory(resolve_scenario("paper-2dof"))
    rows = context.hypothesis_rows(published.check, published.scenario.controller)
    marks = {row["code"]: row["mark"] for row in rows}
    messages = {row["code"]: row["message"] for row in rows}
    assert "(p = 0.7)" in messages["p-range"] and "1.741 s vs T_c = 4 s" in messages["settling-bound-exceeds-Tc"]
    for code, _, _ in context.HYPOTHESES:
        assert marks[code] == r"\ok{}"
    floor = [row for row in rows if row["code"] == "sampling-floor"]
    assert floor and floor[0]["mark"] == r"\fail{}" and "876.5" in floor[0]["message"]
    broken = dict(published.check)
    broken["violations"] = [{"code": "rho-range", "parameter": "rho", "message": "rho too big", "suggestion": "0.5"}]
    rows = context.hypothesis_rows(broken)
    assert [r["mark"] for r in rows if r["code"] == "rho-range"] == [r"\fail{}"]


def test_gamma_finding_sentence():
    """The γ finding says 'conservative' below T_c and 'above' (a violation) beyond it."""
    below = context.gamma_finding({"gamma": 175.3, "gamma_required": 76.31, "guaranteed_settling_time": 1.741,
                                   "Tc": 4.0})
    assert "conservative" in below and "1.741" in below
    above = context.gamma_finding({"gamma": 10.0, "gamma_required": 14.4, "guaranteed_settling_time": 11.5,
                                   "Tc": 8.0})
    assert "above" in above and "11.5" in above


def test_audit_block_numbers_are_the_json_numbers(variant_factory):
    """Steps, gaps and residual rows print the audit JSON's values with format_plain; joints are 1-based."""
    block = context.audit_block(variant_factory(resolve_scenario("paper-2dof-tuned")))
    step = block["steps"][1]
    assert step["worst_margin"] == format_number(-12.34567)
    assert step["worst_joint"] == "1" and block["steps"][0]["worst_joint"] == "2"
    assert [g["max_abs"] for g in block["gaps"]] == ["0.7123", "1612"]
    values = [row["value"] for row in block["residual_rows"]]
    assert "62.77" in values and "17.85" in values and "1.992e+16" in values
    assert "62.77" in block["tightness"] and "0.002198" in block["tightness"]
    assert block["per_joint"][0]["joints"] == [1, 2]


def test_side_by_side_rows(variant_factory):
    """Summary and parameter rows have one cell per variant, in order."""
    variants = [variant_factory(resolve_scenario("paper-2dof")),
                variant_factory(resolve_scenario("paper-2dof-tuned"), label="tuned gains")]
    summary = context.summary_rows(variants)
    assert all(len(row["cells"]) == 2 for row in summary)
    loop = [row for row in summary if "loop gain" in row["label"]][0]
    assert loop["cells"][0] == "876.5" and loop["cells"][1] == "13.15"
    k1 = [row for row in context.parameter_rows(variants) if row["label"] == "k1"][0]
    assert k1["cells"] == ["20", "0.3"]


def test_unsafe_figure_names_are_never_included(variant_factory):
    """Only figure files named by safe_stem reach \\includegraphics; others show the 'missing' box."""
    scenario = resolve_scenario("paper-2dof")
    good = variant_factory(scenario, figures={"tracking": "paper-2dof-tracking.pdf"})
    bad = variant_factory(scenario, figures={"tracking": "../x}\\input{y}.pdf"}, label="b")
    rows = context.figure_rows([good, bad], context.SIMULATION_FIGURES)
    assert rows[0]["cells"][0]["file"] == "paper-2dof-tracking.pdf"
    assert rows[0]["cells"][1]["file"] is None


def test_missing_audit_is_stated(variant_factory):
    """A variant whose audit could not run says why instead of printing numbers."""
    variant = variant_factory(resolve_scenario("paper-2dof"), audit=None, failure="The nominal simulation diverged")
    assert context.audit_block(variant) is None
    assert "diverged" in context.findings([variant])[1]
    assert AUDIT_FIXTURE["holds"] is False


def test_fidelity_section_names_each_system(variant_factory, obligations):
    """The section on the law and its implementations: one row per system with its counts, the verdict
    naming the scheme that fails where the law settles; the rendered report carries it (and the Monte Carlo
    note names the system the batch ran)."""
    import json
    from dataclasses import replace
    from pathlib import Path

    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.presentation.report import render_report
    from pptnc_proof.presentation.report.context import fidelity_block, system_name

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


def test_proof_block_rows_and_counterexamples(variant_factory):
    """The proof-check subsection lists every obligation of the first joint group, with refuted ones' points
    (zeros left out), the verdict and what "proved" means; without a proof check it is None."""
    from dataclasses import replace

    variant = variant_factory(resolve_scenario("paper-2dof"))
    assert context.proof_block(variant) is None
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
                  "counterexample": {"values": {"e1": "1", "eta": "1", "s2": "0"}}},
                 {"id": "step.43", "equation": "(43)", "method": "lemma", "verdict": "proved", "kind": "step",
                  "joints": [3], "seconds": 0.3, "counterexample": None}]}
    block = context.proof_block(replace(variant, proof=proof))
    assert [r["id"] for r in block["rows"]] == ["step.43", "gap.e1*eta"]
    assert block["rows"][1]["counterexample"] == "e1 = 1, eta = 1" and block["rows"][0]["counterexample"] == ""
    assert block["counts"] == "1 proved, 1 refuted, 0 unknown, 0 assumed"
    assert block["gap_terms"] == [{"name": "e1*eta", "assumption": "eta = 0"}] and "η ≡ 0" in block["verdict"]


def _small_proof():
    return {"verdict": "Theorem 1 is proved for plants with unit input gain (b = 1) and η ≡ 0; b ∈ [0.0965, 0.18].",
            "proved_means": "\"Proved\" means: for every state.", "seconds": 1.0,
            "counts": {"proved": 1, "refuted": 1, "unknown": 0, "assumed": 0}, "groups": [{"joints": [1, 2]}],
            "derivative": {"gap_terms": [{"name": "s2*(b-1)*g(tau)", "extra_assumption": "b = 1"}]},
            "obligations": [
                {"id": "step.43", "equation": "(43)", "method": "lemma", "verdict": "proved", "kind": "step",
                 "joints": [1, 2], "seconds": 0.3, "counterexample": None},
                {"id": "gap.s2*(b-1)*g(tau)", "equation": "(38)-(42)", "method": "smt", "verdict": "refuted",
                 "kind": "gap", "joints": [1, 2], "seconds": 0.1,
                 "counterexample": {"values": {"s2": "1", "b": "1/2"}}}]}


def test_the_report_has_a_proof_check_section(variant_factory, obligations):
    """The rendered .tex carries the section, the escaped obligation ids and the verdict."""
    from dataclasses import replace

    from pptnc_proof.presentation.report import render_report

    tex = render_report([replace(variant_factory(resolve_scenario("paper-2dof")), proof=_small_proof())], obligations)
    assert r"\section{Proof check: Theorem 1 step by step, for all states}" in tex
    assert r"step.43" in tex and r"s2*(b-1)*g(tau)" not in tex  # the underscore-free id is escaped as code
    assert r"\(\equiv\)" in tex and "all states" in tex


@pytest.mark.slow
@needs_tex
def test_proof_check_section_compiles(tmp_path, variant_factory, obligations):
    """The PDF builds and prints the proof verdict and the replayed counterexample."""
    from dataclasses import replace

    from pptnc_proof.presentation.report import render_report
    from pptnc_proof.presentation.report.build import build_pdf

    tex = tmp_path / "r.tex"
    tex.write_text(render_report([replace(variant_factory(resolve_scenario("paper-2dof")), proof=_small_proof())],
                                 obligations), encoding="utf-8")
    result = build_pdf(tex, timeout=180)
    assert result.ok, result.log_tail
    text = pdf_text(result.pdf)
    assert "Theorem1isprovedforplantswithunitinputgain" in text and "s2=1,b=1/2" in text


def test_summary_shows_the_ladder_and_never_guaranteed_when_not_covered(variant_factory):
    """The summary rows carry each level of the check's ladder for every variant; with the proof not covering
    the plant, the settling-time row says "bound", not "guaranteed"."""
    variants = [variant_factory(resolve_scenario("paper-2dof")), variant_factory(resolve_scenario("paper-2dof-tuned"))]
    rows = {str(row["label"]): row["cells"] for row in context.summary_rows(variants)}
    assert "hold" in str(rows["hypotheses (Theorem 1 as stated; exact)"][1])
    assert all("not covered" in str(cell) for cell in rows["proof covers this plant"])
    practical = [str(c) for c in rows["practical checks (sampled loops at the control period, torque; sampled)"]]
    assert "violated" in practical[0] and "hold" in practical[1]
    assert all("not simulated" in str(c) for c in rows["empirical falsification of the file's implementation"])
    assert not any("guaranteed" in label for label in rows)


def test_monte_carlo_rows_count_never_settled_and_name_the_worst(variant_factory):
    """The Monte Carlo table has a never-settled count, the finite longest settling time and the worst start."""
    import copy

    audit = copy.deepcopy(AUDIT_FIXTURE)
    audit["settling"].update(never_settled=3, diverged=0, settling_quantiles={"q100": 2.5}, observed_max=None,
                             system="the 5 ms implementation, scheme held",
                             worst_members=[{"member": 7, "q0": [1.0, -0.6], "dq0": [0.0, 0.0], "diverged": False,
                                             "settling_time": None, "max_abs_error_after_Tc": 6.3}])
    variant = variant_factory(resolve_scenario("paper-2dof-tuned"), audit=audit)
    rows = {str(row["label"]): [str(c) for c in row["cells"]] for row in context.settling_rows([variant])}
    assert rows["starts that never settled (by the end of the run)"] == ["3"]
    assert rows["longest observed settling time [s] (finite ones)"] == ["2.5"]
    worst = rows["worst start (diverged or never settled first, else the slowest)"][0]
    assert "(1, -0.6)" in worst.replace("-{}", "-") and "6.3" in worst
    assert rows["system simulated"] == ["the 5 ms implementation, scheme held"]


def test_the_experiment_section_prints_the_studys_numbers(variant_factory, obligations):
    """With a study the report has the section on the paper's experiment: one row per design and period with the
    study's degrees (4 digits), met / not met as the study says, the system names, Theorem 1's bound against T_c
    for both files, the worst joints and the evidence kind; without a study (every report but the nine-joint one,
    see has_experiment_section) there is no such section."""
    from pptnc_proof.presentation.report import render_report

    variant = variant_factory(resolve_scenario("paper-2dof"))
    heading = r"\section{The paper's experiment (Sect.~5) at 5 ms}"
    assert "The paper's experiment" not in render_report([variant], obligations)
    assert context.experiment_block(None) is None
    tex = render_report([variant], obligations, experiment=EXPERIMENT_FIXTURE)
    assert tex.count(heading) == 1
    section = tex.split(heading, 1)[1].split(r"\section{", 1)[0]
    block = context.experiment_block(EXPERIMENT_FIXTURE)
    assert [str(g["design"]) for g in block["groups"]] == [r"\texttt{paper-{}experiment}",
                                                          r"\texttt{paper-{}experiment-{}tuned}"]
    assert r"\multicolumn{8}{l}{\texttt{paper-{}experiment-{}tuned}, scheme held (the file\textquotesingle{}s)}" \
        in section
    rows = [row for group in block["groups"] for row in group["rows"]]
    assert len(rows) == 6
    for row, (design, run) in zip(rows, [(d, r) for d in EXPERIMENT_FIXTURE["designs"] for r in d["runs"]]):
        assert str(row["error"]) == str(format_number(run["max_abs_error_after_deg"]))
        assert str(row["system"]) in section and run["system"] == str(row["system"])
        assert str(row["target"]).endswith(" met" if run["meets_target"] else "not met")
        line = f"{row['system']} & {row['error']} & {row['target']} & {run['worst_joint']}"
        assert line in section, line
    assert [str(r["error"]) for r in rows] == ["3.943", "0.2288", "0.2186", "0.1219", "0.1124", "0.1124"]
    for design in EXPERIMENT_FIXTURE["designs"]:
        assert f"& {format_number(design['guaranteed_settling_time'])} & 10 &" in section
    assert r"\fail{} $> T_c$; hypotheses violated" in section and r"\ok{} $\le T_c$; hypotheses hold" in section
    assert "= 14.43$ s exceeds $T_{c}" in section and "the bound is 9.95 s $\\le  T_{c} = 10$ s" in section
    assert "joint 4: 0.1219" in section and "19.1 \\% of" in section
    assert "from 0.1219\\(^{\\circ}\\) at 5 ms to 0.1124\\(^{\\circ}\\) at 1 ms" in section
    assert "Evidence: simulated, nominal start, not a proof." in section
    assert "x\\_" not in section  # descriptions are not printed; names are escaped
    assert r"\texttt{paper-{}experiment-{}tuned}" in section


@pytest.mark.slow
@needs_tex
def test_the_experiment_section_compiles(tmp_path, variant_factory, obligations):
    """The PDF builds with the section and prints its degrees, its marks' words and Theorem 1's bounds."""
    from pptnc_proof.presentation.report import render_report
    from pptnc_proof.presentation.report.build import build_pdf

    tex = tmp_path / "r.tex"
    tex.write_text(render_report([variant_factory(resolve_scenario("paper-2dof"))], obligations,
                                 experiment=EXPERIMENT_FIXTURE), encoding="utf-8")
    result = build_pdf(tex, timeout=180)
    assert result.ok, result.log_tail
    text = pdf_text(result.pdf)
    assert "Thepaper’sexperiment(Sect.5)at5ms" in text or "Thepaper'sexperiment(Sect.5)at5ms" in text
    assert "3.943" in text and "0.1219" in text and "notmet" in text and "14.43sexceeds" in text
    assert "Evidence:simulated,nominalstart,notaproof." in text


_ASCII_MATH = {
    "a subscript written with an underscore": re.compile(r"\b[A-Za-z]+\d*\\_(\\allowbreak\{\})?[A-Za-z0-9]"),
    "!=, <=, >=": re.compile(r"!=|<=|>=|\\textless\{\}=|\\textgreater\{\}="),
    "a caret": re.compile(r"\\textasciicircum|\^\("),
    "a norm written ||": re.compile(r"\|\||\\textbar\{\}\\textbar"),
    "a product written *": re.compile(r"[A-Za-z0-9)]\s?\*\s?[A-Za-z(]"),
    "sqrt(": re.compile(r"\bsqrt\("),
}


def _prose(tex):
    """The prose of a .tex: the body without comments, math, \\texttt{...} and file names."""
    tex = tex.split(r"\begin{document}", 1)[-1]
    tex = re.sub(r"(?<!\\)%.*", "", tex)
    tex = re.sub(r"\\\[.*?\\\]|\\\(.*?\\\)|(?<!\\)\$.*?(?<!\\)\$", " ", tex, flags=re.S)
    out, i = [], 0
    opening = re.compile(r"\\(texttt|includegraphics(\[[^\]]*\])?)\{")
    while (match := opening.search(tex, i)) is not None:
        out.append(tex[i:match.start()])
        depth, j = 1, match.end()
        while j < len(tex) and depth:
            depth += {"{": 1, "}": -1}.get(tex[j], 0) if tex[j - 1] != "\\" else 0
            j += 1
        i = j
    out.append(tex[i:])
    return re.sub(r"\S+\.(toml|pdf|json|csv|png|urdf)\b", " ", "".join(out))


def _ascii_math(tex):
    """Every place where the prose of ``tex`` writes a formula in program syntax."""
    prose = _prose(tex)
    return [(name, prose[max(0, m.start() - 40):m.end() + 20]) for name, pattern in _ASCII_MATH.items()
            for m in pattern.finditer(prose)]


def test_the_ascii_math_check_has_teeth():
    """The check finds program syntax in prose and leaves math, code and file names alone."""
    from pptnc_proof.presentation.report.latex import escape_latex

    for text in ("input gain b != 1", "loop gain s*k1", "rho^(4/3)", "||W*||^2", "tracking q_d", "|e1| <= sqrt(2V)"):
        assert _ascii_math(r"\begin{document}" + escape_latex(text)), text
    assert not _ascii_math(r"\begin{document} $q_d \le \|W\|^2$ \texttt{a\_b} paper\_2dof.toml")


def test_the_report_typesets_its_formulas(variant_factory):
    """The .tex of a two-joint report (the real checker's findings for the published and tuned gains, an audit,
    the fidelity study and the experiment section): no formula in captions or prose is left in program syntax."""
    import json
    from dataclasses import replace
    from pathlib import Path

    from pptnc_proof.input.scenarios import resolve_scenario
    from pptnc_proof.presentation.report import render_report

    fidelity = json.loads((Path(__file__).parent / "fidelity_fixture.json").read_text())
    variants = [variant_factory(resolve_scenario("paper-2dof")),
                replace(variant_factory(resolve_scenario("paper-2dof-tuned"), label="tuned gains"), fidelity=fidelity)]
    from lemmas.base import Obligation

    obligations = [("Lemma 1", Obligation("lemma1.symbolic.beta_substitution", "symbolic", True,
                                          "the integral equals B(m_p, m_q)/(q - p) for kp < 1 < kq"))]
    tex = render_report(variants, obligations, experiment=EXPERIMENT_FIXTURE)
    found = _ascii_math(tex)
    assert not found, found[:8]
