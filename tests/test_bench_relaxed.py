"""The relaxed PyVRP anchor of the benchmark ladder (scripts/relaxed_vrp.py) is a
relaxation: every mission plan maps to a feasible relaxed solution no longer than it."""

import sys
from pathlib import Path

import numpy as np
import pytest

from mpp.evaluate import evaluate
from mpp.io import load_instance, load_plan

pytest.importorskip("pyvrp")  # the benchmark extra
ROOT = Path(__file__).resolve().parents[1]
LADDER = ROOT / "instances" / "ladder"
sys.path.insert(0, str(ROOT / "scripts"))
import relaxed_vrp as relaxed  # noqa: E402  (a script, found through the path above)


@pytest.mark.parametrize("name", ["t6_s1", "t12_s2", "t25_s3"])
def test_reference_plan_is_a_feasible_relaxed_solution_no_longer_than_it(name):
    """The generator's plan, as PyVRP routes, is feasible (windows, range, autonomy) and
    its relaxed distance is below evaluate's (no loiter, one UAV per MAP task)."""
    instance = load_instance(LADDER / f"{name}.json")
    plan = load_plan(LADDER / "plans" / f"{name}.json", instance)
    data = relaxed.relaxed_problem(instance)
    solution = relaxed.reference_solution(instance, data, plan)
    assert solution.is_feasible()
    assert solution.distance() / relaxed.NM_SCALE <= evaluate(instance, plan).objectives[
        "distance_nm"]


def test_a_task_outside_a_uavs_sensors_is_prohibitive_for_it():
    """Arcs into a task none of a UAV's sensors accepts cost the prohibitive value in that
    UAV's profile, and cost the path plus task distance for a capable UAV."""
    instance = load_instance(LADDER / "t12_s1.json")
    data = relaxed.relaxed_problem(instance)
    geo = instance.geometry
    n_depots = data.num_depots
    banned = 0
    for p, uav in enumerate(instance.uavs):
        matrix = np.asarray(data.distance_matrix(p))
        own = relaxed.task_distance_nm(instance, uav)
        depot = data.vehicle_type(p).start_depot
        for t, task in enumerate(instance.tasks):
            column = matrix[depot, n_depots + t]
            if not instance.capable_sensors(task, uav):
                assert column == relaxed.PROHIBITIVE
                banned += 1
            else:
                leg = geo.length_nm[geo.base_point[p], geo.entry_point[t]]
                assert column == pytest.approx((leg + own[t]) * relaxed.NM_SCALE, abs=1)
    assert 0 < banned < len(instance.uavs) * len(instance.tasks)
