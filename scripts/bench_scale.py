"""The benchmark ladder of issue 10: CP-SAT, the GA and the hybrid on missions of 6 to 100
tasks (``instances/ladder/``), one run at a time, each in its own process.

Usage::

    python scripts/relaxed_vrp.py                 # first: the PyVRP anchor (needs .[bench])
    python scripts/bench_scale.py [--resume]      # every mission: setup, cp, ga, hybrid
    python scripts/bench_scale.py --sizes 6,12 --seeds 1 --time-limit 10 --csv /tmp/q.csv

Each run is appended to the CSV (default ``docs/data/bench_scale.csv``) as it ends;
``--resume`` keeps the rows there and skips the runs they cover, otherwise the CSV starts
afresh. A run that exceeds 1.5 times the time limit (plus 15 s) is killed and recorded
as ``timeout`` with what it had reported by then. At the end the table (medians per
size, `scale_report`) is printed and written with the plot ``docs/bench_scale.png``;
``--report`` only does that.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from make_ladder import ladder_missions
from scale_report import write_report

ROOT = Path(__file__).resolve().parent.parent
RUNNER = Path(__file__).resolve().parent / "scale_runs.py"
CSV = ROOT / "docs" / "data" / "bench_scale.csv"
PLOT = ROOT / "docs" / "bench_scale.png"
METHODS = ("setup", "cp", "ga", "hybrid")
COLUMNS = ("mission", "tasks", "mission_seed", "method", "time_limit", "seed", "status",
           "wall_s", "load_s", "geometry_s", "validate_s", "evals_per_s", "first_plan_s",
           "run_s", "best_10s", "best_limit", "best_final", "bound", "front_size", "valid",
           "front", "timeline")
"""The CSV's columns; ``front`` (the reference plan's point for ``setup``) and
``timeline`` (``[seconds, best distance]`` at each improvement) are JSON."""


def hard_timeout(method: str, time_limit: float) -> float:
    """Seconds after which a run is killed."""
    return 120.0 if method == "setup" else 1.5 * time_limit + 15.0


def run_one(method: str, mission: Path, time_limit: float, seed: int) -> dict[str, Any]:
    """Run ``scale_runs.py`` in a child process; its last record, or a ``timeout`` /
    ``error`` record holding the improvements it had printed."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        p for p in (str(ROOT), os.environ.get("PYTHONPATH")) if p)}
    cmd = [sys.executable, str(RUNNER), method, str(mission), "--time-limit",
           str(time_limit), "--seed", str(seed)]
    began = time.perf_counter()
    child = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=env)
    try:
        out, err = child.communicate(timeout=hard_timeout(method, time_limit))
        status = None
    except subprocess.TimeoutExpired:
        child.kill()
        out, err = child.communicate()
        status = "timeout"
    wall = time.perf_counter() - began
    records = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    final = next((r for r in records if r.get("done")), None)
    if final is None:
        final = {"status": status or f"error: {(err.strip().splitlines() or ['?'])[-1]}"}
    timeline = [(r["t"], r["best"]) for r in records if "best" in r]
    if final.get("first_plan_s") is None and timeline:
        final["first_plan_s"] = timeline[0][0]
    return {**final, "wall_s": wall, "timeline": timeline}


def best_by(timeline: list[tuple[float, float]], seconds: float) -> float | None:
    """The best distance reported within ``seconds``."""
    values = [v for t, v in timeline if t <= seconds]
    return min(values) if values else None


def overrun(time_limit: float) -> float:
    """How late a run may report and still count as on time (issue 10: 5 % or 2 s)."""
    return time_limit + max(2.0, 0.05 * time_limit)


def row_of(mission: Path, method: str, time_limit: float, seed: int,
           record: dict[str, Any]) -> dict[str, Any]:
    """The CSV row of one run."""
    size, mseed = (int(x[1:]) for x in mission.stem.split("_"))
    row: dict[str, Any] = {"mission": mission.stem, "tasks": size, "mission_seed": mseed,
                           "method": method, "time_limit": time_limit, "seed": seed,
                           "status": record.get("status", "ok"),
                           "wall_s": round(record["wall_s"], 2)}
    if method == "setup":
        row |= {k: record.get(k) for k in ("load_s", "geometry_s", "validate_s",
                                           "evals_per_s")}
        row["front"] = json.dumps([record["reference"]]) if "reference" in record else ""
        return row
    timeline = record["timeline"]
    row |= {"first_plan_s": record.get("first_plan_s"),
            "best_10s": best_by(timeline, 10.0),
            "best_limit": best_by(timeline, overrun(time_limit)),
            "best_final": min((v for _, v in timeline), default=None),
            "bound": record.get("bound"), "run_s": record.get("seconds"),
            "front_size": len(record["front"]) if "front" in record else None,
            "valid": record.get("valid"),
            "front": json.dumps(record.get("front", [])),
            "timeline": json.dumps(timeline)}
    return row


def done_runs(path: Path) -> set[tuple[str, str, float, int]]:
    """The (mission, method, time limit, seed) runs the CSV holds."""
    if not path.exists():
        return set()
    with path.open(newline="") as fh:
        return {(r["mission"], r["method"], float(r["time_limit"]), int(r["seed"]))
                for r in csv.DictReader(fh)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=lambda s: [int(x) for x in s.split(",")])
    parser.add_argument("--seeds", type=lambda s: [int(x) for x in s.split(",")],
                        help="mission (generator) seeds, default all")
    parser.add_argument("--methods", type=lambda s: s.split(","), default=list(METHODS))
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=1, help="solver seed")
    parser.add_argument("--csv", type=Path, default=CSV)
    parser.add_argument("--resume", action="store_true")
    parser.add_argument("--report", action="store_true", help="only the table and plot")
    args = parser.parse_args(argv)
    if not args.report:
        if not args.resume and args.csv.exists():
            args.csv.unlink()
        done = done_runs(args.csv)
        args.csv.parent.mkdir(parents=True, exist_ok=True)
        for mission in ladder_missions(args.sizes, args.seeds):
            for method in args.methods:
                if (mission.stem, method, args.time_limit, args.seed) in done:
                    continue
                record = run_one(method, mission, args.time_limit, args.seed)
                row = row_of(mission, method, args.time_limit, args.seed, record)
                new = not args.csv.exists()
                with args.csv.open("a", newline="") as fh:
                    writer = csv.DictWriter(fh, COLUMNS)
                    if new:
                        writer.writeheader()
                    writer.writerow(row)
                print(f"{mission.stem} {method}: {row['status']}, {row['wall_s']} s, "
                      f"best {row.get('best_limit')}", file=sys.stderr, flush=True)
    plot = PLOT if args.csv.resolve() == CSV else args.csv.with_suffix(".png")
    print(write_report(args.csv, args.time_limit, args.seed, plot))
    return 0


if __name__ == "__main__":
    sys.exit(main())
