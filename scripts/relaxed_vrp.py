"""The relaxed routing anchor of the benchmark ladder: a mission as a PyVRP problem.

Relaxed means: no GCS rules (capacity, coverage, types), no fuel, no dependencies, one UAV
per task (the second UAV of a MAP task is dropped) and no loiter distance. What is kept:
one vehicle per UAV, starting and ending at its base, visiting only the tasks its sensors
can perform, within its range (``max_distance``) and its autonomy (``shift_duration``);
fixed windows are kept as time windows (service starts at the window start). Task
distance (the UAV's slowest accepted sensor speed times the duration) is folded into the
arcs that enter the task; travel durations are at the UAV's fastest profile, so the
relaxed problem admits every feasible plan of the mission.

PyVRP is a benchmark-only extra (``pip install ".[bench]"``); `mpp` never imports it.

Usage: ``python scripts/relaxed_vrp.py [--time-limit 60] [--seed 1]`` writes
``docs/data/relaxed_pyvrp.csv`` for every ladder mission.
"""

from __future__ import annotations

import argparse
import csv
import math
import time
from pathlib import Path

import numpy as np
import pyvrp
from make_ladder import ladder_missions
from pyvrp.stop import MaxRuntime

from mpp.io import load_instance
from mpp.model import Instance, Plan, Uav

ROOT = Path(__file__).resolve().parent.parent
CSV = ROOT / "docs" / "data" / "relaxed_pyvrp.csv"

NM_SCALE = 100
"""PyVRP distance units per NM (arcs are rounded down, so the relaxation stays one)."""
H_SCALE = 10_000
"""PyVRP time units per hour (0.36 s). Travel and service are rounded down, a fixed start
may fall anywhere between its two grid neighbours and the limits are rounded up, so that
every plan of the mission maps to a feasible relaxed solution (`reference_solution`)."""
PROHIBITIVE = 10**9
"""Distance and duration of an arc into or out of a task the vehicle cannot perform."""


def task_distance_nm(instance: Instance, uav: Uav) -> np.ndarray:
    """Per task: the distance ``uav`` flies performing it at its slowest accepted sensor
    speed, or NaN when it has no accepted sensor."""
    out = np.full(len(instance.tasks), np.nan)
    for t, task in enumerate(instance.tasks):
        speeds = [instance.task_speed_kt(uav, s) for s in instance.capable_sensors(task, uav)]
        if speeds:
            out[t] = min(speeds) * task.duration_h
    return out


def relaxed_problem(instance: Instance) -> pyvrp.ProblemData:
    """The relaxed mission (module docstring) as PyVRP problem data.

    Locations are the distinct UAV bases (depots) then the tasks (clients); the matrix
    entry ``[i, j]`` is the path from i's exit (a base, or a task's exit) to j's entry,
    plus j's own task distance. One routing profile per UAV.
    """
    geo = instance.geometry
    bases = list(dict.fromkeys(u.base for u in instance.uavs))
    n_depots = len(bases)
    base_point = np.array([geo.base_point[[u.base for u in instance.uavs].index(b)]
                           for b in bases], dtype=int)
    origin = np.concatenate([base_point, geo.exit_point])    # where each location is left
    target = np.concatenate([base_point, geo.entry_point])   # where each location is entered
    leg_nm = geo.length_nm[np.ix_(origin, target)]

    locations = [pyvrp.Location(*b, name=f"base{k}") for k, b in enumerate(bases)]
    locations += [pyvrp.Location(*t.entry, name=t.id) for t in instance.tasks]
    depots = [pyvrp.Depot(k, name=f"base{k}") for k in range(n_depots)]
    clients = []
    for t, task in enumerate(instance.tasks):
        service = math.floor(task.duration_h * H_SCALE)
        if task.fixed:
            start = task.window[0] * H_SCALE
            clients.append(pyvrp.Client(n_depots + t, service_duration=service,
                                        tw_early=math.floor(start), tw_late=math.ceil(start),
                                        name=task.id))
        else:
            clients.append(pyvrp.Client(n_depots + t, service_duration=service, name=task.id))

    distances, durations, vehicles = [], [], []
    for p, uav in enumerate(instance.uavs):
        own = np.concatenate([np.zeros(n_depots), task_distance_nm(instance, uav)])
        speed = max(pr.speed_kt for pr in uav.profiles.values())
        dist = np.floor((leg_nm + own[None, :]) * NM_SCALE)
        dur = np.floor(leg_nm / speed * H_SCALE)
        banned = np.isnan(own)
        for m in (dist, dur):
            m[:, banned] = PROHIBITIVE
            m[banned, :] = PROHIBITIVE
            np.fill_diagonal(m, 0)
        distances.append(dist.astype(np.int64))
        durations.append(dur.astype(np.int64))
        depot = bases.index(uav.base)
        vehicles.append(pyvrp.VehicleType(
            1, start_depot=depot, end_depot=depot, profile=p, name=uav.id,
            max_distance=math.ceil(uav.range_nm * NM_SCALE),
            shift_duration=math.ceil(uav.autonomy_h * H_SCALE)))
    return pyvrp.ProblemData(locations, clients, depots, vehicles, distances, durations)


def reference_solution(instance: Instance, data: pyvrp.ProblemData, plan: Plan
                       ) -> pyvrp.Solution:
    """``plan`` as a solution of the relaxed problem: each UAV's sequence as its route,
    a multi-UAV task kept in the route of its first UAV only."""
    seen: set[str] = set()
    routes = []
    for u, uav in enumerate(instance.uavs):
        if uav.id not in plan.uavs:
            continue
        visits = [instance.task_index[t]
                  for t in plan.uavs[uav.id].sequence if t not in seen]
        seen.update(plan.uavs[uav.id].sequence)
        if visits:
            routes.append(pyvrp.Route(data, visits, u))
    return pyvrp.Solution(data, routes)


def solve_relaxed(instance: Instance, time_limit: float, seed: int
                  ) -> tuple[float | None, float, float]:
    """``(distance NM or None if PyVRP found no feasible solution, build s, solve s)``."""
    began = time.perf_counter()
    data = relaxed_problem(instance)
    built = time.perf_counter()
    result = pyvrp.solve(data, stop=MaxRuntime(time_limit), seed=seed, display=False)
    solved = time.perf_counter()
    value = result.best.distance() / NM_SCALE if result.is_feasible() else None
    return value, built - began, solved - built


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--sizes", type=lambda s: [int(x) for x in s.split(",")])
    parser.add_argument("-o", "--output", type=Path, default=CSV)
    args = parser.parse_args()
    args.output.parent.mkdir(parents=True, exist_ok=True)
    with args.output.open("w", newline="") as fh:
        out = csv.writer(fh)
        out.writerow(["mission", "tasks", "uavs", "relaxed_nm", "build_s", "solve_s",
                      "time_limit_s", "seed"])
        for path in ladder_missions(args.sizes):
            instance = load_instance(path)
            value, build, solve = solve_relaxed(instance, args.time_limit, args.seed)
            row = [path.stem, len(instance.tasks), len(instance.uavs),
                   "" if value is None else f"{value:.2f}", f"{build:.2f}", f"{solve:.1f}",
                   args.time_limit, args.seed]
            out.writerow(row)
            fh.flush()
            print(*row, sep="\t", flush=True)


if __name__ == "__main__":
    main()
