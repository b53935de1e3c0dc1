"""Random tiny missions: `optimize` and `exact_front` against the brute force.

A bounded version of ``scripts/crosscheck.py`` (tests/random_missions.py draws the
missions; mission ``k`` of seed ``S`` comes from ``random.Random(f"{S}:{k}")``). The
hand-made reproducers at the end are the mismatches that crosscheck found or that
reading the model predicted, each minimised, kept as regression tests since their fixes.
"""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest
from random_missions import brute, check_front, check_optima, close, small_mission
from scenario_missions import small_scenario

from mpp.cp.solve import Solver, Status
from mpp.cp.symmetry import interchangeable
from mpp.evaluate import evaluate
from mpp.io import instance_from_dict

DATA = Path(__file__).resolve().parents[1] / "data" / "crosscheck"
LIMIT = 1500  # decision sets per mission: keeps each brute force under a second
SEEDS = ["pytest:0", "pytest:3", "pytest:6", "pytest:19", "pytest:21", "pytest:29",
         "pytest:31", "pytest:37"]
"""Feasible missions with NFZs, dependencies, two-UAV MAPs and binding limits among them."""
KNOWN_BAD_SEEDS = ["pytest:24", "pytest:32"]
"""Seeds that once mismatched (see `test_formerly_bad_seed`)."""
FRONT_CASES = [("pytest:3", ("distance_nm", "makespan_h")),
               ("pytest:19", ("fuel_kg", "makespan_h")),
               ("pytest:31", ("cost", "uavs")),
               ("pytest:0", ("distance_nm", "makespan_h", "fuel_kg")),  # 24 brute points
               ("pytest:31", ("distance_nm", "makespan_h", "fuel_kg"))]  # 15


def _mission(seed: str):
    data, instance, decision_sets = small_mission(random.Random(seed), LIMIT)
    return data, instance, brute(instance, decision_sets)


def _show(problems: list[dict]) -> str:
    return "\n".join(str({k: v for k, v in p.items() if not k.endswith("_plan")})
                     for p in problems)


@pytest.mark.parametrize("seed", SEEDS)
def test_optima_match_brute_force(seed):
    data, instance, reference = _mission(seed)
    assert reference.vectors, "the seeds are chosen feasible"
    assert not reference.suspicious
    problems = check_optima(instance, reference, workers=1)  # one worker: deterministic
    assert not problems, f"{data}\n{_show(problems)}"


@pytest.mark.parametrize(("seed", "objectives"), FRONT_CASES)
def test_exact_front_matches_brute_force(seed, objectives):
    data, instance, reference = _mission(seed)
    problems = check_front(instance, reference, objectives, time_limit=60, workers=1)
    assert not problems, f"{data}\n{_show(problems)}"


SCENARIOS = [("s1:29", False), ("s1:53", False), ("s1:155", False), ("s1:378", False),
             ("tw:1", True), ("tw:110", True)]
"""Feasible missions of the independent generator (`scenario_missions`, ``True``: its
twins' mode), each with two or three interchangeable UAVs, all but tw:1 with two- or
three-UAV tasks (s1:378), with Allen chains (s1:29, s1:155, tw:1), a no-fly wall (s1:53,
s1:155), capacity-1 GCSs and fuel, range or autonomy that binds."""


@pytest.mark.parametrize(("seed", "twins"), SCENARIOS)
def test_scenario_missions_match_brute_force(seed, twins):
    """The optima, and the distance/makespan front whole and cut after two sub-solves
    (the certificate's path: exact where it says so, else within its gap)."""
    data, instance, decision_sets = small_scenario(random.Random(seed), LIMIT * 2, twins)
    reference = brute(instance, decision_sets)
    assert reference.vectors and not reference.suspicious, "the seeds are chosen feasible"
    assert interchangeable(instance), "the seeds are chosen with twins"
    problems = check_optima(instance, reference, workers=1)
    for budget in (None, 2):
        problems += check_front(instance, reference, ("distance_nm", "makespan_h"),
                                time_limit=60, workers=1, max_subsolves=budget)
    assert not problems, f"{data}\n{_show(problems)}"


@pytest.mark.parametrize("seed", KNOWN_BAD_SEEDS)
def test_formerly_bad_seed(seed):
    """These once came back with a task a few 1e-5 h early (the decoder's LP was capped by
    each UAV's rounded CP return time, `RETIME_CAP`); the LP now only keeps the objectives
    the solve constrains."""
    data, instance, reference = _mission(seed)
    problems = check_optima(instance, reference, workers=1)
    assert not problems, f"{data}\n{_show(problems)}"


# ------------------------------------------------------------------------ reproducers

def _pt(lon, lat):
    return {"type": "Point", "coordinates": [lon, lat]}


def _line(*pts):
    return {"type": "LineString", "coordinates": [list(p) for p in pts]}


def _gcs(lon, lat, types, coverage, max_uavs=2):
    return {"id": "g1", "position": [lon, lat], "max_uavs": max_uavs, "types": types,
            "coverage_nm": coverage}


