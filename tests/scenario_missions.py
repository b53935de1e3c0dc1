"""Tiny scenario missions for differential tests: a second generator, independent of
`random_missions`.

`random_missions` draws positions uniformly in a 1.2-degree square around 40N 3W and
UAVs of random catalogue types. This one builds a mission from a *scenario*, for what
that one rarely draws:

- a random place on Earth (|lat| <= 58), positions laid out in nautical miles;
- a fleet that is mostly *twins*: 2-3 UAVs identical but for their id (same type, base,
  fuel and overrides, which the model orders by `mpp.cp.symmetry`), sometimes with a
  near-twin (another fuel, base or autonomy) or a stranger;
- custom task kinds that need 2-3 UAVs, so that ``uavs_required`` meets the twins, and
  custom UAV types;
- tasks in one or two tight clusters 15-90 NM from the bases;
- a hidden timetable: intervals first, then Allen relations they satisfy (chains of
  2-3, now and then reversed), plus same_uav / diff_uav; fixed windows just reachable
  at the fastest profile, or reachable hours early (loiter), or durations only;
- fuel, range and autonomy just around one sortie; GCSs of capacity 1, with type
  limits, and coverage radii cut between tasks; a no-fly wall between a base and a
  cluster.

`small_scenario(rng, limit)` draws until the mission loads and the brute force has at
most ``limit`` decision sets; its description lists the scenario's features. Used by
``scripts/crosscheck.py --generator`` and ``tests/cp/test_random_crosscheck.py``; on
778 missions (2026-12-24) every optimum and front, cut short or not, matched the brute
force.
"""

from __future__ import annotations

import copy
import math
import random

from pyproj import Geod
from random_missions import decision_list

from mpp.errors import InstanceError
from mpp.io import instance_from_dict
from mpp.model import Instance

GEOD = Geod(ellps="WGS84")

CATALOGUE = {  # type -> (sensors, economy (kt, kg/h), fast, loiter, max fuel)
    "URAV": (("EOIR_VIDEO", "EOIR_THERMAL"), (80, 20), (120, 35), (60, 15), 500.0),
    "MALE": (("EOIR", "MPR"), (150, 60), (250, 120), (100, 50), 2500.0),
    "HALE": (("EOIR_VIDEO", "ISAR"), (300, 120), (400, 200), (200, 100), 6000.0),
    "UCAV": (("EOIR", "SAR"), (300, 400), (450, 700), (200, 350), 9000.0),
}
KINDS = {  # catalogue kind -> accepted sensors, geometry
    "MON": ({"EOIR_VIDEO", "ISAR"}, ("Point", "Polygon")),
    "ES": ({"EOIR_THERMAL", "SAR"}, ("LineString",)),
    "TP": ({"EOIR", "EOIR_VIDEO", "EOIR_THERMAL"}, ("Point",)),
    "MAP": ({"SAR", "ISAR", "MPR"}, ("Polygon",)),
}
ALLEN = ("before", "meets", "overlaps", "starts", "during", "finishes", "equals")


class Frame:
    """East/north offsets in NM around an origin, turned into [lon, lat]."""

    def __init__(self, lon: float, lat: float) -> None:
        self.lon, self.lat = lon, lat
        self.k = math.cos(math.radians(lat))

    def at(self, east: float, north: float) -> list[float]:
        return [round(self.lon + east / (60.0 * self.k), 5), round(self.lat + north / 60.0, 5)]


def nm(a: list[float], b: list[float]) -> float:
    """The geodesic distance between two [lon, lat] points, in NM."""
    return GEOD.inv(a[0], a[1], b[0], b[1])[2] / 1852.0


def polar(rng: random.Random, r_lo: float, r_hi: float) -> tuple[float, float]:
    """An offset at a random bearing and a distance in [r_lo, r_hi]."""
    r = rng.uniform(r_lo, r_hi)
    a = rng.uniform(0, 2 * math.pi)
    return r * math.cos(a), r * math.sin(a)


# ----------------------------------------------------------------------------- fleet

def _profile(speed: float, rate: float) -> dict:
    return {"speed_kt": float(speed), "fuel_rate_kg_h": float(rate)}


