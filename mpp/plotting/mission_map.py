"""`plot_map`: the mission on a (lon, lat) map, with each UAV's route if a plan is given."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from mpp.model import Instance, Plan
from mpp.plotting._labels import place_labels
from mpp.plotting._style import (
    COVERAGE_COLOUR,
    NFZ_COLOUR,
    TASK_COLOUR,
    new_axes,
    uav_colours,
)
from mpp.plotting.layers import coverage_circle, extent, mission_layers, plan_layers

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["coverage_circle", "plot_map"]

LABEL_POINTS = 6.0
"""Font size of the map's labels (typographic points)."""


def plot_map(instance: Instance, plan: Plan | None = None, ax: Axes | None = None) -> Axes:
    """Draw the mission: GCS coverage outlines, NFZs, tasks, bases and, with ``plan``,
    each flying UAV's route (the path vertices of its legs) in its own colour, its
    return dashed, an arrowhead on each leg.

    Tasks are labelled by id (their windows are in the Gantt chart); labels are placed
    so that they do not collide, those with no free place left out (a note counts
    them); the legend sits outside the map, on its right.
    The view frames the GCSs, NFZs, tasks, bases and routes (coverage outlines may run
    off it). Longitude is on x and latitude on y, with the aspect 1/cos(mean latitude)
    so that distances look alike in both directions near the mission.

    Raises
    ------
    PlanError
        If ``plan`` cannot be timed.
    """
    from matplotlib.collections import LineCollection, PolyCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    ax = new_axes(ax, (9.0, 6.5))
    mission = mission_layers(instance)
    handles: list = []
    labels: list[tuple[tuple[float, float], str, dict]] = []
    seen = [mission.extent[:2], mission.extent[2:]]

    if instance.gcss:
        ax.add_collection(LineCollection([np.column_stack(c) for c in mission.coverage],
                                         colors=COVERAGE_COLOUR, linewidths=0.8, zorder=0))
        ax.plot(*zip(*(g.position for g in instance.gcss), strict=True), linestyle="none",
                marker="^", color="black", markersize=7, zorder=5)
        labels += [(g.position, f"{g.id} ({g.coverage_nm:g} NM, max {g.max_uavs})", {})
                   for g in instance.gcss]
        handles.append(Line2D([], [], color=COVERAGE_COLOUR, marker="^", markeredgecolor="black",
                              markerfacecolor="black", label="GCS and coverage"))

    if instance.nfzs:
        ax.add_collection(PolyCollection([z.polygon for z in instance.nfzs],
                                         facecolors=NFZ_COLOUR, alpha=0.35,
                                         edgecolors=NFZ_COLOUR, linewidths=1, zorder=1))
        for zone in instance.nfzs:
            centre = np.mean(zone.polygon, axis=0)
            ax.text(centre[0], centre[1], zone.id, ha="center", va="center",
                    fontsize=LABEL_POINTS, color="darkred", in_layout=False)
        handles.append(Patch(facecolor=NFZ_COLOUR, alpha=0.35, label="no-fly zone"))

    _draw_tasks(ax, instance)
    handles.append(Line2D([], [], color=TASK_COLOUR, marker="o", linewidth=3, alpha=0.7,
                          label="task"))

    positions = [p for p, _ in mission.bases]
    ax.plot(*zip(*positions, strict=True), linestyle="none", marker="s", color="black",
            markerfacecolor="white", markersize=7, zorder=6)
    labels += [(p, " ".join(u), {"fontweight": "bold"}) for p, u in mission.bases]
    labels += [(t.entry, t.id, {"color": "darkgreen"}) for t in instance.tasks]
    handles.append(Line2D([], [], color="black", marker="s", markerfacecolor="white",
                          linestyle="none", label="base"))

    if plan is not None:
        handles += _draw_routes(ax, instance, plan, seen)

    _frame(ax, extent(seen))
    ax.set_xlabel("longitude (deg E)")
    ax.set_ylabel("latitude (deg N)")
    ax.grid(True, alpha=0.3)
    ax.legend(handles=handles, fontsize="x-small", loc="upper left",
              bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, ncols=1 + len(handles) // 28)
    left_out = _place(ax, labels)
    if left_out:
        ax.text(1.0, -0.07, f"{left_out} of {len(labels)} labels left out where crowded",
                transform=ax.transAxes, ha="right", va="top", fontsize=LABEL_POINTS,
                in_layout=False)
    return ax


def _draw_tasks(ax: Axes, instance: Instance) -> None:
    """Points as dots, lines as thick strokes, polygons filled: one artist per shape."""
    from matplotlib.collections import LineCollection, PolyCollection

    by_type: dict[str, list] = {"Point": [], "LineString": [], "Polygon": []}
    for task in instance.tasks:
        by_type[task.geometry_type].append(task.coordinates)
    if by_type["Point"]:
        ax.plot(*np.array([c[0] for c in by_type["Point"]]).T, linestyle="none", marker="o",
                color=TASK_COLOUR, markersize=6, zorder=3)
    if by_type["LineString"]:
        ax.add_collection(LineCollection(by_type["LineString"], colors=TASK_COLOUR,
                                         linewidths=3, alpha=0.7, zorder=2))
    if by_type["Polygon"]:
        ax.add_collection(PolyCollection(by_type["Polygon"], facecolors=TASK_COLOUR,
                                         alpha=0.3, edgecolors=TASK_COLOUR, zorder=2))


def _draw_routes(ax: Axes, instance: Instance, plan: Plan, seen: list) -> list:
    """Each flying UAV's route (one artist for all outbound routes, one for all returns,
    one quiver for the arrowheads); returns the legend handles."""
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D

    colours = uav_colours(instance)
    layers = plan_layers(instance, plan)
    outbound = [(r.outbound, colours[r.uav]) for r in layers.routes if len(r.outbound) > 1]
    back = [(r.back, colours[r.uav]) for r in layers.routes if len(r.back) > 1]
    for lines, style in ((outbound, "solid"), (back, "dashed")):
        if lines:
            ax.add_collection(LineCollection([np.asarray(p) for p, _ in lines],
                                             colors=[c for _, c in lines], linestyles=style,
                                             linewidths=1.4, zorder=4))
    seen += [p for r in layers.routes for p in (*r.outbound, *r.back)]
    arrows = [(*_arrow(leg), colours[r.uav]) for r in layers.routes for leg in r.legs
              if len(leg) > 1]
    if arrows:
        x, y, u, v, c = zip(*arrows, strict=True)
        norm = np.hypot(u, v)
        ax.quiver(x, y, np.divide(u, norm), np.divide(v, norm), color=c, angles="xy",
                  pivot="middle", scale=1 / 0.09, scale_units="inches", width=0.004,
                  headwidth=4, headlength=4, headaxislength=3.5, zorder=4)
    handles = []
    for route in layers.routes:
        up, uav = plan.uavs[route.uav], instance.uav(route.uav)
        n = len(up.sequence)
        handles.append(Line2D([], [], color=colours[route.uav], linewidth=1.4,
                              label=f"{route.uav} {uav.type} via {up.gcs}, {n} task"
                                    + "s" * (n != 1)))
    handles.append(Line2D([], [], color="grey", linestyle="--", label="return"))
    return handles


def _arrow(points: tuple) -> tuple[float, float, float, float]:
    """Where an arrowhead goes on a leg: the middle of its longest segment, and that
    segment's direction (x, y, dx, dy)."""
    segments = list(zip(points[:-1], points[1:], strict=True))
    a, b = max(segments, key=lambda s: math.dist(s[0], s[1]))
    return (a[0] + b[0]) / 2, (a[1] + b[1]) / 2, b[0] - a[0], b[1] - a[1]


def _frame(ax: Axes, box: tuple[float, float, float, float]) -> None:
    """Fit the view to ``box`` with a margin, at the aspect of its mean latitude."""
    lon0, lat0, lon1, lat1 = box
    pad = max(0.06 * max(lon1 - lon0, lat1 - lat0), 0.1)
    ax.set_xlim(lon0 - pad, lon1 + pad)
    ax.set_ylim(lat0 - pad, lat1 + pad)
    ax.set_aspect(1.0 / math.cos(math.radians((lat0 + lat1) / 2)), adjustable="box")


def _place(ax: Axes, labels: list[tuple[tuple[float, float], str, dict]]) -> int:
    """Write ``labels`` (anchor, text, style; the first placed first) beside their
    anchors without collisions, once the figure's layout (and so the scale of the map)
    is known; returns how many had no free place and were left out."""
    fig = ax.get_figure(root=True)
    fig.draw_without_rendering()
    to_points = 72.0 / fig.dpi
    anchors = ax.transData.transform([a for a, _, _ in labels]) * to_points
    sizes = np.array([(0.6 * LABEL_POINTS * len(text), 1.2 * LABEL_POINTS)
                      for _, text, _ in labels])
    corners = place_labels(anchors, sizes, gap=LABEL_POINTS)
    for (anchor, text, style), corner, origin in zip(labels, corners, anchors, strict=True):
        if np.isnan(corner[0]):
            continue
        ax.annotate(text, anchor, xytext=tuple(corner - origin), textcoords="offset points",
                    ha="left", va="bottom", fontsize=LABEL_POINTS, in_layout=False,
                    annotation_clip=True, **style)
    return int(np.isnan(corners[:, 0]).sum())
