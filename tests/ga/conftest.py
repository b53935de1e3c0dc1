"""Fixtures of the GA tests (built by `ga_support`)."""

from __future__ import annotations

import pytest
from ga_support import load_pair, shift_instance

from mpp.model import Instance, Plan


@pytest.fixture(scope="session")
def tiny() -> tuple[Instance, Plan]:
    return load_pair("tiny")


@pytest.fixture(scope="session")
def allen() -> tuple[Instance, Plan]:
    return load_pair("allen")


@pytest.fixture(scope="session")
def shift() -> Instance:
    return shift_instance()
