"""Quality indicators of approximate fronts: exact hypervolume and the hypervolume gap.

All objectives are minimised. `hypervolume` uses moocore when it is installed (exact, in
C) and an exact slicing algorithm of its own otherwise; both agree (tests check them on
hand-computed values).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

try:  # moocore is optional: fast exact hypervolume in C
    import moocore as _moocore
except ImportError:  # pragma: no cover - exercised only without moocore
    _moocore = None

REFERENCE = 1.1
"""The reference point in every normalised coordinate (MODEL.md)."""

Points = np.ndarray | Sequence[Sequence[float]]


def _as_points(points: Points, m: int | None = None) -> np.ndarray:
    """``points`` as a float ``(n, m)`` array (``(0, m)`` when empty)."""
    arr = np.asarray(points, dtype=float)
    if arr.size == 0:
        return np.zeros((0, m or 0))
    if arr.ndim != 2:
        raise ValueError(f"points must be a 2-D array (n points x m objectives), not {arr.shape}")
    if m is not None and arr.shape[1] != m:
        raise ValueError(f"points have {arr.shape[1]} objectives, expected {m}")
    return arr


def hypervolume(points: Points, reference: Sequence[float], *,
                use_moocore: bool = True) -> float:
    """The exact volume dominated by ``points`` and bounded by ``reference`` (minimising).

    Points that do not strictly dominate the reference point contribute nothing.
    """
    ref = np.asarray(reference, dtype=float).ravel()
    pts = _as_points(points, len(ref))
    pts = pts[np.all(pts < ref, axis=1)]
    if len(pts) == 0:
        return 0.0
    if use_moocore and _moocore is not None:
        return float(_moocore.hypervolume(pts, ref=ref))
    return _hv_slicing(pts, ref)


def _hv_slicing(pts: np.ndarray, ref: np.ndarray) -> float:
    """Exact hypervolume by slicing along the last objective (HSO); 2-D by a sweep."""
    m = pts.shape[1]
    if m == 1:
        return float(ref[0] - pts[:, 0].min())
    if m == 2:
        order = np.lexsort((pts[:, 1], pts[:, 0]))
        volume, best_y = 0.0, ref[1]
        for x, y in pts[order]:
            if y < best_y:
                volume += (ref[0] - x) * (best_y - y)
                best_y = y
        return float(volume)
    pts = pts[np.argsort(pts[:, -1], kind="stable")]
    volume = 0.0
    for i in range(len(pts)):
        upper = pts[i + 1, -1] if i + 1 < len(pts) else ref[-1]
        depth = upper - pts[i, -1]
        if depth > 0:
            volume += depth * _hv_slicing(pts[: i + 1, :-1], ref[:-1])
    return float(volume)


def normalise(points: Points, exact: Points) -> np.ndarray:
    """``points`` scaled so that the exact front's ideal is 0 and its nadir 1.

    An objective on which the exact front has zero range is scaled by 1.
    """
    ex = _as_points(exact)
    if len(ex) == 0:
        raise ValueError("the exact front is empty")
    pts = _as_points(points, ex.shape[1])
    ideal, nadir = ex.min(axis=0), ex.max(axis=0)
    scale = np.where(nadir - ideal > 0, nadir - ideal, 1.0)
    return (pts - ideal) / scale


def hypervolume_gap(approx: Points, exact: Points) -> float:
    """MODEL.md's gap ``(HV(P*) - HV(A)) / HV(P*)`` of ``approx`` A to ``exact`` P*.

    Both are ``(n, m)`` objective vectors (minimised), normalised by P*'s ideal and nadir
    (zero range counts as 1), with the reference point 1.1 in every coordinate; points of
    A beyond the reference contribute nothing. 0 means A reaches P*, 1 that A dominates
    nothing in the box; a negative gap means A dominates more than P* (P* is not exact).
    """
    ex = _as_points(exact)
    if len(ex) == 0:
        raise ValueError("the exact front is empty")
    m = ex.shape[1]
    ref = np.full(m, REFERENCE)
    hv_exact = hypervolume(normalise(ex, ex), ref)
    hv_approx = hypervolume(normalise(_as_points(approx, m), ex), ref)
    return (hv_exact - hv_approx) / hv_exact


def ratings(averages: Points) -> np.ndarray:
    """The paper's Rating of each row of ``averages`` (rows: runs, columns: objectives,
    each the mean over a run's solutions): ``sum_v (v - min v) / (max v - min v)`` with
    min and max taken over the rows; a column without range adds 0."""
    table = np.asarray(averages, dtype=float)
    low, high = table.min(axis=0), table.max(axis=0)
    span = np.where(high > low, high - low, 1.0)
    return ((table - low) / span).sum(axis=1)
