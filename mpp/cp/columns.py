"""The route relaxation: a lower bound on a summed objective by column generation over
single-UAV routes, tighter than the flows of `mpp.cp.relaxation`.

A plan is a set of routes, one per flying UAV, each task in ``uavs_required`` of them.
The master LP takes routes fractionally: each task covered at least ``uavs_required``
times, each UAV's routes summing to at most one, and no more UAVs flying than the GCSs
can control (`mpp.cp.hall`: rows over sets of UAVs). Its columns come from one pricing
problem per UAV (`mpp.cp.route_rules`), solved by CP-SAT, or by the ng-route labelling
(`mpp.cp.labelling`) once CP-SAT's quick solves for that UAV run out of effort: the
route of least reduced cost (its legs at their cheapest and its tasks as in the routing
relaxation, less the tasks' duals) among those that keep

- the time network: every two of its tasks at least `MissionModel.min_diff` apart, each
  leg after the task before it, flown at its fastest;
- the UAV's autonomy, from its departure to its return, loiters included; its range and
  fuel, and its autonomy again, spent as in the routing relaxation;
- its vehicle dependencies: a same-UAV pair both or neither, a different-UAV pair not both.

Whatever the duals pi >= 0 of the tasks and rho <= 0 of the GCS rows, Lagrangian
duality bounds every plan's value by

    sum_t pi_t * uavs_required_t + sum_r rho_r * most_r
        + sum_u min(0, least reduced cost of a route of u - sum_{r containing u} rho_r),

and CP-SAT's proven bound on each pricing problem, or the labelling's least over its
wider set of routes, may stand for its least reduced cost, so every iteration gives a
bound, even one whose pricing was cut short (the Lagrangian bound of column generation:
Lübbecke and Desrosiers 2005, "Selected topics in column generation", Operations
Research 53(6)). Left out, so that it stays a relaxation: the Allen dependencies across
UAVs beyond the time network, the GCSs' coverage of each route's tasks, and any loiter
a route's timing forces beyond what the time network forces on each leg alone. Every
time and value is rounded towards the relaxation (a leg's least time floored, less a CP
unit; costs floored in `COST_SCALE` units).
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Iterable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import NamedTuple

from ortools.linear_solver import pywraplp
from ortools.sat.python import cp_model

from mpp.cp.floors import SUMMED
from mpp.cp.labelling import MAX_TASKS, Labelling, flown_back
from mpp.cp.model import DEPOT, MissionModel
from mpp.cp.relaxation import BOUND_DERATE, RoutingLP
from mpp.cp.route_rules import RouteRules, route_rules
from mpp.evaluate import evaluate
from mpp.model import Plan

COST_SCALE = 1000
"""Pricing costs are integers: the objective's units times this, floored."""

QUICK_EFFORT = 1.0
"""CP-SAT's deterministic time for a first pricing solve (about seconds)."""

FULL_EFFORT = 30.0
"""CP-SAT's deterministic time for a pricing solve when the quick ones found no column."""

ROUTES_PER_SOLVE = 5
"""Columns a pricing solve adds at most: its best routes of negative reduced cost."""

PRICING_THREADS = 2
"""Pricing problems solved side by side (CP-SAT releases the GIL while it solves)."""

MAX_ITERATIONS = 500
"""Master LP solves at most."""

SMOOTHING = 0.9
"""The stability centre's share of the duals a generation over every plan prices
(`ColumnGeneration.bound`). From the reference plans' routes, the generation over every
plan took (means of three runs or more, idle machine) 9.5 against 12.6 s on t18_s1,
20.2 against 35.4 s on t25_s1, 28.5 against 41.0 s on t25_s3 and 12.8 against 13.2 s
on t25_s2 (at 0.8: 8.8, 21.2, 27.2 and 20.4 s). Smoothed towards the converged duals
over every plan, t18_s2's 45 makespan caps took 51.6-62.7 s against 16.0-22.4 s;
towards their parents' duals, 30 of t25_s1's start-tree halves 226.4 against 104.2 s
(`docs/benchmarks.md`)."""

MISPRICING_STEP = 0.3
"""How much `SMOOTHING`'s share falls after an iteration that finds no new route."""

COVER_SECONDS = 2.0
"""CP-SAT's time for `ColumnGeneration.cover`, the integer choice among the routes."""


