"""The CP-SAT model of a mission (MODEL.md, every rule), built once per instance.

Integers and rounding
---------------------
Time is counted in units of ``time_unit_h`` (default 1e-5 h = 0.036 s). A task's start
is ``S[t] * q + offset[t]``: unfixed tasks have offset 0; a fixed task has
``S = floor(window_start / q)`` and the remainder as offset, so its real start is exact.
Every inequality between real times is rounded to the safe side (``ceil`` of the
constant), so every CP solution is feasible in real numbers; an equality (``meets``,
``starts``, ...) is rounded to the nearest unit and the decoder re-times the plan
exactly (`mpp.cp.decode`). Distances, fuel and cost are counted in units chosen so that
the per-hour rates are integers; constants are rounded up. CP objective values are
therefore upper bounds of the true values, by at most a few units per UAV.

Linear objectives
-----------------
With FT_u the flight time of UAV u, MODEL.md's sums are linear in FT_u and in the arc
(leg, profile) and sensor literals: ``D_u = v_loiter FT_u + sum (L - v_loiter d)
+ sum (v_task - v_loiter) tau`` and ``F_u = r_loiter FT_u + sum d (r_profile - r_loiter)``.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import NamedTuple

import numpy as np
from ortools.sat.python import cp_model

from mpp.cp.precheck import pair_obstacles, reach
from mpp.cp.symmetry import interchangeable
from mpp.model import ALLEN_CONDITIONS, OBJECTIVES, Instance

DEFAULT_TIME_UNIT_H = 1e-5
_EPS = 1e-9
DEPOT = 0


def _ceil(x: float) -> int:
    return math.ceil(x - _EPS)


def _floor(x: float) -> int:
    return math.floor(x + _EPS)


def longest_paths(size: int, edges: list[tuple[int, int, int]]) -> np.ndarray | None:
    """``D[i, j]``: the least ``x[j] - x[i]`` that difference constraints ``x[j] - x[i] >=
    c`` (edges ``(i, j, c)``) imply, -inf if none; None if they contradict each other."""
    dist = np.full((size, size), -np.inf)
    np.fill_diagonal(dist, 0.0)
    for i, j, c in edges:
        dist[i, j] = max(dist[i, j], c)
    for k in range(size):
        dist = np.maximum(dist, dist[:, k, None] + dist[None, k, :])
    return None if (np.diag(dist) > 0).any() else dist


def weighted(terms: list[tuple[int, cp_model.IntVar]]) -> cp_model.LinearExpr:
    """The linear expression sum(coefficient * variable) of ``terms``."""
    return cp_model.LinearExpr.weighted_sum([v for _, v in terms], [c for c, _ in terms])


def _rate_scale(rates: list[float], limit: int = 10**4) -> int:
    """The least integer k <= limit making every rate * k an integer (else ``limit``)."""
    k = 1
    for r in rates:
        den = Fraction(r).limit_denominator(limit).denominator
        k = k * den // math.gcd(k, den)
        if k > limit:
            return limit
    return k


@dataclass
class Arc:
    """A leg of UAV ``u`` from node ``i`` to node ``j`` (0 = base) with one profile."""

    u: int
    i: int
    j: int
    profile: str
    hours: float
    length_nm: float
    literal: cp_model.IntVar
    wait_units: int
    """The least loiter (CP units) the time network forces on this leg: how much the
    least gap between the two tasks' starts exceeds task, leg and rounding."""


class _LegTiming(NamedTuple):
    """The CP timing of one UAV's legs flown with one profile, as nested lists ``[i][j]``
    over its nodes (0 = base); see `MissionModel._leg_timing`."""

    hours: list[list[float]]
    kept: list[list[bool]]
    least: list[list[int]]
    departure: list[int]
    wait: list[list[int]]


