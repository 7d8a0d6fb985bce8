"""sculpt with the agents RL researchers use: Stable-Baselines3 and
sb3-contrib, seeded, within a stated budget of timesteps.

- ``SculptVecEnv`` (environments stepped in Rust) steps exactly as SB3's
  own ``DummyVecEnv`` of the Gymnasium environment with the same seeds:
  observations, rewards, dones, ``terminal_observation`` and
  ``TimeLimit.truncated``, with and without the composite reward; SB3's
  ``check_env`` passes on the single environment.
- ``MaskablePPO`` at SB3's default γ = 0.99, on the paper world with the
  composite reward of advice 1 and 2 built at 0.99 (60,000 timesteps):
  its deterministic greedy route reaches the target, loop-free, through
  the advised pair (start, west-office).
- The same agent on the reward built at the scenario's 0.9: the wrapper
  and the VecEnv refuse it; with the check opted out it loops — the
  failure the refusal prevents.
- ``DQN`` (no masks; an invalid action leaves the robot where it is, pays
  nothing and costs a step of discount, so it is never worth taking: the
  agent must learn that from the ~1 % value gap) with the reward built at
  its γ (100,000 timesteps): loop-free, to the target, through the advised
  pair.

Each training runs on one torch thread with a fixed seed: deterministic
on a given machine.
"""

from __future__ import annotations

import os

import gymnasium as gym
import numpy as np
import pytest

import sculpt
from conftest import in_ci
from test_reward import ADVICE


def sb3_or_skip():
    try:
        import sb3_contrib  # noqa: F401
        import stable_baselines3  # noqa: F401
    except ImportError:
        if in_ci():
            pytest.fail(
                "stable-baselines3 and sb3-contrib are not installed: .ci/run installs them, "
                "and with CI=true the SB3 tests must run"
            )
        pytest.skip("stable-baselines3 / sb3-contrib are not installed: the SB3 tests are skipped")
    import torch

    torch.set_num_threads(1)


@pytest.fixture(scope="module", autouse=True)
def _sb3():
    sb3_or_skip()


STEPS = 60_000
N_ENVS = 8


def greedy_route(model, scenario, masked=True):
    """The agent's deterministic route from the start: the via-points, and
    how it ends ("goal", "loop" or "invalid")."""
    env = sculpt.SculptEnv(scenario)
    s, _ = env.reset(seed=0)
    route, seen = [env.via_points[s]], {s}
    for _ in range(len(env.via_points) + 1):
        env._core.set_state(s)
        kw = {"action_masks": env.action_masks()} if masked else {}
        a, _ = model.predict(np.array(s), deterministic=True, **kw)
        a = int(a)
        if not env.action_masks()[a]:
            return route, "invalid"
        s = env.via_points.index(env.actions(s)[a])
        if s in seen:
            route.append(env.via_points[s])
            return route, "loop"
        route.append(env.via_points[s])
        seen.add(s)
        if env._core.is_goal(s):
            return route, "goal"
    return route, "loop"


def through(route, pair):
    return any(route[i : i + 2] == list(pair) for i in range(len(route) - 1))


def test_the_rust_vec_env_steps_as_sb3s_dummy_vec_env(paper):
    from stable_baselines3.common.vec_env import DummyVecEnv

    from sculpt.sb3 import SculptVecEnv
    from sculpt.wrappers import CompositeRewardWrapper

    reward = sculpt.CompositeReward(paper, advice=ADVICE, gamma=0.99)
    n = 5
    for composite in (None, reward):
        def make(composite=composite):
            env = sculpt.make_env(paper, max_episode_steps=12)
            if composite is not None:
                env = CompositeRewardWrapper(env, composite, gamma=0.99)
            return env

        dummy = DummyVecEnv([make] * n)
        ours = SculptVecEnv(n, paper, composite=composite, gamma=0.99, max_episode_steps=12)
        dummy.seed(40)
        ours.seed(40)
        assert np.array_equal(dummy.reset(), ours.reset())
        rng = np.random.default_rng(0)
        ends = 0
        for _ in range(200):
            masks = ours.action_masks()
            assert np.array_equal(masks, np.stack(dummy.env_method("action_masks")))
            assert np.array_equal(np.stack(ours.env_method("action_masks")), masks)
            # Mostly legal actions, some invalid ones.
            acts = np.array([
                rng.choice(np.flatnonzero(m)) if rng.random() < 0.9 else len(m) - 1 for m in masks
            ])
            o1, r1, d1, i1 = dummy.step(acts)
            o2, r2, d2, i2 = ours.step(acts)
            assert np.array_equal(o1, o2) and np.array_equal(d1, d2)
            assert np.allclose(r1, r2, rtol=0, atol=1e-6) and r2.dtype == np.float32
            for a, b in zip(i1, i2):
                assert a["TimeLimit.truncated"] == b["TimeLimit.truncated"]
                assert ("terminal_observation" in a) == ("terminal_observation" in b)
                if "terminal_observation" in a:
                    ends += 1
                    assert int(a["terminal_observation"]) == int(b["terminal_observation"])
                assert a["success"] == b["success"]
        assert ends > 10
    assert ours.has_attr("action_masks") and not ours.env_is_wrapped(gym.Wrapper)[0]
    with pytest.raises(AttributeError, match="action_masks"):
        ours.env_method("nope")


