"""The GCS capacities as limits on how many UAVs fly: Hall's condition.

Every flying UAV needs a GCS that allows its type and covers its base
(`MissionModel.uav_gcss`), and a GCS controls at most ``max_uavs``. So for any set S of
GCSs, the UAVs that only GCSs in S may control cannot fly more than S's capacity (Hall
1935, "On representatives of subsets", J. London Math. Soc. 10). These are the GCS rules
the relaxations over single-UAV routes and flows keep (`mpp.cp.relaxation`,
`mpp.cp.columns`); the coverage of each route's tasks is left out.
"""

from __future__ import annotations

from itertools import combinations

from mpp.cp.model import MissionModel

MAX_CLASSES = 12
"""UAVs are grouped by the GCSs that may control them; with more groups than this only
each group alone and all of them are tried (2^groups sets otherwise)."""


def gcs_limits(mission: MissionModel) -> list[tuple[frozenset[int], int]]:
    """(UAVs, how many of them may fly at most) for every set of GCSs whose capacity is
    below the number of UAVs only it may control, each set once (binding sets only:
    the others limit nothing)."""
    inst = mission.instance
    allowed = {u: frozenset(mission.uav_gcss[u]) for u in range(len(inst.uavs))
               if mission.nodes[u]}  # the UAVs that may fly some task
    classes = sorted(set(allowed.values()), key=sorted)
    if len(classes) <= MAX_CLASSES:
        groups = [c for k in range(1, len(classes) + 1) for c in combinations(classes, k)]
    else:
        groups = [(c,) for c in classes] + [tuple(classes)]
    limits: dict[frozenset[int], tuple[frozenset[int], int]] = {}
    for group in groups:
        gcss = frozenset().union(*group)
        if gcss in limits:
            continue
        members = frozenset(u for u, a in allowed.items() if a <= gcss)
        capacity = sum(inst.gcss[g].max_uavs for g in gcss)
        if len(members) > capacity:
            limits[gcss] = (members, capacity)
    return [limits[s] for s in sorted(limits, key=sorted)]
