"""The benchmark ladder's table and plot, from the runs CSV of `bench_scale` and the
relaxed PyVRP values of `relaxed_vrp`.

Per mission, the best known front is the non-dominated union of every method's front
and the reference plan (distance, makespan); each method's hypervolume gap is taken
against it (`mpp.indicators.hypervolume_gap`). Per size the table gives the median over
the mission seeds; a run without a plan counts as infinitely bad in a median, and the
cell says how many runs had none.
"""

from __future__ import annotations

import csv
import json
import math
import statistics
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path

from mpp.front import nondominated
from mpp.indicators import hypervolume_gap

RELAXED = Path(__file__).resolve().parent.parent / "docs" / "data" / "relaxed_pyvrp.csv"
SOLVERS = ("cp", "ga", "hybrid")
LABELS = {"cp": "CP-SAT (distance)", "ga": "GA (fast, seeded)", "hybrid": "hybrid LNS"}
COLOURS = {"cp": "tab:blue", "ga": "tab:orange", "hybrid": "tab:green", "reference": "black"}


def _float(text: str | None) -> float | None:
    return float(text) if text not in (None, "", "None") else None


def read_runs(path: Path, time_limit: float, seed: int) -> list[dict]:
    """The runs of ``path`` with this time limit and solver seed."""
    with path.open(newline="") as fh:
        return [r for r in csv.DictReader(fh)
                if float(r["time_limit"]) == time_limit and int(r["seed"]) == seed]


def read_relaxed(path: Path = RELAXED) -> dict[str, float]:
    """Relaxed PyVRP distance per mission (missions PyVRP left infeasible are absent)."""
    if not path.exists():
        return {}
    with path.open(newline="") as fh:
        return {r["mission"]: float(r["relaxed_nm"]) for r in csv.DictReader(fh)
                if r["relaxed_nm"]}


def mission_metrics(runs: list[dict], relaxed: dict[str, float]) -> dict[str, dict]:
    """Per mission: its setup figures, and per solver the ratios, front size and gap."""
    by_mission: dict[str, dict[str, dict]] = defaultdict(dict)
    for r in runs:
        by_mission[r["mission"]][r["method"]] = r
    out: dict[str, dict] = {}
    for mission, rows in by_mission.items():
        setup = rows.get("setup", {})
        reference = json.loads(setup["front"])[0] if setup.get("front") else None
        fronts = {m: json.loads(rows[m]["front"] or "[]") for m in SOLVERS if m in rows}
        union = [p for f in fronts.values() for p in f] + ([reference] if reference else [])
        best_known = [union[i] for i in nondominated(union)]
        cp = rows.get("cp", {})
        bound = _float(cp.get("bound")) if cp.get("status") != "timeout" else None
        useful = bound if bound and bound > 0 else None  # CP-SAT's LP bound can be < 0
        m = {"tasks": int(next(iter(rows.values()))["tasks"]),
             "reference": reference[0] if reference else None,
             "relaxed": relaxed.get(mission), "bound": bound}
        for key in ("load_s", "geometry_s", "validate_s", "evals_per_s"):
            m[key] = _float(setup.get(key))
        for method, front in fronts.items():
            r = rows[method]
            got = {"status": r["status"], "first_plan_s": _float(r["first_plan_s"]),
                   "run_s": _float(r["run_s"]),
                   "front_size": len(front) or None,
                   "valid": r["valid"] in ("True", "true", "1"),
                   "hv_gap": hypervolume_gap(front, best_known) if front else None}
            for when in ("best_10s", "best_limit"):
                value = _float(r[when])
                for name, anchor in (("ref", m["reference"]), ("relaxed", m["relaxed"]),
                                     ("bound", useful)):
                    got[f"{when}/{name}"] = value / anchor if value and anchor else None
            m[method] = got
        out[mission] = m
    return out


def median(values: Sequence[float | None]) -> tuple[float, int]:
    """The median with None as +inf, and how many were None."""
    missing = sum(v is None for v in values)
    return statistics.median([math.inf if v is None else v for v in values]), missing


def cell(values: Sequence[float | None], fmt: str, none: str = "none") -> str:
    """A median cell: ``fmt`` of the median, ``none`` if it is infinite, and ``(k/n
    none)`` when some runs had no value."""
    if not values:
        return ""
    value, missing = median(values)
    text = none if math.isinf(value) else format(value, fmt)
    return text + (f" ({missing}/{len(values)} {none})" if missing else "")


