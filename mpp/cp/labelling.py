"""The least reduced cost of a UAV's routes by labelling over ng-routes: the route
relaxation's fast pricing (`mpp.cp.columns`), exact over a superset of the routes its
CP-SAT pricing searches, so that its least is a valid Lagrangian bound.

A label is a partial route from the base to a task: its cost less the duals, what it
spent of each budget (`RouteRules.budgets`), its visits, the least time since it flew
each task that another may follow by at most so long (below), and its timing as three
numbers: the earliest start ``E`` of its last task, the least time ``L`` from departure
to that start, and the latest departure ``D`` that keeps every window. Any departure d <= D
then starts the last task at max(E, d + L), so the least span of the route closed by a
return leg of least time l is max(E - d, L) + l at the latest d that the return cap
allows (Savelsbergh 1992, "The vehicle routing problem with time windows: minimizing
route duration", ORSA Journal on Computing 4(2)). Labels are extended visit by visit;
one at a task dominates another there when it is no worse in every number, has made no
more visits, its memory and its bans are subsets, and it has flown the same tasks of the
same-UAV pairs.

The memory makes the routes ng-routes (Baldacci, Mingozzi and Roberti 2011, "New route
relaxation and pricing strategies for the vehicle routing problem", Operations Research
59(5)): a route may not come back to a task it remembers, and it forgets each task once
it visits one outside the task's neighbourhood (the task and its ``NG_SIZE`` - 1 nearest).
Beside the memory, a label keeps bans that it never forgets, so that the vehicle
dependencies and the time network's order hold exactly: a visit bans its different-UAV
partners and every task the time network starts before it (``apart[a, b] > 0``: a before
b, so a visit of b bans a); a same-UAV pair's second task is owed once the first is
flown, and a route closes only with nothing owed. Where the time network lets a start
at most w after b (``apart[a, b] = -w <= 0``), a label that flew b counts the least
time since, and may visit a only within w (past w, a is banned). Left out, so that it
stays a relaxation of the CP-SAT pricing: the waits those least times leave out, and
the least differences between tasks that are not consecutive beyond that order and
those limits. The routes it returns are those
of its labels that are elementary and keep every rule (`flown_back`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from itertools import pairwise
from typing import NamedTuple

import numpy as np

from mpp.cp.model import DEPOT, longest_paths
from mpp.cp.route_rules import RESOURCES, RouteRules

NG_SIZE = 8
"""A task's neighbourhood: itself and its nearest tasks (by leg distance)."""

MAX_LABELS = 40_000
"""Labels kept at most in one pricing; beyond it the labelling gives up."""

MAX_GROWTH = 10
"""Labellings at most in one pricing, the neighbourhoods grown between them."""

LEARN_FROM = 5
"""The best routes whose cycles widen the neighbourhoods after a labelling."""

MAX_SET_LABELS = 150_000
"""Labels kept at most by `Labelling.sets`; beyond it the listing gives up (about 2 s;
t25_s1's UAV of 20 open tasks needs 111,445 labels at 0.25 % above the bound)."""

SET_BOUND_NG = NG_SIZE
"""The neighbourhoods of `Labelling.sets`' completion bound (`_Completion`)."""

MAX_TASKS = 62
"""Tasks a UAV may have at most for its labelling (memories are 64-bit sets)."""

_BLOCK = 512
"""Labels compared at once in the dominance test (memory is block x block)."""

MEMORY, BANNED, PAIRS, OWED = range(4)
"""A label's bit sets of positions (columns of its masks): the ng-memory; the tasks it
may never visit (`Labelling.bans`); the tasks of same-UAV pairs it has flown; those it
owes (the partners of these, not yet flown)."""


class Priced(NamedTuple):
    """A labelling's answer: the least reduced cost over the ng-routes (at most 0: not
    flying costs nothing), and the elementary routes that keep every rule, of negative
    reduced cost, best first: (tasks in order, as positions; reduced cost; least
    return)."""

    least: float
    routes: list[tuple[tuple[int, ...], float, int]]


