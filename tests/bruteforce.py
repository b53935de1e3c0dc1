"""An independent brute force over tiny instances, judged by `mpp.evaluate`.

Every discrete decision of a plan is enumerated (`decisions`): for each task a set of
``uavs_required`` distinct sensor-compatible UAVs, for each UAV every order of its tasks,
the sensor of each (task, UAV), the profile of every leg (to each task, and home) and the
GCS of each flying UAV. The start times of unfixed tasks are continuous: for one decision
set and one objective, `best_starts` solves a linear programme (GLOP) over them. Every
objective except ``uavs`` and ``makespan_h`` is ``sum_u w_u FT_u`` plus a constant, with
FT_u = (s_last + tau_last + d_return) - (s_first - d_first) linear in the starts, because
a UAV's loiter is FT_u minus its legs and tasks (MODEL.md, `evaluate`):

- flight_time_h: w_u = 1;          cost: w_u = cost_per_h;
- distance_nm:   w_u = v_loiter;   fuel_kg: w_u = loiter fuel rate.

``makespan_h`` minimises a variable M >= every return time; ``uavs`` is fixed by the
decisions, so any feasible timing gives it (the makespan LP's). The autonomy, range and
fuel limits are linear in FT_u too and are constraints of every LP, so the LP optimum is
the best feasible timing. Each plan is then built with the LP's starts and judged by
`evaluate`; only feasible plans count, with evaluate's objective values.

Nothing here uses `mpp.cp` or `mpp.schedule`: only the instance's path lengths
(``instance.geometry.length_nm`` and its point indices), ``capable_sensors`` and
`evaluate`. The GCS choice changes no objective, so the GCS assignments a sequence
structure allows are found once (evaluate's rule-3 verdict) and one of them is used.
"""

from __future__ import annotations

import copy
import itertools
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cache

from ortools.linear_solver import pywraplp

from mpp.evaluate import evaluate
from mpp.io import instance_from_dict
from mpp.model import OBJECTIVES, Assignment, FrozenMap, Instance, Plan, TaskPlan, UavPlan

ALL_TYPES = ["URAV", "MALE", "HALE", "UCAV"]

# Allen relations (MODEL.md rule 5), written out independently of mpp.model:
# each is a list of (lhs, rhs, kind) meaning lhs <= rhs ("le") or lhs == rhs ("eq"),
# over the interval points "sa", "ea", "sb", "eb".
ALLEN = {
    "before": [("ea", "sb", "le")],
    "meets": [("ea", "sb", "eq")],
    "overlaps": [("sa", "sb", "le"), ("sb", "ea", "le"), ("ea", "eb", "le")],
    "starts": [("sa", "sb", "eq"), ("ea", "eb", "le")],
    "during": [("sb", "sa", "le"), ("ea", "eb", "le")],
    "finishes": [("sb", "sa", "le"), ("ea", "eb", "eq")],
    "equals": [("sa", "sb", "eq"), ("ea", "eb", "eq")],
}


# ----------------------------------------------------------------------------- instances

def _pt(lon: float, lat: float) -> dict:
    return {"type": "Point", "coordinates": [lon, lat]}


def _poly(*ring: tuple[float, float]) -> dict:
    return {"type": "Polygon", "coordinates": [[list(p) for p in ring]]}


def _gcs(gid: str, lon: float, lat: float, max_uavs: int = 3, types=None,
         coverage_nm: float = 300) -> dict:
    return {"id": gid, "position": [lon, lat], "max_uavs": max_uavs,
            "types": list(types or ALL_TYPES), "coverage_nm": coverage_nm}


def _inst(name: str, description: str, uavs: list, tasks: list, *, gcss=None, nfzs=(),
          dependencies=()) -> dict:
    return {"format": "mpp-instance/1", "name": name, "description": description,
            "uavs": uavs, "gcss": gcss or [_gcs("g1", -3.0, 40.1)], "nfzs": list(nfzs),
            "tasks": tasks, "dependencies": list(dependencies)}


