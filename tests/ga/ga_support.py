"""Helpers of the GA tests: the fixture instances and plans, the repository's instances,
and a hypothesis strategy for chromosomes."""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from pathlib import Path

from hypothesis import strategies as st

import mpp
from mpp.ga.encoding import Chromosome, GeneSpace
from mpp.io import instance_from_dict
from mpp.model import Instance, Plan

DATA = Path(__file__).parent / "data"
INSTANCES = Path(__file__).parents[2] / "instances"


def load_pair(name: str) -> tuple[Instance, Plan]:
    """The fixture instance ``name`` and its hand-made feasible plan."""
    instance = mpp.load(DATA / f"{name}.json")
    return instance, mpp.load_plan(DATA / f"{name}_plan.json", instance)


def repository_pairs() -> list[tuple[Path, Path]]:
    """(instance, plan) files of ``instances/`` that both exist."""
    plans = INSTANCES / "plans"
    return [(i, plans / i.name) for i in sorted(INSTANCES.glob("*.json"))
            if (plans / i.name).exists()]


def shift_instance(window: tuple[float, float] = (10.0, 11.0), *,
                   before: bool = True) -> Instance:
    """One MALE, an unfixed task X (1 h), a fixed task Y (``X before Y`` if ``before``)."""
    return instance_from_dict({
        "format": "mpp-instance/1", "name": "shift",
        "uavs": [{"id": "M1", "type": "MALE", "base": [-3.7, 40.4], "fuel_kg": 2500}],
        "gcss": [{"id": "G1", "position": [-3.6, 40.4], "max_uavs": 1, "types": ["MALE"],
                  "coverage_nm": 300}],
        "tasks": [
            {"id": "X", "kind": "TP", "geometry": {"type": "Point", "coordinates": [-3.0, 40.4]},
             "duration_h": 1.0},
            {"id": "Y", "kind": "TP", "geometry": {"type": "Point", "coordinates": [-3.0, 41.0]},
             "window": list(window)},
        ],
        "dependencies": [{"type": "before", "a": "X", "b": "Y"}] if before else [],
    })


KEEP_MOST = st.sampled_from((False, False, False, False, True))
"""Whether `chromosomes` redraws one gene of its ``base``: one time in five, shrinking
to keeping it."""


@st.composite
def chromosomes(draw, space: GeneSpace, base: Chromosome | None = None) -> Chromosome:
    """A valid chromosome of ``space``, drawn gene by gene so that a failure shrinks.

    Without ``base`` every gene is any valid value: the UAVs of each task (a combination
    of its capable UAVs), a permutation for the order, each profile, sensor, GCS and
    return profile. With ``base``, each task's genes and each UAV's genes are kept or
    redrawn (`KEEP_MOST`) and the order gets up to two insert moves: chromosomes near
    ``base``, shrinking to it.
    """
    def redraw() -> bool:
        return base is None or draw(KEEP_MOST)

    def pick(options: Sequence):
        return draw(st.sampled_from(options))

    ch = base.copy() if base is not None else Chromosome(
        [()] * space.n_tasks, [], [0] * space.n_uavs, [()] * space.n_tasks,
        [()] * space.n_tasks, [""] * space.n_uavs)
    for t in range(space.n_tasks):
        if redraw():
            ch.uavs[t] = crew = pick(list(itertools.combinations(space.capable[t],
                                                                 space.required[t])))
            ch.profiles[t] = tuple(pick(space.profiles[u]) for u in crew)
            ch.sensors[t] = tuple(pick(space.sensors[t][u]) for u in crew)
    if base is None:
        ch.order = list(draw(st.permutations(range(space.n_tasks))))
    else:
        n = space.n_tasks
        for i, j in draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)),
                                  max_size=2)):
            ch.order.insert(i, ch.order.pop(j))
    for u in range(space.n_uavs):
        if redraw():
            ch.gcs[u] = pick(space.gcss[u])
        if redraw():
            ch.returns[u] = pick(space.profiles[u])
    return ch
