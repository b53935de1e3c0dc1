"""The judge: hand-computed timelines and objectives, and each rule family violated."""

from __future__ import annotations

import pytest
from foundation_support import NM_PER_EQUATOR_DEGREE, plan_dict, tiny_dict, tiny_plan
from pyproj import Geod

from mpp.evaluate import Evaluation, evaluate
from mpp.io import instance_from_dict, plan_from_dict

G = NM_PER_EQUATOR_DEGREE
"""One degree of longitude along the equator, in NM."""
REFERENCE = Geod(ellps="WGS84")


def reference_nm(a, b) -> float:
    """pyproj's geodesic length of one straight leg, in NM."""
    return REFERENCE.inv(a[0], a[1], b[0], b[1])[2] / 1852


def judge(inst: dict, plan: dict) -> Evaluation:
    """Load both dicts and evaluate."""
    instance = instance_from_dict(inst)
    return evaluate(instance, plan_from_dict(plan, instance))


def broken(verdict: Evaluation) -> set[tuple[int, tuple[str, ...]]]:
    """The (rule, elements) pairs of a verdict's violations."""
    return {(v.rule, v.elements) for v in verdict.violations}


def with_second_urav(inst: dict) -> dict:
    """``inst`` with a second URAV, u2, at the same base."""
    inst["uavs"].append({"id": "u2", "type": "URAV", "base": [0, 0], "fuel_kg": 500})
    return inst


# ------------------------------------------------------------ hand-computed numbers

def test_loiter_between_two_fixed_tasks():
    """u1 flies 1 deg to t1 [2,3], 1 deg to t2 [5,6], loiters, flies 2 deg home (economy)."""
    v = judge(tiny_dict(), tiny_plan())
    assert v.feasible and v.violations == ()
    leg = G / 80                      # economy: 80 kt, 20 kg/h
    depart = 2 - leg
    loiter = 5 - 3 - leg              # s_2 - e_1 - d_2
    ret = 6 + 2 * G / 80
    flight = ret - depart
    distance = G + 90 * 1 + G + 60 * loiter + 90 * 1 + 2 * G   # task 90 kt, loiter 60 kt
    fuel = 20 * 4 * G / 80 + 15 * (1 + 1) + 15 * loiter       # tasks and loiter at 15 kg/h
    t = v.timelines["u1"]
    assert t.departure_h == pytest.approx(depart, rel=1e-12)
    assert [x.loiter_h for x in t.visits] == pytest.approx([0, loiter], rel=1e-12)
    assert t.return_h == pytest.approx(ret, rel=1e-12)
    assert dict(v.objectives) == pytest.approx({
        "uavs": 1, "flight_time_h": flight, "fuel_kg": fuel, "distance_nm": distance,
        "cost": 5 * flight, "makespan_h": ret}, rel=1e-12)
    assert flight == pytest.approx(6.2540, abs=1e-4) and distance == pytest.approx(495.35, abs=.01)


def test_profiles_per_leg_and_return():
    """Fast (120 kt, 35 kg/h) on leg 2 and home changes only those legs' times and fuel."""
    plan = tiny_plan()
    plan["tasks"]["t2"]["uavs"]["u1"]["profile"] = "fast"
    plan["uavs"]["u1"]["return_profile"] = "fast"
    v = judge(tiny_dict(), plan)
    loiter = 2 - G / 120
    ret = 6 + 2 * G / 120
    assert v.timelines["u1"].visits[1].loiter_h == pytest.approx(loiter)
    assert v.objectives["makespan_h"] == pytest.approx(ret)
    assert v.objectives["flight_time_h"] == pytest.approx(ret - (2 - G / 80))
    assert v.objectives["fuel_kg"] == pytest.approx(
        20 * G / 80 + 35 * G / 120 + 35 * 2 * G / 120 + 15 * (2 + loiter))
    assert v.objectives["distance_nm"] == pytest.approx(4 * G + 180 + 60 * loiter)


def test_task_speed_is_capped_by_max_speed():
    """A UAV whose max speed (50 kt) is below its sensor's (90 kt) performs at 50 kt."""
    inst = tiny_dict()
    inst["uavs"][0]["max_speed_kt"] = 50
    inst["tasks"] = inst["tasks"][:1]
    plan = plan_dict({"t1": (2, {"u1": ""})}, {"u1": ("g1", ["t1"])})
    v = judge(inst, plan)
    assert v.objectives["distance_nm"] == pytest.approx(G + 50 * 1 + G)


