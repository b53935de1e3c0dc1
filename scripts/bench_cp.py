"""Time to prove optimality of every objective on the nine instances (CP-SAT).

Usage: python scripts/bench_cp.py [--workers N] [--time-limit S] > docs/bench_cp.md
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from mpp.cp.solve import optimize
from mpp.io import load_instance
from mpp.model import OBJECTIVES

IDS = ("1", "2", "3", "4a", "4b", "4c", "4d", "4e", "5")
ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--time-limit", type=float, default=60.0)
    args = parser.parse_args()
    print("| instance | " + " | ".join(OBJECTIVES) + " |")
    print("|---" * (len(OBJECTIVES) + 1) + "|")
    for name in IDS:
        instance = load_instance(ROOT / "instances" / f"{name}.json")
        cells = []
        for objective in OBJECTIVES:
            began = time.perf_counter()
            result = optimize(instance, objective, time_limit=args.time_limit,
                              workers=args.workers)
            seconds = time.perf_counter() - began
            mark = "" if result.status.value == "optimal" else f" ({result.status.value})"
            cells.append(f"{result.value:.3f} in {seconds:.2f} s{mark}")
            print(f"{name} {objective}: {cells[-1]}", file=sys.stderr, flush=True)
        print(f"| {name} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
