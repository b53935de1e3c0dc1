"""The routing relaxation: a lower bound on each summed objective by a linear programme
over the CP model's legs, with no timing.

Every plan is a set of UAV tours, each from the UAV's base through its tasks and back
by legs the model keeps (`MissionModel.arcs`: the time network and the UAV's reach
already removed the rest). A summed objective (flight time, distance, fuel, cost) is at
least the sum over the tours of what each leg costs at the least (its cheapest profile,
plus the loiter the time network forces on it) and what each task costs its UAV. The
LP relaxes the tours to flows: per UAV, flow in = flow out = ``x[t, u]`` at each task
node and ``fly[u]`` at the base; each task is flown by ``uavs_required`` UAVs; the
vehicle dependencies hold; the GCSs' capacities limit how many UAVs fly
(`mpp.cp.hall`); each UAV's autonomy, range and fuel bound its flow. Subtour
cuts (a set of task nodes without the base is entered at least ``x[t, u]`` times for
each t in it) are added round by round from the minimum cuts of each UAV's flow
(OR-Tools' max flow), the classic separation of the travelling salesman LP (Dantzig,
Fulkerson and Johnson 1954).

Every round's LP optimum is a valid bound, so a round cut short by the time limit still
gives one. At 25 tasks the LP bound on distance is above what CP-SAT's own bound reaches
in 600 s (docs/benchmarks.md); at 6-18 tasks CP-SAT proves the optimum first.
"""

from __future__ import annotations

import math
import time
from collections import defaultdict
from collections.abc import Sequence

import numpy as np
from ortools.graph.python import max_flow
from ortools.linear_solver import pywraplp

from mpp.cp.floors import SUMMED, leg_values, task_values
from mpp.cp.hall import gcs_limits
from mpp.cp.model import DEPOT, MissionModel

BOUND_DERATE = 1e-6
"""Relative margin taken off an LP optimum, for the LP solver's tolerances."""

MAX_ROUNDS = 100
"""Rounds of subtour cuts at most (each round solves the LP once)."""

FLOW_SCALE = 10**6
"""The separation's max-flow capacities are the LP's flows in these integer units."""