def test_multi_uav_map_task_and_polygon_centroid():
    """Two UAVs map a square around (1, 0): both fly 1 deg to its centroid and back."""
    inst = tiny_dict()
    inst["uavs"] = [{"id": "m", "type": "MALE", "base": [0, 0], "fuel_kg": 2500},
                    {"id": "h", "type": "HALE", "base": [2, 0], "fuel_kg": 6000}]
    inst["tasks"] = [{"id": "map", "kind": "MAP", "duration_h": 2, "uavs_required": 2,
                      "geometry": {"type": "Polygon",
                                   "coordinates": [[[0.5, -0.5], [1.5, -0.5], [1.5, 0.5],
                                                    [0.5, 0.5]]]}}]
    plan = plan_dict({"map": (3, {"m": "MPR", "h": "ISAR"})},
                     {"m": ("g1", ["map"]), "h": ("g1", ["map"])})
    v = judge(inst, plan)
    assert v.feasible, v.violations
    # MALE economy 150 kt @ 60, MPR 110 kt, loiter rate 50; HALE 300 kt @ 120, ISAR 150, 100
    ft_m, ft_h = 2 * G / 150 + 2, 2 * G / 300 + 2
    assert dict(v.objectives) == pytest.approx({
        "uavs": 2, "flight_time_h": ft_m + ft_h,
        "fuel_kg": 60 * 2 * G / 150 + 50 * 2 + 120 * 2 * G / 300 + 100 * 2,
        "distance_nm": 2 * G + 110 * 2 + 2 * G + 150 * 2,
        "cost": 10 * ft_m + 15 * ft_h, "makespan_h": 5 + G / 150})


def test_idle_uav_is_not_counted():
    """A UAV listed with an empty sequence does not fly and adds nothing."""
    inst = with_second_urav(tiny_dict())
    plan = tiny_plan()
    plan["uavs"]["u2"] = {"sequence": []}
    v = judge(inst, plan)
    assert v.feasible and v.objectives["uavs"] == 1 and set(v.timelines) == {"u1"}


BOX = [[1, -1], [3, -1], [3, 1.5], [1, 1.5]]
"""An NFZ across the equator, passed below (via (1, -1) and (3, -1)) from (0, 0) to (4, 0)."""


def detour_case(coverage_nm: float) -> tuple[dict, dict]:
    """u1 flies around BOX to a task at (4, 0), controlled from a GCS at (2, 4)."""
    inst = tiny_dict()
    inst["nfzs"] = [{"id": "box", "polygon": BOX}]
    inst["gcss"][0].update(position=[2, 4], coverage_nm=coverage_nm)
    inst["tasks"] = [{"id": "far", "kind": "TP", "window": [5, 6],
                      "geometry": {"type": "Point", "coordinates": [4, 0]}}]
    return inst, plan_dict({"far": (5, {"u1": ""})}, {"u1": ("g1", ["far"])})


def test_detour_length_in_objectives_and_vertex_coverage():
    """The leg around BOX counts its vertices' legs; a GCS must cover those vertices too."""
    gcs = (2, 4)
    chain = [(0, 0), (1, -1), (3, -1), (4, 0)]
    detour = sum(reference_nm(p, q) for p, q in zip(chain, chain[1:], strict=False))
    ends = max(reference_nm(gcs, p) for p in ((0, 0), (4, 0)))
    corner = max(reference_nm(gcs, p) for p in ((1, -1), (3, -1)))
    assert corner > ends
    v = judge(*detour_case(corner * 1.0001))
    assert v.feasible, v.violations
    assert v.objectives["distance_nm"] == pytest.approx(2 * detour + 90, rel=1e-9)
    assert v.objectives["flight_time_h"] == pytest.approx(2 * detour / 80 + 1, rel=1e-9)
    v = judge(*detour_case((ends + corner) / 2))
    assert broken(v) == {(3, ("g1", "u1"))}


# ----------------------------------------------------------------------- rule 1

