"""The report's data: every plan of a front as flat columns (no drawing library).

The mission (NFZs, coverage, task shapes, bases) is written once; what changes with
the plan (routes, Gantt bars, window frames, who performs each task and when) is one
table per layer with a ``plan`` column, from which the page shows the selected plan's
rows. Everything is read through `mpp.plotting.layers`, as the static pictures are.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mpp.front import Front
from mpp.model import OBJECTIVES, Instance
from mpp.plotting._style import (
    LEG_COLOUR,
    LOITER_COLOUR,
    RETURN_COLOUR,
    TASK_COLOUR,
    objective_label,
    uav_colours,
)
from mpp.plotting.layers import PlanLayers, mission_layers, plan_layers, task_timing
from mpp.recommend import Recommendation, recommendation

DIGITS = 5
"""Coordinates are rounded to 1e-5 degrees (about a metre)."""
Columns = dict[str, list]
BAR_COLOURS = {"leg": LEG_COLOUR, "return": RETURN_COLOUR, "loiter": LOITER_COLOUR,
               "task": TASK_COLOUR}


@dataclass(frozen=True)
class ReportData:
    """Columns for each layer of the page (name to values, one entry a row)."""

    plans: Columns
    """One row per plan: the six objectives, UAVs used, provenance, a one-line summary."""
    routes: Columns
    """Per plan and flying UAV, its outbound route (``part`` "route") and its return."""
    bars: Columns
    """Gantt bars per plan: legs, loiters, tasks, returns."""
    windows: Columns
    """Fixed windows per plan and performing UAV, drawn as frames."""
    tasks: Columns
    """Per plan and task: where it is, its kind, timing, UAVs and start."""
    mission: dict[str, Columns]
    """The plan-independent layers: ``nfzs``, ``coverage``, ``gcss``, ``bases``,
    ``lines`` and ``polygons`` (task shapes)."""
    recommendation: Recommendation
    extent: tuple[float, float, float, float]


def report_data(instance: Instance, front: Front) -> ReportData:
    """The columns of the report of ``front``; raises `MppError` for an empty front and
    `PlanError` for a plan that cannot be timed."""
    chosen = recommendation(front)
    layers = [plan_layers(instance, plan) for plan in front.plans]
    seen = [p for lay in layers for r in lay.routes for p in (*r.outbound, *r.back)]
    mission = mission_layers(instance)
    box = np.array([mission.extent[:2], mission.extent[2:], *seen])
    return ReportData(
        plans=_plans(instance, front, layers, chosen),
        routes=_routes(instance, front, layers),
        bars=_rows(layers, _bar_rows),
        windows=_rows(layers, lambda lay: [
            {"uav": b.uav, "left": b.start_h, "right": b.end_h, "task": b.task}
            for b in lay.bars if b.kind == "window"]),
        tasks=_rows(layers, lambda lay: _task_rows(instance, lay)),
        mission=_mission(instance),
        recommendation=chosen,
        extent=(*box.min(axis=0), *box.max(axis=0)))


def _plans(instance: Instance, front: Front, layers: list[PlanLayers],
           chosen: Recommendation) -> Columns:
    provenance = front.provenance()
    rows = []
    for k, lay in enumerate(layers):
        o = lay.evaluation.objectives
        used = [r.uav for r in lay.routes]
        values = ", ".join(f"{objective_label(n)} {o[n]:.2f}" for n in OBJECTIVES)
        star = " (recommended)" if k == chosen.index else ""
        rows.append({"plan": k, "label": f"{k + 1:02d}", **{n: o[n] for n in OBJECTIVES},
                     "uavs_used": " ".join(used), "provenance": provenance[k],
                     "mark": "\u2605" if k == chosen.index else "",
                     "summary": f"<b>plan {k + 1:02d}</b>{star}: {values}; "
                                f"{len(used)} UAVs flying ({' '.join(used)}); found by "
                                f"{provenance[k]}"})
    return _columns(rows)


def _routes(instance: Instance, front: Front, layers: list[PlanLayers]) -> Columns:
    colours = uav_colours(instance)
    rows = []
    for k, (plan, lay) in enumerate(zip(front.plans, layers, strict=True)):
        for route in lay.routes:
            up, uav = plan.uavs[route.uav], instance.uav(route.uav)
            common = {"plan": k, "uav": route.uav, "type": uav.type, "gcs": up.gcs,
                      "sequence": " ".join(up.sequence), "colour": colours[route.uav]}
            for part, points, dash in (("route", route.outbound, "solid"),
                                       ("return", route.back, "dashed")):
                xs, ys = np.round(np.asarray(points, dtype=float), DIGITS).T
                rows.append({**common, "part": part, "dash": dash, "xs": xs, "ys": ys})
    return _columns(rows)


def _bar_rows(lay: PlanLayers) -> list[dict]:
    rows = []
    for b in lay.bars:
        if b.kind == "window":
            continue
        what = {"leg": f"leg to {b.task}", "return": "return", "loiter": f"loiter before "
                f"{b.task}", "task": f"task {b.task}"}[b.kind]
        if b.profile:
            what += f" ({b.profile})"
        rows.append({"uav": b.uav, "kind": b.kind, "left": b.start_h, "right": b.end_h,
                     "mid": (b.start_h + b.end_h) / 2, "colour": BAR_COLOURS[b.kind],
                     "hatch": " " if b.first_profile else "/", "what": what,
                     "label": b.task if b.kind == "task" else ""})
    return rows


def _task_rows(instance: Instance, lay: PlanLayers) -> list[dict]:
    return [{"id": t.id, "kind": t.kind, "x": round(t.entry[0], DIGITS),
             "y": round(t.entry[1], DIGITS), "timing": task_timing(t),
             "uavs": " ".join(lay.performers.get(t.id, ())),
             "start": lay.starts.get(t.id, float("nan"))} for t in instance.tasks]


def _rows(layers: list[PlanLayers], make) -> Columns:
    """``make(layers)`` rows for every plan, tagged with the plan's index, as columns."""
    return _columns([{"plan": k, **row} for k, lay in enumerate(layers) for row in make(lay)])


def _mission(instance: Instance) -> dict[str, Columns]:
    mission = mission_layers(instance)

    def shape(points) -> dict:
        xs, ys = np.round(np.asarray(points, dtype=float), DIGITS).T
        return {"xs": xs, "ys": ys}

    return {
        "nfzs": _columns([{"id": z.id, **shape(z.polygon)} for z in instance.nfzs]),
        "coverage": _columns([{"id": g.id, **shape(np.column_stack(c))}
                              for g, c in zip(instance.gcss, mission.coverage, strict=True)]),
        "gcss": _columns([{"id": g.id, "x": g.position[0], "y": g.position[1],
                           "coverage": g.coverage_nm, "max_uavs": g.max_uavs,
                           "types": " ".join(sorted(g.types))} for g in instance.gcss]),
        "bases": _columns([{"x": p[0], "y": p[1], "uavs": " ".join(u)}
                           for p, u in mission.bases]),
        "lines": _columns([{"id": t.id, **shape(t.coordinates)} for t in instance.tasks
                           if t.geometry_type == "LineString"]),
        "polygons": _columns([{"id": t.id, **shape(t.coordinates)} for t in instance.tasks
                              if t.geometry_type == "Polygon"]),
    }


def _columns(rows: list[dict]) -> Columns:
    """Rows (dicts with the same keys) as columns; no rows gives no columns."""
    return {key: [row[key] for row in rows] for key in (rows[0] if rows else {})}
