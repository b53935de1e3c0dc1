"""`plan_to_qgc`: one UAV's mission as a QGroundControl ``.plan`` file."""

from __future__ import annotations

import json

import pytest

from mpp.errors import PlanError
from mpp.evaluate import evaluate
from mpp.export import plan_to_qgc
from mpp.export.qgc import (
    MAV_CMD_NAV_LOITER_TIME,
    MAV_CMD_NAV_RETURN_TO_LAUNCH,
    MAV_CMD_NAV_TAKEOFF,
    MAV_CMD_NAV_WAYPOINT,
)

ITEM_KEYS = {"type", "autoContinue", "command", "doJumpId", "frame", "params"}


def loiters_at(items: list[dict], point) -> list[float]:
    """The seconds of the NAV_LOITER_TIME items at ``point`` (lon, lat)."""
    return [it["params"][0] for it in items if it["command"] == MAV_CMD_NAV_LOITER_TIME
            and it["params"][4:6] == [point[1], point[0]]]


def test_top_level_keys(five):
    """The file has QGC's top-level, mission, geofence and rally point keys."""
    instance, plan = five
    qgc = plan_to_qgc(instance, plan, "M1")
    assert qgc["fileType"] == "Plan" and qgc["version"] == 1
    assert qgc["groundStation"] == "QGroundControl"
    mission = qgc["mission"]
    assert {"version", "firmwareType", "vehicleType", "cruiseSpeed", "hoverSpeed",
            "plannedHomePosition", "items"} <= set(mission)
    assert mission["version"] == 2
    assert mission["plannedHomePosition"][:2] == [41.666, -1.041]  # lat, lon of Zaragoza
    assert mission["cruiseSpeed"] == pytest.approx(150 * 1852 / 3600)  # MALE economy
    assert qgc["geoFence"]["version"] == 2 and qgc["geoFence"]["circles"] == []
    assert qgc["rallyPoints"] == {"version": 2, "points": []}
    assert json.loads(json.dumps(qgc, allow_nan=False)) == qgc


@pytest.mark.parametrize("uav", ["M1", "M2", "R1", "R2"])
def test_item_order(five, uav):
    """Items are SimpleItems: take-off first, return to launch last, jump ids 1, 2, ..."""
    instance, plan = five
    items = plan_to_qgc(instance, plan, uav)["mission"]["items"]
    assert all(set(it) == ITEM_KEYS and it["type"] == "SimpleItem" for it in items)
    assert items[0]["command"] == MAV_CMD_NAV_TAKEOFF
    assert items[-1]["command"] == MAV_CMD_NAV_RETURN_TO_LAUNCH
    assert [it["doJumpId"] for it in items] == list(range(1, len(items) + 1))
    assert {it["command"] for it in items[1:-1]} <= {MAV_CMD_NAV_WAYPOINT,
                                                      MAV_CMD_NAV_LOITER_TIME}
    assert all(len(it["params"]) == 7 and it["frame"] == 3 for it in items)
    base = instance.uav(uav).base
    assert items[0]["params"][4:6] == [base[1], base[0]]  # QGC: lat before lon


@pytest.mark.parametrize("uav", ["M1", "M2", "R1", "R2"])
def test_tasks_in_sequence(five, uav):
    """Each task of the sequence has a waypoint at its entry, in the plan's order; a
    point or polygon task ends with a loiter of its duration in seconds."""
    instance, plan = five
    items = plan_to_qgc(instance, plan, uav)["mission"]["items"]
    waypoints = [tuple(it["params"][4:6]) for it in items if it["command"] == 16]
    position = 0
    for tid in plan.uavs[uav].sequence:
        task = instance.task(tid)
        entry = (task.entry[1], task.entry[0])
        position = waypoints.index(entry, position)
        if task.geometry_type != "LineString":
            assert loiters_at(items, task.entry)[-1] == pytest.approx(task.duration_h * 3600)


def test_wait_before_task_is_a_loiter(five):
    """M1 waits before T6: a loiter of the wait, then one of T6's duration, at T6."""
    instance, plan = five
    wait = next(v.loiter_h for v in evaluate(instance, plan).timelines["M1"].visits
                if v.task == "T6")
    assert wait > 0
    items = plan_to_qgc(instance, plan, "M1")["mission"]["items"]
    t6 = instance.task("T6")
    assert loiters_at(items, t6.entry) == pytest.approx([wait * 3600, t6.duration_h * 3600])


def test_line_task_is_flown_along(five):
    """R1's escort T3 (a LineString) is a chain of waypoints at the line's vertices."""
    instance, plan = five
    items = plan_to_qgc(instance, plan, "R1")["mission"]["items"]
    line = [[lat, lon] for lon, lat in instance.task("T3").coordinates]
    coords = [it["params"][4:6] for it in items if it["command"] == MAV_CMD_NAV_WAYPOINT]
    start = coords.index(line[0])
    assert coords[start:start + len(line)] == line


def test_geofence_is_the_nfzs(five):
    """Every NFZ is an exclusion polygon of [lat, lon] vertices."""
    instance, plan = five
    polygons = plan_to_qgc(instance, plan, "R2")["geoFence"]["polygons"]
    assert len(polygons) == len(instance.nfzs)
    for fence, zone in zip(polygons, instance.nfzs, strict=True):
        assert fence["inclusion"] is False and fence["version"] == 1
        assert fence["polygon"] == [[lat, lon] for lon, lat in zone.polygon]


def test_path_vertices_become_waypoints(five):
    """M1's legs around Z2 are waypoints at the NFZ vertices of its paths."""
    instance, plan = five
    items = plan_to_qgc(instance, plan, "M1")["mission"]["items"]
    coords = {tuple(it["params"][4:6]) for it in items if it["command"] == 16}
    z2 = {(lat, lon) for lon, lat in instance.nfzs[1].polygon}
    assert coords & z2


@pytest.mark.parametrize("uav", ["C1", "nobody"])
def test_idle_or_unknown_uav(five, uav):
    """An idle UAV (C1) or an unknown id has no mission: PlanError."""
    with pytest.raises(PlanError):
        plan_to_qgc(*five, uav)