def test_rule1_missing_task():
    """A task nobody performs is a rule 1 violation naming it."""
    plan = plan_dict({"t1": (2, {"u1": ""})}, {"u1": ("g1", ["t1"])})
    v = judge(tiny_dict(), plan)
    assert broken(v) == {(1, ("t2",))} and not v.feasible


def test_rule1_wrong_uav_count():
    """Two UAVs on a single-UAV task is a rule 1 violation naming the task."""
    plan = plan_dict({"t1": (2, {"u1": "", "u2": ""}), "t2": (5, {"u1": ""})},
                     {"u1": ("g1", ["t1", "t2"]), "u2": ("g1", ["t1"])})
    v = judge(with_second_urav(tiny_dict()), plan)
    assert broken(v) == {(1, ("t1",))}
    assert "has 2 UAVs, needs 1" in v.violations[0].message


def test_rule1_fixed_task_off_its_window():
    """A fixed task starting at 2.5 h instead of its window start 2 h breaks rule 1."""
    plan = tiny_plan()
    plan["tasks"]["t1"]["start_h"] = 2.5
    v = judge(tiny_dict(), plan)
    assert broken(v) == {(1, ("t1",))}


def test_rule1_negative_start():
    """An unfixed task starting at -0.5 h breaks rule 1 (and its departure rule 4)."""
    inst = tiny_dict()
    del inst["tasks"][0]["window"]
    inst["tasks"][0]["duration_h"] = 1
    plan = tiny_plan()
    plan["tasks"]["t1"]["start_h"] = -0.5
    v = judge(inst, plan)
    assert broken(v) == {(1, ("t1",)), (4, ("u1", "t1"))}


def test_rule1_assignment_and_sequence_disagree():
    """A task assigned but missing from the sequence, and the reverse, break rule 1."""
    plan = tiny_plan()
    plan["uavs"]["u1"]["sequence"] = ["t1"]
    assert (1, ("t2", "u1")) in broken(judge(tiny_dict(), plan))
    plan = tiny_plan()
    plan["uavs"]["u2"] = {"gcs": "g1", "sequence": ["t2"], "return_profile": "economy"}
    v = judge(with_second_urav(tiny_dict()), plan)
    assert (1, ("t2", "u2")) in broken(v)


# ----------------------------------------------------------------------- rule 2

def test_rule2_sensor_not_on_uav():
    """EOIR suits a TP task but a URAV does not carry it: rule 2, task and UAV named."""
    plan = tiny_plan()
    plan["tasks"]["t1"]["uavs"]["u1"]["sensor"] = "EOIR"
    assert broken(judge(tiny_dict(), plan)) == {(2, ("t1", "u1"))}


def test_rule2_sensor_not_accepted_by_kind():
    """A URAV carries EOIR_THERMAL but a MON task does not accept it: rule 2."""
    inst = tiny_dict()
    inst["tasks"][1]["kind"] = "MON"
    plan = tiny_plan()
    plan["tasks"]["t2"]["uavs"]["u1"]["sensor"] = "EOIR_THERMAL"
    assert broken(judge(inst, plan)) == {(2, ("t2", "u1"))}
    plan["tasks"]["t2"]["uavs"]["u1"]["sensor"] = "EOIR_VIDEO"
    assert judge(inst, plan).feasible


def test_rule2_unknown_sensor_and_profiles():
    """An unknown sensor, leg profile or return profile breaks rule 2; no objectives."""
    plan = tiny_plan()
    plan["tasks"]["t1"]["uavs"]["u1"]["sensor"] = "LIDAR"
    v = judge(tiny_dict(), plan)
    assert broken(v) == {(2, ("t1", "u1"))} and v.objectives is None
    plan = tiny_plan()
    plan["tasks"]["t2"]["uavs"]["u1"]["profile"] = "turbo"
    v = judge(tiny_dict(), plan)
    assert broken(v) == {(2, ("t2", "u1"))} and v.objectives is None
    plan = tiny_plan()
    plan["uavs"]["u1"]["return_profile"] = "glide"
    v = judge(tiny_dict(), plan)
    assert broken(v) == {(2, ("u1",))} and v.objectives is None


