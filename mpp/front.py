"""Pareto fronts: the `Front` type every solver returns and the non-dominance filter."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from mpp.model import FrozenMap, Plan


def dominates(a: Sequence[float], b: Sequence[float]) -> bool:
    """Whether ``a`` is no worse than ``b`` everywhere and better somewhere (minimising)."""
    return all(x <= y for x, y in zip(a, b, strict=True)) and any(
        x < y for x, y in zip(a, b, strict=True))


def nondominated(points: Sequence[Sequence[float]], tolerance: float | None = None
                 ) -> list[int]:
    """Indices of the non-dominated points, one per distinct vector, sorted by vector.

    With a relative ``tolerance``, a point is also dropped when another is within the
    tolerance of it everywhere and better by more than it somewhere: the two differ
    only by rounding where they tie, so the better one stands for both.
    """
    order = sorted(range(len(points)), key=lambda i: tuple(points[i]))
    kept: list[int] = []
    for i in order:
        p = tuple(points[i])
        if kept and tuple(points[kept[-1]]) == p:
            continue
        if not any(dominates(points[k], p) for k in kept):
            kept.append(i)
    if tolerance is None:
        return kept

    def beats(a: Sequence[float], b: Sequence[float]) -> bool:
        tol = [tolerance * max(1.0, abs(y)) for y in b]
        return all(x <= y + t for x, y, t in zip(a, b, tol, strict=True)) and any(
            x < y - t for x, y, t in zip(a, b, tol, strict=True))

    return [i for i in kept if not any(beats(points[k], points[i]) for k in kept if k != i)]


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

    @classmethod
    def from_plans(cls, instance: str, objectives: Sequence[str], method: str, exact: bool,
                   evaluated: Sequence[tuple[Mapping[str, float], Plan]],
                   stats: Mapping[str, Any] | None = None,
                   tolerance: float | None = None, seconds: float = 0.0) -> Front:
        """The front of ``(objectives, plan)`` pairs: dominated and repeated ones dropped
        (see `nondominated` for ``tolerance``)."""
        vectors = [tuple(float(obj[n]) for n in objectives) for obj, _ in evaluated]
        keep = nondominated(vectors, tolerance)
        return cls(instance, tuple(objectives), method, exact,
                   tuple(vectors[i] for i in keep), tuple(evaluated[i][1] for i in keep),
                   FrozenMap(stats or {}), seconds)
