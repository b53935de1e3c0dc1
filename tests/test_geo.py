"""Geodesic lengths, admissible legs and shortest paths around no-fly zones."""

from __future__ import annotations

import math

import numpy as np
import pytest
from foundation_support import NM_PER_EQUATOR_DEGREE, tiny_dict
from pyproj import Geod

from mpp.geo import Obstacles, geodesic_nm, geodesic_nm_many, polyline_nm
from mpp.io import instance_from_dict

REFERENCE = Geod(ellps="WGS84")
QUARTER_MERIDIAN_M = 10_001_965.729
"""The published WGS84 distance from the equator to a pole along a meridian."""


def reference_nm(a: tuple[float, float], b: tuple[float, float]) -> float:
    """pyproj's geodesic length of one leg in NM: the reference for straight legs."""
    return REFERENCE.inv(a[0], a[1], b[0], b[1])[2] / 1852


def test_degree_of_longitude_on_equator():
    """One degree along the equator is a*pi/180 = 60.1077 NM (published value)."""
    assert geodesic_nm((0, 0), (1, 0)) == pytest.approx(NM_PER_EQUATOR_DEGREE, rel=1e-9)
    assert geodesic_nm((0, 0), (1, 0)) == pytest.approx(60.1077, abs=1e-4)
    assert geodesic_nm((10, 0), (-20, 0)) == pytest.approx(30 * NM_PER_EQUATOR_DEGREE, rel=1e-9)


def test_quarter_meridian():
    """Equator to pole along a meridian is the published 10 001 965.729 m."""
    assert geodesic_nm((0, 0), (0, 90)) == pytest.approx(QUARTER_MERIDIAN_M / 1852, abs=1e-5)
    assert geodesic_nm((37, -90), (37, 0)) == pytest.approx(QUARTER_MERIDIAN_M / 1852, abs=1e-5)


def test_degree_of_latitude_at_equator():
    """The meridian arc from 0 to 1 degree north matches the series formula (Helmert)."""
    a, f = 6378137.0, 1 / 298.257223563
    n = f / (2 - f)
    big_a = a / (1 + n) * (1 + n**2 / 4 + n**4 / 64)
    phi = math.radians(1)
    arc = big_a * (phi - 1.5 * n * math.sin(2 * phi) + 15 / 16 * n**2 * math.sin(4 * phi))
    assert geodesic_nm((5, 0), (5, 1)) == pytest.approx(arc / 1852, rel=1e-7)


def test_vectorised_and_polyline_agree_with_sum_of_legs():
    """`geodesic_nm_many` and `polyline_nm` add up equatorial degrees."""
    a = np.array([[0, 0], [1, 0], [3, 0]])
    b = np.array([[1, 0], [3, 0], [6, 0]])
    assert geodesic_nm_many(a, b) == pytest.approx(np.array([1, 2, 3]) * NM_PER_EQUATOR_DEGREE)
    assert polyline_nm([(0, 0), (1, 0), (3, 0), (6, 0)]) == pytest.approx(
        6 * NM_PER_EQUATOR_DEGREE)
    assert polyline_nm([(4, 4)]) == 0.0


SQUARE = [(1, -1), (3, -1), (3, 1), (1, 1)]


@pytest.mark.parametrize(("a", "b", "ok"), [
    ((0, 0), (4, 0), False),      # crosses the interior
    ((0, -1), (4, -1), True),     # runs along the bottom edge
    ((1, -1), (3, -1), True),     # exactly the bottom edge
    ((0, 2), (2, 0), False),      # cuts the corner (1, 1) through the interior
    ((0, 2), (2, 2), True),       # passes above
    ((0, 0), (2, 2), True),       # touches only the vertex (1, 1)
    ((1, -1), (3, 1), False),     # the diagonal, vertex to vertex
    ((1, 0), (0, 0), True),       # starts on the boundary, goes outwards
    ((1, 0), (2, 0), False),      # starts on the boundary, goes inwards
    ((5, 5), (5, 5), True),       # degenerate, outside
    ((2, 0), (2, 0), False),      # degenerate, inside
])
def test_admissible_legs(a, b, ok):
    """A leg is admissible iff it misses the NFZ interior; boundary and vertices are fine."""
    obstacles = Obstacles([SQUARE])
    assert obstacles.admissible(np.array([a]), np.array([b])).tolist() == [ok]


