"""Scenario files from Python: load, parse, bundled, replay, errors."""

from __future__ import annotations

import json
import os
import pathlib
import subprocess

import pytest

import sculpt

from conftest import ROOT, in_ci

ROUTE_A = ["start", "hall-n", "hall-e", "target"]
ROUTE_B = ["start", "west-office", "hall-w", "hall-s", "target"]
ROUTE_C = ["start", "west-office", "hall-n", "hall-e", "target"]


def test_load_and_bundled_are_the_same_scenario(paper):
    loaded = sculpt.Scenario.load(ROOT / "scenarios" / "paper.ron")
    assert loaded.name == paper.name == "paper"
    assert loaded.via_points == paper.via_points
    assert loaded.pairs == paper.pairs
    assert len(paper.via_points) == 22 and len(paper.pairs) == 134
    assert paper.start == "start"
    assert pathlib.Path(sculpt.bundled_path("paper")).is_file()


def test_replay_is_the_json_report_with_the_papers_phases(paper):
    report = paper.replay()
    assert report["schema_version"] == 2
    assert report["scenario"] == "paper"
    phases = {p["label"]: p for p in report["phases"]}
    assert phases["a"]["greedy_path"] == ROUTE_A
    assert phases["b"]["greedy_path"] == ROUTE_B
    assert phases["c"]["greedy_path"] == ROUTE_C
    assert phases["c"]["end"] == {"kind": "goal"}
    assert report["passed"] is True


def _xtask() -> pathlib.Path | None:
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    exe = target / "debug" / "xtask"
    return exe if exe.is_file() else None


def test_replay_equals_what_cargo_xtask_run_json_writes(paper, tmp_path):
    exe = _xtask()
    if exe is None:
        if in_ci():
            pytest.fail("CI=true but target/debug/xtask is not built (cargo test builds it)")
        pytest.skip("target/debug/xtask is not built: run `cargo build -p xtask` to compare")
    out = tmp_path / "out.json"
    subprocess.run(
        [str(exe), "run", "--json", str(out), str(ROOT / "scenarios" / "paper.ron")],
        check=True,
        capture_output=True,
        cwd=ROOT,
    )
    cli = json.loads(out.read_text())
    mine = sculpt.Scenario.load(ROOT / "scenarios" / "paper.ron").replay()
    assert isinstance(cli, list) and len(cli) == 1
    assert mine == cli[0]


def test_a_parse_error_names_the_place():
    with pytest.raises(sculpt.ScenarioError) as e:
        sculpt.Scenario.parse('Scenario(\n    name: 1,\n)', path="broken.ron")
    err = e.value
    assert isinstance(err, ValueError)
    assert err.path == "broken.ron"
    # The parser stops after `name:`, before the value (column 10).
    assert (err.line, err.column) == (2, 10)
    assert str(err).startswith("broken.ron:2:10: ")
    assert err.message == str(err)


def test_an_unknown_via_point_in_a_file_is_located_with_a_hint(tmp_path):
    text = (ROOT / "scenarios" / "paper.ron").read_text().replace(
        'start: "start"', 'start: "strat"'
    )
    assert "strat" in text
    bad = tmp_path / "paper.ron"
    bad.write_text(text)
    with pytest.raises(sculpt.ScenarioError) as e:
        sculpt.Scenario.parse(text, path=ROOT / "scenarios" / "bad.ron")
    assert e.value.line is not None and e.value.column is not None
    assert "strat" in str(e.value) and "start" in str(e.value)


def test_a_missing_file_is_a_scenario_error_with_its_path(tmp_path):
    missing = tmp_path / "nope.ron"
    with pytest.raises(sculpt.ScenarioError) as e:
        sculpt.Scenario.load(missing)
    assert e.value.path == str(missing)
    assert e.value.line is None and e.value.column is None
    assert "no such scenario file" in str(e.value)


def test_an_unknown_bundled_name_lists_the_bundled_ones():
    with pytest.raises(ValueError, match="paper, adversarial, turtlebot3, generated"):
        sculpt.Scenario.bundled("papr")
