"""Shortest paths around the NFZs for a few chosen legs, not for all pairs of points.

The same rule as `mpp.geo` (admissible straight legs, inner vertices on NFZ vertices,
geodesic lengths), searched only for the legs a reference route flies, so the generator
does not build the whole `Geometry` of the mission before it exists. The NFZ vertices'
shortest paths among themselves are computed once (Floyd-Warshall); a blocked leg then
picks its best first and last vertex.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mpp.geo import Obstacles, floyd_warshall, geodesic_nm_many
from mpp.model import Point


def leg_paths(legs: Sequence[tuple[Point, Point]],
              nfzs: Sequence[Sequence[Point]]) -> list[tuple[float, tuple[Point, ...]]]:
    """Length (NM) and vertices of the shortest admissible path of each leg ``(a, b)``."""
    obstacles = Obstacles(nfzs)
    a = np.array([p for p, _ in legs], dtype=float).reshape(-1, 2)
    b = np.array([q for _, q in legs], dtype=float).reshape(-1, 2)
    direct = obstacles.admissible(a, b)
    out: list[tuple[float, tuple[Point, ...]]] = [
        (float(d), (p, q)) for d, (p, q) in zip(geodesic_nm_many(a, b), legs, strict=True)]
    blocked = [i for i in range(len(legs)) if not direct[i]]
    if not blocked:
        return out
    verts = obstacles.vertices
    vpts = np.asarray(verts, dtype=float).reshape(-1, 2)
    m = len(verts)
    between = np.full((m, m), np.inf)
    np.fill_diagonal(between, 0.0)
    vi, vj = np.triu_indices(m, 1)
    ok, nm = _visible(obstacles, vpts[vi], vpts[vj])
    between[vi[ok], vj[ok]] = between[vj[ok], vi[ok]] = nm[ok]
    between, hop = floyd_warshall(between)
    ends = list(dict.fromkeys(p for i in blocked for p in legs[i]))
    where = {p: k for k, p in enumerate(ends)}
    ei, ek = (x.ravel() for x in np.meshgrid(np.arange(len(ends)), np.arange(m),
                                             indexing="ij"))
    ok, nm = _visible(obstacles, np.asarray(ends, dtype=float)[ei], vpts[ek])
    reach = np.full((len(ends), m), np.inf)
    reach[ei[ok], ek[ok]] = nm[ok]
    for i in blocked:
        p, q = legs[i]
        total = reach[where[p]][:, None] + between + reach[where[q]][None, :]
        first, last = np.unravel_index(int(np.argmin(total)), total.shape)
        if not np.isfinite(total[first, last]):
            out[i] = (float("inf"), (p, q))
            continue
        inner = [int(first)]
        while inner[-1] != last:
            inner.append(int(hop[inner[-1], last]))
        out[i] = (float(total[first, last]), (p, *(verts[k] for k in inner), q))
    return out


def _visible(obstacles: Obstacles, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Which segments ``a[n] - b[n]`` are admissible, and their geodesic lengths."""
    if len(a) == 0:
        return np.zeros(0, dtype=bool), np.zeros(0)
    return obstacles.admissible(a, b), geodesic_nm_many(a, b)
