"""The GCS capacities as Hall's condition (`mpp.cp.hall`): the sets by hand, and the
route relaxation lifted by them to a mission's optimum where the capacities decide."""

from __future__ import annotations

from bruteforce import _gcs, _inst, _pt, brute_force

from mpp.cp.columns import relaxation_bounds
from mpp.cp.hall import gcs_limits
from mpp.cp.model import MissionModel
from mpp.io import instance_from_dict


def _far_bases(max_uavs: int, types: tuple[str, ...] = ("URAV", "URAV")) -> dict:
    """UAVs of ``types`` at bases 1.5 degrees of longitude (69 NM) apart, each with a TP
    6 NM north of it, and one GCS between them controlling at most ``max_uavs``."""
    uavs = [{"id": f"u{k}", "type": kind, "base": [-3.0 + 1.5 * k, 40.0], "fuel_kg": 500}
            for k, kind in enumerate(types)]
    tasks = [{"id": f"t{k}", "kind": "TP", "duration_h": 0.1,
              "geometry": _pt(-3.0 + 1.5 * k, 40.1)} for k in range(len(types))]
    return _inst("far_bases", "two bases, a task by each", uavs, tasks,
                 gcss=[_gcs("g1", -2.25, 40.05, max_uavs=max_uavs)])


def test_the_sets_whose_capacity_is_below_their_uavs_by_hand():
    """Two URAVs and a MALE; g1 takes URAVs (1 UAV), g2 URAVs and MALEs (1 UAV). Only
    the MALE is g2's alone (1 <= 1: no limit); all three need g1 or g2, which control
    2: the one limit. With g2 taking 2, nothing is limited."""
    data = _far_bases(1, ("URAV", "URAV", "MALE"))
    data["gcss"] = [_gcs("g1", -2.25, 40.05, max_uavs=1, types=["URAV"]),
                    _gcs("g2", -2.25, 40.05, max_uavs=1, types=["URAV", "MALE"])]
    assert gcs_limits(MissionModel(instance_from_dict(data))) == [(frozenset({0, 1, 2}), 2)]
    data["gcss"][1]["max_uavs"] = 2
    assert gcs_limits(MissionModel(instance_from_dict(data))) == []


def test_one_gcs_for_one_uav_lifts_the_bound_to_the_single_tour():
    """With one UAV allowed, one URAV must fly both tasks (about 160 NM); without the
    limit two sorties of about 21 NM are the optimum. The route relaxation's bound
    follows the brute force's optimum in both, within its flooring."""
    bounds, optima = {}, {}
    for most in (1, 2):
        instance = instance_from_dict(_far_bases(most))
        optima[most] = brute_force(instance, ["distance_nm"]).optima["distance_nm"].value
        bounds[most] = relaxation_bounds(MissionModel(instance), ["distance_nm"])["distance_nm"]
        assert optima[most] - 1e-2 <= bounds[most] <= optima[most] + 1e-9, most
    assert bounds[1] > optima[2] + 100  # the limit, not the routes, sets the single tour
