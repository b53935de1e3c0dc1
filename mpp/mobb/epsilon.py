"""The exact Pareto front by epsilon-constraint over the CP-SAT model.

Every sub-solve is lexicographic: minimise f_1, then f_2, ..., f_k, then f_1 again, with
f_i <= b_i for i >= 2. Its plan is non-dominated. Only the first stage's proof is needed:
the later stages are capped (`STAGE_EFFORT`), and a plan they leave dominated is dropped
when the point that beats it turns up below it. The bounds come from the local upper
bounds of the points found so far (`mpp.mobb.region`): each open bound u either holds a
new point (which splits it) or is proven empty. A solve is skipped when an earlier one
under looser bounds returned a plan that meets the tighter ones, or none: its answer is
the same (the region-reuse rule of Kirlik and Sayin 2014, "A new algorithm for
generating all nondominated solutions of multiobjective discrete optimization
problems", EJOR 232; with local upper bounds as in Dächert and Klamroth 2015, "A linear
bound on the number of scalarizations needed to solve discrete tricriteria optimization
problems", J. Global Optim. 61). Two objectives reduce to the classic sweep: one solve
per point and one to prove the end.

All bounds are CP integer values, so ties and steps are exact; each point's reported
vector is `evaluate`'s. Each finished solve also gives a lower bound ("no plan under
these bounds has f_1 below LB"); together with the ideal point they form a lower bound
set, from which `mpp.mobb.region.certified_gap` bounds how far any plan can be better than the front
returned: the certificate of a front cut short by the time limit. Each step of that
certificate (a relaxation's bound, a plan flown from its routes) is logged at INFO on
``mpp.mobb``: the command line prints them as progress.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field, replace

from mpp.cp.columns import Duals, Relaxations, return_by
from mpp.cp.covers import PLAN_SECONDS, route_plan
from mpp.cp.fixing import TOP_MARGIN, Ladder, Level
from mpp.cp.floors import SUMMED, floors
from mpp.cp.precheck import precheck
from mpp.cp.solve import Result, Solver, Status, gap_limit
from mpp.distributed import payload, rebuild
from mpp.errors import MppError
from mpp.evaluate import evaluate
from mpp.front import Front, nondominated
from mpp.mobb.region import (
    CLOSED_GAP,
    INF,
    LowerBoundSet,
    cap_to_lift,
    certified_gap,
    closed_points,
    first_excess,
    inside,
    split,
    worst_corner,
)
from mpp.model import OBJECTIVES, FrozenMap, Instance, Plan

log = logging.getLogger("mpp.mobb")

TIE_TOLERANCE = 1e-4
"""Relative step of the epsilon bound below a point (see `_below`)."""

STAGE_EFFORT = 1.0
"""Each later lexicographic stage starts with as much time as the first took: the first
stage's optimum is the proof; a plan the later ones leave dominated is found again
below it (`_Search.stage_effort`)."""

LEXICOGRAPHIC_TIE = 1e-4
"""Slack on earlier objectives in each lexicographic sub-solve: CP rounding differs by
up to ~2e-5 relative between plans of equal true value; without the slack the
loop walks through a chain of such near-ties, one sub-solve each."""


@dataclass(frozen=True)
class _Solved:
    """A proven sub-solve: its bounds (CP values, `INF` for none, objectives 2..k) and
    the key of its point (None: no plan under the bounds)."""

    bounds: tuple[int, ...]
    key: tuple[int, ...] | None


@dataclass
class _Search:
    """One enumeration: its solver, deadline, what it has found and what it proved."""

    instance: Instance
    objectives: tuple[str, ...]
    deadline: float | None
    workers: int | None = None
    on_point: Callable[[Result], None] | None = None
    max_subsolves: int | None = None
    hints: Sequence[Plan] = ()
    first_deadline: float | None = None
    """When the first sub-solve stops at the latest (`FIRST_SOLVE_SHARE`)."""
    given: Solver | None = None
    """The model to solve, if one is built already."""
    solver: Solver = field(init=False)
    found: dict[tuple[int, ...], Result] = field(default_factory=dict)
    solved: list[_Solved] = field(default_factory=list)
    statements: list[tuple[tuple[float | None, ...], float]] = field(default_factory=list)
    """Each finished solve's "plans with f_i <= b_i (i >= 2, real units) have f_1 >= LB"."""
    ideal: list[float] = field(default_factory=list)
    subsolves: int = 0
    proven: bool = True
    stage_effort: float = field(init=False)
    """The later stages' time cap, as a multiple of the first stage's seconds
    (`Solver.solve`); from `STAGE_EFFORT`, doubled whenever a point it left unrefined
    turns out dominated."""
    f1_gap: int = field(init=False)
    """How far above its least f1 a proven first stage may stop (CP units)."""
    unrefined: set[tuple[int, ...]] = field(default_factory=set)
    """Points whose later stages were cut short: possibly dominated, they are dropped
    when a later point is no worse (f1 up to the tie and the gap limit: `no_worse`)."""
    caps_relaxed: set[float] = field(default_factory=set)
    """The makespan caps the route relaxation has bounded (`lift_by_makespan`)."""
    futile_cap: float = math.inf
    """The least cap whose relaxation bound lifted nothing: looser ones cannot."""
    caps_laddered: set[float] = field(default_factory=set)
    """The caps whose fixing levels have climbed (`climb_under`)."""
    capped_seconds: float = 0.0
    """How long the last generation under a makespan cap took."""

    def __post_init__(self) -> None:
        self.solver = self.given or Solver(self.instance)
        self.stage_effort = STAGE_EFFORT
        self.f1_gap = gap_limit(self.solver.mission, self.objectives[0])
        low = floors(self.solver.mission)  # the certificate's ideal point before any solve
        self.ideal = [low[n] for n in self.objectives]
        verdicts = [(evaluate(self.instance, p), p) for p in self.hints]
        self.hinted = [(v.objectives, p) for v, p in verdicts if v.feasible]

    # ------------------------------------------------------------------ solves
    def budget_spent(self) -> bool:
        """Whether ``max_subsolves`` sub-solves have run."""
        return self.max_subsolves is not None and self.subsolves >= self.max_subsolves

    def out_of_budget(self) -> bool:
        if self.budget_spent():
            return True
        # loading the model into CP-SAT and its presolve are not cut by a solve's limit
        # (about 5 s at 100 tasks): no sub-solve starts with less time left than that
        return self.deadline is not None and (
            time.monotonic() + self.solver.overrun >= self.deadline)

    def solve(self, order: tuple[str, ...], bounds: dict[str, int]) -> Result:
        """One lexicographic sub-solve of ``order`` (then the first again) under CP
        ``bounds``, hinted with the best known plan that meets them."""
        time_limit = None
        deadline = self.deadline
        if self.subsolves == 0 and self.first_deadline is not None:
            deadline = min(self.first_deadline, math.inf if deadline is None else deadline)
        if deadline is not None:
            time_limit = max(0.01, deadline - time.monotonic())
        hint, meets = self._hint(order[0], bounds)
        stages = order + order[:1]
        result = self.solver.solve(stages, bounds, time_limit=time_limit,
                                   workers=self.workers, hint=hint, complete_hint=meets,
                                   tie=LEXICOGRAPHIC_TIE, stage_effort=self.stage_effort)
        self.subsolves += 1
        if result.plan is not None:
            key = self.key(result)
            cut = 1 <= result.proven_stages < len(stages)
            if cut and any(k != key and self.no_worse(k, key) for k in self.found):
                self.stage_effort *= 2  # a cut stage left a plan the front already beats
                return result
            beaten = {k for k in self.unrefined if k != key and self.no_worse(key, k)}
            if beaten:  # a stage was cut that should have gone on
                self.stage_effort *= 2
                self.unrefined -= beaten
                for k in beaten:
                    self.found.pop(k, None)
            if cut:
                self.unrefined.add(key)
            self._keep(key, result)
        return result

    def _keep(self, key: tuple[int, ...], result: Result) -> bool:
        """Keep ``result`` as the point of ``key`` unless one is kept there already, and
        tell ``on_point``; whether it is new."""
        if key in self.found:
            return False
        self.found[key] = result
        if self.on_point is not None:
            self.on_point(result)
        return True

    def no_worse(self, a: tuple[int, ...], b: tuple[int, ...]) -> bool:
        """Whether key ``a`` is no worse than ``b``, f1 up to the lexicographic tie (a
        later stage's plan may sit anywhere within it) and the first stage's gap limit
        (its proof stops within f1's resolution, `Solver.solve`): a cut plan's true
        better twin may be found that much above it."""
        allowance = max(1, int(LEXICOGRAPHIC_TIE * abs(b[0]))) + self.f1_gap
        return a[0] <= b[0] + allowance and all(
            x <= y for x, y in zip(a[1:], b[1:], strict=True))

    def key(self, result: Result) -> tuple[int, ...]:
        return tuple(result.cp_values[n] for n in self.objectives)

    def _hint(self, first: str, bounds: dict[str, int]) -> tuple[Plan | None, bool]:
        """The known plan (found or given) best in ``first`` among those whose values
        surely meet ``bounds``, and True: CP-SAT gets it completed to every variable, a
        first solution at once. Else the last point found, and False: CP-SAT repairs it."""
        mm = self.solver.mission
        fits = [(values[first], k, plan) for k, (values, plan) in enumerate(
            [(r.objectives, r.plan) for r in self.found.values()] + self.hinted)
            if all(values[n] <= b * mm.unit[n] - mm.resolution(n) for n, b in bounds.items())]
        if fits:
            return min(fits, key=lambda f: f[:2])[2], True
        return (next(reversed(self.found.values())).plan if self.found else None), False

    def real_bounds(self, bounds: tuple[int, ...]) -> tuple[float | None, ...]:
        """Objective values below which every plan meets CP ``bounds`` (objectives 2..k;
        a CP value exceeds the true value by at most the model's resolution)."""
        mm = self.solver.mission
        return (None,) + tuple(None if b >= INF else b * mm.unit[n] - mm.resolution(n)
                               for n, b in zip(self.objectives[1:], bounds, strict=True))

    # -------------------------------------------------------------- enumeration
    def extremes(self) -> None:
        """Each objective i >= 2 first in turn: the far ends of an unfinished front and
        the ideal point for its certificate (objective 1's bound comes from the sweep's
        first, unbounded solve). The plans are non-dominated points, or, unproven, plans
        no worse than some point of the front."""
        for i, name in enumerate(self.objectives[1:], start=1):
            if self.out_of_budget():
                return
            order = (name,) + tuple(n for n in self.objectives if n != name)
            result = self.solve(order, {})
            if result.status == Status.INFEASIBLE:
                return
            if result.bound is not None:
                self.ideal[i] = max(self.ideal[i], result.bound)

    def run(self) -> None:
        """Open local upper bounds until none is left or the budget ends."""
        k = len(self.objectives)
        open_bounds: list[tuple[int, ...]] = [(INF,) * k]
        for key in self.found:
            open_bounds = split(open_bounds, key)
        while open_bounds:
            u = max(open_bounds, key=lambda v: (v[0], v[1:]))
            bounds = tuple(b if b >= INF else _below(b) for b in u[1:])
            answer = self._known(bounds)
            if answer is None:
                if self.out_of_budget():
                    self.proven = False
                    return
                result = self._solve_bounds(bounds)
                if not settled(result):
                    self.proven = False
                    return
                answer = self.solved[-1]
            if answer.key is not None:
                open_bounds = split(open_bounds, answer.key)
            if u in open_bounds:  # the point (if any) is not below u: u is empty
                assert answer.key is None or not inside(answer.key, u)
                open_bounds.remove(u)

    def _known(self, bounds: tuple[int, ...]) -> _Solved | None:
        """A proven solve under looser bounds whose answer meets ``bounds``: it is the
        answer under ``bounds`` too."""
        for s in self.solved:
            if all(b <= c for b, c in zip(bounds, s.bounds, strict=True)) and (
                    s.key is None or all(v <= b for v, b in zip(s.key[1:], bounds,
                                                                 strict=True))):
                return s
        return None

    def _solve_bounds(self, bounds: tuple[int, ...]) -> Result:
        """The sweep's solve under ``bounds`` on objectives 2..k; its lower bound becomes
        a statement, and a proven answer is kept for reuse."""
        named = {n: b for n, b in zip(self.objectives[1:], bounds, strict=True) if b < INF}
        result = self.solve(self.objectives, named)
        if result.status == Status.INFEASIBLE:
            self.statements.append((self.real_bounds(bounds), float("inf")))
        elif result.bound is not None:
            self.statements.append((self.real_bounds(bounds), result.bound))
        if settled(result):
            self.solved.append(_Solved(bounds, None if result.plan is None
                                       else self.key(result)))
        return result

    def sweep(self, low: int, high: int) -> None:
        """Two objectives: the front restricted to CP values of f2 in [low, high]."""
        limit = high
        while not self.out_of_budget():
            result = self._solve_bounds((limit,))
            if not settled(result):
                self.proven = False
                return
            if result.plan is None or result.cp_values[self.objectives[1]] < low:
                return
            limit = _below(result.cp_values[self.objectives[1]])
        self.proven = False

    def relax(self, deadline: float | None) -> None:
        """For a front cut short, where no sub-solve proved the ideal: raise the ideal
        point of summed objectives to the routing and route relaxations' bounds
        (`mpp.cp.columns`, its columns started from the plans found and hinted) and
        fly the routes' best choice (`route_plan`) unless a point attains the bound,
        lift it by the fixing levels (`lift_by_fixing`) unless a point attains it;
        then, for (summed, makespan) fronts, add the route relaxation's statements
        under makespan caps (`lift_by_makespan`); until ``deadline``. The levels get
        `FIXING_SHARE` of the time, or all of it where makespan caps follow but the
        certified gap is at the ideal f1, which they cannot lower (`_gap_at_ideal`);
        where it is there after the caps, the levels go on with the time they left, and
        elsewhere the levels under the caps lift the corners the caps left
        (`lift_capped_corner`). The caps and those levels go in rounds until a round
        proves and finds nothing, or the certificate closes (`closed`); then, where the
        least f1 is proven, the levels under caps at the sweep's step close it
        (`close_by_levels`)."""
        plans = [r.plan for r in self.found.values() if r.plan is not None] + list(self.hints)
        relaxations = Relaxations(self.solver.mission, plans)
        began = time.monotonic()
        bounds = relaxations.bounds(self.objectives, _left(deadline))
        if bounds:
            log.info("relaxation: %s over every plan (%.1f s)", ", ".join(
                f"{n} >= {v:.6g}" for n, v in bounds.items()), time.monotonic() - began)
        for i, name in enumerate(self.objectives):
            self.ideal[i] = max(self.ideal[i], bounds.get(name, 0.0))
        if self.objectives[0] in SUMMED and not _attained(self.known(), self.ideal[0]):
            self.fly_routes(relaxations, {}, deadline)
        capped = self.objectives[0] in SUMMED and self.objectives[1:] == ("makespan_h",)
        ladder = None
        if self.objectives[0] in SUMMED and not _attained(self.known(), self.ideal[0]):
            share = 1.0 if capped and self._gap_at_ideal() else FIXING_SHARE
            self._log_gap(f"the levels get {'all' if share == 1.0 else f'{share:.0%}'} of "
                          "the time left")
            stop = None if deadline is None else time.monotonic() + share * _left(deadline)
            ladder = self.ladder(relaxations)
            if ladder is not None:
                self.lift_by_fixing(ladder, stop)
        rounds, first_round = capped, True
        while rounds and _left(deadline) > 0 and not self.closed():
            before = self._progress()
            self.lift_by_makespan(relaxations, deadline)
            if not first_round and self._progress() == before:
                break  # no new cap: the levels have seen these corners already
            first_round = False
            if (ladder is not None and not ladder.over and not self.budget_spent()
                    and _left(deadline) > 0 and self._gap_at_ideal()):
                self._log_gap("the levels go on with the time left")
                self.lift_by_fixing(ladder, deadline)
            elif not self._gap_at_ideal():
                self.lift_capped_corner(relaxations, deadline)
            # the levels' plans open new caps, their bounds leave new corners: again,
            # until a round proves and finds nothing
            rounds = self._progress() != before
        if capped and _attained(self.known(), self.ideal[0]):
            self.close_by_levels(relaxations, deadline)

    def _progress(self) -> tuple:
        """What the certificate's rounds change: the statements, the ideal point and
        the points known."""
        return len(self.statements), tuple(self.ideal), len(self.known())

    def _gap_at_ideal(self) -> bool:
        """Whether the certified gap of the points known is the least f1's excess over
        the ideal f1 (`first_excess`): only the levels, or a plan of less f1, lower it,
        not the makespan caps."""
        known = self.known()
        gap = certified_gap(known, self.lower_bound_set().corners)
        return gap is not None and gap <= first_excess(known, self.ideal[0]) + 1e-9

    def _log_gap(self, what: str) -> None:
        """Log the certified gap, its floor at the ideal f1 and ``what`` follows."""
        known = self.known()
        gap = certified_gap(known, self.lower_bound_set().corners)
        log.info("fixing: certified gap %s, %.4g %% at the ideal %s: %s",
                 "unbounded" if gap is None else f"{100 * gap:.4g} %",
                 100 * first_excess(known, self.ideal[0]), self.objectives[0], what)

    def fly_routes(self, relaxations: Relaxations, bounds: dict[str, int],
                   deadline: float | None) -> tuple[float, ...] | None:
        """Keep the plan that flies the route relaxation's best integer choice of routes
        under CP ``bounds`` (`route_plan`, at most `PLAN_SECONDS`), if there is a new
        one, and return its point: at 18 tasks and more it is often shorter than the
        sweep's and the heuristic's. It counts as a sub-solve of the budget."""
        if self.budget_spent():
            return None
        self.subsolves += 1
        began = time.monotonic()
        result = route_plan(self.solver, relaxations.columns, self.objectives, bounds,
                            began + min(PLAN_SECONDS, _left(deadline)), self.workers)
        where = "".join(f" with {n} <= {b * self.solver.mission.unit[n]:.6g}"
                        for n, b in bounds.items())
        log.info("routes flown%s: %s (%.1f s)", where, "no plan" if result is None else
                 ", ".join(f"{n}={result.objectives[n]:.6g}" for n in self.objectives),
                 time.monotonic() - began)
        if result is None or not self._keep(self.key(result), result):
            return None
        return tuple(result.objectives[n] for n in self.objectives)

    def ladder(self, relaxations: Relaxations) -> Ladder | None:
        """The fixing levels (`mpp.cp.fixing.Ladder`) of the route relaxation's duals over
        every plan, up to `TOP_MARGIN` below the best point known (a level's plans of the
        least f1 ordered by f2 after it), or None if there are no duals, points or
        sub-solves left."""
        first = self.objectives[0]
        duals = relaxations.columns.duals.get((first, None))
        known = [point[0] for point in self.known()]
        if duals is None or not known or self.budget_spent():
            return None
        # no hint: the last level lies `TOP_MARGIN` below the best plan, so no level has it
        return Ladder(self.solver, relaxations.columns, duals, min(known), None,
                      self.workers, FIXING_MIN_BARRED, then=self.objectives[1:2],
                      close=TOP_MARGIN)

    def lift_by_fixing(self, ladder: Ladder, deadline: float | None) -> None:
        """Raise the ideal f1 by CP-SAT over the plans of f1 at most rising levels, with
        the pairs that the route relaxation's duals bar from them fixed and its
        Lagrangian cuts (`ladder`), until ``deadline``: where the relaxation's bound is
        within a few percent of the optimum this proves it or lifts the bound above the
        relaxation's, which the sweep's solves cannot at 18 tasks and more. Plans found
        join the points; each level counts as a sub-solve of the budget."""
        for level in ladder.climb(deadline):
            self._take(level, "over every plan")
            self.ideal[0] = max(self.ideal[0], level.bound)
            if self.budget_spent():
                return

    def _take(self, level: Level, where: str) -> None:
        """Count a fixing level as a sub-solve, log it (over the plans ``where``) and
        keep its plan, if it has one."""
        self.subsolves += 1
        status = level.result.status
        log.info("fixing: %s >= %.6g %s (level %.6g: %s; %d of %d pairs barred, %.1f s)",
                 self.objectives[0], level.bound, where, level.most,
                 "no plan" if status == Status.INFEASIBLE else
                 "proven" if level.result.proven_stages >= 1 else "cut short",
                 level.barred, len(self.solver.mission.x), level.seconds)
        if level.result.plan is not None:
            self._keep(self.key(level.result), level.result)

    def lift_capped_corner(self, relaxations: Relaxations, deadline: float | None) -> None:
        """Where the certified gap is set by a corner within a makespan cap's statement
        (its makespan at most the cap, its f1 at least the statement's bound: left by
        that statement, or by the ideal point where the caps' bounds are below it),
        raise that statement's bound by the fixing levels (`climb_under`) under the cap
        that closes the corner's step of the front (`_closing_cap`), or, if none, under
        the least such cap or the sweep's cap of the point it lies under
        (`_sweep_cap`), until ``deadline``; then the next such corner, while the corner
        moves and a ladder climbs (on t25_s3 each skipped ladder cost 7-37 s of pairs'
        bounds)."""
        while _left(deadline) > 0 and not self.budget_spent() and not self.closed():
            known = self.known()
            corners = self.lower_bound_set().corners
            if not known or not corners:
                return
            worst = worst_corner(known, corners)
            caps = [cap for (_, cap), bound in self.statements
                    if cap is not None and cap not in self.caps_laddered and cap >= worst[1]
                    and bound <= worst[0] * (1 + 1e-9)]
            if not caps:
                return
            tightest = min(caps)
            cap = self._closing_cap(worst)
            if cap is None:
                cap = self._sweep_cap(tightest)
            climbed = cap in self.caps_laddered
            self.caps_laddered.add(tightest)
            if climbed:
                continue  # that ladder's statements are there already
            if cap != tightest and cap not in self.caps_relaxed:
                self._relax_under(relaxations, cap, deadline)
            statements = len(self.statements)
            if self.climb_under(relaxations, cap, deadline) and len(
                    self.statements) == statements:
                return  # too few pairs settled: the other caps' would be alike

    def _closing_cap(self, corner: Sequence[float]) -> float | None:
        """The cap whose statement closes the step of the front that ``corner`` lies in
        (from the slowest point no slower than the corner, or the fastest point if none
        is, to the next slower point): the sweep's cap (`cap_under`) of that next point,
        the statement a proven sweep makes there; None if there is no slower point or
        the cap is below the corner. On t18_s1 (400 s) the cap under a dominated point
        beside the corner was climbed first (29 s), then this one anyway, whose
        statement covers it (50 s)."""
        front = sorted(self.known_front(), key=lambda p: p[1])
        faster = [p for p in front if p[1] <= corner[1]]
        step = faster[-1] if faster else front[0]
        slower = [p[1] for p in front if p[1] > step[1]]
        if not slower:
            return None
        cap = self.cap_under(min(slower))
        return cap if cap >= corner[1] else None

    def _sweep_cap(self, cap: float) -> float:
        """The sweep's cap (`cap_under`) of the fastest point known at most `CAP_STEP`
        above ``cap`` (the point a cap of `lift_by_makespan` lies under), if it is no
        tighter, else ``cap``: a statement there covers every plan within ``cap``, and
        it is the one that closes the certificate (`close_by_levels`), which otherwise
        climbs a second ladder there (t18_s1's 400 s run: after the levels under a cap
        at `CAP_STEP`, those under the sweep's cap of the same point, 0.07 % looser,
        took 30 s more and left that step open)."""
        near = [p[1] for p in self.known() if cap < p[1] <= cap / (1 - CAP_STEP) * (1 + 1e-9)]
        return max(cap, self.cap_under(min(near))) if near else cap

    def climb_under(self, relaxations: Relaxations, cap: float, deadline: float | None,
                    duals: Duals | None = None) -> bool:
        """Climb the fixing levels of ``duals`` (by default the route relaxation's
        generation's under makespan ``cap``; a looser cap's hold too, as every plan within
        ``cap`` is within it) over the plans within ``cap`` (a bound of every level), up
        to `TOP_MARGIN` below the best point known there, until ``deadline``; each
        level's bound is a statement of the cap. False if there are no such duals, or
        no plan is known within the cap (the levels would have no top, and no end)."""
        first = self.objectives[0]
        self.caps_laddered.add(cap)
        best = self._best_under(cap)
        if math.isinf(best):
            return False
        own = duals is None
        if own:
            duals = relaxations.columns.duals.get((first, return_by(self.solver.mission, cap)))
        if duals is None:
            return False
        units = self._cap_units(cap)
        whose = "" if own else "of a looser cap's generation "
        self._log_gap(f"the levels {whose}under makespan_h <= {cap:.6g} get the time left")
        ladder = Ladder(self.solver, relaxations.columns, duals, best, None,
                        self.workers, FIXING_MIN_BARRED, {"makespan_h": units},
                        then=("makespan_h",), close=TOP_MARGIN)
        for level in ladder.climb(deadline):
            self._take(level, f"with makespan_h <= {cap:.6g}")
            self.statements.append(((None, cap), level.bound))
            if self.budget_spent():
                break
        return True

    def _best_under(self, cap: float) -> float:
        """The least f1 of the plans known of makespan at most ``cap`` (inf: none)."""
        return min((p[0] for p in self.known() if p[1] <= cap), default=math.inf)

    def least_under(self, cap: float) -> float:
        """The proven least f1 of the plans of makespan at most ``cap``: the ideal's, or
        a statement's of a cap at least as loose."""
        return max([self.ideal[0]] + [b for (_, c), b in self.statements
                                      if c is not None and c >= cap])

    def close_by_levels(self, relaxations: Relaxations, deadline: float | None) -> None:
        """Where the least f1 is proven, close the certificate as the sweep would: at
        the corner that sets the gap, the cap just under a point's makespan (the sweep's
        step, `cap_under`) expected to lower it most (`cap_to_lift`), and the least f1
        under it found and proven by fixing levels (`climb_under`). First those of the
        tightest generation under a looser cap, for as long as the last capped
        generation took (its duals hold for the plans within this cap, and the least f1
        under it is often close to that generation's), then, unless they proved it, the
        generation under the cap and its levels. Until a cap's least f1 is left
        unproven, no cap is left, the certificate closes or ``deadline``. At 18 tasks a
        step takes seconds, where the sweep's CP-SAT sub-solves are cut short after
        minutes; it closes the corners that the caps at `CAP_STEP` leave beside their
        points."""
        while _left(deadline) > 0 and not self.budget_spent() and not self.closed():
            cap = cap_to_lift(self.known_front(), self.lower_bound_set().corners,
                              self.cap_under, self.caps_laddered)
            if cap is None:
                return
            if cap < self.ideal[1] or math.isinf(self._best_under(cap)):
                self.caps_laddered.add(cap)  # no plan is faster, or none is known: the
                continue  # levels would have no end
            looser = self._tightest_duals(relaxations, cap)
            if looser is not None:
                stop = time.monotonic() + self.capped_seconds
                self.climb_under(relaxations, cap, stop if deadline is None
                                 else min(deadline, stop), looser)
                if _attained(self.known(), self.least_under(cap), cap):
                    continue
            self._relax_under(relaxations, cap, deadline)
            self.climb_under(relaxations, cap, deadline)
            if not _attained(self.known(), self.least_under(cap), cap):
                return

    def _tightest_duals(self, relaxations: Relaxations, cap: float) -> Duals | None:
        """The duals of the tightest generation whose return cap keeps every plan of
        makespan at most ``cap``, if any."""
        back_by = return_by(self.solver.mission, cap)
        looser = [b for name, b in relaxations.columns.duals
                  if name == self.objectives[0] and b is not None and b >= back_by]
        return relaxations.columns.duals[self.objectives[0], min(looser)] if looser else None

    def _relax_under(self, relaxations: Relaxations, cap: float, deadline: float | None
                     ) -> float:
        """The route relaxation's statement "every plan of makespan at most ``cap`` has
        f1 >= LB", logged and kept; LB."""
        began = time.monotonic()
        first = relaxations.bound_by_makespan(self.objectives[0], cap, _left(deadline))
        self.capped_seconds = time.monotonic() - began
        log.info("relaxation: %s >= %.6g with makespan_h <= %.6g (%.1f s)",
                 self.objectives[0], first, cap, self.capped_seconds)
        self.caps_relaxed.add(cap)
        self.statements.append(((None, cap), first))
        return first

    def lift_by_makespan(self, relaxations: Relaxations, deadline: float | None) -> None:
        """Statements "every plan of makespan at most b has f1 >= LB" from the route
        relaxation, one cap b at a time where it is expected to lower the certified gap
        of the points found and hinted most (`cap_to_lift`), each cap once, until none
        is left or ``deadline``; a cap whose bound lifts nothing above the ideal point
        rules out the looser ones (the relaxation tightens as the cap falls). Under each
        cap the routes are flown unless a point there attains its bound. The sweep's
        statements there are CP-SAT's bounds of sub-solves cut short, far weaker at 18
        tasks and more."""
        front = self.known_front()
        while _left(deadline) > 0:
            cap = cap_to_lift(front, self.lower_bound_set().corners,
                              lambda makespan: makespan * (1 - CAP_STEP), self.caps_relaxed,
                              self.futile_cap)
            if cap is None or self.closed():
                return
            first = self._relax_under(relaxations, cap, deadline)
            if first <= self.ideal[0]:
                self.futile_cap = cap
            if _attained(front, first, cap, CAP_STEP):
                continue
            units = self._cap_units(cap)
            if (point := self.fly_routes(relaxations, {"makespan_h": units}, deadline)):
                front.append(point)

    def cap_under(self, makespan: float) -> float:
        """The makespan cap just under a point's ``makespan`` hours: the real bound
        (`real_bounds`) of the sweep's CP bound under it (`_below`), so the gap a cap
        leaves beside its point is the sweep's tie step and the model's resolution, as
        on a proven front. The point is outside the cap in the CP model (its CP makespan
        is at least its own) and, as long as the model's resolution exceeds the route
        relaxation's rounding of a route's return (a CP unit per leg), outside it in the
        relaxation too."""
        units = math.ceil(makespan / self.solver.mission.unit["makespan_h"])
        return self.real_bounds((_below(units),))[1]

    def closed(self) -> bool:
        """Whether the certificate has closed (`closed_front`): nothing is left to prove."""
        return self.closed_front() is not None

    def closed_front(self) -> list[Sequence[float]] | None:
        """The points known, if they close the certificate (`closed_points`): an exact
        front. None otherwise."""
        return closed_points(self.known_front(), self.lower_bound_set().corners)

    def known_front(self) -> list[tuple[float, ...]]:
        """The non-dominated points of the plans found and hinted."""
        known = self.known()
        return [known[k] for k in nondominated(known)]

    def _cap_units(self, cap: float) -> int:
        """The CP bound on makespan that keeps every plan of makespan at most ``cap``
        hours: a plan's CP makespan is up to the resolution above it."""
        mm = self.solver.mission
        return mm.to_units("makespan_h", cap) + mm.resolution_units("makespan_h")

    def known(self) -> list[tuple[float, ...]]:
        """The objective values of the points found and the plans hinted."""
        return [tuple(values[n] for n in self.objectives)
                for values in [r.objectives for r in self.found.values()]
                + [values for values, _ in self.hinted]]

    def lower_bound_set(self) -> LowerBoundSet:
        lower = LowerBoundSet(self.ideal)
        for bounds, first in self.statements:
            lower.cut(bounds, first)
        return lower


