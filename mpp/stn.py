"""Simple temporal networks: difference constraints ``x[j] - x[i] >= c`` over task starts.

`earliest` returns the componentwise-least solution with every ``x >= 0`` (longest paths
from a zero origin, Bellman-Ford), or None when the constraints contradict each other.
"""

from __future__ import annotations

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
        dist = [0.0] * (n + 1)  # index n is the origin
        edges = [(n if i == ORIGIN else i, n if j == ORIGIN else j, c) for i, j, c in self.edges]
        for _ in range(n + 2):
            changed = False
            for i, j, c in edges:
                if dist[i] + c > dist[j] + tolerance:
                    dist[j] = dist[i] + c
                    changed = True
            if not changed:
                break
        else:
            return None
        if dist[n] > tolerance:
            return None
        return [d - dist[n] for d in dist[:n]]

    def latest(self, upper: list[float], tolerance: float = 1e-9) -> list[float]:
        """The greatest solution with ``x <= upper`` (``inf`` for no bound), assuming one
        exists (e.g. ``upper`` taken from `earliest` on some points)."""
        n = self.size
        late = [*upper, 0.0]  # index n is the origin, fixed at 0
        edges = [(n if i == ORIGIN else i, n if j == ORIGIN else j, c) for i, j, c in self.edges]
        for _ in range(n + 2):
            changed = False
            for i, j, c in edges:
                if i != n and late[j] - c < late[i] - tolerance:
                    late[i] = late[j] - c
                    changed = True
            if not changed:
                break
        return late[:n]
