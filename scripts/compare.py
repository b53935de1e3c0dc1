"""MOGA-CSP against the stored exact fronts: the paper's Table 10 for ``instances/``.

Run: ``python scripts/compare.py [--ids 1,2,...] [--seeds 10] [--repair no|yes|both]
[--repair-time-limit S] [--wait S]``. For every instance and seed it runs `mpp.ga.nsga2`
with `GAParams.fast` on ``distance_nm, makespan_h``, checks every plan of the GA front
with `evaluate` (feasible, and its objectives are the front's point), and measures the
hypervolume gap to ``instances/fronts/<id>__distance_nm__makespan_h.json``. Writes
``docs/ga_vs_exact.md`` (the table) and ``docs/ga_vs_exact.csv`` (one row per instance
and repair setting).

With repair, the infeasible chromosomes the preset's ``repair_budget`` allows (per
generation, fewest violations first) go to the CP-SAT completion oracle
(`mpp.cp.complete.repair_oracle` on ``distance_nm``, keeping the plan's task assignment
and order; one fresh `Completer`, hence an empty cache, per run); its call counts are
reported. The written notes say, per setting, whether the targets hold (median gap <= 1e-3
on every instance within 12,000 evaluations a run) and list the GA points that lie beyond
the stored exact front (negative gaps), with their distance to it in objective units.

With ``--wait S`` it polls up to S seconds for exact fronts that do not exist yet (they
are computed by ``scripts/compute_fronts.py``); instances still without one are skipped
and listed.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import math
import statistics
import sys
import time
from dataclasses import dataclass, fields
from pathlib import Path

import mpp
from mpp.cp.complete import DEFAULT_TIME_LIMIT, repair_oracle
from mpp.evaluate import evaluate
from mpp.ga import GAParams, nsga2
from mpp.io import load_front
from mpp.model import Instance

ROOT = Path(__file__).resolve().parents[1]
IDS = ("1", "2", "3", "4a", "4b", "4c", "4d", "4e", "5")
OBJECTIVES = ("distance_nm", "makespan_h")
TARGET = 1e-3
"""A run *reaches* the exact front when its gap is at most this."""
BUDGET = 12_000
"""The evaluation budget of the targets: about a tenth of the paper's."""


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
    repair_calls: int = 0
    """Calls of the completion oracle (0 without repair)."""
    repair_hits: int = 0
    """Of them, answered from its cache."""
    repair_solves: int = 0
    """CP-SAT solves it ran."""
    repair_timeouts: int = 0
    """Solves stopped by the time limit."""
    repair_seconds: float = 0.0
    """Seconds spent in those solves."""
    beyond: tuple[tuple[tuple[float, ...], tuple[float, ...]], ...] = ()
    """GA points not weakly dominated by the exact front, each with the exact point it
    comes closest to (normalised Chebyshev distance)."""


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


def beyond_exact(points, exact) -> tuple[tuple[tuple[float, ...], tuple[float, ...]], ...]:
    """The points that no exact point weakly dominates (up to 1e-9 relative), each with
    its nearest exact point."""
    exact = [tuple(map(float, p)) for p in exact]
    span = [max(p[k] for p in exact) - min(p[k] for p in exact) or 1.0
            for k in range(len(exact[0]))]
    out = []
    for a in points:
        a = tuple(map(float, a))
        if any(all(pk <= ak + 1e-9 * max(1.0, abs(ak)) for pk, ak in zip(p, a, strict=True))
               for p in exact):  # weakly dominated, up to floating-point noise
            continue
        near = min(exact, key=lambda p, a=a: max(abs(pk - ak) / s for pk, ak, s
                                                  in zip(p, a, span, strict=True)))
        out.append((a, near))
    return tuple(out)