def _overrides(rng: random.Random, type_name: str, sortie_nm: float, feats: set[str]
               ) -> dict:
    """Per-UAV overrides (shared by twins): fewer profiles, sensors, limits that bind."""
    sensors, eco, fast, loit, max_fuel = CATALOGUE[type_name]
    out = {}
    r = rng.random()
    if r < 0.35:  # one profile (also keeps the brute force small)
        if rng.random() < 0.5:
            out["profiles"] = {"economy": _profile(*eco)}
        else:
            out["profiles"] = {"cruise": _profile(round(eco[0] * rng.uniform(0.8, 1.4)),
                                                  round(eco[1] * rng.uniform(0.7, 1.6), 1))}
        feats.add("one_profile")
    elif r < 0.55:  # two custom profiles, one slow and frugal, one fast
        out["profiles"] = {"slow": _profile(round(eco[0] * 0.7), round(eco[1] * 0.5, 1)),
                           "dash": _profile(round(fast[0] * 1.1), round(fast[1] * 1.5, 1))}
        feats.add("custom_profiles")
    if rng.random() < 0.3:
        out["sensors"] = [rng.choice(sensors)]
        feats.add("one_sensor")
    speed = eco[0]
    if rng.random() < 0.35:
        out["autonomy_h"] = round(sortie_nm / speed * rng.uniform(0.9, 1.4)
                                  + rng.uniform(0.5, 3.0), 3)
        feats.add("autonomy_binds")
    if rng.random() < 0.25:
        out["range_nm"] = round(sortie_nm * rng.uniform(0.95, 1.4) + rng.uniform(10, 120), 1)
        feats.add("range_binds")
    if rng.random() < 0.15:
        out["max_speed_kt"] = float(rng.choice((70, 85, 95, 140)))  # below a sensor speed
        feats.add("max_speed")
    if rng.random() < 0.1:
        out["loiter"] = _profile(round(loit[0] * rng.uniform(0.5, 1.2)),
                                 round(loit[1] * rng.uniform(0.3, 1.5), 1))
        feats.add("loiter_override")
    if rng.random() < 0.1:
        out["cost_per_h"] = float(rng.choice((0, 1, 7.5, 40)))
        feats.add("cost_override")
    return out


def _fuel(rng: random.Random, type_name: str, sortie_nm: float, overrides: dict,
          feats: set[str]) -> float:
    """The fuel of a twin group: sometimes just above one sortie's, else the most."""
    _, eco, _, _, max_fuel = CATALOGUE[type_name]
    if rng.random() < 0.4:
        prof = next(iter(overrides.get("profiles", {"e": _profile(*eco)}).values()))
        hours = sortie_nm / prof["speed_kt"] + rng.uniform(0.5, 3.0)
        feats.add("fuel_binds")
        return round(min(max_fuel, max(1.0, hours * max(prof["fuel_rate_kg_h"], 1.0)
                                       * rng.uniform(0.95, 1.6))), 1)
    return max_fuel


