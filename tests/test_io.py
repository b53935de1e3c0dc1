"""Loading instances and plans: every malformed input is rejected, naming the element."""

from __future__ import annotations

import copy
import json
import math

import pytest
from foundation_support import DATA, tiny_dict, tiny_plan
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mpp.errors import InstanceError, MppError, PlanError
from mpp.io import (
    instance_from_dict,
    instance_to_dict,
    load_instance,
    load_plan,
    plan_from_dict,
    plan_to_dict,
    write_json,
)

BROKEN = DATA / "broken"

# file stem (the rule it breaks) -> a fragment the error message must contain
BROKEN_MESSAGES = {
    "base_inside_nfz": "UAV 'u1': its base lies inside NFZ 'z1'",
    "boolean_as_number": "GCS 'g1'): 'coverage_nm' must be a number",
    "coordinate_not_a_number": "task 't2').geometry.coordinates: longitude must be a number",
    "coverage_not_positive": "GCS 'g1'): 'coverage_nm' must be > 0",
    "dependency_contradicts_fixed_windows": "(before 't2' 't1'): contradicts the tasks' fixed",
    "dependency_contradicts_one_fixed_window": "(meets 't1' 't2'): contradicts the tasks' fixed",
    "dependency_impossible_durations": "(during 't1' 't2'): impossible with durations",
    "dependency_on_itself": "relates task 't2' to itself",
    "dependency_unknown_task": "dependencies[0]: unknown task 't9'",
    "dependency_unknown_type": "unknown dependency type 'after'",
    "diff_uav_contradicts_same_uav_chain": "(diff_uav 't1' 't3'): contradicts the same_uav",
    "duplicate_gcs_id": "gcss[1]: duplicate id 'g1'",
    "duplicate_nfz_id": "nfzs[1]: duplicate id 'z1'",
    "duplicate_task_id": "tasks[1]: duplicate id 't1'",
    "duplicate_uav_id": "uavs[1]: duplicate id 'u1'",
    "fuel_above_max_fuel": "UAV 'u1'): fuel_kg 501 exceeds max_fuel_kg 500",
    "fuel_above_overridden_max_fuel": "UAV 'u1'): fuel_kg 500 exceeds max_fuel_kg 400",
    "fuel_not_a_number": "UAV 'u1'): 'fuel_kg' must be a number",
    "gcs_inside_nfz": "GCS 'g1': its position lies inside NFZ 'z1'",
    "geometry_wrong_for_kind": "task 't1').geometry: a TP task needs a Point geometry",
    "huge_number": "UAV 'u1'): 'fuel_kg' must be finite",
    "latitude_out_of_range": "UAV 'u1').base: latitude 91 is outside",
    "linestring_one_position": "task 't1').geometry: a LineString needs at least 2",
    "longitude_out_of_range": "GCS 'g1').position: longitude 181 is outside",
    "max_uavs_not_integer": "GCS 'g1'): 'max_uavs' must be an integer",
    "missing_name": "instance: 'name' is required",
    "missing_task_geometry": "task 't2'): 'geometry' is required",
    "missing_tasks": "instance: 'tasks' is required",
    "missing_uav_base": "UAV 'u1'): 'base' is required",
    "multi_uav_count_on_single_uav_kind": "task 't2'): uavs_required 2 on TP",
    "nan_number": "not valid JSON (NaN is not a JSON number)",
    "negative_duration": "task 't2'): 'duration_h' must be >= 0",
    "neither_window_nor_duration": "task 't1'): give exactly one of 'window'",
    "no_tasks": "'tasks' must list at least one task",
    "no_uavs": "'uavs' must list at least one UAV",
    "not_an_object": "instance: must be a JSON object, not an array",
    "not_json": "not valid JSON",
    "polygon_collinear": "task 't1').geometry.coordinates[0]: not a simple polygon",
    "polygon_self_intersecting": "NFZ 'bowtie').polygon: not a simple polygon",
    "polygon_too_few_vertices": "NFZ 'sliver').polygon: a polygon needs at least 3 distinct",
    "polygon_with_hole": "task 't1').geometry: a Polygon must have exactly one ring",
    "position_not_a_pair": "task 't1').geometry.coordinates: a position must be [lon, lat]",
    "profile_speed_zero": "UAV 'u1').profiles.slow: 'speed_kt' must be > 0",
    "same_uav_and_diff_uav": "(diff_uav 't2' 't1'): contradicts a same_uav",
    "same_uav_different_counts": "(same_uav 't1' 't2'): the tasks need different numbers",
    "task_inside_nfz": "task 't2': its geometry lies inside NFZ 'z1'",
    "task_polygon_centroid_inside_nfz": "task 't1': its geometry lies inside NFZ 'z1'",
    "task_unreachable": "task 't2': no path around the NFZs joins it to UAV 'u1'",
    "uavs_required_not_integer": "task 't2'): 'uavs_required' must be an integer",
    "uavs_required_zero": "task 't2'): 'uavs_required' must be >= 1",
    "unknown_gcs_type": "GCS 'g1'): unknown UAV type 'B52' in 'types'",
    "unknown_sensor_in_task_kind": "task_kinds.SCAN: unknown sensor 'LIDAR'",
    "unknown_sensor_on_uav": "UAV 'u1'): unknown sensor 'LIDAR'",
    "unknown_task_kind": "task 't2'): unknown task kind 'SPY'",
    "unknown_uav_type": "UAV 'u1'): unknown UAV type 'B52'",
    "window_and_duration": "task 't1'): give exactly one of 'window'",
    "window_end_before_start": "task 't1'): window end 2 is before its start 3",
    "window_not_a_pair": "task 't1'): 'window' must be [start_h, end_h]",
    "window_start_negative": "task 't1'): window start must be >= 0",
    "wrong_format": "'format' must be 'mpp-instance/1'",
}


