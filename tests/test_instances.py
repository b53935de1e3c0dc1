"""The paper's nine datasets (Table 8, "tab:datasets") and their hand-made reference plans.

Checks that every instance validates, that its composition is exactly the paper's Table 8
(typed here from the paper, not derived from the files), that every reference plan is
feasible, and that the constraints the instances were designed around really bind.
"""

from __future__ import annotations

import copy
import json
from collections import Counter
from pathlib import Path

import pytest
import shapely

from mpp import catalogue
from mpp.evaluate import evaluate
from mpp.geo import geodesic_nm
from mpp.io import instance_from_dict, load_instance, load_plan, plan_from_dict
from mpp.model import ALLEN_RELATIONS, OBJECTIVES, VEHICLE_RELATIONS

ROOT = Path(__file__).resolve().parents[1] / "instances"
IDS = ["1", "2", "3", "4a", "4b", "4c", "4d", "4e", "5"]

_SIX = {"MON": 2, "ES": 2, "TP": 2}
_FLEET4 = {"HALE": 1, "MALE": 1, "UCAV": 1, "URAV": 2}

# Table 8 of the seed paper: tasks by kind, UAVs by type, GCSs, NFZs, fixed, unfixed, deps.
TABLE8 = {
    "1": {"tasks": _SIX, "uavs": {"HALE": 1, "MALE": 1, "UCAV": 1, "URAV": 1},
          "gcss": 1, "nfzs": 0, "fixed": 6, "unfixed": 0, "deps": 0},
    "2": {"tasks": _SIX, "uavs": {"HALE": 1, "MALE": 1, "UCAV": 1, "URAV": 1},
          "gcss": 1, "nfzs": 1, "fixed": 6, "unfixed": 0, "deps": 0},
    "3": {"tasks": {"MAP": 3}, "uavs": {"HALE": 1, "MALE": 1},
          "gcss": 1, "nfzs": 0, "fixed": 0, "unfixed": 3, "deps": 0},
    "4a": {"tasks": _SIX, "uavs": _FLEET4, "gcss": 2, "nfzs": 2,
           "fixed": 6, "unfixed": 0, "deps": 0},
    "4b": {"tasks": _SIX, "uavs": _FLEET4, "gcss": 2, "nfzs": 2,
           "fixed": 3, "unfixed": 3, "deps": 0},
    "4c": {"tasks": _SIX, "uavs": _FLEET4, "gcss": 2, "nfzs": 2,
           "fixed": 3, "unfixed": 3, "deps": 1},
    "4d": {"tasks": _SIX, "uavs": _FLEET4, "gcss": 2, "nfzs": 2,
           "fixed": 0, "unfixed": 6, "deps": 0},
    "4e": {"tasks": _SIX, "uavs": _FLEET4, "gcss": 2, "nfzs": 2,
           "fixed": 0, "unfixed": 6, "deps": 3},
    "5": {"tasks": {"MON": 2, "ES": 1, "TP": 2, "MAP": 2},
          "uavs": {"MALE": 2, "UCAV": 1, "URAV": 2},
          "gcss": 3, "nfzs": 3, "fixed": 4, "unfixed": 3, "deps": 1},
}

WITH_NFZ = ["2", "4a", "4b", "4c", "4d", "4e", "5"]
MULTI_GCS = ["4a", "4b", "4c", "4d", "4e", "5"]


def raw_instance(name: str) -> dict:
    return json.loads((ROOT / f"{name}.json").read_text())


def raw_plan(name: str) -> dict:
    return json.loads((ROOT / "plans" / f"{name}.json").read_text())


def judge(inst_dict: dict, plan_dict: dict):
    instance = instance_from_dict(inst_dict)
    plan_dict = {k: v for k, v in plan_dict.items() if k not in ("instance", "objectives")}
    return evaluate(instance, plan_from_dict(plan_dict, instance))


def rules(verdict) -> set[int]:
    return {v.rule for v in verdict.violations}


def gcs_load(plan: dict) -> Counter:
    return Counter(u["gcs"] for u in plan["uavs"].values() if u["sequence"])


# ------------------------------------------------------------------ files and Table 8

def test_table8_lists_the_nine_datasets():
    assert sorted(TABLE8) == sorted(IDS)
    assert sorted(p.stem for p in ROOT.glob("*.json")) == sorted(IDS)
    assert sorted(p.stem for p in (ROOT / "plans").glob("*.json")) == sorted(IDS)


@pytest.mark.parametrize("name", IDS)
def test_instance_validates_and_is_named(name):
    raw = raw_instance(name)
    assert raw["format"] == "mpp-instance/1"
    instance = load_instance(ROOT / f"{name}.json")
    assert instance.name == name
    assert len(instance.description) > 40


