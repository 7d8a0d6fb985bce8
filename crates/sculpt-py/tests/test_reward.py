"""The frozen composite reward, its guarantee, the wrappers, bad input."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import sculpt
from sculpt.wrappers import CompositeRewardVectorWrapper, CompositeRewardWrapper

ADVICE = [("start", "west-office"), ("hall-w", "start")]


@pytest.fixture(scope="module")
def composite(paper):
    return sculpt.CompositeReward(paper, advice=ADVICE)


def test_the_table_is_the_learners(paper, composite):
    l = sculpt.Learner(paper)
    l.run()
    for pair in ADVICE:
        l.advise(pair=pair)
        l.run()
    assert np.array_equal(composite.user_reward, l.user_reward)
    assert np.array_equal(composite.task_reward, l.task_reward)
    k = paper.pairs.index(("start", "west-office"))
    assert composite.reward("start", "west-office") == l.task_reward[k] + l.user_reward[k]
    i = [p[1] for p in paper.pairs if p[0] == "start"].index("west-office")
    assert composite.reward(0, i) == composite.reward("start", "west-office")
    assert composite.user_reward_of("start", "west-office") == l.user_reward[k]


def test_batched_and_reward_fn_calls(paper, composite):
    env = sculpt.SculptEnv(paper)
    start = paper.via_points.index("start")
    acts = env.actions(start)
    states = np.array([start] * len(acts), dtype=np.int64)
    actions = np.arange(len(acts), dtype=np.int64)
    batch = composite.rewards(states, actions)
    assert list(batch) == [composite.reward("start", a) for a in acts]
    assert list(composite.user_rewards(states, actions)) == [
        composite.user_reward_of("start", a) for a in acts
    ]
    # imitation's RewardFn: paid on success (next state = the target), 0 on a failure.
    targets = np.array([paper.via_points.index(a) for a in acts], dtype=np.int64)
    paid = composite(states, actions, targets, np.zeros(len(acts), dtype=bool))
    assert np.array_equal(paid, batch)
    stayed = composite(states, actions, states, np.zeros(len(acts), dtype=bool))
    assert not stayed.any()


def test_the_guarantee_with_numbers(composite):
    g = composite.guarantee()
    assert g["rewards"] == "paper" and g["converged"]
    assert g["within_bounds"] and g["outside_bounds"] == 0 and g["loop_free"]
    rows = {tuple(r["pair"]): r for r in g["advised_pairs"]}
    r = rows[("start", "west-office")]
    assert r["lower"] < r["user_reward"] < r["upper"] and r["user_reward"] > 0
    # t's other actions are discouraged (f₂).
    assert any(r["user_reward"] < 0 for p, r in rows.items() if p[0] == "hall-w")


def test_without_the_bounds_the_advice_forms_a_loop(paper):
    naive = sculpt.CompositeReward(paper, advice=ADVICE, rewards="unbounded")
    g = naive.guarantee()
    assert not g["loop_free"]
    assert not g["within_bounds"] and g["outside_bounds"] > 0


def test_p_learnt_from_explorations_is_seeded(paper):
    a = sculpt.CompositeReward(paper, advice=ADVICE[:1], explore=30, seed=4)
    b = sculpt.CompositeReward(paper, advice=ADVICE[:1], explore=30, seed=4)
    c = sculpt.CompositeReward(paper, advice=ADVICE[:1], explore=30, seed=5)
    assert np.array_equal(a.user_reward, b.user_reward)
    assert not np.array_equal(a.user_reward, c.user_reward)


@pytest.mark.parametrize(
    "kwargs, error, words",
    [
        ({"advice": [("start", "nowhere")]}, KeyError, "nowhere"),
        ({"advice": [("start", "target")]}, ValueError, "not applicable"),
        ({"rewards": "bounded"}, ValueError, '"paper" or "unbounded"'),
        ({"epsilon": math.nan, "explore": 3}, ValueError, "epsilon"),
        ({"epsilon": -0.1, "explore": 3}, ValueError, "epsilon"),
        ({"epsilon": 1.5, "explore": 3}, ValueError, "epsilon"),
    ],
)
def test_bad_composite_input(paper, kwargs, error, words):
    with pytest.raises(error, match=words):
        sculpt.CompositeReward(paper, **kwargs)


def test_bad_lookups(composite):
    with pytest.raises(KeyError):
        composite.reward("nowhere", 0)
    with pytest.raises(IndexError):
        composite.reward(99, 0)
    with pytest.raises(ValueError, match="has no controller"):
        composite.reward("start", 40)
    with pytest.raises(ValueError, match="not applicable"):
        composite.reward("start", "target")
    with pytest.raises(ValueError, match="same length"):
        composite.rewards(np.zeros(3, dtype=np.int64), np.zeros(2, dtype=np.int64))
    with pytest.raises(ValueError, match=r"actions\[1\]"):
        composite.rewards(np.zeros(2, dtype=np.int64), np.array([0, 50], dtype=np.int64))
    with pytest.raises(IndexError, match=r"states\[0\]"):
        composite.rewards(np.array([-1], dtype=np.int64), np.array([0], dtype=np.int64))
    with pytest.raises(TypeError):
        composite.rewards(np.zeros(2), np.zeros(2))


def test_the_wrapper_adds_rv_on_success_only(paper, composite):
    env = CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), composite)
    obs, _ = env.reset(seed=2)
    seen_success = seen_failure = False
    for _ in range(300):
        a = int(np.flatnonzero(env.unwrapped.action_masks())[0])
        state = obs
        obs, reward, term, trunc, info = env.step(a)
        if info["success"]:
            seen_success = True
            expect = composite.user_reward_of(int(state), a)
            assert info["user_reward"] == expect
            assert reward == info["task_reward"] + expect
        else:
            seen_failure = True
            assert info["user_reward"] == 0.0 and reward == info["task_reward"] == 0.0
        if term or trunc:
            obs, _ = env.reset()
    assert seen_success and seen_failure
    with pytest.raises(TypeError, match="CompositeReward"):
        CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), object())
    other = sculpt.CompositeReward(sculpt.Scenario.bundled("turtlebot3"))
    with pytest.raises(ValueError, match="another scenario"):
        CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), other)


def test_the_vector_wrapper_matches_the_single_one(paper, composite):
    n = 6
    venv = CompositeRewardVectorWrapper(sculpt.SculptVectorEnv(n, paper), composite)
    singles = [CompositeRewardWrapper(sculpt.make_env(paper), composite) for _ in range(n)]
    venv.reset(seed=7)
    for i, e in enumerate(singles):
        e.reset(seed=7 + i)
    rng = np.random.default_rng(3)
    for _ in range(20):
        actions = rng.integers(0, 6, size=n)
        _, rew, term, trunc, info = venv.step(actions)
        for i, e in enumerate(singles):
            _, r, t, _, inf = e.step(int(actions[i]))
            assert rew[i] == r and info["user_reward"][i] == inf["user_reward"]
        if (term | trunc).any():
            break
