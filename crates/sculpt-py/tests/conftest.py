"""Shared fixtures: the repository's scenarios and the xtask binary."""

from __future__ import annotations

import os
import pathlib

import pytest

import sculpt

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def paper() -> sculpt.Scenario:
    return sculpt.Scenario.bundled("paper")


def in_ci() -> bool:
    return os.environ.get("CI", "").lower() in ("1", "true", "yes")
