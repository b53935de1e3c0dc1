"""Decoding chromosomes into plans: sequences, the temporal network, the right shift."""

from __future__ import annotations

import random

import pytest
from ga_support import chromosomes, load_pair, repository_pairs, shift_instance
from hypothesis import assume, event, given, settings
from hypothesis import strategies as st

import mpp
from mpp.evaluate import evaluate
from mpp.ga.decode import Decoder
from mpp.ga.encoding import GeneSpace
from mpp.geo import geodesic_nm
from mpp.model import FrozenMap, Plan, TaskPlan

ALLEN = load_pair("allen")
ALLEN_SPACE = GeneSpace.from_instance(ALLEN[0])
TIMING_RULES = {1, 4, 5}


def _objectives_close(a, b) -> bool:
    return all(abs(a[k] - b[k]) <= 1e-7 * max(1.0, abs(b[k])) for k in b)


def test_decoding_a_tight_plan_gives_its_objectives(tiny) -> None:
    """A plan timed by hand at its earliest start decodes to the same objectives."""
    inst, plan = tiny
    m1, h1 = inst.uav("M1"), inst.uav("H1")
    t1, t2 = inst.task("T1"), inst.task("T2")
    # M1 flies T1 (fixed, 2-2.5 h) then T2 at "fast"; H1 flies only T2 at "economy".
    by_m1 = t1.window[1] + geodesic_nm(t1.exit, t2.entry) / m1.profiles["fast"].speed_kt
    by_h1 = geodesic_nm(h1.base, t2.entry) / h1.profiles["economy"].speed_kt
    start = max(by_m1, by_h1, t1.window[1])
    tasks = dict(plan.tasks)
    tasks["T2"] = TaskPlan(start, plan.tasks["T2"].uavs)
    tight = Plan(FrozenMap(tasks), plan.uavs)
    verdict = evaluate(inst, tight)
    assert verdict.feasible, verdict.violations
    space = GeneSpace.from_instance(inst)
    decoded = Decoder(space)(space.encode(tight))
    assert decoded.scheduled
    assert _objectives_close(evaluate(inst, decoded.plan).objectives, verdict.objectives)
    assert abs(decoded.plan.tasks["T2"].start_h - start) < 1e-9


def _check_round_trip(inst, plan) -> None:
    verdict = evaluate(inst, plan)
    assert verdict.feasible, verdict.violations
    space = GeneSpace.from_instance(inst)
    decoded = Decoder(space)(space.encode(plan))
    again = evaluate(inst, decoded.plan)
    assert decoded.scheduled and again.feasible, again.violations
    assert {u: p.sequence for u, p in decoded.plan.uavs.items()} == \
        {u: p.sequence for u, p in plan.uavs.items() if p.sequence}
    assert again.objectives["makespan_h"] <= verdict.objectives["makespan_h"] + 1e-6
    for uid, line in again.timelines.items():
        assert line.return_h <= verdict.timelines[uid].return_h + 1e-6


def test_round_trip_of_a_feasible_plan_with_every_relation() -> None:
    """A hand-made feasible plan (all Allen relations) decodes feasible, with the same
    sequences and no later return of any UAV."""
    _check_round_trip(*ALLEN)


@pytest.mark.parametrize("files", repository_pairs(), ids=lambda f: f[0].stem)
def test_round_trip_of_repository_plans(files) -> None:
    """The repository's reference plans survive encode, decode and evaluate."""
    inst = mpp.load(files[0])
    _check_round_trip(inst, mpp.load_plan(files[1], inst))


def _shift_chromosome(space: GeneSpace, order: list[int]):
    ch = space.random(random.Random(0))
    ch.order = order
    ch.profiles = [("economy",), ("economy",)]
    ch.returns = ["economy"]
    return ch


