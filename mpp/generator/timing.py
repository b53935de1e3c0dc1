"""Timing the reference routes: start times, and each UAV's distance, flight time and fuel.

Tasks are timed in an order every route respects. A task starts when its last performer
can be there, plus a drawn slack; some tasks instead start exactly at an event of an
earlier task (its start, its end, or so as to end with it), which gives the Allen
relations that need equal times (meets, starts, finishes, equals). Times lie on a
1e-3 h grid and durations on a 0.05 h grid, so such equalities are exact.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

from mpp.generator.routes import DraftTask, DraftUav, spec, task_speed, topological_order

TIME_GRID_H = 1e-3
MAX_ALIGN_WAIT_H = 1.0
"""An alignment may make a UAV wait at most this long."""


@dataclass(frozen=True)
class Draws:
    """The random choices of the timing, drawn once so that re-timing repeats them."""

    delay_h: tuple[float, ...]
    """Per UAV: how long after 0 h it could depart at the earliest."""
    slack_h: tuple[float, ...]
    """Per task: extra waiting before it starts."""
    align: tuple[float | None, ...]
    """Per task: None, or which of the candidate events (as a share) it starts at."""
    profiles: dict[tuple[int, int], str]
    """``(uav, leg)`` -> profile; leg ``len(route)`` is the return."""


def draw(uavs: list[DraftUav], n_tasks: int, align_share: float, rng: random.Random) -> Draws:
    """Departure delays, slacks, alignments and flight profiles (economy mostly)."""
    delay = tuple(rng.uniform(0.0, 2.5) if rng.random() < 0.6 else 0.0 for _ in uavs)
    slack = tuple(rng.uniform(0.0, 0.6) if rng.random() < 0.35 else 0.0
                  for _ in range(n_tasks))
    align = tuple(rng.random() if rng.random() < align_share else None for _ in range(n_tasks))
    profiles = {(u, i): ("fast" if rng.random() < 0.3 else "economy")
                for u, x in enumerate(uavs) for i in range(len(x.route) + 1)}
    return Draws(delay, slack, align, profiles)


def grid_up(hours: float) -> float:
    """``hours`` rounded up to the time grid."""
    return round(math.ceil(hours / TIME_GRID_H - 1e-6) * TIME_GRID_H, 3)


def start_times(uavs: list[DraftUav], tasks: list[DraftTask], lengths: dict[int, list[float]],
                draws: Draws, tight: set[int]) -> list[float]:
    """Start time of each task; UAVs in ``tight`` get no delay, slack or alignment."""
    order = topological_order(uavs)
    if order is None:
        raise ValueError("routes with a cycle cannot be timed")
    position = {(u, t): i for u, x in enumerate(uavs) for i, t in enumerate(x.route)}
    free_at: dict[int, float] = {}
    starts = [0.0] * len(tasks)
    timed: list[int] = []
    aligned: set[int] = set()
    for t in order:
        relaxed = not (set(tasks[t].sensors) & tight)
        lower = 0.0
        for u in tasks[t].sensors:
            i = position[u, t]
            speed = spec(uavs[u].type)["profiles"][draws.profiles[u, i]]["speed_kt"]
            earliest = free_at.get(u, draws.delay_h[u] if u not in tight else 0.0)
            lower = max(lower, earliest + lengths[u][i] / speed)
        start = grid_up(lower + (draws.slack_h[t] if relaxed else 0.0))
        if relaxed and draws.align[t] is not None:
            event = _event(t, lower, draws.align[t], tasks, timed, starts)
            if event is not None:
                start = event
                aligned.add(t)
        starts[t] = start
        timed.append(t)
        for u in tasks[t].sensors:
            free_at[u] = start + tasks[t].duration_h
    _as_late_as_possible(uavs, tasks, lengths, draws, tight, order, position, aligned, starts)
    return starts


def _event(t: int, lower: float, pick: float, tasks: list[DraftTask], timed: list[int],
           starts: list[float]) -> float | None:
    """A time at or after ``lower`` (within `MAX_ALIGN_WAIT_H`) at which ``t`` can start
    together with, right after, or so as to end with an earlier task; ``pick`` in [0, 1)
    chooses. Picks below 0.3 prefer the starts of tasks as long as ``t`` (equals)."""
    duration = tasks[t].duration_h

    def near(e: float) -> bool:
        return lower <= e <= lower + MAX_ALIGN_WAIT_H

    twins = sorted({starts[a] for a in timed
                    if abs(tasks[a].duration_h - duration) < 1e-9 and near(starts[a])})
    if twins and pick < 0.3:
        return round(twins[int(pick / 0.3 * len(twins))], 3)
    events = sorted({e for a in timed for e in (
        starts[a], starts[a] + tasks[a].duration_h, starts[a] + tasks[a].duration_h - duration)
        if near(e)})
    return round(events[int(pick * len(events))], 3) if events else None


def _as_late_as_possible(uavs: list[DraftUav], tasks: list[DraftTask],
                         lengths: dict[int, list[float]], draws: Draws, tight: set[int],
                         order: list[int], position: dict[tuple[int, int], int],
                         aligned: set[int], starts: list[float]) -> None:
    """Move each task (but the aligned ones) as late as its performers' next tasks allow,
    keeping the drawn slack before them.

    Waiting in mid-route for a partner costs distance and fuel; moved to before the
    first task it is a later departure and costs nothing.
    """
    for t in reversed(order):
        if t in aligned:
            continue
        latest = math.inf
        for u in tasks[t].sensors:
            i = position[u, t]
            route = uavs[u].route
            if i + 1 < len(route):
                n = route[i + 1]
                keep = draws.slack_h[n] if not set(tasks[n].sensors) & tight else 0.0
                speed = spec(uavs[u].type)["profiles"][draws.profiles[u, i + 1]]["speed_kt"]
                latest = min(latest, starts[n] - keep - lengths[u][i + 1] / speed
                             - tasks[t].duration_h)
        if starts[t] < latest < math.inf:
            starts[t] = max(starts[t], round(
                math.floor(latest / TIME_GRID_H + 1e-6) * TIME_GRID_H, 3))


@dataclass(frozen=True)
class Totals:
    """One UAV's reference figures, computed as `mpp.evaluate` does."""

    distance_nm: float
    flight_time_h: float
    fuel_kg: float


