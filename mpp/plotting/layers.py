"""What the pictures and the report draw, as plain data (no drawing library).

`mission_layers` reads the instance (coverage outlines, NFZs, tasks, bases) and
`plan_layers` one plan (each UAV's route, its Gantt bars, who performs each task and
when), both through the same readers the exports use (`mpp.export.route`), so a
static picture, the HTML report, a GeoJSON file and a QGroundControl mission follow
the same vertices and the same times.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mpp.evaluate import Evaluation
from mpp.export.route import route_line, route_steps, timed_evaluation
from mpp.geo import GEOD, METRES_PER_NM
from mpp.model import Instance, Plan, Point, Task

CIRCLE_AZIMUTHS = 181
"""Azimuths at which a coverage circle is sampled (every 2 degrees)."""


def coverage_circle(centre: Point, radius_nm: float, n: int = CIRCLE_AZIMUTHS
                    ) -> tuple[np.ndarray, np.ndarray]:
    """The geodesic circle of ``radius_nm`` around ``centre``: closed lon and lat arrays."""
    azimuths = np.linspace(0.0, 360.0, n)
    lons, lats, _ = GEOD.fwd(np.full(n, centre[0]), np.full(n, centre[1]), azimuths,
                             np.full(n, radius_nm * METRES_PER_NM))
    return np.asarray(lons), np.asarray(lats)


def task_timing(task: Task) -> str:
    """A task's window (fixed) or duration, as the hover texts and captions say it."""
    if task.fixed:
        return f"window [{task.window[0]:g}, {task.window[1]:g}] h"
    return f"duration {task.duration_h:g} h"


@dataclass(frozen=True, slots=True)
class MissionLayers:
    """The instance on the map: everything but the routes."""

    coverage: tuple[tuple[np.ndarray, np.ndarray], ...]
    """Per GCS (instance order), its geodesic coverage outline: lon and lat arrays."""
    bases: tuple[tuple[Point, tuple[str, ...]], ...]
    """Each base position with the UAVs based there."""
    extent: tuple[float, float, float, float]
    """(lon0, lat0, lon1, lat1) framing GCSs, NFZs, tasks and bases, not the coverage."""


def mission_layers(instance: Instance) -> MissionLayers:
    """The mission's map layers that do not depend on a plan."""
    bases: dict[Point, list[str]] = {}
    for uav in instance.uavs:
        bases.setdefault(uav.base, []).append(uav.id)
    seen = [g.position for g in instance.gcss]
    seen += [p for z in instance.nfzs for p in z.polygon]
    seen += [p for t in instance.tasks for p in t.coordinates]
    seen += list(bases)
    return MissionLayers(
        coverage=tuple(coverage_circle(g.position, g.coverage_nm) for g in instance.gcss),
        bases=tuple((p, tuple(u)) for p, u in bases.items()),
        extent=extent(seen))


def extent(points: list[Point] | np.ndarray) -> tuple[float, float, float, float]:
    """The bounding box (lon0, lat0, lon1, lat1) of ``points``."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    (lon0, lat0), (lon1, lat1) = pts.min(axis=0), pts.max(axis=0)
    return float(lon0), float(lat0), float(lon1), float(lat1)


@dataclass(frozen=True, slots=True)
class Route:
    """One flying UAV's route: ``outbound`` from its base through its tasks to the last
    task's exit, ``back`` the return home; ``legs`` are the outbound legs' vertices
    (each from a base or task exit to a task entry), for direction arrows."""

    uav: str
    outbound: tuple[Point, ...]
    back: tuple[Point, ...]
    legs: tuple[tuple[Point, ...], ...]


@dataclass(frozen=True, slots=True)
class Bar:
    """One bar of the Gantt chart: ``kind`` is ``leg``, ``loiter``, ``task``, ``return``
    or ``window`` (a fixed task's window, drawn as a frame)."""

    uav: str
    kind: str
    start_h: float
    end_h: float
    task: str | None = None
    profile: str | None = None
    """The flight profile of a leg or return."""
    first_profile: bool = True
    """Whether ``profile`` is the UAV's first (default) one; others are hatched."""


@dataclass(frozen=True, slots=True)
class PlanLayers:
    """What one plan adds to the map and the Gantt chart."""

    evaluation: Evaluation
    routes: tuple[Route, ...]
    """Flying UAVs, in instance order."""
    bars: tuple[Bar, ...]
    performers: dict[str, tuple[str, ...]]
    """Each task's UAVs, in instance order."""
    starts: dict[str, float]
    """Each task's start time (h)."""


def plan_layers(instance: Instance, plan: Plan) -> PlanLayers:
    """The routes and Gantt bars of ``plan``, from its evaluation (`timed_evaluation`).

    Raises
    ------
    PlanError
        If the plan cannot be timed.
    """
    verdict = timed_evaluation(instance, plan)
    routes, bars = [], []
    performers: dict[str, list[str]] = {}
    starts: dict[str, float] = {}
    for uav in instance.uavs:
        timeline = verdict.timelines.get(uav.id)
        if timeline is None:
            continue
        steps = route_steps(instance, timeline)
        routes.append(Route(
            uav.id,
            route_line(tuple(s for s in steps if s.kind != "return")),
            route_line(tuple(s for s in steps if s.kind == "return")),
            tuple(s.points for s in steps if s.kind == "leg")))
        first = next(iter(uav.profiles))
        for leg in timeline.legs:
            bars.append(Bar(uav.id, "leg" if leg.task else "return", leg.depart_h,
                            leg.arrive_h, leg.task, leg.profile, leg.profile == first))
        for visit in timeline.visits:
            if visit.loiter_h > 0:
                bars.append(Bar(uav.id, "loiter", visit.start_h - visit.loiter_h,
                                visit.start_h, visit.task))
            bars.append(Bar(uav.id, "task", visit.start_h, visit.end_h, visit.task))
            task = instance.task(visit.task)
            if task.fixed:
                bars.append(Bar(uav.id, "window", task.window[0],
                                task.window[0] + task.duration_h, task.id))
            performers.setdefault(visit.task, []).append(uav.id)
            starts[visit.task] = visit.start_h
    return PlanLayers(verdict, tuple(routes), tuple(bars),
                      {t: tuple(u) for t, u in performers.items()}, starts)
