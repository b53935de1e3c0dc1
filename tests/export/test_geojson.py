"""`plan_to_geojson`: an RFC 7946 FeatureCollection of a plan and its mission."""

from __future__ import annotations

import json

import pytest
import shapely

from mpp.errors import PlanError
from mpp.evaluate import evaluate
from mpp.export import plan_to_geojson
from mpp.io import instance_from_dict, plan_from_dict
from mpp.model import FrozenMap, Plan, TaskPlan


def by_role(collection: dict, role: str) -> list[dict]:
    return [f for f in collection["features"] if f["properties"]["role"] == role]


def test_feature_collection_is_json(five):
    """The export is a FeatureCollection of Features that survives a JSON round trip."""
    collection = plan_to_geojson(*five)
    assert collection["type"] == "FeatureCollection"
    assert all(f["type"] == "Feature" for f in collection["features"])
    assert json.loads(json.dumps(collection, allow_nan=False)) == collection
    assert collection["feasible"] is True and collection["instance"] == "5"


def test_geometry_types(five):
    """Routes are LineStrings, NFZs Polygons, GCSs and bases Points, tasks as given."""
    instance, plan = five
    collection = plan_to_geojson(instance, plan)
    assert {f["geometry"]["type"] for f in by_role(collection, "route")} == {"LineString"}
    assert {f["geometry"]["type"] for f in by_role(collection, "nfz")} == {"Polygon"}
    assert {f["geometry"]["type"] for f in by_role(collection, "gcs")} == {"Point"}
    assert {f["geometry"]["type"] for f in by_role(collection, "base")} == {"Point"}
    tasks = {f["properties"]["id"]: f["geometry"]["type"] for f in by_role(collection, "task")}
    assert tasks == {t.id: t.geometry_type for t in instance.tasks}
    assert len(by_role(collection, "nfz")) == len(instance.nfzs)


def test_lon_lat_order(five):
    """Coordinates are [lon, lat]: GCS G1 (Zaragoza) at [-1.041, 41.666], T4 at Lleida."""
    instance, plan = five
    collection = plan_to_geojson(instance, plan)
    gcs = {f["properties"]["id"]: f["geometry"]["coordinates"] for f in by_role(collection, "gcs")}
    assert gcs["G1"] == [-1.041, 41.666]
    t4 = next(f for f in by_role(collection, "task") if f["properties"]["id"] == "T4")
    assert t4["geometry"]["coordinates"] == list(instance.task("T4").entry)
    assert 0 < t4["geometry"]["coordinates"][0] < 1 and 41 < t4["geometry"]["coordinates"][1]
    base = next(f for f in by_role(collection, "base") if "R1" in f["properties"]["uavs"])
    assert base["geometry"]["coordinates"] == [1.167, 41.147]


AROUND = {
    "format": "mpp-instance/1", "name": "around",
    "description": "One URAV flies round a clockwise NFZ to an escort line, then to a "
                   "clockwise MON square and home under the NFZ.",
    "uavs": [{"id": "R1", "type": "URAV", "base": [0.0, 0.0], "fuel_kg": 500}],
    "gcss": [{"id": "G1", "position": [1.5, 0.5], "max_uavs": 1, "types": ["URAV"],
              "coverage_nm": 300}],
    "nfzs": [{"id": "Z1", "polygon": [[0.9, -0.5], [0.9, 0.2], [1.1, 0.2], [1.1, -0.5]]}],
    "tasks": [
        {"id": "E1", "kind": "ES", "duration_h": 1.0, "geometry": {
            "type": "LineString", "coordinates": [[2.0, 0.0], [2.0, 1.0], [3.0, 1.0]]}},
        {"id": "M1", "kind": "MON", "duration_h": 0.5, "geometry": {
            "type": "Polygon",
            "coordinates": [[[2.5, -0.9], [2.5, -0.7], [2.7, -0.7], [2.7, -0.9]]]}},
    ],
}
AROUND_PLAN = {
    "tasks": {"E1": {"start_h": 2.0, "uavs": {"R1": {"sensor": "EOIR_THERMAL",
                                                     "profile": "fast"}}},
              "M1": {"start_h": 5.0, "uavs": {"R1": {"sensor": "EOIR_VIDEO",
                                                     "profile": "fast"}}}},
    "uavs": {"R1": {"gcs": "G1", "sequence": ["E1", "M1"], "return_profile": "fast"}},
}
AROUND_ROUTE = [
    [0.0, 0.0], [0.9, 0.2], [1.1, 0.2],  # over Z1 (0.2 above the direct line, 0.5 below)
    [2.0, 0.0], [2.0, 1.0], [3.0, 1.0],  # along the escort line, entry to exit
    [2.6, -0.8],                         # M1's centroid
    [0.9, -0.5],                         # under Z1: the line from the centroid passes
    [0.0, 0.0],                          # below (1.1, -0.5) (y = -0.535 there)
]
"""The route of AROUND_PLAN, vertex by vertex, worked out by hand."""


