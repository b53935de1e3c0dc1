"""No-fly zones placed across the reference routes, so that detours matter.

Each zone is a small star polygon (convex or mildly concave) centred on a straight leg of
a route and stretched across it. It keeps clear of every base, GCS and task geometry and
of the other zones, so every point stays outside and reachable. The first zone lies
across a leg from a base to a task. A zone that finds no place across a leg after 150
tries goes anywhere in the theatre.
"""

from __future__ import annotations

import math
import random

import numpy as np
import shapely

from mpp.errors import MppError
from mpp.generator.shapes import star
from mpp.generator.theatre import Theatre
from mpp.model import Point

CLEARANCE_DEG = 0.02
"""Distance (degrees, about 1 NM) a zone keeps from points and task geometries."""
SEPARATION_DEG = 0.05
"""Distance (degrees) between two zones."""


def place_nfzs(theatre: Theatre, rng: random.Random, count: int,
               legs: list[tuple[np.ndarray, np.ndarray, bool]],
               keep_clear: list[shapely.Geometry]) -> list[tuple[Point, ...]]:
    """``count`` zones as open rings of ``[lon, lat]``.

    ``legs`` are straight route legs in local NM coordinates with a flag "leaves a
    base"; ``keep_clear`` the bases, GCSs and task geometries in ``[lon, lat]``.
    """
    clear = shapely.union_all(keep_clear).buffer(CLEARANCE_DEG)
    shapely.prepare(clear)
    zones: list[shapely.Polygon] = []
    rings: list[tuple[Point, ...]] = []
    long_legs = [leg for leg in legs if np.hypot(*(leg[1] - leg[0])) >= 15.0]
    for z in range(count):
        pool = [leg for leg in long_legs if leg[2]] if z == 0 else long_legs
        ring = None
        for attempt in range(300):
            if attempt < 150 and pool:
                local = _across(rng.choice(pool), rng)
            else:
                local = _anywhere(theatre, rng)
            ring = _accept(theatre, local, clear, zones)
            if ring is not None:
                break
        if ring is None:
            raise MppError(f"cannot place NFZ {z + 1} of {count}: the theatre is too "
                           "crowded (ask for fewer NFZs)")
        rings.append(ring)
        zones.append(shapely.Polygon(ring).buffer(SEPARATION_DEG))
    return rings


def _across(leg: tuple[np.ndarray, np.ndarray, bool], rng: random.Random) -> np.ndarray:
    """A zone centred on the leg, narrow along it and wide across it."""
    a, b, _ = leg
    length = float(np.hypot(*(b - a)))
    centre = a + (b - a) * rng.uniform(0.35, 0.65)
    along = min(rng.uniform(4.0, 15.0), 0.25 * length)
    across = min(along * rng.uniform(1.5, 4.0), 60.0)
    heading = math.atan2(b[1] - a[1], b[0] - a[0])
    return star(centre, along, across, heading, rng.randint(4, 8), rng)


def _anywhere(theatre: Theatre, rng: random.Random) -> np.ndarray:
    r = theatre.radius_nm * 0.9 * math.sqrt(rng.random())
    a = rng.uniform(0, 2 * math.pi)
    size = rng.uniform(3.0, 12.0)
    centre = np.array([r * math.cos(a), r * math.sin(a)])
    return star(centre, size, size * rng.uniform(1.0, 2.0), rng.uniform(0, math.pi),
                rng.randint(4, 8), rng)


def _accept(theatre: Theatre, local: np.ndarray, clear: shapely.Geometry,
            zones: list[shapely.Polygon]) -> tuple[Point, ...] | None:
    """The zone as a ring of ``[lon, lat]`` if it is simple and keeps its distances."""
    ring = tuple((float(x), float(y)) for x, y in theatre.lonlat(local))
    if len(set(ring)) < len(ring):
        return None
    poly = shapely.Polygon(ring)
    if not poly.is_valid or poly.area <= 0 or clear.intersects(poly):
        return None
    if any(z.intersects(poly) for z in zones):
        return None
    return ring