@pytest.mark.parametrize("name", IDS)
def test_composition_equals_table8(name):
    instance = load_instance(ROOT / f"{name}.json")
    row = TABLE8[name]
    assert dict(Counter(t.kind for t in instance.tasks)) == row["tasks"]
    assert dict(Counter(u.type for u in instance.uavs)) == row["uavs"]
    assert len(instance.gcss) == row["gcss"]
    assert len(instance.nfzs) == row["nfzs"]
    assert sum(t.fixed for t in instance.tasks) == row["fixed"]
    assert sum(not t.fixed for t in instance.tasks) == row["unfixed"]
    assert len(instance.dependencies) == row["deps"]


@pytest.mark.parametrize("name", IDS)
def test_fuel_within_type_maximum(name):
    for u in raw_instance(name)["uavs"]:
        assert 0 < u["fuel_kg"] <= catalogue.UAV_TYPES[u["type"]]["max_fuel_kg"]


@pytest.mark.parametrize("name", IDS)
def test_fixed_windows_are_reachable(name):
    """Some capable UAV can reach each fixed task from its base by the window start."""
    instance = load_instance(ROOT / f"{name}.json")
    geo = instance.geometry
    for ti, task in enumerate(instance.tasks):
        if not task.fixed:
            continue
        assert 0 <= task.window[0] < task.window[1] <= 12
        lead = [geo.length_nm[geo.base_point[ui], geo.entry_point[ti]]
                / max(p.speed_kt for p in u.profiles.values())
                for ui, u in enumerate(instance.uavs) if instance.capable_sensors(task, u)]
        assert min(lead) <= task.window[0], task.id


def test_variants_4_share_one_geography():
    base = raw_instance("4a")
    for name in ["4b", "4c", "4d", "4e"]:
        other = raw_instance(name)
        for key in ("uavs", "gcss", "nfzs"):
            assert other[key] == base[key], (name, key)
        for ta, tb in zip(base["tasks"], other["tasks"], strict=True):
            assert (ta["id"], ta["kind"], ta["geometry"]) == (tb["id"], tb["kind"], tb["geometry"])
            window = tb.get("window", [0, 0])
            duration = tb.get("duration_h", window[1] - window[0])
            assert duration == pytest.approx(ta["window"][1] - ta["window"][0])


# ------------------------------------------------------------------ reference plans

@pytest.mark.parametrize("name", IDS)
def test_reference_plan_is_feasible(name):
    instance = load_instance(ROOT / f"{name}.json")
    raw = raw_plan(name)
    assert raw["format"] == "mpp-plan/1"
    assert raw["instance"] == name
    verdict = evaluate(instance, load_plan(ROOT / "plans" / f"{name}.json", instance))
    assert verdict.feasible, [str(v) for v in verdict.violations]
    for key in OBJECTIVES:
        assert raw["objectives"][key] == pytest.approx(verdict.objectives[key], rel=1e-9)


# ------------------------------------------------------------------ binding features

@pytest.mark.parametrize("name", [n for n in IDS if n != "3"])
def test_a_gcs_is_full_in_the_reference_plan(name):
    """Some GCS runs at max_uavs although more UAVs of its types could use it."""
    instance = load_instance(ROOT / f"{name}.json")
    geo = instance.geometry
    load = gcs_load(raw_plan(name))
    full = []
    for gi, g in enumerate(instance.gcss):
        eligible = [u for ui, u in enumerate(instance.uavs)
                    if u.type in g.types and geo.point_covered[gi, geo.base_point[ui]]]
        if load[g.id] == g.max_uavs < len(eligible):
            full.append(g.id)
    assert full


@pytest.mark.parametrize("name", MULTI_GCS)
def test_a_gcs_refuses_a_fleet_type(name):
    instance = load_instance(ROOT / f"{name}.json")
    fleet = {u.type for u in instance.uavs}
    assert any(fleet - g.types for g in instance.gcss)


@pytest.mark.parametrize("name", WITH_NFZ)
def test_a_flown_leg_goes_round_an_nfz(name):
    """A leg of the reference plan crosses an NFZ if flown straight, so its path is longer."""
    instance = load_instance(ROOT / f"{name}.json")
    geo = instance.geometry
    verdict = evaluate(instance, load_plan(ROOT / "plans" / f"{name}.json", instance))
    zones = [shapely.Polygon(z.polygon) for z in instance.nfzs]
    detours = []
    for timeline in verdict.timelines.values():
        for leg in timeline.legs:
            a, b = geo.points[leg.from_point], geo.points[leg.to_point]
            straight = shapely.LineString([a, b])
            if any(straight.crosses(z) or straight.within(z) for z in zones):
                assert leg.length_nm > geodesic_nm(a, b) + 0.5
                detours.append(leg.length_nm / geodesic_nm(a, b))
    assert detours and max(detours) > 1.05


