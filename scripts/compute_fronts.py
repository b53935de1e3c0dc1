"""Compute and store the exact Pareto fronts of the nine instances (CP-SAT epsilon-constraint).

Writes instances/fronts/<id>__<obj1>__<obj2>[...].json (mpp-front/1) and prints a markdown
table: instance, objectives, points, sub-solves, seconds.
Usage: python scripts/compute_fronts.py [--ids 1 2 ...] [--time-limit S] [--objectives a,b,c]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from mpp.io import load_instance, save_front
from mpp.mobb import exact_front

IDS = ("1", "2", "3", "4a", "4b", "4c", "4d", "4e", "5")
OBJECTIVE_SETS = (
    ("distance_nm", "makespan_h"),  # the paper's pair
    ("fuel_kg", "makespan_h"),
    ("cost", "uavs"),
    ("distance_nm", "makespan_h", "fuel_kg"),
)
ROOT = Path(__file__).resolve().parent.parent


def front_path(instance_id: str, objectives: tuple[str, ...]) -> Path:
    """Where the stored front of an instance and objective set lives."""
    return ROOT / "instances" / "fronts" / f"{instance_id}__{'__'.join(objectives)}.json"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--ids", nargs="*", default=list(IDS))
    parser.add_argument("--time-limit", type=float, default=1800.0)
    parser.add_argument("--objectives", default=None,
                        help="only this comma-separated objective set (default: all)")
    args = parser.parse_args()
    print("| instance | objectives | points | sub-solves | seconds | exact |")
    print("|---|---|---|---|---|---|")
    for instance_id in args.ids:
        instance = load_instance(ROOT / "instances" / f"{instance_id}.json")
        for objectives in OBJECTIVE_SETS:
            if args.objectives and ",".join(objectives) != args.objectives:
                continue
            front = exact_front(instance, objectives, time_limit=args.time_limit)
            save_front(front_path(instance_id, objectives), front, instance)
            print(f"| {instance_id} | {', '.join(objectives)} | {len(front)} | "
                  f"{front.stats['subsolves']} | {front.seconds:.2f} | "
                  f"{str(front.exact).lower()} |", flush=True)
            print(f"{instance_id} {objectives}: {len(front)} points", file=sys.stderr,
                  flush=True)


if __name__ == "__main__":
    main()