class Duals(NamedTuple):
    """The iteration of a generation whose Lagrangian bound was best: the tasks' duals
    pi, what the GCS rows charge each UAV's route (-sum of their duals rho <= 0), a
    lower bound on each UAV's least reduced cost (its cost less its tasks' pi), and the
    bound, sum_t pi_t uavs_required_t + sum_r rho_r most_r + sum_u min(0, least_u +
    charge_u) (derated as every bound), all in ``name``; routes back by ``back_by``."""

    name: str
    back_by: int | None
    tasks: tuple[float, ...]
    charge: Mapping[int, float]
    least: Mapping[int, float]
    bound: float


class Centre(NamedTuple):
    """Duals of the master's rows, as a generation's pricing is smoothed towards them
    (`ColumnGeneration.bound`): the tasks' pi >= 0 and the GCS rows' rho <= 0 (by
    their `RoutingLP.gcs_limits` entry; 0 for a row left out)."""

    tasks: tuple[float, ...]
    rows: Mapping[tuple[frozenset[int], int], float]

    def towards(self, other: Centre, step: float) -> Centre:
        """The duals ``step`` of the way from these to ``other``'s, on ``other``'s rows."""
        return Centre(tuple((1 - step) * a + step * b
                            for a, b in zip(self.tasks, other.tasks, strict=True)),
                      {limit: (1 - step) * self.rows.get(limit, 0.0) + step * d
                       for limit, d in other.rows.items()})


class Route(NamedTuple):
    """The tasks UAV ``u`` flies in a known plan or a pricing solution, what they cost it
    (`SUMMED`), and its return in CP time units (rounded up; a pricing route's may be
    below its true return): a master under a makespan cap takes only the routes back by
    then."""

    u: int
    tasks: frozenset[int]
    values: Mapping[str, float]
    back: int
    path: tuple[int, ...]
    """Its tasks' positions in ``mission.nodes[u]`` in the order it flies them: a
    narrower mission re-checks and re-costs the route from it (`carried`)."""


def plan_routes(mission: MissionModel, plans: Iterable[Plan]) -> list[Route]:
    """The routes of the feasible ``plans``, to start the master LP from."""
    inst, q = mission.instance, mission.time_unit_h
    routes = []
    for plan in plans:
        verdict = evaluate(inst, plan)
        if not verdict.feasible:
            continue
        for uav_id, line in verdict.timelines.items():
            tasks = frozenset(inst.task_index[v.task] for v in line.visits)
            values = {name: getattr(line, name) for name in SUMMED}
            u = inst.uav_index[uav_id]
            path = tuple(mission.nodes[u].index(inst.task_index[v.task]) for v in line.visits)
            routes.append(Route(u, tasks, values, math.ceil(line.return_h / q), path))
    return routes


def return_by(mission: MissionModel, makespan: float) -> int:
    """The pricing's latest return (CP units) for the plans of makespan at most
    ``makespan`` hours: a plan's return r maps to ceil(r / q), one unit more for
    rounding."""
    return math.ceil(makespan / mission.time_unit_h) + 1


def route_costs(relaxation: RoutingLP, rules: RouteRules, name: str,
                duals: Sequence[float] | None = None
                ) -> tuple[dict[tuple[int, int], float], list[float]]:
    """What each of ``rules``' legs and tasks costs a route in ``name`` (as the routing
    relaxation: the leg at its cheapest), each task less its dual if ``duals`` are
    given."""
    u = rules.u
    legs = {leg: relaxation.cheapest[u, *leg][name] for leg in rules.least}
    tasks = [relaxation.task_cost[t, u][name] - (0.0 if duals is None else duals[t])
             for t in rules.tasks]
    return legs, tasks


