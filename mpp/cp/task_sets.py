"""The sets of tasks each UAV may fly in a plan within a fixing's bound
(`mpp.cp.fixing.Fixing`), for CP-SAT to choose among as a whole.

In a plan whose f is at most L + Delta, UAV u's route has a reduced cost at most its
threshold (`mpp.cp.fixing.thresholds`), its legs at their cheapest and its tasks as in
the routing relaxation (what the route relaxation's pricing counts). So the set of
tasks it flies is one that some route of u's pricing problem flies within that
threshold. An elementary labelling of that problem (`mpp.cp.labelling.Labelling.sets`:
every task remembered, a label dominating another only where both flew the same tasks)
lists those sets with each one's least reduced cost, under the pricing's rules: the
windows and the time network's order, the return by a makespan cap, the budgets
(autonomy, range, fuel) and the vehicle dependencies. The empty set joins them where u
may stay on the ground. In the model, each UAV then picks one of its sets, and its value
is at least that set's least cost: CP-SAT's LP over those choices is the route
relaxation's master over every set that is left.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Sequence

from mpp.cp.columns import ColumnGeneration, route_costs
from mpp.cp.labelling import MAX_TASKS, Labelling

MAX_SETS = 4096
"""Sets a UAV may keep at most for them to be listed (one literal each in the model)."""

TaskSets = tuple[tuple[frozenset[int], float], ...]
"""A UAV's sets of tasks that a plan within the bound may fly (task indices; the empty
set if it may stay on the ground), each with the least cost of a route flying it."""


def task_sets(columns: ColumnGeneration, name: str, u: int, duals: Sequence[float],
              threshold: float, barred: Collection[int], grounded: bool,
              back_by: int | None = None) -> TaskSets | None:
    """UAV u's sets of tasks outside ``barred`` that a route back by ``back_by`` CP
    units (if given) flies at a reduced cost in ``name`` (less the tasks' ``duals``) of
    at most ``threshold`` (and the empty set where u may be ``grounded``); None if it
    has more than `MAX_TASKS` tasks, its labelling outgrows its labels
    (`mpp.cp.labelling.MAX_SET_LABELS`) or it keeps more than `MAX_SETS` sets."""
    rules = columns.rules(u)
    if len(rules.tasks) > MAX_TASKS:
        return None
    legs, tasks = route_costs(columns.relaxation, rules, name, duals)
    tasks = [math.inf if t in barred else cost for t, cost in zip(rules.tasks, tasks,
                                                                  strict=True)]
    least = Labelling(rules, ng_size=len(rules.tasks)).sets(legs, tasks, threshold, back_by)
    if least is None or len(least) + grounded > MAX_SETS:
        return None
    listed = [(frozenset(), 0.0)] if grounded else []
    for flown, reduced in least.items():
        own = frozenset(t for k, t in enumerate(rules.tasks) if flown >> k & 1)
        listed.append((own, reduced + sum(duals[t] for t in own)))
    return tuple(listed)
