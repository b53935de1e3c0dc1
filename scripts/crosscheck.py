"""Differential test: the exact solvers against the brute force on random tiny missions.

For each of ``--n`` missions drawn by ``tests/random_missions.py`` (mission k from seed
``f"{S}:{k}"``; with ``--generator scenario`` or ``twins``, by the independent
``tests/scenario_missions.py``, mostly with interchangeable UAVs): the brute-force
optimum of all six objectives against `mpp.optimize` (status OPTIMAL, plan passes
`evaluate`, value within 1e-6 relative + 1e-9, bound not above the optimum), the
brute-force fronts of two objective pairs (and, on every fourth mission, of the
distance/makespan/fuel triple) against `mpp.exact_front` (1e-3 relative, as
tests/mobb/test_exact_front.py), and infeasibility both ways. With
``--budgets``, each front is also cut after that many sub-solves: the certificate's path
(relaxations, fixing levels, makespan caps), whose front must be the brute force's
where it says it is exact, and otherwise within its certified gap of it. Every
mismatching mission is written to ``--out``/<k>.json with both answers. A front whose
proof ran out of time (300 s) but is within its certified gap of the brute force is
counted apart, as unproven: not a wrong answer, and under load (two crosschecks beside
each other, or a benchmark) it happens to fronts that take 114 s alone; the exit status
is 1 for mismatches only.

    python scripts/crosscheck.py --n 200 --seed 1 [--minutes 35] [--budgets 1,2,3]
    python scripts/crosscheck.py --generator twins --n 100 --seed tw --budgets 1,2,3
    python scripts/crosscheck.py --minimise /tmp/crosscheck/17.json   # smallest repro

``--minimise`` greedily deletes UAVs, tasks, GCSs, NFZs, dependencies and per-UAV
overrides while the mission still shows a mismatch of the same kind (check, objective,
reason), and writes the result next to the input as ``<k>.min.json``.
"""

from __future__ import annotations

import argparse
import copy
import json
import random
import sys
import time
from collections import Counter
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from random_missions import (  # noqa: E402
    UNPROVEN,
    brute,
    check_front,
    check_optima,
    decision_list,
    small_mission,
)
from scenario_missions import small_scenario  # noqa: E402

from mpp.errors import InstanceError  # noqa: E402
from mpp.io import instance_from_dict  # noqa: E402

PAIRS = (("distance_nm", "makespan_h"), ("fuel_kg", "makespan_h"), ("cost", "uavs"))
TRIPLE = ("distance_nm", "makespan_h", "fuel_kg")


def fronts_for(k: int) -> list[tuple[str, ...]]:
    """The fronts checked on mission k: distance/makespan, alternately fuel/makespan or
    cost/uavs, and on every fourth mission the distance/makespan/fuel triple (the
    enumeration by local upper bounds, `mpp.mobb.epsilon`)."""
    return [PAIRS[0], PAIRS[1 + k % 2]] + ([TRIPLE] if k % 4 == 0 else [])


GENERATORS = {
    "random": small_mission,
    "scenario": small_scenario,
    "twins": lambda rng, limit: small_scenario(rng, limit, twins=True),
}
"""How missions are drawn (``--generator``): `random_missions.small_mission`, or
`scenario_missions.small_scenario` (mostly twins with ``twins``)."""


def check_mission(k: int, seed: str, limit: int, fronts: bool,
                  budgets: Sequence[int] = (), generator: str = "random") -> dict:
    rng = random.Random(f"{seed}:{k}")
    data, instance, decision_sets = GENERATORS[generator](rng, limit)
    began = time.perf_counter()
    reference = brute(instance, decision_sets)
    brute_s = time.perf_counter() - began
    problems = check_optima(instance, reference)
    cut: list[str] = []  # how each front cut short ended: sweep, certificate or open
    if fronts:
        for objectives in fronts_for(k):
            problems += check_front(instance, reference, objectives)
            for budget in budgets:
                problems += check_front(instance, reference, objectives,
                                        max_subsolves=budget, seen=cut)
    if reference.suspicious:
        problems.append({"check": "brute", "why": "brute force disagrees with evaluate",
                         "details": reference.suspicious[:10]})
    return {"k": k, "mission": data, "decisions": len(decision_sets),
            "feasible": bool(reference.vectors), "brute_s": brute_s,
            "seconds": time.perf_counter() - began, "problems": problems, "cut": cut,
            "brute_optima": reference.optima}


def _signature(problem: dict) -> tuple:
    return (problem["check"], str(problem.get("objective", problem.get("objectives"))),
            str(problem.get("why", "infeasible")))


def problems_of(data: dict, checks: list[dict], limit: int) -> list[dict] | None:
    """The mismatches of mission ``data`` on the checks named in ``checks`` (None if it
    does not load or is too big)."""
    try:
        instance = instance_from_dict(data)
    except InstanceError:
        return None
    found = decision_list(instance, limit)
    if found is None:
        return None
    reference = brute(instance, found)
    out = []
    objectives = sorted({p["objective"] for p in checks if p["check"] == "optimum"})
    if objectives:
        out += check_optima(instance, reference, objectives)
    for pair, budget in {(tuple(p["objectives"]), p.get("max_subsolves"))
                         for p in checks if p["check"] == "front"}:
        out += check_front(instance, reference, pair, max_subsolves=budget)
    return out