def test_every_broken_file_has_an_expected_message():
    """The broken files and the table of expected messages list the same rules."""
    assert sorted(p.stem for p in BROKEN.glob("*.json")) == sorted(BROKEN_MESSAGES)


@pytest.mark.parametrize("rule", sorted(BROKEN_MESSAGES))
def test_broken_instance_is_rejected(rule):
    """Each broken file raises InstanceError naming the element and rule; nothing returns."""
    path = BROKEN / f"{rule}.json"
    loaded = None
    with pytest.raises(InstanceError) as info:
        loaded = load_instance(path)
    assert loaded is None
    assert BROKEN_MESSAGES[rule] in str(info.value)


def test_broken_files_differ_from_valid_by_one_rule():
    """The valid twin of a broken file loads, so the file fails for its named rule only."""
    for rule in ("window_end_before_start", "fuel_above_max_fuel", "duplicate_task_id"):
        data = json.loads((BROKEN / f"{rule}.json").read_text())
        if rule == "window_end_before_start":
            data["tasks"][0]["window"] = [2, 3]
        elif rule == "fuel_above_max_fuel":
            data["uavs"][0]["fuel_kg"] = 500
        else:
            data["tasks"][1]["id"] = "t2"
        assert instance_from_dict(data).name == "tiny"


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, 10**400])
def test_non_finite_numbers_in_a_dict_are_rejected(tiny, value):
    """NaN, infinities and integers too large for a float are rejected, naming the UAV."""
    tiny["uavs"][0]["fuel_kg"] = value
    with pytest.raises(InstanceError, match="UAV 'u1'.*'fuel_kg'"):
        instance_from_dict(tiny)


def test_unreadable_file_is_an_instance_error(tmp_path):
    """A missing file or a non-UTF-8 file is an InstanceError naming the path."""
    with pytest.raises(InstanceError, match="cannot read"):
        load_instance(tmp_path / "absent.json")
    bad = tmp_path / "latin1.json"
    bad.write_bytes(b'{"name": "caf\xe9"}')
    with pytest.raises(InstanceError, match="latin1.json"):
        load_instance(bad)


