"""Start times for a plan whose decisions (who, in which order, how) are made.

Given the assignments, sequences and profiles of a plan, the feasible start times form a
simple temporal network: each leg's flight time separates consecutive tasks, the first
departure is not before 0, fixed tasks start at their window, Allen relations are
difference constraints. `retime` returns the plan with the earliest such times, within
optional caps on each UAV's return time and flight time.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace

from mpp.model import ALLEN_CONDITIONS, FrozenMap, Instance, Plan
from mpp.stn import ORIGIN, Network

TIE_BREAKS = ("makespan_h", "flight_time_h")
"""What the timing LP minimises after the asked objectives, in this order."""


def leg_hours(instance: Instance, plan: Plan, uid: str) -> list[float]:
    """Flight hours of each leg of ``uid``: to each task in sequence, then home."""
    geo = instance.geometry
    uav = instance.uav(uid)
    up = plan.uavs[uid]
    here = int(geo.base_point[instance.uav_index[uid]])
    hours = []
    for tid in up.sequence:
        t = instance.task_index[tid]
        prof = uav.profiles[plan.tasks[tid].uavs[uid].profile]
        hours.append(geo.length_nm[here, geo.entry_point[t]] / prof.speed_kt)
        here = int(geo.exit_point[t])
    base = int(geo.base_point[instance.uav_index[uid]])
    hours.append(geo.length_nm[here, base] / uav.profiles[up.return_profile].speed_kt)
    return hours


def network(instance: Instance, plan: Plan, *,
            return_by: Mapping[str, float] | None = None,
            max_flight_h: Mapping[str, float] | None = None) -> Network:
    """The temporal network of ``plan``'s decisions, points indexed like the tasks."""
    net = Network(len(instance.tasks))
    index = instance.task_index
    for t, task in enumerate(instance.tasks):
        if task.fixed:
            net.equal(t, ORIGIN, task.window[0])
    for uid, up in plan.uavs.items():
        if not up.sequence:
            continue
        hours = leg_hours(instance, plan, uid)
        seq = [index[tid] for tid in up.sequence]
        net.at_least(seq[0], ORIGIN, hours[0])
        for k in range(1, len(seq)):
            prev = seq[k - 1]
            net.at_least(seq[k], prev, instance.tasks[prev].duration_h + hours[k])
        last = seq[-1]
        tail = instance.tasks[last].duration_h + hours[-1]
        if return_by and uid in return_by:
            net.at_most(last, ORIGIN, return_by[uid] - tail)
        if max_flight_h and uid in max_flight_h:
            net.at_most(last, seq[0], max_flight_h[uid] - tail - hours[0])
    for dep in instance.dependencies:
        a, b = index[dep.a], index[dep.b]
        for i, j, c in allen_differences(dep.type, a, b, instance.tasks[a].duration_h,
                                         instance.tasks[b].duration_h):
            net.at_least(j, i, c)
    return net


def allen_differences(relation: str, a: int, b: int, tau_a: float, tau_b: float
                      ) -> list[tuple[int, int, float]]:
    """An Allen relation on the starts of tasks a and b as difference constraints
    ``(i, j, c)``: ``x[j] - x[i] >= c`` (an equality gives two); [] for vehicle relations."""
    point = {"start_a": (a, 0.0), "end_a": (a, tau_a), "start_b": (b, 0.0), "end_b": (b, tau_b)}
    out = []
    for lhs, op, rhs in ALLEN_CONDITIONS.get(relation, ()):
        (tl, cl), (tr, cr) = point[lhs], point[rhs]  # x[tl] + cl (op) x[tr] + cr
        out.append((tl, tr, cl - cr))
        if op == "==":
            out.append((tr, tl, cr - cl))
    return out


def with_starts(instance: Instance, plan: Plan, starts: list[float]) -> Plan:
    """``plan`` with the start times ``starts`` (indexed like the instance's tasks)."""
    tasks = {tid: replace(tp, start_h=float(starts[instance.task_index[tid]]))
             for tid, tp in plan.tasks.items()}
    return Plan(FrozenMap(tasks), plan.uavs)


