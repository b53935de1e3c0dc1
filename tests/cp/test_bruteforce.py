"""The CP-SAT optimum of every objective against an independent brute force (evaluate +
GLOP over the start times; see `tests/bruteforce.py`) on tiny instances."""

from __future__ import annotations

import json
import math

import pytest
from bruteforce import (
    INFEASIBLE_NAMES,
    INSTANCES,
    brute_force,
    brute_force_named,
    count_decisions,
    instance_dict,
    load,
)

from mpp.cp.model import MissionModel
from mpp.cp.solve import Status, optimize
from mpp.errors import InfeasibleError
from mpp.evaluate import evaluate
from mpp.io import instance_from_dict, plan_to_dict
from mpp.model import OBJECTIVES

ABS = 1e-6
"""Evaluate's own rounding, beyond the model's resolution."""
NAMES = sorted(INSTANCES)


def _plan_json(name: str, plan) -> str:
    return json.dumps(plan_to_dict(plan, load(name)), sort_keys=True)


def test_hand_computed_optima():
    """Brute force on one URAV and one fixed TP equals the optima computed by hand.

    The URAV's base is (3W, 40N), the TP 0.5 degree due north with window [1, 2] h. The
    leg is a meridian arc: L = M(40.25 deg) * 0.5 deg with the meridian radius
    M = a(1 - e^2) / (1 - e^2 sin^2 phi)^1.5 = 6 335 439.3 m / 0.995 811 = 6 362 091 m,
    and 0.5 deg = 0.008 726 65 rad, so L = 55 519.7 m = 29.9783 NM both ways.
    - uavs = 1; makespan = window end + fastest return = 2 + L / 120 = 2.24982 h.
    - flight time: fast legs, no loiter: 1 + 2 L / 120 = 1.49964 h; cost = 5 * that
      = 7.49819.
    - fuel: economy burns 20 / 80 = 0.25 kg/NM < fast 35 / 120 = 0.2917 kg/NM, so
      0.25 * 2 L + 1 h * 15 kg/h (loiter rate while tasking) = 29.98915 kg.
    - distance: 2 L + 90 kt (EOIR_VIDEO or EOIR_THERMAL) * 1 h = 149.9566 NM.
    """
    length = 29.9783
    hand = {"uavs": 1.0, "makespan_h": 2 + length / 120,
            "flight_time_h": 1 + 2 * length / 120, "cost": 5 * (1 + 2 * length / 120),
            "fuel_kg": 0.25 * 2 * length + 15, "distance_nm": 2 * length + 90}
    got = brute_force(load("hand"))
    for name, value in hand.items():
        assert got.optima[name].value == pytest.approx(value, rel=2e-6), name


@pytest.mark.parametrize("name", NAMES)
def test_bruteforce_is_consistent(name):
    """Brute force stays small, finds every optimum, and its LP agrees with evaluate."""
    assert count_decisions(load(name)) < 20_000
    bf = brute_force_named(name)
    assert set(bf.optima) == set(OBJECTIVES)
    assert bf.rejected == []
    assert bf.disagreements == []


def test_instances_have_their_features():
    """The instances exercise what they claim (late take-off, NFZ detours, MAP crew)."""
    # mixed_loiter: the fuel optimum takes off for t1 later than it could, not loitering.
    plan = brute_force_named("mixed_loiter").optima["fuel_kg"].plan
    verdict = evaluate(load("mixed_loiter"), plan)
    (uid,) = [u for u, up in plan.uavs.items() if "t1" in up.sequence]
    assert verdict.timelines[uid].departure_h > 1.0
    assert all(v.loiter_h < 1e-6 for v in verdict.timelines[uid].visits)
    # nfz: the paths base -> t1 (z1) and t1 -> t2 (z2) detour.
    geo = load("nfz").geometry
    assert len(geo.path(int(geo.base_point[0]), int(geo.entry_point[0]))) > 2
    assert len(geo.path(int(geo.exit_point[0]), int(geo.entry_point[1]))) > 2
    # multi_map: every optimum flies m1 with two UAVs.
    for opt in brute_force_named("multi_map").optima.values():
        assert len(opt.plan.tasks["m1"].uavs) == 2


@pytest.mark.parametrize("relax", ["max_uavs", "types", "coverage"])
def test_gcs_rules_bind(relax):
    """Relaxing any one GCS rule of gcs_binding lowers its brute-force makespan."""
    data = instance_dict("gcs_binding")
    g1, g2 = data["gcss"]
    if relax == "max_uavs":
        g1["max_uavs"] = 2
    elif relax == "types":
        g2["types"].append("URAV")
    else:
        g2["coverage_nm"] = 300
    relaxed = brute_force(instance_from_dict(data)).optima["makespan_h"].value
    bound = brute_force_named("gcs_binding").optima["makespan_h"].value
    assert relaxed < bound - 0.1


def test_autonomy_binds():
    """Lifting the URAV's autonomy override in limits lowers the fuel optimum."""
    data = instance_dict("limits")
    del data["uavs"][0]["autonomy_h"]
    relaxed = brute_force(instance_from_dict(data)).optima["fuel_kg"].value
    assert relaxed < brute_force_named("limits").optima["fuel_kg"].value - 1.0


@pytest.mark.parametrize("objective", OBJECTIVES)
@pytest.mark.parametrize("name", NAMES)
def test_cp_optimum_equals_bruteforce(name, objective):
    """optimize() is OPTIMAL, its plan passes evaluate, its value is the brute-force one
    within what OPTIMAL means: at most two resolutions above it (CP values overstate a
    plan by at most one, and the proof stops within one), and its bound is below it."""
    inst = load(name)
    best = brute_force_named(name).optima[objective]
    result = optimize(inst, objective, time_limit=30)
    assert result.status is Status.OPTIMAL
    verdict = evaluate(inst, result.plan)
    assert verdict.feasible, [str(v) for v in verdict.violations]
    assert math.isclose(verdict.objectives[objective], result.value, rel_tol=1e-9,
                        abs_tol=1e-9)
    assert result.bound <= best.value + ABS
    resolution = MissionModel(inst).resolution(objective)
    assert best.value - ABS <= result.value <= best.value + 2 * resolution + ABS, (
        f"{name} {objective}: CP {result.value!r} vs brute force {best.value!r}\n"
        f"CP plan: {_plan_json(name, result.plan)}\n"
        f"brute-force plan: {_plan_json(name, best.plan)}")


@pytest.mark.parametrize("name", INFEASIBLE_NAMES)
def test_infeasible_instance(name):
    """An infeasible tiny instance: brute force finds nothing, CP proves it infeasible."""
    inst = load(name)
    assert brute_force(inst).optima == {}
    try:
        result = optimize(inst, "uavs", time_limit=30)
    except InfeasibleError:
        return
    assert result.status is Status.INFEASIBLE
