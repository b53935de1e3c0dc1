"""Label placement without collisions: a greedy search over positions around each anchor.

Works in any length unit (the plots use typographic points): anchors, label sizes and
the gap are given in it, and so are the lower-left corners returned.
"""

from __future__ import annotations

import numpy as np

# Directions tried, in order: right, above, left, below, then the diagonals.
_DIRECTIONS = ((1, 0), (0, 1), (-1, 0), (0, -1), (1, 1), (-1, 1), (-1, -1), (1, -1))
_RINGS = (1.0, 2.5, 4.0)
"""Distances tried, as multiples of the gap."""


def place_labels(anchors: np.ndarray, sizes: np.ndarray, gap: float) -> np.ndarray:
    """The lower-left corner of each label, placed in the given order; NaN for a label
    that has no free position.

    Each label (``sizes[i]`` = width, height) goes to the first position around its
    anchor, on rings of growing distance, where it overlaps neither a label placed
    before nor any anchor's marker (a square of side ``gap`` on each anchor).
    """
    anchors = np.asarray(anchors, dtype=float).reshape(-1, 2)
    sizes = np.asarray(sizes, dtype=float).reshape(-1, 2)
    half = gap / 2
    markers = np.hstack([anchors - half, anchors + half])  # (x0, y0, x1, y1)
    placed = np.empty((0, 4))
    corners = np.empty_like(anchors)
    for i, ((x, y), (w, h)) in enumerate(zip(anchors, sizes, strict=True)):
        others = np.vstack([placed, np.delete(markers, i, axis=0)])
        corners[i] = np.nan
        for ring, (dx, dy) in ((r, d) for r in _RINGS for d in _DIRECTIONS):
            x0 = x + dx * ring * gap - (w if dx < 0 else w / 2 if dx == 0 else 0)
            y0 = y + dy * ring * gap - (h if dy < 0 else h / 2 if dy == 0 else 0)
            box = np.array([x0, y0, x0 + w, y0 + h])
            if not _overlaps(box, others):
                corners[i] = x0, y0
                placed = np.vstack([placed, box])
                break
    return corners


def _overlaps(box: np.ndarray, others: np.ndarray) -> bool:
    """Whether ``box`` shares some area with one of the boxes ``others`` (rows x0, y0,
    x1, y1); touching edges do not count."""
    return bool(np.any((np.minimum(box[2], others[:, 2]) > np.maximum(box[0], others[:, 0]))
                       & (np.minimum(box[3], others[:, 3]) > np.maximum(box[1], others[:, 1]))))
