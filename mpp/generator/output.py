"""The timed reference of a generated mission written as ``mpp-instance/1`` and
``mpp-plan/1`` JSON, with the constraints derived from it (`constraints`)."""

from __future__ import annotations

import random
from dataclasses import dataclass

from mpp.generator import constraints, routes
from mpp.generator.routes import PREFIX, DraftTask, DraftUav
from mpp.generator.theatre import Theatre
from mpp.generator.timing import Totals
from mpp.io import INSTANCE_FORMAT, PLAN_FORMAT
from mpp.model import Point


@dataclass(frozen=True)
class Reference:
    """Everything drawn before the constraints: places, routes, NFZs and the timing."""

    theatre: Theatre
    sites: list[Point]
    """GCS positions."""
    fleet: list[DraftUav]
    tasks: list[DraftTask]
    zones: list[tuple[Point, ...]]
    paths: dict[int, list[tuple[Point, ...]]]
    """Per flying UAV: the vertices of each leg's path around the NFZs."""
    starts: list[float]
    figures: dict[int, Totals]
    profiles: dict[tuple[int, int], str]


def mission_data(ref: Reference, fixed_share: float, n_deps: int, seed: int,
                 rng: random.Random) -> tuple[dict, dict]:
    """The instance and the reference plan as JSON objects (the plan without objectives)."""
    uav_ids, task_ids = _ids(ref.fleet, len(ref.tasks), rng)
    return (_instance(ref, uav_ids, task_ids, fixed_share, n_deps, seed, rng),
            _plan(ref, uav_ids, task_ids))


def _ids(fleet: list[DraftUav], n_tasks: int,
         rng: random.Random) -> tuple[list[str], list[str]]:
    """UAV ids by type (R1, M1, H1, C1, ...) and task ids in an order unrelated to routes."""
    seen: dict[str, int] = {}
    uav_ids = []
    for x in fleet:
        seen[x.type] = seen.get(x.type, 0) + 1
        uav_ids.append(f"{PREFIX[x.type]}{seen[x.type]}")
    width = len(str(n_tasks))
    order = list(range(n_tasks))
    rng.shuffle(order)
    task_ids = [""] * n_tasks
    for k, t in enumerate(order):
        task_ids[t] = f"T{k + 1:0{width}d}"
    return uav_ids, task_ids


def _instance(ref: Reference, uav_ids: list[str], task_ids: list[str], fixed_share: float,
              n_deps: int, seed: int, rng: random.Random) -> dict:
    theatre, fleet, drafts, starts, figures = (ref.theatre, ref.fleet, ref.tasks, ref.starts,
                                               ref.figures)
    gcs_data = constraints.gcs_entries(ref.sites, fleet, drafts, ref.paths, theatre.radius_nm,
                                       rng)
    uav_data = []
    for u, x in enumerate(fleet):
        s = routes.spec(x.type)
        entry = {"id": uav_ids[u], "type": x.type, "base": list(x.base_lonlat)}
        if x.route:
            entry["fuel_kg"] = constraints.margin(figures[u].fuel_kg, s["max_fuel_kg"], rng)
            autonomy = constraints.margin(figures[u].flight_time_h, s["autonomy_h"], rng, 1)
            if autonomy < s["autonomy_h"]:
                entry["autonomy_h"] = autonomy
        else:
            entry["fuel_kg"] = float(round(s["max_fuel_kg"] * rng.uniform(0.4, 0.8)))
        uav_data.append(entry)
    fixed = set(rng.sample(range(len(drafts)), round(fixed_share * len(drafts))))
    task_data = []
    for t in sorted(range(len(drafts)), key=task_ids.__getitem__):
        d = drafts[t]
        coords = [list(p) for p in d.coordinates]
        geometry = {"type": d.geometry_type,
                    "coordinates": coords[0] if d.geometry_type == "Point" else
                    coords if d.geometry_type == "LineString" else [coords + [coords[0]]]}
        entry = {"id": task_ids[t], "kind": d.kind, "geometry": geometry}
        if t in fixed:
            entry["window"] = list(constraints.interval(d, starts[t]))
        else:
            entry["duration_h"] = d.duration_h
        if len(d.sensors) > 1:
            entry["uavs_required"] = len(d.sensors)
        task_data.append(entry)
    deps = [{"type": r, "a": task_ids[a], "b": task_ids[b]}
            for r, a, b in constraints.draw_dependencies(drafts, starts, n_deps, rng)]
    lat, lon = theatre.lat0, theatre.lon0
    description = (
        f"Generated mission (mpp generate, seed {seed}): {len(drafts)} tasks, {len(fleet)} "
        f"UAVs, {len(ref.sites)} GCSs, {len(ref.zones)} NFZs in a theatre "
        f"{2 * theatre.radius_nm:.0f} NM wide around ({lon:.3f}, {lat:.3f}); bases and "
        "GCSs on the land side of a synthetic coast. Feasible by construction: the "
        "reference plan is written alongside.")
    return {
        "format": INSTANCE_FORMAT,
        "name": f"gen-t{len(drafts)}-u{len(fleet)}-s{seed}",
        "description": description,
        "uavs": uav_data,
        "gcss": [{"id": f"G{g + 1}", **e} for g, e in enumerate(gcs_data)],
        "nfzs": [{"id": f"Z{z + 1}", "polygon": [list(p) for p in ring]}
                 for z, ring in enumerate(ref.zones)],
        "tasks": task_data,
        "dependencies": deps,
    }


def _plan(ref: Reference, uav_ids: list[str], task_ids: list[str]) -> dict:
    """The reference plan as ``mpp-plan/1`` JSON (without objectives)."""
    fleet, drafts, starts, profiles = ref.fleet, ref.tasks, ref.starts, ref.profiles
    tasks = {}
    for t in sorted(range(len(drafts)), key=task_ids.__getitem__):
        assigned = {uav_ids[u]: {"sensor": s,
                                 "profile": profiles[u, fleet[u].route.index(t)]}
                    for u, s in drafts[t].sensors.items()}
        tasks[task_ids[t]] = {"start_h": starts[t], "uavs": assigned}
    flying = {uav_ids[u]: {"gcs": f"G{x.gcs + 1}", "sequence": [task_ids[t] for t in x.route],
                           "return_profile": profiles[u, len(x.route)]}
              for u, x in enumerate(fleet) if x.route}
    return {"format": PLAN_FORMAT, "tasks": tasks, "uavs": flying}
