"""Regret insertion of tasks into UAV routes.

Each unassigned task's cheapest feasible position is kept per UAV. The task whose best
UAV beats its next best by the most (regret-k, Potvin and Rousseau 1993) is inserted
first, at its cheapest position; a task with a single option goes before any other.

A position is screened in constant time against the current timing: the task must be
reachable before its latest start (``Routes.latest``: fixed windows and Allen relations),
the task after it must stay reachable before its own, and the UAV's flight time,
distance and fuel, grown by the estimated change, must stay about within its limits.
The chosen position is then verified: the routes are timed anew (temporal network),
every UAV's limits and a GCS assignment (coverage, types, capacities) are checked, and
the next option is tried if any fails. Costs are a weighted sum of how much each
objective grows (`Weights`).
"""

from __future__ import annotations

import math
import random
from collections.abc import Iterable
from dataclasses import dataclass

from mpp.heuristic.routes import Routes

SLACK_H = 1e-7
"""Timing slack of the screening test, in hours."""
LIMIT_SLACK = 0.1
"""The screening lets a UAV's estimated flight time, distance and fuel exceed its limits
by this share: the estimate ignores how the right shift moves its other tasks."""


@dataclass(frozen=True)
class Weights:
    """Cost of one unit of each objective's growth (already divided by its scale)."""

    distance_nm: float = 0.0
    fuel_kg: float = 0.0
    flight_time_h: float = 0.0
    cost: float = 0.0
    makespan_h: float = 0.0
    uavs: float = 0.0


@dataclass(frozen=True, slots=True)
class Option:
    """Where task t could go: UAV ``u``, position ``pos``, leg profile, and its cost."""

    cost: float
    u: int
    pos: int
    profile: int


def allowed_uavs(routes: Routes, t: int) -> list[int]:
    """UAVs that may join task t now: capable, not on it yet, true to its ``same_uav``
    / ``diff_uav`` partners already assigned, and able to fly its unassigned single-UAV
    ``same_uav`` partners too."""
    tb = routes.tables
    crew = routes.crew
    out = [u for u in tb.capable[t] if u not in crew[t]]
    for p in tb.diff_uav[t]:
        out = [u for u in out if u not in crew[p]]
    for p in tb.same_uav[t]:
        if crew[p]:
            out = [u for u in out if u in crew[p]]
        elif tb.required[p] == 1:
            out = [u for u in out if u in tb.capable[p]]
    return out


def best_option(routes: Routes, t: int, u: int, w: Weights, default: int, *,
                screen_limits: bool = True) -> Option | None:
    """The cheapest screened position of task t in UAV u's route, or None."""
    tb = routes.tables
    seq = routes.seq[u]
    early, late = routes.earliest, routes.latest
    length, entry, exit_, tau = tb.length, tb.entry, tb.exit, tb.tau
    profiles = tb.profiles[u]
    order = [*range(min(default, len(profiles) - 1), len(profiles)),
             *range(min(default, len(profiles) - 1) - 1, -1, -1)]
    v_loiter, r_loiter = tb.loiter[u]
    ret_speed = profiles[routes.return_profile[u]][1]
    cost_h = tb.cost_per_h[u]
    e_t, l_t, tau_t = early[t], late[t], tau[t]
    _, _, used_h, used_nm, used_kg = routes.figures[u]
    max_h, max_nm, max_kg = ((x * (1 + LIMIT_SLACK) if screen_limits else math.inf)
                             for x in tb.limits[u])
    task_nm, base = tb.task_nm[t, u], tb.base[u]
    best: Option | None = None
    for pos in range(len(seq) + 1):
        prev = seq[pos - 1] if pos else -1
        nxt = seq[pos] if pos < len(seq) else -1
        here = exit_[prev] if prev >= 0 else base
        free = early[prev] + tau[prev] if prev >= 0 else 0.0
        there = entry[nxt] if nxt >= 0 else base
        old_nm = length[here][there]
        if nxt >= 0:
            nxt_speed = profiles[routes.leg_profile[nxt, u]][1]
            old_h = old_nm / nxt_speed
            old_arrival = early[nxt]
        else:
            nxt_speed = ret_speed
            old_h = old_nm / ret_speed
            old_arrival = free + old_h if seq else 0.0
        in_nm, out_nm = length[here][entry[t]], length[exit_[t]][there]
        if math.isinf(in_nm) or math.isinf(out_nm):
            continue
        for k in order:
            _, speed, rate = profiles[k]
            in_h = in_nm / speed
            arrive = free + in_h
            start = max(e_t, arrive)
            if start > l_t + SLACK_H:
                continue
            out_h = out_nm / nxt_speed
            pushed = start + tau_t + out_h
            if nxt >= 0 and pushed > late[nxt] + SLACK_H:
                continue
            wait = start - arrive
            hours = in_h + tau_t + out_h - old_h + wait
            nm = in_nm + task_nm + out_nm - old_nm + v_loiter * wait
            kg = in_h * rate + r_loiter * (tau_t + wait) + (out_h - old_h) * rate
            if used_h + hours > max_h or used_nm + nm > max_nm or used_kg + kg > max_kg:
                continue
            delay = max(0.0, pushed - old_arrival)
            cost = (w.distance_nm * nm + w.fuel_kg * kg + w.flight_time_h * hours
                    + w.cost * cost_h * hours + w.makespan_h * delay
                    + (w.uavs if not seq else 0.0))
            if best is None or cost < best.cost:
                best = Option(cost, u, pos, k)
            break
    return best