@dataclass
class MissionModel:
    """CP-SAT variables and integer objective expressions of one instance.

    ``nodes[u]`` lists the tasks UAV u may perform (node k + 1 is ``nodes[u][k]``).
    """

    instance: Instance
    time_unit_h: float = DEFAULT_TIME_UNIT_H
    explain: bool = False
    """Guard each dependency, GCS capacity and UAV limit by a literal in `groups`, so that
    an infeasible instance can be explained by the groups in an infeasible core."""
    symmetry_breaking: bool = True
    """Order interchangeable UAVs by their first task (`mpp.cp.symmetry`): off where the
    caller fixes decisions of a given plan (`mpp.cp.complete`), on elsewhere (a hint is
    relabelled first: `Solver`)."""
    start_within: Mapping[int, tuple[int, int]] = field(default_factory=dict)
    """Task -> the CP units its start lies within (unfixed tasks; the time network
    narrows the others accordingly): a piece of the plans (`mpp.cp.start_tree`)."""
    model: cp_model.CpModel = field(default_factory=cp_model.CpModel)
    groups: dict[str, cp_model.IntVar] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self._build()

    def _guard(self, constraint: cp_model.Constraint, group: str) -> None:
        """In explain mode, make ``constraint`` hold only when ``group`` is assumed."""
        if self.explain:
            if group not in self.groups:
                self.groups[group] = self.model.new_bool_var(f"group[{group}]")
            constraint.only_enforce_if(self.groups[group])

    # ------------------------------------------------------------------ data
    def _build(self) -> None:
        inst, q = self.instance, self.time_unit_h
        geo = inst.geometry
        m = self.model
        tasks, uavs = inst.tasks, inst.uavs
        self.offset = [0.0] * len(tasks)
        self.fixed_units: list[int | None] = [None] * len(tasks)
        for t, task in enumerate(tasks):
            if task.fixed:
                units = _floor(task.window[0] / q)
                self.fixed_units[t] = units
                self.offset[t] = task.window[0] - units * q
        fixed_end = max((tk.window[1] for tk in tasks if tk.fixed), default=0.0)
        horizon_h = fixed_end + sum(u.autonomy_h for u in uavs) + sum(
            tk.duration_h for tk in tasks)
        self.horizon = _ceil(horizon_h / q) + 1
        H = self.horizon

        self.nodes: list[list[int]] = [
            [t for t, task in enumerate(tasks) if not pair_obstacles(inst, task, uav)]
            for uav in uavs
        ]
        # value units per CP unit of time, for distance and fuel; cost likewise
        self.value_scale = {
            "distance_nm": _rate_scale([u.loiter.speed_kt for u in uavs]),
            "fuel_kg": _rate_scale([u.loiter.fuel_rate_kg_h for u in uavs]),
            "cost": _rate_scale([u.cost_per_h for u in uavs]),
        }

        # ------------------------------------------------------------- variables
        self.start = {}
        for t, task in enumerate(tasks):
            if task.fixed:
                self.start[t] = m.new_constant(self.fixed_units[t])
            else:
                self.start[t] = m.new_int_var(*self.start_within.get(t, (0, H)), f"S_{task.id}")
        self.x: dict[tuple[int, int], cp_model.IntVar] = {}
        self.sensor: dict[tuple[int, int, str], cp_model.IntVar] = {}
        for u, uav in enumerate(uavs):
            for t in self.nodes[u]:
                lit = m.new_bool_var(f"x_{tasks[t].id}_{uav.id}")
                self.x[t, u] = lit
                sensors = inst.capable_sensors(tasks[t], uav)
                if len(sensors) == 1:
                    self.sensor[t, u, sensors[0]] = lit
                else:
                    lits = [m.new_bool_var(f"sens_{tasks[t].id}_{uav.id}_{s}") for s in sensors]
                    m.add(sum(lits) == lit)
                    self.sensor.update({(t, u, s): v for s, v in zip(sensors, lits, strict=True)})
        self.flyers: list[list[int]] = [[] for _ in tasks]
        """``flyers[t]``: the UAVs that may perform task t (those with an ``x[t, u]``)."""
        for t, u in self.x:
            self.flyers[t].append(u)
        self.fly = [m.new_bool_var(f"fly_{uav.id}") for uav in uavs]
        self.gcs: dict[tuple[int, int], cp_model.IntVar] = {}
        for u, uav in enumerate(uavs):
            base = geo.base_point[u]
            for g, gcs in enumerate(inst.gcss):
                if uav.type in gcs.types and geo.point_covered[g, base]:
                    self.gcs[u, g] = m.new_bool_var(f"gcs_{uav.id}_{gcs.id}")
        self.uav_gcss = [[g for g in range(len(inst.gcss)) if (u, g) in self.gcs]
                         for u in range(len(uavs))]
        """``uav_gcss[u]``: the GCSs that may control UAV u (by type and base coverage)."""

        self.min_diff = self._time_network()
        self.arcs: list[Arc] = []
        self.legs: dict[tuple[int, int, int], cp_model.IntVar] = {}
        """``legs[u, i, j]``: UAV u flies from node i to node j (any profile)."""
        self.leg_covered: dict[int, np.ndarray] = {}
        """``leg_covered[u][k, i, j]``: GCS ``uav_gcss[u][k]`` covers UAV u's leg from node
        i to node j."""
        self.departure = [m.new_int_var(0, H, f"dep_{u.id}") for u in uavs]
        self.return_time = [m.new_int_var(0, 2 * H, f"ret_{u.id}") for u in uavs]
        self.flight_time = [m.new_int_var(0, 2 * H, f"ft_{u.id}") for u in uavs]
        for u in range(len(uavs)):
            self._sequencing(u)
        self.arcs_of: list[list[Arc]] = [[] for _ in uavs]
        """``arcs_of[u]``: UAV u's arcs, in `arcs` order."""
        for arc in self.arcs:
            self.arcs_of[arc.u].append(arc)

        # ------------------------------------------------------------- constraints
        for t, task in enumerate(tasks):
            m.add(sum(self.x[t, u] for u in self.flyers[t])
                  == task.uavs_required)
        self._gcs_constraints()
        self._dependencies()
        self._objectives_and_limits()
        if self.symmetry_breaking:
            self._order_interchangeable()
        self._search_order()

    def _search_order(self) -> None:
        """Branch on the decisions first, each tried true first: which UAVs fly which
        tasks, under which GCS, by which legs, profiles and sensors; then on the times,
        earliest first. With the decisions fixed, the LP over the times bounds the
        flight-time objectives exactly. Without the order CP-SAT sometimes branched on
        times with the legs open: on a 3-task crosscheck mission it proved a cost optimum
        in 0.2-0.7 s in most runs and took over 10 s in 1 of 60 (docs/benchmarks.md)."""
        m = self.model
        assigned = {x.index for x in self.x.values()}  # a UAV's only sensor is its x
        sensors = [v for v in self.sensor.values() if v.index not in assigned]
        decisions = [*self.x.values(), *self.fly, *self.gcs.values(), *self.legs.values(),
                     *(arc.literal for arc in self.arcs), *sensors]
        starts = [self.start[t] for t, task in enumerate(self.instance.tasks) if not task.fixed]
        times = [*starts, *self.departure, *self.return_time, *self.flight_time, self.makespan]
        m.add_decision_strategy(decisions, cp_model.CHOOSE_FIRST, cp_model.SELECT_MAX_VALUE)
        m.add_decision_strategy(times, cp_model.CHOOSE_LOWEST_MIN, cp_model.SELECT_MIN_VALUE)

    # --------------------------------------------------------------- sequencing
    def _sequencing(self, u: int) -> None:
        """Circuit over the base and u's tasks; times follow the chosen legs."""
        inst, m, q = self.instance, self.model, self.time_unit_h
        geo, uav = inst.geometry, inst.uavs[u]
        tasks = inst.tasks
        nodes = self.nodes[u]
        options = self.uav_gcss[u]
        if not nodes or not options:
            m.add(self.fly[u] == 0)
            for t in nodes:
                m.add(self.x[t, u] == 0)
            m.add(self.departure[u] == 0)
            m.add(self.return_time[u] == 0)
            m.add(self.flight_time[u] == 0)
            return
        task_of = {k + 1: t for k, t in enumerate(nodes)}
        for var in (self.departure[u], self.return_time[u]):
            m.add(var == 0).only_enforce_if(~self.fly[u])
        circuit = [(DEPOT, DEPOT, ~self.fly[u])]
        for k, t in task_of.items():
            circuit.append((k, k, ~self.x[t, u]))
            m.add_implication(self.x[t, u], self.fly[u])
        intervals = []
        for t in nodes:
            size = max(0, _floor(tasks[t].duration_h / q) - 1)
            intervals.append(m.new_optional_fixed_size_interval_var(
                self.start[t], size, self.x[t, u], f"iv_{tasks[t].id}_{uav.id}"))
        m.add_no_overlap(intervals)

        out_points = np.array([geo.base_point[u], *(geo.exit_point[t] for t in nodes)])
        in_points = np.array([geo.base_point[u], *(geo.entry_point[t] for t in nodes)])
        self.leg_covered[u] = geo.leg_covered[np.ix_(options, out_points, in_points)]
        flown = self.leg_covered[u].any(axis=0)
        np.fill_diagonal(flown, False)
        length = np.where(flown, geo.length_nm[np.ix_(out_points, in_points)], 0.0)
        timings = {name: self._leg_timing(nodes, length / prof.speed_kt)
                   for name, prof in uav.profiles.items()}
        lengths = length.tolist()
        for i, j in zip(*(axis.tolist() for axis in np.nonzero(flown)), strict=True):
            lits = []
            for name, timing in timings.items():
                if not timing.kept[i][j]:
                    continue
                lit = m.new_bool_var(f"leg_{uav.id}_{i}_{j}_{name}")
                self._post_leg(u, i, j, task_of, timing, lit)
                self.arcs.append(Arc(u, i, j, name, timing.hours[i][j], lengths[i][j], lit,
                                     timing.wait[i][j]))
                lits.append(lit)
            if lits:
                arc = m.new_bool_var(f"arc_{uav.id}_{i}_{j}")
                m.add(sum(lits) == arc)
                circuit.append((i, j, arc))
                self.legs[u, i, j] = arc
        m.add_circuit(circuit)

    def _leg_timing(self, nodes: list[int], hours: np.ndarray) -> _LegTiming:
        """The CP timing of every leg between the base (node 0) and ``nodes`` flown in
        ``hours``, and which legs can be flown in time at all: a leg is dropped when the
        least time it needs exceeds what the time network (`min_diff`) allows."""
        inst, q = self.instance, self.time_unit_h
        offset = np.array([0.0, *(self.offset[t] for t in nodes)])
        end = offset + np.array([0.0, *(inst.tasks[t].duration_h for t in nodes)])
        fixed = np.array([False, *(inst.tasks[t].fixed for t in nodes)])
        windows = [inst.tasks[t].window or (0.0, 0.0) for t in nodes]  # read where fixed
        opens = np.array([0.0, *(w[0] for w in windows)])
        closes = np.array([0.0, *(w[1] for w in windows)])
        # legs between tasks a -> b: S[b] - S[a] >= least; a first leg (row 0): S[b] >=
        # least; a return leg (column 0): return = S[a] + least
        least = np.ceil((end[:, None] + hours - offset[None, :]) / q - _EPS)
        least[0, :] = np.ceil((hours[0, :] - offset) / q - _EPS)
        least[:, 0] = np.ceil((end + hours[:, 0]) / q - _EPS)
        departure = np.floor((offset - hours[0, :]) / q + _EPS)
        kept = ~(fixed[:, None] & fixed[None, :] & (opens[None, :] - closes[:, None] - hours
                                                    < -1e-7))
        kept[0, :] = ~(fixed & (opens < hours[0, :] - 1e-7))
        kept[:, 0] = True
        wait = np.zeros_like(least)
        if self.min_diff is None:
            kept[0, :] &= least[0, :] <= self.horizon
        else:
            index = np.array([len(inst.tasks), *nodes])  # the origin stands for the base
            diff = self.min_diff[np.ix_(index, index)]
            kept[1:, 1:] &= least[1:, 1:] <= -diff[1:, 1:].T
            kept[0, :] &= least[0, :] <= -diff[:, 0]
            wait[1:, 1:] = np.maximum(0.0, diff[1:, 1:] - least[1:, 1:])
        return _LegTiming(hours.tolist(), kept.tolist(), least.astype(np.int64).tolist(),
                          departure.astype(np.int64).tolist(), wait.astype(np.int64).tolist())

    def _post_leg(self, u: int, i: int, j: int, task_of: dict[int, int], timing: _LegTiming,
                  lit: cp_model.IntVar) -> None:
        """Post the timing of leg i -> j of UAV u, enforced by ``lit``."""
        m, least = self.model, timing.least[i][j]
        if i == DEPOT:  # first leg: departure = start - hours >= 0
            t = task_of[j]
            m.add(self.start[t] >= least).only_enforce_if(lit)
            m.add(self.departure[u] == self.start[t] + timing.departure[j]).only_enforce_if(lit)
        elif j == DEPOT:  # return leg
            m.add(self.return_time[u] == self.start[task_of[i]] + least).only_enforce_if(lit)
        else:
            m.add(self.start[task_of[j]] - self.start[task_of[i]] >= least).only_enforce_if(lit)

    def _time_network(self) -> np.ndarray | None:
        """Least differences between task starts (CP units; the last index is time 0)
        implied by the fixed starts, the horizon and, unless in explain mode (where they
        are guarded), the Allen dependencies; None if these contradict each other."""
        n = len(self.instance.tasks)
        edges = []
        for t in range(n):
            low, high = self.start_within.get(t, (0, self.horizon))
            if self.fixed_units[t] is not None:
                low = high = self.fixed_units[t]
            edges += [(n, t, low), (t, n, -high)]
        if not self.explain:
            for _, tl, tr, op, c in self._allen_differences():
                edges.append((tl, tr, c))
                if op == "==":
                    edges.append((tr, tl, -c))
        return longest_paths(n + 1, edges)

    # --------------------------------------------------------------- GCS rules
    def _gcs_constraints(self) -> None:
        inst, m = self.instance, self.model
        geo = inst.geometry
        for u in range(len(inst.uavs)):
            m.add(sum(self.gcs[u, g] for g in self.uav_gcss[u]) == self.fly[u])
        for g, gcs in enumerate(inst.gcss):
            self._guard(m.add(sum(v for (_, gg), v in self.gcs.items() if gg == g)
                              <= gcs.max_uavs), f"GCS {gcs.id} controls at most {gcs.max_uavs}")
            for (t, u), x in self.x.items():
                if (u, g) in self.gcs and not geo.task_covered[g, t]:
                    m.add_bool_or([~x, ~self.gcs[u, g]])
        arcs_by_leg: dict[tuple[int, int, int], list[cp_model.IntVar]] = {}
        for arc in self.arcs:
            arcs_by_leg.setdefault((arc.u, arc.i, arc.j), []).append(arc.literal)
        for (u, i, j), lits in arcs_by_leg.items():
            covered = self.leg_covered[u][:, i, j].tolist()
            for g, ok in zip(self.uav_gcss[u], covered, strict=True):
                if not ok:
                    for lit in lits:
                        m.add_bool_or([~lit, ~self.gcs[u, g]])

    def _order_interchangeable(self) -> None:
        """Within each class of interchangeable UAVs (`mpp.cp.symmetry`), UAV b after a
        performs task t only if a performs t or an earlier task."""
        m = self.model
        for members in interchangeable(self.instance):
            for a, b in zip(members, members[1:], strict=False):
                assert self.nodes[a] == self.nodes[b]
                m.add_implication(self.fly[b], self.fly[a])
                seen: cp_model.IntVar | None = None  # a performs t or an earlier task
                for t in self.nodes[a]:
                    if seen is None:
                        seen = self.x[t, a]
                    else:
                        upto = m.new_bool_var(f"first_{self.instance.uavs[a].id}_le_{t}")
                        m.add_max_equality(upto, [seen, self.x[t, a]])
                        seen = upto
                    m.add_implication(self.x[t, b], seen)

    # ------------------------------------------------------------ dependencies
    def _dependencies(self) -> None:
        inst, m = self.instance, self.model
        for dep in inst.dependencies:
            if dep.type not in ("same_uav", "diff_uav"):
                continue
            a, b = inst.task_index[dep.a], inst.task_index[dep.b]
            group = f"{dep.type}({dep.a}, {dep.b})"
            for u in range(len(inst.uavs)):
                xa, xb = self.x.get((a, u)), self.x.get((b, u))
                if dep.type == "same_uav":
                    if xa is not None and xb is not None:
                        self._guard(m.add(xa == xb), group)
                    elif xa is not None or xb is not None:
                        self._guard(m.add((xa if xa is not None else xb) == 0), group)
                elif xa is not None and xb is not None:
                    self._guard(m.add_bool_or([~xa, ~xb]), group)
        for group, tl, tr, op, c in self._allen_differences():
            diff = self.start[tr] - self.start[tl]
            self._guard(m.add(diff >= c) if op == "<=" else m.add(diff == c), group)

    def _allen_differences(self) -> Iterator[tuple[str, int, int, str, int]]:
        """Each Allen condition as ``S[tr] - S[tl] (op) c`` in CP units (op ``<=`` means
        ``>=`` c, rounded up; ``==`` rounded to the nearest unit), with its group."""
        inst, q = self.instance, self.time_unit_h
        for dep in inst.dependencies:
            if dep.type in ("same_uav", "diff_uav"):
                continue
            a, b = inst.task_index[dep.a], inst.task_index[dep.b]
            point = {
                "start_a": (a, self.offset[a]),
                "end_a": (a, self.offset[a] + inst.tasks[a].duration_h),
                "start_b": (b, self.offset[b]),
                "end_b": (b, self.offset[b] + inst.tasks[b].duration_h),
            }
            for lhs, op, rhs in ALLEN_CONDITIONS[dep.type]:
                (tl, cl), (tr, cr) = point[lhs], point[rhs]
                # real: S[tl] q + cl (op) S[tr] q + cr
                c = _ceil((cl - cr) / q) if op == "<=" else round((cl - cr) / q)
                yield f"{dep.type}({dep.a}, {dep.b})", tl, tr, op, c

    # ------------------------------------------------------ objectives, limits
    def _objectives_and_limits(self) -> None:
        inst, m, q = self.instance, self.model, self.time_unit_h
        geo = inst.geometry
        uavs, tasks = inst.uavs, inst.tasks
        ks = self.value_scale
        # a value unit is q / k of the objective's unit (NM, kg, currency)
        self.unit = {"uavs": 1.0, "flight_time_h": q, "makespan_h": q,
                     "distance_nm": q / ks["distance_nm"], "fuel_kg": q / ks["fuel_kg"],
                     "cost": q / ks["cost"]}
        for u in range(len(uavs)):
            m.add(self.flight_time[u] == self.return_time[u] - self.departure[u])
            # redundant but strong for the LP: flight time = legs + tasks + loiter >= legs +
            # tasks + the loiter the time network forces (its rounding slack on purpose: a
            # bound exactly tight in CP units makes CP-SAT's propagation crawl)
            busy = [(_floor(a.hours / q) + a.wait_units, a.literal) for a in self.arcs_of[u]]
            busy += [(_floor(tasks[t].duration_h / q), self.x[t, u]) for t in self.nodes[u]]
            m.add(self.flight_time[u] >= weighted(busy))
        du, fu = self.unit["distance_nm"], self.unit["fuel_kg"]
        dist_terms = [[(_ceil(uav.loiter.speed_kt * ks["distance_nm"]), self.flight_time[u])]
                      for u, uav in enumerate(uavs)]
        fuel_terms = [[(_ceil(uav.loiter.fuel_rate_kg_h * ks["fuel_kg"]), self.flight_time[u])]
                      for u, uav in enumerate(uavs)]
        for arc in self.arcs:
            uav = uavs[arc.u]
            prof = uav.profiles[arc.profile]
            dist_terms[arc.u].append(
                (_ceil((arc.length_nm - uav.loiter.speed_kt * arc.hours) / du), arc.literal))
            fuel_terms[arc.u].append((_ceil(
                arc.hours * (prof.fuel_rate_kg_h - uav.loiter.fuel_rate_kg_h) / fu), arc.literal))
        for (t, u, s), lit in self.sensor.items():
            uav = uavs[u]
            extra = (inst.task_speed_kt(uav, s) - uav.loiter.speed_kt) * tasks[t].duration_h
            dist_terms[u].append((_ceil(extra / du), lit))
        dist_u = [weighted(terms) for terms in dist_terms]
        fuel_u = [weighted(terms) for terms in fuel_terms]
        self.makespan = m.new_int_var(0, 2 * self.horizon, "makespan")
        for u in range(len(uavs)):
            m.add(self.makespan >= self.return_time[u])
        for t, task in enumerate(tasks):  # a valid bound: some UAV ends t, then gets home
            homes = [reach(inst, u).hours[geo.exit_point[t], geo.base_point[u]]
                     for u in self.flyers[t]]
            if homes:
                end = self.offset[t] + task.duration_h + min(homes)
                m.add(self.makespan >= self.start[t] + _ceil(end / q))
        for u, uav in enumerate(uavs):
            self._guard(m.add(self.flight_time[u] <= _floor(uav.autonomy_h * (1 + 1e-6) / q)),
                        f"autonomy of {uav.id}")
            self._guard(m.add(dist_u[u] <= _floor(uav.range_nm * (1 + 1e-6) / du)),
                        f"range of {uav.id}")
            self._guard(m.add(fuel_u[u] <= _floor(uav.fuel_kg * (1 + 1e-6) / fu)),
                        f"fuel of {uav.id}")
        self.uav_objective: dict[str, list[cp_model.LinearExprT]] = {
            "flight_time_h": list(self.flight_time),
            "distance_nm": dist_u,
            "fuel_kg": fuel_u,
            "cost": [_ceil(uav.cost_per_h * ks["cost"]) * self.flight_time[u]
                     for u, uav in enumerate(uavs)],
        }
        """Each summed objective's value per UAV (its sum is the objective)."""
        summed = {name: sum(values) for name, values in self.uav_objective.items()}
        self.objective: dict[str, cp_model.LinearExprT] = {
            "uavs": sum(self.fly),
            **{name: summed[name] for name in ("flight_time_h", "fuel_kg", "distance_nm", "cost")},
            "makespan_h": self.makespan,
        }
        assert set(self.objective) == set(OBJECTIVES)

    def resolution(self, objective: str) -> float:
        """How much a CP value may exceed the true value of its plan, at most."""
        inst = self.instance
        if objective == "uavs":
            return 0.0
        n_legs = len(inst.tasks) * max((t.uavs_required for t in inst.tasks), default=1) \
            + len(inst.uavs)
        per_ft = {"flight_time_h": 1, "makespan_h": 1,
                  "distance_nm": max(u.loiter.speed_kt for u in inst.uavs) * self.value_scale[
                      "distance_nm"] + 1,
                  "fuel_kg": max(u.loiter.fuel_rate_kg_h for u in inst.uavs) * self.value_scale[
                      "fuel_kg"] + 1,
                  "cost": max(u.cost_per_h for u in inst.uavs) * self.value_scale["cost"] + 1}
        units = 2 * len(inst.uavs) * per_ft[objective] + 2 * n_legs
        return units * self.unit[objective]

    def resolution_units(self, objective: str) -> int:
        """`resolution` in CP units, rounded down."""
        return _floor(self.resolution(objective) / self.unit[objective])

    def to_units(self, objective: str, value: float) -> int:
        """The largest CP value whose real value is at most ``value``."""
        return _floor(value / self.unit[objective])