def test_rule2_profile_of_another_type():
    """A profile replaced per UAV is the only one it may use."""
    inst = tiny_dict()
    inst["uavs"][0]["profiles"] = {"cruise": {"speed_kt": 80, "fuel_rate_kg_h": 20}}
    assert (2, ("u1",)) in broken(judge(inst, tiny_plan()))
    plan = plan_dict({"t1": (2, {"u1": ""}), "t2": (5, {"u1": ""})},
                     {"u1": ("g1", ["t1", "t2"])}, profile="cruise", return_profile="cruise")
    assert judge(inst, plan).feasible


# ----------------------------------------------------------------------- rule 3

def test_rule3_gcs_refuses_type():
    """A GCS that only takes MALEs cannot control the URAV u1."""
    inst = tiny_dict()
    inst["gcss"][0]["types"] = ["MALE"]
    assert broken(judge(inst, tiny_plan())) == {(3, ("g1", "u1"))}


def test_rule3_unknown_gcs():
    """A flying UAV naming a GCS the instance lacks breaks rule 3."""
    plan = tiny_plan()
    plan["uavs"]["u1"]["gcs"] = "g9"
    assert broken(judge(tiny_dict(), plan)) == {(3, ("u1",))}


def test_rule3_capacity():
    """Two flying UAVs on a GCS with max_uavs 1 break rule 3; max_uavs 2 is fine."""
    inst = with_second_urav(tiny_dict())
    plan = plan_dict({"t1": (2, {"u1": ""}), "t2": (5, {"u2": ""})},
                     {"u1": ("g1", ["t1"]), "u2": ("g1", ["t2"])})
    assert judge(inst, plan).feasible
    inst["gcss"][0]["max_uavs"] = 1
    assert broken(judge(inst, plan)) == {(3, ("g1",))}


def test_rule3_coverage():
    """A GCS whose 1.5-degree radius misses t2 at 2 degrees breaks rule 3."""
    inst = tiny_dict()
    inst["gcss"][0]["coverage_nm"] = 1.5 * G
    assert broken(judge(inst, tiny_plan())) == {(3, ("g1", "u1"))}
    inst["gcss"][0]["coverage_nm"] = 2 * G * (1 + 1e-9)
    assert judge(inst, tiny_plan()).feasible


def test_rule3_coverage_of_the_base():
    """A GCS far from the UAV's base but covering the tasks still breaks rule 3."""
    inst = tiny_dict()
    inst["uavs"][0]["base"] = [-1, 0]
    inst["gcss"][0].update(position=[1.5, 0], coverage_nm=2 * G)   # base at 2.5 deg
    assert broken(judge(inst, tiny_plan())) == {(3, ("g1", "u1"))}
    inst["gcss"][0]["coverage_nm"] = 2.6 * G
    assert judge(inst, tiny_plan()).feasible


# ----------------------------------------------------------------------- rule 4

def test_rule4_negative_loiter():
    """t2 at 3.5 h cannot be reached by 3 + 0.75 h: rule 4 names u1 and t2."""
    inst = tiny_dict()
    inst["tasks"][1]["window"] = [3.5, 4.5]
    plan = tiny_plan()
    plan["tasks"]["t2"]["start_h"] = 3.5
    assert broken(judge(inst, plan)) == {(4, ("u1", "t2"))}


def test_rule4_zero_loiter_is_fine():
    """Arriving exactly at t2's start (3 h + 1 deg / 80 kt) is feasible."""
    inst = tiny_dict()
    start = 3 + G / 80
    inst["tasks"][1]["window"] = [start, start + 1]
    plan = tiny_plan()
    plan["tasks"]["t2"]["start_h"] = start
    v = judge(inst, plan)
    assert v.feasible and v.timelines["u1"].visits[1].loiter_h == pytest.approx(0, abs=1e-9)


def test_rule4_departure_before_zero():
    """t1 at 0.5 h needs a departure at 0.5 - 0.75 h < 0: rule 4 names u1 and t1."""
    inst = tiny_dict()
    inst["tasks"][0]["window"] = [0.5, 1.5]
    plan = tiny_plan()
    plan["tasks"]["t1"]["start_h"] = 0.5
    assert broken(judge(inst, plan)) == {(4, ("u1", "t1"))}
    inst["tasks"][0]["window"] = [G / 80, G / 80 + 1]    # departs at exactly 0
    plan["tasks"]["t1"]["start_h"] = G / 80
    assert judge(inst, plan).feasible


# ----------------------------------------------------------------------- rule 5