def detour_instance(polygon: list[list[float]], task: list[float]):
    """The tiny instance with one NFZ and one task at ``task``; the UAV base at (0, 0)."""
    d = tiny_dict()
    d["nfzs"] = [{"id": "z1", "polygon": polygon}]
    d["tasks"] = [{"id": "t1", "kind": "TP",
                   "geometry": {"type": "Point", "coordinates": task}, "window": [5, 6]}]
    return instance_from_dict(d)


def test_square_nfz_forces_detour_via_near_corners():
    """A box across the equator [1,3]x[-0.5,1] is passed below, via (1,-0.5) and (3,-0.5)."""
    inst = detour_instance([[1, -0.5], [3, -0.5], [3, 1], [1, 1], [1, -0.5]], [4, 0])
    geo = inst.geometry
    base, entry = int(geo.base_point[0]), int(geo.entry_point[0])
    chain = [(0, 0), (1, -0.5), (3, -0.5), (4, 0)]
    assert [tuple(p) for p in geo.path(base, entry)] == chain
    expected = sum(reference_nm(p, q) for p, q in zip(chain, chain[1:], strict=False))
    assert geo.length_nm[base, entry] == pytest.approx(expected, rel=1e-12)
    assert expected > 4 * NM_PER_EQUATOR_DEGREE  # it is a real detour
    back = geo.path(entry, base)
    assert [tuple(p) for p in back] == chain[::-1]
    assert geo.length_nm[entry, base] == pytest.approx(expected, rel=1e-9)


def test_detour_goes_over_when_over_is_shorter():
    """The same box shifted north ([1,3]x[-1,0.5]) is passed above."""
    inst = detour_instance([[1, -1], [3, -1], [3, 0.5], [1, 0.5]], [4, 0])
    geo = inst.geometry
    chain = [(0, 0), (1, 0.5), (3, 0.5), (4, 0)]
    assert [tuple(p) for p in geo.path(int(geo.base_point[0]), int(geo.entry_point[0]))] == chain
    expected = sum(reference_nm(p, q) for p, q in zip(chain, chain[1:], strict=False))
    assert geo.length_nm[geo.base_point[0], geo.entry_point[0]] == pytest.approx(expected)


def test_leg_touching_a_vertex_is_straight():
    """A triangle whose apex (1, 1) touches the line y = x does not bend the path."""
    inst = detour_instance([[1, 1], [2, 1], [2, 0]], [2, 2])
    geo = inst.geometry
    b, e = int(geo.base_point[0]), int(geo.entry_point[0])
    assert [tuple(p) for p in geo.path(b, e)] == [(0, 0), (2, 2)]
    assert geo.length_nm[b, e] == pytest.approx(reference_nm((0, 0), (2, 2)), rel=1e-12)


def test_task_on_nfz_boundary_is_reached():
    """A task on the NFZ's edge is allowed and reached straight from outside."""
    inst = detour_instance([[1, -1], [3, -1], [3, 1], [1, 1]], [1, 0])
    geo = inst.geometry
    b, e = int(geo.base_point[0]), int(geo.entry_point[0])
    assert geo.length_nm[b, e] == pytest.approx(NM_PER_EQUATOR_DEGREE, rel=1e-9)


def test_coverage_tables():
    """A GCS covers a point within its radius and not one beyond it."""
    d = tiny_dict()
    d["gcss"][0]["coverage_nm"] = 1.5 * NM_PER_EQUATOR_DEGREE   # covers 1 deg, not 2
    geo = instance_from_dict(d).geometry
    assert geo.task_covered[0].tolist() == [True, False]
    assert bool(geo.point_covered[0, geo.base_point[0]])
    assert bool(geo.leg_covered[0, geo.base_point[0], geo.entry_point[0]])
    assert not geo.leg_covered[0, geo.base_point[0], geo.entry_point[1]]


def test_vertices_inside_another_nfz_are_not_waypoints():
    """Two overlapping boxes: the corners buried in the other box are dropped as waypoints."""
    a = [(1, -1), (3, -1), (3, 1), (1, 1)]
    b = [(2, 0.5), (4, 0.5), (4, 2), (2, 2)]
    assert set(Obstacles([a, b]).vertices) == set(a + b) - {(3, 1), (2, 0.5)}
