"""Bundled scenarios by name, any TOML file by path; an unknown name says what it might have been."""

import pytest

from pptnc_proof.errors import InputError
from pptnc_proof.input.scenarios import EXAMPLES_DIR, list_scenarios, resolve_scenario, scenario_path

TUNED = (EXAMPLES_DIR / "paper_2dof_tuned.toml").read_text()


def test_list_scenarios_names_every_bundled_file_but_the_broken_ones():
    """Every ``examples/*.toml`` except ``broken_*`` is listed, by its dashed name, sorted, with its description."""
    rows = list_scenarios()
    names = [name for name, _ in rows]
    files = sorted(p.stem.replace("_", "-") for p in EXAMPLES_DIR.glob("*.toml") if not p.stem.startswith("broken"))
    assert names == files == sorted(names)
    assert "paper-2dof" in names and not any(name.startswith("broken") for name in names)
    assert all(description for _, description in rows)


def test_scenario_path_maps_a_name_to_its_bundled_file():
    """``paper-2dof-tuned`` is ``examples/paper_2dof_tuned.toml``."""
    assert scenario_path("paper-2dof-tuned") == EXAMPLES_DIR / "paper_2dof_tuned.toml"


def test_scenario_path_keeps_a_path(tmp_path):
    """A ``.toml`` path, an existing file or anything with a slash is returned as a path (not looked up)."""
    missing = tmp_path / "not-there.toml"
    assert scenario_path(missing) == missing
    assert scenario_path("sub/paper-2dof") .as_posix() == "sub/paper-2dof"


def test_unknown_name_suggests_the_nearest_bundled_one():
    """A misspelt name is an InputError (code unknown-scenario) that names the closest bundled scenario."""
    with pytest.raises(InputError) as info:
        scenario_path("paper-2dof-tunned")
    assert info.value.code == "unknown-scenario" and "'paper-2dof-tuned'" in info.value.message


def test_resolve_by_name_uses_the_dashed_name():
    """A bundled scenario resolved by name is called by that name (the file stem would be paper_2dof)."""
    scenario = resolve_scenario("paper-2dof")
    assert scenario.name == "paper-2dof" and scenario.controller.Tc == 4.0


def test_resolve_by_path_reads_that_file(tmp_path):
    """A scenario given by path is the file's content: a changed Tc is seen, and the bundled one is untouched."""
    path = tmp_path / "mine.toml"
    path.write_text(TUNED.replace("Tc = 4.0", "Tc = 6.5"))
    assert "Tc = 4.0" in TUNED
    assert resolve_scenario(path).controller.Tc == 6.5
    assert resolve_scenario(str(path)).controller.Tc == 6.5
    assert resolve_scenario("paper-2dof-tuned").controller.Tc == 4.0
