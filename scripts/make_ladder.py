"""Regenerate the benchmark ladder: generated missions and their reference plans.

Usage: python scripts/make_ladder.py [--check]

Writes ``instances/ladder/t{N}_s{S}.json`` and ``instances/ladder/plans/t{N}_s{S}.json``
for the sizes below and seeds 1-3, byte for byte what ``mpp generate`` writes for the
same arguments. With ``--check`` it writes nothing and exits 1 if a stored file differs.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from mpp.generator import generate
from mpp.io import write_json

ROOT = Path(__file__).resolve().parent.parent
LADDER = ROOT / "instances" / "ladder"
SIZES = ((6, 4, 2, 2), (12, 6, 3, 4), (18, 8, 3, 6), (25, 10, 4, 8), (50, 20, 5, 10),
         (100, 30, 6, 20))
"""(tasks, UAVs, GCSs, NFZs) of each rung."""
SEEDS = (1, 2, 3)


def ladder_missions(sizes: Sequence[int] | None = None, seeds: Sequence[int] | None = None
                    ) -> list[Path]:
    """The ladder's instance files by size then seed, optionally only some of them."""
    return [LADDER / f"t{tasks}_s{seed}.json" for tasks, *_ in SIZES for seed in SEEDS
            if (sizes is None or tasks in sizes) and (seeds is None or seed in seeds)]


def add_selection(parser: argparse.ArgumentParser, sizes: str) -> None:
    """A ladder benchmark's ``--sizes`` (default ``sizes``) and ``--seeds`` options."""
    parser.add_argument("--sizes", default=sizes)
    parser.add_argument("--seeds", default="1,2,3")


def selected(args: argparse.Namespace) -> list[Path]:
    """The missions of the ``--sizes`` and ``--seeds`` of `add_selection`."""
    return ladder_missions({int(s) for s in args.sizes.split(",")},
                           {int(s) for s in args.seeds.split(",")})


def write_rows(path: Path, columns: Sequence[str], rows: Sequence[dict]) -> None:
    """A ladder benchmark's CSV: ``rows`` under the header ``columns``, rewritten."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as out:
        writer = csv.DictWriter(out, columns)
        writer.writeheader()
        writer.writerows(rows)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--check", action="store_true",
                        help="compare with the stored files instead of writing them")
    args = parser.parse_args()
    stale = 0
    for tasks, uavs, gcss, nfzs in SIZES:
        for seed in SEEDS:
            began = time.perf_counter()
            mission = generate(tasks, uavs, gcss, nfzs, seed=seed)
            name = f"t{tasks}_s{seed}.json"
            outputs = {LADDER / name: mission.instance_data,
                       LADDER / "plans" / name: mission.plan_data}
            for path, data in outputs.items():
                if args.check:
                    text = json.dumps(data, indent=1, allow_nan=False) + "\n"
                    if not path.exists() or path.read_text(encoding="utf-8") != text:
                        print(f"{path.relative_to(ROOT)}: differs", file=sys.stderr)
                        stale += 1
                else:
                    write_json(path, data, force=True)
            distance = mission.evaluation.objectives["distance_nm"]
            print(f"{name}: {tasks} tasks x {uavs} UAVs ({gcss} GCSs, {nfzs} NFZs), "
                  f"reference {distance:.0f} NM, {time.perf_counter() - began:.1f} s")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