def test_loading_does_not_touch_or_keep_the_input(tiny):
    """instance_from_dict leaves its input unchanged and later edits do not reach it."""
    before = copy.deepcopy(tiny)
    inst = instance_from_dict(tiny)
    assert tiny == before
    tiny["tasks"][0]["window"][1] = 99
    tiny["name"] = "changed"
    assert instance_to_dict(inst) == before


def test_catalogue_defaults_and_task_points(tiny):
    """A URAV gets Table 4's figures; a polygon enters at its centroid, a line at its ends."""
    tiny["tasks"] += [
        {"id": "map", "kind": "MAP", "duration_h": 2, "uavs_required": 2,
         "geometry": {"type": "Polygon", "coordinates": [[[4, 0], [6, 0], [6, 1], [4, 1]]]}},
        {"id": "tri", "kind": "MON", "duration_h": 1,
         "geometry": {"type": "Polygon", "coordinates": [[[0, 3], [3, 3], [0, 6], [0, 3]]]}},
        {"id": "es", "kind": "ES", "duration_h": 1,
         "geometry": {"type": "LineString", "coordinates": [[1, 1], [2, 2], [3, 1]]}},
    ]
    inst = instance_from_dict(tiny)
    u = inst.uav("u1")
    assert (u.range_nm, u.autonomy_h, u.cost_per_h, u.max_speed_kt, u.max_fuel_kg) == (
        1000, 20, 5, 120, 500)
    assert set(u.sensors) == {"EOIR_VIDEO", "EOIR_THERMAL"}
    assert {k: (p.speed_kt, p.fuel_rate_kg_h) for k, p in u.profiles.items()} == {
        "economy": (80, 20), "fast": (120, 35)}
    assert (u.loiter.speed_kt, u.loiter.fuel_rate_kg_h) == (60, 15)
    assert inst.task("map").entry == pytest.approx((5, 0.5))
    assert inst.task("tri").entry == pytest.approx((1, 4))      # mean of the 3 vertices
    assert inst.task("es").entry == (1, 1) and inst.task("es").exit == (3, 1)
    assert inst.task("t1").duration_h == 1 and inst.task("t1").fixed
    assert not inst.task("map").fixed and inst.task("map").uavs_required == 2
    assert inst.task_speed_kt(u, "EOIR_VIDEO") == 90
    assert inst.capable_sensors(inst.task("es"), u) == ("EOIR_THERMAL",)


def test_concave_polygon_enters_at_its_area_centroid(tiny):
    """An L of a 2x1 and a 1x1 block has its area centroid at (5/6, 5/6), not a vertex mean."""
    ell = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]
    tiny["tasks"][0].update(kind="MAP", geometry={"type": "Polygon", "coordinates": [ell]})
    task = instance_from_dict(tiny).task("t1")
    assert task.entry == pytest.approx((5 / 6, 5 / 6)) and task.exit == task.entry
    assert task.checked_points[:6] == tuple(tuple(map(float, p)) for p in ell)


def test_open_and_closed_rings_are_the_same(tiny):
    """A ring given closed is stored like the same ring given open."""
    ring = [[10, 10], [11, 10], [11, 11]]
    tiny["nfzs"] = [{"id": "open", "polygon": ring}, {"id": "closed", "polygon": ring + [ring[0]]}]
    inst = instance_from_dict(tiny)
    assert inst.nfzs[0].polygon == inst.nfzs[1].polygon == ((10, 10), (11, 10), (11, 11))


