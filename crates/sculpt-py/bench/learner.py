"""The binding's overhead: the paper world's learner from Python — a fresh
learner, converged, advised with advice 1, converged again — against the
same sequence in Rust (`cargo bench -p sculpt-scenario --bench learner`).

    python crates/sculpt-py/bench/learner.py

Prints the median of 7 repeats of a timeit loop, in milliseconds per call.
"""

from __future__ import annotations

import json
import statistics
import timeit

import sculpt


def main() -> None:
    s = sculpt.Scenario.bundled("paper")

    def call() -> None:
        l = sculpt.Learner(s)
        l.run()
        l.advise(pair=("start", "west-office"))
        l.run()

    n = 50
    times = [t / n * 1e3 for t in timeit.repeat(call, number=n, repeat=7)]
    print(json.dumps({"median_ms": round(statistics.median(times), 4), "min_ms": round(min(times), 4)}))


if __name__ == "__main__":
    main()
