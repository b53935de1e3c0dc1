"""The chromosome, its gene space and the encoding of plans."""

from __future__ import annotations

import random

import pytest
from ga_support import chromosomes, load_pair
from hypothesis import given, settings
from hypothesis import strategies as st

from mpp.errors import InfeasibleError
from mpp.ga.encoding import GeneSpace
from mpp.io import instance_from_dict
from mpp.model import Assignment, FrozenMap, Plan, TaskPlan

PAIRS = {name: load_pair(name) for name in ("tiny", "allen")}
SPACES = {name: GeneSpace.from_instance(inst) for name, (inst, _) in PAIRS.items()}


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from(sorted(SPACES)), rng=st.randoms(use_true_random=False))
def test_random_chromosomes_are_valid(name: str, rng: random.Random) -> None:
    """A random chromosome lies in the gene space (sizes, distinct UAVs, valid sensors)."""
    space = SPACES[name]
    ch = space.random(rng)
    assert space.problems(ch) == []
    inst = space.instance
    for t, task in enumerate(inst.tasks):
        assert len(set(ch.uavs[t])) == task.uavs_required
        for u, s in zip(ch.uavs[t], ch.sensors[t], strict=True):
            assert s in inst.uavs[u].sensors and s in inst.task_kinds[task.kind].sensors


@settings(max_examples=60, deadline=None)
@given(data=st.data(), name=st.sampled_from(sorted(SPACES)))
def test_decoded_plans_encode_back_to_their_choices(data, name: str) -> None:
    """Any valid chromosome decodes to a plan whose encoding has the same UAVs,
    profiles and sensors per task, and the same GCS and return profile per flying UAV."""
    from mpp.ga.decode import Decoder

    space = SPACES[name]
    ch = data.draw(chromosomes(space))
    assert space.problems(ch) == []
    plan = Decoder(space)(ch).plan
    again = space.encode(plan)
    assert (again.uavs, again.profiles, again.sensors) == (ch.uavs, ch.profiles, ch.sensors)
    for uid, up in plan.uavs.items():
        u = space.instance.uav_index[uid]
        assert up.sequence and (again.gcs[u], again.returns[u]) == (ch.gcs[u], ch.returns[u])


def test_problems_reports_broken_chromosomes() -> None:
    """The validity check the property tests rely on does reject invalid genes."""
    space = SPACES["tiny"]
    ch = space.random(random.Random(0))
    multi = next(t for t, r in enumerate(space.required) if r > 1)
    ch.uavs[multi] = (ch.uavs[multi][0],) * 2
    ch.order = [0, 0]
    ch.sensors[0] = ("SAR",)
    ch.returns[0] = "warp"
    problems = " ".join(space.problems(ch))
    for phrase in ("distinct", "permutation", "sensor", "return profile"):
        assert phrase in problems


def test_too_few_capable_uavs_is_infeasible() -> None:
    """A MAP task needing two UAVs when only one carries a mapping sensor is refused."""
    instance = instance_from_dict({
        "format": "mpp-instance/1", "name": "short",
        "uavs": [{"id": "M1", "type": "MALE", "base": [0, 0], "fuel_kg": 100},
                 {"id": "U1", "type": "URAV", "base": [0, 0], "fuel_kg": 100}],
        "gcss": [{"id": "G", "position": [0, 0], "max_uavs": 2, "types": ["MALE", "URAV"],
                  "coverage_nm": 100}],
        "tasks": [{"id": "T", "kind": "MAP", "uavs_required": 2, "duration_h": 1,
                   "geometry": {"type": "Polygon",
                                "coordinates": [[[0.1, 0.1], [0.2, 0.1], [0.2, 0.2]]]}}],
    })
    with pytest.raises(InfeasibleError, match="T"):
        GeneSpace.from_instance(instance)


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_encode_keeps_the_plan_choices(name: str) -> None:
    """Encoding a plan keeps its UAVs, sensors, profiles, GCSs and return profiles."""
    inst, plan = PAIRS[name]
    ch = SPACES[name].encode(plan)
    for t, task in enumerate(inst.tasks):
        got = {inst.uavs[u].id: Assignment(s, p)
               for u, p, s in zip(ch.uavs[t], ch.profiles[t], ch.sensors[t], strict=True)}
        assert got == dict(plan.tasks[task.id].uavs)
    for uid, up in plan.uavs.items():
        u = inst.uav_index[uid]
        assert inst.gcss[ch.gcs[u]].id == up.gcs and ch.returns[u] == up.return_profile
    position = {inst.tasks[t].id: i for i, t in enumerate(ch.order)}
    for up in plan.uavs.values():
        assert [position[t] for t in up.sequence] == sorted(position[t] for t in up.sequence)


def test_encode_rejects_choices_outside_the_space() -> None:
    """A plan using a sensor its UAV lacks cannot be encoded."""
    inst, plan = PAIRS["tiny"]
    tasks = dict(plan.tasks)
    tp = tasks["T1"]
    tasks["T1"] = TaskPlan(tp.start_h, FrozenMap({"M1": Assignment("SAR", "economy")}))
    with pytest.raises(ValueError, match="sensor"):
        SPACES["tiny"].encode(Plan(FrozenMap(tasks), plan.uavs))
