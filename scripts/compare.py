"""MOGA-CSP against the stored exact fronts: the paper's Table 10 for ``instances/``.

Run: ``python scripts/compare.py [--ids 1,2,...] [--seeds 10] [--repair no|yes|both]
[--repair-time-limit S] [--scheduler ADDRESS | --processes N] [--out PATH]``.

A call of `mpp.compare.compare` (what ``mpp compare`` runs): for every instance and seed
`mpp.ga.nsga2` with `GAParams.fast` on ``distance_nm, makespan_h`` (method ``ga``, and
with repair ``ga-repair``: the CP-SAT completion oracle on ``distance_nm``), every plan
checked with `evaluate`, and the hypervolume gap to the stored front
``instances/fronts/<id>__distance_nm__makespan_h.json``. Writes ``<out>.md`` (the table,
the targets and the GA points beyond the stored fronts) and ``<out>.csv`` (one row per
instance and method); default ``docs/ga_vs_exact``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import mpp
from mpp.compare import compare
from mpp.compare.references import stored
from mpp.compare.report import markdown, summary_rows, to_csv, write_text
from mpp.cp.complete import DEFAULT_TIME_LIMIT
from mpp.ga import GAParams

ROOT = Path(__file__).resolve().parents[1]
IDS = ("1", "2", "3", "4a", "4b", "4c", "4d", "4e", "5")
OBJECTIVES = ("distance_nm", "makespan_h")
METHODS = {"no": ("ga",), "yes": ("ga-repair",), "both": ("ga", "ga-repair")}


def exact_path(iid: str) -> Path:
    return ROOT / "instances" / "fronts" / f"{iid}__{'__'.join(OBJECTIVES)}.json"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ids", default=",".join(IDS))
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    parser.add_argument("--repair", choices=tuple(METHODS), default="both")
    parser.add_argument("--repair-time-limit", type=float, default=DEFAULT_TIME_LIMIT,
                        metavar="S", help="seconds per CP-SAT completion (default "
                        f"{DEFAULT_TIME_LIMIT:g}; 0: no limit)")
    parser.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler")
    parser.add_argument("--processes", type=int, default=None, metavar="N",
                        help="local worker processes (default 1)")
    parser.add_argument("--out", default=str(ROOT / "docs" / "ga_vs_exact"),
                        help="output path without suffix (.md and .csv are written)")
    args = parser.parse_args(argv)
    ids = [i.strip() for i in args.ids.split(",") if i.strip()]
    missions = {i: mpp.load(ROOT / "instances" / f"{i}.json") for i in ids}
    references = {i: stored(exact_path(i), missions[i], OBJECTIVES) for i in ids}
    campaign = compare(missions, OBJECTIVES, seeds=range(args.seeds),
                       methods=METHODS[args.repair], ga_params=GAParams.fast(),
                       repair_time_limit=args.repair_time_limit or None,
                       references=references, scheduler=args.scheduler,
                       processes=args.processes, progress=True)
    command = "python scripts/compare.py " + " ".join(argv if argv is not None
                                                      else sys.argv[1:])
    out = Path(args.out)
    text = markdown(campaign, command.strip())
    write_text(out.with_suffix(".md"), text)
    write_text(out.with_suffix(".csv"), to_csv(summary_rows(campaign)))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