def test_overrides(tiny):
    """Per-UAV and per-type overrides replace the catalogue's figures; profiles replace."""
    tiny["uav_types"] = {"URAV": {"range_nm": 700},
                         "KITE": {"range_nm": 50, "autonomy_h": 2, "cost_per_h": 0,
                                  "max_speed_kt": 30, "max_fuel_kg": 5, "sensors": ["CAM"],
                                  "profiles": {"glide": {"speed_kt": 20, "fuel_rate_kg_h": 0}},
                                  "loiter": {"speed_kt": 10, "fuel_rate_kg_h": 0}}}
    tiny["sensors"] = {"CAM": 25, "EOIR": {"speed_kt": 95}}
    tiny["task_kinds"] = {"TP": {"sensors": ["EOIR", "CAM"]}}
    tiny["uavs"][0]["profiles"] = {"cruise": {"speed_kt": 100, "fuel_rate_kg_h": 30}}
    tiny["uavs"].append({"id": "k1", "type": "KITE", "base": [0, 0], "fuel_kg": 5})
    tiny["gcss"][0]["types"].append("KITE")
    inst = instance_from_dict(tiny)
    u = inst.uav("u1")
    assert u.range_nm == 700 and u.autonomy_h == 20
    assert list(u.profiles) == ["cruise"]
    k = inst.uav("k1")
    assert (k.range_nm, k.sensors, list(k.profiles)) == (50, ("CAM",), ["glide"])
    assert inst.sensor_speeds_kt["CAM"] == 25 and inst.sensor_speeds_kt["EOIR"] == 95
    assert inst.task_kinds["TP"].sensors == {"EOIR", "CAM"}
    assert not inst.task_kinds["TP"].multi_uav
    assert inst.capable_sensors(inst.task("t1"), u) == ()


def test_feasible_dependencies_load(tiny):
    """Dependencies that the windows and durations allow are accepted."""
    tiny["tasks"][0].pop("window")
    tiny["tasks"][0]["duration_h"] = 3          # meets t2 at 5: starts at 2 >= 0
    tiny["dependencies"] = [{"type": "meets", "a": "t1", "b": "t2"},
                            {"type": "same_uav", "a": "t1", "b": "t2"},
                            {"type": "same_uav", "a": "t2", "b": "t1"}]
    assert len(instance_from_dict(tiny).dependencies) == 3
    tiny["tasks"][0]["duration_h"] = 5          # would start at 0: still fine
    assert instance_from_dict(tiny).dependencies[0].type == "meets"
    tiny["tasks"][0]["duration_h"] = 5.5        # would start at -0.5
    with pytest.raises(InstanceError, match="meets 't1' 't2'"):
        instance_from_dict(tiny)


@pytest.mark.parametrize(("relation", "ok"), [
    ("before", True), ("meets", False), ("overlaps", False), ("starts", False),
    ("during", False), ("finishes", False), ("equals", False),
])
def test_fixed_windows_decide_allen_relations(tiny, relation, ok):
    """With t1 = [2, 3] and t2 = [5, 6] fixed, only 't1 before t2' is possible."""
    tiny["dependencies"] = [{"type": relation, "a": "t1", "b": "t2"}]
    if ok:
        assert instance_from_dict(tiny).dependencies[0].type == relation
    else:
        with pytest.raises(InstanceError, match="contradicts the tasks' fixed windows"):
            instance_from_dict(tiny)


# ------------------------------------------------------------------------------ plans

@pytest.fixture
def inst(tiny):
    """The tiny instance, loaded."""
    return instance_from_dict(tiny)


def test_plan_round_trip(inst):
    """plan_to_dict then plan_from_dict gives back the same plan, with objectives."""
    plan = plan_from_dict(tiny_plan(), inst)
    data = plan_to_dict(plan, inst)
    assert set(data["objectives"]) == {"uavs", "flight_time_h", "fuel_kg", "distance_nm",
                                       "cost", "makespan_h"}
    assert plan_from_dict(data, inst) == plan
    assert plan.uavs["u1"].sequence == ("t1", "t2")


def mutate(data: dict, path: tuple, value) -> dict:
    """A copy of ``data`` with the item at ``path`` replaced by ``value``."""
    out = copy.deepcopy(data)
    node = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return out