def _attained(points: Sequence[Sequence[float]], first: float, cap: float = math.inf,
              tolerance: float = TIE_TOLERANCE) -> bool:
    """Whether some point with f2 <= ``cap`` has f1 within ``tolerance`` (relative; the
    tie step by default) of the bound ``first``: no plan flown or level solved there
    could lower the gap by more than that."""
    return any(p[0] <= first * (1 + tolerance) and (len(p) < 2 or p[1] <= cap)
               for p in points)


def _left(deadline: float | None) -> float:
    """Seconds until ``deadline`` (none: no end)."""
    return math.inf if deadline is None else max(0.0, deadline - time.monotonic())


def settled(result: Result) -> bool:
    """Whether a sub-solve answers its bounds: proven empty, or its first stage proven
    optimal. Its plan then attains the least f1 under them, which is all the enumeration
    needs; the later stages only make the plan non-dominated sooner."""
    return result.status == Status.INFEASIBLE or result.proven_stages >= 1


def _below(value: int) -> int:
    """The epsilon bound under a point's CP value. A point skipped by the step is
    within 1e-4 relative of the point that set the bound and no better in the earlier
    objectives (that point was optimal for them): it is represented within MODEL.md's
    1e-3 tolerance, and the loop does not walk a near-continuum of such points."""
    return value - max(1, int(TIE_TOLERANCE * abs(value)))


