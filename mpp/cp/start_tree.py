"""A lower bound on a summed objective by branching on the starts of coupled tasks.

The route relaxation (`mpp.cp.columns`) prices each UAV's route alone, so a task that two
UAVs fly, or that an Allen relation ties to another task, may start at a different time
in each UAV's route. At 25 tasks that missing timing across UAVs is most of the gap
between the relaxation and the best plan (docs/benchmarks.md). Branching on those tasks'
start windows, as Bredström and Rönnqvist (2008, "Combined vehicle routing and
scheduling with temporal precedence and synchronization constraints", EJOR 191(1))
branch on time windows, splits the plans into pieces whose narrower windows hold the
UAVs' routes closer to one timing: the least bound over the pieces not yet split bounds
every plan. Each piece is a `MissionModel` with its starts ``start_within`` the piece
and starts its generation from its parent's routes that still fly in it, or fly less
one task, and sorties to the tasks they leave short (`carried`), with calm duals: a
second or two where a cold one takes 15-30 s.
"""

from __future__ import annotations

import heapq
import itertools
import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field

from mpp.cp.columns import ColumnGeneration, Route, carried
from mpp.cp.model import MissionModel
from mpp.cp.relaxation import RoutingLP
from mpp.model import VEHICLE_RELATIONS, Instance

MIN_WIDTH_H = 0.1
"""A piece is not split on a task whose start it holds within this many hours: on
t25_s1 the least piece's bound stopped rising once every coupled start was within
0.3 h, and 120 more splits down to 0.14 h lifted nothing (docs/benchmarks.md)."""

STALL_PIECES = 32
"""The tree stops when this many halves in a row leave its bound where it was: where the
pieces' relaxations stay at their parents' bound, the timing across UAVs is not what the
relaxation misses; on t25_s1 the bound rose after 12-16 halves that closed the far ends
of the windows (docs/benchmarks.md)."""

OVERLAP_UNITS = 2
"""CP units the two halves of a split share: a plan's starts map to CP units within
rounding, so halves that overlap by more than it hold every plan between them."""


def coupled_tasks(instance: Instance) -> list[int]:
    """The tasks whose starts the tree splits: those without a fixed window that two UAVs
    or more fly or that an Allen relation ties to another task."""
    tied = {instance.task_index[t] for dep in instance.dependencies
            if dep.type not in VEHICLE_RELATIONS for t in (dep.a, dep.b)}
    return [t for t, task in enumerate(instance.tasks) if not task.fixed
            and (task.uavs_required > 1 or t in tied)]


@dataclass(order=True)
class Piece:
    """The plans whose coupled starts (CP units) lie ``within`` the given ranges (the
    time network narrows them to ``windows``), no cheaper than ``bound``; ``routes`` are
    the last generation's."""

    bound: float
    order: int
    within: Mapping[int, tuple[int, int]] = field(compare=False)
    windows: Mapping[int, tuple[int, int]] = field(compare=False)
    routes: list[Route] = field(compare=False)


@dataclass
class StartTree:
    """Best-first branching on the coupled starts of ``mission``, from the route
    relaxation ``columns`` of the whole mission, converged, whose bound on ``name`` is
    ``root``."""

    mission: MissionModel
    columns: ColumnGeneration
    name: str
    root: float
    pieces: int = 0
    """Pieces bounded so far (`lift`)."""
    stalled: int = 0
    """Halves bounded since the tree's bound last rose."""

    def __post_init__(self) -> None:
        self.coupled = coupled_tasks(self.mission.instance)
        self.min_width = math.ceil(MIN_WIDTH_H / self.mission.time_unit_h)
        self._order = itertools.count()
        self._open = [Piece(self.root, next(self._order), {}, self._windows(self.mission),
                            self.columns.routes)]

    def lift(self, best: float, deadline: float | None, most_pieces: float = math.inf
             ) -> float:
        """A lower bound on ``name`` over every plan, at least the root's: split the
        least open piece on the coupled task of widest window, at its middle, and bound
        each half, until ``deadline``, `most_pieces` halves, `STALL_PIECES` halves in a
        row that leave the bound where it was, or the least open piece has no task left
        to split; halves whose bound reaches ``best`` (the least value of a
        known plan) hold no plan better than it and are closed, and the bound is at most
        ``best``."""
        while self._open and self._open[0].bound < best:
            if (deadline is not None and time.monotonic() >= deadline) or (
                    self.pieces >= most_pieces or self.stalled >= STALL_PIECES):
                break
            piece = self._open[0]
            task = max(self.coupled, key=lambda t: _width(piece.windows[t]), default=None)
            if task is None or _width(piece.windows[task]) < self.min_width:
                break  # no narrower windows: the least piece's bound is the tree's
            heapq.heappop(self._open)
            low, high = piece.windows[task]
            middle = (low + high) // 2
            for half in ((low, middle + OVERLAP_UNITS), (middle, high)):
                child = self._bound({**piece.within, task: half}, piece, best, deadline)
                if child is not None:
                    heapq.heappush(self._open, child)
            rose = not self._open or self._open[0].bound > piece.bound
            self.stalled = 0 if rose else self.stalled + 2
        return min([best] + [piece.bound for piece in self._open[:1]])

    def _bound(self, within: dict[int, tuple[int, int]], parent: Piece, best: float,
               deadline: float | None) -> Piece | None:
        """The piece of ``parent``'s plans whose coupled starts lie ``within``, or None
        if it holds none, or none better than ``best``."""
        self.pieces += 1
        mission = MissionModel(self.mission.instance, self.mission.time_unit_h,
                               symmetry_breaking=False, start_within=within)
        if mission.min_diff is None:
            return None  # the windows contradict the time network
        columns = ColumnGeneration(RoutingLP(mission), [], calm=True)
        columns.routes = carried(columns, parent.routes, self.name)
        left = math.inf if deadline is None else max(0.0, deadline - time.monotonic())
        bound = columns.bound(self.name, left, floor=parent.bound, enough=best)
        if bound >= best:
            return None
        return Piece(bound, next(self._order), within, self._windows(mission), columns.routes)

    def _windows(self, mission: MissionModel) -> dict[int, tuple[int, int]]:
        """Each coupled task's earliest and latest start (CP units) in ``mission``'s
        time network."""
        diff, n = mission.min_diff, len(mission.instance.tasks)
        if diff is None:
            return {t: (0, mission.horizon) for t in self.coupled}
        return {t: (int(diff[n, t]), int(-diff[t, n])) for t in self.coupled}


def _width(window: tuple[int, int]) -> int:
    return window[1] - window[0]