def carried(columns: ColumnGeneration, routes: Iterable[Route], name: str) -> list[Route]:
    """The first columns of a narrower generation: the ``routes`` of a wider mission's
    that ``columns``' mission still lets fly in their order (every route rule, budgets
    included), each at its least return and its cost in ``name`` there; of each that
    does not, the routes without one of its tasks that do; and a sortie of each UAV
    that flies it to each task fewer kept routes fly than it needs. Without the last
    two, the master prices the tasks whose windows moved at its penalties, and the
    first labellings outgrow `MAX_LABELS` (t25_s1's start tree: 31 s for the first
    pricing of a half, 1.5 s with them; docs/benchmarks.md)."""
    costs: dict[int, tuple[dict[tuple[int, int], float], list[float]]] = {}

    def flown(u: int, path: tuple[int, ...]) -> Route | None:
        if u not in costs:  # once a UAV: its legs' and tasks' costs in ``name``
            costs[u] = route_costs(columns.relaxation, columns.rules(u), name)
        return _flown(columns.rules(u), costs[u], path, name)

    kept = []
    for route in routes:
        whole = flown(route.u, route.path)
        if whole is not None:
            kept.append(whole)
            continue
        for drop in range(len(route.path)):
            shorter = route.path[:drop] + route.path[drop + 1:]
            part = flown(route.u, shorter) if shorter else None
            if part is not None:
                kept.append(part)
    mission = columns.relaxation.mission
    flying = [{r.u for r in kept if t in r.tasks} for t in range(len(mission.instance.tasks))]
    for u in columns.flyers:
        for k, t in enumerate(mission.nodes[u]):
            if len(flying[t]) < mission.instance.tasks[t].uavs_required:
                sortie = flown(u, (k,))
                if sortie is not None:
                    kept.append(sortie)
    return kept


def _flown(rules: RouteRules, costs: tuple[dict[tuple[int, int], float], list[float]],
           path: tuple[int, ...], name: str) -> Route | None:
    """The route through the tasks at positions ``path`` in that order under every one of
    ``rules``, budgets included, at its least return and its cost in ``name`` (``costs``:
    `route_costs`' legs and tasks); None if it breaks a rule."""
    back = flown_back(rules, path)
    legs = list(itertools.pairwise([DEPOT, *(k + 1 for k in path), DEPOT]))
    if back is None or any(
            sum(budget.legs[leg] for leg in legs) + sum(budget.tasks[k] for k in path)
            > budget.most for budget in rules.budgets):
        return None
    leg_costs, task_costs = costs
    value = sum(leg_costs[leg] for leg in legs) + sum(task_costs[k] for k in path)
    return Route(rules.u, frozenset(rules.tasks[k] for k in path), {name: value}, back, path)


def _enters(value: float, reduced: float) -> bool:
    """Whether a route of cost ``value`` and ``reduced`` cost (less every dual it meets)
    would enter the master: negative beyond the LP's tolerance."""
    return reduced < -1e-6 * max(1.0, value)


