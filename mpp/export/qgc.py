"""One UAV's part of a plan as a QGroundControl ``.plan`` file (JSON, plan version 1).

The mission (version 2) is a list of ``SimpleItem`` MAVLink mission items:

- ``22`` NAV_TAKEOFF at the UAV's base;
- ``16`` NAV_WAYPOINT at each inner vertex of each leg's path (around the NFZs);
- at each task, ``16`` at its entry, then ``19`` NAV_LOITER_TIME there for as long as
  the plan waits before the task (only when it waits), then the task itself: for a
  LineString task ``16`` at each further vertex of the line, for any other task ``19``
  at the entry with ``param1`` = the task's duration in seconds (none for a zero
  duration);
- ``16`` at each inner vertex of the return path, then ``20`` NAV_RETURN_TO_LAUNCH.

``params`` are ``[param1, param2, param3, param4, lat, lon, alt]``: QGC puts latitude
before longitude, unlike the ``[lon, lat]`` of mpp and GeoJSON. Altitude is not
modelled by mpp; every item flies at one altitude (metres above home, frame 3,
MAV_FRAME_GLOBAL_RELATIVE_ALT). Every NFZ of the instance becomes an exclusion polygon of
the geofence. Times are not part of a QGC mission: the operator launches the UAV at the
plan's departure time, and the waits keep it on schedule when it flies its profiles.
"""

from __future__ import annotations

from mpp.errors import PlanError
from mpp.export.route import route_steps, timed_evaluation
from mpp.model import Instance, Plan, Point

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_LOITER_TIME = 19
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
MAV_CMD_NAV_TAKEOFF = 22
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
MAV_AUTOPILOT_PX4 = 12
MAV_TYPE_FIXED_WING = 1
METRES_PER_SECOND_PER_KNOT = 1852.0 / 3600.0
DEFAULT_ALTITUDE_M = 1000.0
"""The altitude (m above home) of every item: mpp does not model altitude."""
TAKEOFF_PITCH_DEG = 15.0
"""``param1`` of NAV_TAKEOFF: the minimum pitch of a fixed-wing take-off."""
WAIT_TOLERANCE_H = 1e-6


def plan_to_qgc(instance: Instance, plan: Plan, uav_id: str, *,
                altitude_m: float = DEFAULT_ALTITUDE_M,
                firmware_type: int = MAV_AUTOPILOT_PX4,
                vehicle_type: int = MAV_TYPE_FIXED_WING) -> dict:
    """The mission of UAV ``uav_id`` in ``plan`` as a QGroundControl ``.plan`` dict.

    ``cruiseSpeed`` is the speed of the profile of the UAV's first leg and
    ``hoverSpeed`` its loiter speed, both in m/s. The plan is not judged here: check
    it with `mpp.evaluate` before flying it.

    Raises
    ------
    PlanError
        If the instance has no such UAV, the UAV does not fly in the plan, or the plan
        cannot be timed.
    """
    if uav_id not in instance.uav_index:
        raise PlanError(f"the instance has no UAV {uav_id!r}")
    verdict = timed_evaluation(instance, plan)
    if uav_id not in verdict.timelines:
        raise PlanError(f"UAV {uav_id!r} does not fly in this plan")
    uav, timeline = instance.uav(uav_id), verdict.timelines[uav_id]
    items: list[dict] = []

    def add(command: int, point: Point | None, p1: float = 0.0) -> None:
        lat, lon = (point[1], point[0]) if point is not None else (0.0, 0.0)
        alt = altitude_m if point is not None else 0.0
        items.append({"type": "SimpleItem", "autoContinue": True, "command": command,
                      "doJumpId": len(items) + 1, "frame": MAV_FRAME_GLOBAL_RELATIVE_ALT,
                      "params": [float(p1), 0.0, 0.0, 0.0, float(lat), float(lon),
                                 float(alt)]})

    visits = {v.task: v for v in timeline.visits}
    add(MAV_CMD_NAV_TAKEOFF, uav.base, TAKEOFF_PITCH_DEG)
    for step in route_steps(instance, timeline):
        if step.kind == "leg":
            for p in step.points[1:]:
                add(MAV_CMD_NAV_WAYPOINT, p)  # the last one is the task's entry
            wait_h = visits[step.task].loiter_h
            if wait_h > WAIT_TOLERANCE_H:
                add(MAV_CMD_NAV_LOITER_TIME, step.points[-1], wait_h * 3600.0)
        elif step.kind == "task":
            task = instance.task(step.task)
            if task.geometry_type == "LineString":
                for p in step.points[1:]:
                    add(MAV_CMD_NAV_WAYPOINT, p)
            elif task.duration_h > 0:
                add(MAV_CMD_NAV_LOITER_TIME, task.entry, task.duration_h * 3600.0)
        else:
            for p in step.points[1:-1]:
                add(MAV_CMD_NAV_WAYPOINT, p)
            add(MAV_CMD_NAV_RETURN_TO_LAUNCH, None)

    cruise = uav.profiles[timeline.legs[0].profile].speed_kt
    return {
        "fileType": "Plan",
        "version": 1,
        "groundStation": "QGroundControl",
        "mission": {
            "version": 2,
            "firmwareType": firmware_type,
            "vehicleType": vehicle_type,
            "cruiseSpeed": cruise * METRES_PER_SECOND_PER_KNOT,
            "hoverSpeed": uav.loiter.speed_kt * METRES_PER_SECOND_PER_KNOT,
            "plannedHomePosition": [float(uav.base[1]), float(uav.base[0]), 0.0],
            "items": items,
        },
        "geoFence": {
            "version": 2,
            "polygons": [{"polygon": [[float(lat), float(lon)] for lon, lat in z.polygon],
                          "inclusion": False, "version": 1} for z in instance.nfzs],
            "circles": [],
        },
        "rallyPoints": {"version": 2, "points": []},
    }