def _time_weights(instance: Instance, uid: str, objective: str) -> float:
    """How much one hour of ``uid``'s flight time adds to ``objective`` (decisions fixed)."""
    uav = instance.uav(uid)
    return {"flight_time_h": 1.0, "cost": uav.cost_per_h, "distance_nm": uav.loiter.speed_kt,
            "fuel_kg": uav.loiter.fuel_rate_kg_h}.get(objective, 0.0)


def best_times(instance: Instance, plan: Plan, objectives: Sequence[str], *,
               limits: Mapping[str, float] | None = None) -> Plan | None:
    """``plan`` with the start times minimising ``objectives`` (weighted lexicographically:
    each later one by 1e-4 of the one before) while every objective in ``limits`` stays
    at most its limit; an LP solved by GLOP; None if infeasible. Ties are then broken by
    `TIE_BREAKS` and last by the sum of the return times, each minimised with the
    earlier stages held at their optimum, so that no UAV returns later than it must.

    ``plan`` must carry feasible start times: they fix the constant part of each
    objective. With the decisions fixed, every objective but makespan is a constant plus
    a weighted sum of flight times, and makespan is the largest return time: all linear.
    """
    from ortools.linear_solver import pywraplp

    from mpp.evaluate import evaluate

    net = network(instance, plan)
    lp = pywraplp.Solver.CreateSolver("GLOP")
    lp.SetSolverSpecificParametersAsString(
        "primal_feasibility_tolerance: 1e-12 dual_feasibility_tolerance: 1e-12")
    horizon = max((t.window[1] for t in instance.tasks if t.fixed), default=0.0) + sum(
        u.autonomy_h + 1 for u in instance.uavs) + sum(t.duration_h for t in instance.tasks)
    x = [lp.NumVar(0.0, horizon, f"s{t}") for t in range(net.size)]
    for i, j, c in net.edges:
        lp.Add((x[j] if j != ORIGIN else 0.0) - (x[i] if i != ORIGIN else 0.0) >= c)
    makespan = lp.NumVar(0.0, 2 * horizon, "makespan")
    index = instance.task_index
    now = [plan.tasks[t.id].start_h for t in instance.tasks]
    spans = []  # per flying UAV: (uid, first task, last task, time after the last start)
    for uid, up in plan.uavs.items():
        if up.sequence:
            last = index[up.sequence[-1]]
            tail = instance.tasks[last].duration_h + leg_hours(instance, plan, uid)[-1]
            spans.append((uid, index[up.sequence[0]], last, tail))
            lp.Add(makespan >= x[last] + tail)

    def timed(name: str, starts):
        """The part of ``name`` that the start times change (its constant left out)."""
        if name == "makespan_h":
            return makespan if starts is x else max(
                (starts[last] + tail for _, _, last, tail in spans), default=0.0)
        return sum(_time_weights(instance, uid, name) * (starts[last] + tail - starts[first])
                   for uid, first, last, tail in spans)

    values = evaluate(instance, plan).objectives
    for name, limit in (limits or {}).items():
        constant = values[name] - timed(name, now)
        lp.Add(timed(name, x) + constant <= limit + 1e-9 * max(1.0, abs(limit)))
    weight, goal = 1.0, 0.0
    for name in objectives:
        goal += weight * timed(name, x)
        weight *= 1e-4
    starts, held, best = None, None, 0.0
    returns = sum(x[last] + tail for _, _, last, tail in spans)
    ties = [timed(n, x) for n in TIE_BREAKS if n not in objectives]
    for stage in (goal, *ties, returns):
        if held is not None:
            lp.Add(held <= best + 1e-9 * max(1.0, abs(best)))
        held = stage
        lp.Minimize(stage)
        if lp.Solve() != pywraplp.Solver.OPTIMAL:
            return None if starts is None else with_starts(instance, plan, starts)
        best = lp.Objective().Value()
        starts = [v.solution_value() for v in x]
    return with_starts(instance, plan, starts)


def retime(instance: Instance, plan: Plan, *,
           return_by: Mapping[str, float] | None = None,
           max_flight_h: Mapping[str, float] | None = None) -> Plan | None:
    """``plan`` with the earliest feasible start times, or None if there are none."""
    starts = network(instance, plan, return_by=return_by, max_flight_h=max_flight_h).earliest()
    if starts is None:
        return None
    return with_starts(instance, plan, starts)


__all__ = ["allen_differences", "best_times", "leg_hours", "network", "retime", "with_starts"]
