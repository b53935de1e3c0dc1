"""Reading and writing the instance and plan files of MODEL.md.

`instance_from_dict` parses raw JSON into domain objects and checks every rule once;
what it returns is valid, and nothing is returned when anything is wrong. Files are
written atomically (a temporary file renamed into place), never half-written.
"""

from __future__ import annotations

import copy
import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from mpp import catalogue
from mpp._checks import Reader, number
from mpp.errors import InstanceError, MppError, PlanError
from mpp.front import Front
from mpp.model import (
    ALLEN_RELATIONS,
    VEHICLE_RELATIONS,
    Assignment,
    Dependency,
    FrozenMap,
    Gcs,
    Instance,
    Nfz,
    Plan,
    Point,
    Profile,
    Task,
    TaskKind,
    TaskPlan,
    Uav,
    UavPlan,
)
from mpp.output import atomic_file

INSTANCE_FORMAT = "mpp-instance/1"
PLAN_FORMAT = "mpp-plan/1"
UAV_FIELDS = ("range_nm", "autonomy_h", "cost_per_h", "max_speed_kt", "max_fuel_kg")


# ----------------------------------------------------------------------------- files

def read_json(path: str | os.PathLike, error: type[MppError]) -> Any:
    """Read a JSON file, turning every failure into ``error`` naming the file."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise error(f"{path}: cannot read the file ({exc.__class__.__name__}: {exc})") from None
    try:
        return json.loads(text, parse_constant=_reject_constant)
    except ValueError as exc:
        raise error(f"{path}: not valid JSON ({exc})") from None
    except RecursionError:
        raise error(f"{path}: JSON nested too deeply") from None


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a JSON number")


def write_json(path: str | os.PathLike, data: Any, *, force: bool = True) -> None:
    """Write ``data`` as JSON to ``path`` atomically; refuse to overwrite unless ``force``.

    Bad paths and failing writes raise one `OutputError` line (`mpp.output.atomic_file`).
    """
    text = json.dumps(data, indent=1, allow_nan=False) + "\n"
    with atomic_file(path, force=force) as tmp:
        tmp.write_text(text, encoding="utf-8")


def load_instance(path: str | os.PathLike) -> Instance:
    """Load and validate an ``mpp-instance/1`` file."""
    return instance_from_dict(read_json(path, InstanceError))


def load_plan(path: str | os.PathLike, instance: Instance) -> Plan:
    """Load an ``mpp-plan/1`` file for ``instance``."""
    return plan_from_dict(read_json(path, PlanError), instance)


def save_plan(path: str | os.PathLike, plan: Plan, instance: Instance, *,
              force: bool = True) -> None:
    """Write ``plan`` with the objectives `evaluate` gives it."""
    write_json(path, plan_to_dict(plan, instance), force=force)


# ------------------------------------------------------------------------- instance

def instance_from_dict(data: Any) -> Instance:
    """Build a validated `Instance` from parsed JSON; raise `InstanceError` otherwise."""
    top = Reader(data, "instance", InstanceError)
    top.reject_typos(("format", "name", "description", "sensors", "task_kinds", "uav_types",
                      "uavs", "gcss", "nfzs", "tasks", "dependencies"))
    if top.has("format") and top.raw("format") != INSTANCE_FORMAT:
        top.fail(f"'format' must be {INSTANCE_FORMAT!r}, not {top.raw('format')!r}")
    name = top.string("name")
    description = top.raw("description", "")
    if not isinstance(description, str):
        top.fail("'description' must be a string")

    speeds = _sensor_speeds(top)
    kinds = _task_kinds(top, speeds)
    types = _uav_types(top, speeds)
    uavs = tuple(_unique(
        [_uav(Reader(u, f"uavs[{i}]", InstanceError), types, speeds)
         for i, u in enumerate(top.array("uavs"))], "uavs"))
    if not uavs:
        top.fail("'uavs' must list at least one UAV")
    gcss = tuple(_unique(
        [_gcs(Reader(g, f"gcss[{i}]", InstanceError), types)
         for i, g in enumerate(top.array("gcss"))], "gcss"))
    nfzs = tuple(_unique(
        [_nfz(Reader(z, f"nfzs[{i}]", InstanceError)) for i, z in enumerate(top.array("nfzs", []))],
        "nfzs"))
    tasks = tuple(_unique(
        [_task(Reader(t, f"tasks[{i}]", InstanceError), kinds)
         for i, t in enumerate(top.array("tasks"))], "tasks"))
    if not tasks:
        top.fail("'tasks' must list at least one task")
    task_ids = {t.id: t for t in tasks}
    deps = tuple(_dependency(Reader(d, f"dependencies[{i}]", InstanceError), task_ids)
                 for i, d in enumerate(top.array("dependencies", [])))
    _check_dependencies(deps, task_ids)

    instance = Instance(
        name=name, description=description, sensor_speeds_kt=FrozenMap(speeds),
        task_kinds=FrozenMap(kinds), uavs=uavs, gcss=gcss, nfzs=nfzs, tasks=tasks,
        dependencies=deps, source=FrozenMap(copy.deepcopy(dict(data))),
    )
    _check_nfzs(instance)
    _check_reachability(instance)
    return instance


def instance_to_dict(instance: Instance) -> dict:
    """The instance as it was read (it is immutable, so that is what it is)."""
    return json.loads(json.dumps(dict(instance.source)))


def _unique(items: list, collection: str) -> list:
    seen: set[str] = set()
    for i, item in enumerate(items):
        if item.id in seen:
            raise InstanceError(f"{collection}[{i}]: duplicate id {item.id!r}")
        seen.add(item.id)
    return items


def _entries(top: Reader, key: str) -> list[tuple[str, Any, str]]:
    """Catalogue overrides given as ``{name: spec}`` or ``[{name, ...}]``."""
    raw = top.raw(key, {})
    if isinstance(raw, Mapping):
        return [(str(k), v, f"{key}.{k}") for k, v in raw.items()]
    if isinstance(raw, list):
        out = []
        for i, spec in enumerate(raw):
            r = Reader(spec, f"{key}[{i}]", InstanceError)
            out.append((r.string("name"), spec, f"{key}[{i}]"))
        return out
    top.fail(f"'{key}' must be an object or an array")
    return []


def _sensor_speeds(top: Reader) -> dict[str, float]:
    speeds = dict(catalogue.SENSOR_SPEEDS_KT)
    for name, spec, where in _entries(top, "sensors"):
        if isinstance(spec, Mapping):
            speeds[name] = Reader(spec, where, InstanceError).number("speed_kt", positive=True)
        else:
            speeds[name] = number(spec, f"{where}: speed", _failer(where), positive=True)
    return speeds


def _failer(where: str):
    def fail(rule: str) -> None:
        raise InstanceError(f"{where}: {rule}")
    return fail


def _known_sensors(r: Reader, key: str, speeds: Mapping[str, float],
                   default: Any = None) -> list[str]:
    names = r.strings(key) if default is None else r.strings(key, default)
    for s in names:
        if s not in speeds:
            r.fail(f"unknown sensor {s!r} in '{key}' (known: {', '.join(speeds)})")
    return names


def _task_kinds(top: Reader, speeds: Mapping[str, float]) -> dict[str, TaskKind]:
    specs = {k: dict(v) for k, v in catalogue.TASK_KINDS.items()}
    for name, spec, where in _entries(top, "task_kinds"):
        r = Reader(spec, where, InstanceError)
        base = specs.get(name, {})
        sensors = _known_sensors(r, "sensors", speeds, base.get("sensors"))
        multi = r.boolean("multi_uav", base.get("multi_uav", False))
        specs[name] = {"sensors": sensors, "multi_uav": multi}
    return {k: TaskKind(k, frozenset(v["sensors"]), v["multi_uav"]) for k, v in specs.items()}


def _profile(spec: Any, where: str) -> Profile:
    r = Reader(spec, where, InstanceError)
    return Profile(r.number("speed_kt", positive=True), r.number("fuel_rate_kg_h", minimum=0))


def _profiles(spec: Any, where: str) -> dict[str, Profile]:
    if not isinstance(spec, Mapping) or not spec:
        raise InstanceError(f"{where}: must be a non-empty object of profiles")
    return {str(k): _profile(v, f"{where}.{k}") for k, v in spec.items()}


def _uav_fields(r: Reader, base: Mapping[str, Any], speeds: Mapping[str, float]) -> dict:
    """The type fields of ``base`` with the overrides found in ``r`` applied."""
    out: dict[str, Any] = {}
    for key in UAV_FIELDS:
        positive = key != "cost_per_h"
        if r.has(key) or key not in base:
            out[key] = r.number(key, positive=positive, minimum=0)
        else:
            out[key] = base[key]
    out["sensors"] = (_known_sensors(r, "sensors", speeds) if r.has("sensors") or
                      "sensors" not in base else list(base["sensors"]))
    out["profiles"] = (_profiles(r.raw("profiles"), f"{r.where}.profiles")
                       if r.has("profiles") or "profiles" not in base else base["profiles"])
    out["loiter"] = (_profile(r.raw("loiter"), f"{r.where}.loiter")
                     if r.has("loiter") or "loiter" not in base else base["loiter"])
    return out


def _uav_types(top: Reader, speeds: Mapping[str, float]) -> dict[str, dict]:
    types: dict[str, dict] = {}
    for name, spec in catalogue.UAV_TYPES.items():
        types[name] = {
            **{k: float(spec[k]) for k in UAV_FIELDS}, "sensors": list(spec["sensors"]),
            "profiles": {k: Profile(**v) for k, v in spec["profiles"].items()},
            "loiter": Profile(**spec["loiter"]),
        }
    for name, spec, where in _entries(top, "uav_types"):
        types[name] = _uav_fields(Reader(spec, where, InstanceError), types.get(name, {}), speeds)
    return types


def _point(value: Any, where: str) -> Point:
    fail = _failer(where)
    if not isinstance(value, list | tuple) or len(value) != 2:
        fail("a position must be [lon, lat]")
    lon = number(value[0], "longitude", fail)
    lat = number(value[1], "latitude", fail)
    if not -180 <= lon <= 180:
        fail(f"longitude {lon:g} is outside [-180, 180]")
    if not -90 <= lat <= 90:
        fail(f"latitude {lat:g} is outside [-90, 90]")
    return (lon, lat)


def _uav(r: Reader, types: Mapping[str, dict], speeds: Mapping[str, float]) -> Uav:
    uid = r.string("id")
    r.where = f"{r.where} (UAV {uid!r})"
    r.reject_typos(("id", "type", "base", "fuel_kg", *UAV_FIELDS, "sensors", "profiles",
                    "loiter"))
    type_name = r.string("type")
    if type_name not in types:
        r.fail(f"unknown UAV type {type_name!r} (known: {', '.join(types)})")
    fields = _uav_fields(r, types[type_name], speeds)
    fuel = r.number("fuel_kg", minimum=0)
    if fuel > fields["max_fuel_kg"]:
        r.fail(f"fuel_kg {fuel:g} exceeds max_fuel_kg {fields['max_fuel_kg']:g}")
    return Uav(
        id=uid, type=type_name, base=_point(r.raw("base"), f"{r.where}.base"), fuel_kg=fuel,
        **{k: fields[k] for k in UAV_FIELDS}, sensors=tuple(fields["sensors"]),
        profiles=FrozenMap(fields["profiles"]), loiter=fields["loiter"],
    )


def _gcs(r: Reader, types: Mapping[str, dict]) -> Gcs:
    gid = r.string("id")
    r.where = f"{r.where} (GCS {gid!r})"
    r.reject_typos(("id", "position", "max_uavs", "types", "coverage_nm"))
    allowed = r.strings("types")
    for t in allowed:
        if t not in types:
            r.fail(f"unknown UAV type {t!r} in 'types'")
    return Gcs(gid, _point(r.raw("position"), f"{r.where}.position"),
               r.integer("max_uavs", minimum=0), frozenset(allowed),
               r.number("coverage_nm", positive=True))


def _ring(value: Any, where: str) -> tuple[Point, ...]:
    """An open ring of at least 3 distinct points forming a simple polygon."""
    if not isinstance(value, list):
        raise InstanceError(f"{where}: a ring must be an array of [lon, lat]")
    pts = [_point(p, f"{where}[{i}]") for i, p in enumerate(value)]
    if len(pts) >= 2 and pts[0] == pts[-1]:
        pts = pts[:-1]
    if len(set(pts)) < 3:
        raise InstanceError(f"{where}: a polygon needs at least 3 distinct vertices")
    poly = shapely.Polygon(pts)
    if not poly.is_valid or poly.area <= 0:
        reason = shapely.is_valid_reason(poly)
        raise InstanceError(f"{where}: not a simple polygon ({reason})")
    return tuple(pts)


def _nfz(r: Reader) -> Nfz:
    zid = r.string("id")
    return Nfz(zid, _ring(r.raw("polygon"), f"{r.where} (NFZ {zid!r}).polygon"))


def _task(r: Reader, kinds: Mapping[str, TaskKind]) -> Task:
    tid = r.string("id")
    r.where = f"{r.where} (task {tid!r})"
    r.reject_typos(("id", "kind", "geometry", "window", "duration_h", "uavs_required"))
    kind = r.string("kind")
    if kind not in kinds:
        r.fail(f"unknown task kind {kind!r} (known: {', '.join(kinds)})")
    geo = Reader(r.raw("geometry"), f"{r.where}.geometry", InstanceError)
    gtype = geo.string("type")
    allowed = catalogue.KIND_GEOMETRIES.get(kind, ("Point", "LineString", "Polygon"))
    if gtype not in allowed:
        geo.fail(f"a {kind} task needs a {' or '.join(allowed)} geometry, not {gtype!r}")
    coords = geo.raw("coordinates")
    where = f"{geo.where}.coordinates"
    if gtype == "Point":
        p = _point(coords, where)
        vertices, entry, exit_ = (p,), p, p
    elif gtype == "LineString":
        if not isinstance(coords, list) or len(coords) < 2:
            geo.fail("a LineString needs at least 2 positions")
        vertices = tuple(_point(c, f"{where}[{i}]") for i, c in enumerate(coords))
        if len(set(vertices)) < 2:
            geo.fail("a LineString needs 2 distinct positions")
        entry, exit_ = vertices[0], vertices[-1]
    else:
        if not isinstance(coords, list) or len(coords) != 1:
            geo.fail("a Polygon must have exactly one ring (holes are not supported)")
        vertices = _ring(coords[0], f"{where}[0]")
        c = shapely.Polygon(vertices).centroid
        entry = exit_ = (float(c.x), float(c.y))

    has_window, has_duration = r.has("window"), r.has("duration_h")
    if has_window == has_duration:
        r.fail("give exactly one of 'window' (fixed times) or 'duration_h' (unfixed)")
    window = None
    if has_window:
        w = r.raw("window")
        if not isinstance(w, list) or len(w) != 2:
            r.fail("'window' must be [start_h, end_h]")
        start = number(w[0], "window start", r.fail, minimum=0)
        end = number(w[1], "window end", r.fail)
        if end < start:
            r.fail(f"window end {end:g} is before its start {start:g}")
        window, duration = (start, end), end - start
    else:
        duration = r.number("duration_h", minimum=0)
    required = r.integer("uavs_required", 1, minimum=1)
    if required > 1 and not kinds[kind].multi_uav:
        r.fail(f"uavs_required {required} on {kind}, which is not a multi-UAV kind")
    return Task(tid, kind, gtype, vertices, entry, exit_, duration, window, required)


def _dependency(r: Reader, tasks: Mapping[str, Task]) -> Dependency:
    r.reject_typos(("type", "a", "b"))
    dtype = r.string("type")
    if dtype not in ALLEN_RELATIONS + VEHICLE_RELATIONS:
        r.fail(f"unknown dependency type {dtype!r} "
               f"(known: {', '.join(ALLEN_RELATIONS + VEHICLE_RELATIONS)})")
    a, b = r.string("a"), r.string("b")
    for end in (a, b):
        if end not in tasks:
            r.fail(f"unknown task {end!r}")
    if a == b:
        r.fail(f"relates task {a!r} to itself")
    return Dependency(dtype, a, b)


def _check_dependencies(deps: tuple[Dependency, ...], tasks: Mapping[str, Task]) -> None:
    """Reject dependencies that contradict each other, the durations or the fixed windows."""
    vehicle: dict[frozenset[str], str] = {}
    group: dict[str, str] = {t: t for t in tasks}

    def root(t: str) -> str:
        while group[t] != t:
            t = group[t]
        return t

    for i, d in enumerate(deps):
        where = f"dependencies[{i}] ({d.type} {d.a!r} {d.b!r})"
        ta, tb = tasks[d.a], tasks[d.b]
        if d.type in VEHICLE_RELATIONS:
            pair = frozenset((d.a, d.b))
            if vehicle.setdefault(pair, d.type) != d.type:
                raise InstanceError(f"{where}: contradicts a {vehicle[pair]} on the same tasks")
            if d.type == "same_uav":
                if ta.uavs_required != tb.uavs_required:
                    raise InstanceError(f"{where}: the tasks need different numbers of UAVs")
                group[root(d.a)] = root(d.b)
        elif not _relation_possible(d.type, ta, tb):
            if ta.fixed or tb.fixed:
                raise InstanceError(f"{where}: contradicts the tasks' fixed windows "
                                    "(or the start of the mission at 0 h)")
            raise InstanceError(f"{where}: impossible with durations "
                                f"{ta.duration_h:g} h and {tb.duration_h:g} h")
    for i, d in enumerate(deps):
        if d.type == "diff_uav" and root(d.a) == root(d.b):
            raise InstanceError(f"dependencies[{i}] (diff_uav {d.a!r} {d.b!r}): contradicts "
                                "the same_uav dependencies that link these tasks")


def _relation_possible(relation: str, ta: Task, tb: Task) -> bool:
    """Whether starts ``s_a``, ``s_b`` (fixed, or any time >= 0) can satisfy the relation.

    Every Allen relation bounds the offset ``s_b - s_a`` to an interval given the two
    durations; the windows (or ``start >= 0``) bound it too; both must meet.
    """
    da, db = ta.duration_h, tb.duration_h
    lo, hi = {
        "before": (da, math.inf),
        "meets": (da, da),
        "overlaps": (max(0.0, da - db), da),
        "starts": (max(0.0, da - db), 0.0),
        "during": (da - db, 0.0),
        "finishes": (da - db, min(0.0, da - db)),
        "equals": (max(0.0, da - db), min(0.0, da - db)),
    }[relation]
    a_lo, a_hi = (ta.window[0], ta.window[0]) if ta.fixed else (0.0, math.inf)
    b_lo, b_hi = (tb.window[0], tb.window[0]) if tb.fixed else (0.0, math.inf)
    return max(lo, b_lo - a_hi) <= min(hi, b_hi - a_lo) + 1e-6


def _check_nfzs(instance: Instance) -> None:
    """No base, GCS or task point may lie inside a no-fly zone."""
    owners = [f"UAV {u.id!r}: its base" for u in instance.uavs]
    owners += [f"GCS {g.id!r}: its position" for g in instance.gcss]
    points = [u.base for u in instance.uavs] + [g.position for g in instance.gcss]
    for t in instance.tasks:
        owners += [f"task {t.id!r}: its geometry"] * len(t.checked_points)
        points += t.checked_points
    geoms = shapely.points(np.array(points, dtype=float).reshape(-1, 2))
    for zone in instance.nfzs:
        inside = np.flatnonzero(shapely.contains(shapely.Polygon(zone.polygon), geoms))
        if len(inside):
            raise InstanceError(f"{owners[inside[0]]} lies inside NFZ {zone.id!r}")


def _check_reachability(instance: Instance) -> None:
    """Every leg a plan may need (base to task, task to task, task to base) must exist."""
    geo = instance.geometry
    for u_idx, u in enumerate(instance.uavs):
        base = geo.base_point[u_idx]
        for t_idx, t in enumerate(instance.tasks):
            if not instance.capable_sensors(t, u):
                continue
            if math.isinf(geo.length_nm[base, geo.entry_point[t_idx]]) or math.isinf(
                    geo.length_nm[geo.exit_point[t_idx], base]):
                raise InstanceError(
                    f"task {t.id!r}: no path around the NFZs joins it to UAV {u.id!r}'s base")
    legs = geo.length_nm[np.ix_(geo.exit_point, geo.entry_point)]
    for a, b in zip(*np.nonzero(np.isinf(legs)), strict=False):
        if a != b:
            raise InstanceError(f"tasks {instance.tasks[a].id!r} and {instance.tasks[b].id!r}: "
                                "no path around the NFZs joins them")


# ----------------------------------------------------------------------------- plan

def plan_from_dict(data: Any, instance: Instance) -> Plan:
    """Build a `Plan` for ``instance`` from parsed JSON; raise `PlanError` if malformed.

    Structure and ids are checked here; whether the plan obeys the rules is `evaluate`'s
    judgement (unknown sensors, profiles or GCSs are violations, not errors).
    """
    top = Reader(data, "plan", PlanError)
    if top.has("format") and top.raw("format") != PLAN_FORMAT:
        top.fail(f"'format' must be {PLAN_FORMAT!r}, not {top.raw('format')!r}")
    if top.has("instance") and top.raw("instance") != instance.name:
        top.fail(f"is for instance {top.raw('instance')!r}, not {instance.name!r}")
    tasks: dict[str, TaskPlan] = {}
    for tid, spec in top.mapping("tasks").items():
        r = Reader(spec, f"plan.tasks.{tid}", PlanError)
        if tid not in instance.task_index:
            r.fail(f"the instance has no task {tid!r}")
        uavs: dict[str, Assignment] = {}
        for uid, a in r.mapping("uavs").items():
            ar = Reader(a, f"{r.where}.uavs.{uid}", PlanError)
            if uid not in instance.uav_index:
                ar.fail(f"the instance has no UAV {uid!r}")
            uavs[uid] = Assignment(ar.string("sensor"), ar.string("profile"))
        tasks[tid] = TaskPlan(r.number("start_h"), FrozenMap(uavs))
    flying: dict[str, UavPlan] = {}
    for uid, spec in top.mapping("uavs", {}).items():
        r = Reader(spec, f"plan.uavs.{uid}", PlanError)
        if uid not in instance.uav_index:
            r.fail(f"the instance has no UAV {uid!r}")
        sequence = r.strings("sequence", []) if r.has("sequence") else []
        for tid in sequence:
            if tid not in instance.task_index:
                r.fail(f"the instance has no task {tid!r}")
        if len(set(sequence)) != len(sequence):
            r.fail("'sequence' lists a task twice")
        gcs = r.string("gcs") if sequence else r.string("gcs", None)
        ret = r.string("return_profile") if sequence else r.string("return_profile", None)
        flying[uid] = UavPlan(gcs, tuple(sequence), ret)
    return Plan(FrozenMap(tasks), FrozenMap(flying))


def plan_to_dict(plan: Plan, instance: Instance | None = None) -> dict:
    """The plan as ``mpp-plan/1`` JSON; with ``instance``, its evaluated objectives too."""
    out: dict[str, Any] = {"format": PLAN_FORMAT}
    if instance is not None:
        out["instance"] = instance.name
    out["tasks"] = {
        tid: {"start_h": tp.start_h,
              "uavs": {u: {"sensor": a.sensor, "profile": a.profile} for u, a in tp.uavs.items()}}
        for tid, tp in plan.tasks.items()
    }
    out["uavs"] = {
        uid: {"gcs": up.gcs, "sequence": list(up.sequence), "return_profile": up.return_profile}
        for uid, up in plan.uavs.items()
    }
    if instance is not None:
        from mpp.evaluate import evaluate

        objectives = evaluate(instance, plan).objectives
        if objectives is not None:
            out["objectives"] = dict(objectives)
    return out


# ----------------------------------------------------------------------------- front

FRONT_FORMAT = "mpp-front/1"


def front_to_dict(front: Front, instance: Instance) -> dict:
    """The front as ``mpp-front/1`` JSON, each plan with its evaluated objectives."""
    return {"format": FRONT_FORMAT, "instance": front.instance,
            "objectives": list(front.objectives), "method": front.method,
            "exact": front.exact, "points": [list(p) for p in front.points],
            "plans": [plan_to_dict(p, instance) for p in front.plans],
            "stats": dict(front.stats)}


def front_from_dict(data: Any, instance: Instance) -> Front:
    """Read an ``mpp-front/1`` object for ``instance``; raise `PlanError` if malformed."""
    from mpp.model import OBJECTIVES

    top = Reader(data, "front", PlanError)
    if top.raw("format") != FRONT_FORMAT:
        top.fail(f"'format' must be {FRONT_FORMAT!r}")
    objectives = top.strings("objectives")
    for name in objectives:
        if name not in OBJECTIVES:
            top.fail(f"unknown objective {name!r}")
    points = []
    for i, p in enumerate(top.array("points")):
        if not isinstance(p, list) or len(p) != len(objectives):
            top.fail(f"points[{i}] must hold {len(objectives)} numbers")
        points.append(tuple(number(v, f"points[{i}]", top.fail) for v in p))
    plans = [plan_from_dict(p, instance) for p in top.array("plans")]
    if len(plans) != len(points):
        top.fail(f"{len(points)} points but {len(plans)} plans")
    exact = top.boolean("exact")
    return Front(top.string("instance"), tuple(objectives), top.string("method"), exact,
                 tuple(points), tuple(plans), FrozenMap(top.mapping("stats", {})))


def load_front(path: str | os.PathLike, instance: Instance) -> Front:
    """Load an ``mpp-front/1`` file for ``instance``."""
    return front_from_dict(read_json(path, PlanError), instance)


def save_front(path: str | os.PathLike, front: Front, instance: Instance, *,
               force: bool = True) -> None:
    """Write ``front`` atomically."""
    write_json(path, front_to_dict(front, instance), force=force)