@pytest.mark.parametrize(("name", "task", "uavs", "gcs", "radius", "distance"), [
    *[(n, "T2", ("R1", "R2"), "G2", 140, 144) for n in ["4a", "4b", "4c", "4d", "4e"]],
    ("5", "T5", ("R1",), "G2", 115, 135),
])
def test_urav_coverage_excludes_a_task(name, task, uavs, gcs, radius, distance):
    """The named URAVs can perform the task's kind, but no GCS that takes them covers it."""
    instance = load_instance(ROOT / f"{name}.json")
    geo = instance.geometry
    t = instance.task_index[task]
    g = instance.gcs(gcs)
    assert g.coverage_nm == radius
    far = max(geodesic_nm(g.position, p) for p in instance.tasks[t].checked_points)
    assert far == pytest.approx(distance, abs=1)
    for uid in uavs:
        u = instance.uav(uid)
        assert instance.capable_sensors(instance.tasks[t], u)
        ui = instance.uav_index[uid]
        usable = [gi for gi, h in enumerate(instance.gcss)
                  if u.type in h.types and geo.point_covered[gi, geo.base_point[ui]]]
        assert usable
        assert not any(geo.task_covered[gi, t] for gi in usable)


def _with_fuel(inst: dict, uid: str, fuel: float) -> dict:
    inst = copy.deepcopy(inst)
    for u in inst["uavs"]:
        if u["id"] == uid:
            u["fuel_kg"] = fuel
    return inst


def _plan(starts: dict, routes: dict, gcs: dict, returns: dict) -> dict:
    tasks: dict = {}
    for uid, seq in routes.items():
        for tid, sensor, profile in seq:
            tasks.setdefault(tid, {"start_h": starts[tid], "uavs": {}})["uavs"][uid] = {
                "sensor": sensor, "profile": profile}
    return {"format": "mpp-plan/1", "tasks": tasks,
            "uavs": {u: {"gcs": gcs[u], "sequence": [s[0] for s in seq],
                         "return_profile": returns[u]} for u, seq in routes.items()}}


def _fixed_starts(inst: dict) -> dict:
    return {t["id"]: t["window"][0] for t in inst["tasks"]}


@pytest.mark.parametrize("name", ["1", "2"])
def test_urav_fuel_binds_in_1_and_2(name):
    """R1 (150 kg) cannot escort T1 then T5; with a full tank (500 kg) it could."""
    inst = raw_instance(name)
    e = "economy"
    plan = _plan(_fixed_starts(inst),
                 {"R1": [("T1", "EOIR_THERMAL", e), ("T5", "EOIR_THERMAL", e)],
                  "H1": [("T2", "EOIR_VIDEO", e), ("T4", "EOIR_VIDEO", e), ("T6", "EOIR_VIDEO", e)],
                  "M1": [("T3", "EOIR", e)]},
                 {"R1": "G1", "H1": "G1", "M1": "G1"}, {"R1": e, "H1": e, "M1": e})
    verdict = judge(inst, plan)
    assert rules(verdict) == {7}
    assert all(v.elements == ("R1",) and "fuel" in v.message for v in verdict.violations)
    assert judge(_with_fuel(inst, "R1", 500), plan).feasible


@pytest.mark.parametrize("name", ["1", "2"])
def test_gcs_capacity_binds_in_1_and_2(name):
    """Four UAVs would be feasible except that G1 controls at most three."""
    inst = raw_instance(name)
    e = "economy"
    plan = _plan(_fixed_starts(inst),
                 {"R1": [("T1", "EOIR_THERMAL", e), ("T6", "EOIR_VIDEO", e)],
                  "H1": [("T2", "EOIR_VIDEO", e), ("T4", "EOIR_VIDEO", e)],
                  "M1": [("T3", "EOIR", e)], "C1": [("T5", "SAR", e)]},
                 {"R1": "G1", "H1": "G1", "M1": "G1", "C1": "G1"},
                 {"R1": e, "H1": e, "M1": e, "C1": e})
    verdict = judge(inst, plan)
    assert rules(verdict) == {3}
    assert inst["gcss"][0]["max_uavs"] == 3
    relaxed = copy.deepcopy(inst)
    relaxed["gcss"][0]["max_uavs"] = 4
    assert judge(relaxed, plan).feasible


def test_nfz_makes_2_costlier_than_1():
    one, two = raw_plan("1"), raw_plan("2")
    assert one["tasks"] == two["tasks"] and one["uavs"] == two["uavs"]
    assert two["objectives"]["distance_nm"] > one["objectives"]["distance_nm"] + 5