CAP_STEP = 1e-3
"""How far below a point's makespan (relative) `_Search.lift_by_makespan` caps it, and
how near a point under a cap must be to its bound for no plan to be flown there: its
caps lift the certified gap anytime, and a step this large makes each cap's plan, and
its bound, gain on the point (on t25_s3, caps at the sweep's step, 2.4e-4 below a point,
flew plans 0.14 % faster each, and bounded the plans of its fastest point's cap by
5102.35 NM against 5114.13 with this step; one run each, within the run-to-run spread,
but nothing gained by the smaller step anytime). It leaves corners this far
from their points: the certificate closes through `_Search.close_by_levels`, whose caps lie at
the sweep's step (`_Search.cap_under`)."""

FIRST_SOLVE_SHARE = 0.05
"""Share of a bounded run's time for its first sub-solve (f1 alone, unbounded), at most:
where CP-SAT cannot prove f1's optimum in it, the certificate's relaxation and fixing
levels (`_Search.relax`) prove more with the time than CP-SAT does (`docs/benchmarks.md`,
"The first solve's share"; with a fifth, t18_s1's first solve took 19 s of a 120 s front
for one point that the routes' flight finds anyway, and with a twentieth and the
ladders' margin the front is proven in 101 s: "No level just below the top")."""

EXTREME_SHARE = 0.1
"""Share of a bounded run's time kept for each extreme solve after an unfinished sweep."""

