"""reproduce_paper from Python is the Rust experiment's data, and the long
calls release the GIL."""

from __future__ import annotations

import threading
import time

import sculpt


def test_reproduce_paper_returns_the_claims_and_scale_table():
    run = sculpt.reproduce_paper(seeds=3)
    assert run["config"]["budget"]["seeds"] == 3
    ids = {c["id"] for c in run["claims"]}
    assert {"best_path_by_value", "bounds_keep_c_loop_free", "speedup_executions"} <= ids
    verdicts = {c["verdict"] for c in run["claims"]}
    assert verdicts <= {"yes", "no", "inconclusive", "not_testable"}
    loop = next(c for c in run["claims"] if c["id"] == "loop_without_bounds")
    assert loop["verdict"] == "yes"
    assert [r["id"] for r in run["scale_table"]][0] == "best_path_by_value"


def test_learning_runs_with_the_gil_released(paper):
    # One long call into Rust (many sweeps) while another Python thread
    # counts: had the call held the GIL, the counter could not run during
    # it at all.
    ticks = 0
    stop = threading.Event()

    def count():
        nonlocal ticks
        while not stop.is_set():
            ticks += 1

    l = sculpt.Learner(paper)
    counter = threading.Thread(target=count)
    counter.start()
    time.sleep(0.02)
    before = ticks
    t0 = time.perf_counter()
    l.sweep(100_000)
    spent = time.perf_counter() - t0
    during = ticks - before
    stop.set()
    counter.join()
    assert spent > 0.05, spent
    assert during > 10_000, (during, spent)