class _Pricing:
    """UAV u's pricing problem: its routes as a CP-SAT circuit under its `RouteRules`;
    the objective is set per call from the duals."""

    def __init__(self, relaxation: RoutingLP, rules: RouteRules) -> None:
        self.relaxation, self.rules, self.u = relaxation, rules, rules.u
        self.tasks = rules.tasks
        m = self.model = cp_model.CpModel()
        fly = m.new_bool_var("fly")
        self.visit = [m.new_bool_var(f"v{t}") for t in self.tasks]
        start = []
        for lit, early, late in zip(self.visit, rules.early, rules.late, strict=True):
            m.add_implication(lit, fly)
            start.append(m.new_int_var(early, late, ""))
        for (a, b), least in rules.apart.items():
            m.add(start[b] - start[a] >= least)
        horizon = self.horizon = rules.horizon
        departure = m.new_int_var(0, horizon, "")
        back = self.back = m.new_int_var(0, horizon, "")
        m.add(back - departure <= rules.span)
        circuit = [(DEPOT, DEPOT, ~fly)] + [(k + 1, k + 1, ~v) for k, v in enumerate(self.visit)]
        self.legs: dict[tuple[int, int], cp_model.IntVar] = {}
        for (i, j), least in rules.least.items():
            lit = self.legs[i, j] = m.new_bool_var("")
            circuit.append((i, j, lit))
            if i == DEPOT:
                m.add(departure <= start[j - 1] - least).only_enforce_if(lit)
            elif j == DEPOT:
                m.add(back >= start[i - 1] + least).only_enforce_if(lit)
            else:
                m.add(start[j - 1] >= start[i - 1] + least).only_enforce_if(lit)
        m.add_circuit(circuit)
        for budget in rules.budgets:
            m.add(sum(budget.legs[leg] * lit for leg, lit in self.legs.items())
                  + sum(c * v for c, v in zip(budget.tasks, self.visit, strict=True))
                  <= budget.most)
        for a, b in rules.exclusive:
            m.add(self.visit[a] + self.visit[b] <= 1)
        for a, b in rules.together:
            m.add(self.visit[a] == self.visit[b])
        for k in rules.barred:
            m.add(self.visit[k] == 0)
        self.solver = cp_model.CpSolver()
        self.solver.parameters.num_workers = 1

    def _terms(self, name: str, duals: Sequence[float] | None = None
               ) -> list[tuple[float, cp_model.IntVar]]:
        """What each leg and task costs the route in ``name`` (`route_costs`), less the
        task's dual if ``duals`` are given."""
        legs, tasks = route_costs(self.relaxation, self.rules, name, duals)
        return [(legs[leg], lit) for leg, lit in self.legs.items()] + list(
            zip(tasks, self.visit, strict=True))

    def price(self, name: str, duals: Sequence[float], once: float, effort: float,
              seconds: float, back_by: int | None = None) -> Answer:
        """UAV u's `Answer` for tasks' ``duals`` and ``once``, the dual of its one
        route, over its routes back by ``back_by`` CP time units (if given)."""
        terms = [(math.floor(COST_SCALE * value), lit) for value, lit in self._terms(name, duals)]
        self.model.minimize(sum(c * lit for c, lit in terms))
        latest = self.horizon if back_by is None else max(0, min(self.horizon, back_by))
        self.model.proto.variables[self.back.index].domain[1] = latest
        params = self.solver.parameters
        params.max_deterministic_time = effort
        params.max_time_in_seconds = max(0.01, seconds)
        costs = self._terms(name)
        met = _Routes(self, costs, duals, once, effort <= QUICK_EFFORT)
        status = self.solver.solve(self.model, met)
        trivial = sum(min(0, c) for c, _ in terms)  # every task of negative cost, no leg
        exhausted = status != cp_model.OPTIMAL and not met.enough
        if status not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            return Answer(trivial / COST_SCALE, [], False, exhausted)
        bound = min(0.0, max(trivial, self.solver.best_objective_bound) / COST_SCALE)
        return Answer(bound, [Route(self.u, tasks, {name: value}, back, path)
                              for tasks, value, back, path in met.routes[-ROUTES_PER_SOLVE:]],
                      status == cp_model.OPTIMAL, exhausted)

    def least_visiting(self, name: str, duals: Sequence[float], k: int, effort: float,
                       back_by: int | None = None) -> float:
        """A lower bound on the reduced cost (cost less the tasks' ``duals``) of UAV u's
        routes that fly its k-th task (back by ``back_by`` CP units, if given): CP-SAT's
        bound within ``effort`` deterministic time, infinity if there is no such route."""
        model = self.model.clone()
        own = model.get_bool_var_from_proto_index
        model.minimize(sum(math.floor(COST_SCALE * value) * own(lit.index)
                           for value, lit in self._terms(name, duals)))
        latest = self.horizon if back_by is None else max(0, min(self.horizon, back_by))
        model.proto.variables[self.back.index].domain[1] = latest
        model.add(own(self.visit[k].index) == 1)
        solver = cp_model.CpSolver()
        solver.parameters.num_workers = 1
        solver.parameters.max_deterministic_time = effort
        status = solver.solve(model)
        if status == cp_model.INFEASIBLE:
            return math.inf
        return solver.best_objective_bound / COST_SCALE


class Answer(NamedTuple):
    """A pricing solve: a lower bound on the least reduced cost of the UAV's routes
    (their cost less their tasks' duals), the routes of negative reduced cost (less the
    dual of its one route too) the search met (best last, at most `ROUTES_PER_SOLVE`),
    whether the bound is proven to be the least, and whether the search stopped at its
    effort or time rather than at a proof or its columns."""

    bound: float
    routes: list[Route]
    optimal: bool
    exhausted: bool


