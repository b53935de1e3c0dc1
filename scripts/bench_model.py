"""Seconds to build the CP-SAT model (`MissionModel`) of missions, and its size.

    python scripts/bench_model.py [MISSION.json ...]   (default: the 50- and 100-task rungs)
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from mpp.cp.model import MissionModel
from mpp.io import load_instance

ROOT = Path(__file__).resolve().parent.parent
LADDER = ROOT / "instances" / "ladder"
DEFAULT = [*sorted(LADDER.glob("t50_s*.json")), *sorted(LADDER.glob("t100_s*.json"))]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("missions", nargs="*", type=Path, default=DEFAULT)
    args = parser.parse_args(argv)
    print("| mission | tasks x UAVs | legs (arcs) | build s |")
    print("|---|---|---|---|")
    for path in args.missions:
        instance = load_instance(path)
        assert instance.geometry is not None  # built first: not part of the model build
        began = time.perf_counter()
        model = MissionModel(instance)
        seconds = time.perf_counter() - began
        print(f"| {path.stem} | {len(instance.tasks)} x {len(instance.uavs)} | "
              f"{len(model.arcs)} | {seconds:.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
