"""`mpp.schedule`: leg hours, Allen relations as differences, earliest and best start times."""

from __future__ import annotations

import pytest
from bruteforce import load
from foundation_support import NM_PER_EQUATOR_DEGREE, tiny_dict, tiny_plan

from mpp.evaluate import evaluate
from mpp.geo import geodesic_nm
from mpp.io import instance_from_dict, plan_from_dict
from mpp.schedule import allen_differences, best_times, leg_hours, retime

TRADE = load("trade_off")
"""The MALE photographs u on its base, then the fixed f (0.53-1.0 h) at the same place;
u meets the URAV's 2 h MON b (tests/bruteforce.py)."""
TRADE_PLAN = plan_from_dict({
    "tasks": {"u": {"start_h": 0.0, "uavs": {"male": {"sensor": "EOIR", "profile": "economy"}}},
              "f": {"start_h": 0.53, "uavs": {"male": {"sensor": "EOIR", "profile": "economy"}}},
              "b": {"start_h": 0.5, "uavs": {"urav": {"sensor": "EOIR_VIDEO",
                                                      "profile": "economy"}}}},
    "uavs": {"male": {"gcs": "g1", "sequence": ["u", "f"], "return_profile": "economy"},
             "urav": {"gcs": "g1", "sequence": ["b"], "return_profile": "fast"}},
}, TRADE)
URAV_RETURN_H = geodesic_nm((-3.2, 40.3), (-3.2, 40.2)) / 120
"""The URAV's fast flight home from b."""
EARLIEST_MAKESPAN = 0.5 + 2.0 + URAV_RETURN_H
"""u at 0 (the MALE is on it), b meets it at 0.5 and lasts 2 h, then the URAV flies home."""


def starts(plan) -> dict[str, float]:
    """The plan's start time of each task."""
    return {t: tp.start_h for t, tp in plan.tasks.items()}


def unfixed_tiny():
    """tiny with t1 unfixed (1 h) before the fixed t2 (5-6 h); u1 flies to t2 fast."""
    data = tiny_dict()
    del data["tasks"][0]["window"]
    data["tasks"][0]["duration_h"] = 1.0
    inst = instance_from_dict(data)
    plan = tiny_plan()
    plan["tasks"]["t2"]["uavs"]["u1"]["profile"] = "fast"
    return inst, plan_from_dict(plan, inst)


ONE = NM_PER_EQUATOR_DEGREE / 80
"""Hours of a 1-degree equator leg at the URAV's economy 80 kt."""


def test_leg_hours_by_hand():
    """1 degree to t1 (economy), 1 degree to t2 (fast, 120 kt), 2 degrees home
    (economy)."""
    inst, plan = unfixed_tiny()
    assert leg_hours(inst, plan, "u1") == pytest.approx([ONE, ONE * 80 / 120, 2 * ONE],
                                                        rel=1e-9)


def test_retime_on_the_equator_by_hand():
    """t1 starts when u1 gets there (1 degree at 80 kt). Capping u1's flight at 6 h
    (t2's end, 6 h, plus the way home, minus the take-off s1 - ONE) delays t1 to
    3 ONE; a cap below 6 + 3 ONE minus t1's latest start (t2's start less t1's hour and
    the fast leg) leaves no timing."""
    inst, plan = unfixed_tiny()
    assert starts(retime(inst, plan)) == pytest.approx({"t1": ONE, "t2": 5.0})
    capped = retime(inst, plan, max_flight_h={"u1": 6.0})
    assert starts(capped) == pytest.approx({"t1": 3 * ONE, "t2": 5.0})
    latest_t1 = 5.0 - 1.0 - ONE * 80 / 120
    assert retime(inst, plan, max_flight_h={"u1": 6 + 3 * ONE - latest_t1 - 0.01}) is None


def test_retime_adds_the_leg_between_tasks():
    """With t2 unfixed too, it starts at t1's end plus the fast 1-degree leg."""
    data = tiny_dict()
    for task in data["tasks"]:
        del task["window"]
        task["duration_h"] = 1.0
    inst = instance_from_dict(data)
    plan = tiny_plan()
    plan["tasks"]["t2"]["uavs"]["u1"]["profile"] = "fast"
    early = retime(inst, plan_from_dict(plan, inst))
    assert starts(early) == pytest.approx({"t1": ONE, "t2": ONE + 1 + ONE * 80 / 120})


