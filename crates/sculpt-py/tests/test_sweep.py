"""sculpt.sweep: the local pool and Ray give the serial merge byte for byte,
a Ray worker killed mid-task is retried without a lost or doubled record,
the Indexed Job command of docs/sweeps.md runs a sweep, errors are typed."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import threading
import time

import pytest

import sculpt
import sculpt.sweep
from conftest import ROOT, in_ci

BUNDLED = str(ROOT / "scenarios" / "sweeps" / "advice-speedup.ron")


def serial(tmp_path, seeds):
    out = tmp_path / "serial"
    rep = sculpt.sweep.run_shard(BUNDLED, out, (1, 1), seeds=seeds, jobs=1)
    assert rep["ran"] == rep["keys"] == 14 * seeds
    return sculpt.sweep.merge(out, tmp_path / "serial.json"), (tmp_path / "serial.json").read_bytes()


def test_the_manifest_and_the_bundled_copy():
    m = sculpt.sweep.manifest(BUNDLED)
    assert m["keys"] == 14000
    assert m["manifest"]["name"] == "advice-speedup"
    assert [s["name"] for s in m["manifest"]["scenarios"]] == ["paper", "turtlebot3", "generated"]
    # The installed package carries the same sweep (and its scenarios).
    copy = sculpt.sweep.bundled()
    assert open(copy).read() == open(BUNDLED).read()
    assert sculpt.sweep.manifest(copy, seeds=3)["keys"] == 42


def test_the_local_pool_gives_the_serial_bytes(tmp_path):
    merged, want = serial(tmp_path, 4)
    out = tmp_path / "pool"
    rep = sculpt.sweep.run(BUNDLED, out, backend="local", shards=3, seeds=4)
    assert (rep["shards"], rep["keys"], rep["ran"], rep["failed"]) == (3, 56, 56, 0)
    got = sculpt.sweep.merge(out, tmp_path / "pool.json")
    assert (tmp_path / "pool.json").read_bytes() == want
    assert got == merged
    # The summary: per world and R, each schedule against "none".
    groups = {(g["scenario"], g["final_reward"]): g for g in merged["speed"]}
    assert len(groups) == 6
    paper = groups[("paper", 1.0)]
    assert [c["schedule"] for c in paper["conditions"]] == ["none", "optimal", "tuning"]
    assert [p["comparison"]["other"] for p in paper["comparisons"]] == ["optimal", "tuning"]
    assert all(p["verdict"] in ("yes", "no", "inconclusive", "not testable") for p in paper["comparisons"])
    # A second run resumes: nothing to do.
    again = sculpt.sweep.run(BUNDLED, out, backend="local", shards=2, seeds=4)
    assert (again["ran"], again["skipped"]) == (0, 56)


def test_errors_are_typed(tmp_path):
    bad = tmp_path / "bad.ron"
    bad.write_text('Sweep(name: "x", scenarios: [], seeds: Range(0, 2), schedules: [Schedule(name: "a")])')
    with pytest.raises(sculpt.SweepError) as e:
        sculpt.sweep.run(bad, tmp_path / "o")
    assert e.value.kind == "invalid" and "no scenarios" in str(e.value) and ":1:" in str(e.value)
    with pytest.raises(sculpt.SweepError) as e:
        sculpt.sweep.run_shard(BUNDLED, tmp_path / "o", (4, 3), seeds=1)
    assert e.value.kind == "shard"
    with pytest.raises(ValueError):
        sculpt.sweep.run(BUNDLED, tmp_path / "o", backend="slurm", seeds=1)
    with pytest.raises(ValueError):
        sculpt.sweep.run(BUNDLED, tmp_path / "o", seeds=0)
    sculpt.sweep.run_shard(BUNDLED, tmp_path / "part", (1, 2), seeds=1)
    with pytest.raises(sculpt.SweepError) as e:
        sculpt.sweep.merge(tmp_path / "part")
    assert e.value.kind == "incomplete" and "keys missing" in str(e.value)
    with pytest.raises(sculpt.SweepError) as e:
        sculpt.sweep.run_shard(BUNDLED, tmp_path / "part", (2, 2), seeds=2)
    assert e.value.kind == "other-sweep"


def test_the_indexed_job_command_of_the_docs_runs_a_sweep(tmp_path):
    docs = (ROOT / "docs" / "sweeps.md").read_text()
    command = re.search(r'command: \["sh", "-c", "(.*)"\]', docs).group(1).replace('\\"', '"')
    assert "JOB_COMPLETION_INDEX + 1" in command
    _, want = serial(tmp_path, 2)
    out = tmp_path / "k8s"
    bindir = tmp_path / "bin"
    bindir.mkdir()
    # The image's python3 is this interpreter (with sculpt installed).
    (bindir / "python3").write_text(f'#!/bin/sh\nexec "{sys.executable}" "$@"\n')
    (bindir / "python3").chmod(0o755)
    for index in range(3):
        env = dict(os.environ, JOB_COMPLETION_INDEX=str(index), SWEEP=BUNDLED, OUT=str(out), SHARDS="3",
                   PATH=f"{bindir}{os.pathsep}{os.environ['PATH']}")
        # The command with the quick look's --seeds, as one would test it.
        r = subprocess.run(["sh", "-c", command + " --seeds 2"], env=env, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        assert f"shard {index + 1}/3" in r.stdout
    r = subprocess.run([sys.executable, "-m", "sculpt.sweep", "merge", str(out), "--out", str(tmp_path / "k8s.json")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "k8s.json").read_bytes() == want
    r = subprocess.run([sys.executable, "-m", "sculpt.sweep", "merge", str(tmp_path), "--out", str(tmp_path / "x.json")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "sweep.json" in r.stderr


def ray_or_skip():
    try:
        import ray  # noqa: F401
    except ImportError:
        if in_ci():
            pytest.fail("ray is not installed: .ci/run installs it, and with CI=true the Ray tests must run")
        pytest.skip("ray is not installed (pip install ray): the Ray backend tests are skipped")
    import ray

    return ray


@pytest.fixture(scope="module")
def ray_cluster():
    ray = ray_or_skip()
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def test_ray_gives_the_serial_bytes(tmp_path, ray_cluster):
    _, want = serial(tmp_path, 3)
    out = tmp_path / "ray"
    rep = sculpt.sweep.run(BUNDLED, out, backend="ray", shards=3, seeds=3)
    assert (rep["shards"], rep["ran"], rep["failed"]) == (3, 42, 0)
    sculpt.sweep.merge(out, tmp_path / "ray.json")
    assert (tmp_path / "ray.json").read_bytes() == want


def shard_workers():
    """PIDs of Ray workers running a shard task (their title is the task's)."""
    pids = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/cmdline", "rb") as f:
                    if f.read().startswith(b"ray::_shard_task"):
                        pids.append(int(d))
            except OSError:
                pass
    return pids


def test_a_ray_worker_killed_mid_task_is_retried_and_the_merge_is_exact(tmp_path, ray_cluster):
    seeds = 60
    _, want = serial(tmp_path, seeds)
    out = tmp_path / "killed"
    result = {}

    def drive():
        result["report"] = sculpt.sweep.run(BUNDLED, out, backend="ray", shards=2, seeds=seeds)

    t = threading.Thread(target=drive)
    t.start()
    killed = None
    deadline = time.time() + 120
    while killed is None and time.time() < deadline and t.is_alive():
        records = out / "records"
        n = len(os.listdir(records)) if records.exists() else 0
        if n >= 40:
            pids = shard_workers()
            if pids:
                killed = pids[0]
                os.kill(killed, signal.SIGKILL)
        time.sleep(0.01)
    t.join(timeout=300)
    assert killed is not None, "no shard worker was seen running"
    rep = result["report"]
    # The retried task found its records of the first attempt and skipped them.
    assert rep["skipped"] > 0, rep
    assert rep["ran"] + rep["skipped"] == rep["keys"] == 14 * seeds
    assert not [f for f in os.listdir(out / "records") if not f.endswith(".json")]
    sculpt.sweep.merge(out, tmp_path / "killed.json")
    assert (tmp_path / "killed.json").read_bytes() == want
