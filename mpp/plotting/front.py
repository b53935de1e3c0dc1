"""`plot_front`: a two-objective Pareto front, optionally against the exact one, with
the hypervolume gap shaded (the paper's figure for dataset 4d)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from mpp.front import Front
from mpp.indicators import REFERENCE, hypervolume_gap
from mpp.plotting._style import (
    APPROX_COLOUR,
    EXACT_COLOUR,
    GAP_COLOUR,
    new_axes,
    objective_label,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

PointsLike = Front | Sequence[Sequence[float]] | np.ndarray


def plot_front(front: PointsLike, exact: PointsLike | None = None,
               ax: Axes | None = None) -> Axes:
    """Draw ``front`` (e.g. a GA's) and, if given, the ``exact`` front it approximates.

    Each front is drawn as its attainment staircase with markers. With ``exact``, the
    hypervolume gap is shaded: the region dominated by the exact front but not by
    ``front`` inside MODEL.md's reference box (the exact front's ideal to 1.1 times its
    ideal-to-nadir range, a zero range counting as 1), and the gap value is in the
    legend. Both objectives are minimised; a `Front` gives the axis labels and names.

    Raises
    ------
    ValueError
        If a front does not have exactly two objectives, or the two fronts differ in
        their objectives.
    """
    ax = new_axes(ax, (6.4, 4.8))
    pts, names, label = _unpack(front, "approximation")
    if exact is None:
        colour = EXACT_COLOUR if isinstance(front, Front) and front.exact else APPROX_COLOUR
        reference = pts.max(axis=0) if len(pts) else np.ones(2)
        _staircase(ax, pts, reference, colour, label, "o")
    else:
        ex, ex_names, ex_label = _unpack(exact, "exact")
        if names and ex_names and names != ex_names:
            raise ValueError(f"the fronts are on different objectives: {names} vs {ex_names}")
        names = names or ex_names
        ideal, nadir = ex.min(axis=0), ex.max(axis=0)
        scale = np.where(nadir - ideal > 0, nadir - ideal, 1.0)
        reference = ideal + REFERENCE * scale
        gap = hypervolume_gap(pts, ex) if len(pts) else 1.0
        rects = _gap_rectangles(ex, pts, reference)
        if rects:
            from matplotlib.collections import PolyCollection

            ax.add_collection(PolyCollection(
                rects, facecolors=GAP_COLOUR, edgecolors="none", alpha=0.6,
                label=f"hypervolume gap {gap:.4f}"))
        else:
            ax.plot([], [], " ", label=f"hypervolume gap {gap:.4f}")
        ax.plot([reference[0], reference[0], ideal[0]], [ideal[1], reference[1], reference[1]],
                color="grey", linestyle=":", linewidth=1,
                label=f"reference box ({REFERENCE:g} normalised)")
        _staircase(ax, ex, reference, EXACT_COLOUR, ex_label, "s")
        _staircase(ax, pts, reference, APPROX_COLOUR, label, "o")
    if isinstance(front, Front) and front.stats.get("lower_bounds"):
        _lower_bounds(ax, front)
    ax.set_xlabel(objective_label(names[0]) if names else "objective 1")
    ax.set_ylabel(objective_label(names[1]) if names else "objective 2")
    ax.grid(True, alpha=0.3)
    ax.autoscale_view()
    ax.legend(fontsize="small")
    return ax


def _lower_bounds(ax: Axes, front: Front) -> None:
    """The lower bound set an exact run proved (its corners, joined as the staircase no
    plan lies below), with the certified gap in the legend."""
    corners = np.asarray(front.stats["lower_bounds"], dtype=float)
    corners = corners[np.isfinite(corners).all(axis=1)]
    if len(corners) == 0 or corners.shape[1] != 2:
        return
    corners = corners[np.argsort(corners[:, 0])]
    xs, ys = [corners[0, 0]], [max(corners[0, 1], max(p[1] for p in front.points))]
    for x, y in corners:
        xs += [x, x]
        ys += [ys[-1], y]
    xs.append(max(corners[-1, 0], max(p[0] for p in front.points)))
    ys.append(ys[-1])
    gap = front.stats.get("gap")
    text = "unbounded" if gap is None else f"{gap:.2%}"
    ax.plot(xs, ys, color="grey", linestyle="--", linewidth=1,
            label=f"proven lower bounds (certified gap {text})")


def _unpack(front: PointsLike, default: str) -> tuple[np.ndarray, tuple[str, ...], str]:
    """Points ``(n, 2)``, objective names (empty if unknown) and a legend label."""
    if isinstance(front, Front):
        pts = np.asarray(front.points, dtype=float).reshape(-1, len(front.objectives))
        method = front.method if not front.exact or "exact" in front.method \
            else f"{front.method}, exact"
        plural = "s" if len(front) != 1 else ""
        names, label = front.objectives, f"{method} ({len(front)} point{plural})"
    else:
        pts = np.asarray(front, dtype=float)
        pts = pts.reshape(-1, pts.shape[-1] if pts.ndim > 1 else 2)
        names, label = (), default
    if pts.shape[1] != 2:
        raise ValueError(f"plot_front draws two objectives, not {pts.shape[1]}")
    return pts, tuple(names), label


def _attainment(pts: np.ndarray, x: float) -> float:
    """The lowest second objective among points whose first is <= x (inf if none)."""
    mask = pts[:, 0] <= x
    return float(pts[mask, 1].min()) if mask.any() else np.inf


def _staircase(ax: Axes, pts: np.ndarray, reference: np.ndarray, colour, label: str,
               marker: str) -> None:
    """The attainment surface of ``pts`` up to ``reference``, and the points."""
    if len(pts) == 0:
        return
    order = pts[np.lexsort((pts[:, 1], pts[:, 0]))]
    xs, ys = [order[0, 0]], [max(reference[1], order[0, 1])]
    best = ys[0]
    for x, y in order:
        if y < best or len(xs) == 1:
            xs += [x, x]
            ys += [best, y]
            best = y
    xs.append(max(reference[0], order[-1, 0]))
    ys.append(best)
    ax.plot(xs, ys, color=colour, linewidth=1.5)
    ax.plot(pts[:, 0], pts[:, 1], linestyle="none", marker=marker, color=colour,
            markersize=6, label=label)


def _gap_rectangles(exact: np.ndarray, approx: np.ndarray, reference: np.ndarray
                    ) -> list[list[tuple[float, float]]]:
    """Rectangles covering the region dominated by ``exact`` but not ``approx`` within
    the box below ``reference``."""
    xs = sorted({float(x) for x in np.concatenate([exact[:, 0], approx[:, 0]])
                 if x < reference[0]} | {float(reference[0])})
    rects = []
    for x0, x1 in zip(xs[:-1], xs[1:], strict=True):
        low = min(_attainment(exact, x0), reference[1])
        high = min(_attainment(approx, x0), reference[1])
        if low < high:
            rects.append([(x0, low), (x1, low), (x1, high), (x0, high)])
    return rects