RETIME_CAP = {  # found by crosscheck (seed pytest:32), minimised
    "format": "mpp-instance/1", "name": "retime_cap",
    "uavs": [{"id": "u2", "type": "UCAV", "base": [-2.9009, 39.6146], "fuel_kg": 9000.0},
             {"id": "u3", "type": "MALE", "base": [-2.8295, 40.1308], "fuel_kg": 2500.0}],
    "gcss": [_gcs(-3.3182, 39.7125, ["URAV", "MALE", "HALE", "UCAV"], 82.3, 3)],
    "tasks": [{"id": "t1", "kind": "MAP", "duration_h": 0.243, "uavs_required": 2,
               "geometry": {"type": "Polygon", "coordinates": [[
                   [-2.6492, 40.3695], [-2.6581, 40.4239], [-2.7311, 40.423],
                   [-2.7634, 40.348], [-2.6828, 40.3041]]]}},
              {"id": "t3", "kind": "ES", "window": [1.949, 3.172],
               "geometry": _line((-2.667, 40.2224), (-2.4755, 40.0107))}],
}
"""The flight-time optimum starts t1 as late as u2's leg to the fixed t3 allows. The
CP start is a unit earlier (rounding) and the decoder's LP keeps u3's return within its
CP return time, so the plan is 5.7e-5 h (2.8e-5 relative) above the optimum."""

NFZ_COVERAGE = {
    "format": "mpp-instance/1", "name": "nfz_coverage",
    "uavs": [{"id": "u1", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500}],
    "gcss": [_gcs(-3.87352, 40.25, ["URAV"], 44.0, 1)],
    "nfzs": [{"id": "z1", "polygon": [[-3.65514, 40.23333], [-2.86897, 40.23333],
                                      [-2.86897, 40.26667], [-3.65514, 40.26667]]}],
    "tasks": [{"id": "X", "kind": "TP", "geometry": _pt(-3.0, 40.5), "duration_h": 0.3},
              {"id": "S1", "kind": "ES", "duration_h": 0.2,
               "geometry": _line((-3.67698, 40.21667), (-3.67698, 40.28333))},
              {"id": "S2", "kind": "ES", "duration_h": 0.2,
               "geometry": _line((-3.69882, 40.28333), (-3.69882, 40.21667))}],
}
"""The shortest paths base <-> X bend round the NFZ's east end, outside the coverage;
the plan S1, X, S2 goes round the west end inside it. The precheck demands covered
base -> X and X -> base paths, drops X and declares the mission infeasible."""

ES_REACH = {
    "format": "mpp-instance/1", "name": "es_reach",
    "uavs": [{"id": "u1", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500}],
    "gcss": [_gcs(-3.0, 40.0, ["URAV"], 300, 1)],
    "tasks": [{"id": "X", "kind": "TP", "geometry": _pt(-3.0, 40.83333),
               "window": [0.25, 0.55]},
              {"id": "E1", "kind": "ES", "duration_h": 0.1,
               "geometry": _line((-3.0, 40.01667), (-3.0, 40.81667))}],
}
"""E1 enters 1 NM from the base and exits 1 NM from X: flying it (0.1 h) reaches X by
0.12 h, but the precheck bounds the arrival by the direct 50 NM at full speed (0.42 h)
and declares X unreachable by 0.25 h."""

ES_MAKESPAN = {
    "format": "mpp-instance/1", "name": "es_makespan",
    "uavs": [{"id": "u1", "type": "URAV", "base": [-3.0, 40.0], "fuel_kg": 500},
             {"id": "u2", "type": "UCAV", "base": [-2.97816, 40.0], "fuel_kg": 9000}],
    "gcss": [_gcs(-3.0, 40.0, ["URAV", "UCAV"], 300)],
    "tasks": [{"id": "X", "kind": "MON", "geometry": _pt(-3.0, 40.83333),
               "window": [0.5, 0.8]},
              {"id": "E2", "kind": "ES", "duration_h": 0.1,
               "geometry": _line((-2.97816, 40.81667), (-2.97816, 40.01667))}],
}
"""The URAV flies X then E2 home (makespan 0.924 h); the model's 'some UAV ends t and
flies home' bound takes the direct 50 NM home from X (>= 1.217 h), so CP-SAT proves
1.215 optimal and may return the plan where u2 flies E2 (makespan 1.216; with one
worker it does)."""

ORDER_TIE = {  # found by crosscheck (seed s7, mission 49), minimised
    "format": "mpp-instance/1", "name": "order_tie",
    "uavs": [{"id": "u1", "type": "UCAV", "base": [-3.3417, 40.3152], "fuel_kg": 9000.0},
             {"id": "u2", "type": "UCAV", "base": [-3.3625, 39.6738], "fuel_kg": 9000.0,
              "range_nm": 160.4}],
    "gcss": [{"id": "g2", "position": [-2.8566, 40.0414], "max_uavs": 3,
              "types": ["URAV", "MALE", "HALE", "UCAV"], "coverage_nm": 300.0}],
    "tasks": [{"id": "t2", "kind": "TP", "geometry": _pt(-3.3326, 39.7374), "duration_h": 0.377},
              {"id": "t3", "kind": "ES", "window": [0.571, 1.042],
               "geometry": _line((-3.5304, 39.419), (-3.464, 39.3366))}],
}
"""u2 flies t2 then t3, or t3 then t2: their costs differ by 3.7e-6 relative, less than
the CP model's resolution, and with 8 workers CP-SAT proved the dearer order optimal."""

