"""The learner from Python: the paper's three routes, its tables, errors."""

from __future__ import annotations

import numpy as np
import pytest

import sculpt

from test_scenario import ROUTE_A, ROUTE_B, ROUTE_C


def test_the_papers_three_routes(paper):
    l = sculpt.Learner(paper)
    assert l.run()["converged"]
    assert l.greedy_path() == (ROUTE_A, {"kind": "goal"})
    assert l.advise(pair=("start", "west-office")) == [("start", "west-office")]
    l.run()
    assert l.greedy_path()[0] == ROUTE_B
    l.advise(pair=("hall-w", "start"))
    l.run()
    assert l.greedy_path()[0] == ROUTE_C
    # From another start.
    states, end = l.greedy_path(start="hall-w")
    assert states[0] == "hall-w" and end == {"kind": "goal"}


def test_the_tables_are_per_pair_and_within_their_bounds(paper):
    l = sculpt.Learner(paper)
    l.run()
    l.advise(pair=("start", "west-office"))
    l.run()
    pairs = l.pairs
    assert pairs == paper.pairs
    n = len(pairs)
    for a in (l.q, l.user_reward, l.lower_bound, l.upper_bound, l.task_reward):
        assert a.shape == (n,) and a.dtype == np.float64
    assert l.bias.shape == (n,) and l.bias.dtype == np.int64
    k = pairs.index(("start", "west-office"))
    # One recommendation at a state with n_s actions: +(n_s − 1), −1 for
    # every other action there.
    n_s = sum(1 for p in pairs if p[0] == "start")
    assert l.bias[k] == n_s - 1
    others = [i for i, p in enumerate(pairs) if p[0] == "start" and i != k]
    assert all(l.bias[i] == -1 for i in others)
    assert l.bias.sum() == 0
    rv = l.user_reward
    assert rv[k] > 0
    # Every non-zero user reward strictly inside its bounds (f₁ below the
    # upper, f₂ above the lower); where the upper bound is negative (pairs
    # into the target, r_τ = 1) a recommendation pays nothing.
    on = rv != 0
    assert on.sum() > 1
    assert np.all(rv[on] < l.upper_bound[on]) and np.all(rv[on] > l.lower_bound[on])
    assert np.all(rv[l.upper_bound < 0] <= 0)
    # Into the target, the task reward is R = 1.
    into = [i for i, p in enumerate(pairs) if p[1] == "target"]
    assert into and all(l.task_reward[i] == 1.0 for i in into)


def test_recommending_a_state_recommends_a_path(paper):
    l = sculpt.Learner(paper)
    l.run()
    pairs = l.advise(state="hall-w", from_="start")
    assert pairs[0][0] == "start" and pairs[-1][1] == "hall-w"
    assert all(a[1] == b[0] for a, b in zip(pairs, pairs[1:]))


@pytest.mark.parametrize(
    "kwargs, error, words",
    [
        ({"pair": ("start", "hal-w")}, KeyError, "hall-w"),
        ({"pair": ("start", "target")}, ValueError, "not applicable at via-point start"),
        ({"state": "nowhere"}, KeyError, "nowhere"),
        ({"state": "start"}, ValueError, "recommends nothing"),
        ({}, ValueError, "exactly one of"),
        ({"pair": ("start", "desk"), "state": "desk"}, ValueError, "exactly one of"),
        ({"pair": ("start", "desk"), "from_": "desk"}, ValueError, "from_ goes with state"),
    ],
)
def test_bad_advice_names_the_value(paper, kwargs, error, words):
    l = sculpt.Learner(paper)
    with pytest.raises(error, match=words):
        l.advise(**kwargs)
    # Nothing was recommended.
    assert not l.bias.any()


def test_an_unknown_start_is_a_key_error(paper):
    with pytest.raises(KeyError, match="no via-point named"):
        sculpt.Learner(paper).greedy_path(start="strat")