def _fleet(rng: random.Random, frame: Frame, bases: list[list[float]], sortie_nm: float,
           feats: set[str], twins: bool) -> tuple[list[dict], dict]:
    """The UAVs (mostly twin groups) and the custom UAV types they use."""
    mode = rng.choices(("twins2", "twins3", "twins2+1", "pairs", "mixed"),
                       (0.3, 0.15, 0.3, 0.1, 0.15) if not twins else
                       (0.35, 0.4, 0.25, 0.0, 0.0))[0]
    feats.add(mode)
    uavs = []
    custom_types = {}

    def twin_group(n: int, type_name: str | None = None) -> tuple[list[dict], str]:
        t = type_name or rng.choice(list(CATALOGUE))
        if rng.random() < 0.12:  # a custom type cloned from a catalogue one
            name = f"{t}_X"
            sensors, eco, fast, loit, max_fuel = CATALOGUE[t]
            custom_types[name] = {
                "range_nm": 900.0, "autonomy_h": 12.0, "cost_per_h": 3.0,
                "max_speed_kt": float(fast[0]), "max_fuel_kg": max_fuel,
                "sensors": list(sensors),
                "profiles": {"economy": _profile(*eco), "fast": _profile(*fast)},
                "loiter": _profile(*loit)}
            feats.add("custom_type")
        else:
            name = t
        base = rng.choice(bases)
        over = _overrides(rng, t, sortie_nm, feats)
        fuel = _fuel(rng, t, sortie_nm, over, feats)
        group = []
        for _ in range(n):
            group.append({"id": None, "type": name, "base": list(base), "fuel_kg": fuel,
                          **copy.deepcopy(over)})
        return group, t

    if mode == "twins2":
        g, _ = twin_group(2)
        uavs += g
    elif mode == "twins3":
        g, _ = twin_group(3)
        uavs += g
    elif mode == "twins2+1":
        g, t = twin_group(2)
        uavs += g
        other = dict(g[0])
        twist = rng.choice(("fuel", "base", "autonomy", "stranger"))
        feats.add("near_twin_" + twist)
        if twist == "fuel":
            other["fuel_kg"] = round(other["fuel_kg"] * rng.choice((0.5, 0.999, 0.8)), 1)
        elif twist == "base":
            other["base"] = rng.choice([b for b in bases if b != other["base"]] or
                                       [frame.at(*polar(rng, 3, 10))])
        elif twist == "autonomy":
            other["autonomy_h"] = round(other.get("autonomy_h", 20.0) * 0.5 + 0.5, 3)
        else:
            s, _ = twin_group(1)
            other = s[0]
        uavs.append(other)
    elif mode == "pairs":
        g1, t1 = twin_group(2)
        g2, _ = twin_group(1 if rng.random() < 0.6 else 2)
        uavs += g1 + g2
    else:
        for _ in range(rng.randint(2, 3)):
            g, _ = twin_group(1)
            uavs += g
    ids = rng.sample(["a", "b", "c", "d", "e", "f", "g"], len(uavs))
    if rng.random() < 0.5:
        ids.sort()
    for uav, uid in zip(uavs, ids, strict=True):
        uav["id"] = f"uav_{uid}"
    return uavs, custom_types


# ----------------------------------------------------------------------------- tasks

def _sensor_set(uav: dict, custom_types: dict) -> set[str]:
    if "sensors" in uav:
        return set(uav["sensors"])
    t = uav["type"]
    return set(custom_types[t]["sensors"]) if t in custom_types else set(CATALOGUE[t][0])


def _kinds(rng: random.Random, uavs: list[dict], custom_types: dict, feats: set[str],
           twins: bool) -> tuple[dict, dict]:
    """Task kinds usable by the fleet; sometimes custom multi-UAV kinds."""
    kinds = {}
    for k, (acc, geoms) in KINDS.items():
        able = [u for u in uavs if _sensor_set(u, custom_types) & acc]
        if able:
            kinds[k] = (acc, geoms, k == "MAP", len(able))
    overrides = {}
    if rng.random() < (0.55 if not twins else 0.9):
        # a custom multi-UAV kind accepting the sensors of the most common UAV
        s = sorted(_sensor_set(uavs[0], custom_types))
        acc = set(rng.sample(s, rng.randint(1, len(s))))
        name = rng.choice(("SWEEP", "PAIR_TP"))
        overrides[name] = {"sensors": sorted(acc), "multi_uav": True}
        able = [u for u in uavs if _sensor_set(u, custom_types) & acc]
        kinds[name] = (acc, ("Point", "Polygon", "LineString"), True, len(able))
        feats.add("custom_multi_kind")
    if rng.random() < 0.1 and "TP" in kinds:
        overrides["TP"] = {"multi_uav": True}
        acc, g, _, n = kinds["TP"]
        kinds["TP"] = (acc, g, True, n)
        feats.add("tp_made_multi")
    return kinds, overrides


def _geometry(rng: random.Random, frame: Frame, centre: tuple[float, float], gtype: str
              ) -> dict:
    """A point, a line of 2-4 vertices or a polygon of 3-6 around ``centre``."""
    if gtype == "Point":
        return {"type": "Point", "coordinates": frame.at(*centre)}
    if gtype == "LineString":
        pts = [centre]
        for _ in range(rng.randint(1, 3)):
            dx, dy = polar(rng, 2, 8)
            pts.append((pts[-1][0] + dx, pts[-1][1] + dy))
        return {"type": "LineString", "coordinates": [frame.at(*p) for p in pts]}
    n = rng.randint(3, 6)
    size = rng.uniform(1.0, 5.0)
    ring = []
    for i in range(n):
        a = 2 * math.pi * i / n + rng.uniform(-0.3, 0.3) * math.pi / n
        r = size * rng.uniform(0.5, 1.0)
        ring.append(frame.at(centre[0] + r * math.cos(a), centre[1] + r * math.sin(a)))
    if rng.random() < 0.5:
        ring.append(list(ring[0]))  # closed ring
    return {"type": "Polygon", "coordinates": [ring]}


