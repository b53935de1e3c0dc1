"""The sets of tasks each UAV may fly in a plan within a fixing's bound
(`mpp.cp.fixing.Fixing`), for CP-SAT to choose among as a whole.

For a set S of UAV u's tasks, the least cost of a route that flies exactly S, its legs
at their cheapest and its tasks as in the routing relaxation (what the route
relaxation's pricing counts), is a shortest path from the base through S and back: the
dynamic programme over subsets of Held and Karp (1962, "A dynamic programming approach
to sequencing problems", J. SIAM 10(1)), here without the time network, so a lower
bound. The same programme bounds what S spends of each of u's budgets (autonomy,
range, fuel), each at its own least. In a plan whose f is at most L + Delta, u's route
has a reduced cost at most its threshold (`mpp.cp.fixing.thresholds`), so a set whose
least reduced cost exceeds it, or whose least spend of a budget exceeds that budget,
or that breaks a vehicle dependency, is flown by no such plan. In the model, each UAV
then picks one of its sets, and its value is at least that set's least cost: CP-SAT's
LP over those choices is the route relaxation's master over every set that is left.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence

import numpy as np

from mpp.cp.columns import ColumnGeneration, route_costs
from mpp.cp.model import DEPOT

MAX_OPEN = 16
"""Open tasks a UAV may have at most for its sets to be listed (2^16 subsets: 0.4 s for
the ten UAVs of t25_s2 at 5 % above L)."""

MAX_SETS = 4096
"""Sets a UAV may keep at most for them to be listed (one literal each in the model)."""

TaskSets = tuple[tuple[frozenset[int], float], ...]
"""A UAV's sets of tasks that a plan within the bound may fly (task indices; the empty
set if it may stay on the ground), each with the least cost of a route flying it."""


def least_tours(enter: np.ndarray, legs: np.ndarray, leave: np.ndarray) -> np.ndarray:
    """Held-Karp for R costs at once over m tasks: ``enter[r, p]`` is the cost of the leg
    from the base to task p and of p, ``legs[r, p, q]`` of the leg p -> q and of q,
    ``leave[r, p]`` of the leg back from p (infinite where there is no leg). Returns
    [r, S]: the least cost of a route through exactly the tasks of bit set S (0 for the
    empty set, infinite where there is none)."""
    rows, m = enter.shape
    if m == 0:
        return np.zeros((rows, 1))
    n = 1 << m
    best = np.full((rows, n, m), np.inf)
    for p in range(m):
        best[:, 1 << p, p] = enter[:, p]
    subsets = np.arange(n)
    size = np.array([bin(s).count("1") for s in range(n)])
    for k in range(1, m):
        layer = subsets[size == k]
        reach = (best[:, layer, :, None] + legs[:, None, :, :]).min(axis=2)  # [r, S, q]
        for q in range(m):
            fresh = (layer >> q) & 1 == 0
            best[:, layer[fresh] | (1 << q), q] = reach[:, fresh, q]
    closed = (best + leave[:, None, :]).min(axis=2)
    closed[:, 0] = 0.0
    return closed


def task_sets(columns: ColumnGeneration, name: str, u: int, duals: Sequence[float],
              threshold: float, barred: Collection[int], grounded: bool
              ) -> TaskSets | None:
    """UAV u's sets of tasks outside ``barred`` whose least reduced cost in ``name``
    (less the tasks' ``duals``) is at most ``threshold``, that keep its budgets and its
    vehicle dependencies (and the empty set where u may be ``grounded``); None if it
    has more than `MAX_OPEN` such tasks or keeps more than `MAX_SETS` sets."""
    rules = columns.rules(u)
    open_ = [k for k, t in enumerate(rules.tasks) if t not in barred and k not in rules.barred]
    m = len(open_)
    if m > MAX_OPEN:
        return None
    legs, costs = route_costs(columns.relaxation, rules, name)
    spends = [(budget.legs, budget.tasks) for budget in rules.budgets]
    rows = [(legs, costs)] + spends
    enter = np.full((len(rows), m), np.inf)
    between = np.full((len(rows), m, m), np.inf)
    leave = np.full((len(rows), m), np.inf)
    for r, (leg, task) in enumerate(rows):
        for p, k in enumerate(open_):
            if (DEPOT, k + 1) in leg:
                enter[r, p] = leg[DEPOT, k + 1] + task[k]
            if (k + 1, DEPOT) in leg:
                leave[r, p] = leg[k + 1, DEPOT]
            for q, j in enumerate(open_):
                if (k + 1, j + 1) in leg:
                    between[r, p, q] = leg[k + 1, j + 1] + task[j]
    tours = least_tours(enter, between, leave)
    subsets = np.arange(1 << m)
    bits = (subsets[:, None] >> np.arange(m)) & 1  # [S, p]
    prices = np.array([duals[rules.tasks[k]] for k in open_])
    reduced = tours[0] - bits @ prices
    keep = reduced <= threshold + 1e-6 * (1 + np.abs(reduced))
    for r, budget in enumerate(rules.budgets, start=1):
        keep &= tours[r] <= budget.most
    position = {k: p for p, k in enumerate(open_)}
    for a, b in rules.together:  # both or neither; a partner not open: neither
        pa, pb = position.get(a), position.get(b)
        for p, partner in ((pa, pb), (pb, pa)):
            if p is not None:
                keep &= bits[:, p] == (0 if partner is None else bits[:, partner])
    for a, b in rules.exclusive:
        if a in position and b in position:
            keep &= (bits[:, position[a]] & bits[:, position[b]]) == 0
    keep[0] = grounded
    chosen = np.flatnonzero(keep)
    if len(chosen) > MAX_SETS:
        return None
    return tuple((frozenset(rules.tasks[open_[p]] for p in np.flatnonzero(bits[s])),
                  float(tours[0, s])) for s in chosen)
