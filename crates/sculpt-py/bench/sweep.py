"""Sweep throughput on the bundled sweep (scenarios/sweeps/advice-speedup.ron):

- serial: one process, one job (``sculpt.sweep.run_shard``, jobs=1);
- the local pool: ``sculpt.sweep.run(backend="local")``, one process per core;
- Ray: ``sculpt.sweep.run(backend="ray")`` on a local cluster of the same
  cores, and its per-run overhead against the serial in-process loop.

    python crates/sculpt-py/bench/sweep.py [--seeds N] [--repeat R] [--no-ray]

Each measurement is the median of R repeats (fresh records folders), in runs
per second; prints one JSON object. Ray's start-up (``ray.init``) is outside
the timing; its task submission and scheduling are inside.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import tempfile
import time

import sculpt.sweep

BUNDLED = os.path.join(os.path.dirname(__file__), "..", "..", "..", "scenarios", "sweeps", "advice-speedup.ron")


def timed(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        out = tempfile.mkdtemp(prefix="sculpt-sweep-bench-")
        try:
            t = time.perf_counter()
            fn(out)
            times.append(time.perf_counter() - t)
        finally:
            shutil.rmtree(out, ignore_errors=True)
    return statistics.median(times)


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--seeds", type=int, default=100)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--no-ray", action="store_true")
    a = p.parse_args()
    cores = os.cpu_count() or 1
    runs = sculpt.sweep.manifest(BUNDLED, seeds=a.seeds)["keys"]
    # Warm the bundled scenarios' first load (the cache) outside the timing.
    sculpt.sweep.run_shard(BUNDLED, tempfile.mkdtemp(), (1, 1), seeds=1)
    serial = timed(lambda out: sculpt.sweep.run_shard(BUNDLED, out, (1, 1), seeds=a.seeds, jobs=1), a.repeat)
    pool = timed(lambda out: sculpt.sweep.run(BUNDLED, out, backend="local", shards=cores, seeds=a.seeds), a.repeat)
    result = {
        "runs": runs,
        "cores": cores,
        "serial_runs_per_s": round(runs / serial, 1),
        "local_pool_runs_per_s": round(runs / pool, 1),
        "local_pool_speedup": round(serial / pool, 2),
    }
    if not a.no_ray:
        try:
            import ray
        except ImportError:
            result["ray"] = "not installed (pip install ray)"
        else:
            ray.init(num_cpus=cores, include_dashboard=False, log_to_driver=False)
            # One task, one shard: the whole sweep through Ray on one CPU,
            # against the same loop in this process.
            one = timed(lambda out: sculpt.sweep.run(BUNDLED, out, backend="ray", shards=1, seeds=a.seeds), a.repeat)
            many = timed(lambda out: sculpt.sweep.run(BUNDLED, out, backend="ray", shards=cores, seeds=a.seeds), a.repeat)
            ray.shutdown()
            result["ray_runs_per_s"] = round(runs / many, 1)
            result["ray_speedup"] = round(serial / many, 2)
            result["ray_overhead_per_run_ms"] = round((one - serial) / runs * 1e3, 4)
            result["ray_one_task_s"] = round(one, 3)
            result["serial_s"] = round(serial, 3)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
