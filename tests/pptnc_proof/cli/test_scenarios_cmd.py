"""``pptnc scenarios``: every bundled scenario, by the name other commands accept, in JSON and as a table."""

import json

import pytest

from pptnc_proof.cli import main
from pptnc_proof.input.scenarios import list_scenarios, resolve_scenario, unavailable_reason


def _run(args, capsys):
    with pytest.raises(SystemExit) as done:
        main(args)
    out = capsys.readouterr()
    return done.value.code, out.out, out.err


def test_json_lists_every_bundled_scenario_with_its_description(capsys):
    """--json: a list of {name, description, path} matching list_scenarios(), exit 0, each name resolvable and
    each path the file behind the name."""
    from pathlib import Path

    from pptnc_proof.input.params import load_scenario

    code, out, _ = _run(["scenarios", "--json"], capsys)
    rows = json.loads(out)
    assert code == 0 and [(r["name"], r["description"]) for r in rows] == list_scenarios()
    for row in rows:
        assert Path(row["path"]).is_file()
        if not unavailable_reason(row["name"]):  # a robot scenario loads only with the optional extra [robots]
            assert load_scenario(row["path"]).name == row["name"]
    assert not any(row["name"].startswith("broken") for row in rows)
    for row in rows:
        if not unavailable_reason(row["name"]):  # a robot scenario needs the optional extra [robots]
            assert resolve_scenario(row["name"]).name == row["name"]


def test_table_shows_each_name(capsys):
    """Without --json: a table with every name (descriptions may wrap)."""
    code, out, _ = _run(["scenarios"], capsys)
    assert code == 0 and "Bundled scenarios" in out
    for name, _ in list_scenarios():
        assert name in out
