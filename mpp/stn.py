"""Simple temporal networks: difference constraints ``x[j] - x[i] >= c`` over task starts.

`earliest` returns the componentwise-least solution with every ``x >= 0`` (longest paths
from a zero origin, Bellman-Ford), or None when the constraints contradict each other.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

ORIGIN = -1
"""The node fixed at time 0: ``x[j] - x[ORIGIN] >= c`` is the lower bound ``x[j] >= c``."""


@dataclass
class Network:
    """Difference constraints over ``size`` time points."""

    size: int
    edges: list[tuple[int, int, float]] = field(default_factory=list)

    def at_least(self, j: int, i: int, c: float) -> None:
        """Require ``x[j] - x[i] >= c`` (``i`` may be `ORIGIN`)."""
        self.edges.append((i, j, c))

    def at_most(self, j: int, i: int, c: float) -> None:
        """Require ``x[j] - x[i] <= c``."""
        self.edges.append((j, i, -c))

    def equal(self, j: int, i: int, c: float) -> None:
        """Require ``x[j] - x[i] == c``."""
        self.at_least(j, i, c)
        self.at_most(j, i, c)

    def earliest(self, tolerance: float = 1e-9) -> list[float] | None:
        """The least solution with all points >= 0, or None if there is none."""
        n = self.size
        out: list[list[tuple[int, float]]] = [[] for _ in range(n + 1)]  # n: the origin
        for i, j, c in self.edges:
            out[n if i == ORIGIN else i].append((n if j == ORIGIN else j, c))
        dist = _relax(out, [0.0] * (n + 1), tolerance, n + 1)
        if dist is None or dist[n] > tolerance:
            return None
        return [d - dist[n] for d in dist[:n]]

    def latest(self, upper: list[float], tolerance: float = 1e-9) -> list[float]:
        """The greatest solution with ``x <= upper`` (``inf`` for no bound), assuming one
        exists (e.g. ``upper`` taken from `earliest` on some points)."""
        n = self.size
        into: list[list[tuple[int, float]]] = [[] for _ in range(n + 1)]
        for i, j, c in self.edges:
            if i != ORIGIN:  # the origin stays at 0
                into[n if j == ORIGIN else j].append((i, c))
        late = _relax(into, [-u for u in upper] + [0.0], tolerance, n + 1)
        assert late is not None, "latest() needs a consistent network"
        return [-v for v in late[:n]]


def _relax(arcs: list[list[tuple[int, float]]], dist: list[float], tolerance: float,
           limit: int) -> list[float] | None:
    """Longest paths from ``dist`` by label correcting (a FIFO queue of changed nodes):
    ``dist[j] >= dist[i] + c`` along every arc ``i -> (j, c)``; None when a node is
    improved more than ``limit`` times (a positive cycle)."""
    queue = deque(range(len(dist)))
    queued = [True] * len(dist)
    rounds = [0] * len(dist)
    while queue:
        i = queue.popleft()
        queued[i] = False
        here = dist[i]
        for j, c in arcs[i]:
            value = here + c
            if value > dist[j] + tolerance:
                dist[j] = value
                if not queued[j]:
                    rounds[j] += 1
                    if rounds[j] > limit:
                        return None
                    queue.append(j)
                    queued[j] = True
    return dist