INSTANCES: dict[str, dict] = {
    "fixed_windows": _inst(
        "fixed_windows", "Fixed windows only; t2 (MON) can only be flown by the URAV.",
        [{"id": "urav", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500},
         {"id": "male", "type": "MALE", "base": [-3.4, 40.2], "fuel_kg": 2500}],
        [{"id": "t1", "kind": "TP", "geometry": _pt(-2.7, 40.3), "window": [1.0, 1.5]},
         {"id": "t2", "kind": "MON", "geometry": _pt(-3.1, 40.6), "window": [2.0, 2.75]},
         {"id": "t3", "kind": "TP", "geometry": _pt(-2.6, 39.8), "window": [3.5, 4.0]}]),
    "unfixed_durations": _inst(
        "unfixed_durations", "Unfixed durations only: a TP, an ES path and a MON zone.",
        [{"id": "urav", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500},
         {"id": "ucav", "type": "UCAV", "base": [-3.5, 40.3], "fuel_kg": 9000}],
        [{"id": "t1", "kind": "TP", "geometry": _pt(-2.8, 40.4), "duration_h": 0.5},
         {"id": "t2", "kind": "ES", "duration_h": 0.8,
          "geometry": {"type": "LineString", "coordinates": [[-3.3, 40.5], [-2.9, 40.7]]}},
         {"id": "t3", "kind": "MON", "duration_h": 0.6,
          "geometry": _poly((-3.3, 39.7), (-3.1, 39.7), (-3.1, 39.9), (-3.3, 39.9))}]),
    "mixed_loiter": _inst(
        "mixed_loiter",
        "A mix: unfixed t1 before the late fixed t2 on the same UAV, so the fuel and "
        "distance optima take off late for t1 instead of loitering before t2.",
        [{"id": "urav", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500},
         {"id": "male", "type": "MALE", "base": [-2.5, 40.1], "fuel_kg": 2500}],
        [{"id": "t1", "kind": "TP", "geometry": _pt(-3.0, 40.4), "duration_h": 0.5},
         {"id": "t2", "kind": "TP", "geometry": _pt(-2.8, 40.3), "window": [4.0, 4.5]},
         {"id": "t3", "kind": "TP", "geometry": _pt(-2.6, 39.8), "duration_h": 0.4}],
        dependencies=[{"type": "same_uav", "a": "t1", "b": "t2"},
                      {"type": "before", "a": "t1", "b": "t2"}]),
    "multi_map": _inst(
        "multi_map", "A MAP zone needing two of MALE (MPR), HALE (ISAR), UCAV (SAR).",
        [{"id": "male", "type": "MALE", "base": [-3.0, 40.0], "fuel_kg": 2500},
         {"id": "hale", "type": "HALE", "base": [-3.3, 40.2], "fuel_kg": 6000},
         {"id": "ucav", "type": "UCAV", "base": [-2.7, 39.9], "fuel_kg": 9000}],
        [{"id": "m1", "kind": "MAP", "uavs_required": 2, "duration_h": 1.0,
          "geometry": _poly((-3.1, 40.4), (-2.9, 40.4), (-2.9, 40.6), (-3.1, 40.6))},
         {"id": "t2", "kind": "MON", "geometry": _pt(-3.4, 40.4), "duration_h": 0.5},
         {"id": "t3", "kind": "TP", "geometry": _pt(-2.7, 40.3), "window": [2.0, 2.5]}]),
    "nfz": _inst(
        "nfz", "An NFZ across the direct routes from the bases to t1 and from t1 to t2.",
        [{"id": "urav", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500},
         {"id": "male", "type": "MALE", "base": [-3.05, 39.95], "fuel_kg": 2500}],
        [{"id": "t1", "kind": "TP", "geometry": _pt(-3.0, 40.6), "duration_h": 0.4},
         {"id": "t2", "kind": "TP", "geometry": _pt(-2.5, 40.5), "window": [2.0, 2.3]},
         {"id": "t3", "kind": "MON", "geometry": _pt(-3.3, 40.3), "duration_h": 0.3}],
        nfzs=[{"id": "z1", "polygon": [[-3.15, 40.25], [-2.85, 40.25], [-2.85, 40.4],
                                       [-3.15, 40.4]]},
              {"id": "z2", "polygon": [[-2.8, 40.5], [-2.7, 40.45], [-2.7, 40.7],
                                       [-2.8, 40.7]]}]),
    "gcs_binding": _inst(
        "gcs_binding",
        "g1 controls one UAV; g2 refuses the URAV and its 35 NM coverage excludes t3, "
        "so when both fly the slow URAV must take the far t3 (binds the makespan).",
        [{"id": "urav", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500},
         {"id": "male", "type": "MALE", "base": [-3.1, 40.05], "fuel_kg": 2500}],
        [{"id": "t1", "kind": "TP", "geometry": _pt(-3.4, 40.4), "duration_h": 0.5},
         {"id": "t2", "kind": "TP", "geometry": _pt(-2.9, 40.3), "window": [0.6, 1.0]},
         {"id": "t3", "kind": "TP", "geometry": _pt(-2.4, 39.55), "duration_h": 0.3}],
        gcss=[_gcs("g1", -3.0, 40.0, max_uavs=1, coverage_nm=200),
              _gcs("g2", -3.1, 40.1, max_uavs=2, types=["MALE", "HALE"], coverage_nm=35)]),
    "allen_a": _inst(
        "allen_a", "Allen relations during/meets/before plus a same_uav pair.",
        [{"id": "urav", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500},
         {"id": "hale", "type": "HALE", "base": [-3.3, 40.1], "fuel_kg": 6000}],
        [{"id": "a", "kind": "TP", "geometry": _pt(-2.8, 40.3), "duration_h": 0.5},
         {"id": "b", "kind": "MON", "geometry": _pt(-3.2, 40.4), "duration_h": 1.5},
         {"id": "c", "kind": "TP", "geometry": _pt(-2.8, 40.3), "duration_h": 0.3},
         {"id": "d", "kind": "MON", "geometry": _pt(-3.4, 39.8), "window": [3.0, 3.4]}],
        dependencies=[{"type": "during", "a": "a", "b": "b"},
                      {"type": "meets", "a": "a", "b": "c"},
                      {"type": "before", "a": "b", "b": "d"},
                      {"type": "same_uav", "a": "a", "b": "c"}]),
    "allen_b": _inst(
        "allen_b", "Allen relations overlaps/starts/finishes/equals plus diff_uav.",
        [{"id": "urav", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500},
         {"id": "male", "type": "MALE", "base": [-2.8, 39.9], "fuel_kg": 2500},
         {"id": "hale", "type": "HALE", "base": [-3.3, 40.2], "fuel_kg": 6000}],
        [{"id": "a", "kind": "TP", "geometry": _pt(-2.9, 40.4), "duration_h": 0.6},
         {"id": "b", "kind": "MON", "geometry": _pt(-3.2, 40.5), "duration_h": 1.0},
         {"id": "c", "kind": "TP", "geometry": _pt(-2.6, 40.2), "duration_h": 0.6}],
        dependencies=[{"type": "overlaps", "a": "a", "b": "b"},
                      {"type": "finishes", "a": "c", "b": "b"},
                      {"type": "diff_uav", "a": "a", "b": "c"}]),
    "allen_c": _inst(
        "allen_c", "starts and equals: a, b and c start together, so three UAVs fly.",
        [{"id": "urav", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500},
         {"id": "male", "type": "MALE", "base": [-2.8, 39.9], "fuel_kg": 2500},
         {"id": "hale", "type": "HALE", "base": [-3.3, 40.2], "fuel_kg": 6000}],
        [{"id": "a", "kind": "TP", "geometry": _pt(-2.9, 40.4), "duration_h": 0.4},
         {"id": "b", "kind": "TP", "geometry": _pt(-2.5, 40.2), "duration_h": 0.7},
         {"id": "c", "kind": "MON", "geometry": _pt(-3.3, 40.5), "duration_h": 0.4}],
        dependencies=[{"type": "starts", "a": "a", "b": "b"},
                      {"type": "equals", "a": "a", "b": "c"}]),
    "limits": _inst(
        "limits",
        "The URAV's 1.6 h autonomy (an override) binds: it must fly fast and take off "
        "late for t1 before the late fixed t2, whatever the objective.",
        [{"id": "urav", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 40,
          "autonomy_h": 1.6},
         {"id": "male", "type": "MALE", "base": [-2.7, 39.8], "fuel_kg": 2500}],
        [{"id": "t1", "kind": "TP", "geometry": _pt(-3.2, 40.4), "duration_h": 0.5},
         {"id": "t2", "kind": "MON", "geometry": _pt(-2.8, 40.35), "window": [2.5, 3.0]},
         {"id": "t3", "kind": "TP", "geometry": _pt(-2.5, 40.2), "duration_h": 0.6}]),
    "trade_off": _inst(
        "trade_off",
        "The start times trade distance against makespan: the MALE photographs u on its "
        "base and then f (fixed, at the same point) 0.03 h after u can end at the "
        "earliest; u meets the URAV's long MON b, whose end decides the makespan. Delaying "
        "u by up to 0.03 h shortens the MALE's loiter (100 NM/h) and delays the makespan "
        "as much: the front is one segment of a single decision set.",
        [{"id": "male", "type": "MALE", "base": [-3.0, 40.0], "fuel_kg": 2500},
         {"id": "urav", "type": "URAV", "base": [-3.2, 40.2], "fuel_kg": 500}],
        [{"id": "u", "kind": "TP", "geometry": _pt(-3.0, 40.0), "duration_h": 0.5},
         {"id": "f", "kind": "TP", "geometry": _pt(-3.0, 40.0), "window": [0.53, 1.0]},
         {"id": "b", "kind": "MON", "geometry": _pt(-3.2, 40.3), "duration_h": 2.0}],
        dependencies=[{"type": "meets", "a": "u", "b": "b"}]),
}
"""Tiny feasible instances around 40N 3W (tens of NM), 3-4 tasks, 2-3 UAVs each."""

