"""Every command's ``--json`` validates against its documented JSON Schema (``pptnc_proof/data/schema/``).

The schemas are the one place the JSON of each command is documented; the
verdict and method words in them are :class:`pptnc_proof.evidence.Verdict`
and :class:`~pptnc_proof.evidence.Method`. The cheap invocations run in the
quick loop; the ones that simulate for seconds are marked slow.
"""

import json
from pathlib import Path

import pytest
from jsonschema import Draft202012Validator
from jsonschema.exceptions import ValidationError
from referencing import Registry, Resource

from pptnc_proof.cli import main
from pptnc_proof.evidence import AttributionVerdict, Method, Verdict, attribution_verdict
from pptnc_proof.input.scenarios import EXAMPLES_DIR

SCHEMAS = Path(__file__).resolve().parents[1] / "pptnc_proof" / "data" / "schema"
#: The commands with a ``--json`` option (``report`` writes files only).
COMMANDS = ("audit", "check", "compare", "fidelity", "lemmas", "prove", "scenarios", "simulate", "sweep", "tune")


def _load(name):
    """A schema document by file stem."""
    return json.loads((SCHEMAS / f"{name}.schema.json").read_text())


def _registry():
    """Every schema, under its $id and its file name (the commands' schemas refer to common.schema.json)."""
    registry = Registry()
    for path in SCHEMAS.glob("*.schema.json"):
        resource = Resource.from_contents(json.loads(path.read_text()))
        registry = registry.with_resources([(resource.contents["$id"], resource)])
    return registry


def validator(command):
    """A Draft 2020-12 validator of ``pptnc COMMAND --json``."""
    schema = _load(command)
    Draft202012Validator.check_schema(schema)
    return Draft202012Validator(schema, registry=_registry())


def _def_validator(name):
    """A validator of one definition of common.schema.json."""
    return Draft202012Validator({"$id": "https://pptnc-proof.invalid/schema/t.json",
                                 "$ref": f"common.schema.json#/$defs/{name}"}, registry=_registry())


def run(args, capsys):
    """Run the CLI in-process; return (exit code, parsed stdout)."""
    with pytest.raises(SystemExit) as done:
        main(args)
    return done.value.code, json.loads(capsys.readouterr().out)


def assert_valid(command, data):
    """Validate, reporting the first error with its path."""
    errors = sorted(validator(command).iter_errors(data), key=lambda e: list(e.absolute_path))
    assert not errors, f"{command}: {list(errors[0].absolute_path)}: {errors[0].message}"


def test_every_command_with_json_has_a_documented_schema():
    """One schema per command, each a valid Draft 2020-12 document with a title and a description."""
    assert sorted(p.name.split(".")[0] for p in SCHEMAS.glob("*.schema.json")) == sorted(COMMANDS + ("common",))
    for name in COMMANDS + ("common",):
        schema = _load(name)
        Draft202012Validator.check_schema(schema)
        assert schema["title"] and schema["description"]


def test_the_schema_words_are_the_evidence_vocabulary():
    """The schema's verdict and method enums are exactly pptnc_proof.evidence's."""
    defs = _load("common")["$defs"]
    assert defs["verdict"]["enum"] == [v.value for v in Verdict]
    assert defs["method"]["enum"] == [m.value for m in Method]
    assert defs["attribution"]["enum"] == [a.value for a in AttributionVerdict]
    mapped = _load("simulate")["$defs"]["output"]["properties"]["reference"]["properties"]["evidence_verdict"]["enum"]
    assert set(mapped) == {str(attribution_verdict(a)) for a in AttributionVerdict if attribution_verdict(a)}


def test_the_reference_object_of_simulate_has_teeth():
    """--reference's verdict is an attribution word (not 'settles': the start was replayed), its evidence verdict a
    Verdict word; a word outside either vocabulary is rejected."""
    schema = _load("simulate")["$defs"]["output"]["properties"]["reference"]
    v = Draft202012Validator({"$id": "https://pptnc-proof.invalid/schema/r.json", **schema}, registry=_registry())
    good = {"reference": {}, "verdict": "discretization", "evidence_verdict": "fails", "statement": "s"}
    v.validate(good)
    v.validate({**good, "verdict": "implementation settles, law does not"})
    for bad in ({**good, "verdict": "settles"}, {**good, "verdict": "the law's"}, {**good, "evidence_verdict": "agree"},
                {k: good[k] for k in good if k != "evidence_verdict"}):
        with pytest.raises(ValidationError):
            v.validate(bad)


