"""A campaign's report: the Table 10 style table (markdown, CSV), runs, front plots.

`write_campaign` writes one sealed output folder (`mpp.output.write_folder`, so ``-o
DIR`` follows the refuse/``--force`` rules of every mpp output):

- ``table.md``, ``table.csv``: one row per mission and method (`summary_rows`);
- ``runs.csv``: one row per run;
- ``fronts/<mission>.png``: per method, its median run against the reference front
  (two objectives only);
- ``summary.png``: every run's gap per mission and method.
"""

from __future__ import annotations

import csv
import io
import math
import os
import statistics
from collections.abc import Sequence
from dataclasses import fields
from pathlib import Path
from typing import TYPE_CHECKING

from mpp.compare.runs import TARGET, Run
from mpp.front import covers
from mpp.ga import GAParams
from mpp.output import atomic_file, write_folder

if TYPE_CHECKING:
    from mpp.compare import Campaign

BUDGET = 12_000
"""The GA's evaluation budget of the targets: about a tenth of the paper's."""
RUN_COLUMNS = ("mission", "method", "seed", "gap", "steps", "evaluations", "reach_generation",
               "reach_evaluations", "seconds", "cpu_seconds", "front_size", "repair_calls",
               "repair_hits", "repair_solves", "repair_timeouts", "repair_seconds")


def write_campaign(campaign: Campaign, directory: str | os.PathLike, *, force: bool = False,
                   command: str = "mpp compare") -> list[Path]:
    """Write the campaign's folder; the files written, relative to ``directory``."""

    def fill(folder: Path) -> None:
        rows = summary_rows(campaign)
        write_text(folder / "table.md", markdown(campaign, command))
        write_text(folder / "table.csv", to_csv(rows))
        write_text(folder / "runs.csv", to_csv([run_row(r) for r in campaign.runs]))
        plot_campaign(campaign, folder)

    return write_folder(directory, fill, force=force)