class _Routes(cp_model.CpSolverSolutionCallback):
    """The routes of negative reduced cost among a pricing search's solutions (a
    floored cost may be negative where the route's own is not: those are left out); a
    ``quick`` search stops at `ROUTES_PER_SOLVE` of them."""

    def __init__(self, pricing: _Pricing, costs: list, duals: Sequence[float],
                 once: float, quick: bool) -> None:
        super().__init__()
        self.pricing, self.costs, self.duals, self.once = pricing, costs, duals, once
        self.quick, self.enough = quick, False
        self.routes: list[tuple[frozenset[int], float, int]] = []

    def on_solution_callback(self) -> None:
        tasks = frozenset(t for t, v in zip(self.pricing.tasks, self.pricing.visit, strict=True)
                          if self.boolean_value(v))
        value = sum(c for c, lit in self.costs if self.boolean_value(lit))
        if _enters(value, value - sum(self.duals[t] for t in tasks) - self.once):
            self.routes.append((tasks, value, self.value(self.pricing.back), self._path()))
            if self.quick and len(self.routes) >= ROUTES_PER_SOLVE:
                self.enough = True
                self.stop_search()  # columns enough: the bound comes when none are left

    def _path(self) -> tuple[int, ...]:
        """The solution's tasks (positions) in the order its circuit flies them."""
        after = {i: j for (i, j), lit in self.pricing.legs.items() if self.boolean_value(lit)}
        path, node = [], after[DEPOT]
        while node != DEPOT:
            path.append(node - 1)
            node = after[node]
        return tuple(path)