def _variants(data: dict):
    """Smaller versions of ``data``: one element or override removed."""
    tasks = [t["id"] for t in data["tasks"]]
    for key in ("dependencies", "nfzs", "gcss", "uavs", "tasks"):
        for i in range(len(data.get(key, []))):
            new = copy.deepcopy(data)
            gone = new[key].pop(i)
            if key == "tasks":
                new["dependencies"] = [d for d in new.get("dependencies", [])
                                       if gone["id"] not in (d["a"], d["b"])]
                if len(tasks) == 1:
                    continue
            yield new
    for i, u in enumerate(data["uavs"]):
        for field in ("autonomy_h", "range_nm"):
            if field in u:
                new = copy.deepcopy(data)
                del new["uavs"][i][field]
                yield new
    for i, t in enumerate(data["tasks"]):
        if t.get("uavs_required", 1) > 1:
            new = copy.deepcopy(data)
            del new["tasks"][i]["uavs_required"]
            yield new


def minimise(data: dict, problems: list[dict], limit: int) -> tuple[dict, list[dict]]:
    """Greedily the smallest variant of ``data`` that still shows one of ``problems``."""
    wanted = {_signature(p) for p in problems}
    current = problems
    improved = True
    while improved:
        improved = False
        for new in _variants(data):
            got = problems_of(new, current, limit)
            if got and {_signature(p) for p in got} & wanted:
                data, current, improved = new, got, True
                wanted &= {_signature(p) for p in got}
                break
    return data, current


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=50)
    ap.add_argument("--seed", default="1")
    ap.add_argument("--start", type=int, default=0, help="first mission index")
    ap.add_argument("--limit", type=int, default=5000, help="max decision sets per mission")
    ap.add_argument("--minutes", type=float, default=None, help="stop after this long")
    ap.add_argument("--no-fronts", action="store_true")
    ap.add_argument("--budgets", default="", help="also cut each front after these "
                    "numbers of sub-solves (comma-separated)")
    ap.add_argument("--generator", choices=sorted(GENERATORS), default="random",
                    help="random (tests/random_missions.py) or scenario / twins "
                    "(tests/scenario_missions.py)")
    ap.add_argument("--out", default="/tmp/crosscheck")
    ap.add_argument("--minimise", metavar="JSON", help="shrink a mismatch file's mission")
    args = ap.parse_args(argv)
    if args.minimise:
        record = json.loads(Path(args.minimise).read_text())
        small, problems = minimise(record["mission"], record["problems"], args.limit)
        target = Path(args.minimise).with_suffix(".min.json")
        target.write_text(json.dumps({**record, "mission": small, "problems": problems},
                                     indent=1, default=str))
        print(json.dumps(small))
        for p in problems:
            print({k: v for k, v in p.items() if not k.endswith("_plan")})
        print(f"written to {target}")
        return 0
    budgets = [int(b) for b in args.budgets.split(",") if b.strip()]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    began = time.monotonic()
    checked = feasible = bad = unproven = 0
    ends: Counter[str] = Counter()
    for k in range(args.start, args.start + args.n):
        if args.minutes is not None and time.monotonic() - began > 60 * args.minutes:
            print(f"time is up after {checked} missions")
            break
        res = check_mission(k, args.seed, args.limit, not args.no_fronts, budgets,
                            args.generator)
        checked += 1
        feasible += res["feasible"]
        ends.update(res["cut"])
        tag = "ok"
        if res["problems"]:
            wrong = any(p.get("why") != UNPROVEN for p in res["problems"])
            bad += wrong
            unproven += not wrong
            tag = ("MISMATCH " if wrong else "UNPROVEN ") + "; ".join(
                f"{p['check']} {p.get('objective', p.get('objectives', ''))}: "
                f"{p.get('why', p.get('solver'))}" for p in res["problems"])
            (out / f"{k}.json").write_text(json.dumps(
                {"seed": args.seed, **res}, indent=1, default=str))
        print(f"[{k}] decisions={res['decisions']} feasible={res['feasible']} "
              f"brute={res['brute_s']:.1f}s total={res['seconds']:.1f}s {tag}", flush=True)
    print(f"missions {checked}, feasible {feasible}, mismatches {bad}, unproven {unproven} "
          f"({time.monotonic() - began:.0f} s)")
    if unproven:
        print("unproven: a front whose proof ran out of time, within its certified gap of "
              "the brute force (on a loaded machine, perhaps; rerun alone with --start K --n 1)")
    if budgets:
        print("fronts cut short: " + ", ".join(f"{n} {what}" for what, n in sorted(
            ends.items())) + " (exact by the sweep or the certificate, or open)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