def run_one(instance: Instance, exact, seed: int, repair: bool, params: GAParams,
            time_limit: float | None = DEFAULT_TIME_LIMIT) -> Run:
    oracle = repair_oracle(instance, OBJECTIVES[0], time_limit=time_limit) if repair else None
    result = nsga2(instance, OBJECTIVES, seed=seed, params=params, repair=oracle, exact=exact)
    check_front(instance, result.front)
    gaps = result.statistics.column("hv_gap")
    evals = result.statistics.column("evaluations")
    reach = next((g for g, gap in enumerate(gaps) if gap <= TARGET), None)
    c = oracle.completer if oracle is not None else None  # type: ignore[attr-defined]
    return Run(instance.name, repair, seed, float(result.hv_gap), result.generations,
               math.nan if reach is None else reach, result.evaluations,
               math.nan if reach is None else sum(evals[: reach + 1]),
               result.seconds, len(result.front),
               c.calls if c else 0, c.hits if c else 0, c.solves if c else 0,
               c.timeouts if c else 0, c.solve_seconds if c else 0.0,
               beyond_exact(result.front.points, exact))


def median(values) -> float:
    values = [v for v in values if not math.isnan(v)]
    return statistics.median(values) if values else math.nan


def summarise(runs: list[Run], exact_size: int, exact_note: str) -> dict:
    calls = sum(r.repair_calls for r in runs)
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
        "median_repair_calls": median([r.repair_calls for r in runs]),
        "repair_hit_rate": sum(r.repair_hits for r in runs) / calls if calls else math.nan,
        "median_repair_solves": median([r.repair_solves for r in runs]),
        "repair_timeouts": sum(r.repair_timeouts for r in runs),
        "median_repair_seconds": median([r.repair_seconds for r in runs]),
    }


def _fmt(value, spec: str) -> str:
    if isinstance(value, float) and math.isnan(value):
        return "-"
    return format(value, spec)


def targets(rows: list[dict]) -> list[str]:
    """One line per setting: whether every instance meets the targets."""
    out = []
    for repair in (False, True):
        part = [r for r in rows if r["repair"] == repair]
        if not part:
            continue
        bad = [f"{r['instance']} (median gap {_fmt(r['median_gap'], '.2g')}, "
               f"{r['reached']}/{r['runs']} reached)" for r in part
               if not r["median_gap"] <= TARGET]
        over = [f"{r['instance']} ({r['max_evaluations']})" for r in part
                if r["max_evaluations"] > BUDGET]
        name = "With repair" if repair else "Without repair"
        if not bad and not over:
            out.append(f"- {name}: **met** on all {len(part)} instances (median gap <= "
                       f"{TARGET:g}, every run within {BUDGET:,} evaluations).")
        else:
            out.append(f"- {name}: **not met**"
                       + (f"; median gap above {TARGET:g} on {', '.join(bad)}" if bad else "")
                       + (f"; over {BUDGET:,} evaluations on {', '.join(over)}" if over else "")
                       + ".")
    return out


def beyond_notes(beyond: dict[tuple[str, bool], set], resolution: dict[str, dict]) -> list[str]:
    """The GA points beyond the stored exact fronts, with their lead in objective units."""
    out = []
    for (iid, repair), pairs in beyond.items():
        if not pairs:
            continue
        res = resolution.get(iid) or {}
        items = []
        for a, near in sorted(pairs):
            lead = [pk - ak for pk, ak in zip(near, a, strict=True)]
            within = all(d <= res.get(n, 0.0) + 1e-9 for d, n in zip(lead, OBJECTIVES,
                                                                      strict=True))
            items.append("(" + ", ".join(f"{v:.4f}" for v in a) + ") vs exact ("
                         + ", ".join(f"{v:.4f}" for v in near) + "): lead "
                         + ", ".join(f"{d:+.4f}" for d in lead)
                         + (" (within the resolution)" if within and res else
                            " (**beyond the resolution**)" if res else ""))
        reso = (" (exact resolution " + ", ".join(f"{n} {res[n]:g}" for n in OBJECTIVES
                                                    if n in res) + ")") if res else ""
        out.append(f"- {iid}, {'with' if repair else 'without'} repair{reso}: "
                   + "; ".join(items) + ".")
    return out


