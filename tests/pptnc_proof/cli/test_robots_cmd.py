"""``pptnc robots``: every example-robot-data arm, loaded as published, as JSON and as a table."""

import json

import pytest

from pptnc_proof.cli import main
from pptnc_proof.input import robots
from pptnc_proof.input.robots import ROBOTS

needs_robots = pytest.mark.skipif(robots.robots_dir() is None,
                                  reason="example-robot-data is not installed (optional extra [robots])")


def _run(args, capsys):
    with pytest.raises(SystemExit) as done:
        main(args)
    out = capsys.readouterr()
    return done.value.code, out.out, out.err


@needs_robots
def test_json_lists_every_arm_with_what_it_states(capsys):
    """--json: one row per registry arm, in order; the panda loads with 7 joints, the double pendulum does not."""
    code, out, _ = _run(["robots", "--json", "--samples", "5"], capsys)
    rows = {row["name"]: row for row in json.loads(out)}
    assert code == 0 and list(rows) == list(ROBOTS)
    assert rows["panda"]["loads"] and len(rows["panda"]["joints"]) == 7 and rows["panda"]["armature"] == "none (zero)"
    assert not rows["double_pendulum"]["loads"] and "effort" in rows["double_pendulum"]["reason"]


@pytest.mark.slow
@needs_robots
def test_table_names_each_arm_and_each_refusal(capsys):
    code, out, _ = _run(["robots", "--samples", "5"], capsys)
    assert code == 0 and "[arm] robot" in " ".join(out.split())  # the header wraps at spaces
    for name in ROBOTS:
        assert name in out
    assert "no: the URDF gives no usable effort limit" in out


def test_without_the_package_exit_2_with_the_install_line(monkeypatch, capsys):
    monkeypatch.setattr(robots, "robots_dir", lambda: None)
    code, out, err = _run(["robots"], capsys)
    assert code == 2 and 'pip install -e ".[robots]"' in out + err


def test_bad_samples_exit_2(capsys):
    if robots.robots_dir() is None:
        pytest.skip("example-robot-data is not installed (optional extra [robots])")
    code, out, err = _run(["robots", "--samples", "0"], capsys)
    assert code == 2 and "--samples" in out + err