def test_right_shift_removes_the_loiter_a_later_take_off_avoids(shift) -> None:
    """Before a fixed task, an unfixed one is flown just in time: no loiter, the start
    computed by hand, the same makespan and less flight time than the earliest plan."""
    space = GeneSpace.from_instance(shift)
    ch = _shift_chromosome(space, [0, 1])
    x, y, m1 = shift.task("X"), shift.task("Y"), shift.uav("M1")
    speed = m1.profiles["economy"].speed_kt
    late = Decoder(space)(ch).plan
    early = Decoder(space, right_shift=False)(ch).plan
    assert abs(late.tasks["X"].start_h - (10.0 - 1.0 - geodesic_nm(x.exit, y.entry) / speed)) \
        < 1e-9
    assert abs(early.tasks["X"].start_h - geodesic_nm(m1.base, x.entry) / speed) < 1e-9
    v_late, v_early = evaluate(shift, late), evaluate(shift, early)
    assert v_late.feasible and v_early.feasible
    assert all(abs(v.loiter_h) < 1e-9 for v in v_late.timelines["M1"].visits)
    assert abs(v_late.objectives["makespan_h"] - v_early.objectives["makespan_h"]) < 1e-9
    assert v_late.objectives["flight_time_h"] < v_early.objectives["flight_time_h"] - 1.0
    assert v_late.objectives["fuel_kg"] < v_early.objectives["fuel_kg"]


def test_forced_pairs_override_the_order(shift) -> None:
    """``X before Y`` puts X first even when the order part lists Y first."""
    space = GeneSpace.from_instance(shift)
    assert Decoder(space).sequences(_shift_chromosome(space, [1, 0])) == ((0, 1),)


def test_order_decides_free_sequences() -> None:
    """Without a forced pair the order part decides the sequence (Y first, then X)."""
    inst = shift_instance((1.0, 2.0), before=False)
    space = GeneSpace.from_instance(inst)
    decoded = Decoder(space)(_shift_chromosome(space, [1, 0]))
    assert decoded.plan.uavs["M1"].sequence == ("Y", "X")
    assert evaluate(inst, decoded.plan).feasible


def test_contradictory_sequences_are_unschedulable(shift) -> None:
    """An unfixed task that must precede a fixed one it cannot reach in time has no
    schedule, and evaluate names a timing rule."""
    inst = shift_instance((1.1, 2.1))
    space = GeneSpace.from_instance(inst)
    decoded = Decoder(space)(_shift_chromosome(space, [0, 1]))
    assert not decoded.scheduled
    assert {v.rule for v in evaluate(inst, decoded.plan).violations} & TIMING_RULES


ALLEN_BASE = ALLEN_SPACE.encode(ALLEN[1])
NEAR_ALLEN = chromosomes(ALLEN_SPACE, ALLEN_BASE)
"""Chromosomes near the allen plan's, schedulable or not."""


@settings(max_examples=80, deadline=None)
@given(ch=NEAR_ALLEN, shifted=st.booleans())
def test_scheduled_exactly_when_timing_rules_hold(ch, shifted: bool) -> None:
    """The temporal network has a solution iff evaluate finds no violation of rules 1, 4
    and 5 (fixed starts, loiter, Allen relations) in the decoded plan."""
    decoded = Decoder(ALLEN_SPACE, right_shift=shifted)(ch)
    rules = {v.rule for v in evaluate(ALLEN[0], decoded.plan).violations}
    event("scheduled" if decoded.scheduled else "unschedulable")
    assert decoded.scheduled == (not rules & TIMING_RULES)


@settings(max_examples=60, deadline=None)
@given(ch=NEAR_ALLEN)
def test_right_shift_never_delays_returns_or_lengthens_flights(ch) -> None:
    """Against the earliest schedule, the right shift keeps every return time and does
    not lengthen any UAV's flight (unschedulable chromosomes are not examples)."""
    late = Decoder(ALLEN_SPACE)(ch)
    assume(late.scheduled)
    early = Decoder(ALLEN_SPACE, right_shift=False)(ch)
    v_late, v_early = (evaluate(ALLEN[0], d.plan) for d in (late, early))
    for uid, line in v_late.timelines.items():
        assert abs(line.return_h - v_early.timelines[uid].return_h) < 1e-9
        assert line.flight_time_h <= v_early.timelines[uid].flight_time_h + 1e-6
