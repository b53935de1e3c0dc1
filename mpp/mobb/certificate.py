"""The certificate of a front cut short: lower bounds on f1 that no sub-solve proved.

Where the epsilon-constraint sweep (`mpp.mobb.epsilon`) runs out of time at 18 tasks and
more, its CP-SAT sub-solves prove little. `Certificate.relax` proves more with the time
left, for summed objectives (distance, fuel, flight time, cost): the routing and route
relaxations' bounds (`mpp.cp.columns`) raise the ideal point; plans flown from the route
relaxation's best choice of routes (`mpp.cp.covers.route_plan`) join the points; a tree
over the coupled tasks' starts (`mpp.cp.start_tree.StartTree`) lifts the ideal f1 where
the relaxation lets each UAV time them alone; CP-SAT over the plans of f1 at most rising
levels, with the pairs the relaxation's duals bar fixed (`mpp.cp.fixing.Ladder`), lifts
the ideal f1 above the relaxation's; and for (summed, makespan) fronts the same
relaxation and levels under makespan caps add statements "every plan of makespan at most
b has f1 >= LB" to the search's lower bound set, up to closing it
(`Search.closed_front`: an exact front). Each step is logged at INFO on ``mpp.mobb``:
the command line prints them as progress.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from mpp.cp.columns import Duals, Relaxations, return_by
from mpp.cp.covers import PLAN_SECONDS, route_plan
from mpp.cp.fixing import TOP_MARGIN, Ladder, Level
from mpp.cp.floors import SUMMED
from mpp.cp.solve import Solver, Status
from mpp.cp.start_tree import StartTree, coupled_tasks
from mpp.mobb.region import (
    TIE_TOLERANCE,
    bound_below,
    cap_to_lift,
    certified_gap,
    first_excess,
    worst_corner,
)

if TYPE_CHECKING:
    from mpp.mobb.epsilon import Search

log = logging.getLogger("mpp.mobb")


@dataclass
class Certificate:
    """The certificate's steps for one enumeration ``search``: they add to its ideal
    point, statements and points, and remember which makespan caps they have bounded."""

    search: Search
    caps_relaxed: set[float] = field(default_factory=set)
    """The makespan caps the route relaxation has bounded (`lift_by_makespan`)."""
    futile_cap: float = math.inf
    """The least cap whose relaxation bound lifted nothing: looser ones cannot."""
    caps_laddered: set[float] = field(default_factory=set)
    """The caps whose fixing levels have climbed (`climb_under`)."""
    capped_seconds: float = 0.0
    """How long the last generation under a makespan cap took."""
    tree: StartTree | None = None
    """The tree over the coupled starts (`lift_by_starts`), if it ran: it goes on where
    the rest leaves time (`relax`)."""

    @property
    def objectives(self) -> tuple[str, ...]:
        return self.search.objectives

    @property
    def solver(self) -> Solver:
        return self.search.solver

    def relax(self, deadline: float | None) -> None:
        """For a front cut short, where no sub-solve proved the ideal: raise the ideal point of
        summed objectives to the routing and route relaxations' bounds
        (`mpp.cp.columns`, its columns started from the plans found and hinted) and fly
        the routes' best choice (`route_plan`) unless a point attains the bound, lift it
        by the tree over coupled starts (`lift_by_starts`, where the least f1 lies
        `STARTS_MIN_EXCESS` or more above the ideal f1) and then by the fixing levels
        (`lift_by_fixing`) unless a point attains it; then, for (summed, makespan)
        fronts, add the route relaxation's statements under makespan caps
        (`lift_by_makespan`); until ``deadline``. The levels get `FIXING_SHARE` of the
        time, or all of it where makespan caps follow but the certified gap is at the
        ideal f1, which they cannot lower (`_gap_at_ideal`); where it is there after the
        caps, the levels go on with the time they left, and elsewhere the levels under
        the caps lift the corners the caps left (`lift_capped_corner`). The caps and
        those levels go in rounds until a round proves and finds nothing, or the
        certificate closes (`Search.closed`); then, where the least f1 is proven, the
        levels under caps at the sweep's step close it (`close_by_levels`); and where
        time is left and the corner that sets the certified gap lies at the ideal f1,
        the tree goes on from where it stopped (t25_s1: the levels skipped, the caps
        done after 4.6 of its 10 minutes)."""
        search = self.search
        plans = [r.plan for r in search.found.values() if r.plan is not None] + list(search.hints)
        relaxations = Relaxations(self.solver.mission, plans)
        began = time.monotonic()
        bounds = relaxations.bounds(self.objectives, _left(deadline))
        if bounds:
            log.info("relaxation: %s over every plan (%.1f s)", ", ".join(
                f"{n} >= {v:.6g}" for n, v in bounds.items()), time.monotonic() - began)
        for i, name in enumerate(self.objectives):
            search.ideal[i] = max(search.ideal[i], bounds.get(name, 0.0))
        summed = self.objectives[0] in SUMMED
        if summed and not _attained(search.known(), search.ideal[0]):
            self.fly_routes(relaxations, {}, deadline)
        if summed and first_excess(search.known(), search.ideal[0]) >= STARTS_MIN_EXCESS:
            self.lift_by_starts(relaxations, deadline)
        capped = summed and self.objectives[1:] == ("makespan_h",)
        ladder = None
        if summed and not _attained(search.known(), search.ideal[0]):
            share = 1.0 if capped and self._gap_at_ideal() else FIXING_SHARE
            self._log_gap(f"the levels get {'all' if share == 1.0 else f'{share:.0%}'} of "
                          "the time left")
            stop = None if deadline is None else time.monotonic() + share * _left(deadline)
            ladder = self.ladder(relaxations)
            if ladder is not None:
                self.lift_by_fixing(ladder, stop)
        rounds, first_round = capped, True
        while rounds and _left(deadline) > 0 and not self.search.closed():
            before = self._progress()
            self.lift_by_makespan(relaxations, deadline)
            if not first_round and self._progress() == before:
                break  # no new cap: the levels have seen these corners already
            first_round = False
            if (ladder is not None and not ladder.over and not self.search.budget_spent()
                    and _left(deadline) > 0 and self._gap_at_ideal()):
                self._log_gap("the levels go on with the time left")
                self.lift_by_fixing(ladder, deadline)
            elif not self._gap_at_ideal():
                self.lift_capped_corner(relaxations, deadline)
            # the levels' plans open new caps, their bounds leave new corners: again,
            # until a round proves and finds nothing
            rounds = self._progress() != before
        if capped and _attained(self.search.known(), self.search.ideal[0]):
            self.close_by_levels(relaxations, deadline)
        if self.tree is not None and _left(deadline) > 0 and self._worst_at_ideal():
            self._lift_tree(deadline)  # the time the rest left, where the tree lifts the gap

    def lift_by_starts(self, relaxations: Relaxations, deadline: float | None) -> None:
        """Raise the ideal f1 by the tree over the coupled tasks' starts (`StartTree`),
        from the route relaxation over every plan, with `STARTS_SHARE` of the time left,
        before the levels (which start above it): where tasks that two UAVs fly or
        Allen relations tie may start at any time, it lifts what the levels cannot
        (t25_s1: 5244 to 5350 NM in 117 s, the levels to 5288 in 400 s;
        `docs/benchmarks.md`), and where it lifts little it soon stalls
        (`STALL_PIECES`)."""
        mission = self.solver.mission
        known = [point[0] for point in self.search.known()]
        if not coupled_tasks(mission.instance) or not known or not mission.x:
            return
        self.tree = StartTree(mission, relaxations.columns, self.objectives[0],
                              self.search.ideal[0])
        self._lift_tree(None if deadline is None
                        else time.monotonic() + STARTS_SHARE * _left(deadline))

    def _lift_tree(self, deadline: float | None) -> None:
        """Raise the ideal f1 by `tree`'s halves until ``deadline``, from where it
        stopped."""
        began, pieces = time.monotonic(), self.tree.pieces
        known = min(point[0] for point in self.search.known())
        lifted = self.tree.lift(known, deadline)
        if self.tree.pieces > pieces:  # none where it had stalled or ended
            log.info("starts: %s >= %.6g over every plan (%d pieces, %.1f s)",
                     self.objectives[0], lifted, self.tree.pieces - pieces,
                     time.monotonic() - began)
        self.search.ideal[0] = max(self.search.ideal[0], lifted)

    def _progress(self) -> tuple:
        """What the certificate's rounds change: the statements, the ideal point and
        the points known."""
        return len(self.search.statements), tuple(self.search.ideal), len(self.search.known())

    def _gap_at_ideal(self) -> bool:
        """Whether the certified gap of the points known is the least f1's excess over
        the ideal f1 (`first_excess`): only the levels, or a plan of less f1, lower it,
        not the makespan caps."""
        known = self.search.known()
        gap = certified_gap(known, self.search.lower_bound_set().corners)
        return gap is not None and gap <= first_excess(known, self.search.ideal[0]) + 1e-9

    def _worst_at_ideal(self) -> bool:
        """Whether the corner that sets the certified gap (`worst_corner`) lies at the
        ideal f1: a higher ideal f1 raises it (t25_s1: the corner at the ideal distance
        and the fastest point's makespan, where the least f1's excess is less than
        the gap)."""
        known = self.search.known()
        corners = self.search.lower_bound_set().corners
        return bool(known and corners) and (
            worst_corner(known, corners)[0] <= self.search.ideal[0] * (1 + 1e-9))

    def _log_gap(self, what: str) -> None:
        """Log the certified gap, its floor at the ideal f1 and ``what`` follows."""
        known = self.search.known()
        gap = certified_gap(known, self.search.lower_bound_set().corners)
        log.info("fixing: certified gap %s, %.4g %% at the ideal %s: %s",
                 "unbounded" if gap is None else f"{100 * gap:.4g} %",
                 100 * first_excess(known, self.search.ideal[0]), self.objectives[0], what)

    def fly_routes(self, relaxations: Relaxations, bounds: dict[str, int],
                   deadline: float | None) -> tuple[float, ...] | None:
        """Keep the plan that flies the route relaxation's best integer choice of routes
        under CP ``bounds`` (`route_plan`, at most `PLAN_SECONDS`), if there is a new
        one, and return its point: at 18 tasks and more it is often shorter than the
        sweep's and the heuristic's. It counts as a sub-solve of the budget."""
        if self.search.budget_spent():
            return None
        self.search.subsolves += 1
        began = time.monotonic()
        result = route_plan(self.solver, relaxations.columns, self.objectives, bounds,
                            began + min(PLAN_SECONDS, _left(deadline)), self.search.workers)
        where = "".join(f" with {n} <= {b * self.solver.mission.unit[n]:.6g}"
                        for n, b in bounds.items())
        log.info("routes flown%s: %s (%.1f s)", where, "no plan" if result is None else
                 ", ".join(f"{n}={result.objectives[n]:.6g}" for n in self.objectives),
                 time.monotonic() - began)
        if result is None or not self.search._keep(self.search.key(result), result):
            return None
        return tuple(result.objectives[n] for n in self.objectives)

    def ladder(self, relaxations: Relaxations) -> Ladder | None:
        """The fixing levels (`mpp.cp.fixing.Ladder`) of the route relaxation's duals over
        every plan, up to `TOP_MARGIN` below the best point known (a level's plans of the
        least f1 ordered by f2 after it), or None if there are no duals, points or
        sub-solves left."""
        first = self.objectives[0]
        duals = relaxations.columns.duals.get((first, None))
        known = [point[0] for point in self.search.known()]
        if duals is None or not known or self.search.budget_spent():
            return None
        # no hint: the last level lies `TOP_MARGIN` below the best plan, so no level has it
        return Ladder(self.solver, relaxations.columns, duals, min(known), None,
                      self.search.workers, FIXING_MIN_BARRED, then=self.objectives[1:2],
                      close=TOP_MARGIN, known=self.search.ideal[0])

    def lift_by_fixing(self, ladder: Ladder, deadline: float | None) -> None:
        """Raise the ideal f1 by CP-SAT over the plans of f1 at most rising levels, with
        the pairs that the route relaxation's duals bar from them fixed and its
        Lagrangian cuts (`ladder`), until ``deadline``: where the relaxation's bound is
        within a few percent of the optimum this proves it or lifts the bound above the
        relaxation's, which the sweep's solves cannot at 18 tasks and more. Plans found
        join the points; each level counts as a sub-solve of the budget."""
        for level in ladder.climb(deadline):
            self._take(level, "over every plan")
            self.search.ideal[0] = max(self.search.ideal[0], level.bound)
            if self.search.budget_spent():
                return
        self._log_skipped(ladder, "over every plan")

    def _log_skipped(self, ladder: Ladder, where: str) -> None:
        """Log that ``ladder`` (over the plans ``where``) solved no level, if it skipped
        its first for too few pairs barred or settled."""
        if ladder.skipped is not None:
            log.info("fixing: no level %s (the first bars %d and settles %d of %d pairs)",
                     where, *ladder.skipped, len(self.solver.mission.x))

    def _take(self, level: Level, where: str) -> None:
        """Count a fixing level as a sub-solve, log it (over the plans ``where``) and
        keep its plan, if it has one."""
        self.search.subsolves += 1
        status = level.result.status
        log.info("fixing: %s >= %.6g %s (level %.6g: %s; %d of %d pairs barred, %.1f s)",
                 self.objectives[0], level.bound, where, level.most,
                 "no plan" if status == Status.INFEASIBLE else
                 "proven" if level.result.proven_stages >= 1 else "cut short",
                 level.barred, len(self.solver.mission.x), level.seconds)
        if level.result.plan is not None:
            self.search._keep(self.search.key(level.result), level.result)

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
        while _left(deadline) > 0 and not self.search.budget_spent() and not self.search.closed():
            known = self.search.known()
            corners = self.search.lower_bound_set().corners
            if not known or not corners:
                return
            worst = worst_corner(known, corners)
            caps = [cap for (_, cap), bound in self.search.statements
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
            statements = len(self.search.statements)
            if self.climb_under(relaxations, cap, deadline) and len(
                    self.search.statements) == statements:
                return  # too few pairs settled: the other caps' would be alike

    def _closing_cap(self, corner: Sequence[float]) -> float | None:
        """The cap whose statement closes the step of the front that ``corner`` lies in
        (from the slowest point no slower than the corner, or the fastest point if none
        is, to the next slower point): the sweep's cap (`cap_under`) of that next point,
        the statement a proven sweep makes there; None if there is no slower point or
        the cap is below the corner. On t18_s1 (400 s) the cap under a dominated point
        beside the corner was climbed first (29 s), then this one anyway, whose
        statement covers it (50 s)."""
        front = sorted(self.search.known_front(), key=lambda p: p[1])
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
        near = [p[1] for p in self.search.known()
                if cap < p[1] <= cap / (1 - CAP_STEP) * (1 + 1e-9)]
        return max(cap, self.cap_under(min(near))) if near else cap

    def climb_under(self, relaxations: Relaxations, cap: float, deadline: float | None,
                    duals: Duals | None = None) -> bool:
        """Climb the fixing levels of ``duals`` (by default the route relaxation's
        generation's under makespan ``cap``; a looser cap's hold too, as every plan within
        ``cap`` is within it) over the plans within ``cap`` (a bound of every level), up
        to `TOP_MARGIN` below the best point known there, until ``deadline``, from the
        least f1 proven there (`least_under`: t18_s2's ladder under a 6.36192 h cap
        climbed again the seven levels, up to 5041.61 NM, that a looser cap's had proven
        empty, below the 5050.96 NM proven under it); each level's bound is a statement
        of the cap. False if there are no such duals, or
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
        known = self.least_under(cap)
        ladder = Ladder(self.solver, relaxations.columns, duals, best, None,
                        self.search.workers, FIXING_MIN_BARRED, {"makespan_h": units},
                        then=("makespan_h",), close=TOP_MARGIN, known=known)
        if ladder.over:  # the cap's least f1 is proven within the margin already
            self.search.statements.append(((None, cap), known))
        for level in ladder.climb(deadline):
            self._take(level, f"with makespan_h <= {cap:.6g}")
            self.search.statements.append(((None, cap), level.bound))
            if self.search.budget_spent():
                break
        self._log_skipped(ladder, f"with makespan_h <= {cap:.6g}")
        return True

    def _best_under(self, cap: float) -> float:
        """The least f1 of the plans known of makespan at most ``cap`` (inf: none)."""
        return min((p[0] for p in self.search.known() if p[1] <= cap), default=math.inf)

    def least_under(self, cap: float) -> float:
        """The proven least f1 of the plans of makespan at most ``cap``: the ideal's, or
        a statement's of a cap at least as loose."""
        return max([self.search.ideal[0]] + [b for (_, c), b in self.search.statements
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
        while _left(deadline) > 0 and not self.search.budget_spent() and not self.search.closed():
            cap = cap_to_lift(self.search.known_front(), self.search.lower_bound_set().corners,
                              self.cap_under, self.caps_laddered)
            if cap is None:
                return
            if cap < self.search.ideal[1] or math.isinf(self._best_under(cap)):
                self.caps_laddered.add(cap)  # no plan is faster, or none is known: the
                continue  # levels would have no end
            looser = self._tightest_duals(relaxations, cap)
            if looser is not None:
                stop = time.monotonic() + self.capped_seconds
                self.climb_under(relaxations, cap, stop if deadline is None
                                 else min(deadline, stop), looser)
                if _attained(self.search.known(), self.least_under(cap), cap):
                    continue
            self._relax_under(relaxations, cap, deadline)
            self.climb_under(relaxations, cap, deadline)
            if not _attained(self.search.known(), self.least_under(cap), cap):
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
        self.search.statements.append(((None, cap), first))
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
        front = self.search.known_front()
        while _left(deadline) > 0:
            cap = cap_to_lift(front, self.search.lower_bound_set().corners,
                              lambda makespan: makespan * (1 - CAP_STEP), self.caps_relaxed,
                              self.futile_cap)
            if cap is None or self.search.closed():
                return
            first = self._relax_under(relaxations, cap, deadline)
            if first <= self.search.ideal[0]:
                self.futile_cap = cap
            if _attained(front, first, cap, CAP_STEP):
                continue
            units = self._cap_units(cap)
            if (point := self.fly_routes(relaxations, {"makespan_h": units}, deadline)):
                front.append(point)

    def cap_under(self, makespan: float) -> float:
        """The makespan cap just under a point's ``makespan`` hours: the real bound
        (`real_bounds`) of the sweep's CP bound under it (`bound_below`), so the gap a cap
        leaves beside its point is the sweep's tie step and the model's resolution, as
        on a proven front. The point is outside the cap in the CP model (its CP makespan
        is at least its own) and, as long as the model's resolution exceeds the route
        relaxation's rounding of a route's return (a CP unit per leg), outside it in the
        relaxation too."""
        units = math.ceil(makespan / self.solver.mission.unit["makespan_h"])
        return self.search.real_bounds((bound_below(units),))[1]


    def _cap_units(self, cap: float) -> int:
        """The CP bound on makespan that keeps every plan of makespan at most ``cap``
        hours: a plan's CP makespan is up to the resolution above it."""
        mm = self.solver.mission
        return mm.to_units("makespan_h", cap) + mm.resolution_units("makespan_h")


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


CAP_STEP = 1e-3
"""How far below a point's makespan (relative) `Certificate.lift_by_makespan` caps it, and
how near a point under a cap must be to its bound for no plan to be flown there: its
caps lift the certified gap anytime, and a step this large makes each cap's plan, and
its bound, gain on the point (on t25_s3, caps at the sweep's step, 2.4e-4 below a point,
flew plans 0.14 % faster each, and bounded the plans of its fastest point's cap by
5102.35 NM against 5114.13 with this step; one run each, within the run-to-run spread,
but nothing gained by the smaller step anytime). It leaves corners this far
from their points: the certificate closes through `Certificate.close_by_levels`, whose caps lie at
the sweep's step (`Certificate.cap_under`)."""

FIXING_MIN_BARRED = 0.4
"""`Certificate.lift_by_fixing` solves no level if the first bars fewer pairs than this
share: on the 25-task rung its first levels were proven where they barred 41-56 %
(t25_s2, in 1.2-1.6 s; t25_s1 from L, 48 %) and cut short, taking the time of what
follows, where they barred 5-37 % (t25_s1, t25_s3; above the start tree's bound 19-23 %
and 34-37 %, cut short after 133-358 s; `docs/benchmarks.md`)."""

STARTS_SHARE = 0.25
"""Share of the time left after the ideal point's flight that `Certificate.lift_by_starts`
may spend; the levels get `FIXING_SHARE` of what remains. With half, the tree took
t25_s2's 242 s for 0.7 % where the levels lift 2.9 % in 70 s; with the levels first,
they took t25_s1's 400 s to 5288 NM and left the tree 70 s, where it lifts to 5350 in
230 s (`docs/benchmarks.md`)."""

STARTS_MIN_EXCESS = 0.01
"""`Certificate.lift_by_starts` runs only where the least f1 known lies this far
(relative) above the ideal f1: closer, the levels' steps of `FIXING_STEP` close it in
seconds, where the tree's halves take seconds each and lift by the percent that the
timing across UAVs is worth (t18_s1, 0.50 % above: 24 halves in 22 s lifted nothing,
then two levels proved its least f1 in 15 s; t18_s3, 6.4 % above: 3655 to 3702 NM in
23 s; `docs/benchmarks.md`)."""

FIXING_SHARE = 0.5
"""Share of the relaxations' time left after the ideal point's flight that
`Certificate.lift_by_fixing` may spend (what follows gets the rest), unless makespan caps
follow but the certified gap is at the ideal f1, which they cannot lower: then it may
spend all of it."""
