"""The hybrid's search as independent `lns_front` runs side by side, merged.

`split_lns_front` runs ``searches`` searches with seeds ``seed * searches + i`` on a
`mpp.distributed.Pool` (local processes or a Dask cluster) and merges their archives
with `Front.from_plans`. Each job is plain data: the mission's JSON object, the seed,
the budget and the initial plans as ``mpp-plan/1`` objects; each answer is an
``mpp-front/1`` object. The merge is in search order, so it does not depend on which
search finishes first; with ``iterations`` the front does not depend on the machine.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from mpp.distributed import Pool, payload, rebuild
from mpp.front import Front
from mpp.heuristic.search import lns_front
from mpp.model import Instance, Plan


def split_lns_front(instance: Instance, objectives: Sequence[str], pool: Pool, *,
                    searches: int, seed: int = 0, time_limit: float = 60.0,
                    iterations: int | None = None, initial: Sequence[Plan] = ()) -> Front:
    """The merged front of ``searches`` independent searches, each with ``time_limit``
    seconds (or ``iterations`` steps) and the ``initial`` plans."""
    from mpp.io import front_from_dict, plan_to_dict

    mission = payload(instance)
    plans = [plan_to_dict(p, instance) for p in initial]
    jobs = [{"mission": mission, "objectives": list(objectives), "seed": seed * searches + i,
             "time_limit": time_limit, "iterations": iterations, "initial": plans}
            for i in range(searches)]
    fronts: list[Front | None] = [None] * searches
    for index, data in pool.map(lns_job, jobs):
        fronts[index] = front_from_dict(data, instance)
    done = [f for f in fronts if f is not None]
    evaluated = [(dict(zip(f.objectives, v, strict=True)), p)
                 for f in done for v, p in zip(f.points, f.plans, strict=True)]
    stats = {"searches": searches, "seeds": [j["seed"] for j in jobs],
             "iterations": sum(int(f.stats["iterations"]) for f in done)}
    return Front.from_plans(instance.name, objectives, "lns", False, evaluated, stats)


def lns_job(job: dict) -> dict:
    """One search on a worker: plain data in, an ``mpp-front/1`` object out."""
    from mpp.io import front_to_dict, plan_from_dict

    instance = rebuild(job["mission"])
    initial = [plan_from_dict(p, instance) for p in job["initial"]]
    limit = math.inf if job["iterations"] is not None else job["time_limit"]
    front, _ = lns_front(instance, job["objectives"], time_limit=limit, seed=job["seed"],
                         iterations=job["iterations"], initial=initial)
    return front_to_dict(front, instance)
