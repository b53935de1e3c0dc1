"""MOGA-CSP against the stored exact fronts: the paper's Table 10 for ``instances/``.

Run: ``python scripts/compare.py [--ids 1,2,...] [--seeds 10] [--repair no|yes|both]
[--wait S]``. For every instance and seed it runs `mpp.ga.nsga2` with `GAParams.fast`
on ``distance_nm, makespan_h``, checks every plan of the GA front with `evaluate`
(feasible, and its objectives are the front's point), and measures the hypervolume gap to
``instances/fronts/<id>__distance_nm__makespan_h.json``. Writes ``docs/ga_vs_exact.md``
(the table) and ``docs/ga_vs_exact.csv`` (one row per instance and repair setting).

With ``--wait S`` it polls up to S seconds for exact fronts that do not exist yet (they
are computed by ``scripts/compute_fronts.py``); instances still without one are skipped
and listed.
"""

from __future__ import annotations

import argparse
import csv
import math
import statistics
import sys
import time
from dataclasses import dataclass, fields
from pathlib import Path

import mpp
from mpp.cp.complete import repair_oracle
from mpp.evaluate import evaluate
from mpp.ga import GAParams, nsga2
from mpp.io import load_front
from mpp.model import Instance

ROOT = Path(__file__).resolve().parents[1]
IDS = ("1", "2", "3", "4a", "4b", "4c", "4d", "4e", "5")
OBJECTIVES = ("distance_nm", "makespan_h")
TARGET = 1e-3
"""A run *reaches* the exact front when its gap is at most this."""


@dataclass(frozen=True, slots=True)
class Run:
    """One GA run against the exact front."""

    instance: str
    repair: bool
    seed: int
    gap: float
    generations: int
    """Generations run (to the stopping rule or the cap)."""
    reach_generation: float
    """First generation whose front had gap <= TARGET (NaN: never)."""
    evaluations: int
    reach_evaluations: float
    """Evaluations up to and including that generation (NaN: never)."""
    seconds: float
    front_size: int


def exact_path(iid: str) -> Path:
    return ROOT / "instances" / "fronts" / f"{iid}__{'__'.join(OBJECTIVES)}.json"


def check_front(instance: Instance, front) -> None:
    """Every GA plan is feasible and its point is what `evaluate` computes."""
    for point, plan in zip(front.points, front.plans, strict=True):
        verdict = evaluate(instance, plan)
        if not verdict.feasible:
            raise AssertionError(f"{instance.name}: infeasible GA plan: {verdict.violations}")
        values = tuple(float(verdict.objectives[n]) for n in front.objectives)
        if any(not math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)
               for a, b in zip(point, values, strict=True)):
            raise AssertionError(f"{instance.name}: point {point} but evaluate gives {values}")


def run_one(instance: Instance, exact, seed: int, repair: bool, params: GAParams) -> Run:
    oracle = repair_oracle(instance, OBJECTIVES[0]) if repair else None
    result = nsga2(instance, OBJECTIVES, seed=seed, params=params, repair=oracle, exact=exact)
    check_front(instance, result.front)
    gaps = result.statistics.column("hv_gap")
    evals = result.statistics.column("evaluations")
    reach = next((g for g, gap in enumerate(gaps) if gap <= TARGET), None)
    return Run(instance.name, repair, seed, float(result.hv_gap), result.generations,
               math.nan if reach is None else reach, result.evaluations,
               math.nan if reach is None else sum(evals[: reach + 1]),
               result.seconds, len(result.front))


def median(values) -> float:
    values = [v for v in values if not math.isnan(v)]
    return statistics.median(values) if values else math.nan


def summarise(runs: list[Run], exact_size: int, exact_note: str) -> dict:
    return {
        "instance": runs[0].instance, "repair": runs[0].repair, "runs": len(runs),
        "median_gap": median([r.gap for r in runs]), "max_gap": max(r.gap for r in runs),
        "reached": sum(r.gap <= TARGET for r in runs),
        "median_generations": median([r.generations for r in runs]),
        "median_reach_generation": median([r.reach_generation for r in runs]),
        "median_evaluations": median([r.evaluations for r in runs]),
        "max_evaluations": max(r.evaluations for r in runs),
        "median_reach_evaluations": median([r.reach_evaluations for r in runs]),
        "median_seconds": median([r.seconds for r in runs]),
        "exact_size": exact_size, "median_front_size": median([r.front_size for r in runs]),
        "exact_note": exact_note,
    }


def _fmt(value, spec: str) -> str:
    if isinstance(value, float) and math.isnan(value):
        return "-"
    return format(value, spec)