HAND: dict = _inst(
    "hand", "One URAV, one fixed TP 0.5 degree due north of its base.",
    [{"id": "urav", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500}],
    [{"id": "t1", "kind": "TP", "geometry": _pt(-3.0, 40.5), "window": [1.0, 2.0]}])
"""The instance whose optima are computed by hand in the tests."""

INFEASIBLE: dict = _inst(
    "unreachable", "A fixed window at 0.1 h, 30+ NM from every base: nobody is in time.",
    [{"id": "urav", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500},
     {"id": "male", "type": "MALE", "base": [-3.4, 40.2], "fuel_kg": 2500}],
    [{"id": "t1", "kind": "TP", "geometry": _pt(-3.2, 40.6), "window": [0.1, 0.6]},
     {"id": "t2", "kind": "TP", "geometry": _pt(-2.8, 40.3), "duration_h": 0.5}])


CLASH: dict = _inst(
    "clash", "Two MON tasks with overlapping fixed windows that only the URAV can fly "
    "(the MALE has no MON sensor): each pair is possible, the mission is not.",
    [{"id": "urav", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500},
     {"id": "male", "type": "MALE", "base": [-3.4, 40.2], "fuel_kg": 2500}],
    [{"id": "t1", "kind": "MON", "geometry": _pt(-3.2, 40.4), "window": [1.0, 2.0]},
     {"id": "t2", "kind": "MON", "geometry": _pt(-2.7, 40.3), "window": [1.5, 2.5]},
     {"id": "t3", "kind": "TP", "geometry": _pt(-2.8, 40.1), "duration_h": 0.5}])