class Inserter:
    """Regret-k insertion of the unassigned tasks of a `Routes`, in place."""

    def __init__(self, weights: Weights, default_profile: int, *, regret: int = 3,
                 noise: float = 0.0, rng: random.Random | None = None,
                 tries: int = 6) -> None:
        self.weights = weights
        self.default = default_profile
        self.regret = regret
        self.noise = noise
        self.rng = rng or random.Random(0)
        self.tries = tries

    def options(self, routes: Routes, t: int, uavs: Iterable[int], *,
                screen_limits: bool = True) -> dict[int, Option]:
        out = {}
        for u in uavs:
            opt = best_option(routes, t, u, self.weights, self.default,
                              screen_limits=screen_limits)
            if opt is not None:
                out[u] = opt
        return out

    def run(self, routes: Routes) -> list[int]:
        """Insert every unassigned task it can; returns the tasks left out."""
        required = routes.tables.required
        pending = routes.unassigned()
        cache = {t: self.options(routes, t, allowed_uavs(routes, t)) for t in pending}
        failed: list[int] = []
        while pending:
            t = max(pending, key=lambda t: self._priority(cache[t]))
            if not self._place(routes, t, cache):
                pending.remove(t)
                failed.append(t)
                continue
            changed = routes.crew[t][-1]
            pending = [s for s in pending if len(routes.crew[s]) < required[s]]
            for s in pending:
                if routes.crew[s] and changed in routes.crew[s]:  # joined just now
                    cache[s] = self.options(routes, s, allowed_uavs(routes, s))
                    continue
                allowed = allowed_uavs(routes, s)
                opts = {u: o for u, o in cache[s].items() if u in allowed and u != changed}
                if changed in allowed:
                    opt = best_option(routes, s, changed, self.weights, self.default)
                    if opt is not None:
                        opts[changed] = opt
                cache[s] = opts
        return failed

    def _priority(self, opts: dict[int, Option]) -> tuple[float, float]:
        """Larger first: tasks with one option, then by regret, then cheapest."""
        if not opts:
            return (math.inf, 0.0)
        costs = sorted(o.cost for o in opts.values())
        if len(costs) == 1:
            return (math.inf, -costs[0])
        regret = self._noisy(sum(c - costs[0] for c in costs[1:self.regret]))
        return (regret, -costs[0])

    def _noisy(self, value: float) -> float:
        return value * (1.0 + self.noise * self.rng.random()) if self.noise else value

    def _place(self, routes: Routes, t: int, cache: dict[int, dict[int, Option]]) -> bool:
        """Insert t at its cheapest option that verifies (costs scaled by a random factor
        up to ``1 + noise``): the first ``tries`` options, then all of them, refreshed
        and without the limit screening (an estimate that may reject a feasible one)."""
        tried: set[Option] = set()
        for attempt in range(2):
            opts = sorted(cache[t].values(), key=lambda o: (self._noisy(o.cost), o.u, o.pos))
            for opt in opts[: self.tries] if attempt == 0 else opts:
                if opt not in tried and verify_insert(routes, t, opt):
                    if self._partners_follow(routes, t, opt.u):
                        return True
                    routes.withdraw(t, opt.u)
                    routes.retime()
                tried.add(opt)
            if attempt == 0:
                cache[t] = self.options(routes, t, allowed_uavs(routes, t),
                                        screen_limits=False)
        return False


    def _partners_follow(self, routes: Routes, t: int, u: int) -> bool:
        """Insert t's unplaced single-UAV ``same_uav`` partners into u too (a task bound
        to a full route could never be placed later); False, with them undone, if one
        does not fit."""
        placed: list[int] = []
        for p in routes.tables.same_uav[t]:
            if routes.crew[p] or routes.tables.required[p] != 1:
                continue
            opt = best_option(routes, p, u, self.weights, self.default)
            if opt is None or not verify_insert(routes, p, opt):
                for q in placed:
                    routes.withdraw(q, u)
                routes.retime()
                return False
            placed.append(p)
        return True


def verify_insert(routes: Routes, t: int, opt: Option) -> bool:
    """Insert t as ``opt`` if the routes stay timeable, within limits and with a GCS
    assignment; otherwise leave ``routes`` as it was and return False."""
    saved = routes.earliest, routes.latest, routes.start, routes.figures
    routes.insert(t, opt.u, opt.pos, opt.profile)
    if routes.retime() and all(routes.within_limits(u) for u, s in enumerate(routes.seq)
                               if s) and routes.gcs_choice() is not None:
        return True
    routes.withdraw(t, opt.u)
    routes.earliest, routes.latest, routes.start, routes.figures = saved
    return False