@pytest.fixture(scope="module")
def around():
    """The AROUND mission and its plan."""
    instance = instance_from_dict(AROUND)
    return instance, plan_from_dict(AROUND_PLAN, instance)


def test_route_vertices_around_an_nfz_and_along_an_escort(around):
    """The route is base, Z1's upper corners, the escort line's three vertices, the MON
    centroid, Z1's lower west corner, base: the whole vertex list known by hand."""
    collection = plan_to_geojson(*around)
    assert collection["feasible"] is True
    (route,) = by_role(collection, "route")
    coords = route["geometry"]["coordinates"]
    assert len(coords) == len(AROUND_ROUTE)
    for got, want in zip(coords, AROUND_ROUTE, strict=True):
        assert got == pytest.approx(want, abs=1e-12)


@pytest.mark.parametrize("which", ["around", "five"])
def test_rings_closed_and_counter_clockwise(which, request):
    """Every polygon ring is closed and its exterior runs counter-clockwise (shapely's
    is_ccw), also for rings given clockwise (AROUND's NFZ and MON square), and it has
    the vertices it was given."""
    instance, plan = request.getfixturevalue(which)
    collection = plan_to_geojson(instance, plan)
    polygons = [f for f in collection["features"] if f["geometry"]["type"] == "Polygon"]
    assert polygons
    given = {z.id: z.polygon for z in instance.nfzs} | {
        t.id: t.coordinates for t in instance.tasks if t.geometry_type == "Polygon"}
    for feature in polygons:
        (ring,) = feature["geometry"]["coordinates"]
        assert ring[0] == ring[-1] and len(ring) >= 4
        assert shapely.LinearRing(ring).is_ccw
        assert {tuple(p) for p in ring} == set(given[feature["properties"]["id"]])
    if which == "around":
        assert not any(shapely.LinearRing(r).is_ccw for r in given.values())


def test_route_properties_match_evaluation(five):
    """Each route carries its UAV's sequence, GCS and evaluated totals, base to base."""
    instance, plan = five
    timelines = evaluate(instance, plan).timelines
    routes = by_role(plan_to_geojson(instance, plan), "route")
    assert {f["properties"]["uav"] for f in routes} == set(timelines)
    for f in routes:
        p = f["properties"]
        uav, timeline = instance.uav(p["uav"]), timelines[p["uav"]]
        assert p["type"] == uav.type and p["gcs"] == plan.uavs[uav.id].gcs
        assert p["sequence"] == list(plan.uavs[uav.id].sequence)
        assert p["distance_nm"] == pytest.approx(timeline.distance_nm)
        assert p["fuel_kg"] == pytest.approx(timeline.fuel_kg)
        assert p["flight_time_h"] == pytest.approx(timeline.flight_time_h)
        coords = f["geometry"]["coordinates"]
        assert coords[0] == coords[-1] == list(uav.base)


def test_route_avoids_nfz_through_path_vertices(five):
    """A route bending around an NFZ passes through the NFZ's vertices (M1 around Z2)."""
    instance, plan = five
    m1 = next(f for f in by_role(plan_to_geojson(instance, plan), "route")
              if f["properties"]["uav"] == "M1")
    z2 = {tuple(p) for p in instance.nfzs[1].polygon}
    assert z2 & {tuple(p) for p in m1["geometry"]["coordinates"]}


def test_task_and_gcs_properties(five):
    """Tasks carry kind, window or duration, start and UAVs; GCSs their limits."""
    instance, plan = five
    collection = plan_to_geojson(instance, plan)
    t6 = next(f["properties"] for f in by_role(collection, "task")
              if f["properties"]["id"] == "T6")
    assert t6["kind"] == "MAP" and t6["window"] == list(instance.task("T6").window)
    assert t6["start_h"] == plan.tasks["T6"].start_h and sorted(t6["uavs"]) == ["M1", "M2"]
    g2 = next(f["properties"] for f in by_role(collection, "gcs")
              if f["properties"]["id"] == "G2")
    assert g2["max_uavs"] == 2 and g2["types"] == ["MALE", "URAV"]
    assert g2["coverage_nm"] == 115 and sorted(g2["uavs"]) == ["M1", "R1"]


def test_untimed_plan_is_rejected(five):
    """A plan whose UAV lacks an assignment cannot be timed: PlanError."""
    instance, plan = five
    tasks = dict(plan.tasks)
    tasks["T1"] = TaskPlan(tasks["T1"].start_h, FrozenMap())
    with pytest.raises(PlanError, match="cannot be timed"):
        plan_to_geojson(instance, Plan(FrozenMap(tasks), plan.uavs))
