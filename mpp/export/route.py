"""Where a plan makes each UAV fly: its timeline cut into legs and task traversals.

Exporters and plots share this reading of a plan, so a route drawn on a map, written to
GeoJSON or uploaded to QGroundControl follows the same vertices: the path vertices of
each leg (`mpp.geo.Geometry.path`), then, at a LineString task, its vertices from entry
to exit (a Point or Polygon task is entered and left at one point).
"""

from __future__ import annotations

from dataclasses import dataclass

from mpp.errors import PlanError
from mpp.evaluate import Evaluation, Timeline, evaluate
from mpp.model import Instance, Plan, Point


@dataclass(frozen=True, slots=True)
class RouteStep:
    """One piece of a route: a ``"leg"`` to a task, the ``"task"`` itself, or the
    ``"return"`` home; ``points`` are its vertices, both ends included."""

    kind: str
    task: str | None
    profile: str | None
    points: tuple[Point, ...]


def timed_evaluation(instance: Instance, plan: Plan) -> Evaluation:
    """`evaluate` the plan; raise `PlanError` when it cannot even be timed.

    A timed but infeasible plan is returned as it is: the caller decides what to do.
    """
    verdict = evaluate(instance, plan)
    if verdict.objectives is None:
        why = "; ".join(str(v) for v in verdict.violations[:3]) or "it lacks assignments"
        raise PlanError(f"the plan cannot be timed ({why})")
    return verdict


def route_steps(instance: Instance, timeline: Timeline) -> tuple[RouteStep, ...]:
    """The legs, task traversals and return of one UAV's timeline, in flight order."""
    geo = instance.geometry
    steps: list[RouteStep] = []
    for leg in timeline.legs:
        points = geo.path(leg.from_point, leg.to_point)
        if leg.task is None:
            steps.append(RouteStep("return", None, leg.profile, points))
            continue
        steps.append(RouteStep("leg", leg.task, leg.profile, points))
        task = instance.task(leg.task)
        inside = task.coordinates if task.geometry_type == "LineString" else (task.entry,)
        steps.append(RouteStep("task", task.id, None, tuple(inside)))
    return tuple(steps)


def route_line(steps: tuple[RouteStep, ...]) -> tuple[Point, ...]:
    """The route as one chain of vertices, repeated consecutive vertices dropped."""
    line: list[Point] = []
    for step in steps:
        for p in step.points:
            if not line or line[-1] != p:
                line.append(p)
    return tuple(line)
