"""Sweeps of sculpt runs on existing engines: this machine's processes or Ray.

A sweep file (docs/sweeps.md) lists scenarios × seeds × final rewards ×
advice schedules; every run has a key and a stable hash, and shard ``I/N``
(1-based) runs the keys whose ``hash mod N + 1`` is ``I``. Each run leaves
one record, written whole, in the records folder ``out``; a rerun skips the
records present (resume), so an engine that retries a task loses nothing.
:func:`merge` checks every key is recorded exactly once and summarises the
sweep with the learning-speed statistics; its bytes are the same whatever
ran the shards (``cargo xtask sweep`` / ``merge`` included).

The runs themselves are the Rust code (``sculpt._sculpt.sweep_shard``) with
the GIL released; this module only starts them.

>>> import sculpt.sweep                                    # doctest: +SKIP
>>> sculpt.sweep.run(sculpt.sweep.bundled(), "target/sweep", seeds=20)
>>> merged = sculpt.sweep.merge("target/sweep", "target/sweep.json")

Command line (the same arguments as ``cargo xtask sweep`` and ``merge``)::

    python3 -m sculpt.sweep run FILE --out DIR [--shard I/N] [--seeds N]
        [--backend local|ray] [--shards K] [--address ADDR] [--jobs J]
    python3 -m sculpt.sweep merge DIR --out FILE
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from typing import Any

from . import _sculpt
from .errors import SweepError

__all__ = ["SweepError", "bundled", "manifest", "merge", "run", "run_shard"]


def bundled(name: str = "advice-speedup") -> str:
    """The path of a bundled sweep file (written out with the scenarios it names)."""
    return _sculpt.bundled_sweep_path(name)


def manifest(path: str | os.PathLike[str], seeds: int | None = None) -> dict[str, Any]:
    """The sweep's manifest (what ``sweep.json`` holds) and its number of keys:
    ``{"manifest": {...}, "keys": n}``. Raises :class:`SweepError` for a bad file."""
    return _sculpt.sweep_manifest(os.fspath(path), seeds)


def run_shard(
    path: str | os.PathLike[str],
    out: str | os.PathLike[str],
    shard: tuple[int, int] = (1, 1),
    seeds: int | None = None,
    jobs: int = 1,
) -> dict[str, int]:
    """Runs shard ``(I, N)`` (1-based) of the sweep in this process, ``jobs``
    runs at a time, into the records folder ``out``. Returns
    ``{"keys", "ran", "skipped", "failed"}``."""
    index, count = shard
    return _sculpt.sweep_shard(os.fspath(path), os.fspath(out), index, count, seeds, jobs)


def _shard_task(path: str, out: str, index: int, count: int, seeds: int | None) -> dict[str, int]:
    # A top-level function: picklable for process pools and Ray workers.
    return _sculpt.sweep_shard(path, out, index, count, seeds, 1)


def _total(reports: list[dict[str, int]]) -> dict[str, int]:
    out = {"shards": len(reports), "keys": 0, "ran": 0, "skipped": 0, "failed": 0}
    for r in reports:
        for k in ("keys", "ran", "skipped", "failed"):
            out[k] += r[k]
    return out


def run(
    path: str | os.PathLike[str],
    out: str | os.PathLike[str],
    backend: str = "local",
    shards: int | None = None,
    address: str | None = None,
    seeds: int | None = None,
) -> dict[str, int]:
    """Runs the whole sweep into ``out`` on an engine, one shard per worker.

    ``backend="local"`` (the default): a process pool on this machine,
    ``shards`` processes (default: the cores; started with ``spawn``).
    ``backend="ray"``: one Ray task per shard (``num_cpus=1``,
    ``max_retries=3``) on the cluster at ``address`` (``ray.init(address=...)``
    unless Ray is already initialised); ``shards`` defaults to the cluster's
    CPUs. The tasks write their records into ``out`` where they run, so
    ``out`` must be a filesystem every node sees; a retried task resumes.

    ``seeds=N`` keeps the first N seeds of the file (a sweep of its own: use
    its own folder). Returns the totals ``{"shards", "keys", "ran",
    "skipped", "failed"}``. Raises :class:`SweepError` (bad file, another
    sweep's folder, a write failure) and ``ValueError`` (bad arguments).
    """
    path, out = os.path.abspath(os.fspath(path)), os.path.abspath(os.fspath(out))
    manifest(path, seeds)  # a bad file fails here, before any worker starts
    if backend == "local":
        n = shards or os.cpu_count() or 1
        if n < 1:
            raise ValueError(f"shards must be at least 1, got {n}")
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=n, mp_context=ctx) as pool:
            futures = [pool.submit(_shard_task, path, out, i, n, seeds) for i in range(1, n + 1)]
            return _total([f.result() for f in futures])
    if backend == "ray":
        import ray  # an optional dependency: pip install ray

        if not ray.is_initialized():
            ray.init(address=address)
        n = shards or max(1, int(ray.cluster_resources().get("CPU", 1)))
        if n < 1:
            raise ValueError(f"shards must be at least 1, got {n}")
        task = ray.remote(num_cpus=1, max_retries=3)(_shard_task)
        refs = [task.remote(path, out, i, n, seeds) for i in range(1, n + 1)]
        return _total(ray.get(refs))
    raise ValueError(f"backend must be \"local\" or \"ray\", got {backend!r}")


def merge(out: str | os.PathLike[str], file: str | os.PathLike[str] | None = None) -> dict[str, Any]:
    """Merges the records folder ``out`` (every key exactly once, sorted by key,
    with the summary); writes the merged JSON to ``file`` if given (the same
    bytes as ``cargo xtask merge``) and returns it as a dict. Raises
    :class:`SweepError` naming up to 10 missing or duplicate keys."""
    text = _sculpt.sweep_merge(os.fspath(out), None if file is None else os.fspath(file))
    return json.loads(text)


def _main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python3 -m sculpt.sweep", description="Sweeps of sculpt runs (docs/sweeps.md).")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", aliases=["sweep"], help="run a sweep file (or one shard) into a records folder")
    r.add_argument("file")
    r.add_argument("--out", required=True)
    r.add_argument("--shard", help="run shard I/N only (1-based), in this process")
    r.add_argument("--seeds", type=int)
    r.add_argument("--jobs", type=int, default=1, help="runs at a time with --shard (default 1)")
    r.add_argument("--backend", choices=["local", "ray"], default="local")
    r.add_argument("--shards", type=int)
    r.add_argument("--address")
    m = sub.add_parser("merge", help="merge a records folder")
    m.add_argument("dir")
    m.add_argument("--out", required=True)
    a = p.parse_args(argv)
    try:
        if a.command == "merge":
            merged = merge(a.dir, a.out)
            print(f"merge {merged['sweep']['name']}: {merged['runs']} records ({merged['failed']} failed) -> {a.out}")
            return 0
        if a.shard is not None:
            try:
                i, n = (int(x) for x in a.shard.split("/"))
            except ValueError:
                print(f"error: --shard {a.shard!r}: expected I/N, e.g. --shard 1/4 (1-based)", file=sys.stderr)
                return 2
            rep = run_shard(a.file, a.out, (i, n), a.seeds, a.jobs)
            print(f"sweep: shard {i}/{n}: {rep['keys']} keys, {rep['ran']} ran ({rep['failed']} failed, recorded), {rep['skipped']} already recorded -> {a.out}")
        else:
            rep = run(a.file, a.out, a.backend, a.shards, a.address, a.seeds)
            print(f"sweep: {rep['shards']} shards on {a.backend}: {rep['keys']} keys, {rep['ran']} ran ({rep['failed']} failed, recorded), {rep['skipped']} already recorded -> {a.out}")
        return 0
    except SweepError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1 if getattr(e, "kind", "") in ("write", "incomplete") else 2
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(_main())