def totals(uav: DraftUav, u: int, tasks: list[DraftTask], lengths: list[float],
           starts: list[float], profiles: dict[tuple[int, int], str]) -> Totals:
    """Distance, flight time and fuel of ``uav``'s timed route (legs, tasks, loiters)."""
    s = spec(uav.type)
    loiter = s["loiter"]
    distance = fuel = 0.0
    free_at = departure = 0.0
    for i, t in enumerate(uav.route):
        prof = s["profiles"][profiles[u, i]]
        hours = lengths[i] / prof["speed_kt"]
        if i == 0:
            departure, wait = starts[t] - hours, 0.0
        else:
            wait = max(0.0, starts[t] - free_at - hours)
        duration = tasks[t].duration_h
        distance += lengths[i] + task_speed(uav.type, tasks[t].sensors[u]) * duration
        distance += loiter["speed_kt"] * wait
        fuel += hours * prof["fuel_rate_kg_h"] + loiter["fuel_rate_kg_h"] * (duration + wait)
        free_at = starts[t] + duration
    back = s["profiles"][profiles[u, len(uav.route)]]
    hours = lengths[-1] / back["speed_kt"]
    distance += lengths[-1]
    fuel += hours * back["fuel_rate_kg_h"]
    return Totals(distance, free_at + hours - departure, fuel)


def within_limits(uavs: list[DraftUav], tasks: list[DraftTask], lengths: dict[int, list[float]],
                  draws: Draws, share: float) -> tuple[list[float], dict[int, Totals]] | None:
    """Start times and per-UAV totals with every UAV within ``share`` of its limits.

    A UAV over a limit is timed again without delay, slack or alignment (its waits moved
    before departure); None if that is not enough.
    """
    flying = [u for u, x in enumerate(uavs) if x.route]
    tight: set[int] = set()
    for _ in range(3):
        starts = start_times(uavs, tasks, lengths, draws, tight)
        figures = {u: totals(uavs[u], u, tasks, lengths[u], starts, draws.profiles)
                   for u in flying}
        over = {u for u in flying if not within(uavs[u], figures[u], share)}
        if not over:
            return starts, figures
        tight |= over
    return None


def within(uav: DraftUav, figures: Totals, share: float) -> bool:
    """Whether ``figures`` use at most ``share`` of the type's range, autonomy and fuel."""
    s = spec(uav.type)
    return (figures.distance_nm <= share * s["range_nm"]
            and figures.flight_time_h <= share * s["autonomy_h"]
            and figures.fuel_kg <= share * s["max_fuel_kg"])
