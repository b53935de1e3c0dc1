"""Exact fronts on the ladder: proven or not, time, points and certified gap.

Usage::

    python scripts/bench_fronts.py [--sizes 6,12,18,25] [--seeds 1,2,3] [--time-limit 120]
                                   [--objectives distance_nm,makespan_h] [--csv PATH]

Each mission of ``instances/ladder/`` runs `mpp.solve` with ``method="exact"``: the
warm-started epsilon-constraint sweep, and, when it is not proven within its share of
the limit, the hybrid's completion and the merged front. One CSV row per mission (default
``docs/data/bench_fronts.csv``, rewritten), then the markdown table on stdout.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from make_ladder import add_selection, selected, write_rows

from mpp.errors import NoPlanError
from mpp.io import load_instance
from mpp.solve import solve

ROOT = Path(__file__).resolve().parent.parent
CSV = ROOT / "docs" / "data" / "bench_fronts.csv"
COLUMNS = ("mission", "tasks", "uavs", "time_limit", "proven", "wall_s", "cpu_s", "points",
           "exact_points", "subsolves", "gap", "best_first", "bound_first")


def run(mission: Path, objectives: tuple[str, ...], time_limit: float) -> dict:
    """One exact-method solve of ``mission`` and what it proved."""
    instance = load_instance(mission)
    wall, cpu = time.monotonic(), time.process_time()
    try:
        front = solve(instance, objectives, method="exact", time_limit=time_limit)
    except NoPlanError:
        front = None
    row = {"mission": mission.stem, "tasks": len(instance.tasks), "uavs": len(instance.uavs),
           "time_limit": time_limit, "wall_s": round(time.monotonic() - wall, 1),
           "cpu_s": round(time.process_time() - cpu, 1)}
    if front is None:
        return {**row, "proven": False, "points": 0}
    lower = front.stats.get("lower_bounds") or [[0.0]]
    gap = front.stats.get("gap")
    return {**row, "proven": front.exact, "points": len(front),
            "exact_points": front.stats.get("exact_points", len(front)),
            "subsolves": front.stats.get("exact_subsolves", front.stats.get("subsolves")),
            "gap": "" if gap is None else f"{gap:.5f}",
            "best_first": round(min(p[0] for p in front.points), 2),
            "bound_first": round(min(c[0] for c in lower), 2)}


def table(rows: list[dict]) -> str:
    lines = ["| mission | tasks x UAVs | limit s | proven | wall s | points (exact) | "
             "sub-solves | certified gap | best f1 | bound f1 |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        gap = "unbounded" if r.get("gap", "") == "" else f"{float(r['gap']):.2%}"
        lines.append(f"| {r['mission']} | {r['tasks']} x {r['uavs']} | {r['time_limit']:g} | "
                     f"{'yes' if r['proven'] else 'no'} | {r['wall_s']} | {r['points']} "
                     f"({r.get('exact_points', 0)}) | {r.get('subsolves', '')} | {gap} | "
                     f"{r.get('best_first', '')} | {r.get('bound_first', '')} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    add_selection(parser, "6,12,18,25")
    parser.add_argument("--time-limit", type=float, default=120.0)
    parser.add_argument("--objectives", default="distance_nm,makespan_h")
    parser.add_argument("--csv", type=Path, default=CSV)
    args = parser.parse_args(argv)
    objectives = tuple(args.objectives.split(","))
    rows = []
    for mission in selected(args):
        if not mission.exists():
            print(f"{mission.name}: missing, skipped", file=sys.stderr)
            continue
        rows.append(run(mission, objectives, args.time_limit))
        print(f"{mission.stem}: {rows[-1]}", file=sys.stderr, flush=True)
    write_rows(args.csv, COLUMNS, rows)
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
