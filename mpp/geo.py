"""Geodesy and paths: WGS84 lengths, shortest paths around no-fly zones, coverage.

A leg is admissible when its straight (lon, lat) segment does not meet the interior of
any NFZ; a path is the shortest chain of admissible legs whose inner vertices are NFZ
vertices. `Geometry` computes, once per instance, every path length between the relevant
points and which GCS covers what; the vertices of a path are rebuilt on demand.

Shortest paths are found in bulk with numpy: Floyd-Warshall over the NFZ vertices (the
visibility graph, built once), then ``length(i, j) = min(direct(i, j), min over vertices
a, b of leg(i, a) + chain(a, b) + leg(b, j))`` as two min-plus products.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from pyproj import Geod

from mpp.model import Instance, Point

GEOD = Geod(ellps="WGS84")
METRES_PER_NM = 1852.0
COVERAGE_TOLERANCE = 1e-6
"""Relative tolerance of the coverage test (MODEL.md: limits within 1e-6 relative)."""
MIN_PLUS_CHUNK = 2_000_000
"""Array elements per block of a min-plus product (bounds its memory, ~16 MB)."""


def geodesic_nm(a: Point, b: Point) -> float:
    """The WGS84 geodesic length between two ``(lon, lat)`` points, in NM."""
    return float(geodesic_nm_many(np.array([a]), np.array([b]))[0])


def geodesic_nm_many(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Vectorised `geodesic_nm` over two ``(n, 2)`` arrays of ``(lon, lat)`` points."""
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    if len(a) == 0:
        return np.zeros(0)
    _, _, metres = GEOD.inv(a[:, 0], a[:, 1], b[:, 0], b[:, 1])
    return np.asarray(metres, dtype=float) / METRES_PER_NM


def polyline_nm(points: Sequence[Point]) -> float:
    """The geodesic length of a chain of points, in NM."""
    arr = np.asarray(points, dtype=float)
    return float(geodesic_nm_many(arr[:-1], arr[1:]).sum()) if len(arr) > 1 else 0.0


