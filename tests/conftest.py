"""Shared fixtures of the foundation tests (data and helpers in `foundation_support`)."""

from __future__ import annotations

import pytest
from foundation_support import tiny_dict
from hypothesis import settings

# No per-example deadline anywhere: on a loaded 2-core machine an example of
# tests/mobb/test_region.py took 273 ms against hypothesis's default 200 ms and failed.
# Time is measured in benchmarks, never asserted in a test.
settings.register_profile("mpp", deadline=None)
settings.load_profile("mpp")


@pytest.fixture
def tiny() -> dict:
    """A fresh copy of the tiny instance dict."""
    return tiny_dict()
