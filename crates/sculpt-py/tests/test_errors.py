"""sculpt's exceptions cross processes: they pickle with their fields, and
an error raised in a process-pool worker or a Ray task reaches the parent
as itself."""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import pickle

import pytest

import sculpt
from sculpt.errors import ScenarioError, SweepError

from test_sweep import ray_cluster  # noqa: F401  (the fixture)

BROKEN = 'Scenario(\n    name: 1,\n)'


def parse_broken(_: int = 0) -> None:
    sculpt.Scenario.parse(BROKEN, path="broken.ron")


def load_missing_sweep(_: int = 0) -> None:
    sculpt.sweep.manifest("no-such-sweep.ron")


def _fields(e: ScenarioError) -> tuple:
    return (type(e), e.message, e.path, e.line, e.column, e.kind, e.problem, str(e))


def test_a_scenario_error_pickles_with_its_place_and_kind():
    with pytest.raises(ScenarioError) as caught:
        parse_broken()
    e = caught.value
    assert e.__class__.__module__ == "sculpt.errors" and sculpt.ScenarioError is ScenarioError
    assert (e.path, e.line, e.column, e.kind, e.problem) == ("broken.ron", 2, 10, "syntax", None)
    back = pickle.loads(pickle.dumps(e))
    assert _fields(back) == _fields(e) and isinstance(back, ValueError)


def test_an_invalid_scenario_names_its_problem(root):
    text = (root / "scenarios" / "paper.ron").read_text().replace(
        'start: "start"', 'start: "strat"'
    )
    with pytest.raises(ScenarioError) as caught:
        sculpt.Scenario.parse(text, path=root / "scenarios" / "bad.ron")
    assert (caught.value.kind, caught.value.problem) == ("invalid", "unknown-name")
    with pytest.raises(ScenarioError) as caught:
        sculpt.Scenario.load(root / "no-such.ron")
    assert (caught.value.kind, caught.value.line) == ("missing", None)


def test_a_sweep_error_pickles_with_its_kind():
    with pytest.raises(SweepError) as caught:
        load_missing_sweep()
    e = caught.value
    assert e.kind == "read" and isinstance(e, RuntimeError)
    back = pickle.loads(pickle.dumps(e))
    assert (type(back), back.kind, str(back)) == (SweepError, "read", str(e))


@pytest.mark.parametrize("method", ["spawn", "fork"])
def test_errors_cross_a_process_pool(method):
    ctx = multiprocessing.get_context(method)
    with concurrent.futures.ProcessPoolExecutor(1, mp_context=ctx) as pool:
        with pytest.raises(ScenarioError) as caught:
            pool.submit(parse_broken).result()
        assert (caught.value.line, caught.value.column, caught.value.kind) == (2, 10, "syntax")
        with pytest.raises(SweepError) as caught:
            pool.submit(load_missing_sweep).result()
        assert caught.value.kind == "read"


def test_errors_cross_a_ray_task(ray_cluster):  # noqa: F811
    ray = ray_cluster

    # Self-contained: a Ray worker cannot import this test module.
    @ray.remote
    def task():
        import sculpt

        sculpt.Scenario.parse("Scenario(\n    name: 1,\n)", path="broken.ron")

    with pytest.raises(ScenarioError) as caught:
        ray.get(task.remote())
    assert (caught.value.path, caught.value.line, caught.value.kind) == ("broken.ron", 2, "syntax")
