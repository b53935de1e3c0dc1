"""Shapes in the local NM plane: task geometries of a few NM and no-fly-zone polygons."""

from __future__ import annotations

import math
import random

import numpy as np


def star(centre: np.ndarray, along_nm: float, across_nm: float, heading: float, vertices: int,
         rng: random.Random, dent: float = 0.25) -> np.ndarray:
    """A simple polygon (open ring, counter-clockwise) around ``centre``.

    Vertices sit at sorted angles on an ellipse of semi-axes ``along_nm`` (towards
    ``heading``) and ``across_nm``, each pulled in by up to ``dent`` of its radius: convex
    for ``dent`` 0, mildly concave otherwise. Sorted angles around the centre keep it simple.
    """
    step = 2 * math.pi / vertices
    angles = [i * step + rng.uniform(-0.3, 0.3) * step for i in range(vertices)]
    c, s = math.cos(heading), math.sin(heading)
    out = []
    for a in angles:
        k = 1.0 - rng.uniform(0.0, dent)
        x, y = along_nm * k * math.cos(a), across_nm * k * math.sin(a)
        out.append(centre + np.array([x * c - y * s, x * s + y * c]))
    return np.array(out)


def task_shape(kind: str, centre: np.ndarray, duration_h: float,
               rng: random.Random) -> tuple[str, np.ndarray]:
    """A GeoJSON geometry type and local vertices for a task of ``kind`` at ``centre``.

    MON: a point or a small zone; ES: a path of 2-4 vertices no longer than the escort can
    follow at 90 kt in ``duration_h``; TP: a point; MAP: a zone 4-16 NM across.
    """
    heading = rng.uniform(0, 2 * math.pi)
    if kind == "TP" or (kind == "MON" and rng.random() < 0.5):
        return "Point", centre.reshape(1, 2)
    if kind == "MON":
        r = rng.uniform(1.5, 5.0)
        return "Polygon", star(centre, r, r * rng.uniform(0.6, 1.0), heading,
                               rng.randint(4, 7), rng)
    if kind == "MAP":
        r = rng.uniform(2.0, 8.0)
        return "Polygon", star(centre, r, r * rng.uniform(0.5, 1.0), heading,
                               rng.randint(4, 8), rng, dent=0.15)
    length = min(rng.uniform(5.0, 20.0), 0.8 * 90.0 * duration_h)
    n = rng.randint(2, 4)
    pts = [centre - 0.5 * length * np.array([math.cos(heading), math.sin(heading)])]
    for _ in range(n - 1):
        heading += rng.uniform(-0.5, 0.5)
        pts.append(pts[-1] + length / (n - 1) * np.array([math.cos(heading), math.sin(heading)]))
    return "LineString", np.array(pts)