def _relation_interval(rng: random.Random, rel: str, a: tuple[float, float]
                       ) -> tuple[float, float]:
    """An interval b with `a rel b` true (a, b = (start, end))."""
    sa, ea = a
    da = ea - sa
    if rel == "before":
        sb = ea + rng.choice((0.0, rng.uniform(0.05, 1.5)))
        return sb, sb + rng.uniform(0.1, 1.0)
    if rel == "meets":
        return ea, ea + rng.uniform(0.1, 1.0)
    if rel == "overlaps":
        sb = sa + rng.uniform(0.0, da)
        return sb, ea + rng.uniform(0.0, 1.0)
    if rel == "starts":
        return sa, ea + rng.choice((0.0, rng.uniform(0.05, 1.0)))
    if rel == "during":
        return sa - rng.uniform(0.0, 0.8), ea + rng.uniform(0.0, 0.8)
    if rel == "finishes":
        return sa - rng.uniform(0.0, 1.0), ea
    return sa, ea  # equals


def _tasks(rng: random.Random, frame: Frame, uavs: list[dict], custom_types: dict,
           clusters: list[tuple[float, float]], feats: set[str], twins: bool
           ) -> tuple[list[dict], list[dict], dict]:
    """The tasks, their dependencies (from a hidden timetable) and the custom kinds."""
    kinds, kind_overrides = _kinds(rng, uavs, custom_types, feats, twins)
    n_tasks = rng.choices((1, 2, 3, 4, 5), (0.03, 0.15, 0.35, 0.32, 0.15))[0]
    if len(uavs) >= 3 and rng.random() < 0.5:
        n_tasks = min(n_tasks, 3)
    # hidden timetable
    intervals = {}
    ids = [f"T{i}" for i in range(1, n_tasks + 1)]
    rng.shuffle(ids)
    deps = []
    first = rng.uniform(0.2, 2.5)
    intervals[ids[0]] = (first, first + rng.uniform(0.1, 1.2))
    for i, tid in enumerate(ids[1:], 1):
        if rng.random() < (0.7 if not twins else 0.85):  # related to an earlier one
            prev = ids[rng.randrange(i)] if rng.random() < 0.4 else ids[i - 1]
            rel = rng.choice(ALLEN)
            iv = _relation_interval(rng, rel, intervals[prev])
            if iv[0] < 0.05:
                iv = (iv[0] + 0.5, iv[1] + 0.5)
                rel = None  # shifted: the relation may no longer hold
            intervals[tid] = iv
            if rel is not None and rng.random() < 0.85:
                if rng.random() < 0.85:
                    deps.append({"type": rel, "a": prev, "b": tid})
                else:  # the converse direction where an Allen relation holds the other way
                    deps.append({"type": rel, "a": tid, "b": prev})
                    feats.add("maybe_inconsistent")
        elif rng.random() < 0.6:  # after everything so far: one UAV may fly them all
            s = max(e for _, e in intervals.values()) + rng.uniform(0.1, 0.7)
            intervals[tid] = (s, s + rng.uniform(0.1, 1.2))
        else:
            s = rng.uniform(0.2, 4.0)
            intervals[tid] = (s, s + rng.uniform(0.1, 1.2))
    rels = [d for d in deps if d["type"] in ALLEN]
    if len(rels) >= 2:
        feats.add("allen_chain")
    for d in rels:
        feats.add("rel_" + d["type"])
    tasks = []
    speeds = []
    for u in uavs:
        prof = u.get("profiles") or (custom_types.get(u["type"]) or {}).get("profiles")
        if prof is None:
            prof = {"fast": _profile(*CATALOGUE[u["type"]][2])}
        speeds.append(max(p["speed_kt"] for p in prof.values()))
    window_style = rng.choice(("mixed", "tight", "loiter", "durations"))
    feats.add("windows_" + window_style)
    pfix = {"mixed": 0.4, "tight": 0.7, "loiter": 0.6, "durations": 0.0}[window_style]
    drafts = []
    for tid in sorted(ids):
        kind = rng.choice(list(kinds))
        acc, geoms, multi, n_able = kinds[kind]
        gtype = rng.choice(geoms)
        cx, cy = rng.choice(clusters)
        centre = (cx + rng.uniform(-6, 6), cy + rng.uniform(-6, 6))
        geom = _geometry(rng, frame, centre, gtype)
        task = {"id": tid, "kind": kind, "geometry": geom}
        entry = geom["coordinates"] if gtype == "Point" else (
            geom["coordinates"][0] if gtype == "LineString" else geom["coordinates"][0][0])
        earliest = min(nm(u["base"], entry) / sp for u, sp in zip(uavs, speeds, strict=True))
        fixed = rng.random() < pfix
        drafts.append((task, fixed, earliest))
        if multi and n_able >= 2 and rng.random() < 0.6:
            task["uavs_required"] = 3 if n_able >= 3 and rng.random() < 0.2 else 2
            feats.add(f"required{task['uavs_required']}")
    # shift the hidden timetable so that every fixed task is just reachable (tight) or
    # reachable long before (loiter): the relations among them keep holding
    need = [earliest - intervals[t["id"]][0] for t, fixed, earliest in drafts if fixed]
    shift = max(need + [0.0])
    if window_style == "tight":
        shift += rng.uniform(0.0, 0.12)
        if need:
            feats.add("tight_window")
    elif window_style == "loiter":
        shift += rng.uniform(0.8, 3.0)
        if need:
            feats.add("loiter_window")
    elif window_style == "mixed":
        shift *= rng.uniform(0.85, 1.3)
    for task, fixed, _ in drafts:
        s, e = intervals[task["id"]]
        s = round(s + shift, 4)
        dur = max(round(e - intervals[task["id"]][0], 4), 0.05)
        if fixed:
            task["window"] = [s, round(s + dur, 4)]
        else:
            task["duration_h"] = dur
        tasks.append(task)
    # vehicle relations
    if n_tasks >= 2:
        for _ in range(rng.choice((0, 0, 1, 1, 2))):
            a, b = rng.sample(sorted(ids), 2)
            vt = rng.choice(("same_uav", "diff_uav"))
            deps.append({"type": vt, "a": a, "b": b})
            feats.add(vt)
    return tasks, deps, kind_overrides


