"""The reconstruction registry (pptnc_proof.input.reconstruction): contents, validation, lookups."""

import importlib
import tomllib

import pytest

from pptnc_proof.errors import InputError
from pptnc_proof.input.reconstruction import REGISTRY_FILE, SCHEMES, TAGS, load_registry, parse_equation_refs


def _resolve(reference):
    """The object named by ``module:qualname``."""
    module, qualname = reference.split(":")
    obj = importlib.import_module(module)
    for part in qualname.split("."):
        obj = getattr(obj, part)
    return obj


def test_every_code_reference_imports():
    """Each entry names where it is implemented, and every name exists."""
    for entry in load_registry().entries:
        for reference in entry.code:
            assert _resolve(reference) is not None, (entry.id, reference)


def test_the_reconstruction_is_covered():
    """Lemmas, plant, law, network, V, constants, (62), residual set, digital form and loop rules are all there."""
    registry = load_registry()
    numbers = registry.number_tags()
    for n in (3, 4, 5, 6, 7, 20, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 62, 64):
        assert n in numbers, n
    ids = {e.id for e in registry.entries}
    assert {"lemma3", "lemma4", "lemma5", "bound_power", "bound_sigma_hat", "bound_cubic_split",
            "bound_sigma_hat_cubed", "two_link_model", "eta_dot_sat", "rbf_network", "alpha", "beta",
            "gamma_required", "Lambda1", "Lambda2", "residual_set_62", "zoh", "sigma_hat_backward_euler",
            "eta_update_held", "per_joint_gains", "c2_cap"} <= ids
    assert {e.scheme for e in registry.entries if e.scheme} == {"held", "implicit", "explicit"}
    assert "T_c·γ_required/γ" in registry.entry("residual_set_62").formula


def test_tags_follow_the_surviving_text():
    """Λ1, Λ2, α, β, (25) are in the text; (28), (62), Δ̄ are reconstructions; the sat drive is the project's."""
    registry = load_registry()
    for entry_id in ("Lambda1", "Lambda2", "alpha", "beta", "e1", "plant", "lemma3"):
        assert registry.entry(entry_id).tag == "text", entry_id
    for entry_id in ("gamma_28", "final_62", "g_tau", "xi1_bar", "gamma_required", "lyapunov_V"):
        assert registry.entry(entry_id).tag == "recon", entry_id
    assert registry.entry("eta_dot_sat").tag == "project"
    assert registry.entry("gamma_28").tag_note == "(28) [recon]" and registry.entry("alpha").tag_note == "[text]"


def test_parse_equation_refs():
    """Single numbers, both dash styles, the paper's ``(25-37)`` and lists."""
    assert parse_equation_refs("eqs. (26)-(27), (36)–(37) and (64)") == [(26, 27), (36, 37), (64, 64)]
    assert parse_equation_refs("the scheme in (25-37)") == [(25, 37)]
    assert parse_equation_refs("no number (a + b) here") == []


def _write(tmp_path, mutate):
    """A copy of the shipped registry with one change, written as TOML."""
    import json

    data = tomllib.loads(REGISTRY_FILE.read_text(encoding="utf-8"))
    mutate(data)

    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return json.dumps(v, ensure_ascii=False)

    lines = ["[document]"] + [f"{k} = {value(v)}" for k, v in data["document"].items()]
    for kind in ("section", "entry", "finding"):
        for table in data.get(kind, []):
            lines += ["", f"[[{kind}]]"] + [f"{k} = {value(v)}" for k, v in table.items()]
    path = tmp_path / "registry.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _entry(data, entry_id):
    return next(e for e in data["entry"] if e["id"] == entry_id)


def test_an_unchanged_copy_loads(tmp_path):
    """The round trip of the test's writer is faithful (so the failures below are the mutations')."""
    assert load_registry(_write(tmp_path, lambda d: None)) == load_registry()


@pytest.mark.parametrize("mutate, message", [
    (lambda d: _entry(d, "xi1").update(tag="reconstructed"), "tag = 'reconstructed' is not one of"),
    (lambda d: _entry(d, "xi1").update(colour="red"), "unknown key(s) colour"),
    (lambda d: _entry(d, "xi1").pop("why"), "missing key 'why'"),
    (lambda d: _entry(d, "xi1").update(report="yes"), "report must be a bool"),
    (lambda d: _entry(d, "tau").update(id="xi1"), "duplicate entry id(s) xi1"),
    (lambda d: _entry(d, "tau").update(equation="(26)"), "(26) is given by both"),
    (lambda d: _entry(d, "e1").update(report=True), "only entries tagged recon or project"),
    (lambda d: _entry(d, "xi1").update(section="nowhere"), "section = 'nowhere'"),
    (lambda d: _entry(d, "xi1").update(applies="sometimes"), "applies = 'sometimes'"),
    (lambda d: _entry(d, "xi1").update(code=["no_colon"]), "code must list"),
    (lambda d: _entry(d, "eta_update_held").update(scheme="leapfrog"), "scheme = 'leapfrog'"),
    (lambda d: _entry(d, "xi1").update(scheme="implicit"), "scheme = 'implicit'"),
    (lambda d: _entry(d, "lemma3").pop("label"), "an unnumbered entry needs a label"),
    (lambda d: _entry(d, "xi1").update(equation="twenty-six"), "holds no equation number"),
])
def test_bad_registries_fail_with_one_line(tmp_path, mutate, message):
    """Every kind of malformed entry is an InputError naming the entry and the key."""
    with pytest.raises(InputError) as err:
        load_registry(_write(tmp_path, mutate))
    assert message in str(err.value) and "\n" not in str(err.value)


def test_known_schemes_and_tags():
    """The schema's vocabularies."""
    assert TAGS == ("text", "derived", "recon", "project")
    assert SCHEMES == ("held", "implicit", "explicit")