INFEASIBLE_NAMES = ("unreachable", "clash")


def instance_dict(name: str) -> dict:
    """A fresh copy of a named instance dict (`INSTANCES`, ``hand``, `INFEASIBLE_NAMES`)."""
    table = {**INSTANCES, "hand": HAND, "unreachable": INFEASIBLE, "clash": CLASH}
    return copy.deepcopy(table[name])


@cache
def load(name: str) -> Instance:
    """The named instance, built once."""
    return instance_from_dict(instance_dict(name))


@cache
def split_clusters() -> Instance:
    """The hand mission's URAV twice and two TPs 30 NM either side of its meridian, 60 NM
    north: one UAV flying both is the shortest plan, two in parallel the fastest."""
    data = instance_dict("hand")
    data["name"] = "split_clusters"
    data["uavs"] = [{**data["uavs"][0], "id": uid} for uid in ("u1", "u2")]
    data["tasks"] = [{"id": tid, "kind": "TP", "duration_h": 0.1, "geometry": _pt(lon, 41.0)}
                     for tid, lon in (("east", -2.5), ("west", -3.5))]
    return instance_from_dict(data)


# ----------------------------------------------------------------------------- decisions

@dataclass(frozen=True)
class Decision:
    """Every discrete choice of a plan; only the unfixed start times are left open."""

    crews: Mapping[str, tuple[str, ...]]
    """task -> the UAVs performing it."""
    sequences: Mapping[str, tuple[str, ...]]
    """flying UAV -> its tasks in order."""
    sensors: Mapping[tuple[str, str], str]
    """(task, UAV) -> sensor."""
    profiles: Mapping[tuple[str, str], str]
    """(task, UAV) -> profile of the leg flown to the task."""
    returns: Mapping[str, str]
    """flying UAV -> return profile."""
    gcss: Mapping[str, str]
    """flying UAV -> GCS."""

    def plan(self, starts: Mapping[str, float]) -> Plan:
        """The plan of these decisions with the given start times."""
        tasks = {t: TaskPlan(float(starts[t]), FrozenMap(
            {u: Assignment(self.sensors[t, u], self.profiles[t, u]) for u in crew}))
            for t, crew in self.crews.items()}
        uavs = {u: UavPlan(self.gcss[u], seq, self.returns[u])
                for u, seq in self.sequences.items()}
        return Plan(FrozenMap(tasks), FrozenMap(uavs))


def _vehicle_relations_hold(instance: Instance, crews: Mapping[str, tuple[str, ...]]) -> bool:
    for dep in instance.dependencies:
        a, b = set(crews[dep.a]), set(crews[dep.b])
        if dep.type == "same_uav" and a != b:
            return False
        if dep.type == "diff_uav" and a & b:
            return False
    return True


def _crews(instance: Instance) -> Iterator[dict[str, tuple[str, ...]]]:
    """Every choice of ``uavs_required`` distinct sensor-compatible UAVs per task."""
    options = []
    for task in instance.tasks:
        able = [u.id for u in instance.uavs if instance.capable_sensors(task, u)]
        options.append(list(itertools.combinations(able, task.uavs_required)))
    for choice in itertools.product(*options):
        yield {t.id: crew for t, crew in zip(instance.tasks, choice, strict=True)}


def _sequences(crews: Mapping[str, tuple[str, ...]], instance: Instance
               ) -> Iterator[dict[str, tuple[str, ...]]]:
    """Every order of each UAV's tasks."""
    mine: dict[str, list[str]] = {}
    for t, crew in crews.items():
        for u in crew:
            mine.setdefault(u, []).append(t)
    flying = [u.id for u in instance.uavs if u.id in mine]
    for orders in itertools.product(*(itertools.permutations(mine[u]) for u in flying)):
        yield dict(zip(flying, orders, strict=True))