class ColumnGeneration:
    """The route relaxation of one mission; its pricing problems are built when first
    needed (within the deadline: at 100 tasks each takes a while), and they and the
    routes found are kept across calls."""

    def __init__(self, relaxation: RoutingLP, routes: Sequence[Route] = (),
                 calm: bool = False) -> None:
        self.relaxation = relaxation
        self.routes = list(routes)
        self.calm = calm
        """Whether ``routes`` come from a converged generation of a wider mission
        (`carried`), so that its duals are calm from the first iteration (`_price`)."""
        mission = relaxation.mission
        self.flyers = [u for u in range(len(mission.instance.uavs)) if mission.nodes[u]]
        self._rules: dict[int, RouteRules] = {}
        self._pricing: dict[int, _Pricing] = {}
        self._labelling: dict[int, Labelling | None] = {}
        self._gave_up: dict[int, float] = {}
        """UAV -> the return cap (CP units, infinite for none) under which its labelling
        last gave up (`_labels`)."""
        self.duals: dict[tuple[str, int | None], Duals] = {}
        """The best iteration of the generations of each objective and return cap."""

    def rules(self, u: int) -> RouteRules:
        """UAV u's route rules."""
        if u not in self._rules:
            self._rules[u] = route_rules(self.relaxation, u)
        return self._rules[u]

    def pricing(self, u: int) -> _Pricing:
        """UAV u's CP-SAT pricing problem."""
        if u not in self._pricing:
            self._pricing[u] = _Pricing(self.relaxation, self.rules(u))
        return self._pricing[u]

    def bound(self, name: str, time_limit: float = math.inf, floor: float = 0.0,
              makespan: float | None = None, enough: float = math.inf) -> float:
        """A lower bound on ``name`` (one of `SUMMED`) over every plan (of makespan at
        most ``makespan`` hours, if given: every route back by then), the best
        Lagrangian bound of the iterations until the master LP's optimum is proven, the
        bound reaches ``enough``, `MAX_ITERATIONS` or ``time_limit`` seconds; at least
        ``floor`` (a known bound).

        Over every plan, once the routing LP has a solution in ``name``, the pricing is
        smoothed (Wentges 1997, "Weighted Dantzig-Wolfe decomposition for linear
        mixed-integer programming", International Transactions in Operational Research
        4(2)) towards a stability centre: first the routing LP's task duals
        (`RoutingLP.duals`), priced alone, then the duals of the best bound so far. The
        duals priced are `SMOOTHING` of the centre's and the rest the master's, that
        share falling by `MISPRICING_STEP` after each iteration whose routes are all in
        the master already. Any duals give a valid bound, and near the centre the first
        masters' duals, mostly their slacks' penalties, do not make the pricing slow.
        Under a makespan cap and in the start tree's pieces, generations that start
        warm from converged routes, smoothing slowed them (`SMOOTHING`), so they price
        the master's duals."""

        deadline = time.monotonic() + time_limit
        mission = self.relaxation.mission
        back_by = None if makespan is None else return_by(mission, makespan)
        inst = mission.instance
        required = [task.uavs_required for task in inst.tasks]
        lp = pywraplp.Solver.CreateSolver("GLOP")
        cover = [lp.Constraint(r, lp.infinity()) for r in required]
        once = {u: lp.Constraint(-lp.infinity(), 1.0) for u in self.flyers}
        limits = self.relaxation.gcs_limits
        hall = [lp.Constraint(-lp.infinity(), most) for _, most in limits]
        objective = lp.Objective()
        objective.SetMinimization()
        for row, penalty in zip(cover, self._penalties(name), strict=True):
            slack = lp.NumVar(0.0, lp.infinity(), "")  # the master is feasible from the start
            row.SetCoefficient(slack, 1.0)
            objective.SetCoefficient(slack, penalty)
        columns: dict[tuple[int, frozenset[int]], pywraplp.Variable] = {}

        def add(route: Route) -> bool:
            """Add the route's column, or lower its cost; whether the master changed."""
            key = (route.u, route.tasks)
            if key in columns:  # the same tasks: keep the cheaper way to fly them
                var = columns[key]
                if objective.GetCoefficient(var) <= route.values[name]:
                    return False
                objective.SetCoefficient(var, route.values[name])
                return True
            var = columns[key] = lp.NumVar(0.0, lp.infinity(), "")
            for t in route.tasks:
                cover[t].SetCoefficient(var, 1.0)
            once[route.u].SetCoefficient(var, 1.0)
            for row, (members, _) in zip(hall, limits, strict=True):
                if route.u in members:
                    row.SetCoefficient(var, 1.0)
            objective.SetCoefficient(var, route.values[name])
            return True

        for route in self.routes:
            if route.tasks and name in route.values and route.u in once and (
                    back_by is None or route.back <= back_by):
                add(route)
        best = floor
        calm = self.calm or back_by is not None  # from the routes of a converged generation
        centre = (Centre(self.relaxation.duals[name], {})
                  if back_by is None and name in self.relaxation.duals else None)
        centre_bound, share = -math.inf, 1.0 if centre is not None else 0.0
        for _ in range(MAX_ITERATIONS):
            if lp.Solve() != pywraplp.Solver.OPTIMAL:
                break
            master = objective.Value()
            at = Centre(tuple(max(0.0, row.dual_value()) for row in cover),
                        {limit: min(0.0, row.dual_value())
                         for limit, row in zip(limits, hall, strict=True)})
            if share > 0.0:
                at = centre.towards(at, 1.0 - share)
            charge = {u: -sum(d for (members, _), d in at.rows.items() if u in members)
                      for u in self.flyers}
            bound, found, least = self._price(
                name, list(at.tasks), {u: (1 - share) * row.dual_value() - charge[u]
                                       for u, row in once.items()},
                deadline, back_by, charge, calm or share == 1.0)
            bound += sum(d * most for (_, most), d in at.rows.items())
            derated = bound * (1 - BOUND_DERATE)
            known = self.duals.get((name, back_by))
            if math.isfinite(derated) and (known is None or derated > known.bound):
                self.duals[name, back_by] = Duals(name, back_by, at.tasks, charge, least,
                                                  derated)
            best = max(best, derated)
            calm = calm or (bound > 0 and share < 1.0)
            if bound > centre_bound:
                centre, centre_bound = at, bound
            self.routes += found
            changed = [add(route) for route in found]  # all added, not just the first
            if centre_bound >= master - 1e-7 * abs(master) or best >= enough:
                break
            if share == 1.0:
                share = SMOOTHING  # the centre priced: smoothed from here on
            elif not any(changed):  # a mispricing, or the master's optimum as far as priced
                if share == 0.0:
                    break
                share = max(0.0, share - MISPRICING_STEP)
        return best

    def cover(self, name: str, makespan: float | None = None,
              cuts: Sequence[Mapping[tuple[int, int], bool]] = (),
              time_limit: float = COVER_SECONDS) -> dict[int, frozenset[int]] | None:
        """The cheapest choice in ``name`` among the routes found so far (back by
        ``makespan`` hours, if given) that flies each task by exactly its
        ``uavs_required`` UAVs, one route a UAV at most, and meets none of ``cuts`` in
        full (each a set of (task, UAV) pairs, flown or not): UAV -> its tasks, or None
        if CP-SAT finds none within ``time_limit`` seconds."""
        mission = self.relaxation.mission
        back_by = None if makespan is None else return_by(mission, makespan)
        cheapest: dict[tuple[int, frozenset[int]], float] = {}
        for r in self.routes:
            if r.tasks and name in r.values and (back_by is None or r.back <= back_by):
                key = (r.u, r.tasks)
                cheapest[key] = min(cheapest.get(key, math.inf), r.values[name])
        model = cp_model.CpModel()
        pick = {key: model.new_bool_var("") for key in cheapest}

        def flies(t: int, u: int) -> cp_model.LinearExprT:
            return sum(v for (w, tasks), v in pick.items() if w == u and t in tasks)

        for t, task in enumerate(mission.instance.tasks):
            model.add(sum(v for (_, tasks), v in pick.items() if t in tasks)
                      == task.uavs_required)
        for u in self.flyers:
            model.add(sum(v for (w, _), v in pick.items() if w == u) <= 1)
        for members, most in self.relaxation.gcs_limits:
            model.add(sum(v for (w, _), v in pick.items() if w in members) <= most)
        for cut in cuts:
            model.add(sum(flies(t, u) if on else 1 - flies(t, u)
                          for (t, u), on in cut.items()) <= len(cut) - 1)
        model.minimize(sum(math.floor(COST_SCALE * cheapest[key]) * v
                           for key, v in pick.items()))
        solver = cp_model.CpSolver()
        solver.parameters.max_time_in_seconds = max(0.01, time_limit)
        solver.parameters.num_workers = PRICING_THREADS
        if solver.solve(model) not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            return None
        return {u: tasks for (u, tasks), v in pick.items() if solver.boolean_value(v)}

    def _penalties(self, name: str) -> list[float]:
        """Each task's slack cost in the master: twice its dearest sortie alone (any
        positive price keeps the bound valid; a realistic one keeps the first duals, and
        so the first pricing solves, near the final ones)."""
        relax = self.relaxation
        mission = relax.mission
        dearest = [0.0] * len(mission.instance.tasks)
        for (u, i, j), values in relax.cheapest.items():
            if i == DEPOT and j != DEPOT and (u, j, DEPOT) in relax.cheapest:
                t = mission.nodes[u][j - 1]
                alone = (values[name] + relax.task_cost[t, u][name]
                         + relax.cheapest[u, j, DEPOT][name])
                dearest[t] = max(dearest[t], alone)
        return [1.0 + 2.0 * value for value in dearest]

    def _price(self, name: str, duals: list[float], once: dict[int, float],
               deadline: float, back_by: int | None, charge: Mapping[int, float],
               calm: bool) -> tuple[float, list[Route], dict[int, float]]:
        """The Lagrangian bound of ``duals`` (the tasks'), less the GCS rows' term, the
        routes of negative reduced cost and each UAV's bound on its least reduced cost
        (``once``: the dual of each UAV's one route
        less ``charge``, what the GCS rows charge a route of it; every route back by
        ``back_by``). A UAV is priced by its labelling, which is exact over a wider set of
        routes and does not tire as CP-SAT's search does, where `_labels` says so, and
        otherwise by CP-SAT, quick solves first and full ones if these found no column;
        by CP-SAT too where its labelling leaves it unsettled (a negative least, but no
        route that keeps every rule) if no column came from any labelling. Duals
        that are not ``calm`` are priced by CP-SAT alone: those of a generation over
        every plan until the first positive Lagrangian bound, mostly the master's
        penalties, under which labellings run for seconds and outgrow `MAX_LABELS` (five
        of t25_s1's ten UAVs gave up in the first iteration, 17 s in all, and one took
        20 s in the second; docs/benchmarks.md). A generation under a return cap starts
        from the routes of the one over every plan, and its duals are calm."""
        required = self.relaxation.mission.instance.tasks
        base = sum(d * task.uavs_required for d, task in zip(duals, required, strict=True))
        least: dict[int, float] = {}  # a bound for every UAV, or no bound at all
        found: list[Route] = []
        unsettled = []
        back = math.inf if back_by is None else back_by
        for u in [u for u in self.flyers if calm and self._labels(u, back)]:
            priced = self._label(u, name, duals, once[u], deadline, back_by)
            if priced is None:
                self._gave_up[u] = back
                continue
            least[u], routes = priced
            found += routes
            if not routes and least[u] < once[u] - 1e-9:
                unsettled.append(u)
        todo = [u for u in self.flyers if u not in least] + ([] if found else unsettled)
        proven: set[int] = set()

        def solve(u: int, effort: float) -> Answer | None:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            return self.pricing(u).price(name, duals, once[u], effort, left, back_by)

        with ThreadPoolExecutor(PRICING_THREADS) as pool:
            for effort in (QUICK_EFFORT, FULL_EFFORT):
                todo = [u for u in todo if u not in proven]
                answers = list(pool.map(solve, todo, [effort] * len(todo)))
                if any(answer is None for answer in answers):
                    return -math.inf, [], {}  # the deadline came before some UAV's bound
                for u, answer in zip(todo, answers, strict=True):
                    least[u] = max(least.get(u, -math.inf), answer.bound)
                    if answer.optimal:
                        proven.add(u)
                    if answer.exhausted and effort == QUICK_EFFORT:
                        self._gave_up.pop(u, None)
                    found += answer.routes
                if found:
                    break
        return base + sum(min(0.0, b + charge[u]) for u, b in least.items()), found, least

    def _labels(self, u: int, back: float) -> bool:
        """Whether UAV u is priced by its labelling under return cap ``back`` (CP units,
        infinite for none): it has one, which has not given up under that cap or a looser
        one since a quick CP-SAT solve of u last ran out of effort."""
        if u in self._gave_up:
            return back < self._gave_up[u]
        return self._labelling_of(u) is not None

    def _labelling_of(self, u: int) -> Labelling | None:
        """UAV u's labelling, None if it has too many tasks for one."""
        if u not in self._labelling:
            rules = self.rules(u)
            self._labelling[u] = Labelling(rules) if len(rules.tasks) <= MAX_TASKS else None
        return self._labelling[u]

    def _label(self, u: int, name: str, duals: Sequence[float], once: float,
               deadline: float, back_by: int | None) -> tuple[float, list[Route]] | None:
        """UAV u's labelling: a bound on its least reduced cost and its best routes of
        negative reduced cost (less ``once``; `ROUTES_PER_SOLVE` at most), or None if it
        gave up (or u has too many tasks for one)."""
        labelling = self._labelling_of(u)
        if labelling is None:
            return None
        rules = labelling.rules
        priced = labelling.price(*route_costs(self.relaxation, rules, name, duals), back_by,
                                 deadline)
        if priced is None:
            return None
        routes = []
        for path, reduced, back in priced.routes:
            flown = frozenset(rules.tasks[k] for k in path)
            value = reduced + sum(duals[t] for t in flown)
            if _enters(value, reduced - once):
                routes.append(Route(u, flown, {name: value}, back, tuple(path)))
        return priced.least, routes[:ROUTES_PER_SOLVE]