# ----------------------------------------------------------------------------- GCS, NFZ

def _gcss(rng: random.Random, frame: Frame, uavs: list[dict], tasks: list[dict],
          bases: list[list[float]], feats: set[str]) -> list[dict]:
    """1-3 GCSs: capacities down to 1, type limits, coverage cut between tasks."""
    points = []
    for t in tasks:
        g = t["geometry"]
        c = g["coordinates"]
        points += [c] if g["type"] == "Point" else (c if g["type"] == "LineString" else c[0])
    out = []
    n = rng.choices((1, 2, 3), (0.45, 0.45, 0.1))[0]
    types = sorted({u["type"] for u in uavs})
    for i in range(n):
        pos = rng.choice(bases) if rng.random() < 0.5 else frame.at(*polar(rng, 0, 30))
        pos = [round(pos[0] + rng.uniform(-0.01, 0.01), 5),
               round(pos[1] + rng.uniform(-0.01, 0.01), 5)]
        cap = rng.choices((1, 2, 3), (0.25, 0.45, 0.3) if n == 1 else (0.5, 0.3, 0.2))[0]
        if cap == 1:
            feats.add("gcs_cap1")
        if i > 0 and rng.random() < 0.4 and len(types) > 1:
            allowed = sorted(rng.sample(types, rng.randint(1, len(types) - 1)))
            feats.add("gcs_types")
        elif rng.random() < 0.1:
            allowed = sorted(set(types) | {"HALE"})
        else:
            allowed = sorted(set(types) | {"URAV", "MALE", "HALE", "UCAV"})
        cov = 500.0
        if rng.random() < (0.15 if i == 0 else 0.5):
            # cut the coverage between two task points' distances beyond every base
            far_base = max(nm(pos, u["base"]) for u in uavs)
            ds = sorted({round(nm(pos, p), 3) for p in points if nm(pos, p) > far_base})
            if len(ds) >= 2:
                j = rng.randrange(1, len(ds))
                cov = round((ds[j - 1] + ds[j]) / 2, 2)
                feats.add("coverage_cut")
        out.append({"id": f"gcs{i + 1}", "position": pos, "max_uavs": cap, "types": allowed,
                    "coverage_nm": cov})
    return out


