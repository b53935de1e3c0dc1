"""The search region of a multi-objective enumeration and its lower bound set.

Points are tuples of CP integer objective values (minimised), `INF` for "no bound".

*Search region.* After points N are found, any undiscovered non-dominated point lies
in ``C(u) = {z : z < u}`` for some *local upper bound* u of N (Klamroth, Lacour and
Vanderpooten 2015, "On the representation of the search region in multi-objective
optimization", EJOR 245). `split` is their update by one new point, with redundant
bounds removed by pairwise comparison.

*Lower bound set.* Every finished sub-solve says "every plan with f_i <= b_i (i >= 2)
has f_1 >= LB". `LowerBoundSet` keeps the minimal corners that such statements, and
the ideal point, leave for plans (in the objectives' own units); `certified_gap` and
`point_bound` read guarantees off them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence

import numpy as np

from mpp.front import excess

INF = 2**62
"""An unbounded coordinate of a local upper bound."""

Vector = tuple[int, ...]

TIE_TOLERANCE = 1e-4
"""Relative step of the epsilon bound below a point (`bound_below`)."""


def bound_below(value: int) -> int:
    """The epsilon bound under a point's CP value. A point skipped by the step is
    within 1e-4 relative of the point that set the bound and no better in the earlier
    objectives (that point was optimal for them): it is represented within MODEL.md's
    1e-3 tolerance, and the loop does not walk a near-continuum of such points."""
    return value - max(1, int(TIE_TOLERANCE * abs(value)))


def inside(z: Sequence[int], u: Sequence[int]) -> bool:
    """Whether z lies strictly below u in every objective (z in C(u))."""
    return all(a < b for a, b in zip(z, u, strict=True))


def weakly_below(a: Sequence[float], b: Sequence[float]) -> bool:
    """Whether a <= b in every objective."""
    return all(x <= y for x, y in zip(a, b, strict=True))


def split(bounds: Iterable[Vector], z: Vector) -> list[Vector]:
    """The local upper bounds after the new point ``z``: each bound u with z in C(u)
    gives way to its children (u with u_j lowered to z_j); a child below another bound
    describes part of that bound's box only, so it is dropped."""
    bounds = list(bounds)
    kept = [u for u in bounds if not inside(z, u)]
    children = [u[:j] + (z[j],) + u[j + 1:] for u in bounds if inside(z, u)
                for j in range(len(z))]
    pool = kept + children
    out = list(kept)
    for c in dict.fromkeys(children):
        if not any(v != c and weakly_below(c, v) for v in pool):
            out.append(c)
    return out


class LowerBoundSet:
    """Minimal corners under which no undiscovered plan lies, in real objective units.

    Starts at the ideal point's lower bounds; `cut` adds one sub-solve's statement.
    Every plan z of the mission satisfies z >= c (componentwise) for some corner c.
    """

    def __init__(self, ideal: Sequence[float]) -> None:
        self.corners: list[tuple[float, ...]] = [tuple(ideal)]

    def cut(self, bounds: Sequence[float | None], first_lower: float) -> None:
        """Add "every plan with f_i <= bounds[i] (i >= 1; None = no bound) has
        f_0 >= first_lower": a corner inside that region is lifted in f_0, or moved
        just past one of the bounds."""
        out: list[tuple[float, ...]] = []
        for c in self.corners:
            if c[0] >= first_lower or any(b is not None and c[i] > b
                                          for i, b in enumerate(bounds) if i > 0):
                out.append(c)
                continue
            if first_lower != float("inf"):  # an infeasible region leaves no plan in it
                out.append((first_lower,) + c[1:])
            out += [c[:i] + (b,) + c[i + 1:] for i, b in enumerate(bounds)
                    if i > 0 and b is not None]
        self.corners = _minimal(out)


def certified_gap(front: Sequence[Sequence[float]], corners: Sequence[Sequence[float]]
                  ) -> float | None:
    """The guaranteed gap of ``front`` against a lower bound set's ``corners``: the least
    e such that every plan z has a point p of ``front`` with p_i <= z_i + e |z_i| for
    every objective i (the multiplicative epsilon-indicator, taken at the corners).
    None when unbounded: a corner has a zero coordinate the front does not reach."""
    value = max((min((excess(p, c) for p in front), default=float("inf"))
                 for c in corners), default=0.0)
    return None if value == float("inf") else value