RELAXATION_SHARE = 0.4
"""Share of a bounded run's time kept for the routing and route relaxations after an
unfinished enumeration (`_Search.relax`): the route relaxation's column generation
takes 3-17 s at 18 tasks and 22-143 s at 25 when started from the sweep's plans; with a
quarter it did not always finish at 25 (`docs/benchmarks.md`, "Where the 25-task gap
comes from")."""


FIXING_MIN_BARRED = 1 / 3
"""`_Search.lift_by_fixing` solves no level if the first bars fewer pairs than this
share: on the 25-task rung its levels were proven where they barred 42 % (t25_s2) and
cut short, taking the makespan caps' time, where they barred 5-22 % (t25_s1, t25_s3;
`docs/benchmarks.md`)."""

FIXING_SHARE = 0.5
"""Share of the relaxations' time left after the ideal point's flight that
`_Search.lift_by_fixing` may spend (what follows gets the rest), unless makespan caps
follow but the certified gap is at the ideal f1, which they cannot lower: then it may
spend all of it."""

def exact_front(instance: Instance, objectives: Sequence[str], *,
                time_limit: float | None = None, executor: Executor | None = None,
                workers: int | None = None, parts: int = 2,
                on_point: Callable[[Result], None] | None = None,
                max_subsolves: int | None = None, hints: Sequence[Plan] = (),
                solver: Solver | None = None) -> Front:
    """The Pareto front of ``instance`` on ``objectives`` (exact unless interrupted).

    On a time limit, Ctrl-C or after ``max_subsolves`` CP-SAT sub-solves (a budget that,
    unlike the clock, stops at the same point on every machine; with an executor, each
    range of f2 has its own) the points found so far come back with ``exact=False``.
    The first sub-solve may take `FIRST_SOLVE_SHARE` of the time limit.
    A sweep cut short is followed by one solve per objective i >= 2 alone, for the far
    ends of the front and the ideal point (`EXTREME_SHARE` of the time and one
    sub-solve of the budget are kept for each), then by the routing and route
    relaxations for the ideal point of the summed objectives (`RELAXATION_SHARE` of the
    time; without a time limit, until their own limits).
    ``stats`` holds the lower bound set (``lower_bounds``) and the certified ``gap``.
    ``hints`` (plans, e.g. the heuristic's front) hint the sub-solves. With an
    ``executor``, a 2-objective front is split into ``parts`` ranges of f2 solved
    independently. ``on_point`` is called with each new point's `Result`. ``solver``:
    the instance's model, if built already (it is built otherwise).
    """
    objectives = tuple(objectives)
    if not objectives or len(set(objectives)) != len(objectives):
        raise MppError("give one or more distinct objectives")
    for name in objectives:
        if name not in OBJECTIVES:
            raise MppError(f"unknown objective {name!r} (known: {', '.join(OBJECTIVES)})")
    precheck(instance)
    began = time.monotonic()
    deadline = None if time_limit is None else began + time_limit
    # the enumeration's deadline keeps the relaxation's share of the time
    solves_until = None if deadline is None else deadline - RELAXATION_SHARE * time_limit
    search = _Search(instance, objectives, solves_until, workers, on_point, max_subsolves,
                     hints, None if deadline is None else began + FIRST_SOLVE_SHARE * time_limit,
                     solver)
    interrupted = False
    try:
        if executor is not None and len(objectives) == 2 and parts > 1:
            _parallel(search, executor, parts)
        else:
            reserve = len(objectives) - 1  # solves and seconds kept for the extremes
            if solves_until is not None:
                search.deadline = solves_until - reserve * EXTREME_SHARE * time_limit
            if max_subsolves is not None:
                search.max_subsolves = max(0, max_subsolves - reserve)
            search.run()
            search.max_subsolves = max_subsolves
            if solves_until is not None:  # a sweep cut early leaves the rest to `relax`
                search.deadline = min(solves_until, time.monotonic()
                                      + reserve * EXTREME_SHARE * time_limit)
            if not search.proven:
                log.info("sweep cut short after %d sub-solve%s (%.1f s), %d points",
                         search.subsolves, "s" * (search.subsolves != 1),
                         time.monotonic() - began, len(search.found))
                search.extremes()
        if not search.proven:
            search.relax(deadline)
    except KeyboardInterrupt:
        interrupted = True
        search.proven = False
    if not search.found and search.proven and not interrupted:
        from mpp.cp.explain import explain_infeasibility

        explain_infeasibility(instance, time_limit=time_limit)
    evaluated = [(r.objectives, r.plan) for r in search.found.values()]
    closed = None if search.proven or interrupted else search.closed_front()
    if closed is not None:  # its points, the hinted plans among them too
        evaluated = [(values, plan) for values, plan in evaluated + search.hinted
                     if tuple(values[n] for n in objectives) in closed]
        log.info("certified gap closed to within %.2g %%: the front is exact",
                 100 * CLOSED_GAP)
    front = Front.from_plans(instance.name, objectives, "exact",
                             search.proven or closed is not None,
                             evaluated, seconds=time.monotonic() - began)
    corners = search.lower_bound_set().corners
    stats = {"subsolves": search.subsolves, "interrupted": interrupted,
             "exact_by": "sweep" if search.proven else "certificate" if closed else None,
             "resolution": {n: search.solver.mission.resolution(n) for n in objectives},
             "lower_bounds": [list(c) for c in corners],
             "gap": certified_gap(front.points, corners)}
    return replace(front, stats=FrozenMap(stats))


