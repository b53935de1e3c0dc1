"""`mpp.cp.precheck`: the necessary conditions of each (task, UAV) pair, by hand."""

from __future__ import annotations

import copy

import pytest
from foundation_support import NM_PER_EQUATOR_DEGREE

from mpp.cp.precheck import capable_uavs, pair_obstacles, precheck, reach
from mpp.errors import InfeasibleError
from mpp.io import instance_from_dict

DEG = NM_PER_EQUATOR_DEGREE
BASE: dict = {
    "format": "mpp-instance/1", "name": "pre",
    "uavs": [{"id": "u1", "type": "URAV", "base": [0, 0], "fuel_kg": 500}],
    "gcss": [{"id": "g1", "position": [0, 0], "max_uavs": 1, "types": ["URAV"],
              "coverage_nm": 300}],
    "tasks": [{"id": "t1", "kind": "TP", "geometry": {"type": "Point", "coordinates": [1, 0]},
               "duration_h": 0.5}],
}
"""A URAV on the equator and a 0.5 h photograph 1 degree (60.1 NM) east of it."""


def variant(**changes) -> dict:
    """BASE with ``uav``, ``gcs`` or ``task`` fields replaced (a task window replaces
    its duration)."""
    data = copy.deepcopy(BASE)
    for part, fields in changes.items():
        {"uav": data["uavs"][0], "gcs": data["gcss"][0], "task": data["tasks"][0]}[part] \
            .update(fields)
    if "window" in data["tasks"][0]:
        del data["tasks"][0]["duration_h"]
    return data


MAP_ZONE = {"type": "Polygon", "coordinates": [[[1, 0], [1.1, 0], [1.1, 0.1]]]}


@pytest.mark.parametrize(("changes", "reason"), [
    ({"task": {"kind": "MAP", "geometry": MAP_ZONE}},
     "no sensor for MAP (has EOIR_VIDEO, EOIR_THERMAL)"),
    ({"gcs": {"types": ["MALE"]}}, "no GCS accepts type URAV"),
    ({"gcs": {"coverage_nm": 30}}, "no GCS accepting URAV covers both its base and the task"),
    # 2 x 60.1 NM there and back, plus 0.5 h at 90 kt (EOIR_VIDEO / EOIR_THERMAL)
    ({"uav": {"range_nm": 100}},
     f"the round trip of {2 * DEG + 45:.1f} NM exceeds its range 100 NM"),
    # at the fastest profile, 120 kt, plus the task's 0.5 h
    ({"uav": {"autonomy_h": 1}},
     f"the round trip of {2 * DEG / 120 + 0.5:.2f} h exceeds its autonomy 1 h"),
    # at the thriftiest profile, economy 20 kg/h at 80 kt, plus 0.5 h at 15 kg/h
    ({"uav": {"fuel_kg": 10}},
     f"the round trip needs {2 * DEG * 20 / 80 + 7.5:.1f} kg of fuel, it carries 10 kg"),
    ({"task": {"window": [0.2, 0.7]}},
     f"it cannot reach the task by 0.2 h (needs {DEG / 120:.2f} h)"),
])
def test_each_obstacle_is_named(changes, reason):
    """Each condition fails alone, with its reason and the numbers computed by hand;
    precheck then names the task and the reason."""
    inst = instance_from_dict(variant(**changes))
    assert pair_obstacles(inst, inst.tasks[0], inst.uavs[0]) == [reason]
    assert capable_uavs(inst, inst.tasks[0]) == []
    with pytest.raises(InfeasibleError, match="task t1 needs 1 UAV") as info:
        precheck(inst)
    assert f"u1: {reason}" in str(info.value)


def test_a_feasible_pair_has_no_obstacle():
    """BASE itself passes every condition, and just inside each limit still does."""
    limits = {"range_nm": 2 * DEG + 45 + 0.1, "autonomy_h": 2 * DEG / 120 + 0.5 + 0.01,
              "fuel_kg": 2 * DEG * 20 / 80 + 7.5 + 0.1}
    for data in (BASE, variant(uav=limits), variant(task={"window": [DEG / 120, 1.0]})):
        inst = instance_from_dict(data)
        assert pair_obstacles(inst, inst.tasks[0], inst.uavs[0]) == []
        precheck(inst)


ESCORT: dict = variant()
ESCORT["tasks"] = [
    {"id": "e1", "kind": "ES", "duration_h": 0.5,
     "geometry": {"type": "LineString", "coordinates": [[1, 0], [4, 0]]}},
    {"id": "t2", "kind": "TP", "geometry": {"type": "Point", "coordinates": [4, 0.01]},
     "window": [1.1, 1.2]},
]
ESCORT["gcss"][0]["coverage_nm"] = 400
"""An escort moves its UAV 3 degrees east in 0.5 h: faster than flying (1.5 h at 120 kt)."""


def test_reach_goes_through_an_escort():
    """The least hours from the line's entry to its exit are the escort's 0.5 h, and to
    t2 (next to the exit) 1 degree, the escort and 0.01 degree; so the fixed t2 at 1.1 h,
    4 degrees away (2 h direct), is reachable and the precheck passes."""
    inst = instance_from_dict(ESCORT)
    geo, r = inst.geometry, reach(inst, 0)
    entry, exit_ = geo.entry_point[0], geo.exit_point[0]
    assert r.hours[entry, exit_] == pytest.approx(0.5)
    assert r.nm[entry, exit_] == pytest.approx(45.0)       # 0.5 h at EOIR_THERMAL's 90 kt
    assert r.kg[entry, exit_] == pytest.approx(7.5)        # 0.5 h at the loiter 15 kg/h
    base, t2 = geo.base_point[0], geo.entry_point[1]
    via = DEG / 120 + 0.5 + geo.length_nm[exit_, t2] / 120
    assert r.hours[base, t2] == pytest.approx(via)
    assert via < 1.1 < geo.length_nm[base, t2] / 120
    assert pair_obstacles(inst, inst.tasks[1], inst.uavs[0]) == []
    precheck(inst)