class Obstacles:
    """The NFZs of an instance as shapely polygons in an STRtree, with the admissibility
    test; ``vertices`` are the NFZ vertices usable as waypoints (not inside another NFZ,
    each once)."""

    def __init__(self, polygons: Sequence[Sequence[Point]]) -> None:
        self.tree = shapely.STRtree([shapely.Polygon(p) for p in polygons])
        self.polygons: np.ndarray = self.tree.geometries
        shapely.prepare(self.polygons)
        corners = [tuple(v) for p in polygons for v in p]
        inside = self.in_interior(np.array(corners, dtype=float))
        self.vertices: tuple[Point, ...] = tuple(
            dict.fromkeys(v for v, bad in zip(corners, inside.tolist(), strict=True) if not bad))

    def in_interior(self, points: np.ndarray) -> np.ndarray:
        """For ``(n, 2)`` points: does each lie strictly inside some NFZ (its boundary is
        allowed)?"""
        geoms = shapely.points(np.asarray(points, dtype=float).reshape(-1, 2))
        out = np.zeros(len(geoms), dtype=bool)
        if len(geoms) and len(self.polygons):
            pt, zone = self.tree.query(geoms)
            out[pt[shapely.contains(self.polygons[zone], geoms[pt])]] = True
        return out

    def admissible(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """For segments ``a[i]-b[i]`` (``(n, 2)`` arrays): does each avoid every interior?

        A segment is blocked by a zone it intersects (of those the STRtree finds near it)
        unless it only touches it (DE-9IM: the interiors do not meet), so touching a vertex
        or running along an edge is allowed; an end strictly inside makes the interiors
        meet too. A degenerate segment is a point.
        """
        a = np.asarray(a, dtype=float).reshape(-1, 2)
        b = np.asarray(b, dtype=float).reshape(-1, 2)
        ok = np.ones(len(a), dtype=bool)
        if not len(self.polygons) or len(a) == 0:
            return ok
        degenerate = np.all(a == b, axis=1)
        ok[degenerate] = ~self.in_interior(a[degenerate])
        real = np.flatnonzero(~degenerate)
        segments = shapely.linestrings(np.stack([a[real], b[real]], axis=1))
        seg, zone = self.tree.query(segments)
        meet = shapely.intersects(self.polygons[zone], segments[seg])  # prepared: fast
        seg, zone = seg[meet], zone[meet]
        ok[real[seg[~shapely.touches(self.polygons[zone], segments[seg])]]] = False
        return ok


@dataclass(frozen=True, eq=False)
class ShortestPaths:
    """All-pairs shortest admissible paths between ``points`` via NFZ ``vertices``.

    A path i -> j is straight when ``first_vertex[i, j]`` is -1; otherwise it runs from
    point i to vertex ``first_vertex[i, j]``, along the vertex chain to
    ``last_vertex[i, j]`` (``next_vertex[a, b]``: the vertex after a on the chain to b),
    then to point j.
    """

    points: tuple[Point, ...]
    vertices: tuple[Point, ...]
    length_nm: np.ndarray
    """``length_nm[i, j]``: path length from point i to point j (inf if none)."""
    first_vertex: np.ndarray
    last_vertex: np.ndarray
    next_vertex: np.ndarray

    @classmethod
    def build(cls, points: tuple[Point, ...], obstacles: Obstacles) -> ShortestPaths:
        """Search every pair of ``points``, going around ``obstacles``."""
        n, verts = len(points), obstacles.vertices
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        vpts = np.asarray(verts, dtype=float).reshape(-1, 2)
        length = _symmetric_legs(pts, obstacles)
        none = np.full((n, n), -1)
        if not verts:
            return cls(points, verts, length, none, none, np.zeros((0, 0), dtype=int))
        chain, next_vertex = floyd_warshall(_symmetric_legs(vpts, obstacles))
        to_vertex = _legs(pts, vpts, obstacles)
        reach, first = _min_plus(to_vertex, chain)        # reach[i, b]: i -> ... -> b
        via, last = _min_plus(reach, to_vertex.T)         # via[i, j]: i -> ... -> b -> j
        detour = via < length
        length = np.where(detour, via, length)
        first = np.where(detour, np.take_along_axis(first, last, axis=1), -1)
        return cls(points, verts, length, first, np.where(detour, last, -1), next_vertex)

    def path(self, i: int, j: int) -> tuple[Point, ...]:
        """The vertices of the path from point i to point j, both ends included (KeyError
        if there is none)."""
        if i == j:
            return (self.points[i],)
        if np.isinf(self.length_nm[i, j]):
            raise KeyError((i, j))
        a, b = int(self.first_vertex[i, j]), int(self.last_vertex[i, j])
        inner = []
        if a >= 0:
            inner.append(a)
            while a != b:
                a = int(self.next_vertex[a, b])
                inner.append(a)
        return (self.points[i], *(self.vertices[k] for k in inner), self.points[j])

    def all_within(self, point_ok: np.ndarray, vertex_ok: np.ndarray) -> np.ndarray:
        """``out[g, i, j]``: every vertex of path i -> j passes test g, given per-test
        ``point_ok[g, i]`` and ``vertex_ok[g, a]`` (False where there is no path)."""
        out = point_ok[:, :, None] & point_ok[:, None, :]
        if self.vertices:
            chain_ok = _chain_all(vertex_ok, self.next_vertex)
            detour = self.first_vertex >= 0
            out[:, detour] &= chain_ok[:, self.first_vertex[detour], self.last_vertex[detour]]
        out[:, np.isinf(self.length_nm)] = False
        return out


def _legs(a: np.ndarray, b: np.ndarray, obstacles: Obstacles) -> np.ndarray:
    """``out[i, j]``: the straight leg a[i] -> b[j] in NM, inf if not admissible."""
    ii, jj = (x.ravel() for x in np.meshgrid(np.arange(len(a)), np.arange(len(b)),
                                             indexing="ij"))
    nm = geodesic_nm_many(a[ii], b[jj])
    nm[~obstacles.admissible(a[ii], b[jj])] = np.inf
    return nm.reshape(len(a), len(b))


def _symmetric_legs(pts: np.ndarray, obstacles: Obstacles) -> np.ndarray:
    """`_legs` among ``pts`` (0 on the diagonal), each unordered pair computed once."""
    n = len(pts)
    ii, jj = np.triu_indices(n, 1)
    nm = geodesic_nm_many(pts[ii], pts[jj])
    nm[~obstacles.admissible(pts[ii], pts[jj])] = np.inf
    out = np.zeros((n, n))
    out[ii, jj] = out[jj, ii] = nm
    return out


def floyd_warshall(legs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Shortest chains over the graph ``legs`` (inf: no edge): lengths and, per pair
    (a, b), the vertex after a on the chain to b (b itself when unreachable)."""
    m = len(legs)
    dist = legs.copy()
    nxt = np.broadcast_to(np.arange(m), (m, m)).copy()
    for k in range(m):
        alt = dist[:, k, None] + dist[None, k, :]
        better = alt < dist
        dist = np.where(better, alt, dist)
        nxt = np.where(better, nxt[:, k, None], nxt)
    return dist, nxt


def _min_plus(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``out[i, j] = min over k of x[i, k] + y[k, j]`` and the first minimising k."""
    rows, inner = x.shape
    cols = y.shape[1]
    out, arg = np.empty((rows, cols)), np.empty((rows, cols), dtype=int)
    step = max(1, MIN_PLUS_CHUNK // max(1, inner * cols))
    for s in range(0, rows, step):
        sums = x[s:s + step, :, None] + y[None, :, :]
        arg[s:s + step] = sums.argmin(axis=1)
        out[s:s + step] = np.take_along_axis(sums, arg[s:s + step, None, :], axis=1)[:, 0]
    return out, arg


def _chain_all(ok: np.ndarray, nxt: np.ndarray) -> np.ndarray:
    """``out[g, a, b]``: every vertex of the chain a -> b (``nxt``) has ``ok[g, .]``,
    by pointer jumping: after r rounds each entry covers the chain's first 2^r vertices."""
    m = nxt.shape[0]
    target = np.arange(m)[None, :]
    out = np.repeat(ok[:, :, None], m, axis=2)
    step, span = nxt, 1
    while span < m:
        out = out & out[:, step, target]
        step = step[step, target]
        span *= 2
    return out


@dataclass(frozen=True, eq=False)
class Geometry:
    """Paths and coverage between an instance's relevant points, computed once.

    Points are the UAV bases and the task entries and exits, deduplicated;
    ``base_point[u]``, ``entry_point[t]`` and ``exit_point[t]`` index them by the
    position of the UAV or task in the instance.
    """

    points: tuple[Point, ...]
    base_point: np.ndarray
    entry_point: np.ndarray
    exit_point: np.ndarray
    length_nm: np.ndarray
    """``length_nm[i, j]``: path length from point i to point j (inf if none)."""
    shortest: ShortestPaths
    """The paths behind ``length_nm``; `path` gives their vertices."""
    leg_covered: np.ndarray
    """``leg_covered[g, i, j]``: every vertex of path i -> j is within GCS g's coverage."""
    point_covered: np.ndarray
    """``point_covered[g, i]``: point i is within GCS g's coverage."""
    task_covered: np.ndarray
    """``task_covered[g, t]``: every checked point of task t is within GCS g's coverage."""

    @classmethod
    def build(cls, instance: Instance) -> Geometry:
        """Compute every path and coverage table of ``instance``."""
        raw = [u.base for u in instance.uavs]
        raw += [t.entry for t in instance.tasks] + [t.exit for t in instance.tasks]
        points = tuple(dict.fromkeys(raw))
        index = {p: i for i, p in enumerate(points)}
        base_point = np.array([index[u.base] for u in instance.uavs], dtype=int)
        entry_point = np.array([index[t.entry] for t in instance.tasks], dtype=int)
        exit_point = np.array([index[t.exit] for t in instance.tasks], dtype=int)

        shortest = ShortestPaths.build(points, Obstacles([z.polygon for z in instance.nfzs]))
        checked = [t.checked_points for t in instance.tasks]
        flat = [p for pts in checked for p in pts]
        n, m = len(points), len(shortest.vertices)
        within = _within_coverage(instance, [*points, *shortest.vertices, *flat])
        point_covered, vertex_covered = within[:, :n], within[:, n:n + m]
        if checked:
            starts = np.cumsum([0] + [len(pts) for pts in checked[:-1]])
            task_covered = np.logical_and.reduceat(within[:, n + m:], starts, axis=1)
        else:
            task_covered = np.zeros((len(instance.gcss), 0), dtype=bool)
        leg_covered = shortest.all_within(point_covered, vertex_covered)
        return cls(points, base_point, entry_point, exit_point, shortest.length_nm, shortest,
                   leg_covered, point_covered, task_covered)

    def path(self, i: int, j: int) -> tuple[Point, ...]:
        """The vertices of the path from point i to point j, both ends included."""
        return self.shortest.path(i, j)


def _within_coverage(instance: Instance, points: Sequence[Point]) -> np.ndarray:
    """``out[g, k]``: point k is within GCS g's coverage radius (one geodesic call)."""
    gcs_pos = np.array([g.position for g in instance.gcss], dtype=float).reshape(-1, 2)
    limit = np.array([g.coverage_nm for g in instance.gcss], dtype=float)
    limit = limit * (1 + COVERAGE_TOLERANCE)
    arr = np.asarray(points, dtype=float).reshape(-1, 2)
    gcs_count, count = len(gcs_pos), len(arr)
    nm = geodesic_nm_many(np.repeat(gcs_pos, count, axis=0), np.tile(arr, (gcs_count, 1)))
    return nm.reshape(gcs_count, count) <= limit[:, None]
