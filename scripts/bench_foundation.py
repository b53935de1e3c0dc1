"""Evaluator throughput and Geometry build time on the nine instances.

Usage: python scripts/bench_foundation.py
"""

from __future__ import annotations

import time
from pathlib import Path

from mpp.evaluate import evaluate
from mpp.geo import Geometry
from mpp.io import load_instance, load_plan

ROOT = Path(__file__).resolve().parent.parent
IDS = ("1", "2", "3", "4a", "4b", "4c", "4d", "4e", "5")


def main() -> None:
    print("| instance | Geometry build (ms) | evaluate (plans/s) |")
    print("|---|---|---|")
    for name in IDS:
        instance = load_instance(ROOT / "instances" / f"{name}.json")
        began = time.perf_counter()
        for _ in range(5):
            Geometry.build(instance)
        build_ms = (time.perf_counter() - began) / 5 * 1000
        plan = load_plan(ROOT / "instances" / "plans" / f"{name}.json", instance)
        n, began = 2000, time.perf_counter()
        for _ in range(n):
            evaluate(instance, plan)
        rate = n / (time.perf_counter() - began)
        print(f"| {name} | {build_ms:.1f} | {rate:,.0f} |")


if __name__ == "__main__":
    main()