def test_sb3s_env_checker_passes_on_the_gymnasium_env(paper):
    from stable_baselines3.common.env_checker import check_env

    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(sculpt.make_env(paper), warn=True)


def test_the_vec_env_checks_the_agents_discount(paper):
    from sculpt.sb3 import SculptVecEnv

    at_09 = sculpt.CompositeReward(paper, advice=ADVICE)
    with pytest.raises(ValueError, match="safe discounts"):
        SculptVecEnv(2, paper, composite=at_09, gamma=0.99)
    with pytest.raises(TypeError, match="gamma"):
        SculptVecEnv(2, paper, composite=at_09)
    ok = SculptVecEnv(2, paper, composite=at_09, gamma=0.9)
    assert ok.guarantee["loop_free"]


def test_maskable_ppo_at_099_on_the_reward_built_at_099_is_loop_free_through_the_advice(paper):
    from sb3_contrib import MaskablePPO

    from sculpt.sb3 import SculptVecEnv

    reward = sculpt.CompositeReward(paper, advice=ADVICE, gamma=0.99)
    venv = SculptVecEnv(N_ENVS, paper, composite=reward, gamma=0.99, seed=0)
    model = MaskablePPO("MlpPolicy", venv, gamma=0.99, n_steps=256, seed=0).learn(STEPS)
    route, end = greedy_route(model, paper)
    print("MaskablePPO, reward built at 0.99:", route, end)
    assert end == "goal" and route[-1] == "target"
    assert through(route, ("start", "west-office"))
    # The exact optimum at 0.99 is route (c); PPO may end on a near-optimal
    # detour (seed 0: one more hop through the kitchen).
    assert reward.guarantee(0.99)["route"] == ["start", "west-office", "hall-n", "hall-e", "target"]


def test_maskable_ppo_at_099_loops_on_the_reward_built_at_09(paper):
    from sb3_contrib import MaskablePPO

    from sculpt.sb3 import SculptVecEnv
    from sculpt.wrappers import CompositeRewardWrapper, LoopRiskWarning

    reward = sculpt.CompositeReward(paper, advice=ADVICE)  # built at the scenario's 0.9
    with pytest.raises(ValueError, match="gamma=0.99"):
        CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), reward, gamma=0.99)
    with pytest.raises(ValueError, match="gamma=0.99"):
        SculptVecEnv(N_ENVS, paper, composite=reward, gamma=0.99)
    # Opted out: what the refusal prevents.
    with pytest.warns(LoopRiskWarning):
        venv = SculptVecEnv(N_ENVS, paper, composite=reward, gamma=0.99, seed=0, allow_loops=True)
    model = MaskablePPO("MlpPolicy", venv, gamma=0.99, n_steps=256, seed=0).learn(STEPS)
    route, end = greedy_route(model, paper)
    print("MaskablePPO, reward built at 0.9:", route, end)
    assert end == "loop" and "target" not in route


def test_dqn_without_masks_at_its_own_discount_reaches_the_target(paper):
    from stable_baselines3 import DQN

    from sculpt.sb3 import SculptVecEnv

    reward = sculpt.CompositeReward(paper, advice=ADVICE, gamma=0.99)
    venv = SculptVecEnv(4, paper, composite=reward, gamma=0.99, seed=0)
    # SB3's defaults (lr 1e-4, train_freq 4, ε to 0.05 over 10 %) leave the
    # Q estimates too coarse at 60,000 steps for the ~1 % gaps of this
    # world (an invalid action is worth γ V(s) against V(s)): seed 0 ends on
    # an invalid action or in a loop. With a gradient step per step, a
    # larger batch and a longer exploration, seeds 0, 1 and 2 all end on
    # route (c) at 100,000 steps.
    model = DQN(
        "MlpPolicy", venv, gamma=0.99, learning_rate=5e-4, buffer_size=50_000,
        batch_size=128, learning_starts=2000, exploration_fraction=0.5,
        exploration_final_eps=0.02, train_freq=1, target_update_interval=1000, seed=0,
    ).learn(100_000)
    route, end = greedy_route(model, paper, masked=False)
    print("DQN, reward built at 0.99:", route, end)
    assert end == "goal" and route[-1] == "target"
    assert through(route, ("start", "west-office"))
