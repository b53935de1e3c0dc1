"""Symmetry breaking among interchangeable UAVs, measured on homogeneous fleets.

Usage::

    python scripts/bench_symmetry.py [--sizes 12,18] [--seeds 1,2,3] [--time-limit 60]
                                     [--csv docs/data/bench_symmetry.csv]

No ladder mission has two interchangeable UAVs, so each mission of ``instances/ladder/``
gets interchangeable UAVs: those of one type and base take the group's most generous
fuel, range and autonomy. The distance optimum is then solved twice, with and without the order on
interchangeable UAVs (`mpp.cp.symmetry`), in alternating order, each hinted with the same completed
regret-insertion plan as `mpp.cp.solve.optimize` (missions left without two such UAVs
are skipped). One CSV row per mission and variant, then the markdown table on stdout.
"""

from __future__ import annotations

import argparse
import csv
import json
import time
from pathlib import Path

from mpp.cp.model import MissionModel
from mpp.cp.solve import Solver
from mpp.cp.symmetry import interchangeable
from mpp.heuristic import construct
from mpp.io import instance_from_dict

ROOT = Path(__file__).resolve().parents[1]
FIELDS = ["mission", "tasks", "uavs", "classes", "symmetry_breaking", "status", "distance_nm",
          "bound_nm", "seconds"]


def homogeneous(data: dict, instance) -> dict:
    """The mission with the UAVs of one type and base made interchangeable: each gets the
    group's most generous fuel, range and autonomy (so the generator's reference plan
    stays feasible)."""
    groups: dict[tuple, list] = {}
    for uav in instance.uavs:
        groups.setdefault((uav.type, tuple(uav.base)), []).append(uav)
    most = {uav.id: {key: max(getattr(u, key) for u in members)
                     for key in ("fuel_kg", "range_nm", "autonomy_h")}
            for members in groups.values() for uav in members}
    uavs = [{**uav, **most[uav["id"]]} for uav in data["uavs"]]
    return {**data, "name": data["name"] + "_homogeneous", "uavs": uavs}


def run(instance, breaking: bool, time_limit: float) -> dict:
    """The distance optimum within ``time_limit`` (the model built outside it)."""
    solver = Solver(instance, MissionModel(instance, symmetry_breaking=breaking))
    hint = construct(instance, "distance_nm")
    began = time.perf_counter()
    result = solver.solve(["distance_nm"], time_limit=time_limit, hint=hint,
                          complete_hint=True)
    return {"symmetry_breaking": breaking, "status": result.status.value,
            "distance_nm": None if result.value is None else round(result.value, 2),
            "bound_nm": None if result.bound is None else round(result.bound, 2),
            "seconds": round(time.perf_counter() - began, 2)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sizes", default="12,18")
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--csv", default=str(ROOT / "docs/data/bench_symmetry.csv"))
    args = parser.parse_args()
    rows = []
    for size in args.sizes.split(","):
        for seed in args.seeds.split(","):
            name = f"t{size}_s{seed}"
            data = json.loads((ROOT / f"instances/ladder/{name}.json").read_text())
            instance = instance_from_dict(homogeneous(data, instance_from_dict(data)))
            classes = interchangeable(instance)
            if not classes:  # the same model both ways
                continue
            head = {"mission": name, "tasks": len(instance.tasks), "uavs": len(instance.uavs),
                    "classes": "+".join(str(len(c)) for c in classes)}
            order = (True, False) if len(rows) % 4 == 0 else (False, True)
            pair = {}
            for breaking in order:  # alternated, so neither variant always runs first
                pair[breaking] = {**head, **run(instance, breaking, args.time_limit)}
                print(pair[breaking], flush=True)
            rows += [pair[True], pair[False]]
    with open(args.csv, "w", newline="") as handle:
        writer = csv.DictWriter(handle, FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    print("\n| mission | classes | breaking: status | distance | bound | s "
          "| without: status | distance | bound | s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for on, off in zip(rows[::2], rows[1::2], strict=True):
        print(f"| {on['mission']} | {on['classes']} | " + " | ".join(
            str(r[k]) for r in (on, off) for k in ("status", "distance_nm", "bound_nm",
                                                    "seconds")) + " |")


if __name__ == "__main__":
    main()