@pytest.mark.parametrize(("path", "value", "fragment"), [
    (("tasks", "t9"), {"start_h": 1, "uavs": {}}, "the instance has no task 't9'"),
    (("tasks", "t1", "uavs", "u9"), {"sensor": "EOIR", "profile": "fast"},
     "the instance has no UAV 'u9'"),
    (("uavs", "u9"), {"gcs": "g1", "sequence": ["t1"], "return_profile": "fast"},
     "the instance has no UAV 'u9'"),
    (("uavs", "u1", "sequence"), ["t1", "t9"], "the instance has no task 't9'"),
    (("uavs", "u1", "sequence"), ["t1", "t1"], "lists a name twice"),
    (("uavs", "u1", "gcs"), 7, "plan.uavs.u1: 'gcs' must be a non-empty string"),
    (("uavs", "u1", "return_profile"), None, "'return_profile' is required"),
    (("tasks", "t1", "start_h"), "soon", "plan.tasks.t1: 'start_h' must be a number"),
    (("tasks", "t1", "start_h"), math.nan, "'start_h' must be finite"),
    (("tasks", "t1", "uavs", "u1", "sensor"), "", "'sensor' must be a non-empty string"),
    (("tasks", "t1", "uavs"), [], "'uavs' must be a JSON object"),
    (("format",), "mpp-instance/1", "'format' must be 'mpp-plan/1'"),
    (("instance",), "other", "is for instance 'other', not 'tiny'"),
    (("uavs", "u2"), {"sequence": [], "gcs": ["g1"]}, "plan.uavs.u2: 'gcs' must be"),
])
def test_malformed_plan_is_rejected(inst, path, value, fragment):
    """A plan naming unknown elements or holding wrong types raises PlanError naming it."""
    inst_dict = dict(instance_to_dict(inst))
    inst_dict["uavs"] = inst_dict["uavs"] + [{"id": "u2", "type": "URAV", "base": [0, 0],
                                              "fuel_kg": 1}]
    inst2 = instance_from_dict(inst_dict)
    with pytest.raises(PlanError) as info:
        plan_from_dict(mutate(tiny_plan(), path, value), inst2)
    assert fragment in str(info.value)


def test_idle_uav_needs_nothing(inst):
    """A UAV with an empty sequence needs no GCS or return profile."""
    data = tiny_plan()
    data["uavs"]["u1"] = {"sequence": []}
    assert plan_from_dict(data, inst).uavs["u1"].sequence == ()


def test_load_plan_from_file(inst, tmp_path):
    """load_plan reads a file; a broken file is a PlanError naming the path."""
    path = tmp_path / "plan.json"
    write_json(path, tiny_plan())
    assert load_plan(path, inst).tasks["t2"].start_h == 5
    path.write_text("{")
    with pytest.raises(PlanError, match="plan.json: not valid JSON"):
        load_plan(path, inst)


def test_write_json_is_atomic_and_careful(tmp_path):
    """write_json refuses to overwrite without force and never leaves a half-written file."""
    path = tmp_path / "sub" / "out.json"
    write_json(path, {"a": 1})
    assert json.loads(path.read_text()) == {"a": 1}
    with pytest.raises(MppError, match="exists already"):
        write_json(path, {"a": 2}, force=False)
    with pytest.raises(ValueError):
        write_json(path, {"a": math.nan})
    assert json.loads(path.read_text()) == {"a": 1}
    assert [p.name for p in path.parent.iterdir()] == ["out.json"]


# ------------------------------------------------------------------- property tests

RICH = tiny_dict()
RICH["sensors"] = {"CAM": 40}
RICH["task_kinds"] = {"SNAP": {"sensors": ["CAM", "EOIR_VIDEO"], "multi_uav": True}}
RICH["uavs"].append({"id": "u2", "type": "MALE", "base": [0, 1], "fuel_kg": 2000,
                     "range_nm": 4000, "profiles": {"eco": {"speed_kt": 140,
                                                            "fuel_rate_kg_h": 50}}})
