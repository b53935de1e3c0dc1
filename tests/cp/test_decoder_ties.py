"""The CP decoder's timing among equally good timings: no UAV later than it must be."""

from __future__ import annotations

import pytest
from foundation_support import tiny_dict

from mpp.cp import optimize
from mpp.evaluate import evaluate
from mpp.io import instance_from_dict


def _mission():
    """u1 flies t1 ([2, 3]) and t2 ([5, 6]); u2, one degree north, the unfixed 1-hour
    t3, which must start after t1 ends. Any start of t3 from 3 h on serves distance,
    fuel and cost equally well, and u2 returns before u1 whatever it does."""
    data = tiny_dict()
    data["uavs"].append({"id": "u2", "type": "URAV", "base": [0, 1], "fuel_kg": 500})
    data["tasks"].append({"id": "t3", "kind": "TP", "duration_h": 1.0,
                          "geometry": {"type": "Point", "coordinates": [0, 2]}})
    data["dependencies"] = [{"type": "diff_uav", "a": "t1", "b": "t3"},
                            {"type": "before", "a": "t1", "b": "t3"}]
    return instance_from_dict(data)


@pytest.mark.parametrize("objective", ["distance_nm", "fuel_kg"])
def test_a_free_task_starts_as_soon_as_it_may(objective):
    """t3 starts when t1 ends, at 3 h (u2 needs under an hour to get there), not at
    some later vertex of the timing LP (before the tie-breaks: at 50.5 h)."""
    instance = _mission()
    result = optimize(instance, objective, workers=1)
    assert evaluate(instance, result.plan).feasible
    assert result.plan.tasks["t3"].start_h == pytest.approx(3.0, abs=1e-6)
