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


def test_p_learnt_from_explorations_is_seeded(root):
    # The scenario's own prior, ε and episode length (learnt-p.ron), its
    # seed unless another is given.
    learnt = sculpt.Scenario.load(root / "scenarios" / "learnt-p.ron")
    a = sculpt.CompositeReward(learnt, advice=ADVICE[:1], explore=30, seed=4)
    b = sculpt.CompositeReward(learnt, advice=ADVICE[:1], explore=30, seed=4)
    c = sculpt.CompositeReward(learnt, advice=ADVICE[:1], explore=30, seed=5)
    assert np.array_equal(a.user_reward, b.user_reward)
    assert not np.array_equal(a.user_reward, c.user_reward)


def test_the_reward_honours_the_scenarios_own_settings(root, paper):
    # Replayed through the scenario layer: the same tables as the CLI's
    # replay of the same timeline.
    composite = sculpt.CompositeReward(paper, advice=ADVICE)
    assert repr(composite).startswith("CompositeReward(paper,")
    pbrs = sculpt.Scenario.load(root / "scenarios" / "pbrs.ron")
    shaped = sculpt.CompositeReward(pbrs, advice=[("start", "hall-w")] * 2)
    # Its reward model is potential shaping, not the paper's quadruple.
    assert repr(shaped).startswith("CompositeReward(potential,")
    assert shaped.guarantee()["rewards"] == "potential"
    assert shaped.guarantee()["route"] == ["start", "hall-n", "hall-e", "target"]
    # The same advice under the paper's quadruple tunes the route.
    tuned = sculpt.CompositeReward(pbrs, advice=[("start", "hall-w")] * 2, rewards="paper")
    assert tuned.guarantee()["route"][:2] == ["start", "hall-w"]
    # A learnt-P scenario without exploration learns on its prior.
    learnt = sculpt.Scenario.load(root / "scenarios" / "learnt-p.ron")
    assert sculpt.CompositeReward(learnt).guarantee()["converged"]


@pytest.mark.parametrize(
    "kwargs, error, words",
    [
        ({"advice": [("start", "nowhere")]}, KeyError, "nowhere"),
        ({"advice": [("start", "target")]}, ValueError, "not applicable"),
        ({"rewards": "bounded"}, ValueError, '"paper" or "unbounded"'),
        ({"explore": 3}, ValueError, "P is known"),
        ({"gamma": 1.0}, ValueError, "gamma"),
        ({"gamma": 0.0}, ValueError, "gamma"),
        ({"gamma": math.nan}, ValueError, "gamma"),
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
    env = CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), composite, gamma=0.9)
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
        CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), object(), gamma=0.9)
    other = sculpt.CompositeReward(sculpt.Scenario.bundled("turtlebot3"))
    with pytest.raises(ValueError, match="another scenario"):
        CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), other, gamma=0.9)


def test_the_vector_wrapper_matches_the_single_one(paper, composite):
    n = 6
    venv = CompositeRewardVectorWrapper(sculpt.SculptVectorEnv(n, paper), composite, gamma=0.9)
    singles = [CompositeRewardWrapper(sculpt.make_env(paper), composite, gamma=0.9) for _ in range(n)]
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


# The guarantee is for an agent's discount: the bounds are computed at one γ.


def test_the_reward_keeps_and_shows_its_gamma(paper, composite):
    assert composite.gamma == 0.9  # the scenario's
    assert "gamma=0.9" in repr(composite)
    at_99 = sculpt.CompositeReward(paper, advice=ADVICE, gamma=0.99)
    assert at_99.gamma == 0.99 and "gamma=0.99" in repr(at_99)
    # The learner converged at 0.99: another table.
    assert not np.array_equal(at_99.user_reward, composite.user_reward)
    assert at_99.guarantee()["gamma"] == 0.99 and at_99.guarantee()["built_at"] == 0.99


def test_loop_freedom_is_decided_for_the_agents_discount(composite):
    g = composite.guarantee()
    assert g["gamma"] == g["built_at"] == 0.9 and g["loop_free"]
    assert g["looping_from"] == [] and g["failing"] == [] and g["checked_states"] > 10
    assert composite.guarantee(0.95)["loop_free"]
    # A PPO/DQN agent at SB3's default discount loops on the reward built at 0.9.
    far = composite.guarantee(0.99)
    assert not far["loop_free"]
    routes = {f["state"]: (f["route"], f["end"], f.get("at")) for f in far["failing"]}
    assert routes["start"] == (["start", "west-office", "hall-w"], "loop", "start")
    # Not (0, γ]: a myopic agent loops too.
    myopic = composite.guarantee(0.05)
    assert not myopic["loop_free"] and len(myopic["looping_from"]) == 6
    safe = g["safe_discounts"]
    assert safe == composite.safe_discounts
    assert 0.05 < safe["low"] <= 0.1 and 0.96 <= safe["high"] < 0.97
    assert safe["resolution"] == 1e-4
    assert composite.guarantee(safe["low"])["loop_free"]
    assert composite.guarantee(safe["high"])["loop_free"]
    assert not composite.guarantee(safe["fails_below"])["loop_free"]
    assert not composite.guarantee(safe["fails_above"])["loop_free"]
    for bad in (0.0, 1.0, -1.0, math.nan):
        with pytest.raises(ValueError, match="gamma"):
            composite.guarantee(bad)


def test_a_reward_built_at_099_is_safe_for_an_agent_at_099(paper):
    r = sculpt.CompositeReward(paper, advice=ADVICE, gamma=0.99)
    assert r.guarantee(0.99)["loop_free"] and r.guarantee(0.9)["loop_free"]
    assert not r.guarantee(0.999)["loop_free"]
    assert r.safe_discounts["low"] < 0.9 < 0.99 < r.safe_discounts["high"] < 0.999


def test_the_unbounded_reward_has_no_safe_discounts(paper):
    naive = sculpt.CompositeReward(paper, advice=ADVICE, rewards="unbounded")
    safe = naive.guarantee()["safe_discounts"]
    assert safe["low"] is None and safe["high"] is None


def test_the_wrappers_refuse_an_agent_discount_that_loops(paper, composite):
    with pytest.raises(ValueError) as e:
        CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), composite, gamma=0.99)
    text = str(e.value)
    assert "built at gamma = 0.9" in text and "0.99" in text
    assert "gamma=0.99" in text and "allow_loops=True" in text and "start" in text
    with pytest.raises(ValueError, match="safe discounts"):
        CompositeRewardVectorWrapper(sculpt.SculptVectorEnv(2, paper), composite, gamma=0.99)
    with pytest.raises(TypeError, match="gamma"):
        CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), composite)
    with pytest.raises(TypeError, match="discount"):
        CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), composite, gamma="0.9")
    # Opting out is explicit and warns.
    with pytest.warns(sculpt.wrappers.LoopRiskWarning, match="allow_loops"):
        env = CompositeRewardWrapper(
            gym.make("sculpt/Paper-v0"), composite, gamma=0.99, allow_loops=True
        )
    assert env.gamma == 0.99 and not env.guarantee["loop_free"]
    ok = CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), composite, gamma=0.95)
    assert ok.guarantee["loop_free"] and ok.guarantee["gamma"] == 0.95
