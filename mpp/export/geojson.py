"""A plan as an RFC 7946 GeoJSON FeatureCollection, for GIS tools (QGIS, geojson.io).

Coordinates are ``[lon, lat]``; polygon rings are closed and their exterior runs
counter-clockwise (RFC 7946, section 3.1.6). Every feature has a ``role`` property:
``route`` (one LineString per flying UAV), ``task``, ``nfz``, ``gcs`` or ``base``.
The collection carries the foreign members ``instance``, ``feasible`` and ``objectives``.
"""

from __future__ import annotations

from collections.abc import Sequence

from mpp.export.route import route_line, route_steps, timed_evaluation
from mpp.model import Instance, Plan, Point


def plan_to_geojson(instance: Instance, plan: Plan) -> dict:
    """The plan and its mission as a GeoJSON FeatureCollection (a JSON-ready dict).

    Raises
    ------
    PlanError
        If the plan cannot be timed (a flying UAV lacks an assignment or a profile).
        An infeasible but timed plan is exported with ``"feasible": false``.
    """
    verdict = timed_evaluation(instance, plan)
    features: list[dict] = []
    for uid, timeline in verdict.timelines.items():
        uav, up = instance.uav(uid), plan.uavs[uid]
        line = route_line(route_steps(instance, timeline))
        features.append(_feature(_line(line), {
            "role": "route", "uav": uid, "type": uav.type, "gcs": up.gcs,
            "sequence": list(up.sequence), "return_profile": up.return_profile,
            "departure_h": timeline.departure_h, "return_h": timeline.return_h,
            "distance_nm": timeline.distance_nm, "fuel_kg": timeline.fuel_kg,
            "flight_time_h": timeline.flight_time_h, "cost": timeline.cost,
        }))
    for task in instance.tasks:
        tp = plan.tasks.get(task.id)
        start = tp.start_h if tp is not None else None
        features.append(_feature(_task_geometry(task.geometry_type, task.coordinates), {
            "role": "task", "id": task.id, "kind": task.kind, "fixed": task.fixed,
            "window": list(task.window) if task.window is not None else None,
            "duration_h": task.duration_h, "uavs_required": task.uavs_required,
            "start_h": start, "end_h": None if start is None else start + task.duration_h,
            "uavs": list(tp.uavs) if tp is not None else [],
            "sensors": {u: a.sensor for u, a in tp.uavs.items()} if tp is not None else {},
        }))
    for zone in instance.nfzs:
        features.append(_feature(_polygon(zone.polygon), {"role": "nfz", "id": zone.id}))
    for gcs in instance.gcss:
        features.append(_feature(_point(gcs.position), {
            "role": "gcs", "id": gcs.id, "max_uavs": gcs.max_uavs,
            "types": sorted(gcs.types), "coverage_nm": gcs.coverage_nm,
            "uavs": [u for u in verdict.timelines if plan.uavs[u].gcs == gcs.id],
        }))
    bases: dict[Point, list[str]] = {}
    for uav in instance.uavs:
        bases.setdefault(uav.base, []).append(uav.id)
    for position, uavs in bases.items():
        features.append(_feature(_point(position), {"role": "base", "uavs": uavs}))
    return {"type": "FeatureCollection", "instance": instance.name,
            "feasible": verdict.feasible, "objectives": dict(verdict.objectives),
            "features": features}


def _feature(geometry: dict, properties: dict) -> dict:
    return {"type": "Feature", "geometry": geometry, "properties": properties}


def _position(p: Point) -> list[float]:
    return [float(p[0]), float(p[1])]


def _point(p: Point) -> dict:
    return {"type": "Point", "coordinates": _position(p)}


def _line(points: Sequence[Point]) -> dict:
    if len(points) == 1:  # a UAV whose only task sits on its base: a zero-length line
        points = (points[0], points[0])
    return {"type": "LineString", "coordinates": [_position(p) for p in points]}


def _polygon(ring: Sequence[Point]) -> dict:
    """A Polygon from an open ring: closed, exterior counter-clockwise."""
    pts = list(ring)
    if _signed_area(pts) < 0:
        pts.reverse()
    return {"type": "Polygon", "coordinates": [[_position(p) for p in [*pts, pts[0]]]]}


def _task_geometry(kind: str, coordinates: Sequence[Point]) -> dict:
    if kind == "Point":
        return _point(coordinates[0])
    if kind == "LineString":
        return _line(coordinates)
    return _polygon(coordinates)


def _signed_area(ring: Sequence[Point]) -> float:
    """Twice the shoelace area of an open ring in the (lon, lat) plane; > 0 if CCW."""
    return sum(x0 * y1 - x1 * y0
               for (x0, y0), (x1, y1) in zip(ring, [*ring[1:], ring[0]], strict=True))
