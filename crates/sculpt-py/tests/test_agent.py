"""The paper's result reproduced by an outside agent: tabular Q-learning
written here (numpy, ε-greedy; no sculpt learning code) on
sculpt/Paper-v0 with the composite reward of the paper's two pieces of
advice. Its greedy route is sculpt's route (c), loop-free; with the
unbounded baseline, the same agent's greedy policy loops (Figure 3)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import sculpt
from sculpt.wrappers import CompositeRewardWrapper

from test_reward import ADVICE
from test_scenario import ROUTE_C

GAMMA = 0.9


def train(env, episodes=4000, epsilon=0.5, seed=0):
    """Q-learning with the step size 1/n(s, a)^0.6 (n: the pair's updates
    so far), which converges (Robbins–Monro); ε-greedy over the legal
    actions. (With these settings 8 of 8 seeds end on route (c); a
    constant step of 0.2 leaves the estimates too noisy for the 0.045 gap
    at the start.)"""
    rng = np.random.default_rng(seed)
    base = env.unwrapped
    q = np.zeros((base.observation_space.n, base.action_space.n))
    visits = np.zeros_like(q)
    q[:, :] = -np.inf
    for s in range(base.observation_space.n):
        q[s, : len(base.actions(s))] = 0.0
    obs, _ = env.reset(seed=seed)
    for _ in range(episodes):
        done = False
        while not done:
            legal = np.flatnonzero(np.isfinite(q[obs]))
            if rng.random() < epsilon:
                a = int(rng.choice(legal))
            else:
                a = int(legal[np.argmax(q[obs, legal])])
            nxt, r, term, trunc, _ = env.step(a)
            future = 0.0 if term else np.max(q[nxt][np.isfinite(q[nxt])])
            visits[obs, a] += 1
            q[obs, a] += visits[obs, a] ** -0.6 * (r + GAMMA * future - q[obs, a])
            obs = nxt
            done = term or trunc
        obs, _ = env.reset()
    return q


def greedy_route(env, q):
    base = env.unwrapped
    s = base.via_points.index("start")
    route, seen = [base.via_points[s]], {s}
    while not base._core.is_goal(s):
        legal = np.flatnonzero(np.isfinite(q[s]))
        a = int(legal[np.argmax(q[s, legal])])
        s = base.via_points.index(base.actions(s)[a])
        if s in seen:
            return route, base.via_points[s]
        route.append(base.via_points[s])
        seen.add(s)
    return route, None


def test_an_outside_agent_learns_route_c_with_the_bounded_advice(paper):
    composite = sculpt.CompositeReward(paper, advice=ADVICE)
    env = CompositeRewardWrapper(gym.make("sculpt/Paper-v0"), composite, gamma=GAMMA)
    q = train(env)
    route, loop = greedy_route(env, q)
    assert loop is None
    assert route == ROUTE_C


def test_with_the_unbounded_baseline_the_same_agent_loops(paper):
    composite = sculpt.CompositeReward(paper, advice=ADVICE, rewards="unbounded")
    # The unbounded reward loops at every discount: using it is opting out.
    with pytest.warns(sculpt.wrappers.LoopRiskWarning):
        env = CompositeRewardWrapper(
            gym.make("sculpt/Paper-v0"), composite, gamma=GAMMA, allow_loops=True
        )
    # Looping episodes run to the step limit: fewer episodes suffice.
    q = train(env, episodes=300)
    route, loop = greedy_route(env, q)
    # Figure 3: start → west-office → hall-w and back to start.
    assert (route, loop) == (["start", "west-office", "hall-w"], "start")
