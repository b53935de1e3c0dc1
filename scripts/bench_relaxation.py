"""The route relaxation over every plan on the ladder: its bound and how long it takes.

Usage::

    python scripts/bench_relaxation.py [--sizes 18,25] [--seeds 1,2,3] [--repeats 2]
                                       [--objective distance_nm] [--csv PATH]

For each mission of ``instances/ladder/``, ``--repeats`` times: the routing LP and then
the route relaxation (`mpp.cp.columns.Relaxations.bounds`), its master started from the
routes of the generator's reference plan (``instances/ladder/plans/``), as the
certificate starts it from the plans found. The bound is the same from run to run; the
time is not (the machine, and the pricing's threads). One CSV row per run (default
``docs/data/bench_relaxation.csv``, rewritten), then the markdown table on stdout.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from make_ladder import add_selection, selected, write_rows

from mpp.cp.columns import Relaxations
from mpp.cp.model import MissionModel
from mpp.io import load_instance, load_plan

ROOT = Path(__file__).resolve().parent.parent
CSV = ROOT / "docs" / "data" / "bench_relaxation.csv"
COLUMNS = ("mission", "tasks", "uavs", "run", "objective", "bound", "seconds", "routes")


def run(mission: Path, objective: str, repeat: int) -> dict:
    """One route relaxation of ``mission`` from its reference plan's routes."""
    instance = load_instance(mission)
    plan = load_plan(mission.parent / "plans" / mission.name, instance)
    model = MissionModel(instance)
    began = time.monotonic()
    relaxations = Relaxations(model, [plan])
    bound = relaxations.bounds([objective])[objective]
    return {"mission": mission.stem, "tasks": len(instance.tasks), "uavs": len(instance.uavs),
            "run": repeat, "objective": objective, "bound": round(bound, 3),
            "seconds": round(time.monotonic() - began, 1),
            "routes": len(relaxations.columns.routes)}


def table(rows: list[dict]) -> str:
    lines = ["| mission | tasks x UAVs | bound | seconds (each run) | routes |",
             "|---|---|---|---|---|"]
    for name in dict.fromkeys(r["mission"] for r in rows):
        runs = [r for r in rows if r["mission"] == name]
        lines.append(f"| {name} | {runs[0]['tasks']} x {runs[0]['uavs']} | {runs[0]['bound']} "
                     f"| {', '.join(str(r['seconds']) for r in runs)} "
                     f"| {', '.join(str(r['routes']) for r in runs)} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    add_selection(parser, "18,25")
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--objective", default="distance_nm")
    parser.add_argument("--csv", type=Path, default=CSV)
    args = parser.parse_args(argv)
    rows = []
    for repeat in range(1, args.repeats + 1):
        for mission in selected(args):
            rows.append(run(mission, args.objective, repeat))
            print(f"{mission.stem}: {rows[-1]}", file=sys.stderr, flush=True)
    rows.sort(key=lambda r: (r["tasks"], r["mission"], r["run"]))
    write_rows(args.csv, COLUMNS, rows)
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
