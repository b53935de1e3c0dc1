"""Solving the CP-SAT model: `optimize` (one or lexicographic objectives, bounds, hints)
and the decoding of a CP solution into an evaluated `Plan`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, replace
from enum import Enum
from typing import Protocol

from ortools.sat.python import cp_model

from mpp.cp.floors import SUMMED
from mpp.cp.model import DEPOT, MissionModel, weighted
from mpp.cp.symmetry import canonical
from mpp.errors import MppError
from mpp.evaluate import Evaluation, evaluate
from mpp.model import OBJECTIVES, Assignment, FrozenMap, Instance, Plan, TaskPlan, UavPlan
from mpp.schedule import best_times, retime


class Restriction(Protocol):
    """Constraints one solve adds to its clone of the model: the plans it keeps
    (`mpp.cp.fixing.Fixing`, `mpp.cp.neighbourhoods.Neighbourhood`)."""

    def apply(self, mission: MissionModel, model: cp_model.CpModel) -> None: ...


class Status(Enum):
    """The outcome of a solve."""

    OPTIMAL = "optimal"
    """The plan is optimal (within the model's resolution) and the bound equals it."""
    FEASIBLE = "feasible"
    """A plan was found but not proven optimal within the time limit."""
    INFEASIBLE = "infeasible"
    """Proven: no plan satisfies the rules and the bounds."""
    UNKNOWN = "unknown"
    """The time limit came before any plan or proof."""


@dataclass(frozen=True)
class Result:
    """A solve's outcome: the evaluated plan, and for the (first) objective its value and
    the proven lower bound, both in the objective's own unit (the bound is CP-SAT's less
    the model's rounding resolution; once proven, the value less the gap limit, the
    lexicographic slack and the resolution)."""

    status: Status
    objective: tuple[str, ...]
    plan: Plan | None
    evaluation: Evaluation | None
    value: float | None
    bound: float | None
    cp_values: Mapping[str, int] | None
    seconds: float
    proven_stages: int = 0
    """How many lexicographic stages, from the first, were proven optimal."""

    @property
    def objectives(self) -> Mapping[str, float] | None:
        return self.evaluation.objectives if self.evaluation else None


POLISH_SOLVES = 20
"""Other sets of legs `Solver.polish` tries at most within the resolution of an optimum."""

POLISH_EFFORT = 0.25
"""CP-SAT's deterministic time (about seconds) `Solver.polish` spends at most: a
deterministic cap, so that its answer does not depend on the machine's load (a band
solve takes 0.003 on a 3-task mission, 0.04 on 4d, 0.3-0.4 on a 12-task one)."""

MIN_STAGE_SECONDS = 1.0
"""The least time a capped later stage gets (see `Solver.solve`)."""

HINT_SHARE = 0.2
"""At most this share of a solve's time limit goes to completing its hint."""


def gap_limit(mission: MissionModel, objective: str) -> int:
    """How far above its optimum (CP units) a proven stage of ``objective`` may stop:
    the model's resolution, within which CP values are only as close to their plans'
    true values (docs/exact.md)."""
    return mission.resolution_units(objective)


def default_workers() -> int:
    """CP-SAT's portfolio of 8 workers: faster than one per core even on 2 cores
    (docs/benchmarks.md)."""
    return 8


def configure(solver: cp_model.CpSolver, workers: int | None,
              time_limit: float | None = None) -> None:
    """The parameters every mpp solve uses: LP-heavy linearisation (level 2 proves the
    flight-time-based objectives several times faster), light probing (level 1: at 25
    tasks the default level's probing held the first LP bound back by tens of seconds;
    docs/benchmarks.md), no symmetry detection (OR-Tools 9.15's aborts the process in
    presolve on some 2-UAV missions, "VarToConstraints(var).empty()"; the model breaks
    its UAVs' symmetries itself, `mpp.cp.symmetry`), the worker count and time limit."""
    solver.parameters.num_workers = workers or default_workers()
    solver.parameters.linearization_level = 2
    solver.parameters.cp_model_probing_level = 1
    solver.parameters.symmetry_level = 0
    if time_limit is not None:
        solver.parameters.max_time_in_seconds = max(0.01, time_limit)


OnSolution = Callable[[float, float], None]
"""``on_solution(seconds, value)``: called at each improving CP-SAT solution of the first
objective, with the seconds since the solve began and the solution's value in the
objective's unit (the CP value, at most the model's resolution above `evaluate`'s)."""


class _Reporter(cp_model.CpSolverSolutionCallback):
    """Passes each CP-SAT solution's objective value on to an `OnSolution` hook."""

    def __init__(self, expression: cp_model.LinearExprT, unit: float, began: float,
                 on_solution: OnSolution) -> None:
        super().__init__()
        self._expression, self._unit, self._began = expression, unit, began
        self._on_solution = on_solution

    def on_solution_callback(self) -> None:
        self._on_solution(time.perf_counter() - self._began,
                          self.value(self._expression) * self._unit)


class _Solution:
    """A CP-SAT solution kept after its solver moved on to the next stage: the values
    `Solver._decode` reads, by variable index."""

    def __init__(self, solver: cp_model.CpSolver) -> None:
        self._values = list(solver.response_proto.solution)

    def value(self, var: cp_model.IntVar) -> int:
        return self._values[var.index]

    def boolean_value(self, literal: cp_model.IntVar) -> bool:
        return bool(self._values[literal.index])


class Solver:
    """Solves one `MissionModel` repeatedly, each time on a clone with extra bounds."""

    def __init__(self, instance: Instance, mission: MissionModel | None = None) -> None:
        self.instance = instance
        self.mission = mission or MissionModel(instance)
        self.overrun = 0.0
        """The most seconds a `solve` has run past its time limit: cloning the model,
        its restriction and CP-SAT's presolve are not cut by the limit."""

    def solve(self, objective: Sequence[str], bounds: Mapping[str, int] | None = None, *,
              time_limit: float | None = None, workers: int | None = None,
              hint: Plan | None = None, assumptions: Sequence[cp_model.IntVar] = (),
              tie: float = 0.0, complete_hint: bool = False,
              stage_effort: float | None = None,
              on_solution: OnSolution | None = None,
              restriction: Restriction | None = None) -> Result:
        """Minimise ``objective`` lexicographically under CP-unit ``bounds``; the later
        stages keep the first objective within ``tie`` (relative) of its optimum, so that
        rounding noise in it cannot cost the next one (repeat the first objective at the
        end to take its best value among those: that repeat is solved with the stage
        before it, as its tie-break, one CP-SAT call for the two). With
        ``stage_effort``, each later stage may spend at most that multiple of the first
        stage's seconds (at least `MIN_STAGE_SECONDS`; CP-SAT's deterministic limit is not
        held to in its presolve and LP workers, so the cap is on the clock); a stage cut
        short ends the solve with its plan (``proven_stages`` counts the stages proven, a
        folded repeat among them). ``on_solution`` hears of each solution of the first
        stage. With a ``restriction``, only the plans it keeps are searched."""
        began = time.perf_counter()
        objective = tuple(objective)
        for name in objective + tuple(bounds or ()):
            if name not in OBJECTIVES:
                raise MppError(f"unknown objective {name!r} (known: {', '.join(OBJECTIVES)})")
        mm = self.mission
        model = self._restricted(bounds, restriction)
        if hint is not None:
            decisions = self._add_hint(model, hint)
            if complete_hint:
                budget = HINT_SHARE * time_limit if time_limit is not None else None
                self._complete_hint(model, decisions, workers, budget)
        if assumptions:
            model.add_assumptions(assumptions)
        solver = cp_model.CpSolver()
        configure(solver, workers)
        status, bound_units, values, proven = cp_model.UNKNOWN, None, None, 0
        kept: tuple[_Solution, int] | None = None  # the last stage's solution, decoded once
        stage_cap = math.inf
        first, slack, k = objective[0], 0, 0
        while k < len(objective):
            name = objective[k]
            expression = mm.objective[name]
            folded = 0 < k == len(objective) - 2 and objective[-1] == first
            if folded:  # f1 lies in [v1, v1 + slack]: (slack + 1) f_k + f1 orders (f_k, f1)
                expression = (slack + 1) * expression + mm.objective[first]
            limit = stage_cap
            if time_limit is not None:
                limit = min(limit, time_limit - (time.perf_counter() - began))
            if limit < math.inf:
                solver.parameters.max_time_in_seconds = max(0.01, limit)
            # proven to the CP values' own resolution (they are only that close to the
            # plans' true values); closing the gap below it was most of the proof on 4d's
            # sub-solves (docs/exact.md). A folded stage within f1's resolution r: then f1
            # is within r of its best and f_k within (r + slack) / (slack + 1) units of its
            # optimum (one unit with the enumeration's tie, whose slack exceeds r)
            solver.parameters.absolute_gap_limit = gap_limit(mm, first if folded else name)
            model.minimize(expression)
            reporter = None if on_solution is None or k > 0 else _Reporter(
                expression, mm.unit[name], began, on_solution)
            status = solver.solve(model, reporter)
            if k == 0 and status != cp_model.INFEASIBLE:
                bound_units = solver.best_objective_bound  # valid with or without a plan
            if k == 0 and stage_effort is not None:
                stage_cap = max(MIN_STAGE_SECONDS, stage_effort * solver.wall_time)
            if status not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
                break
            values = self._cp_values(solver)
            k += 2 if folded else 1
            kept = _Solution(solver), k
            if status != cp_model.OPTIMAL:
                break
            proven = k
            if k == 1:
                slack = int(tie * abs(values[first]))
            model.add(expression <= int(solver.value(expression)) + (slack if k == 1 else 0))
            _hint_solution(model, solver)  # every variable: the next stage's first solution
        solution = None if kept is None else self._decode(kept[0], objective[: kept[1]],
                                                          tuple(bounds or ()))
        # proven, f1's bound follows from the plan: CP-SAT's stopped anywhere within the
        # gap, with the threads' timing, and would change the front file from run to run
        margin = slack + gap_limit(mm, first) if proven else None
        seconds = self._timed(began, time_limit)
        return replace(self._result(objective, status, values, bound_units, solution,
                                    seconds, margin), proven_stages=proven)

    def has_plan(self, bounds: Mapping[str, int] | None = None, *,
                 restriction: Restriction | None = None, time_limit: float | None = None,
                 workers: int | None = None) -> bool | None:
        """Whether some plan keeps CP-unit ``bounds`` and ``restriction``; None if CP-SAT
        does not decide it within ``time_limit``. Nothing is minimised: CP-SAT proved
        t18_s1's fixing levels empty 1.1-2.6 times as fast as by minimising over them
        (`docs/benchmarks.md`)."""
        began = time.perf_counter()
        solver = cp_model.CpSolver()
        configure(solver, workers, time_limit)
        status = solver.solve(self._restricted(bounds, restriction))
        self._timed(began, time_limit)
        if status == cp_model.INFEASIBLE:
            return False
        return True if status in (cp_model.OPTIMAL, cp_model.FEASIBLE) else None

    def _restricted(self, bounds: Mapping[str, int] | None,
                    restriction: Restriction | None) -> cp_model.CpModel:
        """A clone of the mission's model under CP-unit ``bounds`` and ``restriction``."""
        mm = self.mission
        model = mm.model.clone()
        for name, limit in (bounds or {}).items():
            model.add(mm.objective[name] <= limit)
        if restriction is not None:
            restriction.apply(mm, model)
        return model

    def _timed(self, began: float, time_limit: float | None) -> float:
        """Seconds since ``began`` (`time.perf_counter`), kept in `overrun` past
        ``time_limit``."""
        seconds = time.perf_counter() - began
        if time_limit is not None:
            self.overrun = max(self.overrun, seconds - time_limit)
        return seconds

    def _result(self, objective, status, values, bound_units, plan, seconds,
                margin: int | None = None) -> Result:
        """The evaluated result. f1's bound is CP-SAT's, or with a ``margin`` (CP units;
        the first stage proven within its gap limit, later ones holding f1 within the
        slack) f1's value less the margin: the first stage's value was at least f1's less
        the slack, and the optimum at least that less the gap limit."""
        mm = self.mission
        first = objective[0]
        if values is None:
            if status == cp_model.INFEASIBLE:
                return Result(Status.INFEASIBLE, objective, None, None, None, None, None,
                              seconds)
            bound = None if bound_units is None else \
                bound_units * mm.unit[first] - mm.resolution(first)
            return Result(Status.UNKNOWN, objective, None, None, None, bound, None, seconds)
        verdict = evaluate(self.instance, plan)
        if not verdict.feasible:
            raise AssertionError(
                "CP-SAT plan failed evaluate: " + "; ".join(map(str, verdict.violations)))
        st = Status.OPTIMAL if status == cp_model.OPTIMAL else Status.FEASIBLE
        bound = None  # CP values overestimate by at most the resolution
        if margin is not None:
            bound = verdict.objectives[first] - margin * mm.unit[first] - mm.resolution(first)
        elif bound_units is not None:
            bound = min(verdict.objectives[first],
                        bound_units * mm.unit[first] - mm.resolution(first))
        return Result(st, objective, plan, verdict, verdict.objectives[first], bound,
                      FrozenMap(values), seconds)

    def polish(self, result: Result, bounds: Mapping[str, int] | None = None, *,
               time_limit: float | None = None) -> Result:
        """The plan best in true value among those whose CP value is within the model's
        resolution of ``result``'s (a proven optimum of one objective under CP-unit
        ``bounds``): CP values round each leg, so the CP optimum may be another plan
        than the true one, by at most the resolution (docs/exact.md). Each other set of
        legs in that band is found by CP-SAT (a no-good for each one seen), decoded and
        evaluated, `POLISH_SOLVES` at most, within `POLISH_EFFORT` and ``time_limit``
        seconds, with one CP-SAT worker (deterministic; the band's problems are small
        feasibility ones); ``result`` if none is better."""
        (name,), mm = result.objective, self.mission
        if result.status != Status.OPTIMAL or mm.resolution_units(name) == 0:
            return result
        began, effort = time.perf_counter(), POLISH_EFFORT
        model = mm.model.clone()
        for n, limit in (bounds or {}).items():
            model.add(mm.objective[n] <= limit)
        model.add(mm.objective[name] <= result.cp_values[name] + mm.resolution_units(name))
        solver = cp_model.CpSolver()
        configure(solver, 1)
        best, plan = result, result.plan
        for _ in range(POLISH_SOLVES):
            left = math.inf if time_limit is None else time_limit - (time.perf_counter() - began)
            if effort <= 0 or left <= 0:
                break
            on = set(self.legs(plan))
            model.add(weighted([(-1 if (a.u, a.i, a.j, a.profile) in on else 1, a.literal)
                                for a in mm.arcs]) >= 1 - len(on))  # not these legs again
            if left < math.inf:
                solver.parameters.max_time_in_seconds = left
            solver.parameters.max_deterministic_time = effort
            status = solver.solve(model)
            effort -= solver.deterministic_time
            if status not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
                break
            plan = self._decode(solver, (name,), tuple(bounds or ()))
            verdict = evaluate(self.instance, plan)
            if verdict.feasible and verdict.objectives[name] < best.value:
                best = replace(best, plan=plan, evaluation=verdict,
                               value=verdict.objectives[name],
                               cp_values=FrozenMap(self._cp_values(solver)))
        return replace(best, seconds=result.seconds + time.perf_counter() - began)

    def _cp_values(self, solver: cp_model.CpSolver) -> dict[str, int]:
        """Every objective's CP value in ``solver``'s last solution."""
        return {n: int(solver.value(e)) for n, e in self.mission.objective.items()}

    def pairs(self, plan: Plan) -> frozenset[tuple[int, int]]:
        """The (task, UAV) pairs ``plan`` flies, as the model's ``x`` keys."""
        inst = self.instance
        return frozenset((inst.task_index[tid], inst.uav_index[uid])
                         for tid, task in plan.tasks.items() for uid in task.uavs)

    def legs(self, plan: Plan) -> Iterator[tuple[int, int, int, str]]:
        """The legs ``plan`` flies as the model's arcs: (UAV, from node, to node,
        profile); a UAV with a task the model does not give it flies none."""
        mm, inst = self.mission, self.instance
        for u, uav in enumerate(inst.uavs):
            up = plan.uavs.get(uav.id)
            if up is None or not up.sequence:
                continue
            node_of = {t: k + 1 for k, t in enumerate(mm.nodes[u])}
            nodes = [node_of.get(inst.task_index[tid]) for tid in up.sequence]
            if None in nodes:
                continue
            profiles = [plan.tasks[tid].uavs[uav.id].profile for tid in up.sequence]
            for i, j, p in zip([DEPOT, *nodes], [*nodes, DEPOT],
                               [*profiles, up.return_profile], strict=True):
                yield u, i, j, p  # type: ignore[misc]

    # ------------------------------------------------------------------ decode
    def _decode(self, solver: cp_model.CpSolver | _Solution, objectives: Sequence[str] = (),
                bounded: Sequence[str] = ()) -> Plan:
        """The plan of a CP solution, re-timed exactly within its CP return and flight
        times: the times best for ``objectives`` (an LP), else the earliest ones."""
        mm, inst = self.mission, self.instance
        q = mm.time_unit_h
        succ: dict[tuple[int, int], tuple[int, str]] = {}
        for arc in mm.arcs:
            if solver.boolean_value(arc.literal):
                succ[arc.u, arc.i] = (arc.j, arc.profile)
        assigned: dict[int, dict[str, Assignment]] = {t: {} for t in range(len(inst.tasks))}
        uav_plans: dict[str, UavPlan] = {}
        return_by: dict[str, float] = {}
        max_flight: dict[str, float] = {}
        for u, uav in enumerate(inst.uavs):
            if not solver.boolean_value(mm.fly[u]):
                continue
            gcs = next(inst.gcss[g].id for g in mm.uav_gcss[u]
                       if solver.boolean_value(mm.gcs[u, g]))
            sequence, node = [], DEPOT
            while True:
                node, profile = succ[u, node]
                if node == DEPOT:
                    break
                t = mm.nodes[u][node - 1]
                sensor = next(s for s in inst.capable_sensors(inst.tasks[t], uav)
                              if solver.boolean_value(mm.sensor[t, u, s]))
                assigned[t][uav.id] = Assignment(sensor, profile)
                sequence.append(inst.tasks[t].id)
            uav_plans[uav.id] = UavPlan(gcs, tuple(sequence), profile)
            return_by[uav.id] = solver.value(mm.return_time[u]) * q
            max_flight[uav.id] = solver.value(mm.flight_time[u]) * q
        grid = {}
        for t, task in enumerate(inst.tasks):
            start = task.window[0] if task.fixed else solver.value(mm.start[t]) * q
            grid[task.id] = TaskPlan(start, FrozenMap(assigned[t]))
        plan = Plan(FrozenMap(grid), FrozenMap(uav_plans))
        for slack in (0.0, 2 * q, 10 * q):
            exact = retime(inst, plan,
                           return_by={k: v + slack for k, v in return_by.items()},
                           max_flight_h={k: v + slack for k, v in max_flight.items()})
            if exact is None:
                continue
            if objectives:
                # the earliest times are feasible; keep what they give every objective the
                # solve constrains (later stages, bounds) and time the plan best for the rest
                held = (set(objectives[1:]) | set(bounded)) - {objectives[0]}
                reached = evaluate(inst, exact).objectives
                best = best_times(inst, exact, objectives,
                                  limits={n: reached[n] for n in held if n != "uavs"})
                if best is not None and evaluate(inst, best).feasible:
                    return best
            return exact
        return plan

    @staticmethod
    def _complete_hint(model: cp_model.CpModel, decisions: list[tuple[cp_model.IntVar, bool]],
                       workers: int | None, time_limit: float | None) -> None:
        """Turn the hint on ``model``'s ``decisions`` (Booleans) into a hint on every
        variable: solve a copy with the decisions fixed (only the timing is left to find)
        and hint its solution. CP-SAT repairs a partial hint by search, which at 25 tasks
        and more often finds nothing; a complete feasible hint is a first solution at once.
        The hint stays partial if the copy has no solution within ``time_limit``."""
        fixed = model.clone()
        # one constraint fixes them all: its left side reaches its most only when every
        # decision has its hinted value (one constraint a decision took seconds to build)
        fixed.add(weighted([(1 if value else -1, lit) for lit, value in decisions])
                  == sum(value for _, value in decisions))
        solver = cp_model.CpSolver()
        configure(solver, workers, time_limit)
        if solver.solve(fixed) not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            return
        _hint_solution(model, solver)

    def _add_hint(self, model: cp_model.CpModel, plan: Plan
                  ) -> list[tuple[cp_model.IntVar, bool]]:
        """Hint the decisions of ``plan`` (assignments, legs, profiles, GCSs) and its
        start times, its interchangeable UAVs in the model's order; returns the hinted
        decisions."""
        mm, inst = self.mission, self.instance
        if mm.symmetry_breaking:
            plan = canonical(inst, plan)
        decisions: list[tuple[cp_model.IntVar, bool]] = []
        for u, uav in enumerate(inst.uavs):
            up = plan.uavs.get(uav.id)
            flying = up is not None and bool(up.sequence)
            decisions.append((mm.fly[u], flying))
            decisions += [(mm.gcs[u, g], flying and inst.gcss[g].id == up.gcs)
                          for g in mm.uav_gcss[u]]
        on = set(self.legs(plan))
        performs = self.pairs(plan)
        decisions += [(v, key in performs) for key, v in mm.x.items()]
        decisions += [(arc.literal, (arc.u, arc.i, arc.j, arc.profile) in on)
                      for arc in mm.arcs]
        starts = [(mm.start[t], math.ceil(plan.tasks[task.id].start_h / mm.time_unit_h - 1e-9))
                  for t, task in enumerate(inst.tasks)
                  if not task.fixed and task.id in plan.tasks]
        hint = model.proto.solution_hint  # in bulk: one add_hint a variable took seconds
        hint.vars.extend([v.index for v, _ in decisions] + [v.index for v, _ in starts])
        hint.values.extend([int(value) for _, value in decisions] + [k for _, k in starts])
        return decisions


def _hint_solution(model: cp_model.CpModel, solver: cp_model.CpSolver) -> None:
    """Hint ``solver``'s last solution of ``model`` (or of a copy), every variable."""
    model.clear_hints()
    values = solver.response_proto.solution
    model.proto.solution_hint.vars.extend(range(len(values)))
    model.proto.solution_hint.values.extend(values)


OPTIMIZE_CP_SHARE = 0.4
"""Share of a bounded `optimize` of one summed objective for CP-SAT alone; if it does
not prove the optimum, the rest goes to the route relaxation and the fixing levels
(`_prove_by_fixing`)."""

FIXING_FROM_SECONDS = 120.0
"""The least time limit for which `optimize` keeps time for the fixing levels: with 20 s
the route relaxation and the levels prove nothing at 12-25 tasks, and CP-SAT's 8 s
found no plan at all on two 25-task missions (`docs/benchmarks.md`)."""

RELAXATION_SHARE = 0.4
"""Share of `_prove_by_fixing`'s time for the route relaxation (the levels get the rest)."""


def _prove_by_fixing(solver: Solver, result: Result, hint: Plan, seconds: float,
                     workers: int | None) -> Result:
    """``result`` (of one summed objective, not proven) proven optimal or improved,
    within ``seconds``, by the plan that flies the route relaxation's best integer
    choice of routes (`mpp.cp.covers.route_plan`, at most `PLAN_SECONDS`; at 25 tasks
    t25_s3's is 5281.8 NM, where CP-SAT alone gave 5920.2 in 120 s), then by CP-SAT over the
    plans at most rising levels above the relaxation's bound, fixed and cut by its duals
    (`mpp.cp.fixing.levels`), up to the best plan's value (``result``'s, the routes', or
    the ``hint``'s if neither has one and the hint is feasible); its bound is the best
    that CP-SAT, the relaxations or a level proves."""
    from mpp.cp.columns import Relaxations
    from mpp.cp.covers import PLAN_SECONDS, route_plan
    from mpp.cp.fixing import levels

    began = time.perf_counter()
    deadline = time.monotonic() + seconds
    name = result.objective[0]
    plan = result.plan or hint
    verdict = evaluate(solver.instance, plan)
    if not verdict.feasible:
        return result
    relaxations = Relaxations(solver.mission, [plan])
    relaxed = relaxations.bounds((name,), RELAXATION_SHARE * seconds).get(name, -math.inf)
    # the relaxations' bound holds for every plan, whether or not a level is reached
    best, bound = result, max(relaxed, -math.inf if result.bound is None else result.bound)
    flown = route_plan(solver, relaxations.columns, (name,), {},
                       min(deadline, time.monotonic() + PLAN_SECONDS), workers)
    if flown is not None and flown.value < verdict.objectives[name]:
        # optimal only among the plans that fly its routes' tasks: not proven here
        best = replace(flown, status=Status.FEASIBLE, bound=None, proven_stages=0)
        plan, verdict = flown.plan, flown.evaluation
    duals = relaxations.columns.duals.get((name, None))
    for level in () if duals is None else levels(
            solver, relaxations.columns, duals, verdict.objectives[name], plan, deadline,
            workers):
        bound = max(bound, level.bound)
        found = level.result
        if found.status == Status.OPTIMAL:
            best = found
            break
        if found.plan is not None and (best.value is None or found.value < best.value):
            best = found
    if best.value is not None:
        bound = min(best.value, bound)
    if best.bound is not None:
        bound = max(bound, best.bound)
    return replace(best, bound=bound if math.isfinite(bound) else None,
                   seconds=result.seconds + time.perf_counter() - began)


def optimize(instance: Instance, objective: str | Sequence[str], bounds: Mapping[str, float]
             | None = None, *, time_limit: float | None = None, workers: int | None = None,
             hint: Plan | None = None, on_solution: OnSolution | None = None) -> Result:
    """The best plan for ``objective`` (a name or a lexicographic list of names), with
    every objective in ``bounds`` at most its value; the plan is checked by `evaluate`.
    A proven optimum of one objective is polished (`Solver.polish`): the best true value
    among the plans within the model's resolution of it. With a ``time_limit`` of at
    least `FIXING_FROM_SECONDS` and no ``bounds``, a summed objective that CP-SAT has
    not proven within `OPTIMIZE_CP_SHARE` of it goes on to the route relaxation's fixing
    levels
    (`_prove_by_fixing`): at 18 tasks they prove optima that CP-SAT alone does not.
    Without a ``hint``, the regret-insertion plan for the first objective is the hint.
    ``time_limit`` covers building the hint and the model too. ``on_solution(seconds,
    value)`` is called at each CP-SAT solution of the first objective (seconds since the
    model was built). The levels need `FIXING_FROM_SECONDS` left once the hint and the
    model are built (a limit of exactly 120 s does not reach them at 25 tasks)."""
    from mpp.cp.explain import explain_infeasibility
    from mpp.heuristic import construct

    began = time.perf_counter()
    names = [objective] if isinstance(objective, str) else list(objective)
    for name in [*names, *(bounds or {})]:
        if name not in OBJECTIVES:
            raise MppError(f"unknown objective {name!r} (known: {', '.join(OBJECTIVES)})")
    if hint is None:
        hint = construct(instance, names[0])
    solver = Solver(instance)
    units = {n: solver.mission.to_units(n, v) for n, v in (bounds or {}).items()}
    if time_limit is not None:  # the hint and the model (seconds at 100 tasks) count too
        time_limit = max(0.01, time_limit - (time.perf_counter() - began))
    fixable = (len(names) == 1 and names[0] in SUMMED and not bounds
               and time_limit is not None and time_limit >= FIXING_FROM_SECONDS)
    result = solver.solve(names, units, workers=workers, hint=hint, complete_hint=True,
                          time_limit=OPTIMIZE_CP_SHARE * time_limit if fixable else time_limit,
                          on_solution=on_solution)
    if fixable and result.status in (Status.FEASIBLE, Status.UNKNOWN):
        result = _prove_by_fixing(solver, result, hint, time_limit - result.seconds, workers)
    if len(names) == 1:
        left = None if time_limit is None else time_limit - result.seconds
        result = solver.polish(result, units, time_limit=left)
    if result.status == Status.INFEASIBLE and not bounds:
        explain_infeasibility(instance, time_limit=time_limit)
    return result