REPRODUCERS = {
    "retime_cap": (RETIME_CAP, ("flight_time_h",)),
    "nfz_coverage": (NFZ_COVERAGE, ("distance_nm",)),
    "es_reach": (ES_REACH, ("distance_nm",)),
    "es_makespan": (ES_MAKESPAN, ("makespan_h",)),
}


@pytest.mark.parametrize("name", list(REPRODUCERS))
def test_reproducer(name):
    """Each formerly wrong optimum (see the reproducers' notes) now equals brute force."""
    data, objectives = REPRODUCERS[name]
    instance = instance_from_dict(data)
    reference = brute(instance)
    assert reference.vectors
    problems = check_optima(instance, reference, objectives, workers=1)  # deterministic
    assert not problems, _show(problems)


@pytest.mark.parametrize("name", ["181", "1564", "2323", "416"])
def test_front_keeps_a_chain_of_near_tied_points(name):
    """Crosscheck missions (seed 7) whose fronts hold long chains of points 2e-4 h apart:
    a tie filter once collapsed 79 Pareto points into one; now each brute-force point is
    matched and no exact point is beaten. In 416 two points differed by 1e-14 NM of
    float noise, which once kept a dominated point."""
    data = json.loads((DATA / f"front_chain_{name}.json").read_text())
    instance = instance_from_dict(data)
    # no time limit: a proof cut short by a loaded machine is not what this tests
    problems = check_front(instance, brute(instance), ("distance_nm", "makespan_h"),
                           time_limit=None, workers=1)
    assert not problems, _show(problems)


def test_a_mission_whose_solve_aborted_in_cp_sat_presolve():
    """Crosscheck mission c19:52 (2 tasks, 2 UAVs): CP-SAT's symmetry detection aborted
    the whole process in presolve on its flight-time solve (OR-Tools 9.15, "Check
    failed: context_->VarToConstraints(var).empty()"), which `configure` now turns off;
    every optimum equals the brute force's."""
    data = json.loads((DATA / "presolve_abort_c19_52.json").read_text())
    instance = instance_from_dict(data)
    reference = brute(instance)
    assert reference.vectors
    problems = check_optima(instance, reference, workers=1)
    assert not problems, _show(problems)


def test_polish_finds_the_true_optimum_within_the_resolution():
    """`Solver.polish` turns a CP optimum into the truly best plan of its band: here the
    dearer of ORDER_TIE's two orders, proven optimal among the plans that fly its legs
    (assumptions), becomes the brute force's optimum."""
    instance = instance_from_dict(ORDER_TIE)
    reference = brute(instance)
    solver = Solver(instance)
    mm = solver.mission
    dearer = solver.solve(["cost"], workers=1, assumptions=[
        a.literal for a in mm.arcs
        if (instance.uavs[a.u].id, a.i, a.j) == ("u2", 0, 1 + mm.nodes[a.u].index(1))
        and a.profile == "fast"])
    assert dearer.status == Status.OPTIMAL
    assert dearer.plan.uavs["u2"].sequence == ("t3", "t2")
    assert not close(dearer.value, reference.optima["cost"])  # the premise: it is dearer
    polished = solver.polish(dearer)
    assert polished.plan.uavs["u2"].sequence == ("t2", "t3")
    assert evaluate(instance, polished.plan).feasible
    assert close(polished.value, reference.optima["cost"])
    assert polished.bound == dearer.bound


CUT_SEEDS = ["pytest:6", "pytest:23", "pytest:31"]
"""Missions whose distance/makespan fronts (2, 4 and 3 brute-force points), cut after 1-5
sub-solves, are left open, closed by the certificate or proven by the sweep."""


def test_fronts_cut_short_keep_their_promise():
    """Distance/makespan fronts cut after 1 to 5 sub-solves, the certificate's path
    (relaxations, fixing levels, makespan caps): where one says it is exact, it is the
    brute force's front (every point matched, none beaten); otherwise every brute-force
    point is within its certified gap of a returned point. Among them, some are closed
    by the certificate and some are left open, so both promises are tested."""
    ends = []
    for seed in CUT_SEEDS:
        data, instance, reference = _mission(seed)
        for budget in range(1, 6):
            problems = check_front(instance, reference, ("distance_nm", "makespan_h"),
                                   time_limit=60, workers=1, max_subsolves=budget, seen=ends)
            assert not problems, f"{seed} budget {budget}\n{data}\n{_show(problems)}"
    assert "certificate" in ends and "open" in ends, ends