class Relaxations:
    """The routing and route relaxations of one mission, the route relaxation started
    from the routes of ``plans``; what they found is kept across calls."""

    def __init__(self, mission: MissionModel, plans: Iterable[Plan] = ()) -> None:
        self.flows = RoutingLP(mission)
        self.columns = ColumnGeneration(self.flows, plan_routes(mission, plans))
        self.least: dict[str, float] = {}
        """The bound `bounds` reached on each summed objective over every plan."""

    def bounds(self, objectives: Sequence[str], time_limit: float = math.inf
               ) -> dict[str, float]:
        """For each summed objective among ``objectives``: the routing relaxation's
        bound, raised by the route relaxation's; within ``time_limit`` seconds in all,
        shared evenly by the objectives."""
        names = [n for n in objectives if n in SUMMED]
        if not names or not self.flows.mission.x:
            return {}
        deadline = time.monotonic() + time_limit
        for k, name in enumerate(names):
            share = max(0.0, deadline - time.monotonic()) / (len(names) - k)
            began = time.monotonic()
            low = self.flows.bound(name, share)
            self.least[name] = self.columns.bound(name, share - (time.monotonic() - began),
                                                  floor=low)
        return {name: self.least[name] for name in names}

    def bound_by_makespan(self, name: str, makespan: float,
                          time_limit: float = math.inf) -> float:
        """The route relaxation's bound on summed objective ``name`` over the plans of
        makespan at most ``makespan`` hours, at least `bounds`' over every plan."""
        if not self.flows.mission.x:
            return 0.0
        return self.columns.bound(name, time_limit, floor=self.least.get(name, 0.0),
                                  makespan=makespan)


def relaxation_bounds(mission: MissionModel, objectives: Sequence[str],
                      time_limit: float = math.inf, plans: Iterable[Plan] = ()) -> dict[str, float]:
    """`Relaxations.bounds` of a mission, started from the routes of ``plans``."""
    return Relaxations(mission, plans).bounds(objectives, time_limit)
