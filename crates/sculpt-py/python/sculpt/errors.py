"""sculpt's exceptions, defined here (an importable module) so that they
pickle: an error raised in a process-pool or Ray worker reaches the parent
as itself, with its fields.

- :class:`ScenarioError` (a ``ValueError``): a scenario file that does not
  load. ``.path``, ``.line``, ``.column`` (1-based; ``None`` where the
  error has no place, such as a missing file), ``.message`` (the CLI's
  message with its causes), ``.kind`` (which error of the Rust enum:
  ``"missing"``, ``"not-a-file"``, ``"read"``, ``"not-text"``,
  ``"syntax"``, ``"invalid"``, ``"learn"``, ``"world"``) and, for
  ``"invalid"``, ``.problem`` (``"unknown-name"``, ``"not-applicable"``,
  ``"unreachable"``, ``"out-of-range"``, …; else ``None``).
- :class:`SweepError` (a ``RuntimeError``): a sweep that cannot be loaded,
  run or merged. ``.kind`` is one of ``"invalid"``, ``"read"``,
  ``"shard"``, ``"other-sweep"``, ``"write"``, ``"records"``,
  ``"incomplete"``; ``.message`` its message.
"""

from __future__ import annotations

from typing import Literal

__all__ = ["ScenarioError", "SweepError", "ScenarioErrorKind", "SweepErrorKind"]

ScenarioErrorKind = Literal[
    "missing", "not-a-file", "read", "not-text", "syntax", "invalid", "learn", "world", "other"
]
SweepErrorKind = Literal[
    "invalid", "read", "shard", "other-sweep", "write", "records", "incomplete", "other"
]


class ScenarioError(ValueError):
    """A scenario file that does not load, with where and why."""

    def __init__(
        self,
        message: str,
        path: str | None = None,
        line: int | None = None,
        column: int | None = None,
        kind: ScenarioErrorKind = "other",
        problem: str | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.path = path
        self.line = line
        self.column = column
        self.kind = kind
        self.problem = problem

    def __reduce__(self):  # type: ignore[override]
        return (
            type(self),
            (self.message, self.path, self.line, self.column, self.kind, self.problem),
        )


class SweepError(RuntimeError):
    """A sweep that cannot be loaded, run or merged."""

    def __init__(self, message: str, kind: SweepErrorKind = "other") -> None:
        super().__init__(message)
        self.message = message
        self.kind = kind

    def __reduce__(self):  # type: ignore[override]
        return (type(self), (self.message, self.kind))