def test_the_schemas_have_teeth():
    """A verdict word outside the vocabulary, a missing key and an unknown level status are rejected."""
    data = {"error": {"code": "x", "message": "y"}}
    assert_valid("check", data)
    with pytest.raises(ValidationError):
        validator("check").validate({"error": {"code": "x"}})
    step = {"equation": "(43)", "description": "", "method": "lemma", "holds_fraction": 1.0, "worst_margin": 0.0,
            "verdict": "holds-loose", "loose": True, "proof": "", "samples": 1}
    v = _def_validator("audit_step")
    with pytest.raises(ValidationError, match="holds-loose"):
        v.validate(step)
    v.validate({**step, "verdict": "holds"})
    level = _def_validator("level")
    good = {"status": "hold", "verdict": "holds", "method": "sampled", "ran": True, "fails": False, "words": "",
            "evidence": "", "reasons": [], "details": {}}
    level.validate(good)
    for bad in ({**good, "verdict": "valid"}, {**good, "status": "passed"}, {k: good[k] for k in good if k != "verdict"}):
        with pytest.raises(ValidationError):
            level.validate(bad)


@pytest.mark.parametrize("args", [["check", "no-such-scenario", "--json"], ["simulate", "no-such", "--json"],
                                  ["prove", "--json"], ["scenarios", "--json", "--no-such-option"]])
def test_errors_are_the_documented_error_object(args, capsys):
    """Bad input with --json: exit 2 and the common error object."""
    code, data = run(args, capsys)
    assert code == 2
    assert_valid(args[0], data)
    assert set(data) == {"error"}


def test_check_and_scenarios(capsys):
    """The cheap commands, in the quick loop: check (no simulation) and the scenario list."""
    code, data = run(["check", "paper-2dof-tuned", "--json", "--no-simulate"], capsys)
    assert code == 0
    assert_valid("check", data)
    assert data["ladder"]["empirical"]["verdict"] is None and data["ladder"]["hypotheses"]["verdict"] == "holds"
    code, data = run(["scenarios", "--json"], capsys)
    assert code == 0
    assert_valid("scenarios", data)


def test_a_violated_check(capsys):
    """A file whose hypotheses fail: exit 1, the level fails, its findings carry 'fails'."""
    code, data = run(["check", str(EXAMPLES_DIR / "broken_rho.toml"), "--json", "--no-simulate"], capsys)
    assert_valid("check", data)
    assert code == 1 and data["ladder"]["hypotheses"]["verdict"] == "fails"
    assert all(f["verdict"] == "fails" for f in data["violations"])


@pytest.fixture()
def short_file(tmp_path):
    """paper-2dof-tuned, 4.5 s simulated with the held scheme (tune), or a ±0.2 box (sweep)."""
    text = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()
    short = tmp_path / "short.toml"
    short.write_text(text.replace('name = "paper-2dof-tuned"', 'name = "short"').replace("duration = 10.0",
                     "duration = 4.5").replace('eta_update = "implicit"', 'eta_update = "held"'))
    tiny = tmp_path / "tiny.toml"
    tiny.write_text(text.replace("box_q = 1.0", "box_q = 0.2").replace("box_dq = 1.0", "box_dq = 0.2"))
    return short, tiny


def _slow_args(command, files, out):
    """The cheapest invocation of each simulating command (a few seconds to half a minute)."""
    short, tiny = files
    return {
        "lemmas": ["lemmas", "--json", "--samples", "10"],
        "prove": ["prove", "paper-2dof-tuned", "--json", "--timeout", "0.5"],
        "simulate": ["simulate", "paper-2dof-tuned", "--duration", "0.5", "--out", out, "--json"],
        "audit": ["audit", str(short), "--samples", "0", "--out", out, "--json"],
        "compare": ["compare", "paper-2dof-tuned", "--controllers", "sfsmc", "--duration", "1", "--out", out,
                    "--no-figures", "--json"],
        "fidelity": ["fidelity", "paper-2dof-tuned", "--samples", "0", "--duration", "4.2", "--periods", "none",
                     "--schemes", "implicit", "--h-min", "0.000625", "--out", out, "--json"],
        "tune": ["tune", str(short), "--target", "max-error-after-Tc=0.1deg", "--budget", "4", "--popsize", "4",
                 "--starts", "1", "--rounds", "1", "--workers", "1", "--out", out, "--json"],
        "sweep": ["sweep", str(tiny), "--grid", "Tc=4", "--grid", "rho=0.5,0.7", "--samples", "1", "--batch-size",
                  "1", "--duration", "0.5", "--workers", "1", "--no-plots", "--no-audit", "--out", out, "--json"],
    }[command]


@pytest.mark.slow
@pytest.mark.parametrize("command", ["lemmas", "prove", "simulate", "audit", "compare", "fidelity", "tune", "sweep"])
def test_simulating_commands(command, short_file, tmp_path, capsys):
    """Each command that simulates or solves, in its cheapest form, prints JSON valid against its schema."""
    code, data = run(_slow_args(command, short_file, str(tmp_path / "out")), capsys)
    assert code in (0, 1), data
    assert_valid(command, data)
