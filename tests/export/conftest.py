"""Fixtures of the export tests: the paper's instance 5 and its reference plan."""

from __future__ import annotations

from pathlib import Path

import pytest

from mpp.io import load_instance, load_plan

ROOT = Path(__file__).resolve().parents[2]
INSTANCES = ROOT / "instances"


@pytest.fixture(scope="module")
def five():
    """Instance 5 (3 NFZs, 7 tasks of every geometry) and its reference plan."""
    instance = load_instance(INSTANCES / "5.json")
    return instance, load_plan(INSTANCES / "plans" / "5.json", instance)