def markdown(rows: list[dict], params: GAParams, seeds: list[int], command: str,
             skipped: list[str]) -> str:
    preset = ", ".join(f"{f.name}={getattr(params, f.name)}" for f in fields(GAParams)
                       if getattr(params, f.name) != getattr(GAParams(), f.name))
    out = [
        "# MOGA-CSP against the exact fronts (the paper's Table 10)",
        "",
        f"Objectives `{', '.join(OBJECTIVES)}`; seeds {seeds[0]}-{seeds[-1]} "
        f"({len(seeds)} runs per instance and setting); `GAParams.fast()` ({preset}; "
        "the other fields are the paper's defaults). Exact fronts: "
        "`instances/fronts/<id>__distance_nm__makespan_h.json`.",
        "",
        f"Command: `{command}`",
        "",
        "Columns: *gap* is the hypervolume gap of the final GA front to the exact front "
        "(MODEL.md; negative when the GA finds points the exact front, at its stated "
        "resolution, misses); *reached* counts runs with gap <= 1e-3; *gens* are the "
        "generations run until the stopping rule (front unchanged for `stop_generations` "
        "generations) or the cap; *gen to 1e-3* is the first generation whose front had "
        "gap <= 1e-3 (generations to converge) and *evals to 1e-3* the evaluations spent "
        "by then; *evals* counts plans decoded and judged (cache hits excluded, generation 0 "
        "included); *s* is wall-clock seconds on one core (the exact fronts were being "
        "computed on the same machine); sizes are points.",
        "",
    ]
    for repair in (False, True):
        part = [r for r in rows if r["repair"] == repair]
        if not part:
            continue
        out += [f"## {'With' if repair else 'Without'} repair"
                + (" (CP-SAT completion oracle `repair_oracle(instance, 'distance_nm')`)"
                   if repair else ""), "",
                "| instance | median gap | max gap | reached | median gens | median gen to "
                "1e-3 | median evals | max evals | median evals to 1e-3 | median s | exact "
                "size | median GA size |",
                "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for r in part:
            out.append(
                f"| {r['instance']}{r['exact_note']} | {_fmt(r['median_gap'], '.1e')} | "
                f"{_fmt(r['max_gap'], '.1e')} | {r['reached']}/{r['runs']} | "
                f"{_fmt(r['median_generations'], 'g')} | "
                f"{_fmt(r['median_reach_generation'], 'g')} | "
                f"{_fmt(r['median_evaluations'], '.0f')} | {r['max_evaluations']} | "
                f"{_fmt(r['median_reach_evaluations'], '.0f')} | "
                f"{_fmt(r['median_seconds'], '.2f')} | {r['exact_size']} | "
                f"{_fmt(r['median_front_size'], 'g')} |")
        out.append("")
    if skipped:
        out += [f"Skipped (no exact front yet): {', '.join(skipped)}.", ""]
    out += ["The paper's budget: population 1000 for up to 122 generations (about 122,000 "
            "evaluations); `GAParams.fast()` caps a run at 1000 + 60 * 180 = 11,800.", ""]
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ids", default=",".join(IDS))
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    parser.add_argument("--repair", choices=("no", "yes", "both"), default="both")
    parser.add_argument("--wait", type=float, default=0.0, metavar="S",
                        help="poll up to S seconds for missing exact fronts")
    parser.add_argument("--out", default=str(ROOT / "docs" / "ga_vs_exact"),
                        help="output path without suffix (.md and .csv are written)")
    args = parser.parse_args(argv)
    ids = [i.strip() for i in args.ids.split(",") if i.strip()]
    seeds = list(range(args.seeds))
    settings = {"no": [False], "yes": [True], "both": [False, True]}[args.repair]
    params = GAParams.fast()
    deadline = time.monotonic() + args.wait
    rows: list[dict] = []
    skipped: list[str] = []
    pending = list(ids)
    done: set[str] = set()
    while pending:
        ready = [i for i in pending if exact_path(i).exists()]
        if not ready:
            if time.monotonic() >= deadline:
                skipped = pending
                break
            time.sleep(10)
            continue
        iid = ready[0]
        pending.remove(iid)
        instance = mpp.load(ROOT / "instances" / f"{iid}.json")
        exact = load_front(exact_path(iid), instance)
        note = " (exact run interrupted)" if exact.stats.get("interrupted") else ""
        for repair in settings:
            runs = []
            for seed in seeds:
                runs.append(run_one(instance, exact.points, seed, repair, params))
                r = runs[-1]
                print(f"{iid} repair={repair} seed={seed}: gap {r.gap:.2e}, "
                      f"{r.generations} gens, {r.evaluations} evals, {r.seconds:.1f} s, "
                      f"front {r.front_size}/{len(exact)}", file=sys.stderr, flush=True)
            rows.append(summarise(runs, len(exact), note))
        done.add(iid)
    rows.sort(key=lambda r: (r["repair"], ids.index(r["instance"])))
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    command = "python scripts/compare.py " + " ".join(argv if argv is not None
                                                      else sys.argv[1:])
    out.with_suffix(".md").write_text(markdown(rows, params, seeds, command.strip(), skipped))
    with out.with_suffix(".csv").open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["instance"],
                                lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    print(out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
