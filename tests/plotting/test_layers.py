"""The shared layers of the pictures and the report, and the label placer."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mpp.io import load_instance, load_plan
from mpp.plotting._labels import place_labels
from mpp.plotting.layers import mission_layers, plan_layers

INSTANCES = Path(__file__).resolve().parents[2] / "instances"


def test_two_labels_on_one_anchor_do_not_collide():
    """Two 10x4 labels on anchors 1 apart: the first goes right of its anchor, the
    second (its right-hand place taken) above its own, as computed by hand."""
    corners = place_labels([[0, 0], [1, 0]], [[10, 4], [10, 4]], gap=2)
    assert corners[0] == pytest.approx([2, -2])  # right: x + gap, centred on y
    assert corners[1] == pytest.approx([-4, 2])  # above: centred on x, y + gap


def test_a_label_with_no_free_place_is_left_out():
    """A label boxed in by a wall of markers on every ring is NaN, not drawn over them."""
    grid = [[x, y] for x in range(-12, 13, 1) for y in range(-12, 13, 1)]
    corners = place_labels(grid, [[3, 1]] * len(grid), gap=1)
    assert np.isnan(corners[len(grid) // 2]).all()


@settings(max_examples=50, deadline=None)
@given(st.lists(st.tuples(st.floats(0, 100), st.floats(0, 100)), min_size=1, max_size=30))
def test_placed_labels_never_overlap(points):
    """Whatever the anchors, no two placed labels share area."""
    sizes = np.full((len(points), 2), [8.0, 3.0])
    corners = place_labels(points, sizes, gap=2)
    boxes = [(x, y, x + 8, y + 3) for x, y in corners if not np.isnan(x)]
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            assert min(a[2], b[2]) <= max(a[0], b[0]) + 1e-9 or \
                min(a[3], b[3]) <= max(a[1], b[1]) + 1e-9


def test_plan_layers_follow_the_evaluation():
    """Instance 4d's reference plan: one route per flying UAV, one task bar per visit
    at the evaluated start, a window frame per visit of a fixed task, and each task's
    performers as the plan assigns them."""
    instance = load_instance(INSTANCES / "4d.json")
    plan = load_plan(INSTANCES / "plans" / "4d.json", instance)
    layers = plan_layers(instance, plan)
    flying = [u.id for u in instance.uavs if u.id in plan.uavs and plan.uavs[u.id].sequence]
    assert [r.uav for r in layers.routes] == flying
    visits = [(u, v) for u, t in layers.evaluation.timelines.items() for v in t.visits]
    tasks = [b for b in layers.bars if b.kind == "task"]
    assert sorted((b.uav, b.task, b.start_h) for b in tasks) == sorted(
        (u, v.task, v.start_h) for u, v in visits)
    fixed = [(u, v.task) for u, v in visits if instance.task(v.task).fixed]
    assert sorted((b.uav, b.task) for b in layers.bars if b.kind == "window") == sorted(fixed)
    for task, tp in plan.tasks.items():
        assert set(layers.performers[task]) == set(tp.uavs)
    for route in layers.routes:
        base = instance.uav(route.uav).base
        assert route.outbound[0] == base and route.back[-1] == base


def test_mission_extent_frames_the_mission_not_the_coverage():
    """The extent holds every task vertex and base but not the coverage outlines."""
    instance = load_instance(INSTANCES / "5.json")
    mission = mission_layers(instance)
    lon0, lat0, lon1, lat1 = mission.extent
    for t in instance.tasks:
        for lon, lat in t.coordinates:
            assert lon0 <= lon <= lon1 and lat0 <= lat <= lat1
    assert len(mission.coverage) == len(instance.gcss)
    assert any(lons.min() < lon0 for lons, _ in mission.coverage)