def gcs_options(instance: Instance, sequences: Mapping[str, tuple[str, ...]]
                ) -> list[dict[str, str]]:
    """The GCS assignments of the flying UAVs that pass rule 3 (evaluate's verdict).

    Rule 3 depends only on the UAVs, their sequences and their GCSs, so the plan judged
    has placeholder sensors, profiles and start times; only rule-3 violations count.
    """
    flying = list(sequences)
    crews: dict[str, list[str]] = {t.id: [] for t in instance.tasks}
    for u, seq in sequences.items():
        for t in seq:
            crews[t].append(u)
    out = []
    for choice in itertools.product(*([g.id for g in instance.gcss] for _ in flying)):
        gcss = dict(zip(flying, choice, strict=True))
        tasks = {t: TaskPlan(0.0, FrozenMap(
            {u: Assignment("?", "?") for u in crew})) for t, crew in crews.items()}
        uavs = {u: UavPlan(gcss[u], seq, "?") for u, seq in sequences.items()}
        verdict = evaluate(instance, Plan(FrozenMap(tasks), FrozenMap(uavs)))
        if not any(v.rule == 3 for v in verdict.violations):
            out.append(gcss)
    return out


def _fastest(instance: Instance, uid: str) -> str:
    profiles = instance.uav(uid).profiles
    return max(profiles, key=lambda p: profiles[p].speed_kt)


def timeable(instance: Instance, crews: Mapping[str, tuple[str, ...]],
             sequences: Mapping[str, tuple[str, ...]]) -> bool:
    """Whether some timing fits these sequences with every leg at its fastest profile.

    Legs only enter the timing as lower bounds on gaps (s_next >= e_prev + leg,
    s_first >= leg), so if the fastest legs admit no timing (limits aside), no profile
    choice does: a necessary condition, used to skip hopeless sequence structures."""
    pairs = [(t, u) for u, seq in sequences.items() for t in seq]
    d = Decision(crews, sequences,
                 {(t, u): instance.capable_sensors(instance.task(t), instance.uav(u))[0]
                  for t, u in pairs},
                 {(t, u): _fastest(instance, u) for t, u in pairs},
                 {u: _fastest(instance, u) for u in sequences}, {})
    return TimingLP(instance, d, limits=False).solve("makespan_h") is not None


def decisions(instance: Instance, *, all_gcss: bool = False, prune: bool = True
              ) -> Iterator[Decision]:
    """Every decision set that passes rules 1-3 and 6 structurally.

    With ``all_gcss`` every admissible GCS assignment is yielded; otherwise only the
    first (no objective depends on it). With ``prune``, sequence structures that fail
    `timeable` are skipped (they have no feasible plan)."""
    for crews in _crews(instance):
        if not _vehicle_relations_hold(instance, crews):
            continue
        for sequences in _sequences(crews, instance):
            gcs_choices = gcs_options(instance, sequences)
            if not gcs_choices:
                continue
            if prune and not timeable(instance, crews, sequences):
                continue
            if not all_gcss:
                gcs_choices = gcs_choices[:1]
            pairs = [(t, u) for u, seq in sequences.items() for t in seq]
            sensor_opts = [instance.capable_sensors(instance.task(t), instance.uav(u))
                           for t, u in pairs]
            profile_opts = [list(instance.uav(u).profiles) for t, u in pairs]
            flying = list(sequences)
            return_opts = [list(instance.uav(u).profiles) for u in flying]
            for sensors in itertools.product(*sensor_opts):
                sensor_map = dict(zip(pairs, sensors, strict=True))
                for profiles in itertools.product(*profile_opts):
                    profile_map = dict(zip(pairs, profiles, strict=True))
                    for rets in itertools.product(*return_opts):
                        ret_map = dict(zip(flying, rets, strict=True))
                        for gcss in gcs_choices:
                            yield Decision(crews, sequences, sensor_map, profile_map,
                                           ret_map, gcss)


def count_decisions(instance: Instance, *, prune: bool = False) -> int:
    """How many decision sets (one GCS assignment each) `decisions` yields."""
    return sum(1 for _ in decisions(instance, prune=prune))


# ----------------------------------------------------------------------------- timing

@dataclass
class _UavTerms:
    """The timing constants of one flying UAV under one decision set."""

    legs_h: list[float]
    """Flight hours of the leg to each task in sequence."""
    return_h: float
    busy_h: float
    """Legs + tasks + return: FT_u minus this is the UAV's total loiter."""
    distance_const: float
    """D_u with zero loiter."""
    fuel_const: float
    """F_u with zero loiter."""


def _uav_terms(instance: Instance, d: Decision, uid: str) -> _UavTerms:
    geo = instance.geometry
    uav = instance.uav(uid)
    here = int(geo.base_point[instance.uav_index[uid]])
    legs_h, dist, fuel, busy = [], 0.0, 0.0, 0.0
    for tid in d.sequences[uid]:
        t = instance.task_index[tid]
        task = instance.tasks[t]
        prof = uav.profiles[d.profiles[tid, uid]]
        length = float(geo.length_nm[here, int(geo.entry_point[t])])
        hours = length / prof.speed_kt
        legs_h.append(hours)
        speed = min(instance.sensor_speeds_kt[d.sensors[tid, uid]], uav.max_speed_kt)
        dist += length + speed * task.duration_h
        fuel += hours * prof.fuel_rate_kg_h + uav.loiter.fuel_rate_kg_h * task.duration_h
        busy += hours + task.duration_h
        here = int(geo.exit_point[t])
    ret = uav.profiles[d.returns[uid]]
    length = float(geo.length_nm[here, int(geo.base_point[instance.uav_index[uid]])])
    hours = length / ret.speed_kt
    return _UavTerms(legs_h, hours, busy + hours, dist + length,
                     fuel + hours * ret.fuel_rate_kg_h)