RICH["gcss"].append({"id": "g2", "position": [1, 1], "max_uavs": 1, "types": ["MALE"],
                     "coverage_nm": 500})
RICH["nfzs"] = [{"id": "z1", "polygon": [[0.4, -0.2], [0.6, -0.2], [0.6, 0.3], [0.4, 0.3]]}]
RICH["tasks"] += [
    {"id": "m1", "kind": "MAP", "duration_h": 1.5, "uavs_required": 2,
     "geometry": {"type": "Polygon", "coordinates": [[[1, 1], [2, 1], [2, 2], [1, 2], [1, 1]]]}},
    {"id": "e1", "kind": "ES", "duration_h": 0.5,
     "geometry": {"type": "LineString", "coordinates": [[0, 2], [1, 3]]}},
]
RICH["dependencies"] = [{"type": "before", "a": "t1", "b": "m1"},
                        {"type": "diff_uav", "a": "e1", "b": "t2"}]

JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner,
                                                                 max_size=4),
    max_leaves=12,
)
"""Any JSON-like value, NaN and infinities included (a dict built in Python may hold them)."""
SETTINGS = settings(max_examples=200, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def paths(node, prefix: tuple = ()) -> list[tuple]:
    """Every key path inside a JSON value."""
    out = []
    items = node.items() if isinstance(node, dict) else (
        enumerate(node) if isinstance(node, list) else ())
    for k, v in items:
        out.append(prefix + (k,))
        out += paths(v, prefix + (k,))
    return out


def test_rich_instance_is_valid():
    """The seed of the mutation tests loads, so mutations start from a valid instance."""
    assert len(instance_from_dict(RICH).tasks) == 4


@st.composite
def mutated(draw, seed: dict) -> dict:
    """``seed`` with one to three items replaced by random JSON, deleted or duplicated."""
    data = copy.deepcopy(seed)
    for _ in range(draw(st.integers(1, 3))):
        where = paths(data)
        if not where:
            break
        path = draw(st.sampled_from(where))
        node = data
        for key in path[:-1]:
            node = node[key]
        action = draw(st.sampled_from(["replace", "delete", "duplicate"]))
        if action == "replace":
            node[path[-1]] = draw(JSON)
        elif action == "delete":
            del node[path[-1]]
        elif isinstance(node, list):
            node.append(copy.deepcopy(node[path[-1]]))
        else:
            node[path[-1] + "_"] = copy.deepcopy(node[path[-1]])
    return data


@SETTINGS
@given(JSON)
def test_random_json_is_an_instance_error_or_valid(value):
    """Random JSON makes instance_from_dict raise InstanceError (never anything else)."""
    with pytest.raises(InstanceError):
        instance_from_dict(value)


COLLECTIONS = ("uavs", "gcss", "nfzs", "tasks", "dependencies", "sensors", "task_kinds",
               "uav_types")
ELEMENT_KINDS = {"uavs": "UAV", "gcss": "GCS", "tasks": "task"}


def names_an_instance_element(message: str, data) -> bool:
    """Whether ``message`` starts by naming a part of ``data``: the instance itself, an
    entry of one of its collections by index or key (``tasks[2]``, ``sensors.CAM``), or
    an element by id (``UAV 'u1'``, ``tasks 'a' and 'b'``), followed by the rule."""
    prefixes = ["instance: "]
    if isinstance(data, dict):
        for key in COLLECTIONS:
            value = data.get(key)
            if isinstance(value, list):
                prefixes += [f"{key}[{i}]" for i in range(len(value))]
                ids = [e.get("id") for e in value if isinstance(e, dict)]
                ids = [i for i in ids if isinstance(i, str)]
                if key in ELEMENT_KINDS:
                    prefixes += [f"{ELEMENT_KINDS[key]} {i!r}: " for i in ids]
                if key == "tasks":
                    prefixes += [f"tasks {a!r} and {b!r}: " for a in ids for b in ids]
            elif isinstance(value, dict):
                prefixes += [f"{key}.{k}" for k in value]
    return message.startswith(tuple(prefixes)) and ": " in message


def names_a_plan_element(message: str, data) -> bool:
    """Whether ``message`` starts by naming the plan, or a task or UAV entry of
    ``data`` (``plan.tasks.t1``, ``plan.uavs.u2``), followed by the rule."""
    prefixes = ["plan: "]
    if isinstance(data, dict):
        for key in ("tasks", "uavs"):
            if isinstance(data.get(key), dict):
                prefixes += [f"plan.{key}.{k}: " for k in data[key]]
                prefixes += [f"plan.{key}.{k}.uavs.{u}: " for k, spec in data[key].items()
                             if isinstance(spec, dict) and isinstance(spec.get("uavs"), dict)
                             for u in spec["uavs"]]
    return message.startswith(tuple(prefixes))


@SETTINGS
@given(mutated(RICH))
def test_mutated_instance_is_an_instance_error_or_valid(data):
    """A mutated valid instance either loads or raises InstanceError, nothing else."""
    try:
        inst = instance_from_dict(data)
    except InstanceError as exc:
        assert names_an_instance_element(str(exc), data), str(exc)
    else:
        assert [t.id for t in inst.tasks] == [t["id"] for t in data["tasks"]]
        assert [u.id for u in inst.uavs] == [u["id"] for u in data["uavs"]]


RICH_PLAN = {
    "format": "mpp-plan/1", "instance": "tiny",
    "tasks": {"t1": {"start_h": 2, "uavs": {"u1": {"sensor": "EOIR_VIDEO", "profile": "fast"}}},
              "t2": {"start_h": 5, "uavs": {"u1": {"sensor": "EOIR_VIDEO", "profile": "fast"}}},
              "m1": {"start_h": 9.25, "uavs": {"u1": {"sensor": "CAM", "profile": "economy"},
                                            "u2": {"sensor": "MPR", "profile": "eco"}}},
              "e1": {"start_h": 1.125, "uavs": {"u2": {"sensor": "EOIR", "profile": "eco"}}}},
    "uavs": {"u1": {"gcs": "g1", "sequence": ["t1", "t2", "m1"], "return_profile": "economy"},
             "u2": {"gcs": "g2", "sequence": ["e1", "m1"], "return_profile": "eco"}},
}


@SETTINGS
@given(st.one_of(JSON, mutated(RICH_PLAN)))
def test_mutated_plan_is_a_plan_error_or_valid(data):
    """plan_from_dict raises only PlanError, and what it accepts can be evaluated."""
    from mpp.evaluate import evaluate

    inst = _rich_instance()
    try:
        plan = plan_from_dict(data, inst)
    except PlanError as exc:
        assert names_a_plan_element(str(exc), data), str(exc)
    else:
        written = plan_to_dict(plan, inst)
        assert plan_from_dict(json.loads(json.dumps(written)), inst) == plan
        assert written["tasks"] == {
            tid: {"start_h": spec["start_h"],
                  "uavs": {u: {"sensor": a["sensor"], "profile": a["profile"]}
                           for u, a in spec["uavs"].items()}}
            for tid, spec in data["tasks"].items()}
        assert [u for u, up in written["uavs"].items() if up["sequence"]] == [
            u for u, up in (data.get("uavs") or {}).items() if up.get("sequence")]
        for uid, up in written["uavs"].items():
            assert up["sequence"] == list(data["uavs"][uid].get("sequence") or [])
        verdict = evaluate(inst, plan)
        assert ("objectives" in written) == (verdict.objectives is not None)


_CACHE: dict = {}


def _rich_instance():
    """RICH loaded once (its geometry is cached on the instance)."""
    if "rich" not in _CACHE:
        _CACHE["rich"] = instance_from_dict(RICH)
    return _CACHE["rich"]
