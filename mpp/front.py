"""Pareto fronts: the `Front` type every solver returns and the non-dominance filter."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from mpp.model import FrozenMap, Plan

FLOAT_NOISE = 1e-9
"""Relative differences below this are rounding in summed objectives, not trade-offs."""


def covers(a: Sequence[float], b: Sequence[float]) -> bool:
    """Whether ``a`` is no worse than ``b`` everywhere (weak dominance, minimising),
    differences under `FLOAT_NOISE` relative counting as none."""
    return all(x <= y + FLOAT_NOISE * max(1.0, abs(y)) for x, y in zip(a, b, strict=True))


def dominates(a: Sequence[float], b: Sequence[float]) -> bool:
    """Whether ``a`` is no worse than ``b`` everywhere and better somewhere (minimising),
    differences under `FLOAT_NOISE` relative counting as none."""
    return covers(a, b) and any(x < y - FLOAT_NOISE * max(1.0, abs(y))
                                for x, y in zip(a, b, strict=True))


def excess(p: Sequence[float], c: Sequence[float]) -> float:
    """The least e with p_i <= c_i + e |c_i| for every i: how far point ``p`` is above a
    reference ``c`` (a lower bound set's corner), relative; infinite where p exceeds a
    coordinate c_i <= 0."""
    worst = 0.0
    for a, b in zip(p, c, strict=True):
        if a <= b:
            continue
        if b <= 0:
            return float("inf")
        worst = max(worst, (a - b) / b)
    return worst


def nondominated(points: Sequence[Sequence[float]]) -> list[int]:
    """Indices of the non-dominated points, one per distinct vector, sorted by vector."""
    order = sorted(range(len(points)), key=lambda i: tuple(points[i]))
    kept: list[int] = []
    for i in order:
        p = tuple(points[i])
        if kept and not dominates(p, points[kept[-1]]) and not dominates(
                points[kept[-1]], p) and all(
                abs(x - y) <= FLOAT_NOISE * max(1.0, abs(y))
                for x, y in zip(p, points[kept[-1]], strict=True)):
            continue  # the same vector up to float noise
        if not any(dominates(points[k], p) for k in kept):
            kept.append(i)
    return kept


@dataclass(frozen=True)
class Front:
    """Non-dominated plans of an instance on some objectives (``mpp-front/1``).

    ``exact`` claims every Pareto-optimal point is here (up to the solver's resolution).
    """

    instance: str
    objectives: tuple[str, ...]
    method: str
    exact: bool
    points: tuple[tuple[float, ...], ...]
    plans: tuple[Plan, ...]
    stats: Mapping[str, Any] = field(default_factory=FrozenMap)
    """What the run did (sub-solves, generations, ...): deterministic for a given seed, so
    that a front file is byte-identical from run to run."""
    seconds: float = 0.0
    """Wall-clock time of the run; reported, not written to the front file."""

    def __len__(self) -> int:
        return len(self.points)

    def provenance(self) -> tuple[str, ...]:
        """Which method found each point: ``stats["provenance"]`` when a front merges
        methods (an anytime exact front completed by the heuristic), else ``method``."""
        given = self.stats.get("provenance")
        return tuple(given) if given else (self.method,) * len(self.points)

    @classmethod
    def from_plans(cls, instance: str, objectives: Sequence[str], method: str, exact: bool,
                   evaluated: Sequence[tuple[Mapping[str, float], Plan]],
                   stats: Mapping[str, Any] | None = None,
                   seconds: float = 0.0) -> Front:
        """The front of ``(objectives, plan)`` pairs: dominated and repeated ones dropped."""
        vectors = [tuple(float(obj[n]) for n in objectives) for obj, _ in evaluated]
        keep = nondominated(vectors)
        return cls(instance, tuple(objectives), method, exact,
                   tuple(vectors[i] for i in keep), tuple(evaluated[i][1] for i in keep),
                   FrozenMap(stats or {}), seconds)