def weight(instance: Instance, objective: str, uid: str) -> float:
    """The coefficient of FT_u in ``objective`` (not for uavs/makespan_h)."""
    uav = instance.uav(uid)
    return {"flight_time_h": 1.0, "fuel_kg": uav.loiter.fuel_rate_kg_h,
            "distance_nm": uav.loiter.speed_kt, "cost": uav.cost_per_h}[objective]


class TimingLP:
    """The LP over one decision set's start times (fixed ones pinned) and a makespan M.

    Rows, all linear in the starts s_t (tau = duration, leg = flight hours):
    s_first >= leg_first; s_next >= s_prev + tau_prev + leg_next; M >= s_last + tau_last
    + leg_return; the Allen relations of MODEL.md rule 5; and (``limits``) rule 7 with
    FT_u = s_last - s_first + (tau_last + leg_return + leg_first),
    D_u = distance_const + v_loiter (FT_u - busy), F_u = fuel_const + r_loiter (...).
    """

    def __init__(self, instance: Instance, decision: Decision, *, limits: bool = True
                 ) -> None:
        self.instance, self.decision = instance, decision
        solver = pywraplp.Solver.CreateSolver("GLOP")
        inf = solver.infinity()
        self.feasible = True
        """False when a row without variables already fails."""
        tau = {t.id: t.duration_h for t in instance.tasks}
        start = {}
        for t in instance.tasks:
            lo = t.window[0] if t.fixed else 0.0
            start[t.id] = solver.NumVar(lo, lo if t.fixed else inf, f"s_{t.id}")
        makespan = solver.NumVar(0.0, inf, "M")

        def row(coefs: dict, lo: float = -inf, hi: float = inf) -> None:
            """lo <= sum coef * var <= hi (terms of one variable are summed)."""
            merged: dict = {}
            for var, c in coefs:
                merged[var] = merged.get(var, 0.0) + c
            merged = {v: c for v, c in merged.items() if c != 0.0}
            if not merged:
                if lo > 1e-9 or hi < -1e-9:
                    self.feasible = False
                return
            ct = solver.Constraint(lo, hi)
            for var, c in merged.items():
                ct.SetCoefficient(var, c)

        self.terms: dict[str, _UavTerms] = {}
        self.ft_const: dict[str, float] = {}
        for uid, seq in decision.sequences.items():
            uav = instance.uav(uid)
            terms = self.terms[uid] = _uav_terms(instance, decision, uid)
            first, last = start[seq[0]], start[seq[-1]]
            row([(first, 1.0)], lo=terms.legs_h[0])
            for prev, nxt, leg in zip(seq, seq[1:], terms.legs_h[1:], strict=False):
                row([(start[nxt], 1.0), (start[prev], -1.0)], lo=tau[prev] + leg)
            row([(makespan, 1.0), (last, -1.0)], lo=tau[seq[-1]] + terms.return_h)
            k = self.ft_const[uid] = tau[seq[-1]] + terms.return_h + terms.legs_h[0]
            if limits:
                span = [(last, 1.0), (first, -1.0)]       # FT_u - k
                row(span, hi=uav.autonomy_h - k)
                v, r = uav.loiter.speed_kt, uav.loiter.fuel_rate_kg_h
                row(span, hi=(uav.range_nm - terms.distance_const) / v - (k - terms.busy_h))
                row(span, hi=(uav.fuel_kg - terms.fuel_const) / r - (k - terms.busy_h))
        for dep in instance.dependencies:
            if dep.type not in ALLEN:
                continue
            pts = {"sa": (start[dep.a], 0.0), "ea": (start[dep.a], tau[dep.a]),
                   "sb": (start[dep.b], 0.0), "eb": (start[dep.b], tau[dep.b])}
            for lhs, rhs, kind in ALLEN[dep.type]:
                (vl, cl), (vr, cr) = pts[lhs], pts[rhs]
                # vl + cl <= vr + cr  (or ==)
                row([(vl, 1.0), (vr, -1.0)], lo=cr - cl if kind == "eq" else -inf, hi=cr - cl)
        self.solver, self.start, self.makespan = solver, start, makespan

    def solve(self, objective: str) -> tuple[dict[str, float], float] | None:
        """The optimal starts for ``objective`` and the objective value this LP predicts
        for them (None if no timing is feasible)."""
        lp_objective = "makespan_h" if objective == "uavs" else objective
        starts = self.solve_weighted({lp_objective: 1.0})
        return None if starts is None else (starts, self.predict(objective, starts))

    def _terms(self, objective: str) -> dict:
        """The LP variables' coefficients in ``objective`` (its constant left out)."""
        if objective == "makespan_h":
            return {self.makespan: 1.0}
        coefs: dict = {}
        if objective == "uavs":
            return coefs
        for uid, seq in self.decision.sequences.items():
            w = weight(self.instance, objective, uid)
            for var, sign in ((self.start[seq[-1]], 1.0), (self.start[seq[0]], -1.0)):
                coefs[var] = coefs.get(var, 0.0) + sign * w
        return coefs

    def solve_weighted(self, weights: Mapping[str, float],
                       caps: Mapping[str, float] | None = None) -> dict[str, float] | None:
        """The starts minimising ``sum weights[n] * n`` with each objective ``n`` in
        ``caps`` (its true value, constant included) at most ``caps[n]``; None if no
        timing is feasible."""
        if not self.feasible:
            return None
        solver = self.solver
        obj = solver.Objective()
        obj.Clear()
        for name, w in weights.items():
            for var, c in self._terms(name).items():
                obj.SetCoefficient(var, obj.GetCoefficient(var) + w * c)
        obj.SetMinimization()
        rows = []
        for name, value in (caps or {}).items():
            const = self.predict(name, {t: 0.0 for t in self.start})
            if name == "makespan_h":
                const = 0.0
            row = solver.Constraint(-solver.infinity(), value - const)
            for var, c in self._terms(name).items():
                row.SetCoefficient(var, c)
            rows.append(row)
        try:
            if solver.Solve() != pywraplp.Solver.OPTIMAL:
                return None
            return {t: v.solution_value() for t, v in self.start.items()}
        finally:
            for row in rows:  # GLOP keeps rows: make them void for the next solve
                row.SetBounds(-solver.infinity(), solver.infinity())

    def predict(self, objective: str, starts: Mapping[str, float]) -> float:
        """``objective`` of this decision set with ``starts``, by the LP's formulas."""
        d, inst = self.decision, self.instance
        if objective == "uavs":
            return float(len(d.sequences))
        total = 0.0
        for uid, seq in d.sequences.items():
            uav, terms = inst.uav(uid), self.terms[uid]
            ft = starts[seq[-1]] - starts[seq[0]] + self.ft_const[uid]
            if objective == "makespan_h":
                total = max(total, starts[seq[-1]] + inst.task(seq[-1]).duration_h
                            + terms.return_h)
            elif objective == "distance_nm":
                total += terms.distance_const + uav.loiter.speed_kt * (ft - terms.busy_h)
            elif objective == "fuel_kg":
                total += terms.fuel_const + uav.loiter.fuel_rate_kg_h * (ft - terms.busy_h)
            else:
                total += weight(inst, objective, uid) * ft
        return total