ALLEN_CASES = {
    # relation: (duration a, duration b, (s_a, s_b) satisfying, (s_a, s_b) violating)
    "before": (1, 1, (2, 3), (2, 2.5)),
    "meets": (1, 1, (2, 3), (2, 3.5)),
    "overlaps": (2, 2, (2, 3), (3, 2)),
    "starts": (1, 2, (2, 2), (2, 2.5)),
    "during": (1, 3, (3, 2), (4.5, 2)),
    "finishes": (1, 2, (3, 2), (2.5, 2)),
    "equals": (2, 2, (2, 2), (2, 2.5)),
}


def allen_case(relation: str, starts: tuple[float, float]) -> Evaluation:
    """t1 (by u1) and t2 (by u2) unfixed, related by ``relation``, started at ``starts``."""
    da, db, _, _ = ALLEN_CASES[relation]
    inst = with_second_urav(tiny_dict())
    for task, d in zip(inst["tasks"], (da, db), strict=True):
        del task["window"]
        task["duration_h"] = d
    inst["dependencies"] = [{"type": relation, "a": "t1", "b": "t2"}]
    plan = plan_dict({"t1": (starts[0], {"u1": ""}), "t2": (starts[1], {"u2": ""})},
                     {"u1": ("g1", ["t1"]), "u2": ("g1", ["t2"])})
    return judge(inst, plan)


@pytest.mark.parametrize("relation", sorted(ALLEN_CASES))
def test_rule5_allen_relation_satisfied(relation):
    """Intervals chosen by hand to satisfy the relation give a feasible plan."""
    v = allen_case(relation, ALLEN_CASES[relation][2])
    assert v.feasible, v.violations


@pytest.mark.parametrize("relation", sorted(ALLEN_CASES))
def test_rule5_allen_relation_violated(relation):
    """Intervals chosen by hand to break the relation give one rule 5 violation."""
    v = allen_case(relation, ALLEN_CASES[relation][3])
    assert broken(v) == {(5, ("t1", "t2"))}
    assert relation in v.violations[0].message


def test_rule5_tolerance():
    """'meets' holds with a 5e-7 h gap and fails with a 1e-5 h gap."""
    assert allen_case("meets", (2, 3 + 5e-7)).feasible
    assert not allen_case("meets", (2, 3 + 1e-5)).feasible


# ----------------------------------------------------------------------- rule 6

@pytest.mark.parametrize(("relation", "same_plan_ok"), [("same_uav", True), ("diff_uav", False)])
def test_rule6_vehicle_relations(relation, same_plan_ok):
    """same_uav needs one UAV set for both tasks; diff_uav needs disjoint sets."""
    inst = with_second_urav(tiny_dict())
    inst["dependencies"] = [{"type": relation, "a": "t1", "b": "t2"}]
    one = tiny_plan()
    two = plan_dict({"t1": (2, {"u1": ""}), "t2": (5, {"u2": ""})},
                    {"u1": ("g1", ["t1"]), "u2": ("g1", ["t2"])})
    ok, bad = (one, two) if same_plan_ok else (two, one)
    assert judge(inst, ok).feasible
    assert broken(judge(inst, bad)) == {(6, ("t1", "t2"))}


# ----------------------------------------------------------------------- rule 7

FLIGHT = 4 + 3 * G / 80                         # FT of tiny_plan, by hand (see the loiter test)
DISTANCE = 3.25 * G + 300
FUEL = G + 60 - 15 * G / 80


@pytest.mark.parametrize(("field", "value", "what"), [
    ("autonomy_h", FLIGHT, "flight time"),
    ("range_nm", DISTANCE, "distance"),
    ("fuel_kg", FUEL, "fuel"),
])
def test_rule7_limits(field, value, what):
    """A limit equal to the hand-computed use holds; 1e-5 below it breaks rule 7."""
    inst = tiny_dict()
    inst["uavs"][0][field] = value
    assert judge(inst, tiny_plan()).feasible
    inst["uavs"][0][field] = value * (1 - 1e-5)
    v = judge(inst, tiny_plan())
    assert broken(v) == {(7, ("u1",))}
    assert what in v.violations[0].message