A, B = 0, 1
ALLEN_BY_HAND = {  # x[j] - x[i] >= c for tasks a (2 h) and b (3 h)
    "before": {(A, B, 2)},
    "meets": {(A, B, 2), (B, A, -2)},
    "overlaps": {(A, B, 0), (B, A, -2), (A, B, -1)},
    "starts": {(A, B, 0), (B, A, 0), (A, B, -1)},
    "during": {(B, A, 0), (A, B, -1)},
    "finishes": {(B, A, 0), (A, B, -1), (B, A, 1)},
    "equals": {(A, B, 0), (B, A, 0), (A, B, -1), (B, A, 1)},
    "same_uav": set(),
    "diff_uav": set(),
}


@pytest.mark.parametrize("relation", sorted(ALLEN_BY_HAND))
def test_allen_differences_by_hand(relation):
    """Each relation (MODEL.md rule 5) as x[j] - x[i] >= c, e.g. meets: s_b - s_a >= 2
    and s_a - s_b >= -2; vehicle relations have none."""
    assert set(allen_differences(relation, A, B, 2.0, 3.0)) == ALLEN_BY_HAND[relation]


def test_retime_gives_the_earliest_starts_within_caps():
    """The earliest starts are u 0, f 0.53, b 0.5; a 0.98 h cap on the MALE's flight
    (f's end minus u's start, its legs being empty) delays u (and b) by 0.02 h; a return
    of the URAV before the earliest makespan is impossible."""
    assert starts(retime(TRADE, TRADE_PLAN)) == pytest.approx({"u": 0, "f": 0.53, "b": 0.5})
    capped = retime(TRADE, TRADE_PLAN, max_flight_h={"male": 0.98})
    assert starts(capped) == pytest.approx({"u": 0.02, "f": 0.53, "b": 0.52})
    assert retime(TRADE, TRADE_PLAN, return_by={"urav": EARLIEST_MAKESPAN - 0.01}) is None
    assert retime(TRADE, TRADE_PLAN, return_by={"urav": EARLIEST_MAKESPAN + 1e-6}) is not None


def test_best_times_trade_distance_against_makespan():
    """Makespan first: u at 0. Distance first: u at 0.03, no loiter for the MALE (3 NM
    less at 100 kt) and the makespan 0.03 h later. A makespan limit 0.01 h above the
    least gives u at 0.01 (1 NM less); a limit below the least is infeasible."""
    fastest = best_times(TRADE, TRADE_PLAN, ["makespan_h", "distance_nm"])
    shortest = best_times(TRADE, TRADE_PLAN, ["distance_nm", "makespan_h"])
    limited = best_times(TRADE, TRADE_PLAN, ["distance_nm"],
                         limits={"makespan_h": EARLIEST_MAKESPAN + 0.01})
    assert starts(fastest) == pytest.approx({"u": 0, "f": 0.53, "b": 0.5}, abs=1e-7)
    assert starts(shortest) == pytest.approx({"u": 0.03, "f": 0.53, "b": 0.53}, abs=1e-7)
    # the limit holds up to 1e-9 relative
    assert starts(limited) == pytest.approx({"u": 0.01, "f": 0.53, "b": 0.51}, abs=1e-7)
    f, s, m = (evaluate(TRADE, p).objectives for p in (fastest, shortest, limited))
    assert f["makespan_h"] == pytest.approx(EARLIEST_MAKESPAN, abs=1e-7)
    assert s["makespan_h"] == pytest.approx(EARLIEST_MAKESPAN + 0.03, abs=1e-7)
    assert f["distance_nm"] - s["distance_nm"] == pytest.approx(3.0, abs=1e-6)
    assert f["distance_nm"] - m["distance_nm"] == pytest.approx(1.0, abs=1e-6)
    assert best_times(TRADE, TRADE_PLAN, ["distance_nm"],
                      limits={"makespan_h": EARLIEST_MAKESPAN - 0.01}) is None


def test_best_times_under_a_distance_limit():
    """Makespan first with the distance at most 1.5 NM below its value at u = 0: the
    MALE's loiter must shrink by 1.5 NM / 100 kt, so u starts at 0.015 h."""
    base = evaluate(TRADE, TRADE_PLAN).objectives["distance_nm"]
    plan = best_times(TRADE, TRADE_PLAN, ["makespan_h"], limits={"distance_nm": base - 1.5})
    assert starts(plan) == pytest.approx({"u": 0.015, "f": 0.53, "b": 0.515}, abs=1e-7)
