"""Bulk shortest paths and admissibility against a straightforward reference.

The reference relates every segment to every polygon (DE-9IM: a leg is blocked when the
segment's interior or an end meets a polygon's interior) and runs networkx Dijkstra on
an explicit visibility graph whose nodes are coordinates. Coordinates are drawn on a
coarse grid around the equator so that legs often touch vertices, run along edges, pass
through corners, and meet exact ties (mirror images across the equator have equal
geodesic lengths).
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from mpp.geo import Obstacles, ShortestPaths, geodesic_nm, polyline_nm

REL = 1e-9


def reference_admissible(a, b, polygons) -> bool:
    """The DE-9IM definition, one segment and one polygon at a time."""
    for ring in polygons:
        poly = shapely.Polygon(ring)
        if a == b:
            if poly.contains(shapely.Point(a)):
                return False
            continue
        m = shapely.LineString([a, b]).relate(poly)
        if m[0] != "F" or m[3] != "F":
            return False
    return True


def reference_paths(points, polygons):
    """Lengths and paths by networkx Dijkstra: points are ends only, NFZ vertices
    (not strictly inside a polygon) the only waypoints."""
    polys = [shapely.Polygon(r) for r in polygons]
    waypoints = {v for r in polygons for v in r
                 if not any(p.contains(shapely.Point(v)) for p in polys)}
    graph = nx.DiGraph()
    nodes = [("v", v) for v in waypoints]

    def add(u, v, a, b):
        if reference_admissible(a, b, polygons):
            graph.add_edge(u, v, weight=geodesic_nm(a, b))

    for u in nodes:
        for v in nodes:
            if u != v:
                add(u, v, u[1], v[1])
    for i, p in enumerate(points):
        for j, q in enumerate(points):
            if i != j:
                add(("out", i), ("in", j), p, q)
        for _, v in nodes:
            add(("out", i), ("v", v), p, v)
            add(("v", v), ("in", i), v, p)
    n = len(points)
    length = np.full((n, n), np.inf)
    np.fill_diagonal(length, 0.0)
    paths = {}
    for i in range(n):
        if ("out", i) not in graph:
            continue
        dist, route = nx.single_source_dijkstra(graph, ("out", i))
        for j in range(n):
            if j != i and ("in", j) in dist:
                length[i, j] = dist["in", j]
                paths[i, j] = tuple(points[k] if tag != "v" else k for tag, k in route["in", j])
    return length, paths


GRID = st.integers(-8, 8).map(lambda k: k / 4)
POINT = st.tuples(GRID, GRID)


@st.composite
def star_polygon(draw) -> list[tuple[float, float]]:
    """A simple polygon on the grid: vertices at increasing angles around a centre."""
    cx, cy = draw(POINT)
    n = draw(st.integers(3, 6))
    ring = []
    for k in range(n):
        angle = 2 * math.pi * (k + draw(st.floats(-0.3, 0.3))) / n
        radius = draw(st.integers(1, 4)) / 4
        ring.append((round((cx + radius * math.cos(angle)) * 4) / 4,
                     round((cy + radius * math.sin(angle)) * 4) / 4))
    ring = list(dict.fromkeys(ring))
    assume(len(ring) >= 3 and shapely.Polygon(ring).is_valid)
    return ring


MISSION = st.tuples(
    st.lists(POINT, min_size=2, max_size=7, unique=True),
    st.lists(star_polygon(), min_size=1, max_size=3),
)


@settings(max_examples=60, deadline=None)
@given(MISSION)
def test_shortest_paths_match_reference(mission):
    """Same reachability, same lengths (1e-9 relative) and the same path, or on an exact
    tie a path of the same length whose legs are all admissible."""
    points, polygons = mission
    points = tuple(points)
    shortest = ShortestPaths.build(points, Obstacles(polygons))
    length, paths = reference_paths(points, polygons)
    assert np.array_equal(np.isinf(shortest.length_nm), np.isinf(length))
    finite = np.isfinite(length)
    assert shortest.length_nm[finite] == pytest.approx(length[finite], rel=REL, abs=1e-12)
    for (i, j), expected in paths.items():
        got = shortest.path(i, j)
        if got != expected:
            assert polyline_nm(got) == pytest.approx(length[i, j], rel=REL)
            assert all(reference_admissible(a, b, polygons)
                       for a, b in zip(got, got[1:], strict=False))
        assert polyline_nm(got) == pytest.approx(shortest.length_nm[i, j], rel=REL, abs=1e-12)


@settings(max_examples=60, deadline=None)
@given(MISSION, st.randoms(use_true_random=False))
def test_all_within_checks_every_path_vertex(mission, rng):
    """`all_within` (pointer jumping along vertex chains) agrees with walking each path."""
    points, polygons = mission
    shortest = ShortestPaths.build(tuple(points), Obstacles(polygons))
    tests = 3
    ok = {p: [rng.random() < 0.8 for _ in range(tests)] for p in (*points, *shortest.vertices)}
    point_ok = np.array([ok[p] for p in points]).T.reshape(tests, -1)
    vertex_ok = np.array([ok[v] for v in shortest.vertices]).T.reshape(tests, -1)
    out = shortest.all_within(point_ok, vertex_ok)
    for i in range(len(points)):
        for j in range(len(points)):
            if np.isinf(shortest.length_nm[i, j]):
                assert not out[:, i, j].any()
                continue
            walk = [all(ok[v][g] for v in shortest.path(i, j)) for g in range(tests)]
            assert out[:, i, j].tolist() == walk


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(POINT, POINT), min_size=1, max_size=20),
       st.lists(star_polygon(), min_size=1, max_size=3))
def test_admissible_matches_de9im(segments, polygons):
    """The STRtree + intersects + touches test equals the per-pair DE-9IM definition."""
    a = np.array([s[0] for s in segments], dtype=float)
    b = np.array([s[1] for s in segments], dtype=float)
    got = Obstacles(polygons).admissible(a, b).tolist()
    assert got == [reference_admissible(p, q, polygons) for p, q in segments]


NOTCH = [(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)]
"""A U-shaped (concave) zone: the notch [1, 2] x [1, 3] is open to the north."""


@pytest.mark.parametrize(("a", "b", "ok"), [
    ((1, 3), (2, 3), True),        # across the notch's mouth, vertex to vertex
    ((1, 1), (2, 1), True),        # along the notch's floor
    ((1.5, 3.5), (1.5, 1), True),  # down into the notch, ending on its floor
    ((1, 1), (2, 3), True),        # diagonal of the notch, reflex vertex to vertex
    ((0.5, 3.5), (2.5, 0.5), False),  # through an arm and the floor
    ((-1, -1), (1, 1), False),     # from outside to the reflex vertex through the arm
    ((0, 0), (3, 3), False),       # corner to corner through both arms
    ((-1, 0), (4, 0), True),       # along the whole southern edge
    ((-1, 3), (0, 3), True),       # ends at a corner from outside
    ((0, 3), (1, 3), True),        # the top of the western arm
    ((0.5, 2), (0.5, 2.5), False), # wholly inside an arm
])
def test_admissible_concave(a, b, ok):
    """Touching vertices and running along edges of a concave zone is allowed."""
    assert Obstacles([NOTCH]).admissible(np.array([a]), np.array([b])).tolist() == [ok]


def test_path_around_the_notch_and_unreachable_points():
    """From inside the notch to below the zone: out of the mouth and round a corner;
    a point inside the zone has no path at all."""
    points = ((1.5, 2.0), (1.5, -1.0), (0.5, 0.5))
    shortest = ShortestPaths.build(points, Obstacles([NOTCH]))
    via_west = ((1.5, 2.0), (1, 3), (0, 3), (0, 0), (1.5, -1.0))
    via_east = ((1.5, 2.0), (2, 3), (3, 3), (3, 0), (1.5, -1.0))
    west, east = polyline_nm(via_west), polyline_nm(via_east)
    assert west == pytest.approx(east, rel=1e-12)  # mirror images about lon 1.5
    assert shortest.path(0, 1) in (via_west, via_east)
    assert shortest.length_nm[0, 1] == pytest.approx(west, rel=1e-12)
    assert shortest.path(1, 1) == ((1.5, -1.0),)
    assert np.isinf(shortest.length_nm[2, [0, 1]]).all()
    assert np.isinf(shortest.length_nm[[0, 1], 2]).all()
    with pytest.raises(KeyError):
        shortest.path(0, 2)


def test_no_nfz_gives_straight_legs():
    """Without NFZs every path is the straight leg."""
    points = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))
    shortest = ShortestPaths.build(points, Obstacles([]))
    assert shortest.path(0, 2) == ((0.0, 0.0), (0.0, 1.0))
    assert shortest.length_nm[0, 1] == pytest.approx(geodesic_nm((0, 0), (1, 0)), rel=1e-12)


ROUND = [(round(math.cos(2 * math.pi * k / 16), 6), round(math.sin(2 * math.pi * k / 16), 6))
         for k in range(16)]
"""A 16-gon around (0, 0): a path between opposite sides hugs about half of it."""


@pytest.mark.parametrize(("ring", "points", "size"), [
    (NOTCH, ((1.5, 2.0), (1.5, -1.0)), 5),
    (ROUND, ((-1.02, 0.0), (1.02, 0.0)), 9),  # longer than 1 + log2(16): needs doubling
])
def test_all_within_fails_on_each_vertex_of_a_long_chain(ring, points, size):
    """Failing any one vertex of a long chain fails the leg; failing an unused one not."""
    shortest = ShortestPaths.build(points, Obstacles([ring]))
    path = shortest.path(0, 1)
    assert len(path) == size
    point_ok = np.ones((1, 2), dtype=bool)
    for k, v in enumerate(shortest.vertices):
        vertex_ok = np.ones((1, len(shortest.vertices)), dtype=bool)
        vertex_ok[0, k] = False
        assert bool(shortest.all_within(point_ok, vertex_ok)[0, 0, 1]) == (v not in path)
