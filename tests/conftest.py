"""Shared fixtures of the foundation tests (data and helpers in `foundation_support`)."""

from __future__ import annotations

import pytest
from foundation_support import tiny_dict


@pytest.fixture
def tiny() -> dict:
    """A fresh copy of the tiny instance dict."""
    return tiny_dict()
