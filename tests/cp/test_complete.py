"""The completion oracle `Completer`: cache, kept decisions, impossible fixes."""

import copy
import json
from pathlib import Path

import pytest

from mpp.cp.complete import Completer, repair_oracle
from mpp.evaluate import evaluate
from mpp.io import load_instance, plan_from_dict

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def five():
    """Instance 5 and its hand-made reference plan as a dict."""
    inst = load_instance(ROOT / "instances" / "5.json")
    data = json.loads((ROOT / "instances" / "plans" / "5.json").read_text())
    return inst, data


def test_repeated_call_is_a_cache_hit_with_the_same_plan(five):
    """The second call with the same fixed decisions solves nothing and returns the same
    plan, also when the unfixed decisions (profiles) differ."""
    inst, data = five
    completer = Completer(inst, "distance_nm", time_limit=None)  # a loaded machine must not matter
    reference = plan_from_dict(data, inst)
    first = completer.complete(reference)
    assert first is not None and completer.solves == 1 and completer.hits == 0
    assert completer.complete(reference) is first
    other = copy.deepcopy(data)
    for task in other["tasks"].values():
        for a in task["uavs"].values():
            a["profile"] = "fast"
    assert completer.complete(plan_from_dict(other, inst)) is first
    stats = completer.statistics()
    assert (stats["calls"], stats["hits"], stats["solves"]) == (3, 2, 1)
    assert stats["hit_rate"] == pytest.approx(2 / 3)


def test_fixed_decisions_are_kept(five):
    """Fixing assignments, orders and GCSs keeps all three; the answer is feasible and no
    worse than the reference."""
    inst, data = five
    reference = plan_from_dict(data, inst)
    completer = Completer(inst, "distance_nm", time_limit=None)  # a loaded machine must not matter
    completed = completer.complete(reference, ("assignments", "orders", "gcss"))
    verdict = evaluate(inst, completed)
    assert verdict.feasible, verdict.violations
    assert {u for u, up in completed.uavs.items() if up.sequence} == set(reference.uavs)
    for uid, up in reference.uavs.items():
        assert completed.uavs[uid].sequence == up.sequence
        assert completed.uavs[uid].gcs == up.gcs
    for tid, tp in reference.tasks.items():
        assert set(completed.tasks[tid].uavs) == set(tp.uavs)
    assert verdict.objectives["distance_nm"] <= evaluate(
        inst, reference).objectives["distance_nm"] + 1e-6


def test_impossible_fix_returns_none(five):
    """A task given to a UAV without a sensor for it is answered None without a solve; an
    order that breaks a dependency (T3 must overlap T7, which follows T6) is None too,
    and so is its repetition, from the cache."""
    inst, data = five
    completer = Completer(inst, "distance_nm", time_limit=None)  # a loaded machine must not matter
    no_sensor = copy.deepcopy(data)  # T6 is a MAP task; R1 (URAV) has no MAP sensor
    no_sensor["tasks"]["T6"]["uavs"]["R1"] = no_sensor["tasks"]["T6"]["uavs"].pop("M1")
    no_sensor["tasks"]["T6"]["uavs"]["R1"]["sensor"] = "EOIR_VIDEO"
    no_sensor["uavs"]["M1"]["sequence"] = ["T4"]
    no_sensor["uavs"]["R1"]["sequence"] = ["T1", "T6", "T3"]
    assert completer.complete(plan_from_dict(no_sensor, inst)) is None
    assert completer.prefiltered == 1 and completer.solves == 0
    too_early = copy.deepcopy(data)  # T3 before T1 (fixed at 2-4.5 h) cannot overlap T7
    too_early["uavs"]["R1"]["sequence"] = ["T3", "T1"]
    plan = plan_from_dict(too_early, inst)
    assert completer.complete(plan) is None
    assert completer.complete(plan) is None
    assert completer.calls == 3 and completer.solves + completer.prefiltered <= 3
    with pytest.raises(ValueError, match="unknown decisions"):
        completer.complete(plan, ("assignments", "colours"))


def test_repair_oracle_exposes_its_completer(five):
    """`repair_oracle` answers like its completer and counts into it."""
    inst, data = five
    repair = repair_oracle(inst, "distance_nm", time_limit=1.0)
    plan = repair(inst, plan_from_dict(data, inst))
    assert plan is not None and evaluate(inst, plan).feasible
    assert repair.completer.calls == 1
