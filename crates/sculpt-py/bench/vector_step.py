"""Steps per second of sculpt's native batched environment against
Gymnasium's SyncVectorEnv of the single environment, in one run.

    python crates/sculpt-py/bench/vector_step.py [--num-envs 1024] [--seconds 5] [--quick]

Uses gymnasium.utils.performance.benchmark_vector_step (random actions over
the whole action space, so some are invalid and cost a step, as in any
masked-action environment). Absolute numbers depend on the machine; the
ratio is the figure. Not a test: CI runs it with --quick so it keeps
working.
"""

from __future__ import annotations

import argparse
import json
import os

import gymnasium as gym
from gymnasium.utils.performance import benchmark_vector_step

import sculpt  # noqa: F401  (registers the ids)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--num-envs", type=int, default=1024)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--env", default="sculpt/Paper-v0")
    ap.add_argument("--quick", action="store_true", help="1 s each, 64 environments")
    args = ap.parse_args()
    n, secs = (64, 1.0) if args.quick else (args.num_envs, args.seconds)
    native = gym.make_vec(args.env, num_envs=n, vectorization_mode="vector_entry_point")
    sync = gym.make_vec(args.env, num_envs=n, vectorization_mode="sync")
    fast = benchmark_vector_step(native, target_duration=secs, seed=0)
    slow = benchmark_vector_step(sync, target_duration=secs, seed=0)
    print(
        json.dumps(
            {
                "env": args.env,
                "num_envs": n,
                "cores": os.cpu_count(),
                "native_steps_per_second": round(fast),
                "sync_steps_per_second": round(slow),
                "ratio": round(fast / slow, 1),
            }
        )
    )


if __name__ == "__main__":
    main()
