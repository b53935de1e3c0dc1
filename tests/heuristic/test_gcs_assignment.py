"""GCS assignment (a capacitated bipartite matching) against exhaustive search."""

from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from mpp.heuristic.routes import assign_gcss


def _exists(masks: dict[int, int], capacity: list[int]) -> bool:
    uavs = sorted(masks)
    for choice in itertools.product(range(len(capacity)), repeat=len(uavs)):
        if all(masks[u] >> g & 1 for u, g in zip(uavs, choice, strict=True)) and all(
                choice.count(g) <= c for g, c in enumerate(capacity)):
            return True
    return False


@given(st.integers(1, 3).flatmap(lambda g: st.tuples(
    st.lists(st.integers(0, 2), min_size=g, max_size=g),
    st.lists(st.integers(0, 2 ** g - 1), min_size=0, max_size=5))))
@settings(max_examples=300, deadline=None)
def test_assignment_exists_exactly_when_exhaustive_search_finds_one(case):
    capacity, mask_list = case
    masks = dict(enumerate(mask_list))
    got = assign_gcss(masks, capacity)
    assert (got is not None) == _exists(masks, capacity)
    if got is not None:
        for u, g in enumerate(got):
            assert masks[u] >> g & 1
        assert all(got.count(g) <= c for g, c in enumerate(capacity))


def test_a_crowded_station_pushes_a_flexible_uav_elsewhere():
    """UAV 0 may use either GCS; UAV 1 only GCS 0, which takes one UAV."""
    assert assign_gcss({0: 0b11, 1: 0b01}, [1, 1]) == [1, 0]
    assert assign_gcss({0: 0b01, 1: 0b01}, [1, 5]) is None
