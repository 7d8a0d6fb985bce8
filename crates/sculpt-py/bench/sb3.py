"""SB3 on environments stepped in Rust (``sculpt.sb3.SculptVecEnv``) against
SB3's ``DummyVecEnv`` of the Gymnasium environment with the composite
reward wrapper, in one run: raw ``VecEnv`` steps per second (random actions)
and ``MaskablePPO`` training timesteps per second (the same seed,
hyper-parameters and number of environments).

    python crates/sculpt-py/bench/sb3.py [--num-envs 8] [--steps 16384] [--quick]

Absolute numbers depend on the machine; the ratios are the figures. Not a
test: CI runs it once with --quick so it keeps working. torch on one
thread, as in the tests.
"""

from __future__ import annotations

import argparse
import json
import time

import gymnasium as gym
import numpy as np
import torch
from sb3_contrib import MaskablePPO
from stable_baselines3.common.vec_env import DummyVecEnv

import sculpt
from sculpt.sb3 import SculptVecEnv
from sculpt.wrappers import CompositeRewardWrapper

ADVICE = [("start", "west-office"), ("hall-w", "start")]


def venvs(n: int, paper: sculpt.Scenario, reward: sculpt.CompositeReward):
    def make():
        return CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), reward, gamma=0.99)

    return {
        "SculptVecEnv": lambda: SculptVecEnv(n, paper, composite=reward, gamma=0.99, seed=0),
        "DummyVecEnv": lambda: DummyVecEnv([make] * n),
    }


def raw_steps(venv, steps: int) -> float:
    venv.seed(0)
    venv.reset()
    rng = np.random.default_rng(0)
    acts = rng.integers(0, venv.action_space.n, size=(steps, venv.num_envs))
    t = time.perf_counter()
    for a in acts:
        venv.step(a)
    return steps * venv.num_envs / (time.perf_counter() - t)


def ppo_steps(venv, steps: int) -> float:
    model = MaskablePPO("MlpPolicy", venv, gamma=0.99, n_steps=256, seed=0)
    t = time.perf_counter()
    model.learn(steps)
    return steps / (time.perf_counter() - t)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--num-envs", type=int, default=8)
    ap.add_argument("--steps", type=int, default=16384, help="MaskablePPO timesteps per engine")
    ap.add_argument("--raw", type=int, default=5000, help="VecEnv steps (of all environments) per engine")
    ap.add_argument("--quick", action="store_true", help="2048 PPO timesteps, 500 raw steps")
    args = ap.parse_args()
    if args.quick:
        args.steps, args.raw = 2048, 500
    torch.set_num_threads(1)
    paper = sculpt.Scenario.bundled("paper")
    reward = sculpt.CompositeReward(paper, advice=ADVICE, gamma=0.99)
    out: dict[str, dict[str, float]] = {}
    engines = venvs(args.num_envs, paper, reward)
    # Warm torch up first, so that neither engine pays for it.
    ppo_steps(engines["DummyVecEnv"](), 2 * 256 * args.num_envs)
    for name, make in engines.items():
        out[name] = {
            "raw env steps/s": raw_steps(make(), args.raw),
            "MaskablePPO timesteps/s": ppo_steps(make(), args.steps),
        }
    for k in ("raw env steps/s", "MaskablePPO timesteps/s"):
        out.setdefault("ratio", {})[k] = out["SculptVecEnv"][k] / out["DummyVecEnv"][k]
    print(json.dumps({"num_envs": args.num_envs, "ppo_steps": args.steps, **out}, indent=2))


if __name__ == "__main__":
    main()
