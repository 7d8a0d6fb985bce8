"""sculpt from Python: learning from reinforcement and advice with bounded
composite rewards.

A thin face over the Rust crates (no engine logic is written in Python):

- :class:`Scenario` loads, parses and replays scenario files
  (``Scenario.load``, ``Scenario.parse``, ``Scenario.bundled``);
  :class:`ScenarioError` (a ``ValueError``) names the file, line and column
  (``sculpt.errors``: the exceptions pickle, so they cross process pools
  and Ray tasks).
- :class:`Learner` is LEARN-WITH-USER-REWARDS on a scenario's world, its
  tables as numpy arrays in the order of ``Learner.pairs``.
- :class:`CompositeReward` freezes ``r_τ + r_v`` of converged learning with
  given advice, for any agent; ``.guarantee()`` reports the bounds.
- Gymnasium environments ``sculpt/Paper-v0`` and ``sculpt/TurtleBot3-v0``
  (registered on import), :func:`make_env` for any scenario, a native
  batched environment for ``gymnasium.make_vec(...,
  vectorization_mode="vector_entry_point")``, and
  :class:`sculpt.wrappers.CompositeRewardWrapper`.
- :func:`reproduce_paper` runs the paper's experiment and returns its
  claims and tables as data.
- :mod:`sculpt.sweep` runs sweep files (scenarios × seeds × rewards ×
  advice schedules) in shards on a process pool or Ray, resumably, and
  merges them exactly (:class:`SweepError`).

See docs/python.md in the repository.
"""

from __future__ import annotations

from .errors import ScenarioError, SweepError
from ._sculpt import (
    CompositeReward,
    Learner,
    Scenario,
    __version__,
    bundled_path,
    reproduce_paper,
)
from .envs import MAX_EPISODE_STEPS, SculptEnv, SculptVectorEnv, make_env, register_envs
from . import wrappers

__all__ = [
    "CompositeReward",
    "Learner",
    "MAX_EPISODE_STEPS",
    "Scenario",
    "ScenarioError",
    "SculptEnv",
    "SweepError",
    "SculptVectorEnv",
    "__version__",
    "bundled_path",
    "make_env",
    "register_envs",
    "reproduce_paper",
    "sweep",
    "wrappers",
]

register_envs()


def __getattr__(name: str):
    # sculpt.sweep is imported on first use, so that `python3 -m sculpt.sweep`
    # runs it as a script without a second copy in sys.modules.
    if name == "sweep":
        import importlib

        return importlib.import_module(".sweep", __name__)
    raise AttributeError(f"module 'sculpt' has no attribute {name!r}")
