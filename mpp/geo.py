"""Geodesy and paths: WGS84 lengths, shortest paths around no-fly zones, coverage.

A leg is admissible when its straight (lon, lat) segment does not meet the interior of
any NFZ; a path is the shortest chain of admissible legs whose inner vertices are NFZ
vertices (a visibility graph searched with Dijkstra). `Geometry` precomputes, once per
instance, the path between every pair of relevant points and which GCS covers what.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import networkx as nx
import numpy as np
import shapely
from pyproj import Geod

from mpp.model import Instance, Point

GEOD = Geod(ellps="WGS84")
METRES_PER_NM = 1852.0
COVERAGE_TOLERANCE = 1e-6
"""Relative tolerance of the coverage test (MODEL.md: limits within 1e-6 relative)."""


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
    """The NFZs of an instance as shapely polygons, with the admissibility test."""

    def __init__(self, polygons: Sequence[Sequence[Point]]) -> None:
        self.polygons = [shapely.Polygon(p) for p in polygons]
        for poly in self.polygons:
            shapely.prepare(poly)
        self.vertices: tuple[Point, ...] = tuple(
            tuple(v) for p in polygons for v in p if not self.in_interior(tuple(v))
        )

    def in_interior(self, p: Point) -> bool:
        """Whether ``p`` lies strictly inside some NFZ (its boundary is allowed)."""
        pt = shapely.Point(p)
        return any(poly.contains(pt) for poly in self.polygons)

    def admissible(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """For segments ``a[i]-b[i]`` (``(n, 2)`` arrays): does each avoid every interior?"""
        a = np.asarray(a, dtype=float).reshape(-1, 2)
        b = np.asarray(b, dtype=float).reshape(-1, 2)
        ok = np.ones(len(a), dtype=bool)
        if not self.polygons or len(a) == 0:
            return ok
        degenerate = np.all(a == b, axis=1)
        segments = shapely.linestrings(np.stack([a, b], axis=1))
        points = shapely.points(a)
        for poly in self.polygons:
            matrix = shapely.relate(segments, poly)
            # DE-9IM of (segment, polygon): [0] interior-interior, [3] boundary-interior.
            hits = np.array([m[0] != "F" or m[3] != "F" for m in matrix], dtype=bool)
            hits[degenerate] = shapely.contains(poly, points[degenerate])
            ok &= ~hits
        return ok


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
    paths: dict[tuple[int, int], tuple[Point, ...]]
    """Vertices of the path from i to j, both ends included."""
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

        obstacles = Obstacles([z.polygon for z in instance.nfzs])
        length, paths = _shortest_paths(points, obstacles)

        gcs_pos = np.array([g.position for g in instance.gcss], dtype=float).reshape(-1, 2)
        radius = np.array([g.coverage_nm for g in instance.gcss], dtype=float)
        limit = radius * (1 + COVERAGE_TOLERANCE)

        def covered(pts: Sequence[Point]) -> np.ndarray:
            """Per GCS: are all ``pts`` within coverage?"""
            arr = np.asarray(pts, dtype=float).reshape(-1, 2)
            out = np.ones(len(gcs_pos), dtype=bool)
            for g in range(len(gcs_pos)):
                d = geodesic_nm_many(np.repeat(gcs_pos[g : g + 1], len(arr), 0), arr)
                out[g] = bool(np.all(d <= limit[g]))
            return out

        n = len(points)
        point_covered = np.stack([covered([p]) for p in points], axis=1).reshape(-1, n)
        leg_covered = np.zeros((len(gcs_pos), n, n), dtype=bool)
        for (i, j), verts in paths.items():
            leg_covered[:, i, j] = covered(verts)
        task_covered = np.stack(
            [covered(t.checked_points) for t in instance.tasks], axis=1
        ).reshape(len(gcs_pos), len(instance.tasks))
        return cls(points, base_point, entry_point, exit_point, length, paths,
                   leg_covered, point_covered, task_covered)

    def path(self, i: int, j: int) -> tuple[Point, ...]:
        """The vertices of the path from point i to point j."""
        return self.paths[i, j]


def _shortest_paths(
    points: tuple[Point, ...], obstacles: Obstacles
) -> tuple[np.ndarray, dict[tuple[int, int], tuple[Point, ...]]]:
    """All-pairs shortest admissible paths between ``points`` via NFZ vertices.

    Each point gets an ``out`` node (edges leave it) and an ``in`` node (edges enter
    it), so only NFZ vertices can be inner vertices of a path.
    """
    n = len(points)
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    length = np.full((n, n), np.inf)
    np.fill_diagonal(length, 0.0)
    paths: dict[tuple[int, int], tuple[Point, ...]] = {(i, i): (points[i],) for i in range(n)}
    ii, jj = np.nonzero(~np.eye(n, dtype=bool))
    direct_ok = obstacles.admissible(pts[ii], pts[jj])
    direct_nm = geodesic_nm_many(pts[ii], pts[jj])
    if direct_ok.all():
        length[ii, jj] = direct_nm
        for i, j in zip(ii.tolist(), jj.tolist(), strict=False):
            paths[i, j] = (points[i], points[j])
        return length, paths

    verts = obstacles.vertices
    vpts = np.asarray(verts, dtype=float).reshape(-1, 2)
    graph = nx.DiGraph()

    def add_edges(src: list, dst: list, a: np.ndarray, b: np.ndarray) -> None:
        ok = obstacles.admissible(a, b)
        nm = geodesic_nm_many(a, b)
        graph.add_weighted_edges_from(
            (s, d, w) for s, d, w, k in zip(src, dst, nm.tolist(), ok.tolist(), strict=False) if k
        )

    add_edges([("out", i) for i in ii], [("in", j) for j in jj], pts[ii], pts[jj])
    m = len(verts)
    if m:
        vi, vj = np.nonzero(~np.eye(m, dtype=bool))
        add_edges([("v", i) for i in vi], [("v", j) for j in vj], vpts[vi], vpts[vj])
        pi, vk = (a.ravel() for a in np.meshgrid(np.arange(n), np.arange(m), indexing="ij"))
        add_edges([("out", i) for i in pi], [("v", k) for k in vk], pts[pi], vpts[vk])
        add_edges([("v", k) for k in vk], [("in", i) for i in pi], vpts[vk], pts[pi])

    for i in range(n):
        source = ("out", i)
        if source not in graph:
            continue
        dist, route = nx.single_source_dijkstra(graph, source)
        for j in range(n):
            if j != i and ("in", j) in dist:
                length[i, j] = dist["in", j]
                paths[i, j] = tuple(
                    points[k] if tag != "v" else verts[k] for tag, k in route["in", j]
                )
    return length, paths