class RoutingLP:
    """The relaxation of one mission, its subtour cuts kept across objectives."""

    def __init__(self, mission: MissionModel) -> None:
        self.mission = mission
        self.gcs_limits = gcs_limits(mission)
        """The sets of UAVs the GCSs' capacities limit (`mpp.cp.hall`), shared with the
        route relaxation."""
        inst = mission.instance
        lp = pywraplp.Solver.CreateSolver("GLOP")
        self.lp = lp
        index = {key: k for k, key in enumerate(mission.legs)}  # (u, i, j), any profile
        of_leg = np.array([index[arc.u, arc.i, arc.j] for arc in mission.arcs], dtype=np.int64)
        least = {}
        for name, values in leg_values(mission).items():  # a leg's profiles: the least
            least[name] = np.full(len(index), np.inf)
            np.minimum.at(least[name], of_leg, values)
        self.cheapest = {key: {name: float(least[name][k]) for name in least}
                         for key, k in index.items()}
        """Each leg's least value of every summed objective, over its profiles."""
        self.y = {key: lp.NumVar(0.0, 1.0, "") for key in self.cheapest}
        self.x = {key: lp.NumVar(0.0, 1.0, "") for key in mission.x}
        self.task_cost = {(t, u): task_values(mission, t, u) for t, u in mission.x}
        fly = [lp.NumVar(0.0, 1.0, "") for _ in inst.uavs]
        self.arcs_of: dict[int, list[tuple[int, int, int]]] = defaultdict(list)
        into: dict[tuple[int, int], list] = defaultdict(list)
        out: dict[tuple[int, int], list] = defaultdict(list)
        for key, var in self.y.items():
            u, i, j = key
            self.arcs_of[u].append(key)
            out[u, i].append(var)
            into[u, j].append(var)
        self.cover = [self._row(task.uavs_required, task.uavs_required,
                                [(1.0, self.x[t, u]) for u in mission.flyers[t]])
                      for t, task in enumerate(inst.tasks)]
        self.duals: dict[str, tuple[float, ...]] = {}
        """Each objective's task duals (clipped at 0) at the last LP optimum `bound`
        reached: the route relaxation's first stability centre
        (`mpp.cp.columns.ColumnGeneration.bound`)."""
        for u, uav in enumerate(inst.uavs):
            tasks = mission.nodes[u]  # x[t, u] exists exactly for these
            for node, t in enumerate(tasks, start=1):
                for side in (into[u, node], out[u, node]):
                    self._row(0.0, 0.0, [(1.0, v) for v in side] + [(-1.0, self.x[t, u])])
                self._row(-math.inf, 0.0, [(1.0, self.x[t, u]), (-1.0, fly[u])])
            for side in (into[u, DEPOT], out[u, DEPOT]):
                self._row(0.0, 0.0, [(1.0, v) for v in side] + [(-1.0, fly[u])])
            for name, limit in (("flight_time_h", uav.autonomy_h), ("distance_nm", uav.range_nm),
                                ("fuel_kg", uav.fuel_kg)):
                spent = [(self.cheapest[key][name], self.y[key]) for key in self.arcs_of[u]]
                spent += [(self.task_cost[t, u][name], self.x[t, u]) for t in tasks]
                self._row(-math.inf, 0.0, [*spent, (-limit * (1 + 1e-6), fly[u])])
        for members, most in self.gcs_limits:
            self._row(-math.inf, most, [(1.0, fly[u]) for u in members])
        for dep in inst.dependencies:
            if dep.type not in ("same_uav", "diff_uav"):
                continue
            a, b = inst.task_index[dep.a], inst.task_index[dep.b]
            for u in range(len(inst.uavs)):
                xa, xb = self.x.get((a, u)), self.x.get((b, u))
                if dep.type == "same_uav":
                    terms = [(1.0, xa)] * (xa is not None) + [(-1.0, xb)] * (xb is not None)
                    self._row(0.0, 0.0, terms)
                elif xa is not None and xb is not None:
                    self._row(-math.inf, 1.0, [(1.0, xa), (1.0, xb)])

    def _row(self, low: float, high: float, terms: list) -> pywraplp.Constraint:
        """The constraint low <= sum(coefficient * variable) <= high (terms distinct)."""
        lp = self.lp
        row = lp.Constraint(max(low, -lp.infinity()), min(high, lp.infinity()))
        for coefficient, var in terms:
            row.SetCoefficient(var, coefficient)
        return row

    def bound(self, name: str, time_limit: float = math.inf) -> float:
        """A lower bound on ``name`` (one of `SUMMED`) over every plan: the LP optimum
        after subtour cuts until none is violated, `MAX_ROUNDS` or ``time_limit``
        seconds; 0 when the first LP is not solved."""
        lp, deadline = self.lp, time.monotonic() + time_limit
        objective = lp.Objective()
        objective.Clear()
        for key, var in self.y.items():
            objective.SetCoefficient(var, self.cheapest[key][name])
        for key, var in self.x.items():
            objective.SetCoefficient(var, self.task_cost[key][name])
        objective.SetMinimization()
        value = 0.0
        for k in range(MAX_ROUNDS):
            left = deadline - time.monotonic()
            if left < math.inf:
                lp.SetTimeLimit(max(1, int(1000 * left)))
            # a new objective keeps the last basis primal feasible, a round's cuts dual
            # feasible; GLOP's dual simplex left an infeasible 4-task LP unsolved at its
            # limit, where the primal proves it infeasible at once
            lp.SetSolverSpecificParametersAsString(f"use_dual_simplex: {'true' if k else 'false'}")
            if lp.Solve() != pywraplp.Solver.OPTIMAL:
                break
            value = objective.Value() * (1 - BOUND_DERATE)
            self.duals[name] = tuple(max(0.0, row.dual_value()) for row in self.cover)
            if time.monotonic() >= deadline or not self._cut():
                break
        return max(0.0, value)

    def _cut(self) -> int:
        """Add the subtour cuts the current LP solution violates; how many."""
        flows = {key: var.solution_value() for key, var in self.y.items()}
        visits = {key: var.solution_value() for key, var in self.x.items()}
        cuts: list[tuple[int, int, set[int]]] = []
        for u, keys in self.arcs_of.items():
            used = [key for key in keys if flows[key] > 1e-6]
            graph = max_flow.SimpleMaxFlow()  # integer capacities: flows in millionths
            graph.add_arcs_with_capacity(
                np.array([key[1] for key in used], dtype=np.int64),
                np.array([key[2] for key in used], dtype=np.int64),
                np.array([round(FLOW_SCALE * flows[key]) for key in used], dtype=np.int64))
            entered = {key[2] for key in used}
            for k, t in enumerate(self.mission.nodes[u]):
                need = visits.get((t, u), 0.0)
                if need < 1e-4 or k + 1 not in entered:
                    continue
                if graph.solve(DEPOT, k + 1) != graph.OPTIMAL:
                    continue
                if graph.optimal_flow() / FLOW_SCALE < need - 1e-4:
                    cuts.append((u, t, set(graph.get_sink_side_min_cut())))
        for u, t, far in cuts:
            entering = [self.y[key] for key in self.arcs_of[u]
                        if key[2] in far and key[1] not in far]
            self._row(0.0, math.inf, [(1.0, v) for v in entering] + [(-1.0, self.x[t, u])])
        return len(cuts)


def routing_bounds(mission: MissionModel, objectives: Sequence[str],
                   time_limit: float = math.inf) -> dict[str, float]:
    """`RoutingLP.bound` of each summed objective among ``objectives`` (others are
    left out), within ``time_limit`` seconds in all."""
    names = [n for n in objectives if n in SUMMED]
    if not names or not mission.x:
        return {}
    deadline = time.monotonic() + time_limit
    relaxation = RoutingLP(mission)
    return {name: relaxation.bound(name, max(0.0, deadline - time.monotonic()))
            for name in names}