def test_unreachable_leg_is_a_violation_not_infinity():
    """A UAV that cannot do a task and cannot reach it either gets violations, no inf."""
    import json

    from mpp.cli import evaluation_to_dict
    from mpp.io import plan_to_dict

    inst = tiny_dict()
    frame = [[[1, -1], [3, -1], [3, -0.5], [1, -0.5]], [[1, 0.5], [3, 0.5], [3, 1], [1, 1]],
             [[1, -1], [1.5, -1], [1.5, 1], [1, 1]], [[2.5, -1], [3, -1], [3, 1], [2.5, 1]]]
    inst["nfzs"] = [{"id": f"z{i}", "polygon": p} for i, p in enumerate(frame)]
    inst["uavs"][0].update(base=[2, 0], sensors=["EOIR_THERMAL"])   # enclosed by the frame
    inst["tasks"] = [{"id": "far", "kind": "MON", "window": [5, 6],
                      "geometry": {"type": "Point", "coordinates": [5, 0]}}]
    inst["uavs"].append({"id": "u2", "type": "URAV", "base": [5, 1], "fuel_kg": 500})
    inst["gcss"][0]["coverage_nm"] = 5000
    instance = instance_from_dict(inst)
    plan = plan_from_dict(plan_dict({"far": (5, {"u1": "EOIR_THERMAL"})},
                                    {"u1": ("g1", ["far"])}), instance)
    v = evaluate(instance, plan)
    assert {(2, ("far", "u1")), (4, ("u1", "far"))} <= broken(v)
    assert v.objectives is None
    json.dumps(evaluation_to_dict(v), allow_nan=False)
    json.dumps(plan_to_dict(plan, instance), allow_nan=False)


def escort_case(line: list[list[float]], coverage_nm: float = 1000) -> Evaluation:
    """u1 escorts along ``line`` (ES, 1 h, EOIR_THERMAL) and flies home from its end."""
    inst = tiny_dict()
    inst["gcss"][0]["coverage_nm"] = coverage_nm
    inst["tasks"] = [{"id": "es", "kind": "ES", "window": [2, 3],
                      "geometry": {"type": "LineString", "coordinates": line}}]
    plan = plan_dict({"es": (2, {"u1": "EOIR_THERMAL"})}, {"u1": ("g1", ["es"])})
    return judge(inst, plan)


def test_linestring_enters_at_first_and_exits_at_last_vertex():
    """An escort from 1 to 3 deg east: 1 deg out, 90 kt for 1 h, 3 deg home."""
    v = escort_case([[1, 0], [3, 0]])
    assert v.feasible
    assert v.objectives["distance_nm"] == pytest.approx(G + 90 + 3 * G)
    assert v.objectives["makespan_h"] == pytest.approx(3 + 3 * G / 80)


def test_linestring_middle_vertex_must_be_covered():
    """A GCS covering the escort's ends but not its middle vertex (1, 3) breaks rule 3."""
    middle = reference_nm((0, 0), (1, 3))
    assert middle > 2 * G
    assert escort_case([[1, 0], [1, 3], [2, 0]], middle * 1.0001).feasible
    v = escort_case([[1, 0], [1, 3], [2, 0]], (middle + 2 * G) / 2)
    assert broken(v) == {(3, ("g1", "u1"))}


def test_outbound_path_vertices_must_be_covered():
    """Only the outbound leg rounds BOX's far corners: uncovered, they alone break rule 3."""
    gcs = (2, 4)
    corner = max(reference_nm(gcs, p) for p in ((1, -1), (3, -1)))
    others = max(reference_nm(gcs, p) for p in ((0, 0), (4, 0), (4, 2), (0, 2)))
    assert corner > others

    def case(coverage_nm: float) -> Evaluation:
        inst = tiny_dict()
        inst["nfzs"] = [{"id": "box", "polygon": BOX}]
        inst["gcss"][0].update(position=list(gcs), coverage_nm=coverage_nm)
        inst["tasks"] = [{"id": "es", "kind": "ES", "window": [5, 6], "geometry": {
            "type": "LineString", "coordinates": [[4, 0], [4, 2], [0, 2]]}}]
        plan = plan_dict({"es": (5, {"u1": "EOIR_THERMAL"})}, {"u1": ("g1", ["es"])})
        return judge(inst, plan)

    assert case(corner * 1.0001).feasible
    assert broken(case((corner + others) / 2)) == {(3, ("g1", "u1"))}
