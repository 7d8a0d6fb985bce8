"""The Gymnasium environments: spaces, masks, steps, seeds, rendering, the
native batched environment."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import sculpt

from conftest import ROOT


def test_the_registered_ids_pass_the_env_checker_without_warnings():
    for env_id in ("sculpt/Paper-v0", "sculpt/TurtleBot3-v0"):
        env = gym.make(env_id)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            check_env(env.unwrapped)
        assert [str(w.message) for w in caught] == [], env_id
        assert env.spec.max_episode_steps == sculpt.MAX_EPISODE_STEPS


def test_spaces_actions_and_masks_follow_the_graph(paper):
    env = gym.make("sculpt/Paper-v0").unwrapped
    assert env.observation_space == gym.spaces.Discrete(22)
    width = max(sum(1 for p in paper.pairs if p[0] == v) for v in paper.via_points)
    assert env.action_space == gym.spaces.Discrete(width)
    obs, info = env.reset(seed=0)
    assert env.via_points[obs] == "start"
    targets = [p[1] for p in paper.pairs if p[0] == "start"]
    assert env.actions(obs) == targets
    mask = info["action_mask"]
    # Gymnasium's convention (int8) in info, sb3-contrib's (bool) from the method.
    assert mask.dtype == np.int8 and mask.shape == (width,)
    assert list(mask) == [int(i < len(targets)) for i in range(width)]
    assert env.action_masks().dtype == np.bool_
    assert np.array_equal(env.action_masks(), mask.astype(bool))


def test_an_action_outside_the_mask_stays_and_is_flagged():
    env = gym.make("sculpt/Paper-v0").unwrapped
    obs, info = env.reset(seed=3)
    bad = int(np.flatnonzero(info["action_mask"] == 0)[0])
    after, reward, terminated, truncated, info = env.step(bad)
    assert (after, reward, terminated, truncated) == (obs, 0.0, False, False)
    assert info["invalid_action"] and not info["success"]
    with pytest.raises(ValueError, match="integer index"):
        env.step(1.5)
    with pytest.raises(ValueError, match="integer index"):
        env.step("west-office")


def _episode(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        out.append((obs, r, term, info["success"]))
        if term:
            break
    return out


def test_the_same_seed_gives_the_same_episode_and_the_target_pays_r():
    env = gym.make("sculpt/Paper-v0").unwrapped
    # Along route (a): start → hall-n → hall-e → target, retrying failures.
    route = ["hall-n", "hall-e", "target"]
    def drive(seed):
        obs, _ = env.reset(seed=seed)
        trace, total = [], 0.0
        for _ in range(50):
            name = env.via_points[obs]
            if name == "target":
                break
            nxt = route[0] if name == "start" else route[route.index(name) + 1]
            a = env.actions(obs).index(nxt)
            obs, r, term, trunc, info = env.step(a)
            trace.append((obs, info["success"]))
            total += r
        return trace, total, term
    first, total, term = drive(11)
    assert drive(11) == (first, total, term)
    assert term and total == 1.0
    assert env.via_points[first[-1][0]] == "target"


def test_failures_leave_the_robot_where_it_was():
    # The turtlebot world's long controllers fail now and then: over many
    # steps, every failure stays, every success arrives at the target.
    env = gym.make("sculpt/TurtleBot3-v0").unwrapped
    obs, _ = env.reset(seed=5)
    failures = 0
    rng = np.random.default_rng(0)
    for _ in range(500):
        legal = np.flatnonzero(env.action_masks())
        a = int(rng.choice(legal))
        target = env.actions(obs)[a]
        after, r, term, trunc, info = env.step(a)
        if info["success"]:
            assert env.via_points[after] == target
        else:
            failures += 1
            assert after == obs and r == 0.0
        obs = after
        if term:
            obs, _ = env.reset()
    assert failures > 0


def test_render_modes():
    env = gym.make("sculpt/Paper-v0", render_mode="ansi")
    env.reset(seed=0)
    text = env.render()
    assert "robot at start" in text and "R" in text and "#" in text
    env = gym.make("sculpt/Paper-v0", render_mode="rgb_array")
    env.reset(seed=0)
    img = env.render()
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert img.shape[0] == 2 * 100 and img.shape[1] == 2 * 100
    # Obstacles are dark, free cells white, the robot red.
    assert (img == 255).all(axis=2).any() and (img == 60).all(axis=2).any()
    assert ((img[:, :, 0] == 220) & (img[:, :, 1] == 30)).any()
    with pytest.raises(ValueError, match="render_mode"):
        sculpt.SculptEnv("paper", render_mode="human")


def test_make_env_takes_any_scenario():
    env = sculpt.make_env(str(ROOT / "scenarios" / "patrol.ron"), max_episode_steps=7)
    obs, _ = env.reset(seed=0)
    for _ in range(7):
        obs, r, term, trunc, _ = env.step(0)
        if term or trunc:
            break
    assert trunc or term
    with pytest.raises(TypeError, match="scenario must be"):
        sculpt.make_env(42)


def test_the_vector_env_steps_like_single_envs_with_next_step_autoreset():
    n, seed = 8, 100
    venv = gym.make_vec("sculpt/Paper-v0", num_envs=n, vectorization_mode="vector_entry_point")
    singles = [sculpt.SculptEnv("paper") for _ in range(n)]
    obs, _ = venv.reset(seed=seed)
    single_obs = [e.reset(seed=seed + i)[0] for i, e in enumerate(singles)]
    assert list(obs) == single_obs
    rng = np.random.default_rng(1)
    ended = np.zeros(n, dtype=bool)
    for _ in range(60):
        actions = rng.integers(0, venv.single_action_space.n, size=n)
        obs, rew, term, trunc, info = venv.step(actions)
        for i, e in enumerate(singles):
            if ended[i]:
                # NEXT_STEP: this step reset environment i.
                expect = (e.reset()[0], 0.0, False, False)
            else:
                o, r, t, _, inf = e.step(int(actions[i]))
                expect = (o, r, t, False)
                assert info["invalid_action"][i] == inf["invalid_action"]
            assert (obs[i], rew[i], term[i], trunc[i]) == expect
        ended = term | trunc
    with pytest.raises(ValueError, match="shape"):
        venv.step(np.zeros(n + 1, dtype=np.int64))
    with pytest.raises(ValueError, match="integers"):
        venv.step(np.zeros(n))


def test_the_vector_env_truncates_at_its_step_limit():
    venv = sculpt.SculptVectorEnv(4, "paper", max_episode_steps=3)
    venv.reset(seed=0)
    for step in range(3):
        # An invalid action: nobody moves, nobody terminates.
        _, _, term, trunc, info = venv.step(np.full(4, 11))
        assert info["invalid_action"].all() and not term.any()
    assert trunc.all()
    obs, rew, term, trunc, _ = venv.step(np.zeros(4, dtype=np.int64))
    assert not trunc.any() and (rew == 0).all()
    with pytest.raises(ValueError, match="num_envs"):
        sculpt.SculptVectorEnv(0, "paper")


# Gymnasium's idioms.


def test_the_documented_masked_sample_draws_only_legal_actions():
    env = gym.make("sculpt/Paper-v0")
    obs, info = env.reset(seed=0)
    env.action_space.seed(0)
    for _ in range(200):
        a = env.action_space.sample(mask=info["action_mask"])
        assert info["action_mask"][a] == 1
        obs, _, term, trunc, info = env.step(a)
        assert not info["invalid_action"]
        if term or trunc:
            obs, info = env.reset()
    venv = sculpt.SculptVectorEnv(5, "paper")
    _, info = venv.reset(seed=1)
    venv.action_space.seed(1)
    for _ in range(50):
        acts = venv.action_space.sample(mask=tuple(info["action_mask"]))
        _, _, _, _, info = venv.step(acts)
        assert not info["invalid_action"].any()


def test_unseeded_environments_do_not_replay_each_other():
    def trace(env):
        # The same legal actions for every environment; only the success
        # draws can differ.
        rng = np.random.default_rng(0)
        env.reset()
        out = []
        for _ in range(300):
            a = int(rng.choice(np.flatnonzero(env.action_masks())))
            _, _, term, trunc, info = env.step(a)
            out.append(info["success"])
            if term or trunc:
                env.reset()
        return out

    a, b = (sculpt.SculptEnv("turtlebot3") for _ in range(2))
    assert trace(a) != trace(b)
    # Seeded at construction or at reset: reproducible.
    c, d = (sculpt.SculptEnv("turtlebot3", seed=9) for _ in range(2))
    assert trace(c) == trace(d)
    def vtrace(venv):
        rng = np.random.default_rng(0)
        _, info = venv.reset()
        out = []
        for _ in range(300):
            masks = venv.action_masks()
            acts = np.array([rng.choice(np.flatnonzero(m)) for m in masks])
            _, _, _, _, info = venv.step(acts)
            out.append(info["success"].copy())
        return np.array(out)

    va, vb = (sculpt.SculptVectorEnv(3, "turtlebot3") for _ in range(2))
    assert not np.array_equal(vtrace(va), vtrace(vb))
    vc, vd = (sculpt.SculptVectorEnv(3, "turtlebot3", seed=4) for _ in range(2))
    assert np.array_equal(vtrace(vc), vtrace(vd))


def test_the_vector_env_reports_masks_in_its_infos_and_takes_seed_lists(paper):
    n = 4
    venv = sculpt.SculptVectorEnv(n, paper)
    obs, info = venv.reset(seed=[5, 6, 7, 8])
    width = venv.single_action_space.n
    assert info["action_mask"].shape == (n, width) and info["action_mask"].dtype == np.int8
    assert info["_action_mask"].all()
    assert np.array_equal(venv.action_masks(), info["action_mask"].astype(bool))
    single = sculpt.SculptEnv(paper)
    _, sinfo = single.reset(seed=6)
    assert np.array_equal(info["action_mask"][1], sinfo["action_mask"])
    # A seed list steps each environment as a single one with that seed.
    singles = [sculpt.SculptEnv(paper) for _ in range(n)]
    for e, s in zip(singles, [5, 6, 7, 8]):
        e.reset(seed=s)
    for _ in range(10):
        _, _, term, trunc, info = venv.step(np.zeros(n, dtype=np.int64))
        for k in ("invalid_action", "success", "action_mask"):
            assert info["_" + k].all()
        for i, e in enumerate(singles):
            _, _, _, _, inf = e.step(0)
            assert info["success"][i] == inf["success"]
            assert np.array_equal(info["action_mask"][i], inf["action_mask"])
        if (term | trunc).any():
            break
    with pytest.raises(ValueError, match="one seed per environment"):
        venv.reset(seed=[1, 2])


def test_the_vector_env_renders():
    venv = sculpt.SculptVectorEnv(2, "paper", render_mode="ansi")
    assert venv.metadata["render_modes"] == ["ansi", "rgb_array"]
    venv.reset(seed=0)
    frames = venv.render()
    assert len(frames) == 2 and all("robot at start" in f for f in frames)
    venv = gym.make_vec(
        "sculpt/Paper-v0", num_envs=3, vectorization_mode="vector_entry_point",
        render_mode="rgb_array",
    )
    venv.reset(seed=0)
    frames = venv.render()
    assert len(frames) == 3 and frames[0].shape == (200, 200, 3)
    with pytest.raises(ValueError, match="render_mode"):
        sculpt.SculptVectorEnv(2, "paper", render_mode="human")


def test_a_large_batch_steps_in_parallel_as_single_envs(paper):
    # From 512 environments on, the batch is stepped by rayon's pool; below,
    # on the calling thread. Both give what single environments give.
    n = 600
    venv = sculpt.SculptVectorEnv(n, paper)
    singles = [sculpt.SculptEnv(paper) for _ in range(n)]
    obs, _ = venv.reset(seed=3)
    for i, e in enumerate(singles):
        e.reset(seed=3 + i)
    rng = np.random.default_rng(2)
    for _ in range(5):
        acts = rng.integers(0, venv.single_action_space.n, size=n)
        obs, rew, term, _, info = venv.step(acts)
        for i, e in enumerate(singles):
            o, r, t, _, inf = e.step(int(acts[i]))
            assert (obs[i], rew[i], term[i], info["success"][i]) == (o, r, t, inf["success"])
        if term.any():
            break