def _range_job(mission: dict, objectives: tuple[str, ...], low: int, high: int,
               remaining: float | None, workers: int | None, max_subsolves: int | None
               ) -> tuple[list[Result], list, int, bool]:
    """One range of f2, on a worker: ``mission`` is the instance's JSON object (plain data
    any executor can send, a Dask cluster's too), rebuilt here; ``remaining`` seconds,
    not a deadline, since another machine's monotonic clock is not this one's."""
    instance = rebuild(mission)
    deadline = None if remaining is None else time.monotonic() + remaining
    search = _Search(instance, objectives, deadline, workers, max_subsolves=max_subsolves)
    search.sweep(low, high)
    return list(search.found.values()), search.statements, search.subsolves, search.proven


def _parallel(search: _Search, executor: Executor, parts: int) -> None:
    """Split the 2-objective front into ranges of f2 between its two extreme points."""
    f1, f2 = search.objectives
    top = search._solve_bounds((INF,))  # min f1, then f2: the largest f2 on the front
    if not settled(top):
        search.proven = False
    if top.plan is None:
        return
    bottom = search.solve((f2, f1), {})
    if not settled(bottom):
        search.proven = False
    if bottom.bound is not None:
        search.ideal[1] = max(search.ideal[1], bottom.bound)
    if bottom.plan is None:  # cut short before the makespan end: no ranges to split
        search.proven = False
        return
    low, high = bottom.cp_values[f2], _below(top.cp_values[f2])
    if high < low:
        return
    step = max(1, (high - low + 1) // parts)
    cuts = [(max(low, high - (k + 1) * step + 1) if k < parts - 1 else low, high - k * step)
            for k in range(parts) if high - k * step >= low]
    mission = payload(search.instance)
    remaining = None if search.deadline is None else search.deadline - time.monotonic()
    futures = [executor.submit(_range_job, mission, search.objectives, lo, hi,
                               remaining, search.workers, search.max_subsolves)
               for lo, hi in cuts]
    for future in futures:
        results, statements, subsolves, proven = future.result()
        search.subsolves += subsolves
        search.proven &= proven
        search.statements += statements
        for r in results:
            key = search.key(r)
            if key not in search.found:
                search.found[key] = r
                if search.on_point is not None:
                    search.on_point(r)
