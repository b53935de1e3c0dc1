"""Helpers of the GA tests: the fixture instances and plans, the repository's instances."""

from __future__ import annotations

from pathlib import Path

import mpp
from mpp.io import instance_from_dict
from mpp.model import Instance, Plan

DATA = Path(__file__).parent / "data"
INSTANCES = Path(__file__).parents[2] / "instances"


def load_pair(name: str) -> tuple[Instance, Plan]:
    """The fixture instance ``name`` and its hand-made feasible plan."""
    instance = mpp.load(DATA / f"{name}.json")
    return instance, mpp.load_plan(DATA / f"{name}_plan.json", instance)


def repository_pairs() -> list[tuple[Path, Path]]:
    """(instance, plan) files of ``instances/`` that both exist."""
    plans = INSTANCES / "plans"
    return [(i, plans / i.name) for i in sorted(INSTANCES.glob("*.json"))
            if (plans / i.name).exists()]


def shift_instance(window: tuple[float, float] = (10.0, 11.0), *,
                   before: bool = True) -> Instance:
    """One MALE, an unfixed task X (1 h), a fixed task Y (``X before Y`` if ``before``)."""
    return instance_from_dict({
        "format": "mpp-instance/1", "name": "shift",
        "uavs": [{"id": "M1", "type": "MALE", "base": [-3.7, 40.4], "fuel_kg": 2500}],
        "gcss": [{"id": "G1", "position": [-3.6, 40.4], "max_uavs": 1, "types": ["MALE"],
                  "coverage_nm": 300}],
        "tasks": [
            {"id": "X", "kind": "TP", "geometry": {"type": "Point", "coordinates": [-3.0, 40.4]},
             "duration_h": 1.0},
            {"id": "Y", "kind": "TP", "geometry": {"type": "Point", "coordinates": [-3.0, 41.0]},
             "window": list(window)},
        ],
        "dependencies": [{"type": "before", "a": "X", "b": "Y"}] if before else [],
    })