def best_starts(instance: Instance, decision: Decision, objective: str
                ) -> dict[str, float] | None:
    """The start times minimising ``objective`` for ``decision`` (None: none feasible)."""
    out = TimingLP(instance, decision).solve(objective)
    return None if out is None else out[0]


# ----------------------------------------------------------------------------- search

@dataclass
class Optimum:
    """The brute-force minimum of one objective and a plan reaching it."""

    value: float
    plan: Plan


@dataclass
class BruteForce:
    """The outcome of `brute_force`: the optima and some counts."""

    optima: dict[str, Optimum]
    decisions: int = 0
    """Decision sets enumerated (after pruning)."""
    timed: int = 0
    """Decision sets with a feasible LP for at least one objective."""
    evaluated: int = 0
    """Plans judged by evaluate."""
    rejected: list = field(default_factory=list)
    """LP-feasible plans that evaluate rejected: (objective, violations). Should be []."""
    disagreements: list = field(default_factory=list)
    """(objective, LP value, evaluate value) where they differ by > 1e-6 relative: []."""


def _close(a: float, b: float, rel: float = 1e-6) -> bool:
    return abs(a - b) <= rel * max(1.0, abs(a), abs(b))


def brute_force(instance: Instance, objectives: Sequence[str] = OBJECTIVES) -> BruteForce:
    """The minimum of each objective over every feasible plan (``optima`` empty if none).

    A plan is judged by `evaluate` when its LP-predicted value improves on the best so
    far (by more than 1e-9 relative); every judged plan's evaluate value is compared with
    the LP's prediction, so a wrong LP formula shows up in ``disagreements``.
    """
    result = BruteForce({})
    for d in decisions(instance):
        result.decisions += 1
        lp = TimingLP(instance, d)
        solved: dict[object, tuple[dict[str, float], float] | None] = {}
        any_timed = False
        for name in objectives:
            if name in ("makespan_h", "uavs"):
                key: object = "makespan_h"
            else:
                ws = [weight(instance, name, u) for u in d.sequences]
                key = tuple(w / ws[0] for w in ws)
            if key not in solved:
                solved[key] = lp.solve(name)
            if solved[key] is None:
                continue
            any_timed = True
            starts = solved[key][0]
            predicted = lp.predict(name, starts)
            best = result.optima.get(name)
            if best is not None and predicted >= best.value - 1e-9 * max(1.0, best.value):
                continue
            plan = d.plan(starts)
            verdict = evaluate(instance, plan)
            result.evaluated += 1
            if not verdict.feasible:
                result.rejected.append((name, [str(v) for v in verdict.violations]))
                continue
            value = verdict.objectives[name]
            if not _close(value, predicted):
                result.disagreements.append((name, predicted, value))
            if best is None or value < best.value:
                result.optima[name] = Optimum(value, plan)
        result.timed += any_timed
    return result