def table(metrics: dict[str, dict], time_limit: float) -> str:
    """Two markdown tables: per size the mission figures, per size and solver the runs."""
    sizes: dict[int, list[dict]] = defaultdict(list)
    for m in metrics.values():
        sizes[m["tasks"]].append(m)
    lim = f"{time_limit:g} s"
    lines = ["| tasks | missions | load s | geometry s | validate s | evaluate plans/s "
             "| reference NM | relaxed NM | CP bound NM | reference / relaxed |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for n in sorted(sizes):
        ms = sizes[n]
        col = lambda k, f, ms=ms: cell([m[k] for m in ms], f)  # noqa: E731
        ratio = [m["reference"] / m["relaxed"] if m["reference"] and m["relaxed"] else None
                 for m in ms]
        lines.append(f"| {n} | {len(ms)} | {col('load_s', '.2f')} | {col('geometry_s', '.2f')}"
                     f" | {col('validate_s', '.2f')} | {col('evals_per_s', ',.0f')}"
                     f" | {col('reference', '.0f')} | {col('relaxed', '.0f')}"
                     f" | {col('bound', '.0f')} | {cell(ratio, '.3f')} |")
    lines += ["", f"| tasks | method | first plan s | best@10 s / ref | best@10 s / relaxed "
              f"| best@{lim} / ref | best@{lim} / relaxed | best@{lim} / CP bound "
              "| front size | HV gap vs best known | all plans valid | returned after s |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for n in sorted(sizes):
        for method in SOLVERS:
            runs = [m[method] for m in sizes[n] if method in m]
            if not runs:
                continue
            col = lambda k, f, runs=runs: cell([r[k] for r in runs], f)  # noqa: E731
            valid = "yes" if all(r["valid"] for r in runs if r["front_size"]) else "NO"
            lines.append(
                f"| {n} | {LABELS[method]} | {col('first_plan_s', '.2f')}"
                f" | {col('best_10s/ref', '.3f')} | {col('best_10s/relaxed', '.3f')}"
                f" | {col('best_limit/ref', '.3f')} | {col('best_limit/relaxed', '.3f')}"
                f" | {col('best_limit/bound', '.3f')} | {col('front_size', '.0f')}"
                f" | {col('hv_gap', '.3f')} | {valid} | {col('run_s', '.1f')} |")
    return "\n".join(lines)


def plot(metrics: dict[str, dict], time_limit: float, path: Path) -> None:
    """Best distance at the time limit over the relaxed value, per method against tasks:
    the median per size (line) and each mission (dots); the reference plan dashed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    series = [(m, LABELS[m], lambda x, m=m: x.get(m, {}).get("best_limit/relaxed"))
              for m in SOLVERS]
    series.append(("reference", "reference plan",
                   lambda x: x["reference"] / x["relaxed"]
                   if x["reference"] and x["relaxed"] else None))
    for key, label, value in series:
        points = [(m["tasks"], value(m)) for m in metrics.values()]
        points = [(n, v) for n, v in points if v is not None]
        if not points:
            continue
        sizes = sorted({n for n, _ in points})
        medians = [statistics.median(v for n, v in points if n == s) for s in sizes]
        style = "--" if key == "reference" else "-"
        ax.plot(sizes, medians, style, marker="o", label=label, color=COLOURS[key])
        ax.scatter(*zip(*points, strict=True), s=12, alpha=0.4, color=COLOURS[key])
    ax.axhline(1.15, color="grey", lw=0.8, ls=":", label="target 1.15")
    ax.set_xscale("log")
    ax.set_xticks(sorted({m["tasks"] for m in metrics.values()}))
    ax.get_xaxis().set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.set_xlabel("tasks")
    ax.set_ylabel(f"best distance at {time_limit:g} s / relaxed PyVRP")
    ax.set_title("Benchmark ladder (median of the missions per size; dots: missions)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_report(runs_csv: Path, time_limit: float, seed: int, plot_path: Path) -> str:
    """The tables (also written beside the CSV as ``.md``) and the plot."""
    metrics = mission_metrics(read_runs(runs_csv, time_limit, seed), read_relaxed())
    text = table(metrics, time_limit)
    runs_csv.with_suffix(".md").write_text(text + "\n")
    plot(metrics, time_limit, plot_path)
    return text