def _nfz(rng: random.Random, frame: Frame, base_off: tuple[float, float],
         cluster: tuple[float, float], feats: set[str]) -> dict:
    """A wall across the line from a base (offsets) to a cluster (offsets)."""
    bx, by = base_off
    cx, cy = cluster
    f = rng.uniform(0.35, 0.65)
    mx, my = bx + f * (cx - bx), by + f * (cy - by)
    dx, dy = cx - bx, cy - by
    L = math.hypot(dx, dy) or 1.0
    ux, uy = dx / L, dy / L  # along
    px, py = -uy, ux  # across
    half_w = rng.uniform(3, 15)
    half_t = rng.uniform(0.5, 3)
    skew = rng.uniform(-half_w, half_w) * 0.5
    corners = [(-half_t, -half_w + skew), (half_t, -half_w + skew),
               (half_t, half_w + skew), (-half_t, half_w + skew)]
    if rng.random() < 0.4:  # a notch: a non-convex wall
        corners.insert(2, (0.0, skew))
        feats.add("nfz_notch")
    ring = [frame.at(mx + a * ux + b * px, my + a * uy + b * py) for a, b in corners]
    feats.add("nfz")
    return {"id": "wall", "polygon": ring}


# ----------------------------------------------------------------------------- mission

def scenario_mission(rng: random.Random, twins: bool = False) -> dict:
    """One scenario mission (it may not load, or have no plan); ``twins``: mostly 2-3
    twins, multi-UAV tasks and Allen chains. Its description lists its features."""
    feats: set[str] = set()
    frame = Frame(round(rng.uniform(-150, 150), 3), round(rng.uniform(-58, 58), 3))
    n_bases = rng.choice((1, 2, 2, 3))
    base_offs = [(0.0, 0.0)] + [polar(rng, 5, 40) for _ in range(n_bases - 1)]
    bases = [frame.at(*b) for b in base_offs]
    if n_bases > 1:
        feats.add("bases_apart")
    n_clusters = 1 if rng.random() < 0.7 else 2
    clusters = [polar(rng, 15, 90) for _ in range(n_clusters)]
    if n_clusters == 2:
        feats.add("two_clusters")
    far = max(math.hypot(c[0] - b[0], c[1] - b[1]) for c in clusters for b in base_offs)
    sortie = 2 * far + rng.uniform(5, 40) * n_clusters
    uavs, custom_types = _fleet(rng, frame, bases, sortie, feats, twins)
    tasks, deps, kind_overrides = _tasks(rng, frame, uavs, custom_types, clusters, feats,
                                         twins)
    gcss = _gcss(rng, frame, uavs, tasks, bases, feats)
    nfzs = []
    if rng.random() < 0.35:
        nfzs.append(_nfz(rng, frame, rng.choice(base_offs), rng.choice(clusters), feats))
    data = {"format": "mpp-instance/1", "name": "scenario",
            "description": "scenario: " + ",".join(sorted(feats)),
            "uavs": uavs, "gcss": gcss, "nfzs": nfzs, "tasks": tasks, "dependencies": deps}
    if custom_types:
        data["uav_types"] = custom_types
    if kind_overrides:
        data["task_kinds"] = kind_overrides
    return data


EMPTY_SHARE = 0.15
"""Share of the drawn missions without a plan that `small_scenario` keeps."""


def small_scenario(rng: random.Random, limit: int = 3000, twins: bool = False,
                   attempts: int = 2000) -> tuple[dict, Instance, list]:
    """A scenario mission that loads and has at most ``limit`` decision sets (mostly
    one with a plan): its dict, its `Instance` and the decision sets."""
    for _ in range(attempts):
        data = scenario_mission(rng, twins)
        try:
            instance = instance_from_dict(data)
        except InstanceError:
            continue
        found = decision_list(instance, limit)
        if found is None or (not found and rng.random() > EMPTY_SHARE):
            continue
        return data, instance, found
    raise RuntimeError("no small scenario mission drawn")