@cache
def brute_force_named(name: str) -> BruteForce:
    """`brute_force` of a named instance, computed once per test session."""
    return brute_force(load(name))


# ----------------------------------------------------------------------------- trade-offs

def pareto(points: Sequence[Sequence[float]]) -> list[tuple[float, ...]]:
    """The distinct points that no other point dominates (minimising), sorted.

    Written apart from `mpp.front` so that the reference does not share its code: in
    sorted order a point can only be dominated by an earlier one, and by a kept one if by
    any (dominance is transitive)."""
    kept: list[tuple[float, ...]] = []
    for p in sorted(set(map(tuple, points))):
        if not any(all(a <= b for a, b in zip(q, p, strict=True)) for q in kept):
            kept.append(p)
    return kept


def _lexicographic(lp: TimingLP, order: Sequence[str], caps: Mapping[str, float]
                   ) -> dict[str, float] | None:
    """The starts minimising ``order`` lexicographically within ``caps``."""
    caps = dict(caps)
    starts = None
    for name in order:
        starts = lp.solve_weighted({name: 1.0}, caps)
        if starts is None:
            return None
        value = lp.predict(name, starts)
        caps[name] = min(caps.get(name, value), value) + 1e-9 * max(1.0, abs(value))
    return starts


TRADE_OFF_SAMPLES = (0.25, 0.5, 0.75)
"""Where, on each edge of a decision set's (f, g) trade-off, `trade_off` adds the
convex combination of the edge's two timings."""


def trade_off(lp: TimingLP, f: str, g: str, caps: Mapping[str, float] | None = None
              ) -> list[dict[str, float]]:
    """Timings spanning one decision set's whole (f, g) trade-off over its start times.

    The feasible starts form a polytope; f is linear in them and g linear or the
    makespan (convex), so the Pareto set in (f, g) is a convex chain. Its vertices are
    found by the dichotomic (NISE) method: from the two lexicographic optima, minimise
    the weighted sum normal to the edge between two known vertices; a value below the
    edge is a new vertex between them. Points inside each edge are convex combinations
    of its ends' starts (`TRADE_OFF_SAMPLES`), which are feasible and, by convexity, no
    worse than the edge. ``uavs`` does not depend on the starts: its trade-off is one
    point."""
    caps = caps or {}
    if "uavs" in (f, g):
        one = _lexicographic(lp, [n for n in (f, g) if n != "uavs"], caps)
        return [] if one is None else [one]
    a, b = _lexicographic(lp, (f, g), caps), _lexicographic(lp, (g, f), caps)
    if a is None or b is None:
        return []

    def vec(starts: Mapping[str, float]) -> tuple[float, float]:
        return lp.predict(f, starts), lp.predict(g, starts)

    def between(a: dict, b: dict) -> list[dict]:
        (fa, ga), (fb, gb) = vec(a), vec(b)
        wf, wg = ga - gb, fb - fa
        if wf <= 1e-9 * max(1.0, abs(ga)) or wg <= 1e-9 * max(1.0, abs(fb)):
            return []
        c = lp.solve_weighted({f: wf, g: wg}, caps)
        if c is None:
            return []
        fc, gc = vec(c)
        if wf * fc + wg * gc >= wf * fa + wg * ga - 1e-9 * (wf * abs(fa) + wg * abs(ga) + 1):
            return []
        return [*between(a, c), c, *between(c, b)]

    vertices = [a, *between(a, b), b]
    out = [vertices[0]]
    for p, q in zip(vertices, vertices[1:], strict=False):
        out += [{t: (1 - k) * p[t] + k * q[t] for t in p} for k in TRADE_OFF_SAMPLES]
        out.append(q)
    return out


FRONT_REL = 1e-3
"""MODEL.md: an exact front is exact up to 1e-3 relative."""


def no_worse(a: Sequence[float], b: Sequence[float]) -> bool:
    """``a`` is at most ``b`` in every objective, up to `FRONT_REL`."""
    return all(x <= y + FRONT_REL * max(1.0, abs(y)) for x, y in zip(a, b, strict=True))


def beats(b: Sequence[float], e: Sequence[float]) -> bool:
    """``b`` dominates ``e`` for real: no worse anywhere (up to 1e-6 relative rounding)
    and better by more than `FRONT_REL` somewhere. (No worse up to `FRONT_REL` would
    also flag a true Pareto point ``e`` of a continuous trade-off, which a point within
    1e-3 of it in one objective beats by far in the other.)"""
    return all(x <= y + 1e-6 * max(1.0, abs(y)) for x, y in zip(b, e, strict=True)) and any(
        x < y - FRONT_REL * max(1.0, abs(y)) for x, y in zip(b, e, strict=True))