def beaten(point: Sequence[float], corners: Sequence[Sequence[float]], margin: float
           ) -> bool:
    """Whether the lower bound set leaves room for a plan that dominates ``point`` by
    more than ``margin`` (relative) in some objective: a corner no worse than it
    everywhere (up to 1e-6 relative rounding) and more than ``margin`` below it
    somewhere."""
    return any(all(c <= p + 1e-6 * abs(p) for c, p in zip(corner, point, strict=True))
               and any(c < p - margin * abs(p) for c, p in zip(corner, point, strict=True))
               for corner in corners)


MODEL_RESOLUTION = 1e-3
"""MODEL.md: `exact: true` holds up to the solver's resolution, at most 1e-3 relative."""

CLOSED_GAP = 5e-4
"""A front whose certified gap is at most this is exact (`closed_points`): every plan of
the mission is within it of a returned point in every objective, half the 1e-3 relative
resolution that MODEL.md lets `exact: true` claim, and no plan beats a returned point by
more than that resolution. A proven sweep's corners, and the makespan caps' beside their
points, leave the tie step and the model's resolution, about 1e-4 to 3e-4."""


def closed_points(points: Sequence[Sequence[float]], corners: Sequence[Sequence[float]]
                  ) -> list[Sequence[float]] | None:
    """The ``points`` that no plan beats by more than `MODEL_RESOLUTION` (`beaten`), if
    their certified gap is at most `CLOSED_GAP`: then they are an exact front. None
    otherwise."""
    kept = [p for p in points if not beaten(p, corners, MODEL_RESOLUTION)]
    gap = certified_gap(kept, corners)
    return kept if gap is not None and gap <= CLOSED_GAP else None


def worst_corner(front: Sequence[Sequence[float]], corners: Sequence[Sequence[float]]
                 ) -> Sequence[float]:
    """The corner that sets the certified gap of ``front`` (both non-empty): the one
    farthest from its nearest point."""
    return max(corners, key=lambda c: min(excess(p, c) for p in front))


def first_excess(front: Sequence[Sequence[float]], ideal_first: float) -> float:
    """The least f1 of ``front`` over the ideal ``ideal_first``, relative: a floor of the
    certified gap that no statement "every plan with f2 <= b has f1 >= LB" lowers (each
    leaves a corner at the ideal f1 above b); only a higher ideal f1, or a point of less
    f1, does."""
    if not front or ideal_first <= 0:
        return 0.0
    return max(0.0, min(p[0] for p in front) / ideal_first - 1)


def cap_to_lift(front: Sequence[Sequence[float]], corners: Sequence[Sequence[float]],
                cap_under: Callable[[float], float], tried: Iterable[float] = (),
                below: float = math.inf) -> float | None:
    """Two objectives: the cap b < ``below`` on f2, other than those ``tried``, for
    which a statement "every plan with f2 <= b has f1 >= LB" is expected to lower the
    certified gap the most, or None when no cap is left that could lift the corner that
    sets it.

    The caps lie just under a point's f2 (``cap_under``), above that corner's. LB is
    predicted as the least f1 of the front's points under the cap, less the relative gap
    between the front's least f1 and the corners' (the relaxation is expected to be
    about as far below each part of the front as below its end); the corner splits into
    (LB, its f2) and (its f1, b), and the cap whose worse part is nearest the front is
    chosen."""
    if not front or not corners:
        return None
    worst = worst_corner(front, corners)
    shortfall = first_excess(front, min(c[0] for c in corners))

    def expected(cap: float) -> float:
        under = [p[0] for p in front if p[1] <= cap]
        lifted = max(worst[0], min(under, default=worst[0]) / (1 + shortfall))
        return max(min(excess(p, c) for p in front)
                   for c in ((lifted, worst[1]), (worst[0], cap)))

    caps = sorted({cap for cap in (cap_under(p[1]) for p in front) if worst[1] < cap < below}
                  - set(tried))
    return min(caps, key=expected, default=None)


def point_bound(point: Sequence[float], corners: Sequence[Sequence[float]]) -> float:
    """The least first objective a plan can have while no worse than ``point`` in the
    others (the proven lower bound behind that point)."""
    return min([point[0], *(c[0] for c in corners
                            if all(x <= y for x, y in zip(c[1:], point[1:], strict=True)))])


def _minimal(corners: list[tuple[float, ...]]) -> list[tuple[float, ...]]:
    """The corners no other corner lies weakly below (one copy of each, in order)."""
    unique = list(dict.fromkeys(corners))
    if len(unique) < 2:
        return unique
    array = np.array(unique, dtype=float)
    below = (array[:, None, :] <= array[None, :, :]).all(axis=2)  # [d, c]: d <= c
    np.fill_diagonal(below, False)
    return [c for c, covered in zip(unique, below.any(axis=0), strict=True) if not covered]
