"""The recommended plan of a front: its knee.

Definition (Das 1999, "On characterizing the 'knee' of the Pareto curve based on
Normal-Boundary Intersection", Struct. Optim. 18:107-115; used as the knee measure by
Deb & Gupta 2011, Eng. Optim. 43(11), and by KnEA, Zhang, Tian & Jin 2015): normalise
each objective to [0, 1] by the front's ideal and nadir; take the hyperplane through
the extreme points (each the best point on one objective; Das's convex hull of
individual minima); the knee is the point farthest from it on the ideal's side.

Where no point lies strictly on the ideal's side (a straight or concave front, two
points, any front whose extremes are its only trade-offs) the front has no knee and
the recommendation is the point nearest the ideal in normalised objectives (the
compromise). One point is its own recommendation. Ties go to the earlier point (a
front is sorted by its first objective, so the one best on it).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mpp.errors import MppError
from mpp.front import Front

TOLERANCE = 1e-9
"""Normalised distances below this count as zero (on the hyperplane)."""


@dataclass(frozen=True, slots=True)
class Recommendation:
    """The recommended point of a front and why, in one line."""

    index: int
    knee: bool
    """Whether it is a knee (False: the compromise nearest the ideal, or the only point)."""
    distance: float
    """Its normalised distance from the extremes' hyperplane (knee) or from the ideal."""
    reason: str


def recommend(front: Front | Sequence[Sequence[float]]) -> int:
    """The index of the recommended point of ``front``: its knee (module docstring).

    Raises
    ------
    MppError
        If the front is empty.
    """
    return recommendation(front).index


def recommendation(front: Front | Sequence[Sequence[float]]) -> Recommendation:
    """`recommend` with the reason: which rule picked the point and by how much."""
    points = np.asarray(front.points if isinstance(front, Front) else front, dtype=float)
    if points.size == 0:
        raise MppError("the front is empty: no plan to recommend")
    points = points.reshape(len(points), -1)
    if len(points) == 1:
        return Recommendation(0, False, 0.0, "the only plan of the front")
    ideal, nadir = points.min(axis=0), points.max(axis=0)
    varying = nadir - ideal > TOLERANCE * np.maximum(1.0, np.abs(nadir))
    norm = (points[:, varying] - ideal[varying]) / (nadir - ideal)[varying]
    if norm.shape[1] >= 2:
        weights = _hyperplane(norm)
        distance = (1.0 - norm @ weights) / np.linalg.norm(weights)
        best = int(np.argmax(distance))
        if distance[best] > TOLERANCE:
            return Recommendation(
                best, True, float(distance[best]),
                f"knee: farthest from the hyperplane through the extreme points "
                f"({distance[best]:.3f} of the normalised range; Das 1999)")
    nearest = np.linalg.norm(norm, axis=1)
    best = int(np.argmin(nearest))
    if np.sum(nearest <= nearest[best] + TOLERANCE) > 1:
        return Recommendation(
            best, False, float(nearest[best]),
            "no knee, and the plans nearest the ideal tie: the first of them (the best on "
            "the first objective)")
    return Recommendation(
        best, False, float(nearest[best]),
        f"no knee (no point beyond the hyperplane through the extreme points): the "
        f"compromise nearest the ideal ({nearest[best]:.3f} normalised)")


def _hyperplane(norm: np.ndarray) -> np.ndarray:
    """Weights ``w`` of the hyperplane ``w . f = 1`` through the extreme points of the
    normalised front (each the best on one objective, ties to the least sum of the
    others); ``w = 1`` (the plane ``sum f = 1``) when they do not span one facing the
    ideal (repeated or degenerate extremes)."""
    m = norm.shape[1]
    extremes = np.array([norm[np.lexsort((norm.sum(axis=1), norm[:, j]))[0]]
                         for j in range(m)])
    try:
        weights = np.linalg.solve(extremes, np.ones(m))
    except np.linalg.LinAlgError:
        return np.ones(m)
    if not np.all(np.isfinite(weights)) or np.any(weights <= 0):
        return np.ones(m)
    return weights
