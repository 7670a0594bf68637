"""Shared fixtures: robots are loaded once per test session."""

from __future__ import annotations

import functools
import os

os.environ.setdefault("MPLBACKEND", "Agg")  # headless: figures render to files

import numpy as np
import pytest

import pinleg


@functools.cache
def mech(name: str) -> pinleg.Mechanism:
    return pinleg.load(name)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)
