"""`plot_map`: the mission on a (lon, lat) map, with each UAV's route if a plan is given."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from mpp.export.route import route_steps, timed_evaluation
from mpp.geo import GEOD, METRES_PER_NM
from mpp.model import Instance, Plan, Point
from mpp.plotting._style import (
    COVERAGE_COLOUR,
    NFZ_COLOUR,
    TASK_COLOUR,
    new_axes,
    uav_colours,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

CIRCLE_AZIMUTHS = 181
"""Azimuths at which a coverage circle is sampled (every 2 degrees)."""


def coverage_circle(centre: Point, radius_nm: float, n: int = CIRCLE_AZIMUTHS
                    ) -> tuple[np.ndarray, np.ndarray]:
    """The geodesic circle of ``radius_nm`` around ``centre``: closed lon and lat arrays."""
    azimuths = np.linspace(0.0, 360.0, n)
    lons, lats, _ = GEOD.fwd(np.full(n, centre[0]), np.full(n, centre[1]), azimuths,
                             np.full(n, radius_nm * METRES_PER_NM))
    return np.asarray(lons), np.asarray(lats)


def plot_map(instance: Instance, plan: Plan | None = None, ax: Axes | None = None) -> Axes:
    """Draw the mission: GCS coverage circles, NFZs, tasks, bases and, with ``plan``,
    each flying UAV's route (the path vertices of its legs) in its own colour, its
    return dashed, an arrowhead on each leg.

    The view frames the GCSs, NFZs, tasks, bases and routes (coverage circles may run
    off it).
    Longitude is on x and latitude on y, with the aspect 1/cos(mean latitude) so that
    distances look alike in both directions near the mission.

    Raises
    ------
    PlanError
        If ``plan`` cannot be timed.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    ax = new_axes(ax, (8.0, 7.0))
    handles: list = []
    seen: list[Point] = [g.position for g in instance.gcss]
    seen += [p for z in instance.nfzs for p in z.polygon]
    seen += [p for t in instance.tasks for p in t.coordinates]
    seen += [u.base for u in instance.uavs]

    for gcs in instance.gcss:
        lons, lats = coverage_circle(gcs.position, gcs.coverage_nm)
        ax.fill(lons, lats, color=COVERAGE_COLOUR, alpha=0.08, zorder=0)
        ax.plot(lons, lats, color=COVERAGE_COLOUR, linewidth=0.8, alpha=0.8, zorder=0)
        ax.plot(*gcs.position, marker="^", color="black", markersize=9, zorder=5)
        ax.annotate(f"{gcs.id} ({gcs.coverage_nm:g} NM, max {gcs.max_uavs})", gcs.position,
                    textcoords="offset points", xytext=(6, -12), fontsize="x-small")
    if instance.gcss:
        handles.append(Patch(facecolor=COVERAGE_COLOUR, alpha=0.3, edgecolor=COVERAGE_COLOUR,
                             label="GCS and coverage"))

    for zone in instance.nfzs:
        lons, lats = zip(*zone.polygon, strict=True)
        ax.fill(lons, lats, facecolor=NFZ_COLOUR, alpha=0.35, edgecolor=NFZ_COLOUR,
                linewidth=1, zorder=1)
        ax.annotate(zone.id, (float(np.mean(lons)), float(np.mean(lats))), ha="center",
                    va="center", fontsize="x-small", color="darkred")
    if instance.nfzs:
        handles.append(Patch(facecolor=NFZ_COLOUR, alpha=0.35, label="no-fly zone"))

    for task in instance.tasks:
        lons, lats = zip(*task.coordinates, strict=True)
        if task.geometry_type == "Point":
            ax.plot(lons, lats, marker="o", color=TASK_COLOUR, markersize=8, zorder=3)
        elif task.geometry_type == "LineString":
            ax.plot(lons, lats, color=TASK_COLOUR, linewidth=3, alpha=0.7, zorder=2)
        else:
            ax.fill(lons, lats, facecolor=TASK_COLOUR, alpha=0.3, edgecolor=TASK_COLOUR,
                    zorder=2)
        when = (f"[{task.window[0]:g}, {task.window[1]:g}] h" if task.fixed
                else f"{task.duration_h:g} h")
        ax.annotate(f"{task.id} {task.kind} {when}", task.entry, textcoords="offset points",
                    xytext=(6, 6), fontsize="x-small", color="darkgreen")
    handles.append(Line2D([], [], color=TASK_COLOUR, marker="o", linewidth=3, alpha=0.7,
                          label="task"))

    bases: dict[Point, list[str]] = {}
    for uav in instance.uavs:
        bases.setdefault(uav.base, []).append(uav.id)
    for position, uavs in bases.items():
        ax.plot(*position, marker="s", color="black", markerfacecolor="white", markersize=8,
                zorder=6)
        ax.annotate(" ".join(uavs), position, textcoords="offset points", xytext=(6, 4),
                    fontsize="x-small", fontweight="bold")
    handles.append(Line2D([], [], color="black", marker="s", markerfacecolor="white",
                          linestyle="none", label="base"))

    if plan is not None:
        colours = uav_colours(instance)
        for uid, timeline in timed_evaluation(instance, plan).timelines.items():
            colour = colours[uid]
            for step in route_steps(instance, timeline):
                if len(step.points) < 2:
                    continue
                seen += step.points
                lons, lats = zip(*step.points, strict=True)
                style = "--" if step.kind == "return" else "-"
                ax.plot(lons, lats, color=colour, linestyle=style, linewidth=1.6, zorder=4)
                if step.kind != "task":
                    _arrow(ax, step.points, colour)
            uav = instance.uav(uid)
            handles.append(Line2D([], [], color=colour, linewidth=1.6,
                                  label=f"{uid} {uav.type} via {plan.uavs[uid].gcs}: "
                                        + " ".join(plan.uavs[uid].sequence)))
        handles.append(Line2D([], [], color="grey", linestyle="--", label="return"))

    # Frame the mission, not the coverage circles (a 300 NM circle would dwarf it).
    seen = np.array(seen, dtype=float)
    (lon0, lat0), (lon1, lat1) = seen.min(axis=0), seen.max(axis=0)
    pad = max(0.15 * max(lon1 - lon0, lat1 - lat0), 0.2)
    ax.set_xlim(lon0 - pad, lon1 + pad)
    ax.set_ylim(lat0 - pad, lat1 + pad)
    ax.set_aspect(1.0 / math.cos(math.radians((lat0 + lat1) / 2)), adjustable="box")
    ax.set_xlabel("longitude (deg E)")
    ax.set_ylabel("latitude (deg N)")
    ax.grid(True, alpha=0.3)
    ax.legend(handles=handles, fontsize="x-small", loc="best")
    return ax


def _arrow(ax: Axes, points: tuple[Point, ...], colour) -> None:
    """An arrowhead halfway along the longest segment of a leg, showing its direction."""
    segments = list(zip(points[:-1], points[1:], strict=True))
    a, b = max(segments, key=lambda s: math.dist(s[0], s[1]))
    mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
    ahead = (mid[0] + (b[0] - a[0]) * 0.01, mid[1] + (b[1] - a[1]) * 0.01)
    ax.annotate("", xy=ahead, xytext=mid, zorder=4,
                arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 1.2})