def markdown(rows: list[dict], params: GAParams, seeds: list[int], command: str,
             skipped: list[str], beyond: dict[tuple[str, bool], set] | None = None,
             resolution: dict[str, dict] | None = None,
             time_limit: float | None = DEFAULT_TIME_LIMIT,
             sources: list[str] | None = None) -> str:
    preset = ", ".join(f"{f.name}={getattr(params, f.name)}" for f in fields(GAParams)
                       if getattr(params, f.name) != getattr(GAParams(), f.name))
    out = [
        "# MOGA-CSP against the exact fronts (the paper's Table 10)",
        "",
        "Generated by `scripts/compare.py` from the runs below (nothing is transcribed). "
        f"Objectives `{', '.join(OBJECTIVES)}`; seeds {seeds[0]}-{seeds[-1]} "
        f"({len(seeds)} runs per instance and setting); `GAParams.fast()` ({preset}; "
        "the other fields are the paper's defaults). Exact fronts: "
        "`instances/fronts/<id>__distance_nm__makespan_h.json` (CP-SAT, exact up to its "
        "stated resolution). The initial populations are random: no CP-SAT plan is seeded. "
        "`local_moves` children a generation are moves of the Pareto local search "
        "(`mpp.ga.local`) from the front's unexplored members.",
        "",
        f"Command: `{command}`",
        "",
        *([f"Exact front files as read: {'; '.join(sources)}.", ""] if sources else []),
        "Columns: *gap* is the hypervolume gap of the final GA front to the exact front "
        "(MODEL.md; negative when the GA finds points the exact front, at its stated "
        "resolution, misses); *reached* counts runs with gap <= 1e-3; *gens* are the "
        "generations run until the stopping rule (front unchanged for `stop_generations` "
        "generations) or the cap; *gen to 1e-3* is the first generation whose front had "
        "gap <= 1e-3 (generations to converge) and *evals to 1e-3* the evaluations spent "
        "by then; *evals* counts plans decoded and judged (cache hits excluded, generation 0 "
        "included); *s* is wall-clock seconds on one core, repair included; sizes are "
        "points. With repair: *calls* are the oracle's calls per run (one per repaired "
        "chromosome), *hit rate* the share of all calls answered from its cache, *CP "
        "solves* the CP-SAT runs per run, *timeouts* the solves (all runs together) cut by "
        "the time limit, *CP s* the seconds per run in those solves.",
        "",
    ]
    for repair in (False, True):
        part = [r for r in rows if r["repair"] == repair]
        if not part:
            continue
        head = ("| instance | median gap | max gap | reached | median gens | median gen to "
                "1e-3 | median evals | max evals | median evals to 1e-3 | median s | exact "
                "size | median GA size |")
        rule = "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
        if repair:
            head += " median calls | hit rate | median CP solves | timeouts | median CP s |"
            rule += "---:|---:|---:|---:|---:|"
            limit = "none" if time_limit is None else f"{time_limit:g} s"
            out += ["## With repair", "",
                    "CP-SAT completion oracle `repair_oracle(instance, 'distance_nm', "
                    f"time_limit={time_limit})` (keeps the assignment and the order; "
                    f"{limit} and one worker per solve; answers cached by the fixed "
                    "decisions) on at most "
                    f"{params.repair_budget if params.repair_budget is not None else 'every'} "
                    "new infeasible chromosomes a generation (fewest violations first), "
                    "Lamarckian write-back.", ""]
        else:
            out += ["## Without repair", ""]
        out += [head, rule]
        for r in part:
            line = (
                f"| {r['instance']}{r['exact_note']} | {_fmt(r['median_gap'], '.1e')} | "
                f"{_fmt(r['max_gap'], '.1e')} | {r['reached']}/{r['runs']} | "
                f"{_fmt(r['median_generations'], 'g')} | "
                f"{_fmt(r['median_reach_generation'], 'g')} | "
                f"{_fmt(r['median_evaluations'], '.0f')} | {r['max_evaluations']} | "
                f"{_fmt(r['median_reach_evaluations'], '.0f')} | "
                f"{_fmt(r['median_seconds'], '.2f')} | {r['exact_size']} | "
                f"{_fmt(r['median_front_size'], 'g')} |")
            if repair:
                line += (f" {_fmt(r['median_repair_calls'], '.0f')} | "
                         f"{_fmt(r['repair_hit_rate'], '.2f')} | "
                         f"{_fmt(r['median_repair_solves'], '.0f')} | "
                         f"{r['repair_timeouts']} | "
                         f"{_fmt(r['median_repair_seconds'], '.2f')} |")
            out.append(line)
        out.append("")
    if skipped:
        out += [f"Skipped (no exact front yet): {', '.join(skipped)}.", ""]
    out += ["## Targets", "",
            f"Median gap <= {TARGET:g} on every instance with at most {BUDGET:,} evaluations "
            "a run:", "", *targets(rows), ""]
    notes = beyond_notes(beyond or {}, resolution or {})
    if notes:
        out += ["## GA points beyond the stored exact fronts", "",
                "Points of some final GA front that no stored exact point weakly dominates "
                f"({', '.join(OBJECTIVES)}), each with the nearest exact point and the lead "
                "(exact minus GA, in NM and h). A lead within the exact solver's stated "
                "resolution is rounding of the CP-SAT model, not a missed Pareto point; the "
                "fronts are kept as stored. Such points make the gap negative, more so when "
                "the front's range is small.", "", *notes, ""]
    out += ["The paper's budget: population 1000 for up to 122 generations (about 122,000 "
            "evaluations); `GAParams.fast()` caps a run at 1000 + 60 * 180 = 11,800.", ""]
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ids", default=",".join(IDS))
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    parser.add_argument("--repair", choices=("no", "yes", "both"), default="both")
    parser.add_argument("--repair-time-limit", type=float, default=DEFAULT_TIME_LIMIT,
                        metavar="S", help="seconds per CP-SAT completion (default "
                        f"{DEFAULT_TIME_LIMIT:g}; 0: no limit)")
    parser.add_argument("--wait", type=float, default=0.0, metavar="S",
                        help="poll up to S seconds for missing exact fronts")
    parser.add_argument("--out", default=str(ROOT / "docs" / "ga_vs_exact"),
                        help="output path without suffix (.md and .csv are written)")
    args = parser.parse_args(argv)
    ids = [i.strip() for i in args.ids.split(",") if i.strip()]
    seeds = list(range(args.seeds))
    settings = {"no": [False], "yes": [True], "both": [False, True]}[args.repair]
    params = GAParams.fast()
    time_limit = args.repair_time_limit or None
    beyond: dict[tuple[str, bool], set] = {}
    resolution: dict[str, dict] = {}
    sources: list[str] = []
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
        resolution[iid] = dict(exact.stats.get("resolution") or {})
        data = exact_path(iid).read_bytes()
        stamp = time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime(exact_path(iid).stat().st_mtime))
        sources.append(f"{iid} (sha256 {hashlib.sha256(data).hexdigest()[:12]}, "
                       f"modified {stamp} UTC)")
        for repair in settings:
            runs = []
            for seed in seeds:
                runs.append(run_one(instance, exact.points, seed, repair, params, time_limit))
                r = runs[-1]
                beyond.setdefault((iid, repair), set()).update(r.beyond)
                extra = (f", repair {r.repair_calls} calls, {r.repair_hits} hits, "
                         f"{r.repair_solves} solves, {r.repair_timeouts} timeouts, "
                         f"{r.repair_seconds:.1f} s" if repair else "")
                print(f"{iid} repair={repair} seed={seed}: gap {r.gap:.2e}, "
                      f"{r.generations} gens, {r.evaluations} evals, {r.seconds:.1f} s, "
                      f"front {r.front_size}/{len(exact)}{extra}", file=sys.stderr,
                      flush=True)
            rows.append(summarise(runs, len(exact), note))
        done.add(iid)
    rows.sort(key=lambda r: (r["repair"], ids.index(r["instance"])))
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    command = "python scripts/compare.py " + " ".join(argv if argv is not None
                                                      else sys.argv[1:])
    out.with_suffix(".md").write_text(markdown(rows, params, seeds, command.strip(), skipped,
                                                  beyond, resolution, time_limit, sources))
    with out.with_suffix(".csv").open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["instance"],
                                lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    print(out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
