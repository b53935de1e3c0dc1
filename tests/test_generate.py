"""The mission generator: feasible references, determinism, binding features, the CLI."""

from __future__ import annotations

import copy
import json
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mpp import catalogue
from mpp.cli import main
from mpp.evaluate import evaluate
from mpp.generator import Mission, generate
from mpp.geo import Obstacles, geodesic_nm_many, polyline_nm
from mpp.io import instance_from_dict, load_instance, load_plan, plan_from_dict
from mpp.model import ALLEN_RELATIONS, VEHICLE_RELATIONS

LADDER = Path(__file__).resolve().parent.parent / "instances" / "ladder"


def reloaded(mission: Mission):
    """The mission's instance and plan after a JSON round trip, as files would give them."""
    instance = instance_from_dict(json.loads(json.dumps(mission.instance_data)))
    return instance, plan_from_dict(json.loads(json.dumps(mission.plan_data)), instance)


def text(data: dict) -> str:
    """The bytes `mpp.io.write_json` writes for ``data``."""
    return json.dumps(data, indent=1, allow_nan=False) + "\n"


@pytest.fixture(scope="module", params=[1, 2, 3])
def mission25(request) -> Mission:
    """A ladder-sized 25-task mission (10 UAVs, 4 GCSs, 8 NFZs) for three seeds."""
    return generate(25, 10, 4, 8, seed=request.param)


# ------------------------------------------------------------------ feasibility

@settings(max_examples=40, deadline=None)
@given(tasks=st.integers(1, 30), uavs=st.integers(1, 10), gcss=st.integers(1, 4),
       nfzs=st.integers(0, 6), share=st.floats(0.0, 1.0), seed=st.integers(0, 10**6),
       data=st.data())