def write_text(path: Path, text: str) -> None:
    with atomic_file(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def to_csv(rows: Sequence[dict]) -> str:
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(rows[0]) if rows else ["mission"],
                            lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return out.getvalue()


def run_row(run: Run) -> dict:
    return {c: getattr(run, c) for c in RUN_COLUMNS}


def median(values) -> float:
    values = [v for v in values if not math.isnan(v)]
    return statistics.median(values) if values else math.nan


def summary_rows(campaign: Campaign) -> list[dict]:
    """One row per mission and method, in the campaign's order."""
    rows = []
    for label, ref in campaign.references.items():
        for method in campaign.methods:
            runs = [r for r in campaign.runs if r.mission == label and r.method == method]
            calls = sum(r.repair_calls for r in runs)
            rows.append({
                "instance": label, "method": method, "runs": len(runs),
                "median_gap": median([r.gap for r in runs]),
                "max_gap": max(r.gap for r in runs),
                "reached": sum(r.gap <= TARGET for r in runs),
                "median_steps": median([r.steps for r in runs]),
                "median_reach_generation": median([r.reach_generation for r in runs]),
                "median_evaluations": median([r.evaluations for r in runs]),
                "max_evaluations": max(r.evaluations for r in runs),
                "median_reach_evaluations": median([r.reach_evaluations for r in runs]),
                "median_seconds": median([r.seconds for r in runs]),
                "exact_size": len(ref.front),
                "median_front_size": median([r.front_size for r in runs]),
                "exact_note": "" if ref.proven else " (not proven: best known front)",
                "median_repair_calls": median([r.repair_calls for r in runs]),
                "repair_hit_rate": sum(r.repair_hits for r in runs) / calls if calls
                else math.nan,
                "median_repair_solves": median([r.repair_solves for r in runs]),
                "repair_timeouts": sum(r.repair_timeouts for r in runs),
                "median_repair_seconds": median([r.repair_seconds for r in runs]),
            })
    return rows


def _fmt(value, spec: str) -> str:
    if isinstance(value, float) and math.isnan(value):
        return "-"
    return format(value, spec)


def targets(rows: list[dict], methods: Sequence[str]) -> list[str]:
    """One line per method: whether every mission meets the targets (the GA's also
    within `BUDGET` evaluations a run)."""
    out = []
    for method in methods:
        part = [r for r in rows if r["method"] == method]
        bad = [f"{r['instance']} (median gap {_fmt(r['median_gap'], '.2g')}, "
               f"{r['reached']}/{r['runs']} reached)" for r in part
               if not r["median_gap"] <= TARGET]
        over = [f"{r['instance']} ({r['max_evaluations']})" for r in part
                if method.startswith("ga") and r["max_evaluations"] > BUDGET]
        budget = f", every run within {BUDGET:,} evaluations" if method.startswith("ga") else ""
        if not bad and not over:
            out.append(f"- {method}: **met** on all {len(part)} missions (median gap <= "
                       f"{TARGET:g}{budget}).")
        else:
            out.append(f"- {method}: **not met**"
                       + (f"; median gap above {TARGET:g} on {', '.join(bad)}" if bad else "")
                       + (f"; over {BUDGET:,} evaluations on {', '.join(over)}" if over else "")
                       + ".")
    return out


def beyond(points: Sequence[Sequence[float]], reference: Sequence[Sequence[float]]
           ) -> list[tuple[tuple[float, ...], tuple[float, ...]]]:
    """The points no reference point covers (`mpp.front.covers`), each with
    its nearest reference point (normalised Chebyshev distance)."""
    ref = [tuple(map(float, p)) for p in reference]
    if not ref:
        return []
    span = [max(p[k] for p in ref) - min(p[k] for p in ref) or 1.0 for k in range(len(ref[0]))]
    out = []
    for a in sorted({tuple(map(float, p)) for p in points}):
        if any(covers(p, a) for p in ref):  # weakly dominated, up to floating-point noise
            continue
        near = min(ref, key=lambda p, a=a: max(abs(pk - ak) / s for pk, ak, s
                                                in zip(p, a, span, strict=True)))
        out.append((a, near))
    return out


def beyond_notes(campaign: Campaign) -> list[str]:
    """The run points beyond proven reference fronts, with their lead in objective units
    (a lead within the exact solver's stated resolution is its rounding)."""
    out = []
    for label, ref in campaign.references.items():
        if not ref.proven:
            continue
        res = dict(ref.front.stats.get("resolution") or {})
        for method in campaign.methods:
            points = [p for r in campaign.runs if r.mission == label and r.method == method
                      for p in r.points]
            items = []
            for a, near in beyond(points, ref.front.points):
                lead = [pk - ak for pk, ak in zip(near, a, strict=True)]
                within = all(d <= res.get(n, 0.0) + 1e-9
                             for d, n in zip(lead, campaign.objectives, strict=True))
                items.append("(" + ", ".join(f"{v:.4f}" for v in a) + ") vs exact ("
                             + ", ".join(f"{v:.4f}" for v in near) + "): lead "
                             + ", ".join(f"{d:+.4f}" for d in lead)
                             + (" (within the resolution)" if within and res else
                                " (**beyond the resolution**)" if res else ""))
            if items:
                reso = (" (exact resolution " + ", ".join(
                    f"{n} {res[n]:g}" for n in campaign.objectives if n in res) + ")"
                        if res else "")
                out.append(f"- {label}, {method}{reso}: " + "; ".join(items) + ".")
    return out


def markdown(campaign: Campaign, command: str) -> str:
    """The Table 10 style report."""
    params = campaign.ga_params
    preset = ", ".join(f"{f.name}={getattr(params, f.name)}" for f in fields(GAParams)
                       if getattr(params, f.name) != getattr(GAParams(), f.name))
    seeds = campaign.seeds
    ga = any(m.startswith("ga") for m in campaign.methods)
    out = [
        "# Methods against the exact fronts (the paper's Table 10)",
        "",
        f"Generated by `{command}` from the runs below (nothing is transcribed). "
        f"Objectives `{', '.join(campaign.objectives)}`; seeds {seeds[0]}-{seeds[-1]} "
        f"({len(seeds)} runs per mission and method); methods "
        f"{', '.join(campaign.methods)}; {len(campaign.runs)} runs on {campaign.workers} "
        f"worker(s) in {campaign.seconds:.1f} s wall."
        + (f" GA parameters: {preset or 'the paper defaults'} (other fields are the "
           "paper's defaults); the initial populations are random." if ga else "")
        + (f" Hybrid: {campaign.iterations} steps of `lns_front` a run."
           if "hybrid" in campaign.methods else ""),
        "",
        "## Reference fronts",
        "",
        "| mission | points | proven | source |",
        "|---|---:|---|---|",
        *[f"| {label} | {len(ref.front)} | {'yes' if ref.proven else 'no'} | {ref.source} |"
          for label, ref in campaign.references.items()],
        "",
        "A front not proven within its budget is replaced, for the gaps, by the best "
        "known front: the non-dominated union of its points and every run's points.",
        "",
        "Columns: *gap* is the hypervolume gap of a run's final front to the reference "
        "(MODEL.md; negative when a run finds points the exact front, at its stated "
        "resolution, misses); *reached* counts runs with gap <= 1e-3; *steps* are GA "
        "generations run until the stopping rule or the cap (hybrid: search steps); *gen "
        "to 1e-3* is the first GA generation whose front had gap <= 1e-3 to a proven front "
        "and *evals to 1e-3* the evaluations spent by then; *evals* counts plans decoded "
        "and judged (GA; cache hits excluded, generation 0 included; hybrid: steps); *s* "
        "is wall-clock seconds of a run on its worker; sizes are points. With repair: "
        "*calls* are the oracle's calls per run, *hit rate* the share of all calls "
        "answered from its cache, *CP solves* the CP-SAT runs per run, *timeouts* the "
        "solves (all runs together) cut by the time limit, *CP s* the seconds per run in "
        "those solves.",
        "",
    ]
    rows = summary_rows(campaign)
    for method in campaign.methods:
        part = [r for r in rows if r["method"] == method]
        repair = method == "ga-repair"
        head = ("| mission | median gap | max gap | reached | median steps | median gen to "
                "1e-3 | median evals | max evals | median evals to 1e-3 | median s | exact "
                "size | median size |")
        rule = "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
        out += [f"## {method}", ""]
        if repair:
            head += " median calls | hit rate | median CP solves | timeouts | median CP s |"
            rule += "---:|---:|---:|---:|---:|"
            limit = campaign.repair_time_limit
            out += ["CP-SAT completion oracle `repair_oracle(instance, "
                    f"'{campaign.objectives[0]}', time_limit={limit})` (keeps the assignment "
                    "and the order; answers cached by the fixed decisions) on at most "
                    f"{params.repair_budget if params.repair_budget is not None else 'every'}"
                    " new infeasible chromosomes a generation (fewest violations first), "
                    "Lamarckian write-back.", ""]
        out += [head, rule]
        for r in part:
            line = (
                f"| {r['instance']}{r['exact_note']} | {_fmt(r['median_gap'], '.1e')} | "
                f"{_fmt(r['max_gap'], '.1e')} | {r['reached']}/{r['runs']} | "
                f"{_fmt(r['median_steps'], 'g')} | "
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
    out += ["## Targets", "",
            f"Median gap <= {TARGET:g} on every mission (the GA's runs within {BUDGET:,} "
            "evaluations):", "", *targets(rows, campaign.methods), ""]
    notes = beyond_notes(campaign)
    if notes:
        out += ["## Points beyond the proven fronts", "",
                "Points of some run's final front that no exact point weakly dominates "
                f"({', '.join(campaign.objectives)}), each with the nearest exact point and "
                "the lead (exact minus run). A lead within the exact solver's stated "
                "resolution is rounding of the CP-SAT model, not a missed Pareto point. "
                "Such points make the gap negative.", "", *notes, ""]
    return "\n".join(out)


def plot_campaign(campaign: Campaign, folder: Path) -> None:
    """``fronts/<mission>.png`` (two objectives) and ``summary.png``."""
    import matplotlib.pyplot as plt

    from mpp.plotting import plot_front, save_figure
    from mpp.plotting._style import objective_label

    if len(campaign.objectives) == 2:
        for label in campaign.references:
            best = campaign.best[label]
            if not best:
                continue
            fig, axes = plt.subplots(1, len(campaign.methods), squeeze=False,
                                     figsize=(6.4 * len(campaign.methods), 4.8))
            try:
                for ax, method in zip(axes[0], campaign.methods, strict=True):
                    runs = sorted((r for r in campaign.runs if r.mission == label
                                   and r.method == method), key=lambda r: (r.gap, r.seed))
                    run = runs[(len(runs) - 1) // 2]  # the (lower) median run by gap
                    ax.set_title(f"{label}: {method}, median run (seed {run.seed})")
                    if not run.points:
                        continue  # no feasible plan: nothing to draw
                    plot_front(run.points, best, ax=ax)
                    ax.set_xlabel(objective_label(campaign.objectives[0]))
                    ax.set_ylabel(objective_label(campaign.objectives[1]))
                save_figure(fig, folder / "fronts" / f"{label}.png")
            finally:
                plt.close(fig)
    fig, ax = plt.subplots(figsize=(max(6.4, 0.8 * len(campaign.references)), 4.8))
    try:
        labels = list(campaign.references)
        width = 0.8 / len(campaign.methods)
        for k, method in enumerate(campaign.methods):
            xs, ys, mx, my = [], [], [], []
            for i, label in enumerate(labels):
                gaps = [r.gap for r in campaign.runs if r.mission == label and r.method == method]
                x = i - 0.4 + width * (k + 0.5)
                xs += [x] * len(gaps)
                ys += gaps
                mx.append(x)
                my.append(median(gaps))
            dots = ax.plot(xs, ys, "o", alpha=0.4, markersize=4, label=method)
            ax.plot(mx, my, "_", markersize=16, markeredgewidth=2, color=dots[0].get_color())
        ax.axhline(TARGET, color="grey", linestyle=":", linewidth=1, label=f"gap {TARGET:g}")
        ax.set_xticks(range(len(labels)), labels)
        ax.set_yscale("symlog", linthresh=1e-4)
        ax.set_xlabel("mission")
        ax.set_ylabel("hypervolume gap (runs; bar: median)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
        save_figure(fig, folder / "summary.png")
    finally:
        plt.close(fig)
