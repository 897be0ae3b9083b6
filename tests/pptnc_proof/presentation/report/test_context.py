"""From computed results to template rows (pptnc_proof.presentation.report.context)."""

import re

from pptnc_proof.presentation.report import context
from pptnc_proof.presentation.report.latex import format_number
from pptnc_proof.input.scenarios import resolve_scenario

import pytest

from .conftest import AUDIT_FIXTURE, EXPERIMENT_FIXTURE, needs_tex, pdf_text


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
    assert "Theorem1isprovedforplantswithunitinputgain" in text, text
    assert "b=1/2,s2=1" in text, text  # the counterexample's variables in sorted order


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