class Labelling:
    """UAV ``rules.u``'s ng-route labelling; its arrays are built once, the costs are
    given per call. With an ``ng_size`` of at least its tasks it is elementary (every
    task remembers every other), as `sets` needs."""

    def __init__(self, rules: RouteRules, ng_size: int | None = None) -> None:
        self.rules = rules
        self.ng_size = NG_SIZE if ng_size is None else ng_size
        m = len(rules.tasks)
        size = self.size = m + 1
        least = np.zeros((size, size), dtype=np.int64)
        arc = np.zeros((size, size), dtype=bool)
        for (i, j), value in rules.least.items():
            if i != DEPOT and j != DEPOT:
                value = max(value, rules.apart.get((i - 1, j - 1), value))
                if value + rules.apart.get((j - 1, i - 1), -value) > 0:
                    continue  # j's start cannot follow i's by that much
            least[i, j], arc[i, j] = value, True
        for k in rules.barred:
            arc[k + 1, :] = arc[:, k + 1] = False
        self.least, self.arc = least, arc
        self.early = np.array([0, *rules.early], dtype=np.int64)
        self.late = np.array([rules.horizon, *rules.late], dtype=np.int64)
        spend = np.zeros((len(rules.budgets), size, size), dtype=np.int64)
        for r, budget in enumerate(rules.budgets):
            for (i, j), value in budget.legs.items():
                spend[r, i, j] = value + (budget.tasks[j - 1] if j != DEPOT else 0)
        self.spend = spend
        self.most = np.array([b.most for b in rules.budgets], dtype=np.int64)
        self.spent = slice(4, 4 + len(self.most))
        """The keys' columns of the budgets spent; the least times since follow."""
        self._neighbourhoods()
        self._dependencies()
        self._limits()

    def _limits(self) -> None:
        """The tasks that another may follow by at most some time: ``since[j]`` the
        column of node j among them (-1 if none), ``within[j, c]`` the most time from
        that task's start to node j's (infinity if no limit), and per column the
        tasks so limited (``limited``, a bit set) and their largest limit (``reach``):
        past it, they are banned and the column is no longer counted."""
        pairs = [(a, b, -least) for (a, b), least in self.rules.apart.items() if least <= 0]
        sources = sorted({b for _, b, _ in pairs})
        self.since = np.full(self.size, -1, dtype=np.int64)
        self.since[[b + 1 for b in sources]] = np.arange(len(sources))
        self.within = np.full((self.size, len(sources)), np.inf)
        self.limited = np.zeros(len(sources), dtype=np.int64)
        for a, b, most in pairs:
            c = self.since[b + 1]
            self.within[a + 1, c] = min(self.within[a + 1, c], most)
            self.limited[c] |= 1 << a
        self.reach = np.where(np.isinf(self.within), -np.inf, self.within).max(axis=0, initial=0)

    def _dependencies(self) -> None:
        """Per node, as bit sets of positions: ``bans``, the tasks a visit rules out for
        good (its different-UAV partners, the tasks the time network starts before it,
        and itself if it is in a same-UAV pair); ``owes``, its same-UAV partners; and
        ``paired``, itself if it is in a same-UAV pair."""
        rules, size = self.rules, self.size
        self.bans = np.zeros(size, dtype=np.int64)
        self.owes = np.zeros(size, dtype=np.int64)
        self.paired = np.zeros(size, dtype=np.int64)
        for a, b in rules.exclusive:
            self.bans[a + 1] |= 1 << b
            self.bans[b + 1] |= 1 << a
        for (a, b), least in rules.apart.items():
            if least > 0:  # b starts after a: once b is flown, a cannot follow
                self.bans[b + 1] |= 1 << a
        for a, b in rules.together:
            self.owes[a + 1] |= 1 << b
            self.owes[b + 1] |= 1 << a
            for k in (a, b):
                self.bans[k + 1] |= 1 << k
                self.paired[k + 1] = 1 << k

    def _neighbourhoods(self) -> None:
        """Each task's neighbourhood as a bit set of positions (``near[j]`` for node j):
        itself and its ``ng_size`` - 1 nearest tasks by leg distance."""
        self.near = self._nearest(self.ng_size)

    def _nearest(self, count: int) -> np.ndarray:
        """Per node, the bit set of its task's ``count`` nearest tasks by leg distance,
        itself first (0 for the base)."""
        size = self.size
        gap = np.full((size, size), np.inf)
        for (i, j), value in self.rules.budgets[RESOURCES.index("distance_nm")].legs.items():
            gap[i, j] = value
        gap = np.minimum(gap, gap.T)[1:, 1:]
        np.fill_diagonal(gap, -np.inf)  # a task is first in its own neighbourhood
        near = np.zeros(size, dtype=np.int64)
        for k, row in enumerate(gap):
            for t in np.argsort(row, kind="stable")[:count]:
                near[k + 1] |= 1 << int(t)
        return near

    def _learn(self, path: Sequence[int]) -> bool:
        """Widen the neighbourhoods so that no route repeats a cycle of ``path`` (every
        task between two visits of t remembers t: Roberti and Mingozzi 2014, "Dynamic
        ng-path relaxation for the delivery man problem", Transportation Science 48(3));
        whether any grew."""
        grew = False
        for a, t in enumerate(path):
            if t in path[a + 1:]:
                b = path.index(t, a + 1)
                for v in path[a + 1:b]:
                    grew |= not (self.near[v + 1] >> t) & 1
                    self.near[v + 1] |= 1 << t
        return grew

    def price(self, legs: Mapping[tuple[int, int], float], tasks: Sequence[float],
              back_by: int | None = None, deadline: float = math.inf) -> Priced | None:
        """The least reduced cost of the routes back by ``back_by`` CP units (if given)
        where leg (i, j) costs ``legs[i, j]`` and visiting the k-th task ``tasks[k]``
        (its cost less its dual); None if the labels outgrow `MAX_LABELS` or the
        ``deadline`` (`time.monotonic`) comes first. While the least is a route with a
        cycle, the neighbourhoods grow and the labelling runs again (at most
        `MAX_GROWTH` times)."""
        cost, back = self._costs(legs, tasks), self._back(back_by)
        to_go = self._to_go(cost)
        for _ in range(MAX_GROWTH):
            labelled = self._label(cost, to_go, back, deadline)
            if labelled is None:
                return None
            least, paths = labelled
            if not paths or len(set(paths[0][0])) == len(paths[0][0]) or not any(
                    [self._learn(path) for path, _, _ in paths[:LEARN_FROM]]):
                break
        routes, seen = [], set()
        for path, rc, _ in paths:
            tasks_flown = frozenset(path)
            if len(tasks_flown) == len(path) and tasks_flown not in seen:
                home = flown_back(self.rules, path, back)
                if home is not None:
                    seen.add(tasks_flown)
                    routes.append((tuple(path), rc, home))
        return Priced(least, routes)

    def sets(self, legs: Mapping[tuple[int, int], float], tasks: Sequence[float],
             threshold: float, back_by: int | None = None,
             max_labels: int = MAX_SET_LABELS) -> dict[int, float] | None:
        """Every set of tasks (a bit set of positions) that a route back by ``back_by``
        CP units (if given) flies at a reduced cost at most ``threshold`` (legs and tasks
        costed as in `price`), with the least such; None if the labels outgrow
        ``max_labels``. The labelling must be elementary (``ng_size``), and a label
        dominates another only where both have flown the same tasks: so each set is
        priced over every route that flies it."""
        size = self.size
        cost, back = self._costs(legs, tasks), self._back(back_by)
        room = threshold + 1e-6 * (1 + abs(threshold))
        to_go = self._to_go(cost)
        # what a label has used of each limit, and the limits: the budgets, the least
        # return (from the start of its last task, E) and the span (from departure, L)
        arcs = np.isfinite(cost)
        uses = np.concatenate([self.spend, self.least[None], self.least[None]])
        limits = np.array([*self.most, back, self.rules.span])
        completion = _Completion(cost, self._nearest(SET_BOUND_NG),
                                 np.where(arcs[None], uses, np.inf), limits)
        used = [*range(self.spent.start, self.spent.stop), 1, 2]  # the keys' columns
        nodes, keys, masks = self._first(cost, to_go[size - 2], room)
        least: dict[int, float] = {}
        total = 0
        for visits in range(1, size):
            near = keys[:, 0] + completion.least(nodes, masks[:, MEMORY], size - 1 - visits,
                                                 keys[:, used]) < room
            nodes, keys, masks = _same_set_dominant(nodes[near], keys[near], masks[near])
            total += len(nodes)
            if total > max_labels:
                return None
            _, closed = self._close(nodes, keys, masks, cost, back, room)
            for k, rc, _ in closed:
                flown = int(masks[k, MEMORY])
                least[flown] = min(rc, least.get(flown, math.inf))
            if visits == size - 1 or not len(nodes):
                break
            nodes, keys, masks, _ = self._extend(nodes, keys, masks, cost,
                                                 to_go[size - 2 - visits], 0, room)
        return least

    def _costs(self, legs: Mapping[tuple[int, int], float], tasks: Sequence[float]
               ) -> np.ndarray:
        """``cost[i, j]``: leg (i, j) and the task at j (infinite where no arc)."""
        cost = np.full((self.size, self.size), np.inf)
        for (i, j), value in legs.items():
            if self.arc[i, j]:
                cost[i, j] = value + (tasks[j - 1] if j != DEPOT else 0.0)
        return cost

    def _back(self, back_by: int | None) -> int:
        """The latest return: ``back_by`` if given, within the horizon."""
        return self.rules.horizon if back_by is None else min(self.rules.horizon, back_by)

    def _label(self, cost: np.ndarray, to_go: np.ndarray, back: int, deadline: float
               ) -> tuple[float, list[tuple[list[int], float, int]]] | None:
        """One labelling: the least reduced cost over the ng-routes back by ``back``,
        and those of negative reduced cost, best first (positions in order, reduced
        cost, least return); None if the labels outgrow `MAX_LABELS` or the
        ``deadline`` comes first."""
        size = self.size
        nodes, keys, masks = self._first(cost, to_go[size - 2])
        parent = np.full(len(nodes), -1, dtype=np.int64)
        history: list[tuple[np.ndarray, np.ndarray]] = []  # per level: nodes, parents
        kept = {j: np.empty((0, keys.shape[1])) for j in range(1, size)}
        kept_masks = {j: np.empty((0, 4), dtype=np.int64) for j in range(1, size)}
        best, found, total, offset = 0.0, [], 0, 0
        for visits in range(1, size):
            dominant = self._dominant(nodes, keys, masks, parent, kept, kept_masks, deadline)
            if dominant is None:
                return None
            nodes, keys, masks, parent = dominant
            total += len(nodes)
            if total > MAX_LABELS:
                return None
            history.append((nodes, parent))
            least, closed = self._close(nodes, keys, masks, cost, back)
            best = min(best, least)
            found += [(offset + k, rc, home) for k, rc, home in closed]
            if visits == size - 1 or not len(nodes):
                break
            nodes, keys, masks, parent = self._extend(nodes, keys, masks, cost,
                                                      to_go[size - 2 - visits], offset)
            offset += len(history[-1][0])
        node_of = np.concatenate([h[0] for h in history])
        parent_of = np.concatenate([h[1] for h in history])
        paths = []
        for label, rc, home in sorted(found, key=lambda f: f[1]):
            path = []
            while label >= 0:
                path.append(int(node_of[label]) - 1)
                label = int(parent_of[label])
            paths.append((path[::-1], rc, home))
        return best, paths

    def _first(self, cost: np.ndarray, to_go: np.ndarray, room: float = 0.0
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The labels of one visit (a label: node, keys (cost, E, L, -D, spent...,
        least times since), masks) where the windows, budgets and masks allow and the
        bound ``to_go`` leaves a reduced cost below ``room`` possible."""
        first = np.flatnonzero(self.arc[DEPOT, 1:]) + 1
        masks, alive = self._visit(np.zeros((len(first), 4), dtype=np.int64), first)
        lo = self.least[DEPOT, first]
        since = np.full((len(first), self.within.shape[1]), -np.inf)  # nothing flown yet
        masks, since, timely = self._timed(masks, since, first)
        alive &= timely
        keys = np.column_stack([cost[DEPOT, first], np.maximum(self.early[first], lo), lo,
                                lo - self.late[first], self.spend[:, DEPOT, first].T, since])
        ok = alive & (keys[:, 1] <= self.late[first]) & (
            keys[:, self.spent] <= self.most).all(axis=1) & (keys[:, 0] + to_go[first] < room)
        return first[ok], keys[ok], masks[ok]

    def _to_go(self, cost: np.ndarray) -> np.ndarray:
        """``to_go[r, j]``: the least cost from task j back to the base with at most r
        more visits, every rule but the legs' left out (a bound for pruning)."""
        rows = [cost[:, DEPOT].copy()]
        for _ in range(self.size - 2):
            rows.append(np.minimum(rows[-1], (cost + rows[-1][None, :]).min(axis=1)))
        return np.array(rows)

    def _close(self, nodes: np.ndarray, keys: np.ndarray, masks: np.ndarray, cost: np.ndarray,
               back: int, room: float = 0.0) -> tuple[float, list[tuple[int, float, int]]]:
        """The least reduced cost of the labels' routes closed by a return leg (those that
        owe no task), and the closed routes of reduced cost below ``room``: (label,
        reduced cost, least return)."""
        home = self.least[nodes, DEPOT]
        e, span_least, latest = keys[:, 1] + home, keys[:, 2] + home, -keys[:, 3]
        # the departure that keeps the span: at least e - span; the return cap: at most
        depart = np.maximum(0, e - self.rules.span)
        ok = self.arc[nodes, DEPOT] & (span_least <= self.rules.span) & (e <= back) & (
            depart <= np.minimum(latest, back - span_least)) & (
            (keys[:, self.spent] + self.spend[:, nodes, DEPOT].T) <= self.most).all(axis=1) & (
            masks[:, OWED] == 0)
        rc = keys[:, 0] + cost[nodes, DEPOT]
        ok &= rc < room
        returns = np.maximum(e, depart + span_least)
        closed = [(int(k), float(rc[k]), int(returns[k])) for k in np.flatnonzero(ok)]
        return (float(rc[ok].min()) if ok.any() else 0.0), closed

    def _visit(self, masks: np.ndarray, j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The masks of labels with ``masks`` once they visit nodes ``j``, and which of
        the visits are allowed: j neither remembered nor banned (`_timed` drops those
        that then owe a banned task)."""
        allowed = (((masks[:, MEMORY] | masks[:, BANNED]) >> (j - 1)) & 1) == 0
        new = np.empty_like(masks)
        new[:, MEMORY] = (masks[:, MEMORY] & self.near[j]) | np.left_shift(1, j - 1)
        new[:, BANNED] = masks[:, BANNED] | self.bans[j]
        new[:, PAIRS] = masks[:, PAIRS] | self.paired[j]
        new[:, OWED] = (masks[:, OWED] | self.owes[j]) & ~new[:, PAIRS]
        return new, allowed

    def _timed(self, masks: np.ndarray, since: np.ndarray, j: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The masks and least times ``since`` of labels that just flew nodes ``j``
        (j's own time 0; a time past its reach banning its limited tasks and counted
        no more), updated in place, and which labels owe no banned task."""
        rows = np.flatnonzero(self.since[j] >= 0)
        since[rows, self.since[j[rows]]] = 0.0
        for c in np.flatnonzero((since > self.reach).any(axis=0)):
            late = since[:, c] > self.reach[c]
            masks[late, BANNED] |= self.limited[c]
            since[late, c] = -np.inf
        return masks, since, (masks[:, OWED] & masks[:, BANNED]) == 0

    def _extend(self, nodes: np.ndarray, keys: np.ndarray, masks: np.ndarray,
                cost: np.ndarray, to_go: np.ndarray, offset: int, room: float = 0.0
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Every label one visit further, where the legs, windows, budgets and masks
        allow and the bound ``to_go`` leaves a reduced cost below ``room`` possible."""
        label, j = np.nonzero(self.arc[nodes, :])
        j_ok = j != DEPOT
        label, j = label[j_ok], j[j_ok]
        masks, allowed = self._visit(masks[label], j)
        label, j, masks = label[allowed], j[allowed], masks[allowed]
        i = nodes[label]
        step = self.least[i, j]
        old = keys[label]
        e = np.maximum(self.early[j], old[:, 1] + step)
        span_least = old[:, 2] + step
        minus_latest = np.maximum(old[:, 3], span_least - self.late[j])
        spent = old[:, self.spent] + self.spend[:, i, j].T
        since = old[:, self.spent.stop:] + step[:, None]
        value = old[:, 0] + cost[i, j]
        ok = (e <= self.late[j]) & (spent <= self.most).all(axis=1) & (
            since <= self.within[j]).all(axis=1) & (value + to_go[j] < room)
        j, label, masks, since = j[ok], label[ok], masks[ok], since[ok]
        masks, since, timely = self._timed(masks, since, j)
        new = np.column_stack([value[ok], e[ok], span_least[ok], minus_latest[ok], spent[ok],
                               since])[timely]
        return j[timely], new, masks[timely], offset + label[timely]

    def _dominant(self, nodes: np.ndarray, keys: np.ndarray, masks: np.ndarray,
                  parent: np.ndarray, kept: dict[int, np.ndarray],
                  kept_masks: dict[int, np.ndarray], deadline: float
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
        """The new labels no other label dominates (a kept one, or a new one before it in
        lexicographic order, which is all that can), added to ``kept``; None if the
        ``deadline`` comes first."""
        order = np.lexsort((*masks.T[::-1], *keys.T[::-1], nodes))
        nodes, keys, masks, parent = nodes[order], keys[order], masks[order], parent[order]
        alive = np.ones(len(nodes), dtype=bool)
        bounds = np.searchsorted(nodes, np.arange(self.size + 1))
        for j in range(1, self.size):
            a, b = bounds[j], bounds[j + 1]
            if a == b:
                continue
            for lo in range(a, b, _BLOCK):  # each block against the kept, then itself
                if time.monotonic() > deadline:
                    return None
                hi = min(b, lo + _BLOCK)
                live = lo + np.flatnonzero(~_dominated(keys[lo:hi], masks[lo:hi], kept[j],
                                                       kept_masks[j]))
                k, km = keys[live], masks[live]
                over = _dominance(k, km, k, km) & np.tri(len(live), k=-1, dtype=bool).T
                live = live[~over.any(axis=0)]
                alive[lo:hi] = False
                alive[live] = True
                kept[j] = np.concatenate([kept[j], keys[live]])
                kept_masks[j] = np.concatenate([kept_masks[j], masks[live]])
        return nodes[alive], keys[alive], masks[alive], parent[alive]


class _Completion:
    """``least``: the least cost from a task back to the base over the ng-routes of at
    most r more visits (neighbourhoods ``near``, as in `Labelling`; from a label's
    memory there), r also bounded by what the label has left of each limit: a visit
    uses at least the least that any arc into a task uses (``uses[row, i, j]``,
    infinite where no arc), each task visited once, and the return the least of any
    (against ``limits[row]``). It bounds the elementary labels of `Labelling.sets` far
    tighter than `Labelling._to_go`, whose walks may repeat a cycle and ignore the
    limits: an ng-route may not come back to a task it remembers."""

    def __init__(self, cost: np.ndarray, near: np.ndarray, uses: np.ndarray,
                 limits: np.ndarray) -> None:
        size = len(cost)
        entering = np.sort(uses[:, :, 1:].min(axis=1), axis=1)  # [row, k-th least visit]
        self.spent = np.concatenate([np.zeros((len(uses), 1)), np.cumsum(entering, axis=1)], 1)
        self.room = limits - uses[:, 1:, DEPOT].min(axis=1, initial=np.inf)
        width = max((bin(int(b)).count("1") for b in near[1:]), default=0)
        self.members = np.full((size, width), 63, dtype=np.int64)  # 63: never a position
        for j in range(1, size):
            own = [p for p in range(size - 1) if near[j] >> p & 1]
            self.members[j, :len(own)] = own
        states = np.arange(1 << width, dtype=np.int64)
        remembered = np.zeros((size, len(states)), dtype=np.int64)  # positions per state
        for b in range(width):
            remembered |= ((states >> b) & 1)[None, :] << self.members[:, b][:, None]
        moves = []  # per task node: where its states go on a visit of each next task
        for j in range(1, size):
            nxt = np.flatnonzero(np.isfinite(cost[j, 1:])) + 1
            after = (remembered[j][None, :] & near[nxt][:, None]) | (1 << (nxt - 1))[:, None]
            blocked = ((remembered[j][None, :] >> (nxt - 1)[:, None]) & 1) == 1
            moves.append((nxt, self._state(nxt[:, None], after), blocked))
        home = np.repeat(cost[:, DEPOT][:, None], len(states), axis=1)
        tables = [home]
        for _ in range(size - 2):
            table = home.copy()
            for j, (nxt, state, blocked) in enumerate(moves, start=1):
                if len(nxt):
                    via = cost[j, nxt][:, None] + tables[-1][nxt[:, None], state]
                    table[j] = np.minimum(table[j], np.where(blocked, np.inf, via).min(axis=0))
            tables.append(table)
        self.near, self.tables = near, np.array(tables)

    def _state(self, nodes: np.ndarray, remembered: np.ndarray) -> np.ndarray:
        """The state at ``nodes`` that remembers the positions of ``remembered`` (bit
        sets within their neighbourhoods)."""
        members = self.members[nodes]
        return (((remembered[..., None] >> members) & 1) << np.arange(members.shape[-1])).sum(-1)

    def least(self, nodes: np.ndarray, memory: np.ndarray, visits: int, used: np.ndarray
              ) -> np.ndarray:
        """The bound for labels at ``nodes`` that remember the positions ``memory``
        and have ``used`` [label, row] of the limits, with at most ``visits`` more
        (infinite where a label cannot come back)."""
        fits = np.stack([np.searchsorted(spent, room - u, side="right") - 1
                         for spent, room, u in zip(self.spent, self.room, used.T, strict=True)])
        most = np.minimum(visits, fits.min(axis=0, initial=visits))
        bound = self.tables[np.maximum(most, 0), nodes,
                            self._state(nodes, memory & self.near[nodes])]
        return np.where(most < 0, np.inf, bound)


def _same_set_dominant(nodes: np.ndarray, keys: np.ndarray, masks: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The labels that no other at the same node with the same memory dominates (one
    before it in lexicographic order, which is all that can): each label against those
    d places after it in its group, for d = 1, 2, ... while a group is that long."""
    order = np.lexsort((*keys.T[::-1], masks[:, MEMORY], nodes))
    nodes, keys, masks = nodes[order], keys[order], masks[order]
    fresh = np.r_[True, (nodes[1:] != nodes[:-1]) | (masks[1:, MEMORY] != masks[:-1, MEMORY])]
    starts = np.flatnonzero(fresh)
    ends = np.r_[starts[1:], len(nodes)]
    end = np.repeat(ends, ends - starts)  # each label's group end
    alive = np.ones(len(nodes), dtype=bool)
    a = np.arange(len(nodes))
    for d in range(1, int((ends - starts).max(initial=1))):
        a = a[a + d < end[a]]
        b = a + d
        alive[b[_dominates(keys[a], masks[a], keys[b], masks[b])]] = False
    return nodes[alive], keys[alive], masks[alive]


def _dominates(keys: np.ndarray, masks: np.ndarray, other: np.ndarray,
               other_masks: np.ndarray) -> np.ndarray:
    """Whether each label (``keys``, ``masks``) dominates its counterpart of ``other``
    (the arrays broadcast over their leading axes): no worse in every key, its memory
    and bans subsets of the other's, and the same paired tasks flown (so it owes the
    same)."""
    over = masks[..., PAIRS] == other_masks[..., PAIRS]
    for c in (MEMORY, BANNED):
        over &= (masks[..., c] & ~other_masks[..., c]) == 0
    for c in range(keys.shape[-1]):
        over &= keys[..., c] <= other[..., c]
    return over


def _dominance(keys: np.ndarray, masks: np.ndarray, other: np.ndarray,
               other_masks: np.ndarray) -> np.ndarray:
    """``over[a, b]``: label a (``keys``, ``masks``) dominates label b of ``other``
    (`_dominates`)."""
    return _dominates(keys[:, None], masks[:, None], other[None], other_masks[None])


def _dominated(keys: np.ndarray, masks: np.ndarray, kept: np.ndarray,
               kept_masks: np.ndarray) -> np.ndarray:
    """Which labels (``keys``, ``masks``) some ``kept`` label dominates: `_BLOCK` kept
    labels at a time against the labels none has dominated yet (2.4 times as fast as
    all at once on t25_s1's labellings, whose arrays outgrow the caches)."""
    dominated = np.zeros(len(keys), dtype=bool)
    open_ = np.arange(len(keys))
    for lo in range(0, len(kept), _BLOCK):
        if not len(open_):
            break
        hit = _dominance(kept[lo:lo + _BLOCK], kept_masks[lo:lo + _BLOCK],
                         keys[open_], masks[open_]).any(axis=0)
        dominated[open_[hit]] = True
        open_ = open_[~hit]
    return dominated


def flown_back(rules: RouteRules, path: Sequence[int], back_by: int | None = None
               ) -> int | None:
    """The least return of the route flying the tasks at positions ``path`` in that
    order under every one of ``rules``' timing and vehicle rules (budgets aside), or
    None if it breaks one; back by ``back_by`` CP units if given."""
    visited = set(path)
    if any((a in visited) != (b in visited) for a, b in rules.together) or any(
            a in visited and b in visited for a, b in rules.exclusive) or (
            visited & rules.barred):
        return None
    k = len(path)
    origin, depart, home = 0, 1, k + 2  # the starts are 2 .. k + 1
    edges = [(origin, depart, 0), (depart, home, 0), (home, depart, -rules.span),
             (home, origin, -(rules.horizon if back_by is None else back_by))]
    nodes = [DEPOT, *(p + 1 for p in path), DEPOT]
    for step, (i, j) in enumerate(pairwise(nodes)):
        if (i, j) not in rules.least:
            return None
        edges.append((1 + step, 2 + step, rules.least[i, j]))
    for s, p in enumerate(path):
        edges += [(origin, 2 + s, rules.early[p]), (2 + s, origin, -rules.late[p])]
        for r, q in enumerate(path):
            if (p, q) in rules.apart:
                edges.append((2 + s, 2 + r, rules.apart[p, q]))
    timing = longest_paths(k + 3, edges)
    return None if timing is None else int(timing[origin, home])
