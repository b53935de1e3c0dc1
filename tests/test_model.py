"""The immutable model: frozen objects that pickle and judge the same after a round trip."""

from __future__ import annotations

import dataclasses
import pickle

import pytest
from foundation_support import tiny_dict, tiny_plan

from mpp.evaluate import evaluate
from mpp.io import instance_from_dict, plan_from_dict
from mpp.model import FrozenMap


def test_frozen_map_is_read_only_and_hashable():
    """FrozenMap has no item assignment, hashes by content and survives pickling."""
    m = FrozenMap({"a": 1, "b": 2})
    with pytest.raises(TypeError):
        m["a"] = 3  # type: ignore[index]
    assert hash(m) == hash(FrozenMap({"a": 1, "b": 2})) and list(m) == ["a", "b"]
    assert pickle.loads(pickle.dumps(m)) == m


def test_model_objects_are_frozen():
    """Tasks, UAVs and plans cannot be changed after loading."""
    inst = instance_from_dict(tiny_dict())
    plan = plan_from_dict(tiny_plan(), inst)
    with pytest.raises(dataclasses.FrozenInstanceError):
        inst.tasks[0].duration_h = 9  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        plan.uavs["u1"].gcs = "g2"  # type: ignore[misc]
    assert isinstance(inst.tasks, tuple) and isinstance(inst.uavs[0].sensors, tuple)
    assert hash(plan) == hash(plan_from_dict(tiny_plan(), inst))


def test_instance_pickles_with_its_geometry():
    """An instance sent to a worker process judges a plan exactly as the original does."""
    inst = instance_from_dict(tiny_dict())
    plan = plan_from_dict(tiny_plan(), inst)
    expected = evaluate(inst, plan).objectives
    copy = pickle.loads(pickle.dumps(inst))
    assert evaluate(copy, plan).objectives == expected
    assert copy.uav("u1") == inst.uav("u1") and copy.task_index == inst.task_index
