"""CP-SAT neighbourhoods of a plan, aimed at the corners of a lower bound set.

A neighbourhood frees a few UAVs of a plan and keeps every other UAV's tasks and legs;
CP-SAT then re-plans the freed UAVs (their tasks may move among them) and re-times every
route, hinted with the plan (large-neighbourhood search over a CP model: Shaw 1998,
"Using constraint programming and local search methods to solve vehicle routing
problems", CP). It times multi-UAV tasks and Allen relations across routes together,
which the ruin-and-recreate search of `mpp.heuristic` only does one insertion at a time:
from that search's best plan of t25_s1 (5532 NM), three freed UAVs of ten gave 5505 NM
in 4 s and 5487 NM in 100 s (`docs/benchmarks.md`, "CP-SAT neighbourhoods").

`close_gap` points the neighbourhoods at a front's certificate: again and again, the
corner of the lower bound set farthest from the front (the one that sets the certified
gap g), the point nearest it, and one neighbourhood of that point's plan that lowers the
objective in which the point exceeds the corner most, the others held in the box where
a plan would lower the gap there (at most g above the corner, relative) or at the
point's values if they are above it; a plan found is kept when it is nearer the corner
than its start and no known point is as good everywhere.
"""

from __future__ import annotations

import logging
import random
import time
from collections.abc import Sequence
from dataclasses import dataclass

from ortools.sat.python import cp_model

from mpp.cp.model import MissionModel
from mpp.cp.solve import Result, Solver
from mpp.cp.symmetry import canonical
from mpp.front import covers, dominates, excess
from mpp.model import Plan

log = logging.getLogger("mpp.mobb")  # the certificate's progress (`mpp.mobb.certificate`)

FREED_UAVS = 3
"""Flying UAVs a neighbourhood frees (`docs/benchmarks.md`: three beat four at 25 tasks)."""

IDLE_CHANCE = 0.3
"""Chance that a neighbourhood frees one idle UAV too, so that a route can be added."""

NEIGHBOURHOOD_SECONDS = 3.0
"""CP-SAT's time for one neighbourhood."""

MIN_SECONDS = 0.2
"""No neighbourhood is solved with less time than this."""

STARTS = 2
"""Points that take turns as the start while the farthest corner's nearest gains
nothing: the nearest, then the next nearest to it."""


@dataclass(frozen=True)
class Neighbourhood:
    """The plans that keep, outside the ``free`` UAVs, a plan's (task, UAV) pairs
    ``assigned`` and its ``legs`` (UAV, from node, to node, profile); a `Restriction`."""

    free: frozenset[int]
    assigned: frozenset[tuple[int, int]]
    legs: frozenset[tuple[int, int, int, str]]

    def apply(self, mission: MissionModel, model: cp_model.CpModel) -> None:
        for (t, u), x in mission.x.items():
            if u not in self.free:
                model.add(x == int((t, u) in self.assigned))
        for arc in mission.arcs:
            if arc.u not in self.free:
                model.add(arc.literal == int((arc.u, arc.i, arc.j, arc.profile) in self.legs))


def neighbourhood(solver: Solver, plan: Plan, rng: random.Random) -> Neighbourhood:
    """`FREED_UAVS` of ``plan``'s flying UAVs at random, and an idle one with
    `IDLE_CHANCE`; UAVs numbered as the model orders interchangeable ones, as its hint
    (`mpp.cp.symmetry`)."""
    inst, mm = solver.instance, solver.mission
    if mm.symmetry_breaking:
        plan = canonical(inst, plan)
    assigned = solver.pairs(plan)
    flying = sorted({u for _, u in assigned})
    idle = [u for u in range(len(inst.uavs)) if u not in flying]
    free = set(rng.sample(flying, min(FREED_UAVS, len(flying))))
    if idle and rng.random() < IDLE_CHANCE:
        free.add(rng.choice(idle))
    return Neighbourhood(frozenset(free), assigned, frozenset(solver.legs(plan)))


def close_gap(solver: Solver, objectives: Sequence[str],
              front: Sequence[tuple[tuple[float, ...], Plan]],
              corners: Sequence[Sequence[float]], deadline: float, seed: int = 0,
              workers: int | None = None) -> list[Result]:
    """The plans that neighbourhoods aimed at ``corners`` find until ``deadline``
    (`time.monotonic`) from ``front`` (points on ``objectives``, with their plans): each
    solve starts from the point nearest the farthest corner (or, after a solve that
    gained nothing, the next of the `STARTS` nearest), lowers the objective in which it
    exceeds that corner most and holds each other one at most the gap above the corner
    (or at the start's value, if higher). Ends early
    when every corner has a point at or below it. Each solve's limit leaves room for the
    most any solve of ``solver`` has overrun its limit (`Solver.overrun`)."""
    if not front:
        return []
    mm = solver.mission
    rng = random.Random(seed)
    known = list(front)
    found: list[Result] = []
    solves, idle, began = 0, 0, time.monotonic()
    gap, worst = _farthest(known, corners)
    first = gap
    while worst is not None and gap > 0:
        limit = min(NEIGHBOURHOOD_SECONDS, deadline - time.monotonic() - solver.overrun)
        if limit < MIN_SECONDS:
            break
        near = sorted(known, key=lambda entry: excess(entry[0], worst))
        values, plan = near[idle % min(STARTS, len(near))]
        i = max(range(len(objectives)),
                key=lambda k: excess(values[k:k + 1], worst[k:k + 1]))
        bounds = {n: mm.to_units(n, max(v + mm.resolution(n), c + gap * abs(c)))
                  for k, (n, v, c) in enumerate(zip(objectives, values, worst, strict=True))
                  if k != i}
        result = solver.solve((objectives[i],), bounds,
                              restriction=neighbourhood(solver, plan, rng), hint=plan,
                              complete_hint=True, workers=workers, time_limit=limit)
        solves, idle = solves + 1, idle + 1
        point = None if result.plan is None else tuple(result.objectives[n] for n in objectives)
        if point is not None and excess(point, worst) < excess(values, worst) and not any(
                covers(p, point) for p, _ in known):
            found.append(result)
            known = [(p, q) for p, q in known if not dominates(point, p)] + [(point, result.plan)]
            gap, worst = _farthest(known, corners)
            idle = 0
            log.info("neighbourhood: %s; certified gap %.4g %%", ", ".join(
                f"{n}={v:.6g}" for n, v in zip(objectives, point, strict=True)), 100 * gap)
    log.info("neighbourhoods: %d solves, %d plans, certified gap %.4g %% -> %.4g %% (%.1f s)",
             solves, len(found), 100 * first, 100 * gap, time.monotonic() - began)
    return found


def _farthest(front: Sequence[tuple[tuple[float, ...], Plan]],
              corners: Sequence[Sequence[float]]) -> tuple[float, Sequence[float] | None]:
    """The corner farthest from its nearest point of ``front`` (by `excess`), and that
    excess: the certified gap (-1 and no corner if there is none)."""
    best: tuple[float, Sequence[float] | None] = (-1.0, None)
    for c in corners:
        gap = min(excess(p, c) for p, _ in front)
        if gap > best[0]:
            best = (gap, c)
    return best