def test_multi_uav_maps_in_3():
    instance = load_instance(ROOT / "3.json")
    assert max(t.uavs_required for t in instance.tasks) == 2
    plan = raw_plan("3")
    a1 = plan["tasks"]["A1"]["uavs"]
    assert {u: a["sensor"] for u, a in a1.items()} == {"H1": "ISAR", "M1": "MPR"}


def test_male_fuel_binds_in_3():
    """M1 (450 kg) can join A1 and map A2 and A3 as well flying economy, not flying fast."""
    inst = raw_instance("3")
    instance = instance_from_dict(inst)
    geo = instance.geometry
    m1, base = instance.uav("M1"), geo.base_point[instance.uav_index["M1"]]
    assert m1.fuel_kg == 450
    a1, a2, a3 = (instance.task_index[t] for t in ("A1", "A2", "A3"))

    def plan(profile: str) -> dict:
        speed = m1.profiles[profile].speed_kt
        s_a2 = geo.length_nm[base, geo.entry_point[a2]] / speed
        s_a1 = s_a2 + 1.5 + geo.length_nm[geo.exit_point[a2], geo.entry_point[a1]] / speed
        s_a3 = s_a1 + 2.0 + geo.length_nm[geo.exit_point[a1], geo.entry_point[a3]] / speed
        routes = {"H1": [("A1", "ISAR", "economy")],
                  "M1": [("A2", "MPR", profile), ("A1", "MPR", profile), ("A3", "MPR", profile)]}
        return _plan({"A1": s_a1, "A2": s_a2, "A3": s_a3}, routes, {"H1": "G1", "M1": "G1"},
                     {"H1": "economy", "M1": profile})

    assert judge(inst, plan("economy")).feasible
    verdict = judge(inst, plan("fast"))
    assert rules(verdict) == {7}
    assert all(v.elements == ("M1",) and "fuel" in v.message for v in verdict.violations)
    assert judge(_with_fuel(inst, "M1", 500), plan("fast")).feasible


def test_urav_fuel_binds_in_4a():
    """R1 (150 kg) cannot fly T4, T5, T6 (the only feasible profile, fast, burns ~158 kg)."""
    inst = raw_instance("4a")
    plan = copy.deepcopy(raw_plan("4a"))
    plan["uavs"]["R1"], plan["uavs"]["R2"] = plan["uavs"]["R2"], plan["uavs"]["R1"]
    for task in plan["tasks"].values():
        task["uavs"] = {{"R1": "R2", "R2": "R1"}.get(u, u): a for u, a in task["uavs"].items()}
    verdict = judge(inst, plan)
    assert rules(verdict) == {7}
    assert all(v.elements == ("R1",) and "fuel" in v.message for v in verdict.violations)
    assert judge(_with_fuel(inst, "R1", 500), plan).feasible


def test_dependency_of_4c_binds():
    """4b's reference plan is fine in 4b but breaks 4c's 'T5 during T3'."""
    assert judge(raw_instance("4b"), raw_plan("4b")).feasible
    verdict = judge(raw_instance("4c"), raw_plan("4b"))
    assert rules(verdict) == {5}


def test_dependencies_of_4e_bind():
    """4d's reference plan is fine in 4d but breaks 4e's time dependencies."""
    assert judge(raw_instance("4d"), raw_plan("4d")).feasible
    verdict = judge(raw_instance("4e"), raw_plan("4d"))
    assert verdict.violations and rules(verdict) <= {5, 6}


def test_diff_uav_binds_in_4e():
    """H1 could monitor both T2 and T1 (as in 4d) but 4e's diff_uav forbids it."""
    inst = raw_instance("4e")
    plan = copy.deepcopy(raw_plan("4e"))
    # move T1 from R1 to H1, after T2
    instance = instance_from_dict(inst)
    geo = instance.geometry
    t2, t1 = instance.task_index["T2"], instance.task_index["T1"]
    start = (plan["tasks"]["T2"]["start_h"] + 2.0
             + geo.length_nm[geo.exit_point[t2], geo.entry_point[t1]] / 400)
    plan["tasks"]["T1"] = {"start_h": start,
                           "uavs": {"H1": {"sensor": "EOIR_VIDEO", "profile": "fast"}}}
    plan["uavs"]["H1"]["sequence"] = ["T2", "T1"]
    plan["uavs"]["R1"]["sequence"].remove("T1")
    verdict = judge(inst, plan)
    assert rules(verdict) == {6}


def test_dependencies_are_varied():
    types = [d["type"] for n in ["4c", "4e", "5"] for d in raw_instance(n).get("dependencies", [])]
    assert len({t for t in types if t in ALLEN_RELATIONS}) >= 3
    assert any(t in VEHICLE_RELATIONS for t in types)
    assert len(set(types)) == len(types)