def test_reference_plan_passes_evaluate(tasks, uavs, gcss, nfzs, share, seed, data):
    """For any size, the reference plan read back from JSON passes evaluate, and the
    mission has exactly the requested counts of tasks, UAVs, GCSs, NFZs, fixed windows
    and dependencies."""
    deps = data.draw(st.integers(0, min(15, tasks * (tasks - 1) // 2)), label="dependencies")
    mission = generate(tasks, uavs, gcss, nfzs, fixed_share=share, dependencies=deps,
                       seed=seed)
    instance, plan = reloaded(mission)
    verdict = evaluate(instance, plan)
    assert verdict.feasible, verdict.violations
    assert (len(instance.tasks), len(instance.uavs), len(instance.gcss), len(instance.nfzs),
            len(instance.dependencies)) == (tasks, uavs, gcss, nfzs, deps)
    assert sum(t.fixed for t in instance.tasks) == round(share * tasks)
    assert verdict.objectives == mission.evaluation.objectives


def test_hundred_tasks_thirty_uavs_is_the_stored_ladder_rung():
    """100 tasks x 30 UAVs: feasible, byte for byte the stored ladder file, and most of the
    fleet flies with several tasks each."""
    mission = generate(100, 30, 6, 20, seed=1)
    assert text(mission.instance_data) == (LADDER / "t100_s1.json").read_text()
    assert text(mission.plan_data) == (LADDER / "plans" / "t100_s1.json").read_text()
    instance = load_instance(LADDER / "t100_s1.json")
    verdict = evaluate(instance, load_plan(LADDER / "plans" / "t100_s1.json", instance))
    assert verdict.feasible
    flying = [u for u in mission.plan.uavs.values() if u.sequence]
    assert len(flying) >= 0.8 * 30
    assert sum(len(u.sequence) for u in flying) / len(flying) >= 3


# ------------------------------------------------------------------ determinism

def test_same_seed_same_bytes():
    """Two runs with one seed give identical instance and plan files."""
    a, b = generate(12, 6, 3, 4, seed=7), generate(12, 6, 3, 4, seed=7)
    assert text(a.instance_data) == text(b.instance_data)
    assert text(a.plan_data) == text(b.plan_data)


def test_different_seeds_different_missions():
    """Another seed moves the tasks."""
    a, b = generate(12, 6, 3, 4, seed=1), generate(12, 6, 3, 4, seed=2)
    assert [t.entry for t in a.instance.tasks] != [t.entry for t in b.instance.tasks]


@pytest.mark.parametrize("tasks, uavs, gcss, nfzs", [(6, 4, 2, 2), (12, 6, 3, 4)])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_ladder_files_regenerate_exactly(tasks, uavs, gcss, nfzs, seed):
    """The stored small rungs (written by another process) are what generate gives now."""
    mission = generate(tasks, uavs, gcss, nfzs, seed=seed)
    assert text(mission.instance_data) == (LADDER / f"t{tasks}_s{seed}.json").read_text()
    assert text(mission.plan_data) == (LADDER / "plans" / f"t{tasks}_s{seed}.json").read_text()


# ------------------------------------------------------------------ features

def test_every_kind_and_type_and_a_two_uav_map(mission25):
    """All four task kinds with their geometries, all four UAV types, and a MAP task
    performed by two UAVs."""
    instance = mission25.instance
    assert {t.kind for t in instance.tasks} == set(catalogue.TASK_KINDS)
    assert {u.type for u in instance.uavs} == set(catalogue.UAV_TYPES)
    for t in instance.tasks:
        assert t.geometry_type in catalogue.KIND_GEOMETRIES[t.kind]
    shared = [t for t in instance.tasks if t.uavs_required == 2]
    assert shared and all(t.kind == "MAP" for t in shared)
    for t in shared:
        assert len(mission25.plan.tasks[t.id].uavs) == 2


def test_an_nfz_blocks_a_straight_leg_from_a_base(mission25):
    """Some UAV's straight leg from its base to its first task crosses an NFZ, so the
    reference flies around it."""
    instance, plan = mission25.instance, mission25.plan
    obstacles = Obstacles([z.polygon for z in instance.nfzs])
    legs = [(instance.uav(u).base, instance.task(up.sequence[0]).entry)
            for u, up in plan.uavs.items() if up.sequence]
    ok = obstacles.admissible(np.array([a for a, _ in legs]), np.array([b for _, b in legs]))
    assert not ok.all()


def test_gcs_capacity_binds_somewhere(mission25):
    """At least one GCS controls exactly as many UAVs as it may in the reference."""
    load = Counter(up.gcs for up in mission25.plan.uavs.values() if up.sequence)
    assert any(load[g.id] == g.max_uavs for g in mission25.instance.gcss)


def test_coverage_is_just_enough(mission25):
    """With 10 % less coverage every GCS the reference uses loses one of its UAVs."""
    data = copy.deepcopy(mission25.instance_data)
    used = {up.gcs for up in mission25.plan.uavs.values() if up.sequence}
    for g in data["gcss"]:
        g["coverage_nm"] *= 0.9
    instance = instance_from_dict(data)
    verdict = evaluate(instance, plan_from_dict(mission25.plan_data, instance))
    uncovered = {v.elements[0] for v in verdict.violations
                 if v.rule == 3 and "coverage" in v.message}
    assert uncovered == used


def test_fuel_and_autonomy_have_margin_but_not_much(mission25):
    """Each flying UAV carries 1.3-1.6 times the fuel its reference route burns (or its
    maximum), and an autonomy override is 1.3-1.6 times its flight time."""
    verdict = mission25.evaluation
    overrides = {u["id"]: u.get("autonomy_h") for u in mission25.instance_data["uavs"]}
    for uid, timeline in verdict.timelines.items():
        uav = mission25.instance.uav(uid)
        ratio = uav.fuel_kg / timeline.fuel_kg
        assert 1.3 <= ratio <= 1.6 + 1 / timeline.fuel_kg or uav.fuel_kg == uav.max_fuel_kg
        if overrides[uid] is not None:
            assert 1.3 <= overrides[uid] / timeline.flight_time_h <= 1.6 + 0.1 / \
                timeline.flight_time_h


def test_plausible_geography(mission25):
    """Everything lies within a 900 NM wide theatre; tasks are a few NM in size and last
    0.3-2 h."""
    instance = mission25.instance
    points = np.array([u.base for u in instance.uavs] + [g.position for g in instance.gcss]
                      + [p for t in instance.tasks for p in t.checked_points])
    i, j = np.triu_indices(len(points), 1)
    assert geodesic_nm_many(points[i], points[j]).max() <= 900
    for t in instance.tasks:
        assert 0.3 - 1e-9 <= t.duration_h <= 2.0 + 1e-9  # a window's end - start
        assert polyline_nm((*t.coordinates, t.coordinates[0])) <= 60


def test_every_dependency_type_is_drawn():
    """With many dependencies, all seven Allen relations and both vehicle relations occur,
    and every one holds for the reference (evaluate's rules 5 and 6)."""
    types = Counter()
    for seed in (1, 2, 3):
        mission = generate(30, 8, 3, 4, dependencies=60, seed=seed)
        assert mission.evaluation.feasible
        types.update(d.type for d in mission.instance.dependencies)
    assert set(types) == set(ALLEN_RELATIONS) | set(VEHICLE_RELATIONS)


def test_unfixed_tasks_leave_real_slack():
    """Without fixed windows the reference still waits somewhere: a solver has room."""
    mission = generate(25, 10, 4, 8, fixed_share=0.0, seed=4)
    waits = [v.loiter_h for t in mission.evaluation.timelines.values() for v in t.visits]
    assert sum(waits) > 0.5


# ------------------------------------------------------------------ the command line

def test_cli_writes_a_mission_and_its_reference(tmp_path, capsys):
    """generate writes both files; evaluate accepts the plan for the instance."""
    inst, plan = tmp_path / "m.json", tmp_path / "ref.json"
    assert main(["generate", "--tasks", "8", "--uavs", "4", "--gcss", "2", "--nfzs", "3",
                 "--seed", "5", "-o", str(inst), "--plan", str(plan)]) == 0
    assert "FEASIBLE" in capsys.readouterr().out
    assert main(["evaluate", str(inst), str(plan)]) == 0


def test_cli_refuses_to_overwrite(tmp_path, capsys):
    """An existing output is kept (exit 2, one line) unless --force is given."""
    inst = tmp_path / "m.json"
    inst.write_text("keep")
    args = ["generate", "--tasks", "3", "--uavs", "2", "--seed", "1", "-o", str(inst)]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("mpp: error: ")
    assert inst.read_text() == "keep"
    assert main([*args, "--force"]) == 0
    assert load_instance(inst).name == "gen-t3-u2-s1"


@pytest.mark.parametrize("bad", [
    ["--tasks", "0"], ["--uavs", "0"], ["--gcss", "0"], ["--nfzs", "-1"],
    ["--fixed-share", "1.5"], ["--fixed-share", "-0.1"], ["--dependencies", "-1"],
    ["--dependencies", "11"], ["--tasks", "many"],
])
def test_cli_bad_arguments(bad, tmp_path, capsys):
    """A bad argument is one error line and exit 2, and nothing is written."""
    args = {"--tasks": "5", "--uavs": "3", "--seed": "1", "-o": str(tmp_path / "m.json")}
    args.update(dict(zip(bad[::2], bad[1::2], strict=True)))
    try:
        code = main(["generate", *[x for kv in args.items() for x in kv]])
    except SystemExit as exc:  # argparse's own checks (types) exit from the parser
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("mpp: error: ") and "Traceback" not in err[0]
    assert not (tmp_path / "m.json").exists()


def test_public_api():
    """``mpp.generate`` is the function; its package ``mpp.generator`` stays importable."""
    import mpp
    import mpp.generator.mission

    assert mpp.generate is mpp.generator.mission.generate
