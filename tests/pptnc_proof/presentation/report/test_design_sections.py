"""The design sections of the report: hypotheses, parameters, constants, summary (pptnc_proof.presentation.report.design_sections)."""

from pptnc_proof.input.scenarios import resolve_scenario
from pptnc_proof.presentation.report import design_sections as section


def test_hypotheses_show_holds_and_violations(variant_factory):
    """Each hypothesis gets a check mark unless the checker reports it; violations carry their message."""
    published = variant_factory(resolve_scenario("paper-2dof"))
    rows = section.hypothesis_rows(published.check, published.scenario.controller)
    marks = {row["code"]: row["mark"] for row in rows}
    messages = {row["code"]: row["message"] for row in rows}
    assert "(p = 0.7)" in messages["p-range"] and "1.741 s vs T_c = 4 s" in messages["settling-bound-exceeds-Tc"]
    for code, _, _ in section.HYPOTHESES:
        assert marks[code] == r"\ok{}"
    floor = [row for row in rows if row["code"] == "sampling-floor"]
    assert floor and floor[0]["mark"] == r"\fail{}" and "876.5" in floor[0]["message"]
    broken = dict(published.check)
    broken["violations"] = [{"code": "rho-range", "parameter": "rho", "message": "rho too big", "suggestion": "0.5"}]
    rows = section.hypothesis_rows(broken)
    assert [r["mark"] for r in rows if r["code"] == "rho-range"] == [r"\fail{}"]


def test_gamma_finding_sentence():
    """The γ finding says 'conservative' below T_c and 'above' (a violation) beyond it."""
    below = section.gamma_finding({"gamma": 175.3, "gamma_required": 76.31, "guaranteed_settling_time": 1.741,
                                   "Tc": 4.0})
    assert "conservative" in below and "1.741" in below
    above = section.gamma_finding({"gamma": 10.0, "gamma_required": 14.4, "guaranteed_settling_time": 11.5,
                                   "Tc": 8.0})
    assert "above" in above and "11.5" in above


def test_summary_shows_the_ladder_and_never_guaranteed_when_not_covered(variant_factory):
    """The summary rows carry each level of the check's ladder for every variant; with the proof not covering
    the plant, the settling-time row says "bound", not "guaranteed"."""
    variants = [variant_factory(resolve_scenario("paper-2dof")), variant_factory(resolve_scenario("paper-2dof-tuned"))]
    rows = {str(row["label"]): row["cells"] for row in section.summary_rows(variants)}
    assert "hold" in str(rows["hypotheses (Theorem 1 as stated; exact)"][1])
    assert all("not covered" in str(cell) for cell in rows["proof covers this plant"])
    practical = [str(c) for c in rows["practical checks (sampled loops at the control period, torque; sampled)"]]
    assert "violated" in practical[0] and "hold" in practical[1]
    assert all("not simulated" in str(c) for c in rows["empirical falsification of the file's implementation"])
    assert not any("guaranteed" in label for label in rows)


def test_side_by_side_rows(variant_factory):
    """Summary and parameter rows have one cell per variant, in order."""
    variants = [variant_factory(resolve_scenario("paper-2dof")),
                variant_factory(resolve_scenario("paper-2dof-tuned"), label="tuned gains")]
    summary = section.summary_rows(variants)
    assert all(len(row["cells"]) == 2 for row in summary)
    loop = [row for row in summary if "loop gain" in row["label"]][0]
    assert loop["cells"][0] == "876.5" and loop["cells"][1] == "13.15"
    k1 = [row for row in section.parameter_rows(variants) if row["label"] == "k1"][0]
    assert k1["cells"] == ["20", "0.3"]


def test_parameter_table_names_a_published_arms_chain(tmp_path):
    """A URDF arm without tau_max says the limits are the URDF's, and lists the controlled and the locked joints."""
    from pathlib import Path

    from pptnc_proof.input.params import load_scenario

    urdf = Path(__file__).resolve().parents[3] / "corpus" / "quirk_gripper.urdf"
    base = Path(resolve_scenario("paper-2dof-tuned").source).read_text().split("[arm]")[0]
    path = tmp_path / "g.toml"
    path.write_text(base + f'[arm]\nurdf = "{urdf}"\nlocked = {{finger_joint1 = 0.02, finger_joint2 = 0.0}}\n'
                    "armature = [0.5, 0.3]\n\n[initial]\nq = [0.0, 0.1]\n")
    rows = {key: value for part, key, value in section._parameter_table(load_scenario(path)) if part == "arm"}
    assert rows["model"] == "urdf: quirk_gripper.urdf" and rows["tau_max"] == "the URDF effort limits"
    assert rows["joints"] == ("joint1", "joint2")
    assert rows["locked"] == (r"\texttt{finger\_\allowbreak{}joint1} = 0.02; "
                              r"\texttt{finger\_\allowbreak{}joint2} = 0")  # names in typewriter, escaped
    built_in = {key: value for part, key, value in section._parameter_table(resolve_scenario("paper-2dof"))
                if part == "arm"}
    assert built_in["tau_max"] == (300.0, 300.0) and "joints" not in built_in


def test_provenance_names_the_urdf_and_its_digest(tmp_path, variant_factory):
    """A variant that reads a URDF adds the URDF's base name (never a machine path) and its SHA-256 (the digest the
    cache is keyed by) under the parameter file's; a built-in arm beside it shows "--"; no URDF anywhere: no rows."""
    import hashlib
    from pathlib import Path

    from pptnc_proof.input.params import load_scenario

    urdf = Path(__file__).resolve().parents[3] / "corpus" / "quirk_gripper.urdf"
    base = Path(resolve_scenario("paper-2dof-tuned").source).read_text().split("[arm]")[0]
    path = tmp_path / "g.toml"
    path.write_text(base + f'[arm]\nurdf = "{urdf}"\nlocked = {{finger_joint1 = 0.0, finger_joint2 = 0.0}}\n'
                    "armature = [0.5, 0.3]\n\n[initial]\nq = [0.0, 0.1]\n\n[reference]\nq_d = [\"0.0\", \"0.1\"]\n")
    loaded = variant_factory(load_scenario(path), label="urdf arm")
    built_in = variant_factory(resolve_scenario("paper-2dof"), label="built in")
    rows = {row["label"]: row["cells"] for row in section.provenance_rows([loaded, built_in])}
    labels = [row["label"] for row in section.provenance_rows([loaded, built_in])]
    assert labels.index("URDF") == labels.index("SHA-256 of the file") + 1
    assert rows["URDF"] == ["quirk_gripper.urdf", "--"] and str(urdf.parent) not in str(rows["URDF"][0])
    digest = hashlib.sha256(urdf.read_bytes()).hexdigest()
    assert str(rows["SHA-256 of the URDF"][0]).replace(r"\newline ", "") == r"\texttt{\footnotesize " + digest + "}"
    assert rows["SHA-256 of the URDF"][1] == "--"
    assert "URDF" not in {row["label"] for row in section.provenance_rows([built_in])}
